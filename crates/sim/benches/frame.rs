//! Wall time per simulated 1/24 s frame, the whole hand with every muscle active.
//! Run with `cargo bench -p hand-sim`.

use std::time::Instant;

use hand_sim::{HandSim, SimOptions, SimParams, Timeline, Track};

fn main() {
    let model = hand_model::default_model().expect("model");
    let meshes = hand_model::load_meshes(&model).expect("meshes");
    let params = SimParams::default();
    // Every muscle at 0.3: all forces computed and applied in every physics step.
    let mut timeline = Timeline::new(model.muscles.len());
    for m in 0..model.muscles.len() {
        timeline.set_direct(m, Track::new(vec![(0.0, 0.3)]));
    }
    let mut sim = HandSim::new(
        &model,
        &meshes,
        &params,
        &SimOptions {
            locked: vec![],
            ..Default::default()
        },
        timeline,
    )
    .expect("sim");
    for _ in 0..24 {
        sim.step_frame().expect("stable");
    }
    let frames = 240;
    let start = Instant::now();
    for _ in 0..frames {
        sim.step_frame().expect("stable");
    }
    let per_frame = start.elapsed().as_secs_f64() * 1000.0 / f64::from(frames);
    println!(
        "simulation: {per_frame:.3} ms per 1/24 s frame ({} physics steps of at most {:.2} ms, {} muscles active, 16 DoF)",
        sim.steps_per_frame(),
        params.max_step * 1000.0,
        model.muscles.len()
    );
}
