//! Muscle tubes kept under the skin: a tube ring's radius is at most its centre's depth under
//! the skin as the frame's pose deforms it, less [`CLEARANCE_MM`], so a drawn tube never breaks
//! through a drawn skin. A tendon that runs close under the skin flattens there, and one whose
//! path leaves the skin (a chord across a flexed joint's crease) thins to nothing where it does,
//! instead of showing as a sliver outside the hand.

use glam::Vec3;
use hand_model::mesh_query::closest_on_triangle;
use hand_model::pose::RigidTransform;
use hand_model::skin::Skin;

/// How far under the drawn skin (mm) a drawn tube's surface stays at least: a margin over the
/// renderer's depth precision (a 24-bit depth buffer resolves about 0.01 mm at the hand's
/// distance) and over the GPU's own skinning, which may differ from this one in the last bits.
pub const CLEARANCE_MM: f32 = 0.3;

/// The edge of the grid's cells (mm): about two of the skin's triangles (1.5-3 mm edges) across,
/// so a tendon's query (its 1.3 mm radius and the clearance) reads about 8 cells.
const CELL_MM: f32 = 4.0;

/// The skin, deformed to one pose at a time, with a grid of its triangles for depth queries.
pub struct SkinClearance {
    skin: Skin,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    grid: TriangleGrid,
}

impl SkinClearance {
    /// The clearance for `skin` (bound to the drawn model's bodies), posed at rest.
    pub fn new(skin: Skin) -> Self {
        let positions = skin.mesh.positions.clone();
        let normals = skin.mesh.normals.clone();
        let grid = TriangleGrid::new(&positions, &skin.mesh.indices);
        Self {
            skin,
            positions,
            normals,
            grid,
        }
    }

    /// Deforms the skin for bodies at `bodies` (each body's motion from rest), as the renderer
    /// skins it: by dual-quaternion blending.
    pub fn pose(&mut self, bodies: &[RigidTransform]) {
        self.skin
            .deform_into(bodies, &mut self.positions, &mut self.normals);
        self.grid.rebuild(&self.positions, &self.skin.mesh.indices);
    }

    /// Thins each ring of a tube (centres `samples`, radii `radii`) to at most its centre's
    /// depth under the posed skin less [`CLEARANCE_MM`], and to nothing where the centre lies
    /// outside it; and both rings of a segment to what the segment's midpoint allows, since
    /// the tube runs straight between its rings where the skin may curve in (across a crease).
    pub fn clamp(&self, samples: &[Vec3], radii: &mut [f32]) {
        let allowed = |p: Vec3, r: f32| {
            self.depth_within(p, r + CLEARANCE_MM)
                .map_or(r, |depth| (depth - CLEARANCE_MM).clamp(0.0, r))
        };
        let mut previous_mid = f32::INFINITY;
        for k in 0..samples.len() {
            let own = allowed(samples[k], radii[k]);
            let next_mid = match samples.get(k + 1) {
                Some(&next) => allowed((samples[k] + next) / 2.0, radii[k].max(radii[k + 1])),
                None => f32::INFINITY,
            };
            radii[k] = own.min(previous_mid).min(next_mid);
            previous_mid = next_mid;
        }
    }

    /// The signed depth of `p` under the posed skin (mm; negative outside), if the skin's
    /// surface lies within `reach` of it.
    fn depth_within(&self, p: Vec3, reach: f32) -> Option<f32> {
        let indices = &self.skin.mesh.indices;
        let (d, t, q) = self.grid.nearest(p, reach, |t| {
            let [a, b, c] = triangle(indices, t).map(|i| self.positions[i]);
            closest_on_triangle(p, a, b, c)
        })?;
        let corners = triangle(indices, t);
        let [a, b, c] = corners.map(|i| self.positions[i]);
        let normal = barycentric(q, a, b, c)
            .map(|w| {
                corners
                    .iter()
                    .zip(w)
                    .map(|(&i, w)| self.normals[i] * w)
                    .sum::<Vec3>()
            })
            .unwrap_or_else(|| (b - a).cross(c - a));
        let distance = d.sqrt();
        Some(if (p - q).dot(normal) > 0.0 {
            -distance
        } else {
            distance
        })
    }
}

/// Triangle `t`'s three vertex indices.
fn triangle(indices: &[u32], t: usize) -> [usize; 3] {
    [0, 1, 2].map(|k| indices[3 * t + k] as usize)
}

