//! Unpacking `.fmu` and `.ssp` archives into a private temporary directory, refusing anything
//! that could escape it or exhaust the disk.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use tempfile::TempDir;

/// Bounds on what an archive may unpack to.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// The most entries.
    pub entries: usize,
    /// The largest entry, unpacked [bytes].
    pub entry_bytes: u64,
    /// All entries together, unpacked [bytes].
    pub total_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { entries: 10_000, entry_bytes: 512 << 20, total_bytes: 2 << 30 }
    }
}

/// The unpack directories alive in this process, so that a signal handler can remove them.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// An unpacked archive: a private temporary directory, removed when this is dropped, or by
/// [`remove_all`] when the process is told to stop.
#[derive(Debug)]
pub struct Unpacked {
    dir: TempDir,
}

impl Unpacked {
    /// The directory the archive was unpacked into.
    pub fn path(&self) -> &Path {
        self.dir.path()
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        live.retain(|p| p != self.dir.path());
    }
}

/// Removes every unpack directory still alive; for a SIGINT or SIGTERM handler that then ends
/// the process (a library loaded from such a directory stays mapped until then).
pub fn remove_all() {
    let live = std::mem::take(&mut *LIVE.lock().unwrap_or_else(|e| e.into_inner()));
    for dir in live {
        let _ = std::fs::remove_dir_all(dir);
    }
}

/// Why an archive is refused or could not be unpacked; the caller says whose archive it is.
#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    /// The archive breaks a rule: its entries, their paths or their sizes.
    #[error("{0}")]
    Refused(String),
    /// The archive is no readable zip file.
    #[error("{} is not a zip archive: {zip}", .path.display())]
    Zip {
        /// The archive.
        path: PathBuf,
        /// What the zip reader found.
        zip: zip::result::ZipError,
    },
    /// Reading the archive or writing an entry failed.
    #[error("{context}: {io}")]
    Io {
        /// What was being read or written, with its path.
        context: String,
        /// The operating system's error.
        io: std::io::Error,
    },
}

macro_rules! refuse {
    ($($arg:tt)*) => { return Err(ArchiveError::Refused(format!($($arg)*))) };
}

/// The most bytes of an entry's name a message quotes.
const MAX_NAME_BYTES: usize = 256;

/// An entry's name (or a path made of one) as a message quotes it: cut, control characters
/// escaped. The name is the archive's, which anyone may have written.
fn quoted(name: &str) -> String {
    crate::shown(&crate::cut(name, MAX_NAME_BYTES)).into_owned()
}

fn io_error(context: impl std::fmt::Display) -> impl FnOnce(std::io::Error) -> ArchiveError {
    move |io| ArchiveError::Io { context: context.to_string(), io }
}

/// An entry's path as the unpacking resolves it: `.` and empty parts dropped, `a/..` taken
/// away, so that `./SystemStructure.ssd` and `a/../SystemStructure.ssd` are the one file
/// `SystemStructure.ssd`. A `..` beyond the top stays (such an entry is refused anyway).
fn normalised(name: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    for part in name.split('/') {
        match part {
            "" | "." => {}
            ".." if parts.last().is_some_and(|p| *p != "..") => {
                parts.pop();
            }
            part => parts.push(part),
        }
    }
    parts.join("/")
}

/// The names the archive's central directory stores, in its order and duplicates included, at
/// most `most` of them (`None` beyond): the zip reader keeps one entry per name, the last, so a
/// name stored twice is seen only here.
fn stored_names(file: &std::fs::File, start: u64, most: usize) -> std::io::Result<Option<Vec<String>>> {
    use std::io::{Seek, SeekFrom};
    const CENTRAL_HEADER: [u8; 4] = [0x50, 0x4b, 0x01, 0x02];
    let mut reader = std::io::BufReader::new(file);
    reader.seek(SeekFrom::Start(start))?;
    let mut names = Vec::new();
    let mut fixed = [0u8; 46];
    // The central directory ends where its headers do (at the end of central directory record).
    while reader.read_exact(&mut fixed).is_ok() && fixed[..4] == CENTRAL_HEADER {
        if names.len() == most {
            return Ok(None);
        }
        let field = |at: usize| u16::from_le_bytes([fixed[at], fixed[at + 1]]);
        let mut name = vec![0u8; field(28).into()];
        reader.read_exact(&mut name)?;
        names.push(String::from_utf8_lossy(&name).into_owned());
        reader.seek_relative(i64::from(field(30)) + i64::from(field(32)))?;
    }
    Ok(Some(names))
}

