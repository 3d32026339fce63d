//! Better-shaped triangles on a closed mesh, its shape kept: edge flips towards the largest
//! smallest angle where two triangles lie nearly flat, and tangential relaxation, which moves
//! each vertex towards the centre of its neighbours within its tangent plane and then back
//! onto the original surface (three steps of Botsch and Kobbelt's isotropic remeshing, "A
//! remeshing approach to multiresolution modeling", SGP 2004, without its splits and
//! collapses: the triangle count stays).
//!
//! An edge-collapse simplifier leaves slivers (angles under a degree) where it stopped; a
//! sliver's normal swings round under the smallest non-rigid motion, so a skinned surface
//! would show them as folds.

use std::collections::HashMap;

use glam::{IVec3, Vec3};
use hand_model::Mesh;
use hand_model::mesh_query::closest_on_triangle;

/// Two triangles are flipped only while their normals lie within this angle (degrees): the
/// quad is then nearly flat and the flip moves the surface by a fraction of the edge length.
const FLAT_DEGREES: f32 = 20.0;
/// A flip must raise the pair's smallest angle by this much (degrees), so flips never cycle.
const FLIP_GAIN_DEGREES: f32 = 0.5;
/// Rounds of flips, then relaxation; each round ends early once nothing flips.
const ROUNDS: usize = 6;
/// How far a vertex moves towards its neighbours' centre in one relaxation step.
const RELAX_STEP: f32 = 0.5;

/// `mesh` (closed and consistently wound) with its triangles reshaped: the same vertex and
/// triangle counts, still closed, normals recomputed.
pub fn improve(mesh: &Mesh) -> Mesh {
    let mut triangles: Vec<[u32; 3]> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    let mut positions = mesh.positions.clone();
    let surface = Surface::new(mesh);
    for _ in 0..ROUNDS {
        flip_edges(&positions, &mut triangles);
        relax(&mut positions, &triangles);
        for p in &mut positions {
            *p = surface.closest(*p);
        }
    }
    flip_edges(&positions, &mut triangles);
    Mesh::from_triangles(positions, triangles.into_iter().flatten().collect())
}

/// The smallest angle of a triangle (degrees).
pub fn smallest_angle(positions: &[Vec3], t: [u32; 3]) -> f32 {
    let p = t.map(|i| positions[i as usize]);
    (0..3)
        .map(|k| {
            (p[(k + 1) % 3] - p[k])
                .angle_between(p[(k + 2) % 3] - p[k])
                .to_degrees()
        })
        .fold(180.0, f32::min)
}

fn normal(positions: &[Vec3], t: [u32; 3]) -> Vec3 {
    let [a, b, c] = t.map(|i| positions[i as usize]);
    (b - a).cross(c - a).normalize_or_zero()
}

