//! Issue 20: no output replaces what the user did not name as one (inputs, logs, references,
//! the folder above a batch), no input stalls the program, and no value is accepted that
//! should not be.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::{edited_model, stderr};
use crate::util::{Scratch, hand_render};

/// A short clip, small enough to draw in a moment.
const SHORT: &str = "duration: 0.25\nfps: 8\nresolution: [64, 36]\nmsaa: 1\n";

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// Runs `hand-render` with `args`, killing it (and failing) if it has not ended within
/// `limit`: a stall is the defect under test.
fn within(limit: Duration, args: &[&Path]) -> std::process::Output {
    let child = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args(args)
        .env("NODEVICE_SELECT", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_within(child, limit)
}

fn wait_within(mut child: Child, limit: Duration) -> std::process::Output {
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!("still running after {limit:?}: {}", stderr(&out));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Fails unless `out` is exit 2 with an error containing every one of `says`.
fn refused(out: &std::process::Output, says: &[&str]) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for s in says {
        assert!(err.contains(s), "expected {s:?} in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn a_batch_refuses_scene_names_that_are_not_plain_directory_names() {
    let dir = Scratch::new("dot-names");
    let out_dir = dir.path("out");
    std::fs::create_dir_all(out_dir.join("kept")).unwrap();
    std::fs::write(out_dir.join("manifest.json"), "the folder's own").unwrap();
    for name in ["..yaml", "...yaml"] {
        let scenes = dir.path(&format!("scenes-{}", name.len()));
        std::fs::create_dir_all(&scenes).unwrap();
        std::fs::write(scenes.join(name), SHORT).unwrap();
        std::fs::write(scenes.join("ok.yaml"), SHORT).unwrap();
        let out = hand_render(&[&scenes, Path::new("-o"), &out_dir, Path::new("-q")]);
        refused(&out, &[name, "not a plain directory name"]);
        assert_eq!(
            std::fs::read_to_string(out_dir.join("manifest.json")).unwrap(),
            "the folder's own"
        );
        assert!(!out_dir.join("ok").exists(), "refused before any work");
    }
    assert!(!dir.path("manifest.json").exists());
}

#[test]
fn a_batch_directory_says_which_yaml_entries_it_skips() {
    let dir = Scratch::new("skipped-entries");
    let scenes = dir.path("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::write(scenes.join("ok.yaml"), SHORT).unwrap();
    std::os::unix::fs::symlink("nowhere.yaml", scenes.join("dangling.yaml")).unwrap();
    std::os::unix::fs::symlink("loop.yaml", scenes.join("loop.yaml")).unwrap();
    mkfifo(&scenes.join("fifo.yaml"));
    let out = within(
        Duration::from_secs(60),
        &[&scenes, Path::new("--no-render"), Path::new("-q")],
    );
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    for (name, why) in [
        ("dangling.yaml", "a symlink to nothing"),
        ("loop.yaml", "a loop of symlinks"),
        ("fifo.yaml", "not a regular file"),
    ] {
        assert!(
            err.lines()
                .any(|l| l.contains("skipping") && l.contains(name) && l.contains(why)),
            "{name}: {err}"
        );
    }
}

/// Runs `script` in `sh` in `dir` with `$HR` the binary and `$SCENE` a short scene; returns
/// its output.
fn shell(dir: &Scratch, script: &str) -> std::process::Output {
    let scene = dir.file("scene.yaml", SHORT);
    let child = Command::new("sh")
        .args(["-c", script])
        .current_dir(&dir.0)
        .env("HR", env!("CARGO_BIN_EXE_hand-render"))
        .env("SCENE", &scene)
        .env("NODEVICE_SELECT", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_within(child, Duration::from_secs(60))
}

#[test]
fn telemetry_to_a_standard_stream_appends_to_what_the_shell_opened() {
    let dir = Scratch::new("streams");
    let csv_lines = 4; // the header and frames 0, 1, 2
    for (flag_target, redirect) in [
        ("/dev/stdout", ">> run.log"),
        ("/dev/stderr", "2>> run.log"),
        ("-", ">> run.log"),
        ("/dev/fd/1", ">> run.log"),
        ("/proc/self/fd/1", ">> run.log"),
    ] {
        std::fs::write(dir.path("run.log"), "an earlier line\n").unwrap();
        let out = shell(
            &dir,
            &format!("\"$HR\" \"$SCENE\" --no-render -q --telemetry {flag_target} {redirect}"),
        );
        assert!(out.status.success(), "{flag_target}: {}", stderr(&out));
        let log = std::fs::read_to_string(dir.path("run.log")).unwrap();
        let lines: Vec<&str> = log.lines().collect();
        assert_eq!(lines[0], "an earlier line", "{flag_target}: {log}");
        assert!(lines[1].starts_with("frame,t,"), "{flag_target}: {log}");
        assert_eq!(lines.len(), 1 + csv_lines, "{flag_target}: {log}");
        assert!(!dir.path("run.log.partial").exists());
    }
    // A pipe, and a process substitution's descriptor, get the bytes.
    let out = shell(
        &dir,
        "\"$HR\" \"$SCENE\" --no-render -q --telemetry /dev/stdout | head -1",
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("frame,t,"));
    let out = shell(
        &dir,
        "\"$HR\" \"$SCENE\" --no-render -q --telemetry - | wc -l",
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        csv_lines.to_string()
    );
    // Two outputs on one stream would interleave: refused.
    let out = shell(
        &dir,
        "\"$HR\" \"$SCENE\" --no-render -q --telemetry - --bvh /dev/stdout",
    );
    refused(
        &out,
        &["--telemetry -", "--bvh /dev/stdout", "name one file"],
    );
}

#[test]
fn an_output_naming_an_input_is_refused_and_the_input_kept() {
    let dir = Scratch::new("outputs-on-inputs");
    let scene = dir.file("scene.yaml", SHORT);
    // A model whose first bone mesh is a file beside it.
    let mesh = dir.path("bone.obj");
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/bones/lsul003.obj");
    std::fs::copy(&shipped, &mesh).unwrap();
    let model = edited_model(&dir, |t| t.replacen("../bones/lsul003.obj", "bone.obj", 1));
    let csv = dir.file("track.csv", "t,q.index.mcp\n0,0\n0.25,10\n");
    let tracked = dir.file(
        "tracked.yaml",
        "duration: 0.25\nfps: 8\nposes_from: track.csv\n",
    );
    let frames = dir.path("frames");
    std::os::unix::fs::symlink("scene.yaml", dir.path("scene-link.yaml")).unwrap();
    let cases: Vec<(&Path, &str, PathBuf, &str)> = vec![
        (&scene, "--telemetry", scene.clone(), "the scene file"),
        (
            &scene,
            "--telemetry",
            dir.path("scene-link.yaml"),
            "the scene file",
        ),
        (&scene, "--gltf", dir.path("./model.yaml"), "the model file"),
        (&scene, "--bvh", mesh.clone(), "the mesh of bone `lsul003`"),
        (&tracked, "--telemetry", csv.clone(), "`poses_from` track"),
    ];
    for (scene_file, flag, target, what) in &cases {
        let before: Vec<Vec<u8>> = [&scene, &model, &mesh, &csv]
            .iter()
            .map(|p| std::fs::read(p).unwrap())
            .collect();
        let out = hand_render(&[
            scene_file,
            Path::new("--model"),
            &model,
            Path::new("-o"),
            &frames,
            Path::new(flag),
            target,
        ]);
        refused(&out, &[flag, what, "which this run reads"]);
        let after: Vec<Vec<u8>> = [&scene, &model, &mesh, &csv]
            .iter()
            .map(|p| std::fs::read(p).unwrap())
            .collect();
        assert!(
            before == after,
            "{flag} {}: an input changed",
            target.display()
        );
        assert!(!frames.exists(), "refused before any work");
    }
}

#[test]
fn outputs_on_one_another_or_on_the_renders_own_files_are_refused() {
    let dir = Scratch::new("outputs-collide");
    let scene = dir.file("scene.yaml", SHORT);
    let frames = dir.path("frames");
    std::fs::create_dir_all(&frames).unwrap();
    std::fs::write(frames.join("manifest.json"), "{}").unwrap();
    let out = hand_render(&[
        &scene,
        Path::new("-o"),
        &frames,
        Path::new("--telemetry"),
        &frames.join("manifest.json"),
    ]);
    refused(&out, &["--telemetry", "the render writes that file"]);
    assert_eq!(
        std::fs::read_to_string(frames.join("manifest.json")).unwrap(),
        "{}"
    );
    let out = hand_render(&[
        &scene,
        Path::new("-o"),
        &frames,
        Path::new("--gltf"),
        &frames.join("frame_0001.png"),
    ]);
    refused(&out, &["--gltf", "the render writes that file"]);
    let clip = dir.path("clip.out");
    let out = hand_render(&[
        &scene,
        Path::new("--no-render"),
        Path::new("--gltf"),
        &clip,
        Path::new("--bvh"),
        &dir.path("./clip.out"),
    ]);
    refused(&out, &["--gltf", "--bvh", "name one file"]);
    assert!(!clip.exists());
}

#[test]
fn compare_never_writes_its_heat_map_over_an_image_it_compares() {
    let dir = Scratch::new("diff-over-reference");
    let a = dir.path("a.png");
    let b = dir.path("b.png");
    image::RgbaImage::from_pixel(8, 8, image::Rgba([10, 20, 30, 255]))
        .save(&a)
        .unwrap();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([200, 20, 30, 255]))
        .save(&b)
        .unwrap();
    let kept = std::fs::read(&a).unwrap();
    for diff in [a.clone(), dir.path("./b.png")] {
        let out = hand_render(&[Path::new("compare"), &a, &b, Path::new("--diff"), &diff]);
        refused(&out, &["--diff", "which this run reads"]);
    }
    assert_eq!(std::fs::read(&a).unwrap(), kept);
}

#[test]
fn fifos_where_regular_files_belong_are_refused_without_waiting() {
    let dir = Scratch::new("fifos");
    let limit = Duration::from_secs(60);
    let fifo_scene = dir.path("scene-fifo.yaml");
    mkfifo(&fifo_scene);
    let out = within(limit, &[&fifo_scene, Path::new("--no-render")]);
    refused(&out, &["scene-fifo.yaml", "not a regular file"]);
    // A bone mesh.
    let fifo_mesh = dir.path("bone.obj");
    mkfifo(&fifo_mesh);
    let model = edited_model(&dir, |t| t.replacen("../bones/lsul003.obj", "bone.obj", 1));
    let scene = dir.file("scene.yaml", SHORT);
    let out = within(
        limit,
        &[
            &scene,
            Path::new("--model"),
            &model,
            Path::new("--no-render"),
        ],
    );
    refused(&out, &["bone.obj", "not a regular file"]);
    // The manifest of a frames directory, with and without --skip-existing.
    let frames = dir.path("frames");
    std::fs::create_dir_all(&frames).unwrap();
    mkfifo(&frames.join("manifest.json"));
    for extra in [None, Some(Path::new("--skip-existing"))] {
        let mut args = vec![scene.as_path(), Path::new("-o"), &frames, Path::new("-q")];
        args.extend(extra);
        let out = within(limit, &args);
        refused(&out, &["manifest.json", "not a regular file"]);
    }
    // A frame's name, met while resuming.
    std::fs::remove_file(frames.join("manifest.json")).unwrap();
    let ok = within(limit, &[&scene, Path::new("-o"), &frames, Path::new("-q")]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    std::fs::remove_file(frames.join("frame_0001.png")).unwrap();
    mkfifo(&frames.join("frame_0001.png"));
    let out = within(
        limit,
        &[
            &scene,
            Path::new("-o"),
            &frames,
            Path::new("-q"),
            Path::new("--skip-existing"),
        ],
    );
    refused(&out, &["frame_0001.png", "not a regular file"]);
}

#[test]
fn a_stop_signal_ends_a_run_waiting_on_an_output() {
    let dir = Scratch::new("signal-in-wait");
    let scene = dir.file("scene.yaml", SHORT);
    // A FIFO nobody reads: opening it to write waits for ever.
    let fifo = dir.path("telemetry.fifo");
    mkfifo(&fifo);
    let child = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args([
            scene.as_os_str(),
            "--no-render".as_ref(),
            "--telemetry".as_ref(),
            fifo.as_os_str(),
        ])
        .stderr(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(700));
    assert!(
        Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap()
            .success()
    );
    let out = wait_within(child, Duration::from_secs(10));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(143), "{err}");
    assert!(err.contains("stopped by SIGTERM"), "{err}");
}

#[test]
fn inputs_accepted_before_are_refused_with_the_field_and_its_place() {
    let dir = Scratch::new("refused-inputs");
    let csv = dir.file("dup.csv", "t,q.index.mcp,q.index.mcp\n0,0,0\n1,10,20\n");
    let dup_t = dir.file("dup-t.csv", "t,q.index.mcp,t\n0,0,0\n1,10,1\n");
    let scenes: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "dup-column",
            format!("duration: 1\nposes_from: {}\n", csv.display()),
            vec![
                "dup.csv:1:",
                "`q.index.mcp` is given twice (columns 2 and 3)",
            ],
        ),
        (
            "dup-t",
            format!("duration: 1\nposes_from: {}\n", dup_t.display()),
            vec!["`t` is given twice (columns 1 and 3)"],
        ),
        (
            "rest-replaced",
            "duration: 1\nnamed_poses:\n  rest: { index.mcp: 30 }\n".into(),
            vec![":3:3:", "named_poses.rest", "built-in pose"],
        ),
        (
            "fist-replaced",
            "duration: 1\nnamed_poses:\n  fist: {}\n".into(),
            vec!["named_poses.fist", "built-in pose"],
        ),
        (
            "camera-same-time",
            "duration: 1\ncamera: [{t: 0, preset: dorsal}, {t: 0, preset: radial}]\n".into(),
            vec!["camera[1].t", "not after the previous keyframe's 0"],
        ),
        (
            "camera-far",
            "duration: 1\ncamera: {eye: [1e30, 0, 0], target: [0, 0, 0]}\n".into(),
            vec!["camera.eye", "within ±10000 mm"],
        ),
        (
            "camera-nan",
            "duration: 1\ncamera: {eye: [.nan, 0, 0], target: [0, 0, 0]}\n".into(),
            vec!["camera.eye", "finite numbers"],
        ),
    ];
    for (name, text, says) in scenes {
        let scene = dir.file(&format!("{name}.yaml"), &text);
        let out = hand_render(&[&scene, Path::new("--no-render")]);
        let err = refused(&out, &says);
        assert!(!err.contains("eye and target must be two"), "{name}: {err}");
    }
    // A muscle whose control points coincide.
    let model = edited_model(&dir, |t| {
        let start = t.find("  - id: mla011d\n").unwrap();
        let end = start + 4 + t[start + 4..].find("  - id: ").unwrap();
        let section: Vec<String> = t[start..end]
            .lines()
            .map(|l| match l.find("at: [") {
                Some(at) => format!("{}at: [950.0, -1598.0, 90.0]}}", &l[..at]),
                None => l.to_string(),
            })
            .collect();
        format!("{}{}\n{}", &t[..start], section.join("\n"), &t[end..])
    });
    let scene = dir.file("scene.yaml", SHORT);
    let out = hand_render(&[
        &scene,
        Path::new("--model"),
        &model,
        Path::new("--no-render"),
    ]);
    refused(&out, &["model.yaml:", "muscles[", "points", "coincide"]);
    // `--model` on commands that use none.
    for command in [&["adapters"][..], &["compare", "a.png", "b.png"]] {
        let mut args: Vec<&Path> = command.iter().map(Path::new).collect();
        args.extend([Path::new("--model"), Path::new("/nonexistent")]);
        let out = hand_render(&args);
        refused(&out, &["--model /nonexistent", "uses no model"]);
    }
}

#[test]
fn frame_names_no_file_system_holds_are_refused_before_any_work() {
    let dir = Scratch::new("long-pattern");
    let scene = dir.file("scene.yaml", SHORT);
    let frames = dir.path("frames");
    let long = format!("{}_####.png", "p".repeat(250));
    let newline = "shot\n_####.png".to_string();
    for pattern in [&long, &newline] {
        let out = hand_render(&[
            &scene,
            Path::new("-o"),
            &frames,
            Path::new("--pattern"),
            Path::new(pattern),
        ]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("shorten it") || err.contains("control character"),
            "{err}"
        );
        assert!(err.len() < 600, "quoted short: {} bytes", err.len());
        assert!(!frames.exists(), "nothing created: {err}");
    }
}

#[test]
fn errors_quote_short_and_speak_plainly() {
    let dir = Scratch::new("plain-errors");
    // An unknown 1 MB column name.
    let mut header = "t,q.".to_string() + &"x".repeat(1 << 20);
    header += "\n0,0\n";
    dir.file("wide.csv", &header);
    let scene = dir.file("wide.yaml", "duration: 1\nposes_from: wide.csv\n");
    let out = hand_render(&[&scene, Path::new("--no-render")]);
    let err = refused(&out, &["wide.csv:1:", "unknown joint"]);
    assert!(err.len() < 1000, "{} bytes", err.len());
    let pattern = "q".repeat(5000);
    let out = hand_render(&[
        &scene,
        Path::new("-o"),
        &dir.path("f"),
        Path::new("--pattern"),
        Path::new(&pattern),
    ]);
    assert!(stderr(&out).len() < 600);
    // Numbers too large for their field, and values of the wrong shape.
    let cases = [
        ("gravity: [0, 0, 1e308]\n", "is too large"),
        (
            "resolution: [99999999999999999999, 36]\n",
            "is too large: give a whole number of at most",
        ),
        (
            "resolution: [64, 36, 3]\n",
            "field `resolution`: has 3 items",
        ),
    ];
    for (line, says) in cases {
        let scene = dir.file("number.yaml", &format!("duration: 1\n{line}"));
        let out = hand_render(&[&scene, Path::new("--no-render")]);
        let err = refused(&out, &[says]);
        assert!(!err.contains("not a number"), "{line}: {err}");
    }
    // A pose name over YAML's 1024-character key limit.
    let long = format!(
        "duration: 1\nnamed_poses:\n  {}: {{ index.mcp: 10 }}\n",
        "p".repeat(1100)
    );
    let scene = dir.file("long-key.yaml", &long);
    let out = hand_render(&[&scene, Path::new("--no-render")]);
    let err = refused(&out, &["a key of 1100 characters", "at most 1024"]);
    assert!(!err.contains("expected a mapping"), "{err}");
    assert!(err.len() < 600, "{err}");
    // Flags.
    let scene = dir.file("scene.yaml", SHORT);
    let out = hand_render(&[
        &scene,
        Path::new("--no-render"),
        Path::new("--frames"),
        Path::new("x99999999999999999999"),
    ]);
    refused(&out, &["step larger than any clip"]);
    let out = hand_render(&[
        &scene,
        Path::new("--no-render"),
        Path::new("--jobs"),
        Path::new("99999999999999999999"),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("whole number from 1 to 64") && !err.contains("target type"),
        "{err}"
    );
}

#[test]
fn a_frame_size_set_by_the_flag_is_blamed_on_the_flag() {
    let dir = Scratch::new("flag-resolution");
    let scene = dir.file("scene.yaml", SHORT);
    let frames = dir.path("frames");
    let out = hand_render(&[
        &scene,
        Path::new("-o"),
        &frames,
        Path::new("-q"),
        Path::new("--resolution"),
        Path::new("16385x16"),
    ]);
    let err = refused(&out, &["--resolution 16385x16", "fits is 16384x16"]);
    assert!(!err.contains("scene.yaml"), "{err}");
}

#[test]
fn manifests_and_pngs_that_are_not_ours_are_said_so_in_our_words() {
    let dir = Scratch::new("foreign-files");
    let scene = dir.file("scene.yaml", SHORT);
    let frames = dir.path("frames");
    std::fs::create_dir_all(&frames).unwrap();
    for manifest in [
        "[1, 2]",
        "{\"program\": 3}",
        "{1: 2}",
        "{\"clip_frames\": -1",
    ] {
        std::fs::write(frames.join("manifest.json"), manifest).unwrap();
        let out = hand_render(&[
            &scene,
            Path::new("-o"),
            &frames,
            Path::new("--skip-existing"),
            Path::new("-q"),
        ]);
        let err = refused(&out, &["manifest.json is not a hand-render manifest"]);
        for internal in [
            "invalid type",
            "expected struct",
            "key must be",
            "expected usize",
            "EOF",
        ] {
            assert!(!err.contains(internal), "{manifest}: {err}");
        }
    }
    // A manifest of this clip edited by hand: a hash of non-ASCII text is quoted, not sliced
    // mid-character (a panic before).
    std::fs::remove_file(frames.join("manifest.json")).unwrap();
    let one = hand_render(&[
        &scene,
        Path::new("-o"),
        &frames,
        Path::new("--frames"),
        Path::new("0"),
        Path::new("-q"),
    ]);
    assert!(one.status.success(), "{}", stderr(&one));
    let text = std::fs::read_to_string(frames.join("manifest.json")).unwrap();
    let hash = text
        .split("\"scene_sha256\": \"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let edited = text.replace(hash, &format!("a{}", "é".repeat(20)));
    std::fs::write(frames.join("manifest.json"), edited).unwrap();
    let out = hand_render(&[
        &scene,
        Path::new("-o"),
        &frames,
        Path::new("--frames"),
        Path::new("1"),
        Path::new("-q"),
    ]);
    refused(
        &out,
        &["holds frames of another clip", "sha256 aéééééééééé"],
    );
    // PNGs: damaged, foreign, and a bomb that declares 100000 x 100000 pixels.
    let good = dir.path("good.png");
    image::RgbaImage::new(8, 8).save(&good).unwrap();
    let mut crc = std::fs::read(&good).unwrap();
    crc[20] ^= 0xff;
    let crc_png = dir.path("crc.png");
    std::fs::write(&crc_png, &crc).unwrap();
    let text_png = dir.file("text.png", "not an image");
    let bomb = dir.path("bomb.png");
    std::fs::write(&bomb, png_declaring(100_000, 100_000)).unwrap();
    for (png, says) in [
        (
            &crc_png,
            "is a damaged PNG: a chunk's checksum does not match",
        ),
        (&text_png, "is not a PNG image"),
        (&bomb, "declares 100000x100000 pixels"),
    ] {
        let out = hand_render(&[Path::new("compare"), &good, png]);
        let err = refused(&out, &[says]);
        assert_eq!(err.lines().count(), 1, "said once: {err}");
        assert!(
            !err.contains("ChunkType") && !err.contains("signature.:"),
            "{err}"
        );
    }
}

/// A PNG whose header declares `width` x `height` grey pixels and whose data holds none: a
/// decompression bomb's shape, a few dozen bytes on disk.
fn png_declaring(width: u32, height: u32) -> Vec<u8> {
    fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
        out.extend((data.len() as u32).to_be_bytes());
        let start = out.len();
        out.extend(kind);
        out.extend(data);
        let crc = crc32fast::hash(&out[start..]);
        out.extend(crc.to_be_bytes());
    }
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut header = Vec::new();
    header.extend(width.to_be_bytes());
    header.extend(height.to_be_bytes());
    header.extend([8, 0, 0, 0, 0]); // 8-bit greyscale, no interlace
    chunk(&mut png, b"IHDR", &header);
    // An empty zlib stream.
    chunk(
        &mut png,
        b"IDAT",
        &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01],
    );
    chunk(&mut png, b"IEND", &[]);
    png
}
