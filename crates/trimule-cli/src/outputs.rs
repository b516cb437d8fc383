//! The files a command writes: regular files staged beside their targets, unnamed until they
//! are linked into place together at the commit; standard output (`-`), character devices,
//! FIFOs and `/dev/stdout` written in place, never replaced; and the checks made before any
//! work: an output that names an input, two outputs that name one file.

use std::fs;
use std::io::{self, Seek as _, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use miette::{Result, miette};

/// A write to standard output as a report: a closed pipe as [`ClosedPipe`].
pub(crate) fn stdout_result(result: io::Result<()>) -> Result<()> {
    result.map_err(|e| {
        if e.kind() == io::ErrorKind::BrokenPipe {
            miette::Report::new(ClosedPipe)
        } else {
            miette::Report::from_err(e).wrap_err("cannot write standard output")
        }
    })
}

/// Standard output was closed by its reader: not a failure of the command.
#[derive(Debug)]
pub(crate) struct ClosedPipe;

impl std::fmt::Display for ClosedPipe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed")
    }
}

impl std::error::Error for ClosedPipe {}

impl miette::Diagnostic for ClosedPipe {}

/// A failed write of `path`, as a report that names it.
pub(crate) fn write_error(path: &Path) -> impl Fn(io::Error) -> miette::Report + Copy + '_ {
    move |e| miette::Report::from_err(e).wrap_err(format!("cannot write {}", path.display()))
}

/// Held while staged files are renamed into place: a SIGTERM, SIGINT or SIGHUP waits for the
/// renames, so that a kill in the last step leaves the targets all old or all new.
static COMMIT: Mutex<()> = Mutex::new(());

/// Staged files that have a name (where the file system has no unnamed files): removed when
/// a signal ends the run.
static NAMED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes the named staged files and directories created for outputs when SIGTERM, SIGINT
/// or SIGHUP ends the run, then ends it as the signal would have: nothing is left behind
/// (SIGKILL cannot be caught, and finds only unnamed files, which the system removes).
#[cfg(unix)]
pub(crate) fn clean_up_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGTERM, SIGINT, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let _commit = COMMIT.lock();
            for path in NAMED.lock().map(|n| n.clone()).unwrap_or_default() {
                let _ = fs::remove_file(path);
            }
            for dir in CREATED.lock().map(|c| c.clone()).unwrap_or_default().iter().rev() {
                let _ = fs::remove_dir(dir);
            }
            let _ = signal_hook::low_level::emulate_default_handler(signal);
            std::process::exit(128 + signal);
        }
    });
}

#[cfg(not(unix))]
pub(crate) fn clean_up_on_signals() {}

/// Directories created for outputs not yet committed, outermost first.
static CREATED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Where an output's bytes go.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Target {
    /// Standard output (`-`).
    Stdout,
    /// A file that is not a regular file (a character device, a FIFO, a socket,
    /// `/dev/stdout`): opened and written in place at the commit, never replaced.
    InPlace(PathBuf),
    /// A regular file, or a name with no file yet: the file at the end of its symbolic links
    /// (which stay links), replaced by a rename.
    Replaced(PathBuf),
}

impl Target {
    /// Where `path` leads: `-` is standard output; what is not a regular file is written in
    /// place. A directory, or a regular file without its owner's write permission, is refused.
    fn of(path: &Path) -> Result<Self> {
        let fail = write_error(path);
        if path.as_os_str() == "-" {
            return Ok(Self::Stdout);
        }
        // The kernel follows /dev/stdout and /proc/self/fd/N to what they are open on.
        let by_descriptor = ["/dev/stdout", "/dev/stderr", "/dev/fd/", "/proc/self/fd/"]
            .iter()
            .any(|p| path.to_string_lossy().starts_with(p));
        match fs::metadata(path) {
            Ok(m) if m.is_dir() => Err(fail(io::Error::other("it is a directory"))),
            Ok(m) if !m.is_file() || by_descriptor => Ok(Self::InPlace(path.to_path_buf())),
            Ok(m) if read_only(&m) => Err(miette!(
                "{} is read-only: make it writable (chmod u+w) to replace it, or write elsewhere",
                path.display()
            )),
            Ok(_) => Ok(Self::Replaced(resolve_links(path).map_err(fail)?)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                Ok(Self::Replaced(resolve_links(path).map_err(fail)?))
            }
            Err(e) => Err(fail(e)),
        }
    }
}

