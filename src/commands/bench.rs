//! `hand-render bench`: end-to-end speed and memory of the whole pipeline (simulation,
//! drawing, readback, PNG writing) on the demo scene, at the two reference settings.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use hand_model::Model;
use hand_model::Side;
use hand_render_gpu::{BackendChoice, Background, SkinMode};

use crate::pipeline::execute::{Outcome, execute};
use crate::pipeline::outputs::Outputs;
use hand_output::manifest::sha256_hex;
use hand_scene::Scene;

/// The benchmark's scene: the demo clip (2 s, 49 frames, a fist and a camera swing).
const BENCH_SCENE: &str = include_str!("../../scenes/demo.yaml");

/// `(width, height, msaa, shadows, skin, floor)` of each measured case: the default look at two
/// sizes, then one pass added at a time at 1280x720 (the key light's shadows; a translucent
/// skin without them; the studio look, a translucent skin with shadows and the floor that
/// catches them), so the differences are each pass's cost. Ambient occlusion is baked, so it
/// is in every case.
const SETTINGS: [(u32, u32, u32, bool, SkinMode, bool); 5] = [
    (1280, 720, 4, false, SkinMode::Off, false),
    (640, 480, 1, false, SkinMode::Off, false),
    (1280, 720, 4, true, SkinMode::Off, false),
    (1280, 720, 4, false, SkinMode::Translucent, false),
    (1280, 720, 4, true, SkinMode::Translucent, true),
];

/// Peak resident memory of this process so far (MB), from /proc (Linux only).
fn peak_memory_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// The bench scene for `model`: the demo, its `locked` and `hold` lists cut to the joints
/// `model` has (the demo locks and holds joints of the 25-degree hand, so that `--model
/// thesis` and models of one's own still run it).
fn bench_scene(model: &Model) -> String {
    BENCH_SCENE
        .lines()
        .map(|line| {
            let Some((key, list)) = line.split_once(": [") else {
                return line.to_owned();
            };
            if key != "locked" && key != "hold" {
                return line.to_owned();
            }
            let kept: Vec<&str> = list
                .trim_end_matches(']')
                .split(',')
                .map(str::trim)
                .filter(|j| model.joint(j).is_some())
                .collect();
            format!("{key}: [{}]", kept.join(", "))
        })
        .map(|line| line + "\n")
        .collect()
}

/// Runs the benchmark and prints its figures.
pub fn run(model: &Model, backend: BackendChoice, out: &mut impl Write) -> Result<()> {
    let dir = std::env::temp_dir().join(format!("hand-render-bench-{}", std::process::id()));
    let label = Path::new("<bench scene: scenes/demo.yaml>");
    let text = bench_scene(model);
    for (width, height, msaa, shadows, skin, floor) in SETTINGS {
        let mut scene = Scene::parse(label, &text, model)?;
        scene.render.settings.width = width;
        scene.render.settings.height = height;
        scene.render.settings.msaa = msaa;
        scene.render.settings.shadows = shadows;
        scene.render.settings.skin = skin;
        scene.render.settings.floor = floor;
        scene.render.settings.background = Background::Color([0x1e, 0x22, 0x28]);
        let outputs = Outputs {
            scene_path: label,
            frames_dir: Some(&dir),
            telemetry: None,
            backend,
            adapter: None,
            quiet: true,
            pattern: Default::default(),
            frames: None,
            skip_existing: false,
            digests: [sha256_hex(text.as_bytes()), sha256_hex(b"bench model")],
            label: None,
            exports: [None, None],
            plots: None,
            legend: false,
            bars: None,
            resolution_flag: false,
            hand: Side::Left,
        };
        let Outcome::Complete(t) =
            execute(&scene, model, &outputs, None).context("running the benchmark scene")?
        else {
            unreachable!("no stop request is listened for");
        };
        let per = |s: f64| 1000.0 * s / t.frames as f64;
        writeln!(
            out,
            "{width}x{height} msaa {msaa}{}: {:.1} frames/s end to end ({} frames in {:.2} s); per frame: simulate {:.2} ms, draw+readback {:.1} ms, PNG {:.1} ms (overlapped)",
            match (shadows, skin, floor) {
                (true, SkinMode::Off, _) => " shadows",
                (false, SkinMode::Off, _) => "",
                (false, _, _) => " translucent skin",
                (true, _, false) => " translucent skin, shadows",
                (true, _, true) => " translucent skin, shadows, floor",
            },
            t.frames as f64 / t.total,
            t.frames,
            t.total,
            per(t.simulate),
            per(t.draw),
            per(t.encode),
        )?;
    }
    std::fs::remove_dir_all(&dir).ok();
    if let Some(mb) = peak_memory_mb() {
        writeln!(out, "peak memory: {mb:.0} MB")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bench_scene_runs_on_either_hand() {
        let hand25 = hand_model::hand25_model().unwrap();
        assert_eq!(bench_scene(&hand25), BENCH_SCENE);
        let thesis = hand_model::thesis_model().unwrap();
        let text = bench_scene(&thesis);
        assert!(
            text.contains("locked: []") && text.contains("hold: [wrist.flexion, wrist.abduction]"),
            "{text}"
        );
        Scene::parse(Path::new("bench.yaml"), &text, &thesis).unwrap();
    }
}
