//! The main pass's render targets at one size: a multisampled colour target (when there is
//! multisampling), its depth, and the single-sample texture it resolves into, which the
//! readback copies from.

/// The colour target format: 8-bit RGBA, sRGB-encoded, premultiplied by alpha.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The depth format of the main pass and the shadow maps.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Colour, depth and resolve targets of `width` x `height`.
pub struct FrameTargets {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The multisampled colour target, when `msaa` > 1.
    pub multisampled: Option<wgpu::TextureView>,
    /// The single-sample colour: the target itself without multisampling.
    pub resolved: wgpu::Texture,
    /// A view of `resolved`.
    pub resolved_view: wgpu::TextureView,
    /// Depth, with `msaa` samples.
    pub depth: wgpu::TextureView,
}

impl FrameTargets {
    /// Targets of `width` x `height` with `msaa` samples.
    pub fn new(device: &wgpu::Device, width: u32, height: u32, msaa: u32) -> Self {
        let target = |label: &str, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let resolved = target(
            "resolved",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let multisampled = (msaa > 1).then(|| {
            target(
                "multisampled",
                COLOR_FORMAT,
                msaa,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&Default::default())
        });
        let depth = target(
            "depth",
            DEPTH_FORMAT,
            msaa,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&Default::default());
        Self {
            width,
            height,
            multisampled,
            resolved_view: resolved.create_view(&Default::default()),
            resolved,
            depth,
        }
    }
}
