//! The pose part of a scene file: keyframed target poses (`poses`), a captured joint-angle
//! track (`poses_from`), and the scene's own named poses (`named_poses`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use hand_model::Model;
use hand_model::diagnostic::{InputError, InputErrorKind, SourcePos, quote, read_text, suggestion};
use hand_model::poses::{JointAngles, NamedPose, PoseLibrary, check_joint_angle, pose_from_map};
use hand_sim::{PoseTargets, TargetTrack};
use serde::Deserialize;
use serde_saphyr::Spanned;

/// How far outside a joint's range a captured angle may lie (degrees) before it is an error:
/// the simulator's joint limits give under load, so its own telemetry passes them too
/// (measured on the shipped scenes: 4.1 degrees at `wrist.abduction` in
/// `wrist-abduct-adduct.yaml` on the thesis hand, 2.1 at `ring.cmc` on the 25-degree hand).
/// Such angles are clamped into the range.
pub const CAPTURE_RANGE_TOLERANCE_DEG: f32 = 5.0;

/// One pose keyframe as written: `{t, pose, joints}`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseKey {
    t: Spanned<f64>,
    #[serde(default)]
    pose: Option<Spanned<PoseName>>,
    #[serde(default)]
    joints: Option<JointAngles>,
}

/// A keyframe's `pose`: the name of a pose. Joint angles written there instead are refused
/// with a pointer to `joints`, where they go.
#[derive(Debug)]
struct PoseName(String);

impl<'de> Deserialize<'de> for PoseName {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Name;
        impl<'de> serde::de::Visitor<'de> for Name {
            type Value = PoseName;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("the name of a pose (joint angles go under `joints:`)")
            }
            fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<PoseName, E> {
                Ok(PoseName(name.to_owned()))
            }
            // A plain scalar is a name whatever YAML reads it as (the lookup says if it is
            // unknown).
            fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<PoseName, E> {
                Ok(PoseName(v.to_string()))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<PoseName, E> {
                Ok(PoseName(v.to_string()))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<PoseName, E> {
                Ok(PoseName(v.to_string()))
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<PoseName, E> {
                Ok(PoseName(v.to_string()))
            }
        }
        deserializer.deserialize_any(Name)
    }
}

/// The pose keys of a scene file, as written.
#[derive(Debug, Default)]
pub struct PoseEntries {
    /// `poses: [{t, pose, joints}, ...]`
    pub poses: Option<Spanned<Vec<PoseKey>>>,
    /// `poses_from: captured.csv`
    pub poses_from: Option<Spanned<String>>,
    /// `named_poses: {name: {joint: degrees}}`
    pub named_poses: Option<HashMap<Spanned<String>, JointAngles>>,
}

impl PoseEntries {
    /// The joint targets the scene keys, if any, checked against `model`, and the joints a
    /// `poses_from` track has no column for (held at rest); `file` is the scene file (a CSV
    /// is read relative to it).
    pub fn targets(
        self,
        file: &Path,
        duration: f64,
        model: &Model,
    ) -> Result<(Option<PoseTargets>, Vec<String>), InputError> {
        let err =
            |at: SourcePos, field: &str, message: String| InputError::new(file, at, field, message);
        if self.poses.is_none() && self.poses_from.is_none() && self.named_poses.is_none() {
            return Ok((None, Vec::new()));
        }
        let mut library = PoseLibrary::built_in(model)?;
        let mut named: Vec<_> = self.named_poses.iter().flatten().collect();
        named.sort_by_key(|(name, _)| (name.referenced.line(), name.referenced.column()));
        for (name, joints) in named {
            let field = format!("named_poses.{}", quote(&name.value));
            if library.get(&name.value).is_some() {
                return Err(err(
                    SourcePos::of(name),
                    &field,
                    format!(
                        "`{}` is a built-in pose (`hand-render poses` lists them), and a scene \
                         does not replace those: give yours another name",
                        quote(&name.value)
                    ),
                )
                .kind(InputErrorKind::DuplicateName));
            }
            library.insert(pose_from_map(file, &field, &name.value, joints, model)?);
        }
        match (self.poses, self.poses_from) {
            (Some(_), Some(csv)) => Err(err(
                SourcePos::of(&csv),
                "poses_from",
                "give either `poses` keyframes or a `poses_from` track, not both".into(),
            )),
            (Some(keys), None) => {
                keyframed(file, &keys, duration, &library, model).map(|t| (Some(t), Vec::new()))
            }
            (None, Some(csv)) => captured(&captured_path(file, &csv.value), model)
                .map(|(t, resting)| (Some(t), resting)),
            (None, None) => Ok((None, Vec::new())),
        }
    }
}

/// The file `poses_from: name` in the scene file `file` names: relative to the scene file.
pub fn captured_path(file: &Path, name: &str) -> PathBuf {
    file.parent().unwrap_or(Path::new(".")).join(name)
}

/// The library's pose `name` that keyframe `field` asks for, or an error at the name (for a
/// pose that does not fit it, naming `model`).
fn named_pose<'a>(
    file: &Path,
    field: &str,
    name: &Spanned<PoseName>,
    library: &'a PoseLibrary,
    model: &Model,
) -> Result<&'a NamedPose, InputError> {
    let pose = library.get(&name.value.0).ok_or_else(|| {
        InputError::new(
            file,
            SourcePos::of(name),
            format!("{field}.pose"),
            format!(
                "unknown pose `{}`{}; `hand-render poses` lists them",
                quote(&name.value.0),
                suggestion(&name.value.0, library.names())
            ),
        )
        .kind(InputErrorKind::UnknownName)
    })?;
    pose.map_err(|why| {
        InputError::new(
            file,
            SourcePos::of(name),
            format!("{field}.pose"),
            format!(
                "pose `{}` does not fit the model `{}`: {why}",
                name.value.0,
                quote(&model.name)
            ),
        )
        .kind(InputErrorKind::Invalid)
    })
}

