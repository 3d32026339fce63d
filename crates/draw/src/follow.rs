//! `framing: follow`: a camera that moves with the hand. Each frame keeps the direction, up
//! and field of view of the preset camera track; its target follows the centre of that
//! frame's hand box, smoothed over time, and its distance is the least that shows that
//! frame's box around the smoothed target, with the zoom's rate limited and smoothed so that
//! it does not pump. The hand is never cut: every frame's distance is at least its own need.

use glam::Vec3;

use crate::camera::{Camera, CameraTrack};

/// How long the target's motion is smoothed over (s, the Gaussian's standard deviation): a
/// fifth of a second, shorter than a gesture's stroke (a wave's half period is about 0.4 s),
/// longer than the frame-to-frame wobble of a box around moving fingers.
pub const TARGET_SMOOTHING_S: f32 = 0.2;

/// The fastest the camera's distance may change, as a factor per second (e: a zoom to 2.7
/// times the distance takes at least a second); where the hand grows faster, the camera
/// starts backing out ahead of it.
pub const ZOOM_RATE_PER_S: f32 = 1.0;

/// How long the zoom is smoothed over after the rate limit (s, a Gaussian's standard
/// deviation): takes the corners off the rate limit's starts and stops.
pub const ZOOM_SMOOTHING_S: f32 = 0.15;

/// Where the hand lies in one frame, in the axes of that frame's preset camera: coordinates
/// along its right, up and backwards (towards the eye) directions (mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewBox {
    /// The low corner.
    pub lo: Vec3,
    /// The high corner.
    pub hi: Vec3,
}

/// A camera's right, up and backwards (from the target towards the eye) directions.
pub fn view_axes(camera: &Camera) -> [Vec3; 3] {
    let towards = (camera.eye - camera.target).normalize();
    [towards.cross(camera.up), camera.up, towards]
}

impl ViewBox {
    /// The box around `points` in the axes of `camera` (`None` without points).
    pub fn around(points: impl IntoIterator<Item = Vec3>, camera: &Camera) -> Option<Self> {
        let axes = view_axes(camera);
        let mut points = points
            .into_iter()
            .map(|p| Vec3::new(axes[0].dot(p), axes[1].dot(p), axes[2].dot(p)));
        let first = points.next()?;
        let (lo, hi) = points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
        Some(Self { lo, hi })
    }
}

/// The cameras of a clip whose frame `k` is at time `k / fps` and whose hand lies in
/// `boxes[k]` (in the axes of `base`'s camera at that time, grown on every side by `margin`
/// times its size), for an image of `aspect`; each frame looks along `base`'s camera.
pub fn follow(
    base: &CameraTrack,
    boxes: &[ViewBox],
    margin: f32,
    fps: f32,
    aspect: f32,
) -> Vec<Camera> {
    let shots: Vec<Camera> = (0..boxes.len()).map(|k| base.at(k as f32 / fps)).collect();
    let grown: Vec<ViewBox> = boxes
        .iter()
        .map(|b| {
            let pad = (b.hi - b.lo) * margin;
            ViewBox {
                lo: b.lo - pad,
                hi: b.hi + pad,
            }
        })
        .collect();
    let centres: Vec<Vec3> = shots
        .iter()
        .zip(&grown)
        .map(|(shot, b)| {
            let axes = view_axes(shot);
            let c = (b.lo + b.hi) / 2.0;
            axes[0] * c.x + axes[1] * c.y + axes[2] * c.z
        })
        .collect();
    let targets = gaussian(&centres, TARGET_SMOOTHING_S * fps);
    // The log of each frame's distance need, so that the zoom's limits are relative.
    let need: Vec<f32> = (0..boxes.len())
        .map(|k| {
            fit_distance(&shots[k], targets[k], &grown[k], aspect)
                .max(1.0)
                .ln()
        })
        .collect();
    let limited = rate_limited(&need, ZOOM_RATE_PER_S / fps);
    let smoothed = gaussian(&limited, ZOOM_SMOOTHING_S * fps);
    shots
        .iter()
        .zip(&targets)
        .zip(smoothed.iter().zip(&need))
        .map(|((shot, &target), (&zoom, &need))| {
            let towards = view_axes(shot)[2];
            Camera {
                eye: target + towards * zoom.max(need).exp(),
                target,
                ..*shot
            }
        })
        .collect()
}

/// The least distance from `target` along `camera`'s line of sight at which all of `view`
/// (in the camera's axes) is in the picture.
fn fit_distance(camera: &Camera, target: Vec3, view: &ViewBox, aspect: f32) -> f32 {
    let [right, up, towards] = view_axes(camera);
    let at = Vec3::new(right.dot(target), up.dot(target), towards.dot(target));
    let tan_v = (camera.fov_deg.to_radians() / 2.0).tan();
    let tan_h = tan_v * aspect;
    let (lo, hi) = (view.lo - at, view.hi - at);
    // The nearest face (largest depth towards the eye) bounds what must fit.
    let depth = hi.z;
    let across = lo.x.abs().max(hi.x.abs());
    let high = lo.y.abs().max(hi.y.abs());
    (depth + across / tan_h).max(depth + high / tan_v)
}

