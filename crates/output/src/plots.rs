//! `--plots`: `plots/joint_angles.png`, `plots/muscle_lengths.png` and
//! `plots/activations.png` beside the frames, each as small multiples: one panel per digit
//! and one for the wrist and forearm (and one per other prefix a model's names use), every
//! line of a panel in its own colour, its legend beside the panel's data, never over it; pose
//! targets dashed beside the actual angles, in the plot and in the legend alike.

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use hand_model::{Model, MuscleId};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::export::{RecordedFrame, Recording};
use crate::font::FAMILY;

/// A plot's size (pixels).
const SIZE: (u32, u32) = (1800, 1000);

/// The panels' columns; rows follow from the number of panels.
const COLUMNS: usize = 3;

/// The share of a panel's width its legend takes, to the right of the data.
const LEGEND_SHARE: f64 = 0.3;

/// Colours within a panel, told apart by colour-blind readers too (Okabe and Ito 2008's
/// palette without its yellow, which is faint on white, and with black): a panel holds at
/// most seven lines of the thesis hand.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// The digits, in the order their panels appear, before the wrist and forearm's.
const DIGITS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

/// The panel of the wrist and the forearm.
const WRIST_PANEL: &str = "wrist and forearm";

/// One line: its name, points `(t, value)`, whether dashed, its colour in its panel.
struct Line {
    name: String,
    points: Vec<(f32, f32)>,
    dashed: bool,
    colour: usize,
}

/// One panel: a title and its lines.
struct Panel {
    title: String,
    lines: Vec<Line>,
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
    plot(
        &out.join(PLOT_NAMES[0]),
        "Joint angles",
        "angle (degrees, + = flexion or radial deviation)",
        &angle_panels(model, frames),
    )?;
    let muscles = |value: &dyn Fn(&RecordedFrame, MuscleId) -> f32| {
        let mut panels = Vec::new();
        for m in model.muscle_ids() {
            let points = frames.iter().map(|r| (r.time, value(r, m))).collect();
            add_line(
                &mut panels,
                &muscle_panel(model, m),
                model.muscles[m].id.clone(),
                points,
                false,
            );
        }
        panels
    };
    plot(
        &out.join(PLOT_NAMES[1]),
        "Muscle lengths",
        "length (mm)",
        &muscles(&|r, m| r.lengths[m.index()]),
    )?;
    plot(
        &out.join(PLOT_NAMES[2]),
        "Activations",
        "activation (0-1)",
        &muscles(&|r, m| r.activations[m.index()]),
    )
}

/// Every joint's angle (degrees), and its target where the scene keys poses, by panel.
fn angle_panels(model: &Model, frames: &[RecordedFrame]) -> Vec<Panel> {
    let mut panels = Vec::new();
    for (j, joint) in model.joints() {
        let series = |f: &dyn Fn(&RecordedFrame) -> Option<f32>| {
            frames
                .iter()
                .filter_map(|r| {
                    f(r).filter(|v| v.is_finite())
                        .map(|v| (r.time, v.to_degrees()))
                })
                .collect::<Vec<_>>()
        };
        let panel = panel_of(&joint.name);
        let actual = series(&|r| r.joint_angles.get(j.index()).copied());
        add_line(&mut panels, &panel, joint.name.clone(), actual, false);
        let targets = series(&|r| r.targets.as_ref().and_then(|t| t.get(j.index()).copied()));
        if !targets.is_empty() {
            add_line(
                &mut panels,
                &panel,
                format!("{} target", joint.name),
                targets,
                true,
            );
        }
    }
    panels
}

/// Adds a line to the panel titled `title` (made after the others when new); a target line
/// takes the colour of the line before it, the joint it is the target of.
fn add_line(
    panels: &mut Vec<Panel>,
    title: &str,
    name: String,
    points: Vec<(f32, f32)>,
    dashed: bool,
) {
    let index = match panels.iter().position(|p| p.title == title) {
        Some(i) => i,
        None => {
            panels.push(Panel {
                title: title.to_owned(),
                lines: Vec::new(),
            });
            panels.len() - 1
        }
    };
    let lines = &mut panels[index].lines;
    let solid = lines.iter().filter(|l| !l.dashed).count();
    let colour = if dashed {
        solid.saturating_sub(1)
    } else {
        solid
    };
    lines.push(Line {
        name,
        points,
        dashed,
        colour,
    });
    panels.sort_by_key(|p| panel_rank(&p.title));
}

/// Where a panel comes: the digits in order, then the wrist and forearm, then the rest.
fn panel_rank(title: &str) -> usize {
    DIGITS
        .iter()
        .position(|d| *d == title)
        .unwrap_or(if title == WRIST_PANEL {
            DIGITS.len()
        } else {
            DIGITS.len() + 1
        })
}

/// The panel of a joint or group name: its prefix before the first dot, the wrist and
/// forearm's together.
fn panel_of(name: &str) -> String {
    match name.split('.').next().unwrap_or(name) {
        "wrist" | "forearm" => WRIST_PANEL.to_owned(),
        prefix => prefix.to_owned(),
    }
}

