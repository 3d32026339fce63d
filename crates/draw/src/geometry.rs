//! What is drawn, as one world-space triangle list per frame: every bone mesh moved by its
//! body's pose, and every muscle as a tube swept along its B-spline, coloured by activation.

use glam::{Quat, Vec3};
use hand_model::mesh::{bounds, ring_strip_indices};
use hand_model::pose::{RigidTransform, muscle_points};
use hand_model::{BodyId, Mesh, Model, Muscle, Skin};

use crate::belly::BellyProfile;
use crate::skin_clearance::SkinClearance;
use crate::tube_occlusion::TubeOcclusion;

/// One vertex: world position, normal, linear colour and ambient factor.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Position (mm).
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Linear RGB.
    pub color: [f32; 3],
    /// Ambient occlusion: 1 for open sky.
    pub ao: f32,
}

/// Bone colour (linear RGB): an ivory.
const BONE: Vec3 = Vec3::new(0.78, 0.72, 0.58);
/// Vertices around a tube (8: at a 1.4 mm radius the facets are under a pixel wide in a
/// 1280x720 frame of the whole arm; the bellies, off the hand's frame, look octagonal only
/// close up).
const TUBE_SIDES: usize = 8;
/// Tube rings per knot interval. The thesis draws cylinders at t steps of 0.1; 3 rings per
/// interval (control points are 3-20 mm apart) follow the curve within FLIP mean 0.003 of 4
/// rings and 10 sides, and draw 30 % faster on lavapipe.
const TUBE_STEPS: usize = 3;

/// The triangle topology of the hand, fixed for a model, and the per-frame vertex fill.
pub struct HandGeometry {
    model: Model,
    meshes: Vec<Mesh>,
    /// Per bone, each vertex's ambient factor, baked over its body's bones.
    ambient: Vec<Vec<f32>>,
    indices: Vec<u32>,
    vertex_count: usize,
    /// Per muscle, its belly and tendon radii along the path.
    profiles: Vec<BellyProfile>,
    /// A colour for every muscle's tendon, blended into its belly's along the tapers; `None`
    /// draws each muscle in one colour.
    tendon_color: Option<Vec3>,
    /// Scratch: the colour of each ring of the muscle being swept.
    ring_colors: Vec<[f32; 3]>,
    /// Scratch: control points, samples and radii of the muscle being swept.
    points: Vec<Vec3>,
    samples: Vec<Vec3>,
    radii: Vec<f32>,
    /// Scratch: this frame's tube segments, which shade the bones under them.
    tubes: TubeOcclusion,
    /// The skin drawn over the tubes, which keeps them under it; `None` draws them whole.
    clearance: Option<SkinClearance>,
}

impl HandGeometry {
    /// The geometry of `model` with its bone `meshes` (bone order).
    pub fn new(model: &Model, meshes: Vec<Mesh>) -> Self {
        let mut indices = Vec::new();
        let mut base = 0u32;
        for mesh in &meshes {
            indices.extend(mesh.indices.iter().map(|i| base + i));
            base += mesh.positions.len() as u32;
        }
        for muscle in &model.muscles {
            let rings = muscle.path.interval_count() * TUBE_STEPS + 1;
            // The rings run counter-clockwise about the tangent (see `sweep_tube`).
            ring_strip_indices(base, rings, TUBE_SIDES, &mut indices);
            base += (rings * TUBE_SIDES) as u32;
        }
        // Each body's bones occlude one another rigidly.
        let mut ambient = vec![Vec::new(); meshes.len()];
        for body in &model.bodies {
            let group: Vec<&Mesh> = body.bones.iter().map(|&b| &meshes[b.index()]).collect();
            for (b, ao) in body.bones.iter().zip(crate::ao::bake(&group)) {
                ambient[b.index()] = ao;
            }
        }
        let mut geometry = Self {
            model: model.clone(),
            meshes,
            ambient,
            indices,
            vertex_count: base as usize,
            profiles: Vec::new(),
            tendon_color: None,
            ring_colors: Vec::new(),
            points: Vec::new(),
            samples: Vec::new(),
            radii: Vec::new(),
            tubes: TubeOcclusion::default(),
            clearance: None,
        };
        let rest = vec![RigidTransform::IDENTITY; model.bodies.len()];
        for (i, muscle) in model.muscles.iter().enumerate() {
            geometry.sample_muscle(i, &rest);
            let profile = BellyProfile::new(model, muscle, &geometry.samples);
            geometry.profiles.push(profile);
        }
        geometry
    }