/// The least function over `values` that changes by at most `slope` per step: each value
/// raised to what its neighbours need, less `slope` per step between them.
fn rate_limited(values: &[f32], slope: f32) -> Vec<f32> {
    let mut out = values.to_vec();
    for k in 1..out.len() {
        out[k] = out[k].max(out[k - 1] - slope);
    }
    for k in (0..out.len().saturating_sub(1)).rev() {
        out[k] = out[k].max(out[k + 1] - slope);
    }
    out
}

/// `values` smoothed by a Gaussian of standard deviation `sigma` steps. Past the ends of the
/// clip the values are mirrored about the end value (`2 v[0] - v[d]`), so a steady motion
/// stays as it is up to the first and last frames instead of being pulled in.
fn gaussian<T>(values: &[T], sigma: f32) -> Vec<T>
where
    T: Copy
        + std::ops::Mul<f32, Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>,
{
    let reach = (3.0 * sigma).ceil() as isize;
    if reach < 1 {
        return values.to_vec();
    }
    let weights: Vec<f32> = (-reach..=reach)
        .map(|d| (-0.5 * (d as f32 / sigma).powi(2)).exp())
        .collect();
    let n = values.len() as isize;
    let at = |i: isize| -> T {
        let (first, last) = (values[0], values[(n - 1) as usize]);
        if i < 0 {
            first * 2.0 - values[(-i).min(n - 1) as usize]
        } else if i >= n {
            last * 2.0 - values[(2 * (n - 1) - i).max(0) as usize]
        } else {
            values[i as usize]
        }
    };
    let total: f32 = weights.iter().sum();
    (0..n)
        .map(|k| {
            let mut taps = (-reach..=reach)
                .zip(&weights)
                .map(|(d, w)| at(k + d) * (w / total));
            let first = taps.next().expect("a tap at least");
            taps.fold(first, |sum, v| sum + v)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::tests::hand;
    use crate::camera::{Framing, Preset};

    #[test]
    fn the_zoom_changes_at_a_bounded_rate_and_never_cuts_the_hand() {
        let need = [0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0];
        let limited = rate_limited(&need, 1.0);
        assert_eq!(limited, [0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0]);
        assert!(limited.iter().zip(&need).all(|(l, n)| l >= n));
    }

    #[test]
    fn smoothing_keeps_a_constant_and_the_mean_of_a_step() {
        let flat = gaussian(&[2.0f32; 9], 1.5);
        assert!(flat.iter().all(|v| (v - 2.0).abs() < 1e-6));
        let step: Vec<f32> = (0..21).map(|k| if k < 10 { 0.0 } else { 1.0 }).collect();
        let smooth = gaussian(&step, 2.0);
        assert!(smooth.windows(2).all(|w| w[1] >= w[0] - 1e-6));
        assert!(smooth[9] > 0.2 && smooth[9] < 0.5 && smooth[0].abs() < 1e-3);
        let ramp: Vec<f32> = (0..12).map(|k| k as f32 * 3.0).collect();
        let kept = gaussian(&ramp, 2.0);
        assert!(
            kept.iter().zip(&ramp).all(|(a, b)| (a - b).abs() < 1e-3),
            "{kept:?}"
        );
    }

    #[test]
    fn a_moving_hand_stays_centred_and_in_frame() {
        // A 100 mm box sliding 200 mm along the long axis over two seconds at 24 fps.
        let points = |k: usize| {
            let x = k as f32 * 200.0 / 48.0;
            [Vec3::new(x, -30.0, -40.0), Vec3::new(x + 100.0, 30.0, 40.0)]
        };
        let framing = Framing::model_box(
            Vec3::new(0.0, -30.0, -40.0),
            Vec3::new(300.0, 30.0, 40.0),
            0.0,
            hand(),
        );
        let camera = framing.camera(Preset::Dorsal, 16.0 / 9.0);
        let base = CameraTrack::new(vec![(0.0, camera)]);
        let boxes: Vec<ViewBox> = (0..49)
            .map(|k| ViewBox::around(points(k), &camera).unwrap())
            .collect();
        let cameras = follow(&base, &boxes, 0.0, 24.0, 16.0 / 9.0);
        for (k, camera) in cameras.iter().enumerate() {
            let centre = (points(k)[0] + points(k)[1]) / 2.0;
            // Dorsal: the long axis runs across the image, so the target follows x.
            assert!(
                (camera.target.x - centre.x).abs() < 1e-2,
                "frame {k}: {camera:?}"
            );
            let half_width =
                (camera.eye.z - 40.0) * (camera.fov_deg.to_radians() / 2.0).tan() * 16.0 / 9.0;
            assert!(half_width >= 50.0 - 1e-3, "frame {k} is cut: {half_width}");
            assert!(
                50.0 / half_width > 0.9,
                "frame {k} fills {}",
                50.0 / half_width
            );
        }
    }
}
