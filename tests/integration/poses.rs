//! Pose-keyed scenes through the binary: errors named precisely, targets in the telemetry,
//! captured tracks fed back, shortfalls reported, the pose library listed and checked.

use std::path::Path;

use crate::util::{Scratch, hand_render};

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Simulates `scene` in `dir`, returning the telemetry's header and rows.
fn telemetry(dir: &Scratch, scene: &Path) -> (Vec<String>, Vec<Vec<f64>>, String) {
    let csv = dir.path("t.csv");
    let out = hand_render(&[
        scene,
        Path::new("--no-render"),
        Path::new("--telemetry"),
        &csv,
        Path::new("-q"),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, telemetry_rows(lines), stderr(&out))
}

/// A telemetry file's rows after its header: an empty cell (a target the scene leaves free)
/// reads as NaN.
fn telemetry_rows<'a>(lines: impl Iterator<Item = &'a str>) -> Vec<Vec<f64>> {
    let cell = |v: &str| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.parse().unwrap()
        }
    };
    lines.map(|l| l.split(',').map(cell).collect()).collect()
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn keyed_poses_are_tracked_and_their_targets_written() {
    let dir = Scratch::new("poses-keyed");
    let scene = dir.file(
        "scene.yaml",
        "duration: 3.0\nposes:\n  - { t: 0.0, pose: rest }\n  - { t: 0.8, pose: fist }\n  - { t: 1.6, pose: fist, joints: { index.mcp: 0, index.pip: 0, index.dip: 0 } }\n  - { t: 2.4, joints: { wrist.flexion: -30 } }\n",
    );
    let (header, rows, err) = telemetry(&dir, &scene);
    assert!(!err.contains("warning"), "{err}");
    let joints: Vec<&str> = header.iter().filter_map(|h| h.strip_prefix("q.")).collect();
    assert_eq!(joints.len(), 25, "the default 25-degree hand's joints");
    for j in &joints {
        column(&header, &format!("target.{j}"));
    }
    let at = |t: f64| rows.iter().find(|r| (r[1] - t).abs() < 1e-3).unwrap();
    let value = |row: &Vec<f64>, name: &str| row[column(&header, name)];
    // The fist at 1.25 s, the index straight again at 2.1 s, the wrist extended at 3 s.
    assert!((value(at(1.25), "q.middle.mcp") - 55.0).abs() < 5.0);
    assert!((value(at(1.25), "q.index.mcp") - value(at(1.25), "target.index.mcp")).abs() < 5.0);
    assert!((value(at(1.25), "target.middle.pip") - 58.0).abs() < 1e-3);
    assert!(value(at(2.125), "q.index.pip").abs() < 5.0);
    assert!((value(at(3.0), "q.wrist.flexion") + 30.0).abs() < 5.0);
    assert!(
        (value(at(3.0), "q.middle.mcp") - 55.0).abs() < 5.0,
        "the fist is held"
    );
}

#[test]
fn the_palm_cups_with_a_fist_unless_a_pose_holds_it() {
    let dir = Scratch::new("poses-cupping");
    let keyed = |extra: &str| {
        format!(
            "duration: 1.5\nmodel: hand25\nposes:\n  - {{ t: 0.0, pose: rest }}\n  - {{ t: 0.8, pose: fist{extra} }}\n"
        )
    };
    let free = dir.file("free.yaml", &keyed(""));
    let (header, rows, _) = telemetry(&dir, &free);
    let last = rows.last().unwrap();
    // No target for the cupping joints: an empty cell, read back as NaN here.
    assert!(last[column(&header, "target.little.cmc")].is_nan());
    let cupped = last[column(&header, "q.little.cmc")];
    assert!(cupped > 2.0, "the fist cups the palm: little.cmc {cupped}");
    let text = std::fs::read_to_string(dir.path("t.csv")).unwrap();
    assert!(
        text.lines().last().unwrap().contains(",,"),
        "empty target cells"
    );
    // Named, it is held: here flat.
    let held = dir.file(
        "held.yaml",
        &keyed(", joints: { little.cmc: 0, ring.cmc: 0 }"),
    );
    let (header, rows, _) = telemetry(&dir, &held);
    let last = rows.last().unwrap();
    assert_eq!(last[column(&header, "target.little.cmc")], 0.0);
    let flat = last[column(&header, "q.little.cmc")];
    assert!(flat < cupped / 2.0, "held flat: {flat} against {cupped}");
}

/// Simulates the shipped scene `name` (with `args`), its telemetry written to `dir/csv`.
fn capture(dir: &Scratch, name: &str, csv: &str, args: &[&str]) -> std::path::PathBuf {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    let captured = dir.path(csv);
    let mut all: Vec<&Path> = vec![&scene];
    all.extend(args.iter().map(Path::new));
    all.extend([
        Path::new("--no-render"),
        Path::new("--telemetry"),
        &captured,
        Path::new("-q"),
    ]);
    let out = hand_render(&all);
    assert!(out.status.success(), "{}", stderr(&out));
    captured
}

