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

/// Longest message shown whole; a longer one (a quoted giant token) shows its start and end.
const MAX_MESSAGE: usize = 400;
/// Characters of the offending line shown on each side of the column.
const EXCERPT_SIDE: usize = 40;

/// A word quoted in a message: at most 40 characters, then `…`.
pub(crate) fn excerpt(word: &str) -> std::borrow::Cow<'_, str> {
    match word.char_indices().nth(EXCERPT_SIDE) {
        None => word.into(),
        Some((end, _)) => format!("{}…", &word[..end]).into(),
    }
}

/// `message`, or its start and end around `…` when it is longer than [`MAX_MESSAGE`].
fn bounded(message: &str) -> std::borrow::Cow<'_, str> {
    let n = message.chars().count();
    if n <= MAX_MESSAGE {
        return message.into();
    }
    let head = message
        .char_indices()
        .nth(MAX_MESSAGE / 2)
        .map_or(0, |x| x.0);
    let tail = message
        .char_indices()
        .nth(n - MAX_MESSAGE / 4)
        .map_or(message.len(), |x| x.0);
    format!("{} … {}", &message[..head], &message[tail..]).into()
}

/// The part of `line` shown under a message, and the caret's position in it: the whole line
/// when it is short, else [`EXCERPT_SIDE`] characters each side of `column`, marked with `…`.
fn window(line: &str, column: usize) -> (std::borrow::Cow<'_, str>, usize) {
    let at = column.saturating_sub(1);
    let n = line.chars().count();
    if n <= 2 * EXCERPT_SIDE + 20 {
        return (line.into(), at);
    }
    let start = at.saturating_sub(EXCERPT_SIDE).min(n);
    let end = (at + EXCERPT_SIDE).min(n);
    let byte = |k: usize| line.char_indices().nth(k).map_or(line.len(), |x| x.0);
    let (lead, trail) = (
        if start > 0 { "…" } else { "" },
        if end < n { "…" } else { "" },
    );
    let shown = format!("{lead}{}{trail}", &line[byte(start)..byte(end)]);
    (shown.into(), at - start + usize::from(start > 0))
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, bounded(&self.message))?;
        if !self.line_text.is_empty() {
            let (shown, at) = window(&self.line_text, self.loc.column);
            let caret = " ".repeat(at);
            write!(f, "\n    {shown}\n    {caret}^")?;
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
        write!(f, "{}: warning: {}", self.loc, bounded(&self.message))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_giant_line_or_message_is_shown_as_a_short_excerpt() {
        let line = format!("f {} 1 2", "9".repeat(1_000_000));
        let e = LoadError {
            loc: FileLoc {
                file: "big.nff".into(),
                line: 3,
                column: 500_000,
            },
            message: format!("expected a number, found '{}'", "x".repeat(1_000_000)),
            line_text: line,
        };
        let shown = e.to_string();
        assert!(shown.len() < 1000, "{} bytes", shown.len());
        let lines: Vec<&str> = shown.lines().collect();
        assert!(lines[0].starts_with("big.nff:3:500000: expected a number, found 'xxx"));
        assert!(lines[1].starts_with("    …9999") && lines[1].ends_with('…'));
        // The caret is under the column's character.
        let caret = lines[2].find('^').unwrap();
        assert_eq!(lines[1][4..].chars().count(), 2 * EXCERPT_SIDE + 2);
        assert_eq!(caret - 4, EXCERPT_SIDE + 1);
    }

    #[test]
    fn short_lines_are_shown_whole_with_the_caret_at_the_column() {
        let e = LoadError {
            loc: FileLoc {
                file: "a".into(),
                line: 1,
                column: 3,
            },
            message: "m".into(),
            line_text: "s x 1".into(),
        };
        assert_eq!(e.to_string(), "a:1:3: m\n    s x 1\n      ^");
        assert_eq!(excerpt("short"), "short");
        assert_eq!(excerpt(&"é".repeat(50)).chars().count(), 41);
    }
}