/// Refuses an archive two of whose entries are one file once unpacked: stored twice under one
/// name, or under names that resolve alike (`x` and `./x`). Which of the two a reader takes is
/// its own choice (this one's zip reader took the last, others take the first), so one archive
/// would be two systems, or two FMUs.
fn refuse_duplicates(
    archive: &Path,
    zip: &mut zip::ZipArchive<&std::fs::File>,
    file: &std::fs::File,
    limits: Limits,
) -> Result<(), ArchiveError> {
    let not_zip = |zip| ArchiveError::Zip { path: archive.to_path_buf(), zip };
    let cannot_read = || io_error(format!("cannot read {}", archive.display()));
    let Some(stored) = stored_names(file, zip.central_directory_start(), limits.entries).map_err(cannot_read())? else {
        refuse!("{} holds more than the {} entries allowed", archive.display(), limits.entries);
    };
    let mut seen = std::collections::HashMap::new();
    for name in &stored {
        if let Some(first) = seen.insert(normalised(name), name) {
            let same = first == name;
            let (first, name) = (quoted(first), quoted(name));
            if same {
                refuse!("{}: entry '{name}' is stored twice; a reader may take either", archive.display());
            }
            refuse!("{}: entries '{first}' and '{name}' are one file; a reader may take either", archive.display());
        }
    }
    // The names as the zip reader decoded them, which another decoding of the same bytes could
    // have made equal though the stored bytes differ.
    let mut decoded = std::collections::HashMap::new();
    for i in 0..zip.len() {
        let name = zip.by_index_raw(i).map_err(not_zip)?.name().to_string();
        if let Some(first) = decoded.insert(normalised(&name), name.clone()) {
            let (first, name) = (quoted(&first), quoted(&name));
            refuse!("{}: entries '{first}' and '{name}' are one file; a reader may take either", archive.display());
        }
    }
    if stored.len() != zip.len() {
        refuse!(
            "{}: its directory stores {} entries under {} names; a reader may take any of those sharing one",
            archive.display(),
            stored.len(),
            zip.len()
        );
    }
    Ok(())
}

