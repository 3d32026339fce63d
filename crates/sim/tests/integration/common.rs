//! Helpers shared by the dynamics tests.
// Each test binary that includes this module uses a different subset of it.

use hand_model::{Mesh, Model};
use hand_sim::{HandSim, SimOptions, SimParams, Timeline, Track};

/// The default model and its meshes, loaded once per test binary.
pub fn hand() -> &'static (Model, Vec<Mesh>) {
    static HAND: std::sync::OnceLock<(Model, Vec<Mesh>)> = std::sync::OnceLock::new();
    HAND.get_or_init(|| {
        let model = hand_model::thesis_model().unwrap();
        let meshes = hand_model::load_meshes(&model).unwrap();
        (model, meshes)
    })
}

/// A timeline driving the named groups or muscles with their tracks.
pub fn timeline(model: &Model, drives: &[(&str, Vec<(f32, f32)>)]) -> Timeline {
    let mut tl = Timeline::new(model.muscles.len());
    for (name, keys) in drives {
        if let Some(m) = model.muscle(name) {
            tl.set_direct(m, Track::new(keys.clone()));
        } else {
            for &m in &model
                .group(name)
                .unwrap_or_else(|| panic!("no group {name}"))
                .muscles
            {
                tl.add_group(m, Track::new(keys.clone()));
            }
        }
    }
    tl
}

/// Ramp to 1 over 0.25 s and hold.
pub fn ramp() -> Vec<(f32, f32)> {
    vec![(0.0, 0.0), (0.25, 1.0)]
}

/// Runs `seconds` of simulation and returns joint angles (degrees) per frame, frame 0 first.
pub fn run(timeline: &Timeline, locked: &[&str], seconds: f32) -> Vec<Vec<f32>> {
    run_snapshots(timeline, locked, seconds)
        .iter()
        .map(|s| degrees(&s.joint_angles))
        .collect()
}

/// Runs `seconds` of simulation and returns every frame's snapshot, frame 0 first.
pub fn run_snapshots(
    timeline: &Timeline,
    locked: &[&str],
    seconds: f32,
) -> Vec<hand_sim::PoseSnapshot> {
    let options = SimOptions {
        locked: locked.iter().map(|s| s.to_string()).collect(),
        ..SimOptions::default()
    };
    run_with(timeline, &options, seconds)
}

/// Runs `seconds` of simulation with `options` and returns every frame's snapshot.
pub fn run_with(
    timeline: &Timeline,
    options: &SimOptions,
    seconds: f32,
) -> Vec<hand_sim::PoseSnapshot> {
    let (model, meshes) = hand();
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        options,
        timeline.clone(),
    )
    .unwrap();
    let frames = (f64::from(seconds) * options.fps).round() as usize;
    let mut out = vec![sim.snapshot()];
    for _ in 0..frames {
        sim.step_frame().unwrap();
        out.push(sim.snapshot());
    }
    out
}

pub fn degrees(q: &[f32]) -> Vec<f32> {
    q.iter().map(|a| a.to_degrees()).collect()
}

/// The index of a joint in `Model::joints` order.
pub fn joint(model: &Model, name: &str) -> usize {
    model
        .joints()
        .position(|(_, j)| j.name == name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

/// A seeded xorshift generator of numbers in [0, 1): the same timelines on every run.
pub struct Xorshift(pub u64);

impl Xorshift {
    /// The next number in [0, 1).
    pub fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A random activation timeline over `seconds`: every muscle keyed at random times
    /// `gap.0 + gap.1 * u` apart, to activations `peak * u`.
    pub fn timeline(
        &mut self,
        model: &Model,
        seconds: f32,
        gap: (f32, f32),
        peak: f32,
    ) -> Timeline {
        let drives: Vec<(&str, Vec<(f32, f32)>)> = model
            .muscles
            .iter()
            .map(|m| {
                let mut t = 0.0;
                let mut keys = Vec::new();
                while t < seconds {
                    keys.push((t, peak * self.next()));
                    t += gap.0 + gap.1 * self.next();
                }
                (m.id.as_str(), keys)
            })
            .collect();
        timeline(model, &drives)
    }
}
