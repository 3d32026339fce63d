//! Default peak isometric forces of the thesis's 25 muscles.
//!
//! Values after Holzbaur, Murray and Delp (2005), "A model of the upper extremity for
//! simulating musculoskeletal surgery and analyzing neuromuscular control", Ann. Biomed. Eng.
//! 33(6): 829-840, Table 2 (maximum isometric forces from PCSA), mapped onto the thesis's
//! muscles by where they insert (Sections 5.1-5.6):
//! - `mla011x` (distal phalanx, palmar): flexor digitorum profundus;
//! - `mla012x` (intermediate phalanx, palmar): flexor digitorum superficialis;
//! - `mla005x`, `mha007x` (dorsal): extensor digitorum (and extensor digiti minimi for the
//!   little finger); each finger's extensor is split between its two strands, the terminal
//!   (distal) and central (intermediate) slips;
//! - thumb: `mla013` flexor pollicis longus, `mla007` extensor pollicis longus,
//!   `mla008_thumb` extensor pollicis brevis;
//! - wrist: `mla002` extensor carpi radialis longus, `mla003` brevis, `mla004` extensor carpi
//!   ulnaris, `mla008_wrist` flexor carpi radialis, `mla010` flexor carpi ulnaris, `mha003`
//!   abductor pollicis longus (the radial, palmar tendon at the thumb's base).

/// `(muscle id, peak isometric force in N)`.
pub const PEAK_FORCES: [(&str, f32); 25] = [
    ("mla013", 78.0),
    ("mla007", 39.0),
    ("mla008_thumb", 47.0),
    ("mla011d", 147.0),
    ("mla012l", 162.0),
    ("mla011a", 172.0),
    ("mla012a", 259.0),
    ("mla011c", 150.0),
    ("mla012k", 170.0),
    ("mla011b", 186.0),
    ("mla012u", 68.0),
    ("mla005k", 43.0),
    ("mla005r", 43.0),
    ("mla005c", 55.0),
    ("mla005g", 55.0),
    ("mla005n", 32.0),
    ("mla005p", 32.0),
    ("mha007c", 36.0),
    ("mha007a", 36.0),
    ("mla002", 337.0),
    ("mla003", 252.0),
    ("mla004", 192.0),
    ("mla008_wrist", 74.0),
    ("mla010", 129.0),
    ("mha003", 60.0),
];

/// The thesis table's peak isometric force of a muscle by id; `None` for other muscles (a
/// user's model must give them `peak_force`).
pub fn peak_force(id: &str) -> Option<f32> {
    PEAK_FORCES.iter().find(|(m, _)| *m == id).map(|(_, f)| *f)
}
