//! GAMES101 assignment 1: the rotating triangle, and rotation about any axis.
//!
//! The scene of `../shared/design.md`: 700x700, eye (0, 0, 5), the triangle (2, 0, -2),
//! (0, 2, -2), (-2, 0, -2) rotated about Z (or any axis) by an angle in degrees, perspective with
//! a 45-degree field of view, aspect 1, near 0.1, far 50. nyquist fills the triangle (unlit,
//! white) where the course draws its three edges with Bresenham lines.
//!
//! ```text
//! cargo run --release --example a1 -- [ANGLE_DEG] [AXIS_X,AXIS_Y,AXIS_Z] [OUT_DIR]
//! ```
//! Writes `OUT_DIR/a1_<angle>.png` (default `./out/`), and with the default arguments a strip of
//! frames at 0, 30, 60 and 90 degrees about Z and about (1, 1, 0).

use nyquist::geometry::Mesh;
use nyquist::math::affine3;
use nyquist::math::glam::{Affine3A, Vec3};
use nyquist::render::{Camera, ColorMode, Material, RenderSettings, Renderer, Scene, Shader};
use std::path::PathBuf;
use std::sync::Arc;

fn scene(rotation: Affine3A) -> Result<Scene, Box<dyn std::error::Error>> {
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, 0.0), Vec3::Y)
        .with_frustum(45f32.to_radians(), 0.1, 50.0);
    let mut s = Scene::new(camera);
    s.background = Vec3::ZERO;
    let m = s.add_material(Material::diffuse("white", Vec3::ONE));
    let tri = Mesh::new(
        vec![
            Vec3::new(2.0, 0.0, -2.0),
            Vec3::new(0.0, 2.0, -2.0),
            Vec3::new(-2.0, 0.0, -2.0),
        ],
        vec![[0, 1, 2]],
    )?;
    s.add_object(Arc::new(tri), rotation, m);
    Ok(s)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = PathBuf::from(args.get(2).map_or("out", String::as_str));
    std::fs::create_dir_all(&out)?;
    let settings = RenderSettings {
        shader: Shader::Unlit,
        color: ColorMode::Course,
        ..RenderSettings::new(700, 700).with_samples(4)?
    };
    let mut renderer = Renderer::new(0)?;
    let axis = match args.get(1) {
        Some(a) => {
            let v: Vec<f32> = a
                .split(',')
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|e| format!("axis '{a}': expected x,y,z ({e})"))?;
            if v.len() != 3 {
                return Err(format!("axis '{a}': expected x,y,z").into());
            }
            Some(Vec3::new(v[0], v[1], v[2]))
        }
        None => None,
    };
    let runs: Vec<(f32, Option<Vec3>)> = match args.first() {
        Some(a) => {
            let deg = a
                .parse()
                .map_err(|e| format!("angle '{a}': expected degrees ({e})"))?;
            vec![(deg, axis)]
        }
        None => [0.0, 30.0, 60.0, 90.0]
            .into_iter()
            .flat_map(|d| [(d, None), (d, Some(Vec3::new(1.0, 1.0, 0.0)))])
            .collect(),
    };
    for (deg, axis) in runs {
        let rotation = match axis {
            None => affine3::rotation_z(deg.to_radians()),
            Some(a) => affine3::rotation_axis(a, deg.to_radians())
                .ok_or_else(|| format!("axis {a} has no direction"))?,
        };
        let frame = renderer.render(&scene(rotation)?, &settings)?;
        let name = match axis {
            None => format!("a1_z_{deg}.png"),
            Some(a) => format!("a1_axis_{}_{}_{}_{deg}.png", a.x, a.y, a.z),
        };
        let path = out.join(name);
        frame.write_png(&path, settings.color)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
