//! Scene files through the binary: bad input is named precisely, telemetry is complete and
//! repeatable.

use std::path::Path;

use crate::util;
use crate::util::{Scratch, hand_render};

/// Runs a bad scene and returns stderr, checking the exit code and the file:line prefix.
fn rejected(name: &str, text: &str, line: usize) -> String {
    let dir = Scratch::new(name);
    let scene = dir.file("scene.yaml", text);
    let out = hand_render(&[&scene, Path::new("--no-render")]);
    assert_eq!(out.status.code(), Some(2), "{name} should fail");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        err.contains(&format!("scene.yaml:{line}:")),
        "{name}: no line {line} in {err}"
    );
    err
}

#[test]
fn unknown_key() {
    let err = rejected("key", "duration: 1.0\nfsp: 24\n", 2);
    assert!(err.contains("fsp"), "{err}");
}

#[test]
fn unknown_muscle_suggests_names() {
    let err = rejected(
        "muscle",
        "duration: 1.0\nactivations:\n  index.flexor: [[0.0, 1.0]]\n",
        3,
    );
    assert!(
        err.contains("activations.index.flexor") && err.contains("did you mean `index.flexors`"),
        "{err}"
    );
}

#[test]
fn activation_out_of_range() {
    let err = rejected(
        "range",
        "duration: 1.0\nactivations:\n  mla005k:\n    - [0.0, 0.5]\n    - [0.5, 1.5]\n",
        5,
    );
    assert!(
        err.contains("activations.mla005k[1]") && err.contains("outside [0, 1]"),
        "{err}"
    );
}

#[test]
fn times_out_of_order_or_outside_the_scene() {
    let err = rejected(
        "order",
        "duration: 1.0\nactivations:\n  mla005k: [[0.5, 0.5], [0.2, 1.0]]\n",
        3,
    );
    assert!(err.contains("time order"), "{err}");
    let err = rejected(
        "outside",
        "duration: 1.0\nactivations:\n  mla005k: [[0.5, 0.5], [1.2, 1.0]]\n",
        3,
    );
    assert!(
        err.contains("outside the scene") && err.contains("[0, 1]"),
        "{err}"
    );
}

#[test]
fn unknown_locked_joint() {
    let err = rejected(
        "locked",
        "duration: 1.0\nlocked: [wrist.flexion, index.mpc]\n",
        2,
    );
    assert!(
        err.contains("locked[1]") && err.contains("`index.mcp`"),
        "{err}"
    );
}

#[test]
fn bad_duration_and_fps() {
    let err = rejected("duration", "duration: -1\n", 1);
    assert!(err.contains("`duration`"), "{err}");
    let err = rejected("fps", "duration: 1\nfps: 0\n", 2);
    assert!(err.contains("`fps`"), "{err}");
    rejected("missing", "fps: 24\n", 1);
}

#[test]
fn telemetry_gives_each_fingertip_where_the_model_has_them() {
    let dir = Scratch::new("telemetry-tips");
    let scene = dir.file("scene.yaml", SCENE);
    let text = quiet_telemetry(&dir, &[&scene, Path::new("--model"), Path::new("hand25")]);
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    let header = &rows[0];
    let tips: Vec<&str> = header
        .iter()
        .copied()
        .filter(|h| h.starts_with("tip."))
        .collect();
    let digits = ["thumb", "index", "middle", "ring", "little"];
    let expected: Vec<String> = digits
        .iter()
        .flat_map(|d| ["x", "y", "z"].map(|a| format!("tip.{d}.{a}")))
        .collect();
    assert_eq!(tips, expected);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let at = |row: &[&str], digit: &str| -> glam::Vec3 {
        let c = |a: &str| {
            row[col(&format!("tip.{digit}.{a}"))]
                .parse::<f32>()
                .unwrap()
        };
        glam::Vec3::new(c("x"), c("y"), c("z"))
    };
    // At rest each tip is the model's pulp; the flexing index's moves tens of mm, the
    // middle finger's (not driven) hardly at all.
    let model = hand_model::hand25_model().unwrap();
    let pulp = model.bodies[model.body("index.distal").unwrap()]
        .tip
        .unwrap();
    let (first, last) = (&rows[1], rows.last().unwrap());
    assert!(
        at(first, "index").distance(pulp) < 0.01,
        "{} vs {pulp}",
        at(first, "index")
    );
    assert!(at(last, "index").distance(at(first, "index")) > 20.0);
    assert!(at(last, "middle").distance(at(first, "middle")) < 5.0);
    // The thesis hand's model file gives no tips: its telemetry keeps its columns.
    assert!(
        !hand_model::thesis_model()
            .unwrap()
            .bodies
            .iter()
            .any(|b| b.tip.is_some())
    );
}

