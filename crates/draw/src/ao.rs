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

/// A cell of [`AO_RADIUS_MM`] holding more vertices than this is dense: far more than any
/// shipped bone puts there (a few hundred at most), as a scanned or subdivided mesh does. Its
/// vertices are gathered into [`CLUSTER_MM`] clusters, as occluders and as receivers, so the
/// bake stays linear in the vertex count instead of growing with its square.
const DENSE_CELL_VERTICES: usize = 1024;
/// The side of a cluster in a dense cell (mm): a tenth of the occlusion radius, below what a
/// disc's falloff over [`AO_RADIUS_MM`] resolves.
const CLUSTER_MM: f32 = AO_RADIUS_MM / 10.0;

/// A vertex as an occluding disc: position, unit normal, area (mm^2).
type Disc = (Vec3, Vec3, f32);

/// The grid cell of a point.
fn cell_of(p: Vec3) -> IVec3 {
    (p / AO_RADIUS_MM).floor().as_ivec3()
}

/// The cluster of a disc in a dense cell: its [`CLUSTER_MM`] voxel and which way its normal
/// points along each axis, so the two faces of a thin plate stay apart.
fn cluster_of((p, n, _): &Disc) -> (IVec3, u8) {
    let octant = u8::from(n.x >= 0.0) | u8::from(n.y >= 0.0) << 1 | u8::from(n.z >= 0.0) << 2;
    ((*p / CLUSTER_MM).floor().as_ivec3(), octant)
}

/// The discs of one dense cell merged per cluster: the area-weighted mean position and normal,
/// and the total area; keyed by cluster, in first-met order.
fn merge_clusters(discs: &[Disc]) -> Vec<((IVec3, u8), Disc)> {
    let mut order: Vec<(IVec3, u8)> = Vec::new();
    let mut sums: HashMap<(IVec3, u8), (Vec3, Vec3, f32)> = HashMap::new();
    for disc in discs {
        let key = cluster_of(disc);
        let sum = sums.entry(key).or_insert_with(|| {
            order.push(key);
            (Vec3::ZERO, Vec3::ZERO, 0.0)
        });
        let (p, n, area) = *disc;
        sum.0 += p * area;
        sum.1 += n * area;
        sum.2 += area;
    }
    order
        .into_iter()
        .map(|key| {
            let (p, n, area) = sums[&key];
            let position = if area > 0.0 { p / area } else { p };
            (key, (position, n.normalize_or_zero(), area))
        })
        .collect()
}

/// How much of the sky above `p` (facing `n`) the discs of `cells` within the occlusion radius
/// hide, as the ambient factor.
fn occlusion(cells: &HashMap<IVec3, Vec<Disc>>, p: Vec3, n: Vec3) -> f32 {
    let mut total = 0.0f32;
    let home = cell_of(p);
    for z in -1..=1 {
        for y in -1..=1 {
            for x in -1..=1 {
                let Some(near) = cells.get(&(home + IVec3::new(x, y, z))) else {
                    continue;
                };
                for &(q, m, area) in near {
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
                    total += area * cos_e * cos_r / (std::f32::consts::PI * r2 + area) * falloff;
                }
            }
        }
    }
    1.0 - AO_MAX * total.min(1.0)
}

/// The ambient factor (1: open sky, down to `1 - AO_MAX`) of every vertex of every mesh in
/// `group`, which occlude one another as one rigid whole.
pub fn bake(group: &[&Mesh]) -> Vec<Vec<f32>> {
    bake_clustering_beyond(group, DENSE_CELL_VERTICES)
}

/// [`bake`], with cells of more than `dense` vertices clustered.
fn bake_clustering_beyond(group: &[&Mesh], dense: usize) -> Vec<Vec<f32>> {
    let mut discs: Vec<Disc> = Vec::new();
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
    let mut cells: HashMap<IVec3, Vec<Disc>> = HashMap::new();
    for disc in &discs {
        cells.entry(cell_of(disc.0)).or_default().push(*disc);
    }
    // Dense cells occlude, and are shaded, by clusters.
    let mut clusters: HashMap<(IVec3, u8), Disc> = HashMap::new();
    for near in cells.values_mut() {
        if near.len() > dense {
            let merged = merge_clusters(near);
            *near = merged.iter().map(|(_, disc)| *disc).collect();
            clusters.extend(merged);
        }
    }
    let mut shaded: HashMap<(IVec3, u8), f32> = HashMap::new();
    let mut ambient = |disc: &Disc| match clusters.get(&cluster_of(disc)) {
        // A vertex of a dense cell takes its cluster's shade.
        Some(&(p, n, _)) => *shaded
            .entry(cluster_of(disc))
            .or_insert_with(|| occlusion(&cells, p, n)),
        None => occlusion(&cells, disc.0, disc.1),
    };
    let mut next = discs.iter();
    group
        .iter()
        .map(|mesh| {
            next.by_ref()
                .take(mesh.positions.len())
                .map(&mut ambient)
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
        fine_plate(z, half, up, 1)
    }

    /// [`plate`] with `per_mm` vertices to the millimetre.
    fn fine_plate(z: f32, half: i32, up: bool, per_mm: i32) -> Mesh {
        let n = (2 * half * per_mm + 1) as u32;
        let step = 1.0 / per_mm as f32;
        let positions = (0..n * n)
            .map(|k| {
                Vec3::new(
                    (k % n) as f32 * step - half as f32,
                    (k / n) as f32 * step - half as f32,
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

    #[test]
    fn a_dense_mesh_shaded_by_clusters_matches_the_exact_bake() {
        // 4 vertices to the millimetre: about 2 600 a cell, so every cell is clustered when
        // the threshold is 100.
        let ground = fine_plate(0.0, 6, true, 4);
        let roof = fine_plate(3.0, 6, false, 4);
        let exact = bake_clustering_beyond(&[&ground, &roof], usize::MAX);
        let clustered = bake_clustering_beyond(&[&ground, &roof], 100);
        let worst = exact[0]
            .iter()
            .zip(&clustered[0])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(worst < 0.05, "largest difference {worst}");
        let centre = ground.positions.len() / 2;
        assert!(clustered[0][centre] < 0.7, "{}", clustered[0][centre]);
        // The shipped threshold leaves a mesh this coarse exact.
        assert_eq!(
            bake(&[&plate(0.0, 10, true)]),
            bake_clustering_beyond(&[&plate(0.0, 10, true)], usize::MAX)
        );
    }
}