/// Minimum-jerk tracks through the keyframes: each key's targets are its `pose` (else the
/// previous key's targets; before the first, rest) with its `joints` on top. A
/// `free_unless_posed` joint that no key's pose or `joints` names has no track.
fn keyframed(
    file: &Path,
    keys: &Spanned<Vec<PoseKey>>,
    duration: f64,
    library: &PoseLibrary,
    model: &Model,
) -> Result<PoseTargets, InputError> {
    if keys.value.is_empty() {
        return Err(InputError::new(
            file,
            SourcePos::of(keys),
            "poses",
            "needs at least one keyframe {t, pose, joints}",
        ));
    }
    let mut current = vec![0.0f32; model.dof()];
    let mut tracks: Vec<Vec<(f64, f32)>> = vec![Vec::new(); model.dof()];
    let mut named = vec![false; model.dof()];
    let mut previous: Option<f64> = None;
    for (i, key) in keys.value.iter().enumerate() {
        let field = format!("poses[{i}]");
        let t = key.t.value;
        if !(t.is_finite() && (0.0..=duration).contains(&t)) {
            return Err(InputError::new(
                file,
                SourcePos::of(&key.t),
                format!("{field}.t"),
                format!("time {t} is outside the scene: give seconds in [0, {duration}]"),
            )
            .kind(InputErrorKind::OutOfRange));
        }
        if let Some(p) = previous.filter(|p| t <= *p) {
            return Err(InputError::new(
                file,
                SourcePos::of(&key.t),
                format!("{field}.t"),
                format!(
                    "time {t} is not after the previous keyframe's {p}: keyframes must be in time order"
                ),
            ));
        }
        previous = Some(t);
        if let Some(name) = &key.pose {
            let pose = named_pose(file, &field, name, library, model)?;
            current.clone_from(&pose.angles_deg);
            for (n, &by_pose) in named.iter_mut().zip(&pose.named) {
                *n |= by_pose;
            }
        }
        let mut joints: Vec<_> = key.joints.iter().flatten().collect();
        joints.sort_by_key(|(j, _)| (j.referenced.line(), j.referenced.column()));
        for (joint, angle) in joints {
            let at = check_joint_angle(
                file,
                &format!("{field}.joints"),
                &joint.value,
                SourcePos::of(joint),
                angle.value,
                SourcePos::of(angle),
                model,
            )?;
            current[at.index()] = angle.value;
            named[at.index()] = true;
        }
        for (track, q) in tracks.iter_mut().zip(&current) {
            track.push((t, q.to_radians()));
        }
    }
    Ok(PoseTargets {
        joints: tracks
            .into_iter()
            .zip(model.joints())
            .zip(named)
            .map(|((keys, (_, joint)), named)| {
                joint
                    .is_tracked(named)
                    .then(|| TargetTrack::minimum_jerk(keys))
            })
            .collect(),
        ..PoseTargets::default()
    })
}

