//! `--gltf` and `--bvh` read back: the hierarchy, one key per frame, and rotations that
//! reproduce the simulated poses (from the telemetry's joint angles) within 0.1 degrees.

use std::path::Path;

use crate::util::{Scratch, hand_render_ok};
use glam::{EulerRot, Mat4, Quat, Vec3};
use hand_model::pose::{RigidTransform, body_transforms};
use hand_output::export::ExportFrame;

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
            let cells: Vec<&str> = line.split(',').collect();
            let angles: Vec<f32> = columns
                .iter()
                .map(|&c| cells[c].parse::<f32>().unwrap().to_radians())
                .collect();
            body_transforms(model, &angles)
        })
        .collect()
}

/// Body `b`'s rotation relative to its parent, in the export frame.
fn local(model: &hand_model::Model, bodies: &[RigidTransform], b: usize) -> Quat {
    let frame = ExportFrame::of(model).unwrap();
    let rotation = match model.bodies[b].parent {
        None => bodies[b].rotation,
        Some(p) => bodies[p.index()].rotation.inverse() * bodies[b].rotation,
    };
    frame.rotation(rotation)
}

fn degrees_between(a: Quat, b: Quat) -> f32 {
    a.normalize().angle_between(b.normalize()).to_degrees()
}

/// Exports `scene` as `clip.glb` and `clip.bvh` in `dir`, with its telemetry's poses.
fn export(dir: &Scratch, scene: &str) -> (hand_model::Model, Vec<Vec<RigidTransform>>) {
    let scene = dir.file("clip.yaml", scene);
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
    let model = hand_model::hand25_model().unwrap();
    let poses = telemetry_poses(&model, &csv);
    (model, poses)
}

#[test]
fn gltf_holds_the_hierarchy_and_reproduces_the_poses() {
    let dir = Scratch::new("export-gltf");
    let (model, poses) = export(&dir, SCENE);
    assert_eq!(poses.len(), 13);
    let (doc, buffers, _) = gltf::import(dir.path("clip.glb")).unwrap();
    let nodes: Vec<gltf::Node> = doc.nodes().collect();
    // A node per body, and the muscles' skinned mesh.
    assert_eq!(nodes.len(), model.bodies.len() + 1);
    assert_eq!(nodes[model.bodies.len()].name(), Some("muscles"));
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
        vec![0, model.bodies.len()]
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
    let (model, poses) = export(&dir, SCENE);
    assert_eq!(poses.len(), 13);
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

/// Every node's global transform (m) at `frame` of the glTF's animation.
fn node_globals(doc: &gltf::Document, buffers: &[gltf::buffer::Data], frame: usize) -> Vec<Mat4> {
    let nodes: Vec<gltf::Node> = doc.nodes().collect();
    let mut locals: Vec<(Quat, Vec3)> = nodes
        .iter()
        .map(|n| {
            let (t, r, _) = n.transform().decomposed();
            (Quat::from_array(r), Vec3::from(t))
        })
        .collect();
    for channel in doc.animations().next().unwrap().channels() {
        let reader = channel.reader(|b| Some(&buffers[b.index()]));
        let node = channel.target().node().index();
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Rotations(r) => {
                locals[node].0 = Quat::from_array(r.into_f32().nth(frame).unwrap());
            }
            gltf::animation::util::ReadOutputs::Translations(t) => {
                locals[node].1 = Vec3::from(t.into_iter().nth(frame).unwrap());
            }
            _ => {}
        }
    }
    let mut globals = vec![Mat4::IDENTITY; nodes.len()];
    let mut stack: Vec<(usize, Mat4)> = doc
        .default_scene()
        .unwrap()
        .nodes()
        .map(|n| (n.index(), Mat4::IDENTITY))
        .collect();
    while let Some((i, parent)) = stack.pop() {
        let (r, t) = locals[i];
        globals[i] = parent * Mat4::from_rotation_translation(r, t);
        stack.extend(nodes[i].children().map(|c| (c.index(), globals[i])));
    }
    globals
}