/// Whether the file's owner may not write it.
#[cfg(unix)]
fn read_only(m: &fs::Metadata) -> bool {
    use std::os::unix::fs::PermissionsExt as _;
    m.permissions().mode() & 0o200 == 0
}

#[cfg(not(unix))]
fn read_only(m: &fs::Metadata) -> bool {
    m.permissions().readonly()
}

/// `path` with its symbolic links followed to the name they end at, which need not exist
/// (a dangling link is written through, and stays a link).
pub(crate) fn resolve_links(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&p)?;
                p = if to.is_absolute() { to } else { dir_of(&p).join(to) };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// The directory a file is in: `.` for a bare file name.
pub(crate) fn dir_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// What an output is written to until the commit.
enum Body {
    /// An unnamed file (`O_TMPFILE`) in the target's directory, linked in at the commit.
    Unnamed(fs::File),
    /// A named one, where the file system has no unnamed files; removed on a signal.
    Named(Registered),
    /// For a target written in place: an unnamed file of the system's temporary directory,
    /// copied to the target at the commit.
    Spool(fs::File),
}

impl Body {
    fn file(&mut self) -> &mut fs::File {
        match self {
            Self::Unnamed(f) | Self::Spool(f) => f,
            Self::Named(r) => {
                r.0.as_mut().expect("a staged file until it is persisted").as_file_mut()
            }
        }
    }
}

/// A named staged file, in [`NAMED`] while it exists.
struct Registered(Option<tempfile::NamedTempFile>);

impl Registered {
    /// Renames the file over `target`.
    fn persist(mut self, target: &Path) -> io::Result<()> {
        let Some(temp) = self.0.take() else { return Ok(()) };
        let path = temp.path().to_path_buf();
        let persisted = temp.persist(target).map(|_| ()).map_err(|e| e.error);
        unregister(&path);
        persisted
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        if let Some(temp) = &self.0 {
            unregister(temp.path());
        }
    }
}

/// Takes `path` out of [`NAMED`].
fn unregister(path: &Path) {
    if let Ok(mut named) = NAMED.lock() {
        named.retain(|p| p != path);
    }
}

/// An output staged: its target and the body written for it.
struct Staged {
    target: Target,
    body: Body,
}

/// The files a command writes. A regular file is staged in an unnamed temporary file beside
/// its target (so that the rename stays on one file system), written in full and flushed to
/// the disk; only [`Outputs::commit`] links them into place, all of them once every one is
/// complete. A target that is not a regular file (`-`, a device, a FIFO) is spooled and
/// written in place at the commit.
///
/// A run that fails, or is killed, before the commit leaves every target as it was and no
/// file beside it (where the file system has no unnamed files, SIGKILL can leave a hidden
/// `.NAME.*.tmp`; during the commit, only in the instant between linking and renaming over
/// an existing target, and the next commit to it removes it); directories created for
/// outputs are removed again. Reading a file and
/// writing it back (`fix X -o X`) is safe: the input is read whole first.
#[derive(Default)]
pub(crate) struct Outputs {
    staged: Vec<Staged>,
    /// Directories created for the outputs, outermost first: removed unless committed.
    created: Vec<PathBuf>,
}

impl Outputs {
    /// Stages `bytes` for `path`: a new file gets the permissions `fs::write` would give it,
    /// an existing one keeps its own.
    pub(crate) fn stage(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.stage_with(path, |file| file.write_all(bytes).map_err(write_error(path)))
    }

