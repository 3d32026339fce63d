//! The floor that catches the hand's shadow (`floor: shadow`): a plane behind the hand as the
//! camera sees it, parallel to the hand's long axis, like a table under a hand photographed
//! from above, tilted to face the camera as far as a plane along the arm can.

use glam::{Vec2, Vec3};

use crate::camera::Camera;

/// Space between the floor and the farthest point of the model at rest (mm).
pub const FLOOR_GAP_MM: f32 = 20.0;
/// How far a caster's shadow may reach past the shadow of the anatomy's own points (mm):
/// the thickest soft tissue a skin lays over them (13 mm at the thenar eminence, plus up to
/// 3.5 mm where smooth unions bulge) and the floor mask's soft edge (about 6 mm).
pub const FLOOR_REACH_MM: f32 = 24.0;
/// How dark a full shadow is on the floor (its alpha).
pub const FLOOR_SHADOW_DENSITY: f32 = 0.6;
/// Side of a floor tile (mm); the grid of tiles grows coarser past [`MAX_TILES_ALONG`].
const TILE_MM: f32 = 12.0;
/// Tiles along each side of the floor's grid at most.
pub const MAX_TILES_ALONG: usize = 96;

/// A plane: its unit normal (towards the camera) and the tiles of it that can be in shadow.
#[derive(Clone, Debug, PartialEq)]
pub struct Floor {
    /// Unit normal, facing the camera.
    pub normal: Vec3,
    /// Two triangles per tile (six corners each), counter-clockwise seen from the camera.
    pub triangles: Vec<Vec3>,
}

/// The floor for `camera` behind `points` (the model at rest), parallel to `long` (the hand's
/// long axis), facing the camera head-on where it looks along the arm; tiled where the
/// shadow of `casters` (this frame's points) from a light shining along `-key_dir` falls,
/// within [`FLOOR_REACH_MM`]. Only the tiles are drawn: each of the floor's fragments costs
/// as much as a bone's, and the shadow covers a fraction of the frame.
pub fn floor_behind(
    camera: &Camera,
    points: impl IntoIterator<Item = Vec3>,
    long: Vec3,
    key_dir: Vec3,
    casters: impl IntoIterator<Item = Vec3>,
) -> Floor {
    let towards_camera = (camera.eye - camera.target).normalize();
    let normal = (towards_camera - long * towards_camera.dot(long))
        .try_normalize()
        .filter(|n| n.dot(towards_camera) > 0.3)
        .unwrap_or(towards_camera);
    let farthest = points
        .into_iter()
        .map(|p| p.dot(normal))
        .fold(f32::INFINITY, f32::min);
    let farthest = if farthest.is_finite() {
        farthest
    } else {
        camera.target.dot(normal)
    };
    // The point of the plane under the camera's target.
    let centre = camera.target - normal * (camera.target.dot(normal) - farthest + FLOOR_GAP_MM);
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    // Each caster moved along the light onto the plane, in (u, v).
    let plane = centre.dot(normal);
    let towards_light = key_dir.normalize();
    let along = towards_light.dot(normal).max(0.05);
    let shadows: Vec<Vec2> = casters
        .into_iter()
        .map(|p| {
            let on_plane = p - towards_light * ((p.dot(normal) - plane) / along);
            Vec2::new((on_plane - centre).dot(u), (on_plane - centre).dot(v))
        })
        .collect();
    let at = |q: Vec2| centre + u * q.x + v * q.y;
    Floor {
        normal,
        triangles: shadow_tiles(&shadows)
            .into_iter()
            .flat_map(|(lo, hi)| {
                let [a, b, c, d] = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)].map(at);
                [a, b, c, a, c, d]
            })
            .collect(),
    }
}

