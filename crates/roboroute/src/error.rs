//! The library's error type. Every error on user input names the file (or field) and, for line
//! formats, the line, so that a message alone tells the user what to fix.

/// An error of the library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A line-based file (TSPLIB `.vrp`, CVRPLIB `.sol`, MovingAI `.map`) is malformed.
    #[error("{file}:{line}: {message}")]
    Format {
        file: String,
        line: usize,
        message: String,
    },
    /// A file is malformed or inconsistent as a whole (JSON fields, missing sections).
    #[error("{file}: {message}")]
    Input { file: String, message: String },
    /// A file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// An instance or request that is well-formed but cannot be planned as asked.
    #[error("{0}")]
    Invalid(String),
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A format error at `line` (1-based) of `file`.
    pub fn at(file: &str, line: usize, message: impl Into<String>) -> Self {
        Error::Format {
            file: file.to_string(),
            line,
            message: message.into(),
        }
    }

    /// An error about `file` as a whole.
    pub fn input(file: &str, message: impl Into<String>) -> Self {
        Error::Input {
            file: file.to_string(),
            message: message.into(),
        }
    }
}
