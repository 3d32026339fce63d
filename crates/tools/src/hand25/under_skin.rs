//! Keeps the new muscles' paths under the skin at rest.
//!
//! MyoHand's sites, carried onto our bones by the registration, and the landmarks 1.5 mm off
//! the registered bones, are placed against MyoHand's skeleton, not against our skin, which is
//! the thesis hand's: at rest pronator teres's origin lay 15 mm outside it (beyond the skin's
//! end at the elbow), adductor pollicis's path cut 10 mm outside the thumb's web, and the
//! interossei's paths 2-6 mm outside the fingers' sides. Each new muscle whose centreline leaves
//! the skin by more than [`OUTSIDE_TOLERANCE_MM`] has the control points that weigh on the
//! stretches nearer the skin than [`DEPTH_MM`] pushed inwards, along the direction from the centreline to the nearest skin point,
//! by the shortfall, until the whole centreline lies at least that deep. The thesis's muscles
//! keep their points (their rest lengths are held to the thesis's).

use glam::Vec3;
use hand_model::Mesh;
use hand_model::mesh_query::closest_on_triangle;
use hand_model::spline::SplinePath;

use super::Sources;
use super::muscles::NewMuscle;

/// How deep under the skin (mm) a new muscle's centreline lies at rest at least: enough that
/// the skin, which the joints stretch and fold, still covers it in the library's poses.
pub const DEPTH_MM: f32 = 1.5;

/// How far (mm) a source's centreline may leave the skin and keep its points: the lumbricals,
/// whose paths graze the fingers' sides within it, lose their PIP extension if pushed in.
pub const OUTSIDE_TOLERANCE_MM: f32 = 1.0;

/// Samples per knot interval of the path when checking it (as the renderer draws it).
const SAMPLES_PER_INTERVAL: usize = 10;

/// Rounds of pushing at most; each moves the points by the shortfall it finds.
const ROUNDS: usize = 30;

/// The farthest (mm) a point is moved from where its source put it: a path that would need
/// more (an origin on the humerus, beyond the skin's end at the elbow; a muscle across a fold
/// of the skin) keeps its source's path and says how far out it lies.
pub const MAX_MOVE_MM: f32 = 10.0;

/// The shortfall (mm) under [`DEPTH_MM`] a moved path may keep where its last round leaves it.
const SHORTFALL_LEFT_MM: f32 = 0.5;

/// How much deeper (mm) into a bone than its source's path a moved path may go: pushed under
/// the skin of the forearm, the biceps's tendon went 10 mm into the radius.
const BONE_SLACK_MM: f32 = 1.5;

/// Moves the new muscles' control points (those of the muscles the thesis does not have) under
/// the skin where their centrelines are not, and notes on each muscle how far its points moved.
pub fn keep_under_skin(s: &Sources, muscles: &mut [NewMuscle]) {
    let skin = &s.skin;
    for m in muscles.iter_mut().filter(|m| !m.name.is_empty()) {
        let Some(path) = SplinePath::new(m.points.len()) else {
            continue;
        };
        let weights = path.sample_weights(SAMPLES_PER_INTERVAL);
        let rest: Vec<Vec3> = m.points.iter().map(|p| p.1).collect();
        let outside = weights
            .iter()
            .map(|w| -depth_under(skin, sample(w, &rest)).0)
            .fold(f32::MIN, f32::max);
        if outside <= OUTSIDE_TOLERANCE_MM {
            continue;
        }
        let (points, shortfall) = push_inwards(skin, &weights, &rest);
        let into_bone = |pts: &[Vec3]| {
            weights
                .iter()
                .map(|w| {
                    let at = sample(w, pts);
                    s.meshes.iter().map(|b| b.depth_of(at)).fold(0.0, f32::max)
                })
                .fold(0.0, f32::max)
        };
        if shortfall > SHORTFALL_LEFT_MM || into_bone(&points) > into_bone(&rest) + BONE_SLACK_MM {
            // Out of reach: the source's path stays, and says how far out it lies.
            m.note += &format!(
                "; its path runs up to {outside:.1} mm outside the skin at rest (moving its points by up to {MAX_MOVE_MM} mm does not bring it under the skin without taking it into a bone)"
            );
            continue;
        }
        let moves: Vec<f32> = rest
            .iter()
            .zip(&points)
            .map(|(a, b)| a.distance(*b))
            .collect();
        let moved = moves.iter().copied().fold(0.0, f32::max);
        if moved > 1e-3 {
            let count = moves.iter().filter(|&&d| d > 1e-3).count();
            m.note += &format!(
                "; {count} points moved under the skin ({DEPTH_MM} mm deep at least), by up to {moved:.1} mm"
            );
        }
        for (p, q) in m.points.iter_mut().zip(points) {
            p.1 = q;
        }
    }
}

