//! FXAA in the renderer (`RenderSettings::post`) against MSAA 2x, 4x and 8x: time against
//! error, through the whole pipeline.
//!
//! ```text
//! cargo run --release --example post_aa [-- --repeats N]
//! ```
//! Scenes: nyquist-raster's three edge scenes (128 x 128) as renderer scenes
//! (`nyquist_render::flat`), judged against their exact-area image; and the default scene at
//! 480 x 270 (textures, lights, sky; 16x anisotropic filtering), judged against a render at
//! twice the size with 16x SSAA box-downsampled (64 shaded samples per pixel). Errors in linear
//! light, RGB clamped to [0, 1]. Time: the minimum over `--repeats` frames (default 7) of
//! `Renderer::render` on one thread, and the FXAA pass's share of it.

mod common;

use nyquist::raster::reference::FlatScene;
use nyquist::render::post::{FxaaPreset, FxaaSettings};
use nyquist::render::reference::{rgb_error, supersampled};
use nyquist::render::{
    PostProcess, RenderSettings, Renderer, Scene, Shader, TextureFilter, default_scene, flat,
};
use std::time::Instant;

fn modes() -> Vec<(u32, PostProcess, &'static str)> {
    let fxaa = |preset| {
        PostProcess::Fxaa(FxaaSettings {
            preset,
            ..FxaaSettings::default()
        })
    };
    vec![
        (1, PostProcess::None, "1x (no AA)"),
        (1, fxaa(FxaaPreset::P12), "1x + FXAA (preset 12)"),
        (1, fxaa(FxaaPreset::P39), "1x + FXAA (preset 39)"),
        (2, PostProcess::None, "MSAA 2x"),
        (4, PostProcess::None, "MSAA 4x"),
        (8, PostProcess::None, "MSAA 8x"),
        (4, fxaa(FxaaPreset::P12), "MSAA 4x + FXAA (preset 12)"),
    ]
}

/// FXAA against MSAA through the whole pipeline: a table of time against error.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Frames per mode; the table gives the fastest.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..))]
    repeats: u32,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats = <Args as clap::Parser>::parse().repeats;
    let mut renderer = Renderer::new(1)?;
    // (name, scene, base settings, reference image)
    let mut cases: Vec<(String, Scene, RenderSettings, Vec<[f32; 4]>)> = Vec::new();
    for (name, f) in [
        ("slivers", FlatScene::slivers(128, 128, 40)),
        ("fan", FlatScene::fan(128, 128, 64)),
        ("checkerboard", FlatScene::checkerboard(128, 128, 5.3, 0.37)),
    ] {
        let exact = f
            .exact_image()
            .iter()
            .map(|&v| [v as f32, v as f32, v as f32, 1.0])
            .collect();
        let settings = RenderSettings {
            shader: Shader::Unlit,
            threads: 1,
            ..RenderSettings::new(f.width, f.height)
        };
        cases.push((
            format!("{name} (exact area)"),
            flat::scene_from_flat(&f)?,
            settings,
            exact,
        ));
    }
    let scene = default_scene::scene()?;
    let settings = RenderSettings {
        filter: TextureFilter::Anisotropic,
        threads: 1,
        ..RenderSettings::new(480, 270)
    };
    let bar = common::bar(1 + (cases.len() + 1) * modes().len(), "post_aa");
    let t = Instant::now();
    let reference = supersampled(&mut renderer, &scene, &settings, 2)?;
    bar.inc(1);
    bar.suspend(|| {
        eprintln!(
            "default scene reference (960 x 540, 16x SSAA): {:.1} s",
            t.elapsed().as_secs_f64()
        );
    });
    cases.push((
        "default scene (64 spp)".to_owned(),
        scene,
        settings,
        reference,
    ));

    let mut table = vec![
        "| scene | mode | frame (ms) | FXAA pass (ms) | RMSE | PSNR (dB) | max error |".to_owned(),
        "|---|---|---:|---:|---:|---:|---:|".to_owned(),
    ];
    for (name, scene, base, reference) in &cases {
        for (samples, post, label) in modes() {
            let s = RenderSettings {
                post,
                ..base.with_samples(samples)?
            };
            let (mut best, mut post_ms) = (f64::INFINITY, 0.0);
            let mut pixels = Vec::new();
            for _ in 0..repeats {
                let t = Instant::now();
                let frame = renderer.render(scene, &s)?;
                let ms = t.elapsed().as_secs_f64() * 1e3;
                if ms < best {
                    best = ms;
                    post_ms = frame.times.post_ms;
                }
                pixels = frame.pixels;
            }
            let e = rgb_error(&pixels, reference, None);
            table.push(format!(
                "| {name} | {label} | {best:.2} | {post_ms:.2} | {:.4} | {:.1} | {:.3} |",
                e.rmse, e.psnr, e.max
            ));
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    println!("{}", table.join("\n"));
    Ok(())
}
