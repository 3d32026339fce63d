//! The floor's soft shadow as a coverage mask: the share of each patch of the key light's
//! view that a caster covers, drawn once a frame into a small texture from the shadow map,
//! and read by the floor with one filtered tap.
//!
//! The floor lies behind everything the light sees, so wherever the shadow map holds any
//! depth the floor under it is in shadow: the floor needs coverage, not depth comparisons.
//! Averaging coverage over a patch gives a penumbra as wide as the patch (a soft box light),
//! and the floor, which fills much of the frame, reads one bilinear tap instead of four
//! comparison taps (the studio bench case's floor went from the costliest pass to one of the
//! cheapest).

use crate::bindings::square_target;
use crate::pipelines::{PipelineSpec, build};
use crate::shadow::ShadowMaps;

/// Texels along each side of the mask: over the light's view of the whole arm (about 800 mm
/// across) a texel is about 3 mm, so with bilinear reading the floor's shadow softens over
/// about 6 mm, as under a studio soft box.
pub const FLOOR_MASK_SIZE: u32 = 256;
/// The mask's format: one 8-bit channel, filterable.
const MASK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// The mask texture, its sampler, and the pass that draws it.
pub struct FloorMask {
    /// What the floor samples.
    pub view: wgpu::TextureView,
    /// Bilinear, clamped to the edge (the light's view is empty there).
    pub sampler: wgpu::Sampler,
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
}

impl FloorMask {
    /// The mask (one texel when there is no floor to draw), drawn by `shader`'s
    /// `fs_floor_mask` from the `shadow` maps with the frame uniforms in `uniform` and the
    /// shader's pipeline `constants`.
    pub fn new(
        device: &wgpu::Device,
        shader: &wgpu::ShaderModule,
        uniform: &wgpu::Buffer,
        shadow: &ShadowMaps,
        floor: bool,
        constants: &[(&str, f64)],
    ) -> Self {
        let size = if floor { FLOOR_MASK_SIZE } else { 1 };
        let view = square_target(device, "floor mask", size, MASK_FORMAT);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("floor mask"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("floor mask"),
            entries: &ShadowMaps::layout_entries(),
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("floor mask"),
            layout: &layout,
            entries: &shadow.entries(uniform),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("floor mask"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = build(
            device,
            shader,
            &pipeline_layout,
            MASK_FORMAT,
            None,
            PipelineSpec {
                label: "floor mask",
                vertex: "vs_fullscreen",
                fragment: Some("fs_floor_mask"),
                buffer: None,
                cull: None,
                depth_write: false,
                depth_test: false,
                blend: wgpu::BlendState::REPLACE,
                samples: 1,
                bias: Default::default(),
                constants,
            },
        );
        Self {
            view,
            sampler,
            pipeline,
            bind_group,
        }
    }

    /// Draws the mask from this frame's shadow maps (after the shadow passes).
    pub fn draw(&self, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("floor mask"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