/// A muscle's panel: the first digit any of its groups names (a finger's flexor that also
/// flexes the wrist is the finger's), else the wrist and forearm's, else `other`.
fn muscle_panel(model: &Model, muscle: MuscleId) -> String {
    let groups: Vec<String> = model
        .groups_of(muscle)
        .iter()
        .map(|g| panel_of(g))
        .collect();
    groups
        .iter()
        .find(|g| DIGITS.contains(&g.as_str()))
        .or_else(|| groups.iter().find(|g| *g == WRIST_PANEL))
        .cloned()
        .unwrap_or_else(|| "other".to_owned())
}

/// Draws `panels` against time into a PNG at `path`, on one value range.
fn plot(path: &Path, title: &str, y_label: &str, panels: &[Panel]) -> Result<()> {
    let (mut t1, mut lo, mut hi) = (0.0f32, f32::MAX, f32::MIN);
    for (t, v) in panels.iter().flat_map(|p| &p.lines).flat_map(|l| &l.points) {
        t1 = t1.max(*t);
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if lo > hi {
        (lo, hi) = (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-3);
    let range = (t1.max(1e-3), (lo - pad, hi + pad));
    let mut pixels = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let draw = |e: &dyn std::fmt::Display| anyhow!("drawing {}: {e}", path.display());
        let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        let root = root.titled(title, (FAMILY, 32)).map_err(|e| draw(&e))?;
        let rows = panels.len().div_ceil(COLUMNS).max(1);
        for (panel, area) in panels.iter().zip(root.split_evenly((rows, COLUMNS))) {
            draw_panel(&area, panel, y_label, range).map_err(|e| draw(&e))?;
        }
        root.present().map_err(|e| draw(&e))?;
    }
    crate::frame_writer::write_rgb_png(path, &pixels, SIZE.0, SIZE.1)
}

/// One panel: its data on the left, its legend on the right.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    y_label: &str,
    (t1, (lo, hi)): (f32, (f32, f32)),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let width = area.dim_in_pixel().0;
    let (data, legend) = area.split_horizontally(((1.0 - LEGEND_SHARE) * f64::from(width)) as u32);
    let mut chart = ChartBuilder::on(&data)
        .caption(&panel.title, (FAMILY, 22))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0f32..t1, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_label)
        .label_style((FAMILY, 13))
        .max_light_lines(2)
        .draw()?;
    for line in &panel.lines {
        let style = ShapeStyle::from(PALETTE[line.colour % PALETTE.len()]).stroke_width(2);
        if line.dashed {
            chart.draw_series(DashedLineSeries::new(
                line.points.iter().copied(),
                8,
                6,
                style,
            ))?;
        } else {
            chart.draw_series(LineSeries::new(line.points.iter().copied(), style))?;
        }
    }
    for (k, line) in panel.lines.iter().enumerate() {
        let y = 44 + 20 * k as i32;
        let style = ShapeStyle::from(PALETTE[line.colour % PALETTE.len()]).stroke_width(2);
        let segments: &[(i32, i32)] = if line.dashed {
            &[(4, 11), (17, 24)]
        } else {
            &[(4, 24)]
        };
        for &(a, b) in segments {
            legend.draw(&PathElement::new([(a, y), (b, y)], style))?;
        }
        legend.draw(&Text::new(line.name.as_str(), (30, y - 7), (FAMILY, 14)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_hold_each_digit_with_distinct_colours_and_targets_beside_their_joints() {
        let model = hand_model::thesis_model().unwrap();
        let frame = RecordedFrame {
            joint_angles: vec![0.0; model.dof()],
            targets: Some(vec![0.0; model.dof()]),
            ..Default::default()
        };
        let panels = angle_panels(&model, &[frame]);
        let titles: Vec<&str> = panels.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(
            titles,
            ["thumb", "index", "middle", "ring", "little", WRIST_PANEL]
        );
        assert_eq!(
            panels.iter().map(|p| p.lines.len()).sum::<usize>(),
            2 * model.dof()
        );
        for panel in &panels {
            let solid: Vec<usize> = panel
                .lines
                .iter()
                .filter(|l| !l.dashed)
                .map(|l| l.colour)
                .collect();
            let mut distinct = solid.clone();
            distinct.sort_unstable();
            distinct.dedup();
            assert_eq!(distinct, solid, "{}", panel.title);
            assert!(solid.len() <= PALETTE.len(), "{}", panel.title);
            for pair in panel.lines.chunks(2) {
                assert_eq!(pair[1].name, format!("{} target", pair[0].name));
                assert_eq!(pair[1].colour, pair[0].colour);
            }
        }
        // Every muscle lands in a panel of its own digit, or the wrist's.
        let panel = |id: &str| muscle_panel(&model, model.muscle(id).unwrap());
        assert_eq!(panel("mla011d"), "index");
        assert_eq!(panel("mla007"), "thumb");
        assert_eq!(panel("mla004"), WRIST_PANEL);
        for m in model.muscle_ids() {
            assert_ne!(muscle_panel(&model, m), "other", "{}", model.muscles[m].id);
        }
    }
}
