//! Scene files: the YAML activation timeline and simulation settings, validated against the
//! model before any work starts.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::Vec3;
use hand_draw::SkinMode;
use hand_model::diagnostic::{
    InputError, InputErrorKind, SourcePos, parse_yaml, quote, read_text, suggestion,
};
use hand_model::poses::JointAngles;
use hand_model::{Model, Side};
use hand_sim::{PoseTargets, SimOptions, TargetTrack, Timeline, Track};
use serde::Deserialize;
use serde_saphyr::Spanned;

use crate::scene_poses::{PoseEntries, PoseKey};
use crate::scene_render::{RenderEntries, RenderPlan, with_render_keys};

/// Keyframes of one muscle or group: `[[time s, activation], ...]`.
type Keyframes = Spanned<Vec<Spanned<[f32; 2]>>>;

/// Defines the scene file as written: the keys below, with the render keys that
/// [`with_render_keys`] lists among them, and the move of the render keys into a [`RenderEntries`].
macro_rules! scene_file {
    ($($(#[$doc:meta])* $key:ident: $ty:ty,)*) => {
        /// The scene file as written.
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        struct SceneFile {
            duration: Spanned<f64>,
            #[serde(default)]
            fps: Option<Spanned<f64>>,
            #[serde(default)]
            activations: Option<HashMap<Spanned<String>, Keyframes>>,
            #[serde(default)]
            locked: Option<Vec<Spanned<String>>>,
            #[serde(default)]
            hold: Option<Spanned<Vec<Spanned<String>>>>,
            #[serde(default)]
            gravity: Option<Spanned<[f32; 3]>>,
            #[serde(default)]
            activation_dynamics: bool,
            #[serde(default)]
            collisions: bool,
            /// Read on its own before the rest, by [`model_key`]: the rest is checked against
            /// the model it names. Here only its type is checked.
            #[serde(default, rename = "model")]
            _model: Option<String>,
            /// Read on its own too, by [`hand_key`]; here only its type is checked.
            #[serde(default, rename = "hand")]
            _hand: Option<String>,
            // The render keys sit here, so that an unknown key's list of valid ones keeps
            // this order.
            $($(#[$doc])* #[serde(default)] $key: Option<Spanned<$ty>>,)*
            #[serde(default)]
            poses: Option<Spanned<Vec<PoseKey>>>,
            #[serde(default)]
            poses_from: Option<Spanned<String>>,
            #[serde(default)]
            named_poses: Option<HashMap<Spanned<String>, JointAngles>>,
        }

        impl SceneFile {
            /// Moves the render keys out, leaving `None`.
            fn take_render_entries(&mut self) -> RenderEntries {
                RenderEntries {
                    $($key: self.$key.take(),)*
                }
            }
        }
    };
}
with_render_keys!(scene_file! {});

/// The most frames one scene may ask for: a million (11.6 hours at 24 fps), so a typo in
/// `duration` or `fps` fails at once instead of starting a render that never ends.
pub const MAX_FRAMES: u64 = 1_000_000;

/// The longest scene (s): one hour of simulated time, about a minute of simulation (144
/// physics steps a second at about 0.12 ms each).
pub const MAX_DURATION_S: f64 = 3600.0;

/// The strongest gravity a scene may set: 100 g (mm/s^2). Well past anything a hand meets
/// (a fighter pilot's 9 g, a crash's tens of g), and below the accelerations that overwhelm
/// the muscles' and joints' forces and make the simulation meaningless.
pub const MAX_GRAVITY_MM_S2: f32 = 100.0 * 9806.65;

/// The highest frame rate a scene may set (frames/s).
pub const MAX_FPS: f64 = 1000.0;

/// A validated scene.
#[derive(Debug)]
pub struct Scene {
    /// Length of the clip (s).
    pub duration: f64,
    /// Every muscle's excitation over time.
    pub timeline: Timeline,
    /// How the hand is simulated.
    pub options: SimOptions,
    /// How it is drawn.
    pub render: RenderPlan,
    /// Target joint angles over time, when the scene keys poses or holds joints (`hold`):
    /// the controller then drives every muscle `activations` leaves alone.
    pub targets: Option<PoseTargets>,
    /// The captured track `poses_from` names, when it names one (a run must not write it).
    pub poses_from: Option<PathBuf>,
    /// The model's joints that track has no column for, which stay at rest (a track of the
    /// thesis hand driving the 25-degree hand): a run says which.
    pub resting_joints: Vec<String>,
}

/// The model a scene names with its `model` key: a built-in name (`thesis`, `hand25`) or a
/// model file, relative to the scene's directory; where in the scene it is written.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelKey {
    /// The name as written.
    pub name: String,
    /// Where it is written.
    pub at: SourcePos,
}

/// The scene's `model` key, if it has one: read on its own, before the model that the rest
/// of the scene is checked against is chosen. A scene this reading cannot make out (not
/// YAML, or a `model` that is not a string) gives none: [`Scene::parse`] then says what is
/// wrong, as precisely as it does for every other key.
pub fn model_key(path: &Path, text: &str) -> Option<ModelKey> {
    #[derive(Deserialize)]
    struct OnlyModel {
        #[serde(default)]
        model: Option<Spanned<String>>,
    }
    let only: OnlyModel = parse_yaml(path, text).ok()?;
    only.model.map(|m| ModelKey {
        at: SourcePos::of(&m),
        name: m.value,
    })
}

/// The scene's `hand` key: `left` (the default, the model as written) or `right` (its mirror
/// image); an error naming the line and listing the choices for anything else. Read on its
/// own, like [`model_key`], before the scene is checked against the model; a scene this
/// reading cannot make out gives none, and [`Scene::parse`] says what is wrong.
pub fn hand_key(path: &Path, text: &str) -> Result<Option<Side>, InputError> {
    #[derive(Deserialize)]
    struct OnlyHand {
        #[serde(default)]
        hand: Option<Spanned<String>>,
    }
    let Ok(only) = parse_yaml::<OnlyHand>(path, text) else {
        return Ok(None);
    };
    let Some(hand) = only.hand else {
        return Ok(None);
    };
    hand.value.parse().map(Some).map_err(|()| {
        InputError::new(
            path,
            SourcePos::of(&hand),
            "hand",
            format!(
                "`{}` is not a hand: give one of {}",
                quote(&hand.value),
                Side::ALL.map(|side| format!("`{side}`")).join(", ")
            ),
        )
        .kind(InputErrorKind::UnknownName)
    })
}

impl Scene {
    /// The number of frames: one at t = 0 and one per 1/fps up to the duration (at most
    /// [`MAX_FRAMES`], checked on loading).
    pub fn frame_count(&self) -> usize {
        frame_count(self.duration, self.options.fps) as usize
    }

    /// Reads and validates a scene file against `model`.
    pub fn load(path: &Path, model: &Model) -> Result<Self, InputError> {
        Self::parse(path, &read_text(path, "scene file")?, model)
    }

    /// Validates scene `text` (read from `path`) against `model`.
    pub fn parse(path: &Path, text: &str, model: &Model) -> Result<Self, InputError> {
        let mut raw: SceneFile = parse_yaml(path, text)?;
        let err =
            |at: SourcePos, field: &str, message: String| InputError::new(path, at, field, message);
        let (duration, fps) = clip_timing(&raw, &err)?;
        let duration_f32 = duration as f32;
        let timeline = timeline(path, raw.activations.as_ref(), duration_f32, model)?;
        let locked = joint_list(raw.locked.as_deref(), "locked", model, &err)?;
        let gravity = gravity(raw.gravity.as_ref(), &err)?;
        let render = raw
            .take_render_entries()
            .plan(duration_f32, &|at, field, message| err(at, field, message))?;
        if render.settings.skin != SkinMode::Off && model.skin.is_none() {
            return Err(err(
                render.skin_at,
                "skin",
                format!(
                    "the model {} names no skin mesh (its `skin:` key): use `skin: off`, or \
                     generate one with `cargo run --release -p hand-tools --bin make-skin`",
                    model.source.display()
                ),
            ));
        }
        let poses_from = raw
            .poses_from
            .as_ref()
            .map(|csv| crate::scene_poses::captured_path(path, &csv.value));
        let (targets, resting_joints) = PoseEntries {
            poses: raw.poses,
            poses_from: raw.poses_from,
            named_poses: raw.named_poses,
        }
        .targets(path, duration, model)?;
        let targets = match targets {
            Some(posed) => match &raw.hold {
                Some(hold) => {
                    return Err(err(
                        SourcePos::of(hold),
                        "hold",
                        "`hold` is for scenes keyed by activations: with `poses` or `poses_from`, the controller already holds at rest every joint the poses leave out".into(),
                    ));
                }
                None => Some(posed),
            },
            None => held_joints(raw.hold.as_ref(), &locked, model, &err)?,
        };
        Ok(Scene {
            render,
            targets,
            poses_from,
            resting_joints,
            duration,
            timeline,
            options: SimOptions {
                fps,
                gravity,
                activation_dynamics: raw.activation_dynamics,
                locked,
                collisions: raw.collisions,
                // The binary adds the pulps from the model's skin, which a scene does not load.
                soft_tissue: Vec::new(),
            },
        })
    }
}

/// The builder of an error at a position for a field, as [`Scene::parse`] makes them.
type ErrorAt<'a> = dyn Fn(SourcePos, &str, String) -> InputError + 'a;

/// The clip's duration and frame rate, checked against their limits and [`MAX_FRAMES`].
fn clip_timing(raw: &SceneFile, err: &ErrorAt) -> Result<(f64, f64), InputError> {
    let duration = raw.duration.value;
    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION_S) {
        return Err(err(
            SourcePos::of(&raw.duration),
            "duration",
            format!(
                "{duration} is not a duration: give a number of seconds in (0, {MAX_DURATION_S}]"
            ),
        )
        .kind(InputErrorKind::OutOfRange));
    }
    let fps = match &raw.fps {
        Some(f) if !(f.value.is_finite() && f.value > 0.0 && f.value <= MAX_FPS) => {
            return Err(err(
                SourcePos::of(f),
                "fps",
                format!(
                    "{} is not a frame rate: give frames per second in (0, {MAX_FPS}]",
                    f.value
                ),
            )
            .kind(InputErrorKind::OutOfRange));
        }
        Some(f) => f.value,
        None => 24.0,
    };
    let frames = frame_count(duration, fps);
    if frames > MAX_FRAMES {
        let at = raw
            .fps
            .as_ref()
            .map_or(SourcePos::of(&raw.duration), SourcePos::of);
        return Err(err(
                at,
                "duration",
                format!(
                    "duration {duration} s at {fps} fps asks for {frames} frames; at most {MAX_FRAMES} are allowed: shorten the clip or lower fps"
                ),
            )
            .kind(InputErrorKind::Limit));
    }
    Ok((duration, fps))
}

/// Every muscle's excitation over time from `activations` (muscles and groups by name).
fn timeline(
    path: &Path,
    activations: Option<&HashMap<Spanned<String>, Keyframes>>,
    duration_f32: f32,
    model: &Model,
) -> Result<Timeline, InputError> {
    let err =
        |at: SourcePos, field: &str, message: String| InputError::new(path, at, field, message);
    let mut timeline = Timeline::new(model.muscles.len());
    let mut entries: Vec<_> = activations.into_iter().flatten().collect();
    // File order, so the first error reported is the first in the file. A muscle named
    // directly overrides its groups whatever the order (see `Timeline`).
    entries.sort_by_key(|(name, _)| (name.referenced.line(), name.referenced.column()));
    for (name, keys) in entries {
        let field = format!("activations.{}", quote(&name.value));
        let track = track(path, &field, keys, duration_f32)?;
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
                    quote(&name.value),
                    suggestion(&name.value, names)
                ),
            )
            .kind(InputErrorKind::UnknownName));
        }
    }
    Ok(timeline)
}