    /// Stages for `path` what `write` writes to the file as it comes (see [`Outputs::stage`]):
    /// an output as large as its input is never held whole in memory. An error of `write`
    /// leaves no file staged.
    pub(crate) fn stage_with<T>(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut dyn Write) -> Result<T>,
    ) -> Result<T> {
        let fail = write_error(path);
        let target = Target::of(path)?;
        let mut body = match &target {
            Target::Replaced(file) => staged_body(file).map_err(fail)?,
            _ => Body::Spool(tempfile::tempfile().map_err(fail)?),
        };
        let written = write(body.file())?;
        if let Target::Replaced(file) = &target {
            let staged = body.file();
            staged.sync_all().map_err(fail)?;
            keep_owner_and_mode(file, staged).map_err(|e| miette!("{}: {e}", path.display()))?;
        }
        self.staged.push(Staged { target, body });
        Ok(written)
    }

    /// Stages `bytes` for `path` as [`Outputs::stage`] does, an executable: a file replaced
    /// gets the permissions a new program would (`0o777` less the umask); a target written in
    /// place keeps its own.
    pub(crate) fn stage_executable(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.stage(path, bytes)?;
        #[cfg(unix)]
        if let Some(Staged { target: Target::Replaced(_), body }) = self.staged.last_mut() {
            use std::os::unix::fs::PermissionsExt as _;
            let mode = fs::Permissions::from_mode(0o777 & !umask());
            body.file().set_permissions(mode).map_err(write_error(path))?;
        }
        Ok(())
    }

    /// Creates `dir` and its missing parents for outputs: removed again unless committed.
    pub(crate) fn create_dir_all(&mut self, dir: &Path) -> Result<()> {
        let mut missing = Vec::new();
        let mut at = Some(dir);
        while let Some(d) = at.filter(|d| !d.as_os_str().is_empty() && !d.exists()) {
            missing.push(d.to_path_buf());
            at = d.parent();
        }
        for d in missing.into_iter().rev() {
            fs::create_dir(&d).map_err(|e| {
                miette::Report::from_err(e).wrap_err(format!("cannot create {}", dir.display()))
            })?;
            if let Ok(mut created) = CREATED.lock() {
                created.push(d.clone());
            }
            self.created.push(d);
        }
        Ok(())
    }

    /// Writes every output: first those written in place, then the staged files linked or
    /// renamed into place one right after the other (a signal waits for them), then the
    /// directories flushed.
    pub(crate) fn commit(mut self) -> Result<()> {
        let staged = std::mem::take(&mut self.staged);
        let (in_place, replaced): (Vec<Staged>, Vec<Staged>) =
            staged.into_iter().partition(|s| !matches!(s.target, Target::Replaced(_)));
        for Staged { target, mut body } in in_place {
            write_in_place(&target, body.file())?;
        }
        let mut dirs: Vec<PathBuf> = Vec::new();
        {
            let _commit = COMMIT.lock();
            for Staged { target, body } in replaced {
                let Target::Replaced(file) = target else { continue };
                let failed = |e: io::Error| {
                    miette::Report::from_err(e).wrap_err(format!("cannot write {}", file.display()))
                };
                match body {
                    Body::Unnamed(f) => link_into_place(&f, &file).map_err(failed)?,
                    Body::Named(r) => r.persist(&file).map_err(failed)?,
                    Body::Spool(_) => {}
                }
                let dir = dir_of(&file);
                if !dirs.contains(&dir) {
                    dirs.push(dir);
                }
            }
            self.keep_created();
        }
        // The renames themselves reach the disk with their directories.
        for dir in dirs {
            let _ = fs::File::open(dir).and_then(|d| d.sync_all());
        }
        Ok(())
    }

    /// The directories created stay: they hold the outputs.
    fn keep_created(&mut self) {
        if let Ok(mut created) = CREATED.lock() {
            created.retain(|d| !self.created.contains(d));
        }
        self.created.clear();
    }
}

