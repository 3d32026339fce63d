//! What holds the 25-degree hand's tendons to the bones where they cross a joint: the wrist's
//! retinacula, the extensor hoods over the finger and thumb joints' heads, the A1 pulleys over
//! the fingers' MCPs, and the digital flexor pulleys, which bend the long flexors at a flexed
//! PIP's or DIP's corner (a [`hand_model::Pulley`]) instead of letting the thesis's chord fold
//! back behind the joint.
//!
//! A sheath is a stretch of a tendon's path either side of a joint, a [`Hold`]'s lengths along
//! the tendon from the joint's pivot. A control point inside it turns with the joint by how far
//! through the stretch it lies (a [`hand_model::Share`] of the joint's turn, from 0 at the
//! proximal end to 1 at the distal end), so a flexed joint bends the tendon round an arc about
//! the pivot at the tendon's rest distance from it, as a retinaculum or a hood holds it, instead
//! of letting it cut the chord from the last point on one bone to the first on the next. The
//! points keep their rest positions, so every rest length is the thesis's; a moment arm at rest
//! moves a little where a sheath holds the muscle (it weighs each point by how far it turns),
//! by 3 mm at most about the wrist and 0.7 mm about the fingers' and thumb's joints, but for
//! the thumb's long abductor about radial deviation (15.2 to 21.1 mm, nearer MyoHand's 26.8).
//!
//! Without them the thesis's finger flexors lost their wrist flexion arm as the wrist flexed and
//! turned into wrist extensors past about 27 degrees (the middle finger's superficial flexor
//! +15.5 mm at rest, -7.7 at 40 degrees, where MyoHand's rises to +26), and the finger extensors
//! turned into wrist flexors in full extension (+11.7 against MyoHand's -24).

use std::collections::HashMap;

use anyhow::{Result, anyhow};
use glam::Vec3;
use hand_model::BoneId;

use super::Sources;
use super::bodies::{NewBody, body_of_bone};
use super::muscles::NewMuscle;

/// How far the dorsal tendons crossing the wrist are held either side of its pivot (mm). The
/// extensor retinaculum is a band about 2-3 cm wide over the distal radius and ulna (Gray's
/// Anatomy, 41st ed., ch. 50); 20 mm either side agreed best with MyoHand's wrist moment arms
/// among 12-30 mm (`tests/myohand/moment_arms.py`'s data), and every extensor keeps its sign
/// to full extension.
pub const EXTENSOR_RETINACULUM_MM: Hold = Hold {
    proximal_mm: 20.0,
    distal_mm: 20.0,
};

/// How far the palmar tendons crossing the wrist are held either side of its pivot (mm):
/// proximally by the palmar carpal ligament and the forearm's deep fascia, distally by the
/// flexor retinaculum, which roofs the carpal tunnel for about 2.5 cm from the distal wrist
/// crease (Gray's Anatomy, 41st ed., ch. 50). Chosen by measurement: with 25 mm proximal, every
/// finger flexor keeps its wrist flexion arm through the whole range (12 mm, and the ring and
/// little fingers' superficial flexors still turned extensor past 50 degrees); distal holds
/// longer than 12 mm left the library's ring and little finger spreads outside `poses
/// --check`'s 5 degrees (measured before the spread's `tracking_weight`, in bodies.rs).
pub const FLEXOR_HOLD_MM: Hold = Hold {
    proximal_mm: 25.0,
    distal_mm: 12.0,
};

/// How far an extensor hood holds the dorsal tendons either side of a finger or thumb joint's
/// pivot (mm): about the joint head's radius.
pub const EXTENSOR_HOOD_MM: Hold = Hold {
    proximal_mm: 8.0,
    distal_mm: 8.0,
};

/// How far either side of a finger's PIP or DIP pivot, or the thumb's MCP's or IP's, the digital
/// flexor pulleys hold a long flexor's points (mm along the tendon): each such point becomes
/// a [`hand_model::Pulley`]'s, which keeps to the tendon's line along one phalanx or the next
/// and meets the other line at the flexed joint's corner, instead of folding the path back
/// behind the joint. The annular pulleys hold the tendons to the phalanges' shafts (A2, A4)
/// and over the joints' palmar plates (A1, A3, A5; Doyle 1988, J. Hand Surg. 13A: 473-484),
/// so the tendon bends where the two bones' lines meet. A tendon `d` palmar of the pivot
/// (the thesis's: 8-9 mm at the PIP) meets the other line `d tan(theta/2)` from the pivot:
/// 12 mm reaches past every point that would fold before 107 degrees of flexion.
///
/// At the fingers' MCPs they hold the index's and the little finger's flexors
/// ([`A1_CORNER_FINGERS`]); the middle finger's A1 holds its flexors round an arc instead
/// ([`A1_PULLEY_MM`]).
pub const DIGITAL_PULLEY_REACH_MM: f32 = 12.0;

