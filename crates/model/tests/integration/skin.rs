//! The shipped skin's geometry: closed and manifold at rest, and under dual-quaternion
//! skinning in every library pose (the fist among them) and at both ends of the wrist's
//! flexion range it still holds the bones, keeps its volume and folds no triangle over.

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use hand_model::pose::{RigidTransform, body_transforms};
use hand_model::poses::PoseLibrary;
use hand_model::skin::DualQuat;
use hand_model::{Mesh, Model, Skin};

fn shipped() -> (Model, Vec<Mesh>, Skin) {
    let model = hand_model::default_model().unwrap();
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

/// The poses the skin is held to: every pose of the built-in library (rest and the fist among
/// them) and the wrist at the ends of its flexion range.
fn poses(model: &Model) -> Vec<(String, Vec<RigidTransform>)> {
    let library = PoseLibrary::built_in(model).unwrap();
    let (_, wrist) = model.joint("wrist.flexion").unwrap();
    let [extended, flexed] = wrist.range_deg;
    let mut poses = Vec::new();
    for name in library.names() {
        let pose = library.get(name).unwrap().unwrap();
        let radians: Vec<f32> = pose.angles_deg.iter().map(|d| d.to_radians()).collect();
        poses.push((name.to_string(), body_transforms(model, &radians)));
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
    let rest_volume = skin.mesh.solid_properties().volume;
    for (name, bodies) in poses(&model) {
        let deformed = skin.deform(&bodies);
        let winding = Winding::new(&deformed);
        let (mut inside, mut total) = (0usize, 0usize);
        for (bone, mesh) in model.bones.iter().zip(&bones) {
            let t = bodies[bone.body.index()];
            for p in &mesh.positions {
                total += 1;
                inside += winding.contains(t.apply(*p)) as usize;
            }
        }
        let share = inside as f64 / total as f64;
        assert!(
            share >= 0.995,
            "{name}: {:.2} % of bone vertices inside",
            100.0 * share
        );
        let volume = deformed.solid_properties().volume;
        let change = volume / rest_volume - 1.0;
        assert!(
            change.abs() < 0.10,
            "{name}: volume changed by {:.1} %",
            100.0 * change
        );
        // No triangle turns over: its normal stays on the side of the rest normal moved by
        // its vertices' blended rotations.
        let motions: Vec<DualQuat> = bodies.iter().map(DualQuat::from_rigid).collect();
        let rotations: Vec<glam::Quat> = skin
            .influences
            .iter()
            .map(|inf| skin.blended(&motions, inf).rotation)
            .collect();
        let normal = |m: &Mesh, t: &[u32]| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions[i as usize]);
            (b - a).cross(c - a)
        };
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
        eprintln!(
            "{name}: {:.3} % of bone vertices inside, volume {:+.2} %, {inverted} triangles inverted",
            100.0 * share,
            100.0 * change
        );
        assert_eq!(inverted, 0, "{name}: {inverted} triangles inverted");
    }
}
