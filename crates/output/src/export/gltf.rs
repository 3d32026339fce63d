//! `--gltf clip.glb`: the clip as binary glTF 2.0, in the [`ExportFrame`](super::ExportFrame)
//! (the wrist at the origin, +Y along the hand, the palm facing +Z) and in metres, as glTF
//! specifies. One node per rigid body, in the model's hierarchy, each holding its bones'
//! meshes about its own pivot; the muscles' tubes at rest and, when the scene draws a skin,
//! the skin, as meshes skinned to the body nodes (the skin's four influences per vertex are
//! the renderer's; a tube ring follows the bodies its centreline point blends); one animation
//! with a
//! rotation channel per node (and a translation channel where a pivot moves in its parent's
//! frame) sampled at the clip's fps; every muscle's activation per frame in the animation's
//! `extras`.

use std::path::Path;

use anyhow::{Context, Result};
use glam::Vec3;
use hand_draw::geometry::RestTube;
use hand_draw::settings::srgb_to_linear;
use hand_draw::{RenderSettings, SKIN_OPACITY, SkinMode};
use hand_model::{Mesh, Model, Skin};
use serde_json::{Value, json};

use super::{Recording, Skeleton};
use crate::file::OutputFile;

/// Metres per millimetre.
const M_PER_MM: f32 = 0.001;
/// A pivot that moves less than this in its parent's frame over the clip gets no translation
/// channel (m): hinges keep their pivots in place, up to rounding.
const STILL_PIVOT_M: f32 = 1e-5;
/// The bones' base colour (linear RGB, as the renderer draws them).
const BONE_COLOR: [f32; 4] = [0.78, 0.72, 0.58, 1.0];

/// glTF accessor component types.
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
/// glTF buffer view targets: vertex attributes and vertex indices.
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The binary buffer and the JSON views and accessors into it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

/// What an accessor's data is, for its buffer view's `target`.
#[derive(Clone, Copy, PartialEq)]
enum Use {
    /// A vertex attribute.
    Vertices,
    /// Triangle indices.
    Indices,
    /// Anything else (animation keys, matrices): views of these have no target.
    Other,
}

impl Builder {
    /// Appends `data` as a buffer view and an accessor; returns the accessor's index.
    fn accessor(
        &mut self,
        data: &[u8],
        (component, kind, count): (u32, &str, usize),
        bounds: Option<(Vec<f32>, Vec<f32>)>,
        usage: Use,
    ) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut view = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": data.len()});
        match usage {
            Use::Vertices => view["target"] = json!(ARRAY_BUFFER),
            Use::Indices => view["target"] = json!(ELEMENT_ARRAY_BUFFER),
            Use::Other => {}
        }
        self.views.push(view);
        self.bin.extend_from_slice(data);
        let mut accessor = json!({
            "bufferView": self.views.len() - 1,
            "componentType": component,
            "count": count,
            "type": kind,
        });
        if let Some((min, max)) = bounds {
            accessor["min"] = json!(min);
            accessor["max"] = json!(max);
        }
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    fn vec3s(&mut self, v: &[Vec3], usage: Use, bounded: bool) -> usize {
        let flat: Vec<f32> = v.iter().flat_map(|p| p.to_array()).collect();
        let bounds = bounded.then(|| {
            let (lo, hi) = hand_model::mesh::bounds(v.iter().copied());
            (lo.to_array().to_vec(), hi.to_array().to_vec())
        });
        self.accessor(
            bytemuck::cast_slice(&flat),
            (FLOAT, "VEC3", v.len()),
            bounds,
            usage,
        )
    }

    /// A triangle mesh's primitive: positions (m), normals, indices and a material.
    fn primitive(&mut self, positions: &[Vec3], normals: &[Vec3], indices: &[u32]) -> Value {
        let position = self.vec3s(positions, Use::Vertices, true);
        let normal = self.vec3s(normals, Use::Vertices, false);
        let indices = self.accessor(
            bytemuck::cast_slice(indices),
            (UNSIGNED_INT, "SCALAR", indices.len()),
            None,
            Use::Indices,
        );
        json!({"attributes": {"POSITION": position, "NORMAL": normal}, "indices": indices})
    }
}