/// The fingers whose flexors the A1 pulley holds at the MCP: round an arc ([`A1_PULLEY_MM`]),
/// or at the corner for [`A1_CORNER_FINGERS`]. Without it a
/// flexor's chord across the flexed MCP bowstrings palmar of the joint (the index's superficial
/// flexor left the skin by 1.12 mm in `key_grip`) and turns to extending past about 65 degrees
/// (the middle finger's deep flexor -1.6 mm at 81 degrees, against MyoHand's +14.1). Not the
/// ring finger's: held there, 11 library poses went out of `poses --check`'s reach (the ring's
/// superficial flexor flexed its MCP harder than its PIP and the PIP fell 10.8 degrees short,
/// the controller leaving the ring's extensor idle for its arm about the free cupping joint;
/// measured with the pulley as a corner, the extensor held at full activation, 32 N a slip,
/// still left it 14.5 short).
pub const A1_PULLEY_FINGERS: [&str; 3] = ["index", "middle", "little"];

/// The fingers whose A1 pulley holds the flexors at the flexed MCP's corner (a
/// [`hand_model::Pulley`], as at the PIPs and DIPs) rather than round the arc: the index's and
/// the little finger's, as they were held before the arc. Round the arc the index's deep
/// flexor's arm fell to 8.5 mm at 81 degrees (MyoHand's 14.4, 16.4 at the corner); the little
/// finger's arms are the same either way.
pub const A1_CORNER_FINGERS: [&str; 2] = ["index", "little"];

/// How far the A1 pulley holds a finger's long flexors either side of the MCP's pivot (mm
/// along the tendon), round an arc about the pivot at the tendon's rest distance, as the hoods
/// hold the extensors: the pulley arises from the joint's palmar plate and runs about 10 mm
/// (Doyle 1988, J. Hand Surg. 13A: 473-484), and its tendon wraps the metacarpal head, so its
/// arm stays near its rest value through flexion. Held at the flexed joint's corner instead
/// (as the PIP's and DIP's pulleys hold theirs), the arm grew as the secant of half the angle
/// (the middle finger's superficial flexor 24 mm at 81 degrees, against MyoHand's 16.6) and
/// six library poses fell out of reach with the middle's (its PIP 5.7-8.2 degrees short);
/// held round the arc, every library pose stays within reach.
pub const A1_PULLEY_MM: Hold = Hold {
    proximal_mm: 8.0,
    distal_mm: 8.0,
};

/// The tendons that run in the fingers' and thumb's flexor sheaths, which the digital pulleys
/// hold (by id prefix): flexor digitorum profundus (`mla011`), superficialis (`mla012`) and
/// flexor pollicis longus (`mla013`). The intrinsic muscles pass the MCPs outside the sheath.
pub const SHEATHED_FLEXORS: [&str; 3] = ["mla011", "mla012", "mla013"];

/// Up to how far distal of a joint's pivot (mm) a point the thesis hung on the proximal bone,
/// beyond the sheath's distal end, is taken onto the distal one: the thesis puts the flexors'
/// last forearm points up to 25 mm past the wrist's pivot, in the carpal tunnel, riding the
/// radius.
pub const CARRY_REACH_MM: f32 = 40.0;

/// A point on a metacarpal that is a body of its own (the thumb's, ring's and little
/// finger's) joins the wrist's sheaths only this far (mm) or more proximal of the wrist's
/// pivot. Nearer, it stays on its metacarpal: taken into the carpal tunnel, the tendon crossed
/// the metacarpal's base joint palmarly, cupped the palm to the end of its range in `point`,
/// and spread the little finger past `poses --check`'s 5 degrees (before the spread's
/// `tracking_weight`).
pub const OWN_METACARPAL_MIN_DEPTH_MM: f32 = 5.0;

