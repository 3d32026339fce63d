//! Golden images: reference frames in `tests/golden/`, rendered afresh on lavapipe and
//! compared with the FLIP perceptual metric (through `hand-render compare`, which CI users
//! run the same way). One test per case, so one case can run alone
//! (`cargo test --release --test golden rest_dorsal`).
//!
//! The references are lavapipe's: every case renders with `--backend vulkan --adapter
//! llvmpipe` and checks, from the run's own first line, that lavapipe drew it. Each case
//! names its hand with `--model`: the thesis's 16-degree hand for the cases that hold its
//! pictures since before the 25-degree hand existed, the 25-degree hand (the default) for the
//! rest.
//! A missing reference fails its test. `HAND_RENDER_GOLDEN_CREATE=1` writes the missing
//! references (and leaves existing ones alone); `HAND_RENDER_GOLDEN_UPDATE=1` overwrites
//! existing ones after an intended change of the picture. On a failure the fresh frame and
//! the difference heat map land in `target/golden-failures/`, named after the case and the
//! adapter.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::util::{Scratch, hand_render};

/// The adapter the references were rendered with.
const REFERENCE_ADAPTER: &str = "llvmpipe";

/// The largest mean and 99th-percentile FLIP errors a case accepts.
const MAX_MEAN: &str = "0.01";
const MAX_P99: &str = "0.25";

fn rest(preset: &str) -> String {
    format!("duration: 0.1\nfps: 10\nresolution: [320, 180]\nmsaa: 4\ncamera: {preset}\n")
}

/// The studio look: a translucent skin, shadows and the floor that catches them, composited
/// over nothing.
const STUDIO: &str = "skin: translucent\nshadows: on\nfloor: shadow\nbackground: transparent\n";

/// A clip that moves the hand from rest into the pose library's `pose`.
fn posed(pose: &str) -> String {
    format!(
        "duration: 1.25\nfps: 4\nresolution: [320, 180]\nmsaa: 4\n\
         poses:\n  - {{t: 0.0, pose: rest}}\n  - {{t: 0.75, pose: {pose}}}\n"
    )
}

