//! `--frames LIST`: the frames a render-farm manager hands one job, in the forms they write:
//! `24-47` and `3,5-10,47-96` (Flamenco chunks, Blender), `1-100x5` (every fifth: Deadline).
//! Frame numbers are the clip's own, from 0 at t = 0, as the file names number them.

use std::collections::BTreeSet;

use hand_model::diagnostic::quote;

/// The frames to render, in order, each once.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameList(Vec<usize>);

impl FrameList {
    /// Every frame of a clip of `count` frames.
    pub fn all(count: usize) -> Self {
        Self((0..count).collect())
    }

    /// Parses `text` for a clip of `count` frames; the error says what is wrong and what
    /// would be valid.
    pub fn parse(text: &str, count: usize) -> Result<Self, String> {
        let last = count.checked_sub(1).ok_or("the clip has no frames")?;
        let mut frames = BTreeSet::new();
        // Messages quote at most a line's worth of the list.
        let shown = quote(text);
        for part in text.split(',').map(str::trim) {
            let bad = |why: &str| {
                format!(
                    "`{}` in --frames {shown:?} {why}: give frames, ranges and steps such as \
                     `0-23`, `3,5-10` or `0-96x4`, within 0-{last}",
                    quote(part)
                )
            };
            if part.is_empty() {
                return Err(bad("is empty"));
            }
            // A whole number, told apart from one too large to be any frame or step.
            let whole = |s: &str, what: &str, not_one: &str| {
                s.trim().parse::<usize>().map_err(|e| match e.kind() {
                    std::num::IntErrorKind::PosOverflow => {
                        bad(&format!("has a {what} larger than any clip"))
                    }
                    _ => bad(not_one),
                })
            };
            let (range, step) = match part.split_once('x') {
                Some((r, s)) => (r, whole(s, "step", "has no whole step")?),
                None => (part, 1),
            };
            if step == 0 {
                return Err(bad("steps by 0"));
            }
            let number = |s: &str| whole(s, "frame number", "is not a frame number");
            let (first, end) = match range.split_once('-') {
                Some((a, b)) => (number(a)?, number(b)?),
                None => {
                    let n = number(range)?;
                    (n, n)
                }
            };
            if first > end {
                return Err(bad("runs backwards"));
            }
            if end > last {
                return Err(format!(
                    "--frames {shown:?} asks for frame {end}, but the clip's frames are 0-{last}"
                ));
            }
            frames.extend((first..=end).step_by(step));
        }
        Ok(Self(frames.into_iter().collect()))
    }

    /// Whether frame `index` is listed.
    pub fn contains(&self, index: usize) -> bool {
        self.0.binary_search(&index).is_ok()
    }

    /// The last frame listed, if any.
    pub fn last(&self) -> Option<usize> {
        self.0.last().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl FrameList {
        fn frames(&self) -> &[usize] {
            &self.0
        }
    }

    #[test]
    fn reads_the_render_farm_forms() {
        assert_eq!(
            FrameList::parse("24-27", 100).unwrap().frames(),
            [24, 25, 26, 27]
        );
        assert_eq!(
            FrameList::parse("3,5-7,47-48", 100).unwrap().frames(),
            [3, 5, 6, 7, 47, 48]
        );
        assert_eq!(
            FrameList::parse("1-20x5", 100).unwrap().frames(),
            [1, 6, 11, 16]
        );
        assert_eq!(
            FrameList::parse(" 9 , 2-3 ,2", 10).unwrap().frames(),
            [2, 3, 9]
        );
        assert_eq!(FrameList::all(3).frames(), [0, 1, 2]);
    }

    #[test]
    fn rejects_what_is_not_a_frame_list() {
        for (text, says) in [
            ("", "is empty"),
            ("1,,2", "is empty"),
            ("a-3", "is not a frame number"),
            ("5-2", "runs backwards"),
            ("0-9x0", "steps by 0"),
            ("0-9x-1", "has no whole step"),
            ("-3", "is not a frame number"),
            ("x99999999999999999999", "step larger than any clip"),
            ("99999999999999999999", "frame number larger than any clip"),
            ("0-100", "the clip's frames are 0-49"),
        ] {
            let e = FrameList::parse(text, 50).unwrap_err();
            assert!(e.contains(says), "{text:?}: {e}");
        }
    }
}
