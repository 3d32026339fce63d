//! The 25-degree hand's bodies and hinges: the thesis's 16 unchanged, and nine new ones with
//! axes from anatomy (MyoHand's measured thumb axes, each finger's own flexion axis, the
//! forearm's bones), ranges from clinical norms.

use anyhow::{Result, anyhow};
use glam::Vec3;

use super::Sources;
use super::frames::bone_frame;
use crate::skeleton::DIGITS;

/// Pronation and supination from neutral (degrees): AAOS, "Joint Motion: Method of Measuring
/// and Recording" (1965), 80 each.
pub const PRONATION_DEG: f32 = 80.0;
/// Thumb CMC flexion and extension (degrees): AAOS 1965, 15 and 20.
pub const CMC_FLEXION_DEG: [f32; 2] = [-20.0, 15.0];
/// Thumb CMC palmar abduction (degrees): 0-50 from the palm's plane. AAOS 1965 gives 70 for
/// CMC abduction measured against the index metacarpal; the palmar component alone is about 50
/// in healthy adults (passive, n = 96: 51 +- 6). Adduction to the palm: 10 past rest.
pub const CMC_ABDUCTION_DEG: [f32; 2] = [-10.0, 50.0];
/// MCP abduction and adduction (degrees) for index, middle and ring: about 20 each side
/// (AAOS 1965 tabulates none; 20 is the usual clinical figure, Kapandji, "The Physiology of
/// the Joints", vol. 1); the little finger abducts 30.
pub const MCP_ABDUCTION_DEG: [[f32; 2]; 4] =
    [[-20.0, 20.0], [-20.0, 20.0], [-20.0, 20.0], [-20.0, 30.0]];
/// Flexion of the ring and little metacarpals at the carpus (degrees): 0-10 and 0-25
/// (El-shennawy et al. 2001, J. Hand Surg. 26A: 1030-1035, measured about 9 and 20; the
/// index and middle CMC joints are practically rigid).
pub const CMC_CUPPING_DEG: [[f32; 2]; 2] = [[0.0, 10.0], [0.0, 25.0]];

/// Passive stiffness of the new hinges (N mm/rad): the thesis hand's value for the nearest
/// kind of joint (see the simulator's `SimParams`): the wrist's for the forearm, the thumb
/// MCP's for its CMC; MCP abduction 1000 (between the MCP's flexion and extension sides, so
/// the interossei at full activation reach about two thirds of the 20-degree range, as the
/// flexors do of theirs); the cupping joints 2000, stiffer, as ligament-bound joints are.
pub const PRONATION_STIFFNESS: f32 = 1600.0;
/// See [`PRONATION_STIFFNESS`].
pub const CMC_STIFFNESS: f32 = 1200.0;
/// See [`PRONATION_STIFFNESS`].
pub const MCP_ABDUCTION_STIFFNESS: f32 = 1000.0;
/// See [`PRONATION_STIFFNESS`].
pub const CUPPING_STIFFNESS: f32 = 2000.0;

/// How many times stiffer MCP abduction is at 90 degrees of MCP flexion than in extension
/// (growing as the square of the sine of the flexion): the collateral ligaments, slack in
/// extension, are taut in flexion over the metacarpal head's cam, and the finger can hardly
/// spread in a fist (Kapandji, The Physiology of the Joints, vol. 1: the metacarpophalangeal
/// joints). 5 is a modelling choice, not a measurement: at 90 degrees the interossei's
/// two-thirds of the 20-degree spread shrink to a fifth of that. Without it the thesis's
/// finger flexors, which cross the ring and little MCPs 2-3 mm to the middle finger's side,
/// pulled those fingers 13-14 degrees into adduction in a fist.
pub const MCP_ABDUCTION_TIGHTENING: f32 = 5.0;

