//! Generated scenes and mutated model files through the parsers: every input gets a value or
//! an error that names the file, never a panic; errors stay short whatever the input.
//! A bounded stand-in for the cargo-fuzz targets in `fuzz/`, so CI runs it on stable.

use std::path::Path;
use std::sync::OnceLock;

use hand_scene::Scene;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// `ci` cases (what CI runs), times `HAND_RENDER_PROPERTY_SCALE` when it is set: a long run
/// sets it to 10 or 100 (README, Fuzzing and properties).
fn scaled_cases(ci: u32) -> u32 {
    let scale = std::env::var("HAND_RENDER_PROPERTY_SCALE").ok();
    let scale: f64 = scale.and_then(|s| s.parse().ok()).unwrap_or(1.0);
    (f64::from(ci) * scale).clamp(1.0, f64::from(u32::MAX)) as u32
}

fn model() -> &'static hand_model::Model {
    static MODEL: OnceLock<hand_model::Model> = OnceLock::new();
    MODEL.get_or_init(|| hand_model::thesis_model().unwrap())
}

/// A YAML value of any shape: extreme numbers, words, names, lists and maps, nested.
fn value() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:e}")),
        (-2.0f64..2.0).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        Just(".nan".to_string()),
        Just("-.inf".to_string()),
        Just("~".to_string()),
        Just("true".to_string()),
        Just("\"#ff00aa\"".to_string()),
        Just("transparent".to_string()),
        Just("index.flexors".to_string()),
        Just("wrist.flexion".to_string()),
        Just("mla005k".to_string()),
        Just("three-quarter".to_string()),
        "[a-z.#\"'&*!%@`|>-]{0,12}",
    ];
    leaf.prop_recursive(4, 32, 6, |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..5)
                .prop_map(|v| format!("[{}]", v.join(", "))),
            proptest::collection::vec(("[a-z_.]{1,10}", inner), 0..4).prop_map(|v| {
                let entries: Vec<String> =
                    v.into_iter().map(|(k, v)| format!("{k}: {v}")).collect();
                format!("{{{}}}", entries.join(", "))
            }),
        ]
    })
}

const KEYS: [&str; 12] = [
    "duration",
    "fps",
    "activations",
    "locked",
    "gravity",
    "activation_dynamics",
    "collisions",
    "resolution",
    "msaa",
    "background",
    "camera",
    "t",
];

/// A scene of known and unknown keys with values of any shape.
fn scene() -> impl Strategy<Value = String> {
    proptest::collection::vec(
        (
            prop_oneof![
                proptest::sample::select(KEYS.to_vec()).prop_map(String::from),
                "[a-z]{1,6}"
            ],
            value(),
        ),
        0..8,
    )
    .prop_map(|entries| {
        entries
            .into_iter()
            .map(|(k, v)| format!("{k}: {v}\n"))
            .collect()
    })
}

/// A seed text with bytes replaced, inserted and deleted at random places.
fn mutated(seed: &'static str) -> impl Strategy<Value = String> {
    proptest::collection::vec(
        (any::<proptest::sample::Index>(), 0u8..3, any::<char>()),
        1..8,
    )
    .prop_map(move |edits| {
        let mut chars: Vec<char> = seed.chars().collect();
        for (at, kind, c) in edits {
            if chars.is_empty() {
                chars.push(c);
                continue;
            }
            let i = at.index(chars.len());
            match kind {
                0 => chars[i] = c,
                1 => chars.insert(i, c),
                _ => {
                    chars.remove(i);
                }
            }
        }
        chars.into_iter().collect()
    })
}

fn check_scene(text: &str) -> Result<(), TestCaseError> {
    if let Err(e) = Scene::parse(Path::new("generated.yaml"), text, model()) {
        let message = e.to_string();
        prop_assert!(message.starts_with("generated.yaml"), "{message}");
        prop_assert!(message.len() < 1000, "{} bytes: {message}", message.len());
    }
    Ok(())
}

const DEMO: &str = include_str!("../../scenes/demo.yaml");
const INDEX_FLEX: &str = include_str!("../../scenes/index-flex.yaml");
const MODEL_FILE: &str = include_str!("../../assets/hand/model.yaml");