    /// Draws every tendon in `color` (linear RGB), blended into its belly's colour along the
    /// taper at the musculotendinous junction.
    pub fn with_tendon_color(mut self, color: [f32; 3]) -> Self {
        self.tendon_color = Some(Vec3::from(color));
        self
    }

    /// Keeps every tube under `skin` (bound to this model's bodies) as each pose deforms it:
    /// a ring is no thicker than its centre's depth under the skin less
    /// [`crate::skin_clearance::CLEARANCE_MM`] (see [`SkinClearance`]).
    pub fn with_skin(mut self, skin: &Skin) -> Self {
        self.clearance = Some(SkinClearance::new(skin.clone()));
        self
    }

    /// Per muscle (model order), where its belly ends and its tendon begins as drawn: the
    /// fibres' share of its rest path.
    pub fn junctions(&self) -> Vec<f32> {
        self.profiles.iter().map(BellyProfile::junction).collect()
    }

    /// The triangle list's indices (the same every frame).
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// How many vertices [`HandGeometry::fill`] writes.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// How many bodies the model has.
    pub fn body_count(&self) -> usize {
        self.model.bodies.len()
    }

    /// Every bone vertex at rest.
    pub fn rest_points(&self) -> Vec<Vec3> {
        self.meshes
            .iter()
            .flat_map(|m| m.positions.iter().copied())
            .collect()
    }

    /// The hand's long axis (wrist to middle MCP), or x for a model without those joints.
    pub fn long_axis(&self) -> Vec3 {
        hand_model::frame::HandFrame::of(&self.model).map_or(Vec3::X, |f| f.long)
    }

    /// The box (lowest, highest corner) around every bone and muscle control point at rest.
    pub fn rest_bounds(&self) -> (Vec3, Vec3) {
        let bones = self.meshes.iter().flat_map(|m| m.positions.iter().copied());
        let muscles = self
            .model
            .muscles
            .iter()
            .flat_map(|m| m.points.iter().map(|p| p.rest));
        bounds(bones.chain(muscles))
    }

    /// Writes every vertex for bodies at `bodies` (each body's motion from rest) and muscles
    /// in `colors` (linear RGB, model order; a missing one is drawn relaxed); each bone
    /// vertex's ambient factor is its baked one times what this frame's tubes leave it.
    pub fn fill(&mut self, bodies: &[RigidTransform], colors: &[[f32; 3]], out: &mut Vec<Vertex>) {
        out.clear();
        self.tubes.clear();
        self.pose_skin(bodies);
        out.reserve(self.vertex_count);
        for ((bone, mesh), ambient) in self.model.bones.iter().zip(&self.meshes).zip(&self.ambient)
        {
            let t = bodies[bone.body.index()];
            out.extend(mesh.positions.iter().zip(&mesh.normals).zip(ambient).map(
                |((p, n), ao)| Vertex {
                    position: t.apply(*p).to_array(),
                    normal: (t.rotation * *n).to_array(),
                    color: BONE.to_array(),
                    ao: *ao,
                },
            ));
        }
        for i in 0..self.model.muscles.len() {
            self.sample_tube(i, bodies);
            let color = colors
                .get(i)
                .copied()
                .unwrap_or_else(|| crate::colormap::sequential(0.0));
            self.ring_colors.clear();
            match self.tendon_color {
                Some(tendon) => self.ring_colors.extend(
                    self.profiles[i]
                        .belly_share()
                        .iter()
                        .map(|&w| tendon.lerp(Vec3::from(color), w).to_array()),
                ),
                None => self.ring_colors.resize(self.samples.len(), color),
            }
            sweep_tube(&self.samples, &self.radii, &self.ring_colors, out);
            self.tubes.add_tube(&self.samples, &self.radii);
        }
        self.tubes.build();
        let bone_vertices: usize = self.meshes.iter().map(|m| m.positions.len()).sum();
        shade_in_parallel(&self.tubes, &mut out[..bone_vertices]);
    }
}