/// The resolution of a share (the model file writes three decimals).
const SHARE_STEP: f32 = 1e-3;

/// How far a sheath holds a tendon along its path, either side of the joint's pivot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hold {
    /// Proximally (mm).
    pub proximal_mm: f32,
    /// Distally (mm).
    pub distal_mm: f32,
}

impl Hold {
    /// The share of the joint's turn at `along` mm distal of the pivot: 0 at the proximal end,
    /// 1 at the distal end, in a straight ramp.
    fn share(&self, along: f32) -> f32 {
        (along + self.proximal_mm) / (self.proximal_mm + self.distal_mm)
    }
}

/// One sheath: where it lies and which tendons it holds.
#[derive(Clone, Debug)]
pub struct Sheath {
    /// What anatomy calls it.
    pub name: String,
    /// The joint's child body, which the distal end rides.
    pub body: String,
    /// The joint's pivot (mm), where its hinges cross.
    pub pivot: Vec3,
    /// The tendons' direction across the joint at rest (unit, distal).
    pub along: Vec3,
    /// The palmar direction at the joint (unit): the flexion axis crossed with `along`.
    pub palmar_direction: Vec3,
    /// Its hold on dorsal tendons.
    pub dorsal: Hold,
    /// Its hold on palmar tendons, or none where it holds only dorsal ones.
    pub palmar: Option<Hold>,
    /// Whether digital flexor pulleys hold the sheathed flexors' points at the joint.
    pub pulleys: bool,
    /// Whether a tendon with no control point by the joint gets one (the fingers' MCPs, over
    /// the head and, where the A1 pulley holds, in it: see [`add_point_by_the_pivot`]); there
    /// the palmar hold is the A1's, on the sheathed flexors alone.
    pub head_point: bool,
}

/// The sheaths of the 25-degree hand: the wrist's retinacula, an extensor hood over every
/// finger and thumb joint but the cupping ones (whose metacarpals' tendons run free in the
/// palm), the A1 pulleys over the MCPs of [`A1_PULLEY_FINGERS`] ([`A1_PULLEY_MM`]), and the
/// digital flexor pulleys at the fingers' PIPs and DIPs and the thumb's MCP and IP (see
/// [`DIGITAL_PULLEY_REACH_MM`]).
pub fn sheaths(s: &Sources, bodies: &[NewBody]) -> Result<Vec<Sheath>> {
    let by_name: HashMap<&str, &NewBody> = bodies.iter().map(|b| (b.name.as_str(), b)).collect();
    let pivot = |b: &NewBody| {
        b.joints
            .first()
            .map(|j| j.position)
            .ok_or(anyhow!("body {} has no hinge", b.name))
    };
    let flexion_axis = |b: &NewBody| {
        b.joints
            .iter()
            .find(|j| !j.name.contains("abduction"))
            .map(|j| j.axis)
            .ok_or(anyhow!("body {} has no flexion hinge", b.name))
    };
    let mut out = Vec::new();
    for b in bodies {
        let Some(parent) = b.parent.as_deref().and_then(|p| by_name.get(p)) else {
            continue;
        };
        let cupping = b.joints.iter().any(|j| j.name.ends_with(".cmc"));
        if b.name == "radius" || cupping {
            continue;
        }
        let at = pivot(b)?;
        let joint = joint_of(b);
        // None at the thumb's CMC, and at the fingers' MCPs only where the A1 holds.
        let finger_mcp = joint != "thumb.mcp" && joint.ends_with(".mcp");
        let mcp_of = |fingers: &[&str]| {
            fingers
                .iter()
                .any(|f| joint.strip_prefix(f) == Some(".mcp"))
        };
        let a1 = mcp_of(&A1_PULLEY_FINGERS);
        let corner = a1 && mcp_of(&A1_CORNER_FINGERS);
        let pulleys = b.name != "palm" && joint != "thumb.cmc" && (!finger_mcp || corner);
        let (name, along, palmar, dorsal) = if b.name == "palm" {
            (
                "the wrist's retinacula".to_string(),
                s.forearm_distal()?,
                Some(FLEXOR_HOLD_MM),
                EXTENSOR_RETINACULUM_MM,
            )
        } else {
            // The bisector of the segments either side: from the parent's own pivot (the
            // wrist's for a metacarpal of the palm) to the child's next pivot or fingertip.
            let from = if parent.name == "palm" {
                pivot(by_name["palm"])?
            } else {
                pivot(parent)?
            };
            let next = bodies
                .iter()
                .find(|c| c.parent.as_deref() == Some(b.name.as_str()))
                .map(pivot)
                .transpose()?
                .or(b.tip)
                .ok_or(anyhow!("body {} has no child and no fingertip", b.name))?;
            let along = ((at - from).normalize() + (next - at).normalize()).normalize();
            let name = if finger_mcp && a1 {
                format!("the extensor hood and A1 pulley of {joint}")
            } else if pulleys {
                format!("the extensor hood and flexor pulleys of {joint}")
            } else {
                format!("the extensor hood over {joint}")
            };
            let arc = a1 && !corner;
            (name, along, arc.then_some(A1_PULLEY_MM), EXTENSOR_HOOD_MM)
        };
        out.push(Sheath {
            name,
            body: b.name.clone(),
            pivot: at,
            along,
            palmar_direction: flexion_axis(b)?.cross(along).normalize(),
            dorsal,
            palmar,
            pulleys,
            head_point: finger_mcp,
        });
    }
    Ok(out)
}

