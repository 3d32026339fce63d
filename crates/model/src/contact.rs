//! How two fingertips' pads meet: the signed distance between their skins, for measuring
//! contacts between digits (a pinch, an opposition) in a deformed skin.

use glam::Vec3;

use crate::{BodyId, Mesh, Skin};

/// The weight by which a skin vertex must follow a distal phalanx to count as part of its
/// fingertip's surface here: the half of the skin that moves more with it than with the
/// phalanx behind it, so each fingertip's patch ends at its joint's crease.
pub const PAD_WEIGHT: f32 = 0.5;

/// A fingertip's skin patch, as deformed: the triangles whose three corners follow its body by
/// [`PAD_WEIGHT`] or more, over those corners alone.
fn patch(skin: &Skin, deformed: &[Vec3], body: BodyId) -> Mesh {
    let follows = |v: u32| skin.influences[v as usize].follows(body, PAD_WEIGHT);
    let triangles: Vec<u32> = skin
        .mesh
        .indices
        .chunks_exact(3)
        .filter(|t| t.iter().all(|&v| follows(v)))
        .flatten()
        .copied()
        .collect();
    let mut corners = triangles.clone();
    corners.sort_unstable();
    corners.dedup();
    let local = |v: &u32| corners.binary_search(v).unwrap_or_default() as u32;
    Mesh {
        positions: corners.iter().map(|&v| deformed[v as usize]).collect(),
        normals: Vec::new(),
        indices: triangles.iter().map(local).collect(),
    }
}

/// The signed distance between the skins of two fingertips (mm), given the skin's deformed
/// vertex positions: where no vertex of either lies inside the other, the closest that a
/// vertex of one comes to the other's surface; where some do, minus the depth of the deepest
/// (how far it lies from the other's surface). A patch is open where it meets its finger, so
/// "inside" is its winding number above one half, which holds near the pad, not at that rim.
/// `None` when either body has no skin of its own.
pub fn pad_separation(skin: &Skin, deformed: &[Vec3], a: BodyId, b: BodyId) -> Option<f32> {
    let (pa, pb) = (patch(skin, deformed, a), patch(skin, deformed, b));
    if pa.positions.is_empty() || pb.positions.is_empty() {
        return None;
    }
    let mut closest = f32::INFINITY;
    let mut deepest = 0.0f32;
    for (mine, other) in [(&pa, &pb), (&pb, &pa)] {
        for &p in &mine.positions {
            let d = other.distance_to_surface(p);
            // Only a vertex near the other pad can be inside it.
            if d <= CONTACT_REACH_MM && other.winding_number(p) > 0.5 {
                deepest = deepest.max(d);
            } else {
                closest = closest.min(d);
            }
        }
    }
    Some(if deepest > 0.0 { -deepest } else { closest })
}

/// How far inside the other pad a vertex can be and still count (mm): more than any pad's
/// thickness, so a vertex on the far side of a fingertip is never taken for one inside it.
const CONTACT_REACH_MM: f32 = 12.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skin::Influence;

    /// A closed box of half-sizes `h` about `centre`, outward-wound.
    fn cuboid(centre: Vec3, h: Vec3) -> Mesh {
        let mut mesh = crate::mesh::tests::cuboid(2.0 * h);
        for p in &mut mesh.positions {
            *p += centre - h;
        }
        mesh
    }

    /// A 20 mm cube following body 0 and a 10 x 10 mm bar following body 1, `gap` mm to
    /// its +x side (negative: that far into it).
    fn two_pads(gap: f32) -> (Skin, Vec<Vec3>) {
        let cube = cuboid(Vec3::ZERO, Vec3::splat(10.0));
        let bar = cuboid(Vec3::new(15.0 + gap, 0.0, 0.0), Vec3::splat(5.0));
        let mut positions = cube.positions;
        positions.extend(&bar.positions);
        let mut indices = cube.indices;
        indices.extend(bar.indices.iter().map(|i| i + 8));
        let influences = (0..16)
            .map(|v| Influence {
                bodies: [u32::from(v >= 8), 0, 0, 0],
                weights: [1.0, 0.0, 0.0, 0.0],
            })
            .collect();
        let mesh = Mesh {
            normals: vec![Vec3::Z; positions.len()],
            positions: positions.clone(),
            indices,
        };
        (
            Skin {
                mesh,
                influences,
                twist: None,
                knuckles: Vec::new(),
                knuckle_of_vertex: vec![None; 16],
            },
            positions,
        )
    }

    #[test]
    fn apart_pads_are_their_gap_apart_and_overlapping_ones_their_depth_in() {
        let (a, b) = (BodyId::new(0), BodyId::new(1));
        for (gap, want) in [(3.0, 3.0), (0.5, 0.5), (-2.0, -2.0), (-4.0, -4.0)] {
            let (skin, deformed) = two_pads(gap);
            let got = pad_separation(&skin, &deformed, a, b).unwrap();
            assert!((got - want).abs() < 1e-3, "gap {gap}: {got}");
        }
        let (skin, deformed) = two_pads(1.0);
        assert_eq!(pad_separation(&skin, &deformed, a, BodyId::new(2)), None);
    }
}
