//! The 25-degree hand's moment arms against MyoHand's (MuJoCo), for the muscles both models
//! have: `tests/data/myohand-moment-arms.csv`, made by `tests/myohand/moment_arms.py` (locked
//! single-joint sweeps from each model's zero pose; mm per radian of our joint's angle).

use hand_model::{Model, hand25_model, pose};

/// One row of the committed comparison.
struct Row {
    joint: String,
    angle_deg: f32,
    muscle: String,
    theirs: f32,
}

fn myohand_rows() -> Vec<Row> {
    let text = include_str!("../../../../tests/data/myohand-moment-arms.csv");
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            Row {
                joint: f[0].into(),
                angle_deg: f[1].parse().unwrap(),
                muscle: f[2].into(),
                theirs: f[4].parse().unwrap(),
            }
        })
        .collect()
}

/// Our moment arm for a row: the same joint, moved alone by the same angle from rest.
fn ours(model: &Model, row: &Row) -> f32 {
    let m = &model.muscles[model.muscle(&row.muscle).expect("muscle")];
    let joint = model
        .joints()
        .position(|(_, j)| j.name == row.joint)
        .expect("joint");
    let mut q = vec![0.0; model.dof()];
    q[joint] = row.angle_deg.to_radians();
    pose::moment_arm(model, m, joint, &q)
}

/// Whether two moment arms agree: within a factor of 2 with the same sign, or within 2 mm of
/// each other where both are small (a ratio of two arms near zero means nothing).
fn agree(ours: f32, theirs: f32) -> bool {
    (ours - theirs).abs() <= 2.0
        || (ours * theirs > 0.0 && (ours / theirs).abs() <= 2.0 && (theirs / ours).abs() <= 2.0)
}

/// Why a pair's moment arm at rest is outside a factor of 2 of MyoHand's.
#[derive(Clone, Copy, Debug)]
enum Cause {
    /// The thesis's forearm path, which turns with the radius by each point's share, where
    /// MyoHand has one long segment from the epicondyle to the distal radius: a few mm either
    /// side of MyoHand's small arm.
    ThesisForearmPath,
    /// The thesis's tendons cross the wrist where the thesis drew them: its palmar tendons
    /// 9-16 mm ulnar of MyoHand's (moving them would change the thesis's rest lengths, which
    /// its tables hold), and FCU inserts on the pisiform 5 mm palmar of the wrist's axis, a
    /// weak flexor (7 mm against MyoHand's 18-20).
    ThesisWristCrossing,
    /// The retinacula and extensor hoods hold a tendon at its rest distance from the joint
    /// through the joint's range, so our arm stays near its rest value and keeps its sign
    /// (flexors flex, extensors extend, as anatomy has them), where MyoHand's wraps let its
    /// arm double at full flexion or change sign (its FDS extends the wrist past -63 degrees,
    /// its EDC and FCR turn over at 72).
    SheathArc,
    /// With the joint hyperextended, a flexor is on the outside of the bend, where the
    /// digital pulleys keep each of its points on its own bone's line and the path crosses
    /// the joint's palmar plate as a chord, and the A1 pulley holds it round its arc at the
    /// rest distance: our arm stays near its rest value where MyoHand's falls towards zero
    /// (FDP at the ring's DIP, 3.8 mm against 0.8 at -22.5 degrees; at the middle's MCP 9.3
    /// against 3.4 at -40.5), or falls where MyoHand's holds (FPL at the thumb's IP, 4.2
    /// against 8.7 at -18).
    PulleyInExtension,
    /// No pulley holds the ring finger's superficial flexor at the MCP (the A1; the other
    /// fingers' have it), so the thesis's chord cuts behind the flexed MCP (-4.4 mm at 81
    /// degrees, against MyoHand's +10.9) and stays off the joint in hyperextension. Held there
    /// as the other fingers' are, the ring finger's PIP fell 10.8 degrees short in 11 library
    /// poses: its superficial flexor then flexed the MCP harder than the PIP, and the
    /// controller left the ring's extensor idle for its -20 mm arm about the cupping joint,
    /// free and asked for no torque (with that joint held and the A1 as a corner, the
    /// extensor went to full activation, 32 N a slip against the flexor's 170, and the PIP
    /// still fell 14.5 degrees short).
    NoA1Pulley,
    /// The hood holds the extensor's points within 8 mm of the MCP's pivot, but the spline
    /// still cuts inside them over the flexed head: the index finger's arm falls from -8.1 mm
    /// at rest to -1.7 at 81 degrees and the little finger's to +0.3, where MyoHand's stays
    /// between -6 and -8. (The ring finger's slips, whose thesis path had no point over the
    /// head, were given one on their rest curve and agree now: -6.1 at 45 degrees, -4.4 at 81.)
    HoodWithoutHeadPoint,
    /// The thesis's superficial flexor of the middle finger runs along the proximal phalanx
    /// 2.6 mm palmar of the line between the MCP's and the PIP's pivots, inside the bone (14.5
    /// mm palmar of the MCP's pivot in the A1 pulley), where no pulley holds it to the shaft
    /// (the A2): past 60 degrees of MCP flexion the chord from the A1 to it cuts behind the
    /// pivot (-0.2 mm at 81 degrees, against MyoHand's 16.6; it was -8.1 without the A1), and
    /// hyperextended the A1 holds it at its rest distance (11.5 against 1.9 at -40.5).
    ThesisPhalanxPath,
    /// The thesis's flexor runs twice as far palmar of the joint at rest as MyoHand's (FDP at
    /// the middle DIP 5.5 mm against 2.7, FDS at the ring PIP 6.2 against 3.1), a distance the
    /// digital pulleys keep.
    ThesisPalmarDistance,
    /// The pulley bends the tendon where its lines along the two bones meet, a point that
    /// moves away from the joint as it flexes (the arm grows as sec^2 of half the angle),
    /// where MyoHand's FDS of the index at the PIP (4.9 mm at 90 degrees) and FPL at the thumb's
    /// MCP (4.2 at 45) fall with flexion.
    PulleyCorner,
    /// Thesis tendons cross the MCP off the finger's midline, with no sagittal bands or flexor
    /// sheath to centre them (issue 23).
    NoTendonSheath,
    /// A split extensor's central slip ends on the middle phalanx, short of the DIP that
    /// MyoHand's one tendon crosses; or its terminal slip's path over the PIP.
    ExtensorSlip,
    /// The thesis's thumb paths cross the new CMC joint where the thesis drew them, about a
    /// rest pose that is not MyoHand's zero; OP and APL are carried from MyoHand's sites
    /// without the wraps that hold them on the trapezium.
    ThumbCmc,
    /// The fourth dorsal interosseous, placed on landmarks (carried from MyoHand's sites
    /// without their wrap it barely abducted), ends on the base of the proximal phalanx, where
    /// MyoHand's continues into the extensor hood over the PIP.
    NoExtensorHood,
    /// Anatomy disagrees with MyoHand: opponens pollicis abducts the CMC (Gray's Anatomy;
    /// the anatomy test holds that sign), where MyoHand's arm is -0.1 mm.
    AnatomySaysOtherwise,
    /// MyoHand's sites carried without MyoHand's wrapping geometry (the path cuts the chord
    /// across the joint that the wrap would hold it off).
    NoWrap,
}

