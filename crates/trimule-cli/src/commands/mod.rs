pub(crate) mod cam;
pub(crate) mod check;
pub(crate) mod config;
pub(crate) mod fix;
pub(crate) mod fk;
pub(crate) mod ik;
pub(crate) mod paper;
pub(crate) mod plan;
