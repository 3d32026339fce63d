//! The anatomical bone meshes of MyoSuite's MyoHand, as the `myo-sim` package (PyPI, version
//! 0.2.3, Apache-2.0) ships them: binary STL files of a right hand in metres, each in its
//! MuJoCo body's frame, and the body tree (`models/arm/assets/myoarm_r_chain.xml`) that places
//! those frames. Its bodies carry positions only (no rotations), and each body's origin is the
//! centre of the joint it turns about, so joint centres come straight from the tree.
//!
//! Fetch it with `pip download --no-deps myo-sim==0.2.3 -d DIR` and unzip the wheel; the
//! `myo_sim` folder inside is what [`MyoHand::load`] reads.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use glam::Vec3;
use hand_model::Mesh;

use crate::skeleton::{BoneRole, Segment};

/// The body tree file, relative to the package folder.
const CHAIN: &str = "models/arm/assets/myoarm_r_chain.xml";
/// The tendon paths (site lists), relative to the package folder.
const TENDONS: &str = "models/arm/assets/myoarm_r_tendon.xml";
/// The actuators (peak forces), relative to the package folder.
const MUSCLES: &str = "models/arm/assets/myoarm_r_muscle.xml";
/// The mesh asset list, relative to the package folder.
const ASSETS: &str = "models/arm/assets/myoarm_r_assets.xml";
/// Mesh paths in the asset list are relative to this folder.
const MESH_ROOT: &str = "models";
/// Millimetres per metre.
const MM_PER_M: f32 = 1000.0;

/// The carpals, in the order of the thesis model's carpal slots: the proximal row from the
/// radial side, then the distal row from the radial side (the order the capsule generator lays
/// its two rows out in).
pub const CARPALS: [&str; 8] = [
    "scaphoid_r",
    "lunate_r",
    "triquetrum_r",
    "pisiform_r",
    "trapezium_r",
    "trapezoid_r",
    "capitate_r",
    "hamate_r",
];

/// The body about whose origin the wrist turns.
pub const WRIST_BODY: &str = "lunate_r";
/// The body about whose origin the elbow turns.
pub const ELBOW_BODY: &str = "ulna_r";

/// One body of the tree.
#[derive(Clone, Debug)]
struct Body {
    /// Its origin in the tree's world frame (mm).
    origin: Vec3,
    /// The STL file its mesh geom draws, if any.
    mesh: Option<PathBuf>,
}

/// A point or direction of the tree and the body it belongs to.
#[derive(Clone, Debug)]
pub struct OnBody {
    /// The body's name.
    pub body: String,
    /// A site: its position in the tree's world frame (mm); a joint: its unit axis.
    pub at: Vec3,
}

/// The MyoHand body tree and its meshes.
#[derive(Clone, Debug)]
pub struct MyoHand {
    bodies: HashMap<String, Body>,
    sites: HashMap<String, OnBody>,
    joints: HashMap<String, OnBody>,
    /// Each spatial tendon's sites, origin first, as the tendon file lists them (its
    /// wrapping surfaces left out).
    tendons: HashMap<String, Vec<String>>,
    /// Each muscle actuator's peak force (N).
    forces: HashMap<String, f32>,
}

