//! A right hand from the model's left one: every position reflected through the hand's
//! sagittal plane (through the wrist centre, square to the radial direction), every hinge
//! axis reflected and reversed, so that each joint keeps its name, range and sign (a positive
//! angle flexes, abducts or pronates either hand), and every mesh reflected with its
//! triangles' winding reversed, so that they still face outwards.

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use glam::{Quat, Vec3};

use crate::frame::{HandFrame, MissingJoint};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::pose::RigidTransform;

/// Which hand a run simulates: the model file's own (the thesis's is a left hand), or its
/// mirror image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Side {
    /// The model as written: for the built-in hands, a left hand.
    #[default]
    Left,
    /// The model mirrored ([`Model::mirrored`]).
    Right,
}

impl Side {
    /// Both hands, in the order their names are listed.
    pub const ALL: [Side; 2] = [Side::Left, Side::Right];

    /// The name a scene's `hand` key and `--hand` give it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}

impl FromStr for Side {
    type Err = ();

    fn from_str(s: &str) -> Result<Self, ()> {
        Self::ALL
            .into_iter()
            .find(|side| side.name() == s)
            .ok_or(())
    }
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A reflection through a plane: `p - 2 ((p - origin) . normal) normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    /// A point of the plane (mm).
    pub origin: Vec3,
    /// The plane's unit normal.
    pub normal: Vec3,
}

impl Mirror {
    /// The reflection through `model`'s sagittal plane: the plane through its wrist centre
    /// whose normal is its radial direction ([`HandFrame`]).
    pub fn of(model: &Model) -> Result<Self, MissingJoint> {
        let hand = HandFrame::of(model)?;
        Ok(Self {
            origin: hand.centre,
            normal: hand.radial,
        })
    }

    /// A point's image.
    pub fn point(&self, p: Vec3) -> Vec3 {
        p - 2.0 * (p - self.origin).dot(self.normal) * self.normal
    }

    /// A direction's image (a normal, a displacement).
    pub fn direction(&self, v: Vec3) -> Vec3 {
        v - 2.0 * v.dot(self.normal) * self.normal
    }

    /// A hinge axis's image: the reflected axis reversed, so that a turn by the same angle
    /// about it is the mirror image of the original turn (rotation axes are pseudovectors).
    pub fn axis(&self, a: Vec3) -> Vec3 {
        -self.direction(a)
    }

    /// A body's motion from rest, as the motion of its image: `motion(t).apply(point(p)) ==
    /// point(t.apply(p))`. Reflection conjugates a rotation about `a` into the same-angle
    /// rotation about [`Mirror::axis`]`(a)`.
    pub fn motion(&self, t: &RigidTransform) -> RigidTransform {
        let v = self.axis(Vec3::new(t.rotation.x, t.rotation.y, t.rotation.z));
        let rotation = Quat::from_xyzw(v.x, v.y, v.z, t.rotation.w);
        let c = self.point(Vec3::ZERO);
        RigidTransform {
            rotation,
            translation: self.point(t.apply(c)),
        }
    }

    /// A mesh's image: positions and normals reflected, each triangle's winding reversed.
    pub fn mesh(&self, mesh: &Mesh) -> Mesh {
        Mesh {
            positions: mesh.positions.iter().map(|&p| self.point(p)).collect(),
            normals: mesh.normals.iter().map(|&n| self.direction(n)).collect(),
            indices: mesh
                .indices
                .chunks_exact(3)
                .flat_map(|t| [t[0], t[2], t[1]])
                .collect(),
        }
    }
}

impl Model {
    /// Which hand this is: [`Side::Right`] once mirrored from its file.
    pub fn side(&self) -> Side {
        match self.mirror {
            Some(_) => Side::Right,
            None => Side::Left,
        }
    }

    /// The model as the `side` hand: itself for the left, its mirror image for the right.
    pub fn as_side(&self, side: Side) -> Result<Cow<'_, Model>, MissingJoint> {
        Ok(match side {
            Side::Left => Cow::Borrowed(self),
            Side::Right => Cow::Owned(self.mirrored()?),
        })
    }

