//! Errors that point into a YAML file: file, line, column, field and what would be valid.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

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

/// What kind of problem an [`InputError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum InputErrorKind {
    /// The file could not be read.
    Io,
    /// Not well-formed YAML.
    Syntax,
    /// A value of the wrong type or shape (a list where a number belongs ...).
    Type,
    /// A key the format does not have.
    UnknownField,
    /// A required key is missing.
    MissingField,
    /// A key given twice.
    DuplicateField,
    /// A name that does not refer to anything (a muscle, joint, bone ...).
    UnknownName,
    /// A name defined twice.
    DuplicateName,
    /// A number outside its valid range.
    OutOfRange,
    /// The input exceeds a size limit (frames, nesting, length).
    Limit,
    /// Any other invalid value.
    Invalid,
}

/// An error in an input file, naming the file, the position and the field.
#[derive(Clone, Debug)]
pub struct InputError {
    /// What kind of problem it is.
    pub kind: InputErrorKind,
    /// The file the input came from (a label such as `<embedded model>` for built-in data).
    pub file: PathBuf,
    /// Where in the file, when known.
    pub pos: SourcePos,
    /// The dotted path of the offending field, e.g. `muscles[3].points`.
    pub field: String,
    /// What is wrong and what would be valid.
    pub message: String,
    /// The underlying error, if another library's error caused this one.
    source: Option<Arc<dyn std::error::Error + Send + Sync>>,
}