impl MyoHand {
    /// Reads the body tree and mesh list of the unpacked `myo_sim` package at `dir`.
    pub fn load(dir: &Path) -> Result<Self> {
        let read = |rel: &str| {
            let path = dir.join(rel);
            std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))
        };
        let assets_text = read(ASSETS)?;
        let assets = roxmltree::Document::parse(&assets_text).context(ASSETS)?;
        let files: HashMap<&str, &str> = assets
            .descendants()
            .filter(|n| n.has_tag_name("mesh"))
            .filter_map(|n| Some((n.attribute("name")?, n.attribute("file")?)))
            .collect();
        let chain_text = read(CHAIN)?;
        let chain = roxmltree::Document::parse(&chain_text).context(CHAIN)?;
        let mut bodies = HashMap::new();
        let (mut sites, mut joints) = (HashMap::new(), HashMap::new());
        for node in chain.descendants().filter(|n| n.has_tag_name("body")) {
            let name = node
                .attribute("name")
                .ok_or(anyhow!("{CHAIN}: a body without name"))?;
            let mut origin = Vec3::ZERO;
            for b in node.ancestors().filter(|n| n.has_tag_name("body")) {
                if b.attribute("quat").or(b.attribute("euler")).is_some() {
                    return Err(anyhow!(
                        "{CHAIN}: body {name} is rotated; only offsets are read"
                    ));
                }
                origin += parse_vec(b.attribute("pos").unwrap_or("0 0 0"))
                    .with_context(|| format!("{CHAIN}: body {name}"))?;
            }
            let mesh = node
                .children()
                .filter(|g| g.has_tag_name("geom"))
                .find_map(|g| g.attribute("mesh"))
                .map(|m| {
                    files
                        .get(m)
                        .map(|f| dir.join(MESH_ROOT).join(f))
                        .ok_or(anyhow!("{ASSETS}: no file for mesh {m}"))
                })
                .transpose()?;
            for child in node.children().filter(|c| c.is_element()) {
                let Some(item) = child.attribute("name") else {
                    continue;
                };
                let on = |at: Vec3| OnBody {
                    body: name.to_owned(),
                    at,
                };
                let context = || format!("{CHAIN}: {item}");
                if child.has_tag_name("site") {
                    let pos = parse_vec(child.attribute("pos").unwrap_or("0 0 0"))
                        .with_context(context)?;
                    sites.insert(item.to_owned(), on((origin + pos) * MM_PER_M));
                } else if child.has_tag_name("joint") {
                    let axis = parse_vec(child.attribute("axis").unwrap_or("0 0 1"))
                        .with_context(context)?;
                    joints.insert(item.to_owned(), on(axis.normalize()));
                }
            }
            bodies.insert(
                name.to_owned(),
                Body {
                    origin: origin * MM_PER_M,
                    mesh,
                },
            );
        }
        Ok(Self {
            bodies,
            sites,
            joints,
            tendons: read_tendons(&read(TENDONS)?)?,
            forces: read_forces(&read(MUSCLES)?)?,
        })
    }

    /// The sites of tendon `name` (`APL_tendon`), origin first.
    pub fn tendon(&self, name: &str) -> Result<&[String]> {
        self.tendons
            .get(name)
            .map(Vec::as_slice)
            .ok_or(anyhow!("{TENDONS} has no tendon {name}"))
    }

    /// The peak force of muscle `name` (N): a `muscle` actuator's `force`, a `general`
    /// one's third gain parameter.
    pub fn force(&self, name: &str) -> Result<f32> {
        self.forces
            .get(name)
            .copied()
            .ok_or(anyhow!("{MUSCLES} has no muscle {name}"))
    }

    /// Site `name`: its body and position (mm, the tree's world frame).
    pub fn site(&self, name: &str) -> Result<&OnBody> {
        self.sites
            .get(name)
            .ok_or(anyhow!("{CHAIN} has no site {name}"))
    }

    /// Joint `name`: its body and unit axis (the tree's world frame).
    pub fn joint(&self, name: &str) -> Result<&OnBody> {
        self.joints
            .get(name)
            .ok_or(anyhow!("{CHAIN} has no joint {name}"))
    }

    fn body(&self, name: &str) -> Result<&Body> {
        self.bodies
            .get(name)
            .ok_or(anyhow!("{CHAIN} has no body {name}"))
    }

    /// The origin of body `name` (its joint centre), mm, in the tree's right-handed frame.
    pub fn origin(&self, name: &str) -> Result<Vec3> {
        Ok(self.body(name)?.origin)
    }

    /// The mesh of body `name` in the tree's frame (mm), its triangles as the file has them.
    pub fn mesh(&self, name: &str) -> Result<Mesh> {
        let body = self.body(name)?;
        let path = body
            .mesh
            .as_ref()
            .ok_or(anyhow!("body {name} has no mesh"))?;
        let mut file = std::fs::File::open(path).with_context(|| path.display().to_string())?;
        let stl = stl_io::read_stl(&mut file).with_context(|| path.display().to_string())?;
        let positions = stl
            .vertices
            .iter()
            .map(|v| Vec3::from_array(v.0) * MM_PER_M + body.origin)
            .collect();
        let indices = stl
            .faces
            .iter()
            .flat_map(|f| f.vertices.map(|i| i as u32))
            .collect();
        Ok(Mesh::from_triangles(positions, indices))
    }
}

