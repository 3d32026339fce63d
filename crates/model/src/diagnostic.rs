//! Errors that point into a YAML file: file, line, column, field and what would be valid.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde_saphyr::{Location, Spanned};

/// Where in a source file something was found (1-based line and column).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SourcePos {
    /// 1-based line, 0 when unknown.
    pub line: u64,
    /// 1-based column, 0 when unknown.
    pub column: u64,
}

impl SourcePos {
    /// The position of a span-tracked value.
    pub fn of<T>(spanned: &Spanned<T>) -> Self {
        Self::from_location(&spanned.referenced)
    }

    fn from_location(location: &Location) -> Self {
        Self {
            line: location.line(),
            column: location.column(),
        }
    }
}

/// An error in a YAML input file, naming the file, the position and the field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// The file the input came from (a label such as `<embedded model>` for built-in data).
    pub file: PathBuf,
    /// Where in the file, when known.
    pub pos: SourcePos,
    /// The dotted path of the offending field, e.g. `muscles[3].points`.
    pub field: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl InputError {
    /// An error at `pos` in `file`, about `field`.
    pub fn new(
        file: &Path,
        pos: SourcePos,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.to_path_buf(),
            pos,
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.pos.line > 0 {
            write!(f, ":{}:{}", self.pos.line, self.pos.column)?;
        }
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for InputError {}

/// Deserializes YAML `text` read from `file`, turning syntax and type errors into an
/// [`InputError`] with line, column and (where the parser knows it) field.
pub fn parse_yaml<T: DeserializeOwned>(file: &Path, text: &str) -> Result<T, InputError> {
    // The default options carry serde-saphyr's budgets against hostile input.
    serde_saphyr::from_str_with_options(text, serde_saphyr::Options::default()).map_err(|e| {
        let pos = e
            .location()
            .map(|l| SourcePos::from_location(&l))
            .unwrap_or_default();
        let message = e.without_snippet().to_string();
        InputError::new(file, pos, field_from_message(&message), tidy(&message))
    })
}

/// serde names the offending field in its messages as "missing field `x`" or
/// "unknown field `x`"; pull it out so every error names its field the same way.
fn field_from_message(message: &str) -> String {
    for marker in ["missing field `", "unknown field `", "duplicate field `"] {
        if let Some(start) = message.find(marker) {
            let rest = &message[start + marker.len()..];
            if let Some(end) = rest.find('`') {
                return rest[..end].to_string();
            }
        }
    }
    String::new()
}

/// The parser's message without its own location suffix, on one line.
fn tidy(message: &str) -> String {
    let first = message.lines().next().unwrap_or(message).trim();
    match first.find(" at line ") {
        Some(i) => first[..i].to_string(),
        None => first.to_string(),
    }
}

/// The closest names to `unknown` among `candidates` (edit distance), for "did you mean".
pub fn closest<'a>(unknown: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .map(|c| (edit_distance(unknown, c), c))
        .collect();
    scored.sort();
    let best = scored.first().map_or(0, |s| s.0);
    scored
        .into_iter()
        .take_while(|(d, _)| *d <= best + 1)
        .take(3)
        .map(|(_, c)| c)
        .collect()
}

/// A "did you mean" sentence for an unknown name, or a hint when nothing is close.
pub fn suggestion<'a>(unknown: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let near = closest(unknown, candidates);
    if near.is_empty() {
        String::new()
    } else {
        format!(" (did you mean {}?)", quoted_list(&near))
    }
}

/// `a`, `b` or `c`.
pub fn quoted_list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.len() {
        0 => String::new(),
        1 => quoted[0].clone(),
        n => format!("{} or {}", quoted[..n - 1].join(", "), quoted[n - 1]),
    }
}

/// Levenshtein distance over chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_near_names() {
        let names = ["index.flexors", "index.extensors", "middle.flexors"];
        assert_eq!(closest("index.flexor", names), vec!["index.flexors"]);
        assert!(suggestion("index.flexor", names).contains("`index.flexors`"));
    }

    #[test]
    fn display_names_file_line_and_field() {
        let e = InputError::new(
            Path::new("a.yaml"),
            SourcePos { line: 3, column: 5 },
            "fps",
            "must be positive",
        );
        assert_eq!(e.to_string(), "a.yaml:3:5: field `fps`: must be positive");
    }
}
