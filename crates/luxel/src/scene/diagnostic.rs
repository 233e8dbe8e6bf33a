//! Scene errors that point at the file, line and column, say what is wrong
//! and what would be right.

use std::fmt;

/// One problem found in a scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// 1-based line and column (in characters), if the problem has a place.
    pub position: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
    /// What would be right, when it can be said.
    pub help: Option<String>,
    /// The source line and the width of the marked part, for display.
    snippet: Option<(String, usize)>,
}

impl Diagnostic {
    /// A problem at byte range `span` of `source`.
    #[must_use]
    pub fn at(source: &str, span: std::ops::Range<usize>, message: String, help: Option<String>) -> Self {
        let start = span.start.min(source.len());
        let start = floor_char_boundary(source, start);
        let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = source[start..].find('\n').map_or(source.len(), |i| start + i);
        let line_no = source[..start].matches('\n').count() + 1;
        let column = source[line_start..start].chars().count() + 1;
        let line = source[line_start..line_end].trim_end_matches('\r').to_string();
        let end = floor_char_boundary(source, span.end.clamp(start, line_end.max(start)));
        let width = source[start..end].chars().count().max(1);
        Self { position: Some((line_no, column)), message, help, snippet: Some((line, width)) }
    }

    /// A problem at a known line and column, without the source text.
    #[must_use]
    pub fn at_line(line: usize, column: usize, message: String, help: Option<String>) -> Self {
        Self { position: Some((line, column)), message, help, snippet: None }
    }

    /// A problem with no place in the file (a missing file, say).
    #[must_use]
    pub fn general(message: String, help: Option<String>) -> Self {
        Self { position: None, message, help, snippet: None }
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A scene that could not be read: every problem found, with the file name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file (as the user named it).
    pub file: String,
    /// The problems, in file order.
    pub diagnostics: Vec<Diagnostic>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                write!(f, "\n\n")?;
            }
            match d.position {
                Some((line, col)) => write!(f, "error: {}:{line}:{col}: {}", self.file, d.message)?,
                None => write!(f, "error: {}: {}", self.file, d.message)?,
            }
            if let (Some((line, col)), Some((text, width))) = (d.position, &d.snippet) {
                let gutter = line.to_string().len();
                let pad = " ".repeat(gutter);
                let (text, col, width) = window(text, col, *width);
                let lead: String = text.chars().take(col - 1).map(|c| if c == '\t' { '\t' } else { ' ' }).collect();
                write!(f, "\n{pad} |\n{line} | {text}\n{pad} | {lead}{}", "^".repeat(width))?;
            }
            if let Some(help) = &d.help {
                write!(f, "\n  help: {help}")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// The most characters of a source line an error shows.
const SNIPPET: usize = 100;

/// At most [`SNIPPET`] characters of `text` around column `col` (1-based)
/// and the marked `width`, cut ends shown as `…`; with the column and width
/// in the cut text.
fn window(text: &str, col: usize, width: usize) -> (String, usize, usize) {
    let chars: Vec<char> = text.chars().collect();
    if chars.len() <= SNIPPET {
        return (text.to_string(), col, width);
    }
    let width = width.min(SNIPPET - 20);
    let start = (col - 1).saturating_sub(20).min(chars.len().saturating_sub(SNIPPET));
    let end = (start + SNIPPET).min(chars.len());
    let mut out: String = chars[start..end].iter().collect();
    let mut col = col - start;
    if start > 0 {
        out.insert(0, '…');
        col += 1;
    }
    if end < chars.len() {
        out.push('…');
    }
    (out, col, width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_line_is_shown_only_around_the_error() {
        let src = format!("a = \"{}\"\nwidth = 1", "x".repeat(10_000));
        let e = SceneError { file: "f.toml".into(), diagnostics: vec![Diagnostic::at(&src, 4..10_006, "bad".into(), None)] };
        let text = e.to_string();
        assert!(text.len() < 600, "{} characters: {text}", text.len());
        assert!(text.contains('…') && text.contains("^^^"), "{text}");
        let tail = format!("b = 1\nc = {}z", "y".repeat(5000));
        let e = SceneError { file: "f.toml".into(), diagnostics: vec![Diagnostic::at(&tail, tail.len() - 1..tail.len(), "here".into(), None)] };
        let text = e.to_string();
        // The mark still points at the `z`.
        let lines: Vec<&str> = text.lines().collect();
        let (code, mark) = (lines[2], lines[3]);
        assert_eq!(code.chars().nth(mark.chars().position(|c| c == '^').unwrap()), Some('z'), "{text}");
    }

    #[test]
    fn positions_are_one_based_characters() {
        let src = "a = 1\nbé = 2\n";
        let at = src.find('=').unwrap();
        assert_eq!(Diagnostic::at(src, at..at + 1, "x".into(), None).position, Some((1, 3)));
        let at = src.rfind('=').unwrap();
        let d = Diagnostic::at(src, at..at + 1, "bad".into(), Some("fix".into()));
        assert_eq!(d.position, Some((2, 4)));
        let shown = SceneError { file: "s.toml".into(), diagnostics: vec![d] }.to_string();
        assert!(shown.starts_with("error: s.toml:2:4: bad"), "{shown}");
        assert!(shown.contains("2 | bé = 2") && shown.contains("help: fix"), "{shown}");
    }
}