/// The skin a scene draws, for the export: the bound surface and how it looks.
pub struct SkinExport<'a> {
    /// The skin and its binding.
    pub skin: &'a Skin,
    /// The scene's look (its skin mode and colour).
    pub settings: &'a RenderSettings,
}

/// Writes `recording` of `model` (bones `meshes`, muscles `tubes` at rest, and `skin` when
/// the scene draws one) to `path` as a GLB file.
pub fn write(
    path: &Path,
    model: &Model,
    meshes: &[Mesh],
    tubes: &[RestTube],
    skin: Option<SkinExport>,
    recording: &Recording,
) -> Result<()> {
    let skeleton = Skeleton::of(model).context("cannot export glTF")?;
    let mut b = Builder::default();
    let (mut gltf_meshes, mut nodes) = body_nodes(&mut b, model, meshes, &skeleton);
    let mut roots = skeleton.roots();
    let mut materials = vec![json!({
        "name": "bone",
        "pbrMetallicRoughness": {"baseColorFactor": BONE_COLOR, "metallicFactor": 0.0, "roughnessFactor": 0.7},
    })];
    // Each skinned mesh with its material. A model without muscles has no muscle mesh
    // (glTF allows no empty accessor).
    let mut skinned = Vec::new();
    if !tubes.is_empty() {
        // The renderer's colour of a relaxed muscle: the default look colours muscles by
        // activation, which the animation's `extras` carry.
        let [r, g, bl] = hand_draw::colormap::sequential(0.0);
        let material = json!({
            "name": "muscle",
            "pbrMetallicRoughness": {"baseColorFactor": [r, g, bl, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5},
        });
        skinned.push(("muscles", muscle_mesh(&mut b, tubes, &skeleton), material));
    }
    if let Some(skin) = skin {
        let (mesh, material) = skin_mesh(&mut b, &skin, &skeleton);
        skinned.push(("skin", mesh, material));
    }
    // The skin and the muscles are meshes skinned to the body nodes.
    let skins: Vec<Value> = if skinned.is_empty() {
        Vec::new()
    } else {
        vec![skin_joints(&mut b, &skeleton)]
    };
    for (name, mut mesh, material) in skinned {
        materials.push(material);
        mesh["primitives"][0]["material"] = json!(materials.len() - 1);
        gltf_meshes.push(mesh);
        // A skinned mesh's node transform is ignored: it sits at the scene's root.
        nodes.push(json!({"name": name, "mesh": gltf_meshes.len() - 1, "skin": 0}));
        roots.push(nodes.len() - 1);
    }
    let (samplers, channels) = animation(&mut b, &skeleton, recording);
    let activations: Vec<&Vec<f32>> = recording.frames.iter().map(|f| &f.activations).collect();
    let muscles: Vec<&str> = model.muscles.iter().map(|m| m.id.as_str()).collect();
    let mut root = json!({
        "asset": {"version": "2.0", "generator": format!("hand-render {}", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": "hand", "nodes": roots}],
        "nodes": nodes,
        "meshes": gltf_meshes,
        "materials": materials,
        "animations": [{
            "name": "clip",
            "samplers": samplers,
            "channels": channels,
            "extras": {"fps": recording.fps, "muscles": muscles, "activations": activations},
        }],
        "buffers": [{"byteLength": b.bin.len()}],
        "bufferViews": b.views,
        "accessors": b.accessors,
    });
    if !skins.is_empty() {
        root["skins"] = json!(skins);
    }
    let glb = container(&serde_json::to_vec(&root)?, &b.bin);
    let mut file = OutputFile::create(path)?;
    std::io::Write::write_all(file.writer(), &glb)
        .with_context(|| format!("cannot write {}", file.writing().display()))?;
    file.commit()
}

/// One node per body at its rest offset from its parent (m), with its bones merged into one
/// mesh about its pivot; returns the meshes and the nodes, in body order.
fn body_nodes(
    b: &mut Builder,
    model: &Model,
    meshes: &[Mesh],
    skeleton: &Skeleton,
) -> (Vec<Value>, Vec<Value>) {
    let frame = &skeleton.frame;
    let mut gltf_meshes = Vec::new();
    let mut nodes = Vec::new();
    for (i, (body, pivot)) in model.bodies.iter().zip(&skeleton.pivots).enumerate() {
        let mut merged = Mesh::default();
        for &bone in &body.bones {
            let mesh = &meshes[bone.index()];
            let base = merged.positions.len() as u32;
            merged.positions.extend(
                mesh.positions
                    .iter()
                    .map(|p| (frame.point(*p) - *pivot) * M_PER_MM),
            );
            merged
                .normals
                .extend(mesh.normals.iter().map(|n| frame.direction(*n)));
            merged.indices.extend(mesh.indices.iter().map(|i| i + base));
        }
        let mut node = json!({
            "name": body.name,
            "translation": (skeleton.offset(i) * M_PER_MM).to_array(),
        });
        if !merged.indices.is_empty() {
            let mut primitive = b.primitive(&merged.positions, &merged.normals, &merged.indices);
            primitive["material"] = json!(0);
            gltf_meshes.push(json!({"name": body.name, "primitives": [primitive]}));
            node["mesh"] = json!(gltf_meshes.len() - 1);
        }
        let children = skeleton.children(i);
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        nodes.push(node);
    }
    (gltf_meshes, nodes)
}

/// The glTF skin every skinned mesh uses: joint `k` is body `k`'s node, and its inverse bind
/// matrix undoes the node's rest placement (a translation to its pivot: the nodes carry no
/// rest rotation).
fn skin_joints(b: &mut Builder, skeleton: &Skeleton) -> Value {
    let inverse_binds: Vec<f32> = skeleton
        .pivots
        .iter()
        .flat_map(|p| glam::Mat4::from_translation(-*p * M_PER_MM).to_cols_array())
        .collect();
    let inverse_binds = b.accessor(
        bytemuck::cast_slice(&inverse_binds),
        (FLOAT, "MAT4", skeleton.pivots.len()),
        None,
        Use::Other,
    );
    json!({
        "name": "bodies",
        "joints": (0..skeleton.pivots.len()).collect::<Vec<_>>(),
        "skeleton": skeleton.roots()[0],
        "inverseBindMatrices": inverse_binds,
    })
}

/// A skinned primitive: positions (model coordinates, mm) and normals moved into the export
/// frame, and each vertex's four `(body, weight)` influences.
fn skinned_primitive(
    b: &mut Builder,
    skeleton: &Skeleton,
    (positions, normals, indices): (&[Vec3], &[Vec3], &[u32]),
    influences: &[[(u16, f32); 4]],
) -> Value {
    let frame = &skeleton.frame;
    let positions: Vec<Vec3> = positions
        .iter()
        .map(|p| frame.point(*p) * M_PER_MM)
        .collect();
    let normals: Vec<Vec3> = normals.iter().map(|n| frame.direction(*n)).collect();
    let mut primitive = b.primitive(&positions, &normals, indices);
    // An unused slot names joint 0, as glTF asks of a zero weight.
    let joints: Vec<u16> = influences
        .iter()
        .flat_map(|i| i.map(|(j, w)| if w == 0.0 { 0 } else { j }))
        .collect();
    let weights: Vec<f32> = influences.iter().flat_map(|i| i.map(|(_, w)| w)).collect();
    let count = influences.len();
    primitive["attributes"]["JOINTS_0"] = json!(b.accessor(
        bytemuck::cast_slice(&joints),
        (UNSIGNED_SHORT, "VEC4", count),
        None,
        Use::Vertices,
    ));
    primitive["attributes"]["WEIGHTS_0"] = json!(b.accessor(
        bytemuck::cast_slice(&weights),
        (FLOAT, "VEC4", count),
        None,
        Use::Vertices,
    ));
    primitive
}

/// The skin as a mesh skinned to the body nodes with the renderer's four influences per
/// vertex, and its material: the scene's skin colour, translucent as the renderer draws it.
fn skin_mesh(b: &mut Builder, export: &SkinExport, skeleton: &Skeleton) -> (Value, Value) {
    let mesh = &export.skin.mesh;
    let influences: Vec<[(u16, f32); 4]> = export
        .skin
        .influences
        .iter()
        .map(|i| std::array::from_fn(|k| (i.bodies[k] as u16, i.weights[k])))
        .collect();
    let primitive = skinned_primitive(
        b,
        skeleton,
        (&mesh.positions, &mesh.normals, &mesh.indices),
        &influences,
    );
    let settings = export.settings;
    let [r, g, bl] = settings.skin_color.map(srgb_to_linear);
    let translucent = settings.skin == SkinMode::Translucent;
    let alpha = if translucent { SKIN_OPACITY } else { 1.0 };
    let mut material = json!({
        "name": "skin",
        "pbrMetallicRoughness": {"baseColorFactor": [r, g, bl, alpha], "metallicFactor": 0.0, "roughnessFactor": 0.55},
    });
    if translucent {
        material["alphaMode"] = json!("BLEND");
    }
    (json!({"name": "skin", "primitives": [primitive]}), material)
}

/// Every muscle's tube at rest as one mesh skinned to the body nodes: each ring follows the
/// bodies its centreline point blends (the B-spline's weights of their control points).
fn muscle_mesh(b: &mut Builder, tubes: &[RestTube], skeleton: &Skeleton) -> Value {
    let (mut positions, mut normals, mut indices, mut influences) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for tube in tubes {
        let base = positions.len() as u32;
        positions.extend(&tube.positions);
        normals.extend(&tube.normals);
        indices.extend(tube.indices.iter().map(|i| i + base));
        for ring in &tube.ring_bodies {
            let influence = ring.map(|(body, w)| (body.index() as u16, w));
            influences.extend(std::iter::repeat_n(influence, tube.sides));
        }
    }
    let primitive = skinned_primitive(b, skeleton, (&positions, &normals, &indices), &influences);
    json!({"name": "muscles", "primitives": [primitive]})
}

/// The animation: shared key times, a rotation (and maybe translation) track per body node.
fn animation(
    b: &mut Builder,
    skeleton: &Skeleton,
    recording: &Recording,
) -> (Vec<Value>, Vec<Value>) {
    let times: Vec<f32> = recording.frames.iter().map(|f| f.time).collect();
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(0.0),
    );
    let input = b.accessor(
        bytemuck::cast_slice(&times),
        (FLOAT, "SCALAR", times.len()),
        Some((vec![t0], vec![t1])),
        Use::Other,
    );
    let (mut samplers, mut channels) = (Vec::new(), Vec::new());
    for node in 0..skeleton.pivots.len() {
        let locals: Vec<_> = recording
            .frames
            .iter()
            .map(|f| skeleton.local(&f.bodies, node))
            .collect();
        let rotations: Vec<f32> = locals.iter().flat_map(|(q, _)| q.to_array()).collect();
        let output = b.accessor(
            bytemuck::cast_slice(&rotations),
            (FLOAT, "VEC4", locals.len()),
            None,
            Use::Other,
        );
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels.push(
            json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "rotation"}}),
        );
        let rest = skeleton.offset(node) * M_PER_MM;
        let moved: Vec<Vec3> = locals.iter().map(|(_, t)| *t * M_PER_MM).collect();
        if moved.iter().any(|t| t.distance(rest) > STILL_PIVOT_M) {
            let output = b.vec3s(&moved, Use::Other, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "translation"}}));
        }
    }
    (samplers, channels)
}

/// The GLB container: a 12-byte header, the JSON chunk (padded with spaces), the binary chunk
/// (padded with zeros), as glTF 2.0's Binary glTF section lays them out.
fn container(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let (json_len, bin_len) = (pad(json.len()), pad(bin.len()));
    let total = 12 + 8 + json_len + 8 + bin_len;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.resize(12 + 8 + json_len, b' ');
    out.extend_from_slice(&(bin_len as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out.resize(total, 0);
    out
}
