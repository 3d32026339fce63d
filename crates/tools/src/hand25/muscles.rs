//! The 25-degree hand's 48 muscles: the thesis's 25, their forearm points split between
//! radius and ulna, and 23 new ones, from MyoHand's sites where it has the muscle and from
//! named landmarks of the registered bones where it does not.

use anyhow::{Result, anyhow};
use glam::Vec3;
use hand_model::BoneId;
use hand_model::spline::MIN_CONTROL_POINTS;

use super::Sources;
use super::landmarks::{BoneName, Landmark, SURFACE_OFFSET_MM};

/// Specific tension (N/cm^2) relating peak force and PCSA, as for the thesis's muscles.
pub const SPECIFIC_TENSION: f32 = 140.0;

/// How much of a new muscle's path its fibres take: the median, over MyoHand's 13 hand
/// intrinsic muscles (its radial and ulnar interossei, lumbricals and bands, and opponens),
/// of the optimal fibre length its muscle model implies (MuJoCo: the `lengthrange` over the
/// operating range 0.75-1.05) over the tendon's length at MyoHand's zero pose, each capped at
/// 1 (`tests/myohand/fibre_fractions.py` prints them: from 0.12, the fourth lumbrical, to 1).
pub const NEW_MUSCLE_FIBRE_FRACTION: f32 = 0.52;

/// The passive curve's shape for the new muscles. The thesis's curve,
/// `k_s (exp(k_c e) - 1)` over the path's strain `e` with `k_c = 20`, reaches the peak force
/// at 10 % strain, fitting its long forearm muscles, whose fibres are a fraction of a path
/// mostly tendon. Normalised passive curves reach peak force at roughly 1.5 optimal fibre
/// lengths (Zajac 1989), a path strain of 0.5 x [`NEW_MUSCLE_FIBRE_FRACTION`] = 26 % for the
/// new, short muscles; at the thesis's 10 % their passive tension alone (flexor pollicis
/// brevis: 16 N at 3.5 % strain, the thumb's MCP 20 degrees extended) held the thumb out of
/// `open`. The same curve stretched to 26 %: `k_c = 20 x 0.1 / 0.26`.
pub const NEW_MUSCLE_PASSIVE_K_C: f32 = 2.0 / (0.5 * NEW_MUSCLE_FIBRE_FRACTION);

/// Where the new muscles' paths and forces come from.
pub const MYOHAND_SOURCE: &str = "MyoHand (myo-sim 0.2.3, Apache-2.0)";
/// The anatomy text the landmark muscles follow.
pub const ANATOMY_SOURCE: &str =
    "Gray's Anatomy, 41st ed. (Standring 2016), ch. 50 (wrist and hand)";
/// The PCSA source of the landmark muscles.
pub const PCSA_SOURCE: &str =
    "Jacobson et al. 1992, J. Hand Surg. 17A: 804-809 (intrinsic muscle architecture)";

/// A muscle of the generated model.
#[derive(Clone, Debug)]
pub struct NewMuscle {
    /// Its id.
    pub id: String,
    /// What anatomy calls it (empty for the thesis's, whose ids are the appendix's).
    pub name: String,
    /// Control points, insertion first: the bone and rest position (mm).
    pub points: Vec<(BoneId, Vec3)>,
    /// Per control point, the share of the forearm's rotation it turns through where it
    /// turns through only part of it (empty where every point rides rigidly).
    pub shares: Vec<Option<f32>>,
    /// Per control point, whether a digital flexor pulley holds it (empty where none does).
    pub pulleys: Vec<bool>,
    /// Peak isometric force (N) and its source, for a muscle the simulator has no default for.
    pub peak_force: Option<(f32, String)>,
    /// PCSA (cm^2) and its source.
    pub pcsa: Option<(f32, String)>,
    /// The passive curve's shape `k_c` where it is not the thesis's (see
    /// [`NEW_MUSCLE_PASSIVE_K_C`]).
    pub passive_k_c: Option<f32>,
    /// Where the drawn belly ends (the fibres' share of the path) where it is set: a thesis
    /// muscle keeps the thesis model's, which the renderer places by where the path leaves
    /// the forearm, and the sheaths take points onto the carpus.
    pub junction: Option<f32>,
    /// Where the path came from, and for a thesis muscle how its forearm points were split.
    pub note: String,
}

