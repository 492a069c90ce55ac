//! What the FMI 2.0 and FMI 3.0 importers (`fmi2-import`, `fmi3-import`) share, written once:
//! the loaded library ([`Dylib`]) and why loading failed ([`LoadError`]), the log book an
//! instance's messages are collected in, and the error of a failed call with what was logged.
//! The two standards number their statuses alike and differ only in the statuses' names, which
//! each importer gives through its [`Standard`].
//!
//! Text an FMU or a file hands over is shown, never trusted: [`shown`] escapes what a terminal
//! would act on, [`cut`] bounds its length, and the log book keeps the last [`MAX_MESSAGES`]
//! messages of [`MAX_MESSAGE_BYTES`] each, counting the others, so an FMU that logs every step
//! costs the same memory at the millionth step as at the first.

#![warn(missing_docs)]
use std::borrow::Cow;
use std::collections::VecDeque;
use std::ffi::{CStr, CString};
use std::fmt;
use std::marker::PhantomData;
use std::os::raw::{c_char, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One FMI standard, as an importer names it.
pub trait Standard {
    /// The name of a status value (`fmi2OK`, `fmi3Error`, ...).
    fn status_name(status: i32) -> &'static str;
}

/// The most bytes of one message (or name, or category) from an FMU that are kept; the rest is
/// cut, saying how much.
pub const MAX_MESSAGE_BYTES: usize = 4096;

/// The most messages a [`LogBook`] holds between two takes: the latest, those before them
/// counted.
pub const MAX_MESSAGES: usize = 100;

/// The category of what the importer itself adds to a book.
pub const IMPORTER_CATEGORY: &str = "lisa-acq";

/// A C string from the FMU, copied: NULL is empty, invalid UTF-8 replaced, at most
/// [`MAX_MESSAGE_BYTES`] of it copied and the rest said as cut.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string valid for the call.
pub unsafe fn lossy(s: *const c_char) -> String {
    if s.is_null() {
        return String::new();
    }
    // SAFETY: NUL-terminated and valid (this function's contract).
    let bytes = unsafe { CStr::from_ptr(s) }.to_bytes();
    // Only the kept part is copied: a message of hundreds of megabytes is measured, not held.
    let kept = &bytes[..bytes.len().min(MAX_MESSAGE_BYTES)];
    let mut text = String::from_utf8_lossy(kept).into_owned();
    if kept.len() < bytes.len() {
        text.push_str(&cut_note(bytes.len() - kept.len()));
    }
    text
}

fn cut_note(bytes: usize) -> String {
    format!(" [... {bytes} more bytes cut]")
}

/// `text` cut to at most `max_bytes` (at a character boundary), saying how many bytes were cut.
pub fn cut(text: &str, max_bytes: usize) -> Cow<'_, str> {
    if text.len() <= max_bytes {
        return Cow::Borrowed(text);
    }
    let end = (0..=max_bytes).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
    Cow::Owned(format!("{}{}", &text[..end], cut_note(text.len() - end)))
}

/// Text from a file or an FMU as it may be shown on a terminal or in a one-line record: every
/// control character (C0 including tab, CR and LF, DEL, C1) and every bidirectional formatting
/// character written as an escape (`\x1b`, `\r`, `\n`, `\t`, `\u{202e}`), so that what it holds can
/// neither move the cursor, recolour the screen, forge a line of its own nor reorder what is
/// read. Everything else is kept as it is.
pub fn shown(text: &str) -> Cow<'_, str> {
    let unsafe_char = |c: char| {
        c.is_control() || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
    };
    if !text.chars().any(unsafe_char) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x80 && unsafe_char(c) => out.push_str(&format!("\\x{:02x}", c as u32)),
            c if unsafe_char(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// What may be shown of a text from outside: [`cut`] to [`MAX_MESSAGE_BYTES`], then [`shown`].
pub fn bounded(text: &str) -> String {
    shown(&cut(text, MAX_MESSAGE_BYTES)).into_owned()
}

/// One message an FMU logged.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage<S> {
    /// The instance it was logged by.
    pub instance: String,
    /// Its status (OK ... Fatal).
    pub status: i32,
    /// Its log category.
    pub category: String,
    /// The message.
    pub message: String,
    standard: PhantomData<S>,
}

impl<S> LogMessage<S> {
    /// A message of `instance` with this status, category and text.
    pub fn new(instance: String, status: i32, category: String, message: String) -> Self {
        LogMessage { instance, status, category, message, standard: PhantomData }
    }
}

impl<S: Standard> fmt::Display for LogMessage<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{} {} {}] {}", self.instance, S::status_name(self.status), self.category, self.message)
    }
}

/// The environment handed to the FMU with the logger: where the messages of one instance are
/// collected, the last [`MAX_MESSAGES`] kept, each as [`bounded`] makes it.
#[derive(Default)]
pub struct LogBook<S> {
    instance: String,
    messages: Mutex<Kept<S>>,
}

/// The messages a book holds, and what it let go since the last take.
struct Kept<S> {
    messages: VecDeque<LogMessage<S>>,
    dropped: u64,
    /// The most severe status among those dropped.
    worst_dropped: i32,
}