/// The skinned mesh of node `name` as Blender or any glTF player would pose it: each vertex
/// blended over its four joints' `globals` (m) and inverse bind matrices.
fn skinned_vertices(
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    name: &str,
    globals: &[Mat4],
) -> (Vec<Vec3>, Vec<Vec3>) {
    let node = doc.nodes().find(|n| n.name() == Some(name)).unwrap();
    let skin = node.skin().unwrap();
    let inverse_binds: Vec<Mat4> = skin
        .reader(|b| Some(&buffers[b.index()]))
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let joint_nodes: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let primitive = node.mesh().unwrap().primitives().next().unwrap();
    let reader = primitive.reader(|b| Some(&buffers[b.index()]));
    let positions: Vec<Vec3> = reader.read_positions().unwrap().map(Vec3::from).collect();
    let joints: Vec<[u16; 4]> = reader.read_joints(0).unwrap().into_u16().collect();
    let weights: Vec<[f32; 4]> = reader.read_weights(0).unwrap().into_f32().collect();
    let posed = positions
        .iter()
        .enumerate()
        .map(|(i, v)| {
            (0..4)
                .map(|k| {
                    let j = joints[i][k] as usize;
                    weights[i][k]
                        * (globals[joint_nodes[j]] * inverse_binds[j]).transform_point3(*v)
                })
                .sum()
        })
        .collect();
    (positions, posed)
}

/// The median, the given percentile and the largest of `values`.
fn spread(mut values: Vec<f32>, percentile: usize) -> (f32, f32, f32) {
    values.sort_by(f32::total_cmp);
    let n = values.len();
    (values[n / 2], values[n * percentile / 100], values[n - 1])
}

#[test]
fn exports_stand_the_hand_upright_at_the_origin_with_its_skin() {
    let dir = Scratch::new("export-frame");
    let (model, poses) = export(
        &dir,
        "duration: 0.8\nfps: 12\nskin: translucent\nposes:\n  - {t: 0.0, pose: rest}\n  - {t: 0.8, pose: fist}\n",
    );
    let (glb, bvh) = (dir.path("clip.glb"), dir.path("clip.bvh"));
    let meshes = hand_model::load_meshes(&model).unwrap();
    let skin = hand_model::load_skin(&model, &meshes).unwrap().unwrap();
    let (doc, buffers, _) = gltf::import(&glb).unwrap();

    // At rest the wrist sits at the origin, the fingers point up (+Y), the palm faces +Z.
    let rest = node_globals(&doc, &buffers, 0);
    let node = |name: &str| doc.nodes().position(|n| n.name() == Some(name)).unwrap();
    let at = |globals: &[Mat4], name: &str| globals[node(name)].transform_point3(Vec3::ZERO);
    assert!(at(&rest, "palm").length() < 1e-6, "{}", at(&rest, "palm"));
    let knuckle = at(&rest, "middle.proximal");
    assert!(
        knuckle.y > 0.05 && knuckle.x.abs() < 0.005 && knuckle.z.abs() < 0.01,
        "{knuckle}"
    );
    let last = node_globals(&doc, &buffers, 9);
    let tip = at(&last, "index.distal");
    assert!(
        tip.z > at(&rest, "index.distal").z + 0.02,
        "the fist curls to the palm: {tip}"
    );

    // The skin: a mesh skinned to the body nodes, its vertices the renderer's. Linear blend
    // skinning of the file's skin at the fist frame against the renderer's dual quaternions,
    // in the export frame.
    assert_eq!(
        doc.skins().next().unwrap().joints().count(),
        model.bodies.len()
    );
    let (positions, posed) = skinned_vertices(&doc, &buffers, "skin", &last);
    assert_eq!(positions.len(), skin.mesh.positions.len());
    let frame = ExportFrame::of(&model).unwrap();
    let rendered = skin.deform(&poses[9]);
    let off = posed
        .iter()
        .zip(&rendered.positions)
        .map(|(p, r)| p.distance(frame.point(*r) * 0.001) * 1000.0)
        .collect();
    let (median, p99, worst) = spread(off, 99);
    eprintln!(
        "linear blending against dual quaternions at the fist: median {median:.3} mm, 99th percentile {p99:.3} mm, worst {worst:.3} mm"
    );
    assert!(
        median < 0.05 && p99 < 2.0 && worst < 6.0,
        "{median} {p99} {worst}"
    );

    // The muscles: each tube ring follows its centreline's bodies; its centre against the
    // renderer's centreline at the fist, in the export frame.
    let (_, posed) = skinned_vertices(&doc, &buffers, "muscles", &last);
    let mut geometry = hand_render_gpu::HandGeometry::new(&model, meshes.clone());
    let drawn: Vec<Vec3> = geometry
        .muscle_tubes(&poses[9])
        .into_iter()
        .flat_map(|(samples, _)| samples)
        .collect();
    assert_eq!(posed.len(), drawn.len() * 8, "8 vertices a ring");
    let off = posed
        .chunks(8)
        .zip(&drawn)
        .map(|(ring, c)| {
            let centre = ring.iter().copied().sum::<Vec3>() / 8.0;
            centre.distance(frame.point(*c) * 0.001) * 1000.0
        })
        .collect();
    let (median, p95, worst) = spread(off, 95);
    eprintln!(
        "muscle centrelines, skinned against drawn at the fist: median {median:.3} mm, 95th percentile {p95:.3} mm, worst {worst:.3} mm"
    );
    assert!(
        median < 0.5 && p95 < 5.0 && worst < 10.0,
        "{median} {p95} {worst}"
    );

    // The BVH's root sits at the origin and its offsets are metres.
    let text = std::fs::read_to_string(&bvh).unwrap();
    let offsets: Vec<Vec3> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("OFFSET "))
        .map(|o| {
            let v: Vec<f32> = o.split(' ').map(|x| x.parse().unwrap()).collect();
            Vec3::new(v[0], v[1], v[2])
        })
        .collect();
    assert_eq!(offsets[0], Vec3::ZERO);
    assert!(
        offsets.iter().all(|o| o.length() < 0.3),
        "metres: {offsets:?}"
    );
}