/// The tiles (corners in the plane's coordinates) of a grid over `shadows` that lie within
/// [`FLOOR_REACH_MM`] of one of them, each once.
fn shadow_tiles(shadows: &[Vec2]) -> Vec<(Vec2, Vec2)> {
    let Some((lo, hi)) = shadows.iter().fold(None, |b: Option<(Vec2, Vec2)>, &p| {
        Some(b.map_or((p, p), |(lo, hi)| (lo.min(p), hi.max(p))))
    }) else {
        return Vec::new();
    };
    let (lo, hi) = (lo - FLOOR_REACH_MM, hi + FLOOR_REACH_MM);
    let tile = TILE_MM.max((hi - lo).max_element() / MAX_TILES_ALONG as f32);
    let [nx, ny] = ((hi - lo) / tile)
        .ceil()
        .as_uvec2()
        .to_array()
        .map(|n| (n as usize).clamp(1, MAX_TILES_ALONG));
    let mut lit = vec![false; nx * ny];
    let cell = |x: f32, n: usize| ((x / tile).floor().max(0.0) as usize).min(n - 1);
    for &p in shadows {
        let (a, b) = (p - lo - FLOOR_REACH_MM, p - lo + FLOOR_REACH_MM);
        for y in cell(a.y, ny)..=cell(b.y, ny) {
            for x in cell(a.x, nx)..=cell(b.x, nx) {
                lit[y * nx + x] = true;
            }
        }
    }
    (0..nx * ny)
        .filter(|&i| lit[i])
        .map(|i| {
            let corner = lo + Vec2::new((i % nx) as f32, (i / nx) as f32) * tile;
            (corner, corner + tile)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_lies_behind_every_point_along_the_arm_and_under_every_shadow() {
        let camera = Camera {
            eye: Vec3::new(0.0, -300.0, 400.0),
            target: Vec3::ZERO,
            up: Vec3::Z,
            fov_deg: 30.0,
        };
        let points = [Vec3::new(-200.0, 0.0, -30.0), Vec3::new(100.0, 20.0, 25.0)];
        let casters = [Vec3::new(-150.0, 5.0, 0.0), Vec3::new(90.0, 15.0, 20.0)];
        let key = Vec3::new(0.3, -0.8, 1.0);
        let floor = floor_behind(&camera, points, Vec3::X, key, casters);
        assert!(floor.normal.dot(Vec3::X).abs() < 1e-5);
        assert!(floor.normal.dot(camera.eye - camera.target) > 0.0);
        let plane = floor.triangles[0].dot(floor.normal);
        for c in &floor.triangles {
            assert!((c.dot(floor.normal) - plane).abs() < 1e-2);
        }
        for p in points {
            assert!(p.dot(floor.normal) - plane >= FLOOR_GAP_MM - 1e-3);
        }
        // Counter-clockwise seen from the camera: each triangle's winding faces it.
        for t in floor.triangles.chunks_exact(3) {
            assert!((t[1] - t[0]).cross(t[2] - t[0]).dot(floor.normal) > 0.0);
        }
        // Every point within the reach of a caster's shadow lies on a tile; the floor is
        // two small patches, not the box around both.
        let inside = |q: Vec3| {
            floor.triangles.chunks_exact(3).any(|t| {
                let n = floor.normal;
                (0..3).all(|k| (t[(k + 1) % 3] - t[k]).cross(q - t[k]).dot(n) >= -1e-3)
            })
        };
        let along = key.normalize().dot(floor.normal);
        let u = floor.normal.any_orthonormal_vector();
        for p in casters {
            let shadow = p - key.normalize() * ((p.dot(floor.normal) - plane) / along);
            for k in 0..8 {
                let angle = k as f32 * std::f32::consts::FRAC_PI_4;
                let offset = (u * angle.cos() + floor.normal.cross(u) * angle.sin()) * 0.99;
                assert!(inside(shadow + offset * FLOOR_REACH_MM));
            }
        }
        let area: f32 = floor
            .triangles
            .chunks_exact(3)
            .map(|t| (t[1] - t[0]).cross(t[2] - t[0]).length() / 2.0)
            .sum();
        let patch = (2.0 * FLOOR_REACH_MM + 2.0 * TILE_MM).powi(2);
        assert!(
            area <= 2.0 * patch,
            "{area} mm^2 for two patches of {patch}"
        );
    }

    #[test]
    fn no_casters_no_floor_and_many_keep_the_grid_bounded() {
        assert!(shadow_tiles(&[]).is_empty());
        let spread: Vec<Vec2> = (0..2000)
            .map(|i| Vec2::new((i % 50) as f32 * 80.0, (i / 50) as f32 * 80.0))
            .collect();
        assert!(shadow_tiles(&spread).len() <= MAX_TILES_ALONG * MAX_TILES_ALONG);
    }
}
