//! The default model against the thesis's own numbers.

use hand_model::mass::body_masses;
use hand_model::pose;
use hand_model::thesis_tables::rest_lengths;
use hand_model::{Model, load_meshes, thesis_model};

#[test]
fn rest_lengths_match_tables_5_1_to_5_6() {
    let model = thesis_model().unwrap();
    let mut worst = 0.0f64;
    for (id, expected) in rest_lengths() {
        let m = &model.muscles[model.muscle(id).unwrap_or_else(|| panic!("no muscle {id}"))];
        let err = (f64::from(m.rest_length) - expected).abs() / expected;
        assert!(
            err < 1e-4,
            "{id}: {} vs {expected} ({:.4} %)",
            m.rest_length,
            err * 100.0
        );
        worst = worst.max(err);
    }
    eprintln!("worst rest-length error {:.5} %", worst * 100.0);
}

#[test]
fn thesis_model_has_the_thesis_structure() {
    let model = thesis_model().unwrap();
    assert_eq!(model.bones.len(), 30);
    assert_eq!(model.bodies.len(), 16);
    assert_eq!(model.dof(), 16);
    assert_eq!(model.muscles.len(), 25);
    let palm = model.bodies.iter().find(|b| b.name == "palm").unwrap();
    assert_eq!(palm.bones.len(), 14, "8 carpals, 5 metacarpals, sesamoid");
    assert_eq!(palm.joints.len(), 2, "the wrist has two axes");
    for name in [
        "thumb.mcp",
        "thumb.ip",
        "index.dip",
        "little.pip",
        "wrist.flexion",
        "wrist.abduction",
    ] {
        assert!(model.joint(name).is_some(), "joint {name}");
    }
    let group = |g: &str| {
        model
            .group(g)
            .unwrap()
            .muscles
            .iter()
            .map(|&m| model.muscles[m].id.as_str())
            .collect::<Vec<_>>()
    };
    assert_eq!(group("index.flexors"), ["mla011d", "mla012l"]);
    assert_eq!(group("thumb.extensors"), ["mla007", "mla008_thumb"]);
    assert!(group("wrist.flexors").contains(&"mla010"));
    assert!(group("wrist.extensors").contains(&"mla004"));
}

/// Moment arm `-dL/dq` (mm/rad) of a muscle about a joint at the rest pose.
pub fn moment_arm(model: &Model, muscle: &str, joint: &str) -> f32 {
    let m = &model.muscles[model.muscle(muscle).unwrap()];
    let index = model.joints().position(|(_, j)| j.name == joint).unwrap();
    pose::moment_arm(model, m, index, &vec![0.0; model.dof()])
}

#[test]
fn axes_make_flexors_flex_and_extensors_extend() {
    let model = thesis_model().unwrap();
    for finger in ["index", "middle", "ring", "little"] {
        for joint in ["mcp", "pip"] {
            let j = format!("{finger}.{joint}");
            for &m in &model.group(&format!("{finger}.flexors")).unwrap().muscles {
                let arm = moment_arm(&model, &model.muscles[m].id, &j);
                assert!(arm > 2.0, "{} about {j}: {arm}", model.muscles[m].id);
            }
            for &m in &model.group(&format!("{finger}.extensors")).unwrap().muscles {
                let arm = moment_arm(&model, &model.muscles[m].id, &j);
                assert!(arm < -2.0, "{} about {j}: {arm}", model.muscles[m].id);
            }
        }
    }
    // Moment arms at rest (mm/rad) measured on the thesis data by finite differences of the
    // spline lengths: thumb MCP mla007 -7.3, mla013 +10.0; index MCP extensor about -8.
    assert!((moment_arm(&model, "mla007", "thumb.mcp") + 7.3).abs() < 2.0);
    assert!((moment_arm(&model, "mla013", "thumb.mcp") - 10.0).abs() < 2.0);
    assert!((moment_arm(&model, "mla005k", "index.mcp") + 8.0).abs() < 2.0);
    // Wrist: finger flexors flex it, finger extensors extend it.
    assert!(moment_arm(&model, "mla011d", "wrist.flexion") > 8.0);
    assert!(moment_arm(&model, "mla005c", "wrist.flexion") < -8.0);
    // mla011a once its distal points ride on the palm (the repaired parents).
    assert!(moment_arm(&model, "mla011a", "wrist.flexion") > 8.0);
    // Radial wrist extensor, ulnar wrist flexor.
    assert!(moment_arm(&model, "mla002", "wrist.abduction") > 2.0);
    assert!(moment_arm(&model, "mla010", "wrist.abduction") < -2.0);
}

#[test]
fn meshes_are_closed_and_give_plausible_masses() {
    let model = thesis_model().unwrap();
    let meshes = load_meshes(&model).unwrap();
    assert_eq!(meshes.len(), 30);
    for (bone, mesh) in model.bones.iter().zip(&meshes) {
        assert!(mesh.is_watertight(), "{}", bone.name);
        assert!(mesh.solid_properties().volume > 0.0, "{}", bone.name);
    }
    let masses = body_masses(&model, &meshes);
    let mass = |name: &str| masses[model.body(name).unwrap().index()].mass;
    // Grams: a distal phalanx weighs about 0.5-2 g, the whole palm skeleton tens of grams.
    assert!(
        (0.0003..0.005).contains(&mass("index.distal")),
        "{}",
        mass("index.distal")
    );
    assert!(mass("index.proximal") > mass("index.distal"));
    assert!((0.02..0.3).contains(&mass("palm")), "{}", mass("palm"));
    for m in &masses {
        let d = [m.inertia.x_axis.x, m.inertia.y_axis.y, m.inertia.z_axis.z];
        assert!(d.iter().all(|v| *v > 0.0));
    }
}
