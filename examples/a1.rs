//! GAMES101 assignment 1: the rotating triangle as the course draws it, a wireframe, and
//! rotation about any axis.
//!
//! The scene of `../shared/design.md`: 700x700, eye (0, 0, 5), the triangle (2, 0, -2),
//! (0, 2, -2), (-2, 0, -2) rotated about Z (or any axis) by an angle in degrees, perspective with
//! a 45-degree field of view, aspect 1, near 0.1, far 50. As in the course, each vertex goes
//! through the model, view and projection matrices, the divide and the viewport, and the three
//! edges are rasterized as lines (nyquist-raster's `line` module), white on black.
//!
//! ```text
//! cargo run --release --example a1 -- [--angle DEG] [--axis X,Y,Z] [--out DIR]
//!     [--mode wire|bresenham|wu|fill] [--size N]
//! ```
//! Modes: `wire` (default) draws the edges by the exact subpixel rule from the projected
//! endpoints; `bresenham` rounds the endpoints to their pixels first and draws the course's
//! integer Bresenham lines (both ends included); `wu` draws Xiaolin Wu's antialiased lines;
//! `fill` renders the filled triangle with the renderer (4x MSAA). `--size` changes the
//! 700-pixel square. Writes `DIR/a1_<axis>_<angle>_<mode>.png` (default `out/`), and with
//! no angle a strip of frames at 0, 30, 60 and 90 degrees about Z and about (1, 1, 0).

mod common;

use nyquist::geometry::Mesh;
use nyquist::math::affine3;
use nyquist::math::glam::{Affine3A, Mat4, Vec3, Vec4};
use nyquist::raster::PixelRect;
use nyquist::raster::line::{bresenham_clipped, draw_lines, wu_line};
use nyquist::render::{
    Camera, ColorMode, Material, RenderSettings, Renderer, Scene, Shader, write_png_atomically,
};
use std::path::PathBuf;
use std::sync::Arc;

const TRIANGLE: [Vec3; 3] = [
    Vec3::new(2.0, 0.0, -2.0),
    Vec3::new(0.0, 2.0, -2.0),
    Vec3::new(-2.0, 0.0, -2.0),
];

/// How a frame is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Lines(Lines),
    Fill,
}

/// Which line rule draws the edges.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Lines {
    Wire,
    Bresenham,
    Wu,
}

/// The `--mode` choices.
#[derive(Clone, Copy, Debug, PartialEq, clap::ValueEnum)]
enum ModeArg {
    /// The edges by the exact subpixel rule from the projected endpoints.
    Wire,
    /// Endpoints rounded to pixels, the course's integer Bresenham lines.
    Bresenham,
    /// Xiaolin Wu's antialiased lines.
    Wu,
    /// The filled triangle, rendered with 4x MSAA.
    Fill,
}

/// GAMES101 assignment 1: the rotating triangle, as lines or filled.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Rotation angle in degrees; without it, a strip of frames at 0, 30, 60 and 90 degrees
    /// about Z and about (1, 1, 0).
    #[arg(long, allow_negative_numbers = true)]
    angle: Option<f32>,
    /// Rotation axis as x,y,z, for `--angle` (default Z).
    #[arg(long, value_parser = parse_axis)]
    axis: Option<Vec3>,
    /// How the triangle is drawn.
    #[arg(long, value_enum, default_value_t = ModeArg::Wire)]
    mode: ModeArg,
    /// Width and height of the square image, in pixels.
    #[arg(long, default_value_t = 700, value_parser = clap::value_parser!(u32).range(1..=16384))]
    size: u32,
    /// Folder the PNGs are written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

fn parse_axis(a: &str) -> Result<Vec3, String> {
    let v: Vec<f32> = a
        .split(',')
        .map(|c| c.trim().parse())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("expected x,y,z ({e})"))?;
    match v[..] {
        [x, y, z] => Ok(Vec3::new(x, y, z)),
        _ => Err("expected three numbers x,y,z".to_owned()),
    }
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).with_frustum(
        45f32.to_radians(),
        0.1,
        50.0,
    )
}

fn scene(rotation: Affine3A) -> Result<Scene, Box<dyn std::error::Error>> {
    let mut s = Scene::new(camera());
    s.background = Vec3::ZERO;
    let m = s.add_material(Material::diffuse("white", Vec3::ONE));
    s.add_object(
        Arc::new(Mesh::new(TRIANGLE.to_vec(), vec![[0, 1, 2]])?),
        rotation,
        m,
    );
    Ok(s)
}

/// The edge from `a` to `b` (clip space, depth in `[0, w]`) cut to the near plane `z >= 0`,
/// then divided and mapped to window pixels (y down): `[x, y, z/w]` per end, or nothing when
/// the edge lies wholly in front of the near plane.
fn edge_to_window(a: Vec4, b: Vec4, size: f32) -> Option<[[f32; 3]; 2]> {
    let (a, b) = match (a.z >= 0.0, b.z >= 0.0) {
        (true, true) => (a, b),
        (false, false) => return None,
        (true, false) => (a, a + (b - a) * (a.z / (a.z - b.z))),
        (false, true) => (b + (a - b) * (b.z / (b.z - a.z)), b),
    };
    let window = |c: Vec4| {
        let n = c.truncate() / c.w;
        [(n.x + 1.0) * 0.5 * size, (1.0 - n.y) * 0.5 * size, n.z]
    };
    Some([window(a), window(b)])
}

