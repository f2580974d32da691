//! The painter's algorithm beside the z-buffer on three cyclically overlapping sticks
//! (`nyquist_render::painter_scene`): red over green, green over blue, blue over red. The
//! z-buffer draws every crossing right; sorting whole triangles by depth cannot, so the
//! painter's picture gets at least one crossing wrong.
//!
//! ```text
//! cargo run --release --example painter -- [--out DIR]
//! ```
//! Writes `DIR/painter.png` (`--out`, default `out/`): the z-buffer left, the painter right, and
//! prints which crossings each gets right.

use nyquist::render::{
    RenderSettings, Renderer, Shader, Visibility, painter_scene, write_png_atomically,
};
use std::path::PathBuf;

/// The painter's algorithm against the z-buffer on a cyclic overlap.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder for painter.png (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

const SIDE: u32 = 320;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = <Args as clap::Parser>::parse();
    let mut scene = painter_scene::scene()?;
    scene.background = nyquist::math::glam::Vec3::splat(0.9);
    let mut renderer = Renderer::new(0)?;
    let base = RenderSettings {
        shader: Shader::Unlit,
        ..RenderSettings::new(SIDE, SIDE).with_samples(4)?
    };
    let mut panels = Vec::new();
    for (name, visibility) in [
        ("z-buffer", Visibility::ZBuffer),
        ("painter", Visibility::Painter),
    ] {
        let frame = renderer.render(&scene, &RenderSettings { visibility, ..base })?;
        let right: Vec<String> = painter_scene::crossings(SIDE, SIDE)
            .iter()
            .map(|&((x, y), front)| {
                let p = frame.pixels[(y * SIDE + x) as usize];
                let want = painter_scene::COLOURS[front];
                let ok = (0..3).all(|c| (p[c] - want[c]).abs() < 0.05);
                format!(
                    "stick {front} in front: {}",
                    if ok { "right" } else { "wrong" }
                )
            })
            .collect();
        println!("{name}: {}", right.join(", "));
        panels.push(frame.to_rgba8(base.color));
    }
    let mut rgba = Vec::with_capacity(panels.len() * panels[0].len());
    for row in 0..SIDE as usize {
        for p in &panels {
            let w = SIDE as usize * 4;
            rgba.extend_from_slice(&p[row * w..(row + 1) * w]);
        }
    }
    std::fs::create_dir_all(&args.out)?;
    let path = args.out.join("painter.png");
    write_png_atomically(&path, 2 * SIDE, SIDE, &rgba)?;
    println!("wrote {}", path.display());
    Ok(())
}
