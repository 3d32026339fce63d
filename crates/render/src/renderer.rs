//! The off-screen frame, top to bottom: geometry upload, the key light's shadow passes, one
//! floor's shadow mask, one render pass over the frame's [`Crop`] into a multisampled target
//! resolved to an sRGB texture (the anatomy, the floor, then the skin), a copy into a readback
//! buffer, and the pixels mapped out and placed on the background.
//!
//! One frame is in flight at a time: [`Renderer::submit`] queues a frame and hands back the
//! one before it, so the CPU's work on a frame (the simulation, the geometry) overlaps the
//! adapter's drawing of the last; two readback buffers take turns.

use std::borrow::Cow;

use glam::{Mat4, Vec3};
use hand_model::Skin;
use hand_model::pose::RigidTransform;
use wgpu::util::DeviceExt;

use crate::bindings::{entry, sampler_entry, slot, texture_entry, uniform_entry};
use crate::camera::Camera;
use crate::crop::Crop;
use crate::floor::{FLOOR_SHADOW_DENSITY, Floor, MAX_TILES_ALONG, floor_behind};
use crate::floor_mask::{FLOOR_MASK_SIZE, FloorMask};
use crate::frame_targets::{COLOR_FORMAT, DEPTH_FORMAT, FrameTargets};
use crate::geometry::{HandGeometry, Vertex};
use crate::gpu::{Gpu, RenderError, padded_row_bytes, readback_bytes};
use crate::pipelines::{OVER, PipelineSpec, build};
use crate::settings::{
    Background, RenderSettings, SKIN_OPACITY, SkinMode, srgb_to_linear, unpremultiply,
};
use crate::shadow::{SHADOW_BIAS, ShadowMaps, light_view_projection};
use crate::skin_buffers::{MAX_SKIN_BODIES, SKIN_UNIFORM_VEC4S, SkinBuffers, skin_uniform};

/// The uniform block `Frame` of `shaders/hand.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    light_view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    key_dir: [f32; 4],
    fill_dir: [f32; 4],
    skin: [f32; 4],
    floor_normal: [f32; 4],
}

/// Every pipeline a frame may use.
struct Pipelines {
    anatomy: wgpu::RenderPipeline,
    anatomy_shadow: wgpu::RenderPipeline,
    skin_shadow: wgpu::RenderPipeline,
    skin_opaque: wgpu::RenderPipeline,
    skin_back: wgpu::RenderPipeline,
    skin_front: wgpu::RenderPipeline,
    floor: wgpu::RenderPipeline,
}

/// A frame submitted to the queue: what reading it back needs.
struct InFlight {
    submission: wgpu::SubmissionIndex,
    /// Which of the readback buffers it is copied into.
    readback: usize,
    crop: Crop,
    /// Answers when the readback buffer is mapped.
    mapped: std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

/// A renderer for one model at one image size.
pub struct Renderer {
    gpu: Gpu,
    settings: RenderSettings,
    geometry: HandGeometry,
    pipelines: Pipelines,
    shadow: ShadowMaps,
    floor_mask: FloorMask,
    uniform: wgpu::Buffer,
    bodies_uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    shadow_bind_group: wgpu::BindGroup,
    /// The box the light's view is fitted to: the model at rest.
    light_bounds: (Vec3, Vec3),
    /// Points of the model at rest, which the floor lies behind.
    rest_points: Vec<Vec3>,
    /// The hand's long axis, which the floor runs along.
    long_axis: Vec3,
    vertex_buffer: wgpu::Buffer,
    index_buffer: wgpu::Buffer,
    index_count: u32,
    /// The floor's tiles this frame (world positions), when there is a floor.
    floor_buffer: Option<wgpu::Buffer>,
    skin: Option<SkinBuffers>,
    /// The skin at rest with its influences, deformed on the CPU too for the frame's crop.
    skin_shape: Option<Skin>,
    /// The main pass's targets, sized to the last frame's crop.
    targets: FrameTargets,
    /// Two buffers, each with room for a whole frame's rows, used in turn.
    readbacks: [wgpu::Buffer; 2],
    /// The frame submitted and not yet read back.
    in_flight: Option<InFlight>,
    /// Scratch: this frame's vertices.
    vertices: Vec<Vertex>,
}

/// What a uniform buffer is used for: written each frame, read by the shader.
const UNIFORM: wgpu::BufferUsages = wgpu::BufferUsages::UNIFORM.union(wgpu::BufferUsages::COPY_DST);
/// The frame uniform's size (bytes).
const FRAME_UNIFORM_BYTES: u64 = std::mem::size_of::<FrameUniform>() as u64;
/// The skin's uniform block: the bodies' motions as dual quaternions, two `vec4`s a body,
/// and the twist joint's two (bytes).
const BODY_MOTION_BYTES: u64 = (SKIN_UNIFORM_VEC4S * 16) as u64;

/// The buffers of what is drawn: every frame's vertices, the fixed triangles, and the floor's
/// tiles when the look has a floor.
fn geometry_buffers(
    device: &wgpu::Device,
    geometry: &HandGeometry,
    settings: &RenderSettings,
) -> (wgpu::Buffer, wgpu::Buffer, Option<wgpu::Buffer>) {
    let vertices = buffer(
        device,
        "vertices",
        (geometry.vertex_count() * std::mem::size_of::<Vertex>()) as u64,
        wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
    );
    let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("indices"),
        contents: bytemuck::cast_slice(geometry.indices()),
        usage: wgpu::BufferUsages::INDEX,
    });
    let floor = settings.floor_shadow().then(|| {
        buffer(
            device,
            "floor tiles",
            (MAX_TILES_ALONG * MAX_TILES_ALONG * 6 * 12) as u64,
            wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        )
    });
    (vertices, indices, floor)
}

