//! The ambientCG `Bricks102` textures on a brick column, three ways: the
//! tangent-space normal map (`NormalGL`, OpenGL convention), general bump mapping from the
//! displacement map, and displacement mapping with dynamic tessellation. Normal and bump maps
//! shade the mortar but leave the column's outline smooth; displacement carves it.
//!
//! ```text
//! cargo run --release --example bricks -- [--textures DIR] [--out DIR]
//! ```
//! `--textures` defaults to `../shared/data/textures/bricks102_ambientcg` (or the same under
//! `/work/shared/data`); when the textures are absent the example says which and exits without
//! rendering. Writes `DIR/bricks.png` (`--out`, default `out/`), the three panels left to right.

mod common;

use nyquist::geometry::Mesh;
use nyquist::math::affine3;
use nyquist::math::glam::Vec3;
use nyquist::render::surface::SurfaceSettings;
use nyquist::render::{
    Camera, Material, RenderSettings, Renderer, Scene, Shader, write_png_atomically,
};
use nyquist::shade::Light;
use nyquist::texture::surface::NormalMapConvention;
use nyquist::texture::{ColorSpace, HeightMap, HeightSource, Texture2D};
use std::path::PathBuf;
use std::sync::Arc;

const FILES: [&str; 3] = [
    "Bricks102_1K-JPG_Color.jpg",
    "Bricks102_1K-JPG_NormalGL.jpg",
    "Bricks102_1K-JPG_Displacement.jpg",
];
const W: u32 = 320;
const H: u32 = 240;

/// The ambientCG bricks on a column: normal map, bump and displacement side by side.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder holding the three 1K JPEGs of ambientCG's Bricks102 (colour, OpenGL normals,
    /// displacement) [default: the bricks folder in the shared data].
    #[arg(long)]
    textures: Option<PathBuf>,
    /// Folder the PNG is written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = <Args as clap::Parser>::parse();
    let dir = match common::find_folder(
        args.textures.as_deref(),
        &[
            "../shared/data/textures/bricks102_ambientcg",
            "/work/shared/data/textures/bricks102_ambientcg",
        ],
        &FILES,
        "--textures",
    ) {
        Ok(dir) => dir,
        Err(msg) => {
            eprintln!("bricks: skipped, the ambientCG Bricks102 textures were not found:\n{msg}");
            return Ok(());
        }
    };
    let out = args.out;
    std::fs::create_dir_all(&out)?;

    let color = Arc::new(Texture2D::load(dir.join(FILES[0]), ColorSpace::Srgb)?);
    let normal = Arc::new(Texture2D::load(dir.join(FILES[1]), ColorSpace::Linear)?);
    let height = Arc::new(HeightMap::load(
        dir.join(FILES[2]),
        HeightSource::Luminance,
    )?);

    let camera = Camera::look_at(Vec3::new(0.0, 1.3, 3.6), Vec3::new(0.0, -0.1, 0.0), Vec3::Y);
    let mut scene = Scene::new(camera);
    scene.lights = vec![
        Light::ambient(Vec3::splat(0.04))?,
        Light::point(Vec3::new(1.5, 2.5, 2.5), Vec3::splat(14.0))?,
    ];
    let mut base = Material::diffuse("bricks", Vec3::ONE).with_kd_texture(color);
    base.ks = Vec3::splat(0.05);
    base.shininess = 16.0;
    base.bump.scale = 0.08;
    let mut mapped = base.clone();
    mapped.normal_texture = Some(normal);
    mapped.normal_convention = NormalMapConvention::OpenGl;
    let mut heights = base;
    heights.height = Some(height);
    let mapped = scene.add_material(mapped);
    let heights = scene.add_material(heights);
    // A brick column: the texture once around a cylinder of radius 0.8 and height 2 (u around,
    // v up), so its left and right outlines show what each method does to a silhouette.
    let wall = affine3::rotation_y(0.3);
    let mesh = Arc::new(Mesh::cylinder(48, 0.8, 2.0)?);

    let mut renderer = Renderer::new(0)?;
    let mut panels = Vec::new();
    let bar = common::bar(3, "bricks");
    for (name, shader, material) in [
        ("normal map", Shader::BlinnPhong, mapped),
        ("bump", Shader::Bump, heights),
        ("displacement", Shader::Displacement, heights),
    ] {
        let mut s = scene.clone();
        s.add_object(mesh.clone(), wall, material);
        let settings = RenderSettings {
            shader,
            surface: SurfaceSettings::general(2.0),
            ..RenderSettings::new(W, H).with_samples(4)?
        };
        let frame = renderer.render(&s, &settings)?;
        bar.inc(1);
        let line = format!(
            "{name}: {} triangles, {:.0} ms{}",
            frame.stats.submitted,
            frame.times.prepare_ms
                + frame.times.vertex_ms
                + frame.times.clip_ms
                + frame.times.raster_shade_ms,
            frame
                .plan
                .tessellation
                .map(|t| format!(
                    " (tessellated {} -> {} triangles)",
                    t.triangles_before, t.triangles_after
                ))
                .unwrap_or_default()
        );
        bar.suspend(|| println!("{line}"));
        panels.push(frame.to_rgba8(settings.color));
    }
    bar.finish_and_clear();
    let mut rgba = Vec::with_capacity(panels.len() * panels[0].len());
    let row = W as usize * 4;
    for y in 0..H as usize {
        for p in &panels {
            rgba.extend_from_slice(&p[y * row..(y + 1) * row]);
        }
    }
    let path = out.join("bricks.png");
    write_png_atomically(&path, W * panels.len() as u32, H, &rgba)?;
    println!("wrote {}", path.display());
    Ok(())
}
