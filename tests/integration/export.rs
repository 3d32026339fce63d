//! `--gltf` and `--bvh` read back: the hierarchy, one key per frame, and rotations that
//! reproduce the simulated poses (from the telemetry's joint angles) within 0.1 degrees.

use std::path::Path;

use crate::util::{Scratch, hand_render_ok};
use glam::{EulerRot, Quat};
use hand_model::pose::{RigidTransform, body_transforms};

const SCENE: &str = "duration: 1.0\nfps: 12\nactivations:\n  index.flexors: [[0.0, 0.0], [0.5, 1.0]]\n  \
                     thumb.flexors: [[0.0, 0.0], [0.5, 0.8]]\n  wrist.flexors: [[0.0, 0.0], [0.5, 0.6]]\n";

/// The poses the telemetry's joint angles give, per frame: every body's motion from rest.
fn telemetry_poses(model: &hand_model::Model, csv: &Path) -> Vec<Vec<RigidTransform>> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let columns: Vec<usize> = model
        .joints()
        .map(|(_, j)| {
            header
                .iter()
                .position(|h| *h == format!("q.{}", j.name))
                .unwrap()
        })
        .collect();
    lines
        .map(|line| {
            let cells: Vec<f32> = line.split(',').map(|c| c.parse().unwrap()).collect();
            let angles: Vec<f32> = columns.iter().map(|&c| cells[c].to_radians()).collect();
            body_transforms(model, &angles)
        })
        .collect()
}

/// Body `b`'s rotation relative to its parent.
fn local(model: &hand_model::Model, bodies: &[RigidTransform], b: usize) -> Quat {
    match model.bodies[b].parent {
        None => bodies[b].rotation,
        Some(p) => bodies[p.index()].rotation.inverse() * bodies[b].rotation,
    }
}

fn degrees_between(a: Quat, b: Quat) -> f32 {
    a.normalize().angle_between(b.normalize()).to_degrees()
}

fn export(dir: &Scratch) -> (hand_model::Model, Vec<Vec<RigidTransform>>) {
    let scene = dir.file("clip.yaml", SCENE);
    let (csv, glb, bvh) = (
        dir.path("t.csv"),
        dir.path("clip.glb"),
        dir.path("clip.bvh"),
    );
    hand_render_ok(&[
        &scene,
        Path::new("--no-render"),
        Path::new("-q"),
        Path::new("--telemetry"),
        &csv,
        Path::new("--gltf"),
        &glb,
        Path::new("--bvh"),
        &bvh,
    ]);
    let model = hand_model::default_model().unwrap();
    let poses = telemetry_poses(&model, &csv);
    assert_eq!(poses.len(), 13);
    (model, poses)
}

#[test]
fn gltf_holds_the_hierarchy_and_reproduces_the_poses() {
    let dir = Scratch::new("export-gltf");
    let (model, poses) = export(&dir);
    let (doc, buffers, _) = gltf::import(dir.path("clip.glb")).unwrap();
    let nodes: Vec<gltf::Node> = doc.nodes().collect();
    assert_eq!(nodes.len(), model.bodies.len());
    for (i, body) in model.bodies.iter().enumerate() {
        assert_eq!(nodes[i].name(), Some(body.name.as_str()));
        let parent = nodes
            .iter()
            .position(|n| n.children().any(|c| c.index() == i));
        assert_eq!(parent, body.parent.map(|p| p.index()), "{}", body.name);
        assert!(nodes[i].mesh().is_some(), "{} has its bones", body.name);
    }
    let scene = doc.default_scene().unwrap();
    assert_eq!(
        scene.nodes().map(|n| n.index()).collect::<Vec<_>>(),
        vec![0]
    );
    let animation = doc.animations().next().unwrap();
    let mut checked = 0;
    for channel in animation.channels() {
        let reader = channel.reader(|b| Some(&buffers[b.index()]));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        assert_eq!(times.len(), poses.len());
        assert!((times[12] - 1.0).abs() < 1e-5, "{times:?}");
        if let Some(gltf::animation::util::ReadOutputs::Rotations(r)) = reader.read_outputs() {
            let node = channel.target().node().index();
            for (frame, q) in r.into_f32().enumerate() {
                let expected = local(&model, &poses[frame], node);
                let off = degrees_between(Quat::from_array(q), expected);
                assert!(
                    off < 0.1,
                    "{} frame {frame}: {off} degrees",
                    model.bodies[node].name
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, model.bodies.len() * 13);
    // The clip moved: the index's proximal phalanx turned well away from rest.
    let index = model
        .bodies
        .iter()
        .position(|b| b.name == "index.proximal")
        .unwrap();
    assert!(degrees_between(local(&model, &poses[12], index), Quat::IDENTITY) > 20.0);
    // Activations per frame and muscle ride in the animation's extras.
    let extras: serde_json::Value =
        serde_json::from_str(animation.extras().as_ref().unwrap().get()).unwrap();
    assert_eq!(
        extras["muscles"].as_array().unwrap().len(),
        model.muscles.len()
    );
    assert_eq!(extras["activations"].as_array().unwrap().len(), 13);
}

#[test]
fn bvh_reproduces_the_poses() {
    let dir = Scratch::new("export-bvh");
    let (model, poses) = export(&dir);
    let text = std::fs::read_to_string(dir.path("clip.bvh")).unwrap();
    let (hierarchy, motion) = text.split_once("MOTION\n").unwrap();
    // Joint names in channel order.
    let order: Vec<String> = hierarchy
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            l.strip_prefix("ROOT ")
                .or_else(|| l.strip_prefix("JOINT "))
                .map(str::to_owned)
        })
        .collect();
    assert_eq!(order.len(), model.bodies.len());
    assert_eq!(
        hierarchy.matches("End Site").count(),
        5,
        "a fingertip per digit"
    );
    let mut lines = motion.lines();
    assert_eq!(lines.next(), Some("Frames: 13"));
    assert!(lines.next().unwrap().starts_with("Frame Time: 0.0833"));
    for (frame, line) in lines.enumerate() {
        let values: Vec<f32> = line.split(' ').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), 6 + 3 * (model.bodies.len() - 1));
        let mut at = 3;
        for name in &order {
            let b = model
                .bodies
                .iter()
                .position(|x| x.name.replace('.', "_") == *name)
                .unwrap();
            let [z, x, y] = [values[at], values[at + 1], values[at + 2]].map(f32::to_radians);
            at += 3;
            let q = Quat::from_euler(EulerRot::ZXY, z, x, y);
            let off = degrees_between(q, local(&model, &poses[frame], b));
            assert!(off < 0.1, "{name} frame {frame}: {off} degrees");
        }
    }
}