/// Flips every edge whose flip raises the smaller of its two triangles' smallest angles,
/// until none does (or a bound on passes is reached).
fn flip_edges(positions: &[Vec3], triangles: &mut [[u32; 3]]) {
    // Directed edge -> the triangle that holds it.
    let mut owner: HashMap<(u32, u32), usize> = HashMap::new();
    let mut valence = vec![0u32; positions.len()];
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            owner.insert((t[k], t[(k + 1) % 3]), i);
            valence[t[k] as usize] += 1;
        }
    }
    let cos_flat = FLAT_DEGREES.to_radians().cos();
    for _pass in 0..8 {
        let mut flipped = 0;
        for i in 0..triangles.len() {
            for k in 0..3 {
                let t1 = triangles[i];
                let (a, b, c) = (t1[k], t1[(k + 1) % 3], t1[(k + 2) % 3]);
                let Some(&j) = owner.get(&(b, a)) else {
                    continue;
                };
                let t2 = triangles[j];
                let d = *t2.iter().find(|&&v| v != a && v != b).expect("a triangle");
                if c == d
                    || owner.contains_key(&(c, d))
                    || owner.contains_key(&(d, c))
                    || valence[a as usize] <= 3
                    || valence[b as usize] <= 3
                {
                    continue;
                }
                let (n1, n2) = (normal(positions, t1), normal(positions, t2));
                if n1.dot(n2) < cos_flat {
                    continue;
                }
                let (new1, new2) = ([a, d, c], [b, c, d]);
                let (m1, m2) = (normal(positions, new1), normal(positions, new2));
                let facing = n1 + n2;
                if m1.dot(facing) <= 0.0 || m2.dot(facing) <= 0.0 || m1.dot(m2) < cos_flat {
                    continue;
                }
                let before = smallest_angle(positions, t1).min(smallest_angle(positions, t2));
                let after = smallest_angle(positions, new1).min(smallest_angle(positions, new2));
                if after < before + FLIP_GAIN_DEGREES {
                    continue;
                }
                for t in [t1, t2] {
                    for e in 0..3 {
                        owner.remove(&(t[e], t[(e + 1) % 3]));
                    }
                }
                triangles[i] = new1;
                triangles[j] = new2;
                for (t, at) in [(new1, i), (new2, j)] {
                    for e in 0..3 {
                        owner.insert((t[e], t[(e + 1) % 3]), at);
                    }
                }
                valence[a as usize] -= 1;
                valence[b as usize] -= 1;
                valence[c as usize] += 1;
                valence[d as usize] += 1;
                flipped += 1;
            }
        }
        if flipped == 0 {
            break;
        }
    }
}

/// One step of tangential relaxation: each vertex moves [`RELAX_STEP`] of the way towards the
/// area-weighted centre of its triangles, less the part of that move along its normal.
fn relax(positions: &mut [Vec3], triangles: &[[u32; 3]]) {
    let mut centre = vec![Vec3::ZERO; positions.len()];
    let mut area = vec![0.0f32; positions.len()];
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for &t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a);
        let weight = 0.5 * n.length();
        let middle = (a + b + c) / 3.0;
        for i in t {
            centre[i as usize] += middle * weight;
            area[i as usize] += weight;
            normals[i as usize] += n;
        }
    }
    for (((p, c), w), n) in positions.iter_mut().zip(&centre).zip(&area).zip(&normals) {
        if *w <= 0.0 {
            continue;
        }
        let n = n.normalize_or_zero();
        let shift = *c / *w - *p;
        *p += (shift - n * n.dot(shift)) * RELAX_STEP;
    }
}

/// The original surface, its triangles binned on a grid, for projecting moved vertices back.
struct Surface<'a> {
    mesh: &'a Mesh,
    cell: f32,
    bins: HashMap<IVec3, Vec<u32>>,
}

impl<'a> Surface<'a> {
    fn new(mesh: &'a Mesh) -> Self {
        let edges = mesh.indices.chunks_exact(3).flat_map(|t| {
            [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]
                .map(|(a, b)| mesh.positions[a as usize].distance(mesh.positions[b as usize]))
        });
        let (sum, count) = edges.fold((0.0, 0usize), |(s, n), l| (s + l, n + 1));
        // A relaxation step moves a vertex less than an edge: its closest point on the
        // original surface lies in a neighbouring cell.
        let cell = (2.0 * sum / count.max(1) as f32).max(1e-3);
        let mut bins: HashMap<IVec3, Vec<u32>> = HashMap::new();
        for (i, t) in mesh.indices.chunks_exact(3).enumerate() {
            let p = [t[0], t[1], t[2]].map(|v| mesh.positions[v as usize]);
            let lo = (p[0].min(p[1]).min(p[2]) / cell).floor().as_ivec3();
            let hi = (p[0].max(p[1]).max(p[2]) / cell).floor().as_ivec3();
            for z in lo.z..=hi.z {
                for y in lo.y..=hi.y {
                    for x in lo.x..=hi.x {
                        bins.entry(IVec3::new(x, y, z)).or_default().push(i as u32);
                    }
                }
            }
        }
        Self { mesh, cell, bins }
    }

