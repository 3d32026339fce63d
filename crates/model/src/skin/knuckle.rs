//! The skin on the outside of a bent hinge wraps round the joint's head, as the dorsal skin
//! of a knuckle does, instead of standing out in a ridge.
//!
//! Dual-quaternion blending turns a vertex in a joint's band about the hinge by its share `φ`
//! of the joint's angle and keeps its distance from the axis. On the outside of the bend a
//! vertex `h` above the axis and `x` along its segment is `sqrt(x² + h²)` from it, so the
//! band's vertices stand out past where a surface wrapped round the joint lies: the outside
//! of a flexed finger came to a point at every joint.
//!
//! Here each vertex on the outside keeps its direction round the axis, `ψ` (from the outside
//! of the bend at rest towards the child), and moves along it onto the surface its own skin
//! line wraps to. The parent's line keeps its normal at `-β/2`, `β` the hinge's bend at rest
//! seen from this side; the child's turns from `β/2` to `β/2 + θ`, `θ` the angle from rest;
//! between them lies the arc round the axis. A vertex's own line is its distance from the
//! axis along its side's normal at rest, `h = r cos(ψ - c)`, `c` the nearest normal direction
//! (`ψ` itself between them, on a convex rest bend's arc); the posed surface is `h / cos(ψ' -
//! c')` from the axis along `ψ' = ψ + φ`, `c'` the nearest posed normal. So the distance from
//! the axis scales by `cos(ψ - c) / cos(ψ' - c')`: exactly 1 at rest and wherever the vertex
//! follows one side alone, and never more than 1 on the outside's arc (the correction takes in
//! what the blend let stand out). The normal turns with it to the wrapped surface's, by
//! `c' - c - φ` about the axis. The side is the outside of the whole bend, `β + θ`; both fade
//! from the outside's middle to nothing at the sides of the hinge, by the vertex's direction
//! round the axis, and with how wholly it follows the hinge's two sides.
//!
//! The inside of the bend is left to the blend: its band is as wide as the joint needs not to
//! fold the palmar skin ([`super::BLEND_FRACTION`]). The renderer's vertex shader does the
//! same from a per-vertex knuckle index and weight and each knuckle in the skin's uniform
//! block.

use glam::{Quat, Vec3};

use super::smoothstep_over;
use crate::pose::RigidTransform;

/// One hinge whose skin wraps round its head on the outside of the bend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knuckle {
    /// The body the hinge turns.
    pub child: u32,
    /// The body it turns on.
    pub parent: u32,
    /// A point on the hinge's axis, at rest.
    pub origin: Vec3,
    /// The unit axis, at rest (a positive turn about it flexes).
    pub axis: Vec3,
    /// The unit direction across the axis that bisects the two segments' outsides at rest:
    /// the outside of a flexed bend (`-outside` of an extended one). `axis x outside` points
    /// along the bend's bisector, towards the child.
    pub outside: Vec3,
    /// The hinge's bend at rest (radians, positive flexed): the turn about `axis` from the
    /// parent's segment to the child's.
    pub rest_bend: f32,
}

/// Where the vertex's direction round the axis passes from the hinge's sides (no wrap) to
/// the outside's middle (the whole wrap): the cosine of its angle from the outside, in the
/// plane across the segment, at either end of a smoothstep.
const FADE: [f32; 2] = [0.3, 0.8];

impl Knuckle {
    /// The hinge's angle from rest (radians about `axis`) in `bodies`: the child's turn
    /// against the parent.
    pub fn angle(&self, bodies: &[RigidTransform]) -> f32 {
        self.turn_of(
            bodies[self.parent as usize].rotation,
            bodies[self.child as usize].rotation,
        )
    }

    /// How far `rotation` (a body's or a blended vertex's motion from rest) turns about the
    /// axis against the parent's, `parent`.
    pub fn turn_of(&self, parent: Quat, rotation: Quat) -> f32 {
        let q = parent.inverse() * rotation;
        let q = if q.w < 0.0 { -q } else { q };
        2.0 * Vec3::new(q.x, q.y, q.z).dot(self.axis).atan2(q.w)
    }

