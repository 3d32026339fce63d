// The hand pipelines: bones and muscle tubes (already in world space), the skin (deformed
// here by dual-quaternion skinning), and the floor that catches their shadow. Lit in linear
// space by a key and a fill light (Blinn-Phong) with per-vertex ambient occlusion; the key
// light casts shadows (a shadow map read with four bilinear comparison taps: a 3x3-texel
// percentage-closer filter). Colours are tone mapped with Khronos PBR Neutral and written
// premultiplied by alpha; the render target encodes sRGB.

struct Frame {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // w: 1 when the key light casts shadows.
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    // rgb: the skin's linear colour; w: its opacity (1 for an opaque skin).
    skin: vec4<f32>,
    // xyz: the floor's normal (towards the camera); w: how dark a full shadow is on it.
    floor_normal: vec4<f32>,
    // The floor's four corners (world, mm).
    floor_corners: array<vec4<f32>, 4>,
    // x: 1 when the skin casts its own shadow map (a translucent skin).
    flags: vec4<f32>,
};

// Each body's motion as a unit dual quaternion: real part at 2i, dual part at 2i + 1.
struct Bodies {
    dq: array<vec4<f32>, 128>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
@group(0) @binding(3) var<uniform> bodies: Bodies;
@group(0) @binding(4) var skin_shadow_map: texture_depth_2d;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) ao: f32,
};

struct SkinIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) ao: f32,
    @location(3) bodies: vec4<u32>,
    @location(4) weights: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) ao: f32,
};

// ---- Skinning -------------------------------------------------------------------------

struct Motion {
    real: vec4<f32>,
    dual: vec4<f32>,
};

// The normalised blend of up to four bodies' dual quaternions (Kavan et al. 2008), each
// flipped into the first one's hemisphere.
fn blended_motion(b: vec4<u32>, w: vec4<f32>) -> Motion {
    let first = bodies.dq[2u * b.x];
    var real = vec4<f32>(0.0);
    var dual = vec4<f32>(0.0);
    for (var i = 0u; i < 4u; i = i + 1u) {
        let r = bodies.dq[2u * b[i]];
        let s = select(1.0, -1.0, dot(r, first) < 0.0) * w[i];
        real = real + r * s;
        dual = dual + bodies.dq[2u * b[i] + 1u] * s;
    }
    let n = max(length(real), 1e-8);
    return Motion(real / n, dual / n);
}

fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    return v + 2.0 * cross(q.xyz, cross(q.xyz, v) + q.w * v);
}

// The translation of a unit dual quaternion: the vector part of 2 dual conj(real).
fn translation(m: Motion) -> vec3<f32> {
    return 2.0 * (m.real.w * m.dual.xyz - m.dual.w * m.real.xyz + cross(m.real.xyz, m.dual.xyz));
}

fn skinned_position(v: SkinIn) -> vec3<f32> {
    let m = blended_motion(v.bodies, v.weights);
    return rotate(m.real, v.position) + translation(m);
}

// ---- Vertex stages --------------------------------------------------------------------

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    out.ao = v.ao;
    return out;
}

@vertex
fn vs_skin(v: SkinIn) -> VertexOut {
    let m = blended_motion(v.bodies, v.weights);
    let world = rotate(m.real, v.position) + translation(m);
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = rotate(m.real, v.normal);
    out.color = frame.skin.rgb;
    out.ao = v.ao;
    return out;
}

// The floor: a quad over its four corners, two triangles from six vertex indices.
@vertex
fn vs_floor(@builtin(vertex_index) i: u32) -> VertexOut {
    var corner = array<u32, 6>(0u, 1u, 2u, 0u, 2u, 3u);
    let world = frame.floor_corners[corner[i]].xyz;
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = frame.floor_normal.xyz;
    out.color = vec3<f32>(0.0);
    out.ao = 1.0;
    return out;
}

// The depth passes from the key light.
@vertex
fn vs_shadow(v: VertexIn) -> @builtin(position) vec4<f32> {
    return frame.light_view_proj * vec4<f32>(v.position, 1.0);
}

@vertex
fn vs_skin_shadow(v: SkinIn) -> @builtin(position) vec4<f32> {
    return frame.light_view_proj * vec4<f32>(skinned_position(v), 1.0);
}

// ---- Lighting -------------------------------------------------------------------------

// How much of the key light reaches `world` (normal `n`) past what `map` holds: 0 in full
// shadow, 1 in full light. Points beyond the light's far plane (the floor) compare as the
// farthest depth, so casters still shadow them.
fn visibility_in(map: texture_depth_2d, world: vec3<f32>, n: vec3<f32>) -> f32 {
    // Offset along the normal (mm, about 3 shadow-map texels) against self-shadowing of
    // curved surfaces lit at a grazing angle.
    let p = frame.light_view_proj * vec4<f32>(world + n * 1.2, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let depth = min(ndc.z, 1.0);
    // Four bilinear comparison taps a texel apart: a 3x3-texel percentage-closer filter.
    let d = 0.5 / vec2<f32>(textureDimensions(map));
    let lit = 0.25 * (textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(-d.x, -d.y), depth)
        + textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(d.x, -d.y), depth)
        + textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(-d.x, d.y), depth)
        + textureSampleCompareLevel(map, shadow_sampler, uv + vec2<f32>(d.x, d.y), depth));
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
    return select(1.0, lit, inside);
}

