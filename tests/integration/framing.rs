//! `framing: follow`: a camera that moves with the hand keeps it centred and filling the
//! frame through a clip that moves it, and chunked renders stay the full render's frames.

use std::path::Path;

use crate::util::{Scratch, hand_render_ok, render};

/// The fingers curl into a fist and the wrist flexes with them (free wrist), seen from the
/// default three-quarter preset, on a transparent background.
fn scene(framing: &str) -> String {
    format!(
        "duration: 1.5\nfps: 8\nresolution: [192, 108]\nmsaa: 1\nbackground: transparent\n\
         framing: {framing}\nactivations:\n  index.flexors: [[0.0, 0.0], [0.6, 1.0]]\n  \
         middle.flexors: [[0.0, 0.0], [0.6, 1.0]]\n  ring.flexors: [[0.0, 0.0], [0.6, 1.0]]\n  \
         little.flexors: [[0.0, 0.0], [0.6, 1.0]]\n  thumb.flexors: [[0.0, 0.0], [0.6, 0.6]]\n  \
         wrist.flexors: [[0.0, 0.0], [0.8, 0.7]]\n"
    )
}

/// The fraction of the frame's width and of its height that the drawing spans (its opaque
/// pixels' bounding box).
fn fill(path: &Path) -> (f32, f32) {
    let img = image::open(path).unwrap().to_rgba8();
    let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0, 0));
    for (x, y, p) in img.enumerate_pixels() {
        if p[3] > 0 {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
    }
    assert!(hi.0 >= lo.0, "{} is empty", path.display());
    (
        (hi.0 - lo.0 + 1) as f32 / img.width() as f32,
        (hi.1 - lo.1 + 1) as f32 / img.height() as f32,
    )
}

#[test]
fn a_following_camera_keeps_a_moving_hand_filling_the_frame() {
    let dir = Scratch::new("framing-follow");
    let follow = render(&dir, "follow", &scene("follow"));
    let fixed = render(&dir, "hand", &scene("hand"));
    assert_eq!(follow.len(), 13);
    let mut least = 1.0f32;
    for (k, path) in follow.iter().enumerate() {
        let (w, h) = fill(path);
        assert!(w >= 0.7 || h >= 0.7, "frame {k} fills {w:.2} x {h:.2}");
        least = least.min(w.max(h));
    }
    // The fixed box around the whole clip leaves the curled hand small.
    let (w, h) = fill(&fixed[12]);
    let (fw, fh) = fill(&follow[12]);
    eprintln!(
        "follow: every frame fills at least {least:.2}; last frame {fw:.2} x {fh:.2} (hand: {w:.2} x {h:.2})"
    );
    assert!(
        fw.max(fh) > w.max(h) + 0.1,
        "follow {fw:.2} x {fh:.2}, hand {w:.2} x {h:.2}"
    );
}

#[test]
fn following_chunks_are_the_full_render_s_frames() {
    let dir = Scratch::new("framing-follow-chunks");
    let scene = dir.file("clip.yaml", &scene("follow"));
    let (full, chunk) = (dir.path("full"), dir.path("chunk"));
    hand_render_ok(&[&scene, Path::new("-o"), &full, Path::new("-q")]);
    hand_render_ok(&[
        &scene,
        Path::new("-o"),
        &chunk,
        Path::new("-q"),
        Path::new("--frames"),
        Path::new("4-6,11"),
    ]);
    for k in [4, 5, 6, 11] {
        let name = format!("frame_{k:04}.png");
        assert_eq!(
            std::fs::read(chunk.join(&name)).unwrap(),
            std::fs::read(full.join(&name)).unwrap(),
            "{name}"
        );
    }
}
