//! Helpers for the end-to-end tests: a scratch directory and the built binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A scratch directory removed at the end of the test.
pub struct Scratch(pub PathBuf);

impl Scratch {
    /// A fresh, empty directory named after the test.
    pub fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("hand-render-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    /// Writes `text` to `name` in the directory.
    pub fn file(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    /// A path in the directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `hand-render` with `args`.
pub fn hand_render(args: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hand-render"))
        .args(args)
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap()
}

/// Runs `hand-render` and panics with its stderr unless it succeeded.
pub fn hand_render_ok(args: &[&Path]) -> Output {
    let out = hand_render(args);
    assert!(
        out.status.success(),
        "hand-render failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Renders `scene` into `dir/<name>` and returns the sorted frame paths (the PNGs; the
/// directory also holds `manifest.json`).
pub fn render(dir: &Scratch, name: &str, scene: &str) -> Vec<PathBuf> {
    let scene_path = dir.file(&format!("{name}.yaml"), scene);
    let frames = dir.path(name);
    hand_render_ok(&[&scene_path, Path::new("-o"), &frames, Path::new("-q")]);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    paths.sort();
    paths
}

/// The scenes shipped in `scenes/`, by name: the tests that run them all check that they
/// found exactly these, so none is skipped unseen.
pub const SHIPPED_SCENES: [&str; 21] = [
    "asl-numbers",
    "count",
    "demo",
    "finger-drum",
    "fist-poses",
    "grip-release",
    "index-flex",
    "index-flex-extend",
    "little-flex-extend",
    "middle-flex-extend",
    "opposition",
    "pinch-grip",
    "point",
    "rest",
    "ring-flex-extend",
    "splay",
    "studio",
    "thumb-flex-extend",
    "wave",
    "wrist-abduct-adduct",
    "wrist-flex-extend",
];

/// The names of the `*.yaml` files in `scenes/`, sorted.
pub fn shipped_scene_names() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Fails unless a test that ran every scene in `scenes/` ran `count`, and `scenes/` holds
/// exactly [`SHIPPED_SCENES`]: a scene added or removed must be named there.
pub fn check_every_shipped_scene_was_run(count: usize) {
    assert_eq!(count, SHIPPED_SCENES.len());
    assert_eq!(
        shipped_scene_names(),
        SHIPPED_SCENES,
        "scenes/ changed: update util::SHIPPED_SCENES"
    );
}
