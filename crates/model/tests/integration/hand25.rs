//! The 25-degree hand (`--model hand25`): its structure, the thesis hand kept inside it, and its new
//! muscles acting as anatomy says.

use hand_model::{Model, hand25_model, load_meshes, thesis_model};

use crate::thesis_model::moment_arm;

/// The nine joints the 25-degree hand adds to the thesis's sixteen.
const NEW_JOINTS: [&str; 9] = [
    "forearm.pronation",
    "thumb.cmc_flexion",
    "thumb.cmc_abduction",
    "index.mcp_abduction",
    "middle.mcp_abduction",
    "ring.mcp_abduction",
    "little.mcp_abduction",
    "ring.cmc",
    "little.cmc",
];

#[test]
fn hand25_has_25_hinges_and_48_muscles_around_the_thesis_hand() {
    let (model, thesis) = (hand25_model().unwrap(), thesis_model().unwrap());
    assert_eq!(model.bones.len(), 30);
    assert_eq!(model.bodies.len(), 20);
    assert_eq!(model.dof(), 25);
    assert_eq!(model.muscles.len(), 48);
    for name in NEW_JOINTS {
        assert!(model.joint(name).is_some(), "joint {name}");
    }
    // The thesis's hinges keep their names, axes, signs and ranges.
    for (_, j) in thesis.joints() {
        let (_, k) = model.joint(&j.name).unwrap();
        assert_eq!(
            (k.position, k.range_deg),
            (j.position, j.range_deg),
            "{}",
            j.name
        );
        assert!(
            k.axis.distance(j.axis) < 1e-6,
            "{}: {} vs {}",
            j.name,
            k.axis,
            j.axis
        );
    }
    // And its muscles their control points, in order (some now ride on the ulna; a tendon has
    // one more, on its rest curve, by an MCP that the thesis's path has none by: over the
    // metacarpal head, or in the A1 pulley), and rest lengths (Tables 5.1-5.6's, to 0.01 %,
    // as the thesis model's).
    let mut added = 0;
    for m in &thesis.muscles {
        let n = &model.muscles[model.muscle(&m.id).unwrap()];
        let mut ours = n.points.iter().map(|p| p.rest);
        assert!(
            m.points.iter().all(|p| ours.any(|q| q == p.rest)),
            "{}: the thesis's points, in order",
            m.id
        );
        assert!(n.points.len() <= m.points.len() + 1, "{}", m.id);
        added += n.points.len() - m.points.len();
        let change = (n.rest_length / m.rest_length - 1.0).abs();
        assert!(change < 1e-4, "{}: {change}", m.id);
    }
    assert_eq!(
        added, 4,
        "the ring finger's two extensor slips, the index finger's two long flexors"
    );
    // Only the palm's cupping is left free unless a pose names it.
    let free: Vec<&str> = model
        .joints()
        .filter(|(_, j)| j.free_unless_posed)
        .map(|(_, j)| j.name.as_str())
        .collect();
    assert_eq!(free, ["ring.cmc", "little.cmc"]);
    assert!(thesis.joints().all(|(_, j)| !j.free_unless_posed));
    // Scenes keyed by activations hold the other new joints unless they say otherwise.
    let held: Vec<&str> = model
        .joints()
        .filter(|(_, j)| j.held_in_activation_scenes)
        .map(|(_, j)| j.name.as_str())
        .collect();
    let unheld = ["ring.cmc", "little.cmc"];
    let expected: Vec<&str> = NEW_JOINTS
        .iter()
        .copied()
        .filter(|j| !unheld.contains(j))
        .collect();
    let mut sorted = held.clone();
    sorted.sort_unstable();
    let mut expected_sorted = expected.clone();
    expected_sorted.sort_unstable();
    assert_eq!(sorted, expected_sorted);
    assert!(thesis.joints().all(|(_, j)| !j.held_in_activation_scenes));
    let root = model.body_ids().find(|&b| model.bodies[b].parent.is_none());
    assert_eq!(root, model.body("ulna"));
    let radius = model.body("radius").unwrap();
    assert_eq!(
        model.bodies[model.body("palm").unwrap()].parent,
        Some(radius)
    );
    for digit in ["thumb", "ring", "little"] {
        let mc = model.body(&format!("{digit}.metacarpal")).unwrap();
        let proximal = model.body(&format!("{digit}.proximal")).unwrap();
        assert_eq!(model.bodies[proximal].parent, Some(mc), "{digit}");
    }
    for group in ["thumb", "index", "middle", "ring", "little"]
        .iter()
        .flat_map(|d| [format!("{d}.abductors"), format!("{d}.adductors")])
    {
        assert!(model.group(&group).is_some(), "group {group}");
    }
}

