//! The Radiance scene grammar's words and primitives.
//!
//! A scene file is a sequence of primitives
//!
//! ```text
//! modifier type identifier
//! N  string1 ... stringN
//! M  integer1 ... integerM
//! K  real1 ... realK
//! ```
//!
//! with words separated by any white space (newlines included: generators
//! such as genbox and xform spread the arguments over several lines). Between
//! primitives, `#` starts a comment to the end of the line and `!` a command
//! line whose output Radiance would read; skyband never runs a command, so
//! it is refused. An `alias` primitive has no argument lists
//! (`modifier alias identifier reference`). String arguments may be quoted
//! with double quotes.

use crate::import::ImportProblem;

/// One primitive, with the line each part starts on.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Primitive {
    pub line: usize,
    pub modifier: String,
    pub kind: String,
    pub identifier: String,
    pub strings: Vec<String>,
    pub integers: Vec<i64>,
    pub reals: Vec<f64>,
    /// The reference of an `alias`.
    pub alias_of: Option<String>,
}

/// A word and its 1-based line.
struct Word<'t> {
    text: &'t str,
    line: usize,
}

/// Splits a scene file into primitives.
pub(crate) fn primitives(text: &str) -> Result<Vec<Primitive>, ImportProblem> {
    let mut lexer = Lexer {
        text,
        pos: 0,
        line: 1,
    };
    let mut out = Vec::new();
    while let Some(first) = lexer.primitive_start()? {
        out.push(lexer.primitive(first)?);
    }
    Ok(out)
}

struct Lexer<'t> {
    text: &'t str,
    pos: usize,
    line: usize,
}