/// The joint a body's hinges make, by their name less the motion (`thumb.cmc` for
/// `thumb.cmc_flexion` and `thumb.cmc_abduction`, `index.mcp` for the MCP's two).
fn joint_of(b: &NewBody) -> String {
    let last = b.joints.last().map_or(b.name.as_str(), |j| j.name.as_str());
    last.trim_end_matches("_abduction")
        .trim_end_matches("_flexion")
        .to_string()
}

/// Gives each muscle's points inside a sheath it crosses their share of the sheath's joint's
/// turn, and takes onto the distal body the points the thesis hung on the proximal one beyond
/// the sheath's distal end; hands a sheathed flexor's points near a finger or thumb joint to
/// its pulleys; notes on each muscle how many points each kind of sheath holds.
pub fn hold_tendons(
    s: &Sources,
    bodies: &[NewBody],
    sheaths: &[Sheath],
    muscles: &mut [NewMuscle],
) -> Result<()> {
    let tree = Tree::new(s, bodies);
    for m in muscles.iter_mut() {
        m.shares.resize(m.points.len(), None);
        m.pulleys.resize(m.points.len(), false);
        let sheathed = SHEATHED_FLEXORS.iter().any(|p| m.id.starts_with(p));
        let mut held: Vec<(String, usize)> = Vec::new();
        for sheath in sheaths {
            let crosses =
                |m: &NewMuscle, k: usize| tree.is_within(tree.body_of(m.points[k].0), &sheath.body);
            let last = m.points.len() - 1;
            if crosses(m, 0) == crosses(m, last) {
                continue;
            }
            let added = if !sheath.head_point {
                None
            } else if add_point_by_the_pivot(m, sheath, Side::Dorsal) {
                Some("over the head")
            } else if (sheath.pulleys || sheath.palmar.is_some())
                && sheathed
                && add_point_by_the_pivot(m, sheath, Side::Palmar)
            {
                Some("in the A1 pulley")
            } else {
                None
            };
            let last = m.points.len() - 1;
            let mut count = 0;
            for k in 1..last {
                let (bone, at) = m.points[k];
                let body = tree.body_of(bone);
                let offset = at - sheath.pivot;
                let along = offset.dot(sheath.along);
                let palmar = offset.dot(sheath.palmar_direction) > 0.0;
                if sheath.pulleys && sheathed && palmar {
                    if along.abs() < DIGITAL_PULLEY_REACH_MM {
                        m.points[k].0 = tree.nearest_bone(&sheath.body, at)?;
                        m.pulleys[k] = true;
                        count += 1;
                    }
                    continue;
                }
                // At a finger's MCP only the sheathed flexors run in the A1 pulley: the
                // intrinsic muscles pass it outside the sheath.
                let hold = if palmar {
                    match sheath.palmar {
                        Some(h) if sheathed || !sheath.head_point => h,
                        _ => continue,
                    }
                } else {
                    sheath.dorsal
                };
                let distal_side = tree.is_within(body, &sheath.body);
                if distal_side && body != sheath.body && along > -OWN_METACARPAL_MIN_DEPTH_MM {
                    continue;
                }
                let share = hold.share(along);
                let (share, onto) = if (0.0..1.0).contains(&share) {
                    let stepped = ((share / SHARE_STEP).round() * SHARE_STEP)
                        .clamp(SHARE_STEP, 1.0 - SHARE_STEP);
                    (Some(stepped), true)
                } else {
                    let carried = !distal_side && share >= 1.0 && along < CARRY_REACH_MM;
                    (None, carried)
                };
                if !onto {
                    continue;
                }
                m.points[k].0 = tree.nearest_bone(&sheath.body, at)?;
                m.shares[k] = share;
                count += 1;
            }
            if count > 0 {
                let name = match added {
                    Some(place) => format!("{} (1 added {place})", sheath.name),
                    None => sheath.name.clone(),
                };
                held.push((name, count));
            }
        }
        if !held.is_empty() {
            let list: Vec<String> = held.iter().map(|(n, c)| format!("{c} in {n}")).collect();
            m.note += &format!("; held by sheaths: {}", list.join(", "));
        }
        if m.shares.iter().all(Option::is_none) {
            m.shares.clear();
        }
        if !m.pulleys.contains(&true) {
            m.pulleys.clear();
        }
    }
    Ok(())
}