/// Through the sweeps (rest, the middle and 90 % of each side of each joint's range), the
/// share of samples within a factor of 2 of MyoHand's: a floor under today's 62.3 % (62.2 %
/// with the index's and little finger's A1 pulleys as corners and none at the middle's, 62.0 %
/// before the A1 pulleys, 60.2 % before the digital pulleys and
/// the ring extensor's head point, 55.4 % before the sheaths held the tendons), so that a
/// change that loses agreement shows.
#[test]
fn hand25_moment_arms_through_the_range_agree_with_myohands_no_worse_than_today() {
    let model = hand25_model().unwrap();
    let rows = myohand_rows();
    assert!(rows.len() > 900, "{} rows", rows.len());
    let agreeing = rows
        .iter()
        .filter(|r| agree(ours(&model, r), r.theirs))
        .count();
    let share = agreeing as f32 / rows.len() as f32;
    assert!(
        share >= 0.623,
        "{agreeing} of {} samples agree ({:.1} %)",
        rows.len(),
        100.0 * share
    );
}

/// Every pair outside a factor of 2 (or 2 mm) of MyoHand's somewhere in the sweeps (rest, the
/// middle and 90 % of each side of each joint's range), a sign change among them, and why.
const OUTSIDE_IN_THE_RANGE: [(&str, &str, Cause); 123] = {
    use Cause::*;
    [
        ("mha007a", "forearm.pronation", ThesisForearmPath),
        ("mha007c", "forearm.pronation", ThesisForearmPath),
        ("mla002", "forearm.pronation", ThesisForearmPath),
        ("mla003", "forearm.pronation", ThesisForearmPath),
        ("mla004", "forearm.pronation", ThesisForearmPath),
        ("mla005c", "forearm.pronation", ThesisForearmPath),
        ("mla005g", "forearm.pronation", ThesisForearmPath),
        ("mla005k", "forearm.pronation", ThesisForearmPath),
        ("mla005n", "forearm.pronation", ThesisForearmPath),
        ("mla005p", "forearm.pronation", ThesisForearmPath),
        ("mla005r", "forearm.pronation", ThesisForearmPath),
        ("mla008_wrist", "forearm.pronation", ThesisForearmPath),
        ("mla011b", "forearm.pronation", ThesisForearmPath),
        ("mla011d", "forearm.pronation", ThesisForearmPath),
        ("mla012a", "forearm.pronation", ThesisForearmPath),
        ("mla012k", "forearm.pronation", ThesisForearmPath),
        ("mla012l", "forearm.pronation", ThesisForearmPath),
        ("mla012u", "forearm.pronation", ThesisForearmPath),
        ("pq", "forearm.pronation", NoWrap),
        ("pt", "forearm.pronation", NoWrap),
        ("mla005r", "index.dip", ExtensorSlip),
        ("di1", "index.mcp", NoWrap),
        ("lu1", "index.mcp", NoWrap),
        ("mla005k", "index.mcp", HoodWithoutHeadPoint),
        ("mla005r", "index.mcp", HoodWithoutHeadPoint),
        ("pi1", "index.mcp", NoWrap),
        ("di1", "index.mcp_abduction", NoWrap),
        ("lu1", "index.mcp_abduction", NoWrap),
        ("mla005k", "index.mcp_abduction", NoTendonSheath),
        ("mla005r", "index.mcp_abduction", NoTendonSheath),
        ("mla011d", "index.mcp_abduction", NoTendonSheath),
        ("mla012l", "index.mcp_abduction", NoTendonSheath),
        ("lu1", "index.pip", NoWrap),
        ("mla012l", "index.pip", PulleyCorner),
        ("pi1", "index.pip", NoWrap),
        ("mha007a", "little.dip", ExtensorSlip),
        ("lu4", "little.mcp", NoWrap),
        ("mha007a", "little.mcp", HoodWithoutHeadPoint),
        ("mha007c", "little.mcp", HoodWithoutHeadPoint),
        ("mha007a", "little.mcp_abduction", NoTendonSheath),
        ("mha007c", "little.mcp_abduction", NoTendonSheath),
        ("mla011b", "little.mcp_abduction", NoTendonSheath),
        ("mla012u", "little.mcp_abduction", NoTendonSheath),
        ("pi3", "little.mcp_abduction", NoWrap),
        ("lu4", "little.pip", NoWrap),
        ("mha007c", "little.pip", ExtensorSlip),
        ("mla005c", "middle.dip", ExtensorSlip),
        ("mla005g", "middle.dip", ExtensorSlip),
        ("mla011a", "middle.dip", ThesisPalmarDistance),
        ("di2", "middle.mcp", NoWrap),
        ("di3", "middle.mcp", NoWrap),
        ("di3", "middle.mcp_abduction", NoWrap),
        ("lu2", "middle.mcp", NoWrap),
        ("mla005c", "middle.mcp", SheathArc),
        ("mla005g", "middle.mcp", SheathArc),
        ("mla011a", "middle.mcp", PulleyInExtension),
        ("mla012a", "middle.mcp", ThesisPhalanxPath),
        ("mla012a", "middle.mcp_abduction", NoTendonSheath),
        ("di3", "middle.pip", NoWrap),
        ("lu2", "middle.pip", NoWrap),
        ("mla005p", "ring.dip", ExtensorSlip),
        ("mla011c", "ring.dip", PulleyInExtension),
        ("di4", "ring.mcp", NoExtensorHood),
        ("lu3", "ring.mcp", NoWrap),
        ("mla012k", "ring.mcp", NoA1Pulley),
        ("di4", "ring.mcp_abduction", NoExtensorHood),
        ("mla011c", "ring.mcp_abduction", NoTendonSheath),
        ("mla012k", "ring.mcp_abduction", NoTendonSheath),
        ("di4", "ring.pip", NoExtensorHood),
        ("lu3", "ring.pip", NoWrap),
        ("mla012k", "ring.pip", ThesisPalmarDistance),
        ("mha003", "thumb.cmc_abduction", ThumbCmc),
        ("mla008_thumb", "thumb.cmc_abduction", ThumbCmc),
        ("mla013", "thumb.cmc_abduction", ThumbCmc),
        ("op", "thumb.cmc_abduction", AnatomySaysOtherwise),
        ("apl", "thumb.cmc_flexion", ThumbCmc),
        ("mla007", "thumb.cmc_flexion", ThumbCmc),
        ("mla008_thumb", "thumb.cmc_flexion", ThumbCmc),
        ("mla013", "thumb.cmc_flexion", ThumbCmc),
        ("op", "thumb.cmc_flexion", ThumbCmc),
        ("mla007", "thumb.ip", SheathArc),
        ("mla013", "thumb.ip", PulleyInExtension),
        ("mla007", "thumb.mcp", SheathArc),
        ("mla013", "thumb.mcp", PulleyCorner),
        ("mla005c", "wrist.abduction", ThesisWristCrossing),
        ("mla005g", "wrist.abduction", ThesisWristCrossing),
        ("mla005k", "wrist.abduction", ThesisWristCrossing),
        ("mla005r", "wrist.abduction", ThesisWristCrossing),
        ("mla008_wrist", "wrist.abduction", ThesisWristCrossing),
        ("mla010", "wrist.abduction", ThesisWristCrossing),
        ("mla011a", "wrist.abduction", ThesisWristCrossing),
        ("mla011b", "wrist.abduction", ThesisWristCrossing),
        ("mla011c", "wrist.abduction", ThesisWristCrossing),
        ("mla011d", "wrist.abduction", ThesisWristCrossing),
        ("mla012a", "wrist.abduction", ThesisWristCrossing),
        ("mla012k", "wrist.abduction", ThesisWristCrossing),
        ("mla012l", "wrist.abduction", ThesisWristCrossing),
        ("mla012u", "wrist.abduction", ThesisWristCrossing),
        ("mla013", "wrist.abduction", ThesisWristCrossing),
        ("apl", "wrist.flexion", NoWrap),
        ("mha003", "wrist.flexion", SheathArc),
        ("mha007a", "wrist.flexion", SheathArc),
        ("mha007c", "wrist.flexion", SheathArc),
        ("mla002", "wrist.flexion", SheathArc),
        ("mla004", "wrist.flexion", SheathArc),
        ("mla005c", "wrist.flexion", SheathArc),
        ("mla005g", "wrist.flexion", SheathArc),
        ("mla005k", "wrist.flexion", SheathArc),
        ("mla005n", "wrist.flexion", SheathArc),
        ("mla005p", "wrist.flexion", SheathArc),
        ("mla005r", "wrist.flexion", SheathArc),
        ("mla008_thumb", "wrist.flexion", SheathArc),
        ("mla008_wrist", "wrist.flexion", SheathArc),
        ("mla010", "wrist.flexion", ThesisWristCrossing),
        ("mla011a", "wrist.flexion", SheathArc),
        ("mla011b", "wrist.flexion", SheathArc),
        ("mla011c", "wrist.flexion", SheathArc),
        ("mla011d", "wrist.flexion", SheathArc),
        ("mla012a", "wrist.flexion", SheathArc),
        ("mla012k", "wrist.flexion", SheathArc),
        ("mla012l", "wrist.flexion", SheathArc),
        ("mla012u", "wrist.flexion", SheathArc),
        ("mla013", "wrist.flexion", SheathArc),
    ]
};

