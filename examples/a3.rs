//! GAMES101 assignment 3: spot with the normal, phong, texture, bump and displacement shaders.
//!
//! The scene of `../shared/design.md`: 700x700, `spot_triangulated_good.obj` rotated 140 degrees
//! about Y and scaled 2.5; eye (0, 0, 10), fov 45, aspect 1, near 0.1, far 50; point lights at
//! (20, 20, 20) and (-20, 20, 0) of intensity 500, ambient 10; ka 0.005, ks 0.7937, p 150, kd
//! (148, 121, 92) / 255 or `spot_texture.png`; bump and displacement with `hmap.jpg`, kh 0.2,
//! kn 0.1, heights as the course takes them (the length of the RGB texel, 0..255 units).
//!
//! Besides the course's five images, `a3_bump_general.png` and `a3_displacement_general.png`
//! use nyquist's general variants (mesh tangent frames, filtered slopes; displacement as
//! geometry tessellated to 2 px edges) on the same height map read as luminance.
//!
//! Differences from the course's images, on purpose: nyquist clamps texture reads and samples
//! texel centres (the course's code reads without clamping and half a texel off), filters the
//! texture trilinearly unless `--filter` says otherwise, and shades in world space with the true eye position (the course shades
//! view-space points against lights given in the same numbers, i.e. lights and eye 10 units
//! further along +z). Colors are written without color management, as the course does.
//!
//! ```text
//! cargo run --release --example a3 -- [--spot DIR] [--out DIR] [--filter NAME] [--samples N]
//! ```
//! `--spot` defaults to `../shared/data/games101_a3/spot` (relative to the repository, or
//! `/work/shared/data/games101_a3/spot`); `--out` to `out/`. `--filter bilinear` reads the
//! texture as the course's bilinear lookup does (one bilinear fetch in the full-size image, no
//! pyramid); `--samples` renders with 2, 4, 8 or 16x MSAA instead of one sample per pixel.

mod common;

use nyquist::math::affine3;
use nyquist::math::glam::Vec3;
use nyquist::render::obj::load_obj;
use nyquist::render::{
    BumpParams, Camera, ColorMode, RenderSettings, Renderer, Scene, Shader, SurfaceSettings,
    TextureFilter,
};
use nyquist::shade::Light;
use nyquist::texture::{ColorSpace, HeightMap, HeightSource, Texture2D};
use std::path::PathBuf;
use std::sync::Arc;

const FILES: [&str; 3] = ["spot_triangulated_good.obj", "spot_texture.png", "hmap.jpg"];

/// GAMES101 assignment 3: spot with the normal, phong, texture, bump and displacement shaders.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder holding the spot model, its texture and hmap.jpg [default: the course's spot
    /// folder in the shared data].
    #[arg(long)]
    spot: Option<PathBuf>,
    /// Folder the PNGs are written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Texture filter of the texture shader: nearest, bilinear (the course's lookup),
    /// trilinear, aniso or ewa.
    #[arg(long, default_value = "trilinear", value_parser = parse_filter)]
    filter: TextureFilter,
    /// Samples per pixel (MSAA): 1, 2, 4, 8 or 16.
    #[arg(long, default_value_t = 1)]
    samples: u32,
}

fn parse_filter(name: &str) -> Result<TextureFilter, String> {
    TextureFilter::parse(name)
        .ok_or_else(|| format!("'{name}': expected nearest, bilinear, trilinear, aniso or ewa"))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = <Args as clap::Parser>::parse();
    let dir = match common::find_folder(
        args.spot.as_deref(),
        &[
            "../shared/data/games101_a3/spot",
            "/work/shared/data/games101_a3/spot",
        ],
        &FILES,
        "--spot",
    ) {
        Ok(d) => d,
        Err(msg) => {
            eprintln!("a3 needs the GAMES101 spot files, and did not find them:\n{msg}");
            std::process::exit(2);
        }
    };
    let out = args.out;
    std::fs::create_dir_all(&out)?;

    let model = load_obj(&dir.join(FILES[0]), ColorSpace::Linear)?;
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y).with_frustum(
        45f32.to_radians(),
        0.1,
        50.0,
    );
    let mut scene = Scene::new(camera);
    scene.background = Vec3::ZERO;
    scene.lights = vec![
        Light::ambient(Vec3::splat(10.0))?,
        Light::point(Vec3::new(20.0, 20.0, 20.0), Vec3::splat(500.0))?,
        Light::point(Vec3::new(-20.0, 20.0, 0.0), Vec3::splat(500.0))?,
    ];
    let texture = Arc::new(Texture2D::load(dir.join(FILES[1]), ColorSpace::Linear)?);
    let height = Arc::new(HeightMap::load(
        dir.join(FILES[2]),
        HeightSource::CourseRgbLength,
    )?);
    let transform = affine3::compose(&[
        affine3::rotation_y(140f32.to_radians()),
        affine3::uniform_scale(2.5),
    ]);
    let plain = {
        let mut m =
            nyquist::render::Material::diffuse("spot", Vec3::new(148.0, 121.0, 92.0) / 255.0);
        m.ka = Vec3::splat(0.005);
        m.ks = Vec3::splat(0.7937);
        m.shininess = 150.0;
        m.height = Some(height);
        m.bump = BumpParams {
            kh: 0.2,
            kn: 0.1,
            ..BumpParams::default()
        };
        m
    };
    let textured = plain.clone().with_kd_texture(texture);
    // The general variant reads the same file as heights in [0, 1] (luminance), displaced by
    // up to 0.02 object units (spot is about 1 unit across before the 2.5 scale).
    let general = {
        let mut m = plain.clone();
        m.height = Some(Arc::new(HeightMap::load(
            dir.join(FILES[2]),
            HeightSource::Luminance,
        )?));
        m.bump.scale = 0.02;
        m
    };
    let plain = scene.add_material(plain);
    let textured = scene.add_material(textured);
    let general = scene.add_material(general);
    let meshes: Vec<_> = model.meshes.into_iter().map(|(m, _)| Arc::new(m)).collect();

    let mut renderer = Renderer::new(0)?;
    let course = SurfaceSettings::course();
    let bar = common::bar(7, "a3");
    for (name, shader, material, surface) in [
        ("normal", Shader::Normal, plain, course),
        ("phong", Shader::BlinnPhong, plain, course),
        ("texture", Shader::BlinnPhong, textured, course),
        ("bump", Shader::Bump, plain, course),
        ("displacement", Shader::Displacement, plain, course),
        (
            "bump_general",
            Shader::Bump,
            general,
            SurfaceSettings::default(),
        ),
        (
            "displacement_general",
            Shader::Displacement,
            general,
            SurfaceSettings::general(2.0),
        ),
    ] {
        let mut s = scene.clone();
        for m in &meshes {
            s.add_object(m.clone(), transform, material);
        }
        let settings = RenderSettings {
            shader,
            color: ColorMode::Course,
            surface,
            filter: args.filter,
            ..RenderSettings::new(700, 700).with_samples(args.samples)?
        };
        let frame = renderer.render(&s, &settings)?;
        bar.inc(1);
        let path = out.join(format!("a3_{name}.png"));
        frame.write_png(&path, ColorMode::Course)?;
        bar.suspend(|| {
            println!(
                "wrote {} ({} triangles)",
                path.display(),
                frame.stats.submitted
            );
        });
    }
    bar.finish_and_clear();
    Ok(())
}