impl Drop for Outputs {
    /// Not committed: the directories created for the outputs go again (when empty).
    fn drop(&mut self) {
        self.staged.clear();
        for d in self.created.iter().rev() {
            let _ = fs::remove_dir(d);
        }
        self.keep_created();
    }
}

/// A staged file for `target`: unnamed in its directory where the file system has them, else
/// named `.NAME.XXXXXX.tmp` beside it.
fn staged_body(target: &Path) -> io::Result<Body> {
    let dir = dir_of(target);
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{CWD, Mode, OFlags, openat};
        let flags = OFlags::TMPFILE | OFlags::WRONLY | OFlags::CLOEXEC;
        match openat(CWD, &dir, flags, Mode::from_raw_mode(0o600)) {
            Ok(fd) => return Ok(Body::Unnamed(fs::File::from(fd))),
            // No unnamed files here (an old kernel, a file system without them): named.
            Err(e)
                if ![
                    rustix::io::Errno::OPNOTSUPP,
                    rustix::io::Errno::ISDIR,
                    rustix::io::Errno::INVAL,
                ]
                .contains(&e) =>
            {
                return Err(e.into());
            }
            Err(_) => {}
        }
    }
    let temp =
        tempfile::Builder::new().prefix(&hidden_prefix(target)).suffix(".tmp").tempfile_in(&dir)?;
    if let Ok(mut named) = NAMED.lock() {
        named.push(temp.path().to_path_buf());
    }
    Ok(Body::Named(Registered(Some(temp))))
}

/// Gives `staged` the permissions the file it replaces has (or `fs::write`'s for a new one),
/// refusing to replace a file of another owner (the copy would be ours).
fn keep_owner_and_mode(target: &Path, staged: &fs::File) -> std::result::Result<(), String> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{MetadataExt as _, PermissionsExt as _};
        let mode = match fs::metadata(target) {
            Ok(m) => {
                let ours = staged.metadata().map_err(|e| e.to_string())?.uid();
                if m.uid() != ours {
                    return Err(format!(
                        "belongs to another user (uid {}): its replacement would be ours; write elsewhere",
                        m.uid()
                    ));
                }
                m.permissions().mode() & 0o7777
            }
            Err(_) => 0o666 & !umask(),
        };
        staged.set_permissions(fs::Permissions::from_mode(mode)).map_err(|e| e.to_string())?;
    }
    #[cfg(not(unix))]
    let _ = (target, staged);
    Ok(())
}

/// The process's file-creation mask, read from `/proc` (Linux) and else assumed `022`: what
/// `fs::write` would leave off a new file's `0666`.
#[cfg(unix)]
fn umask() -> u32 {
    fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Umask:"))
                .and_then(|v| u32::from_str_radix(v.trim(), 8).ok())
        })
        .unwrap_or(0o022)
}

/// Links the unnamed `file` in as `target`: straight to its name when there is no file of
/// that name yet (so that no other name ever exists), else to a hidden name beside it, then
/// renamed over it. A SIGKILL between that link and the rename can leave the hidden name:
/// [`remove_stale_temporaries`] clears it on the next run to the same target.
fn link_into_place(file: &fs::File, target: &Path) -> io::Result<()> {
    if fs::symlink_metadata(target).is_err_and(|e| e.kind() == io::ErrorKind::NotFound) {
        match link_unnamed(file, target) {
            // Created meanwhile by someone else: replaced by the rename, as an existing one is.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            linked => return linked,
        }
    }
    remove_stale_temporaries(target, file);
    let temp = tempfile::Builder::new()
        .prefix(&hidden_prefix(target))
        .suffix(".tmp")
        .make_in(dir_of(target), |path| link_unnamed(file, path))?;
    temp.persist(target).map(|_| ()).map_err(|e| e.error)
}

/// The start of the hidden names staged beside `target`: `.NAME.`.
fn hidden_prefix(target: &Path) -> String {
    let name = target.file_name().map_or_else(|| "output".into(), |n| n.to_string_lossy());
    format!(".{name}.")
}