/// Where on the metacarpal side of a finger's MCP a point added over the head goes (mm
/// proximal of the pivot along the tendon): half the hood's proximal hold, over the
/// metacarpal head.
const HEAD_POINT_MM: f32 = 4.0;

/// Where a point added in the A1 pulley goes (mm distal of the MCP's pivot along the tendon):
/// under the pulley's distal part, over the proximal phalanx's base (the A1 arises from the
/// joint's palmar plate and runs about 10 mm; Doyle 1988). A point on the rest curve lengthens
/// the path, the more the further proximal it goes: the index's superficial flexor by 0.0119 %
/// 4 mm proximal of the pivot and 0.0102 % 1.4 mm distal of it, against the 0.01 % the
/// thesis's rest lengths are held to, and 0.0092 % 5 mm distal. Held at the corner, it comes
/// to the joint's corner past about 40 degrees of flexion; round the arc, it turns by its
/// share of the joint's turn, 13/16.
const A1_POINT_MM: f32 = 5.0;

/// Which side of a joint a tendon crosses on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Side {
    /// Over the joint's head (an extensor, in the hood).
    Dorsal,
    /// Over its palmar plate (a flexor, in the A1 pulley).
    Palmar,
}

/// Gives a tendon that crosses a finger's MCP on `side` a control point by the joint where its
/// path has none between the sheath's proximal reach and the pivot (the thesis's paths run
/// 26-43 mm from their last metacarpal point to their first over the MCP): a point of its rest
/// curve [`HEAD_POINT_MM`] proximal of the pivot, which the hood then turns by its share
/// (dorsal), or, where no point lies within [`DIGITAL_PULLEY_REACH_MM`] proximal of the pivot,
/// [`A1_POINT_MM`] distal of it, which the A1 pulley holds (palmar). Without it the
/// hood's arc held only the joint's distal side and the spline cut the chord over the flexed
/// head (the ring finger's extensor -7.6 mm at rest, -3.1 at 45 degrees, +0.8 at 81, where
/// MyoHand's stays between -6 and -8), and a flexor's chord bowstrung palmar of the joint. The
/// point lies on the rest curve, which moves the rest length by under 0.01 % (a test holds
/// that). Whether it added one.
fn add_point_by_the_pivot(m: &mut NewMuscle, sheath: &Sheath, side: Side) -> bool {
    let along = |p: Vec3| (p - sheath.pivot).dot(sheath.along);
    let on_side =
        |p: Vec3| ((p - sheath.pivot).dot(sheath.palmar_direction) > 0.0) == (side == Side::Palmar);
    let (reach, target) = match side {
        Side::Dorsal => (sheath.dorsal.proximal_mm, -HEAD_POINT_MM),
        Side::Palmar => (DIGITAL_PULLEY_REACH_MM, A1_POINT_MM),
    };
    let within = |p: Vec3| on_side(p) && (-reach..0.0).contains(&along(p));
    if m.points.iter().any(|&(_, p)| within(p)) {
        return false;
    }
    // The stretch from the first point distal of the pivot to the next, proximal of the reach.
    let Some(k) = (0..m.points.len() - 1).find(|&k| {
        let (a, b) = (m.points[k].1, m.points[k + 1].1);
        on_side(a) && on_side(b) && along(a) >= 0.0 && along(b) < -reach
    }) else {
        return false;
    };
    let rest: Vec<Vec3> = m.points.iter().map(|p| p.1).collect();
    let Some(path) = hand_model::SplinePath::new(rest.len()) else {
        return false;
    };
    let mut curve = Vec::new();
    path.sample(&rest, 20, &mut curve);
    let between = |p: &&Vec3| along(**p) < along(rest[k]) && along(**p) > along(rest[k + 1]);
    let Some(&head) = curve
        .iter()
        .filter(between)
        .filter(|p| on_side(**p))
        .min_by(|a, b| {
            let miss = |p: Vec3| (along(p) - target).abs();
            miss(**a).total_cmp(&miss(**b))
        })
    else {
        return false;
    };
    m.points.insert(k + 1, (m.points[k + 1].0, head));
    m.shares.insert(k + 1, None);
    m.pulleys.insert(k + 1, false);
    true
}

