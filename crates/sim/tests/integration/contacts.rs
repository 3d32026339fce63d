//! The library's contact poses on the 25-degree hand: the pads that a pose brings together
//! end within 2 mm of each other, skin to skin, with collisions on (the fingertips' pulps
//! stopping each other) and off (the poses' targets are where those contacts settle); with
//! collisions on no bone enters another by more than 0.5 mm.

use glam::Vec3;
use hand_model::contact::pad_separation;
use hand_model::pose::RigidTransform;
use hand_model::poses::PoseLibrary;
use hand_model::{Mesh, Model, Skin};
use hand_sim::{ControlParams, HandSim, PoseTargets, SimOptions, SimParams, Timeline};
use rapier3d::parry::query::PointQuery;
use rapier3d::parry::shape::ConvexPolyhedron;
use rapier3d::prelude::Pose;

/// Each contact pose and the fingers whose pads the thumb's meets.
const CONTACTS: [(&str, &[&str]); 8] = [
    ("pinch", &["index"]),
    ("asl9", &["index"]),
    ("ok", &["index"]),
    ("asl0", &["index"]),
    ("tripod", &["index", "middle"]),
    ("asl8", &["middle"]),
    ("asl7", &["ring"]),
    ("asl6", &["little"]),
];

/// The body motions of each frame over the last half second up to 2 s after a move from rest
/// to `pose` that ends at 0.8 s (as `poses --check` settles it), the wrist free, and which
/// joints a contact holds at the end.
fn settled(
    model: &Model,
    meshes: &[Mesh],
    options: &SimOptions,
    pose: &str,
) -> (Vec<Vec<RigidTransform>>, Vec<bool>) {
    let library = PoseLibrary::built_in(model).unwrap();
    let pose = library.poses.iter().find(|p| p.name == pose).unwrap();
    let timeline = Timeline::new(model.muscles.len());
    let mut sim = HandSim::new(model, meshes, &SimParams::default(), options, timeline).unwrap();
    let targets = PoseTargets::from_rest_to(model, pose, 0.8);
    sim.track(targets, ControlParams::default()).unwrap();
    let mut frames = Vec::new();
    while sim.time() < 2.0 - 1e-9 {
        sim.step_frame().unwrap();
        if sim.time() > 1.5 + 1e-9 {
            frames.push(sim.snapshot().bodies);
        }
    }
    (frames, sim.joints_in_contact())
}

/// The deepest that any vertex of a thumb bone lies inside a finger bone's convex hull, or a
/// finger bone's inside a thumb bone's (mm).
fn deepest_bone_overlap(model: &Model, meshes: &[Mesh], bodies: &[RigidTransform]) -> f32 {
    let posed = |bone: usize| -> Vec<_> {
        let motion = bodies[model.bones[bone].body.index()];
        meshes[bone]
            .positions
            .iter()
            .map(|&p| motion.apply(p))
            .collect()
    };
    let is_thumb = |bone: usize| {
        model.bodies[model.bones[bone].body]
            .name
            .starts_with("thumb.")
    };
    let is_finger = |bone: usize| {
        let name = &model.bodies[model.bones[bone].body].name;
        ["index.", "middle.", "ring.", "little."]
            .iter()
            .any(|f| name.starts_with(f))
    };
    let mut deepest = 0.0f32;
    for a in (0..model.bones.len()).filter(|&b| is_thumb(b)) {
        for b in (0..model.bones.len()).filter(|&b| is_finger(b)) {
            for (inner, outer) in [(a, b), (b, a)] {
                let Some(hull) = ConvexPolyhedron::from_convex_hull(&posed(outer)) else {
                    continue;
                };
                for p in posed(inner) {
                    let projection = hull.project_point(&Pose::IDENTITY, p, false);
                    if projection.is_inside {
                        deepest = deepest.max((projection.point - p).length());
                    }
                }
            }
        }
    }
    deepest
}

#[test]
fn contact_poses_meet_skin_to_skin() {
    let model = hand_model::hand25_model().unwrap();
    let meshes = hand_model::load_meshes(&model).unwrap();
    let skin: Skin = hand_model::load_skin(&model, &meshes).unwrap().unwrap();
    let thumb = model.body("thumb.distal").unwrap();
    let mut failures = Vec::new();
    for collisions in [true, false] {
        let options = SimOptions {
            collisions,
            soft_tissue: skin.pulps(&model),
            ..SimOptions::default()
        };
        for (pose, fingers) in CONTACTS {
            let (frames, in_contact) = settled(&model, &meshes, &options, pose);
            let bodies = frames.last().expect("frames after 1.5 s");
            let case = format!("{pose}, collisions {collisions}");
            // What a contact holds: the joints of the digits that touch, and neither the
            // wrist nor the forearm, which move both sides.
            let held = |joint: &str| in_contact[model.joint(joint).unwrap().0.index()];
            let touching = collisions && held("thumb.ip") && held(&format!("{}.dip", fingers[0]));
            if collisions != touching || held("wrist.flexion") || held("forearm.pronation") {
                failures.push(format!("{case}: joints held by a contact {in_contact:?}"));
            }
            // The median over the frames: the palm's free cupping joints, held on their stops
            // by the muscles, give by up to a degree from frame to frame (`asl7`'s ring: the
            // pads 1.5 mm apart in most frames, 2.7 in some).
            let deformed: Vec<Vec<Vec3>> =
                frames.iter().map(|b| skin.deform(b).positions).collect();
            for finger in fingers {
                let pad = model.body(&format!("{finger}.distal")).unwrap();
                let mut gaps: Vec<f32> = deformed
                    .iter()
                    .map(|d| pad_separation(&skin, d, thumb, pad).unwrap())
                    .collect();
                gaps.sort_by(f32::total_cmp);
                let gap = gaps[gaps.len() / 2];
                eprintln!(
                    "{case}: thumb to {finger} pad {gap:+.2} mm (frames {:+.2} to {:+.2})",
                    gaps[0],
                    gaps[gaps.len() - 1]
                );
                if gap.abs() > 2.0 {
                    failures.push(format!("{case}: thumb to {finger} {gap:+.2} mm"));
                }
            }
            let overlap = deepest_bone_overlap(&model, &meshes, bodies);
            eprintln!("{case}: deepest bone overlap {overlap:.2} mm");
            if collisions && overlap > 0.5 {
                failures.push(format!("{case}: bones overlap by {overlap:.2} mm"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
