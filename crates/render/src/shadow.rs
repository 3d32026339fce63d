//! The key light's shadow maps: the scene's depth seen from the light, drawn before each
//! frame, so bones, muscles and skin shadow one another; the main pass samples it with four
//! bilinear comparison taps, a 3x3-texel percentage-closer filter, for soft edges. At 1024
//! texels and one tap, bones lit at a grazing angle showed stair-stepped shadow edges in a
//! 960x540 hand frame; 2048 texels and four taps remove them.

use glam::{Mat4, Vec3};

use crate::bindings::{entry, sampler_entry, slot, square_target, texture_entry, uniform_entry};

/// Texels along each side of the shadow map: over the whole arm (about 700 mm across) a
/// texel is about 0.35 mm, a tenth of a tendon's width.
pub const SHADOW_MAP_SIZE: u32 = 2048;
/// Texels along each side of a translucent skin's shadow map: the skin is smooth, so half the
/// anatomy's resolution (0.7 mm a texel, read with the four-tap filter on the floor) is enough,
/// and a quarter of the texels to rasterise and clear (`hand-render bench`'s studio case
/// measures what that saves on a given adapter).
pub const SKIN_SHADOW_MAP_SIZE: u32 = 1024;
/// The light's view reaches this much beyond the model's rest bounds (fraction of their
/// radius), so moving fingers stay inside it.
const REACH: f32 = 0.15;

/// The light's view and projection for a key light shining along `-key_dir` onto a model
/// whose rest bounds are `lo`..`hi`: an orthographic box around their bounding sphere.
pub fn light_view_projection(key_dir: Vec3, (lo, hi): (Vec3, Vec3)) -> Mat4 {
    let centre = (lo + hi) / 2.0;
    let radius = ((hi - lo).length() / 2.0 * (1.0 + REACH)).max(1.0);
    let towards = key_dir.normalize();
    let up = if towards.dot(Vec3::Z).abs() > 0.9 {
        Vec3::X
    } else {
        Vec3::Z
    };
    let view = glam::camera::rh::view::look_at_mat4(centre + towards * radius * 2.0, centre, up);
    let projection = glam::camera::rh::proj::directx::orthographic(
        -radius,
        radius,
        -radius,
        radius,
        radius,
        radius * 3.0,
    );
    projection * view
}

/// The key light's two shadow maps, the anatomy's (bones, muscles and an opaque skin) and a
/// translucent skin's, and the sampler that compares against them. A translucent skin keeps
/// its own map so that it does not darken the bones it shows: only the skin and the floor
/// read both.
pub struct ShadowMaps {
    /// Where the anatomy's depth from the light is drawn.
    pub anatomy: wgpu::TextureView,
    /// Where a translucent skin's depth from the light is drawn.
    pub skin: wgpu::TextureView,
    /// The comparison sampler the main pass reads them with.
    pub sampler: wgpu::Sampler,
}

impl ShadowMaps {
    /// The layout entries of the frame uniforms, the anatomy's shadow map, its comparison
    /// sampler and the skin's shadow map: what every pass that reads the maps binds.
    pub fn layout_entries() -> [wgpu::BindGroupLayoutEntry; 4] {
        [
            uniform_entry(slot::FRAME),
            texture_entry(slot::SHADOW_MAP, wgpu::TextureSampleType::Depth),
            sampler_entry(slot::SHADOW_SAMPLER, wgpu::SamplerBindingType::Comparison),
            texture_entry(slot::SKIN_SHADOW_MAP, wgpu::TextureSampleType::Depth),
        ]
    }

    /// The bind group entries that match [`ShadowMaps::layout_entries`], with `uniform` the
    /// frame's uniform buffer.
    pub fn entries<'a>(&'a self, uniform: &'a wgpu::Buffer) -> [wgpu::BindGroupEntry<'a>; 4] {
        [
            entry(slot::FRAME, uniform.as_entire_binding()),
            entry(
                slot::SHADOW_MAP,
                wgpu::BindingResource::TextureView(&self.anatomy),
            ),
            entry(
                slot::SHADOW_SAMPLER,
                wgpu::BindingResource::Sampler(&self.sampler),
            ),
            entry(
                slot::SKIN_SHADOW_MAP,
                wgpu::BindingResource::TextureView(&self.skin),
            ),
        ]
    }

    /// Both maps in depth `format`; the skin's is one texel when no translucent skin needs it.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, skin_map: bool) -> Self {
        let map = |label: &str, size: u32| square_target(device, label, size, format);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        Self {
            anatomy: map("anatomy shadow map", SHADOW_MAP_SIZE),
            skin: map(
                "skin shadow map",
                if skin_map { SKIN_SHADOW_MAP_SIZE } else { 1 },
            ),
            sampler,
        }
    }
}

/// Depth bias of the shadow passes, against shadow acne on surfaces facing the light.
pub const SHADOW_BIAS: wgpu::DepthBiasState = wgpu::DepthBiasState {
    constant: 2,
    slope_scale: 2.0,
    clamp: 0.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_light_sees_the_whole_model_in_depth_range() {
        let bounds = (
            Vec3::new(-100.0, -50.0, -20.0),
            Vec3::new(300.0, 80.0, 60.0),
        );
        for key in [Vec3::Z, Vec3::new(0.3, -0.8, 0.5), -Vec3::X] {
            let m = light_view_projection(key, bounds);
            for k in 0..8 {
                let corner = Vec3::new(
                    if k & 1 == 0 { bounds.0.x } else { bounds.1.x },
                    if k & 2 == 0 { bounds.0.y } else { bounds.1.y },
                    if k & 4 == 0 { bounds.0.z } else { bounds.1.z },
                );
                let p = m.project_point3(corner);
                assert!(
                    p.x.abs() <= 1.0 && p.y.abs() <= 1.0,
                    "{key} {corner} -> {p}"
                );
                assert!((0.0..=1.0).contains(&p.z), "{key} {corner} -> {p}");
            }
            // Nearer the light is shallower.
            let centre = (bounds.0 + bounds.1) / 2.0;
            let near = m.project_point3(centre + key.normalize() * 50.0).z;
            assert!(near < m.project_point3(centre).z);
        }
    }
}
