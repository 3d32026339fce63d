// The hand pipelines: bones and muscle tubes (already in world space), the skin (deformed
// here by dual-quaternion skinning), and the floor that catches their shadow. Lit in linear
// space by a key and a fill light (Blinn-Phong) with per-vertex ambient occlusion; the key
// light casts shadows (a shadow map read with four bilinear comparison taps: a 3x3-texel
// percentage-closer filter; the floor reads a coverage mask of it). Colours are tone mapped
// with Khronos PBR Neutral and written premultiplied by alpha; the render target encodes
// sRGB.

struct Frame {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    // rgb: the skin's linear colour; w: its opacity (1 for an opaque skin).
    skin: vec4<f32>,
    // xyz: the floor's normal (towards the camera); w: how dark a full shadow is on it.
    floor_normal: vec4<f32>,
};

// What a renderer draws, fixed when its pipelines are built. Pipeline constants rather than
// uniforms: a software rasteriser runs both sides of a branch on a uniform under a mask, so
// a switch in the uniforms would cost every fragment the shadow lookups with shadows off
// (about 70 ms of a 1280x720 MSAA 4 frame on lavapipe); a constant's dead side is compiled
// out.
// Whether the key light casts shadows.
override SHADOWS: bool = false;
// Whether a translucent skin casts into its own shadow map.
override SKIN_SHADOW_MAP: bool = false;
// The floor mask's texels along a side.
override FLOOR_MASK_TEXELS: f32 = 1.0;

// A hinge whose skin wraps round its head on the outside of the bend (`Knuckle` in the model
// crate): xyz a point on its axis at rest and w its angle from rest (radians); its unit axis
// and w the parent body's index; the outside of the bend at rest and w the rest bend.
struct Knuckle {
    origin: vec4<f32>,
    axis: vec4<f32>,
    outside: vec4<f32>,
};

