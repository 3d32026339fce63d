//! Masses and inertias of the rigid bodies, from their bone meshes at bone density.

use glam::{Mat3, Vec3};

use crate::mesh::Mesh;
use crate::model::Model;

/// Mass properties of one rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMass {
    /// Mass (kg).
    pub mass: f32,
    /// Centre of mass in rest-pose world coordinates (mm).
    pub centre: Vec3,
    /// Inertia tensor about the centre of mass, world axes (kg mm^2).
    pub inertia: Mat3,
}

/// Mass properties of every body: each bone's mesh volume times `model.bone_density`,
/// combined per body with the parallel-axis theorem. `meshes` is in bone order.
pub fn body_masses(model: &Model, meshes: &[Mesh]) -> Vec<BodyMass> {
    let solids: Vec<_> = meshes.iter().map(Mesh::solid_properties).collect();
    model
        .bodies
        .iter()
        .map(|body| {
            let mass: f32 = body
                .bones
                .iter()
                .map(|&b| solids[b.index()].volume * model.bone_density)
                .sum();
            let centre = if mass > 0.0 {
                body.bones
                    .iter()
                    .map(|&b| {
                        solids[b.index()].centroid * solids[b.index()].volume * model.bone_density
                    })
                    .sum::<Vec3>()
                    / mass
            } else {
                Vec3::ZERO
            };
            let inertia = body.bones.iter().fold(Mat3::ZERO, |acc, &b| {
                let s = &solids[b.index()];
                let m = s.volume * model.bone_density;
                let d = s.centroid - centre;
                let shift = Mat3::from_diagonal(Vec3::splat(d.length_squared())) - outer(d, d);
                acc + s.inertia * model.bone_density + shift * m
            });
            BodyMass {
                mass,
                centre,
                inertia,
            }
        })
        .collect()
}

fn outer(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_cols(a * b.x, a * b.y, a * b.z)
}
