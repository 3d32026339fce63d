//! The skin on the GPU: its rest-pose vertices with their bodies, weights and baked ambient
//! occlusion, drawn by the vertex shader's dual-quaternion skinning, and each frame's body
//! motions as dual quaternions with the twist joint's and the knuckles' angles.

use hand_model::Skin;
use hand_model::pose::RigidTransform;
use hand_model::skin::DualQuat;
use wgpu::util::DeviceExt;

/// Bodies the skin's uniform block holds (two vec4 each; `Bodies` in `shaders/hand.wgsl`).
pub const MAX_SKIN_BODIES: usize = 64;

/// Knuckles the skin's uniform block holds (three vec4 each): one per body with a parent
/// at most, so a skin within [`MAX_SKIN_BODIES`] has room for all of its own.
pub const MAX_SKIN_KNUCKLES: usize = MAX_SKIN_BODIES - 1;

/// The skin's vertex: rest position and normal, ambient factor, bodies and weights, its
/// section's swell over the twist joint ([`hand_model::skin::SkinTwist`]; 0 where the skin
/// has none), and its knuckle (its index plus one, 0 for none) with the weight it takes of
/// the wrap.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SkinVertex {
    position: [f32; 3],
    normal: [f32; 3],
    ao: f32,
    bodies: [u32; 4],
    weights: [f32; 4],
    swell: f32,
    knuckle: u32,
    wrap: f32,
}

/// The vertex attributes of [`SkinVertex`], by the shader's locations.
pub const SKIN_ATTRIBUTES: [wgpu::VertexAttribute; 8] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32, 3 => Uint32x4, 4 => Float32x4, 5 => Float32,
    6 => Uint32, 7 => Float32
];

/// The skin's static buffers.
pub struct SkinBuffers {
    /// Rest-pose vertices.
    pub vertices: wgpu::Buffer,
    /// Triangles.
    pub indices: wgpu::Buffer,
    /// Indices in `indices`.
    pub index_count: u32,
}

impl SkinBuffers {
    /// Uploads `skin` with its ambient occlusion baked at rest.
    pub fn new(device: &wgpu::Device, skin: &Skin) -> Self {
        let ambient = crate::ao::bake(&[&skin.mesh]).remove(0);
        let vertices: Vec<SkinVertex> = skin
            .mesh
            .positions
            .iter()
            .zip(&skin.mesh.normals)
            .zip(&skin.influences)
            .zip(ambient)
            .zip(&skin.knuckle_of_vertex)
            .enumerate()
            .map(|(v, ((((p, n), inf), ao), on))| SkinVertex {
                position: p.to_array(),
                normal: n.to_array(),
                ao,
                bodies: inf.bodies,
                weights: inf.weights,
                swell: skin.twist.as_ref().map_or(0.0, |t| t.swell[v]),
                knuckle: on.map_or(0, |on| u32::from(on.knuckle) + 1),
                wrap: on.map_or(0.0, |on| on.weight),
            })
            .collect();
        Self {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("skin vertices"),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("skin indices"),
                contents: bytemuck::cast_slice(&skin.mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: skin.mesh.indices.len() as u32,
        }
    }

    /// The layout of [`SkinBuffers::vertices`].
    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<SkinVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &SKIN_ATTRIBUTES,
        }
    }
}

/// `vec4`s in the skin's uniform block: two per body, then the twist joint's point on its
/// axis with its angle, and its axis, then three per knuckle.
pub const SKIN_UNIFORM_VEC4S: usize = 2 * MAX_SKIN_BODIES + 2 + 3 * MAX_SKIN_KNUCKLES;

/// The skin's uniform block: each body's motion as a dual quaternion (real, dual), padded to
/// [`MAX_SKIN_BODIES`]; the skin's twist joint (`[x, y, z, angle]` of a point on its axis
/// and `[x, y, z, 0]` of the axis; all 0 where it has none); then each knuckle, padded to
/// [`MAX_SKIN_KNUCKLES`]: `[x, y, z, angle]` of a point on its axis, `[x, y, z, parent]` of
/// the axis with the parent body's index, and `[x, y, z, rest bend]` of its outside.
pub fn skin_uniform(bodies: &[RigidTransform], skin: &Skin) -> Vec<[f32; 4]> {
    let mut out = vec![[0.0; 4]; SKIN_UNIFORM_VEC4S];
    for (i, t) in bodies.iter().take(MAX_SKIN_BODIES).enumerate() {
        let q = DualQuat::from_rigid(t);
        out[2 * i] = q.real.to_array();
        out[2 * i + 1] = q.dual.to_array();
    }
    if let Some(twist) = &skin.twist {
        out[2 * MAX_SKIN_BODIES] = twist.origin.extend(twist.angle(bodies)).to_array();
        out[2 * MAX_SKIN_BODIES + 1] = twist.axis.extend(0.0).to_array();
    }
    let first = 2 * MAX_SKIN_BODIES + 2;
    for (k, knuckle) in skin.knuckles.iter().take(MAX_SKIN_KNUCKLES).enumerate() {
        let at = first + 3 * k;
        out[at] = knuckle.origin.extend(knuckle.angle(bodies)).to_array();
        out[at + 1] = knuckle.axis.extend(knuckle.parent as f32).to_array();
        out[at + 2] = knuckle.outside.extend(knuckle.rest_bend).to_array();
    }
    out
}
