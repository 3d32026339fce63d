//! The thesis's Tables 5.1-5.6: each digit's and the wrist's muscle lengths (mm) in its
//! distinct poses, as printed (the tables spell `mla` as `m1a` in places, and Table 5.5 prints
//! `mla011b` and `mla012u` as `mha011b` and `mha012u`; the ids here are the model's).

/// One table: its number and title, the joints whose summed angle ranks a frame as more
/// flexed, the pose columns, and per muscle its lengths in those columns.
pub struct ThesisTable {
    /// "Table 5.2: Index finger".
    pub title: &'static str,
    /// Joint name prefix (`index.`) or exact name (`wrist.flexion`) of the flexion measure.
    pub flexion: &'static str,
    /// The thesis's columns.
    pub columns: &'static [Column],
    /// `(muscle id, lengths in column order)`.
    pub rows: &'static [(&'static str, &'static [f64])],
}

/// A pose column: which extreme of the scene it compares with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// The scene's most flexed frame.
    FullyFlexed,
    /// The model's rest pose.
    AtRest,
    /// The scene's most extended frame.
    FullyExtended,
    /// The scene's most radially deviated frame (wrist only).
    Abduction,
    /// The scene's most ulnarly deviated frame (wrist only).
    Adduction,
}

impl Column {
    /// The thesis's column heading.
    pub fn heading(self) -> &'static str {
        match self {
            Self::FullyFlexed => "Fully Flexed",
            Self::AtRest => "At Rest",
            Self::FullyExtended => "Fully Extended",
            Self::Abduction => "Abduction",
            Self::Adduction => "Adduction",
        }
    }
}

use Column::{Abduction, Adduction, AtRest, FullyExtended, FullyFlexed};

const DIGIT_COLUMNS: &[Column] = &[FullyFlexed, AtRest, FullyExtended];

/// Tables 5.1-5.6.
#[allow(clippy::excessive_precision)] // the digits as the thesis prints them
pub const TABLES: [ThesisTable; 6] = [
    ThesisTable {
        title: "Table 5.1: Thumb",
        flexion: "thumb.",
        columns: DIGIT_COLUMNS,
        rows: &[
            ("mla007", &[313.428154, 308.099939, 305.328347]),
            ("mla008_thumb", &[213.224231, 209.334723, 205.830832]),
            ("mla013", &[355.817232, 360.915243, 364.318294]),
        ],
    },
    ThesisTable {
        title: "Table 5.2: Index finger",
        flexion: "index.",
        columns: DIGIT_COLUMNS,
        rows: &[
            ("mla005k", &[522.524171, 514.961266, 509.188157]),
            ("mla005r", &[494.513887, 487.930814, 483.727941]),
            ("mla011d", &[386.300041, 416.269679, 423.083044]),
            ("mla012l", &[311.656180, 334.696352, 339.272562]),
        ],
    },
    ThesisTable {
        title: "Table 5.3: Middle finger",
        flexion: "middle.",
        columns: DIGIT_COLUMNS,
        rows: &[
            ("mla005c", &[520.330351, 504.662531, 497.232866]),
            ("mla005g", &[482.005509, 470.747805, 464.964399]),
            ("mla011a", &[423.063614, 447.768248, 460.991492]),
            ("mla012a", &[371.916996, 392.363353, 403.403514]),
        ],
    },
    ThesisTable {
        title: "Table 5.4: Ring finger",
        flexion: "ring.",
        columns: DIGIT_COLUMNS,
        rows: &[
            ("mla005n", &[509.027328, 500.044760, 493.918862]),
            ("mla005p", &[476.320969, 469.285095, 464.424669]),
            ("mla011c", &[369.550311, 388.046624, 397.306861]),
            ("mla012k", &[442.014393, 454.244883, 463.911767]),
        ],
    },
    ThesisTable {
        title: "Table 5.5: Little finger",
        flexion: "little.",
        columns: DIGIT_COLUMNS,
        rows: &[
            ("mha007c", &[481.442920, 467.589788, 462.928727]),
            ("mha007a", &[458.264327, 446.556490, 442.924211]),
            ("mla011b", &[317.490473, 331.566456, 338.764605]),
            ("mla012u", &[450.595156, 461.338340, 467.895771]),
        ],
    },
    ThesisTable {
        title: "Table 5.6: Wrist",
        flexion: "wrist.flexion",
        columns: &[FullyFlexed, FullyExtended, AtRest, Abduction, Adduction],
        rows: &[
            (
                "mla002",
                &[343.670898, 327.408081, 336.214140, 341.432820, 339.131573],
            ),
            (
                "mha003",
                &[266.060788, 272.086907, 270.005433, 263.069013, 282.506919],
            ),
            (
                "mla003",
                &[389.088774, 378.175849, 384.657201, 387.678975, 389.551420],
            ),
            (
                "mla004",
                &[352.301125, 337.426388, 344.995824, 352.964430, 343.533354],
            ),
            (
                "mla008_wrist",
                &[367.213934, 381.504770, 375.268552, 373.158725, 376.503562],
            ),
            (
                "mla010",
                &[305.500122, 310.819099, 308.048770, 309.738591, 309.455478],
            ),
        ],
    },
];

impl ThesisTable {
    /// The length the table gives `muscle` in `column` (mm), if it has both.
    pub fn length(&self, muscle: &str, column: Column) -> Option<f64> {
        let at = self.columns.iter().position(|c| *c == column)?;
        let (_, lengths) = self.rows.iter().find(|(id, _)| *id == muscle)?;
        lengths.get(at).copied()
    }

    /// Every muscle of the table with its length in `column` (mm), in the table's order.
    pub fn column(&self, column: Column) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.rows
            .iter()
            .filter_map(move |(id, _)| Some((*id, self.length(id, column)?)))
    }
}

/// The wrist's table (Table 5.6).
pub const WRIST_TABLE: &ThesisTable = &TABLES[5];

/// Every muscle's rest length as Tables 5.1-5.6 print it (mm), table by table.
pub fn rest_lengths() -> impl Iterator<Item = (&'static str, f64)> {
    TABLES.iter().flat_map(|t| t.column(Column::AtRest))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_give_every_muscle_one_rest_length() {
        let rest: Vec<(&str, f64)> = rest_lengths().collect();
        assert_eq!(rest.len(), 25);
        assert_eq!(
            WRIST_TABLE.length("mla002", Column::FullyExtended),
            Some(327.408081)
        );
        assert_eq!(
            rest.iter().find(|(id, _)| *id == "mla011d").map(|r| r.1),
            Some(416.269679)
        );
    }
}