impl<S> Default for Kept<S> {
    fn default() -> Self {
        Kept { messages: VecDeque::new(), dropped: 0, worst_dropped: 0 }
    }
}

impl<S> LogBook<S> {
    /// An empty book for the instance `instance`.
    pub fn new(instance: &str) -> Self {
        LogBook { instance: instance.into(), messages: Mutex::default() }
    }

    /// The name of the instance the book is for.
    pub fn instance(&self) -> &str {
        &self.instance
    }

    /// The pointer a logger callback gets back as its environment: this book, valid while it is.
    pub fn environment(&self) -> *mut c_void {
        self as *const Self as *mut c_void
    }

    /// Adds a message, its texts cut and escaped ([`bounded`]); the oldest one goes, counted,
    /// when the book holds [`MAX_MESSAGES`].
    pub fn push(&self, m: LogMessage<S>) {
        let m = LogMessage {
            instance: bounded(&m.instance),
            category: bounded(&m.category),
            message: bounded(&m.message),
            ..m
        };
        let mut kept = self.messages.lock().unwrap_or_else(|e| e.into_inner());
        if kept.messages.len() >= MAX_MESSAGES
            && let Some(old) = kept.messages.pop_front()
        {
            kept.dropped += 1;
            kept.worst_dropped = kept.worst_dropped.max(old.status);
        }
        kept.messages.push_back(m);
    }

    /// Takes every message kept since the last call, led by one saying how many earlier ones
    /// were not kept, if any were not (with the most severe status among them).
    pub fn take(&self) -> Vec<LogMessage<S>> {
        let kept = std::mem::take(&mut *self.messages.lock().unwrap_or_else(|e| e.into_inner()));
        let mut out = Vec::with_capacity(kept.messages.len() + 1);
        if kept.dropped > 0 {
            out.push(LogMessage::new(
                self.instance.clone(),
                kept.worst_dropped,
                IMPORTER_CATEGORY.into(),
                format!("({} earlier messages not kept: the log holds the last {MAX_MESSAGES})", kept.dropped),
            ));
        }
        out.extend(kept.messages);
        out
    }
}

/// A failed FMI call.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError<S> {
    /// The instance called.
    pub instance: String,
    /// The FMI function, as the standard names it.
    pub function: &'static str,
    /// What it returned.
    pub status: i32,
    /// What the instance logged during the call.
    pub log: Vec<LogMessage<S>>,
}

impl<S: Standard> fmt::Display for CallError<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "instance '{}': {} returned {}", self.instance, self.function, S::status_name(self.status))?;
        let said: Vec<&str> = self.log.iter().map(|m| m.message.as_str()).collect();
        if !said.is_empty() {
            write!(f, ": {}", said.join("; "))?;
        }
        Ok(())
    }
}

impl<S: Standard + fmt::Debug> std::error::Error for CallError<S> {}

/// Why a library was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// The path holds a NUL byte, which no C path can: nothing was loaded.
    #[error("{} contains a NUL byte", path.display())]
    NulInPath {
        /// The path given.
        path: PathBuf,
    },
    /// `dlopen` refused the file: it is missing, not a shared library of this platform, or one of
    /// its own dependencies cannot be loaded.
    #[error("cannot load {}: {why}", path.display())]
    Dlopen {
        /// The path given.
        path: PathBuf,
        /// What `dlerror` said.
        why: String,
    },
    /// The library loaded but does not export a function the importer needs (it was closed
    /// again): it is not an FMU binary of the importer's standard.
    #[error("{} does not export {function}", path.display())]
    MissingFunction {
        /// The path given.
        path: PathBuf,
        /// The first function looked for and not found.
        function: &'static str,
    },
}

/// A library loaded with dlopen and closed when dropped, or none (functions already in the
/// process, [`Dylib::linked`]).
pub struct Dylib {
    /// From dlopen; NULL when linked.
    handle: *mut c_void,
    path: PathBuf,
}

// SAFETY: the handle is only used to look symbols up and to close the library, which dlsym and
// dlclose allow from any thread.
unsafe impl Send for Dylib {}
unsafe impl Sync for Dylib {}

impl Dylib {
    /// Loads the shared library at `path`; RTLD_LOCAL keeps each FMU's symbols apart.
    pub fn open(path: &Path) -> Result<Dylib, LoadError> {
        let c_path = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| LoadError::NulInPath { path: path.to_owned() })?;
        // SAFETY: dlopen with a valid C string.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            // SAFETY: dlerror returns NULL or a C string owned by libc.
            let why = unsafe { lossy(libc::dlerror()) };
            return Err(LoadError::Dlopen { path: path.to_owned(), why });
        }
        Ok(Dylib { handle, path: path.to_owned() })
    }

    /// No library: the functions are linked into the process. Nothing is looked up or closed.
    pub fn linked() -> Dylib {
        Dylib { handle: std::ptr::null_mut(), path: PathBuf::new() }
    }

    /// The address of the symbol `name`, if the library exports it (never, when linked).
    pub fn symbol(&self, name: &str) -> Option<*mut c_void> {
        if self.handle.is_null() {
            return None;
        }
        let name = CString::new(name).ok()?;
        // SAFETY: the handle is live until drop, the name NUL-terminated.
        let sym = unsafe { libc::dlsym(self.handle, name.as_ptr()) };
        (!sym.is_null()).then_some(sym)
    }

    /// The address of the symbol `name`, which the importer cannot do without.
    pub fn required(&self, name: &'static str) -> Result<*mut c_void, LoadError> {
        self.symbol(name).ok_or_else(|| LoadError::MissingFunction { path: self.path.clone(), function: name })
    }
}

