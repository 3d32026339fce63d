//! The pose controller: keyed joint angles reached, and held, by the muscles.

use crate::common;
use crate::common::{Xorshift, hand, joint, timeline};
use hand_model::poses::PoseLibrary;
use hand_sim::{
    ControlParams, HandSim, PoseSnapshot, PoseTargets, SimOptions, SimParams, TargetTrack, Timeline,
};

/// Runs `seconds` at 24 fps tracking `targets`, the muscles `timeline` drives left to it.
fn run(targets: PoseTargets, timeline: Timeline, seconds: f64) -> Vec<PoseSnapshot> {
    let (model, meshes) = hand();
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        &SimOptions::default(),
        timeline,
    )
    .unwrap();
    sim.track(targets, ControlParams::default()).unwrap();
    let frames = (seconds * 24.0).round() as usize;
    let mut out = vec![sim.snapshot()];
    for _ in 0..frames {
        sim.step_frame().unwrap();
        out.push(sim.snapshot());
    }
    out
}

/// A minimum-jerk move of every joint from rest at t = 0 to `angles_deg` at `at`.
fn move_to(angles_deg: &[f32], at: f64) -> PoseTargets {
    PoseTargets {
        joints: angles_deg
            .iter()
            .map(|goal| {
                Some(TargetTrack::minimum_jerk(vec![
                    (0.0, 0.0),
                    (at, goal.to_radians()),
                ]))
            })
            .collect(),
        ..PoseTargets::default()
    }
}

fn idle() -> Timeline {
    Timeline::new(hand().0.muscles.len())
}

fn library() -> PoseLibrary {
    PoseLibrary::built_in(&hand().0).unwrap()
}

#[test]
fn every_named_pose_is_reached_and_held() {
    let (model, _) = hand();
    let key = 0.8;
    for pose in &library().poses {
        let frames = run(move_to(&pose.angles_deg, key), idle(), key + 1.6);
        for (i, (_, j)) in model.joints().enumerate() {
            let after: Vec<f32> = frames
                .iter()
                .filter(|s| f64::from(s.time) >= key + 0.5 - 1e-6)
                .map(|s| s.joint_angles[i].to_degrees())
                .collect();
            let worst = after
                .iter()
                .map(|q| (q - pose.angles_deg[i]).abs())
                .fold(0.0, f32::max);
            assert!(
                worst < 5.0,
                "{} {}: off by {worst} degrees",
                pose.name,
                j.name
            );
            let held = &after[..25];
            let wobble = held.iter().copied().fold(f32::MIN, f32::max)
                - held.iter().copied().fold(f32::MAX, f32::min);
            assert!(
                wobble < 1.0,
                "{} {}: wobbles {wobble} degrees",
                pose.name,
                j.name
            );
        }
        for s in &frames {
            assert!(
                s.muscles
                    .iter()
                    .all(|m| (0.0..=1.0).contains(&m.activation))
            );
        }
    }
}

#[test]
fn holding_rest_takes_almost_no_activation() {
    let frames = run(move_to(&[0.0; 16], 0.5), idle(), 1.0);
    for s in &frames {
        let sum: f32 = s.muscles.iter().map(|m| m.activation).sum();
        assert!(sum < 0.5, "t = {}: {sum}", s.time);
    }
}

#[test]
fn a_fist_and_one_finger_leave_the_free_wrist_where_it_is_keyed() {
    let (model, _) = hand();
    let fist = library().get("fist").unwrap().unwrap().angles_deg.clone();
    let mut index = vec![0.0; 16];
    for (name, q) in [
        ("index.mcp", 60.0),
        ("index.pip", 60.0),
        ("index.dip", 45.0),
    ] {
        index[joint(model, name)] = q;
    }
    for (what, pose) in [("fist", fist), ("index", index)] {
        let frames = run(move_to(&pose, 0.8), idle(), 2.0);
        for s in &frames {
            for w in ["wrist.flexion", "wrist.abduction"] {
                let q = s.joint_angles[joint(model, w)].to_degrees();
                assert!(q.abs() < 5.0, "{what}: {w} at {q} (t = {})", s.time);
            }
        }
        if what == "index" {
            let last = frames.last().unwrap();
            let group = |g: &str| -> f32 {
                model
                    .group(g)
                    .unwrap()
                    .muscles
                    .iter()
                    .map(|&m| last.muscle(m).activation)
                    .sum()
            };
            assert!(
                group("index.flexors") > group("index.extensors"),
                "flexors {} extensors {}",
                group("index.flexors"),
                group("index.extensors")
            );
        }
    }
}

