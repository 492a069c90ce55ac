//! The files a command writes.
//!
//! Before any work, every output is checked against every file the command reads, and against
//! the other outputs, by identity (device and inode, through links, hard links included), not by
//! the text of the path: an output that is an input is refused, naming both. Every output is
//! then written whole: into a temporary file in the target's directory, renamed over the target
//! once complete, so that an interrupted or failed write leaves the old file or a whole new one,
//! never half of one. A temporary file that a signal interrupts is removed by [`remove_all`].
//!
//! A new file gets the mode `open(2)` gives one (0666 less the umask), a replaced file keeps
//! its mode, and a symbolic link is kept, the file it points to replaced. A FIFO, a character
//! device or one of the process's own descriptors (`/dev/stdout`) is written to as it is,
//! never replaced; what can be neither (a socket, a block device) is refused by name.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use std::io::Write;
use std::os::unix::fs::{FileTypeExt, MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why an output was refused or could not be written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The output is one of the files the command reads.
    #[error("{option} {} is a file this command reads ({}); give another path", .output.display(), .input.display())]
    IsInput {
        /// The option that names the output.
        option: String,
        /// The output.
        output: PathBuf,
        /// The input it is.
        input: PathBuf,
    },
    /// Two outputs are one file.
    #[error("{first} and {second} name the same file {}; give each its own", .path.display())]
    Twice {
        /// The option of the first.
        first: String,
        /// The option of the second.
        second: String,
        /// The file.
        path: PathBuf,
    },
    /// The output is a directory, or its directory is not one.
    #[error("{option} {}: {why}", .path.display())]
    NotAFile {
        /// The option that names it.
        option: String,
        /// The path.
        path: PathBuf,
        /// What is wrong.
        why: &'static str,
    },
    /// The output is something that can be neither replaced nor written to (a socket).
    #[error("cannot write {}: it {why}", .path.display())]
    Special {
        /// The path.
        path: PathBuf,
        /// What it is.
        why: &'static str,
    },
    /// An I/O error, with the path it concerns.
    #[error("cannot write {}: {io}", .path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The error (part of the message, so not also a `source`).
        io: std::io::Error,
    },
}

/// A file that could not be read or written: what was being done, with its path, and why.
#[derive(Debug, thiserror::Error)]
#[error("{context}: {io}")]
pub struct IoFailure {
    /// What was being done, with the path ("cannot read x.ssp").
    pub context: String,
    /// The operating system's error (part of the message, so not also a `source`).
    pub io: std::io::Error,
}

