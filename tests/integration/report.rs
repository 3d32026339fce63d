//! `hand-render report SCENE`: the thesis's tables beside the scene's lengths.

use std::path::Path;

use crate::util::{hand_render, hand_render_ok};

/// The six numbers of muscle `id`'s row: scene and thesis per column.
fn row(out: &str, id: &str) -> Vec<f64> {
    let line = out
        .lines()
        .find(|l| l.split_whitespace().next() == Some(id))
        .unwrap_or_else(|| panic!("no row {id} in {out}"));
    line.split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn report_sets_the_scenes_extremes_beside_the_thesis() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/index-flex-extend.yaml");
    let out = hand_render_ok(&[Path::new("report"), &scene]);
    let text = String::from_utf8(out.stdout).unwrap();
    for title in [
        "Table 5.1: Thumb",
        "Table 5.2: Index finger",
        "Table 5.5: Little finger",
        "Table 5.6: Wrist",
    ] {
        assert!(text.contains(title), "{title}: {text}");
    }
    assert!(text.contains("Abduction") && text.contains("Adduction"));
    // Index: [flexed scene, thesis, rest scene, thesis, extended scene, thesis].
    let fdp = row(&text, "mla011d");
    assert_eq!(fdp[1], 386.300);
    assert_eq!(fdp[3], 416.270);
    assert!(
        (fdp[2] - fdp[3]).abs() < 0.05,
        "rest lengths agree with the thesis: {fdp:?}"
    );
    assert!(
        fdp[0] < fdp[2] && fdp[2] < fdp[4],
        "the flexor shortens as the finger flexes: {fdp:?}"
    );
    let edc = row(&text, "mla005k");
    assert!(
        edc[0] > edc[2] && edc[2] > edc[4],
        "the extensor lengthens: {edc:?}"
    );
    // Little finger: the thesis's misprinted ids are the model's.
    assert_eq!(row(&text, "mla011b")[1], 317.490);
    assert!(
        text.contains("scene columns at Fully Flexed: frame 24 (t = 1.000 s)"),
        "{text}"
    );
}

#[test]
fn report_of_a_missing_scene_is_an_error() {
    let out = hand_render(&[Path::new("report"), Path::new("no-such-scene.yaml")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-scene.yaml"));
}
