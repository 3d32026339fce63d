//! `hand-render compare`: FLIP perceptual differences between two PNGs or two frame
//! directories, for golden-image checks in CI.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use hand_output::file::OutputFile;
use hand_output::frame_writer::encode_png;

/// FLIP's viewing condition: a 0.7 m distance from a 0.7 m wide 3840-pixel monitor, the
/// metric's default (about 67 pixels per degree).
const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

/// The FLIP error of one pair of images.
pub struct FlipResult {
    /// Mean error over the image (0 = identical, 1 = as different as can be).
    pub mean: f32,
    /// The 99th percentile of the per-pixel error.
    pub p99: f32,
    /// The error map as a heat map (RGB8).
    pub heat_map: image::RgbImage,
}

/// Compares two images of the same size with FLIP; alpha is composited over black first.
pub fn flip(reference: &image::RgbaImage, test: &image::RgbaImage) -> Result<FlipResult> {
    if reference.dimensions() != test.dimensions() {
        bail!(
            "the images differ in size: {}x{} against {}x{}",
            reference.width(),
            reference.height(),
            test.width(),
            test.height()
        );
    }
    let rgb = |img: &image::RgbaImage| -> Vec<u8> {
        img.pixels()
            .flat_map(|p| {
                let a = u16::from(p[3]);
                [0, 1, 2].map(|c| (u16::from(p[c]) * a / 255) as u8)
            })
            .collect()
    };
    let (w, h) = reference.dimensions();
    let error = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(test)),
        PIXELS_PER_DEGREE,
    );
    let mut pool = nv_flip::FlipPool::from_image(&error);
    let heat = error.apply_color_lut(&nv_flip::magma_lut());
    Ok(FlipResult {
        mean: pool.mean(),
        p99: pool.get_percentile(0.99, true),
        heat_map: image::RgbImage::from_raw(w, h, heat.to_vec()).context("heat map size")?,
    })
}

/// The PNG names in a directory, sorted.
fn png_names(dir: &Path) -> Result<Vec<std::ffi::OsString>> {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.file_name()))
        .filter(|n| n.to_string_lossy().ends_with(".png"))
        .collect();
    names.sort();
    Ok(names)
}

/// What to compare: (reference, test) pairs, and the test directory's PNGs that the
/// reference lacks.
struct Plan {
    pairs: Vec<(PathBuf, PathBuf)>,
    extra: Vec<String>,
}

/// The PNG pairs to compare: the two files, or the files of the same name in two
/// directories.
fn pairs(reference: &Path, test: &Path) -> Result<Plan> {
    if reference.is_dir() != test.is_dir() {
        bail!("compare two PNG files or two directories, not one of each");
    }
    if !reference.is_dir() {
        return Ok(Plan {
            pairs: vec![(reference.to_path_buf(), test.to_path_buf())],
            extra: vec![],
        });
    }
    let names = png_names(reference)?;
    if names.is_empty() {
        bail!("{} holds no PNG frames", reference.display());
    }
    let mut out = Vec::with_capacity(names.len());
    for name in &names {
        let t = test.join(name);
        if !t.is_file() {
            bail!("{} has no {}", test.display(), name.to_string_lossy());
        }
        out.push((reference.join(name), t));
    }
    let extra = png_names(test)?
        .into_iter()
        .filter(|n| !names.contains(n))
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    Ok(Plan { pairs: out, extra })
}

/// Fails before any comparison when `--diff` names an image being compared (the heat map
/// would replace it) or standard output (where the report goes), or cannot be written.
fn check_diff_path(path: &Path, pairs: &[(PathBuf, PathBuf)]) -> Result<()> {
    if hand_output::file::destination(path)? == hand_output::file::Destination::Descriptor(1) {
        bail!(
            "--diff {}: the report goes to standard output; give the heat map a file name",
            path.display()
        );
    }
    hand_output::file::check_destination("--diff", path)?;
    let inputs: Vec<(String, PathBuf)> = pairs
        .iter()
        .flat_map(|(r, t)| {
            [
                ("a reference image".to_string(), r.clone()),
                ("a test image".to_string(), t.clone()),
            ]
        })
        .collect();
    crate::pipeline::overwrite_guard::check(&[("--diff", path)], &inputs, None)
}

/// The thresholds a comparison passes within.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// The largest mean FLIP error of a frame.
    pub max_mean: f32,
    /// The largest 99th-percentile FLIP error of a frame, if bounded.
    pub max_p99: Option<f32>,
}

impl Limits {
    fn pass(&self, r: &FlipResult) -> bool {
        r.mean <= self.max_mean && self.max_p99.is_none_or(|p| r.p99 <= p)
    }
}

/// Runs the comparison: exit 0 within `limits`, 1 beyond them or when the test directory
/// holds frames the reference lacks; bad input is an error (exit 2).
pub fn run(
    reference: &Path,
    test: &Path,
    limits: Limits,
    diff: Option<&Path>,
    out: &mut impl Write,
) -> Result<ExitCode> {
    let mut worst: Option<(f32, image::RgbImage)> = None;
    let mut failed = 0;
    let Plan { pairs, extra } = pairs(reference, test)?;
    if let Some(path) = diff {
        check_diff_path(path, &pairs)?;
    }
    for (r, t) in &pairs {
        let result = flip(
            &hand_output::png_file::read(r)?,
            &hand_output::png_file::read(t)?,
        )
        .with_context(|| format!("comparing {} with {}", r.display(), t.display()))?;
        let pass = limits.pass(&result);
        failed += usize::from(!pass);
        let name = r.file_name().map_or_else(
            || r.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        writeln!(
            out,
            "{name}: mean {:.5} p99 {:.5} {}",
            result.mean,
            result.p99,
            if pass { "ok" } else { "DIFFERS" }
        )?;
        if worst.as_ref().is_none_or(|(m, _)| result.mean > *m) {
            worst = Some((result.mean, result.heat_map));
        }
    }
    for name in &extra {
        writeln!(out, "{name}: EXTRA (not in the reference)")?;
    }
    if let (Some(path), Some((_, heat))) = (diff, worst) {
        let rgba = image::DynamicImage::ImageRgb8(heat).to_rgba8();
        let bytes = encode_png(path, rgba.as_raw(), rgba.width(), rgba.height())?;
        let mut file = OutputFile::create(path)?;
        file.write_all(&bytes)?;
        file.commit()?;
    }
    let p99 = limits
        .max_p99
        .map_or(String::new(), |p| format!(" and p99 {p}"));
    writeln!(
        out,
        "{} of {} frames within mean {}{p99}{}",
        pairs.len() - failed,
        pairs.len(),
        limits.max_mean,
        if extra.is_empty() {
            String::new()
        } else {
            format!("; {} extra frames in {}", extra.len(), test.display())
        }
    )?;
    Ok(if failed == 0 && extra.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