/// One muscle's tube at rest, for export: rings of vertices around its centreline, its
/// triangles, and for each ring the bodies its centreline point moves with and how much (the
/// B-spline's weights of the control points on each body, at most four, summing to one).
pub struct RestTube {
    /// Vertex positions (mm), ring by ring, insertion first.
    pub positions: Vec<Vec3>,
    /// Unit normals.
    pub normals: Vec<Vec3>,
    /// Triangles, indexing `positions`.
    pub indices: Vec<u32>,
    /// Per ring, `(body, weight)` pairs (weight 0 for unused slots).
    pub ring_bodies: Vec<[(BodyId, f32); 4]>,
    /// Vertices per ring.
    pub sides: usize,
}

/// The bodies a tube ring at a centreline sample follows, with their weights: each control
/// point's B-spline `weights`, given to its body, or for a point that follows only a share
/// of its body's turn, split between the body (that share) and the body's parent (the
/// rest), or for a pulley's point half each. Linear blending approximates the partial
/// turn. At most four bodies,
/// the heaviest, their weights scaled back to a sum of one.
fn ring_influences(muscle: &Muscle, weights: &[(u32, f32); 4]) -> [(BodyId, f32); 4] {
    let mut bodies: Vec<(BodyId, f32)> = Vec::with_capacity(8);
    let mut add = |body: BodyId, w: f32| match bodies.iter_mut().find(|(b, _)| *b == body) {
        Some(slot) => slot.1 += w,
        None => bodies.push((body, w)),
    };
    for &(point, w) in weights {
        let point = &muscle.points[point as usize];
        match (point.share, point.pulley) {
            (Some(share), _) => {
                add(point.body, w * share.fraction);
                add(share.parent, w * (1.0 - share.fraction));
            }
            // It rides one bone or the other, or the corner between them: half each.
            (None, Some(pulley)) => {
                add(point.body, 0.5 * w);
                add(pulley.parent, 0.5 * w);
            }
            (None, None) => add(point.body, w),
        }
    }
    bodies.retain(|&(_, w)| w > 0.0);
    bodies.sort_by(|a, b| b.1.total_cmp(&a.1));
    bodies.truncate(4);
    let total: f32 = bodies.iter().map(|(_, w)| w).sum();
    let mut ring = [(BodyId::new(0), 0.0); 4];
    for (slot, &(body, w)) in ring.iter_mut().zip(&bodies) {
        *slot = (body, w / total);
    }
    ring
}

impl HandGeometry {
    /// Every muscle's tube at rest (model order), as it is drawn at rest.
    pub fn rest_tubes(&mut self) -> Vec<RestTube> {
        let rest = vec![RigidTransform::IDENTITY; self.model.bodies.len()];
        self.pose_skin(&rest);
        (0..self.model.muscles.len())
            .map(|i| {
                self.sample_tube(i, &rest);
                let colors = vec![[0.0; 3]; self.samples.len()];
                let mut vertices = Vec::new();
                sweep_tube(&self.samples, &self.radii, &colors, &mut vertices);
                let mut indices = Vec::new();
                ring_strip_indices(0, self.samples.len(), TUBE_SIDES, &mut indices);
                let muscle = &self.model.muscles[i];
                let ring_bodies = muscle
                    .path
                    .sample_weights(TUBE_STEPS)
                    .iter()
                    .map(|weights| ring_influences(muscle, weights))
                    .collect();
                RestTube {
                    positions: vertices.iter().map(|v| Vec3::from(v.position)).collect(),
                    normals: vertices.iter().map(|v| Vec3::from(v.normal)).collect(),
                    indices,
                    ring_bodies,
                    sides: TUBE_SIDES,
                }
            })
            .collect()
    }