/// The targets of a scene keyed by activations: the joints its `hold` lists (else those its
/// model marks `held_in_activation_scenes` and the scene does not lock), or none.
fn held_joints(
    hold: Option<&Spanned<Vec<Spanned<String>>>>,
    locked: &[String],
    model: &Model,
    err: &ErrorAt,
) -> Result<Option<PoseTargets>, InputError> {
    let held = match hold {
        Some(hold) => {
            if let Some((i, joint)) = hold
                .value
                .iter()
                .enumerate()
                .find(|(_, j)| locked.contains(&j.value))
            {
                return Err(err(
                    SourcePos::of(joint),
                    &format!("hold[{i}]"),
                    format!(
                        "`{}` is also `locked`: a locked joint does not move, so there is nothing to hold; keep it in one list",
                        quote(&joint.value)
                    ),
                ));
            }
            joint_list(Some(&hold.value), "hold", model, err)?
        }
        None => model
            .joints()
            .filter(|(_, j)| j.held_in_activation_scenes && !locked.contains(&j.name))
            .map(|(_, j)| j.name.clone())
            .collect(),
    };
    Ok((!held.is_empty()).then(|| holding(&held, model)))
}

/// The targets of a scene keyed by activations that holds `held` (joint names): each held at
/// rest, and the controller keeps off the others.
fn holding(held: &[String], model: &Model) -> PoseTargets {
    PoseTargets {
        joints: model
            .joints()
            .map(|(_, j)| {
                held.contains(&j.name)
                    .then(|| TargetTrack::minimum_jerk(vec![(0.0, 0.0)]))
            })
            .collect(),
        undisturbed: true,
    }
}

