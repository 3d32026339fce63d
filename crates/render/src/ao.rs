//! Ambient occlusion baked per vertex, once per model: how much of the sky above each vertex
//! the surfaces around it hide.
//!
//! Baked rather than screen-space: the bones of one body never move against one another, so
//! occlusion among them (the crevices between the metacarpals, the carpals packed together)
//! is exact in every pose for no cost per frame, where screen-space occlusion would need a
//! depth and normal pre-pass and a full-screen pass with many samples at every pixel, the
//! dearest thing a software rasteriser can do, and would flicker with the view. What baking
//! misses is occlusion between bodies that move apart; the key light's shadow map covers the
//! strongest of that.
//!
//! Each vertex stands for a disc of a third of its triangles' area (Bunnell, "Dynamic
//! ambient occlusion and indirect lighting", GPU Gems 2, 2005): a disc of area `A` at
//! distance `r` facing the receiver hides about `A cos(e) cos(r) / (pi r^2 + A)` of its sky.

use std::collections::HashMap;

use glam::{IVec3, Vec3};
use hand_model::Mesh;

/// Occluders farther than this from a vertex are ignored (mm): about a finger's width, so a
/// crevice darkens but a whole palm does not.
pub const AO_RADIUS_MM: f32 = 10.0;
/// The most light occlusion takes from a vertex (a fraction).
pub const AO_MAX: f32 = 0.75;

/// The ambient factor (1: open sky, down to `1 - AO_MAX`) of every vertex of every mesh in
/// `group`, which occlude one another as one rigid whole.
pub fn bake(group: &[&Mesh]) -> Vec<Vec<f32>> {
    let mut discs: Vec<(Vec3, Vec3, f32)> = Vec::new();
    for mesh in group {
        let mut area = vec![0.0f32; mesh.positions.len()];
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
            let third = (b - a).cross(c - a).length() / 6.0;
            for &i in t {
                area[i as usize] += third;
            }
        }
        discs.extend(
            mesh.positions
                .iter()
                .zip(&mesh.normals)
                .zip(area)
                .map(|((p, n), a)| (*p, *n, a)),
        );
    }
    let key = |p: Vec3| (p / AO_RADIUS_MM).floor().as_ivec3();
    let mut cells: HashMap<IVec3, Vec<usize>> = HashMap::new();
    for (i, (p, _, _)) in discs.iter().enumerate() {
        cells.entry(key(*p)).or_default().push(i);
    }
    let occlusion = |p: Vec3, n: Vec3| {
        let mut total = 0.0f32;
        let home = key(p);
        for z in -1..=1 {
            for y in -1..=1 {
                for x in -1..=1 {
                    let Some(near) = cells.get(&(home + IVec3::new(x, y, z))) else {
                        continue;
                    };
                    for &j in near {
                        let (q, m, area) = discs[j];
                        let d = q - p;
                        let r2 = d.length_squared();
                        if !(1e-6..=AO_RADIUS_MM * AO_RADIUS_MM).contains(&r2) {
                            continue;
                        }
                        let r = r2.sqrt();
                        let dir = d / r;
                        let (cos_r, cos_e) = (n.dot(dir), -m.dot(dir));
                        if cos_r <= 0.0 || cos_e <= 0.0 {
                            continue;
                        }
                        let falloff = 1.0 - r2 / (AO_RADIUS_MM * AO_RADIUS_MM);
                        total +=
                            area * cos_e * cos_r / (std::f32::consts::PI * r2 + area) * falloff;
                    }
                }
            }
        }
        1.0 - AO_MAX * total.min(1.0)
    };
    group
        .iter()
        .map(|mesh| {
            mesh.positions
                .iter()
                .zip(&mesh.normals)
                .map(|(p, n)| occlusion(*p, *n))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of `2 half` mm side at height `z`, facing `up` (or down), as two triangles
    /// over a grid of vertices 1 mm apart.
    fn plate(z: f32, half: i32, up: bool) -> Mesh {
        let n = (2 * half + 1) as u32;
        let positions = (0..n * n)
            .map(|k| {
                Vec3::new(
                    (k % n) as f32 - half as f32,
                    (k / n) as f32 - half as f32,
                    z,
                )
            })
            .collect();
        let mut indices = Vec::new();
        for y in 0..n - 1 {
            for x in 0..n - 1 {
                let (a, b, c, d) = (
                    y * n + x,
                    y * n + x + 1,
                    (y + 1) * n + x + 1,
                    (y + 1) * n + x,
                );
                if up {
                    indices.extend([a, b, c, a, c, d]);
                } else {
                    indices.extend([a, c, b, a, d, c]);
                }
            }
        }
        Mesh::from_triangles(positions, indices)
    }

    #[test]
    fn a_gap_under_a_roof_is_darker_than_open_ground() {
        let ground = plate(0.0, 10, true);
        let open = bake(&[&ground]);
        assert!(
            open[0].iter().all(|&a| a > 0.999),
            "a flat plate hides nothing"
        );
        let roof = plate(3.0, 10, false);
        let covered = bake(&[&ground, &roof]);
        let centre = ground.positions.len() / 2;
        // A 3 mm gap under a roof 20 mm across hides most of the sky.
        assert!(covered[0][centre] < 0.7, "{}", covered[0][centre]);
        // Farther apart, less occlusion.
        let high = plate(8.0, 10, false);
        let far = bake(&[&ground, &high]);
        assert!(far[0][centre] > covered[0][centre] && far[0][centre] < 1.0);
    }
}
