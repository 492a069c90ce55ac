//! What can go wrong in a study: the master (an FMU, a system file, a setting, the run), a
//! campaign (its results file, a run), an option, an output file, the physics refusing a
//! model's parameters, or a study that finds no answer.

use crate::single_scan::InvalidOption;

/// The studies' result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A failure of a study, named after what failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The master failed: an FMU, a system file, a setting or the run.
    #[error(transparent)]
    Master(#[from] master::Error),
    /// A campaign failed: its results file, or one of its runs (whose own error it carries).
    #[error(transparent)]
    Campaign(#[from] campaign::Error),
    /// An option is outside its range.
    #[error(transparent)]
    Option(#[from] InvalidOption),
    /// An output file is refused or cannot be written.
    #[error(transparent)]
    Output(#[from] output_files::Error),
    /// The physics refuses a model's parameters (a controller, a jitter, a detector).
    #[error("{0}")]
    Model(String),
    /// The study has no answer for what it was given (no width reaches the target, nothing
    /// detected), or what it reads is not what it needs.
    #[error("{0}")]
    Study(String),
    /// A failure of a campaign, an option or an output, with where it happened.
    #[error("{context}: {error}")]
    Within {
        /// Where (`at 200 urad/s`).
        context: String,
        /// What failed there.
        error: Box<Error>,
    },
    /// Reading or writing a file failed.
    #[error(transparent)]
    Io(#[from] output_files::IoFailure),
}

impl Error {
    /// The same failure, its message prefixed by where it happened (`at 200 urad/s`).
    pub fn within(self, context: impl std::fmt::Display) -> Error {
        let prefixed = |m: String| format!("{context}: {m}");
        match self {
            Error::Master(e) => Error::Master(e.within(context)),
            Error::Model(m) => Error::Model(prefixed(m)),
            Error::Study(m) => Error::Study(prefixed(m)),
            Error::Io(f) => Error::Io(f.within(context)),
            other => Error::Within { context: context.to_string(), error: Box::new(other) },
        }
    }

    /// A failed read or write of `what` (a phrase with the path).
    pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
        let context = what.into();
        move |io| Error::Io(output_files::IoFailure { context, io })
    }

    /// What failed at the bottom: the master's error if there is one, looked for inside a
    /// campaign's failed run too.
    pub fn master(&self) -> Option<&master::Error> {
        match self {
            Error::Master(e) => Some(e),
            Error::Campaign(c) => c.experiment()?.downcast_ref::<Error>()?.master(),
            Error::Within { error, .. } => error.master(),
            _ => None,
        }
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

/// Returns an [`Error`] of the given variant with a formatted message: `fail!(Study, "...")`.
macro_rules! fail {
    ($kind:ident, $($arg:tt)*) => {
        return Err($crate::error::Error::$kind(format!($($arg)*)))
    };
}
pub(crate) use fail;

impl From<fmi2_import::CallError> for Error {
    fn from(call: fmi2_import::CallError) -> Error {
        Error::Master(call.into())
    }
}

/// A binary that does not load is the FMU's fault: [`master::Error::Fmu`].
impl From<fmi2_import::LoadError> for Error {
    fn from(e: fmi2_import::LoadError) -> Error {
        Error::Master(e.into())
    }
}

/// The physics refuses a parameter: [`Error::Model`].
impl From<units::InvalidParameter> for Error {
    fn from(e: units::InvalidParameter) -> Error {
        Error::Model(e.to_string())
    }
}

/// The Hard Sphere Model refuses its jitter: [`Error::Model`].
impl From<acquisition::hsm::ScanError> for Error {
    fn from(e: acquisition::hsm::ScanError) -> Error {
        Error::Model(e.to_string())
    }
}

impl From<serde_json::Error> for Error {
    fn from(e: serde_json::Error) -> Error {
        Error::Study(format!("cannot encode the results as JSON: {e}"))
    }
}
