//! GAMES101 assignment 2: two triangles with the z-buffer, without antialiasing, with 2x2
//! supersampling and with MSAA.
//!
//! The scene of `../shared/design.md`: the camera of assignment 1; the triangles (2, 0, -2),
//! (0, 2, -2), (-2, 0, -2) colored (217, 238, 185) and (3.5, -1, -5), (2.5, 1.5, -5),
//! (-1, 0.5, -5) colored (185, 217, 238). The near one is drawn second, so only the z-buffer puts
//! it in front. Colors are written as the course does (no color management).
//!
//! nyquist's 4-sample pattern is the standard rotated grid (Vulkan / D3D), not the course's
//! ordered 2x2 grid: the course's "2x2 supersampling" here is 4x SSAA on that pattern.
//!
//! ```text
//! cargo run --release --example a2 -- [--out DIR]
//! ```
//! Writes `a2_1x.png`, `a2_ssaa4.png` and `a2_msaa4.png` to `DIR` (default `out/`).

mod common;

use nyquist::geometry::Mesh;
use nyquist::math::glam::{Affine3A, Vec3};
use nyquist::render::{
    Antialias, Camera, ColorMode, Material, RenderSettings, Renderer, Scene, Shader,
};
use std::path::PathBuf;
use std::sync::Arc;

fn scene() -> Result<Scene, Box<dyn std::error::Error>> {
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).with_frustum(
        45f32.to_radians(),
        0.1,
        50.0,
    );
    let mut s = Scene::new(camera);
    s.background = Vec3::ZERO;
    let rgb = |r: f32, g: f32, b: f32| Vec3::new(r, g, b) / 255.0;
    let far = Mesh::new(
        vec![
            Vec3::new(3.5, -1.0, -5.0),
            Vec3::new(2.5, 1.5, -5.0),
            Vec3::new(-1.0, 0.5, -5.0),
        ],
        vec![[0, 1, 2]],
    )?
    .with_colors(vec![rgb(185.0, 217.0, 238.0); 3])?;
    let near = Mesh::new(
        vec![
            Vec3::new(2.0, 0.0, -2.0),
            Vec3::new(0.0, 2.0, -2.0),
            Vec3::new(-2.0, 0.0, -2.0),
        ],
        vec![[0, 1, 2]],
    )?
    .with_colors(vec![rgb(217.0, 238.0, 185.0); 3])?;
    let m = s.add_material(Material::diffuse("vertex colors", Vec3::ONE));
    s.add_object(Arc::new(far), Affine3A::IDENTITY, m);
    s.add_object(Arc::new(near), Affine3A::IDENTITY, m);
    Ok(s)
}

/// GAMES101 assignment 2: two triangles with the z-buffer, at 1x, 4x SSAA and 4x MSAA.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder the PNGs are written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = <Args as clap::Parser>::parse().out;
    std::fs::create_dir_all(&out)?;
    let base = RenderSettings {
        shader: Shader::Unlit,
        color: ColorMode::Course,
        ..RenderSettings::new(700, 700)
    };
    let scene = scene()?;
    let mut renderer = Renderer::new(0)?;
    let bar = common::bar(3, "a2");
    for (name, settings) in [
        ("a2_1x.png", base),
        (
            "a2_ssaa4.png",
            RenderSettings {
                antialias: Antialias::Ssaa,
                ..base.with_samples(4)?
            },
        ),
        ("a2_msaa4.png", base.with_samples(4)?),
    ] {
        let frame = renderer.render(&scene, &settings)?;
        bar.inc(1);
        let path = out.join(name);
        frame.write_png(&path, settings.color)?;
        bar.suspend(|| {
            println!(
                "wrote {} ({} ms raster+shade)",
                path.display(),
                frame.times.raster_shade_ms.round()
            );
        });
    }
    bar.finish_and_clear();
    Ok(())
}