/// The MyoHand body that holds the bone of `role`, or `None` where the data set has no such
/// bone (the thesis's sesamoid).
pub fn body_for(role: BoneRole) -> Option<String> {
    const MC: [&str; 5] = [
        "firstmc_r",
        "secondmc_r",
        "thirdmc_r",
        "fourthmc_r",
        "fifthmc_r",
    ];
    Some(match role {
        BoneRole::Phalanx { digit: 0, segment } => match segment {
            Segment::Proximal => "proximal_thumb_r".into(),
            Segment::Distal => "distal_thumb_r".into(),
            Segment::Intermediate => return None,
        },
        BoneRole::Phalanx { digit, segment } => match segment {
            Segment::Proximal => format!("{}proxph_r", digit + 1),
            Segment::Intermediate => format!("midph{}_r", digit + 1),
            Segment::Distal => format!("distph{}_r", digit + 1),
        },
        BoneRole::Metacarpal { digit } => MC.get(digit)?.to_string(),
        BoneRole::Carpal { slot } => CARPALS.get(slot)?.to_string(),
        BoneRole::Radius => "radius_r".into(),
        BoneRole::Ulna => "ulna_r".into(),
        BoneRole::Sesamoid => return None,
    })
}

/// The body jointed distally to `body` along a digit (`None` for a distal phalanx).
pub fn child_of(body: &str) -> Option<String> {
    let digit = |prefix: &str| body.strip_prefix(prefix)?.strip_suffix("_r");
    Some(match body {
        "proximal_thumb_r" => "distal_thumb_r".into(),
        "firstmc_r" => "proximal_thumb_r".into(),
        "secondmc_r" => "2proxph_r".into(),
        "thirdmc_r" => "3proxph_r".into(),
        "fourthmc_r" => "4proxph_r".into(),
        "fifthmc_r" => "5proxph_r".into(),
        _ => {
            if let Some(n) = body.strip_suffix("proxph_r") {
                format!("midph{n}_r")
            } else {
                format!("distph{}_r", digit("midph")?)
            }
        }
    })
}

/// Every spatial tendon's site names, in path order.
fn read_tendons(text: &str) -> Result<HashMap<String, Vec<String>>> {
    let doc = roxmltree::Document::parse(text).context(TENDONS)?;
    Ok(doc
        .descendants()
        .filter(|n| n.has_tag_name("spatial"))
        .filter_map(|n| {
            let path = n
                .children()
                .filter(|c| c.has_tag_name("site"))
                .filter_map(|c| c.attribute("site").map(str::to_owned))
                .collect();
            Some((n.attribute("name")?.to_owned(), path))
        })
        .collect())
}

/// Every muscle actuator's peak force (N).
fn read_forces(text: &str) -> Result<HashMap<String, f32>> {
    let doc = roxmltree::Document::parse(text).context(MUSCLES)?;
    let mut forces = HashMap::new();
    for n in doc.descendants() {
        let force = if n.has_tag_name("muscle") {
            n.attribute("force").map(str::to_owned)
        } else if n.has_tag_name("general") {
            n.attribute("gainprm")
                .and_then(|g| g.split_whitespace().nth(2).map(str::to_owned))
        } else {
            None
        };
        if let (Some(name), Some(force)) = (n.attribute("name"), force) {
            let value: f32 = force
                .trim()
                .parse()
                .with_context(|| format!("{MUSCLES}: force of {name}"))?;
            forces.insert(name.to_owned(), value);
        }
    }
    Ok(forces)
}

fn parse_vec(text: &str) -> Result<Vec3> {
    let v: Vec<f32> = text
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .with_context(|| format!("pos {text:?}"))?;
    match v[..] {
        [x, y, z] => Ok(Vec3::new(x, y, z)),
        _ => Err(anyhow!("pos {text:?} is not three numbers")),
    }
}