impl InputError {
    /// An error of kind [`InputErrorKind::Invalid`] at `pos` in `file`, about `field`.
    pub fn new(
        file: &Path,
        pos: SourcePos,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            kind: InputErrorKind::Invalid,
            file: file.to_path_buf(),
            pos,
            field: field.into(),
            message: message.into(),
            source: None,
        }
    }

    /// The same error, of `kind`.
    pub fn kind(mut self, kind: InputErrorKind) -> Self {
        self.kind = kind;
        self
    }

    /// The same error, caused by `source`.
    pub fn caused_by(mut self, source: impl std::error::Error + Send + Sync + 'static) -> Self {
        self.source = Some(Arc::new(source));
        self
    }

    /// A file that could not be read, as an error naming it.
    pub fn unreadable(file: &Path, what: &str, e: std::io::Error) -> Self {
        // The reason is the source, which error chains print after this message.
        Self::new(
            file,
            SourcePos::default(),
            "",
            format!("cannot read the {what}"),
        )
        .kind(InputErrorKind::Io)
        .caused_by(e)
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

impl std::error::Error for InputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

/// A value as quoted in a message: at most [`QUOTE_LIMIT`] characters, with an ellipsis
/// and the full length when cut, so a huge input is not echoed whole.
pub fn quote(value: &str) -> String {
    let count = value.chars().count();
    if count <= QUOTE_LIMIT {
        return value.to_string();
    }
    let head: String = value.chars().take(QUOTE_LIMIT - 3).collect();
    format!("{head}... ({count} characters)")
}

/// The most characters of an input value that a message quotes.
pub const QUOTE_LIMIT: usize = 80;

/// The largest input file read (bytes): a scene is a few kilobytes, the thesis model about
/// 200 KB, so anything this large is the wrong file, and reading stops here.
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;

/// Why [`open_regular`] opened nothing.
#[derive(Debug)]
pub enum OpenRegularError {
    /// The file system's own error (the file does not exist, no permission ...).
    Io(std::io::Error),
    /// The path names a directory.
    Directory,
    /// The path names something else that is not a regular file (a FIFO, socket or device).
    NotRegular,
}

/// Opens `path` for reading if it leads to a regular file. The type is checked before
/// opening: opening a FIFO waits for a writer, and a device may never end.
pub fn open_regular(path: &Path) -> Result<std::fs::File, OpenRegularError> {
    let kind = std::fs::metadata(path).map_err(OpenRegularError::Io)?;
    if kind.is_dir() {
        return Err(OpenRegularError::Directory);
    }
    if !kind.is_file() {
        return Err(OpenRegularError::NotRegular);
    }
    std::fs::File::open(path).map_err(OpenRegularError::Io)
}

/// Reads a UTF-8 text file of at most [`MAX_INPUT_BYTES`]; `what` names it in errors
/// ("scene file", "model file"). Anything but a regular file is refused unopened.
pub fn read_text(path: &Path, what: &str) -> Result<String, InputError> {
    let it = match open_regular(path) {
        Ok(file) => Ok(file),
        Err(OpenRegularError::Io(e)) => return Err(InputError::unreadable(path, what, e)),
        Err(OpenRegularError::Directory) => Err("a directory"),
        Err(OpenRegularError::NotRegular) => Err("not a regular file (a FIFO, socket or device?)"),
    };
    let file = it.map_err(|it| {
        InputError::new(
            path,
            SourcePos::default(),
            "",
            format!("the {what} is {it}: give the path of a file"),
        )
        .kind(InputErrorKind::Io)
    })?;
    let Some(bytes) =
        read_capped(file, MAX_INPUT_BYTES).map_err(|e| InputError::unreadable(path, what, e))?
    else {
        return Err(InputError::new(
            path,
            SourcePos::default(),
            "",
            format!(
                "the {what} is larger than {} MB: is this the right file?",
                MAX_INPUT_BYTES / (1024 * 1024)
            ),
        )
        .kind(InputErrorKind::Limit));
    };
    String::from_utf8(bytes).map_err(|e| {
        InputError::new(
            path,
            SourcePos::default(),
            "",
            format!(
                "the {what} is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
        .kind(InputErrorKind::Syntax)
    })
}

/// Everything `reader` holds, if that is at most `limit` bytes (`None` if more: reading stops
/// one byte past the limit, so a device that never ends is no trouble).
pub fn read_capped(reader: impl std::io::Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    reader.take(limit + 1).read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= limit).then_some(bytes))
}

/// Deserializes YAML `text` read from `file`, turning syntax and type errors into an
/// [`InputError`] with line, column, field and what would be valid, in the program's own
/// words rather than the parser's.
pub fn parse_yaml<T: DeserializeOwned>(file: &Path, text: &str) -> Result<T, InputError> {
    let blank = |l: &str| l.trim().is_empty() || l.trim_start().starts_with('#');
    if text.lines().all(blank) {
        return Err(InputError::new(
            file,
            SourcePos::default(),
            "",
            "the file is empty: it needs `key: value` entries",
        )
        .kind(InputErrorKind::Syntax));
    }
    // The default options carry serde-saphyr's budgets against hostile input.
    serde_saphyr::from_str_with_options(text, serde_saphyr::Options::default()).map_err(|e| {
        let pos = e
            .location()
            .map(|l| SourcePos::from_location(&l))
            .unwrap_or_default();
        let (kind, field, message) = explain(&e, text, pos);
        let field = if field.is_empty() {
            field_at(text, pos)
        } else {
            field
        };
        InputError::new(file, pos, field, message).kind(kind)
    })
}

/// A parser error as (kind, field if known, message).
fn explain(
    e: &serde_saphyr::Error,
    text: &str,
    pos: SourcePos,
) -> (InputErrorKind, String, String) {
    use serde_saphyr::Error as E;
    match e {
        E::AliasError { error, .. } | E::WithSnippet { error, .. } => explain(error, text, pos),
        _ => explain_value(e, text, pos).unwrap_or_else(|| explain_document(e)),
    }
}

/// An error in what a field holds (missing, unknown, of the wrong kind, out of range), as
/// (kind, field if known, message); `None` for an error in the document as a whole.
fn explain_value(
    e: &serde_saphyr::Error,
    text: &str,
    pos: SourcePos,
) -> Option<(InputErrorKind, String, String)> {
    explain_key(e).or_else(|| explain_scalar(e, text, pos))
}

/// A key missing, unknown or given twice, or a value that is none of the names allowed.
fn explain_key(e: &serde_saphyr::Error) -> Option<(InputErrorKind, String, String)> {
    use InputErrorKind as K;
    use serde_saphyr::Error as E;
    let none = String::new;
    Some(match e {
        E::SerdeMissingField { field, .. } => (
            K::MissingField,
            field.to_string(),
            format!("missing field `{field}`: it is required"),
        ),
        E::SerdeUnknownField {
            field, expected, ..
        } => (
            K::UnknownField,
            quote(field),
            format!(
                "unknown field `{}`{}; valid here: {}",
                quote(field),
                suggestion(field, expected.iter().copied()),
                quoted_list(expected)
            ),
        ),
        E::SerdeUnknownVariant {
            variant, expected, ..
        } => (
            K::Invalid,
            none(),
            format!(
                "`{}` is not one of {}",
                quote(variant),
                quoted_list(expected)
            ),
        ),
        E::DuplicateMappingKey { key, .. } => (
            K::DuplicateField,
            key.as_deref().map(quote).unwrap_or_default(),
            match key {
                Some(k) => format!("`{}` is given twice: each key may appear once", quote(k)),
                None => "a key is given twice: each key may appear once".into(),
            },
        ),
        _ => return None,
    })
}

/// A value of the wrong kind or size, out of range, or not a number.
fn explain_scalar(
    e: &serde_saphyr::Error,
    text: &str,
    pos: SourcePos,
) -> Option<(InputErrorKind, String, String)> {
    use InputErrorKind as K;
    use serde_saphyr::Error as E;
    let found = || quote(&token_at(text, pos));
    let none = String::new;
    Some(match e {
        E::InvalidScalar { ty, .. } => match too_large(&token_at(text, pos), ty) {
            Some(limit) => (
                K::OutOfRange,
                none(),
                format!("`{}` is too large: {limit}", found()),
            ),
            None => (
                K::Type,
                none(),
                format!("`{}` is not {}", found(), describe_type(ty)),
            ),
        },
        E::NonFiniteFloat { value, .. } => (
            K::OutOfRange,
            none(),
            format!("`{}` is not a finite number", quote(value)),
        ),
        E::SerdeInvalidType {
            unexpected,
            expected,
            ..
        }
        | E::SerdeInvalidValue {
            unexpected,
            expected,
            ..
        } => (
            K::Type,
            none(),
            format!(
                "found {}, expected {}",
                plain_found(unexpected),
                plain_expected(expected)
            ),
        ),
        E::SerdeInvalidLength { len, expected, .. } => (
            K::Type,
            none(),
            format!("has {len} items, expected {}", plain_expected(expected)),
        ),
        E::Unexpected { .. } if long_key_at(text, pos).is_some() => (
            K::Limit,
            none(),
            format!(
                "a key of {} characters: YAML keys (names of poses, muscles ...) may be at most \
                 {MAX_KEY_CHARS} characters long",
                long_key_at(text, pos).unwrap_or_default()
            ),
        ),
        E::Unexpected { expected, .. } => (
            K::Type,
            none(),
            format!(
                "found {}, expected {}",
                found_kind(text, pos),
                plain_expected(expected)
            ),
        ),
        _ => return None,
    })
}

/// An error in the document as a whole (its syntax, its encoding, its size), as (kind, no
/// field, message).
fn explain_document(e: &serde_saphyr::Error) -> (InputErrorKind, String, String) {
    use InputErrorKind as K;
    use serde_saphyr::Error as E;
    let none = String::new;
    match e {
        E::MultipleDocuments { .. } => (
            K::Syntax,
            none(),
            "the file holds more than one YAML document (`---`): give exactly one".into(),
        ),
        E::Eof { .. } => (
            K::Syntax,
            none(),
            "the file ends in the middle of a value".into(),
        ),
        E::InvalidUtf8Input => (K::Syntax, none(), "the file is not UTF-8 text".into()),
        E::UnknownAnchor { .. } => (
            K::Syntax,
            none(),
            "an alias (`*name`) refers to an anchor (`&name`) defined nowhere before it".into(),
        ),
        E::Budget { breach, .. } => (
            K::Limit,
            none(),
            format!(
                "the file is too large or too deeply nested to be a scene or model ({}); is this the right file?",
                describe_breach(breach)
            ),
        ),
        E::AliasReplayLimitExceeded { .. }
        | E::AliasExpansionLimitExceeded { .. }
        | E::AliasReplayStackDepthExceeded { .. }
        | E::AliasReplayCounterOverflow { .. } => (
            K::Limit,
            none(),
            "aliases expand to too much data (an alias bomb?): write the values out".into(),
        ),
        other => {
            let said = tidy(&other.to_string());
            let message = if said.contains("found a tab") {
                "a tab character: YAML indents with spaces, not tabs".to_string()
            } else if said.contains("simple key") {
                "a key must be followed by `:` on its own line, and be at most 1024 characters"
                    .to_string()
            } else {
                format!("not valid YAML here: {}", quote(&said))
            };
            (K::Syntax, none(), message)
        }
    }
}

/// The longest key YAML reads as a plain `key: value` (characters).
const MAX_KEY_CHARS: usize = 1024;

/// The length of the key that starts at `pos`, when it is longer than YAML allows.
fn long_key_at(text: &str, pos: SourcePos) -> Option<usize> {
    let line = text.lines().nth((pos.line as usize).checked_sub(1)?)?;
    let rest: String = line
        .chars()
        .skip(pos.column.saturating_sub(1) as usize)
        .collect();
    let key = rest.split_once(':')?.0.trim();
    let count = key.chars().count();
    (count > MAX_KEY_CHARS).then_some(count)
}

/// What a number written as `token` exceeds, when it is a number too large for `ty` (a
/// 20-digit integer, `1e308` where single precision is read) rather than no number at all.
fn too_large(token: &str, ty: &str) -> Option<String> {
    let digits = token.strip_prefix('+').unwrap_or(token);
    let integer = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
    let max = match ty {
        "u8" => Some(u64::from(u8::MAX)),
        "u16" => Some(u64::from(u16::MAX)),
        "u32" => Some(u64::from(u32::MAX)),
        "u64" | "usize" => Some(u64::MAX),
        _ => None,
    };
    if let (true, Some(max)) = (integer, max) {
        return Some(format!("give a whole number of at most {max}"));
    }
    // The parser names no precision ("floating point"): a number that f64 holds but that was
    // refused is one too large for f32.
    let value: f64 = token.parse().ok()?;
    let limit = if value.is_infinite() {
        "1.8e308"
    } else if value.abs() > f64::from(f32::MAX) {
        "3.4e38"
    } else {
        return None;
    };
    (ty.contains("float") || ty.starts_with('f'))
        .then(|| format!("numbers here are at most about {limit} in magnitude"))
}

/// A Rust type name as the user knows it.
fn describe_type(ty: &str) -> &'static str {
    match ty {
        t if t.contains("float") => "a number",
        t if t.contains("bool") => "true or false",
        "f32" | "f64" => "a number",
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number >= 0",
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number",
        "bool" => "true or false",
        "char" => "a single character",
        _ => "a valid value here",
    }
}

