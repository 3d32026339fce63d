//! The `hand-render` binary's commands, run as a user runs them.

use std::process::Command;

fn hand_render(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args(args)
        .output()
        .expect("run hand-render")
}

#[test]
fn model_thesis_names_the_built_in_hand_and_a_path_still_names_a_file() {
    let plain = hand_render(&["model", "--yaml"]);
    let hand25 = hand_render(&["model", "--yaml", "--model", "hand25"]);
    let thesis = hand_render(&["model", "--yaml", "--model", "thesis"]);
    assert!(
        thesis.status.success(),
        "{}",
        String::from_utf8_lossy(&thesis.stderr)
    );
    // The 25-degree hand is the default; the thesis hand is one flag away.
    assert_eq!(hand25.stdout, plain.stdout);
    assert_ne!(thesis.stdout, plain.stdout);
    let header = |out: &std::process::Output| {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .next()
            .unwrap_or_default()
            .to_owned()
    };
    assert!(
        header(&thesis).contains("16 rigid bodies"),
        "{}",
        header(&thesis)
    );
    assert!(header(&plain).contains("25 hinges"), "{}", header(&plain));
    let out = hand_render(&["model", "--model", "./thesis"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("./thesis"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn muscles_json_lists_every_muscle_with_exactly_the_documented_keys() {
    let out = hand_render(&["muscles", "--json", "--model", "thesis"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: Vec<serde_json::Map<String, serde_json::Value>> =
        serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(rows.len(), 25);
    for row in &rows {
        let mut keys: Vec<&str> = row.keys().map(String::as_str).collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "group",
                "id",
                "insertion",
                "origin",
                "points",
                "rest_length"
            ]
        );
    }
    let k = rows.iter().find(|r| r["id"] == "mla005k").unwrap();
    assert_eq!(k["group"], "index.extensors");
    assert_eq!(k["insertion"], "index.distal");
    assert_eq!(k["origin"], "forearm");
    assert!((k["rest_length"].as_f64().unwrap() - 514.961).abs() < 0.05);
}

#[test]
fn muscles_table_has_a_line_per_muscle() {
    let out = hand_render(&["muscles", "--model", "thesis"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 25, "one line per muscle");
    assert!(
        text.lines()
            .any(|l| l.starts_with("mla008_wrist") && l.contains("wrist.flexors"))
    );
}

#[test]
fn model_json_has_bodies_and_joints() {
    let out = hand_render(&["model", "--json", "--model", "thesis"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["bodies"].as_array().unwrap().len(), 16);
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 16);
    let mcp = joints.iter().find(|j| j["name"] == "index.mcp").unwrap();
    assert_eq!(mcp["parent"], "palm");
    assert_eq!(mcp["range"], serde_json::json!([-45.0, 90.0]));
    assert!(joints.iter().all(|j| j.get("free_unless_posed").is_none()));
    // The 25-degree hand's cupping joints say that pose tracking leaves them free.
    let out = hand_render(&["model", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let free: Vec<&str> = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|j| j["free_unless_posed"] == true)
        .map(|j| j["name"].as_str().unwrap())
        .collect();
    assert_eq!(free, ["ring.cmc", "little.cmc"]);
}

#[test]
fn a_bad_model_file_names_file_line_and_field() {
    let dir = std::env::temp_dir().join(format!("hand-render-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.yaml");
    let text = hand_model::thesis_model_yaml().replacen(
        "{bone: lsul027, at: [866.56",
        "{bone: lsul0x7, at: [866.56",
        1,
    );
    std::fs::write(&path, &text).unwrap();
    let out = hand_render(&["muscles", "--model", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let line = text.lines().position(|l| l.contains("lsul0x7")).unwrap() + 1;
    assert!(err.contains(&format!("bad.yaml:{line}:")), "{err}");
    assert!(
        err.contains("muscles[0].points[0].bone") && err.contains("did you mean"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn mesh_files_that_are_not_meshes_are_rejected_at_once() {
    let dir = std::env::temp_dir().join(format!("hand-render-bad-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("folder")).unwrap();
    std::fs::write(dir.join("binary.obj"), [0xff, 0xfe, 0x00, 0x9c]).unwrap();
    std::fs::write(dir.join("empty.obj"), "# no faces\nv 0 0 0\n").unwrap();
    let cases = [
        // A device would never end: refused before reading.
        (
            "/dev/zero",
            "cannot read mesh /dev/zero of bone `lsul018`: it is not a regular file",
        ),
        ("folder", "it is not a regular file"),
        ("binary.obj", "it is not OBJ text"),
        // The reason once, not twice.
        ("empty.obj", "(empty.obj): the OBJ file has no triangles\n"),
    ];
    for (mesh, expected) in cases {
        let text = hand_model::thesis_model_yaml().replacen(
            "mesh: ../bones/lsul018.obj",
            &format!("mesh: {mesh}"),
            1,
        );
        std::fs::write(dir.join("model.yaml"), text).unwrap();
        let out = hand_render(&["model", "--model", dir.join("model.yaml").to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{mesh}: {err}");
        assert!(
            err.contains("bones[15].mesh") && err.contains(expected),
            "{mesh}: {err}"
        );
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_mesh_that_encloses_no_volume_is_rejected() {
    let dir = std::env::temp_dir().join(format!("hand-render-flat-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("flat.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let text =
        hand_model::thesis_model_yaml().replacen("mesh: ../bones/lsul018.obj", "mesh: flat.obj", 1);
    std::fs::write(dir.join("model.yaml"), text).unwrap();
    let out = hand_render(&["model", "--model", dir.join("model.yaml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bones[15].mesh") && err.contains("flat.obj") && err.contains("volume"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_dumped_model_file_loads_as_an_edited_copy_would() {
    let out = hand_render(&["model", "--yaml"]);
    assert!(out.status.success());
    let dir = std::env::temp_dir().join(format!("hand-render-dump-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("my-hand.yaml");
    // An edit: a stronger index flexor.
    let text = String::from_utf8(out.stdout).unwrap().replacen(
        "  - id: mla011d\n",
        "  - id: mla011d\n    hill: {k_max: 1.0}\n",
        1,
    );
    std::fs::write(&path, text).unwrap();
    // Its meshes (../bones/...) are not beside the copy: the built-in ones are used.
    let out = hand_render(&["muscles", "--json", "--model", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(rows.len(), 48, "the default 25-degree hand's muscles");
    assert!(
        hand_render(&["model", "--model", path.to_str().unwrap()])
            .status
            .success()
    );
    std::fs::remove_dir_all(dir).ok();
}
