//! Derives the articulated model from the appendix data: bodies, joint pivots and axes, the
//! wrist centre, ranges of motion and muscle groups.

use glam::{Quat, Vec3};
use hand_model::SplinePath;
use hand_model::thesis_tables::{Column, WRIST_TABLE};

use crate::appendix::{Appendix, MuscleRows};

/// The fingers in radial-to-ulnar order, with their bones (proximal, intermediate, distal).
pub const FINGERS: [(&str, [&str; 3]); 4] = [
    ("index", ["lsul019", "lsul023", "lsul028"]),
    ("middle", ["lsul020", "lsul024", "lsul029"]),
    ("ring", ["lsul021", "lsul025", "lsul030"]),
    ("little", ["lsul022", "lsul026", "lsul031"]),
];

/// The thumb's bones (proximal, distal phalanx).
pub const THUMB: [&str; 2] = ["lsul018", "lsul027"];

/// Finger and thumb muscles by group, as Sections 5.1-5.5 describe them ("run along the top"
/// are extensors, "along the bottom" flexors).
pub const DIGIT_GROUPS: [(&str, &[&str]); 10] = [
    ("thumb.flexors", &["mla013"]),
    ("thumb.extensors", &["mla007", "mla008_thumb"]),
    ("index.flexors", &["mla011d", "mla012l"]),
    ("index.extensors", &["mla005k", "mla005r"]),
    ("middle.flexors", &["mla011a", "mla012a"]),
    ("middle.extensors", &["mla005c", "mla005g"]),
    ("ring.flexors", &["mla011c", "mla012k"]),
    ("ring.extensors", &["mla005n", "mla005p"]),
    ("little.flexors", &["mla011b", "mla012u"]),
    ("little.extensors", &["mha007c", "mha007a"]),
];

/// The six wrist muscles of Table C.6.
pub const WRIST_MUSCLES: [&str; 6] = [
    "mla002",
    "mha003",
    "mla003",
    "mla004",
    "mla008_wrist",
    "mla010",
];

/// Active ranges of motion in degrees (flexion positive), measured from the model's rest pose.
///
/// Source: American Academy of Orthopaedic Surgeons, "Joint Motion: Method of Measuring and
/// Recording" (1965), the usual clinical norms: finger MCP 90 flexion / up to 45
/// hyperextension, PIP 100 / 0, DIP 90 / 10; thumb MCP 50 / 10, IP 80 / 20; wrist flexion 80,
/// extension 70, radial deviation 20, ulnar deviation 30. The thesis's rest pose is a
/// relaxed, slightly flexed hand (about 20 degrees at the PIPs, 15 at the DIPs and the thumb
/// MCP), so the extension limits add that rest flexion back: PIP 20, DIP 25, thumb MCP 25
/// from rest. The thesis's own "fully extended" poses (Tables 5.1-5.5) need about -25 to -45
/// at the MCP, -10 to -20 at the PIP and -20 at the DIP from rest; the flexion limits,
/// applied from the flexed rest pose, are a few degrees generous.
pub const RANGES: [(&str, [f32; 2]); 5] = [
    ("mcp", [-45.0, 90.0]),
    ("pip", [-20.0, 100.0]),
    ("dip", [-25.0, 90.0]),
    ("thumb.mcp", [-25.0, 50.0]),
    ("thumb.ip", [-20.0, 80.0]),
];
/// Wrist ranges: flexion/extension and radial (+) / ulnar (-) deviation (AAOS, as above).
pub const WRIST_RANGES: [[f32; 2]; 2] = [[-70.0, 80.0], [-30.0, 20.0]];

/// Distal phalanx length as a fraction of the intermediate (thumb: of the proximal) phalanx,
/// for the fingertip that Table B.1 does not give. Buryanov and Kotiuk (2010), "Proportions of
/// hand segments", Int. J. Morphol. 28(3): distal/middle about 0.7-0.9, thumb distal/proximal
/// about 0.7.
pub const DISTAL_FRACTION: f32 = 0.8;
/// Thumb distal phalanx length as a fraction of its proximal phalanx (same source).
pub const THUMB_DISTAL_FRACTION: f32 = 0.7;

/// A named muscle group and its members.
pub type Group = (String, Vec<String>);
/// A wrist muscle's rest moment arms: (id, flexion, radial deviation) in mm/rad.
pub type WristArms = (String, f32, f32);

