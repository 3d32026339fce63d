//! Golden images: reference frames in `tests/golden/`, rendered afresh and compared with the
//! FLIP perceptual metric (through `hand-render compare`, which CI users run the same way).
//!
//! A missing reference fails the test. `HAND_RENDER_BLESS=1 cargo test --release --test golden`
//! writes the references anew; on a failure the fresh frame and the difference heat map land
//! in `target/golden-failures/`.

mod util;

use std::path::{Path, PathBuf};

use util::{Scratch, hand_render, render};

/// One golden case: its name, the scene, and the largest mean FLIP error accepted.
struct Case {
    name: &'static str,
    scene: String,
    max_mean: f32,
}

fn rest(preset: &str) -> String {
    format!("duration: 0.1\nfps: 10\nresolution: [320, 180]\nmsaa: 4\ncamera: {preset}\n")
}

fn cases() -> Vec<Case> {
    let mut cases: Vec<Case> = ["dorsal", "palmar", "radial", "ulnar", "three-quarter"]
        .into_iter()
        .map(|p| Case {
            name: Box::leak(format!("rest_{p}").into_boxed_str()),
            scene: rest(p),
            max_mean: 0.01,
        })
        .collect();
    cases.push(Case {
        name: "index_flexion",
        scene: "duration: 0.75\nfps: 12\nresolution: [320, 180]\nmsaa: 4\ncamera: radial\n\
                activations:\n  index.flexors: [[0.0, 0.0], [0.25, 1.0]]\nlocked: [wrist.flexion, wrist.abduction]\n"
            .into(),
        max_mean: 0.01,
    });
    cases.push(Case {
        name: "wrist_flexion",
        scene: "duration: 0.75\nfps: 12\nresolution: [320, 180]\nmsaa: 4\ncamera: ulnar\n\
                activations:\n  wrist.flexors: [[0.0, 0.0], [0.25, 1.0]]\n"
            .into(),
        max_mean: 0.01,
    });
    cases
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

#[test]
fn frames_match_the_golden_images() {
    let bless = std::env::var_os("HAND_RENDER_BLESS").is_some();
    let dir = Scratch::new("golden");
    let failures = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/golden-failures");
    let mut failed = Vec::new();
    for case in cases() {
        let frames = render(&dir, case.name, &case.scene);
        let fresh = frames.last().unwrap();
        let reference = golden_dir().join(format!("{}.png", case.name));
        if bless {
            std::fs::copy(fresh, &reference).unwrap();
            continue;
        }
        assert!(
            reference.exists(),
            "no reference {}: run with HAND_RENDER_BLESS=1 to create it",
            reference.display()
        );
        let diff = dir.path(&format!("{}-diff.png", case.name));
        let max = case.max_mean.to_string();
        let out = hand_render(&[
            Path::new("compare"),
            &reference,
            fresh,
            Path::new("--max-mean"),
            Path::new(&max),
            Path::new("--diff"),
            &diff,
        ]);
        let report = String::from_utf8_lossy(&out.stdout).into_owned();
        if out.status.code() != Some(0) {
            std::fs::create_dir_all(&failures).unwrap();
            std::fs::copy(fresh, failures.join(format!("{}-actual.png", case.name))).unwrap();
            if diff.exists() {
                std::fs::copy(&diff, failures.join(format!("{}-diff.png", case.name))).unwrap();
            }
            failed.push(format!(
                "{}: {}{}",
                case.name,
                report.trim(),
                String::from_utf8_lossy(&out.stderr)
            ));
        }
    }
    assert!(
        failed.is_empty(),
        "golden images differ (see target/golden-failures/):\n{}",
        failed.join("\n")
    );
}