#[test]
fn muscles_the_timeline_drives_are_left_to_it() {
    let (model, _) = hand();
    let tl = timeline(model, &[("mla005k", vec![(0.0, 0.3)])]);
    let m = model.muscle("mla005k").unwrap();
    let fist = library().get("fist").unwrap().unwrap().angles_deg.clone();
    for s in run(move_to(&fist, 0.5), tl, 1.0) {
        assert_eq!(s.muscle(m).activation, 0.3);
    }
}

#[test]
fn tracking_is_deterministic() {
    let fist = library().get("fist").unwrap().unwrap().angles_deg.clone();
    assert_eq!(
        run(move_to(&fist, 0.5), idle(), 1.0),
        run(move_to(&fist, 0.5), idle(), 1.0)
    );
}

/// The joint angles of an activation-driven clip, fed back as targets, are tracked: the
/// motion came from these muscles, so it is reachable.
#[test]
fn captured_motion_is_tracked_back() {
    let (model, _) = hand();
    let mut random = Xorshift(0x9e37_79b9_7f4a_7c15);
    let demo = vec![
        (
            "index.flexors",
            vec![(0.0, 0.0), (0.5, 0.9), (1.3, 0.9), (1.9, 0.0)],
        ),
        (
            "middle.flexors",
            vec![(0.1, 0.0), (0.6, 0.9), (1.3, 0.9), (1.9, 0.0)],
        ),
        (
            "ring.flexors",
            vec![(0.2, 0.0), (0.7, 0.9), (1.3, 0.9), (1.9, 0.0)],
        ),
        (
            "little.flexors",
            vec![(0.3, 0.0), (0.8, 0.9), (1.3, 0.9), (1.9, 0.0)],
        ),
        (
            "thumb.flexors",
            vec![(0.4, 0.0), (0.9, 0.7), (1.3, 0.7), (1.9, 0.0)],
        ),
        ("wrist.extensors", vec![(0.0, 0.15)]),
    ];
    let mut clips = vec![timeline(model, &demo)];
    for _ in 0..20 {
        clips.push(random.timeline(model, 2.0, (0.2, 0.6), 0.6));
    }
    for (c, clip) in clips.into_iter().enumerate() {
        let captured = common::run_snapshots(&clip, &[], 2.0);
        let joints = (0..16)
            .map(|i| {
                Some(TargetTrack::monotone_cubic(
                    captured
                        .iter()
                        .map(|s| (f64::from(s.time), s.joint_angles[i]))
                        .collect(),
                ))
            })
            .collect();
        let tracked = run(
            PoseTargets {
                joints,
                ..PoseTargets::default()
            },
            idle(),
            2.0,
        );
        let (mut sum, mut count) = (0.0f64, 0usize);
        for (a, b) in tracked.iter().zip(&captured).filter(|(a, _)| a.time >= 0.2) {
            for (x, y) in a.joint_angles.iter().zip(&b.joint_angles) {
                sum += f64::from((x - y).to_degrees()).powi(2);
                count += 1;
            }
        }
        let rms = (sum / count as f64).sqrt();
        assert!(rms < 3.0, "clip {c}: rms error {rms} degrees");
    }
}

/// With activation dynamics on, the controller leads the activation lag and still meets the
/// keyed pose in time.
#[test]
fn poses_are_reached_with_activation_dynamics_too() {
    let (model, meshes) = hand();
    let fist = library().get("fist").unwrap().unwrap().angles_deg.clone();
    let options = SimOptions {
        activation_dynamics: true,
        ..SimOptions::default()
    };
    let mut sim = HandSim::new(model, meshes, &SimParams::default(), &options, idle()).unwrap();
    sim.track(move_to(&fist, 0.8), ControlParams::default())
        .unwrap();
    while sim.time() < 1.3 - 1e-9 {
        sim.step_frame().unwrap();
    }
    let s = sim.snapshot();
    for (i, (_, j)) in model.joints().enumerate() {
        let error = (s.joint_angles[i].to_degrees() - fist[i]).abs();
        assert!(error < 5.0, "{}: off by {error}", j.name);
    }
}