// Each body's motion as a unit dual quaternion: real part at 2i, dual part at 2i + 1; then
// the skin's twist joint (the forearm's pronation): xyz a point on its axis at rest and w its
// angle (radians), and its unit axis (all 0 where the skin has none); then the knuckles.
struct Bodies {
    dq: array<vec4<f32>, 128>,
    twist_origin: vec4<f32>,
    twist_axis: vec4<f32>,
    knuckles: array<Knuckle, 63>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
@group(0) @binding(3) var<uniform> bodies: Bodies;
@group(0) @binding(4) var skin_shadow_map: texture_depth_2d;
@group(0) @binding(5) var floor_mask: texture_2d<f32>;
@group(0) @binding(6) var mask_sampler: sampler;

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
    // The change of the vertex's section's area per radian of the twist joint, over its area.
    @location(5) swell: f32,
    // The knuckle whose band the vertex lies in, plus one (0: none), and how much of its wrap
    // the vertex takes.
    @location(6) knuckle: u32,
    @location(7) wrap: f32,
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

// The rest position with its section's area kept at the twist joint's angle: the offset from
// the axis scaled by 1 / sqrt(1 + angle swell), that at least 0.25 (as `SkinTwist` in the
// model crate, the reference).
fn rest_position(v: SkinIn) -> vec3<f32> {
    let growth = 1.0 + bodies.twist_origin.w * v.swell;
    if (growth == 1.0) {
        return v.position;
    }
    let d = v.position - bodies.twist_origin.xyz;
    let along = bodies.twist_axis.xyz * dot(d, bodies.twist_axis.xyz);
    return bodies.twist_origin.xyz + along + (d - along) * inverseSqrt(max(growth, 0.25));
}

// A vertex's rest position and normal before the blend, both wrapped round its knuckle's head.
struct Rest {
    position: vec3<f32>,
    normal: vec3<f32>,
};

fn quat_mul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

// The nearest direction of the skin's normal at rest to `psi` on a bend of `rest_bend` seen
// from its outside (`normal_at_rest` in the model crate).
fn normal_at_rest(psi: f32, rest_bend: f32) -> f32 {
    let half = 0.5 * rest_bend;
    if (rest_bend >= 0.0) {
        return clamp(psi, -half, half);
    }
    return select(half, -half, psi < 0.0);
}

// The rest position and normal of `v`, blended by `m`, with its section's area kept at the
// twist joint's angle and wrapped round its knuckle's head on the outside of the bend (as
// `Knuckle::wrap` in the model crate, the reference).
fn wrapped_rest(v: SkinIn, m: Motion) -> Rest {
    var out = Rest(rest_position(v), v.normal);
    if (v.knuckle == 0u || v.wrap <= 0.0) {
        return out;
    }
    let k = bodies.knuckles[v.knuckle - 1u];
    let bend = k.origin.w;
    if (bend == 0.0) {
        return out;
    }
    let axis = k.axis.xyz;
    let parent = bodies.dq[2u * u32(k.axis.w)];
    var q = quat_mul(vec4<f32>(-parent.xyz, parent.w), m.real);
    q = select(q, -q, q.w < 0.0);
    let side = select(1.0, -1.0, k.outside.w + bend < 0.0);
    let rest_bend = k.outside.w * side;
    let angle = bend * side;
    let turn = clamp(2.0 * atan2(dot(q.xyz, axis), q.w) * side, min(angle, 0.0), max(angle, 0.0));
    let d = out.position - k.origin.xyz;
    let across = dot(d, axis);
    let radial = d - axis * across;
    let own = atan2(dot(d, cross(axis, k.outside.xyz)), dot(d, k.outside.xyz) * side);
    let at_rest = normal_at_rest(own, rest_bend);
    let height = length(radial) * cos(own - at_rest);
    if (height <= 0.0) {
        return out;
    }
    let fade = v.wrap * smoothstep(0.3, 0.8, height * inverseSqrt(height * height + across * across));
    let posed = own + turn;
    let wrapped = clamp(posed, -0.5 * rest_bend, 0.5 * rest_bend + angle);
    let scale = 1.0 + (cos(own - at_rest) / cos(posed - wrapped) - 1.0) * fade;
    let normal_turn = (wrapped - at_rest - turn) * side * fade;
    out.position = k.origin.xyz + axis * across + radial * scale;
    out.normal = rotate(vec4<f32>(axis * sin(0.5 * normal_turn), cos(0.5 * normal_turn)), out.normal);
    return out;
}

fn skinned_position(rest: vec3<f32>, m: Motion) -> vec3<f32> {
    return rotate(m.real, rest) + translation(m);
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
    let rest = wrapped_rest(v, m);
    let world = skinned_position(rest.position, m);
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = rotate(m.real, rest.normal);
    out.color = frame.skin.rgb;
    out.ao = v.ao;
    return out;
}

// The floor: the tiles of it that can be in shadow (world, mm).
@vertex
fn vs_floor(@location(0) world: vec3<f32>) -> VertexOut {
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
    let m = blended_motion(v.bodies, v.weights);
    return frame.light_view_proj * vec4<f32>(skinned_position(wrapped_rest(v, m).position, m), 1.0);
}

// ---- Lighting -------------------------------------------------------------------------

// Where `world` falls in the key light's view (texture coordinates).
fn light_uv(world: vec3<f32>) -> vec2<f32> {
    let p = frame.light_view_proj * vec4<f32>(world, 1.0);
    return vec2<f32>(p.x / p.w * 0.5 + 0.5, 0.5 - p.y / p.w * 0.5);
}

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
    if (!SHADOWS) {
        return 1.0;
    }
    return visibility_in(shadow_map, world, n);
}

// The key light's visibility for the skin: everything casts, a translucent skin as fully as
// an opaque one. An opaque skin is the whole picture, so it reads the anatomy's map (which
// holds the skin too) with the four-tap filter: with one tap, a finger's shadow on the palm
// showed stair steps at 960x540 (four cost 4 % of a 1280x720 frame). Through a translucent
// skin the anatomy shows, so one tap per map suffices there.
fn full_visibility(world: vec3<f32>, n: vec3<f32>) -> f32 {
    if (!SHADOWS) {
        return 1.0;
    }
    if (!SKIN_SHADOW_MAP) {
        return visibility_in(shadow_map, world, n);
    }
    return min(visibility_tap(shadow_map, world, n), visibility_tap(skin_shadow_map, world, n));
}

// x^(2^doublings) by repeated squaring: a Blinn-Phong lobe without pow's exp2(log2) (the
// costliest call in these shaders on a software rasteriser).
fn lobe(x: f32, doublings: u32) -> f32 {
    var y = x;
    for (var i = 0u; i < doublings; i = i + 1u) {
        y = y * y;
    }
    return y;
}

