//! Progress on standard error for the long steps of a command: one bar over the steps, the
//! current one named, a spinner that keeps turning while a step runs. Hidden with `--quiet`
//! or when standard error is not a terminal, so pipes and logs stay clean.
//!
//! The bar wraps whole library calls: the library itself reports nothing.

use std::io::IsTerminal as _;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use trimule::progress::Progress;

/// The steps of one command.
pub(crate) struct Steps {
    bar: ProgressBar,
}

impl Steps {
    /// A bar over `total` steps; hidden when `quiet` or standard error is not a terminal.
    pub(crate) fn new(quiet: bool, total: u64) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self { bar: ProgressBar::hidden() };
        }
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{spinner} [{bar:24}] {pos}/{len} ({elapsed}) {wide_msg}")
                .expect("the template is valid")
                .progress_chars("=> "),
        );
        bar.enable_steady_tick(Duration::from_millis(120));
        Self { bar }
    }

    /// Runs one step under its name.
    pub(crate) fn step<T>(&self, name: &'static str, run: impl FnOnce() -> T) -> T {
        self.bar.set_message(name);
        let result = run();
        self.bar.inc(1);
        result
    }
}

impl Drop for Steps {
    /// The bar leaves nothing behind on the terminal, also when a step failed.
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// A bar over the stretches of a CAM program, advanced by the library's job functions.
pub(crate) struct Stretches {
    bar: ProgressBar,
}

impl Stretches {
    /// A bar for `task`; hidden when `quiet` or standard error is not a terminal.
    pub(crate) fn new(quiet: bool, task: &'static str) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self { bar: ProgressBar::hidden() };
        }
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} {msg} [{bar:24}] {pos}/{len} stretches ({elapsed}, {eta} left)",
            )
            .expect("the template is valid")
            .progress_chars("=> "),
        );
        bar.set_message(task);
        bar.enable_steady_tick(Duration::from_millis(120));
        Self { bar }
    }
}

impl Progress for Stretches {
    fn advance(&self, done: usize, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }
}

impl Drop for Stretches {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl Progress for Steps {
    fn advance(&self, _done: usize, _total: usize) {
        self.bar.inc(1);
    }

    fn begin(&self, name: &'static str) {
        self.bar.set_message(name);
    }
}
