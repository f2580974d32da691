//! Every scene file of examples/scenes (the gallery's) loads and renders through the library,
//! small. Scenes that read `../shared/data` are skipped where it is absent, and say so.

use nyquist::render::{RenderSettings, Renderer, scene_file};
use std::path::Path;

#[test]
fn every_example_scene_loads_and_renders() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenes");
    let mut rendered = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if text.contains("shared/data") && !dir.join("../../../shared/data").exists() {
            eprintln!("{}: skipped (../shared/data is absent)", path.display());
            continue;
        }
        let file = scene_file::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut s = RenderSettings::new(64, 36);
        file.render.apply(&mut s, &path).unwrap();
        s.width = 64;
        s.height = 36;
        let frame = Renderer::new(1)
            .unwrap()
            .render(&file.scene, &s)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(frame.stats.rasterized > 0, "{}", path.display());
        rendered += 1;
    }
    assert!(rendered >= 4, "{rendered} scenes rendered");
}