/// A derived hinge.
#[derive(Clone, Debug)]
pub struct DerivedJoint {
    /// Name (`index.mcp`).
    pub name: String,
    /// Pivot (mm).
    pub position: Vec3,
    /// Unit axis, positive = flexion / radial deviation.
    pub axis: Vec3,
    /// Degrees.
    pub range: [f32; 2],
    /// How the axis was found.
    pub note: String,
}

/// A derived rigid body.
#[derive(Clone, Debug)]
pub struct DerivedBody {
    /// Name.
    pub name: String,
    /// Parent body name.
    pub parent: Option<String>,
    /// Its joints.
    pub joints: Vec<DerivedJoint>,
}

/// The wrist centre estimates and the fit's quality.
#[derive(Clone, Debug)]
pub struct WristFit {
    /// Median of where the muscles change parent from forearm to palm.
    pub switch_estimate: Vec3,
    /// Best fit to Table 5.6's flexed and extended lengths.
    pub centre: Vec3,
    /// Fitted flexion and extension angles of Table 5.6's poses (degrees).
    pub angles_deg: [f32; 2],
    /// RMS length error over the 12 fitted lengths (mm).
    pub rms: f32,
}

/// The whole derivation.
#[derive(Clone, Debug)]
pub struct Anatomy {
    /// Bodies in tree order.
    pub bodies: Vec<DerivedBody>,
    /// Body of each bone, by bone name.
    pub bone_body: Vec<(String, String)>,
    /// Muscle groups in order.
    pub groups: Vec<(String, Vec<String>)>,
    /// The wrist derivation.
    pub wrist: WristFit,
    /// Each wrist muscle's rest moment arms (flexion, radial deviation), mm/rad.
    pub wrist_arms: Vec<(String, f32, f32)>,
}

impl Anatomy {
    /// Derives everything from the parsed appendix.
    pub fn derive(data: &Appendix) -> Result<Self, String> {
        let d = Deriver { data };
        d.run()
    }
}

struct Deriver<'a> {
    data: &'a Appendix,
}