impl IoFailure {
    /// The same failure, its context prefixed by where it happened.
    pub fn within(self, prefix: impl std::fmt::Display) -> IoFailure {
        IoFailure { context: format!("{prefix}: {}", self.context), io: self.io }
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |io| Error::Io { path: path.to_path_buf(), io }
}

/// Device and inode of an existing file, through symbolic links.
fn identity(path: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

/// The directory a file is (or would be) in.
fn parent(path: &Path) -> &Path {
    path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Where a file would be once written: its directory resolved, and its name.
fn resolved(path: &Path) -> Option<PathBuf> {
    Some(parent(path).canonicalize().ok()?.join(path.file_name()?))
}

/// Whether two paths are one file: by identity where both exist, by where they would be where
/// one does not.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (identity(a), identity(b)) {
        (Some(x), Some(y)) => x == y,
        (None, None) => resolved(a).is_some_and(|p| Some(p) == resolved(b)),
        // One exists and the other not: different files, unless they resolve to one path (an
        // output whose directory is reached through a link to the input's).
        _ => false,
    }
}

/// Checks every output (its option and path) before any work: none is an input, none is another
/// output, none is a directory or anything else that can be neither written whole nor streamed
/// to, and each one's directory exists or is created.
pub fn check(outputs: &[(&str, &Path)], inputs: &[PathBuf]) -> Result<(), Error> {
    for (i, (option, path)) in outputs.iter().enumerate() {
        let not_a_file = |why| Error::NotAFile { option: option.to_string(), path: path.to_path_buf(), why };
        if path.file_name().is_none() {
            return Err(not_a_file("is a directory, not a file"));
        }
        if let Kind::Refused(why) = kind(path) {
            return Err(not_a_file(why));
        }
        if let Some(input) = inputs.iter().find(|input| same_file(path, input)) {
            return Err(Error::IsInput {
                option: option.to_string(),
                output: path.to_path_buf(),
                input: input.clone(),
            });
        }
        if let Some((other, _)) = outputs[..i].iter().find(|(_, p)| same_file(path, p)) {
            return Err(Error::Twice {
                first: other.to_string(),
                second: option.to_string(),
                path: path.to_path_buf(),
            });
        }
        let dir = parent(path);
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        if !dir.is_dir() {
            return Err(not_a_file("its directory is not a directory"));
        }
    }
    Ok(())
}

/// Checks a directory a command writes into before any work: it is one, or is created.
pub fn check_dir(option: &str, path: &Path) -> Result<(), Error> {
    if std::fs::metadata(path).is_ok_and(|m| !m.is_dir()) {
        return Err(Error::NotAFile {
            option: option.to_string(),
            path: path.to_path_buf(),
            why: "is a file; give a directory",
        });
    }
    std::fs::create_dir_all(path).map_err(io(path))
}

/// Temporary files being written in this process, so that a signal handler can remove them.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary output file still being written; for a SIGINT or SIGTERM handler
/// that then ends the process.
pub fn remove_all() {
    for path in std::mem::take(&mut *LIVE.lock().unwrap_or_else(|e| e.into_inner())) {
        let _ = std::fs::remove_file(path);
    }
}

/// What a path names as an output, which decides how it is written.
enum Kind {
    /// A file to write whole: the path with its symbolic links followed, so that a link is kept
    /// and the file it points to replaced.
    Whole(PathBuf),
    /// A FIFO, a character device or an open file of this process (`/proc/self/fd/N`): written
    /// to as it is, since replacing it would not be writing to it.
    Stream,
    /// This process's standard output or error (`/dev/stdout`, `/dev/fd/2`): written through
    /// the process's own handle, so that the trace and what the command prints share one
    /// offset and one order (a second open of a redirected file would write over the other).
    Own(Standard),
    /// Something that can be neither replaced nor written to.
    Refused(&'static str),
}

/// Standard output or standard error.
#[derive(Clone, Copy)]
enum Standard {
    Output,
    Error,
}

/// How `path` is written: the one decision every output goes through.
fn kind(path: &Path) -> Kind {
    let real = match followed(path) {
        Followed::Path(real) => real,
        Followed::Descriptor(link) => {
            let own = [Path::new("/dev/fd"), Path::new("/proc/self/fd"), Path::new("/proc/thread-self/fd")]
                .contains(&parent(&link))
                || parent(&link) == Path::new(&format!("/proc/{}/fd", std::process::id()));
            return match link.file_name().and_then(|n| n.to_str()) {
                Some("1") if own => Kind::Own(Standard::Output),
                Some("2") if own => Kind::Own(Standard::Error),
                _ => Kind::Stream,
            };
        }
    };
    match std::fs::metadata(&real).map(|m| m.file_type()) {
        Err(_) => Kind::Whole(real),
        Ok(t) if t.is_file() => Kind::Whole(real),
        Ok(t) if t.is_fifo() || t.is_char_device() => Kind::Stream,
        Ok(t) if t.is_dir() => Kind::Refused("is a directory, not a file"),
        Ok(t) if t.is_block_device() => Kind::Refused("is a block device; give a file, a FIFO or a character device"),
        Ok(t) if t.is_socket() => Kind::Refused("is a socket; give a file, a FIFO or a character device"),
        Ok(_) => Kind::Refused("is not a file, a FIFO or a character device"),
    }
}

/// Where a path's symbolic links lead.
enum Followed {
    /// To this path (a dangling link: the file it would create).
    Path(PathBuf),
    /// To this link to a process's descriptor, whose target is an open file rather than a path
    /// (a pipe, or a file a shell opened).
    Descriptor(PathBuf),
}

fn followed(path: &Path) -> Followed {
    let mut path = path.to_path_buf();
    // As many links as the kernel follows before it gives up (ELOOP).
    for _ in 0..40 {
        let Ok(to) = std::fs::read_link(&path) else { break };
        let dir = parent(&path);
        if dir == Path::new("/dev/fd") || (dir.starts_with("/proc") && dir.file_name() == Some("fd".as_ref())) {
            return Followed::Descriptor(path);
        }
        path = if to.is_absolute() { to } else { dir.join(to) };
    }
    Followed::Path(path)
}

/// Where an output's bytes go.
enum Sink {
    /// A temporary file beside `target`, renamed over it on commit.
    Whole { file: std::io::BufWriter<std::fs::File>, temporary: PathBuf, target: PathBuf },
    /// The special file itself.
    Stream(std::io::BufWriter<Stream>),
}

/// A special file, opened, or the process's own standard output or error.
enum Stream {
    File(std::fs::File),
    Output(std::io::Stdout),
    Error(std::io::Stderr),
}

impl Write for Stream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Stream::File(f) => f.write(buf),
            Stream::Output(f) => f.write(buf),
            Stream::Error(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Stream::File(f) => f.flush(),
            Stream::Output(f) => f.flush(),
            Stream::Error(f) => f.flush(),
        }
    }
}

