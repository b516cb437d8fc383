//! Exit statuses, in one place: what a script or a CI gate may rely on. 0 (`ExitCode::SUCCESS`)
//! means the command did its job and found nothing wrong: its output is safe to run.

/// The command could not do its job: bad input, an unreadable file, an invalid option.
pub(crate) const ERROR: u8 = 1;

/// The command did its job and found problems the robot cannot run as they are (singular
/// domains, points out of reach, limits exceeded): `check` reports them, `fix` leaves some.
pub(crate) const PROBLEMS: u8 = 3;