    /// The wrap of a vertex at rest position `p` with normal `n` that the blend turns by
    /// `turn` about the axis while the hinge stands at `angle` from rest, taken by `weight`
    /// (0-1): its rest position scaled towards the axis and its normal turned about it (both
    /// unchanged off the outside).
    pub fn wrap(&self, p: Vec3, n: Vec3, angle: f32, turn: f32, weight: f32) -> (Vec3, Vec3) {
        if angle == 0.0 || weight <= 0.0 {
            return (p, n);
        }
        // Seen from the outside of the whole bend, where flexion turns towards +psi.
        let side = if self.rest_bend + angle < 0.0 {
            -1.0
        } else {
            1.0
        };
        let (rest_bend, angle) = (self.rest_bend * side, angle * side);
        let turn = (turn * side).clamp(angle.min(0.0), angle.max(0.0));
        let d = p - self.origin;
        let across = d.dot(self.axis);
        let radial = d - self.axis * across;
        let own = d
            .dot(self.axis.cross(self.outside))
            .atan2(d.dot(self.outside) * side);
        let at_rest = normal_at_rest(own, rest_bend);
        let height = radial.length() * (own - at_rest).cos();
        if height <= 0.0 {
            return (p, n);
        }
        let fade =
            weight * smoothstep_over(FADE, height / (height * height + across * across).sqrt());
        if fade == 0.0 {
            return (p, n);
        }
        let posed = own + turn;
        let wrapped = posed.clamp(-0.5 * rest_bend, 0.5 * rest_bend + angle);
        let scale = 1.0 + ((own - at_rest).cos() / (posed - wrapped).cos() - 1.0) * fade;
        let normal_turn = (wrapped - at_rest - turn) * side * fade;
        (
            self.origin + self.axis * across + radial * scale,
            Quat::from_axis_angle(self.axis, normal_turn) * n,
        )
    }
}

/// The direction of the skin's normal at rest nearest `psi`, on a bend of `rest_bend` seen
/// from its outside (its segments' normals at `-rest_bend / 2` and `rest_bend / 2`, `psi`
/// itself between them on a convex bend's arc; on a concave one, each side's own).
fn normal_at_rest(psi: f32, rest_bend: f32) -> f32 {
    let half = 0.5 * rest_bend;
    if rest_bend >= 0.0 {
        psi.clamp(-half, half)
    } else if psi < 0.0 {
        -half
    } else {
        half
    }
}

#[cfg(test)]
mod tests {
    use std::f32::consts::FRAC_PI_2;

    use super::*;

    /// A hinge about -z at the origin, straight at rest: the parent along -x, the child
    /// along +x, so that a positive turn flexes the child towards -y and +y is the outside.
    fn straight() -> Knuckle {
        Knuckle {
            child: 1,
            parent: 0,
            origin: Vec3::ZERO,
            axis: -Vec3::Z,
            outside: Vec3::X.cross(-Vec3::Z),
            rest_bend: 0.0,
        }
    }

    #[test]
    fn the_outside_of_a_right_angle_wraps_onto_the_arc() {
        let k = straight();
        assert_eq!(k.axis.cross(k.outside), Vec3::X);
        // A vertex 6 mm along the child, 8 mm up, turned half way by the blend: the blend
        // alone leaves it 10 mm from the axis; wrapped, it lies on the 8 mm arc.
        let p = Vec3::new(6.0, 8.0, 0.0);
        let (rest, normal) = k.wrap(p, Vec3::Y, FRAC_PI_2, FRAC_PI_2 / 2.0, 1.0);
        assert!((rest.length() - 8.0).abs() < 1e-4, "{rest}");
        // Its direction round the axis is kept, and its normal turned to the arc's: radial
        // once the blend's turn is applied.
        assert!(rest.normalize().dot(p.normalize()) > 1.0 - 1e-6);
        let turned = Quat::from_axis_angle(k.axis, FRAC_PI_2 / 2.0);
        let (at, facing) = (turned * rest, turned * normal);
        assert!(facing.dot(at.normalize()) > 1.0 - 1e-5, "{facing} at {at}");
    }