/// serde's description of what it found, in plain words.
fn plain_found(unexpected: &str) -> String {
    match unexpected {
        "map" => "a mapping".into(),
        "sequence" => "a list".into(),
        u => quote(u),
    }
}

/// serde's and the parser's descriptions of what they wanted, in plain words.
fn plain_expected(expected: &str) -> String {
    match expected {
        "mapping start" | "struct" | "a map" => "a mapping (`key: value` entries)".into(),
        "sequence start" | "a sequence" => "a list".into(),
        "string scalar" | "scalar" | "a string" => "a single value (a number or a word)".into(),
        e if e.starts_with("struct ") => "a mapping (`key: value` entries)".into(),
        e => match e
            .strip_prefix("a tuple of size ")
            .or_else(|| e.strip_prefix("an array of length "))
        {
            Some(n) => format!("a list of {n} numbers"),
            None => quote(e),
        },
    }
}

/// What kind of YAML node starts at `pos`, in words.
fn found_kind(text: &str, pos: SourcePos) -> String {
    let token = token_at(text, pos);
    match token.chars().next() {
        Some('[' | '-') => "a list".into(),
        Some('{') => "a mapping".into(),
        None => "nothing".into(),
        _ if token.contains(": ") || token.ends_with(':') => "a mapping".into(),
        _ => format!("`{}`", quote(&token)),
    }
}