/// `(muscle, joint, sign)` of every moment arm at rest that anatomy texts state.
const ANATOMY: [(&str, &str, f32); 28] = [
    ("di1", "index.mcp_abduction", 1.0),
    ("di2", "middle.mcp_abduction", 1.0),
    ("di3", "middle.mcp_abduction", -1.0),
    ("di4", "ring.mcp_abduction", 1.0),
    ("pi1", "index.mcp_abduction", -1.0),
    ("pi2", "ring.mcp_abduction", -1.0),
    ("pi3", "little.mcp_abduction", -1.0),
    ("lu1", "index.mcp", 1.0),
    ("lu2", "middle.mcp", 1.0),
    ("lu3", "ring.mcp", 1.0),
    ("lu4", "little.mcp", 1.0),
    ("lu1", "index.pip", -1.0),
    ("lu2", "middle.pip", -1.0),
    ("lu3", "ring.pip", -1.0),
    ("lu4", "little.pip", -1.0),
    ("op", "thumb.cmc_flexion", 1.0),
    ("op", "thumb.cmc_abduction", 1.0),
    ("adp", "thumb.cmc_abduction", -1.0),
    ("apb", "thumb.cmc_abduction", 1.0),
    ("adm", "little.mcp_abduction", 1.0),
    ("pt", "forearm.pronation", 1.0),
    ("pq", "forearm.pronation", 1.0),
    ("sup", "forearm.pronation", -1.0),
    ("bic", "forearm.pronation", -1.0),
    ("fdm", "little.mcp", 1.0),
    ("odm", "little.cmc", 1.0),
    ("apl", "thumb.cmc_abduction", 1.0),
    ("fpb", "thumb.mcp", 1.0),
];

