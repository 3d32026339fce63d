//! The floor that catches the hand's shadow (`floor: shadow`): a plane behind the hand as the
//! camera sees it, parallel to the hand's long axis, like a table under a hand photographed
//! from above, tilted to face the camera as far as a plane along the arm can.

use glam::Vec3;

use crate::camera::Camera;

/// Space between the floor and the farthest point of the model at rest (mm).
pub const FLOOR_GAP_MM: f32 = 20.0;
/// How far the floor quad reaches past the shadow of the model's rest box (mm): room for
/// moving fingers and the shadow's soft edge. Only that part of the floor can be in shadow,
/// so the floor's fragments (each reads the shadow maps) stay few.
const FLOOR_MARGIN_MM: f32 = 40.0;
/// How dark a full shadow is on the floor (its alpha).
pub const FLOOR_SHADOW_DENSITY: f32 = 0.6;

/// A plane: its unit normal (towards the camera) and its four corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    /// Unit normal, facing the camera.
    pub normal: Vec3,
    /// Corners, counter-clockwise seen from the camera.
    pub corners: [Vec3; 4],
}

/// The floor for `camera` behind `points` (the model at rest), parallel to `long` (the hand's
/// long axis), facing the camera head-on where it looks along the arm; as large as the shadow
/// that the box `casters` throws on it from a light shining along `-key_dir`.
pub fn floor_behind(
    camera: &Camera,
    points: impl IntoIterator<Item = Vec3>,
    long: Vec3,
    key_dir: Vec3,
    (lo, hi): (Vec3, Vec3),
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
    // Each corner of the casters' box, moved along the light onto the plane, in (u, v).
    let plane = centre.dot(normal);
    let towards_light = key_dir.normalize();
    let along = towards_light.dot(normal).max(0.05);
    let (mut min, mut max) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
    for k in 0..8 {
        let corner = Vec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let on_plane = corner - towards_light * ((corner.dot(normal) - plane) / along);
        let q = glam::Vec2::new((on_plane - centre).dot(u), (on_plane - centre).dot(v));
        min = min.min(q);
        max = max.max(q);
    }
    let (min, max) = (min - FLOOR_MARGIN_MM, max + FLOOR_MARGIN_MM);
    let at = |a: f32, b: f32| centre + u * a + v * b;
    Floor {
        normal,
        corners: [
            at(min.x, min.y),
            at(max.x, min.y),
            at(max.x, max.y),
            at(min.x, max.y),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_lies_behind_every_point_and_along_the_arm() {
        let camera = Camera {
            eye: Vec3::new(0.0, -300.0, 400.0),
            target: Vec3::ZERO,
            up: Vec3::Z,
            fov_deg: 30.0,
        };
        let points = [Vec3::new(-200.0, 0.0, -30.0), Vec3::new(100.0, 20.0, 25.0)];
        let key = Vec3::new(0.3, -0.8, 1.0);
        let floor = floor_behind(&camera, points, Vec3::X, key, (points[0], points[1]));
        assert!(floor.normal.dot(Vec3::X).abs() < 1e-5);
        assert!(floor.normal.dot(camera.eye - camera.target) > 0.0);
        let plane = floor.corners[0].dot(floor.normal);
        for c in floor.corners {
            assert!((c.dot(floor.normal) - plane).abs() < 1e-2);
        }
        for p in points {
            assert!(p.dot(floor.normal) - plane >= FLOOR_GAP_MM - 1e-3);
        }
        // Counter-clockwise seen from the camera: the winding's normal faces it.
        let [a, b, c, _] = floor.corners;
        assert!((b - a).cross(c - a).dot(floor.normal) > 0.0);
        // It holds the shadow of every point: each moved along the light onto the plane.
        let (u, v) = ((b - a).normalize(), (c - b).normalize());
        for p in points {
            let along = key.normalize().dot(floor.normal);
            let shadow = p - key.normalize() * ((p.dot(floor.normal) - plane) / along);
            let (x, y) = ((shadow - a).dot(u), (shadow - a).dot(v));
            assert!(x > 0.0 && x < (b - a).length() && y > 0.0 && y < (c - b).length());
        }
    }
}
