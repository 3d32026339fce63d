//! With collisions on, a fist's fingertips stop at the palm instead of passing through it.

use crate::common::*;
use hand_model::{Bone, Mesh};
use hand_sim::{HandSim, SimOptions, SimParams};
use rapier3d::parry::query::PointQuery;
use rapier3d::parry::shape::ConvexPolyhedron;
use rapier3d::prelude::Pose;

/// The deepest any distal-phalanx vertex goes inside the palm's collision hull (mm) while the
/// hand closes into a fist, all finger and thumb flexors at full activation.
fn deepest_fingertip_penetration(collisions: bool) -> f32 {
    let (model, meshes) = hand();
    let fist: Vec<(&str, Vec<(f32, f32)>)> = ["thumb", "index", "middle", "ring", "little"]
        .iter()
        .map(|d| {
            (
                Box::leak(format!("{d}.flexors").into_boxed_str()) as &str,
                ramp(),
            )
        })
        .collect();
    let timeline = timeline(model, &fist);
    let options = SimOptions {
        collisions,
        locked: vec!["wrist.flexion".into(), "wrist.abduction".into()],
        ..Default::default()
    };
    let mut sim = HandSim::new(model, meshes, &SimParams::default(), &options, timeline).unwrap();
    let palm = model.body("palm").unwrap();
    let hulls: Vec<ConvexPolyhedron> =
        ConvexPolyhedron::from_convex_hull(&hand_sim::collision_shape_points(model, meshes, palm))
            .into_iter()
            .collect();
    let distal: Vec<(&Bone, &Mesh)> = model
        .bones
        .iter()
        .zip(meshes)
        .filter(|(b, _)| b.part.contains("Distal"))
        .collect();
    let mut deepest = 0.0f32;
    for _ in 0..36 {
        sim.step_frame().unwrap();
        let snap = sim.snapshot();
        // Work in the palm's rest frame: move each fingertip vertex by its body's motion, then
        // back by the palm's.
        let palm_motion = snap.body(palm);
        for (bone, mesh) in &distal {
            let motion = snap.body(bone.body);
            for v in &mesh.positions {
                let world = motion.apply(*v);
                let local = palm_motion.rotation.inverse() * (world - palm_motion.translation);
                for hull in &hulls {
                    let projection = hull.project_point(&Pose::IDENTITY, local, false);
                    if projection.is_inside {
                        deepest = deepest.max((projection.point - local).length());
                    }
                }
            }
        }
    }
    deepest
}

#[test]
fn a_fist_stops_at_the_palm() {
    let without = deepest_fingertip_penetration(false);
    let with = deepest_fingertip_penetration(true);
    eprintln!(
        "deepest fingertip penetration: {without:.2} mm without collisions, {with:.2} mm with"
    );
    assert!(
        without > 1.0,
        "the fist should reach into the palm when nothing stops it ({without} mm)"
    );
    assert!(with <= 1.0, "{with} mm");
}
