//! Rebuilds a closed, consistently wound surface from a mesh with holes or non-manifold edges:
//! the solid is sampled on a grid by its generalised winding number (robust to those defects),
//! given exact distances near the surface, and polygonised by naive surface nets.

use fast_surface_nets::ndshape::{RuntimeShape, Shape};
use fast_surface_nets::{SurfaceNetsBuffer, surface_nets};
use glam::{UVec3, Vec3};
use hand_model::Mesh;
use hand_model::mesh::bounds;

/// Grid points of empty space kept around the mesh on every side.
const PADDING: u32 = 2;

/// A closed surface around the solid that `mesh` encloses, sampled every `voxel` mm.
pub fn rebuild_closed(mesh: &Mesh, voxel: f32) -> Mesh {
    let (lo, hi) = bounds(mesh.positions.iter().copied());
    // An offset that is no round fraction of a voxel keeps grid points off flat faces.
    let origin = lo - Vec3::splat(voxel * (PADDING as f32 - 0.371));
    let dims = ((hi - lo) / voxel).ceil().as_uvec3() + UVec3::splat(2 * PADDING + 1);
    let shape = RuntimeShape::<u32, 3>::new(dims.to_array());
    let at = |i: u32| {
        let [x, y, z] = shape.delinearize(i);
        origin + Vec3::new(x as f32, y as f32, z as f32) * voxel
    };
    let mut inside: Vec<bool> = parallel_map(shape.size(), |i| mesh.winding_number(at(i)) > 0.5);
    fill_ambiguous_faces(&shape, &mut inside);
    // Exact distances on the corners of every cube the surface crosses; elsewhere only the
    // sign matters to surface nets.
    let mut near = vec![false; inside.len()];
    for z in 0..dims.z - 1 {
        for y in 0..dims.y - 1 {
            for x in 0..dims.x - 1 {
                let corners = cube_corners(&shape, [x, y, z]);
                let first = inside[corners[0] as usize];
                if corners.iter().any(|&c| inside[c as usize] != first) {
                    for c in corners {
                        near[c as usize] = true;
                    }
                }
            }
        }
    }
    let sdf: Vec<f32> = parallel_map(shape.size(), |i| {
        let magnitude = if near[i as usize] {
            mesh.distance_to_surface(at(i)) / voxel
        } else {
            2.0
        };
        if inside[i as usize] {
            -magnitude
        } else {
            magnitude
        }
    });
    polygonise(&sdf, &shape, origin, voxel)
}

/// The closed surface where `sdf` (sampled on `shape`'s grid, `voxel` mm apart from
/// `origin`; negative inside) crosses zero, wound outwards, every vertex manifold, with smooth
/// normals. The caller keeps checkerboard faces out of the signs (see [`fill_ambiguous_faces`]).
pub fn polygonise(sdf: &[f32], shape: &RuntimeShape<u32, 3>, origin: Vec3, voxel: f32) -> Mesh {
    let dims = UVec3::from_array(shape.as_array());
    let mut buffer = SurfaceNetsBuffer::default();
    surface_nets(sdf, shape, [0; 3], (dims - 1).to_array(), &mut buffer);
    let mut out = Mesh {
        positions: buffer
            .positions
            .iter()
            .map(|p| origin + Vec3::from_array(*p) * voxel)
            .collect(),
        normals: Vec::new(),
        indices: buffer.indices,
    };
    if out.solid_properties().volume < 0.0 {
        out.flip_winding();
    }
    split_pinched_vertices(&mut out);
    out.normals = out.smooth_normals();
    out
}

