//! Triangle meshes of bones: OBJ reading and writing, watertightness, volume and inertia.

use std::collections::HashSet;
use std::fmt::Write as _;
use std::io::BufRead;

use glam::{Mat3, Vec3};

/// An indexed triangle mesh with one normal per vertex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in model space (millimetres).
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Counter-clockwise (outward-facing) triangles, three indices each.
    pub indices: Vec<u32>,
}

/// Volume, centroid and inertia of a solid of unit density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidProperties {
    /// Enclosed volume (mm^3).
    pub volume: f32,
    /// Centre of volume (mm).
    pub centroid: Vec3,
    /// Inertia tensor about the centroid for density 1 (mm^5; multiply by density).
    pub inertia: Mat3,
}

/// Why an OBJ file is not a usable mesh.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The OBJ reader rejected it.
    #[error("not a readable OBJ mesh")]
    Obj(#[source] tobj::LoadError),
    /// It has no triangles.
    #[error("the OBJ file has no triangles")]
    NoTriangles,
}

impl Mesh {
    /// Reads every object of an OBJ file (positions, normals and triangles) as one mesh.
    pub fn from_obj(reader: &mut impl BufRead) -> Result<Self, MeshError> {
        let options = tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ..Default::default()
        };
        let (models, _) = tobj::load_obj_buf(reader, &options, |_| {
            Err(tobj::LoadError::MaterialParseError)
        })
        .map_err(MeshError::Obj)?;
        let mut mesh = Mesh::default();
        for model in models {
            let m = model.mesh;
            let base = mesh.positions.len() as u32;
            mesh.positions
                .extend(m.positions.chunks_exact(3).map(Vec3::from_slice));
            mesh.indices.extend(m.indices.iter().map(|i| base + i));
            if m.normals.len() == m.positions.len() {
                mesh.normals.extend(
                    m.normals
                        .chunks_exact(3)
                        .map(|n| Vec3::from_slice(n).normalize_or_zero()),
                );
            }
        }
        if mesh.indices.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        if mesh.normals.len() != mesh.positions.len() {
            mesh.normals = mesh.smooth_normals();
        }
        Ok(mesh)
    }

    /// The mesh as OBJ text (`v`, `vn` and `f v//vn` lines).
    pub fn to_obj(&self, comment: &str) -> String {
        let mut out = String::new();
        for line in comment.lines() {
            let _ = writeln!(out, "# {line}");
        }
        for p in &self.positions {
            let _ = writeln!(out, "v {:.3} {:.3} {:.3}", p.x, p.y, p.z);
        }
        for n in &self.normals {
            let _ = writeln!(out, "vn {:.4} {:.4} {:.4}", n.x, n.y, n.z);
        }
        for t in self.indices.chunks_exact(3) {
            let (a, b, c) = (t[0] + 1, t[1] + 1, t[2] + 1);
            let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        out
    }

    /// The mesh of `positions` and counter-clockwise triangles `indices`, with area-weighted
    /// vertex normals.
    pub fn from_triangles(positions: Vec<Vec3>, indices: Vec<u32>) -> Self {
        let mut mesh = Self {
            positions,
            normals: Vec::new(),
            indices,
        };
        mesh.normals = mesh.smooth_normals();
        mesh
    }

    /// Turns the mesh inside out: every triangle's winding reversed and every normal negated
    /// (what a mirrored mesh needs to face outward again).
    pub fn flip_winding(&mut self) {
        for t in self.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        for n in &mut self.normals {
            *n = -*n;
        }
    }

    /// Each vertex's neighbours along the triangles' edges, in first-met order.
    pub fn vertex_neighbours(&self) -> Vec<Vec<u32>> {
        let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); self.positions.len()];
        for t in self.indices.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if !neighbours[a as usize].contains(&b) {
                    neighbours[a as usize].push(b);
                    neighbours[b as usize].push(a);
                }
            }
        }
        neighbours
    }

    /// Area-weighted vertex normals from the triangles.
    pub fn smooth_normals(&self) -> Vec<Vec3> {
        let mut normals = vec![Vec3::ZERO; self.positions.len()];
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| self.positions[i as usize]);
            let n = (b - a).cross(c - a);
            for &i in t {
                normals[i as usize] += n;
            }
        }
        normals.iter().map(|n| n.normalize_or_zero()).collect()
    }

    /// Whether every edge is shared by exactly two triangles that traverse it in opposite
    /// directions: the mesh then bounds a solid and its volume is meaningful.
    pub fn is_watertight(&self) -> bool {
        // Equivalently: every directed edge occurs once, and so does its reverse.
        let mut edges = HashSet::new();
        for t in self.indices.chunks_exact(3) {
            for edge in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if edge.0 == edge.1 || !edges.insert(edge) {
                    return false;
                }
            }
        }
        edges.iter().all(|&(a, b)| edges.contains(&(b, a)))
    }

    /// Volume, centroid and inertia of the enclosed solid at unit density, by summing signed
    /// tetrahedra against the first vertex (exact for a closed, consistently oriented mesh).
    pub fn solid_properties(&self) -> SolidProperties {
        let origin = self.positions.first().copied().unwrap_or(Vec3::ZERO);
        let mut volume = 0.0f64;
        let mut first = [0.0f64; 3];
        // Second moments ∫ x_i x_j dV about `origin`.
        let mut second = [[0.0f64; 3]; 3];
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] =
                [t[0], t[1], t[2]].map(|i| (self.positions[i as usize] - origin).as_dvec3());
            let v = a.dot(b.cross(c)) / 6.0;
            volume += v;
            let s = a + b + c;
            for i in 0..3 {
                first[i] += v * s[i] / 4.0;
                for j in 0..3 {
                    // ∫ over the tetrahedron (0, a, b, c) of x_i x_j.
                    let sum = a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j];
                    second[i][j] += v * sum / 20.0;
                }
            }
        }
        if volume.abs() < f64::EPSILON {
            return SolidProperties {
                volume: 0.0,
                centroid: origin,
                inertia: Mat3::ZERO,
            };
        }
        let com = [first[0] / volume, first[1] / volume, first[2] / volume];
        // Covariance about the centroid, then I = tr(C) * 1 - C.
        let mut cov = [[0.0f64; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                cov[i][j] = second[i][j] - volume * com[i] * com[j];
            }
        }
        let trace = cov[0][0] + cov[1][1] + cov[2][2];
        let col = |j: usize| {
            Vec3::new(
                (f64::from(u8::from(j == 0)) * trace - cov[0][j]) as f32,
                (f64::from(u8::from(j == 1)) * trace - cov[1][j]) as f32,
                (f64::from(u8::from(j == 2)) * trace - cov[2][j]) as f32,
            )
        };
        SolidProperties {
            volume: volume as f32,
            centroid: origin + Vec3::new(com[0] as f32, com[1] as f32, com[2] as f32),
            inertia: Mat3::from_cols(col(0), col(1), col(2)),
        }
    }
}

