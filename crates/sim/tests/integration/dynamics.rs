//! The hand's forward dynamics, tested by their effects: angles, lengths, forces.

use crate::common::*;
use hand_model::MuscleId;
use hand_model::pose::muscle_length;
use hand_sim::virtual_work::muscle_joint_torques;

const WRIST: [&str; 2] = ["wrist.flexion", "wrist.abduction"];
const DIGITS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

fn group_muscles(name: &str) -> Vec<MuscleId> {
    hand().0.group(name).unwrap().muscles.clone()
}

#[test]
fn a_relaxed_hand_stays_at_rest() {
    let (model, _) = hand();
    let q = run(&timeline(model, &[]), &[], 10.0);
    let worst = q.iter().flatten().fold(0.0f32, |m, a| m.max(a.abs()));
    assert!(worst < 0.5, "drifted {worst} degrees");
}

/// Flexors or extensors of one digit at full activation, wrist locked: which joints move how,
/// and which muscles shorten.
#[test]
fn each_digit_flexes_and_extends_with_the_right_length_pattern() {
    let (model, _) = hand();
    for digit in DIGITS {
        for flex in [true, false] {
            let group = format!("{digit}.{}", if flex { "flexors" } else { "extensors" });
            let frames = run_snapshots(&timeline(model, &[(&group, ramp())]), &WRIST, 1.0);
            let (first, last) = (&frames[0], frames.last().unwrap());
            for (i, (_, j)) in model.joints().enumerate() {
                let angle = last.joint_angles[i].to_degrees();
                let [lo, hi] = j.range_deg;
                if flex {
                    assert!(
                        angle >= lo - 2.0 && angle <= hi + 2.0,
                        "{group}: {} = {angle} outside range",
                        j.name
                    );
                }
                let own = j.name.starts_with(&format!("{digit}."));
                if !own {
                    assert!(
                        angle.abs() < 5.0,
                        "{group}: other joint {} moved {angle}",
                        j.name
                    );
                } else if flex {
                    assert!(angle >= 20.0, "{group}: {} flexed only {angle}", j.name);
                } else {
                    assert!(angle <= 1.0, "{group}: {} flexed {angle}", j.name);
                }
            }
            if !flex {
                let mcp = last.joint_angles[joint(model, &format!("{digit}.mcp"))].to_degrees();
                assert!(mcp <= -5.0, "{group}: MCP extended only {mcp}");
            }
            // Tables 5.1-5.5: the contracting group shortens, its antagonists lengthen.
            let antagonist = format!("{digit}.{}", if flex { "extensors" } else { "flexors" });
            for m in group_muscles(&group) {
                assert!(
                    last.muscle(m).length < first.muscle(m).length,
                    "{group}: {} did not shorten",
                    model.muscles[m].id
                );
            }
            for m in group_muscles(&antagonist) {
                assert!(
                    last.muscle(m).length > first.muscle(m).length,
                    "{group}: {} did not lengthen",
                    model.muscles[m].id
                );
            }
        }
    }
}

#[test]
fn finger_muscles_move_a_free_wrist() {
    let (model, _) = hand();
    let w = joint(model, "wrist.flexion");
    let flexed = run(&timeline(model, &[("index.flexors", ramp())]), &[], 1.0);
    assert!(
        flexed.last().unwrap()[w] > 2.0,
        "finger flexion flexes the wrist: {}",
        flexed.last().unwrap()[w]
    );
    let extended = run(&timeline(model, &[("index.extensors", ramp())]), &[], 1.0);
    assert!(
        extended.last().unwrap()[w] < -2.0,
        "finger extension extends the wrist: {}",
        extended.last().unwrap()[w]
    );
}

#[test]
fn wrist_groups_move_the_wrist() {
    let (model, _) = hand();
    let (f, a) = (
        joint(model, "wrist.flexion"),
        joint(model, "wrist.abduction"),
    );
    let end = |g: &str| {
        run(&timeline(model, &[(g, ramp())]), &[], 1.0)
            .pop()
            .unwrap()
    };
    assert!(
        end("wrist.flexors")[f] >= 20.0,
        "{}",
        end("wrist.flexors")[f]
    );
    assert!(end("wrist.extensors")[f] <= -20.0);
    assert!(end("wrist.abductors")[a] >= 5.0);
    assert!(end("wrist.adductors")[a] <= -5.0);
}