#[test]
fn captured_telemetry_drives_another_run() {
    let dir = Scratch::new("poses-captured");
    let captured = capture(&dir, "demo.yaml", "captured.csv", &[]);
    let scene = dir.file("replay.yaml", "duration: 2.0\nposes_from: captured.csv\n");
    let (header, rows, _) = telemetry(&dir, &scene);
    let before = std::fs::read_to_string(&captured).unwrap();
    let before = telemetry_rows(before.lines().skip(1));
    let (mut sum, mut count) = (0.0, 0);
    for (a, b) in rows.iter().zip(&before).filter(|(a, _)| a[1] >= 0.2) {
        for (i, _) in header
            .iter()
            .enumerate()
            .filter(|(_, h)| h.starts_with("q."))
        {
            sum += (a[i] - b[i]).powi(2);
            count += 1;
        }
    }
    let rms = (sum / f64::from(count)).sqrt();
    assert!(rms < 3.0, "rms {rms} degrees");
}

#[test]
fn unreachable_targets_warn_once_per_joint() {
    let dir = Scratch::new("poses-shortfall");
    // The MCP flexed with the PIP and DIP straight: no intrinsic muscles to do it.
    let scene = dir.file(
        "scene.yaml",
        "duration: 1.5\nposes:\n  - { t: 0.0, pose: rest }\n  - { t: 0.5, joints: { index.mcp: 85 } }\n",
    );
    let (_, _, err) = telemetry(&dir, &scene);
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains("warning")).collect();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("`index.mcp`") && w.contains("largest error")),
        "{err}"
    );
    let per_joint = warnings
        .iter()
        .filter(|w| w.contains("`index.mcp`"))
        .count();
    assert_eq!(per_joint, 1, "{err}");
}

/// A bad pose scene, its exit code, and its message.
fn rejected(dir: &Scratch, text: &str) -> String {
    let scene = dir.file("scene.yaml", text);
    let out = hand_render(&[&scene, Path::new("--no-render")]);
    assert_eq!(out.status.code(), Some(2), "{text}");
    stderr(&out)
}

