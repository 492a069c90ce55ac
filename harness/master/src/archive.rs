//! Unpacking `.fmu` and `.ssp` archives into a private temporary directory, refusing anything
//! that could escape it or exhaust the disk.

use anyhow::{bail, Context, Result};
use std::io::Read;
use std::path::Path;
use tempfile::TempDir;

/// Bounds on what an archive may unpack to.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub entries: usize,
    pub entry_bytes: u64,
    pub total_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { entries: 10_000, entry_bytes: 512 << 20, total_bytes: 2 << 30 }
    }
}

/// Unpacks `archive` into a new temporary directory, removed when the returned value is dropped.
///
/// Every entry must stay inside the directory (no absolute paths, no `..`), must not be a
/// symbolic link, and the sizes actually written are bounded by `limits` whatever the headers
/// claim.
pub fn unpack(archive: &Path, limits: Limits) -> Result<TempDir> {
    let file = std::fs::File::open(archive).with_context(|| format!("cannot open {}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file).with_context(|| format!("{} is not a zip archive", archive.display()))?;
    if zip.len() > limits.entries {
        bail!("{} holds {} entries, more than the {} allowed", archive.display(), zip.len(), limits.entries);
    }
    let dir = tempfile::Builder::new().prefix("lisa-acq-").tempdir().context("cannot create a temporary directory")?;
    let mut total = 0u64;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i)?;
        let name = entry.name().to_string();
        let Some(relative) = entry.enclosed_name() else {
            bail!("{}: entry '{name}' would land outside the unpack directory", archive.display());
        };
        if entry.is_symlink() {
            bail!("{}: entry '{name}' is a symbolic link", archive.display());
        }
        let target = dir.path().join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target)?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let mut out = std::fs::File::create(&target).with_context(|| format!("cannot write {}", target.display()))?;
        let budget = limits.entry_bytes.min(limits.total_bytes - total);
        let written = std::io::copy(&mut (&mut entry).take(budget + 1), &mut out)?;
        if written > budget {
            bail!("{}: entry '{name}' unpacks to more than the {budget} bytes allowed", archive.display());
        }
        total += written;
    }
    Ok(dir)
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
    fn sizes_are_bounded_by_what_is_written() {
        let a = archive(&[("big", &[0u8; 4096])]);
        let e = unpack(a.path(), Limits { entry_bytes: 1000, ..Limits::default() }).unwrap_err().to_string();
        assert!(e.contains("more than the 1000 bytes"), "{e}");
        let two = archive(&[("a", &[0u8; 600]), ("b", &[0u8; 600])]);
        let e = unpack(two.path(), Limits { total_bytes: 1000, ..Limits::default() }).unwrap_err().to_string();
        assert!(e.contains("more than the 400 bytes"), "{e}");
    }

    #[test]
    fn not_a_zip_is_named() {
        let f = tempfile::NamedTempFile::new().unwrap();
        std::fs::write(f.path(), b"hello").unwrap();
        assert!(unpack(f.path(), Limits::default()).unwrap_err().to_string().contains("not a zip archive"));
    }
}