/// A clip that closes the hand into the pose library's fist.
fn fist() -> String {
    posed("fist")
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn flag(name: &str) -> bool {
    std::env::var_os(name).is_some_and(|v| !v.is_empty() && v != "0")
}

/// Renders `scene` with the built-in `model`, checks the adapter, and compares its last frame
/// with `name`'s reference.
fn check(name: &str, model: &str, scene: &str) {
    let dir = Scratch::new(&format!("golden-{name}"));
    let scene_path = dir.file(&format!("{name}.yaml"), scene);
    let frames = dir.path("frames");
    let out = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args([scene_path.as_os_str(), "-o".as_ref(), frames.as_os_str()])
        .args(["--backend", "vulkan", "--adapter", REFERENCE_ADAPTER])
        .args(["--model", model])
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name}: rendering failed: {log}");
    let adapter = log
        .lines()
        .find_map(|l| l.strip_prefix("adapter: "))
        .unwrap_or_else(|| panic!("{name}: the run did not name its adapter: {log}"));
    assert!(
        adapter.contains(REFERENCE_ADAPTER) && adapter.contains("Vulkan"),
        "{name}: the references are lavapipe's, but {adapter} drew this frame"
    );
    let mut rendered: Vec<PathBuf> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    rendered.sort();
    let fresh = rendered.last().unwrap();
    let reference = golden_dir().join(format!("{name}.png"));
    let exists = reference.exists();
    if (!exists && flag("HAND_RENDER_GOLDEN_CREATE"))
        || (exists && flag("HAND_RENDER_GOLDEN_UPDATE"))
    {
        std::fs::copy(fresh, &reference).unwrap();
        eprintln!("{name}: wrote {}", reference.display());
        return;
    }
    assert!(
        exists,
        "no reference {}: run with HAND_RENDER_GOLDEN_CREATE=1 to create it",
        reference.display()
    );
    let diff = dir.path(&format!("{name}-diff.png"));
    let out = hand_render(&[
        Path::new("compare"),
        &reference,
        fresh,
        Path::new("--max-mean"),
        Path::new(MAX_MEAN),
        Path::new("--max-p99"),
        Path::new(MAX_P99),
        Path::new("--diff"),
        &diff,
    ]);
    if out.status.code() != Some(0) {
        let failures = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/golden-failures");
        std::fs::create_dir_all(&failures).unwrap();
        let tag: String = adapter
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        std::fs::copy(fresh, failures.join(format!("{name}-{tag}-actual.png"))).unwrap();
        if diff.exists() {
            std::fs::copy(&diff, failures.join(format!("{name}-{tag}-diff.png"))).unwrap();
        }
        panic!(
            "{name} differs from its golden image (see target/golden-failures/): {}{}",
            String::from_utf8_lossy(&out.stdout).trim(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

macro_rules! golden {
    ($($name:ident => $model:literal, $scene:expr;)*) => {
        $(
            #[test]
            fn $name() {
                check(stringify!($name), $model, &$scene);
            }
        )*
    };
}

golden! {
    rest_dorsal => "thesis", rest("dorsal");
    rest_palmar => "thesis", rest("palmar");
    rest_radial => "thesis", rest("radial");
    rest_ulnar => "thesis", rest("ulnar");
    rest_three_quarter => "thesis", rest("three-quarter");
    index_flexion => "thesis", "duration: 0.75\nfps: 12\nresolution: [320, 180]\nmsaa: 4\ncamera: radial\n\
        activations:\n  index.flexors: [[0.0, 0.0], [0.25, 1.0]]\nlocked: [wrist.flexion, wrist.abduction]\n";
    wrist_flexion => "thesis", "duration: 0.75\nfps: 12\nresolution: [320, 180]\nmsaa: 4\ncamera: ulnar\n\
        activations:\n  wrist.flexors: [[0.0, 0.0], [0.25, 1.0]]\n";
    fist_three_quarter => "thesis", "duration: 1.25\nfps: 4\nresolution: [320, 180]\nmsaa: 4\ncamera: three-quarter\n\
        poses:\n  - {t: 0.0, pose: rest}\n  - {t: 0.75, pose: fist}\n";
    rest_arm_framing => "thesis", "duration: 0.1\nfps: 10\nresolution: [320, 180]\nmsaa: 4\ncamera: three-quarter\nframing: arm\n";
    fist_shadows => "thesis", "duration: 1.25\nfps: 4\nresolution: [320, 180]\nmsaa: 4\ncamera: three-quarter\nshadows: on\n\
        poses:\n  - {t: 0.0, pose: rest}\n  - {t: 0.75, pose: fist}\n";
    rest_dorsal_shadows => "thesis", "duration: 0.1\nfps: 10\nresolution: [320, 180]\nmsaa: 4\ncamera: dorsal\nshadows: on\n";
    rest_dorsal_studio => "thesis", format!("{}{STUDIO}", rest("dorsal"));
    rest_three_quarter_studio => "thesis", format!("{}{STUDIO}", rest("three-quarter"));
    fist_radial_studio => "thesis", format!("{}camera: radial\n{STUDIO}", fist());
    fist_three_quarter_studio => "thesis", format!("{}camera: three-quarter\n{STUDIO}", fist());
    rest_opaque_skin_transparent => "thesis", format!("{}skin: opaque\nshadows: on\nfloor: shadow\nbackground: transparent\n", rest("palmar"));
    hand25_rest_three_quarter => "hand25", rest("three-quarter");
    hand25_fist_three_quarter_studio => "hand25", format!("{}camera: three-quarter\n{STUDIO}", fist());
    hand25_asl9_three_quarter_studio => "hand25", format!("{}camera: three-quarter\n{STUDIO}", posed("asl9"));
    hand25_splay_dorsal => "hand25", format!("{}camera: dorsal\n", posed("splay"));
    hand25_right_pinch_radial => "hand25", format!("hand: right\n{}camera: radial\n", posed("pinch"));
    hand25_fist_ulnar_opaque => "hand25", format!("{}camera: ulnar\nskin: opaque\n", fist());
    hand25_supinated_arm_palmar => "hand25", "duration: 1.25\nfps: 4\nresolution: [320, 180]\nmsaa: 4\ncamera: palmar\n\
        framing: arm\nskin: opaque\nposes:\n  - {t: 0.0, pose: rest}\n  - {t: 0.75, joints: {forearm.pronation: -69.9}}\n";
}
