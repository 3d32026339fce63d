//! Previews and plots beside the frames: a labelled contact sheet, an animated GIF, plots of
//! the clip's joints and muscles; `--mp4` without ffmpeg fails before any work.

use std::path::Path;
use std::process::Command;

use crate::util::{Scratch, hand_render_ok};
use image::AnimationDecoder;

const SCENE: &str = "duration: 1.0\nfps: 24\nresolution: [160, 90]\nmsaa: 1\n\
                     poses:\n  - { t: 0.0, pose: rest }\n  - { t: 1.0, pose: point }\n";

fn run(dir: &Scratch, out: &str) -> std::path::PathBuf {
    let scene = dir.file("clip.yaml", SCENE);
    let frames = dir.path(out);
    hand_render_ok(&[
        &scene,
        Path::new("-o"),
        &frames,
        Path::new("-q"),
        Path::new("--plots"),
        Path::new("--contact-sheet"),
        Path::new("--preview"),
        Path::new("gif"),
    ]);
    frames
}

#[test]
fn contact_sheet_gif_and_plots_are_written_and_deterministic() {
    let dir = Scratch::new("previews");
    let a = run(&dir, "a");
    // 25 frames: every second one fits the 24-frame sheet, 13 thumbnails in 6 columns.
    let sheet = image::open(a.join("contact_sheet.png")).unwrap();
    assert_eq!(sheet.width(), 6 * 256);
    assert_eq!(sheet.height(), 3 * (144 + 24));
    let gif = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(a.join("preview.gif")).unwrap(),
    ))
    .unwrap();
    let frames = gif.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 25);
    assert_eq!(frames[0].buffer().dimensions(), (160, 90));
    for name in ["joint_angles", "muscle_lengths", "activations"] {
        let plot = image::open(a.join("plots").join(format!("{name}.png"))).unwrap();
        assert_eq!((plot.width(), plot.height()), (1800, 1000), "{name}");
        // Not a blank page: many non-white pixels (lines, labels, legend).
        let inked = plot
            .to_rgb8()
            .pixels()
            .filter(|p| p.0 != [255, 255, 255])
            .count();
        assert!(inked > 20_000, "{name}: {inked}");
    }
    let b = run(&dir, "b");
    for file in ["contact_sheet.png", "preview.gif", "plots/joint_angles.png"] {
        assert!(
            std::fs::read(a.join(file)).unwrap() == std::fs::read(b.join(file)).unwrap(),
            "{file} differs between two runs"
        );
    }
}

#[test]
fn mp4_without_ffmpeg_fails_before_any_work() {
    let dir = Scratch::new("previews-mp4");
    let scene = dir.file("clip.yaml", SCENE);
    let empty = dir.path("bin");
    std::fs::create_dir_all(&empty).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args([
            scene.as_os_str(),
            "-o".as_ref(),
            dir.path("frames").as_os_str(),
            "--mp4".as_ref(),
        ])
        .env("PATH", &empty)
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ffmpeg, which is not on the PATH"), "{err}");
    assert!(!dir.path("frames").exists());
}

#[test]
fn the_legend_sits_in_the_lower_right_corner_and_nowhere_else() {
    let dir = Scratch::new("previews-legend");
    let scene = dir.file(
        "clip.yaml",
        "duration: 0.1\nfps: 10\nresolution: [640, 360]\nmsaa: 1\nmuscle_color: force\n",
    );
    let render = |name: &str, extra: &[&str]| {
        let frames = dir.path(name);
        let mut args: Vec<&Path> = vec![&scene, Path::new("-o"), &frames, Path::new("-q")];
        args.extend(extra.iter().map(Path::new));
        hand_render_ok(&args);
        image::open(frames.join("frame_0001.png"))
            .unwrap()
            .to_rgba8()
    };
    let plain = render("plain", &[]);
    let legend = render("legend", &["--legend"]);
    let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0, 0));
    for (x, y, p) in legend.enumerate_pixels() {
        if p != plain.get_pixel(x, y) {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
    }
    // A 179 x 39 panel 8 pixels from the right and bottom edges.
    assert!(lo.0 >= 640 - 8 - 179 && lo.1 >= 360 - 8 - 39, "{lo:?}");
    assert!(hi.0 < 640 - 8 && hi.1 < 360 - 8, "{hi:?}");
    // Its bar runs from the map's low end to its high end (slate blue to red, in sRGB).
    let row = 360 - 8 - 39 + 19;
    let left = legend.get_pixel(640 - 8 - 179 + 6, row);
    let right = legend.get_pixel(640 - 8 - 8, row);
    assert!(
        left[2] > left[0] && right[0] > 200 && right[2] < 60,
        "{left:?} {right:?}"
    );
}
