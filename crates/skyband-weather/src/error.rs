//! Errors of the EPW reader: every one names the file, and where it can the
//! line and the field.

use std::path::PathBuf;

/// Why an EPW file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum EpwError {
    /// The file could not be opened or read.
    #[error("{}: cannot read the weather file: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`crate::MAX_EPW_BYTES`].
    #[error(
        "{}: the weather file has {size} bytes, more than the {limit} an hourly EPW can have",
        path.display()
    )]
    TooLarge {
        path: PathBuf,
        size: u64,
        limit: u64,
    },
    /// A header line or a data row is malformed or out of range.
    #[error("{file}:{line}: {field}: {message}")]
    Invalid {
        /// The file's name as given to the reader.
        file: String,
        /// 1-based line number.
        line: usize,
        /// The EPW field (e.g. "direct normal radiation") or header line.
        field: String,
        message: String,
    },
    /// The file does not hold one year of hourly rows.
    #[error(
        "{file}: {found} data rows after the 8 header lines; an hourly EPW has 8760 \
         (or 8784 in a leap year)"
    )]
    RowCount { file: String, found: usize },
}

impl EpwError {
    pub(crate) fn invalid(
        file: &str,
        line: usize,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        EpwError::Invalid {
            file: file.to_owned(),
            line,
            field: field.into(),
            message: message.into(),
        }
    }
}
