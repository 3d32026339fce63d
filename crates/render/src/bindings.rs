//! The pieces the render passes' bind groups and targets share: layout entries by kind, bind
//! group entries, those that bind the frame uniforms and the key light's shadow maps, and a
//! square texture that one pass draws into and a later one samples.

use crate::shadow::ShadowMaps;

/// A uniform buffer binding visible to both stages.
pub fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A 2D texture binding of `sample_type` for the fragment stage.
pub fn texture_entry(
    binding: u32,
    sample_type: wgpu::TextureSampleType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A sampler binding of `kind` for the fragment stage.
pub fn sampler_entry(binding: u32, kind: wgpu::SamplerBindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(kind),
        count: None,
    }
}

/// The layout entries of the frame uniforms (0), the anatomy's shadow map (1), its comparison
/// sampler (2) and the skin's shadow map (4), as `shaders/hand.wgsl` numbers them.
pub fn shadow_layout_entries() -> [wgpu::BindGroupLayoutEntry; 4] {
    [
        uniform_entry(0),
        texture_entry(1, wgpu::TextureSampleType::Depth),
        sampler_entry(2, wgpu::SamplerBindingType::Comparison),
        texture_entry(4, wgpu::TextureSampleType::Depth),
    ]
}

/// The bind group entries that match [`shadow_layout_entries`].
pub fn shadow_entries<'a>(
    uniform: &'a wgpu::Buffer,
    shadow: &'a ShadowMaps,
) -> [wgpu::BindGroupEntry<'a>; 4] {
    [
        entry(0, uniform.as_entire_binding()),
        entry(1, wgpu::BindingResource::TextureView(&shadow.anatomy)),
        entry(2, wgpu::BindingResource::Sampler(&shadow.sampler)),
        entry(4, wgpu::BindingResource::TextureView(&shadow.skin)),
    ]
}

/// A bind group entry: `resource` at `binding`.
pub fn entry(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}

/// A `size` x `size` texture of `format` that a pass draws into and later passes sample.
pub fn square_target(
    device: &wgpu::Device,
    label: &str,
    size: u32,
    format: wgpu::TextureFormat,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&Default::default())
}
