//! Generated scenes and mutated model files through the parsers: every input gets a value or
//! an error that names the file, never a panic; errors stay short whatever the input.
//! A bounded stand-in for the cargo-fuzz targets in `fuzz/`, so CI runs it on stable.

use std::path::Path;
use std::sync::OnceLock;

use hand_render::scene::Scene;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn model() -> &'static hand_model::Model {
    static MODEL: OnceLock<hand_model::Model> = OnceLock::new();
    MODEL.get_or_init(|| hand_model::default_model().unwrap())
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

const DEMO: &str = include_str!("../scenes/demo.yaml");
const INDEX_FLEX: &str = include_str!("../scenes/index-flex.yaml");
const MODEL_FILE: &str = include_str!("../assets/hand/model.yaml");

proptest! {
    #![proptest_config(Config {
        cases: 10000,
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
        cases: 500,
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