impl Deriver<'_> {
    fn pivot(&self, bone: &str) -> Result<Vec3, String> {
        self.data
            .bones
            .iter()
            .find(|b| b.name == bone)
            .map(|b| b.pivot)
            .ok_or_else(|| format!("Table B.1 has no bone {bone}"))
    }

    fn muscle(&self, id: &str) -> Result<&MuscleRows, String> {
        self.data
            .muscles
            .iter()
            .find(|m| m.id == id)
            .ok_or_else(|| format!("Appendix C has no muscle {id}"))
    }

    fn body_of_part(part: &str) -> Result<String, String> {
        let words: Vec<String> = part.split(':').map(|s| s.trim().to_lowercase()).collect();
        let body = match words.first().map(String::as_str) {
            Some("forearm") => "forearm".to_string(),
            Some("palm") => "palm".to_string(),
            Some(digit @ ("thumb" | "index" | "middle" | "ring" | "little")) => {
                let segment = words
                    .get(1)
                    .and_then(|w| w.split_whitespace().next())
                    .unwrap_or("");
                format!("{digit}.{segment}")
            }
            _ => return Err(format!("cannot tell the body of bone part '{part}'")),
        };
        Ok(body)
    }

    fn run(&self) -> Result<Anatomy, String> {
        let bone_body = self
            .data
            .bones
            .iter()
            .map(|b| Ok((b.name.clone(), Self::body_of_part(&b.part)?)))
            .collect::<Result<Vec<_>, String>>()?;
        let wrist = self.fit_wrist()?;
        let mut bodies = vec![DerivedBody {
            name: "forearm".into(),
            parent: None,
            joints: Vec::new(),
        }];
        bodies.push(DerivedBody {
            name: "palm".into(),
            parent: Some("forearm".into()),
            joints: self.wrist_joints(&wrist)?,
        });

        let thumb = (
            "thumb",
            &THUMB[..],
            &["mcp", "ip"][..],
            &["proximal", "distal"][..],
            THUMB_DISTAL_FRACTION,
        );
        let fingers = FINGERS.iter().map(|(f, bones)| {
            (
                *f,
                &bones[..],
                &["mcp", "pip", "dip"][..],
                &["proximal", "intermediate", "distal"][..],
                DISTAL_FRACTION,
            )
        });
        for (digit, bones, joints, segments, tip_fraction) in std::iter::once(thumb).chain(fingers)
        {
            let pivots = bones
                .iter()
                .map(|b| self.pivot(b))
                .collect::<Result<Vec<_>, _>>()?;
            let n = pivots.len();
            // Table B.1 has no fingertip: extend the last segment by the anatomical ratio.
            let tip = pivots[n - 1] + (pivots[n - 1] - pivots[n - 2]) * tip_fraction;
            for k in 0..n {
                let end = if k + 1 < n { pivots[k + 1] } else { tip };
                // A muscle crosses joint k when it inserts on bone k or a more distal one.
                let crossing: Vec<&str> = DIGIT_GROUPS
                    .iter()
                    .filter(|(g, _)| g.starts_with(digit) && g[digit.len()..].starts_with('.'))
                    .flat_map(|(_, ms)| ms.iter().copied())
                    .filter(|id| {
                        let insertion = self
                            .muscle(id)
                            .ok()
                            .and_then(|m| m.points.first())
                            .map(|p| p.bone.as_str());
                        bones
                            .iter()
                            .position(|b| Some(*b) == insertion)
                            .is_some_and(|i| i >= k)
                    })
                    .collect();
                let joint_name = format!("{digit}.{}", joints[k]);
                let joint = self.hinge(
                    &joint_name,
                    pivots[k],
                    end - pivots[k],
                    &crossing,
                    digit,
                    range(&joint_name)?,
                )?;
                let parent = if k == 0 {
                    "palm".to_string()
                } else {
                    format!("{digit}.{}", segments[k - 1])
                };
                bodies.push(DerivedBody {
                    name: format!("{digit}.{}", segments[k]),
                    parent: Some(parent),
                    joints: vec![joint],
                });
            }
        }

        let mut groups: Vec<(String, Vec<String>)> = DIGIT_GROUPS
            .iter()
            .map(|(g, ms)| (g.to_string(), ms.iter().map(|m| m.to_string()).collect()))
            .collect();
        let (wrist_groups, wrist_arms) = self.wrist_groups(&bodies[1].joints)?;
        groups.extend(wrist_groups);
        Ok(Anatomy {
            bodies,
            bone_body,
            groups,
            wrist,
            wrist_arms,
        })
    }

    /// A hinge at `pivot` for a bone running along `long`; the dorsal side is where the
    /// finger's extensors pass the joint, relative to its flexors.
    fn hinge(
        &self,
        name: &str,
        pivot: Vec3,
        long: Vec3,
        crossing: &[&str],
        digit: &str,
        range: [f32; 2],
    ) -> Result<DerivedJoint, String> {
        let long = long.normalize();
        let side = |group: &str| -> Result<Vec3, String> {
            let members: Vec<&&str> = crossing
                .iter()
                .filter(|m| {
                    DIGIT_GROUPS
                        .iter()
                        .any(|(g, ms)| *g == group && ms.contains(m))
                })
                .collect();
            let mut sum = Vec3::ZERO;
            for m in &members {
                sum += nearest_point(self.muscle(m)?, pivot);
            }
            Ok(sum / members.len().max(1) as f32)
        };
        let dorsal = side(&format!("{digit}.extensors"))? - side(&format!("{digit}.flexors"))?;
        let dorsal = (dorsal - long * dorsal.dot(long)).normalize();
        Ok(DerivedJoint {
            name: name.into(),
            position: pivot,
            axis: dorsal.cross(long).normalize(),
            range,
            note: format!(
                "axis = dorsal x long; long axis to the next pivot, dorsal from {} flexors to extensors",
                crossing.join(", ")
            ),
        })
    }

    /// The wrist frame at `centre`: long axis to the middle finger's MCP, dorsal from the finger
    /// flexor tendons to the finger extensor tendons where they cross the wrist (eight a side,
    /// spread evenly across the wrist, so the direction has no radial or ulnar bias), radial
    /// from the little to the index MCP.
    fn wrist_frame(&self, centre: Vec3) -> Result<(Vec3, Vec3, Vec3), String> {
        let long = (self.pivot("lsul020")? - centre).normalize();
        let mean_near = |suffix: &str| -> Result<Vec3, String> {
            let ids: Vec<&str> = DIGIT_GROUPS
                .iter()
                .filter(|(g, _)| !g.starts_with("thumb") && g.ends_with(suffix))
                .flat_map(|(_, ms)| ms.iter().copied())
                .collect();
            let mut s = Vec3::ZERO;
            for id in &ids {
                s += nearest_point(self.muscle(id)?, centre);
            }
            Ok(s / ids.len() as f32)
        };
        let dorsal = mean_near(".extensors")? - mean_near(".flexors")?;
        let dorsal = (dorsal - long * dorsal.dot(long)).normalize();
        let radial = self.pivot("lsul019")? - self.pivot("lsul022")?;
        let radial = (radial - long * radial.dot(long) - dorsal * radial.dot(dorsal)).normalize();
        Ok((long, dorsal, radial))
    }

    /// The two wrist hinges at the fitted centre, with axes from the frame at the geometric
    /// estimate (the same axes the fit used).
    fn wrist_joints(&self, wrist: &WristFit) -> Result<Vec<DerivedJoint>, String> {
        let centre = wrist.centre;
        let (long, dorsal, radial) = self.wrist_frame(wrist.switch_estimate)?;
        Ok(vec![
            DerivedJoint {
                name: "wrist.flexion".into(),
                position: centre,
                axis: dorsal.cross(long).normalize(),
                range: WRIST_RANGES[0],
                note: "axis = dorsal x long at the fitted wrist centre".into(),
            },
            DerivedJoint {
                name: "wrist.abduction".into(),
                position: centre,
                axis: long.cross(radial).normalize(),
                range: WRIST_RANGES[1],
                note: "axis = long x radial (positive = radial deviation)".into(),
            },
        ])
    }

    /// Length of a wrist muscle with the palm turned by `angle` about `axis` through `centre`.
    fn wrist_length(&self, m: &MuscleRows, centre: Vec3, axis: Vec3, angle: f32) -> f32 {
        let q = Quat::from_axis_angle(axis, angle);
        let pts: Vec<Vec3> = m
            .points
            .iter()
            .map(|p| {
                if p.bone == "lsul003" {
                    p.at
                } else {
                    centre + q * (p.at - centre)
                }
            })
            .collect();
        SplinePath::new(pts.len()).map_or(0.0, |path| path.length(&pts))
    }

    /// Median of the forearm-to-palm switch points, then a Nelder-Mead fit of the centre and the
    /// two pose angles to Table 5.6's flexed and extended lengths.
    fn fit_wrist(&self) -> Result<WristFit, String> {
        let mut switches = Vec::new();
        for m in &self.data.muscles {
            if let Some(i) = m
                .points
                .windows(2)
                .position(|w| w[0].bone != "lsul003" && w[1].bone == "lsul003")
            {
                switches.push((m.points[i].at + m.points[i + 1].at) / 2.0);
            }
        }
        let mut xs: Vec<f32> = switches.iter().map(|p| p.x).collect();
        xs.sort_by(f32::total_cmp);
        let x = xs[xs.len() / 2];
        let (lo, hi) = hand_model::mesh::bounds(switches.iter().copied());
        let switch_estimate = Vec3::new(x, (lo.y + hi.y) / 2.0, (lo.z + hi.z) / 2.0);

        // Table 5.6's fully flexed and fully extended lengths.
        let muscles: Vec<(&MuscleRows, f32, f32)> = WRIST_TABLE
            .column(Column::FullyFlexed)
            .zip(WRIST_TABLE.column(Column::FullyExtended))
            .map(|((id, f), (_, e))| Ok((self.muscle(id)?, f as f32, e as f32)))
            .collect::<Result<_, String>>()?;
        // The axes come from the geometry at the first estimate. The fit moves the centre only
        // across the flexion axis (along it, lengths do not change and the centre is not
        // determined), so: centre = estimate + a * long + b * dorsal, and two pose angles.
        let (long, dorsal, _) = self.wrist_frame(switch_estimate)?;
        let axis = dorsal.cross(long).normalize();
        let centre_of = |v: &[f64; 4]| switch_estimate + long * v[0] as f32 + dorsal * v[1] as f32;
        let cost = |v: &[f64; 4]| -> f64 {
            let centre = centre_of(v);
            muscles
                .iter()
                .map(|(m, flexed, extended)| {
                    let a = f64::from(self.wrist_length(m, centre, axis, v[2] as f32) - flexed);
                    let b = f64::from(self.wrist_length(m, centre, axis, v[3] as f32) - extended);
                    a * a + b * b
                })
                .sum()
        };
        let best = nelder_mead(cost, [0.0, 0.0, 0.5, -0.5], [10.0, 10.0, 0.3, 0.3], 4000);
        let centre = centre_of(&best);
        let rms = (cost(&best) / 12.0).sqrt() as f32;
        Ok(WristFit {
            switch_estimate,
            centre,
            angles_deg: [best[2].to_degrees() as f32, best[3].to_degrees() as f32],
            rms,
        })
    }

    /// Wrist groups from the sign of each wrist muscle's moment arm `-dL/dq` at rest: flexors
    /// and extensors by the flexion arm, abductors (radial) and adductors (ulnar) by the
    /// deviation arm where it exceeds [`DEVIATION_ARM_MIN`].
    fn wrist_groups(
        &self,
        joints: &[DerivedJoint],
    ) -> Result<(Vec<Group>, Vec<WristArms>), String> {
        let mut arms = Vec::new();
        let mut groups: [(String, Vec<String>); 4] = [
            ("wrist.flexors".into(), vec![]),
            ("wrist.extensors".into(), vec![]),
            ("wrist.abductors".into(), vec![]),
            ("wrist.adductors".into(), vec![]),
        ];
        for id in WRIST_MUSCLES {
            let m = self.muscle(id)?;
            let arm = |j: &DerivedJoint| {
                let h = 0.01;
                let plus = self.wrist_length(m, j.position, j.axis, h);
                let minus = self.wrist_length(m, j.position, j.axis, -h);
                -(plus - minus) / (2.0 * h)
            };
            let (flex, dev) = (arm(&joints[0]), arm(&joints[1]));
            arms.push((id.to_string(), flex, dev));
            groups[if flex > 0.0 { 0 } else { 1 }]
                .1
                .push(id.to_string());
            if dev > DEVIATION_ARM_MIN {
                groups[2].1.push(id.to_string());
            } else if dev < -DEVIATION_ARM_MIN {
                groups[3].1.push(id.to_string());
            }
        }
        Ok((groups.into_iter().collect(), arms))
    }
}

