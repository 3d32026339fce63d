//! End to end: a scene rendered to PNG frames on the software adapter.

use std::path::Path;

use crate::util;
use crate::util::{Scratch, render};

/// A short clip of the index finger flexing, seen whole (`framing: arm`, so the forearm is
/// in the picture too and nothing touches the frame's edges).
fn scene(extra: &str) -> String {
    format!(
        "duration: 0.5\nfps: 12\nresolution: [320, 180]\nmsaa: 4\ncamera: radial\nframing: arm\n\
         activations:\n  index.flexors: [[0.0, 0.0], [0.25, 1.0]]\nlocked: [wrist.flexion, wrist.abduction]\n{extra}"
    )
}

fn open(path: &Path) -> image::RgbaImage {
    image::open(path).unwrap().to_rgba8()
}

#[test]
fn a_clip_has_every_frame_with_the_hand_in_view_and_a_moving_finger() {
    let dir = Scratch::new("render-e2e");
    let frames = render(&dir, "clip", &scene("background: \"#000000\"\n"));
    let names: Vec<String> = frames
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        (0..7)
            .map(|i| format!("frame_{i:04}.png"))
            .collect::<Vec<_>>(),
        "0.5 s at 12 fps + frame 0"
    );
    let first = open(&frames[0]);
    let last = open(&frames[6]);
    assert_eq!(first.dimensions(), (320, 180));
    // The non-background pixels lie inside the image, not against its edges.
    let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0, 0));
    for (x, y, p) in first.enumerate_pixels() {
        if p[0] > 8 || p[1] > 8 || p[2] > 8 {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
    }
    assert!(
        lo.0 > 0 && lo.1 > 0 && hi.0 < 319 && hi.1 < 179,
        "clipped: {lo:?}..{hi:?}"
    );
    assert!(
        hi.0 - lo.0 > 160,
        "the hand spans the frame: {lo:?}..{hi:?}"
    );
    // The flexing finger moves: many pixels change between first and last frame.
    let changed = first
        .pixels()
        .zip(last.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 40))
        .count();
    assert!(changed > 300, "only {changed} pixels changed");
}

#[test]
fn the_same_scene_renders_byte_identically() {
    let dir = Scratch::new("render-determinism");
    let a = render(&dir, "a", &scene(""));
    let b = render(&dir, "b", &scene(""));
    assert_same_bytes(&a, &b);
}

/// Each frame of `a` has exactly the bytes of its counterpart in `b`.
fn assert_same_bytes(a: &[std::path::PathBuf], b: &[std::path::PathBuf]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(
            std::fs::read(x).unwrap(),
            std::fs::read(y).unwrap(),
            "{} differs",
            x.display()
        );
    }
}

#[test]
fn a_transparent_background_has_zero_alpha_outside_the_hand() {
    let dir = Scratch::new("render-alpha");
    let frames = render(&dir, "t", &scene("background: transparent\n"));
    let img = open(&frames[0]);
    for (x, y) in [(0, 0), (319, 0), (0, 179), (319, 179)] {
        assert_eq!(img.get_pixel(x, y)[3], 0, "corner {x},{y}");
    }
    let clear = img.pixels().filter(|p| p[3] == 0).count();
    let solid = img.pixels().filter(|p| p[3] == 255).count();
    assert!(
        clear > (img.width() * img.height() / 2) as usize,
        "most of the frame is background: {clear}"
    );
    assert!(solid > 1000, "the hand is opaque: {solid}");
}

/// The renderer draws only a rectangle around the hand and fills the rest of the frame with
/// the background itself: the two must meet without a seam, so every pixel is either exactly
/// the background or clearly not it (an edge pixel a quarter covered by the hand differs by
/// far more than a few levels from this green).
#[test]
fn the_background_is_one_colour_inside_and_outside_the_drawn_rectangle() {
    let dir = Scratch::new("render-crop");
    let frames = render(&dir, "c", &scene("background: \"#17e05b\"\n"));
    for frame in [&frames[0], &frames[6]] {
        let img = open(frame);
        let background = image::Rgba([0x17, 0xe0, 0x5b, 255]);
        let near: Vec<_> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| {
                **p != background
                    && p.0
                        .iter()
                        .zip(background.0)
                        .all(|(a, b)| a.abs_diff(b) <= 3)
            })
            .map(|(x, y, p)| (x, y, p.0))
            .collect();
        assert!(
            near.is_empty(),
            "{}: {:?}",
            frame.display(),
            &near[..near.len().min(5)]
        );
        let exact = img.pixels().filter(|p| **p == background).count();
        assert!(exact > (img.width() * img.height() / 2) as usize, "{exact}");
    }
}