/// The barycentric weights of `q` (a point of triangle `abc`), or `None` for a triangle of no
/// area.
fn barycentric(q: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<[f32; 3]> {
    let (v0, v1, v2) = (b - a, c - a, q - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let denom = d00 * d11 - d01 * d01;
    if denom <= f32::EPSILON * d00 * d11 {
        return None;
    }
    let v = (d11 * d20 - d01 * d21) / denom;
    let w = (d00 * d21 - d01 * d20) / denom;
    Some([1.0 - v - w, v, w])
}

/// A uniform grid over a mesh's bounding box: each cell lists the triangles whose bounding
/// boxes overlap it.
struct TriangleGrid {
    origin: Vec3,
    dims: [usize; 3],
    /// Per cell, where its triangles start in `items` (one more entry than cells).
    starts: Vec<u32>,
    items: Vec<u32>,
    /// Per triangle, a sphere round it (centroid, radius), to pass over far ones cheaply.
    spheres: Vec<(Vec3, f32)>,
    /// Scratch of each rebuild: (cell, triangle) pairs, and each cell's next free slot.
    filed: Vec<(u32, u32)>,
    next: Vec<u32>,
}

impl TriangleGrid {
    fn new(positions: &[Vec3], indices: &[u32]) -> Self {
        let mut grid = Self {
            origin: Vec3::ZERO,
            dims: [0; 3],
            starts: Vec::new(),
            items: Vec::new(),
            spheres: Vec::new(),
            filed: Vec::new(),
            next: Vec::new(),
        };
        grid.rebuild(positions, indices);
        grid
    }

    /// Files every triangle of the mesh (`positions` as posed), in a counting sort.
    fn rebuild(&mut self, positions: &[Vec3], indices: &[u32]) {
        let (lo, hi) = hand_model::mesh::bounds(positions.iter().copied());
        self.origin = lo;
        let size = ((hi - lo) / CELL_MM).floor();
        self.dims = [size.x, size.y, size.z].map(|s| s as usize + 1);
        let cells = self.dims.iter().product::<usize>();
        let triangles = indices.len() / 3;
        self.spheres.clear();
        self.spheres.extend((0..triangles).map(|t| {
            let corners = triangle(indices, t).map(|i| positions[i]);
            let centre = (corners[0] + corners[1] + corners[2]) / 3.0;
            let radius = corners
                .iter()
                .map(|c| c.distance(centre))
                .fold(0.0, f32::max);
            (centre, radius)
        }));
        // Each triangle in every cell its bounding box overlaps.
        let mut filed = std::mem::take(&mut self.filed);
        filed.clear();
        for t in 0..triangles {
            let corners = triangle(indices, t).map(|i| positions[i]);
            let (a, b) = (
                self.cell_of(corners[0].min(corners[1]).min(corners[2])),
                self.cell_of(corners[0].max(corners[1]).max(corners[2])),
            );
            for z in a[2]..=b[2] {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        filed.push((self.index([x, y, z]) as u32, t as u32));
                    }
                }
            }
        }
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        for &(cell, _) in &filed {
            self.starts[cell as usize + 1] += 1;
        }
        for cell in 0..cells {
            self.starts[cell + 1] += self.starts[cell];
        }
        self.items.clear();
        self.items.resize(filed.len(), 0);
        self.next.clear();
        self.next.extend_from_slice(&self.starts);
        for &(cell, t) in &filed {
            self.items[self.next[cell as usize] as usize] = t;
            self.next[cell as usize] += 1;
        }
        self.filed = filed;
    }

    /// The index of cell `c`.
    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The cell holding `p`, clamped into the grid.
    fn cell_of(&self, p: Vec3) -> [usize; 3] {
        let c = ((p - self.origin) / CELL_MM).floor();
        let mut cell = [0; 3];
        for (k, slot) in cell.iter_mut().enumerate() {
            *slot = (c[k].max(0.0) as usize).min(self.dims[k] - 1);
        }
        cell
    }

    /// The triangle nearest `p` within `reach` of it: its squared distance, index and
    /// nearest point, where `closest` gives a triangle's point nearest `p`. Cells farther than
    /// the best so far are passed over, the cell holding `p` read first, and a triangle whose
    /// bounding sphere lies farther is not measured.
    fn nearest(
        &self,
        p: Vec3,
        reach: f32,
        closest: impl Fn(usize) -> Vec3,
    ) -> Option<(f32, usize, Vec3)> {
        let mut best: Option<(f32, usize, Vec3)> = None;
        let mut nearest = reach * reach;
        let mut read_cell = |cell: usize, nearest: &mut f32| {
            let (s, e) = (self.starts[cell] as usize, self.starts[cell + 1] as usize);
            for &t in &self.items[s..e] {
                let t = t as usize;
                let (centre, radius) = self.spheres[t];
                let gap = p.distance(centre) - radius;
                if gap > 0.0 && gap * gap >= *nearest {
                    continue;
                }
                let q = closest(t);
                let d = q.distance_squared(p);
                if d < *nearest {
                    *nearest = d;
                    best = Some((d, t, q));
                }
            }
        };
        let home = self.cell_of(p);
        read_cell(self.index(home), &mut nearest);
        let (a, b) = (
            self.cell_of(p - Vec3::splat(reach)),
            self.cell_of(p + Vec3::splat(reach)),
        );
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    let cell = [x, y, z];
                    if cell == home {
                        continue;
                    }
                    let lo = self.origin + Vec3::new(x as f32, y as f32, z as f32) * CELL_MM;
                    let gap = (lo - p).max(p - lo - Vec3::splat(CELL_MM)).max(Vec3::ZERO);
                    if gap.length_squared() < nearest {
                        read_cell(self.index(cell), &mut nearest);
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_model::Mesh;
    use hand_model::skin::{Influence, MAX_INFLUENCES};

    /// A closed, outward-wound box from -10 to 10 mm on every axis (8 shared corners, each
    /// face two triangles), every vertex on body 0.
    fn box_skin() -> Skin {
        let corner = |i: u32| {
            Vec3::new(
                if i & 1 == 0 { -10.0 } else { 10.0 },
                if i & 2 == 0 { -10.0 } else { 10.0 },
                if i & 4 == 0 { -10.0 } else { 10.0 },
            )
        };
        let positions: Vec<Vec3> = (0..8).map(corner).collect();
        let normals = positions.iter().map(|p| p.normalize()).collect();
        let mut indices = Vec::new();
        for axis in 0..3 {
            for side in [0, 1] {
                // The face's corners in a loop round it, wound to face outwards.
                let bit = 1 << axis;
                let (u, v) = (1 << ((axis + 1) % 3), 1 << ((axis + 2) % 3));
                let base = if side == 1 { bit } else { 0 };
                let mut quad = [base, base | u, base | u | v, base | v];
                let outward = Vec3::AXES[axis] * if side == 1 { 1.0 } else { -1.0 };
                let [a, b, c] = [quad[0], quad[1], quad[2]].map(corner);
                if (b - a).cross(c - a).dot(outward) < 0.0 {
                    quad.reverse();
                }
                indices.extend([quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]]);
            }
        }
        let influence = Influence {
            bodies: [0; MAX_INFLUENCES],
            weights: [1.0, 0.0, 0.0, 0.0],
        };
        let mesh = Mesh {
            positions,
            normals,
            indices,
        };
        assert!(mesh.is_watertight());
        Skin {
            influences: vec![influence; mesh.positions.len()],
            knuckle_of_vertex: vec![None; mesh.positions.len()],
            mesh,
            twist: None,
            knuckles: Vec::new(),
        }
    }

    #[test]
    fn a_ring_is_thinned_to_its_depth_less_the_clearance_and_to_nothing_outside() {
        let clearance = SkinClearance::new(box_skin());
        // Depths 1, 1.5 and 5 mm under the face at x = 10, then 1 mm outside it; the
        // segments' midpoints lie 1.25, 3.25 and 2 mm deep.
        let samples = [1.0, 1.5, 5.0, -1.0].map(|d| Vec3::new(10.0 - d, 0.0, 0.0));
        let mut radii = [2.0; 4];
        clearance.clamp(&samples, &mut radii);
        // Each ring: the least of its own depth's and its segments' midpoints' allowances.
        let expected = [1.0, 1.25, 2.0, -1.0].map(|d: f32| (d - CLEARANCE_MM).clamp(0.0, 2.0));
        for (r, e) in radii.iter().zip(expected) {
            assert!((r - e).abs() < 1e-5, "{radii:?} against {expected:?}");
        }
    }

    #[test]
    fn the_skin_moves_with_its_body() {
        let mut clearance = SkinClearance::new(box_skin());
        let p = [Vec3::new(9.0, 0.0, 0.0)];
        // Moved 5 mm along +x with its body, the box holds the point 6 mm deep.
        clearance.pose(&[RigidTransform {
            rotation: glam::Quat::IDENTITY,
            translation: Vec3::new(5.0, 0.0, 0.0),
        }]);
        let mut radii = [10.0];
        clearance.clamp(&p, &mut radii);
        assert!((radii[0] - (6.0 - CLEARANCE_MM)).abs() < 1e-4, "{radii:?}");
    }
}