/// An unmapped buffer of `size` bytes for `usage`.
fn buffer(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage,
        mapped_at_creation: false,
    })
}

impl Renderer {
    /// Sets up pipelines, targets and buffers for `geometry` (and `skin`, which
    /// `settings.skin` other than off needs) at `settings`.
    pub fn new(
        gpu: Gpu,
        geometry: HandGeometry,
        skin: Option<&Skin>,
        settings: RenderSettings,
    ) -> Result<Self, RenderError> {
        gpu.check_frame_size(settings.width, settings.height)?;
        let skin = drawn_skin(&settings, skin, geometry.body_count())?;
        let device = &gpu.device;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("hand.wgsl"),
            source: wgpu::ShaderSource::Wgsl(Cow::Borrowed(include_str!(
                "../../../shaders/hand.wgsl"
            ))),
        });
        let uniform = buffer(device, "frame uniform", FRAME_UNIFORM_BYTES, UNIFORM);
        let bodies_uniform = buffer(device, "body motions", BODY_MOTION_BYTES, UNIFORM);
        let shadow = ShadowMaps::new(device, DEPTH_FORMAT, settings.skin_shadow_map());
        let constants = shader_constants(&settings);
        let floor_mask = FloorMask::new(
            device,
            &shader,
            &uniform,
            &shadow,
            settings.floor_shadow(),
            &constants,
        );
        let FrameBindings {
            shadow_layout,
            layout,
            shadow_bind_group,
            bind_group,
        } = FrameBindings::new(device, &uniform, &bodies_uniform, &shadow, &floor_mask);
        let pipelines = Self::pipelines(
            device,
            &shader,
            &layout,
            &shadow_layout,
            settings.msaa,
            &constants,
        );
        let (vertex_buffer, index_buffer, floor_buffer) =
            geometry_buffers(device, &geometry, &settings);
        let targets = FrameTargets::new(device, settings.width, settings.height, settings.msaa);
        let readbacks = ["readback 0", "readback 1"].map(|label| {
            let bytes = readback_bytes(settings.width, settings.height);
            buffer(
                device,
                label,
                bytes,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            )
        });
        let skin_buffers = skin.map(|s| SkinBuffers::new(device, s));
        // Out of memory or invalid: wgpu reports it to the error handler, not here.
        gpu.check()?;
        let rest_points = match skin {
            Some(s) => s.mesh.positions.clone(),
            None => geometry.rest_points(),
        };
        Ok(Self {
            index_count: geometry.indices().len() as u32,
            light_bounds: geometry.rest_bounds(),
            long_axis: geometry.long_axis(),
            rest_points,
            gpu,
            settings,
            geometry,
            pipelines,
            shadow,
            floor_mask,
            shadow_bind_group,
            uniform,
            bodies_uniform,
            bind_group,
            vertex_buffer,
            index_buffer,
            floor_buffer,
            skin: skin_buffers,
            skin_shape: skin.cloned(),
            targets,
            readbacks,
            in_flight: None,
            vertices: Vec::new(),
        })
    }

    fn pipelines(
        device: &wgpu::Device,
        shader: &wgpu::ShaderModule,
        layout: &wgpu::BindGroupLayout,
        shadow_layout: &wgpu::BindGroupLayout,
        samples: u32,
        constants: &[(&str, f64)],
    ) -> Pipelines {
        let pipeline_layout = |label: &str, group: &wgpu::BindGroupLayout| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(group)],
                immediate_size: 0,
            })
        };
        let main = pipeline_layout("hand", layout);
        let depth_only = pipeline_layout("shadow", shadow_layout);
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32
        ];
        let anatomy_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        };
        let base = PipelineSpec {
            label: "anatomy",
            vertex: "vs_main",
            fragment: Some("fs_main"),
            buffer: Some(anatomy_layout.clone()),
            // Bones and the skin are closed and tubes nearly so: back faces are never seen.
            cull: Some(wgpu::Face::Back),
            depth_write: true,
            depth_test: true,
            blend: wgpu::BlendState::REPLACE,
            samples,
            bias: Default::default(),
            constants,
        };
        let shadow = |label, vertex, buffer| PipelineSpec {
            label,
            vertex,
            fragment: None,
            buffer: Some(buffer),
            samples: 1,
            bias: SHADOW_BIAS,
            ..base.clone()
        };
        let skin = |label, fragment, cull, depth_write, blend| PipelineSpec {
            label,
            vertex: "vs_skin",
            fragment: Some(fragment),
            buffer: Some(SkinBuffers::layout()),
            cull: Some(cull),
            depth_write,
            blend,
            ..base.clone()
        };
        let make = |layout: &wgpu::PipelineLayout, spec| {
            build(
                device,
                shader,
                layout,
                COLOR_FORMAT,
                Some(DEPTH_FORMAT),
                spec,
            )
        };
        Pipelines {
            anatomy_shadow: make(
                &depth_only,
                shadow("anatomy shadow", "vs_shadow", anatomy_layout.clone()),
            ),
            skin_shadow: make(
                &depth_only,
                shadow("skin shadow", "vs_skin_shadow", SkinBuffers::layout()),
            ),
            skin_opaque: make(
                &main,
                skin(
                    "opaque skin",
                    "fs_skin",
                    wgpu::Face::Back,
                    true,
                    wgpu::BlendState::REPLACE,
                ),
            ),
            skin_back: make(
                &main,
                skin(
                    "skin far side",
                    "fs_skin_far",
                    wgpu::Face::Front,
                    false,
                    OVER,
                ),
            ),
            skin_front: make(
                &main,
                skin("skin near side", "fs_skin", wgpu::Face::Back, false, OVER),
            ),
            floor: make(
                &main,
                PipelineSpec {
                    label: "floor",
                    vertex: "vs_floor",
                    fragment: Some("fs_floor"),
                    buffer: Some(wgpu::VertexBufferLayout {
                        array_stride: 12,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                    }),
                    cull: None,
                    depth_write: false,
                    blend: OVER,
                    ..base.clone()
                },
            ),
            anatomy: make(&main, base),
        }
    }

    /// Queues a frame of the hand with bodies at `bodies` (motion from rest), muscles in
    /// `colors` (linear RGB), seen by `camera`; returns the frame queued before it, once drawn
    /// (see [`Renderer::finish`]).
    pub fn submit(
        &mut self,
        bodies: &[RigidTransform],
        colors: &[[f32; 3]],
        camera: &Camera,
    ) -> Result<Option<Vec<u8>>, RenderError> {
        let s = self.settings;
        let floor = self.upload(bodies, colors, camera);
        let crop = self.place(bodies, camera, floor.as_ref());
        let mut encoder = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        if s.shadows {
            self.shadow_passes(&mut encoder);
        }
        let floor_vertices = floor.map_or(0, |f| f.triangles.len() as u32);
        if floor_vertices > 0 {
            self.floor_mask.draw(&mut encoder);
        }
        self.main_pass(&mut encoder, floor_vertices);
        let readback = self.in_flight.as_ref().map_or(0, |f| 1 - f.readback);
        let padded_row = padded_row_bytes(crop.width) as u32;
        self.copy_to_readback(&mut encoder, readback, &crop);
        let submission = self.gpu.queue.submit([encoder.finish()]);
        let (sender, mapped) = std::sync::mpsc::channel();
        self.readbacks[readback]
            .slice(..u64::from(padded_row) * u64::from(crop.height))
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = sender.send(r);
            });
        let earlier = self.finish();
        self.in_flight = Some(InFlight {
            submission,
            readback,
            crop,
            mapped,
        });
        earlier
    }

    /// Writes this frame's vertices, the bodies' motions (for the skin) and the floor behind
    /// the hand (when drawn) to their buffers; returns the floor.
    fn upload(
        &mut self,
        bodies: &[RigidTransform],
        colors: &[[f32; 3]],
        camera: &Camera,
    ) -> Option<Floor> {
        self.geometry.fill(bodies, colors, &mut self.vertices);
        let queue = &self.gpu.queue;
        queue.write_buffer(&self.vertex_buffer, 0, bytemuck::cast_slice(&self.vertices));
        if let (Some(_), Some(shape)) = (&self.skin, &self.skin_shape) {
            queue.write_buffer(
                &self.bodies_uniform,
                0,
                bytemuck::cast_slice(&skin_uniform(bodies, shape)),
            );
        }
        let floor = self.floor_buffer.is_some().then(|| {
            floor_behind(
                camera,
                self.rest_points.iter().copied(),
                self.long_axis,
                lights(camera).0,
                self.vertices.iter().map(|v| Vec3::from(v.position)),
            )
        });
        if let (Some(buffer), Some(floor)) = (&self.floor_buffer, &floor) {
            let corners: Vec<[f32; 3]> = floor.triangles.iter().map(|p| p.to_array()).collect();
            if !corners.is_empty() {
                queue.write_buffer(buffer, 0, bytemuck::cast_slice(&corners));
            }
        }
        floor
    }

    /// The crop of the frame that this frame's anatomy, skin and floor cover (its targets
    /// resized to it), and the frame's uniform for `camera` written.
    fn place(&mut self, bodies: &[RigidTransform], camera: &Camera, floor: Option<&Floor>) -> Crop {
        let s = self.settings;
        let view_proj = camera.view_projection(s.width as f32 / s.height as f32);
        let crop = Crop::around(
            self.vertices
                .iter()
                .map(|v| Vec3::from(v.position))
                .chain(
                    self.skin_shape
                        .iter()
                        .flat_map(|skin| skin.deformed_positions(bodies)),
                )
                .chain(floor.iter().flat_map(|f| f.triangles.iter().copied())),
            view_proj,
            s.width,
            s.height,
        );
        if (crop.width, crop.height) != (self.targets.width, self.targets.height) {
            self.targets = FrameTargets::new(&self.gpu.device, crop.width, crop.height, s.msaa);
        }
        self.gpu.queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::bytes_of(&frame_uniform(
                camera,
                crop.clip_from_frame(s.width, s.height) * view_proj,
                &s,
                s.shadows.then_some(self.light_bounds),
                floor.map(|f| f.normal),
            )),
        );
        crop
    }

    /// Copies the resolved frame (the `crop`'s size) into readback buffer `readback`.
    fn copy_to_readback(&self, encoder: &mut wgpu::CommandEncoder, readback: usize, crop: &Crop) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.targets.resolved,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readbacks[readback],
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row_bytes(crop.width) as u32),
                    rows_per_image: Some(crop.height),
                },
            },
            wgpu::Extent3d {
                width: crop.width,
                height: crop.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Waits for the frame in flight, if any, and returns it as tightly packed RGBA8 rows, top
    /// row first (straight alpha).
    pub fn finish(&mut self) -> Result<Option<Vec<u8>>, RenderError> {
        let Some(frame) = self.in_flight.take() else {
            return Ok(None);
        };
        let s = self.settings;
        let pixels = self.read_back(&frame)?;
        let crop = frame.crop;
        let mut pixels = if crop.is_full(s.width, s.height) {
            pixels
        } else {
            crop.place(&pixels, s.background.pixel(), s.width, s.height)
        };
        if s.background == Background::Transparent {
            unpremultiply(&mut pixels);
        }
        Ok(Some(pixels))
    }

    /// The key light's depth: the anatomy (with an opaque skin) into one map, a translucent
    /// skin into its own.
    fn shadow_passes(&self, encoder: &mut wgpu::CommandEncoder) {
        {
            let mut pass = depth_pass(encoder, &self.shadow.anatomy);
            pass.set_bind_group(0, &self.shadow_bind_group, &[]);
            pass.set_pipeline(&self.pipelines.anatomy_shadow);
            pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
            pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.index_count, 0, 0..1);
            if let (Some(skin), SkinMode::Opaque) = (&self.skin, self.settings.skin) {
                self.draw_skin(&mut pass, skin, &self.pipelines.skin_shadow);
            }
        }
        if let (Some(skin), true) = (&self.skin, self.settings.skin_shadow_map()) {
            let mut pass = depth_pass(encoder, &self.shadow.skin);
            pass.set_bind_group(0, &self.shadow_bind_group, &[]);
            self.draw_skin(&mut pass, skin, &self.pipelines.skin_shadow);
        }
    }

    /// The anatomy, an opaque skin, the floor's shadow (behind them), then a translucent skin
    /// as its far side and then its near side blended over them.
    fn main_pass(&self, encoder: &mut wgpu::CommandEncoder, floor_vertices: u32) {
        let targets = &self.targets;
        let (view, resolve_target) = match &targets.multisampled {
            Some(ms) => (ms, Some(&targets.resolved_view)),
            None => (&targets.resolved_view, None),
        };
        let clear = match self.settings.background {
            Background::Color([r, g, b]) => wgpu::Color {
                r: f64::from(srgb_to_linear(r)),
                g: f64::from(srgb_to_linear(g)),
                b: f64::from(srgb_to_linear(b)),
                a: 1.0,
            },
            Background::Transparent => wgpu::Color::TRANSPARENT,
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("hand"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.pipelines.anatomy);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
        let skin = self.skin.as_ref();
        if let (Some(skin), SkinMode::Opaque) = (skin, self.settings.skin) {
            self.draw_skin(&mut pass, skin, &self.pipelines.skin_opaque);
        }
        // Behind everything opaque, so the depth test drops its hidden fragments; under a
        // translucent skin.
        if let (Some(tiles), true) = (&self.floor_buffer, floor_vertices > 0) {
            pass.set_pipeline(&self.pipelines.floor);
            pass.set_vertex_buffer(0, tiles.slice(..));
            pass.draw(0..floor_vertices, 0..1);
        }
        if let (Some(skin), SkinMode::Translucent) = (skin, self.settings.skin) {
            self.draw_skin(&mut pass, skin, &self.pipelines.skin_back);
            self.draw_skin(&mut pass, skin, &self.pipelines.skin_front);
        }
    }

    fn draw_skin(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        skin: &SkinBuffers,
        pipeline: &wgpu::RenderPipeline,
    ) {
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, skin.vertices.slice(..));
        pass.set_index_buffer(skin.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..skin.index_count, 0, 0..1);
    }

    /// Waits for `frame` and copies its crop's rows out of its readback buffer.
    fn read_back(&self, frame: &InFlight) -> Result<Vec<u8>, RenderError> {
        let (width, height) = (frame.crop.width, frame.crop.height);
        let padded_row = padded_row_bytes(width);
        let buffer = &self.readbacks[frame.readback];
        let slice = buffer.slice(..padded_row * u64::from(height));
        self.gpu
            .device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(frame.submission.clone()),
                timeout: None,
            })
            .map_err(RenderError::Poll)?;
        self.gpu.check()?;
        frame
            .mapped
            .recv()
            .map_err(|_| RenderError::Gpu("the readback was never answered".into()))?
            .map_err(RenderError::Map)?;
        let row = (width * 4) as usize;
        let mut pixels = Vec::with_capacity(row * height as usize);
        {
            let mapped = slice.get_mapped_range().map_err(RenderError::View)?;
            for y in 0..height as usize {
                let start = y * padded_row as usize;
                pixels.extend_from_slice(&mapped[start..start + row]);
            }
        }
        buffer.unmap();
        Ok(pixels)
    }
}