    /// Every muscle's tube with bodies at `bodies`, model order: the centreline's samples
    /// (insertion first) and the tube's radius at each (mm).
    pub fn muscle_tubes(&mut self, bodies: &[RigidTransform]) -> Vec<(Vec<Vec3>, Vec<f32>)> {
        self.pose_skin(bodies);
        (0..self.model.muscles.len())
            .map(|i| {
                self.sample_tube(i, bodies);
                (self.samples.clone(), self.radii.clone())
            })
            .collect()
    }

    /// Deforms the skin that keeps the tubes under it, if there is one, for bodies at
    /// `bodies`.
    fn pose_skin(&mut self, bodies: &[RigidTransform]) {
        if let Some(clearance) = &mut self.clearance {
            clearance.pose(bodies);
        }
    }

    /// Samples muscle `i`'s centreline and radii for bodies at `bodies` (the skin, if any,
    /// already posed there) into the scratch buffers.
    fn sample_tube(&mut self, i: usize, bodies: &[RigidTransform]) {
        self.sample_muscle(i, bodies);
        let length = polyline_length(&self.samples);
        self.profiles[i].radii(length, &mut self.radii);
        if let Some(clearance) = &self.clearance {
            clearance.clamp(&self.samples, &mut self.radii);
        }
    }

    /// Samples muscle `i`'s path for bodies at `bodies` into the scratch buffers.
    fn sample_muscle(&mut self, i: usize, bodies: &[RigidTransform]) {
        let muscle = &self.model.muscles[i];
        muscle_points(muscle, bodies, &mut self.points);
        muscle
            .path
            .sample(&self.points, TUBE_STEPS, &mut self.samples);
    }
}

/// Multiplies each of `bones`' ambient factors by what `tubes` leave it, the vertices split
/// between the cores (2 ms on two cores for the shipped hand, 4 ms on one; the renderer's own
/// threads may be drawing the frame before meanwhile, which this shares the cores with).
fn shade_in_parallel(tubes: &TubeOcclusion, bones: &mut [Vertex]) {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(4));
    // Small chunks dealt out in turn: the tubes crowd round some bones (the forearm's).
    let mut shares: Vec<Vec<&mut [Vertex]>> = (0..threads).map(|_| Vec::new()).collect();
    for (i, chunk) in bones.chunks_mut(256).enumerate() {
        shares[i % threads].push(chunk);
    }
    std::thread::scope(|scope| {
        for share in shares {
            scope.spawn(move || {
                for v in share.into_iter().flatten() {
                    v.ao *= tubes.ambient(Vec3::from(v.position), Vec3::from(v.normal));
                }
            });
        }
    });
}

