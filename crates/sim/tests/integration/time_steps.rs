//! The physics step does not depend on the output frame rate, frames sample the simulation
//! at their own time, and a simulation that blows up is stopped with a fault.

use crate::common;
use crate::common::{hand, joint, run_with, timeline};
use hand_sim::{Fault, HandSim, SimOptions, SimParams};

/// Index, thumb and wrist flexors switched fully on at t = 0, the index ramped later.
fn flexing() -> hand_sim::Timeline {
    let (model, _) = hand();
    timeline(
        model,
        &[
            ("index.flexors", vec![(0.0, 0.0), (0.5, 1.0)]),
            ("thumb.flexors", vec![(0.0, 1.0)]),
            ("wrist.flexors", vec![(0.0, 0.0), (1.0, 0.5), (1.5, 1.0)]),
        ],
    )
}

fn angles_at(fps: f64, seconds: &[f64]) -> Vec<Vec<f32>> {
    let options = SimOptions {
        fps,
        ..SimOptions::default()
    };
    let frames = run_with(&flexing(), &options, 2.0);
    seconds
        .iter()
        .map(|t| {
            let frame = (t * fps).round() as usize;
            assert!((f64::from(frames[frame].time) - t).abs() < 1e-6);
            common::degrees(&frames[frame].joint_angles)
        })
        .collect()
}

#[test]
fn joint_angles_agree_across_frame_rates() {
    let shared = [0.0, 1.0, 2.0];
    let reference = angles_at(24.0, &shared);
    let mut worst = 0.0f32;
    for fps in [2.0, 5.0, 25.0, 60.0, 240.0] {
        for (a, b) in angles_at(fps, &shared).iter().zip(&reference) {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs());
            }
        }
    }
    assert!(worst < 0.5, "joint angles differ by {worst} degrees");
    // And the motion is real: the wrist has flexed by t = 2 s.
    let (model, _) = hand();
    assert!(reference[2][joint(model, "wrist.flexion")] > 20.0);
}

#[test]
fn steps_never_exceed_the_maximum_and_fill_the_frame() {
    let params = SimParams::default();
    for fps in [0.5, 2.0, 5.0, 24.0, 25.0, 60.0, 144.0, 240.0, 1000.0] {
        let steps = params.steps_per_frame(1.0 / fps);
        let step = 1.0 / fps / f64::from(steps);
        assert!(
            step <= f64::from(params.max_step) * (1.0 + 1e-6),
            "{fps}: {step}"
        );
        // The fewest such steps: one fewer would be too long.
        if steps > 1 {
            assert!(1.0 / fps / f64::from(steps - 1) > f64::from(params.max_step));
        }
    }
    assert_eq!(params.steps_per_frame(1.0 / 24.0), 6);
    assert_eq!(params.steps_per_frame(1.0 / 0.5), 288);
}

#[test]
fn a_slow_frame_rate_keeps_the_wrist_in_its_range() {
    // Before the fixed step, 0.5 fps meant one step of 0.33 s and the wrist ended at 138
    // degrees of flexion and -224 of deviation.
    let (model, _) = hand();
    let options = SimOptions {
        fps: 0.5,
        ..SimOptions::default()
    };
    let last = run_with(&flexing(), &options, 4.0).pop().unwrap();
    for (i, (_, j)) in model.joints().enumerate() {
        let q = last.joint_angles[i].to_degrees();
        let [lo, hi] = j.range_deg;
        assert!(q >= lo - 2.0 && q <= hi + 2.0, "{}: {q}", j.name);
    }
}

#[test]
fn snapshots_report_activation_at_the_frame_time() {
    let (model, meshes) = hand();
    let tl = timeline(model, &[("mla011d", vec![(0.0, 1.0), (2.0, 0.0)])]);
    let m = model.muscle("mla011d").unwrap();
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        &SimOptions::default(),
        tl,
    )
    .unwrap();
    assert_eq!(sim.snapshot().muscle(m).activation, 1.0, "frame 0 at t = 0");
    for _ in 0..24 {
        sim.step_frame().unwrap();
    }
    let s = sim.snapshot();
    assert!((f64::from(s.time) - 1.0).abs() < 1e-6);
    assert!(
        (s.muscle(m).activation - 0.5).abs() < 1e-5,
        "{}",
        s.muscle(m).activation
    );
}

#[test]
fn a_blown_up_simulation_is_a_fault_naming_what_went_wrong() {
    let (base, meshes) = hand();
    let mut model = base.clone();
    let m = model.muscle("mla011d").unwrap();
    // A contractile stiffness 1e26 times the default: the first step flings the finger.
    model.muscles[m].hill.k_max = Some(1e30);
    let tl = timeline(&model, &[("mla011d", vec![(0.0, 0.0), (0.5, 1.0)])]);
    let mut sim = HandSim::new(
        &model,
        meshes,
        &SimParams::default(),
        &SimOptions::default(),
        tl,
    )
    .unwrap();
    let fault = (0..24)
        .find_map(|_| sim.step_frame().err())
        .expect("the simulation must fail");
    assert!(fault.time > 0.0 && fault.time <= 1.0, "{fault:?}");
    let text = fault.what.describe(&model);
    match fault.what {
        Fault::Joint { .. } => assert!(text.contains("outside its range"), "{text}"),
        Fault::Body { .. } => assert!(text.contains("non-finite"), "{text}"),
        Fault::Muscle { muscle, .. } => assert_eq!(muscle, m, "{text}"),
        _ => panic!("unexpected fault {text}"),
    }
}

/// Builds a simulator of `model` with an idle timeline.
fn build(model: &hand_model::Model) -> Result<HandSim, hand_sim::SimError> {
    let (_, meshes) = hand();
    let idle = hand_sim::Timeline::new(model.muscles.len());
    HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        &SimOptions::default(),
        idle,
    )
}

#[test]
fn models_without_default_parameters_must_give_them() {
    let (base, _) = hand();
    let mut model = base.clone();
    model.muscles[0].id = "my_muscle".into();
    let err = build(&model).err().expect("no peak force");
    assert!(
        err.message.contains("my_muscle") && err.message.contains("peak_force"),
        "{err}"
    );
    model.muscles[0].peak_force = Some(80.0);
    assert!(build(&model).is_ok());
    let body = model
        .bodies
        .iter()
        .position(|b| !b.joints.is_empty())
        .unwrap();
    model.bodies[body].joints[0].name = "my.joint".into();
    let err = build(&model).err().expect("no stiffness");
    assert!(
        err.message.contains("my.joint") && err.message.contains("stiffness"),
        "{err}"
    );
}

#[test]
fn a_huge_collision_cloud_is_thinned_to_the_bound_and_keeps_its_extent() {
    // A sphere of 2 million points (a 5-million-triangle scan has about as many).
    let n = 2_000_000;
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    let cloud: Vec<glam::Vec3> = (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let r = (1.0 - y * y).sqrt();
            let a = golden * i as f32;
            glam::Vec3::new(r * a.cos(), y, r * a.sin()) * 10.0
        })
        .collect();
    let thin = hand_sim::thin_for_hull(&cloud);
    assert!(thin.len() <= hand_sim::MAX_HULL_POINTS, "{}", thin.len());
    assert!(thin.len() > 500);
    // Every kept point is on the sphere, and the box is kept to within a grid cell.
    let (lo, hi) = thin.iter().fold(
        (glam::Vec3::INFINITY, glam::Vec3::NEG_INFINITY),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    assert!(
        lo.max_element() < -9.0 && hi.min_element() > 9.0,
        "{lo} {hi}"
    );
}
