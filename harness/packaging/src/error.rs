//! What can go wrong when packing the FMUs: a library not built, a binary that is no ELF
//! library, a build tool that fails, a file that cannot be read or written.

/// A failure of packaging, named after what failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Something packaging needs is not there (a library not built, not the workspace).
    #[error("{0}")]
    Missing(String),
    /// A library's ELF headers cannot be read.
    #[error("{0}")]
    Binary(String),
    /// A build tool could not be started or failed.
    #[error("{0}")]
    Tool(String),
    /// The system of a container could not be read or packed.
    #[error(transparent)]
    System(#[from] master::Error),
    /// The system cannot be made a container.
    #[error(transparent)]
    Container(#[from] container_description::Error),
    /// An output is refused or could not be written.
    #[error(transparent)]
    Output(#[from] output_files::Error),
    /// Reading or writing a file failed.
    #[error("{context}: {io}")]
    Io {
        /// What was being read or written, with its path.
        context: String,
        /// The operating system's error.
        io: std::io::Error,
    },
}

/// The packaging result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

pub(crate) fn io(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
    let context = context.into();
    move |io| Error::Io { context, io }
}
