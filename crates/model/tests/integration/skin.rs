//! The shipped skin's geometry: closed and manifold at rest, and under dual-quaternion
//! skinning in every library pose (the fist among them) and at both ends of the wrist's
//! flexion range (on the 25-degree hand also at both ends of each new joint's range) it
//! still holds the bones (99.9 % of their vertices inside), keeps its volume (within 1 %) and
//! folds no triangle over.

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use hand_model::pose::{RigidTransform, body_transforms};
use hand_model::poses::PoseLibrary;
use hand_model::skin::DualQuat;
use hand_model::{Mesh, Model, Skin};

fn shipped() -> (Model, Vec<Mesh>, Skin) {
    with_skin(hand_model::thesis_model().unwrap())
}

/// `model` with its bone meshes and its bound skin.
fn with_skin(model: Model) -> (Model, Vec<Mesh>, Skin) {
    let bones = hand_model::load_meshes(&model).unwrap();
    let skin = hand_model::load_skin(&model, &bones)
        .unwrap()
        .expect("the shipped model names its skin");
    (model, bones, skin)
}

/// Joint angles (radians, joint order) with every joint at rest but `set` (name, degrees).
fn angles(model: &Model, set: &[(&str, f32)]) -> Vec<f32> {
    model
        .joints()
        .map(|(_, j)| {
            set.iter()
                .find(|(n, _)| *n == j.name)
                .map_or(0.0, |(_, d)| d.to_radians())
        })
        .collect()
}

/// The poses the skin is held to: every pose of the built-in library that fits `model` (rest
/// and the fist among them) and the wrist at the ends of its flexion range.
fn poses(model: &Model) -> Vec<(String, Vec<RigidTransform>)> {
    let library = PoseLibrary::built_in(model).unwrap();
    let (_, wrist) = model.joint("wrist.flexion").unwrap();
    let [extended, flexed] = wrist.range_deg;
    let mut poses = Vec::new();
    for pose in &library.poses {
        let radians: Vec<f32> = pose.angles_deg.iter().map(|d| d.to_radians()).collect();
        poses.push((pose.name.clone(), body_transforms(model, &radians)));
    }
    for needed in ["rest", "fist"] {
        assert!(poses.iter().any(|(name, _)| name == needed), "{needed}");
    }
    poses.extend([
        (
            format!("wrist flexed {flexed} deg"),
            body_transforms(model, &angles(model, &[("wrist.flexion", flexed)])),
        ),
        (
            format!("wrist extended {extended} deg"),
            body_transforms(model, &angles(model, &[("wrist.flexion", extended)])),
        ),
    ]);
    poses
}

/// Inside-outside by the winding number of a ray along +x, with the triangles binned by their extent in y and
/// z so each query tests only the few its ray can meet.
struct Winding<'a> {
    mesh: &'a Mesh,
    cell: f32,
    bins: HashMap<(i32, i32), Vec<u32>>,
}

impl<'a> Winding<'a> {
    fn new(mesh: &'a Mesh) -> Self {
        let cell = 2.0;
        let mut bins: HashMap<(i32, i32), Vec<u32>> = HashMap::new();
        for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
            let yz = [tri[0], tri[1], tri[2]].map(|i| {
                let p = mesh.positions[i as usize];
                Vec2::new(p.y, p.z)
            });
            let lo = yz[0].min(yz[1]).min(yz[2]) / cell;
            let hi = yz[0].max(yz[1]).max(yz[2]) / cell;
            for y in lo.x.floor() as i32..=hi.x.floor() as i32 {
                for z in lo.y.floor() as i32..=hi.y.floor() as i32 {
                    bins.entry((y, z)).or_default().push(t as u32);
                }
            }
        }
        Self { mesh, cell, bins }
    }

    fn contains(&self, p: Vec3) -> bool {
        // An irrational nudge keeps the ray off edges and vertices.
        let q = Vec2::new(
            p.y + 1.1e-4 * std::f32::consts::SQRT_2,
            p.z + 0.7e-4 * std::f32::consts::E,
        );
        let key = (
            (q.x / self.cell).floor() as i32,
            (q.y / self.cell).floor() as i32,
        );
        let Some(tris) = self.bins.get(&key) else {
            return false;
        };
        let mut crossings = 0;
        for &t in tris {
            let tri = &self.mesh.indices[3 * t as usize..3 * t as usize + 3];
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| self.mesh.positions[i as usize]);
            let [a2, b2, c2] = [a, b, c].map(|v| Vec2::new(v.y, v.z));
            let cross = |u: Vec2, v: Vec2| u.x * v.y - u.y * v.x;
            let area = cross(b2 - a2, c2 - a2);
            if area.abs() < 1e-12 {
                continue;
            }
            let (w0, w1, w2) = (
                cross(b2 - q, c2 - q) / area,
                cross(c2 - q, a2 - q) / area,
                cross(a2 - q, b2 - q) / area,
            );
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let x = w0 * a.x + w1 * b.x + w2 * c.x;
            if x > p.x {
                // Leaving through a face (its normal along +x) counts +1, entering -1.
                crossings += if (b - a).cross(c - a).x > 0.0 { 1 } else { -1 };
            }
        }
        // The winding number: 1 inside, 0 outside, 2 where the deformed skin overlaps itself
        // (a thumb pressed into a finger), which is inside too.
        crossings > 0
    }
}