/// The MyoHand muscles taken over: our id, its name, MyoHand's actuator.
const FROM_MYOHAND: [(&str, &str, &str); 13] = [
    ("apl", "abductor pollicis longus", "APL"),
    ("di1", "first dorsal interosseous (index, radial)", "RI2"),
    ("di2", "second dorsal interosseous (middle, radial)", "RI3"),
    ("di3", "third dorsal interosseous (middle, ulnar)", "UI_UB3"),
    ("pi1", "first palmar interosseous (index, ulnar)", "UI_UB2"),
    ("pi2", "second palmar interosseous (ring, radial)", "RI4"),
    ("pi3", "third palmar interosseous (little, radial)", "RI5"),
    ("lu1", "first lumbrical (index)", "LU_RB2"),
    ("lu2", "second lumbrical (middle)", "LU_RB3"),
    ("lu3", "third lumbrical (ring)", "LU_RB4"),
    ("lu4", "fourth lumbrical (little)", "LU_RB5"),
    ("pt", "pronator teres", "PT"),
    ("pq", "pronator quadratus", "PQ"),
];

/// A landmark on a thesis bone.
const fn on(name: &'static str, bone: &'static str, along: [f32; 2], toward: [f32; 3]) -> Landmark {
    Landmark {
        name,
        bone: BoneName::Thesis(bone),
        along,
        toward,
        out_mm: SURFACE_OFFSET_MM,
    }
}

/// A landmark on a carpal, by the MyoHand carpal registered onto it.
const fn carpal(name: &'static str, body: &'static str, toward: [f32; 3]) -> Landmark {
    Landmark {
        name,
        bone: BoneName::Carpal(body),
        along: [0.0, 1.0],
        toward,
        out_mm: SURFACE_OFFSET_MM,
    }
}

/// A point on the flexor retinaculum, which roofs the carpal tunnel: [`RETINACULUM_DEPTH_MM`]
/// palmar of the carpal MyoHand's body `body` was registered onto.
const fn retinaculum(name: &'static str, body: &'static str) -> Landmark {
    Landmark {
        name,
        bone: BoneName::Carpal(body),
        along: [0.0, 1.0],
        toward: [0.0, -1.0, 0.0],
        out_mm: RETINACULUM_DEPTH_MM,
    }
}

/// How far palmar of the carpal bones the flexor retinaculum lies (mm): roughly the carpal
/// tunnel's depth, which holds the nine flexor tendons and the median nerve. An estimate for
/// this model, not a measured value: no source for it was at hand.
const RETINACULUM_DEPTH_MM: f32 = 8.0;

/// How far in front of the ulna's coronoid process, and proximal of it, the biceps's last
/// control point stands (mm): its tendon crosses the elbow about that far in front of the
/// joint (its elbow-flexion moment arm near full extension, roughly 15-25 mm). The model has
/// no humerus; the point stands in for the muscle's line of pull up the arm, and since the
/// forearm is fixed, only the tendon's winding about the radius counts. An estimate for this
/// model.
const BICEPS_STAND_OFF_MM: f32 = 20.0;

/// Where a landmark muscle's strength comes from.
#[derive(Clone, Copy, Debug)]
enum Strength {
    /// Jacobson et al.'s PCSA (cm^2); the peak force is that times [`SPECIFIC_TENSION`].
    Pcsa(f32),
    /// The peak force of these MyoHand actuators together (a muscle's heads); the PCSA is
    /// that over [`SPECIFIC_TENSION`].
    MyoHand(&'static [&'static str]),
}