/// Of the 182 muscle-joint pairs both models have, every one that leaves a factor of 2 of
/// MyoHand's (or 2 mm) at any sampled angle is listed with its cause, and every listed one
/// still does, so that the list stays the measured truth.
#[test]
fn hand25_moment_arms_through_the_range_are_within_a_factor_of_2_of_myohands_but_the_listed_pairs()
{
    let model = hand25_model().unwrap();
    let rows = myohand_rows();
    let pairs = rows.iter().filter(|r| r.angle_deg == 0.0).count();
    assert_eq!(pairs, 182, "MyoHand's data has {pairs} pairs at rest");
    let mut outside: Vec<(String, String)> = rows
        .iter()
        .filter(|r| !agree(ours(&model, r), r.theirs))
        .map(|r| (r.muscle.clone(), r.joint.clone()))
        .collect();
    outside.sort();
    outside.dedup();
    let listed = |m: &str, j: &str| OUTSIDE_IN_THE_RANGE.iter().any(|e| e.0 == m && e.1 == j);
    let mut wrong: Vec<String> = outside
        .iter()
        .filter(|(m, j)| !listed(m, j))
        .map(|(m, j)| format!("{m} {j}: outside a factor of 2 of MyoHand's, not listed"))
        .collect();
    wrong.extend(
        OUTSIDE_IN_THE_RANGE
            .iter()
            .filter(|e| !outside.iter().any(|(m, j)| m == e.0 && j == e.1))
            .map(|e| {
                format!(
                    "{} {}: agrees everywhere now; take it off the list ({:?})",
                    e.0, e.1, e.2
                )
            }),
    );
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