#[test]
fn the_rest_skin_is_closed_and_manifold() {
    let (_, _, skin) = shipped();
    let mesh = &skin.mesh;
    assert!(
        mesh.is_watertight(),
        "every edge shared by exactly two triangles, both ways"
    );
    // Every vertex's triangles form one fan (no two sheets pinched at a point).
    let mut around: Vec<Vec<[u32; 2]>> = vec![Vec::new(); mesh.positions.len()];
    for t in mesh.indices.chunks_exact(3) {
        for k in 0..3 {
            around[t[k] as usize].push([t[(k + 1) % 3], t[(k + 2) % 3]]);
        }
    }
    for (v, fan) in around.iter().enumerate() {
        assert!(!fan.is_empty(), "vertex {v} is on no triangle");
        // Walk the link: each outer edge's end starts the next.
        let next: HashMap<u32, u32> = fan.iter().map(|[a, b]| (*a, *b)).collect();
        let start = fan[0][0];
        let (mut at, mut steps) = (next[&start], 1);
        while at != start {
            at = next[&at];
            steps += 1;
            assert!(steps <= fan.len(), "vertex {v}'s link is not one cycle");
        }
        assert_eq!(
            steps,
            fan.len(),
            "vertex {v} joins {} fans",
            fan.len() - steps + 1
        );
    }
    // A closed orientable surface: V - E + F = 2 - 2 genus, and a hand's skin is a sphere
    // (no tunnel through it).
    let (v, f) = (mesh.positions.len() as i64, (mesh.indices.len() / 3) as i64);
    let euler = v - f * 3 / 2 + f;
    assert_eq!(
        euler,
        2,
        "Euler characteristic {euler}: genus {}",
        (2 - euler) / 2
    );
    eprintln!("skin: {v} vertices, {f} triangles, genus 0");
    let volume = mesh.solid_properties().volume;
    assert!(
        (1.0e6..3.0e6).contains(&volume),
        "a forearm and hand hold 1-3 litres: {volume} mm^3"
    );
}

