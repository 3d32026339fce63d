//! Embeds the default model file, every bone mesh and every skin under `assets/` into the
//! library, so the binary works from any directory.

use std::fmt::Write as _;
use std::path::Path;

fn main() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let bones = assets.join("bones");
    println!("cargo:rerun-if-changed={}", bones.display());
    println!(
        "cargo:rerun-if-changed={}",
        assets.join("hand/model.yaml").display()
    );
    // A build without the shipped meshes must fail here, not embed none and fail at run time.
    let mut names: Vec<String> = std::fs::read_dir(&bones)
        .unwrap_or_else(|e| panic!("reading {}: {e}", bones.display()))
        .map(|e| e.unwrap_or_else(|e| panic!("reading {}: {e}", bones.display())))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".obj"))
        .collect();
    assert!(!names.is_empty(), "no bone meshes in {}", bones.display());
    names.sort();
    let mut code = String::from(
        "/// Bone meshes shipped in `assets/bones/`, by their path relative to the model file.\n",
    );
    code.push_str("pub(crate) static EMBEDDED_MESHES: &[(&str, &str)] = &[\n");
    for name in &names {
        let path = bones.join(name);
        println!("cargo:rerun-if-changed={}", path.display());
        let _ = writeln!(
            code,
            "    (\"../bones/{name}\", include_str!({:?})),",
            path.display().to_string()
        );
    }
    code.push_str("];\n");
    // The skins that have been generated (one per shipped model).
    let skins = assets.join("skin");
    println!("cargo:rerun-if-changed={}", skins.display());
    let mut skin_names: Vec<String> = std::fs::read_dir(&skins)
        .map(|dir| {
            dir.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".obj"))
                .collect()
        })
        .unwrap_or_default();
    skin_names.sort();
    code.push_str(
        "/// The skins shipped in `assets/skin/`, by their paths relative to the model file.\n",
    );
    code.push_str("pub(crate) static EMBEDDED_SKINS: &[(&str, &str)] = &[\n");
    for name in &skin_names {
        let path = skins.join(name);
        println!("cargo:rerun-if-changed={}", path.display());
        let _ = writeln!(
            code,
            "    (\"../skin/{name}\", include_str!({:?})),",
            path.display().to_string()
        );
    }
    code.push_str("];\n");
    let out = Path::new(&std::env::var("OUT_DIR").unwrap()).join("embedded_meshes.rs");
    std::fs::write(out, code).unwrap();
}
