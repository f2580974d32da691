//! Prefilter-then-sample antialiasing against supersampling, MSAA and FXAA, on nyquist-raster's
//! edge-heavy scenes, measured against their exact-area ground truth: one speed-against-error
//! table.
//!
//! ```text
//! cargo run --release --example prefilter_aa [-- --repeats N]
//! ```
//! Each mode's time is the minimum over `--repeats` runs (default 9) of the whole frame on one
//! thread: rasterize (into a fresh buffer), shade the flat values, and resolve; or rasterize at
//! `r x r` samples per pixel, convolve with the pixel filter and sample at the pixel centres;
//! or 1x plus FXAA. Errors are in linear light against `FlatScene::exact_image` (the box
//! filter's exact integral, Sutherland-Hodgman clipping in f64).

mod common;

use nyquist::raster::reference::{FlatScene, ImageError};
use nyquist::raster::resolve::{resolve_box, shade_msaa, shade_ssaa};
use nyquist::raster::{RasterState, Rasterizer, SampleCount, VisibilityBuffer};
use nyquist::render::post::{FxaaSettings, fxaa};
use nyquist::render::prefilter::{
    ConvolutionMethod, PixelFilter, coverage_at_rate, prefilter_and_sample,
};
use std::time::Instant;

/// One antialiasing mode of the table.
#[derive(Clone, Copy, Debug)]
enum Mode {
    /// nyquist-raster with `n` standard-pattern samples; `msaa` shades once per pixel per
    /// triangle, otherwise every sample; box resolve.
    Raster { n: u32, msaa: bool },
    /// One sample per pixel, then FXAA 3.11 (preset 12) on the linear image.
    Fxaa,
    /// `rate x rate` ordered-grid samples, the pixel filter by `method`, one sample per pixel.
    Prefilter {
        rate: u32,
        filter: PixelFilter,
        method: ConvolutionMethod,
    },
}

impl Mode {
    fn name(self) -> String {
        match self {
            Mode::Raster { n: 1, .. } => "1x (no AA)".to_owned(),
            Mode::Raster { n, msaa: true } => format!("MSAA {n}x"),
            Mode::Raster { n, msaa: false } => format!("SSAA {n}x"),
            Mode::Fxaa => "1x + FXAA".to_owned(),
            Mode::Prefilter {
                rate,
                filter,
                method,
            } => {
                let how = match method {
                    ConvolutionMethod::Separable => "full separable conv.",
                    ConvolutionMethod::Fft => "full FFT conv.",
                    ConvolutionMethod::AtCentres => "conv. at centres",
                };
                format!("prefilter {filter:?} {rate}x{rate}, {how}")
            }
        }
    }

    fn samples(self) -> u32 {
        match self {
            Mode::Raster { n, .. } => n,
            Mode::Fxaa => 1,
            Mode::Prefilter { rate, .. } => rate * rate,
        }
    }
}

fn modes() -> Vec<Mode> {
    let mut m = vec![Mode::Raster { n: 1, msaa: false }, Mode::Fxaa];
    for n in [4, 16] {
        m.push(Mode::Raster { n, msaa: false });
    }
    for n in [4, 8, 16] {
        m.push(Mode::Raster { n, msaa: true });
    }
    for rate in [2, 4, 8, 16] {
        m.push(Mode::Prefilter {
            rate,
            filter: PixelFilter::Box,
            method: ConvolutionMethod::AtCentres,
        });
    }
    for method in [ConvolutionMethod::Separable, ConvolutionMethod::Fft] {
        m.push(Mode::Prefilter {
            rate: 4,
            filter: PixelFilter::Box,
            method,
        });
    }
    for method in [ConvolutionMethod::AtCentres, ConvolutionMethod::Fft] {
        m.push(Mode::Prefilter {
            rate: 4,
            filter: PixelFilter::Tent,
            method,
        });
    }
    m
}

fn render(
    scene: &FlatScene,
    mode: Mode,
    raster: &mut Rasterizer,
) -> Result<Vec<f32>, Box<dyn std::error::Error>> {
    let bg = scene.background;
    let draw = |raster: &mut Rasterizer, n: u32| -> Result<_, Box<dyn std::error::Error>> {
        let samples = SampleCount::new(n).ok_or("bad sample count")?;
        let mut vis = VisibilityBuffer::new(scene.width, scene.height, samples)?;
        raster.draw(
            &mut vis,
            &scene.vertices,
            &scene.triangles,
            &RasterState::default(),
        );
        Ok(vis)
    };
    let value = |id: u32| [scene.values.get(id as usize).copied().unwrap_or(bg); 3];
    Ok(match mode {
        Mode::Raster { n, msaa } => {
            let vis = draw(raster, n)?;
            let shaded = if msaa {
                shade_msaa(&vis, [bg; 3], |id, _, _| value(id))
            } else {
                shade_ssaa(&vis, [bg; 3], |id, _, _| value(id))
            };
            resolve_box(&shaded.image).iter().map(|p| p[0]).collect()
        }
        Mode::Fxaa => {
            let vis = draw(raster, 1)?;
            let shaded = shade_ssaa(&vis, [bg; 3], |id, _, _| value(id));
            let rgba: Vec<[f32; 4]> = resolve_box(&shaded.image)
                .iter()
                .map(|p| [p[0], p[1], p[2], 1.0])
                .collect();
            let (w, h) = (scene.width as usize, scene.height as usize);
            fxaa(&rgba, w, h, &FxaaSettings::default())?
                .iter()
                .map(|p| p[0])
                .collect()
        }
        Mode::Prefilter {
            rate,
            filter,
            method,
        } => {
            let fine = coverage_at_rate(scene, rate, raster)?;
            prefilter_and_sample(&fine, rate, scene.width, scene.height, filter, method)?
        }
    })
}

/// Prefilter-then-sample antialiasing against SSAA, MSAA and FXAA: a table of time against
/// error on edge-heavy scenes.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Runs per mode; the table gives the fastest.
    #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u32).range(1..))]
    repeats: u32,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats = <Args as clap::Parser>::parse().repeats;
    let scenes = [
        ("slivers", FlatScene::slivers(128, 128, 40)),
        ("fan", FlatScene::fan(128, 128, 64)),
        ("checkerboard", FlatScene::checkerboard(128, 128, 5.3, 0.37)),
    ];
    let mut raster = Rasterizer::new(1)?;
    let bar = common::bar(scenes.len() * modes().len(), "prefilter_aa");
    let mut table = vec![
        "| scene | mode | samples / pixel | time (ms) | RMSE | PSNR (dB) | max error |".to_owned(),
        "|---|---|---:|---:|---:|---:|---:|".to_owned(),
    ];
    for (name, scene) in &scenes {
        let exact = scene.exact_image();
        for mode in modes() {
            let mut best = f64::INFINITY;
            let mut image = Vec::new();
            for _ in 0..repeats {
                let t = Instant::now();
                image = render(scene, mode, &mut raster)?;
                best = best.min(t.elapsed().as_secs_f64() * 1e3);
            }
            let e = ImageError::measure(&image, &exact);
            table.push(format!(
                "| {name} | {} | {} | {best:.3} | {:.4} | {:.1} | {:.3} |",
                mode.name(),
                mode.samples(),
                e.rmse,
                e.psnr,
                e.max
            ));
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    println!("{}", table.join("\n"));
    Ok(())
}
