//! Wall time per simulated 1/24 s frame: the whole hand with every muscle active, then the
//! pose controller driving every muscle through a fist and back; for the thesis hand, then
//! the 25-degree hand (`--model hand25`). Run with `cargo bench -p hand-sim`.

use std::time::Instant;

use hand_model::poses::PoseLibrary;
use hand_sim::{
    ControlParams, HandSim, PoseTargets, SimOptions, SimParams, TargetTrack, Timeline, Track,
};

/// Milliseconds per frame over `frames` frames after a second of warm-up.
fn per_frame(sim: &mut HandSim, frames: u32) -> f64 {
    for _ in 0..24 {
        sim.step_frame().expect("stable");
    }
    let start = Instant::now();
    for _ in 0..frames {
        sim.step_frame().expect("stable");
    }
    start.elapsed().as_secs_f64() * 1000.0 / f64::from(frames)
}

fn main() {
    bench("thesis hand", hand_model::thesis_model().expect("model"));
    bench("25-degree hand", hand_model::hand25_model().expect("model"));
}

/// Times `model` (called `label` in the output) plain and under the controller.
fn bench(label: &str, model: hand_model::Model) {
    let meshes = hand_model::load_meshes(&model).expect("meshes");
    let params = SimParams::default();
    let options = SimOptions::default();
    // Every muscle at 0.3: all forces computed and applied in every physics step.
    let mut timeline = Timeline::new(model.muscles.len());
    for m in model.muscle_ids() {
        timeline.set_direct(m, Track::new(vec![(0.0, 0.3)]));
    }
    let mut sim = HandSim::new(&model, &meshes, &params, &options, timeline).expect("sim");
    let steps = sim.steps_per_frame();
    let plain = per_frame(&mut sim, 240);
    println!(
        "{label}: simulation {plain:.3} ms per 1/24 s frame ({steps} physics steps of at most {:.2} ms, {} muscles active, {} DoF)",
        params.max_step * 1000.0,
        model.muscles.len(),
        model.dof()
    );

    // The controller: a fist keyed at 0.5 s, open again at 1.5 s, repeated.
    let fist = PoseLibrary::built_in(&model).expect("poses");
    let fist = &fist.get("fist").expect("fist").expect("fits").angles_deg;
    let joints = fist
        .iter()
        .map(|q| {
            let keys = (0..12)
                .map(|k| {
                    (
                        f64::from(k) * 0.5,
                        if k % 2 == 1 { q.to_radians() } else { 0.0 },
                    )
                })
                .collect();
            Some(TargetTrack::minimum_jerk(keys))
        })
        .collect();
    let mut sim = HandSim::new(
        &model,
        &meshes,
        &params,
        &options,
        Timeline::new(model.muscles.len()),
    )
    .expect("sim");
    sim.track(
        PoseTargets {
            joints,
            ..PoseTargets::default()
        },
        ControlParams::default(),
    )
    .expect("targets");
    let tracked = per_frame(&mut sim, 120);
    println!(
        "{label}: with the pose controller {tracked:.3} ms per frame; the controller {:.3} ms per frame, {:.1} us per physics step",
        tracked - plain,
        (tracked - plain) * 1000.0 / f64::from(steps)
    );
}
