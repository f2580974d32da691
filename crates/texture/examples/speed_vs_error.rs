//! The speed-against-error table of the crate's README: every filter on the two procedural
//! scenes of `nyquist_texture::reference`, time per sample (the minimum of `--runs` runs, this
//! process, release build) and RMSE / PSNR / max error against the supersampled reference.
//!
//! Run: `cargo run --release -p nyquist-texture --example speed_vs_error [-- --out DIR]`.
//! Prints the Markdown table; with `--out`, also writes it to `DIR/speed_vs_error.md`.

use nyquist_texture::fast::MipChain8;
use nyquist_texture::glam::Vec4;
use nyquist_texture::reference::{Scene, error_stats};
use nyquist_texture::{Cubic, Sampler};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Every texture filter's time per sample against its error, as a Markdown table.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Runs per filter; the table gives the fastest.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    runs: u32,
    /// Folder to write the table to, as `speed_vs_error.md` (created if missing); without it
    /// the table is only printed.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn main() -> std::io::Result<()> {
    let args = <Args as clap::Parser>::parse();
    let filters: Vec<(&str, Sampler, bool)> = vec![
        ("nearest", Sampler::nearest(), false),
        ("bilinear", Sampler::bilinear(), false),
        (
            "bicubic (Catmull-Rom)",
            Sampler::bicubic(Cubic::CatmullRom),
            false,
        ),
        (
            "nearest-mip (bilinear in the nearest level)",
            Sampler::nearest_mip(),
            false,
        ),
        ("trilinear", Sampler::trilinear(), false),
        ("trilinear, quad derivatives", Sampler::trilinear(), true),
        ("ripmap", Sampler::ripmap(), false),
        ("summed-area table", Sampler::summed_area(), false),
        ("anisotropic 2", Sampler::anisotropic(2.0), false),
        ("anisotropic 4", Sampler::anisotropic(4.0), false),
        ("anisotropic 8", Sampler::anisotropic(8.0), false),
        ("anisotropic 16", Sampler::anisotropic(16.0), false),
        ("EWA (max anisotropy 8)", Sampler::ewa(), false),
        (
            "EWA (max anisotropy 16)",
            Sampler {
                max_anisotropy: 16.0,
                ..Sampler::ewa()
            },
            false,
        ),
    ];
    let scenes = [
        Scene::plane_checkerboard(256, 192),
        Scene::zone_plate(192, 192),
    ];
    let mut table = String::new();
    // Per scene: the reference, the mapping alone, every filter and the fast path.
    let bar = indicatif::ProgressBar::new((scenes.len() * (filters.len() + 3)) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}, {elapsed}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_message("speed_vs_error");
    for scene in &scenes {
        let t = Instant::now();
        let reference = scene.reference();
        let ref_time = t.elapsed().as_secs_f64();
        bar.inc(1);
        // Build every lazy structure outside the timed loops.
        scene.texture.build_mips();
        scene.texture.ripmap();
        scene.texture.summed_area_table();
        let pixels = f64::from(scene.width * scene.height);
        writeln!(
            table,
            "\n**{}** ({} x {} pixels; reference: {:.1} s)\n\n| filter | ns / sample | RMSE | PSNR (dB) | max error |\n|---|---:|---:|---:|---:|",
            scene.name, scene.width, scene.height, ref_time
        )
        .unwrap();
        // The cost of the mapping alone (uv and derivatives per pixel), to subtract by eye.
        let mut best = f64::MAX;
        for _ in 0..args.runs {
            let t = Instant::now();
            std::hint::black_box(
                scene.render_fn(false, |uv, d| Vec4::new(uv.x, uv.y, d.dudx, d.dvdy)),
            );
            best = best.min(t.elapsed().as_secs_f64());
        }
        writeln!(
            table,
            "| (uv and derivatives only, no sampling) | {:.0} | | | |",
            best * 1e9 / pixels
        )
        .unwrap();
        bar.inc(1);
        for (name, sampler, quad) in &filters {
            let mut best = f64::MAX;
            let mut image = Vec::new();
            for _ in 0..args.runs {
                let t = Instant::now();
                image = scene.render_with(sampler, *quad);
                best = best.min(t.elapsed().as_secs_f64());
            }
            let e = error_stats(&image, &reference);
            writeln!(
                table,
                "| {name} | {:.0} | {:.4} | {:.2} | {:.3} |",
                best * 1e9 / pixels,
                e.rmse,
                e.psnr,
                e.max
            )
            .unwrap();
            bar.inc(1);
        }
        if let Ok(chain) = MipChain8::new(scene.texture.image()) {
            let mut best = f64::MAX;
            let mut image = Vec::new();
            for _ in 0..args.runs {
                let t = Instant::now();
                image = scene.render_fn(false, |uv, d| {
                    let lambda = chain.lambda(d.dudx, d.dvdx, d.dudy, d.dvdy);
                    Vec4::from_array(chain.sample_trilinear(uv.x, uv.y, lambda))
                });
                best = best.min(t.elapsed().as_secs_f64());
            }
            let e = error_stats(&image, &reference);
            let name = "trilinear, fast::MipChain8 (benchmark path)";
            writeln!(
                table,
                "| {name} | {:.0} | {:.4} | {:.2} | {:.3} |",
                best * 1e9 / pixels,
                e.rmse,
                e.psnr,
                e.max
            )
            .unwrap();
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let note = "\nTimes are per pixel and include computing its uv and derivatives (the first row); \
                measured on the shared 2-core machine while other builds ran, so they compare \
                within one table, not absolutely. The fast path's row samples the Box8Rounded \
                chain, which differs from the default pyramid by 8-bit rounding only.\n";
    table.push_str(note);
    println!("{table}");
    if let Some(dir) = args.out {
        std::fs::create_dir_all(&dir)?;
        let path = dir.join("speed_vs_error.md");
        std::fs::write(&path, &table)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
