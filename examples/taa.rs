//! TAA on a camera move: Halton-jittered projection, history reprojected by the camera's
//! motion vectors, neighbourhood clamping; error per frame against a heavily supersampled
//! sequence, and the ghosting left in disoccluded pixels.
//!
//! ```text
//! cargo run --release --example taa [-- --out DIR]
//! ```
//! The default scene at 320 x 180 (trilinear filtering), 40 frames: 16 with a still camera (the
//! history converges), then 24 with the camera moving sideways by 0.04 units a frame (the
//! sphere and torus slide over the ground by 1 to 2 pixels a frame, uncovering ground behind
//! them). Reference: each frame's unjittered view at 640 x 360 with 16x SSAA, box-downsampled
//! (64 shaded samples per pixel). Compared, each on the same frames: 1x (no AA), MSAA 4x, and
//! TAA (alpha 0.1, Halton period 8, one sample per pixel) with three history rules: plain
//! blend, clamp to the 3 x 3 neighbourhood, clamp plus depth-based rejection.
//!
//! Ghosting, as measured here: the RMSE over the ghost's *trail*, the pixels disoccluded in the
//! last 8 frames (`TaaOutput::since_disocclusion < 8`: their surface was hidden, by depth, at
//! the reprojected position of a recent frame, so their history still holds some of the
//! occluder's colour). `--out DIR` (optional; nothing is written without it) receives the last
//! frame of each method as PNG.

mod common;

use nyquist::math::glam::Vec3;
use nyquist::render::reference::{rgb_error, supersampled};
use nyquist::render::taa::{HistoryRule, HistorySampling, TaaOutput, TemporalAa};
use nyquist::render::{
    Camera, RenderSettings, Renderer, TextureFilter, default_scene, write_png_atomically,
};
use nyquist::shade::color::{Encoding, to_unorm8};
use std::path::PathBuf;
use std::time::Instant;

const STILL: usize = 16;
const MOVING: usize = 24;

fn camera_at(base: &Camera, frame: usize) -> Camera {
    let shift = 0.04 * frame.saturating_sub(STILL) as f32;
    let offset = Vec3::new(shift - 0.5, 0.0, 0.0);
    Camera {
        eye: base.eye + offset,
        target: base.target + offset,
        ..*base
    }
}

fn to_rgba8(pixels: &[[f32; 4]]) -> Vec<u8> {
    pixels
        .iter()
        .flat_map(|p| {
            let c = |v: f32| to_unorm8(v, Encoding::Srgb);
            [c(p[0]), c(p[1]), c(p[2]), 255]
        })
        .collect()
}

/// Frames a disocclusion counts as part of the ghost's trail (about 1 / alpha).
const TRAIL: u16 = 8;

