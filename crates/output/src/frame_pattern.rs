//! `--pattern`: how frame files are named, with Blender's `#` padding (`shot_####.png`) or
//! the printf form ffmpeg reads (`shot_%04d.png`).

use hand_model::diagnostic::quote;

use crate::file::PARTIAL_SUFFIX;

/// A frame file name: a prefix, the frame number padded to a width, a suffix. Two patterns
/// are equal when they name the same files (`f_##.png` and `f_%02d.png` are).
#[derive(Clone, Debug)]
pub struct FramePattern {
    prefix: String,
    width: usize,
    suffix: String,
    /// The pattern as the user wrote it.
    written: String,
}

impl PartialEq for FramePattern {
    fn eq(&self, other: &Self) -> bool {
        (&self.prefix, self.width, &self.suffix) == (&other.prefix, other.width, &other.suffix)
    }
}

impl Eq for FramePattern {}

/// The longest file name most file systems hold (bytes; Linux's `NAME_MAX`).
const MAX_FILE_NAME_BYTES: usize = 255;

/// Digits in the largest frame number a scene may have (`scene::MAX_FRAMES`, a million).
const MAX_FRAME_DIGITS: usize = 7;

/// The pattern frames get without `--pattern`.
pub const DEFAULT_PATTERN: &str = "frame_####.png";

impl Default for FramePattern {
    fn default() -> Self {
        Self::parse(DEFAULT_PATTERN).expect("the default pattern parses")
    }
}

impl FramePattern {
    /// Parses a pattern; the error says what would be valid.
    pub fn parse(text: &str) -> Result<Self, String> {
        let valid = "give one run of `#` or one `%0Nd`, and end in `.png`, as in \
                     `shot_####.png` or `shot_%04d.png`";
        // Messages quote at most a line's worth of the pattern.
        let shown = quote(text);
        if text.chars().any(char::is_control) {
            return Err(format!(
                "--pattern {shown:?} holds a control character (a newline, a tab ...): {valid}"
            ));
        }
        if text.contains(['/', '\\']) || text.starts_with('.') {
            return Err(format!(
                "--pattern {shown:?} must be a file name (frames go into -o DIR): {valid}"
            ));
        }
        if !text.ends_with(".png") {
            return Err(format!("--pattern {shown:?} does not end in .png: {valid}"));
        }
        let (prefix, width, suffix) = if let Some(start) = text.find('#') {
            let run = text[start..].bytes().take_while(|&b| b == b'#').count();
            (&text[..start], run, &text[start + run..])
        } else if let Some(start) = text.find('%') {
            let rest = &text[start + 1..];
            let end = rest
                .find('d')
                .ok_or(format!("--pattern {shown:?}: {valid}"))?;
            let spec = &rest[..end];
            let width = if spec.is_empty() {
                1
            } else if spec.starts_with('0') && spec.len() > 1 {
                spec[1..]
                    .parse::<usize>()
                    .map_err(|_| format!("--pattern {shown:?}: {valid}"))?
            } else {
                return Err(format!("--pattern {shown:?}: {valid}"));
            };
            (&text[..start], width, &rest[end + 1..])
        } else {
            return Err(format!("--pattern {shown:?} has no frame number: {valid}"));
        };
        if suffix.contains(['#', '%']) || prefix.contains('%') {
            return Err(format!(
                "--pattern {shown:?} has two frame numbers: {valid}"
            ));
        }
        if !(1..=9).contains(&width) {
            return Err(format!(
                "--pattern {shown:?} pads to {width} digits: use 1 to 9"
            ));
        }
        // The longest name this pattern gives (a million frames' numbers, while written with
        // its `.partial` suffix) must fit a file name on common file systems.
        let longest =
            prefix.len() + width.max(MAX_FRAME_DIGITS) + suffix.len() + PARTIAL_SUFFIX.len();
        if longest > MAX_FILE_NAME_BYTES {
            return Err(format!(
                "--pattern {shown:?} gives file names of up to {longest} bytes (with `.partial` \
                 while written); file systems hold at most {MAX_FILE_NAME_BYTES}: shorten it"
            ));
        }
        Ok(Self {
            prefix: prefix.to_owned(),
            width,
            suffix: suffix.to_owned(),
            written: text.to_owned(),
        })
    }

    /// The file name of frame `index`.
    pub fn name(&self, index: usize) -> String {
        format!(
            "{}{index:0width$}{}",
            self.prefix,
            self.suffix,
            width = self.width
        )
    }

    /// Whether `name` is a file name this pattern gives some frame.
    pub fn matches(&self, name: &str) -> bool {
        name.strip_prefix(&self.prefix)
            .and_then(|n| n.strip_suffix(&self.suffix))
            .is_some_and(|d| d.len() >= self.width && d.bytes().all(|b| b.is_ascii_digit()))
    }

    /// The pattern as ffmpeg's image reader writes it (`frame_%04d.png`).
    pub fn printf(&self) -> String {
        format!("{}%0{}d{}", self.prefix, self.width, self.suffix)
    }

    /// The pattern as the user wrote it (`frame_####.png` by default), which the manifest
    /// records.
    pub fn as_written(&self) -> &str {
        &self.written
    }

    /// `text` in the printf form when it is a pattern, else as it is: how two manifests'
    /// patterns are compared.
    pub fn normalised(text: &str) -> String {
        Self::parse(text).map_or_else(|_| text.to_owned(), |p| p.printf())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_frames_as_blender_and_ffmpeg_do() {
        let blender = FramePattern::parse("shot_####.png").unwrap();
        assert_eq!(blender.name(7), "shot_0007.png");
        assert_eq!(blender.name(12345), "shot_12345.png");
        let ffmpeg = FramePattern::parse("take2-%05d.png").unwrap();
        assert_eq!(ffmpeg.name(42), "take2-00042.png");
        assert_eq!(FramePattern::parse("f%d.png").unwrap().name(3), "f3.png");
        assert_eq!(FramePattern::default().name(0), "frame_0000.png");
        assert_eq!(blender.printf(), "shot_%04d.png");
        assert!(blender.matches("shot_0012.png") && !blender.matches("shot_12.png"));
        assert!(!blender.matches("shot_00a2.png") && !blender.matches("other_0001.png"));
    }

    #[test]
    fn rejects_unusable_patterns() {
        for (text, says) in [
            ("shot.png", "no frame number"),
            ("shot_####.jpg", "does not end in .png"),
            ("out/shot_####.png", "must be a file name"),
            ("a_##_b_##.png", "two frame numbers"),
            ("a_%4d.png", "%0Nd"),
            ("a_%s.png", "%0Nd"),
            ("a_##########.png", "1 to 9"),
        ] {
            let e = FramePattern::parse(text).unwrap_err();
            assert!(e.contains(says), "{text:?}: {e}");
        }
    }

    #[test]
    fn rejects_names_no_file_system_holds_and_quotes_them_short() {
        let e = FramePattern::parse("shot\n_####.png").unwrap_err();
        assert!(e.contains("control character"), "{e}");
        // 240 + 7 digits + 4 + 8 (`.partial`) = 259 bytes > 255.
        let long = format!("{}####.png", "x".repeat(240));
        let e = FramePattern::parse(&long).unwrap_err();
        assert!(e.contains("shorten it") && e.len() < 400, "{e}");
        assert!(FramePattern::parse(&format!("{}####.png", "x".repeat(236))).is_ok());
        let huge = format!("{}.jpg", "y".repeat(5000));
        assert!(FramePattern::parse(&huge).unwrap_err().len() < 400);
    }
}