#[test]
fn older_frames_past_the_clip_are_kept_and_reported() {
    let dir = Scratch::new("render-stale");
    let scene_path = dir.file("s.yaml", "duration: 0.1\nfps: 10\nresolution: [64, 36]\n");
    let frames = dir.path("frames");
    std::fs::create_dir_all(&frames).unwrap();
    std::fs::write(frames.join("frame_0002.png"), "old").unwrap();
    let out = util::hand_render_ok(&[&scene_path, Path::new("-o"), &frames, Path::new("-q")]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("1 older frames"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(frames.join("frame_0002.png")).unwrap(),
        "old"
    );
}

#[test]
fn rendering_logs_plain_progress_and_writes_telemetry_too() {
    let dir = Scratch::new("render-progress");
    let scene_path = dir.file("s.yaml", "duration: 0.5\nfps: 10\nresolution: [64, 36]\n");
    let (frames, csv) = (dir.path("frames"), dir.path("t.csv"));
    let out = util::hand_render_ok(&[
        &scene_path,
        Path::new("-o"),
        &frames,
        Path::new("--telemetry"),
        &csv,
    ]);
    let log = String::from_utf8_lossy(&out.stderr);
    // Not a terminal: plain lines, no carriage returns, ending with the total.
    assert!(
        log.contains("rendering frame 6/6") && log.contains("rendering done: 6 frames"),
        "{log}"
    );
    assert!(!log.contains('\r'));
    assert_eq!(
        std::fs::read_to_string(&csv).unwrap().lines().count(),
        1 + 6
    );
    // Six frames and the manifest.
    assert_eq!(std::fs::read_dir(&frames).unwrap().count(), 7);
    assert!(frames.join("manifest.json").is_file());
}

#[test]
fn muscle_colourings_paint_the_same_clip_differently() {
    let dir = Scratch::new("render-colours");
    let last = |mode: &str| {
        let frames = render(&dir, mode, &scene(&format!("muscle_color: {mode}\n")));
        open(frames.last().unwrap())
    };
    let (activation, force, length) = (last("activation"), last("force"), last("length"));
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
    };
    // Same geometry, other colours: many pixels change, and the bone-only ones do not.
    assert!(
        differ(&activation, &length) > 200,
        "{}",
        differ(&activation, &length)
    );
    assert!(
        differ(&activation, &force) > 50,
        "{}",
        differ(&activation, &force)
    );
    // The length map shows the flexed finger's shortened flexors in orange: more strongly red
    // than blue pixels appear than in the activation map's relaxed slate blue.
    let orange = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 120 && p[2] < 60).count();
    assert!(orange(&length) > 20, "{}", orange(&length));
}

#[test]
fn shadows_only_darken_and_fall_under_the_tendons() {
    let dir = Scratch::new("render-shadows");
    let still = "duration: 0.1\nfps: 10\nresolution: [320, 180]\nmsaa: 1\ncamera: dorsal\n";
    let plain = open(render(&dir, "plain", still).last().unwrap());
    let shadowed = open(
        render(&dir, "shadowed", &format!("{still}shadows: on\n"))
            .last()
            .unwrap(),
    );
    let (mut darker, mut brighter) = (0, 0);
    for (p, q) in plain.pixels().zip(shadowed.pixels()) {
        let (a, b) = (
            p.0.iter().map(|&c| c as i32).sum::<i32>(),
            q.0.iter().map(|&c| c as i32).sum::<i32>(),
        );
        if b < a - 30 {
            darker += 1;
        }
        if b > a + 3 {
            brighter += 1;
        }
    }
    assert!(darker > 300, "{darker} pixels in shadow");
    assert_eq!(brighter, 0, "a shadow never brightens");
}