// Diffuse and specular strength of a light from unit direction `l` (normalised on the CPU)
// on a surface of unit normal `n` seen from unit direction `v`; the specular exponent is
// 2^doublings.
fn light(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, strength: f32, doublings: u32) -> vec2<f32> {
    let n_l = dot(n, l);
    let diffuse = max(n_l, 0.0) * strength;
    let h = normalize(l + v);
    let specular = lobe(max(dot(n, h), 0.0), doublings) * strength * step(0.0, n_l);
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

// The lit, tone-mapped colour of a surface of `albedo` at `world` with unit normal `n`,
// ambient occlusion `ao`, key-light visibility `visibility` and a key highlight of exponent
// 2^doublings.
fn shade(albedo: vec3<f32>, world: vec3<f32>, n_in: vec3<f32>, ao: f32, visibility: f32, doublings: u32) -> vec3<f32> {
    let v = normalize(frame.eye.xyz - world);
    // Light both faces the same way, seen from the camera.
    let n = select(n_in, -n_in, dot(n_in, v) < 0.0);
    let key = light(n, v, frame.key_dir.xyz, 0.85, doublings) * visibility;
    let fill = light(n, v, frame.fill_dir.xyz, 0.35, 3u);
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
    let n = normalize(in.normal);
    let visibility = anatomy_visibility(in.world, n);
    return vec4<f32>(shade(in.color, in.world, n, in.ao, visibility, 5u), 1.0);
}

// The skin: opaque, or translucent with a rim (Schlick-like: grazing views see more skin),
// so the shell's outline reads while the anatomy shows through its faces.
@fragment
fn fs_skin(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    return skin_color(in, n, full_visibility(in.world, n));
}

// A translucent skin's far side, seen through its near side and the anatomy: lit without
// the shadow lookups, which would cost as much as the near side's and change little.
@fragment
fn fs_skin_far(in: VertexOut) -> @location(0) vec4<f32> {
    return skin_color(in, normalize(in.normal), 1.0);
}

fn skin_color(in: VertexOut, n: vec3<f32>, visibility: f32) -> vec4<f32> {
    let rgb = shade(in.color, in.world, n, in.ao, visibility, 4u);
    let v = normalize(frame.eye.xyz - in.world);
    let facing = abs(dot(n, v));
    let rim = pow(1.0 - facing, 3.0);
    let alpha = select(mix(frame.skin.w, 0.85, rim), 1.0, frame.skin.w >= 1.0);
    return vec4<f32>(rgb * alpha, alpha);
}

// The shadow catcher: black, as opaque as the floor mask says the light's view is covered
// there (one bilinear tap), nothing where lit.
@fragment
fn fs_floor(in: VertexOut) -> @location(0) vec4<f32> {
    let uv = light_uv(in.world);
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
    let covered = select(0.0, textureSampleLevel(floor_mask, mask_sampler, uv, 0.0).r, inside);
    if (covered <= 0.0) {
        discard;
    }
    return vec4<f32>(0.0, 0.0, 0.0, covered * frame.floor_normal.w);
}

// ---- The floor mask -------------------------------------------------------------------

// One triangle over the whole target.
@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

// The share of the shadow map's texels around one mask texel that hold a caster: a tent
// two mask texels wide (4x4 evenly spaced reads of 2x2 texels each), so that neighbouring texels overlap and
// the floor's bilinear reading of the mask has no stair steps at the shadow's edge. Of the
// translucent skin's map where there is one (the skin holds everything else), else of the
// anatomy's (with an opaque skin in it).
@fragment
fn fs_floor_mask(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    var covered = 0.0;
    if (SKIN_SHADOW_MAP) {
        covered = coverage(skin_shadow_map, pixel.xy);
    } else {
        covered = coverage(shadow_map, pixel.xy);
    }
    return vec4<f32>(covered, 0.0, 0.0, 1.0);
}

fn coverage(map: texture_depth_2d, pixel: vec2<f32>) -> f32 {
    let size = vec2<f32>(textureDimensions(map));
    let block = size.x / FLOOR_MASK_TEXELS;
    let centre = pixel * block;
    var covered = 0.0;
    var total = 0.0;
    for (var j = 0; j < 4; j = j + 1) {
        for (var i = 0; i < 4; i = i + 1) {
            // Offsets -0.75..0.75 of the window (two mask texels), tent-weighted; each read
            // lands on a texel corner, so the comparison sampler's bilinear filter averages
            // the 2x2 texels around it (a depth compared with the far plane passes only where
            // nothing was drawn). Comparison reads rather than loads: GLSL has no texel
            // fetch from depth textures.
            let t = (vec2<f32>(f32(i), f32(j)) - 1.5) / 2.0;
            let w = (1.0 - abs(t.x)) * (1.0 - abs(t.y));
            let at = round(centre + t * 2.0 * block);
            let empty = textureSampleCompareLevel(map, shadow_sampler, at / size, 1.0);
            covered = covered + w * (1.0 - empty);
            total = total + w;
        }
    }
    return covered / total;
}