/// The values of the shader's pipeline constants for `settings`: what a frame draws.
fn shader_constants(settings: &RenderSettings) -> [(&'static str, f64); 3] {
    let flag = |on: bool| if on { 1.0 } else { 0.0 };
    [
        ("SHADOWS", flag(settings.shadows)),
        ("SKIN_SHADOW_MAP", flag(settings.skin_shadow_map())),
        ("FLOOR_MASK_TEXELS", f64::from(FLOOR_MASK_SIZE)),
    ]
}

/// The directions towards the key light (above and behind the camera's right shoulder) and
/// the fill light (lower left), which move with the camera.
fn lights(camera: &Camera) -> (Vec3, Vec3) {
    let forward = (camera.target - camera.eye).normalize();
    let right = forward.cross(camera.up).normalize();
    let up = right.cross(forward);
    (
        (-forward + up * 0.8 + right * 0.6).normalize(),
        (-forward - up * 0.3 - right * 0.8).normalize(),
    )
}

/// A depth-only pass into the shadow map `view`, cleared to the far plane.
fn depth_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("shadow"),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// The camera (projecting by `view_proj`), the [`lights`], the skin's colour and the floor:
/// the key light's view covers the model's rest bounds `light_bounds` when given.
fn frame_uniform(
    camera: &Camera,
    view_proj: Mat4,
    settings: &RenderSettings,
    light_bounds: Option<(Vec3, Vec3)>,
    floor_normal: Option<Vec3>,
) -> FrameUniform {
    let (key, fill) = lights(camera);
    let [r, g, b] = settings.skin_color.map(srgb_to_linear);
    let opacity = match settings.skin {
        SkinMode::Translucent => SKIN_OPACITY,
        _ => 1.0,
    };
    FrameUniform {
        view_proj: view_proj.to_cols_array_2d(),
        light_view_proj: light_bounds
            .map_or(glam::Mat4::IDENTITY, |b| light_view_projection(key, b))
            .to_cols_array_2d(),
        eye: camera.eye.extend(1.0).to_array(),
        key_dir: key.extend(0.0).to_array(),
        fill_dir: fill.extend(0.0).to_array(),
        skin: [r, g, b, opacity],
        floor_normal: floor_normal
            .unwrap_or(Vec3::Z)
            .extend(FLOOR_SHADOW_DENSITY)
            .to_array(),
    }
}

/// The skin the settings draw, if any: `skin` when they ask for one, an error when they ask
/// for one and none is given or it would follow more bodies than the shader holds.
fn drawn_skin<'a>(
    settings: &RenderSettings,
    skin: Option<&'a Skin>,
    body_count: usize,
) -> Result<Option<&'a Skin>, RenderError> {
    let skin = match (settings.skin, skin) {
        (SkinMode::Off, _) => return Ok(None),
        (_, Some(skin)) => skin,
        (_, None) => {
            return Err(RenderError::Gpu(
                "a skin was asked for, but none given".into(),
            ));
        }
    };
    if body_count > MAX_SKIN_BODIES {
        return Err(RenderError::Gpu(format!(
            "the skin follows at most {MAX_SKIN_BODIES} bodies; the model has {body_count}"
        )));
    }
    Ok(Some(skin))
}