/// Removes what a run killed between [`link_into_place`]'s link and rename left beside
/// `target`: regular files of the owner of `ours` (the staged file) with one link, named as it names them (`.NAME.` and six
/// characters, `.tmp`). Where unnamed files work, such a name lives for the microseconds of
/// one rename, so a file of that pattern is a leftover (or another run's, whose rename then
/// fails with an error and replaces nothing).
#[cfg(unix)]
fn remove_stale_temporaries(target: &Path, ours: &fs::File) {
    use std::os::unix::fs::MetadataExt as _;
    let prefix = hidden_prefix(target);
    let (Ok(entries), Ok(me)) = (fs::read_dir(dir_of(target)), ours.metadata().map(|m| m.uid()))
    else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let patterned = name
            .strip_prefix(prefix.as_str())
            .and_then(|rest| rest.strip_suffix(".tmp"))
            .is_some_and(|random| {
                random.len() == 6 && random.bytes().all(|b| b.is_ascii_alphanumeric())
            });
        let lone_file = entry
            .metadata()
            .is_ok_and(|m| m.file_type().is_file() && m.uid() == me && m.nlink() == 1);
        if patterned && lone_file {
            let _ = fs::remove_file(entry.path());
        }
    }
}

#[cfg(not(unix))]
fn remove_stale_temporaries(_: &Path, _: &fs::File) {}

/// Gives the unnamed `file` the name `path`: through `/proc/self/fd`, or the descriptor
/// itself where `/proc` is not mounted.
#[cfg(target_os = "linux")]
fn link_unnamed(file: &fs::File, path: &Path) -> io::Result<()> {
    use rustix::fs::{AtFlags, CWD, linkat};
    use std::os::fd::AsRawFd as _;
    let by_proc = format!("/proc/self/fd/{}", file.as_raw_fd());
    linkat(CWD, by_proc.as_str(), CWD, path, AtFlags::SYMLINK_FOLLOW)
        .or_else(|_| linkat(file, "", CWD, path, AtFlags::EMPTY_PATH))
        .map_err(io::Error::from)
}

#[cfg(not(target_os = "linux"))]
fn link_unnamed(_: &fs::File, _: &Path) -> io::Result<()> {
    Err(io::Error::other("no unnamed files on this system"))
}

/// Copies a spooled body to a target written in place: standard output, or the file opened
/// for writing as it is (a device, a FIFO), neither created nor truncated.
fn write_in_place(target: &Target, body: &mut fs::File) -> Result<()> {
    let rewound = body.seek(io::SeekFrom::Start(0));
    match target {
        Target::Stdout => {
            let mut out = io::stdout().lock();
            stdout_result(rewound.and_then(|_| io::copy(body, &mut out)).and_then(|_| out.flush()))
        }
        Target::InPlace(path) | Target::Replaced(path) => {
            let fail = write_error(path);
            rewound.map_err(fail)?;
            let mut out = fs::OpenOptions::new().write(true).open(path).map_err(fail)?;
            io::copy(body, &mut out).and_then(|_| out.flush()).map_err(fail)
        }
    }
}

/// Writes one file atomically (see [`Outputs`]).
pub(crate) fn write_file(path: &Path, text: &str) -> Result<()> {
    write_file_with(path, |file| file.write_all(text.as_bytes()).map_err(write_error(path)))
}

/// Writes one file atomically (see [`Outputs`]) as `write` streams it.
pub(crate) fn write_file_with<T>(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<T>,
) -> Result<T> {
    let mut outputs = Outputs::default();
    let written = outputs.stage_with(path, write)?;
    outputs.commit()?;
    Ok(written)
}

/// What a file is, for telling whether two names name one file: the file itself (device
/// and inode), or, for a name with no file yet, its directory and the name.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Identity {
    File(u64, u64),
    New(u64, u64, std::ffi::OsString),
    Stdout,
}