/// A muscle placed on landmarks: id, name, strength, landmarks from insertion to origin
/// (Gray's Anatomy's attachments).
type LandmarkMuscle = (&'static str, &'static str, Strength, &'static [Landmark]);

/// The muscles placed on landmarks: those MyoHand lacks, and three whose MyoHand path needs
/// its wrapping surface to act as anatomy says (carried without it, opponens pollicis adducts
/// the CMC by 0.6 mm/rad, the supinator pronates by 4.3 and the fourth dorsal interosseous
/// abducts the ring finger by 0.6, where MyoHand's abducts it by 4.5). Their PCSA is
/// Jacobson et al.'s but the supinator's and the fourth dorsal interosseous's, whose
/// strengths are MyoHand's (that study of the hand's muscles lacks the supinator; the
/// interosseous keeps the strength its MyoHand path had). The supinator wraps the radius's
/// neck through five points from its anterior shaft to its posterior neck: with three (the
/// anterolateral shaft and the lateral and posterolateral neck), its
/// supinating arm fell from 6.6 mm at 40 degrees of supination to -1.8 (pronating) at 40 of
/// pronation; with five it is 10.1 to 3.2.
///
/// The biceps brachii, which MyoHand's hand model lacks (its arm model's biceps arises on the
/// scapula), is here for its supination: without it the supinator alone had to hold the
/// forearm against the thesis's forearm muscles, which all pronate a little about the new
/// axis, and saturated in a fist. Its tendon winds from the radial tuberosity round the
/// radius's ulnar side to a point standing for its line of pull in front of the elbow
/// ([`BICEPS_STAND_OFF_MM`]); its supinating arm is 5.6 mm at rest, 1.6 at 60 degrees of
/// supination and 2.2 at 80 of pronation (a tendon wrapped on a cylinder would keep about
/// the tuberosity's distance from the axis through pronation: the control points only
/// approximate the wrap). Its strength is MyoHand's arm model's two heads together.
const FROM_LANDMARKS: [LandmarkMuscle; 10] = [
    (
        "op",
        "opponens pollicis",
        Strength::Pcsa(1.02),
        &[
            on(
                "radial border of the thumb metacarpal, distal",
                "lsul013",
                [0.65, 0.9],
                [0.0, -0.5, 1.0],
            ),
            on(
                "radial-palmar thumb metacarpal shaft",
                "lsul013",
                [0.4, 0.6],
                [0.0, -0.7, 1.0],
            ),
            carpal("tubercle of the trapezium", "trapezium_r", [0.0, -1.0, 0.3]),
            retinaculum("flexor retinaculum over the capitate", "capitate_r"),
        ],
    ),
    (
        "sup",
        "supinator",
        Strength::MyoHand(&["SUP"]),
        &[
            on(
                "anterior surface of the radius shaft, proximal third",
                "lsul003",
                [0.72, 0.80],
                [0.0, -1.0, 0.2],
            ),
            on(
                "anterolateral radius shaft, proximal third",
                "lsul003",
                [0.76, 0.84],
                [0.0, -1.0, 1.0],
            ),
            on(
                "lateral surface of the radius neck",
                "lsul003",
                [0.84, 0.92],
                [0.0, 0.0, 1.0],
            ),
            on(
                "posterolateral surface of the radius neck",
                "lsul003",
                [0.86, 0.94],
                [0.0, 1.0, 1.0],
            ),
            on(
                "posterior surface of the radius neck",
                "lsul003",
                [0.86, 0.94],
                [0.0, 1.0, 0.0],
            ),
            on(
                "supinator crest of the ulna",
                "lsul004",
                [0.82, 0.92],
                [0.0, 1.0, 0.3],
            ),
        ],
    ),
    (
        "bic",
        "biceps brachii (its tendon to the radius)",
        Strength::MyoHand(&["BIClong", "BICshort"]),
        &[
            on(
                "radial tuberosity, its dorsal-ulnar face",
                "lsul003",
                [0.80, 0.86],
                [0.0, 1.0, -0.5],
            ),
            on(
                "dorsal-ulnar surface of the radius below the neck",
                "lsul003",
                [0.81, 0.87],
                [0.0, 0.5, -1.0],
            ),
            on(
                "ulnar surface of the radius below the neck",
                "lsul003",
                [0.82, 0.88],
                [0.0, 0.0, -1.0],
            ),
            Landmark {
                name: "the line of pull in front of the elbow",
                bone: BoneName::Thesis("lsul004"),
                along: [0.90, 1.0],
                toward: [-1.0, -1.0, 0.0],
                out_mm: BICEPS_STAND_OFF_MM,
            },
        ],
    ),
    (
        "apb",
        "abductor pollicis brevis",
        Strength::Pcsa(0.68),
        &[
            on(
                "radial side of the base of the thumb's proximal phalanx",
                "lsul018",
                [0.0, 0.25],
                [0.0, -0.3, 1.0],
            ),
            on(
                "radial-palmar side of the thumb metacarpal's head",
                "lsul013",
                [0.75, 1.0],
                [0.0, -0.7, 1.0],
            ),
            on(
                "palmar-radial thumb metacarpal shaft",
                "lsul013",
                [0.35, 0.6],
                [0.0, -1.0, 0.7],
            ),
            carpal("tubercle of the scaphoid", "scaphoid_r", [0.3, -1.0, 0.5]),
        ],
    ),
    (
        "fpb",
        "flexor pollicis brevis",
        Strength::Pcsa(0.74),
        &[
            on(
                "palmar-radial base of the thumb's proximal phalanx (radial sesamoid)",
                "lsul018",
                [0.0, 0.25],
                [0.0, -1.0, 0.5],
            ),
            on(
                "palmar side of the thumb metacarpal's head",
                "lsul013",
                [0.75, 1.0],
                [0.0, -1.0, 0.2],
            ),
            on(
                "palmar thumb metacarpal shaft",
                "lsul013",
                [0.35, 0.6],
                [0.0, -1.0, 0.0],
            ),
            carpal("tubercle of the trapezium", "trapezium_r", [0.0, -1.0, 0.3]),
        ],
    ),
    (
        "adp",
        "adductor pollicis",
        Strength::Pcsa(1.94),
        &[
            on(
                "ulnar side of the base of the thumb's proximal phalanx (ulnar sesamoid)",
                "lsul018",
                [0.0, 0.25],
                [0.0, -0.3, -1.0],
            ),
            on(
                "ulnar-palmar side of the thumb metacarpal's head",
                "lsul013",
                [0.75, 1.0],
                [0.0, -0.5, -1.0],
            ),
            on(
                "palmar index metacarpal shaft, distal half",
                "lsul014",
                [0.5, 0.8],
                [0.0, -1.0, 0.0],
            ),
            on(
                "palmar ridge of the middle metacarpal (transverse head)",
                "lsul015",
                [0.3, 0.7],
                [0.0, -1.0, 0.0],
            ),
        ],
    ),
    (
        "di4",
        "fourth dorsal interosseous (ring, ulnar)",
        Strength::MyoHand(&["UI_UB4"]),
        &[
            on(
                "ulnar side of the base of the ring finger's proximal phalanx",
                "lsul021",
                [0.0, 0.25],
                [0.0, 0.0, -1.0],
            ),
            on(
                "ulnar side of the ring metacarpal's head",
                "lsul016",
                [0.75, 1.0],
                [0.0, -0.3, -1.0],
            ),
            on(
                "ulnar side of the ring metacarpal shaft",
                "lsul016",
                [0.3, 0.6],
                [0.0, 0.0, -1.0],
            ),
            on(
                "radial side of the little metacarpal shaft",
                "lsul017",
                [0.2, 0.5],
                [0.0, 0.0, 1.0],
            ),
        ],
    ),
    (
        "adm",
        "abductor digiti minimi",
        Strength::Pcsa(0.89),
        &[
            on(
                "ulnar side of the base of the little finger's proximal phalanx",
                "lsul022",
                [0.0, 0.25],
                [0.0, 0.0, -1.0],
            ),
            on(
                "ulnar side of the little metacarpal's head",
                "lsul017",
                [0.75, 1.0],
                [0.0, -0.3, -1.0],
            ),
            on(
                "ulnar-palmar little metacarpal shaft",
                "lsul017",
                [0.3, 0.6],
                [0.0, -0.6, -1.0],
            ),
            carpal(
                "distal surface of the pisiform",
                "pisiform_r",
                [1.0, -0.5, -0.3],
            ),
        ],
    ),
    (
        "fdm",
        "flexor digiti minimi brevis",
        Strength::Pcsa(0.33),
        &[
            on(
                "ulnar-palmar base of the little finger's proximal phalanx",
                "lsul022",
                [0.0, 0.25],
                [0.0, -1.0, -0.6],
            ),
            on(
                "palmar side of the little metacarpal's head",
                "lsul017",
                [0.75, 1.0],
                [0.0, -1.0, -0.3],
            ),
            on(
                "palmar little metacarpal shaft",
                "lsul017",
                [0.3, 0.6],
                [0.0, -1.0, -0.3],
            ),
            carpal("hook of the hamate", "hamate_r", [0.3, -1.0, 0.0]),
        ],
    ),
    (
        "odm",
        "opponens digiti minimi",
        Strength::Pcsa(0.77),
        &[
            on(
                "ulnar-palmar border of the little metacarpal, distal",
                "lsul017",
                [0.65, 0.9],
                [0.0, -0.7, -1.0],
            ),
            on(
                "ulnar-palmar border of the little metacarpal, middle",
                "lsul017",
                [0.4, 0.6],
                [0.0, -0.7, -1.0],
            ),
            on(
                "palmar base of the little metacarpal",
                "lsul017",
                [0.05, 0.25],
                [0.0, -1.0, -0.5],
            ),
            carpal("hook of the hamate", "hamate_r", [0.3, -1.0, 0.0]),
        ],
    ),
];

/// Every muscle: the thesis's first, then the new ones.
pub fn muscles(s: &Sources) -> Result<Vec<NewMuscle>> {
    let mut out = thesis_muscles(s)?;
    for (id, name, actuator) in FROM_MYOHAND {
        out.push(from_myohand(s, id, name, actuator)?);
    }
    for (id, name, strength, landmarks) in &FROM_LANDMARKS {
        let points = landmarks
            .iter()
            .map(|l| l.locate(s))
            .collect::<Result<Vec<_>>>()?;
        let names: Vec<&str> = landmarks.iter().map(|l| l.name).collect();
        out.push(NewMuscle {
            id: (*id).into(),
            name: (*name).into(),
            points,
            shares: Vec::new(),
            pulleys: Vec::new(),
            peak_force: Some(peak_force(s, *strength)?),
            pcsa: Some(pcsa(s, *strength)?),
            passive_k_c: Some(NEW_MUSCLE_PASSIVE_K_C),
            junction: None,
            note: format!(
                "path on landmarks of the registered bones ({ANATOMY_SOURCE}): {}",
                names.join("; ")
            ),
        });
    }
    Ok(out)
}

/// A landmark muscle's peak force (N) and its source.
fn peak_force(s: &Sources, strength: Strength) -> Result<(f32, String)> {
    Ok(match strength {
        Strength::Pcsa(area) => (
            area * SPECIFIC_TENSION,
            format!("PCSA x {SPECIFIC_TENSION} N/cm^2"),
        ),
        Strength::MyoHand(heads) => heads_force(s, heads)?,
    })
}

/// A landmark muscle's PCSA (cm^2) and its source.
fn pcsa(s: &Sources, strength: Strength) -> Result<(f32, String)> {
    Ok(match strength {
        Strength::Pcsa(area) => (area, PCSA_SOURCE.into()),
        Strength::MyoHand(heads) => myohand_pcsa(heads_force(s, heads)?.0),
    })
}

/// The summed peak force (N) of the MyoHand actuators `heads`, and its source.
fn heads_force(s: &Sources, heads: &[&str]) -> Result<(f32, String)> {
    if let [actuator] = heads {
        return myohand_force(s, actuator);
    }
    let forces = heads
        .iter()
        .map(|a| s.myo.force(a))
        .collect::<Result<Vec<_>>>()?;
    Ok((
        forces.iter().sum(),
        format!("{MYOHAND_SOURCE}, actuators {}", heads.join(" + ")),
    ))
}

/// MyoHand actuator `actuator`'s peak force (N) and its source.
fn myohand_force(s: &Sources, actuator: &str) -> Result<(f32, String)> {
    Ok((
        s.myo.force(actuator)?,
        format!("{MYOHAND_SOURCE}, actuator {actuator}"),
    ))
}

/// The PCSA (cm^2) of a muscle of peak force `force` (N), and how it was obtained.
fn myohand_pcsa(force: f32) -> (f32, String) {
    (
        force / SPECIFIC_TENSION,
        format!("peak force / {SPECIFIC_TENSION} N/cm^2"),
    )
}

/// The thesis's muscles, their points on the forearm (the thesis parents them all to the
/// radius, lsul003) turning with the radius by how far along the forearm they lie: a point
/// level with the radial head or proximal of it (an origin on the humerus's epicondyles,
/// which the model lacks, or on the proximal ulna) stays with the ulna; one level with the
/// radius's distal end or beyond turns wholly with the radius, which carries the tendons to
/// the wrist in their retinacula and the carpal tunnel; one between turns through its
/// fraction of the way (a [`hand_model::Share`]), as a muscle belly winds about the ulna when
/// the radius pronates.
///
/// Riding rigidly on one bone or the other (the nearer surface) instead, every segment between
/// an ulna point and a radius point lengthened with the rotation: the extensor digitorum had
/// a 25-37 mm pronation arm at 60 degrees, where MyoHand's (one long segment from the
/// epicondyle to the distal radius) is 1-3 mm.
fn thesis_muscles(s: &Sources) -> Result<Vec<NewMuscle>> {
    let (radius, ulna) = (s.bone("lsul003")?, s.bone("lsul004")?);
    let distal = s.forearm_distal()?;
    let along = s.meshes[radius.index()]
        .positions
        .iter()
        .map(|v| v.dot(distal));
    let (head, end) = along.fold((f32::MAX, f32::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
    let junctions = hand_draw::HandGeometry::new(&s.thesis, s.meshes.clone()).junctions();
    s.thesis
        .muscles
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let (mut on_ulna, mut turning, mut on_radius) = (0, 0, 0);
            let (points, shares) = m
                .points
                .iter()
                .map(|p| {
                    if p.bone != radius {
                        return ((p.bone, p.rest), None);
                    }
                    let share = ((p.rest.dot(distal) - head) / (end - head)).clamp(0.0, 1.0);
                    if share < SHARE_STEP {
                        on_ulna += 1;
                        ((ulna, p.rest), None)
                    } else if share > 1.0 - SHARE_STEP {
                        on_radius += 1;
                        ((radius, p.rest), None)
                    } else {
                        turning += 1;
                        ((radius, p.rest), Some((share / SHARE_STEP).round() * SHARE_STEP))
                    }
                })
                .unzip();
            let pcsa = crate::pcsa::pcsa(&m.id).map(|(a, src)| (a, src.to_string()));
            Ok(NewMuscle {
                id: m.id.clone(),
                name: String::new(),
                points,
                shares,
                pulleys: Vec::new(),
                peak_force: None,
                pcsa,
                passive_k_c: None,
                junction: Some(junctions[i]),
                note: format!(
                    "the thesis's path; forearm points: {on_ulna} on the ulna (proximal of the radial head), {turning} turning with the radius by their share of the way to its distal end, {on_radius} on the radius"
                ),
            })
        })
        .collect()
}

/// The interossei and the lumbricals (by their ids' prefixes), whose bellies end at their
/// finger's MCP joint: their tendons pass it, the interossei's dorsal and the lumbricals'
/// palmar of the deep transverse metacarpal ligament that joins the metacarpal heads
/// (Gray's Anatomy, 41st ed., ch. 50). Drawn with the renderer's default junction (half the
/// path), the third dorsal interosseous's 4.7 mm belly ran 16 mm along the middle finger's
/// proximal phalanx, and the skin grown round it webbed the cleft to the ring finger, which
/// folded (11 triangles) when one finger flexed and the other did not (`asl8`, `tripod`).
const ENDS_AT_THE_MCP: [&str; 3] = ["di", "pi", "lu"];

/// Sets the junction of each muscle of [`ENDS_AT_THE_MCP`] at its finger's MCP: the share of
/// its control polygon, from the origin, to the polygon's point nearest that joint's pivot
/// (the finger is the one its insertion's bone belongs to).
pub fn end_bellies_at_the_mcp(s: &Sources, muscles: &mut [NewMuscle]) -> Result<()> {
    for m in muscles
        .iter_mut()
        .filter(|m| ENDS_AT_THE_MCP.iter().any(|p| m.id.starts_with(p)))
    {
        let (insertion, _) = m.points[0];
        let part = s.thesis.bones[insertion].part.to_lowercase();
        let digit = ["index", "middle", "ring", "little"]
            .into_iter()
            .find(|d| part.starts_with(d))
            .ok_or(anyhow!("{} inserts on no finger ({part})", m.id))?;
        let (_, mcp) = s
            .thesis
            .joint(&format!("{digit}.mcp"))
            .ok_or(anyhow!("the thesis model has no {digit}.mcp"))?;
        // Walk the polygon from the origin (the last point), keeping the nearest approach.
        let origin_first: Vec<Vec3> = m.points.iter().rev().map(|(_, p)| *p).collect();
        let (mut along, mut best) = (0.0f32, (f32::MAX, 0.0f32));
        for w in origin_first.windows(2) {
            let (a, b) = (w[0], w[1]);
            let length = a.distance(b);
            let t = ((mcp.position - a).dot(b - a) / (length * length).max(1e-6)).clamp(0.0, 1.0);
            let d = (a + (b - a) * t).distance(mcp.position);
            if d < best.0 {
                best = (d, along + t * length);
            }
            along += length;
        }
        m.junction = Some(best.1 / along);
    }
    Ok(())
}

/// The resolution of a forearm point's share of the radius's turn (it is written with three
/// decimals).
const SHARE_STEP: f32 = 1e-3;

/// A muscle from MyoHand's tendon sites, each carried onto the thesis bone that its MyoHand
/// body was registered onto, insertion first. Wrapping surfaces are left out (tried as a
/// point on each surface towards its side site, they turned the first dorsal interosseous
/// into an adductor).
fn from_myohand(s: &Sources, id: &str, name: &str, actuator: &str) -> Result<NewMuscle> {
    let sites = s.myo.tendon(&format!("{actuator}_tendon"))?;
    let mut points = sites
        .iter()
        .rev()
        .map(|site| {
            let on = s.myo.site(site)?;
            let bone = s.bone_of_myo_body(&on.body)?;
            Ok((bone, s.carry_point(bone, on.at)?))
        })
        .collect::<Result<Vec<_>>>()?;
    let sites = sites.len();
    if points.len() < 2 {
        return Err(anyhow!("MyoHand's {actuator} has fewer than two sites"));
    }
    pad(&mut points);
    let force = myohand_force(s, actuator)?;
    Ok(NewMuscle {
        id: id.into(),
        name: name.into(),
        points,
        shares: Vec::new(),
        pulleys: Vec::new(),
        pcsa: Some(myohand_pcsa(force.0)),
        peak_force: Some(force),
        passive_k_c: Some(NEW_MUSCLE_PASSIVE_K_C),
        junction: None,
        note: format!(
            "{MYOHAND_SOURCE} tendon {actuator}_tendon: {sites} sites carried by the per-bone registration{}",
            if sites < MIN_CONTROL_POINTS {
                ", with points added on its longest segments"
            } else {
                ""
            }
        ),
    })
}

/// Adds points on the longest segment until the path has [`MIN_CONTROL_POINTS`]: two at its
/// thirds where two are missing (the first on its insertion-side end's bone, the second on the
/// other's), else one at its middle on the insertion side's bone.
fn pad(points: &mut Vec<(BoneId, Vec3)>) {
    while points.len() < MIN_CONTROL_POINTS {
        let len = |i: usize| points[i].1.distance(points[i + 1].1);
        let k = (0..points.len() - 1)
            .max_by(|&a, &b| len(a).total_cmp(&len(b)))
            .unwrap_or(0);
        let (a, b) = (points[k], points[k + 1]);
        if points.len() + 2 <= MIN_CONTROL_POINTS {
            points.insert(k + 1, (a.0, a.1.lerp(b.1, 1.0 / 3.0)));
            points.insert(k + 2, (b.0, a.1.lerp(b.1, 2.0 / 3.0)));
        } else {
            points.insert(k + 1, (a.0, a.1.lerp(b.1, 0.5)));
        }
    }
}

/// The muscle groups: the thesis's, with the new muscles added where they belong, and the
/// new groups.
pub fn groups(thesis: &hand_model::Model) -> Vec<(String, Vec<String>)> {
    let additions: [(&str, &[&str]); 30] = [
        ("thumb.flexors", &["fpb"]),
        ("thumb.extensors", &["apl"]),
        ("thumb.abductors", &["apl", "apb"]),
        ("thumb.adductors", &["adp"]),
        ("thumb.opposers", &["apb", "fpb", "op"]),
        ("thenar", &["apb", "fpb", "op", "adp"]),
        ("wrist.abductors", &["apl"]),
        ("index.flexors", &["lu1"]),
        ("middle.flexors", &["lu2"]),
        ("ring.flexors", &["lu3"]),
        ("little.flexors", &["lu4", "fdm"]),
        ("index.abductors", &["di1"]),
        ("index.adductors", &["pi1"]),
        ("middle.abductors", &["di2"]),
        ("middle.adductors", &["di3"]),
        ("ring.abductors", &["di4"]),
        ("ring.adductors", &["pi2"]),
        ("little.abductors", &["adm"]),
        ("little.adductors", &["pi3"]),
        ("little.opposers", &["odm"]),
        ("hypothenar", &["adm", "fdm", "odm"]),
        (
            "interossei",
            &["di1", "di2", "di3", "di4", "pi1", "pi2", "pi3"],
        ),
        ("dorsal.interossei", &["di1", "di2", "di3", "di4"]),
        ("palmar.interossei", &["pi1", "pi2", "pi3"]),
        ("lumbricals", &["lu1", "lu2", "lu3", "lu4"]),
        (
            "intrinsics",
            &[
                "apb", "fpb", "op", "adp", "di1", "di2", "di3", "di4", "pi1", "pi2", "pi3", "lu1",
                "lu2", "lu3", "lu4", "adm", "fdm", "odm",
            ],
        ),
        ("forearm.pronators", &["pt", "pq"]),
        ("forearm.supinators", &["sup", "bic"]),
        ("thumb.cmc", &["apl", "op", "apb", "fpb", "adp"]),
        ("palm.cuppers", &["odm"]),
    ];
    let mut groups: Vec<(String, Vec<String>)> = thesis
        .groups
        .iter()
        .map(|g| {
            let members = g
                .muscles
                .iter()
                .map(|&m| thesis.muscles[m].id.clone())
                .collect();
            (g.name.clone(), members)
        })
        .collect();
    for (name, members) in additions {
        let members = members.iter().map(|m| m.to_string());
        match groups.iter_mut().find(|(g, _)| g == name) {
            Some((_, existing)) => existing.extend(members),
            None => groups.push((name.to_string(), members.collect())),
        }
    }
    groups
}