/// Gives each fan of triangles around a vertex its own copy of the vertex where surface nets
/// joined two sheets at one point (two cubes touching at a corner), so that every vertex is
/// manifold and a simplifier cannot merge the sheets.
fn split_pinched_vertices(mesh: &mut Mesh) {
    let mut around: Vec<Vec<usize>> = vec![Vec::new(); mesh.positions.len()];
    for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
        for &v in tri {
            around[v as usize].push(t);
        }
    }
    for (v, faces) in around.iter().enumerate() {
        // Walk fans: two faces around `v` are neighbours when they share an edge through `v`.
        let others = |t: usize| {
            let tri = &mesh.indices[3 * t..3 * t + 3];
            tri.iter()
                .copied()
                .filter(|&w| w as usize != v)
                .collect::<Vec<u32>>()
        };
        let mut fan_of = vec![usize::MAX; faces.len()];
        let mut fans = 0;
        for start in 0..faces.len() {
            if fan_of[start] != usize::MAX {
                continue;
            }
            let mut stack = vec![start];
            fan_of[start] = fans;
            while let Some(a) = stack.pop() {
                let ea = others(faces[a]);
                for b in 0..faces.len() {
                    if fan_of[b] == usize::MAX && others(faces[b]).iter().any(|w| ea.contains(w)) {
                        fan_of[b] = fans;
                        stack.push(b);
                    }
                }
            }
            fans += 1;
        }
        for fan in 1..fans {
            let copy = mesh.positions.len() as u32;
            mesh.positions.push(mesh.positions[v]);
            for (k, &t) in faces.iter().enumerate() {
                if fan_of[k] == fan {
                    for i in &mut mesh.indices[3 * t..3 * t + 3] {
                        if *i as usize == v {
                            *i = copy;
                        }
                    }
                }
            }
        }
    }
}

/// Fills grid faces whose corners alternate inside and outside (a checkerboard face): naive
/// surface nets would join four triangles on one edge there. Filling only ever adds inside
/// points, so the loop ends.
pub fn fill_ambiguous_faces(shape: &RuntimeShape<u32, 3>, inside: &mut [bool]) {
    let [nx, ny, nz] = shape.as_array();
    let steps = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    let mut changed = true;
    while changed {
        changed = false;
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
                        let corner = |a: u32, b: u32| {
                            let p = [x, y, z];
                            let q: [u32; 3] =
                                std::array::from_fn(|k| p[k] + a * steps[i][k] + b * steps[j][k]);
                            (q[0] < nx && q[1] < ny && q[2] < nz)
                                .then(|| shape.linearize(q) as usize)
                        };
                        let (Some(c00), Some(c10), Some(c01), Some(c11)) =
                            (corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1))
                        else {
                            continue;
                        };
                        if inside[c00] == inside[c11]
                            && inside[c10] == inside[c01]
                            && inside[c00] != inside[c10]
                        {
                            for c in [c00, c10, c01, c11] {
                                inside[c] = true;
                            }
                            changed = true;
                        }
                    }
                }
            }
        }
    }
}

fn cube_corners(shape: &RuntimeShape<u32, 3>, [x, y, z]: [u32; 3]) -> [u32; 8] {
    std::array::from_fn(|k| {
        let k = k as u32;
        shape.linearize([x + (k & 1), y + ((k >> 1) & 1), z + ((k >> 2) & 1)])
    })
}

/// `f` over `0..n` on every available core, in order.
pub fn parallel_map<T: Send>(n: u32, f: impl Fn(u32) -> T + Sync) -> Vec<T> {
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get()) as u32;
    let chunk = n.div_ceil(threads).max(1);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..n)
            .step_by(chunk as usize)
            .map(|start| {
                let f = &f;
                s.spawn(move || (start..(start + chunk).min(n)).map(f).collect::<Vec<T>>())
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a sampling thread panicked"))
            .collect()
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A cube of side `side` mm from the origin, as 12 outward triangles.
    pub(crate) fn cube(side: f32) -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|k| Vec3::new((k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32) * side)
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
    fn a_holed_box_comes_back_closed_with_its_volume() {
        // A 10 mm cube as 12 outward triangles, then one removed.
        let cube = cube(10.0);
        let mut indices = cube.indices.clone();
        assert!((cube.solid_properties().volume - 1000.0).abs() < 1e-2);
        indices.truncate(33);
        let holed = Mesh { indices, ..cube };
        assert!(!holed.is_watertight());
        let rebuilt = rebuild_closed(&holed, 0.5);
        assert!(rebuilt.is_watertight());
        let volume = rebuilt.solid_properties().volume;
        assert!((volume - 1000.0).abs() < 80.0, "{volume}");
    }
}
