//! Reduces a mesh to a triangle budget with meshoptimizer's edge-collapse simplifier, which
//! keeps the silhouette by minimising the quadric error of each collapse.

use glam::Vec3;
use hand_model::Mesh;

/// The largest error meshoptimizer may accept to reach the budget, relative to the mesh's
/// extent: high enough that the triangle count, not the error, stops it.
const MAX_RELATIVE_ERROR: f32 = 0.05;

/// Budgets tried, as fractions of the one asked for, until a result stays closed: an edge
/// collapse can pinch a thin part into an edge that four triangles share, and a slightly
/// different budget collapses other edges.
const RETRY_BUDGETS: [f32; 8] = [1.0, 0.97, 0.94, 0.91, 0.88, 0.85, 0.8, 0.75];

/// A closed `mesh` reduced to at most `max_triangles` triangles (unchanged if it has no more),
/// its unused vertices dropped and its normals recomputed, with the relative error
/// meshoptimizer reports; `None` if no budget tried keeps it closed.
pub fn decimate(mesh: &Mesh, max_triangles: usize) -> Option<(Mesh, f32)> {
    if mesh.indices.len() / 3 <= max_triangles {
        return Some((mesh.clone(), 0.0));
    }
    RETRY_BUDGETS.iter().find_map(|f| {
        let (out, error) = simplify(mesh, (max_triangles as f32 * f) as usize);
        out.is_watertight().then_some((out, error))
    })
}

/// One meshoptimizer pass to `max_triangles`.
fn simplify(mesh: &Mesh, max_triangles: usize) -> (Mesh, f32) {
    let flat: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
    let adapter = meshopt::VertexDataAdapter::new(bytemuck::cast_slice(&flat), 12, 0)
        .expect("tightly packed positions");
    let mut error = 0.0;
    let indices = meshopt::simplify(
        &mesh.indices,
        &adapter,
        max_triangles * 3,
        MAX_RELATIVE_ERROR,
        meshopt::SimplifyOptions::None,
        Some(&mut error),
    );
    (compact(&mesh.positions, &drop_fins(&indices)), error)
}

/// `indices` without pairs of triangles over the same three vertices: the zero-volume fins an
/// edge collapse can fold a thin part into. The rest of the surface stays closed around them.
fn drop_fins(indices: &[u32]) -> Vec<u32> {
    let key = |t: &[u32]| {
        let mut k = [t[0], t[1], t[2]];
        k.sort_unstable();
        k
    };
    let mut count = std::collections::HashMap::new();
    for t in indices.chunks_exact(3) {
        *count.entry(key(t)).or_insert(0) += 1;
    }
    indices
        .chunks_exact(3)
        .filter(|t| count[&key(t)] == 1)
        .flatten()
        .copied()
        .collect()
}

/// `mesh` with its triangles reordered for a GPU's post-transform vertex cache (meshoptimizer's
/// Tom Forsyth-style optimiser) and its vertices in first-use order: each vertex is shaded
/// about once per draw instead of up to six times, which on a software rasteriser (lavapipe
/// shades vertices on one thread) is most of a draw's vertex cost.
pub fn order_for_drawing(mesh: &Mesh) -> Mesh {
    let indices = meshopt::optimize_vertex_cache(&mesh.indices, mesh.positions.len());
    compact(&mesh.positions, &indices)
}

/// The mesh of `indices` over `positions`, keeping only the vertices they use, in first-use
/// order.
pub fn compact(positions: &[Vec3], indices: &[u32]) -> Mesh {
    let mut remap = vec![u32::MAX; positions.len()];
    let mut kept = Vec::new();
    let indices = indices
        .iter()
        .map(|&i| {
            if remap[i as usize] == u32::MAX {
                remap[i as usize] = kept.len() as u32;
                kept.push(positions[i as usize]);
            }
            remap[i as usize]
        })
        .collect();
    Mesh::from_triangles(kept, indices)
}
