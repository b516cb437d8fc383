//! Progress of a long library call, told to whoever shows it (the command line's bars).
//!
//! A bottom layer of its own: it uses nothing of the crate, and the job layers ([`crate::cam`],
//! [`crate::paper`]) tell it how far they have come.

/// Told how far a long job has come, so a command line can show progress. `()` tells nobody.
/// The stretches of a CAM program are worked on in parallel, so it is told from several
/// threads.
pub trait Progress: Sync {
    /// `done` of `total` units of work (stretches, steps) are finished.
    fn advance(&self, done: usize, total: usize);

    /// The next step is `name`; jobs made of a few named steps say so before each.
    fn begin(&self, name: &'static str) {
        let _ = name;
    }
}

impl Progress for () {
    fn advance(&self, _done: usize, _total: usize) {}
}
