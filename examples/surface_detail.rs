//! Bump mapping against displacement mapping on a sphere: the image pair of the README, and
//! the speed-against-error table of `crates/render/README.md`.
//!
//! ```text
//! cargo run --release --example surface_detail -- [--out DIR] [--table]
//! ```
//! Writes `DIR/bump_vs_displacement.png` (default `out/`): left the general bump
//! mapping, right displacement with dynamic tessellation (edges of at most 2 px), same height
//! map (a grid of round bumps), same light. The silhouette gives bump mapping away.
//!
//! With `--table`, also times bump (general and course), normal mapping (a normal map baked
//! from the same heights for the equator's frame) and displacement at several tessellation
//! levels, and measures each frame's error against displacement tessellated to sub-pixel
//! triangles (edges <= 0.5 px, 4x SSAA for all rows), printing a Markdown table.

mod common;

use nyquist::geometry::Mesh;
use nyquist::math::glam::Vec3;
use nyquist::render::surface::{SurfaceMethod, SurfaceSettings, bump_grid};
use nyquist::render::{
    Antialias, Camera, Frame, Material, RenderSettings, Renderer, Scene, Shader,
    write_png_atomically,
};
use nyquist::shade::Light;
use nyquist::texture::surface::{NormalMapConvention, bake_normal_map};
use nyquist::texture::{Texture2D, WrapMode};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// The table's frame size; the image pair is `PAIR x PAIR` per side.
const SIZE: u32 = 384;
const PAIR: u32 = 320;
const SCALE: f32 = 0.08;

fn scene() -> Result<(Scene, usize, usize), Box<dyn std::error::Error>> {
    let camera = Camera::look_at(Vec3::new(0.0, 0.35, 3.1), Vec3::ZERO, Vec3::Y);
    let mut s = Scene::new(camera);
    s.background = Vec3::new(0.02, 0.02, 0.03);
    s.lights = vec![
        Light::ambient(Vec3::splat(0.05))?,
        Light::point(Vec3::new(4.0, 3.0, 4.0), Vec3::splat(30.0))?,
        Light::point(Vec3::new(-4.0, 1.0, -2.0), Vec3::splat(12.0))?,
    ];
    let heights = Arc::new(bump_grid(512, 256, 16, 8)?);
    let mut m = Material::diffuse("bumpy", Vec3::new(0.75, 0.55, 0.35));
    m.ks = Vec3::splat(0.3);
    m.shininess = 40.0;
    m.height = Some(heights.clone());
    m.bump.scale = SCALE;
    // The normal map the same heights give on the equator's frame: |dP/du| = 2 pi, |dP/dv| = pi.
    let mut mapped = m.clone();
    mapped.height = None;
    mapped.normal_convention = NormalMapConvention::OpenGl;
    mapped.normal_texture = Some(Arc::new(Texture2D::new(bake_normal_map(
        &heights,
        WrapMode::Repeat,
        SCALE,
        std::f32::consts::TAU,
        std::f32::consts::PI,
        NormalMapConvention::OpenGl,
    ))));
    let bumpy = s.add_material(m);
    let normal_mapped = s.add_material(mapped);
    Ok((s, bumpy, normal_mapped))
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

/// RMSE, PSNR (dB, peak 1) and max absolute error in linear RGB over all pixels, and the RMSE
/// over the interior (pixels both frames cover completely), which leaves the silhouette out.
fn error(a: &Frame, reference: &Frame) -> (f64, f64, f64, f64) {
    let (mut sum, mut max, mut inner, mut n_inner) = (0.0f64, 0.0f64, 0.0f64, 0usize);
    for (p, q) in a.pixels.iter().zip(&reference.pixels) {
        let interior = p[3] == 1.0 && q[3] == 1.0;
        for c in 0..3 {
            let d = f64::from((p[c] - q[c]).abs());
            sum += d * d;
            max = max.max(d);
            if interior {
                inner += d * d;
                n_inner += 1;
            }
        }
    }
    let rmse = (sum / (a.pixels.len() * 3) as f64).sqrt();
    let inner = (inner / n_inner.max(1) as f64).sqrt();
    (rmse, -20.0 * rmse.log10(), max, inner)
}

/// Bump mapping against displacement mapping on a sphere: an image pair, and with `--table`
/// a table of speed against error.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder the PNG is written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also time every method and measure its error against a finely tessellated reference.
    #[arg(long)]
    table: bool,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Args { out, table } = clap::Parser::parse();
    std::fs::create_dir_all(&out)?;
    let (base, bumpy, normal_mapped) = scene()?;
    let bump_scene = with_sphere(&base, bumpy)?;
    let normal_scene = with_sphere(&base, normal_mapped)?;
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
    let settings = |shader, surface| sized(SIZE, shader, surface);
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
    if !table {
        return Ok(());
    }

    let reference_settings = settings(Shader::Displacement, SurfaceSettings::general(0.5))?;
    // The reference first, then three frames of each row (the rows are counted below).
    let bar = common::bar(1, "surface_detail");
    let reference = renderer.render(&bump_scene, &reference_settings)?;
    bar.inc(1);
    let course = SurfaceSettings {
        method: SurfaceMethod::Course,
        ..SurfaceSettings::default()
    };
    let mut rows: Vec<(String, &Scene, RenderSettings)> = vec![
        (
            "bump, general (filtered slopes, mesh frame)".into(),
            &bump_scene,
            settings(Shader::Bump, SurfaceSettings::default())?,
        ),
        (
            "bump, course (kh kn forward differences)".into(),
            &bump_scene,
            settings(Shader::Bump, course)?,
        ),
        (
            "normal map (baked for the equator's frame)".into(),
            &normal_scene,
            settings(Shader::BlinnPhong, SurfaceSettings::default())?,
        ),
    ];
    for px in [32.0, 16.0, 8.0, 4.0, 2.0, 1.0] {
        rows.push((
            format!("displacement, edges <= {px} px"),
            &bump_scene,
            settings(Shader::Displacement, SurfaceSettings::general(px))?,
        ));
    }
    bar.set_length(1 + 3 * rows.len() as u64);
    let mut lines = vec![format!(
        "reference: displacement, edges <= 0.5 px ({} triangles), {SIZE}x{SIZE}, 4x SSAA, {} threads",
        reference.stats.submitted,
        renderer.threads()
    )];
    lines.push(
        "| method | triangles | frame ms (median of 3) | of which tessellation + displacement | RMSE | PSNR dB | max | interior RMSE |"
            .to_owned(),
    );
    lines.push("|---|---|---|---|---|---|---|---|".to_owned());
    for (name, scene, s) in rows {
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..3 {
            let t = Instant::now();
            let f = renderer.render(scene, &s)?;
            times.push((t.elapsed().as_secs_f64() * 1e3, f.times.prepare_ms));
            last = Some(f);
            bar.inc(1);
        }
        times.sort_by(|a, b| a.0.total_cmp(&b.0));
        let f = last.expect("three frames");
        let (rmse, psnr, max, inner) = error(&f, &reference);
        lines.push(format!(
            "| {name} | {} | {:.1} | {:.1} | {rmse:.4} | {psnr:.1} | {max:.3} | {inner:.4} |",
            f.stats.submitted, times[1].0, times[1].1
        ));
    }
    bar.finish_and_clear();
    println!("{}", lines.join("\n"));
    Ok(())
}
