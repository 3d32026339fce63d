//! Reads Table B.1 and Appendix C out of the thesis's PDF-extracted text, repairing what the
//! extraction broke and recording every repair with its reason.

use glam::Vec3;

/// One row of Table B.1.
#[derive(Clone, Debug)]
pub struct BoneRow {
    /// Canonical bone name (`lsul018`).
    pub name: String,
    /// The table's body-part text (`Thumb : Proximal Phalanx`).
    pub part: String,
    /// The pivot (mm).
    pub pivot: Vec3,
}

/// One control point of Appendix C.
#[derive(Clone, Debug, PartialEq)]
pub struct PointRow {
    /// Position (mm).
    pub at: Vec3,
    /// Canonical bone name the point rides on.
    pub bone: String,
}

/// One muscle of Appendix C.
#[derive(Clone, Debug)]
pub struct MuscleRows {
    /// Canonical id (`mla005k`, `mla008_thumb` ...).
    pub id: String,
    /// Its control points, insertion first, as in the appendix.
    pub points: Vec<PointRow>,
}

/// A change made to the extracted text, and why.
#[derive(Clone, Debug)]
pub struct Repair {
    /// What was changed.
    pub what: String,
    /// Why.
    pub why: String,
}

/// Everything read from the appendices.
#[derive(Debug, Default)]
pub struct Appendix {
    /// Table B.1 in order.
    pub bones: Vec<BoneRow>,
    /// Appendix C in order.
    pub muscles: Vec<MuscleRows>,
    /// Every repair applied.
    pub repairs: Vec<Repair>,
}

/// Control points that Appendix C parents to the forearm although they lie distal to the
/// wrist, where every other finger muscle has already switched to the palm. Parenting them to
/// the middle metacarpal keeps those muscles' wrist moment arms in line with the other flexors
/// (measured on the model: with the appendix's parents, mla011a's wrist moment arm is about
/// -44 mm/rad at 15 degrees of flexion, against +11 to +19 for the other flexors).
const DISTAL_FOREARM_POINTS: &[(&str, f32, &str)] =
    &[("mla011a", 800.0, "lsul015"), ("mla012a", 800.0, "lsul015")];

