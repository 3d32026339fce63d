//! The pieces the render passes' bind groups and targets share: the shader's binding slots by
//! name, layout entries by kind, bind group entries, and a square texture that one pass draws
//! into and a later one samples.

/// The `@group(0)` binding slots of `shaders/hand.wgsl`, by the name of the variable each
/// binds there (a test reads the shader and holds these to it).
pub mod slot {
    /// `frame`: the frame's uniforms (camera, lights, settings).
    pub const FRAME: u32 = 0;
    /// `shadow_map`: the anatomy's depth from the key light.
    pub const SHADOW_MAP: u32 = 1;
    /// `shadow_sampler`: the comparison sampler the shadow maps are read with.
    pub const SHADOW_SAMPLER: u32 = 2;
    /// `bodies`: each rigid body's transform this frame.
    pub const BODIES: u32 = 3;
    /// `skin_shadow_map`: a translucent skin's depth from the key light.
    pub const SKIN_SHADOW_MAP: u32 = 4;
    /// `floor_mask`: the floor's shadow coverage.
    pub const FLOOR_MASK: u32 = 5;
    /// `mask_sampler`: the bilinear sampler the floor mask is read with.
    pub const MASK_SAMPLER: u32 = 6;
}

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

#[cfg(test)]
mod tests {
    use super::slot;

    #[test]
    fn the_slots_are_the_shaders_binding_numbers() {
        let shader = include_str!("../../../shaders/hand.wgsl");
        let declared: Vec<(u32, &str)> = shader
            .lines()
            .filter_map(|line| {
                let rest = line.trim().strip_prefix("@group(0) @binding(")?;
                let (number, rest) = rest.split_once(')')?;
                let name = rest.split_once("var")?.1.split(':').next()?;
                let name = name.rsplit(['>', ' ']).next()?.trim();
                Some((number.parse().ok()?, name))
            })
            .collect();
        let named = [
            (slot::FRAME, "frame"),
            (slot::SHADOW_MAP, "shadow_map"),
            (slot::SHADOW_SAMPLER, "shadow_sampler"),
            (slot::BODIES, "bodies"),
            (slot::SKIN_SHADOW_MAP, "skin_shadow_map"),
            (slot::FLOOR_MASK, "floor_mask"),
            (slot::MASK_SAMPLER, "mask_sampler"),
        ];
        assert_eq!(declared, named);
    }
}
