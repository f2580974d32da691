//! The ambientCG `Bricks102` textures on a brick column, three ways: the
//! tangent-space normal map (`NormalGL`, OpenGL convention), general bump mapping from the
//! displacement map, and displacement mapping with dynamic tessellation. Normal and bump maps
//! shade the mortar but leave the column's outline smooth; displacement carves it.
//!
//! ```text
//! cargo run --release --example bricks -- [BRICKS_DIR] [OUT_DIR]
//! ```
//! `BRICKS_DIR` defaults to `../shared/data/textures/bricks102_ambientcg` (or the same under
//! `/work/shared/data`); when the textures are absent the example says which and exits without
//! rendering. Writes `OUT_DIR/bricks.png` (default `out`), the three panels left to right.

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

fn find(arg: Option<&str>) -> Option<PathBuf> {
    let candidates: Vec<PathBuf> = match arg {
        Some(a) => vec![PathBuf::from(a)],
        None => vec![
            PathBuf::from("../shared/data/textures/bricks102_ambientcg"),
            PathBuf::from("/work/shared/data/textures/bricks102_ambientcg"),
        ],
    };
    for dir in &candidates {
        if FILES.iter().all(|f| dir.join(f).is_file()) {
            return Some(dir.clone());
        }
    }
    eprintln!("bricks: skipped, the ambientCG Bricks102 textures were not found:");
    for dir in &candidates {
        for f in FILES {
            let p = dir.join(f);
            let state = if p.is_file() { "found" } else { "MISSING" };
            eprintln!("  {state:7} {}", p.display());
        }
    }
    eprintln!("Pass the folder holding them as the first argument.");
    None
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(dir) = find(args.first().map(String::as_str)) else {
        return Ok(());
    };
    let out = PathBuf::from(args.get(1).map_or("out", String::as_str));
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
        println!(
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
        panels.push(frame.to_rgba8(settings.color));
    }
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