#[test]
fn flexion_reaches_ninety_percent_within_a_second() {
    let (model, _) = hand();
    let i = joint(model, "index.mcp");
    let q = run(
        &timeline(model, &[("index.flexors", vec![(0.0, 1.0)])]),
        &WRIST,
        2.0,
    );
    let target = 0.9 * q.last().unwrap()[i];
    let frame = q.iter().position(|f| f[i] >= target).unwrap();
    let t = frame as f32 / 24.0;
    assert!((0.1..=1.0).contains(&t), "90 % after {t} s");
}

fn assert_sane(q: &[Vec<f32>], what: &str) {
    let (model, _) = hand();
    for frame in q {
        for ((_, j), a) in model.joints().zip(frame) {
            assert!(a.is_finite(), "{what}: {} not finite", j.name);
            assert!(
                *a >= j.range_deg[0] - 2.0 && *a <= j.range_deg[1] + 2.0,
                "{what}: {} = {a}",
                j.name
            );
        }
    }
}

#[test]
fn every_muscle_at_once_is_stable() {
    let (model, _) = hand();
    let all: Vec<(&str, Vec<(f32, f32)>)> = model
        .muscles
        .iter()
        .map(|m| (m.id.as_str(), vec![(0.0, 1.0)]))
        .collect();
    assert_sane(&run(&timeline(model, &all), &[], 3.0), "all muscles");
}

#[test]
fn random_timelines_are_stable() {
    let (model, _) = hand();
    let mut random = Xorshift(0x2545_f491_4f6c_dd1d);
    for case in 0..50 {
        let drives = random.timeline(model, 10.0, (0.05, 2.0), 1.0);
        assert_sane(&run(&drives, &[], 10.0), &format!("random case {case}"));
    }
}

/// The pull along the whole path produces exactly the torque `-T dL/dq`, for every muscle and
/// every joint it crosses (checked against a finite difference of the model's length).
#[test]
fn path_forces_give_tension_times_moment_arm() {
    let (model, _) = hand();
    let dof = model.dof();
    // A pose away from rest, so that every axis is moved by its parents.
    let q: Vec<f32> = (0..dof)
        .map(|i| (0.15 + 0.05 * (i % 3) as f32) * if i % 2 == 0 { 1.0 } else { -0.5 })
        .collect();
    let tension = 10.0;
    let mut checked = 0;
    for m in &model.muscles {
        let torques = muscle_joint_torques(model, m, &q, tension);
        for (i, (_, j)) in model.joints().enumerate() {
            let h = 1e-2;
            let (mut plus, mut minus) = (q.clone(), q.clone());
            plus[i] += h;
            minus[i] -= h;
            let arm =
                -(muscle_length(model, m, &plus) - muscle_length(model, m, &minus)) / (2.0 * h);
            let expect = tension * arm;
            // 5 %, or 5 % of a 0.5 mm/rad arm where the muscle barely crosses the joint.
            let tolerance = 0.05 * expect.abs().max(tension * 0.5);
            assert!(
                (torques[i] - expect).abs() <= tolerance,
                "{} about {}: {} vs {expect}",
                m.id,
                j.name,
                torques[i]
            );
            checked += usize::from(arm.abs() >= 0.5);
        }
    }
    assert!(checked > 60, "only {checked} crossing pairs");
}

#[test]
fn runs_are_deterministic() {
    let (model, _) = hand();
    let tl = timeline(
        model,
        &[
            ("index.flexors", ramp()),
            ("wrist.extensors", vec![(0.0, 0.0), (0.5, 0.6), (1.0, 0.1)]),
        ],
    );
    assert_eq!(run_snapshots(&tl, &[], 1.0), run_snapshots(&tl, &[], 1.0));
}

