//! Outputs onto what is not a regular file (FIFOs, devices, descriptors, links, sockets), and
//! the modes of the files written: nothing a user points an output at is ever replaced by
//! something else than what they asked for.

use output_files::{Output, check, write};
use std::io::Write;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

fn mkfifo(path: &Path) {
    assert!(std::process::Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// Reads `path` to its end on another thread; what it read, or `None` if that took longer than
/// a FIFO with a writer can (a regression must fail, not hang the test).
fn reader(path: &Path) -> impl FnOnce() -> Option<Vec<u8>> {
    let (send, receive) = mpsc::channel();
    let path = path.to_path_buf();
    std::thread::spawn(move || {
        let _ = send.send(std::fs::read(path).unwrap());
    });
    move || receive.recv_timeout(Duration::from_secs(20)).ok()
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn a_fifo_and_a_link_to_one_are_written_to_and_stay_what_they_are() {
    for through_link in [false, true] {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        mkfifo(&fifo);
        let target = if through_link {
            std::os::unix::fs::symlink(&fifo, dir.path().join("link")).unwrap();
            dir.path().join("link")
        } else {
            fifo.clone()
        };
        check(&[("--trace", &target)], &[]).unwrap();
        let read = reader(&fifo);
        write(&target, "time,x\n0,1\n").unwrap();
        // Before the reader is waited for: a FIFO replaced by a file would never be written to.
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "link {through_link}");
        assert_eq!(std::fs::symlink_metadata(&target).unwrap().file_type().is_symlink(), through_link);
        assert_eq!(read().as_deref(), Some(&b"time,x\n0,1\n"[..]), "link {through_link}");
        let expected: &[&str] = if through_link { &["link", "pipe"] } else { &["pipe"] };
        assert_eq!(names(dir.path()), expected, "no temporary file is left");
    }
}

/// A character device to write to: a node of the device `major:minor` made in `dir` where this
/// process may make one, else the machine's own `/dev/<name>`, which then cannot be replaced
/// either (an unprivileged process may not write to /dev).
fn device(dir: &Path, name: &str, major: u32, minor: u32) -> PathBuf {
    let node = dir.join(name);
    let made = std::process::Command::new("mknod")
        .arg(&node)
        .args(["c", &major.to_string(), &minor.to_string()])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if made && std::fs::OpenOptions::new().write(true).open(&node).is_ok() {
        node
    } else {
        Path::new("/dev").join(name)
    }
}

#[test]
fn a_character_device_is_written_to_never_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let null = device(dir.path(), "null", 1, 3);
    let rdev = std::fs::metadata(&null).unwrap().rdev();
    check(&[("--trace", &null)], &[]).unwrap();
    write(&null, "time,x\n0,1\n").unwrap();
    let after = std::fs::symlink_metadata(&null).unwrap();
    assert!(after.file_type().is_char_device() && after.rdev() == rdev, "{} was replaced", null.display());

    let full = device(dir.path(), "full", 1, 7);
    check(&[("--trace", &full)], &[]).unwrap();
    let mut out = Output::create(&full).unwrap();
    let e = out
        .write_all(&[b'x'; 1 << 16])
        .err()
        .map(|e| e.to_string())
        .or_else(|| out.commit().err().map(|e| e.to_string()));
    let e = e.expect("a device that takes nothing is an error");
    assert!(e.contains(&full.display().to_string()) && e.contains("No space left"), "{e}");
    assert!(std::fs::symlink_metadata(&full).unwrap().file_type().is_char_device());
    assert!(names(dir.path()).iter().all(|n| !n.ends_with(".partial")), "{:?}", names(dir.path()));
}

#[test]
fn a_descriptor_of_this_process_is_written_through_never_replaced() {
    use std::os::fd::AsRawFd;
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log");
    std::fs::write(&log, "before\n").unwrap();
    // As a shell's `>> log` opens it, and `/dev/stdout` then reaches it.
    let open = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
    let fd = open.as_raw_fd();
    let stdout = dir.path().join("stdout");
    std::os::unix::fs::symlink(format!("/proc/self/fd/{fd}"), &stdout).unwrap();
    let inode = std::fs::metadata(&log).unwrap().ino();
    for (k, path) in [PathBuf::from(format!("/proc/self/fd/{fd}")), PathBuf::from(format!("/dev/fd/{fd}")), stdout]
        .iter()
        .enumerate()
    {
        check(&[("--trace", path)], &[]).unwrap();
        write(path, format!("trace {k}\n")).unwrap();
    }
    assert_eq!(std::fs::metadata(&log).unwrap().ino(), inode, "the file the descriptor is open on was replaced");
    assert_eq!(std::fs::read_to_string(&log).unwrap(), "before\ntrace 0\ntrace 1\ntrace 2\n");
    assert_eq!(names(dir.path()), ["log", "stdout"]);
    drop(open);
}

#[test]
fn what_can_be_neither_replaced_nor_written_to_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let socket = dir.path().join("s.sock");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let e = check(&[("--trace", &socket)], &[]).unwrap_err().to_string();
    assert_eq!(e, format!("--trace {}: is a socket; give a file, a FIFO or a character device", socket.display()));
    let e = Output::create(&socket).err().expect("refused").to_string();
    assert!(e.contains(&socket.display().to_string()) && e.contains("is a socket"), "{e}");
    assert!(std::fs::symlink_metadata(&socket).unwrap().file_type().is_socket());
}