#[test]
fn a_scene_picks_its_model_and_the_flag_overrides_it() {
    let dir = Scratch::new("scene-model");
    let columns = |args: &[&Path]| -> usize {
        let text = quiet_telemetry(&dir, args);
        text.lines()
            .next()
            .unwrap()
            .split(',')
            .filter(|c| c.starts_with("q."))
            .count()
    };
    let plain = dir.file("plain.yaml", SCENE);
    assert_eq!(columns(&[&plain]), 25, "the 25-degree hand is the default");
    let builtin = dir.file("builtin.yaml", &format!("model: hand25\n{SCENE}"));
    assert_eq!(columns(&[&builtin]), 25);
    assert_eq!(
        columns(&[&builtin, Path::new("--model"), Path::new("thesis")]),
        16
    );
    // A file, relative to the scene's directory (here through a link to the assets).
    let assets = std::path::absolute("assets").unwrap();
    std::os::unix::fs::symlink(&assets, dir.0.join("assets")).unwrap();
    let by_file = dir.file(
        "file.yaml",
        &format!("model: assets/hand/hand25.yaml\n{SCENE}"),
    );
    assert_eq!(columns(&[&by_file]), 25);
    let thesis = dir.file("thesis.yaml", &format!("model: thesis\n{SCENE}"));
    assert_eq!(columns(&[&thesis]), 16);
    // Neither a built-in name nor a file: the scene's line and field, and the choices.
    let bad = dir.file("bad.yaml", &format!("{SCENE}model: hand26\n"));
    let out = hand_render(&[&bad, Path::new("--no-render")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.yaml:7") && err.contains("`model`"),
        "{err}"
    );
    assert!(
        err.contains("`thesis`") && err.contains("`hand25`"),
        "{err}"
    );
}

/// Runs hand-render with `args`, without rendering and quietly, writing telemetry to
/// `t.csv` in `dir`; fails unless it succeeds, prints nothing and leaves no partial file.
/// Returns the CSV's text.
fn quiet_telemetry(dir: &Scratch, args: &[&Path]) -> String {
    let csv = dir.0.join("t.csv");
    let _ = std::fs::remove_file(&csv);
    let mut all = args.to_vec();
    all.extend([
        Path::new("--no-render"),
        Path::new("--quiet"),
        Path::new("--telemetry"),
        &csv,
    ]);
    let out = hand_render(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "--quiet prints nothing");
    assert!(!dir.0.join("t.csv.partial").exists());
    std::fs::read_to_string(&csv).unwrap()
}

/// A scene keyed by activations; `hold: []` so that the 25-degree hand, which would hold its
/// new joints (and warn where it cannot), runs it as written too.
const SCENE: &str = "duration: 1.0\nfps: 12\nactivations:\n  index.flexors: [[0.0, 0.0], [0.25, 1.0]]\nlocked: [wrist.flexion, wrist.abduction]\nhold: []\n";

#[test]
fn telemetry_has_a_row_per_frame_and_the_documented_columns() {
    let dir = Scratch::new("telemetry");
    let scene = dir.file("scene.yaml", SCENE);
    let text = quiet_telemetry(&dir, &[&scene]);
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    let header = &rows[0];
    // The default 25-degree hand: 25 joints, 48 muscles, then each digit's tip.
    assert_eq!(&header[..3], ["frame", "t", "q.forearm.pronation"]);
    assert_eq!(header.len(), 2 + 25 + 3 * 48 + 5 * 3);
    assert_eq!(&header[27..30], ["l.mla007", "a.mla007", "f.mla007"]);
    assert_eq!(
        &header[171..174],
        ["tip.thumb.x", "tip.thumb.y", "tip.thumb.z"]
    );
    assert_eq!(rows.len(), 1 + 13, "frames at t = 0, 1/12, ..., 1");
    assert_eq!((rows[1][0], rows[1][1]), ("0", "0.000000"));
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let last = rows.last().unwrap();
    assert!(last[col("q.index.mcp")].parse::<f32>().unwrap() > 20.0);
    assert!(
        last[col("f.mla011d")].parse::<f32>().unwrap() > 50.0,
        "a flexor at full activation pulls tens of newtons"
    );
    assert_eq!(last[col("a.mla011d")], "1.0000");
}

#[test]
fn telemetry_is_byte_identical_across_runs() {
    let dir = Scratch::new("determinism");
    let scene = dir.file("scene.yaml", SCENE);
    let (a, b) = (dir.0.join("a.csv"), dir.0.join("b.csv"));
    for csv in [&a, &b] {
        assert!(
            hand_render(&[
                &scene,
                Path::new("--no-render"),
                Path::new("-q"),
                Path::new("--telemetry"),
                csv
            ])
            .status
            .success()
        );
    }
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn a_rejected_scene_leaves_existing_output_alone() {
    let dir = Scratch::new("untouched");
    let scene = dir.file(
        "scene.yaml",
        "duration: 1.0\nactivations:\n  nope: [[0, 1]]\n",
    );
    let csv = dir.file("t.csv", "precious");
    let out = hand_render(&[
        &scene,
        Path::new("--no-render"),
        Path::new("--telemetry"),
        &csv,
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "precious");
}

#[test]
fn bad_render_settings() {
    let err = rejected("background", "duration: 1.0\nbackground: \"#12345\"\n", 2);
    assert!(
        err.contains("`background`") && err.contains("#rrggbb"),
        "{err}"
    );
    let err = rejected("preset", "duration: 1.0\ncamera: dorsl\n", 2);
    assert!(
        err.contains("`camera`") && err.contains("`dorsal`"),
        "{err}"
    );
    let err = rejected("msaa", "duration: 1.0\nmsaa: 2\n", 2);
    assert!(err.contains("`msaa`") && err.contains("1 or 4"), "{err}");
    let err = rejected("zero", "duration: 1.0\nresolution: [0, 720]\n", 2);
    assert!(
        err.contains("`resolution`") && err.contains("zero"),
        "{err}"
    );
}

#[test]
fn a_resolution_beyond_the_adapter_names_its_line() {
    let dir = Scratch::new("too-big");
    let scene = dir.file("scene.yaml", "duration: 0.1\nresolution: [100000, 180]\n");
    let frames = dir.0.join("frames");
    let out = hand_render(&[&scene, Path::new("-o"), &frames, Path::new("-q")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("scene.yaml:2:")
            && err.contains("does not fit this adapter")
            && err.contains("the largest frame of this shape that fits is"),
        "{err}"
    );
    assert!(!frames.exists(), "nothing is written");
}

#[test]
fn gravity_must_be_finite() {
    let err = rejected("gravity", "duration: 1.0\ngravity: [0, 0, .nan]\n", 2);
    assert!(err.contains("`gravity`") && err.contains("mm/s^2"), "{err}");
}

#[test]
fn camera_errors_name_the_field_inside() {
    let err = rejected(
        "camera-key",
        "duration: 1.0\ncamera: {eye: [0, 0, 0], targt: [1, 1, 1]}\n",
        2,
    );
    assert!(err.contains("`targt`") && err.contains("`target`"), "{err}");
    let err = rejected(
        "camera-keys",
        "duration: 1.0\ncamera:\n  - {t: 0, preset: radial}\n  - {t: 2, preset: dorsal}\n",
        3,
    );
    assert!(
        err.contains("camera[1].t") && err.contains("outside the scene"),
        "{err}"
    );
    let err = rejected("camera-kind", "duration: 1.0\ncamera: 5\n", 2);
    assert!(err.contains("camera preset name"), "{err}");
}

/// Hostile and malformed scenes: each error names its line and field in the program's own
/// words, quotes at most 80 characters of a bad value, and leaks no parser internals.
#[test]
fn malformed_scenes_get_plain_errors() {
    let long = "x".repeat(50_000);
    let key = "k".repeat(2_000_000);
    let many = vec!["a"; 300_000].join(",");
    let cases: Vec<(String, &str, &str)> = vec![
        (
            "duration: 1\nfps: [24]\n".into(),
            "`fps`",
            "found a list, expected a single value",
        ),
        (
            "duration: 1\nfps: {a: 1}\n".into(),
            "`fps`",
            "found a mapping",
        ),
        (
            "duration: abc\n".into(),
            "`duration`",
            "`abc` is not a number",
        ),
        (
            "duration: 1\nduration: 2\n".into(),
            "`duration`",
            "given twice",
        ),
        (
            "duration: 1\n---\nduration: 2\n".into(),
            "",
            "more than one YAML document",
        ),
        ("fps: 3\n".into(), "`duration`", "missing field `duration`"),
        (
            "duration: 1\nactivations:\n  index.flexors: [[0, 1, 3]]\n".into(),
            "`activations.index.flexors`",
            "has 3 items, expected a list of 2 numbers",
        ),
        (
            "duration: 1\nlocked: wrist.flexion\n".into(),
            "`locked`",
            "expected a list",
        ),
        ("duration: 1\n\tfps: 3\n".into(), "", "not tabs"),
        ("".into(), "", "the file is empty"),
        ("duration: *a\n".into(), "`duration`", "anchor"),
        (
            "duration: 1\nresolution: [-1, 5]\n".into(),
            "`resolution`",
            "whole number",
        ),
        (
            "duration: 1\ncollisions: maybe\n".into(),
            "`collisions`",
            "true or false",
        ),
        (
            format!("duration: 1\nbackground: \"{long}\"\n"),
            "`background`",
            "(50000 characters)",
        ),
        (
            format!("duration: 1\n{key}: 1\n"),
            "",
            "at most 1024 characters",
        ),
        (
            format!("duration: 1\nlocked: [{many}]\n"),
            "`locked`",
            "too large or too deeply nested",
        ),
    ];
    for (i, (text, field, message)) in cases.iter().enumerate() {
        let dir = Scratch::new(&format!("malformed-{i}"));
        let scene = dir.file("scene.yaml", text);
        let out = hand_render(&[&scene, Path::new("--no-render")]);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        let shown = &err[..err.len().min(300)];
        assert_eq!(out.status.code(), Some(2), "case {i}: {shown}");
        assert!(err.contains("scene.yaml"), "case {i}: {shown}");
        assert!(
            err.contains(field) && err.contains(message),
            "case {i}: {shown}"
        );
        assert!(err.len() < 600, "case {i}: {} bytes of error", err.len());
        for internal in [
            "DuplicateKeyPolicy",
            "from_str_multiple",
            "budget breached",
            "Nodes {",
            "scalar",
            "mapping start",
        ] {
            assert!(
                !err.contains(internal),
                "case {i} leaks `{internal}`: {shown}"
            );
        }
    }
}

/// Every scene that ships in `scenes/` loads and simulates without an error or a warning.
#[test]
fn every_shipped_scene_simulates_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let out = hand_render(&[&path, Path::new("--no-render"), Path::new("-q")]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && err.is_empty(),
            "{}: {err}",
            path.display()
        );
        count += 1;
    }
    util::check_every_shipped_scene_was_run(count);
}

#[test]
fn unknown_framing_names_the_choices() {
    let err = rejected("framing", "duration: 1.0\nframing: face\n", 2);
    assert!(
        err.contains("`framing`") && err.contains("`hand`") && err.contains("`arm`"),
        "{err}"
    );
}

#[test]
fn unknown_muscle_colouring_names_the_choices() {
    let err = rejected("muscle-color", "duration: 1.0\nmuscle_color: rainbow\n", 2);
    assert!(
        err.contains("`muscle_color`")
            && err.contains("`activation`")
            && err.contains("`force`")
            && err.contains("`length`"),
        "{err}"
    );
}