/// A wrist muscle joins a deviation group when its rest moment arm exceeds this (mm/rad).
pub const DEVIATION_ARM_MIN: f32 = 1.0;

fn range(joint: &str) -> Result<[f32; 2], String> {
    let key = if joint.starts_with("thumb.") {
        joint
    } else {
        joint.rsplit('.').next().unwrap_or(joint)
    };
    RANGES
        .iter()
        .find(|(k, _)| *k == key)
        .map(|(_, r)| *r)
        .ok_or_else(|| format!("no range of motion known for joint {joint}"))
}

fn nearest_point(m: &MuscleRows, to: Vec3) -> Vec3 {
    m.points
        .iter()
        .map(|p| p.at)
        .min_by(|a, b| a.distance_squared(to).total_cmp(&b.distance_squared(to)))
        .unwrap_or(to)
}

/// Minimises `f` from `start` with initial simplex steps `step` (Nelder and Mead, 1965).
fn nelder_mead<const N: usize>(
    f: impl Fn(&[f64; N]) -> f64,
    start: [f64; N],
    step: [f64; N],
    iterations: usize,
) -> [f64; N] {
    let mut simplex: Vec<([f64; N], f64)> = Vec::with_capacity(N + 1);
    simplex.push((start, f(&start)));
    for i in 0..N {
        let mut p = start;
        p[i] += step[i];
        simplex.push((p, f(&p)));
    }
    let lerp = |a: &[f64; N], b: &[f64; N], t: f64| -> [f64; N] {
        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
    };
    for _ in 0..iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let centroid: [f64; N] =
            std::array::from_fn(|i| simplex[..N].iter().map(|p| p.0[i]).sum::<f64>() / N as f64);
        let worst = simplex[N];
        let reflected = lerp(&centroid, &worst.0, -1.0);
        let fr = f(&reflected);
        if fr < simplex[0].1 {
            let expanded = lerp(&centroid, &worst.0, -2.0);
            let fe = f(&expanded);
            simplex[N] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[N - 1].1 {
            simplex[N] = (reflected, fr);
        } else {
            let contracted = lerp(&centroid, &worst.0, 0.5);
            let fc = f(&contracted);
            if fc < worst.1 {
                simplex[N] = (contracted, fc);
            } else {
                let best = simplex[0].0;
                for p in simplex.iter_mut().skip(1) {
                    p.0 = lerp(&best, &p.0, 0.5);
                    p.1 = f(&p.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex[0].0
}
