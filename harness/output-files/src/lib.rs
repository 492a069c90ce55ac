//! The files a command writes.
//!
//! Before any work, every output is checked against every file the command reads, and against
//! the other outputs, by identity (device and inode, through links, hard links included), not by
//! the text of the path: an output that is an input is refused, naming both. Every output is
//! then written whole: into a temporary file in the target's directory, renamed over the target
//! once complete, so that an interrupted or failed write leaves the old file or a whole new one,
//! never half of one. A temporary file that a signal interrupts is removed by [`remove_all`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use std::io::Write;
use std::os::unix::fs::MetadataExt;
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
/// output, none is a directory, and each one's directory exists or is created.
pub fn check(outputs: &[(&str, &Path)], inputs: &[PathBuf]) -> Result<(), Error> {
    for (i, (option, path)) in outputs.iter().enumerate() {
        let not_a_file = |why| Error::NotAFile { option: option.to_string(), path: path.to_path_buf(), why };
        if path.file_name().is_none() || path.is_dir() {
            return Err(not_a_file("is a directory, not a file"));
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

/// An output being written: a temporary file beside its target, which [`Output::commit`] renames
/// into place, and which is removed if it is dropped uncommitted.
pub struct Output {
    /// `None` once committed.
    file: Option<std::io::BufWriter<tempfile::NamedTempFile>>,
    target: PathBuf,
}

impl Output {
    /// Starts writing `target`.
    pub fn create(target: &Path) -> Result<Output, Error> {
        let dir = parent(target);
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let file = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempfile_in(dir)
            .map_err(io(target))?;
        LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(file.path().to_path_buf());
        Ok(Output { file: Some(std::io::BufWriter::new(file)), target: target.to_path_buf() })
    }

    /// The file it will become.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes and renames the file into place.
    pub fn commit(mut self) -> Result<(), Error> {
        let target = self.target.clone();
        let Some(file) = self.file.take() else { return Ok(()) };
        let temporary = file.get_ref().path().to_path_buf();
        LIVE.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| *p != temporary);
        let file = file.into_inner().map_err(|e| Error::Io { path: target.clone(), io: e.into_error() })?;
        file.as_file().sync_all().map_err(io(&target))?;
        file.persist(&target).map_err(|e| Error::Io { path: target.clone(), io: e.error })?;
        Ok(())
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.as_mut().map_or(Ok(0), |f| f.write(buf))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.as_mut().map_or(Ok(()), |f| f.flush())
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Some(file) = &self.file {
            let temporary = file.get_ref().path();
            LIVE.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| p != temporary);
        }
    }
}

/// Writes `bytes` to `target` whole.
pub fn write(target: &Path, bytes: impl AsRef<[u8]>) -> Result<(), Error> {
    let mut out = Output::create(target)?;
    out.write_all(bytes.as_ref()).map_err(io(target))?;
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
