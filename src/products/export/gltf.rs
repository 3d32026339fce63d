//! `--gltf clip.glb`: the clip as binary glTF 2.0. One node per rigid body, in the model's
//! hierarchy, each holding its bones' meshes about its own pivot; one animation with a
//! rotation channel per node (and a translation channel where a pivot moves in its parent's
//! frame) sampled at the clip's fps; every muscle's activation per frame in the animation's
//! `extras`. Units are metres, as glTF specifies.

use std::path::Path;

use anyhow::{Context, Result};
use glam::Vec3;
use hand_model::{Mesh, Model};
use serde_json::{Value, json};

use super::{Recording, Skeleton};
use crate::output::file::OutputFile;

/// Metres per millimetre.
const M_PER_MM: f32 = 0.001;
/// A pivot that moves less than this in its parent's frame over the clip gets no translation
/// channel (m): hinges keep their pivots in place, up to rounding.
const STILL_PIVOT_M: f32 = 1e-5;
/// The bones' base colour (linear RGB, as the renderer draws them).
const BONE_COLOR: [f32; 4] = [0.78, 0.72, 0.58, 1.0];

/// glTF accessor component types.
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;

/// The binary buffer and the JSON views and accessors into it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// Appends `data` as a buffer view and an accessor; returns the accessor's index.
    fn accessor(
        &mut self,
        data: &[u8],
        component: u32,
        kind: &str,
        count: usize,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
    ) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views
            .push(json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": data.len()}));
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

    fn vec3s(&mut self, v: &[Vec3], bounded: bool) -> usize {
        let flat: Vec<f32> = v.iter().flat_map(|p| p.to_array()).collect();
        let bounds = bounded.then(|| {
            let (lo, hi) = hand_model::mesh::bounds(v.iter().copied());
            (lo.to_array().to_vec(), hi.to_array().to_vec())
        });
        self.accessor(bytemuck::cast_slice(&flat), FLOAT, "VEC3", v.len(), bounds)
    }
}

/// Writes `recording` of `model` (bones `meshes`) to `path` as a GLB file.
pub fn write(path: &Path, model: &Model, meshes: &[Mesh], recording: &Recording) -> Result<()> {
    let skeleton = Skeleton::of(model);
    let mut b = Builder::default();
    let mut gltf_meshes = Vec::new();
    let mut nodes = Vec::new();
    for (body, pivot) in model.bodies.iter().zip(&skeleton.pivots) {
        let mut merged = Mesh::default();
        for &bone in &body.bones {
            let mesh = &meshes[bone.index()];
            let base = merged.positions.len() as u32;
            merged
                .positions
                .extend(mesh.positions.iter().map(|p| (*p - *pivot) * M_PER_MM));
            merged.normals.extend(&mesh.normals);
            merged.indices.extend(mesh.indices.iter().map(|i| i + base));
        }
        let mesh_index = (!merged.indices.is_empty()).then(|| {
            let position = b.vec3s(&merged.positions, true);
            let normal = b.vec3s(&merged.normals, false);
            let indices = b.accessor(
                bytemuck::cast_slice(&merged.indices),
                UNSIGNED_INT,
                "SCALAR",
                merged.indices.len(),
                None,
            );
            gltf_meshes.push(json!({
                "name": body.name,
                "primitives": [{
                    "attributes": {"POSITION": position, "NORMAL": normal},
                    "indices": indices,
                    "material": 0,
                }],
            }));
            gltf_meshes.len() - 1
        });
        let mut node = json!({"name": body.name});
        if let Some(m) = mesh_index {
            node["mesh"] = json!(m);
        }
        nodes.push(node);
    }
    for (i, node) in nodes.iter_mut().enumerate() {
        let offset = skeleton.offset(i) * M_PER_MM;
        node["translation"] = json!(offset.to_array());
        let children = skeleton.children(i);
        if !children.is_empty() {
            node["children"] = json!(children);
        }
    }
    let roots = skeleton.roots();

    // The animation: shared key times, a rotation (and maybe translation) track per node.
    let times: Vec<f32> = recording.frames.iter().map(|f| f.time).collect();
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(0.0),
    );
    let input = b.accessor(
        bytemuck::cast_slice(&times),
        FLOAT,
        "SCALAR",
        times.len(),
        Some((vec![t0], vec![t1])),
    );
    let (mut samplers, mut channels) = (Vec::new(), Vec::new());
    for node in 0..nodes.len() {
        let locals: Vec<_> = recording
            .frames
            .iter()
            .map(|f| skeleton.local(&f.bodies, node))
            .collect();
        let rotations: Vec<f32> = locals.iter().flat_map(|(q, _)| q.to_array()).collect();
        let output = b.accessor(
            bytemuck::cast_slice(&rotations),
            FLOAT,
            "VEC4",
            locals.len(),
            None,
        );
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels.push(
            json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "rotation"}}),
        );
        let rest = skeleton.offset(node) * M_PER_MM;
        let moved: Vec<Vec3> = locals.iter().map(|(_, t)| *t * M_PER_MM).collect();
        if moved.iter().any(|t| t.distance(rest) > STILL_PIVOT_M) {
            let output = b.vec3s(&moved, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "translation"}}));
        }
    }
    let activations: Vec<&Vec<f32>> = recording.frames.iter().map(|f| &f.activations).collect();
    let muscles: Vec<&str> = model.muscles.iter().map(|m| m.id.as_str()).collect();
    let root = json!({
        "asset": {"version": "2.0", "generator": format!("hand-render {}", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": "hand", "nodes": roots}],
        "nodes": nodes,
        "meshes": gltf_meshes,
        "materials": [{
            "name": "bone",
            "pbrMetallicRoughness": {"baseColorFactor": BONE_COLOR, "metallicFactor": 0.0, "roughnessFactor": 0.7},
        }],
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
    let glb = container(&serde_json::to_vec(&root)?, &b.bin);
    let mut file = OutputFile::create(path)?;
    std::io::Write::write_all(file.writer(), &glb)
        .with_context(|| format!("cannot write {}", file.writing().display()))?;
    file.commit()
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
