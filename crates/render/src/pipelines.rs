//! The render pipelines of a frame, all from one shader module and one layout, told apart by
//! their entry points, vertex layouts, culling, depth and blending.

/// What sets one pipeline apart.
#[derive(Clone)]
pub struct PipelineSpec<'a> {
    /// For wgpu's messages.
    pub label: &'a str,
    /// The vertex entry point.
    pub vertex: &'a str,
    /// The fragment entry point; `None` for a depth-only pass.
    pub fragment: Option<&'a str>,
    /// The vertex buffer's layout, if it reads one.
    pub buffer: Option<wgpu::VertexBufferLayout<'a>>,
    /// Which faces to drop.
    pub cull: Option<wgpu::Face>,
    /// Whether it writes depth; it always tests it (`Less`) unless `depth_test` is false.
    pub depth_write: bool,
    /// Whether it tests depth.
    pub depth_test: bool,
    /// How its colour lands on the target (premultiplied alpha throughout; `REPLACE` turns
    /// blending off).
    pub blend: wgpu::BlendState,
    /// Samples per pixel.
    pub samples: u32,
    /// Depth bias (the shadow passes').
    pub bias: wgpu::DepthBiasState,
    /// Values of the shader's pipeline constants (`override`s).
    pub constants: &'a [(&'a str, f64)],
}

/// Premultiplied-alpha "over": what the skin and the floor blend with.
pub const OVER: wgpu::BlendState = wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING;

/// Builds the pipeline `spec` describes, drawing into `color` (if it has a fragment stage)
/// and `depth` (if the pass has a depth target).
pub fn build(
    device: &wgpu::Device,
    shader: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    color: wgpu::TextureFormat,
    depth: Option<wgpu::TextureFormat>,
    spec: PipelineSpec<'_>,
) -> wgpu::RenderPipeline {
    let targets = [Some(wgpu::ColorTargetState {
        format: color,
        blend: (spec.blend != wgpu::BlendState::REPLACE).then_some(spec.blend),
        write_mask: wgpu::ColorWrites::ALL,
    })];
    let buffers = [spec.buffer];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(spec.vertex),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.constants,
                ..Default::default()
            },
            buffers: if buffers[0].is_some() { &buffers } else { &[] },
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: spec.cull,
            ..Default::default()
        },
        depth_stencil: depth.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(spec.depth_write),
            depth_compare: Some(if spec.depth_test {
                wgpu::CompareFunction::Less
            } else {
                wgpu::CompareFunction::Always
            }),
            stencil: Default::default(),
            bias: spec.bias,
        }),
        multisample: wgpu::MultisampleState {
            count: spec.samples,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: spec.fragment.map(|entry| wgpu::FragmentState {
            module: shader,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.constants,
                ..Default::default()
            },
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}
