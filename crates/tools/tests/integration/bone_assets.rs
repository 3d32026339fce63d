//! The shipped bone meshes: closed, outward-facing, within their triangle budgets, laid on
//! their joints, clear of the tendons; and regenerated identically by `make-meshes` when the
//! MyoHand source meshes are at hand.

use std::path::{Path, PathBuf};

use hand_model::{Mesh, Model};
use hand_tools::anatomical::{control_point_depths, triangle_budget};
use hand_tools::skeleton::{BoneRole, bone_targets};

/// How far a registered long bone's ends may lie from its joint ends along its axis (mm): a
/// phalanx's base sits past the joint centre by about the radius of the head it turns on, and
/// a head reaches past its joint centre by its own radius.
const JOINT_END_TOLERANCE_MM: f32 = 9.0;
/// How far off its joint axis a long bone's centre of volume may lie (mm).
const AXIS_TOLERANCE_MM: f32 = 4.0;
/// How deep a muscle control point may lie inside the bone it rides on (mm).
const MAX_CONTROL_POINT_DEPTH_MM: f32 = 5.0;
/// The whole skeleton's triangle budget.
const SKELETON_TRIANGLES: usize = 60_000;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn shipped() -> (Model, Vec<Mesh>) {
    let model = Model::load(&root().join("assets/hand/model.yaml")).unwrap();
    let meshes = hand_model::load_meshes(&model).unwrap();
    (model, meshes)
}

#[test]
fn every_bone_is_closed_outward_and_within_budget() {
    let (model, meshes) = shipped();
    let targets = bone_targets(&model).unwrap();
    let mut total = 0;
    for ((bone, mesh), target) in model.bones.iter().zip(&meshes).zip(&targets) {
        assert!(mesh.is_watertight(), "{} is not closed", bone.name);
        let solid = mesh.solid_properties();
        assert!(solid.volume > 0.0, "{} faces inward", bone.name);
        // Closed with a positive volume, the triangles face outward; the vertex normals the
        // renderer shades with must agree with them.
        let faces = mesh.smooth_normals();
        let agree = faces
            .iter()
            .zip(&mesh.normals)
            .filter(|(f, n)| f.dot(**n) > 0.9)
            .count();
        assert_eq!(
            agree,
            mesh.positions.len(),
            "{}: normals against the winding",
            bone.name
        );
        let triangles = mesh.indices.len() / 3;
        assert!(
            triangles <= triangle_budget(target.role),
            "{}: {triangles} triangles",
            bone.name
        );
        total += triangles;
    }
    assert!(total <= SKELETON_TRIANGLES, "{total} triangles");
}

#[test]
fn long_bones_lie_on_their_joints() {
    let (model, meshes) = shipped();
    for ((bone, mesh), target) in model
        .bones
        .iter()
        .zip(&meshes)
        .zip(bone_targets(&model).unwrap())
    {
        if !matches!(
            target.role,
            BoneRole::Phalanx { .. } | BoneRole::Metacarpal { .. }
        ) {
            continue;
        }
        let axis = target.axis();
        let along: Vec<f32> = mesh
            .positions
            .iter()
            .map(|p| (*p - target.start).dot(axis))
            .collect();
        let lo = along.iter().copied().fold(f32::MAX, f32::min);
        let hi = along.iter().copied().fold(f32::MIN, f32::max);
        let centroid = mesh.solid_properties().centroid - target.start;
        let off_axis = (centroid - axis * centroid.dot(axis)).length();
        assert!(
            lo.abs() < JOINT_END_TOLERANCE_MM,
            "{}: starts {lo} mm from its start",
            bone.name
        );
        assert!(
            (hi - target.length()).abs() < JOINT_END_TOLERANCE_MM,
            "{}: ends {} mm from its end",
            bone.name,
            hi - target.length()
        );
        assert!(
            off_axis < AXIS_TOLERANCE_MM,
            "{}: {off_axis} mm off its axis",
            bone.name
        );
    }
}

#[test]
fn tendons_run_outside_the_bones() {
    let (model, meshes) = shipped();
    let depths = control_point_depths(&model, &meshes);
    let (muscle, k, bone, depth) = &depths[0];
    eprintln!("deepest: {muscle} point {k} on {bone}: {depth:.2} mm");
    assert!(
        *depth < MAX_CONTROL_POINT_DEPTH_MM,
        "{muscle} point {k} lies {depth} mm inside {bone}"
    );
}

/// The unpacked `myo_sim` folder of the myo-sim 0.2.3 wheel, from `MYO_SIM_DIR`.
fn myo_sim() -> Option<PathBuf> {
    std::env::var_os("MYO_SIM_DIR").map(PathBuf::from)
}

#[test]
#[ignore = "needs the myo-sim 0.2.3 wheel unpacked, named by MYO_SIM_DIR (README, How the model was derived: \
            MYO_SIM_DIR=/tmp/w/myo_sim cargo test --release -p hand-tools --test integration -- \
            --ignored)"]
fn meshes_are_regenerated_identically() {
    let (model, _) = shipped();
    let dir = myo_sim().expect("MYO_SIM_DIR names the unpacked myo_sim folder of the wheel");
    let (generated, _) = hand_tools::make_meshes::bone_meshes(&model, Some(&dir)).unwrap();
    for (bone, (mesh, _)) in model.bones.iter().zip(generated) {
        let path = root()
            .join("assets/bones")
            .join(format!("{}.obj", bone.name));
        let shipped = std::fs::read_to_string(&path).unwrap();
        assert!(
            body(&mesh.to_obj("")) == body(&shipped),
            "assets/bones/{}.obj is stale: run make-meshes --myo-sim",
            bone.name
        );
    }
}

#[test]
fn bones_the_data_set_lacks_are_the_generated_capsules() {
    let (model, _) = shipped();
    let (capsules, _) = hand_tools::make_meshes::bone_meshes(&model, None).unwrap();
    let targets = bone_targets(&model).unwrap();
    for ((bone, (capsule, _)), target) in model.bones.iter().zip(capsules).zip(targets) {
        if hand_tools::myohand::body_for(target.role).is_some() {
            continue;
        }
        let path = root()
            .join("assets/bones")
            .join(format!("{}.obj", bone.name));
        let shipped = std::fs::read_to_string(&path).unwrap();
        assert!(
            body(&capsule.to_obj("")) == body(&shipped),
            "assets/bones/{}.obj is stale: run make-meshes",
            bone.name
        );
    }
}

/// An OBJ file's lines other than comments.
fn body(s: &str) -> Vec<String> {
    s.lines()
        .filter(|l| !l.starts_with('#'))
        .map(str::to_owned)
        .collect()
}

#[test]
#[ignore = "needs the myo-sim 0.2.3 wheel unpacked, named by MYO_SIM_DIR (as above)"]
fn the_25_degree_hand_is_regenerated_identically() {
    let dir = myo_sim().expect("MYO_SIM_DIR names the unpacked myo_sim folder of the wheel");
    let sources =
        hand_tools::hand25::Sources::load(&root().join("assets/hand/model.yaml"), &dir).unwrap();
    let generated = hand_tools::hand25::generate(&sources).unwrap();
    let shipped = std::fs::read_to_string(root().join("assets/hand/hand25.yaml")).unwrap();
    assert!(
        generated == shipped,
        "assets/hand/hand25.yaml is stale: run make-hand --myo-sim"
    );
}