/// The joints a list key (`locked`, `hold`) names, each checked against the model.
fn joint_list(
    names: Option<&[Spanned<String>]>,
    key: &str,
    model: &Model,
    err: &ErrorAt,
) -> Result<Vec<String>, InputError> {
    let mut locked = Vec::new();
    for (i, joint) in names.into_iter().flatten().enumerate() {
        if model.joint(&joint.value).is_none() {
            let names = model.joints().map(|(_, j)| j.name.as_str());
            return Err(err(
                SourcePos::of(joint),
                &format!("{key}[{i}]"),
                format!(
                    "unknown joint `{}`{}",
                    quote(&joint.value),
                    suggestion(&joint.value, names)
                ),
            )
            .kind(InputErrorKind::UnknownName));
        }
        locked.push(joint.value.clone());
    }
    Ok(locked)
}

/// The scene's gravity (mm/s^2), zero when not given.
fn gravity(gravity: Option<&Spanned<[f32; 3]>>, err: &ErrorAt) -> Result<Vec3, InputError> {
    let gravity = match gravity {
        Some(g) => {
            let v = Vec3::from(g.value);
            if !(v.is_finite() && v.length() <= MAX_GRAVITY_MM_S2) {
                return Err(err(
                        SourcePos::of(g),
                        "gravity",
                        format!(
                            "give an acceleration [x, y, z] in mm/s^2 of at most {MAX_GRAVITY_MM_S2} (100 g) in magnitude; Earth's is [0, 0, -9810]"
                        ),
                    )
                    .kind(InputErrorKind::OutOfRange));
            }
            v
        }
        None => Vec3::ZERO,
    };
    Ok(gravity)
}

/// One frame at t = 0 and one per 1/fps up to `duration`, counted without overflow.
fn frame_count(duration: f64, fps: f64) -> u64 {
    // Saturates for huge products (f64 to u64 casts clamp).
    (duration * fps).round() as u64 + 1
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
