//! Aliasing made visible: a zone plate sampled at several rates, by point sampling and by
//! "blur, then sample" (a Gaussian prefilter on a 5x finer grid, then one sample per pixel),
//! each written with its magnitude spectrum.
//!
//! ```text
//! cargo run --release -p nyquist-texture --example zone_plate_spectra -- [--out DIR]
//! ```
//!
//! The zone plate is `0.5 + 0.5 cos(a r^2)` on the square [-1, 1]^2, `a = 128 pi`, so its local
//! frequency `a r / pi` grows linearly to 128 cycles per unit at r = 1. An image of n pixels across
//! has n/2 pixels per unit and a Nyquist limit of n/4 cycles per unit: point-sampled, everything
//! beyond r = n / 512 folds back as false rings, whose spectrum shows as copies of the ring
//! spectrum centred on the sampling frequencies, overlapping the true one. The prefiltered
//! images keep a grey disc there instead, and their spectra stop at the Nyquist limit.
//! For each n it prints the RMSE of both against a reference (a 15x finer grid, then the same
//! prefilter), the alias-free answer.

use nyquist_math::glam::Vec4;
use nyquist_texture::convolve::{Boundary, Separable, convolve_image_separable};
use nyquist_texture::spectrum::Spectrum;
use nyquist_texture::{Image2D, TexelFormat};
use std::path::PathBuf;

/// The continuous zone plate at (x, y) in [-1, 1]^2.
fn zone_plate(x: f32, y: f32) -> f32 {
    let a = 128.0 * std::f32::consts::PI;
    0.5 + 0.5 * (a * (x * x + y * y)).cos()
}

/// Point samples at the centres of an n x n grid over [-1, 1]^2.
fn point_sampled(n: u32) -> Image2D {
    Image2D::from_fn(n, n, TexelFormat::Rgba32F, |i, j| {
        let to_unit = |k: u32| 2.0 * (k as f32 + 0.5) / n as f32 - 1.0;
        let v = zone_plate(to_unit(i), to_unit(j));
        Vec4::new(v, v, v, 1.0)
    })
    .expect("n > 0")
}

/// Blur, then sample: the plate on a `fine`-times finer grid (odd, so every coarse pixel centre
/// is a fine sample), a Gaussian of sigma 0.6 coarse pixels, then the fine samples at the coarse
/// centres. sigma = 0.6 pixel attenuates the Nyquist frequency to exp(-2 pi^2 0.36 / 4) = 17%.
fn prefiltered(n: u32, fine: u32) -> Image2D {
    let big = point_sampled(n * fine);
    let blur = Separable::gaussian(0.6 * fine as f32).expect("valid sigma");
    let blurred = convolve_image_separable(&big, &blur, Boundary::Mirror);
    let half = fine / 2;
    Image2D::from_fn(n, n, TexelFormat::Rgba32F, |i, j| {
        blurred.fetch(i * fine + half, j * fine + half)
    })
    .expect("n > 0")
}

fn rmse(a: &Image2D, b: &Image2D) -> f32 {
    let (a, b) = (a.to_linear(), b.to_linear());
    let sum: f32 = a.iter().zip(&b).map(|(x, y)| (x.x - y.x).powi(2)).sum();
    (sum / a.len() as f32).sqrt()
}

/// A zone plate point-sampled and prefiltered at several sizes, with the spectra, and the
/// RMSE of each as a table.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder the images and spectra are written to (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = <Args as clap::Parser>::parse().out;
    std::fs::create_dir_all(&out)?;
    let sizes = [512u32, 256, 128, 64];
    let bar = indicatif::ProgressBar::new(sizes.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}, {elapsed}")?
            .progress_chars("=> "),
    );
    bar.set_message("zone plates");
    let mut table = vec![
        "| pixels across | aliasing starts at r | RMSE point | RMSE prefiltered |".to_owned(),
        "|---:|---:|---:|---:|".to_owned(),
    ];
    for n in sizes {
        let point = point_sampled(n);
        let filtered = prefiltered(n, 5);
        let reference = prefiltered(n, 15);
        for (name, img) in [("point", &point), ("prefiltered", &filtered)] {
            img.save(out.join(format!("zone_{n}_{name}.png")))?;
            Spectrum::of_image(img)
                .to_image(4.0)
                .save(out.join(format!("zone_{n}_{name}_spectrum.png")))?;
        }
        table.push(format!(
            "| {n} | {:.3} | {:.4} | {:.4} |",
            n as f32 / 512.0,
            rmse(&point, &reference),
            rmse(&filtered, &reference)
        ));
        bar.inc(1);
    }
    bar.finish_and_clear();
    println!("{}", table.join("\n"));
    println!("wrote the images and spectra to {}", out.display());
    Ok(())
}