impl Drop for Dylib {
    fn drop(&mut self) {
        if !self.handle.is_null() {
            // SAFETY: the handle came from dlopen and is closed once; what was resolved from it
            // is not used after its owner goes.
            unsafe { libc::dlclose(self.handle) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Test;
    impl Standard for Test {
        fn status_name(_: i32) -> &'static str {
            "status"
        }
    }

    #[test]
    fn control_characters_are_shown_as_escapes() {
        assert_eq!(shown("plain: µ ünïcode"), "plain: µ ünïcode");
        assert!(matches!(shown("plain"), Cow::Borrowed(_)));
        assert_eq!(shown("a\x1b[2Jb\rc\nd\te\x7f\u{9b}f"), "a\\x1b[2Jb\\rc\\nd\\te\\x7f\\u{9b}f");
        assert_eq!(shown("abc\u{202e}txt.exe"), "abc\\u{202e}txt.exe");
    }

    #[test]
    fn long_texts_are_cut_saying_how_much() {
        assert_eq!(cut("short", 10), "short");
        assert_eq!(cut("0123456789abc", 10), "0123456789 [... 3 more bytes cut]");
        // Never inside a character: é is two bytes.
        assert_eq!(cut("éé", 3), "é [... 2 more bytes cut]");
        let huge = CString::new(vec![b'x'; 3 * MAX_MESSAGE_BYTES]).unwrap();
        // SAFETY: a NUL-terminated string.
        let copied = unsafe { lossy(huge.as_ptr()) };
        assert!(copied.len() < MAX_MESSAGE_BYTES + 40, "{}", copied.len());
        assert!(copied.ends_with(&format!(" [... {} more bytes cut]", 2 * MAX_MESSAGE_BYTES)), "{copied}");
    }

    #[test]
    fn the_book_keeps_the_last_messages_and_counts_the_others() {
        let book = LogBook::<Test>::new("inst");
        for i in 0..1000 {
            book.push(LogMessage::new("inst".into(), if i == 3 { 3 } else { 0 }, "log".into(), format!("step {i}")));
        }
        let taken = book.take();
        assert_eq!(taken.len(), MAX_MESSAGES + 1);
        assert_eq!(taken[0].message, format!("(900 earlier messages not kept: the log holds the last {MAX_MESSAGES})"));
        assert_eq!(taken[0].status, 3, "the worst status dropped is said");
        assert_eq!(taken[1].message, "step 900");
        assert_eq!(taken.last().unwrap().message, "step 999");
        assert!(book.take().is_empty(), "the count starts again");
    }

    #[test]
    fn the_book_keeps_messages_cut_and_escaped() {
        let book = LogBook::<Test>::new("inst");
        let long = "y".repeat(10 * MAX_MESSAGE_BYTES);
        book.push(LogMessage::new("in\x1bst".into(), 0, "c\rat".into(), format!("\x1b]0;owned\x07{long}")));
        let m = &book.take()[0];
        assert_eq!((m.instance.as_str(), m.category.as_str()), ("in\\x1bst", "c\\rat"));
        assert!(m.message.starts_with("\\x1b]0;owned\\x07yyy") && !m.message.contains('\x1b'), "{}", &m.message[..40]);
        assert!(m.message.len() < MAX_MESSAGE_BYTES + 40 && m.message.ends_with("more bytes cut]"));
    }

    #[test]
    fn a_missing_library_is_named() {
        let e = Dylib::open(Path::new("/nonexistent/libmodel.so")).err().expect("refused");
        assert!(matches!(e, LoadError::Dlopen { .. }), "{e:?}");
        assert!(e.to_string().starts_with("cannot load /nonexistent/libmodel.so: "), "{e}");
    }

    #[test]
    fn a_path_with_a_nul_byte_is_refused_before_dlopen() {
        let e = Dylib::open(Path::new("lib\0model.so")).err().expect("refused");
        assert!(matches!(e, LoadError::NulInPath { .. }) && e.to_string().contains("contains a NUL byte"), "{e}");
    }

    #[test]
    fn symbols_are_found_or_named_as_missing() {
        // libm is on every Linux machine.
        let libm = Dylib::open(Path::new("libm.so.6")).unwrap();
        assert!(libm.symbol("cos").is_some() && libm.symbol("fmi2Nothing").is_none());
        let e = libm.required("fmi2Nothing").unwrap_err();
        assert_eq!(e.to_string(), "libm.so.6 does not export fmi2Nothing");
        assert!(Dylib::linked().symbol("cos").is_none(), "a linked library looks nothing up");
    }
}