/// Creates a temporary file beside `target`, as `open(2)` with mode 0666 creates a file: the
/// user's umask applies (a private 0600, as temporary files usually are, would outlive the
/// rename and make every output unreadable to the group).
fn temporary_beside(target: &Path) -> std::io::Result<(std::fs::File, PathBuf)> {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNT: AtomicU64 = AtomicU64::new(0);
    let dir = parent(target);
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
    loop {
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let path = dir.join(format!(".{name}.{}.{n}.{nanos:x}.partial", std::process::id()));
        match std::fs::OpenOptions::new().write(true).create_new(true).mode(0o666).open(&path) {
            Ok(file) => return Ok((file, path)),
            // Another process's, or an earlier run's left by a crash: take the next name.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1 << 20 => continue,
            Err(e) => return Err(e),
        }
    }
}

/// An output being written: a temporary file beside its target, which [`Output::commit`] renames
/// into place, and which is removed if it is dropped uncommitted; or, for a FIFO or a device,
/// the file itself, written to as the output is.
pub struct Output {
    /// `None` once committed.
    sink: Option<Sink>,
    target: PathBuf,
}

impl Output {
    /// Starts writing `target`: into a temporary file beside the file it is or will be, or,
    /// where it is a FIFO, a character device or a descriptor, into it directly.
    pub fn create(target: &Path) -> Result<Output, Error> {
        let sink = match kind(target) {
            Kind::Refused(why) => {
                return Err(Error::Special { path: target.to_path_buf(), why });
            }
            // Appending, so that a descriptor that is a file a shell opened with `>>` keeps what
            // it holds; a FIFO or a device ignores it. Opening a FIFO waits for its reader, as
            // any writer into a pipe does.
            Kind::Stream => Sink::Stream(std::io::BufWriter::new(Stream::File(
                std::fs::OpenOptions::new().append(true).open(target).map_err(io(target))?,
            ))),
            Kind::Own(Standard::Output) => Sink::Stream(std::io::BufWriter::new(Stream::Output(std::io::stdout()))),
            Kind::Own(Standard::Error) => Sink::Stream(std::io::BufWriter::new(Stream::Error(std::io::stderr()))),
            Kind::Whole(real) => {
                let (file, temporary) = temporary_beside(&real).map_err(io(target))?;
                LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(temporary.clone());
                Sink::Whole { file: std::io::BufWriter::new(file), temporary, target: real }
            }
        };
        Ok(Output { sink: Some(sink), target: target.to_path_buf() })
    }

