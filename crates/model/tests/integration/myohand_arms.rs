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
    /// The thesis's palmar tendons cross the wrist 9-16 mm ulnar of MyoHand's, and FCU is a
    /// weak flexor, with nothing holding them (no flexor retinaculum: issue 23).
    NoCarpalTunnel,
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

/// Every pair outside a factor of 2 (or 2 mm) of MyoHand's at rest, and why.
const OUTSIDE_AT_REST: [(&str, &str, Cause); 57] = {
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
        ("mla012a", "forearm.pronation", ThesisForearmPath),
        ("mla012l", "forearm.pronation", ThesisForearmPath),
        ("mla012u", "forearm.pronation", ThesisForearmPath),
        ("mla011d", "forearm.pronation", ThesisForearmPath),
        ("mla005r", "index.dip", ExtensorSlip),
        ("mla005g", "middle.dip", ExtensorSlip),
        ("mla005p", "ring.dip", ExtensorSlip),
        ("mha007a", "little.dip", ExtensorSlip),
        ("mha007c", "little.pip", ExtensorSlip),
        ("mla011a", "middle.dip", NoTendonSheath),
        ("mla011d", "index.mcp_abduction", NoTendonSheath),
        ("mla012l", "index.mcp_abduction", NoTendonSheath),
        ("mha007a", "little.mcp_abduction", NoTendonSheath),
        ("mha007c", "little.mcp_abduction", NoTendonSheath),
        ("mla011b", "little.mcp_abduction", NoTendonSheath),
        ("mla012u", "little.mcp_abduction", NoTendonSheath),
        ("mla011c", "ring.mcp_abduction", NoTendonSheath),
        ("mla012k", "ring.mcp_abduction", NoTendonSheath),
        ("di1", "index.mcp", NoWrap),
        ("lu1", "index.pip", NoWrap),
        ("pi3", "little.mcp_abduction", NoWrap),
        ("di2", "middle.mcp", NoWrap),
        ("di3", "middle.mcp", NoWrap),
        ("lu2", "middle.mcp", NoWrap),
        ("di4", "ring.pip", NoExtensorHood),
        ("op", "thumb.cmc_abduction", AnatomySaysOtherwise),
        ("mha003", "thumb.cmc_abduction", ThumbCmc),
        ("mla013", "thumb.cmc_abduction", ThumbCmc),
        ("apl", "thumb.cmc_flexion", ThumbCmc),
        ("mla007", "thumb.cmc_flexion", ThumbCmc),
        ("mla013", "thumb.cmc_flexion", ThumbCmc),
        ("mla008_thumb", "thumb.cmc_abduction", ThumbCmc),
        ("op", "thumb.cmc_flexion", ThumbCmc),
        ("mla008_wrist", "wrist.abduction", NoCarpalTunnel),
        ("mla010", "wrist.abduction", NoCarpalTunnel),
        ("mla011a", "wrist.abduction", NoCarpalTunnel),
        ("mla011b", "wrist.abduction", NoCarpalTunnel),
        ("mla011c", "wrist.abduction", NoCarpalTunnel),
        ("mla011d", "wrist.abduction", NoCarpalTunnel),
        ("mla012a", "wrist.abduction", NoCarpalTunnel),
        ("mla012k", "wrist.abduction", NoCarpalTunnel),
        ("mla012l", "wrist.abduction", NoCarpalTunnel),
        ("mla012u", "wrist.abduction", NoCarpalTunnel),
        ("mla013", "wrist.abduction", NoCarpalTunnel),
        ("mla010", "wrist.flexion", NoCarpalTunnel),
    ]
};

#[test]
fn hand25_moment_arms_at_rest_are_within_a_factor_of_2_of_myohands_but_the_listed_pairs() {
    let model = hand25_model().unwrap();
    let rows = myohand_rows();
    let listed = |m: &str, j: &str| OUTSIDE_AT_REST.iter().find(|e| e.0 == m && e.1 == j);
    let mut wrong = Vec::new();
    let mut pairs = 0;
    for row in rows.iter().filter(|r| r.angle_deg == 0.0) {
        pairs += 1;
        let o = ours(&model, row);
        match (agree(o, row.theirs), listed(&row.muscle, &row.joint)) {
            (false, None) => wrong.push(format!(
                "{} {}: {o:.1} vs MyoHand's {:.1}, not listed",
                row.muscle, row.joint, row.theirs
            )),
            (true, Some(e)) => wrong.push(format!(
                "{} {}: {o:.1} vs {:.1} agrees now; take it off the list ({:?})",
                row.muscle, row.joint, row.theirs, e.2
            )),
            _ => {}
        }
    }
    assert_eq!(pairs, 182, "MyoHand's data has {pairs} pairs at rest");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Through the sweeps (rest, the middle and 90 % of each side of each joint's range), the
/// share of samples within a factor of 2 of MyoHand's: a floor under today's 60.2 % (55.4 %
/// before the sheaths held the tendons), so that a change that loses agreement shows.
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
        share >= 0.595,
        "{agreeing} of {} samples agree ({:.1} %)",
        rows.len(),
        100.0 * share
    );
}