/// Unpacks `archive` into a new temporary directory.
///
/// Every entry must stay inside the directory (no absolute paths, no `..`), must not be a
/// symbolic link, and must be the only one of its path once `.` and `..` are resolved. Sizes are bounded twice: the sizes the headers declare are checked against
/// `limits` before anything is written, and what an entry actually inflates to is cut off as it
/// streams, at its declared size, so an archive that lies in its headers writes no more than it
/// claimed.
pub fn unpack(archive: &Path, limits: Limits) -> Result<Unpacked, ArchiveError> {
    let file = std::fs::File::open(archive).map_err(io_error(format!("cannot open {}", archive.display())))?;
    let not_zip = |zip| ArchiveError::Zip { path: archive.to_path_buf(), zip };
    let mut zip = zip::ZipArchive::new(&file).map_err(not_zip)?;
    if zip.len() > limits.entries {
        refuse!("{} holds {} entries, more than the {} allowed", archive.display(), zip.len(), limits.entries);
    }
    refuse_duplicates(archive, &mut zip, &file, limits)?;
    let mut declared = 0u64;
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(not_zip)?;
        if entry.size() > limits.entry_bytes {
            refuse!(
                "{}: entry '{}' declares {} bytes, more than the {} allowed",
                archive.display(),
                quoted(entry.name()),
                entry.size(),
                limits.entry_bytes
            );
        }
        declared = declared.saturating_add(entry.size());
    }
    if declared > limits.total_bytes {
        refuse!("{} declares {declared} bytes in all, more than the {} allowed", archive.display(), limits.total_bytes);
    }
    let dir = tempfile::Builder::new()
        .prefix("lisa-acq-")
        .tempdir()
        .map_err(io_error("cannot create a temporary directory"))?;
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(dir.path().to_path_buf());
    let unpacked = Unpacked { dir };
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(not_zip)?;
        let name = quoted(entry.name());
        let Some(relative) = entry.enclosed_name() else {
            refuse!("{}: entry '{name}' would land outside the unpack directory", archive.display());
        };
        if entry.is_symlink() {
            refuse!("{}: entry '{name}' is a symbolic link", archive.display());
        }
        let target = unpacked.path().join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target)
                .map_err(io_error(format!("cannot create {}", quoted(&target.display().to_string()))))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .map_err(io_error(format!("cannot create {}", quoted(&parent.display().to_string()))))?;
        }
        let mut out = std::fs::File::create(&target)
            .map_err(io_error(format!("cannot write {}", quoted(&target.display().to_string()))))?;
        let budget = entry.size();
        let written = std::io::copy(&mut (&mut entry).take(budget + 1), &mut out)
            .map_err(io_error(format!("{}: cannot unpack entry '{name}'", archive.display())))?;
        if written > budget {
            refuse!(
                "{}: entry '{name}' unpacks to more than the {budget} bytes its header declares",
                archive.display()
            );
        }
    }
    Ok(unpacked)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use zip::write::SimpleFileOptions;

    fn archive(entries: &[(&str, &[u8])]) -> tempfile::NamedTempFile {
        let f = tempfile::NamedTempFile::new().unwrap();
        let mut z = zip::ZipWriter::new(f.reopen().unwrap());
        for (name, data) in entries {
            z.start_file(*name, SimpleFileOptions::default()).unwrap();
            z.write_all(data).unwrap();
        }
        z.finish().unwrap();
        f
    }

    #[test]
    fn a_plain_archive_unpacks_and_is_removed_afterwards() {
        let a = archive(&[("modelDescription.xml", b"<x/>"), ("binaries/linux64/M.so", b"elf")]);
        let dir = unpack(a.path(), Limits::default()).unwrap();
        let path = dir.path().to_path_buf();
        assert_eq!(std::fs::read(path.join("binaries/linux64/M.so")).unwrap(), b"elf");
        drop(dir);
        assert!(!path.exists());
    }

    #[test]
    fn escaping_entries_are_refused() {
        for bad in ["../evil.so", "/etc/evil", "a/../../evil"] {
            let a = archive(&[(bad, b"x")]);
            let e = unpack(a.path(), Limits::default()).unwrap_err().to_string();
            assert!(e.contains("outside the unpack directory"), "{bad}: {e}");
        }
    }

    #[test]
    fn symbolic_links_are_refused() {
        let f = tempfile::NamedTempFile::new().unwrap();
        let mut z = zip::ZipWriter::new(f.reopen().unwrap());
        z.add_symlink("link", "/etc/passwd", SimpleFileOptions::default()).unwrap();
        z.finish().unwrap();
        let e = unpack(f.path(), Limits::default()).unwrap_err().to_string();
        assert!(e.contains("symbolic link"), "{e}");
    }

    #[test]
    fn entry_names_are_quoted_cut_and_escaped() {
        let long = format!("\x1b[31m{}", "n".repeat(60_000));
        let a = archive(&[(long.as_str(), &[0u8; 4096])]);
        let e = unpack(a.path(), Limits { entry_bytes: 1000, ..Limits::default() }).unwrap_err().to_string();
        assert!(e.len() < 1000 && !e.contains('\x1b'), "{} bytes: {}", e.len(), &e[..200.min(e.len())]);
        assert!(e.contains("entry '\\x1b[31mnnn") && e.contains("more bytes cut]' declares 4096 bytes"), "{e}");
    }

    #[test]
    fn declared_sizes_are_bounded_before_anything_is_written() {
        let a = archive(&[("big", &[0u8; 4096])]);
        let e = unpack(a.path(), Limits { entry_bytes: 1000, ..Limits::default() }).unwrap_err().to_string();
        assert!(e.contains("entry 'big' declares 4096 bytes, more than the 1000 allowed"), "{e}");
        let two = archive(&[("a", &[0u8; 600]), ("b", &[0u8; 600])]);
        let e = unpack(two.path(), Limits { total_bytes: 1000, ..Limits::default() }).unwrap_err().to_string();
        assert!(e.contains("declares 1200 bytes in all, more than the 1000 allowed"), "{e}");
    }

    /// Rewrites the uncompressed size in an archive's headers, as a zip bomb lies about it.
    fn lying(data: &[u8], real: u32, claimed: u32) -> tempfile::NamedTempFile {
        let mut bytes = std::fs::read(archive(&[("bomb", data)]).path()).unwrap();
        let (from, to) = (real.to_le_bytes(), claimed.to_le_bytes());
        // Local header: size at offset 22; central directory: at offset 24 of its entry.
        for (signature, offset) in [([0x50, 0x4b, 0x03, 0x04], 22), ([0x50, 0x4b, 0x01, 0x02], 24)] {
            let at = bytes.windows(4).position(|w| w == signature).unwrap() + offset;
            assert_eq!(bytes[at..at + 4], from);
            bytes[at..at + 4].copy_from_slice(&to);
        }
        let f = tempfile::NamedTempFile::new().unwrap();
        std::fs::write(f.path(), bytes).unwrap();
        f
    }

    #[test]
    fn an_entry_inflating_beyond_its_declared_size_is_cut_off_while_it_streams() {
        let data = vec![7u8; 1 << 20];
        let bomb = lying(&data, 1 << 20, 1000);
        let e = format!("{:#}", unpack(bomb.path(), Limits::default()).unwrap_err());
        assert!(e.contains("more than the 1000 bytes its header declares"), "{e}");
    }

    /// An archive of `entries` in which every name `from` is renamed `to` (of the same length),
    /// in its local headers and its central directory: a zip writer stores no name twice.
    fn renamed(entries: &[(&str, &[u8])], from: &str, to: &str) -> tempfile::NamedTempFile {
        assert_eq!(from.len(), to.len());
        let mut bytes = std::fs::read(archive(entries).path()).unwrap();
        let mut at = 0;
        while let Some(k) = bytes[at..].windows(from.len()).position(|w| w == from.as_bytes()) {
            bytes[at + k..at + k + from.len()].copy_from_slice(to.as_bytes());
            at += k + from.len();
        }
        let f = tempfile::NamedTempFile::new().unwrap();
        std::fs::write(f.path(), bytes).unwrap();
        f
    }

    #[test]
    fn an_entry_stored_twice_is_refused_naming_it() {
        for (name, other) in [
            ("SystemStructure.ssd", "SystemStructure.ssX"),
            ("resources/Integrator.fmu", "resources/Integrator.fmX"),
            ("modelDescription.xml", "modelDescription.xmX"),
            ("binaries/linux64/M.so", "binaries/linux64/M.sX"),
        ] {
            let a = renamed(&[(name, b"<one/>"), ("other", b"x"), (other, b"<two/>")], other, name);
            let e = unpack(a.path(), Limits::default()).unwrap_err().to_string();
            assert!(e.ends_with(&format!(": entry '{name}' is stored twice; a reader may take either")), "{e}");
        }
    }

    #[test]
    fn entries_whose_paths_resolve_alike_are_refused_naming_both() {
        for (first, second) in [
            ("SystemStructure.ssd", "./SystemStructure.ssd"),
            ("resources/X.fmu", "resources/./X.fmu"),
            ("resources/X.fmu", "resources//X.fmu"),
            ("resources/X.fmu", "resources/a/../X.fmu"),
            ("./modelDescription.xml", "modelDescription.xml"),
            ("binaries/linux64/M.so", "./binaries/./linux64/M.so"),
        ] {
            let a = archive(&[(first, b"<one/>"), (second, b"<two/>")]);
            let e = unpack(a.path(), Limits::default()).unwrap_err().to_string();
            assert!(
                e.ends_with(&format!(": entries '{first}' and '{second}' are one file; a reader may take either")),
                "{e}"
            );
        }
        // Alike only in part: two files.
        let a = archive(&[("resources/X.fmu", b"1"), ("resources/X.fmu2", b"2"), ("X.fmu", b"3")]);
        unpack(a.path(), Limits::default()).unwrap();
    }

    #[test]
    fn not_a_zip_is_named() {
        let f = tempfile::NamedTempFile::new().unwrap();
        std::fs::write(f.path(), b"hello").unwrap();
        assert!(unpack(f.path(), Limits::default()).unwrap_err().to_string().contains("not a zip archive"));
    }
}
