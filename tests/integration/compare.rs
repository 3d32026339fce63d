//! `hand-render compare`: exit 0 within the threshold, 1 beyond it, 2 on bad input.

use std::path::Path;

use crate::util::{Scratch, hand_render};

fn save(
    dir: &Scratch,
    name: &str,
    width: u32,
    height: u32,
    f: impl Fn(u32, u32) -> [u8; 4],
) -> std::path::PathBuf {
    let path = dir.path(name);
    image::RgbaImage::from_fn(width, height, |x, y| image::Rgba(f(x, y)))
        .save(&path)
        .unwrap();
    path
}

fn gradient(x: u32, y: u32) -> [u8; 4] {
    [(x * 4) as u8, (y * 4) as u8, 128, 255]
}

#[test]
fn identical_images_pass_with_zero_error() {
    let dir = Scratch::new("compare-same");
    let a = save(&dir, "a.png", 64, 48, gradient);
    let b = save(&dir, "b.png", 64, 48, gradient);
    let out = hand_render(&[Path::new("compare"), &a, &b]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("mean 0.00000"));
}

#[test]
fn different_images_fail_and_write_a_heat_map() {
    let dir = Scratch::new("compare-diff");
    let a = save(&dir, "a.png", 64, 48, gradient);
    let b = save(&dir, "b.png", 64, 48, |x, y| {
        if x > 32 {
            [255, 255, 255, 255]
        } else {
            gradient(x, y)
        }
    });
    let diff = dir.path("diff.png");
    let out = hand_render(&[Path::new("compare"), &a, &b, Path::new("--diff"), &diff]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(
        image::open(&diff).unwrap().to_rgba8().dimensions(),
        (64, 48)
    );
    // A generous threshold lets the same pair pass.
    let out = hand_render(&[
        Path::new("compare"),
        &a,
        &b,
        Path::new("--max-mean"),
        Path::new("0.9"),
    ]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn bad_input_exits_2() {
    let dir = Scratch::new("compare-bad");
    let a = save(&dir, "a.png", 64, 48, gradient);
    let small = save(&dir, "small.png", 32, 48, gradient);
    let out = hand_render(&[Path::new("compare"), &a, &small]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("differ in size"));
    let out = hand_render(&[Path::new("compare"), &a, &dir.path("missing.png")]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn directories_are_compared_frame_by_frame() {
    let dir = Scratch::new("compare-dirs");
    for d in ["ref", "test"] {
        std::fs::create_dir_all(dir.path(d)).unwrap();
        for i in 0..3 {
            save(&dir, &format!("{d}/frame_{i:04}.png"), 16, 16, gradient);
        }
    }
    let out = hand_render(&[Path::new("compare"), &dir.path("ref"), &dir.path("test")]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("3 of 3 frames"));
    std::fs::remove_file(dir.path("test/frame_0002.png")).unwrap();
    assert_eq!(
        hand_render(&[Path::new("compare"), &dir.path("ref"), &dir.path("test")])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn thresholds_must_be_numbers_between_0_and_1() {
    let dir = Scratch::new("compare-thresholds");
    let a = save(&dir, "a.png", 16, 16, gradient);
    let b = save(&dir, "b.png", 16, 16, |x, y| {
        let [r, g, _, a] = gradient(x, y);
        [r, g, 0, a]
    });
    for bad in ["NaN", "nan", "-1", "-0.5", "1.5", "inf", "abc"] {
        let arg = format!("--max-mean={bad}");
        let out = hand_render(&[Path::new("compare"), &a, &b, Path::new(&arg)]);
        assert_eq!(out.status.code(), Some(2), "{bad} must be refused");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--max-mean"), "{bad}: {err}");
        let arg = format!("--max-p99={bad}");
        let out = hand_render(&[Path::new("compare"), &a, &b, Path::new(&arg)]);
        assert_eq!(out.status.code(), Some(2), "p99 {bad} must be refused");
    }
    // A p99 bound fails what the mean alone passes.
    let out = hand_render(&[
        Path::new("compare"),
        &a,
        &b,
        Path::new("--max-mean=1"),
        Path::new("--max-p99=0.001"),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("DIFFERS"));
}

#[test]
fn frames_the_reference_lacks_fail_the_comparison() {
    let dir = Scratch::new("compare-extra");
    for d in ["ref", "test"] {
        std::fs::create_dir_all(dir.path(d)).unwrap();
        for i in 0..2 {
            save(&dir, &format!("{d}/frame_{i:04}.png"), 16, 16, gradient);
        }
    }
    save(&dir, "test/frame_0002.png", 16, 16, gradient);
    let out = hand_render(&[Path::new("compare"), &dir.path("ref"), &dir.path("test")]);
    assert_eq!(out.status.code(), Some(1));
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        report.contains("frame_0002.png: EXTRA") && report.contains("1 extra frames"),
        "{report}"
    );
}