#[test]
fn activation_dynamics_lag_excitation() {
    let (model, meshes) = hand();
    let options = hand_sim::SimOptions {
        activation_dynamics: true,
        ..Default::default()
    };
    let m = model.muscle("mla011d").unwrap();
    // Excitation 0 at t = 0, 1 from just after it until just after the first frame, 0 from
    // then on (activation at a step's end follows the excitation there).
    let frame = 1.0 / 24.0;
    let tl = timeline(
        model,
        &[(
            "mla011d",
            vec![
                (0.0, 0.0),
                (1e-5, 1.0),
                (frame + 1e-4, 1.0),
                (frame + 2e-4, 0.0),
            ],
        )],
    );
    let mut sim = hand_sim::HandSim::new(
        model,
        meshes,
        &hand_sim::SimParams::default(),
        &options,
        tl.clone(),
    )
    .unwrap();
    assert_eq!(sim.snapshot().muscle(m).activation, 0.0, "starts at u(0)");
    sim.step_frame().unwrap();
    let a1 = sim.snapshot().muscle(m).activation;
    // One frame (41.7 ms) at a 10 ms rise time: 1 - e^-4.17.
    assert!(a1 > 0.95 && a1 < 0.995, "{a1}");
    sim.step_frame().unwrap();
    let a2 = sim.snapshot().muscle(m).activation;
    assert!(
        (a2 - a1 * (-frame / 0.040).exp()).abs() < 0.02,
        "falls with 40 ms: {a2}"
    );
}

/// Hill parameters set in the model file replace the defaults: with `k_max: 0` a flexor at
/// full activation pulls nothing and its finger stays put.
#[test]
fn model_file_hill_parameters_override_the_defaults() {
    let (base, meshes) = hand();
    let mut model = base.clone();
    for &m in &model.group("index.flexors").unwrap().muscles.clone() {
        model.muscles[m].hill.k_max = Some(0.0);
    }
    let m = model.muscle("mla011d").unwrap();
    assert_eq!(hand_sim::hill_params(&model.muscles[m]).unwrap().k_max, 0.0);
    let options = hand_sim::SimOptions {
        locked: WRIST.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    let tl = timeline(&model, &[("index.flexors", vec![(0.0, 1.0)])]);
    let mut sim = hand_sim::HandSim::new(
        &model,
        meshes,
        &hand_sim::SimParams::default(),
        &options,
        tl,
    )
    .unwrap();
    for _ in 0..12 {
        sim.step_frame().unwrap();
    }
    let s = sim.snapshot();
    assert_eq!(s.muscle(m).tension, 0.0);
    assert!(
        s.joint_angles[joint(&model, "index.mcp")]
            .to_degrees()
            .abs()
            < 0.5
    );
}

/// The 25-degree hand's MCP abduction stiffens as the MCP flexes (`tightens_in_flexion`):
/// the fourth dorsal interosseous spreads the straight ring finger as far with it as without,
/// and once the finger's flexors curl it (pulling it towards the middle finger) the finger
/// stays nearer neutral with it than without.
#[test]
fn a_flexed_finger_s_collateral_ligaments_hold_its_spread() {
    let tight = hand_model::hand25_model().unwrap();
    let meshes = hand_model::load_meshes(&tight).unwrap();
    let mut loose = tight.clone();
    for body in &mut loose.bodies {
        for j in &mut body.joints {
            j.tightens_in_flexion = None;
        }
    }
    let spread = |model: &hand_model::Model, flexor: f32| {
        let drives = [
            ("di4", vec![(0.0, 0.6)]),
            ("ring.flexors", vec![(0.0, flexor)]),
        ];
        let options = hand_sim::SimOptions {
            locked: WRIST.iter().map(|s| s.to_string()).collect(),
            ..Default::default()
        };
        let tl = timeline(model, &drives);
        let params = hand_sim::SimParams::default();
        let mut sim = hand_sim::HandSim::new(model, &meshes, &params, &options, tl).unwrap();
        for _ in 0..36 {
            sim.step_frame().unwrap();
        }
        let q = degrees(&sim.snapshot().joint_angles);
        (
            q[joint(model, "ring.mcp_abduction")],
            q[joint(model, "ring.mcp")],
        )
    };
    let (straight_tight, _) = spread(&tight, 0.0);
    let (straight_loose, _) = spread(&loose, 0.0);
    assert!(
        straight_tight > 5.0,
        "the interosseous spreads: {straight_tight}"
    );
    assert!(
        (straight_tight - straight_loose).abs() < 0.5,
        "{straight_tight} vs {straight_loose}"
    );
    let (curled_tight, mcp) = spread(&tight, 1.0);
    let (curled_loose, _) = spread(&loose, 1.0);
    assert!(mcp > 30.0, "the flexor curls the finger: MCP {mcp}");
    eprintln!(
        "spread straight {straight_tight:.1}, curled {curled_tight:.1} (untightened {curled_loose:.1})"
    );
    assert!(
        curled_tight.abs() < 0.6 * curled_loose.abs(),
        "curled: {curled_tight} with the ligaments, {curled_loose} without"
    );
}