/// The identity of the file `path` names (`-`: standard output for an output, standard input
/// for an input); `None` for a character device (`/dev/null` may take two outputs) or what
/// cannot be looked at.
#[cfg(unix)]
fn identity(path: &Path, output: bool) -> Option<Identity> {
    use std::os::unix::fs::{FileTypeExt as _, MetadataExt as _};
    let m = if path.as_os_str() == "-" {
        let stream = if output { "/dev/stdout" } else { "/dev/stdin" };
        match fs::metadata(stream) {
            Ok(m) if !m.file_type().is_char_device() => m,
            // A terminal, or no /dev: two outputs to `-` are still one stream.
            _ if output => return Some(Identity::Stdout),
            _ => return None,
        }
    } else {
        match fs::metadata(path) {
            Ok(m) => m,
            Err(_) => return new_identity(&resolve_links(path).ok()?),
        }
    };
    if m.file_type().is_char_device() {
        return None;
    }
    Some(Identity::File(m.dev(), m.ino()))
}

/// The identity of a name with no file yet: its nearest directory that exists, and the rest
/// of the name from there (`lc/trimule.ini` before `lc` is made).
#[cfg(unix)]
fn new_identity(file: &Path) -> Option<Identity> {
    use std::os::unix::fs::MetadataExt as _;
    let mut rest = vec![file.file_name()?.to_owned()];
    let mut dir = dir_of(file);
    loop {
        if let Ok(d) = fs::metadata(&dir) {
            let rest: PathBuf = rest.iter().rev().collect();
            return Some(Identity::New(d.dev(), d.ino(), rest.into_os_string()));
        }
        rest.push(dir.file_name()?.to_owned());
        dir = dir_of(&dir);
    }
}

#[cfg(not(unix))]
fn identity(path: &Path, _output: bool) -> Option<Identity> {
    Some(Identity::New(0, 0, fs::canonicalize(path).unwrap_or_else(|_| path.into()).into()))
}

/// Whether `path` names standard output: `-`, or the file or pipe standard output is
/// (`/dev/stdout`): a summary then goes to standard error.
pub(crate) fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
        || identity(path, true).is_some_and(|id| identity(Path::new("-"), true) == Some(id))
}

/// A file named on the command line, with what names it ("the input", "--program").
pub(crate) type Named<'a> = (&'a str, &'a Path);

