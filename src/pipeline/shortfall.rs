//! Targets the muscles could not reach: a joint whose tracking error stays above a bound for
//! long enough earns one summary warning at the end of the run, not an error (the model has
//! no intrinsic hand muscles, so some poses are out of reach).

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

    /// One frame's angles and targets (radians) at `time`.
    pub fn observe(&mut self, time: f32, angles: &[f32], targets: &[f32]) {
        for (j, (q, target)) in angles.iter().zip(targets).enumerate() {
            let error = (q - target).to_degrees().abs();
            if error > SHORTFALL_DEG {
                let span = self.current[j].get_or_insert(Span {
                    start: time,
                    end: time,
                    worst: 0.0,
                });
                span.end = time;
                span.worst = span.worst.max(error);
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
                    format!(
                        "the muscles could not hold `{}` on target from {:.2} s to {:.2} s (largest error {:.1} degrees)",
                        j.name, s.start, s.end, s.worst
                    )
                })
            })
            .collect()
    }
}