/// The length of a polyline (mm).
fn polyline_length(points: &[Vec3]) -> f32 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Rings of [`TUBE_SIDES`] vertices around each sample (radius `radii[k]`, colour
/// `colors[k]`), framed by rotation-minimising (parallel-transported) normals so the tube does
/// not twist.
fn sweep_tube(samples: &[Vec3], radii: &[f32], colors: &[[f32; 3]], out: &mut Vec<Vertex>) {
    let n = samples.len();
    let tangent = |i: usize| {
        let (a, b) = (samples[i.saturating_sub(1)], samples[(i + 1).min(n - 1)]);
        (b - a).try_normalize().unwrap_or(Vec3::X)
    };
    let mut previous = tangent(0);
    let mut normal = previous.any_orthonormal_vector();
    for (i, ((p, radius), color)) in samples.iter().zip(radii).zip(colors).enumerate() {
        let t = tangent(i);
        normal = Quat::from_rotation_arc(previous, t) * normal;
        normal = (normal - t * normal.dot(t))
            .try_normalize()
            .unwrap_or_else(|| t.any_orthonormal_vector());
        let binormal = t.cross(normal);
        previous = t;
        for s in 0..TUBE_SIDES {
            let angle = std::f32::consts::TAU * s as f32 / TUBE_SIDES as f32;
            let radial = normal * angle.cos() + binormal * angle.sin();
            out.push(Vertex {
                position: (*p + radial * *radius).to_array(),
                normal: radial.to_array(),
                color: *color,
                ao: 1.0,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every ring radius of muscle `id`'s tube in a filled vertex buffer, insertion first.
    fn ring_radii(g: &HandGeometry, vertices: &[Vertex], id: &str) -> Vec<f32> {
        rings(g, vertices, id).iter().map(|r| r.1).collect()
    }

    /// Every ring's centre and radius of muscle `id`'s tube, insertion first.
    fn rings(g: &HandGeometry, vertices: &[Vertex], id: &str) -> Vec<(Vec3, f32)> {
        let bones: usize = g.meshes.iter().map(|m| m.positions.len()).sum();
        let mut start = bones;
        for m in &g.model.muscles {
            let rings = m.path.interval_count() * TUBE_STEPS + 1;
            if m.id == id {
                return (0..rings)
                    .map(|r| {
                        let ring = &vertices[start + r * TUBE_SIDES..start + (r + 1) * TUBE_SIDES];
                        let centre = ring.iter().map(|v| Vec3::from(v.position)).sum::<Vec3>()
                            / TUBE_SIDES as f32;
                        (centre, Vec3::from(ring[0].position).distance(centre))
                    })
                    .collect();
            }
            start += rings * TUBE_SIDES;
        }
        panic!("no muscle {id}");
    }

    fn max(radii: &[f32]) -> f32 {
        radii.iter().copied().fold(0.0, f32::max)
    }

    #[test]
    fn bellies_follow_the_pcsa_and_tendons_stay_thin() {
        let model = hand_model::thesis_model().unwrap();
        let meshes = hand_model::load_meshes(&model).unwrap();
        let mut g = HandGeometry::new(&model, meshes);
        let rest = vec![RigidTransform::IDENTITY; model.bodies.len()];
        let mut v = Vec::new();
        g.fill(&rest, &[], &mut v);
        for muscle in &model.muscles {
            let pcsa = muscle.pcsa.expect("the shipped model gives every pcsa");
            let radii = ring_radii(&g, &v, &muscle.id);
            let expected = (pcsa * 100.0 / std::f32::consts::PI).sqrt();
            let widest = max(&radii);
            assert!(
                (widest - expected).abs() < 0.02 * expected,
                "{}: belly {widest} mm, pcsa {pcsa} cm^2 gives {expected}",
                muscle.id
            );
            // The insertion end is tendon.
            assert!(
                (radii[0] - crate::belly::TENDON_RADIUS).abs() < 1e-3,
                "{}",
                muscle.id
            );
            // The tapers are gentle: the radius changes by under 0.3 mm per mm of path.
            for w in rings(&g, &v, &muscle.id).windows(2) {
                let slope = (w[1].1 - w[0].1).abs() / w[0].0.distance(w[1].0);
                assert!(slope < 0.3, "{}: {slope} in {radii:?}", muscle.id);
            }
        }
        // A model file's pcsa and junction take effect.
        let mut edited = model.clone();
        let m = edited.muscle("mla011d").unwrap();
        edited.muscles[m].pcsa = Some(4.0);
        edited.muscles[m].junction = Some(0.6);
        let mut g2 = HandGeometry::new(&edited, hand_model::load_meshes(&edited).unwrap());
        g2.fill(&rest, &[], &mut v);
        let radii = ring_radii(&g2, &v, "mla011d");
        assert!((max(&radii) - (400.0 / std::f32::consts::PI).sqrt()).abs() < 0.1);
        let belly_share = g2.profiles[m.index()].fibre_length() / model.muscles[m].rest_length;
        assert!((belly_share - 0.6).abs() < 0.01, "{belly_share}");
    }

    #[test]
    fn a_shortening_belly_swells_and_keeps_its_volume() {
        let model = hand_model::thesis_model().unwrap();
        let meshes = hand_model::load_meshes(&model).unwrap();
        let mut g = HandGeometry::new(&model, meshes);
        let rest = vec![RigidTransform::IDENTITY; model.bodies.len()];
        let activations = vec![crate::colormap::sequential(0.0); model.muscles.len()];
        let mut v = Vec::new();
        g.fill(&rest, &activations, &mut v);
        let m = model.muscle("mla011d").unwrap();
        let r0 = max(&ring_radii(&g, &v, "mla011d"));
        let e0 = max(&ring_radii(&g, &v, "mla005k"));
        // Flex the index finger's joints 60 degrees: its deep flexor shortens.
        let mut q = vec![0.0f32; model.dof()];
        for (i, (_, j)) in model.joints().enumerate() {
            if j.name.starts_with("index.") {
                q[i] = 60f32.to_radians();
            }
        }
        let flexed = hand_model::pose::body_transforms(&model, &q);
        g.fill(&flexed, &activations, &mut v);
        let shortening = model.muscles[m].rest_length
            - hand_model::pose::muscle_length(&model, &model.muscles[m], &q);
        let fibres = g.profiles[m.index()].fibre_length();
        // Volume kept: radius^2 * fibre length is constant.
        let expected = (fibres / (fibres - shortening))
            .sqrt()
            .min(crate::belly::BELLY_SWELL.1);
        let r1 = max(&ring_radii(&g, &v, "mla011d"));
        assert!(shortening > 10.0, "{shortening}");
        assert!(
            (r1 / r0 - expected).abs() < 0.03,
            "{r1} / {r0} against {expected}"
        );
        // The index extensor lengthens: its belly thins, not below the bound.
        let e1 = max(&ring_radii(&g, &v, "mla005k"));
        assert!(
            e1 < e0 && e1 >= e0 * crate::belly::BELLY_SWELL.0 - 0.05,
            "{e1} from {e0}"
        );
    }

    #[test]
    fn a_tendon_colour_pales_the_tendons_and_leaves_the_bellies() {
        let model = hand_model::thesis_model().unwrap();
        let meshes = hand_model::load_meshes(&model).unwrap();
        let tendon = [0.9, 0.8, 0.7];
        let belly = [0.3, 0.05, 0.02];
        let mut g = HandGeometry::new(&model, meshes).with_tendon_color(tendon);
        let rest = vec![RigidTransform::IDENTITY; model.bodies.len()];
        let mut v = Vec::new();
        g.fill(&rest, &vec![belly; model.muscles.len()], &mut v);
        let bones: usize = g.meshes.iter().map(|m| m.positions.len()).sum();
        let first = model.muscles[0].path.interval_count() * TUBE_STEPS + 1;
        let rings: Vec<[f32; 3]> = (0..first)
            .map(|r| v[bones + r * TUBE_SIDES].color)
            .collect();
        // The insertion end is tendon, the widest ring belly.
        assert_eq!(rings[0], tendon);
        let widest = (0..first)
            .max_by(|&a, &b| {
                let r = |k: usize| {
                    Vec3::from(v[bones + k * TUBE_SIDES].position).distance(Vec3::from(
                        v[bones + k * TUBE_SIDES + TUBE_SIDES / 2].position,
                    ))
                };
                r(a).total_cmp(&r(b))
            })
            .unwrap();
        assert_eq!(rings[widest], belly);
    }

    #[test]
    fn fills_exactly_the_vertices_its_indices_use() {
        let model = hand_model::thesis_model().unwrap();
        let meshes = hand_model::load_meshes(&model).unwrap();
        let mut g = HandGeometry::new(&model, meshes);
        let bodies = vec![RigidTransform::IDENTITY; model.bodies.len()];
        let mut v = Vec::new();
        g.fill(&bodies, &[], &mut v);
        assert_eq!(v.len(), g.vertex_count());
        assert!(g.indices().iter().all(|&i| (i as usize) < v.len()));
        assert!(
            g.indices().len() / 3 > 50_000,
            "bones and tubes: {} triangles",
            g.indices().len() / 3
        );
        let (lo, hi) = g.rest_bounds();
        assert!(
            hi.x - lo.x > 450.0 && hi.x - lo.x < 600.0,
            "wrist to fingertip plus forearm: {lo} {hi}"
        );
    }
}