/// Refuses, before any work, an output that names an input (the CAM file would become a joint
/// program, the robot configuration a table) or the same file as another output (one would be
/// lost), compared by identity, not by name: a hard link, a symbolic link, `./x` and `x` are
/// all the file they name. `rewrites` names the input an output may be, where the command's
/// purpose is to rewrite it (`fix X -o X`).
pub(crate) fn refuse_clashes(
    inputs: &[Named<'_>],
    outputs: &[Named<'_>],
    rewrites: Option<&Path>,
) -> Result<()> {
    let rewritten = rewrites.and_then(|p| identity(p, false));
    let inputs: Vec<(Named<'_>, Identity)> =
        inputs.iter().filter_map(|&n| Some((n, identity(n.1, false)?))).collect();
    let mut seen: Vec<(Named<'_>, Identity)> = Vec::new();
    for &(what, path) in outputs {
        let Some(id) = identity(path, true) else { continue };
        if let Some(((input, name), _)) = inputs.iter().find(|(_, i)| *i == id)
            && rewritten.as_ref() != Some(&id)
        {
            return Err(miette!(
                "{what} {} names {input} {}: it would be overwritten; write elsewhere",
                path.display(),
                name.display()
            ));
        }
        if let Some(((other, name), _)) = seen.iter().find(|(_, i)| *i == id) {
            return Err(miette!(
                "{other} {} and {what} {} name one file: one would replace the other; give each its own",
                name.display(),
                path.display()
            ));
        }
        seen.push(((what, path), id));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names in `dir`, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        names
    }

    /// A staged file has no name until the commit links it into place: a run killed before
    /// leaves nothing beside its target (a named `.NAME.*.tmp` was left by a kill -9).
    #[test]
    fn staged_files_have_no_name_until_the_commit() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        fs::write(&target, "old\n").unwrap();
        let mut outputs = Outputs::default();
        outputs.stage(&target, b"new\n").unwrap();
        outputs.stage(&dir.path().join("other.csv"), b"other\n").unwrap();
        assert_eq!(names(dir.path()), ["out.csv"], "nothing named while staged");
        assert_eq!(fs::read_to_string(&target).unwrap(), "old\n");
        outputs.commit().unwrap();
        assert_eq!(names(dir.path()), ["other.csv", "out.csv"]);
        assert_eq!(fs::read_to_string(&target).unwrap(), "new\n");
    }

    /// What a SIGKILL between the link and the rename leaves (`.NAME.XXXXXX.tmp`) is removed
    /// by the next run to that target; names outside the pattern, and files with other links,
    /// are not ours to remove.
    #[test]
    fn a_leftover_of_a_killed_commit_is_removed_by_the_next_one() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        fs::write(&target, "old\n").unwrap();
        let keep = ["out.csv", ".out.csv.notes", ".out.csv.abc.tmp", ".other.Ab12Cd.tmp"];
        for name in &keep[1..] {
            fs::write(dir.path().join(name), "keep\n").unwrap();
        }
        fs::write(dir.path().join(".out.csv.Xy7Q2z.tmp"), "left by a kill\n").unwrap();
        fs::write(dir.path().join("linked"), "kept\n").unwrap();
        fs::hard_link(dir.path().join("linked"), dir.path().join(".out.csv.Lk9Lk9.tmp")).unwrap();
        let mut outputs = Outputs::default();
        outputs.stage(&target, b"new\n").unwrap();
        outputs.commit().unwrap();
        let mut expected: Vec<&str> = keep.to_vec();
        expected.extend([".out.csv.Lk9Lk9.tmp", "linked"]);
        expected.sort_unstable();
        assert_eq!(names(dir.path()), expected);
        assert_eq!(fs::read_to_string(&target).unwrap(), "new\n");
    }

    /// Directories made for outputs that were never committed are removed again, and those
    /// of committed outputs stay.
    #[test]
    fn directories_of_outputs_not_written_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let deep = dir.path().join("a/b/c");
        let mut outputs = Outputs::default();
        outputs.create_dir_all(&deep).unwrap();
        assert!(deep.is_dir());
        let failed: Result<()> = outputs.stage_with(&deep.join("x.ini"), |_| Err(miette!("full")));
        assert!(failed.is_err());
        drop(outputs);
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
        let mut outputs = Outputs::default();
        outputs.create_dir_all(&deep).unwrap();
        outputs.stage(&deep.join("x.ini"), b"[EMC]\n").unwrap();
        outputs.commit().unwrap();
        assert_eq!(fs::read_to_string(deep.join("x.ini")).unwrap(), "[EMC]\n");
    }

    /// Two names of one file, a file and its hard link, or two spellings of a new name, are
    /// one file; a character device takes any number of outputs.
    #[test]
    fn clashes_are_found_by_identity() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.cls"), dir.path().join("b.cls"));
        fs::write(&a, "x").unwrap();
        fs::hard_link(&a, &b).unwrap();
        let e = refuse_clashes(&[("the input", &a)], &[("-o", &b)], None).unwrap_err();
        assert!(e.to_string().contains("-o "), "{e}");
        assert!(refuse_clashes(&[("the input", &a)], &[("-o", &b)], Some(&a)).is_ok());
        let new = dir.path().join("new.nc");
        let again = dir.path().join(".").join("new.nc");
        assert!(
            refuse_clashes(&[], &[("--program", &new), ("--trajectory", &again)], None).is_err()
        );
        let null = Path::new("/dev/null");
        assert!(refuse_clashes(&[], &[("--program", null), ("--trajectory", null)], None).is_ok());
    }
}