impl<'t> Lexer<'t> {
    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        if c == '\n' {
            self.line += 1;
        }
        Some(c)
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.bump();
        }
    }

    fn rest_of_line(&mut self) -> &'t str {
        let start = self.pos;
        while self.peek().is_some_and(|c| c != '\n') {
            self.bump();
        }
        &self.text[start..self.pos]
    }

    /// The next word: up to white space, or a double-quoted string.
    fn word(&mut self) -> Option<Word<'t>> {
        self.skip_space();
        let line = self.line;
        if self.peek()? == '"' {
            self.bump();
            let start = self.pos;
            while self.peek().is_some_and(|c| c != '"') {
                self.bump();
            }
            let text = &self.text[start..self.pos];
            self.bump();
            return Some(Word { text, line });
        }
        let start = self.pos;
        while self.peek().is_some_and(|c| !c.is_whitespace()) {
            self.bump();
        }
        Some(Word {
            text: &self.text[start..self.pos],
            line,
        })
    }

    /// The first word of the next primitive, past comments; an error at a
    /// command line.
    fn primitive_start(&mut self) -> Result<Option<Word<'t>>, ImportProblem> {
        loop {
            self.skip_space();
            match self.peek() {
                None => return Ok(None),
                Some('#') => {
                    self.rest_of_line();
                }
                Some('!') => {
                    let line = self.line;
                    let command = self.rest_of_line().trim();
                    return Err(ImportProblem::line(
                        line,
                        format!(
                            "command line `{command}` refused: skyband never runs commands \
                             (run it yourself, e.g. `{} > part.rad`, and name the result)",
                            command.trim_start_matches('!').trim()
                        ),
                    ));
                }
                Some(_) => return Ok(self.word()),
            }
        }
    }

    fn primitive(&mut self, first: Word<'t>) -> Result<Primitive, ImportProblem> {
        let line = first.line;
        let modifier = first.text.to_owned();
        let ends_early =
            |what: &str| ImportProblem::line(line, format!("the primitive ends before its {what}"));
        let kind = self
            .word()
            .ok_or_else(|| ends_early("type"))?
            .text
            .to_owned();
        let identifier = self
            .word()
            .ok_or_else(|| ends_early("identifier"))?
            .text
            .to_owned();
        let mut p = Primitive {
            line,
            modifier,
            kind,
            identifier,
            strings: Vec::new(),
            integers: Vec::new(),
            reals: Vec::new(),
            alias_of: None,
        };
        if p.kind == "alias" {
            p.alias_of = Some(
                self.word()
                    .ok_or_else(|| ends_early("reference"))?
                    .text
                    .to_owned(),
            );
            return Ok(p);
        }
        let n = self.count(&p, "string")?;
        for _ in 0..n {
            p.strings.push(self.argument(&p, "string")?.to_owned());
        }
        let n = self.count(&p, "integer")?;
        for _ in 0..n {
            let w = self.argument(&p, "integer")?;
            p.integers.push(w.parse().map_err(|_| {
                ImportProblem::line(
                    self.line,
                    format!(
                        "{} {}: integer argument {w:?} is not an integer",
                        p.kind, p.identifier
                    ),
                )
            })?);
        }
        let n = self.count(&p, "real")?;
        for _ in 0..n {
            let w = self.argument(&p, "real")?;
            let v: f64 = w.parse().map_err(|_| {
                ImportProblem::line(
                    self.line,
                    format!(
                        "{} {}: real argument {w:?} is not a number",
                        p.kind, p.identifier
                    ),
                )
            })?;
            if !v.is_finite() {
                return Err(ImportProblem::line(
                    self.line,
                    format!(
                        "{} {}: real argument {w:?} is not finite",
                        p.kind, p.identifier
                    ),
                ));
            }
            p.reals.push(v);
        }
        Ok(p)
    }

    /// An argument count; `what` names the list.
    fn count(&mut self, p: &Primitive, what: &str) -> Result<usize, ImportProblem> {
        let w = self.word().ok_or_else(|| {
            ImportProblem::line(
                p.line,
                format!(
                    "{} {}: the file ends before the number of {what} arguments",
                    p.kind, p.identifier
                ),
            )
        })?;
        w.text.parse::<usize>().map_err(|_| {
            ImportProblem::line(
                w.line,
                format!(
                    "{} {}: expected the number of {what} arguments, found {:?}",
                    p.kind, p.identifier, w.text
                ),
            )
        })
    }

    fn argument(&mut self, p: &Primitive, what: &str) -> Result<&'t str, ImportProblem> {
        self.word().map(|w| w.text).ok_or_else(|| {
            ImportProblem::line(
                p.line,
                format!(
                    "{} {}: the file ends inside its {what} arguments",
                    p.kind, p.identifier
                ),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn genbox_style_multiline_arguments() {
        // As genbox and xform write them: counts and numbers on their own
        // lines, tabs and runs of spaces.
        let text = "# genbox wall room 4 3 2.7\n\nwall polygon room.1540\n0\n0\n12\t 0 0 0\n\t\t0 3 0\n  3 0\n 0   0\n\t0 2.7\n";
        let p = primitives(text).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].line, 3);
        assert_eq!(
            (p[0].modifier.as_str(), p[0].kind.as_str()),
            ("wall", "polygon")
        );
        assert_eq!(p[0].reals.len(), 12);
        assert_eq!(p[0].reals[4], 3.0);
    }

    #[test]
    fn alias_quotes_and_errors() {
        let p = primitives("void alias a b\nvoid plastic \"x\" 0 0 5 .5 .5 .5 0 0\n").unwrap();
        assert_eq!(p[0].alias_of.as_deref(), Some("b"));
        assert_eq!(p[1].identifier, "x");
        let e = primitives("\n\n!xform -t 1 0 0 box.rad\n").unwrap_err();
        assert_eq!(e.place, crate::import::Place::Line(3));
        assert!(e.message.contains("never runs"), "{}", e.message);
        let e = primitives("void plastic p\n0 0 5 .5 .5\n").unwrap_err();
        assert!(e.message.contains("ends inside"), "{}", e.message);
        let e = primitives("void plastic p\n0 0\nfive 1\n").unwrap_err();
        assert_eq!(e.place, crate::import::Place::Line(3));
    }
}