#[test]
fn the_skin_holds_the_bones_keeps_its_volume_and_folds_nothing() {
    let (model, bones, skin) = shipped();
    let wrong: Vec<String> = measure(&model, &bones, &skin, &poses(&model))
        .iter()
        .filter_map(|m| m.wrong())
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// On the 25-degree hand, in every library pose and with each of its new joints at both
/// ends of its range alone (and the wrist at both ends of its flexion).
#[test]
fn the_default_hands_skin_follows_its_new_joints() {
    let thesis = hand_model::thesis_model().unwrap();
    let (model, bones, skin) = with_skin(hand_model::hand25_model().unwrap());
    let mut poses = poses(&model);
    for (_, joint) in model.joints() {
        if thesis.joint(&joint.name).is_some() {
            continue;
        }
        for end in joint.range_deg {
            poses.push((
                format!("{} at {end} deg", joint.name),
                body_transforms(&model, &angles(&model, &[(&joint.name, end)])),
            ));
        }
    }
    let wrong: Vec<String> = measure(&model, &bones, &skin, &poses)
        .iter()
        .filter_map(|m| m.wrong())
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The least share of bone vertices inside the deformed skin.
const BONE_INSIDE: f64 = 0.999;

/// The largest change of the skin's volume from rest (a fraction).
const VOLUME_CHANGE: f32 = 0.01;

/// The deformed skin in one pose.
struct SkinMeasure {
    pose: String,
    /// Share of the bone vertices inside the skin.
    inside: f64,
    /// Volume change from rest (a fraction).
    change: f32,
    /// Triangles turned over.
    inverted: usize,
}

impl SkinMeasure {
    /// What is wrong with it: a volume changed by [`VOLUME_CHANGE`] or more, a triangle
    /// turned over, or less than [`BONE_INSIDE`] of the bone vertices inside.
    fn wrong(&self) -> Option<String> {
        let name = &self.pose;
        if self.change.abs() >= VOLUME_CHANGE {
            return Some(format!(
                "{name}: volume changed by {:.2} %",
                100.0 * self.change
            ));
        }
        if self.inverted > 0 {
            return Some(format!("{name}: {} triangles inverted", self.inverted));
        }
        (self.inside < BONE_INSIDE).then(|| {
            format!(
                "{name}: {:.2} % of bone vertices inside, at least {:.2} expected",
                100.0 * self.inside,
                100.0 * BONE_INSIDE
            )
        })
    }
}

/// The skin deformed into each of `poses`: how much bone it holds, its volume against rest,
/// and how many triangles turn over (a normal no longer on the side of the rest normal moved
/// by its vertices' blended rotations).
fn measure(
    model: &Model,
    bones: &[Mesh],
    skin: &Skin,
    poses: &[(String, Vec<RigidTransform>)],
) -> Vec<SkinMeasure> {
    let rest_volume = skin.mesh.solid_properties().volume;
    let normal = |m: &Mesh, t: &[u32]| {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions[i as usize]);
        (b - a).cross(c - a)
    };
    poses
        .iter()
        .map(|(name, bodies)| {
            let deformed = skin.deform(bodies);
            let winding = Winding::new(&deformed);
            let (mut inside, mut total) = (0usize, 0usize);
            for (bone, mesh) in model.bones.iter().zip(bones) {
                let t = bodies[bone.body.index()];
                for p in &mesh.positions {
                    total += 1;
                    inside += winding.contains(t.apply(*p)) as usize;
                }
            }
            let motions: Vec<DualQuat> = bodies.iter().map(DualQuat::from_rigid).collect();
            let rotations: Vec<glam::Quat> = skin
                .influences
                .iter()
                .map(|inf| skin.blended(&motions, inf).rotation)
                .collect();
            let inverted = skin
                .mesh
                .indices
                .chunks_exact(3)
                .filter(|t| {
                    let rest = normal(&skin.mesh, t);
                    let expected: Vec3 = t.iter().map(|&i| rotations[i as usize] * rest).sum();
                    normal(&deformed, t).dot(expected) <= 0.0
                })
                .count();
            let m = SkinMeasure {
                pose: name.clone(),
                inside: inside as f64 / total as f64,
                change: deformed.solid_properties().volume / rest_volume - 1.0,
                inverted,
            };
            eprintln!(
                "{name}: {:.3} % of bone vertices inside, volume {:+.2} %, {inverted} triangles inverted",
                100.0 * m.inside,
                100.0 * m.change
            );
            m
        })
        .collect()
}

/// The bones moved by `bodies`, each with its bounding box, for depth queries.
struct PosedBones(Vec<(Mesh, Vec3, Vec3)>);

impl PosedBones {
    fn new(model: &Model, bones: &[Mesh], bodies: &[RigidTransform]) -> Self {
        Self(
            model
                .bones
                .iter()
                .zip(bones)
                .map(|(b, mesh)| {
                    let t = bodies[b.body.index()];
                    let positions: Vec<Vec3> = mesh.positions.iter().map(|p| t.apply(*p)).collect();
                    let lo = positions.iter().copied().fold(Vec3::MAX, Vec3::min);
                    let hi = positions.iter().copied().fold(Vec3::MIN, Vec3::max);
                    (
                        Mesh {
                            positions,
                            ..mesh.clone()
                        },
                        lo,
                        hi,
                    )
                })
                .collect(),
        )
    }

    /// How deep `p` lies inside the deepest bone that holds it (mm; 0 outside them all).
    fn depth(&self, p: Vec3) -> f32 {
        self.0
            .iter()
            .filter(|(_, lo, hi)| p.cmpge(*lo).all() && p.cmple(*hi).all())
            .map(|(m, _, _)| m.depth_of(p))
            .fold(0.0, f32::max)
    }

    /// The deepest any of `samples` lies.
    fn deepest(&self, samples: &[Vec3]) -> f32 {
        samples.iter().map(|s| self.depth(*s)).fold(0.0, f32::max)
    }
}

/// In every library pose, every muscle's centreline on the 25-degree hand (as the renderer
/// samples it) lies under the skin or within 1 mm outside it, and no
/// deeper in a bone than the deepest control point the thesis itself puts inside one at rest
/// (7.4 mm) or, for a thesis muscle and the biceps's tendon (which wraps the radius's neck),
/// than its own centreline at rest (the thesis's superficial flexor of the ring finger runs
/// 8.1 mm inside the radius there).
#[test]
fn muscle_centrelines_stay_under_the_skin_and_out_of_the_bones() {
    let model = hand_model::hand25_model().unwrap();
    let bones = hand_model::load_meshes(&model).unwrap();
    let skin = hand_model::load_skin(&model, &bones).unwrap().unwrap();
    let thesis = hand_model::thesis_model().unwrap();
    let rest_bodies = body_transforms(&model, &vec![0.0; model.dof()]);
    let at_rest = PosedBones::new(&model, &bones, &rest_bodies);
    let deepest_thesis_point = thesis
        .muscles
        .iter()
        .flat_map(|m| &m.points)
        .map(|p| at_rest.depth(p.rest))
        .fold(0.0, f32::max);
    assert!(
        (7.3..7.6).contains(&deepest_thesis_point),
        "{deepest_thesis_point}"
    );
    let (mut points, mut samples) = (Vec::new(), Vec::new());
    // Each muscle's bound inside the bones: its own depth at rest for the thesis's muscles and
    // the biceps's tendon, else (and at least) the thesis's deepest control point.
    let bounds: HashMap<&str, f32> = model
        .muscles
        .iter()
        .map(|m| {
            let own = if thesis.muscle(&m.id).is_some() || m.id == "bic" {
                hand_model::pose::muscle_points(m, &rest_bodies, &mut points);
                m.path.sample(&points, 10, &mut samples);
                at_rest.deepest(&samples)
            } else {
                0.0
            };
            (m.id.as_str(), own.max(deepest_thesis_point))
        })
        .collect();
    let library = PoseLibrary::built_in(&model).unwrap();
    let mut worst_outside: HashMap<&str, f32> = HashMap::new();
    let mut wrong = Vec::new();
    for name in library.names() {
        let pose = library.get(name).unwrap().unwrap();
        let radians: Vec<f32> = pose.angles_deg.iter().map(|d| d.to_radians()).collect();
        let bodies = body_transforms(&model, &radians);
        let deformed = skin.deform(&bodies);
        let winding = Winding::new(&deformed);
        let posed = PosedBones::new(&model, &bones, &bodies);
        for m in &model.muscles {
            hand_model::pose::muscle_points(m, &bodies, &mut points);
            m.path.sample(&points, 10, &mut samples);
            let outside = samples
                .iter()
                .filter(|s| !winding.contains(**s))
                .map(|s| deformed.distance_to_surface(*s))
                .fold(0.0, f32::max);
            let worst = worst_outside.entry(m.id.as_str()).or_insert(0.0);
            *worst = worst.max(outside);
            let deepest = posed.deepest(&samples);
            if deepest > bounds[m.id.as_str()] + 0.05 {
                wrong.push(format!("{name} {}: {deepest:.1} mm inside a bone", m.id));
            }
        }
    }
    // Its own skin, grown round all 48 muscles, holds the new muscles that left the thesis's
    // by up to 16.6 mm (pronator teres's origin beyond the skin's end at the elbow, the
    // biceps's line of pull, adductor pollicis across the thumb's web, the third dorsal
    // interosseous), and the A1 pulleys the index's flexors, whose chord left it by 1.12 mm
    // in `key_grip`.
    for (id, worst) in &worst_outside {
        if *worst > 1.0 {
            wrong.push(format!("{id}: {worst:.2} mm outside the skin"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The right hand's skin is the left's mirror image, in full supination and pronation too
/// (where the forearm's twist leans round each section and keeps its area).
#[test]
fn the_right_hands_skin_is_the_left_hands_mirrored() {
    let left = hand_model::hand25_model().unwrap();
    let mirror = hand_model::Mirror::of(&left).unwrap();
    let right = left.mirrored().unwrap();
    let (left, _, left_skin) = with_skin(left);
    let (right, _, right_skin) = with_skin(right);
    let mut worst = 0.0f32;
    for set in [
        vec![],
        vec![("forearm.pronation", -69.9)],
        vec![("forearm.pronation", 90.1)],
        vec![("forearm.pronation", -40.0), ("wrist.flexion", 60.0)],
    ] {
        let l = left_skin.deform(&body_transforms(&left, &angles(&left, &set)));
        let r = right_skin.deform(&body_transforms(&right, &angles(&right, &set)));
        for (a, b) in l.positions.iter().zip(&r.positions) {
            worst = worst.max(mirror.point(*a).distance(*b));
        }
    }
    // Measured 0.0013 mm; the twist's samples anchored at one end of the bones (the axis runs
    // the other way in the mirror image) put it 1.6 mm off in full pronation.
    assert!(
        worst < 0.01,
        "the right hand's skin lies {worst} mm off the left's mirrored"
    );
}