#[test]
fn an_unknown_shadow_setting_names_the_choices() {
    let dir = Scratch::new("render-shadows-bad");
    let scene = dir.file("s.yaml", "duration: 0.1\nshadows: maybe\n");
    let out = util::hand_render(&[&scene, Path::new("--no-render")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("s.yaml:2:") && err.contains("`on`") && err.contains("`off`"),
        "{err}"
    );
}

/// The studio look: a translucent skin, shadows, the floor that catches them, over nothing.
const STUDIO: &str = "skin: translucent\nshadows: on\nfloor: shadow\nbackground: transparent\n";

/// Pixels of the floor's shadow: black and partly transparent.
fn shadow_pixels(img: &image::RgbaImage) -> usize {
    img.pixels()
        .filter(|p| (20..200).contains(&p[3]) && p[0] < 12 && p[1] < 12 && p[2] < 12)
        .count()
}

#[test]
fn the_studio_look_is_deterministic_and_puts_the_shadow_in_the_alpha() {
    let dir = Scratch::new("render-studio");
    let a = render(&dir, "a", &scene(STUDIO));
    let b = render(&dir, "b", &scene(STUDIO));
    assert_same_bytes(&a, &b);
    let img = open(&a[0]);
    let without_floor = open(&render(&dir, "c", &scene(&STUDIO.replace("floor: shadow\n", "")))[0]);
    let (with, without) = (shadow_pixels(&img), shadow_pixels(&without_floor));
    assert!(with > 500, "{with} shadow pixels on the floor");
    assert!(
        without * 10 < with,
        "{without} shadow pixels without a floor"
    );
    // Where the floor is lit it leaves nothing: the corners stay clear.
    for (x, y) in [(0, 0), (319, 0)] {
        assert_eq!(img.get_pixel(x, y)[3], 0, "corner {x},{y}");
    }
    // The skin shows as a partly transparent, skin-coloured shell around the anatomy.
    let skin = img
        .pixels()
        .filter(|p| {
            (60..230).contains(&p[3]) && i32::from(p[0]) > i32::from(p[2]) + 20 && p[0] > 100
        })
        .count();
    assert!(skin > 1000, "{skin} skin pixels");
}

#[test]
fn the_studio_look_draws_alike_through_opengl() {
    // Every pass (the shadow maps, the floor's mask, the skin's skinning) has to compile
    // to GLSL as well as to SPIR-V: the EGL adapter draws what lavapipe draws.
    let dir = Scratch::new("render-studio-gl");
    let vulkan = render(&dir, "vulkan", &scene(STUDIO));
    let scene_path = dir.file("gl.yaml", &scene(STUDIO));
    let gl = dir.path("gl");
    let args = [scene_path.as_path(), Path::new("-o"), &gl, Path::new("-q")];
    util::hand_render_ok(&[&args[..], &[Path::new("--backend"), Path::new("gl")]].concat());
    for (k, a) in vulkan.iter().enumerate().filter(|(k, _)| k % 3 == 0) {
        let (a, b) = (open(a), open(&gl.join(a.file_name().unwrap())));
        let difference: u64 = a
            .as_raw()
            .iter()
            .zip(b.as_raw())
            .map(|(x, y)| u64::from(x.abs_diff(*y)))
            .sum();
        let mean = difference as f64 / a.as_raw().len() as f64;
        assert!(
            mean < 1.0,
            "frame {k}: mean channel difference {mean:.2} of 255"
        );
        let (sa, sb) = (shadow_pixels(&a), shadow_pixels(&b));
        assert!(
            sa.abs_diff(sb) * 20 <= sa,
            "frame {k}: {sa} vs {sb} shadow pixels"
        );
    }
}

/// A scene that takes `model` from rest through every library pose it fits, each reached in
/// 0.5 s and held 0.5 s, a frame at the end of each hold (fps 1: frame k + 1 shows pose k),
/// seen from `preset` with an opaque skin in pure green; and the poses' names.
fn every_pose_scene(model: &str, preset: &str) -> (String, Vec<String>) {
    let loaded = match model {
        "thesis" => hand_model::thesis_model(),
        _ => hand_model::hand25_model(),
    }
    .unwrap();
    let library = hand_model::poses::PoseLibrary::built_in(&loaded).unwrap();
    let poses: Vec<String> = library
        .names()
        .filter(|n| matches!(library.get(n), Some(Ok(_))))
        .map(str::to_string)
        .collect();
    let mut keys = String::from("  - {t: 0.0, pose: rest}\n");
    for (k, pose) in poses.iter().enumerate() {
        for t in [k as f32 + 0.5, k as f32 + 1.0] {
            keys.push_str(&format!("  - {{t: {t:.1}, pose: {pose}}}\n"));
        }
    }
    let scene = format!(
        "duration: {}\nfps: 1\nresolution: [480, 270]\nskin: opaque\nskin_color: \"#00ff00\"\n\
         model: {model}\ncamera: {preset}\nposes:\n{keys}",
        poses.len()
    );
    (scene, poses)
}

/// With an opaque skin no pixel of a muscle shows, in any library pose from any preset, on
/// either hand: the skin is pure green, and a muscle pixel (the activation map runs slate blue
/// to red) is one whose red or blue exceeds its green by more than 40, which no lit green skin,
/// ivory bone or background pixel does. Before tubes were kept under the skin (and the
/// 25-degree hand had its own skin) 951 such pixels showed on the thesis hand and 26 859 on
/// the 25-degree hand in these views, slivers between curled fingers and whole tendons across
/// the thumb's web.
#[test]
fn no_muscle_shows_through_an_opaque_skin_in_any_library_pose() {
    let dir = Scratch::new("render-opaque-skin");
    let mut showing = Vec::new();
    let mut views = 0;
    for model in ["thesis", "hand25"] {
        for (preset, _) in hand_render_gpu::Preset::ALL {
            let (scene, poses) = every_pose_scene(model, preset);
            let frames = render(&dir, &format!("{model}-{preset}"), &scene);
            assert_eq!(frames.len(), poses.len() + 1, "{model} {preset}");
            for (pose, frame) in poses.iter().zip(&frames[1..]) {
                views += 1;
                let img = open(frame);
                let muscle = img
                    .pixels()
                    .filter(|p| {
                        let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
                        r > g + 40 || b > g + 40
                    })
                    .count();
                if muscle > 0 {
                    showing.push(format!("{model} {pose} from {preset}: {muscle} pixels"));
                }
            }
        }
    }
    assert!(views > 100, "{views} views");
    assert!(showing.is_empty(), "{}", showing.join("\n"));
}

#[test]
fn bad_skin_and_floor_settings_say_what_would_be_valid() {
    let dir = Scratch::new("render-skin-bad");
    for (text, line, wanted) in [
        ("skin: sometimes\n", 2, "`translucent`"),
        ("skin_color: red\n", 2, "#rrggbb"),
        ("floor: shadow\n", 2, "shadows: on"),
        ("floor: glass\n", 2, "`shadow`"),
    ] {
        let scene = dir.file("s.yaml", &format!("duration: 0.1\n{text}"));
        let out = util::hand_render(&[&scene, Path::new("--no-render")]);
        assert_eq!(out.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("s.yaml:{line}:")) && err.contains(wanted),
            "{text}: {err}"
        );
    }
    // A model without a skin: the scene's `skin` is the error, before any work.
    let yaml = util::hand_render_ok(&[Path::new("model"), Path::new("--yaml")]).stdout;
    let without: String = String::from_utf8(yaml)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("skin:"))
        .map(|l| format!("{l}\n"))
        .collect();
    let model = dir.file("no-skin.yaml", &without);
    let scene = dir.file("s.yaml", "duration: 0.1\nskin: opaque\n");
    let out = util::hand_render(&[
        Path::new("--model"),
        &model,
        &scene,
        Path::new("--no-render"),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("s.yaml:2:") && err.contains("names no skin") && err.contains("skin: off"),
        "{err}"
    );
}
