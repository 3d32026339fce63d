//! Targets the muscles could not reach: a joint whose tracking error stays above a bound for
//! long enough earns one summary warning at the end of the run, not an error (some poses are
//! out of the muscles' reach). Where a contact held what the joint moves for most of that
//! time (collisions on: a pad against a pad), the warning says so instead.

use hand_model::Model;

/// The tracking error that counts as a shortfall (degrees).
pub const SHORTFALL_DEG: f32 = 5.0;

/// How long it must last to be reported (s).
pub const SHORTFALL_S: f32 = 0.25;

/// One joint's longest run above the bound so far.
#[derive(Clone, Copy, Debug, Default)]
struct Span {
    start: f32,
    end: f32,
    worst: f32,
    /// Frames in it, and those in which a contact held what the joint moves.
    frames: u32,
    in_contact: u32,
}

impl Span {
    /// Whether a contact held the joint for more than half of the span.
    fn held_by_contact(&self) -> bool {
        2 * self.in_contact > self.frames
    }
}

/// Per joint: the current run above the bound and the longest one.
pub struct Shortfall {
    current: Vec<Option<Span>>,
    longest: Vec<Option<Span>>,
}

impl Shortfall {
    /// Watches `joints` joints.
    pub fn new(joints: usize) -> Self {
        Self {
            current: vec![None; joints],
            longest: vec![None; joints],
        }
    }

    /// One frame's angles and targets (radians) at `time`, and per joint whether a contact
    /// holds what it moves.
    pub fn observe(&mut self, time: f32, angles: &[f32], targets: &[f32], in_contact: &[bool]) {
        for (j, (q, target)) in angles.iter().zip(targets).enumerate() {
            let error = (q - target).to_degrees().abs();
            if error > SHORTFALL_DEG {
                let span = self.current[j].get_or_insert(Span {
                    start: time,
                    end: time,
                    ..Span::default()
                });
                span.end = time;
                span.worst = span.worst.max(error);
                span.frames += 1;
                span.in_contact += u32::from(in_contact.get(j).copied().unwrap_or(false));
                let longest = &mut self.longest[j];
                if longest.is_none_or(|l| span.end - span.start >= l.end - l.start) {
                    *longest = Some(*span);
                }
            } else {
                self.current[j] = None;
            }
        }
    }

    /// One line per joint whose error stayed above the bound for longer than the minimum.
    pub fn warnings(&self, model: &Model) -> Vec<String> {
        model
            .joints()
            .zip(&self.longest)
            .filter_map(|((_, j), span)| {
                let s = (*span)?;
                (s.end - s.start > SHORTFALL_S).then(|| {
                    let what = if s.held_by_contact() {
                        format!("a contact held `{}` off its target", j.name)
                    } else {
                        format!("the muscles could not hold `{}` on target", j.name)
                    };
                    format!(
                        "{what} from {:.2} s to {:.2} s (largest error {:.1} degrees)",
                        s.start, s.end, s.worst
                    )
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::Shortfall;

    #[test]
    fn a_shortfall_a_contact_holds_says_so() {
        let model = hand_model::hand25_model().unwrap();
        let n = model.dof();
        let mut watch = Shortfall::new(n);
        let targets = vec![0.0; n];
        let mut angles = vec![0.0; n];
        angles[0] = 10f32.to_radians();
        angles[1] = 10f32.to_radians();
        let mut in_contact = vec![false; n];
        in_contact[1] = true;
        // Half a second off target at 24 frames a second.
        for frame in 0..12 {
            watch.observe(frame as f32 / 24.0, &angles, &targets, &in_contact);
        }
        let warnings = watch.warnings(&model);
        assert_eq!(warnings.len(), 2, "{warnings:?}");
        assert!(
            warnings[0].starts_with("the muscles could not hold `forearm.pronation` on target"),
            "{}",
            warnings[0]
        );
        assert!(
            warnings[1].starts_with("a contact held `wrist.flexion` off its target from 0.00 s"),
            "{}",
            warnings[1]
        );
    }
}