/// How much the pose controller weighs a degree of MCP spread off target against a degree off
/// any other hinge (`tracking_weight`): a spread's range (40-50 degrees) is a third of a
/// flexion hinge's, so a degree off is a larger share of the motion. 1.5 is a modelling
/// choice, measured: with 1 the library's fist and thumbs-up held the ring finger's spread
/// 5.0 degrees off, at `poses --check`'s limit; with 1.5 no pose has a joint more than 3.6
/// degrees off; 2 and 3 did worse (3.8 and 4.3, at the little finger's PIP).
pub const MCP_ABDUCTION_TRACKING_WEIGHT: f32 = 1.5;

/// Mass of each light link between two hinges (kg): 1 g, on the hinge axis, with the
/// inertia of a 5 mm sphere (0.01 kg mm^2), under 1 % of the lightest subtree it turns.
pub const LINK_MASS_KG: f32 = 1e-3;

/// Where a fingertip's pulp lies: the skin beneath the distal phalanx's distal part, this
/// fraction of the bone's length back from its tip ...
const PULP_BACK: f32 = 0.3;
/// ... within this distance (mm) of the line from there in the palmar direction.
const PULP_RADIUS_MM: f32 = 4.0;

/// One hinge of the generated model.
#[derive(Clone, Debug)]
pub struct NewJoint {
    /// Its name.
    pub name: String,
    /// A point on the axis (mm).
    pub position: Vec3,
    /// The unit axis; positive rotation is what the name says.
    pub axis: Vec3,
    /// Range from rest (degrees).
    pub range: [f32; 2],
    /// Passive stiffness (N mm/rad) where the simulator has no default.
    pub stiffness: Option<f32>,
    /// How many times stiffer it is with the next hinge flexed 90 degrees, if it tightens.
    pub tightens_in_flexion: Option<f32>,
    /// Whether pose tracking leaves it free unless a pose names it.
    pub free_unless_posed: bool,
    /// Whether scenes keyed by activations hold it at rest unless they say otherwise.
    pub held_in_activation_scenes: bool,
    /// The pose controller's weight on a degree off it, where it is not 1.
    pub tracking_weight: Option<f32>,
    /// How it was obtained, for the model file.
    pub note: String,
}

/// One body of the generated model.
#[derive(Clone, Debug)]
pub struct NewBody {
    /// Its name.
    pub name: String,
    /// Its parent body.
    pub parent: Option<String>,
    /// The hinges from the parent, parent side first.
    pub joints: Vec<NewJoint>,
    /// The link's mass for a two-hinge body (kg).
    pub link_mass: Option<f32>,
    /// A distal phalanx's fingertip pulp (mm).
    pub tip: Option<Vec3>,
}

/// The body each thesis bone belongs to in the 25-degree hand.
pub fn body_of_bone(thesis_body: &str, part: &str) -> String {
    let part = part.to_lowercase();
    match thesis_body {
        "forearm" if part.contains("ulna") => "ulna".into(),
        "forearm" => "radius".into(),
        "palm" if part.contains("thumb") => "thumb.metacarpal".into(),
        "palm" if part.contains("ring") => "ring.metacarpal".into(),
        "palm" if part.contains("little") => "little.metacarpal".into(),
        other => other.into(),
    }
}

