//! Render-farm workflow end to end: frame lists, file patterns, resuming with
//! `--skip-existing`, and the manifest that keeps one clip's frames together.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::{Scratch, hand_render, hand_render_ok};

/// A 1 s clip at 12 fps (13 frames), small enough to render quickly.
const SCENE: &str = "duration: 1.0\nfps: 12\nresolution: [96, 54]\nmsaa: 4\ncamera: radial\n\
                     activations:\n  index.flexors: [[0.0, 0.0], [0.5, 1.0]]\n";

fn args<'a>(list: &'a [&'a str]) -> Vec<&'a Path> {
    list.iter().map(Path::new).collect()
}

/// The PNG file names in `dir`, sorted, with their bytes.
fn pngs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn render(scene: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut a: Vec<PathBuf> = vec![scene.into(), "-o".into(), out.into(), "-q".into()];
    a.extend(extra.iter().map(PathBuf::from));
    let refs: Vec<&Path> = a.iter().map(PathBuf::as_path).collect();
    hand_render(&refs)
}

#[test]
fn chunks_equal_the_same_frames_of_a_full_render() {
    let dir = Scratch::new("farm-chunks");
    let scene = dir.file("clip.yaml", SCENE);
    let (full, chunked) = (dir.path("full"), dir.path("chunked"));
    assert!(render(&scene, &full, &[]).status.success());
    for list in ["0-3", "4-8,12", "9-11x2", "10"] {
        let out = render(&scene, &chunked, &["--frames", list]);
        assert!(out.status.success(), "{list}: {}", stderr(&out));
    }
    let full_frames = pngs(&full);
    assert_eq!(full_frames.len(), 13);
    assert_eq!(pngs(&chunked), full_frames, "byte for byte");
    // The merged manifest lists every frame with the same hashes as the full render's.
    let (a, b) = (manifest(&full), manifest(&chunked));
    assert_eq!(a["frames"], b["frames"]);
    assert_eq!(a["frames"].as_object().unwrap().len(), 13);
    assert_eq!(b["frame_list"], "10");
    for key in [
        "program",
        "scene_sha256",
        "model_sha256",
        "adapter",
        "backend",
        "resolution",
    ] {
        assert!(!a[key].is_null(), "{key}");
        assert_eq!(a[key], b[key], "{key}");
    }
    // Every listed hash is the file's.
    for (name, bytes) in &full_frames {
        let entry = a["frames"]
            .as_object()
            .unwrap()
            .values()
            .find(|e| e["file"] == name.as_str())
            .unwrap();
        let hex: String = sha2_hex(bytes);
        assert_eq!(entry["sha256"], hex.as_str(), "{name}");
    }
}

/// SHA-256 by the `sha256sum` tool, so the test does not reuse the code it checks.
fn sha2_hex(bytes: &[u8]) -> String {
    let mut child = Command::new("sha256sum")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(child.stdin.as_mut().unwrap(), bytes).unwrap();
    let out = child.wait_with_output().unwrap();
    String::from_utf8(out.stdout).unwrap()[..64].to_owned()
}

#[test]
fn patterns_name_the_frames() {
    let dir = Scratch::new("farm-pattern");
    let scene = dir.file("clip.yaml", SCENE);
    for (pattern, first) in [
        ("shot_####.png", "shot_0002.png"),
        ("take-%05d.png", "take-00002.png"),
    ] {
        let out_dir = dir.path(pattern);
        let out = render(&scene, &out_dir, &["--pattern", pattern, "--frames", "2-3"]);
        assert!(out.status.success(), "{}", stderr(&out));
        let names: Vec<String> = pngs(&out_dir).into_iter().map(|(n, _)| n).collect();
        assert_eq!(names[0], first);
        assert_eq!(names.len(), 2);
    }
    let out = render(&scene, &dir.path("bad"), &["--pattern", "shot.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("has no frame number"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.path("bad").exists());
}

#[test]
fn a_bad_frame_list_is_an_error_before_any_work() {
    let dir = Scratch::new("farm-badlist");
    let scene = dir.file("clip.yaml", SCENE);
    for (list, says) in [
        ("5-2", "runs backwards"),
        ("0-13", "the clip's frames are 0-12"),
        ("abc", "not a frame number"),
    ] {
        let out = render(&scene, &dir.path("out"), &["--frames", list]);
        assert_eq!(out.status.code(), Some(2), "{list}");
        let err = stderr(&out);
        assert!(
            err.contains(says) && err.contains("clip.yaml"),
            "{list}: {err}"
        );
        assert!(!dir.path("out").exists(), "{list}");
    }
}

#[test]
fn skip_existing_resumes_a_killed_render_to_the_same_frames() {
    let dir = Scratch::new("farm-resume");
    // Long enough to be killed part-way.
    let long = SCENE.replace("duration: 1.0", "duration: 8.0");
    let scene = dir.file("clip.yaml", &long);
    let (whole, resumed) = (dir.path("whole"), dir.path("resumed"));
    assert!(render(&scene, &whole, &[]).status.success());
    let mut child = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args([
            scene.as_os_str(),
            "-o".as_ref(),
            resumed.as_os_str(),
            "-q".as_ref(),
        ])
        .env("NODEVICE_SELECT", "1")
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !resumed.join("frame_0010.png").exists() {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no frames appeared"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL: no chance to finish or update the manifest
    child.wait().unwrap();
    let before = pngs(&resumed);
    assert!(
        before.len() >= 11 && before.len() < 97,
        "{} frames",
        before.len()
    );
    let log = resume(&scene, &resumed, &whole);
    assert!(log.contains("already on disk were left"), "{log}");
}

/// Resumes the render of `scene` into `dir` with `--skip-existing`, checks that it ends as the
/// uninterrupted render in `whole` (frames byte for byte, manifest), and returns its log.
fn resume(scene: &Path, dir: &Path, whole: &Path) -> String {
    let out = hand_render_ok(&args(&[
        scene.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
        "--skip-existing",
    ]));
    assert_eq!(pngs(dir), pngs(whole), "byte for byte");
    assert_eq!(manifest(dir)["frames"], manifest(whole)["frames"]);
    stderr(&out)
}

#[test]
fn skip_existing_draws_damaged_frames_again() {
    let dir = Scratch::new("farm-damaged");
    let scene = dir.file("clip.yaml", SCENE);
    let (whole, damaged) = (dir.path("whole"), dir.path("damaged"));
    assert!(render(&scene, &whole, &[]).status.success());
    assert!(render(&scene, &damaged, &[]).status.success());
    // Cut short and overwritten frames the manifest lists; a cut frame it does not list (as
    // a killed run leaves one written after the manifest's last update); a frame it does not
    // list that is whole.
    let frame = |k: usize| damaged.join(format!("frame_{k:04}.png"));
    let bytes = std::fs::read(frame(3)).unwrap();
    std::fs::write(frame(3), &bytes[..bytes.len() / 2]).unwrap();
    std::fs::write(frame(5), b"not a png").unwrap();
    let bytes = std::fs::read(frame(7)).unwrap();
    std::fs::write(frame(7), &bytes[..bytes.len() - 12]).unwrap();
    let mut m = manifest(&damaged);
    let frames = m["frames"].as_object_mut().unwrap();
    frames.remove("7");
    frames.remove("9");
    std::fs::write(
        damaged.join("manifest.json"),
        serde_json::to_string_pretty(&m).unwrap(),
    )
    .unwrap();
    let log = resume(&scene, &damaged, &whole);
    assert!(log.contains("10 frames already on disk were left"), "{log}");
    assert!(
        log.contains("3 frames on disk did not match manifest.json"),
        "{log}"
    );
}

#[test]
fn frames_of_another_clip_are_not_mixed_in() {
    let dir = Scratch::new("farm-mix");
    let scene = dir.file("clip.yaml", SCENE);
    let other = dir.file("other.yaml", &SCENE.replace("[0.5, 1.0]", "[0.5, 0.5]"));
    let out_dir = dir.path("out");
    assert!(
        render(&scene, &out_dir, &["--frames", "0-3"])
            .status
            .success()
    );
    let before = pngs(&out_dir);
    for extra in [&["--frames", "4-6"][..], &["--skip-existing"][..]] {
        let out = render(&other, &out_dir, extra);
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        let err = stderr(&out);
        assert!(
            err.contains("holds frames of another clip") && err.contains("scene file"),
            "{err}"
        );
        assert!(!err.contains("adapter ("), "{err}");
        assert_eq!(pngs(&out_dir), before, "nothing touched");
    }
    // Frames without a manifest cannot be vouched for.
    std::fs::remove_file(out_dir.join("manifest.json")).unwrap();
    let out = render(&scene, &out_dir, &["--skip-existing"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("no manifest.json"),
        "{}",
        stderr(&out)
    );
    // A full render replaces the clip.
    assert!(render(&other, &out_dir, &[]).status.success());
    assert_eq!(pngs(&out_dir).len(), 13);
}

#[test]
fn a_damaged_manifest_stops_a_partial_render_but_not_a_full_one() {
    let dir = Scratch::new("farm-damaged");
    let scene = dir.file("clip.yaml", SCENE);
    let out_dir = dir.path("out");
    assert!(
        render(&scene, &out_dir, &["--frames", "0-1"])
            .status
            .success()
    );
    std::fs::write(out_dir.join("manifest.json"), "{ not json").unwrap();
    let out = render(&scene, &out_dir, &["--frames", "2-3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("is not a hand-render manifest"),
        "{}",
        stderr(&out)
    );
    assert!(render(&scene, &out_dir, &[]).status.success());
    assert_eq!(manifest(&out_dir)["frames"].as_object().unwrap().len(), 13);
}
