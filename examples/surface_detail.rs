//! Bump mapping against displacement mapping on a sphere: the image pair of the README.
//!
//! ```text
//! cargo run --release --example surface_detail -- [--out DIR]
//! ```
//! Writes `DIR/bump_vs_displacement.png` (default `out/`): left the general bump
//! mapping, right displacement with dynamic tessellation (edges of at most 2 px), same height
//! map (a grid of round bumps), same light. The silhouette gives bump mapping away. Their
//! speed against error, with normal mapping and more tessellation levels, is
//! `nyquist report --only surface`.

use nyquist::geometry::Mesh;
use nyquist::math::glam::Vec3;
use nyquist::render::surface::{SurfaceSettings, bump_grid};
use nyquist::render::{
    Antialias, Camera, Frame, Material, RenderSettings, Renderer, Scene, Shader,
    write_png_atomically,
};
use nyquist::shade::Light;
use std::path::PathBuf;
use std::sync::Arc;

/// Each image's side.
const PAIR: u32 = 320;
const SCALE: f32 = 0.08;

fn scene() -> Result<(Scene, usize), Box<dyn std::error::Error>> {
    let camera = Camera::look_at(Vec3::new(0.0, 0.35, 3.1), Vec3::ZERO, Vec3::Y);
    let mut s = Scene::new(camera);
    s.background = Vec3::new(0.02, 0.02, 0.03);
    s.lights = vec![
        Light::ambient(Vec3::splat(0.05))?,
        Light::point(Vec3::new(4.0, 3.0, 4.0), Vec3::splat(30.0))?,
        Light::point(Vec3::new(-4.0, 1.0, -2.0), Vec3::splat(12.0))?,
    ];
    let mut m = Material::diffuse("bumpy", Vec3::new(0.75, 0.55, 0.35));
    m.ks = Vec3::splat(0.3);
    m.shininess = 40.0;
    m.height = Some(Arc::new(bump_grid(512, 256, 16, 8)?));
    m.bump.scale = SCALE;
    let bumpy = s.add_material(m);
    Ok((s, bumpy))
}

fn with_sphere(base: &Scene, material: usize) -> Result<Scene, Box<dyn std::error::Error>> {
    let mut s = base.clone();
    s.add_object(
        Arc::new(Mesh::uv_sphere(64, 32)?),
        nyquist::math::glam::Affine3A::IDENTITY,
        material,
    );
    Ok(s)
}

fn side_by_side(a: &Frame, b: &Frame) -> Vec<u8> {
    let (w, h) = (a.width as usize, a.height as usize);
    let (pa, pb) = (
        a.to_rgba8(Default::default()),
        b.to_rgba8(Default::default()),
    );
    let mut out = Vec::with_capacity(pa.len() * 2);
    for y in 0..h {
        out.extend_from_slice(&pa[y * w * 4..(y + 1) * w * 4]);
        out.extend_from_slice(&pb[y * w * 4..(y + 1) * w * 4]);
    }
    out
}

/// Bump mapping against displacement mapping on a sphere, as an image pair.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder the PNG is written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Args { out } = clap::Parser::parse();
    std::fs::create_dir_all(&out)?;
    let (base, bumpy) = scene()?;
    let bump_scene = with_sphere(&base, bumpy)?;
    let mut renderer = Renderer::new(0)?;
    let sized =
        |size: u32, shader, surface| -> Result<RenderSettings, Box<dyn std::error::Error>> {
            Ok(RenderSettings {
                shader,
                surface,
                antialias: Antialias::Ssaa,
                ..RenderSettings::new(size, size).with_samples(4)?
            })
        };
    let bump = renderer.render(
        &bump_scene,
        &sized(PAIR, Shader::Bump, SurfaceSettings::default())?,
    )?;
    let displaced = renderer.render(
        &bump_scene,
        &sized(PAIR, Shader::Displacement, SurfaceSettings::general(2.0))?,
    )?;
    let path = out.join("bump_vs_displacement.png");
    write_png_atomically(&path, PAIR * 2, PAIR, &side_by_side(&bump, &displaced))?;
    println!("wrote {}", path.display());
    if let Some(t) = displaced.plan.tessellation {
        println!(
            "displacement: {} -> {} triangles",
            t.triangles_before, t.triangles_after
        );
    }
    Ok(())
}
