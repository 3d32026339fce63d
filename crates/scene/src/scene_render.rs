//! The render part of a scene file: image size, samples, background and camera.

use crate::muscle_color::MuscleColor;
use glam::Vec3;
use hand_draw::{
    Background, Camera, CameraTrack, DEFAULT_SKIN_COLOR, Framing, Preset, RenderSettings, SkinMode,
};
use hand_model::MAX_COORDINATE_MM;
use hand_model::diagnostic::{InputError, SourcePos, quote, quoted_list};
use serde::Deserialize;
use serde_saphyr::Spanned;

/// `camera:` as written: a preset name, an explicit camera, or keyframes of either. Told apart
/// by the YAML node's kind (scalar, list, mapping), so that an error inside one names its field
/// instead of "no variant matched".
#[derive(Debug)]
pub enum CameraEntry {
    /// `camera: dorsal`
    Preset(String),
    /// `camera: [{t: 0, preset: radial}, {t: 2, eye: [...], target: [...]}]`
    Keys(Vec<CameraKey>),
    /// `camera: {eye: [...], target: [...], up: [...], fov: 30}`
    Explicit(ExplicitCamera),
}

impl<'de> Deserialize<'de> for CameraEntry {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct EntryVisitor;

        impl<'de> serde::de::Visitor<'de> for EntryVisitor {
            type Value = CameraEntry;

            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a camera preset name, an explicit camera {eye, target, up, fov}, or a list of keyframes")
            }

            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CameraEntry, E> {
                Ok(CameraEntry::Preset(v.to_string()))
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<CameraEntry, A::Error> {
                Deserialize::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(CameraEntry::Keys)
            }

            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<CameraEntry, A::Error> {
                Deserialize::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(CameraEntry::Explicit)
            }
        }

        deserializer.deserialize_any(EntryVisitor)
    }
}

/// An explicit camera.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplicitCamera {
    eye: [f32; 3],
    target: [f32; 3],
    #[serde(default)]
    up: Option<[f32; 3]>,
    #[serde(default)]
    fov: Option<f32>,
}

/// One camera keyframe: a time and a preset or an explicit camera.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraKey {
    t: f32,
    #[serde(default)]
    preset: Option<String>,
    #[serde(default)]
    eye: Option<[f32; 3]>,
    #[serde(default)]
    target: Option<[f32; 3]>,
    #[serde(default)]
    up: Option<[f32; 3]>,
    #[serde(default)]
    fov: Option<f32>,
}

/// What the preset cameras frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FramingChoice {
    /// The hand and the wrist over the whole clip, the forearm cut by the frame (default).
    #[default]
    Hand,
    /// The whole model at rest, forearm included.
    Arm,
    /// A camera that moves with the hand, so that every frame's hand is centred and fills
    /// the frame (`hand_draw::follow`).
    Follow,
}

/// A camera before the model's framing is known.
#[derive(Clone, Debug, PartialEq)]
enum CameraChoice {
    Preset(Preset),
    Explicit(Camera),
}

/// The validated render settings of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderPlan {
    /// Image size, samples, background.
    pub settings: RenderSettings,
    /// Where `resolution` was written (for limits only the adapter knows).
    pub resolution_at: SourcePos,
    /// Where `skin` was written (the model must have a skin for it).
    pub skin_at: SourcePos,
    /// What the preset cameras frame.
    pub framing: FramingChoice,
    /// What the muscles' colours show.
    pub muscle_color: MuscleColor,
    cameras: Vec<(f32, CameraChoice)>,
}

/// The render keys of a scene file, listed once: expands to `$then! { $($before)* keys }`,
/// each key as `/// doc` `name: Type,` (written `name: Type` in the scene, every key optional),
/// for the scene file's struct and [`RenderEntries`] to build their fields from.
macro_rules! with_render_keys {
    ($then:ident ! { $($before:tt)* }) => {
        $then! { $($before)*
            /// `resolution: [w, h]`
            resolution: [u32; 2],
            /// `msaa: 1 | 4`
            msaa: u32,
            /// `background: "#rrggbb" | transparent`
            background: String,
            /// `camera: ...`
            camera: $crate::scene_render::CameraEntry,
            /// `framing: hand | follow | arm`
            framing: String,
            /// `muscle_color: activation | force | length | anatomy`
            muscle_color: String,
            /// `shadows: on | off`
            shadows: String,
            /// `skin: off | opaque | translucent`
            skin: String,
            /// `skin_color: "#rrggbb"`
            skin_color: String,
            /// `floor: off | shadow`
            floor: String,
        }
    };
}
pub(crate) use with_render_keys;

