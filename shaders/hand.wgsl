// The hand pipeline: bones and muscle tubes, already in world space, lit by a key and a fill
// light (Blinn-Phong). Colours are linear; the render target encodes sRGB.

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

fn light(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, strength: f32, shininess: f32) -> vec2<f32> {
    let diffuse = max(dot(n, l), 0.0) * strength;
    let h = normalize(l + v);
    let specular = pow(max(dot(n, h), 0.0), shininess) * strength * step(0.0, dot(n, l));
    return vec2<f32>(diffuse, specular);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    let v = normalize(frame.eye.xyz - in.world);
    // Light both faces the same way, seen from the camera.
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    let key = light(n, v, normalize(frame.key_dir.xyz), 0.85, 32.0);
    let fill = light(n, v, normalize(frame.fill_dir.xyz), 0.35, 8.0);
    let ambient = 0.12;
    let rgb = in.color * (ambient + key.x + fill.x) + vec3<f32>(0.18) * (key.y + 0.3 * fill.y);
    return vec4<f32>(rgb, 1.0);
}