/// The three edges of the rotated triangle in window space, as the course's pipeline gives them.
fn wireframe_edges(
    rotation: Affine3A,
    size: u32,
) -> Result<Vec<[[f32; 3]; 2]>, Box<dyn std::error::Error>> {
    let cam = camera();
    let mvp = cam.projection(1.0, false)? * Mat4::from(cam.view()?) * Mat4::from(rotation);
    let clip = TRIANGLE.map(|p| mvp * p.extend(1.0));
    Ok([(0, 1), (1, 2), (2, 0)]
        .into_iter()
        .filter_map(|(i, j)| edge_to_window(clip[i], clip[j], size as f32))
        .collect())
}

/// Rasterize the wireframe into an RGBA8 image.
fn draw_wireframe(edges: &[[[f32; 3]; 2]], size: u32, lines: Lines) -> Vec<u8> {
    let n = size as usize;
    let mut grey = vec![0f32; n * n];
    let rect = PixelRect::new(0, 0, size as i32, size as i32);
    let mut rejected = 0;
    match lines {
        Lines::Wire => {
            rejected = draw_lines(edges.iter().copied(), rect, |p| {
                grey[p.y as usize * n + p.x as usize] = 1.0;
            })
            .rejected;
        }
        Lines::Bresenham => {
            // The course's draw_line: integer endpoints (the pixel holding each end).
            let pixel = |p: [f32; 3]| (p[0].floor() as i32, p[1].floor() as i32);
            for [a, b] in edges {
                if !(a.iter().chain(b).all(|v| v.is_finite() && v.abs() < 1e9)) {
                    rejected += 1;
                    continue;
                }
                for (x, y) in bresenham_clipped(pixel(*a), pixel(*b), rect) {
                    grey[y as usize * n + x as usize] = 1.0;
                }
            }
        }
        Lines::Wu => {
            for [a, b] in edges {
                match wu_line([a[0], a[1]], [b[0], b[1]], rect) {
                    Ok(pixels) => {
                        for p in pixels {
                            let g = &mut grey[p.y as usize * n + p.x as usize];
                            *g = g.max(p.coverage);
                        }
                    }
                    Err(_) => rejected += 1,
                }
            }
        }
    }
    if rejected > 0 {
        eprintln!("{rejected} edge(s) rejected: an endpoint projected beyond the line range");
    }
    // Coverage is linear light; the PNG stores sRGB (the course writes its 0..255 as is, which
    // only differs for Wu's partial pixels).
    grey.iter()
        .flat_map(|&g| {
            let v =
                (nyquist::texture::format::linear_to_srgb(g.clamp(0.0, 1.0)) * 255.0).round() as u8;
            [v, v, v, 255]
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = <Args as clap::Parser>::parse();
    let mode = match args.mode {
        ModeArg::Wire => Mode::Lines(Lines::Wire),
        ModeArg::Bresenham => Mode::Lines(Lines::Bresenham),
        ModeArg::Wu => Mode::Lines(Lines::Wu),
        ModeArg::Fill => Mode::Fill,
    };
    let size = args.size;
    let out = args.out;
    std::fs::create_dir_all(&out)?;
    let runs: Vec<(f32, Option<Vec3>)> = match args.angle {
        Some(deg) => vec![(deg, args.axis)],
        None => [0.0, 30.0, 60.0, 90.0]
            .into_iter()
            .flat_map(|d| [(d, None), (d, Some(Vec3::new(1.0, 1.0, 0.0)))])
            .collect(),
    };
    let settings = RenderSettings {
        shader: Shader::Unlit,
        color: ColorMode::Course,
        ..RenderSettings::new(size, size).with_samples(4)?
    };
    let mut renderer = Renderer::new(0)?;
    let tag = match mode {
        Mode::Lines(Lines::Wire) => "wire",
        Mode::Lines(Lines::Bresenham) => "bresenham",
        Mode::Lines(Lines::Wu) => "wu",
        Mode::Fill => "fill",
    };
    let bar = common::bar(runs.len(), "a1");
    for (deg, axis) in runs {
        bar.inc(1);
        let rotation = match axis {
            None => affine3::rotation_z(deg.to_radians()),
            Some(a) => affine3::rotation_axis(a, deg.to_radians())
                .ok_or_else(|| format!("axis {a} has no direction"))?,
        };
        let name = match axis {
            None => format!("a1_z_{deg}_{tag}.png"),
            Some(a) => format!("a1_axis_{}_{}_{}_{deg}_{tag}.png", a.x, a.y, a.z),
        };
        let path = out.join(name);
        match mode {
            Mode::Fill => {
                let frame = renderer.render(&scene(rotation)?, &settings)?;
                frame.write_png(&path, settings.color)?;
            }
            Mode::Lines(lines) => {
                let edges = wireframe_edges(rotation, size)?;
                let rgba = draw_wireframe(&edges, size, lines);
                write_png_atomically(&path, size, size, &rgba)?;
            }
        }
        bar.suspend(|| println!("wrote {}", path.display()));
    }
    bar.finish_and_clear();
    Ok(())
}