/// The path's point that sample weights `w` blend from the control points `points`.
fn sample(w: &[(u32, f32); 4], points: &[Vec3]) -> Vec3 {
    w.iter().map(|&(i, f)| points[i as usize] * f).sum()
}

/// Rounds of pushing the control points `rest` inwards by the shortfall each sample of the
/// path (`weights`) finds under [`DEPTH_MM`], each point at most [`MAX_MOVE_MM`] from its
/// rest: the points, and the largest shortfall left.
fn push_inwards(skin: &Mesh, weights: &[[(u32, f32); 4]], rest: &[Vec3]) -> (Vec<Vec3>, f32) {
    let mut points = rest.to_vec();
    for _ in 0..ROUNDS {
        let (push, deepest) = shortfalls(skin, weights, &points);
        if deepest <= 1e-3 {
            return (points, deepest);
        }
        for ((p, d), r) in points.iter_mut().zip(&push).zip(rest) {
            *p = *r + (*p + *d - *r).clamp_length_max(MAX_MOVE_MM);
        }
    }
    let (_, deepest) = shortfalls(skin, weights, &points);
    (points, deepest)
}

/// How far each control point is to move inwards to bring every sample of the path at least
/// [`DEPTH_MM`] under the skin (each point weighing on a short sample moves by the whole
/// shortfall times its weight's share, the largest push asked of it winning), and the largest
/// shortfall.
fn shortfalls(skin: &Mesh, weights: &[[(u32, f32); 4]], points: &[Vec3]) -> (Vec<Vec3>, f32) {
    let mut push = vec![Vec3::ZERO; points.len()];
    let mut deepest = f32::MIN;
    for w in weights {
        let (depth, inward) = depth_under(skin, sample(w, points));
        let shortfall = DEPTH_MM - depth;
        deepest = deepest.max(shortfall);
        if shortfall <= 1e-3 {
            continue;
        }
        for &(i, f) in w {
            let asked = inward * shortfall * f.min(1.0) / max_weight(w);
            if asked.length() > push[i as usize].length() {
                push[i as usize] = asked;
            }
        }
    }
    (push, deepest)
}

/// The largest weight among a sample's four.
fn max_weight(w: &[(u32, f32); 4]) -> f32 {
    w.iter().map(|&(_, f)| f).fold(f32::MIN, f32::max).max(1e-6)
}

/// How deep under `skin` the point lies (mm, negative outside it), and the unit direction
/// inwards from there: away from the nearest skin point when inside, towards it when outside.
fn depth_under(skin: &Mesh, p: Vec3) -> (f32, Vec3) {
    let nearest = skin
        .indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| skin.positions[i as usize]);
            closest_on_triangle(p, a, b, c)
        })
        .min_by(|a, b| a.distance_squared(p).total_cmp(&b.distance_squared(p)))
        .unwrap_or(p);
    let distance = nearest.distance(p);
    let inside = skin.winding_number(p) > 0.5;
    let towards = (nearest - p).normalize_or_zero();
    if inside {
        (distance, -towards)
    } else {
        (-distance, towards)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::remesh::tests::cube;

    #[test]
    fn depth_under_a_skin_is_positive_inside_negative_outside_and_points_inwards() {
        let skin = cube(10.0);
        let (depth, inward) = depth_under(&skin, Vec3::new(5.0, 5.0, 2.0));
        assert!((depth - 2.0).abs() < 1e-4, "{depth}");
        assert!(inward.distance(Vec3::Z) < 1e-4, "{inward}");
        let (depth, inward) = depth_under(&skin, Vec3::new(5.0, 13.0, 5.0));
        assert!((depth + 3.0).abs() < 1e-4, "{depth}");
        assert!(inward.distance(-Vec3::Y) < 1e-4, "{inward}");
    }
}
