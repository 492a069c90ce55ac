//! What can go wrong in a campaign: its results file (another campaign's, a line that is no run
//! of it, locked by another process), a run or a worker of the experiment, an interruption.

/// An experiment's own failure, boxed: the campaign passes it on without knowing its type.
pub type ExperimentError = Box<dyn std::error::Error + Send + Sync>;

/// A failure of a campaign, named after what failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The results file, or lines given to the ledger, are refused: they belong to another
    /// campaign, are no runs of it, or disagree with what their seeds determine.
    #[error("{0}")]
    Results(String),
    /// Another process holds the results file's lock.
    #[error("{0}")]
    Locked(String),
    /// The campaign's size is out of range.
    #[error("{0}")]
    Size(String),
    /// Runs are missing when the results are asked for.
    #[error("{missing} of the campaign's {runs} runs are not done")]
    Incomplete {
        /// How many runs are not done.
        missing: u64,
        /// The campaign's runs.
        runs: u64,
    },
    /// The campaign was stopped; what was computed is in the results file.
    #[error("interrupted; what was computed is kept and the campaign resumes from it")]
    Interrupted,
    /// The experiment could not describe itself or make a worker.
    #[error("{0}")]
    Experiment(ExperimentError),
    /// One run of the experiment failed.
    #[error("run {run} (seed {seed}): {error}")]
    Run {
        /// The run's index.
        run: u64,
        /// Its seed.
        seed: u64,
        /// What the experiment said.
        error: ExperimentError,
    },
    /// Reading or writing the results file failed.
    #[error("{context}: {io}")]
    Io {
        /// What was being read or written, with its path.
        context: String,
        /// The operating system's error.
        io: std::io::Error,
    },
}

impl Error {
    /// The experiment's own error, if the campaign failed because of one (a run or a worker).
    pub fn experiment(&self) -> Option<&(dyn std::error::Error + Send + Sync + 'static)> {
        match self {
            Error::Experiment(e) | Error::Run { error: e, .. } => Some(e.as_ref()),
            _ => None,
        }
    }
}

pub(crate) fn io(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
    let context = context.into();
    move |io| Error::Io { context, io }
}

/// Returns an [`Error`] of the given variant with a formatted message.
macro_rules! fail {
    ($kind:ident, $($arg:tt)*) => {
        return Err($crate::error::Error::$kind(format!($($arg)*)))
    };
}
pub(crate) use fail;