proptest! {
    #![proptest_config(Config {
        cases: scaled_cases(10000),
        rng_seed: RngSeed::Fixed(0x7363656e65),
        failure_persistence: None,
        ..Config::default()
    })]

    #[test]
    fn generated_scenes_parse_or_fail_cleanly(text in scene()) {
        check_scene(&text)?;
    }

    #[test]
    fn mutated_demo_scenes_parse_or_fail_cleanly(text in mutated(DEMO)) {
        check_scene(&text)?;
    }

    #[test]
    fn mutated_index_scenes_parse_or_fail_cleanly(text in mutated(INDEX_FLEX)) {
        check_scene(&text)?;
    }
}

proptest! {
    #![proptest_config(Config {
        cases: scaled_cases(500),
        rng_seed: RngSeed::Fixed(0x6d6f64656c),
        failure_persistence: None,
        ..Config::default()
    })]

    #[test]
    fn mutated_model_files_load_or_fail_cleanly(text in mutated(MODEL_FILE)) {
        if let Err(e) = hand_model::Model::from_yaml(Path::new("generated-model.yaml"), &text) {
            let message = e.to_string();
            prop_assert!(message.starts_with("generated-model.yaml"), "{message}");
            prop_assert!(message.len() < 1000, "{} bytes: {message}", message.len());
        }
    }
}

/// A captured track: a header of known and unknown columns, then rows of numbers and words.
fn captured_track() -> impl Strategy<Value = String> {
    let column = prop_oneof![
        Just("t".to_string()),
        Just("q.index.mcp".to_string()),
        Just("q.wrist.flexion".to_string()),
        Just("frame".to_string()),
        Just("a.mla005k".to_string()),
        "[a-z.\"]{0,8}",
    ];
    let cell = prop_oneof![
        (-200.0f64..200.0).prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v:e}")),
        Just("nan".to_string()),
        Just("\"3\"".to_string()),
        "[a-z0-9. ]{0,4}",
    ];
    (
        proptest::collection::vec(column, 1..6),
        proptest::collection::vec(proptest::collection::vec(cell, 0..7), 0..6),
    )
        .prop_map(|(header, rows)| {
            let mut text = header.join(",") + "\n";
            for row in rows {
                text += &(row.join(",") + "\n");
            }
            text
        })
}

/// A manifest as the program writes it, to mutate.
const MANIFEST: &str = r#"{
  "program": "hand-render 0.1.0",
  "scene_sha256": "2c26b46b68ffc68ff99b453c1d30413413422d706483bfa0f98a5e886266e7ae",
  "model_sha256": "fcde2b2edba56bf408601fb721fe9b5c338d10ee429ea04fae5511b68fbf8fb9",
  "adapter": "llvmpipe (LLVM 15.0.6, 256 bits)",
  "backend": "Vulkan",
  "resolution": [64, 36],
  "msaa": 1,
  "fps": 8.0,
  "pattern": "frame_%04d.png",
  "scene": "scene.yaml",
  "clip_frames": 3,
  "frame_list": "all",
  "frames": {
    "0": {"file": "frame_0000.png", "sha256": "ab"},
    "1": {"file": "frame_0001.png", "sha256": "cd"}
  }
}"#;

proptest! {
    #![proptest_config(Config {
        cases: scaled_cases(2000),
        rng_seed: RngSeed::Fixed(0x637376),
        failure_persistence: None,
        ..Config::default()
    })]

    #[test]
    fn captured_tracks_read_or_fail_cleanly(text in captured_track()) {
        let path = Path::new("generated.csv");
        if let Err(e) = hand_scene::scene_poses::captured_track(path, &text, model()) {
            let message = e.to_string();
            prop_assert!(message.starts_with("generated.csv"), "{message}");
            prop_assert!(message.len() < 1000, "{} bytes: {message}", message.len());
        }
    }

    #[test]
    fn mutated_manifests_read_or_fail_cleanly(text in mutated(MANIFEST)) {
        if let Err(e) = hand_output::manifest::read_and_check(text.as_bytes()) {
            let message = format!("{e:#}");
            prop_assert!(message.len() < 1000, "{} bytes: {message}", message.len());
            for internal in ["invalid type", "expected struct", "key must be", "expected usize"] {
                prop_assert!(!message.contains(internal), "{message}");
            }
        }
    }
}