/// The lowest and highest corners of the axis-aligned box around `points` (an empty set
/// gives `(f32::MAX, f32::MIN)` on every axis).
pub fn bounds(points: impl IntoIterator<Item = Vec3>) -> (Vec3, Vec3) {
    points.into_iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    )
}

/// Appends the triangles joining `rings` consecutive rings of `sides` vertices each, the first
/// vertex at index `first`, ring after ring. They face outward when each ring runs
/// counter-clockwise about the direction from one ring to the next.
pub fn ring_strip_indices(first: u32, rings: usize, sides: usize, out: &mut Vec<u32>) {
    let ring = |r: usize, s: usize| first + (r * sides + s % sides) as u32;
    for r in 0..rings.saturating_sub(1) {
        for s in 0..sides {
            let (a, b, c, d) = (
                ring(r, s),
                ring(r, s + 1),
                ring(r + 1, s),
                ring(r + 1, s + 1),
            );
            out.extend([a, b, c, b, d, c]);
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A closed axis-aligned box from 0 to `size`.
    pub(crate) fn cuboid(size: Vec3) -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) * size)
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let indices = quads
            .iter()
            .flat_map(|q| [q[0], q[1], q[2], q[0], q[2], q[3]])
            .collect();
        Mesh::from_triangles(positions, indices)
    }

    #[test]
    fn box_volume_centroid_and_inertia() {
        let size = Vec3::new(2.0, 3.0, 4.0);
        let props = cuboid(size).solid_properties();
        assert!((props.volume - 24.0).abs() < 1e-4);
        assert!((props.centroid - size / 2.0).length() < 1e-5);
        // Box inertia about its centre: V/12 (b^2 + c^2) etc.
        let expect = Vec3::new(24.0 / 12.0 * 25.0, 24.0 / 12.0 * 20.0, 24.0 / 12.0 * 13.0);
        let diag = Vec3::new(
            props.inertia.x_axis.x,
            props.inertia.y_axis.y,
            props.inertia.z_axis.z,
        );
        assert!((diag - expect).length() < 1e-3, "{diag:?}");
        assert!(props.inertia.x_axis.y.abs() < 1e-4);
    }

    #[test]
    fn watertightness_detects_holes() {
        let mut mesh = cuboid(Vec3::ONE);
        assert!(mesh.is_watertight());
        mesh.indices.truncate(mesh.indices.len() - 3);
        assert!(!mesh.is_watertight());
    }

    #[test]
    fn obj_round_trip() {
        let mesh = cuboid(Vec3::new(1.0, 2.0, 3.0));
        let text = mesh.to_obj("test");
        let back = Mesh::from_obj(&mut text.as_bytes()).unwrap();
        assert_eq!(back.indices.len(), mesh.indices.len());
        assert!(back.is_watertight());
        assert!((back.solid_properties().volume - 6.0).abs() < 1e-3);
    }
}
