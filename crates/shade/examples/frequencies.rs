//! A low-poly sphere (an icosahedron subdivided once: 80 triangles) in flat, Gouraud and Phong
//! shading side by side, written as a binary PPM.
//!
//! The rasterizer is another crate, so this example finds each pixel's triangle and its
//! barycentric weights by casting a ray through the pixel centre against all triangles
//! (Moller-Trumbore); the weights of a ray cast are exact, so no perspective correction is
//! needed. Everything else is the renderer's path: [`ShadingFrequency::prepare`] once per
//! triangle, [`TriangleShading::shade`] per pixel.
//!
//! ```sh
//! cargo run --release -p nyquist-shade --example frequencies -- [--out FILE.ppm] [--srgb]
//! ```
//!
//! Writes `nyquist-shade-frequencies.ppm` in the system's temporary folder unless `--out` names
//! another file. Without `--srgb` the linear values are written as is (the course's
//! convention).

use std::io::Write;

use nyquist_shade::color::{Encoding, to_rgb8};
use nyquist_shade::glam::Vec3;
use nyquist_shade::{
    Light, LightSet, Material, ShadingFrequency, ShadingTriangle, TriangleShading,
};

const PANEL: usize = 256;
const BACKGROUND: [u8; 3] = [0x20, 0x20, 0x28];

/// The icosahedron, subdivided once and pushed onto the unit sphere; counter-clockwise
/// triangles seen from outside, vertex normal = vertex position.
fn icosphere() -> Vec<ShadingTriangle> {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let v = [
        Vec3::new(-1.0, t, 0.0),
        Vec3::new(1.0, t, 0.0),
        Vec3::new(-1.0, -t, 0.0),
        Vec3::new(1.0, -t, 0.0),
        Vec3::new(0.0, -1.0, t),
        Vec3::new(0.0, 1.0, t),
        Vec3::new(0.0, -1.0, -t),
        Vec3::new(0.0, 1.0, -t),
        Vec3::new(t, 0.0, -1.0),
        Vec3::new(t, 0.0, 1.0),
        Vec3::new(-t, 0.0, -1.0),
        Vec3::new(-t, 0.0, 1.0),
    ]
    .map(Vec3::normalize);
    let faces: [[usize; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut out = Vec::new();
    for [i, j, k] in faces {
        let (a, b, c) = (v[i], v[j], v[k]);
        let (ab, bc, ca) = (
            (a + b).normalize(),
            (b + c).normalize(),
            (c + a).normalize(),
        );
        for positions in [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]] {
            out.push(ShadingTriangle {
                positions,
                normals: positions,
            });
        }
    }
    out
}

/// Moller-Trumbore: the distance along the ray and the barycentric weights of the hit.
fn intersect(origin: Vec3, dir: Vec3, tri: &ShadingTriangle) -> Option<(f32, Vec3)> {
    let [a, b, c] = tri.positions;
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv_det = 1.0 / det;
    let s = origin - a;
    let u = s.dot(p) * inv_det;
    let q = s.cross(e1);
    let v = dir.dot(q) * inv_det;
    let t = e2.dot(q) * inv_det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some((t, Vec3::new(1.0 - u - v, u, v)))
}

/// A low-poly sphere in flat, Gouraud and Phong shading side by side, as a binary PPM.
#[derive(clap::Parser, Debug)]
struct Args {
    /// The PPM file to write [default: nyquist-shade-frequencies.ppm in the temporary folder].
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Encode the output as sRGB (otherwise linear values are written as they are).
    #[arg(long)]
    srgb: bool,
}

fn main() -> std::io::Result<()> {
    let args = <Args as clap::Parser>::parse();
    let encoding = if args.srgb {
        Encoding::Srgb
    } else {
        Encoding::Linear
    };
    let out_path = args
        .out
        .unwrap_or_else(|| std::env::temp_dir().join("nyquist-shade-frequencies.ppm"));

    let material = Material::new(
        Vec3::new(0.9, 0.45, 0.15),
        Vec3::new(0.9, 0.45, 0.15),
        Vec3::splat(0.6),
        60.0,
    )
    .expect("valid material");
    let lights = LightSet::new(&[
        Light::ambient(Vec3::splat(0.08)).expect("valid light"),
        Light::point(Vec3::new(2.0, 2.0, 3.0), Vec3::splat(12.0)).expect("valid light"),
    ]);
    let eye = Vec3::new(0.0, 0.0, 3.2);
    let tan_half = (40f32.to_radians() / 2.0).tan();
    let triangles = icosphere();

    let frequencies = [
        ShadingFrequency::Flat,
        ShadingFrequency::Gouraud,
        ShadingFrequency::Phong,
    ];
    let width = PANEL * frequencies.len();
    let mut pixels = vec![BACKGROUND; width * PANEL];
    for (panel, frequency) in frequencies.into_iter().enumerate() {
        // Per-triangle work, once.
        let prepared: Vec<TriangleShading> = triangles
            .iter()
            .map(|tri| frequency.prepare(&material, &lights, eye, tri))
            .collect();
        for j in 0..PANEL {
            for i in 0..PANEL {
                let x = ((i as f32 + 0.5) / PANEL as f32) * 2.0 - 1.0;
                let y = 1.0 - ((j as f32 + 0.5) / PANEL as f32) * 2.0;
                let dir = Vec3::new(x * tan_half, y * tan_half, -1.0).normalize();
                let nearest = triangles
                    .iter()
                    .zip(&prepared)
                    .filter_map(|(tri, prep)| intersect(eye, dir, tri).map(|(t, b)| (t, b, prep)))
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                if let Some((_, bary, prep)) = nearest {
                    let color = prep.shade(&material, &lights, eye, bary);
                    pixels[j * width + panel * PANEL + i] = to_rgb8(color, encoding);
                }
            }
        }
    }

    let mut file = std::io::BufWriter::new(std::fs::File::create(&out_path)?);
    write!(file, "P6\n{width} {PANEL}\n255\n")?;
    for p in &pixels {
        file.write_all(p)?;
    }
    file.flush()?;
    let encoding = match encoding {
        Encoding::Srgb => "sRGB",
        Encoding::Linear => "linear",
    };
    println!(
        "wrote {} ({width} x {PANEL}: flat | Gouraud | Phong, {encoding})",
        out_path.display()
    );
    Ok(())
}