/// Every body, parents first: the thesis's with the new ones inserted where they hang.
pub fn bodies(s: &Sources) -> Result<Vec<NewBody>> {
    let mut out = vec![NewBody {
        name: "ulna".into(),
        parent: None,
        joints: vec![],
        link_mass: None,
        tip: None,
    }];
    out.push(body("radius", "ulna", vec![pronation(s)?], None));
    for b in s.thesis.bodies.iter().skip(1) {
        let parent = s.thesis.bodies[b.parent.ok_or(anyhow!("{} has no parent", b.name))?]
            .name
            .clone();
        let (digit, segment) = b.name.split_once('.').unwrap_or((b.name.as_str(), ""));
        let mut parent = if parent == "forearm" {
            "radius".to_string()
        } else {
            parent
        };
        if segment == "proximal" && ["thumb", "ring", "little"].contains(&digit) {
            let metacarpal = format!("{digit}.metacarpal");
            let joints = if digit == "thumb" {
                thumb_cmc(s)?
            } else {
                vec![cupping(s, digit)?]
            };
            out.push(body(&metacarpal, &parent, joints, None));
            parent = metacarpal;
        }
        let mut joints: Vec<NewJoint> = b
            .joints
            .iter()
            .map(|j| NewJoint {
                name: j.name.clone(),
                position: j.position,
                axis: j.axis,
                range: j.range_deg,
                stiffness: j.stiffness,
                tightens_in_flexion: None,
                free_unless_posed: false,
                held_in_activation_scenes: false,
                tracking_weight: None,
                note: "the thesis model's hinge, unchanged".into(),
            })
            .collect();
        if segment == "proximal" && digit != "thumb" {
            joints.insert(0, mcp_abduction(s, digit)?);
        }
        let tip = (segment == "distal")
            .then(|| pulp(s, b.bones[0]))
            .transpose()?;
        out.push(body(&b.name, &parent, joints, tip));
    }
    Ok(out)
}

fn body(name: &str, parent: &str, joints: Vec<NewJoint>, tip: Option<Vec3>) -> NewBody {
    NewBody {
        name: name.into(),
        parent: Some(parent.into()),
        link_mass: (joints.len() == 2).then_some(LINK_MASS_KG),
        joints,
        tip,
    }
}

/// `axis` or its opposite, whichever turns `lever` (from a point on the axis) towards `goal`.
fn signed(axis: Vec3, lever: Vec3, goal: Vec3) -> Vec3 {
    if axis.cross(lever).dot(goal) >= 0.0 {
        axis
    } else {
        -axis
    }
}

/// The centroid of the vertices of `mesh` whose projection on `dir` lies in the last (or,
/// with `from_low`, the first) `share` of their extent.
fn end_centroid(mesh: &[Vec3], dir: Vec3, share: f32, from_low: bool) -> Vec3 {
    let (lo, hi) = mesh.iter().fold((f32::MAX, f32::MIN), |(lo, hi), v| {
        (lo.min(v.dot(dir)), hi.max(v.dot(dir)))
    });
    let cut = share * (hi - lo);
    let picked: Vec<Vec3> = mesh
        .iter()
        .copied()
        .filter(|v| {
            let t = v.dot(dir);
            if from_low {
                t <= lo + cut
            } else {
                t >= hi - cut
            }
        })
        .collect();
    picked.iter().sum::<Vec3>() / picked.len().max(1) as f32
}