/// Telemetry columns that a captured track may carry and that are not targets.
fn is_other_telemetry_column(name: &str) -> bool {
    name == "frame"
        || ["target.", "l.", "a.", "f.", "tip."]
            .iter()
            .any(|p| name.starts_with(p))
}

/// A cell of a CSV as written: trimmed, and unquoted as spreadsheet exports quote.
fn unquote(cell: &str) -> &str {
    cell.trim().trim_matches('"').trim()
}

/// An error at a CSV `line` and character `column` (both 1-based).
fn cell_error(path: &Path, line: usize, column: usize, field: &str, message: String) -> InputError {
    let at = SourcePos {
        line: line as u64,
        column: column as u64,
    };
    InputError::new(path, at, field, message)
}

/// What each column of a captured track's header holds.
struct Header {
    /// Each column's name.
    names: Vec<String>,
    /// Each column's joint (`Model::joints` order), `None` for the others.
    joints: Vec<Option<usize>>,
    /// The `t` column.
    time: usize,
}

impl Header {
    /// Reads the header line: `t`, `q.<joint>` columns and telemetry's other columns.
    fn parse(path: &Path, line: &str, model: &Model) -> Result<Self, InputError> {
        let mut header = Header {
            names: Vec::new(),
            joints: Vec::new(),
            time: usize::MAX,
        };
        let mut seen: HashMap<&str, usize> = HashMap::new();
        for (c, (column, raw)) in cells(line).enumerate() {
            let name = unquote(raw);
            if let Some(first) = seen.insert(name, c) {
                return Err(cell_error(
                    path,
                    1,
                    column,
                    &quote(name),
                    format!(
                        "column `{}` is given twice (columns {} and {}): keep one",
                        quote(name),
                        first + 1,
                        c + 1
                    ),
                )
                .kind(InputErrorKind::DuplicateField));
            }
            let joint = if name == "t" {
                header.time = c;
                None
            } else if let Some(joint) = name.strip_prefix("q.") {
                let index = model
                    .joints()
                    .position(|(_, j)| j.name == joint)
                    .ok_or_else(|| {
                        let names = model.joints().map(|(_, j)| j.name.as_str());
                        cell_error(
                            path,
                            1,
                            column,
                            &quote(name),
                            format!(
                                "unknown joint `{}`{}",
                                quote(joint),
                                suggestion(joint, names)
                            ),
                        )
                        .kind(InputErrorKind::UnknownName)
                    })?;
                Some(index)
            } else if is_other_telemetry_column(name) {
                None
            } else {
                return Err(cell_error(
                    path,
                    1,
                    column,
                    &quote(name),
                    format!("unknown column `{}`: use `t` and `q.<joint>` (degrees); telemetry's other columns are ignored", quote(name)),
                )
                .kind(InputErrorKind::UnknownField));
            };
            header.names.push(name.to_string());
            header.joints.push(joint);
        }
        if header.time == usize::MAX {
            return Err(cell_error(
                path,
                1,
                1,
                "t",
                "no `t` column: the header needs `t` (seconds) and `q.<joint>` columns".into(),
            )
            .kind(InputErrorKind::MissingField));
        }
        Ok(header)
    }
}

/// Monotone-cubic tracks through a CSV of `t` and `q.<joint>` columns (degrees): the
/// telemetry format, so one run's telemetry, a data glove or a motion-capture export can
/// drive a scene. Joints without a column stay at rest (a `free_unless_posed` one is left
/// free).
fn captured(path: &Path, model: &Model) -> Result<(PoseTargets, Vec<String>), InputError> {
    captured_track_and_gaps(path, &read_text(path, "captured track")?, model)
}

/// The targets of a captured track's `text` (read from `path`, which errors name), checked
/// against `model`: what `poses_from` reads, and what the fuzzers feed.
pub fn captured_track(path: &Path, text: &str, model: &Model) -> Result<PoseTargets, InputError> {
    captured_track_and_gaps(path, text, model).map(|(targets, _)| targets)
}

/// [`captured_track`], and the joints the track has no column for, which it holds at rest (a
/// track from a model with fewer joints: the thesis hand's on the 25-degree hand).
fn captured_track_and_gaps(
    path: &Path,
    text: &str,
    model: &Model,
) -> Result<(PoseTargets, Vec<String>), InputError> {
    // Spreadsheet exports may start with a byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(cell_error(
            path,
            1,
            1,
            "",
            "the file is empty: it needs a header `t,q.<joint>,...` and rows".into(),
        ));
    };
    let mut reader = TrackReader::new(path, Header::parse(path, header, model)?, model);
    for (row, line) in lines {
        reader.row(row + 1, line)?;
    }
    reader.finish(model)
}