#[test]
fn a_link_to_a_file_is_kept_and_the_file_it_points_to_replaced_keeping_its_mode() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("real")).unwrap();
    let file = dir.path().join("real/t.csv");
    std::fs::write(&file, "old").unwrap();
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("t.csv");
    std::os::unix::fs::symlink("real/t.csv", &link).unwrap();
    check(&[("--trace", &link)], &[]).unwrap();
    write(&link, "new").unwrap();
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real/t.csv"), "the link is kept");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "new");
    assert_eq!(std::fs::metadata(&file).unwrap().permissions().mode() & 0o7777, 0o640);
    assert_eq!(names(&dir.path().join("real")), ["t.csv"]);
}

#[test]
fn a_new_output_gets_the_umasks_mode_and_a_replaced_one_keeps_its_own() {
    let dir = tempfile::tempdir().unwrap();
    // What open(2) with 0666 gives under this process's umask, whatever it is.
    let reference = dir.path().join("reference");
    std::fs::File::create(&reference).unwrap();
    let umasked = std::fs::metadata(&reference).unwrap().permissions().mode() & 0o7777;
    let new = dir.path().join("new.csv");
    write(&new, "x").unwrap();
    assert_eq!(std::fs::metadata(&new).unwrap().permissions().mode() & 0o7777, umasked);

    let old = dir.path().join("old.csv");
    std::fs::write(&old, "x").unwrap();
    for mode in [0o644, 0o604, 0o400] {
        std::fs::set_permissions(&old, std::fs::Permissions::from_mode(mode)).unwrap();
        let mut out = Output::create(&old).unwrap();
        out.write_all(b"y").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::metadata(&old).unwrap().permissions().mode() & 0o7777, mode, "{mode:o}");
    }
    // Set-id bits are not carried onto a file written afresh.
    std::fs::set_permissions(&old, std::fs::Permissions::from_mode(0o4755)).unwrap();
    write(&old, "z").unwrap();
    assert_eq!(std::fs::metadata(&old).unwrap().permissions().mode() & 0o7777, 0o755);
}

#[test]
fn the_processs_own_standard_output_is_written_through_its_own_handle() {
    const CHILD: &str = "OUTPUT_FILES_TEST_STDOUT";
    let mut stdout = std::io::stdout();
    if std::env::var_os(CHILD).is_some() {
        // What the command prints around the trace, to the same file.
        stdout.write_all(b"before\n").unwrap();
        write(Path::new("/dev/stdout"), "trace\n").unwrap();
        stdout.write_all(b"after\n").unwrap();
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("out");
    // As `> out` opens it: from its start, not appending.
    let file = std::fs::File::create(&log).unwrap();
    let inode = file.metadata().unwrap().ino();
    let run = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "the_processs_own_standard_output_is_written_through_its_own_handle", "--test-threads=1"])
        .env(CHILD, "1")
        .stdout(file)
        .status()
        .unwrap();
    assert!(run.success());
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.contains("before\ntrace\nafter\n"), "{text:?}");
    assert_eq!(std::fs::metadata(&log).unwrap().ino(), inode);
}
