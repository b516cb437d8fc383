//! The `trimule` command from the outside, one test binary with a module per command family;
//! `report_browser` drives the HTML report in headless Chromium.

mod cam;
mod cam_programs;
/// The library's generated crossings, shared with its tests.
#[path = "../../../trimule/tests/library/crossings.rs"]
mod crossings;
mod kinematics;
mod paper;
mod report_browser;
mod safety;

use assert_cmd::Command;

/// The `trimule` binary built for these tests.
fn trimule() -> Command {
    Command::cargo_bin("trimule").unwrap()
}