impl Appendix {
    /// Parses the text of Appendices B and C.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut out = Appendix::default();
        let mut in_c = false;
        let mut table = String::new();
        let mut ocr_names = 0;
        let mut bone_spellings = std::collections::BTreeSet::new();
        for (line_no, line) in text.lines().enumerate() {
            let tokens: Vec<&str> = line.split_whitespace().collect();
            let Some(&first) = tokens.first() else {
                continue;
            };
            if first == "APPENDIX" && tokens.get(1) == Some(&"C") {
                in_c = true;
                continue;
            }
            if first == "Table" {
                table = tokens
                    .get(1)
                    .map(|t| t.trim_end_matches(':').to_string())
                    .unwrap_or_default();
                continue;
            }
            if !in_c {
                if let Some(row) = parse_bone_row(&tokens) {
                    out.bones.push(row);
                }
                continue;
            }
            let mut rest = &tokens[..];
            if let Some(name) = muscle_token(first) {
                if name != first {
                    ocr_names += 1;
                }
                let id = if name == "mla008" {
                    match table.as_str() {
                        "C.1" => "mla008_thumb".to_string(),
                        "C.6" => "mla008_wrist".to_string(),
                        other => {
                            return Err(format!(
                                "line {}: mla008 in unexpected table {other}",
                                line_no + 1
                            ));
                        }
                    }
                } else {
                    name
                };
                out.muscles.push(MuscleRows {
                    id,
                    points: Vec::new(),
                });
                rest = &tokens[1..];
            }
            let numbers: Vec<f32> = rest.iter().filter_map(|t| t.parse().ok()).collect();
            if numbers.len() != 3 {
                continue; // a header or caption line
            }
            let Some(muscle) = out.muscles.last_mut() else {
                return Err(format!(
                    "line {}: a control point before any muscle name",
                    line_no + 1
                ));
            };
            let bone = rest.iter().find(|t| t.starts_with("lsu")).map(|t| {
                bone_spellings.insert(t.to_string());
                canonical_bone(t)
            });
            muscle.points.push(PointRow {
                at: Vec3::new(numbers[0], numbers[1], numbers[2]),
                bone: bone.unwrap_or_default(),
            });
        }
        if ocr_names > 0 {
            out.repairs.push(Repair {
                what: format!("{ocr_names} muscle names spelled m1a... read as mla..."),
                why: "the PDF extraction turned the letter l into the digit 1".into(),
            });
        }
        out.repairs.push(Repair {
            what: format!("bone names spelled {} made canonical (lsulNNN)", bone_spellings.into_iter().collect::<Vec<_>>().join(", ")),
            why: "the tables spell one bone several ways; a group node such as lsul003.004 (radius and ulna) or lsul005_012 (the carpals) is one rigid body and is mapped to its first bone".into(),
        });
        out.repairs.push(Repair {
            what: "mla008 of Table C.1 named mla008_thumb, mla008 of Table C.6 named mla008_wrist".into(),
            why: "the thesis gives two different muscles (a thumb extensor and a wrist flexor) the same name".into(),
        });
        out.fill_missing_parents();
        out.drop_repeated_rows();
        out.reparent_distal_forearm_points();
        Ok(out)
    }

    /// A row without a parent bone takes the parent of the next row of the same muscle.
    fn fill_missing_parents(&mut self) {
        for m in &mut self.muscles {
            for i in 0..m.points.len() {
                if m.points[i].bone.is_empty() {
                    let next = m.points[i + 1..]
                        .iter()
                        .find(|p| !p.bone.is_empty())
                        .map(|p| p.bone.clone());
                    if let Some(bone) = next {
                        self.repairs.push(Repair {
                            what: format!("{} point {} ({:?}) given parent {bone}", m.id, i, m.points[i].at.to_array()),
                            why: "the row lost its parent bone in extraction; the next row's parent is used (for mla012l this is the index intermediate phalanx, where Section 5.2 says mla012l attaches)".into(),
                        });
                        m.points[i].bone = bone;
                    }
                }
            }
        }
    }

    /// Rows repeated within a muscle are page-break duplicates: keep the first.
    fn drop_repeated_rows(&mut self) {
        for m in &mut self.muscles {
            let mut kept: Vec<PointRow> = Vec::with_capacity(m.points.len());
            let mut dropped = 0;
            for p in m.points.drain(..) {
                if kept.contains(&p) {
                    dropped += 1;
                } else {
                    kept.push(p);
                }
            }
            if dropped > 0 {
                self.repairs.push(Repair {
                    what: format!("{}: {dropped} repeated rows dropped", m.id),
                    why: "the rows repeat earlier rows of the same muscle exactly where the table crosses a page break".into(),
                });
            }
            m.points = kept;
        }
    }

    fn reparent_distal_forearm_points(&mut self) {
        for &(id, min_x, bone) in DISTAL_FOREARM_POINTS {
            let Some(m) = self.muscles.iter_mut().find(|m| m.id == id) else {
                continue;
            };
            let mut moved = 0;
            for p in &mut m.points {
                if p.bone == "lsul003" && p.at.x > min_x {
                    p.bone = bone.to_string();
                    moved += 1;
                }
            }
            if moved > 0 {
                self.repairs.push(Repair {
                    what: format!("{id}: {moved} points distal of x = {min_x} moved from the forearm (lsul003) to {bone}"),
                    why: "every other finger muscle is parented to the forearm only proximal to the wrist; with the forearm as parent these points make the muscle extend the wrist when it flexes (measured: its wrist moment arm at 15 degrees of flexion is then -44 mm/rad, against +11 to +19 for the other flexors)".into(),
                });
            }
        }
    }
}

fn parse_bone_row(tokens: &[&str]) -> Option<BoneRow> {
    let first = tokens.first()?;
    if !first.starts_with("lsul") || tokens.len() < 6 {
        return None;
    }
    let n = tokens.len();
    let xyz: Vec<f32> = tokens[n - 3..]
        .iter()
        .filter_map(|t| t.parse().ok())
        .collect();
    if xyz.len() != 3 {
        return None;
    }
    Some(BoneRow {
        name: canonical_bone(first),
        part: tokens[2..n - 3].join(" "),
        pivot: Vec3::new(xyz[0], xyz[1], xyz[2]),
    })
}

/// `m1a007` -> `mla007`, `mha003` stays; anything else is not a muscle name.
fn muscle_token(token: &str) -> Option<String> {
    let fixed = token.replacen("m1a", "mla", 1);
    let ok = (fixed.starts_with("mla") || fixed.starts_with("mha"))
        && fixed.len() >= 6
        && fixed[3..6].chars().all(|c| c.is_ascii_digit())
        && fixed[6..].chars().all(|c| c.is_ascii_lowercase());
    ok.then_some(fixed)
}

/// `lsu028`, `lsul028` -> `lsul028`; `lsu003.004`, `lsul005_012` -> their first bone.
fn canonical_bone(token: &str) -> String {
    let digits = token.trim_start_matches("lsul").trim_start_matches("lsu");
    let first: String = digits.chars().take_while(|c| c.is_ascii_digit()).collect();
    format!("lsul{first}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_made_canonical() {
        assert_eq!(canonical_bone("lsu003.004"), "lsul003");
        assert_eq!(canonical_bone("lsul005_012"), "lsul005");
        assert_eq!(canonical_bone("lsu028"), "lsul028");
        assert_eq!(muscle_token("m1a005k").as_deref(), Some("mla005k"));
        assert_eq!(muscle_token("mha003").as_deref(), Some("mha003"));
        assert_eq!(muscle_token("lsul003"), None);
    }
}