    /// The file it will become.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes and renames the file into place (a FIFO or a device: flushes).
    pub fn commit(mut self) -> Result<(), Error> {
        let target = self.target.clone();
        let failed = |io| Error::Io { path: target.clone(), io };
        match self.sink.take() {
            None => Ok(()),
            Some(Sink::Stream(file)) => file.into_inner().map(drop).map_err(|e| failed(e.into_error())),
            Some(Sink::Whole { file, temporary, target: real }) => {
                let placed = file.into_inner().map_err(|e| e.into_error()).and_then(|file| {
                    file.sync_all()?;
                    // The replaced file's mode, as an editor saving it would keep it; without
                    // the set-id and sticky bits, which a file written afresh should not inherit.
                    if let Some(old) = std::fs::metadata(&real).ok().filter(|m| m.is_file()) {
                        file.set_permissions(std::fs::Permissions::from_mode(old.permissions().mode() & 0o777))?;
                    }
                    std::fs::rename(&temporary, &real)
                });
                // Only now: a signal before the rename still removes the temporary file.
                LIVE.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| *p != temporary);
                placed.map_err(|e| {
                    let _ = std::fs::remove_file(&temporary);
                    failed(e)
                })
            }
        }
    }

    fn file(&mut self) -> Option<&mut dyn Write> {
        match &mut self.sink {
            None => None,
            Some(Sink::Whole { file, .. }) => Some(file),
            Some(Sink::Stream(file)) => Some(file),
        }
    }
}

/// A write error with the output's path in it: a trace's writer reports it as it gets it.
fn naming(path: &Path) -> impl FnOnce(std::io::Error) -> std::io::Error + '_ {
    move |e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let written = self.file().map_or(Ok(0), |f| f.write(buf));
        written.map_err(naming(&self.target))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let flushed = self.file().map_or(Ok(()), |f| f.flush());
        flushed.map_err(naming(&self.target))
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Some(Sink::Whole { temporary, .. }) = &self.sink {
            LIVE.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| p != temporary);
            let _ = std::fs::remove_file(temporary);
        }
    }
}

/// Writes `bytes` to `target` whole.
pub fn write(target: &Path, bytes: impl AsRef<[u8]>) -> Result<(), Error> {
    let mut out = Output::create(target)?;
    // Past the writer's own naming of the path, which the error names already.
    out.file().map_or(Ok(()), |f| f.write_all(bytes.as_ref())).map_err(io(target))?;
    out.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_that_is_an_input_is_refused_through_hard_and_symbolic_links() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("copy.ssp");
        std::fs::write(&input, "x").unwrap();
        std::fs::hard_link(&input, dir.path().join("hard.ssp")).unwrap();
        std::os::unix::fs::symlink(&input, dir.path().join("soft.ssp")).unwrap();
        for name in ["hard.ssp", "soft.ssp", "copy.ssp", "./copy.ssp"] {
            let out = dir.path().join(name);
            let e = check(&[("--trace", &out)], std::slice::from_ref(&input)).unwrap_err().to_string();
            assert!(e.contains("is a file this command reads"), "{name}: {e}");
        }
        check(&[("--trace", &dir.path().join("new.csv"))], std::slice::from_ref(&input)).unwrap();
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "x");
    }

    #[test]
    fn two_outputs_on_one_file_and_a_directory_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.out");
        let e = check(&[("--trace", &a), ("--plot", &a)], &[]).unwrap_err();
        assert!(e.to_string().starts_with("--trace and --plot name the same file"), "{e}");
        let e = check(&[("--out", dir.path())], &[]).unwrap_err();
        assert!(e.to_string().contains("is a directory"), "{e}");
    }

    #[test]
    fn a_write_is_whole_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("t.csv");
        std::fs::write(&target, "old").unwrap();
        let mut out = Output::create(&target).unwrap();
        out.write_all(b"half").unwrap();
        drop(out);
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        write(&target, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["t.csv"]);
    }
}