    /// The closest point to `p` on the triangles binned within one cell of it (`p` itself if
    /// there are none).
    fn closest(&self, p: Vec3) -> Vec3 {
        let key = (p / self.cell).floor().as_ivec3();
        let mut best = (f32::INFINITY, p);
        for z in -1..=1 {
            for y in -1..=1 {
                for x in -1..=1 {
                    let Some(tris) = self.bins.get(&(key + IVec3::new(x, y, z))) else {
                        continue;
                    };
                    for &t in tris {
                        let i = 3 * t as usize;
                        let [a, b, c] = [0, 1, 2]
                            .map(|k| self.mesh.positions[self.mesh.indices[i + k] as usize]);
                        let q = closest_on_triangle(p, a, b, c);
                        let d = q.distance_squared(p);
                        if d < best.0 {
                            best = (d, q);
                        }
                    }
                }
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use fast_surface_nets::ndshape::{RuntimeShape, Shape};

    use super::*;

    fn slivers(mesh: &Mesh) -> usize {
        mesh.indices
            .chunks_exact(3)
            .filter(|t| smallest_angle(&mesh.positions, [t[0], t[1], t[2]]) < 10.0)
            .count()
    }

    /// A surface-nets sphere of `radius` with every third vertex pushed most of the way
    /// towards a neighbour (and back onto the sphere): slivers, as a simplifier leaves them.
    fn slivered_sphere(radius: f32) -> Mesh {
        let (n, voxel) = (32u32, 0.8f32);
        let shape = RuntimeShape::<u32, 3>::new([n; 3]);
        let origin = Vec3::splat(-(n as f32 - 1.0) * voxel / 2.0 + 0.013);
        let sdf: Vec<f32> = (0..shape.size())
            .map(|i| {
                let [x, y, z] = shape.delinearize(i);
                (origin + Vec3::new(x as f32, y as f32, z as f32) * voxel).length() - radius
            })
            .collect();
        let mut mesh = crate::remesh::polygonise(&sdf, &shape, origin, voxel);
        let mut towards: Vec<Option<u32>> = vec![None; mesh.positions.len()];
        for t in mesh.indices.chunks_exact(3) {
            towards[t[0] as usize].get_or_insert(t[1]);
        }
        let original = mesh.positions.clone();
        for (i, p) in mesh.positions.iter_mut().enumerate().step_by(3) {
            if let Some(j) = towards[i] {
                *p = (p.lerp(original[j as usize], 0.8)).normalize() * radius;
            }
        }
        Mesh::from_triangles(mesh.positions, mesh.indices)
    }

    #[test]
    fn a_slivered_sphere_loses_its_slivers_and_keeps_its_shape() {
        let radius = 10.0;
        let sphere = slivered_sphere(radius);
        assert!(sphere.is_watertight());
        let before = slivers(&sphere);
        assert!(before > 200, "the test needs slivers to remove: {before}");
        let better = improve(&sphere);
        assert!(better.is_watertight());
        assert_eq!(better.positions.len(), sphere.positions.len());
        assert_eq!(better.indices.len(), sphere.indices.len());
        let after = slivers(&better);
        eprintln!(
            "slivers {before} -> {after}, of {}",
            sphere.indices.len() / 3
        );
        assert!(after * 4 < before, "slivers {before} -> {after}");
        let (v0, v1) = (
            sphere.solid_properties().volume,
            better.solid_properties().volume,
        );
        assert!((v1 / v0 - 1.0).abs() < 0.01, "volume {v0} -> {v1}");
        let radii = better.positions.iter().map(|p| p.length());
        let (near, far) = radii.fold((f32::INFINITY, 0.0f32), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        });
        assert!(
            near > radius - 0.1 && far < radius + 0.01,
            "radii {near}..{far}"
        );
    }
}