// One bilinear comparison tap (a 2x2-texel filter): a quarter of `visibility_in`'s cost, for
// the skin, whose shadows on itself are broad and soft anyway.
fn visibility_tap(map: texture_depth_2d, world: vec3<f32>, n: vec3<f32>) -> f32 {
    let p = frame.light_view_proj * vec4<f32>(world + n * 1.2, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let lit = textureSampleCompareLevel(map, shadow_sampler, uv, min(ndc.z, 1.0));
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
    return select(1.0, lit, inside);
}

// The key light's visibility for bones and muscles: the skin's own map does not shadow
// what lies under a translucent skin.
fn anatomy_visibility(world: vec3<f32>, n: vec3<f32>) -> f32 {
    if (frame.key_dir.w < 0.5) {
        return 1.0;
    }
    return visibility_in(shadow_map, world, n);
}

// The key light's visibility for the skin: everything casts, a translucent skin as fully as
// an opaque one; one tap per map.
fn full_visibility(world: vec3<f32>, n: vec3<f32>) -> f32 {
    if (frame.key_dir.w < 0.5) {
        return 1.0;
    }
    var v = visibility_tap(shadow_map, world, n);
    if (frame.flags.x > 0.5) {
        v = min(v, visibility_tap(skin_shadow_map, world, n));
    }
    return v;
}

fn light(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, strength: f32, shininess: f32) -> vec2<f32> {
    let diffuse = max(dot(n, l), 0.0) * strength;
    let h = normalize(l + v);
    let specular = pow(max(dot(n, h), 0.0), shininess) * strength * step(0.0, dot(n, l));
    return vec2<f32>(diffuse, specular);
}

// Khronos PBR Neutral tone mapping (Khronos 3D Commerce, 2024): linear colours near the
// base colour pass unchanged, highlights roll off towards white without hue shifts.
fn pbr_neutral(color: vec3<f32>) -> vec3<f32> {
    let start = 0.8 - 0.04;
    let desaturation = 0.15;
    let x = min(color.r, min(color.g, color.b));
    let offset = select(0.04, x - 6.25 * x * x, x < 0.08);
    var c = color - offset;
    let peak = max(c.r, max(c.g, c.b));
    if (peak < start) {
        return c;
    }
    let d = 1.0 - start;
    let new_peak = 1.0 - d * d / (peak + d - start);
    c = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(c, vec3<f32>(new_peak), g);
}

// The lit, tone-mapped colour of a surface of `albedo` at `world` with normal `normal`,
// ambient occlusion `ao` and key-light visibility `visibility`.
fn shade(albedo: vec3<f32>, world: vec3<f32>, normal: vec3<f32>, ao: f32, visibility: f32, shininess: f32) -> vec3<f32> {
    var n = normalize(normal);
    let v = normalize(frame.eye.xyz - world);
    // Light both faces the same way, seen from the camera.
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    let key = light(n, v, normalize(frame.key_dir.xyz), 0.85, shininess) * visibility;
    let fill = light(n, v, normalize(frame.fill_dir.xyz), 0.35, 8.0);
    let ambient = 0.16;
    // Occlusion darkens the light that arrives from all around (ambient and fill) fully and
    // the key light by half: a crevice is dim even where the key light reaches into it.
    let diffuse = (ambient + fill.x) * ao + key.x * (0.5 + 0.5 * ao);
    let rgb = albedo * diffuse + vec3<f32>(0.18) * (key.y + 0.3 * fill.y) * ao;
    return pbr_neutral(rgb);
}

// ---- Fragment stages ------------------------------------------------------------------

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let visibility = anatomy_visibility(in.world, normalize(in.normal));
    return vec4<f32>(shade(in.color, in.world, in.normal, in.ao, visibility, 32.0), 1.0);
}

// The skin: opaque, or translucent with a rim (Schlick-like: grazing views see more skin),
// so the shell's outline reads while the anatomy shows through its faces.
@fragment
fn fs_skin(in: VertexOut) -> @location(0) vec4<f32> {
    return skin_color(in, full_visibility(in.world, normalize(in.normal)));
}

// A translucent skin's far side, seen through its near side and the anatomy: lit without
// the shadow lookups, which would cost as much as the near side's and change little.
@fragment
fn fs_skin_far(in: VertexOut) -> @location(0) vec4<f32> {
    return skin_color(in, 1.0);
}

fn skin_color(in: VertexOut, visibility: f32) -> vec4<f32> {
    let rgb = shade(in.color, in.world, in.normal, in.ao, visibility, 12.0);
    let v = normalize(frame.eye.xyz - in.world);
    let facing = abs(dot(normalize(in.normal), v));
    let rim = pow(1.0 - facing, 3.0);
    let alpha = select(mix(frame.skin.w, 0.85, rim), 1.0, frame.skin.w >= 1.0);
    return vec4<f32>(rgb * alpha, alpha);
}

// The shadow catcher: black, as opaque as the shadow is dark, nothing where lit.
@fragment
fn fs_floor(in: VertexOut) -> @location(0) vec4<f32> {
    // The floor's shadow is the one seen whole, so it gets the four-tap filter: of the
    // translucent skin's map where there is one (the skin holds everything else), else of the
    // anatomy's (with an opaque skin in it).
    let n = frame.floor_normal.xyz;
    var visibility = 1.0;
    if (frame.flags.x > 0.5) {
        visibility = visibility_in(skin_shadow_map, in.world, n);
    } else {
        visibility = visibility_in(shadow_map, in.world, n);
    }
    let shadow = 1.0 - visibility;
    return vec4<f32>(0.0, 0.0, 0.0, shadow * frame.floor_normal.w);
}