/// The generated model's body tree, and which body each thesis bone rides.
struct Tree<'a> {
    s: &'a Sources,
    parent: HashMap<&'a str, &'a str>,
    body_of_bone: Vec<String>,
}

impl<'a> Tree<'a> {
    fn new(s: &'a Sources, bodies: &'a [NewBody]) -> Self {
        let parent = bodies
            .iter()
            .filter_map(|b| Some((b.name.as_str(), b.parent.as_deref()?)))
            .collect();
        let body_of_bone = s
            .thesis
            .bones
            .iter()
            .map(|b| body_of_bone(&s.thesis.bodies[b.body].name, &b.part))
            .collect();
        Self {
            s,
            parent,
            body_of_bone,
        }
    }

    fn body_of(&self, bone: BoneId) -> &str {
        &self.body_of_bone[bone.index()]
    }

    /// Whether `body` is `root` or hangs from it.
    fn is_within(&self, body: &str, root: &str) -> bool {
        let mut at = body;
        loop {
            if at == root {
                return true;
            }
            match self.parent.get(at) {
                Some(p) => at = p,
                None => return false,
            }
        }
    }

    /// The bone of `body` whose mesh comes nearest to `p`.
    fn nearest_bone(&self, body: &str, p: Vec3) -> Result<BoneId> {
        let distance = |i: usize| {
            self.s.meshes[i]
                .positions
                .iter()
                .map(|v| v.distance_squared(p))
                .fold(f32::INFINITY, f32::min)
        };
        (0..self.body_of_bone.len())
            .filter(|&i| self.body_of_bone[i] == body)
            .min_by(|&a, &b| distance(a).total_cmp(&distance(b)))
            .map(BoneId::new)
            .ok_or(anyhow!("body {body} has no bone"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hold_ramps_from_its_proximal_end_to_its_distal_end() {
        let hold = FLEXOR_HOLD_MM;
        assert_eq!(hold.share(-25.0), 0.0);
        assert_eq!(hold.share(12.0), 1.0);
        assert!((hold.share(0.0) - 25.0 / 37.0).abs() < 1e-6);
    }

    #[test]
    fn a_sheath_is_named_for_the_joint_its_hinges_make() {
        let body = |names: &[&str]| NewBody {
            name: "b".into(),
            parent: Some("palm".into()),
            joints: names
                .iter()
                .map(|n| super::super::bodies::NewJoint {
                    name: (*n).into(),
                    position: Vec3::ZERO,
                    axis: Vec3::Y,
                    range: [-10.0, 10.0],
                    stiffness: None,
                    tightens_in_flexion: None,
                    free_unless_posed: false,
                    held_in_activation_scenes: false,
                    tracking_weight: None,
                    note: String::new(),
                })
                .collect(),
            link_mass: None,
            tip: None,
        };
        assert_eq!(
            joint_of(&body(&["thumb.cmc_flexion", "thumb.cmc_abduction"])),
            "thumb.cmc"
        );
        assert_eq!(
            joint_of(&body(&["index.mcp_abduction", "index.mcp"])),
            "index.mcp"
        );
        assert_eq!(joint_of(&body(&["ring.pip"])), "ring.pip");
    }
}