    /// The model's mirror image ([`Mirror::of`]): bone pivots, joint positions and axes,
    /// fingertips and control points reflected; the meshes [`crate::load_meshes`] and
    /// [`crate::load_skin`] read for it are reflected too. Names, ranges, muscles' rest
    /// lengths and every other number are the same. Mirroring a mirrored model gives back
    /// the original (up to round-off in its positions).
    pub fn mirrored(&self) -> Result<Model, MissingJoint> {
        let mirror = Mirror::of(self)?;
        let mut model = self.clone();
        for bone in &mut model.bones {
            bone.pivot = mirror.point(bone.pivot);
        }
        for body in &mut model.bodies {
            body.tip = body.tip.map(|t| mirror.point(t));
            for joint in &mut body.joints {
                joint.position = mirror.point(joint.position);
                joint.axis = mirror.axis(joint.axis);
            }
        }
        for muscle in &mut model.muscles {
            for point in &mut muscle.points {
                point.rest = mirror.point(point.rest);
                if let Some(share) = &mut point.share {
                    share.pivot = mirror.point(share.pivot);
                }
                if let Some(pulley) = &mut point.pulley {
                    pulley.pivot = mirror.point(pulley.pivot);
                    pulley.along = mirror.direction(pulley.along);
                }
            }
        }
        model.mirror = match self.mirror {
            Some(_) => None,
            None => Some(mirror),
        };
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::body_transforms;

    #[test]
    fn a_mirrored_hand_moves_as_the_mirror_image_of_the_original() {
        let model = crate::hand25_model().unwrap();
        let right = model.mirrored().unwrap();
        let mirror = right.mirror.unwrap();
        let mut angles = vec![0.0; model.dof()];
        for (i, a) in angles.iter_mut().enumerate() {
            *a = 0.1 + 0.03 * i as f32;
        }
        let left_bodies = body_transforms(&model, &angles);
        let right_bodies = body_transforms(&right, &angles);
        for (b, body) in model.bodies.iter().enumerate() {
            let Some(tip) = body.tip else { continue };
            let left_tip = left_bodies[b].apply(tip);
            let right_tip = right_bodies[b].apply(mirror.point(tip));
            assert!(
                mirror.point(left_tip).distance(right_tip) < 1e-3,
                "{}",
                body.name
            );
        }
        // The radial direction flips: the thumb is on the other side of the plane.
        let thumb = model.joint("thumb.mcp").unwrap().1.position;
        let side = (thumb - mirror.origin).dot(mirror.normal);
        let mirrored =
            (right.joint("thumb.mcp").unwrap().1.position - mirror.origin).dot(mirror.normal);
        assert!(side > 10.0 && mirrored < -10.0, "{side} {mirrored}");
        assert_eq!(right.mirrored().unwrap().mirror, None);
        // The left hand's motions, mirrored, are the right hand's.
        for (b, (l, r)) in left_bodies.iter().zip(&right_bodies).enumerate() {
            let p = model.bodies[b]
                .tip
                .unwrap_or(mirror.origin + Vec3::splat(20.0));
            let via_motion = mirror.motion(l).apply(mirror.point(p));
            let off = via_motion.distance(r.apply(mirror.point(p)));
            assert!(off < 1e-2, "body {b}: {off} mm");
        }
    }

    #[test]
    fn a_mirrored_mesh_keeps_its_volume_and_faces_outwards() {
        let model = crate::thesis_model().unwrap();
        let mesh = &crate::load_meshes(&model).unwrap()[3];
        let mirror = Mirror::of(&model).unwrap();
        let image = mirror.mesh(mesh);
        let (a, b) = (mesh.solid_properties(), image.solid_properties());
        assert!((a.volume - b.volume).abs() < 1e-3 * a.volume, "{a:?} {b:?}");
        assert!(mirror.point(a.centroid).distance(b.centroid) < 1e-3);
    }
}
