//! Scene files: the YAML activation timeline and simulation settings, validated against the
//! model before any work starts.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;
use hand_model::Model;
use hand_model::diagnostic::{InputError, SourcePos, parse_yaml, suggestion};
use hand_sim::{SimOptions, Timeline, Track};
use serde::Deserialize;
use serde_saphyr::Spanned;

use crate::scene_render::{CameraEntry, RenderEntries, RenderPlan};

/// Keyframes of one muscle or group: `[[time s, activation], ...]`.
type Keyframes = Spanned<Vec<Spanned<[f32; 2]>>>;

/// The scene file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    duration: Spanned<f32>,
    #[serde(default)]
    fps: Option<Spanned<f32>>,
    #[serde(default)]
    activations: Option<HashMap<Spanned<String>, Keyframes>>,
    #[serde(default)]
    locked: Option<Vec<Spanned<String>>>,
    #[serde(default)]
    gravity: Option<Spanned<[f32; 3]>>,
    #[serde(default)]
    activation_dynamics: bool,
    #[serde(default)]
    collisions: bool,
    #[serde(default)]
    resolution: Option<Spanned<[u32; 2]>>,
    #[serde(default)]
    msaa: Option<Spanned<u32>>,
    #[serde(default)]
    background: Option<Spanned<String>>,
    #[serde(default)]
    camera: Option<Spanned<CameraEntry>>,
}

/// A validated scene.
#[derive(Debug)]
pub struct Scene {
    /// Length of the clip (s).
    pub duration: f32,
    /// Every muscle's excitation over time.
    pub timeline: Timeline,
    /// How the hand is simulated.
    pub options: SimOptions,
    /// How it is drawn.
    pub render: RenderPlan,
}

impl Scene {
    /// The number of frames: one at t = 0 and one per 1/fps up to the duration.
    pub fn frame_count(&self) -> usize {
        (self.duration * self.options.fps).round() as usize + 1
    }

    /// Reads and validates a scene file against `model`.
    pub fn load(path: &Path, model: &Model) -> Result<Self, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            InputError::new(
                path,
                SourcePos::default(),
                "",
                format!("cannot read the scene file: {e}"),
            )
        })?;
        Self::parse(path, &text, model)
    }

    /// Validates scene `text` (read from `path`) against `model`.
    pub fn parse(path: &Path, text: &str, model: &Model) -> Result<Self, InputError> {
        let raw: SceneFile = parse_yaml(path, text)?;
        let err =
            |at: SourcePos, field: &str, message: String| InputError::new(path, at, field, message);
        let duration = raw.duration.value;
        if !(duration.is_finite() && duration > 0.0) {
            return Err(err(
                SourcePos::of(&raw.duration),
                "duration",
                format!("{duration} is not a duration: give a positive number of seconds"),
            ));
        }
        let fps = match &raw.fps {
            Some(f) if !(f.value.is_finite() && f.value > 0.0 && f.value <= 1000.0) => {
                return Err(err(
                    SourcePos::of(f),
                    "fps",
                    format!(
                        "{} is not a frame rate: give frames per second in (0, 1000]",
                        f.value
                    ),
                ));
            }
            Some(f) => f.value,
            None => 24.0,
        };
        let mut timeline = Timeline::new(model.muscles.len());
        let mut entries: Vec<_> = raw.activations.iter().flatten().collect();
        // File order, so the first error reported is the first in the file. A muscle named
        // directly overrides its groups whatever the order (see `Timeline`).
        entries.sort_by_key(|(name, _)| (name.referenced.line(), name.referenced.column()));
        for (name, keys) in entries {
            let field = format!("activations.{}", name.value);
            let track = track(path, &field, keys, duration)?;
            if let Some(m) = model.muscle(&name.value) {
                timeline.set_direct(m, track);
            } else if let Some(g) = model.group(&name.value) {
                for &m in &g.muscles {
                    timeline.add_group(m, track.clone());
                }
            } else {
                let names = model
                    .muscles
                    .iter()
                    .map(|m| m.id.as_str())
                    .chain(model.groups.iter().map(|g| g.name.as_str()));
                return Err(err(
                    SourcePos::of(name),
                    &field,
                    format!(
                        "unknown muscle or group `{}`{}; `hand-render muscles` lists them",
                        name.value,
                        suggestion(&name.value, names)
                    ),
                ));
            }
        }
        let mut locked = Vec::new();
        for (i, joint) in raw.locked.iter().flatten().enumerate() {
            if model.joint(&joint.value).is_none() {
                let names = model.joints().map(|(_, j)| j.name.as_str());
                return Err(err(
                    SourcePos::of(joint),
                    &format!("locked[{i}]"),
                    format!(
                        "unknown joint `{}`{}",
                        joint.value,
                        suggestion(&joint.value, names)
                    ),
                ));
            }
            locked.push(joint.value.clone());
        }
        let gravity = match &raw.gravity {
            Some(g) if !Vec3::from(g.value).is_finite() => {
                return Err(err(
                    SourcePos::of(g),
                    "gravity",
                    "give an acceleration [x, y, z] in mm/s^2 of finite numbers".into(),
                ));
            }
            Some(g) => Vec3::from(g.value),
            None => Vec3::ZERO,
        };
        let render = RenderEntries {
            resolution: raw.resolution,
            msaa: raw.msaa,
            background: raw.background,
            camera: raw.camera,
        }
        .plan(duration, &|at, field, message| err(at, field, message))?;
        Ok(Scene {
            render,
            duration,
            timeline,
            options: SimOptions {
                fps,
                gravity,
                activation_dynamics: raw.activation_dynamics,
                locked,
                collisions: raw.collisions,
            },
        })
    }
}

/// One keyframe list, checked: non-empty, times in [0, duration] and not decreasing,
/// activations in [0, 1].
fn track(path: &Path, field: &str, keys: &Keyframes, duration: f32) -> Result<Track, InputError> {
    if keys.value.is_empty() {
        return Err(InputError::new(
            path,
            SourcePos::of(keys),
            field,
            "needs at least one keyframe [time, activation]",
        ));
    }
    let mut previous = 0.0f32;
    let mut out = Vec::with_capacity(keys.value.len());
    for (i, key) in keys.value.iter().enumerate() {
        let [t, a] = key.value;
        let at = SourcePos::of(key);
        let field = format!("{field}[{i}]");
        if !(t.is_finite() && (0.0..=duration).contains(&t)) {
            return Err(InputError::new(
                path,
                at,
                field,
                format!("time {t} is outside the scene: give seconds in [0, {duration}]"),
            ));
        }
        if t < previous {
            return Err(InputError::new(
                path,
                at,
                field,
                format!(
                    "time {t} comes before the previous keyframe's {previous}: keyframes must be in time order"
                ),
            ));
        }
        if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
            return Err(InputError::new(
                path,
                at,
                field,
                format!("activation {a} is outside [0, 1]"),
            ));
        }
        previous = t;
        out.push((t, a));
    }
    Ok(Track::new(out))
}
