//! Whatever the binary is fed, it answers with a clear error, keeps every frame it wrote and
//! never destroys a file: faults, limits, output nodes, signals and debris.

mod file_safety;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::{Scratch, hand_render};

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The built-in thesis hand with `edit` applied to its YAML text (as `model --yaml --model
/// thesis` dumps it), written into `dir`.
fn edited_model(dir: &Scratch, edit: impl Fn(String) -> String) -> PathBuf {
    let out = hand_render(&[
        Path::new("model"),
        Path::new("--yaml"),
        Path::new("--model"),
        Path::new("thesis"),
    ]);
    assert!(out.status.success());
    let text = edit(String::from_utf8(out.stdout).unwrap());
    dir.file("model.yaml", &text)
}

/// Renders `scene` with `model` into `dir/frames`, which must fail (exit 2) before any
/// frame directory is made; returns stderr.
fn rejected_with_model(dir: &Scratch, model: &Path, scene: &str) -> String {
    let scene = dir.file("scene.yaml", scene);
    let frames = dir.path("frames");
    let out = hand_render(&[
        &scene,
        Path::new("--model"),
        model,
        Path::new("-o"),
        &frames,
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!frames.exists(), "nothing is written: {err}");
    err
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

#[test]
fn an_unstable_simulation_stops_after_the_last_good_frame() {
    let dir = Scratch::new("unstable");
    // A contractile stiffness 1e26 times the default flings the index finger apart.
    let model = edited_model(&dir, |t| {
        t.replacen(
            "  - id: mla011d\n",
            "  - id: mla011d\n    hill: {k_max: 1.0e30}\n",
            1,
        )
    });
    let scene = dir.file(
        "scene.yaml",
        "duration: 1\nfps: 12\nresolution: [64, 36]\nmsaa: 1\nactivations:\n  mla011d: [[0, 0], [0.5, 1]]\n",
    );
    let frames = dir.path("frames");
    let csv = dir.path("t.csv");
    let out = hand_render(&[
        &scene,
        Path::new("--model"),
        &model,
        Path::new("-o"),
        &frames,
        Path::new("--telemetry"),
        &csv,
        Path::new("-q"),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    // "... went unstable in frame N (t = ...": everything before N is kept, nothing after.
    let frame: usize = err
        .split("went unstable in frame ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no frame named: {err}"));
    assert!(frame >= 1, "{err}");
    let last_good = format!("frame_{:04}.png", frame - 1);
    assert!(
        err.contains("the last good frame written is")
            && err.contains(&last_good)
            && err.contains(&format!("telemetry ends at frame {}", frame - 1)),
        "{err}"
    );
    assert!(
        err.contains("joint `") || err.contains("muscle `mla011d`") || err.contains("body `"),
        "{err}"
    );
    let mut expected: Vec<String> = (0..frame).map(|i| format!("frame_{i:04}.png")).collect();
    expected.push("manifest.json".into());
    assert_eq!(files_in(&frames), expected);
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        rows.lines().count(),
        frame + 1,
        "header and the good frames only"
    );
    assert!(!rows.contains("NaN") && !rows.contains("inf"));
}

#[test]
fn unsimulatable_inputs_are_rejected_before_any_work() {
    let dir = Scratch::new("bounds");
    let frames = dir.path("frames");
    let cases = [
        ("gravity: [0, 0, -1e9]\n", "100 g"),
        ("gravity: [3e38, -3e38, -3e38]\n", "100 g"),
        (
            "duration: 3600\nfps: 1000\n",
            "asks for 3600001 frames; at most 1000000",
        ),
        ("duration: 1e12\n", "(0, 3600]"),
        ("duration: 1e300\n", "is not a duration"),
    ];
    for (text, expected) in cases {
        let text = if text.starts_with("duration") {
            text.to_string()
        } else {
            format!("duration: 1\n{text}")
        };
        let scene = dir.file("scene.yaml", &text);
        let out = hand_render(&[&scene, Path::new("-o"), &frames]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert!(
            err.contains("scene.yaml:") && err.contains(expected),
            "{text}: {err}"
        );
        assert!(!frames.exists(), "{text}: nothing is written");
    }
    let model = edited_model(&dir, |t| {
        t.replacen(
            "at: [953.43, -1598.59, 89.20]",
            "at: [1e30, -1598.59, 89.20]",
            1,
        )
    });
    let err = rejected_with_model(&dir, &model, "duration: 1\n");
    assert!(
        err.contains("model.yaml:") && err.contains("within ±10000 mm"),
        "{err}"
    );
}

#[test]
fn a_frame_too_large_for_the_adapter_names_the_largest_that_fits() {
    let dir = Scratch::new("huge-frame");
    let scene = dir.file(
        "scene.yaml",
        "duration: 0.1\nresolution: [40000, 40000]\nmsaa: 1\n",
    );
    let frames = dir.path("frames");
    let out = hand_render(&[&scene, Path::new("-o"), &frames, Path::new("-q")]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("scene.yaml:2:")
            && err.contains("the largest frame of this shape that fits is"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!frames.exists());
}

#[test]
fn output_paths_that_cannot_be_written_are_rejected_before_any_work() {
    let dir = Scratch::new("destinations");
    let scene = dir.file(
        "scene.yaml",
        "duration: 0.25\nfps: 8\nresolution: [64, 36]\n",
    );
    let a_file = dir.file("a_file", "kept");
    let frames = dir.path("frames");
    let missing = dir.path("missing/clip.glb");
    let under_a_file = a_file.join("clip.bvh");
    let cases: [(&[&Path], &str); 4] = [
        (
            &[Path::new("--gltf"), &missing],
            "missing is not a directory; create it first",
        ),
        (
            &[Path::new("--bvh"), &under_a_file],
            "a_file is not a directory",
        ),
        (
            &[Path::new("--telemetry"), &dir.0],
            "that is a directory; give a file name",
        ),
        (&[], "that is a file; frames go into a directory"),
    ];
    for (flags, expected) in cases {
        let out_dir = if flags.is_empty() { &a_file } else { &frames };
        let mut args = vec![scene.as_path(), Path::new("-o"), out_dir];
        args.extend_from_slice(flags);
        let out = hand_render(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{flags:?}: {err}");
        assert!(err.contains(expected), "{flags:?}: {err}");
        // Refused up front: no frame drawn, no adapter even opened.
        assert!(!frames.exists(), "{flags:?}: {err}");
        assert!(!err.contains("adapter:"), "{flags:?}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&a_file).unwrap(), "kept");
}

/// Simulates `scene` with its telemetry written to `target`.
fn telemetry_to(scene: &Path, target: &Path) -> std::process::Output {
    hand_render(&[
        scene,
        Path::new("--no-render"),
        Path::new("--telemetry"),
        target,
    ])
}

/// What kind of node `path` is, without following a symlink.
fn node(path: &Path) -> std::fs::FileType {
    std::fs::symlink_metadata(path).unwrap().file_type()
}

#[test]
fn telemetry_into_nodes_that_are_not_regular_files() {
    let dir = Scratch::new("nodes");
    let scene = dir.file("scene.yaml", "duration: 0.25\nfps: 8\n");
    // A FIFO: read by a second process; it stays a FIFO.
    let fifo = dir.path("pipe");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = Command::new("cat")
        .arg(&fifo)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let out = telemetry_to(&scene, &fifo);
    assert!(out.status.success(), "{}", stderr(&out));
    let read = reader.wait_with_output().unwrap();
    assert_eq!(String::from_utf8_lossy(&read.stdout).lines().count(), 4);
    assert!(node(&fifo).is_fifo());
    assert!(!dir.path("pipe.partial").exists());
    // A symlink: the file it names is replaced, the link stays.
    let target = dir.file("real.csv", "old\n");
    let link = dir.path("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    let out = telemetry_to(&scene, &link);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(node(&link).is_symlink());
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with("frame,t,")
    );
    // /dev/null stays the null device.
    let out = telemetry_to(&scene, Path::new("/dev/null"));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(node(Path::new("/dev/null")).is_char_device());
    // A full disk: the error names the file.
    if Path::new("/dev/full").exists() {
        let out = telemetry_to(&scene, Path::new("/dev/full"));
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("/dev/full") && err.contains("No space left"),
            "{err}"
        );
        assert!(node(Path::new("/dev/full")).is_char_device());
    }
}

use std::os::unix::fs::FileTypeExt;

/// Starts a long render and signals it once `frames` holds a frame.
fn signalled(signal: &str, name: &str) -> (Scratch, std::process::Output) {
    let dir = Scratch::new(name);
    let scene = dir.file(
        "scene.yaml",
        "duration: 60\nfps: 24\nresolution: [320, 180]\nmsaa: 1\nactivations:\n  index.flexors: [[0, 0], [1, 1]]\n",
    );
    let frames = dir.path("frames");
    let csv = dir.file("t.csv", "previous telemetry\n");
    let child = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args([
            scene.as_os_str(),
            "-o".as_ref(),
            frames.as_os_str(),
            "--telemetry".as_ref(),
            csv.as_os_str(),
        ])
        .env("NODEVICE_SELECT", "1")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !frames.join("frame_0003.png").exists() {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no frames appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args([signal, &pid])
            .status()
            .unwrap()
            .success()
    );
    let out = child.wait_with_output().unwrap();
    (dir, out)
}

fn check_stopped(dir: &Scratch, out: &std::process::Output, code: i32, name: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(
        err.contains(&format!("stopped by {name} after ")) && err.contains("of 1441 frames"),
        "{err}"
    );
    let mut frames = files_in(&dir.path("frames"));
    assert_eq!(frames.pop().as_deref(), Some("manifest.json"), "{frames:?}");
    assert!(frames.len() >= 4, "{frames:?}");
    assert!(
        frames.iter().all(|f| f.ends_with(".png")),
        "no debris: {frames:?}"
    );
    // Every frame left is complete.
    for f in &frames {
        image::open(dir.path("frames").join(f)).unwrap();
    }
    assert!(!dir.path("t.csv.partial").exists());
    assert_eq!(
        std::fs::read_to_string(dir.path("t.csv")).unwrap(),
        "previous telemetry\n"
    );
}

#[test]
fn sigterm_stops_cleanly_and_keeps_every_frame() {
    let (dir, out) = signalled("-TERM", "sigterm");
    check_stopped(&dir, &out, 143, "SIGTERM");
}

#[test]
fn sigint_stops_cleanly_and_keeps_every_frame() {
    let (dir, out) = signalled("-INT", "sigint");
    check_stopped(&dir, &out, 130, "SIGINT");
}

#[test]
fn debris_of_a_killed_run_is_cleared_by_the_next() {
    let dir = Scratch::new("debris");
    let frames = dir.path("frames");
    std::fs::create_dir_all(&frames).unwrap();
    std::fs::write(frames.join("frame_0007.png.partial"), b"half").unwrap();
    std::fs::write(frames.join("frame_0000.png.partial"), b"").unwrap();
    std::fs::write(frames.join("notes.txt.partial"), b"not ours").unwrap();
    let scene = dir.file(
        "scene.yaml",
        "duration: 0.1\nfps: 10\nresolution: [64, 36]\nmsaa: 1\n",
    );
    let out = hand_render(&[&scene, Path::new("-o"), &frames, Path::new("-q")]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        files_in(&frames),
        vec![
            "frame_0000.png",
            "frame_0001.png",
            "manifest.json",
            "notes.txt.partial"
        ]
    );
}

#[test]
fn vulkan_runs_print_no_mesa_runtime_dir_warning() {
    let dir = Scratch::new("xdg");
    let scene = dir.file(
        "scene.yaml",
        "duration: 0.1\nfps: 10\nresolution: [64, 36]\nmsaa: 1\n",
    );
    let out = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args([
            scene.as_os_str(),
            "-o".as_ref(),
            dir.path("f").as_os_str(),
            "-q".as_ref(),
        ])
        .env_remove("XDG_RUNTIME_DIR")
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap();
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains("XDG_RUNTIME_DIR"), "{err}");
}

/// `tests/data/flex-24fps-reference.csv` is the telemetry of `flex-24fps.yaml` as the
/// simulator gave it before its step was fixed at 1/144 s (6 substeps per frame then, at any
/// frame rate): at 24 fps the joint angles must not have moved. The passive model has since
/// changed (wider extension ranges, a softer spring in extension), so the scene runs with a
/// model file that gives back the ranges and the one-sided stiffnesses of then.
#[test]
fn the_24_fps_motion_is_unchanged_by_the_fixed_step() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let dir = Scratch::new("reference-24");
    let model = edited_model(&dir, |t| {
        t.replace("range: [-45, 90]}", "range: [-30, 90], stiffness: 2500}")
            .replace("range: [-20, 100]}", "range: [0, 100], stiffness: 1500}")
            .replace("range: [-25, 90]}", "range: [-10, 90], stiffness: 500}")
            .replace("range: [-25, 50]}", "range: [-10, 50], stiffness: 1200}")
    });
    let csv = dir.path("t.csv");
    let out = hand_render(&[
        &data.join("flex-24fps.yaml"),
        Path::new("--model"),
        &model,
        Path::new("--no-render"),
        Path::new("--telemetry"),
        &csv,
        Path::new("-q"),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let table = |text: &str| -> (Vec<String>, Vec<Vec<f64>>) {
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        (header, rows)
    };
    let (header, now) = table(&std::fs::read_to_string(&csv).unwrap());
    let (old_header, before) =
        table(&std::fs::read_to_string(data.join("flex-24fps-reference.csv")).unwrap());
    assert_eq!(header, old_header);
    assert_eq!(now.len(), before.len());
    let mut worst = 0.0f64;
    for (a, b) in now.iter().zip(&before) {
        for (i, name) in header.iter().enumerate() {
            if name.starts_with("q.") {
                worst = worst.max((a[i] - b[i]).abs());
            }
        }
    }
    assert!(worst < 0.5, "joint angles moved by {worst} degrees");
}

/// A model without a joint the cameras are placed by fails before the adapter is opened or
/// any output is made.
#[test]
fn a_model_missing_a_framing_joint_fails_before_rendering() {
    let dir = Scratch::new("no-frame-joint");
    let model = edited_model(&dir, |t| {
        t.replacen(
            "{name: middle.mcp,",
            "{name: middle.knuckle, stiffness: 2500,",
            1,
        )
    });
    let err = rejected_with_model(&dir, &model, "duration: 0.1\n");
    assert!(
        err.contains("model.yaml") && err.contains("no joint `middle.mcp`"),
        "{err}"
    );
    assert!(!err.contains("adapter:"), "the adapter was opened: {err}");
}
