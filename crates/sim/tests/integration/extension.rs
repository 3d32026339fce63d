//! Full extensor activation reaches the thesis's extended poses: each finger's and the
//! thumb's muscles change length by about what Tables 5.1-5.5 give for "fully extended".

use crate::common::{hand, run_snapshots, timeline};

/// One muscle's (id, length at rest, length fully extended) in mm.
type Lengths = (&'static str, f32, f32);

/// Tables 5.1-5.5: (muscle, at rest, fully extended) lengths (mm, to 0.001 mm), by digit.
const EXTENDED: [(&str, &[Lengths]); 5] = [
    (
        "thumb",
        &[
            ("mla007", 308.099, 305.328),
            ("mla008_thumb", 209.334, 205.830),
            ("mla013", 360.915, 364.318),
        ],
    ),
    (
        "index",
        &[
            ("mla005k", 514.961, 509.188),
            ("mla005r", 487.930, 483.727),
            ("mla011d", 416.269, 423.083),
            ("mla012l", 334.696, 339.272),
        ],
    ),
    (
        "middle",
        &[
            ("mla005c", 504.662, 497.232),
            ("mla005g", 470.747, 464.964),
            ("mla011a", 447.768, 460.991),
            ("mla012a", 392.363, 403.403),
        ],
    ),
    (
        "ring",
        &[
            ("mla005n", 500.044, 493.918),
            ("mla005p", 469.285, 464.424),
            ("mla011c", 388.046, 397.306),
            ("mla012k", 454.244, 463.911),
        ],
    ),
    (
        "little",
        &[
            ("mha007c", 467.589, 462.928),
            ("mha007a", 446.556, 442.924),
            ("mla011b", 331.566, 338.764),
            ("mla012u", 461.338, 467.895),
        ],
    ),
];

/// For every muscle of Tables 5.1-5.5: simulated over tabulated length change from rest to
/// full extension (the digit's extensors at 1, the wrist locked, 2 s).
fn extension_ratios() -> Vec<(String, f32)> {
    let (model, _) = hand();
    let mut out = Vec::new();
    for (digit, muscles) in EXTENDED {
        let tl = timeline(
            model,
            &[(&format!("{digit}.extensors"), vec![(0.0, 0.0), (0.3, 1.0)])],
        );
        let last = run_snapshots(&tl, &["wrist.flexion", "wrist.abduction"], 2.0)
            .pop()
            .unwrap();
        for (id, rest, extended) in muscles {
            let m = model.muscle(id).unwrap();
            let simulated = last.muscle(m).length - model.muscles[m].rest_length;
            out.push((id.to_string(), simulated / (extended - rest)));
        }
    }
    out
}

#[test]
fn full_extension_reaches_the_tabulated_lengths() {
    let ratios = extension_ratios();
    let mut sorted: Vec<f32> = ratios.iter().map(|r| r.1).collect();
    sorted.sort_by(f32::total_cmp);
    let median = sorted[sorted.len() / 2];
    println!("{ratios:?}\nmedian {median}");
    assert!(
        (0.7..=1.3).contains(&median),
        "median ratio {median}: {ratios:?}"
    );
    for (id, r) in &ratios {
        assert!(*r >= 0.5, "{id}: ratio {r}");
    }
}