/// TAA on a camera move against 1x and MSAA 4x: error per frame and ghosting, as a table.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder that receives the last frame of each method as PNG (created if missing); without
    /// it nothing is written.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_dir = <Args as clap::Parser>::parse().out;
    let mut scene = default_scene::scene()?;
    let base_camera = scene.camera;
    let base = RenderSettings {
        filter: TextureFilter::Trilinear,
        ..RenderSettings::new(320, 180)
    };
    let (w, h) = (base.width, base.height);
    let mut renderer = Renderer::new(0)?;
    let rules = [
        ("blend", HistoryRule::Blend, HistorySampling::CatmullRom),
        (
            "clamp, bilinear",
            HistoryRule::Clamp,
            HistorySampling::Bilinear,
        ),
        ("clamp", HistoryRule::Clamp, HistorySampling::CatmullRom),
        (
            "clamp+reject",
            HistoryRule::ClampAndReject,
            HistorySampling::CatmullRom,
        ),
    ];
    let mut taa: Vec<TemporalAa> = rules
        .iter()
        .map(|&(_, rule, sampling)| TemporalAa::new(0.1, 8, rule).with_sampling(sampling))
        .collect();
    // Against the blur in motion: the new frame weighs up to 0.5 at 2 px a frame.
    taa.push(TemporalAa::new(0.1, 8, HistoryRule::ClampAndReject).with_speed_weight(0.5, 2.0));
    let rules: Vec<(&str, HistoryRule, HistorySampling)> = rules
        .into_iter()
        .chain([(
            "clamp+reject, speed-weighted",
            HistoryRule::ClampAndReject,
            HistorySampling::CatmullRom,
        )])
        .collect();
    let names: Vec<String> = rules.iter().map(|r| format!("TAA {}", r.0)).collect();
    println!(
        "| frame | camera | 1x | MSAA 4x | {} | trail px | trail: 1x | trail: {} |",
        names.join(" | "),
        names.join(" | trail: ")
    );
    println!("|---:|---|{}", "---:|".repeat(2 * names.len() + 4));
    let bar = common::bar(STILL + MOVING, "taa frames");
    let columns = 4 + 2 * rules.len();
    let mut sums = [vec![0.0f64; columns], vec![0.0f64; columns]];
    let mut counts = [0usize; 2];
    let mut reference = Vec::new();
    let mut last: Vec<(String, Vec<[f32; 4]>)> = Vec::new();
    let (mut taa_ms, mut taa_frames) = (0.0, 0u32);
    let t_start = Instant::now();
    for f in 0..STILL + MOVING {
        scene.camera = camera_at(&base_camera, f);
        if f == 0 || f >= STILL {
            reference = supersampled(&mut renderer, &scene, &base, 2)?;
        }
        let plain = renderer.render(&scene, &base)?.pixels;
        let msaa = renderer.render(&scene, &base.with_samples(4)?)?.pixels;
        let mut outs: Vec<TaaOutput> = Vec::new();
        for t in &mut taa {
            let s = t.next_settings(&base);
            let frame = renderer.render(&scene, &s)?;
            let t0 = Instant::now();
            outs.push(t.accumulate(&frame, &scene.camera, &s)?);
            taa_ms += t0.elapsed().as_secs_f64() * 1e3;
            taa_frames += 1;
        }
        // The ghost's trail: pixels disoccluded in the last TRAIL frames (the same geometry
        // and jitter for every rule).
        let trail: Vec<bool> = outs[2]
            .since_disocclusion
            .iter()
            .map(|&a| a < TRAIL)
            .collect();
        let trail_px = trail.iter().filter(|&&t| t).count();
        let e = |img: &[[f32; 4]], m: Option<&[bool]>| rgb_error(img, &reference, m).rmse;
        let mut row = vec![e(&plain, None), e(&msaa, None)];
        row.extend(outs.iter().map(|o| e(&o.image, None)));
        row.push(trail_px as f64);
        row.push(e(&plain, Some(&trail)));
        row.extend(outs.iter().map(|o| e(&o.image, Some(&trail))));
        let phase = usize::from(f >= STILL);
        if f > 0 && (phase == 0 || trail_px > 0) {
            for (s, v) in sums[phase].iter_mut().zip(&row) {
                *s += v;
            }
            counts[phase] += 1;
        }
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(i, v)| match i {
                i if i == 2 + rules.len() => format!("{v}"),
                i if i > 2 + rules.len() && trail_px == 0 => "-".to_owned(),
                _ => format!("{v:.4}"),
            })
            .collect();
        bar.inc(1);
        bar.suspend(|| {
            println!(
                "| {f} | {} | {} |",
                if f < STILL { "still" } else { "moving" },
                cells.join(" | ")
            );
        });
        last = vec![
            ("1x".to_owned(), plain),
            ("msaa4".to_owned(), msaa),
            ("reference".to_owned(), reference.clone()),
        ];
        for ((name, _, _), o) in rules.iter().zip(&outs) {
            let file = name.replace([' ', ',', '+'], "_");
            last.push((format!("taa_{file}"), o.image.clone()));
        }
    }
    bar.finish_and_clear();
    for (phase, name) in [(0, "still, frames 1-15"), (1, "moving, frames 16-39")] {
        let n = counts[phase].max(1) as f64;
        let cells: Vec<String> = sums[phase]
            .iter()
            .enumerate()
            .map(|(i, s)| {
                if i == 2 + rules.len() {
                    format!("{:.0}", s / n)
                } else {
                    format!("{:.4}", s / n)
                }
            })
            .collect();
        println!("| mean | {name} | {} |", cells.join(" | "));
    }
    eprintln!(
        "TAA accumulate (motion, reprojection, resolve) {:.2} ms per frame at {w} x {h}; whole run {:.1} s",
        taa_ms / f64::from(taa_frames),
        t_start.elapsed().as_secs_f64()
    );
    if let Some(dir) = out_dir {
        std::fs::create_dir_all(&dir)?;
        for (name, img) in &last {
            write_png_atomically(
                &dir.join(format!("taa_last_{name}.png")),
                w,
                h,
                &to_rgba8(img),
            )?;
        }
    }
    Ok(())
}