/// The cells of a CSV line, each with the 1-based character column it starts at.
fn cells(line: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut column = 1;
    line.split(',').map(move |cell| {
        let at = column;
        column += cell.chars().count() + 1;
        (at, cell)
    })
}

/// A captured track being read row by row: its header, and each joint's keys so far.
struct TrackReader<'a> {
    path: &'a Path,
    header: Header,
    /// Each joint's name and range (degrees), `Model::joints` order.
    joints: Vec<(&'a str, [f32; 2])>,
    /// Each joint's keys: time (s), angle (radians).
    tracks: Vec<Vec<(f64, f32)>>,
    last_time: Option<f64>,
    /// Scratch: the row's values, per column (0 where not read).
    values: Vec<f64>,
}

impl<'a> TrackReader<'a> {
    fn new(path: &'a Path, header: Header, model: &'a Model) -> Self {
        Self {
            path,
            values: Vec::with_capacity(header.names.len()),
            header,
            joints: model
                .joints()
                .map(|(_, j)| (j.name.as_str(), j.range_deg))
                .collect(),
            tracks: vec![Vec::new(); model.dof()],
            last_time: None,
        }
    }

    /// Reads row `line` (at 1-based `line_no`): its numbers, its time after the last, and
    /// each joint's angle within the joint's range.
    fn row(&mut self, line_no: usize, line: &str) -> Result<(), InputError> {
        let (path, header) = (self.path, &self.header);
        let count = line.split(',').count();
        if count != header.names.len() {
            return Err(cell_error(
                path,
                line_no,
                1,
                "",
                format!("row has {} cells, the header {}", count, header.names.len()),
            ));
        }
        self.values.clear();
        for (c, (column, cell)) in cells(line).enumerate() {
            let wanted = c == header.time || header.joints[c].is_some();
            let value = if wanted {
                let text = unquote(cell);
                text.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        cell_error(
                            path,
                            line_no,
                            column,
                            &quote(&header.names[c]),
                            format!("`{}` is not a number", quote(text)),
                        )
                        .kind(InputErrorKind::Type)
                    })?
            } else {
                0.0
            };
            self.values.push(value);
        }
        let t = self.values[header.time];
        if let Some(last) = self.last_time.filter(|last| t <= *last) {
            return Err(cell_error(
                path,
                line_no,
                1,
                "t",
                format!(
                    "time {t} is not after the previous row's {last}: rows must be in time order"
                ),
            )
            .kind(InputErrorKind::OutOfRange));
        }
        self.last_time = Some(t);
        for (c, joint) in header.joints.iter().enumerate() {
            let Some(j) = *joint else { continue };
            let q = self.values[c] as f32;
            let (name, [lo, hi]) = self.joints[j];
            if q < lo - CAPTURE_RANGE_TOLERANCE_DEG || q > hi + CAPTURE_RANGE_TOLERANCE_DEG {
                return Err(cell_error(
                    path,
                    line_no,
                    1,
                    &format!("q.{name}"),
                    format!(
                        "{q} degrees is outside the range of `{name}`: give degrees in [{lo}, {hi}]"
                    ),
                )
                .kind(InputErrorKind::OutOfRange));
            }
            self.tracks[j].push((t, q.clamp(lo, hi).to_radians()));
        }
        Ok(())
    }

    /// The targets: a monotone cubic through each joint's keys (rest where it has none, or
    /// no track for a `free_unless_posed` joint), and the joints held at rest for want of a
    /// column.
    fn finish(self, model: &Model) -> Result<(PoseTargets, Vec<String>), InputError> {
        if self.last_time.is_none() {
            return Err(cell_error(
                self.path,
                1,
                1,
                "",
                "the file has a header but no rows".into(),
            ));
        }
        let mut resting = Vec::new();
        let joints = self
            .tracks
            .into_iter()
            .zip(model.joints())
            .map(|(keys, (_, joint))| {
                let named = !keys.is_empty();
                if !named && joint.is_tracked(false) {
                    resting.push(joint.name.clone());
                }
                let keys = if named { keys } else { vec![(0.0, 0.0)] };
                joint
                    .is_tracked(named)
                    .then(|| TargetTrack::monotone_cubic(keys))
            })
            .collect();
        let targets = PoseTargets {
            joints,
            ..PoseTargets::default()
        };
        Ok((targets, resting))
    }
}