/// `forearm.pronation`: the radius about the line from the radial head's centre to the ulnar
/// head's, each the centroid of its bone's last 6 % towards that end. The rest pose's place in
/// the range is measured against the elbow's flexion axis (MyoHand's, carried by the ulna's
/// registration): in neutral rotation the back of the hand faces laterally along it.
fn pronation(s: &Sources) -> Result<NewJoint> {
    let (radius, ulna, hand) = (s.bone("lsul003")?, s.bone("lsul004")?, &s.hand);
    let distal = s.forearm_distal()?;
    let radius_mesh = &s.meshes[radius.index()].positions;
    let ulna_mesh = &s.meshes[ulna.index()].positions;
    let radial_head = end_centroid(radius_mesh, distal, 0.06, true);
    let ulnar_head = end_centroid(ulna_mesh, distal, 0.06, false);
    let styloid = end_centroid(radius_mesh, distal, 0.06, false);
    let axis = (ulnar_head - radial_head).normalize();
    // Pronation carries the radial styloid palmarwards.
    let axis = signed(axis, styloid - radial_head, -hand.dorsal);
    let elbow = s.carry_axis(ulna, s.myo.joint("elbow_flexion_r")?.at)?;
    let ulna_top = end_centroid(ulna_mesh, distal, 0.06, true);
    let lateral = if elbow.dot(radial_head - ulna_top) >= 0.0 {
        elbow
    } else {
        -elbow
    };
    let flat = |v: Vec3| (v - axis * v.dot(axis)).normalize();
    let (from, to) = (flat(lateral), flat(hand.dorsal));
    let rest = from.cross(to).dot(axis).atan2(from.dot(to)).to_degrees();
    let rest = (rest * 10.0).round() / 10.0;
    Ok(NewJoint {
        name: "forearm.pronation".into(),
        position: radial_head,
        axis,
        range: [-PRONATION_DEG - rest, PRONATION_DEG - rest],
        stiffness: Some(PRONATION_STIFFNESS),
        tightens_in_flexion: None,
        free_unless_posed: false,
        held_in_activation_scenes: true,
        tracking_weight: None,
        note: format!(
            "axis: radial head centre {} to ulnar head centre {} (centroids of the bones' last 6 %); the rest pose is {rest:.1} degrees pronated from neutral (the back of the hand against the elbow axis), so AAOS's 80 pronation and 80 supination are [{:.1}, {:.1}] from rest",
            fmt(radial_head),
            fmt(ulnar_head),
            -PRONATION_DEG - rest,
            PRONATION_DEG - rest
        ),
    })
}

/// `thumb.cmc_flexion` then `thumb.cmc_abduction`: MyoHand's two CMC axes (Hollister et al.
/// 1992's measured axes, as MyoHand models them) carried onto the thesis's thumb metacarpal by
/// its registration, about MyoHand's CMC centre carried the same way.
fn thumb_cmc(s: &Sources) -> Result<Vec<NewJoint>> {
    let hand = &s.hand;
    let metacarpal = s.bone("lsul013")?;
    let centre = s.carry_point(metacarpal, s.myo.origin("firstmc_r")?)?;
    let head = s
        .thesis
        .joint("thumb.mcp")
        .ok_or(anyhow!("the thesis has no thumb.mcp"))?
        .1
        .position;
    let lever = head - centre;
    let flexion = signed(
        s.carry_axis(metacarpal, s.myo.joint("cmc_flexion")?.at)?,
        lever,
        -hand.radial,
    );
    let abduction = signed(
        s.carry_axis(metacarpal, s.myo.joint("cmc_abduction")?.at)?,
        lever,
        -hand.dorsal,
    );
    let apart = flexion.angle_between(abduction).to_degrees();
    let note = |what: &str| {
        format!(
            "axis: MyoHand's cmc_{what} carried by the first metacarpal's registration (the two axes {apart:.1} degrees apart), signed so that positive {}; rest taken as neutral (the thesis's relaxed thumb)",
            if what == "flexion" {
                "carries the metacarpal head towards the little finger"
            } else {
                "lifts it palmarly off the palm's plane"
            }
        )
    };
    Ok(vec![
        NewJoint {
            name: "thumb.cmc_flexion".into(),
            position: centre,
            axis: flexion,
            range: CMC_FLEXION_DEG,
            stiffness: Some(CMC_STIFFNESS),
            tightens_in_flexion: None,
            free_unless_posed: false,
            held_in_activation_scenes: true,
            tracking_weight: None,
            note: note("flexion"),
        },
        NewJoint {
            name: "thumb.cmc_abduction".into(),
            position: centre,
            axis: abduction,
            range: CMC_ABDUCTION_DEG,
            stiffness: Some(CMC_STIFFNESS),
            tightens_in_flexion: None,
            free_unless_posed: false,
            held_in_activation_scenes: true,
            tracking_weight: None,
            note: note("abduction"),
        },
    ])
}