/// The text of the line at `pos` from its column on, up to the end of a scalar (empty when
/// unknown).
fn token_at(text: &str, pos: SourcePos) -> String {
    if pos.line == 0 {
        return String::new();
    }
    let Some(line) = text.lines().nth(pos.line as usize - 1) else {
        return String::new();
    };
    let rest: String = line
        .chars()
        .skip(pos.column.saturating_sub(1) as usize)
        .collect();
    let rest = rest.trim();
    // A scalar ends at a flow separator or a comment.
    let end = rest
        .find([',', ']', '}', '#'])
        .filter(|_| !rest.starts_with(['[', '{']))
        .unwrap_or(rest.len());
    rest[..end].trim().to_string()
}

/// The dotted key path leading to `pos` in block-style YAML (`activations.index.flexors`),
/// read off the indentation; empty when it cannot be told.
fn field_at(text: &str, pos: SourcePos) -> String {
    if pos.line == 0 {
        return String::new();
    }
    let lines: Vec<&str> = text.lines().take(pos.line as usize).collect();
    let mut keys = Vec::new();
    let mut indent = usize::MAX;
    for (i, line) in lines.iter().enumerate().rev() {
        let trimmed = line.trim_start_matches([' ', '-']);
        let depth = line.len() - trimmed.len();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let is_error_line = i + 1 == lines.len();
        if !is_error_line && depth >= indent {
            continue;
        }
        if let Some((key, _)) = trimmed.split_once(':') {
            let key = key.trim().trim_matches(['"', '\'']);
            // On the error line itself, only a key before the error's column counts.
            // (one starting at the error's column is the key whose value is wrong).
            let before = !is_error_line || depth < pos.column as usize;
            if !key.is_empty() && !key.starts_with(['[', '{']) && before {
                keys.push(quote(key));
            }
        }
        indent = depth;
        if depth == 0 {
            break;
        }
    }
    keys.reverse();
    keys.join(".")
}

/// A budget breach in words.
fn describe_breach(breach: &serde_saphyr::budget::BudgetBreach) -> String {
    // The variants carry one count each; their Debug form is `Kind { field: n }`.
    let debug = format!("{breach:?}");
    let kind = debug.split([' ', '{']).next().unwrap_or("");
    let count: String = debug.chars().filter(char::is_ascii_digit).collect();
    let what = match kind {
        "Events" => "parser events",
        "Nodes" => "values",
        "Depth" => "levels of nesting",
        "Aliases" => "aliases",
        "Anchors" => "anchors",
        "Documents" => "documents",
        "ScalarBytes" => "bytes of text",
        "MergeKeys" => "merge keys",
        _ => "units of input",
    };
    format!("{count} {what}")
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
    fn a_capped_read_stops_one_byte_past_the_limit() {
        assert_eq!(
            read_capped(&b"abcd"[..], 4).unwrap(),
            Some(b"abcd".to_vec())
        );
        assert_eq!(read_capped(&b"abcde"[..], 4).unwrap(), None);
        // An endless source is read only to the limit.
        assert_eq!(read_capped(std::io::repeat(0), 1 << 20).unwrap(), None);
    }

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