/// The bind groups of a frame and their layouts: the shadow passes read the uniforms; the
/// main pass also the shadow maps and the floor mask.
struct FrameBindings {
    shadow_layout: wgpu::BindGroupLayout,
    layout: wgpu::BindGroupLayout,
    shadow_bind_group: wgpu::BindGroup,
    bind_group: wgpu::BindGroup,
}

impl FrameBindings {
    fn new(
        device: &wgpu::Device,
        uniform: &wgpu::Buffer,
        bodies_uniform: &wgpu::Buffer,
        shadow: &ShadowMaps,
        floor_mask: &FloorMask,
    ) -> Self {
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow"),
            entries: &[uniform_entry(slot::FRAME), uniform_entry(slot::BODIES)],
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                &ShadowMaps::layout_entries()[..],
                &[
                    uniform_entry(slot::BODIES),
                    texture_entry(
                        slot::FLOOR_MASK,
                        wgpu::TextureSampleType::Float { filterable: true },
                    ),
                    sampler_entry(slot::MASK_SAMPLER, wgpu::SamplerBindingType::Filtering),
                ],
            ]
            .concat(),
        });
        let shadow_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow"),
            layout: &shadow_layout,
            entries: &[
                entry(slot::FRAME, uniform.as_entire_binding()),
                entry(slot::BODIES, bodies_uniform.as_entire_binding()),
            ],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layout,
            entries: &[
                &shadow.entries(uniform)[..],
                &[
                    entry(slot::BODIES, bodies_uniform.as_entire_binding()),
                    entry(
                        slot::FLOOR_MASK,
                        wgpu::BindingResource::TextureView(&floor_mask.view),
                    ),
                    entry(
                        slot::MASK_SAMPLER,
                        wgpu::BindingResource::Sampler(&floor_mask.sampler),
                    ),
                ],
            ]
            .concat(),
        });
        Self {
            shadow_layout,
            layout,
            shadow_bind_group,
            bind_group,
        }
    }
}
