//! Whitespace-separated tokens with their line and column, `#` comments skipped.

use crate::error::{FileLoc, LoadError};

/// One token.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Token<'a> {
    pub text: &'a str,
    pub line: usize,
    pub column: usize,
}

/// A cursor over the tokens of one file.
pub(crate) struct Tokens<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
    line: usize,
    rest: &'a str,
    rest_col: usize,
    peeked: Option<Option<Token<'a>>>,
}

impl<'a> Tokens<'a> {
    pub fn new(file: &'a str, text: &'a str) -> Self {
        let lines: Vec<&str> = text
            .split('\n')
            .map(|l| l.strip_suffix('\r').unwrap_or(l))
            .collect();
        let first = lines.first().copied().unwrap_or("");
        Self {
            file,
            lines,
            line: 0,
            rest: first,
            rest_col: 0,
            peeked: None,
        }
    }

    fn scan(&mut self) -> Option<Token<'a>> {
        loop {
            let trimmed = self.rest.trim_start();
            let skipped = self.rest.len() - trimmed.len();
            self.rest_col += self.rest[..skipped].chars().count();
            self.rest = trimmed;
            if self.rest.is_empty() || self.rest.starts_with('#') {
                self.line += 1;
                if self.line >= self.lines.len() {
                    self.rest = "";
                    return None;
                }
                self.rest = self.lines[self.line];
                self.rest_col = 0;
                continue;
            }
            let end = self
                .rest
                .find(char::is_whitespace)
                .unwrap_or(self.rest.len());
            let token = Token {
                text: &self.rest[..end],
                line: self.line + 1,
                column: self.rest_col + 1,
            };
            self.rest_col += self.rest[..end].chars().count();
            self.rest = &self.rest[end..];
            return Some(token);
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

    /// An error at a token.
    pub fn error_at(&self, t: &Token, message: String) -> LoadError {
        LoadError {
            loc: self.loc(t),
            message,
            line_text: self.lines.get(t.line - 1).unwrap_or(&"").to_string(),
        }
    }

    /// An error at the end of the file: just after its last non-blank line.
    pub fn error_at_end(&self, message: String) -> LoadError {
        let index = self
            .lines
            .iter()
            .rposition(|l| !l.trim().is_empty())
            .unwrap_or(0);
        let line = index + 1;
        let last = self.lines.get(index).copied().unwrap_or("");
        LoadError {
            loc: FileLoc {
                file: self.file.to_owned(),
                line,
                column: last.chars().count() + 1,
            },
            message,
            line_text: String::new(),
        }
    }

    /// The next token, which must be a finite number described by `what`.
    pub fn number(&mut self, what: &str) -> Result<f64, LoadError> {
        match self.next() {
            None => Err(self.error_at_end(format!("expected {what}, found the end of the file"))),
            Some(t) => match t.text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self.error_at(
                    &t,
                    format!("expected {what} (a number), found '{}'", t.text),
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
                    format!("expected {what} (a whole number), found '{}'", t.text),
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
                format!("expected '{word}' {context}, found '{}'", t.text),
            )),
        }
    }
}
