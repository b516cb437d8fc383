pub(crate) mod config;
pub(crate) mod fk;
pub(crate) mod ik;
pub(crate) mod paper;
