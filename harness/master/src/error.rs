//! What can go wrong in the master, by what the user has to look at: an FMU, one of its calls, a
//! system file, a setting, the run itself, or a file written or read. Each variant's message
//! already holds the context it was raised in (the component, the file, the option), so callers
//! show `to_string()` and tell the cases apart by variant. What a message quotes of a file or an
//! FMU (names, paths inside archives, log messages) is shown here, once, as `bounded` makes it:
//! cut and with its control characters escaped, whoever built the message.

/// A message as shown: cut to [`MAX_MESSAGE_BYTES`], its control characters escaped. One
/// message may list many breaches or log lines, so its bound is several of one quoted text's.
fn bounded(message: &str) -> String {
    fmu_import_core::shown(&fmu_import_core::cut(message, MAX_MESSAGE_BYTES)).into_owned()
}

/// The most bytes of one error message shown; the rest is cut, saying how much.
pub const MAX_MESSAGE_BYTES: usize = 16 * 1024;

/// A failed call into an FMU, of either standard.
#[derive(Debug, thiserror::Error)]
pub enum CallError {
    /// An FMI 2.0 call.
    #[error(transparent)]
    Fmi2(#[from] fmi2_import::CallError),
    /// An FMI 3.0 call.
    #[error(transparent)]
    Fmi3(#[from] fmi3_import::CallError),
}

/// The master's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A failure of the master, named after what failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An FMU archive, its model description or its binary is refused.
    #[error("{}", bounded(.0))]
    Fmu(String),
    /// An FMU returned an error or fatal status (with what it logged during the call).
    #[error("{}{}", bounded(&prefix(.context)), bounded(&call.to_string()))]
    Call {
        /// Where the call was made (the component, the phase), empty if nowhere in particular.
        context: String,
        /// The FMI call, its status and the instance's log.
        call: CallError,
    },
    /// A system file (SSP, SSD, SSV) is refused: its XML, a component, a connector, a connection.
    #[error("{}", bounded(.0))]
    SystemFile(String),
    /// A setting (a parameter, `--set`) names no variable or gives one a value it cannot take.
    #[error("{}", bounded(.0))]
    Setting(String),
    /// The run cannot go on: its times, the algorithm, a component that ended it.
    #[error("{}", bounded(.0))]
    Run(String),
    /// An output file is refused (it is an input, or named twice) or cannot be written.
    #[error("{}", bounded(&.0.to_string()))]
    Output(#[from] output_files::Error),
    /// Reading or writing a file failed.
    #[error("{}", bounded(&.0.to_string()))]
    Io(#[from] output_files::IoFailure),
}

impl Error {
    /// The same failure, its message prefixed by where it happened (`component 'arm'`).
    pub fn within(self, context: impl std::fmt::Display) -> Error {
        let prefixed = |m: String| format!("{context}: {m}");
        match self {
            Error::Fmu(m) => Error::Fmu(prefixed(m)),
            Error::Call { context: c, call } if c.is_empty() => Error::Call { context: context.to_string(), call },
            Error::Call { context: c, call } => Error::Call { context: prefixed(c), call },
            Error::SystemFile(m) => Error::SystemFile(prefixed(m)),
            Error::Setting(m) => Error::Setting(prefixed(m)),
            Error::Run(m) => Error::Run(prefixed(m)),
            Error::Io(f) => Error::Io(f.within(context)),
            // Its message names the option and the path already.
            Error::Output(o) => Error::Output(o),
        }
    }

    /// A failed read or write of `what` (a phrase with the path: "cannot read x.ssp").
    pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
        let context = what.into();
        move |io| Error::Io(output_files::IoFailure { context, io })
    }
}

/// [`Error::within`] on a result, the context built only on failure.
pub trait Within<T> {
    /// Prefixes the error's message with `context()`.
    fn within<C: std::fmt::Display>(self, context: impl FnOnce() -> C) -> Result<T>;
}

impl<T, E: Into<Error>> Within<T> for std::result::Result<T, E> {
    fn within<C: std::fmt::Display>(self, context: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| e.into().within(context()))
    }
}

impl From<fmi2_import::CallError> for Error {
    fn from(call: fmi2_import::CallError) -> Error {
        Error::Call { context: String::new(), call: call.into() }
    }
}

impl From<fmi3_import::CallError> for Error {
    fn from(call: fmi3_import::CallError) -> Error {
        Error::Call { context: String::new(), call: call.into() }
    }
}

fn prefix(context: &str) -> String {
    if context.is_empty() { String::new() } else { format!("{context}: ") }
}

/// A binary that does not load is the FMU's fault: [`Error::Fmu`].
impl From<fmi2_import::LoadError> for Error {
    fn from(e: fmi2_import::LoadError) -> Error {
        Error::Fmu(e.to_string())
    }
}

impl From<model_description::TypeElements> for Error {
    fn from(e: model_description::TypeElements) -> Error {
        Error::Fmu(e.to_string())
    }
}

/// Returns an [`Error`] of the given variant with a formatted message: `fail!(SystemFile, "...")`.
macro_rules! fail {
    ($kind:ident, $($arg:tt)*) => {
        return Err($crate::error::Error::$kind(format!($($arg)*)))
    };
}
pub(crate) use fail;
