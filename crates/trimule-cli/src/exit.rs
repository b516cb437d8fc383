//! Exit statuses, in one place: what a script or a CI gate may rely on. 0 (`ExitCode::SUCCESS`)
//! means the command did its job and found nothing wrong: its output is safe to run. A closed
//! standard output (`trimule ik poses.csv | head`) ends a command quietly, with status 0: the
//! reader has what it wanted (the Unix tools' way, without their 141).

/// The command could not do its job: bad input, an unreadable file, an invalid option.
pub(crate) const ERROR: u8 = 1;

/// The command did its job and found what the robot cannot run as planned: singular domains,
/// points out of reach, joint jumps (`check`), singular domains left (`fix`), a limit the plan
/// could not meet or a stretch it could not plan (`plan`). `plan` writes nothing when a sample
/// would leave the stroke or a limit, and writes an incomplete plan (a domain left, marked
/// `INCOMPLETE` in its header) only when every sample of it is within reach and limits. Joint limits exceeded at the
/// programmed feed are only a warning of `check`, since `plan` slows the feed to keep them,
/// unless `check --strict-feed`.
pub(crate) const PROBLEMS: u8 = 3;
