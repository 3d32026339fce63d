//! Batches: several scenes, or a directory of them, each rendered into its own directory;
//! one failing scene does not stop the others.

use std::path::Path;

use crate::util;
use crate::util::{Scratch, hand_render};

const SCENE: &str = "duration: 0.25\nfps: 12\nresolution: [64, 36]\nmsaa: 1\n";

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn pngs(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |d| {
        d.filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count()
    })
}

#[test]
fn each_scene_renders_into_its_own_directory_and_a_failure_stops_no_other() {
    let dir = Scratch::new("batch-mixed");
    let a = dir.file("a.yaml", SCENE);
    let library = dir.path("library");
    std::fs::create_dir_all(&library).unwrap();
    std::fs::write(library.join("b.yaml"), SCENE.replace("0.25", "0.5")).unwrap();
    std::fs::write(library.join("broken.yaml"), "duration: -1\n").unwrap();
    std::fs::write(library.join("notes.txt"), "not a scene").unwrap();
    let out = dir.path("out");
    let run = hand_render(&[
        &a,
        &library,
        Path::new("-o"),
        &out,
        Path::new("-j"),
        Path::new("2"),
    ]);
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert_eq!(pngs(&out.join("a")), 4, "{err}");
    assert_eq!(pngs(&out.join("b")), 7, "{err}");
    assert!(out.join("b/manifest.json").is_file());
    assert!(!out.join("broken").join("frame_0000.png").exists());
    assert!(!out.join("notes").exists());
    assert!(err.contains("  done     a: 4 frames"), "{err}");
    assert!(err.contains("  done     b: 7 frames"), "{err}");
    let failed = err
        .lines()
        .find(|l| l.contains("failed   broken"))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        failed.contains("broken.yaml") && failed.contains("duration"),
        "{failed}"
    );
    // Progress lines name their scene.
    assert!(err.contains("[b] adapter: "), "{err}");
    assert!(err.contains("batch: 3/3 scenes finished"), "{err}");
}

#[test]
fn a_batch_of_good_scenes_succeeds() {
    let dir = Scratch::new("batch-ok");
    let a = dir.file("a.yaml", SCENE);
    let b = dir.file("b.yaml", SCENE);
    let out = dir.path("out");
    let run = hand_render(&[&a, &b, Path::new("-o"), &out, Path::new("-q")]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(pngs(&out.join("a")) + pngs(&out.join("b")), 8);
}

#[test]
fn two_scenes_with_one_name_are_an_error_before_any_work() {
    let dir = Scratch::new("batch-dup");
    let a = dir.file("a.yaml", SCENE);
    let other = dir.path("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("a.yaml"), SCENE).unwrap();
    let out = dir.path("out");
    let run = hand_render(&[&a, &other.join("a.yaml"), Path::new("-o"), &out]);
    assert_eq!(run.status.code(), Some(2));
    let err = stderr(&run);
    assert!(err.contains("two scenes are named `a`"), "{err}");
    assert!(!out.exists());
    let run = hand_render(&[
        &a,
        Path::new("-o"),
        &out,
        Path::new("--jobs"),
        Path::new("0"),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let empty = dir.path("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let run = hand_render(&[&empty, Path::new("-o"), &out]);
    assert!(
        stderr(&run).contains("holds no *.yaml scene"),
        "{}",
        stderr(&run)
    );
}

#[test]
fn a_batch_refuses_options_that_name_one_file() {
    let dir = Scratch::new("batch-one-file");
    let a = dir.file("a.yaml", SCENE);
    let b = dir.file("b.yaml", SCENE);
    let out = dir.path("out");
    for flag in ["--gltf", "--bvh", "--telemetry"] {
        let file = dir.path("clip.out");
        let run = hand_render(&[&a, &b, Path::new("-o"), &out, Path::new(flag), &file]);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{flag}: {err}");
        assert!(
            err.contains(&format!(
                "{flag} names one file, and a batch has several scenes"
            )),
            "{flag}: {err}"
        );
        assert!(!out.exists() && !file.exists(), "{flag}: {err}");
    }
}

/// Every scene in `scenes/` says what it shows and renders (here at 64x36, as one batch), so
/// none can rot; the library covers the thesis's figures and the gestures people ask for.
#[test]
fn every_shipped_scene_renders() {
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for name in [
        "rest",
        "thumb-flex-extend",
        "index-flex-extend",
        "middle-flex-extend",
        "ring-flex-extend",
        "little-flex-extend",
        "wrist-flex-extend",
        "wrist-abduct-adduct",
        "fist-poses",
        "point",
        "count",
        "wave",
        "finger-drum",
        "grip-release",
    ] {
        let text = std::fs::read_to_string(scenes.join(format!("{name}.yaml"))).unwrap();
        assert!(
            text.starts_with("# "),
            "{name}.yaml does not open with what it shows"
        );
    }
    let dir = Scratch::new("batch-library");
    let out = dir.path("out");
    let run = hand_render(&[
        &scenes,
        Path::new("-o"),
        &out,
        Path::new("--resolution"),
        Path::new("64x36"),
        Path::new("-q"),
    ]);
    let err = stderr(&run);
    assert!(run.status.success(), "{err}");
    assert!(!err.contains("warning"), "{err}");
    let mut count = 0;
    for entry in std::fs::read_dir(&scenes).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let manifest: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(&name).join("manifest.json")).unwrap(),
        )
        .unwrap();
        let frames = manifest["clip_frames"].as_u64().unwrap() as usize;
        assert_eq!(pngs(&out.join(&name)), frames, "{name}");
        assert_eq!(
            manifest["resolution"],
            serde_json::json!([64, 36]),
            "{name}"
        );
        count += 1;
    }
    util::check_every_shipped_scene_was_run(count);
}