/// `<digit>.mcp_abduction`: about the MCP's centre, perpendicular to the finger's flexion axis
/// and to its proximal phalanx (flexion axis x phalanx), positive away from the middle
/// finger's axis (the middle finger: radially).
fn mcp_abduction(s: &Sources, digit: &str) -> Result<NewJoint> {
    let joint = |name: String| {
        s.thesis
            .joint(&name)
            .map(|(_, j)| j.clone())
            .ok_or(anyhow!("the thesis has no {name}"))
    };
    let mcp = joint(format!("{digit}.mcp"))?;
    let pip = joint(format!("{digit}.pip"))?;
    let hand = &s.hand;
    let long = (pip.position - mcp.position).normalize();
    let axis = mcp.axis.cross(long).normalize();
    let away = if matches!(digit, "index" | "middle") {
        hand.radial
    } else {
        -hand.radial
    };
    let finger = DIGITS.iter().position(|d| *d == digit).unwrap_or(1);
    Ok(NewJoint {
        name: format!("{digit}.mcp_abduction"),
        position: mcp.position,
        axis: signed(axis, long, away),
        range: MCP_ABDUCTION_DEG[finger - 1],
        stiffness: Some(MCP_ABDUCTION_STIFFNESS),
        tightens_in_flexion: Some(MCP_ABDUCTION_TIGHTENING),
        free_unless_posed: false,
        held_in_activation_scenes: true,
        tracking_weight: Some(MCP_ABDUCTION_TRACKING_WEIGHT),
        note: "axis: the MCP's flexion axis x the proximal phalanx (MCP to PIP), positive away from the middle finger's axis; rest taken as neutral".into(),
    })
}

/// `ring.cmc` / `little.cmc`: flexion of the metacarpal about its base, parallel to the
/// finger's MCP flexion axis, positive carrying the head palmarwards (the palm cups).
fn cupping(s: &Sources, digit: &str) -> Result<NewJoint> {
    let bone = s.bone(if digit == "ring" {
        "lsul016"
    } else {
        "lsul017"
    })?;
    let target = &s.targets[bone.index()];
    let mcp = s
        .thesis
        .joint(&format!("{digit}.mcp"))
        .ok_or(anyhow!("the thesis has no {digit}.mcp"))?
        .1;
    let frame = bone_frame(s, bone);
    Ok(NewJoint {
        name: format!("{digit}.cmc"),
        position: target.start,
        axis: signed(mcp.axis, target.end - target.start, -frame.dorsal),
        range: CMC_CUPPING_DEG[usize::from(digit == "little")],
        stiffness: Some(CUPPING_STIFFNESS),
        tightens_in_flexion: None,
        free_unless_posed: true,
        held_in_activation_scenes: false,
        tracking_weight: None,
        note: "axis: the finger's MCP flexion axis through the metacarpal's base, positive carrying the head palmarwards; rest is the flat palm; free unless a pose names it (the palm cups with the grip)".into(),
    })
}

/// The pulp of a distal phalanx: the skin point farthest palmar on the line from
/// [`PULP_BACK`] of the bone's length behind its tip, within [`PULP_RADIUS_MM`] of it.
fn pulp(s: &Sources, bone: hand_model::BoneId) -> Result<Vec3> {
    let target = &s.targets[bone.index()];
    let frame = bone_frame(s, bone);
    let from = target.end - target.axis() * PULP_BACK * target.length();
    let palmar = -frame.dorsal;
    s.skin
        .positions
        .iter()
        .copied()
        .filter(|&v| {
            let t = (v - from).dot(palmar);
            t > 0.0 && (v - from - palmar * t).length() < PULP_RADIUS_MM
        })
        .max_by(|a, b| (*a - from).dot(palmar).total_cmp(&(*b - from).dot(palmar)))
        .ok_or(anyhow!(
            "no skin lies palmar of bone {}",
            s.thesis.bones[bone].name
        ))
}

/// A point as the model file writes it.
pub fn fmt(v: Vec3) -> String {
    format!("[{:.3}, {:.3}, {:.3}]", v.x, v.y, v.z)
}
