use std::fmt;

/// Where something is in a scene file: 1-based line and column (in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileLoc {
    /// The file's name as given.
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub column: usize,
}

impl fmt::Display for FileLoc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// A scene file that cannot be loaded: where, what was expected, and the offending line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// Where (the end of the file for a truncated one).
    pub loc: FileLoc,
    /// What was wrong or expected.
    pub message: String,
    /// The text of the offending line (empty at the end of the file).
    pub line_text: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)?;
        if !self.line_text.is_empty() {
            let caret = " ".repeat(self.loc.column.saturating_sub(1));
            write!(f, "\n    {}\n    {caret}^", self.line_text)?;
        }
        Ok(())
    }
}

impl std::error::Error for LoadError {}

impl LoadError {
    /// SRT's API refused a call the loader made for the file as a whole (its size, lens or
    /// setup): the options were out of range, or the loader has a bug. Reported at the start of
    /// the file, since no line is to blame.
    pub(crate) fn refused(file: &str, what: &str, e: srt_api::ApiError) -> Self {
        LoadError {
            loc: FileLoc {
                file: file.to_owned(),
                line: 1,
                column: 1,
            },
            message: format!("SRT refused the scene's {what} ({e})"),
            line_text: String::new(),
        }
    }
}

/// Something a loader skipped or chose, returned to the caller (never printed by the library).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// Where.
    pub loc: FileLoc,
    /// What.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: warning: {}", self.loc, self.message)
    }
}
