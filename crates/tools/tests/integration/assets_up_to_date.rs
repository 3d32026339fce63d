//! The shipped model file and skin are exactly what the tools generate, so every repair and
//! derivation in them is written down in code (the bone meshes: `bone_assets.rs`).

use std::path::Path;

use hand_tools::{anatomy::Anatomy, appendix::Appendix, emit};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn model_file_is_regenerated_identically() {
    let text = std::fs::read_to_string(root().join("assets/hand/thesis-appendix-bc.txt")).unwrap();
    let data = Appendix::parse(&text).unwrap();
    assert_eq!(data.bones.len(), 30);
    assert_eq!(data.muscles.len(), 25);
    let anatomy = Anatomy::derive(&data).unwrap();
    let generated = emit::model_yaml(&data, &anatomy);
    let shipped = std::fs::read_to_string(root().join("assets/hand/model.yaml")).unwrap();
    assert!(
        generated == shipped,
        "assets/hand/model.yaml is stale: run `cargo run -p hand-tools --bin extract-model`"
    );
    // The wrist fit reproduces Table 5.6's flexed and extended lengths closely.
    assert!(anatomy.wrist.rms < 1.5, "{}", anatomy.wrist.rms);
}

#[test]
fn skins_are_regenerated_identically() {
    let thesis = hand_model::Model::load(&root().join("assets/hand/model.yaml")).unwrap();
    let hand25 = hand_model::Model::load(&root().join("assets/hand/hand25.yaml")).unwrap();
    for (model, base, shipped) in [
        (&thesis, None, "assets/skin/skin.obj"),
        (&hand25, Some(&thesis), "assets/skin/hand25.obj"),
    ] {
        let meshes = hand_model::load_meshes(model).unwrap();
        let generated = hand_tools::skin::generate_over(model, &meshes, base)
            .unwrap()
            .obj(model);
        let text = std::fs::read_to_string(root().join(shipped)).unwrap();
        assert!(
            generated == text,
            "{shipped} is stale: run `cargo run --release -p hand-tools --bin make-skin`"
        );
    }
}