#[test]
fn new_muscles_act_as_anatomy_says_at_rest() {
    let model = hand25_model().unwrap();
    let mut wrong = Vec::new();
    for (muscle, joint, sign) in ANATOMY {
        let arm = moment_arm(&model, muscle, joint);
        if arm * sign < 0.3 {
            wrong.push(format!("{muscle} about {joint}: {arm:.2} mm/rad"));
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

#[test]
fn each_fingertip_pulp_lies_just_outside_its_distal_phalanx() {
    let model = hand25_model().unwrap();
    let meshes = load_meshes(&model).unwrap();
    for digit in ["thumb", "index", "middle", "ring", "little"] {
        let body = &model.bodies[model.body(&format!("{digit}.distal")).unwrap()];
        let tip = body.tip.unwrap_or_else(|| panic!("{digit} has no tip"));
        let bone = &meshes[body.bones[0].index()];
        let gap = bone.distance_to_surface(tip);
        assert!(
            bone.depth_of(tip) <= 0.0 && (1.0..8.0).contains(&gap),
            "{digit}: {gap} mm"
        );
    }
    assert!(
        thesis_model()
            .unwrap()
            .bodies
            .iter()
            .all(|b| b.tip.is_none())
    );
}

/// The thesis muscles' moment arms at rest are the thesis's, but where a sheath holds the
/// muscle at the joint (a point of its path on the joint's body turning through a share of the
/// joint's turn, or held by a pulley): there they move a little, and keep their sign wherever they are over 3 mm.
#[test]
fn thesis_muscles_keep_their_moment_arms_at_rest_but_where_a_sheath_holds_them() {
    let (model, thesis): (Model, Model) = (hand25_model().unwrap(), thesis_model().unwrap());
    let mut held = 0;
    for (_, j) in thesis.joints() {
        let (_, joint) = model.joint(&j.name).unwrap();
        for m in &thesis.muscles {
            let (a, b) = (
                moment_arm(&thesis, &m.id, &j.name),
                moment_arm(&model, &m.id, &j.name),
            );
            if (a - b).abs() < 1e-2 {
                continue;
            }
            let ours = &model.muscles[model.muscle(&m.id).unwrap()];
            let sheathed = ours
                .points
                .iter()
                .any(|p| p.body == joint.body && (p.share.is_some() || p.pulley.is_some()));
            assert!(
                sheathed,
                "{} about {}: {a} vs {b}, with no sheath there",
                m.id, j.name
            );
            assert!(
                a.abs() < 3.0 || a * b > 0.0,
                "{} about {}: {a} vs {b}",
                m.id,
                j.name
            );
            held += 1;
        }
    }
    assert!(held >= 20, "only {held} pairs held by sheaths");
}

/// Held by the wrist's retinacula, every muscle that crosses the wrist with an arm of over 3 mm
/// at rest keeps that arm's sign through the whole range of the wrist's flexion and deviation,
/// sampled every 5 degrees: the finger flexors stay wrist flexors to full flexion (with the
/// thesis's paths they turned extensors past 30-60 degrees) and the extensors stay extensors to
/// full extension. MyoHand's own superficial flexors turn extensor in full extension and its
/// finger extensors flexors in full flexion; anatomy texts give them one action throughout.
#[test]
fn muscles_crossing_the_wrist_keep_their_action_through_its_range() {
    let model = hand25_model().unwrap();
    // Where a muscle is held to its sign over less than the range, and why: flexor carpi
    // ulnaris ends on the pisiform, which the thesis puts 5 mm palmar of the wrist's axis, so
    // near full flexion the tendon's last stretch passes dorsal of it; abductor pollicis
    // longus, mostly a radial deviator, turns flexor to extensor in full extension as MyoHand's
    // own does (-1.3 mm at -63 degrees).
    let exceptions = [
        ("mla010", "wrist.flexion", [-70.0, 70.0]),
        ("apl", "wrist.flexion", [-65.0, 80.0]),
    ];
    let mut wrong = Vec::new();
    let mut checked = 0;
    for name in ["wrist.flexion", "wrist.abduction"] {
        let (index, joint) = model
            .joints()
            .enumerate()
            .find(|(_, (_, j))| j.name == name)
            .map(|(i, (_, j))| (i, j))
            .unwrap();
        let [low, high] = joint.range_deg;
        for m in &model.muscles {
            let arm_at = |deg: f32| {
                let mut q = vec![0.0; model.dof()];
                q[index] = deg.to_radians();
                hand_model::pose::moment_arm(&model, m, index, &q)
            };
            let rest = arm_at(0.0);
            if rest.abs() <= 3.0 {
                continue;
            }
            checked += 1;
            let [from, to] = exceptions
                .iter()
                .find(|e| e.0 == m.id && e.1 == name)
                .map_or([low, high], |e| e.2);
            let mut deg = from;
            while deg <= to {
                let arm = arm_at(deg);
                if arm * rest <= 0.0 {
                    wrong.push(format!(
                        "{} about {name} at {deg}: {arm:.1} (rest {rest:.1})",
                        m.id
                    ));
                }
                deg += 5.0;
            }
        }
    }
    assert!(checked >= 40, "{checked} muscle-joint pairs");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