    #[test]
    fn nothing_moves_at_rest_off_the_band_or_inside_the_bend() {
        let k = straight();
        let p = Vec3::new(-4.0, 7.0, 1.0);
        // At rest.
        assert_eq!(k.wrap(p, Vec3::Y, 0.0, 0.0, 1.0), (p, Vec3::Y));
        // On the parent's side following the parent alone, on the child's the child alone,
        // at any angle.
        for (q, turn) in [(p, 0.0), (Vec3::new(4.0, 7.0, 1.0), 1.2)] {
            let (rest, _) = k.wrap(q, Vec3::Y, 1.2, turn, 1.0);
            assert!(rest.distance(q) < 1e-4, "{turn}: {rest}");
        }
        // On the inside of the bend.
        let inside = Vec3::new(2.0, -7.0, 0.0);
        assert_eq!(k.wrap(inside, -Vec3::Y, 1.2, 0.6, 1.0).0, inside);
        // At the hinge's side.
        let lateral = Vec3::new(2.0, 0.5, 8.0);
        assert_eq!(k.wrap(lateral, Vec3::Z, 1.2, 0.6, 1.0).0, lateral);
        // Off the hinge's two sides (a web between fingers).
        assert_eq!(k.wrap(p, Vec3::Y, 1.2, 0.6, 0.0).0, p);
    }

    #[test]
    fn the_wrap_only_takes_in_and_extension_wraps_the_other_side() {
        let k = straight();
        for x in [-10.0f32, -5.0, -1.0, 0.0, 1.0, 5.0, 10.0] {
            for share in [0.1, 0.5, 0.9] {
                let p = Vec3::new(x, 7.0, 0.0);
                let (rest, _) = k.wrap(p, Vec3::Y, 1.5, 1.5 * share, 1.0);
                assert!(rest.length() <= p.length() + 1e-4, "{x} {share}: {rest}");
                // Extended, the palmar side is the outside and the dorsal is left alone.
                let palmar = Vec3::new(x, -7.0, 0.0);
                let (wrapped, _) = k.wrap(palmar, -Vec3::Y, -1.5, -1.5 * share, 1.0);
                assert!(wrapped.length() <= palmar.length() + 1e-4);
                assert_eq!(k.wrap(p, Vec3::Y, -1.5, -1.5 * share, 1.0).0, p);
            }
        }
        // Half-way along the band the wrap takes a vertex in by its share of the arc's.
        let p = Vec3::new(5.0, 7.0, 0.0);
        let (rest, _) = k.wrap(p, Vec3::Y, 1.5, 0.75, 1.0);
        assert!(rest.length() < p.length() - 1.0, "{rest}");
    }

    #[test]
    fn a_hinge_bent_at_rest_wraps_its_own_lines() {
        // Bent 30 degrees at rest: the parent's outer line at 7 mm, 12 mm back from the
        // pivot, lies 7 mm from the axis along the parent's normal and is left on it, turned
        // by the blend, as the child flexes on.
        let bend = 30f32.to_radians();
        let k = Knuckle {
            rest_bend: bend,
            ..straight()
        };
        let back = Quat::from_axis_angle(k.axis, -0.5 * bend);
        let p = back * Vec3::new(-12.0, 7.0, 0.0);
        for turn in [0.0, 0.05, 0.2] {
            let (rest, _) = k.wrap(p, back * Vec3::Y, 1.2, turn, 1.0);
            let height = (Quat::from_axis_angle(k.axis, turn) * rest).dot(back * Vec3::Y);
            assert!((height - 7.0).abs() < 1e-3, "{turn}: {height}");
        }
    }
}
