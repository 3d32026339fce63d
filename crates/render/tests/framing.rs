//! `framing: hand`: the hand's bounding box fills at least 70 % of the frame's width or
//! height, whichever binds, in every preset, at rest and in a fist, with one camera fitted
//! to the box of both poses (as a clip from rest into a fist has it).

use glam::{Vec3, Vec4};
use hand_model::frame::HandFrame;
use hand_model::pose::body_transforms;
use hand_model::poses::PoseLibrary;
use hand_render_gpu::{Framing, Preset};

/// Every hand vertex (all bodies but the fixed forearm) at joint angles `degrees`.
fn hand_points(
    model: &hand_model::Model,
    meshes: &[hand_model::Mesh],
    degrees: &[f32],
) -> Vec<Vec3> {
    let radians: Vec<f32> = degrees.iter().map(|d| d.to_radians()).collect();
    let bodies = body_transforms(model, &radians);
    let bodies = &bodies;
    model
        .bones
        .iter()
        .zip(meshes)
        .filter(|(bone, _)| !model.is_forearm(bone.body))
        .flat_map(|(bone, mesh)| {
            mesh.positions
                .iter()
                .map(move |p| bodies[bone.body.index()].apply(*p))
        })
        .collect()
}

#[test]
fn the_hand_fills_the_frame_in_every_preset() {
    let model = hand_model::thesis_model().unwrap();
    let meshes = hand_model::load_meshes(&model).unwrap();
    let hand = HandFrame::of(&model).unwrap();
    let library = PoseLibrary::built_in(&model).unwrap();
    let rest = hand_points(&model, &meshes, &vec![0.0; model.dof()]);
    let fist = hand_points(
        &model,
        &meshes,
        &library.get("fist").unwrap().unwrap().angles_deg,
    );
    let framing = Framing::hand_box(rest.iter().chain(&fist).copied(), 0.015, hand);
    let aspect = 16.0 / 9.0;
    for (name, preset) in Preset::ALL {
        let camera = framing.camera(preset, aspect);
        let view_projection = camera.view_projection(aspect);
        for (pose, points) in [("rest", &rest), ("fist", &fist)] {
            // The pose's own box along the hand's axes, projected.
            let corners = Framing::hand_box(points.iter().copied(), 0.0, hand).corners;
            let (lo, hi) = corners.iter().fold(
                (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN)),
                |(lo, hi), c| {
                    let clip = view_projection * Vec4::new(c.x, c.y, c.z, 1.0);
                    let ndc = glam::Vec2::new(clip.x, clip.y) / clip.w;
                    (lo.min(ndc), hi.max(ndc))
                },
            );
            // NDC spans 2 in each direction; clamp to what is on screen.
            let width = (hi.x.min(1.0) - lo.x.max(-1.0)) / 2.0;
            let height = (hi.y.min(1.0) - lo.y.max(-1.0)) / 2.0;
            let fill = width.max(height);
            println!("{name}, {pose}: width {width:.2}, height {height:.2}");
            assert!(
                fill >= 0.7,
                "{name}, {pose}: fills {width:.2} of the width, {height:.2} of the height"
            );
            assert!(
                lo.x >= -1.001 && hi.x <= 1.001 && lo.y >= -1.001 && hi.y <= 1.001,
                "{name}, {pose}: the hand leaves the frame: {lo} {hi}"
            );
        }
    }
}