macro_rules! render_entries {
    ($($(#[$doc:meta])* $key:ident: $ty:ty,)*) => {
        /// The render keys of a scene file, as written.
        #[derive(Debug, Default)]
        pub struct RenderEntries {
            $($(#[$doc])* pub $key: Option<Spanned<$ty>>,)*
        }
    };
}
with_render_keys!(render_entries! {});

/// The value of the keyword field `field`: `default` when absent, the named one of `choices`,
/// or an error at it saying it is not a `what` and to use `valid`.
fn keyword<T: Copy>(
    entry: &Option<Spanned<String>>,
    field: &str,
    default: T,
    choices: &[(&str, T)],
    what: &str,
    valid: &str,
    err: &dyn Fn(SourcePos, &str, String) -> InputError,
) -> Result<T, InputError> {
    let Some(entry) = entry else {
        return Ok(default);
    };
    choices
        .iter()
        .find(|(name, _)| *name == entry.value)
        .map(|(_, value)| *value)
        .ok_or_else(|| {
            err(
                SourcePos::of(entry),
                field,
                format!("`{}` is not a {what}: use {valid}", quote(&entry.value)),
            )
        })
}

/// The default background: a dark slate, sRGB.
const DEFAULT_BACKGROUND: [u8; 3] = [0x1e, 0x22, 0x28];

/// The image keys, validated: its size, where the size was written, samples and background.
struct Image {
    width: u32,
    height: u32,
    resolution_at: SourcePos,
    msaa: u32,
    background: Background,
}

/// The look keys, validated.
struct Look {
    shadows: bool,
    skin: SkinMode,
    skin_color: [u8; 3],
    floor: bool,
}

/// Builds an error at a position for a field.
type ErrorAt<'a> = &'a dyn Fn(SourcePos, &str, String) -> InputError;

impl RenderEntries {
    /// Validates the render keys; `err` builds an error at a position for a field.
    pub fn plan(self, duration: f32, err: ErrorAt) -> Result<RenderPlan, InputError> {
        let image = self.image(err)?;
        let framing = keyword(
            &self.framing,
            "framing",
            FramingChoice::Hand,
            &[
                ("hand", FramingChoice::Hand),
                ("follow", FramingChoice::Follow),
                ("arm", FramingChoice::Arm),
            ],
            "framing",
            "`hand` (the hand and wrist over the whole clip, the default), `follow` (a camera \
             that moves with the hand and keeps it filling the frame) or `arm` (the whole model)",
            err,
        )?;
        let muscle_color = keyword(
            &self.muscle_color,
            "muscle_color",
            MuscleColor::Activation,
            &[
                ("activation", MuscleColor::Activation),
                ("force", MuscleColor::Force),
                ("length", MuscleColor::Length),
                ("anatomy", MuscleColor::Anatomy),
            ],
            "muscle colouring",
            "`activation` (the default), `force` (tension as a fraction of peak force), \
             `length` (strain from rest) or `anatomy` (red-brown bellies, pale tendons)",
            err,
        )?;
        let look = self.look(err)?;
        let cameras = match self.camera {
            None => vec![(0.0, CameraChoice::Preset(Preset::ThreeQuarter))],
            Some(c) => {
                let at = SourcePos::of(&c);
                cameras(c.value, duration).map_err(|(field, message)| err(at, &field, message))?
            }
        };
        Ok(RenderPlan {
            settings: RenderSettings {
                width: image.width,
                height: image.height,
                msaa: image.msaa,
                background: image.background,
                shadows: look.shadows,
                skin: look.skin,
                skin_color: look.skin_color,
                floor: look.floor,
            },
            resolution_at: image.resolution_at,
            skin_at: self.skin.as_ref().map(SourcePos::of).unwrap_or_default(),
            framing,
            muscle_color,
            cameras,
        })
    }

    /// `resolution`, `msaa` and `background`.
    fn image(&self, err: ErrorAt) -> Result<Image, InputError> {
        let (resolution_at, [width, height]) = match &self.resolution {
            Some(r) => (SourcePos::of(r), r.value),
            None => (SourcePos::default(), [1280, 720]),
        };
        if width == 0 || height == 0 {
            return Err(err(
                resolution_at,
                "resolution",
                format!(
                    "[{width}, {height}] has a zero side: give [width, height] in pixels, e.g. [1280, 720]"
                ),
            ));
        }
        let msaa = match &self.msaa {
            Some(m) if m.value != 1 && m.value != 4 => {
                return Err(err(
                    SourcePos::of(m),
                    "msaa",
                    format!("{} samples are not offered: use 1 or 4", m.value),
                ));
            }
            Some(m) => m.value,
            None => 4,
        };
        let background = match &self.background {
            Some(b) => parse_background(&b.value).ok_or_else(|| {
                err(
                    SourcePos::of(b),
                    "background",
                    format!(
                        "`{}` is not a colour: use \"#rrggbb\" (quoted) or transparent",
                        quote(&b.value)
                    ),
                )
            })?,
            None => Background::Color(DEFAULT_BACKGROUND),
        };
        Ok(Image {
            width,
            height,
            resolution_at,
            msaa,
            background,
        })
    }

    /// `shadows`, `skin`, `skin_color` and `floor`.
    fn look(&self, err: ErrorAt) -> Result<Look, InputError> {
        let shadows = keyword(
            &self.shadows,
            "shadows",
            false,
            &[("on", true), ("off", false)],
            "shadow setting",
            "`on` (the key light casts soft shadows) or `off` (the default)",
            err,
        )?;
        let skin = keyword(
            &self.skin,
            "skin",
            SkinMode::Off,
            &[
                ("off", SkinMode::Off),
                ("opaque", SkinMode::Opaque),
                ("translucent", SkinMode::Translucent),
            ],
            "skin setting",
            "`off` (the default: bones and muscles alone), `opaque` or `translucent` (the \
             anatomy shows through)",
            err,
        )?;
        let skin_color = match &self.skin_color {
            Some(c) => match parse_background(&c.value) {
                Some(Background::Color(rgb)) => rgb,
                _ => {
                    return Err(err(
                        SourcePos::of(c),
                        "skin_color",
                        format!(
                            "`{}` is not a colour: use \"#rrggbb\" (quoted), e.g. \"#d9b098\"",
                            quote(&c.value)
                        ),
                    ));
                }
            },
            None => DEFAULT_SKIN_COLOR,
        };
        let floor = keyword(
            &self.floor,
            "floor",
            false,
            &[("off", false), ("shadow", true)],
            "floor setting",
            "`off` (the default) or `shadow` (a floor behind the hand that shows only its \
             shadow, which needs `shadows: on`)",
            err,
        )?;
        if let (true, false, Some(f)) = (floor, shadows, &self.floor) {
            return Err(err(
                SourcePos::of(f),
                "floor",
                "`shadow` catches the key light's shadow: add `shadows: on` to the scene".into(),
            ));
        }
        Ok(Look {
            shadows,
            skin,
            skin_color,
            floor,
        })
    }
}

impl RenderPlan {
    /// Whether any camera key is a preset (which the framing places).
    pub fn uses_presets(&self) -> bool {
        self.cameras
            .iter()
            .any(|(_, c)| matches!(c, CameraChoice::Preset(_)))
    }

    /// The camera track once the model's framing is known.
    pub fn camera_track(&self, framing: &Framing) -> CameraTrack {
        let aspect = self.settings.width as f32 / self.settings.height as f32;
        CameraTrack::new(
            self.cameras
                .iter()
                .map(|(t, c)| {
                    let camera = match c {
                        CameraChoice::Preset(p) => framing.camera(*p, aspect),
                        CameraChoice::Explicit(c) => *c,
                    };
                    (*t, camera)
                })
                .collect(),
        )
    }
}

fn parse_background(text: &str) -> Option<Background> {
    if text == "transparent" {
        return Some(Background::Transparent);
    }
    let hex = text.strip_prefix('#')?;
    if hex.len() != 6 || !hex.is_ascii() {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    Some(Background::Color([byte(0)?, byte(2)?, byte(4)?]))
}

fn preset(name: &str, field: &str) -> Result<Preset, (String, String)> {
    Preset::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|(n, _)| *n).collect();
        (
            field.to_string(),
            format!(
                "unknown camera preset `{}`: use {}",
                quote(name),
                quoted_list(&names)
            ),
        )
    })
}

fn explicit(
    eye: [f32; 3],
    target: [f32; 3],
    up: Option<[f32; 3]>,
    fov: Option<f32>,
    field: &str,
) -> Result<Camera, (String, String)> {
    let (eye, target) = (Vec3::from(eye), Vec3::from(target));
    let up = up.map_or(Vec3::Z, Vec3::from);
    let fov_deg = fov.unwrap_or(hand_draw::camera::PRESET_FOV_DEG);
    for (name, point) in [("eye", eye), ("target", target)] {
        if !hand_model::within_bounds(point) {
            return Err((
                format!("{field}.{name}"),
                format!(
                    "must be a point [x, y, z] of finite numbers within ±{MAX_COORDINATE_MM} mm, \
                     as the model's are"
                ),
            ));
        }
    }
    if eye.distance(target) <= 1e-3 {
        return Err((
            field.into(),
            "eye and target must be two different points".into(),
        ));
    }
    if !(up.is_finite() && up.cross(target - eye).length() > 1e-6) {
        return Err((
            field.into(),
            "up must be a direction not along the line of sight".into(),
        ));
    }
    if !(fov_deg > 1.0 && fov_deg < 170.0) {
        return Err((
            format!("{field}.fov"),
            format!("{fov_deg} is not a field of view: give degrees between 1 and 170"),
        ));
    }
    Ok(Camera {
        eye,
        target,
        up: up.normalize(),
        fov_deg,
    })
}

fn cameras(
    entry: CameraEntry,
    duration: f32,
) -> Result<Vec<(f32, CameraChoice)>, (String, String)> {
    Ok(match entry {
        CameraEntry::Preset(name) => vec![(0.0, CameraChoice::Preset(preset(&name, "camera")?))],
        CameraEntry::Explicit(c) => vec![(
            0.0,
            CameraChoice::Explicit(explicit(c.eye, c.target, c.up, c.fov, "camera")?),
        )],
        CameraEntry::Keys(keys) => {
            if keys.is_empty() {
                return Err(("camera".into(), "needs at least one keyframe".into()));
            }
            let mut out: Vec<(f32, CameraChoice)> = Vec::with_capacity(keys.len());
            for (i, k) in keys.into_iter().enumerate() {
                let field = format!("camera[{i}]");
                if !(k.t.is_finite() && (0.0..=duration).contains(&k.t)) {
                    return Err((
                        format!("{field}.t"),
                        format!(
                            "time {} is outside the scene: give seconds in [0, {duration}]",
                            k.t
                        ),
                    ));
                }
                if let Some((previous, _)) = out.last().filter(|(t, _)| k.t <= *t) {
                    return Err((
                        format!("{field}.t"),
                        format!(
                            "time {} is not after the previous keyframe's {previous}: keyframes \
                             must be in time order, one per time",
                            k.t
                        ),
                    ));
                }
                let choice = match (k.preset, k.eye, k.target) {
                    (Some(name), None, None) => CameraChoice::Preset(preset(&name, &field)?),
                    (None, Some(eye), Some(target)) => {
                        CameraChoice::Explicit(explicit(eye, target, k.up, k.fov, &field)?)
                    }
                    _ => {
                        return Err((
                            field,
                            "give either `preset` or both `eye` and `target`".into(),
                        ));
                    }
                };
                out.push((k.t, choice));
            }
            out
        }
    })
}
