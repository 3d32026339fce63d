//! A right hand (`hand: right`, `--hand right`): the model's mirror image, with the left's
//! joint names and signs, moving as the mirror image of the left.

use std::path::Path;

use crate::util::{Scratch, hand_render};

/// Simulates `scene` (with `args`), returning its telemetry's header, rows and text.
fn telemetry(dir: &Scratch, scene: &Path, args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>, String) {
    let csv = dir.path("t.csv");
    let mut all: Vec<&Path> = vec![scene, Path::new("--no-render"), Path::new("-q")];
    all.extend(args.iter().map(Path::new));
    all.extend([Path::new("--telemetry"), csv.as_path()]);
    let out = hand_render(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows, text)
}

const SCENE: &str =
    "duration: 1.0\nfps: 12\nposes:\n  - {t: 0.0, pose: rest}\n  - {t: 0.8, pose: ok}\n";

#[test]
fn a_right_hand_moves_as_the_mirror_image_of_the_left() {
    let dir = Scratch::new("hands");
    let scene = dir.file("scene.yaml", SCENE);
    let (header, left, left_text) = telemetry(&dir, &scene, &[]);
    let (_, right, right_text) = telemetry(&dir, &scene, &["--hand", "right"]);
    let keyed = dir.file("keyed.yaml", &format!("hand: right\n{SCENE}"));
    let (_, _, by_key) = telemetry(&dir, &keyed, &[]);
    let (_, _, overridden) = telemetry(&dir, &keyed, &["--hand", "left"]);
    let model = hand_model::hand25_model().unwrap();
    let mirror = hand_model::Mirror::of(&model).unwrap();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (frame, (l, r)) in left.iter().zip(&right).enumerate() {
        for (c, h) in header.iter().enumerate() {
            if h.starts_with("q.") || h.starts_with("l.") || h.starts_with("f.") {
                assert!(
                    (l[c] - r[c]).abs() <= 0.01,
                    "frame {frame} {h}: {} against {}",
                    l[c],
                    r[c]
                );
            }
        }
        for digit in ["thumb", "index", "middle", "ring", "little"] {
            let tip = |row: &[f64]| {
                let [x, y, z] =
                    ["x", "y", "z"].map(|a| row[column(&format!("tip.{digit}.{a}"))] as f32);
                glam::Vec3::new(x, y, z)
            };
            let image = mirror.point(tip(l));
            assert!(
                image.distance(tip(r)) < 0.01,
                "frame {frame} {digit}: {image} against {}",
                tip(r)
            );
        }
    }
    assert!(by_key == right_text, "`hand: right` is `--hand right`");
    assert!(
        overridden == left_text,
        "`--hand left` overrides the scene's key"
    );
}

#[test]
fn a_hand_that_is_neither_is_named_with_the_choices() {
    let dir = Scratch::new("hands-bad");
    let scene = dir.file("scene.yaml", "duration: 1\nhand: centre\n");
    let out = hand_render(&[&scene, Path::new("--no-render")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("scene.yaml:2") && err.contains("`hand`") && err.contains("`left`, `right`"),
        "{err}"
    );
    let plain = dir.file("plain.yaml", "duration: 1\n");
    let out = hand_render(&[
        &plain,
        Path::new("--no-render"),
        Path::new("--hand"),
        Path::new("up"),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--hand") && err.contains("left, right"),
        "{err}"
    );
}
