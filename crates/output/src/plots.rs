//! `--plots`: `plots/joint_angles.png`, `plots/muscle_lengths.png` and
//! `plots/activations.png` beside the frames, one line per joint or muscle against time, with
//! a legend and axis labels in units; pose targets dashed beside the actual angles.

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use hand_model::Model;
use plotters::prelude::*;

use crate::export::Recording;
use crate::font::FAMILY;

/// A plot's size (pixels).
const SIZE: (u32, u32) = (1600, 900);

/// One line: its name, points `(t, value)`, whether dashed, its colour index.
struct Line {
    name: String,
    points: Vec<(f32, f32)>,
    dashed: bool,
    colour: usize,
}

/// The directory beside the frames that holds the plots.
pub const PLOTS_DIR: &str = "plots";
/// The plots' file names in [`PLOTS_DIR`]: joint angles, muscle lengths, activations.
pub const PLOT_NAMES: [&str; 3] = ["joint_angles.png", "muscle_lengths.png", "activations.png"];

/// Writes the three plots of `recording` into `dir/plots/`.
pub fn write(dir: &Path, model: &Model, recording: &Recording) -> Result<()> {
    crate::font::register()?;
    let out = dir.join(PLOTS_DIR);
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let frames = &recording.frames;
    let mut angles = Vec::new();
    for (j, (_, joint)) in model.joints().enumerate() {
        let series = |f: &dyn Fn(&crate::export::RecordedFrame) -> Option<f32>| {
            frames
                .iter()
                .filter_map(|r| {
                    f(r).filter(|v| v.is_finite())
                        .map(|v| (r.time, v.to_degrees()))
                })
                .collect::<Vec<_>>()
        };
        angles.push(Line {
            name: joint.name.clone(),
            points: series(&|r| r.joint_angles.get(j).copied()),
            dashed: false,
            colour: j,
        });
        let targets = series(&|r| r.targets.as_ref().and_then(|t| t.get(j).copied()));
        if !targets.is_empty() {
            angles.push(Line {
                name: format!("{} target", joint.name),
                points: targets,
                dashed: true,
                colour: j,
            });
        }
    }
    let muscles = |value: &dyn Fn(&crate::export::RecordedFrame, usize) -> f32| {
        model
            .muscles
            .iter()
            .enumerate()
            .map(|(i, m)| Line {
                name: m.id.clone(),
                points: frames.iter().map(|r| (r.time, value(r, i))).collect(),
                dashed: false,
                colour: i,
            })
            .collect::<Vec<_>>()
    };
    plot(
        &out.join(PLOT_NAMES[0]),
        "Joint angles",
        "angle (degrees, + = flexion or radial deviation)",
        &angles,
    )?;
    plot(
        &out.join(PLOT_NAMES[1]),
        "Muscle lengths",
        "length (mm)",
        &muscles(&|r, i| r.lengths[i]),
    )?;
    plot(
        &out.join(PLOT_NAMES[2]),
        "Activations",
        "activation (0-1)",
        &muscles(&|r, i| r.activations[i]),
    )
}

/// Draws `lines` against time into a PNG at `path`.
fn plot(path: &Path, title: &str, y_label: &str, lines: &[Line]) -> Result<()> {
    let (mut t1, mut lo, mut hi) = (0.0f32, f32::MAX, f32::MIN);
    for (t, v) in lines.iter().flat_map(|l| &l.points) {
        t1 = t1.max(*t);
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if lo > hi {
        (lo, hi) = (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-3);
    let mut pixels = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        let draw = |e: &dyn std::fmt::Display| anyhow!("drawing {}: {e}", path.display());
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FAMILY, 32))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0f32..t1.max(1e-3), (lo - pad)..(hi + pad))
            .map_err(|e| draw(&e))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(y_label)
            .label_style((FAMILY, 18))
            .draw()
            .map_err(|e| draw(&e))?;
        for line in lines {
            let colour = Palette99::pick(line.colour).to_rgba();
            let style = ShapeStyle::from(colour).stroke_width(2);
            let series = if line.dashed {
                chart.draw_series(DashedLineSeries::new(
                    line.points.iter().copied(),
                    8,
                    6,
                    style,
                ))
            } else {
                chart.draw_series(LineSeries::new(line.points.iter().copied(), style))
            }
            .map_err(|e| draw(&e))?;
            series
                .label(line.name.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 14))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| draw(&e))?;
        root.present().map_err(|e| draw(&e))?;
    }
    crate::frame_writer::write_rgb_png(path, &pixels, SIZE.0, SIZE.1)
}