#[test]
fn bad_pose_keys_are_named() {
    let dir = Scratch::new("poses-bad");
    let err = rejected(&dir, "duration: 1\nposes:\n  - { t: 0.5, pose: fits }\n");
    assert!(
        err.contains("scene.yaml:3:")
            && err.contains("poses[0].pose")
            && err.contains("did you mean `fist`"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1\nposes:\n  - { t: 0.5, joints: { index.pip: 120 } }\n",
    );
    assert!(
        err.contains("poses[0].joints.index.pip") && err.contains("[-20, 100]"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1\nposes:\n  - { t: 0.5, joints: { index.pop: 10 } }\n",
    );
    assert!(
        err.contains("unknown joint `index.pop`") && err.contains("index.pip"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1\nposes:\n  - { t: 0.5, pose: fist }\n  - { t: 0.2, pose: rest }\n",
    );
    assert!(
        err.contains("poses[1].t") && err.contains("time order"),
        "{err}"
    );
    let err = rejected(&dir, "duration: 1\nposes:\n  - { t: 2, pose: fist }\n");
    assert!(
        err.contains("poses[0].t") && err.contains("outside the scene"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1\nnamed_poses:\n  talon: { ring.dip: 95 }\n",
    );
    assert!(
        err.contains("named_poses.talon.ring.dip") && err.contains("[-25, 90]"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1\nposes: [{t: 0, pose: fist}]\nposes_from: x.csv\n",
    );
    assert!(err.contains("not both"), "{err}");
    // Joint angles written under `pose` point to `joints`.
    let err = rejected(
        &dir,
        "duration: 1\nposes:\n  - { t: 0, pose: { index.mcp: 40 } }\n",
    );
    assert!(
        err.contains("scene.yaml:3:")
            && err.contains(
                "found a mapping, expected the name of a pose (joint angles go under `joints:`)"
            ),
        "{err}"
    );
    // `hold` names joints of the model, only in scenes keyed by activations.
    let err = rejected(
        &dir,
        "duration: 1
hold: [wrist.flex]
",
    );
    assert!(
        err.contains("scene.yaml:2:") && err.contains("hold[0]") && err.contains("wrist.flexion"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1
hold: [wrist.flexion]
poses: [{t: 0, pose: fist}]
",
    );
    assert!(
        err.contains("scene.yaml:2:") && err.contains("scenes keyed by activations"),
        "{err}"
    );
    let err = rejected(
        &dir,
        "duration: 1
locked: [wrist.flexion]
hold: [wrist.abduction, wrist.flexion]
",
    );
    assert!(
        err.contains("hold[1]") && err.contains("also `locked`"),
        "{err}"
    );
}

/// The demo's activations (a loose fist and back), on the 25-degree hand.
const DEMO_ON_HAND25: &str = "duration: 2.0\nmodel: hand25\nactivations:\n  index.flexors: [[0.0, 0.0], [0.5, 0.9], [1.3, 0.9], [1.9, 0.0]]\n  middle.flexors: [[0.1, 0.0], [0.6, 0.9], [1.3, 0.9], [1.9, 0.0]]\n  ring.flexors: [[0.2, 0.0], [0.7, 0.9], [1.3, 0.9], [1.9, 0.0]]\n  little.flexors: [[0.3, 0.0], [0.8, 0.9], [1.3, 0.9], [1.9, 0.0]]\n  thumb.flexors: [[0.4, 0.0], [0.9, 0.7], [1.3, 0.7], [1.9, 0.0]]\n  wrist.extensors: [[0.0, 0.15]]\n";

#[test]
fn an_activation_scene_holds_the_joints_it_names_or_its_models_and_keeps_off_the_rest() {
    let dir = Scratch::new("poses-hold");
    let extremes = |text: &str, name: &str| {
        let (header, rows, _) = telemetry(&dir, &dir.file(name, text));
        let range = |joint: &str| {
            let c = column(&header, &format!("q.{joint}"));
            let v: Vec<f64> = rows.iter().map(|r| r[c]).collect();
            (
                v.iter().copied().fold(f64::MAX, f64::min),
                v.iter().copied().fold(f64::MIN, f64::max),
            )
        };
        (
            range("forearm.pronation"),
            range("little.mcp_abduction"),
            range("middle.mcp"),
        )
    };
    // Left alone (`hold: []`), the keyed flexors turn the forearm and pull the little finger
    // sideways (-20 degrees); held, -11.9.
    let free = format!("{DEMO_ON_HAND25}hold: []\n");
    let (pronation, little, middle) = extremes(&free, "free.yaml");
    assert!(
        pronation.1 > 15.0 && little.0 < -15.0,
        "{pronation:?} {little:?}"
    );
    let held = format!(
        "{DEMO_ON_HAND25}hold: [forearm.pronation, ring.mcp_abduction, little.mcp_abduction, thumb.cmc_abduction]\n"
    );
    let (held_pronation, held_little, held_middle) = extremes(&held, "held.yaml");
    assert!(
        held_pronation.0 > -6.0 && held_pronation.1 < 6.0 && held_little.0 > little.0 + 5.0,
        "{held_pronation:?} {held_little:?}"
    );
    // The keyed fist still closes much as before.
    assert!(
        (held_middle.1 - middle.1).abs() < 10.0,
        "{held_middle:?} against {middle:?}"
    );
    // Without a `hold` key, the model's own list holds them (the forearm and the spread).
    let (own_pronation, own_little, _) = extremes(DEMO_ON_HAND25, "own.yaml");
    assert!(
        own_pronation.1 < 6.0 && own_little.0 > little.0 + 5.0,
        "{own_pronation:?} {own_little:?}"
    );
}

#[test]
fn bad_captured_tracks_name_file_row_and_column() {
    let dir = Scratch::new("poses-csv");
    let cases = [
        (
            "t,q.index.mcp,q.elbow\n0,0,0\n",
            "captured.csv:1:",
            "unknown joint `elbow`",
        ),
        (
            "t,q.index.mcp,speed\n0,0,0\n",
            "captured.csv:1:",
            "unknown column `speed`",
        ),
        ("q.index.mcp\n0\n", "captured.csv:1:", "no `t` column"),
        (
            "t,q.index.mcp\n0,0\n0.5,abc\n",
            "captured.csv:3:",
            "`abc` is not a number",
        ),
        (
            "t,q.index.mcp\n0,0\n0.5,10\n0.4,20\n",
            "captured.csv:4:",
            "time order",
        ),
        (
            "t,q.index.mcp\n0,0\n0.5,120\n",
            "captured.csv:3:",
            "outside the range of `index.mcp`",
        ),
        ("t,q.index.mcp\n", "captured.csv", "no rows"),
    ];
    for (csv, at, message) in cases {
        std::fs::write(dir.path("captured.csv"), csv).unwrap();
        let err = rejected(&dir, "duration: 1\nposes_from: captured.csv\n");
        assert!(err.contains(at) && err.contains(message), "{csv}: {err}");
    }
    let err = rejected(&dir, "duration: 1\nposes_from: missing.csv\n");
    assert!(
        err.contains("missing.csv") && err.contains("cannot read"),
        "{err}"
    );
}

#[test]
fn the_pose_library_is_listed_and_every_pose_is_in_reach() {
    let out = hand_render(&[Path::new("poses")]);
    assert!(out.status.success());
    let list = String::from_utf8_lossy(&out.stdout).into_owned();
    for name in [
        "rest",
        "fist",
        "point",
        "open",
        "hook",
        "thumbs_up",
        "count1",
        "count2",
        "count3",
        "count4",
        "count5",
    ]
    .into_iter()
    .chain(NEW_JOINT_POSES)
    {
        assert!(
            list.lines().any(|l| l.starts_with(&format!("{name}\t"))),
            "{name} missing: {list}"
        );
    }
    for model in ["thesis", "hand25"] {
        let out = hand_render(&[
            Path::new("poses"),
            Path::new("--check"),
            Path::new("--model"),
            Path::new(model),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        let check = String::from_utf8_lossy(&out.stdout).into_owned();
        assert_eq!(
            check.lines().count(),
            11 + NEW_JOINT_POSES.len(),
            "{model}: {check}"
        );
        for line in check.lines() {
            let name = line.split('\t').next().unwrap();
            let unfit = model == "thesis" && NEW_JOINT_POSES.contains(&name);
            if unfit {
                assert!(
                    line.contains("does not fit the model `thesis-left-hand`")
                        && line.contains("unknown joint"),
                    "{model}: {line}"
                );
            } else {
                assert!(line.ends_with("\tok"), "{model}: {line}");
            }
        }
    }
}

/// The library's poses that name the 25-degree hand's new joints, which the thesis hand lacks.
const NEW_JOINT_POSES: [&str; 18] = [
    "asl0", "asl1", "asl2", "asl3", "asl4", "asl5", "asl6", "asl7", "asl8", "asl9", "ok", "peace",
    "pinch", "key_grip", "tripod", "splay", "claw", "flat",
];

#[test]
fn pose_scenes_give_byte_identical_telemetry() {
    let dir = Scratch::new("poses-determinism");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/count.yaml");
    let run = |name: &str| {
        let csv = dir.path(name);
        let out = hand_render(&[
            &scene,
            Path::new("--no-render"),
            Path::new("--telemetry"),
            &csv,
            Path::new("-q"),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        std::fs::read(csv).unwrap()
    };
    assert_eq!(run("a.csv"), run("b.csv"));
}

#[test]
fn spreadsheet_exports_are_read_as_written() {
    let dir = Scratch::new("poses-bom");
    // A byte-order mark, quoted cells and CRLF line ends, as spreadsheets write them.
    std::fs::write(
        dir.path("glove.csv"),
        "\u{feff}\"t\",\"q.index.mcp\"\r\n0,0\r\n0.5,\"20\"\r\n1.0,\"20\"\r\n",
    )
    .unwrap();
    let scene = dir.file("scene.yaml", "duration: 1.0\nposes_from: glove.csv\n");
    let (header, rows, _) = telemetry(&dir, &scene);
    let last = rows.last().unwrap();
    assert!((last[column(&header, "target.index.mcp")] - 20.0).abs() < 1e-3);
    assert!((last[column(&header, "q.index.mcp")] - 20.0).abs() < 5.0);
}

#[test]
fn a_thesis_track_drives_the_default_hand_and_says_which_joints_rest() {
    let dir = Scratch::new("poses-thesis-track");
    capture(
        &dir,
        "fist-poses.yaml",
        "thesis.csv",
        &["--model", "thesis"],
    );
    let replay = dir.file("replay.yaml", "duration: 2.0\nposes_from: thesis.csv\n");
    let (header, rows, err) = telemetry(&dir, &replay);
    for joint in [
        "forearm.pronation",
        "thumb.cmc_flexion",
        "ring.mcp_abduction",
    ] {
        assert!(err.contains(&format!("`{joint}`")), "{err}");
        // Held at rest.
        let last = rows.last().unwrap();
        assert!(
            last[column(&header, &format!("q.{joint}"))].abs() < 5.0,
            "{joint}"
        );
    }
    assert!(
        err.contains("no column") && err.contains("stay at rest") && !err.contains("`index.mcp`"),
        "{err}"
    );
    // The cupping joints, which pose tracking leaves free, are not listed.
    assert!(!err.contains("`ring.cmc`"), "{err}");
}

#[test]
fn a_pose_the_model_cannot_take_names_the_pose_the_joint_and_the_model() {
    let dir = Scratch::new("poses-unfit");
    let scene = dir.file(
        "scene.yaml",
        "duration: 1\nposes:\n  - {t: 0, pose: rest}\n  - {t: 0.5, pose: asl9}\n",
    );
    let out = hand_render(&[
        &scene,
        Path::new("--model"),
        Path::new("thesis"),
        Path::new("--no-render"),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("scene.yaml:4")
            && err.contains("`asl9`")
            && err.contains("`thumb.cmc_flexion`")
            && err.contains("`thesis-left-hand`"),
        "{err}"
    );
}