#[test]
fn a_model_without_muscles_exports_bones_alone() {
    let dir = Scratch::new("export-no-muscles");
    let text = hand_model::thesis_model_yaml();
    let cut = text.find("\nmuscles:\n").unwrap();
    let model = dir.file(
        "bones.yaml",
        &format!("{}\nmuscles: []\ngroups: []\n", &text[..cut]),
    );
    let scene = dir.file("clip.yaml", "duration: 0.5\nfps: 12\n");
    let glb = dir.path("clip.glb");
    hand_render_ok(&[
        &scene,
        Path::new("--model"),
        &model,
        Path::new("--no-render"),
        Path::new("-q"),
        Path::new("--gltf"),
        &glb,
    ]);
    let (doc, _, _) = gltf::import(&glb).unwrap();
    let names: Vec<&str> = doc.nodes().filter_map(|n| n.name()).collect();
    assert!(!names.contains(&"muscles"), "{names:?}");
    assert_eq!(doc.skins().count(), 0, "no skinned mesh, no glTF skin");
    assert!(
        doc.accessors().all(|a| a.count() > 0),
        "glTF allows no empty accessor"
    );
}

#[test]
fn a_right_hand_exports_as_the_mirror_image_of_the_left() {
    let scene =
        "duration: 0.8\nfps: 12\nposes:\n  - {t: 0.0, pose: rest}\n  - {t: 0.8, pose: pinch}\n";
    let positions = |hand: &str| {
        let dir = Scratch::new(&format!("export-{hand}"));
        let scene = dir.file("clip.yaml", &format!("hand: {hand}\n{scene}"));
        let glb = dir.path("clip.glb");
        hand_render_ok(&[
            &scene,
            Path::new("--no-render"),
            Path::new("-q"),
            Path::new("--gltf"),
            &glb,
        ]);
        let (doc, buffers, _) = gltf::import(&glb).unwrap();
        let at = |frame: usize| -> Vec<(String, Vec3)> {
            let globals = node_globals(&doc, &buffers, frame);
            doc.nodes()
                .zip(globals)
                .filter_map(|(n, g)| Some((n.name()?.to_owned(), g.transform_point3(Vec3::ZERO))))
                .collect()
        };
        [at(0), at(9)]
    };
    let (left, right) = (positions("left"), positions("right"));
    let node =
        |nodes: &[(String, Vec3)], name: &str| nodes.iter().find(|(n, _)| n == name).unwrap().1;
    // Seen palm first (+Z towards the viewer), a left hand's thumb is on the left (-X), a
    // right hand's on the right.
    let thumb_side = |nodes: &[(String, Vec3)]| {
        node(nodes, "index.proximal").x - node(nodes, "little.proximal").x
    };
    assert!(thumb_side(&left[0]) < -0.03 && thumb_side(&right[0]) > 0.03);
    // Every node, at rest and in the pinch, is the left's reflected through the hand's
    // sagittal plane, x = 0.
    for (l, r) in left.iter().zip(&right) {
        for ((name, a), (_, b)) in l.iter().zip(r) {
            let image = Vec3::new(-a.x, a.y, a.z);
            assert!(image.distance(*b) < 1e-4, "{name}: {a} against {b}");
        }
    }
}
