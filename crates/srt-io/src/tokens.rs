//! Whitespace-separated tokens with their line and column, `#` comments skipped.
//!
//! The cursor walks the text once and keeps no table of lines: its memory does not grow with
//! the file (100 MB of blank lines cost nothing), and an error finds its line from the
//! token's recorded line start.

use crate::error::{excerpt, FileLoc, LoadError};

/// One token.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Token<'a> {
    pub text: &'a str,
    pub line: usize,
    pub column: usize,
    /// Byte offset of the start of the token's line.
    line_start: usize,
}

/// A cursor over the tokens of one file.
pub(crate) struct Tokens<'a> {
    file: &'a str,
    text: &'a str,
    /// Byte offset of the next character to read.
    pos: usize,
    /// Line of `pos`, from 1.
    line: usize,
    /// Byte offset where that line starts.
    line_start: usize,
    /// Characters between `line_start` and `pos`.
    col: usize,
    peeked: Option<Option<Token<'a>>>,
}

impl<'a> Tokens<'a> {
    pub fn new(file: &'a str, text: &'a str) -> Self {
        Self {
            file,
            text,
            pos: 0,
            line: 1,
            line_start: 0,
            col: 0,
            peeked: None,
        }
    }

    fn scan(&mut self) -> Option<Token<'a>> {
        let text = self.text;
        loop {
            let rest = &text[self.pos..];
            let c = rest.chars().next()?;
            if c == '\n' {
                self.pos += 1;
                self.line += 1;
                self.line_start = self.pos;
                self.col = 0;
            } else if c.is_whitespace() {
                self.pos += c.len_utf8();
                self.col += 1;
            } else if c == '#' {
                // A comment runs to the end of the line; its characters are not counted.
                self.pos += rest.find('\n').unwrap_or(rest.len());
            } else {
                let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
                let token = Token {
                    text: &rest[..end],
                    line: self.line,
                    column: self.col + 1,
                    line_start: self.line_start,
                };
                self.col += rest[..end].chars().count();
                self.pos += end;
                return Some(token);
            }
        }
    }

    /// The next token, if any.
    pub fn next(&mut self) -> Option<Token<'a>> {
        match self.peeked.take() {
            Some(t) => t,
            None => self.scan(),
        }
    }

    /// The next token without taking it.
    pub fn peek(&mut self) -> Option<Token<'a>> {
        if self.peeked.is_none() {
            self.peeked = Some(self.scan());
        }
        self.peeked.expect("just filled")
    }

    /// Skips the rest of the current line (after an unknown statement).
    pub fn skip_line(&mut self, line: usize) {
        while self.peek().is_some_and(|t| t.line == line) {
            self.next();
        }
    }

    /// Where a token is.
    pub fn loc(&self, t: &Token) -> FileLoc {
        FileLoc {
            file: self.file.to_owned(),
            line: t.line,
            column: t.column,
        }
    }

    /// The line that starts at byte `start`, without its line break.
    fn line_at(&self, start: usize) -> &'a str {
        let rest = &self.text[start.min(self.text.len())..];
        let line = &rest[..rest.find('\n').unwrap_or(rest.len())];
        line.strip_suffix('\r').unwrap_or(line)
    }

    /// An error at a token.
    pub fn error_at(&self, t: &Token, message: String) -> LoadError {
        LoadError {
            loc: self.loc(t),
            message,
            line_text: self.line_at(t.line_start).to_owned(),
        }
    }

    /// An error at the end of the file: just after its last non-blank line.
    pub fn error_at_end(&self, message: String) -> LoadError {
        let body = self.text.trim_end();
        let start = body.rfind('\n').map_or(0, |i| i + 1);
        let line = body.bytes().filter(|&b| b == b'\n').count() + 1;
        LoadError {
            loc: FileLoc {
                file: self.file.to_owned(),
                line,
                column: self.line_at(start).chars().count() + 1,
            },
            message,
            line_text: String::new(),
        }
    }

    /// The next token, which must be a finite number described by `what`.
    pub fn number(&mut self, what: impl std::fmt::Display) -> Result<f64, LoadError> {
        match self.next() {
            None => Err(self.error_at_end(format!("expected {what}, found the end of the file"))),
            Some(t) => match t.text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self.error_at(
                    &t,
                    format!("expected {what} (a number), found '{}'", excerpt(t.text)),
                )),
            },
        }
    }

    /// The next token, which must be a whole number in `range`.
    pub fn count(&mut self, what: &str, max: usize) -> Result<usize, LoadError> {
        match self.next() {
            None => Err(self.error_at_end(format!("expected {what}, found the end of the file"))),
            Some(t) => match t.text.parse::<usize>() {
                Ok(v) if v <= max => Ok(v),
                Ok(v) => Err(self.error_at(&t, format!("{what} {v} is more than {max}"))),
                Err(_) => Err(self.error_at(
                    &t,
                    format!(
                        "expected {what} (a whole number), found '{}'",
                        excerpt(t.text)
                    ),
                )),
            },
        }
    }

    /// The next token, which must be the keyword `word`.
    pub fn keyword(&mut self, word: &str, context: &str) -> Result<Token<'a>, LoadError> {
        match self.next() {
            None => Err(self.error_at_end(format!(
                "expected '{word}' {context}, found the end of the file"
            ))),
            Some(t) if t.text == word => Ok(t),
            Some(t) => Err(self.error_at(
                &t,
                format!("expected '{word}' {context}, found '{}'", excerpt(t.text)),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_know_their_line_and_column_across_comments_and_crlf() {
        let mut t = Tokens::new("f", "a  bé\r\n# c d\n\n  e#x # tail\n\u{a0}g");
        let got: Vec<(String, usize, usize)> = std::iter::from_fn(|| t.next())
            .map(|k| (k.text.to_owned(), k.line, k.column))
            .collect();
        let want = [("a", 1, 1), ("bé", 1, 4), ("e#x", 4, 3), ("g", 5, 2)];
        let want: Vec<(String, usize, usize)> =
            want.iter().map(|&(s, l, c)| (s.to_owned(), l, c)).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn errors_quote_the_line_and_the_end_is_after_the_last_text() {
        let mut t = Tokens::new("f", "x 1\r\ny z\n\n  \n");
        t.next();
        t.next();
        let e = t.number("a value").unwrap_err();
        assert_eq!((e.loc.line, e.loc.column), (2, 1));
        assert_eq!(e.line_text, "y z");
        let end = t.error_at_end("end".into());
        assert_eq!((end.loc.line, end.loc.column), (2, 4));
    }
}
