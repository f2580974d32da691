//! Regenerates the speed-against-error table of crates/texture/README.md: every filter on the
//! two procedural scenes of `nyquist_texture::reference`, time per sample (min of 5 runs, this
//! process, release build) and RMSE / PSNR / max error against the supersampled reference.
//!
//! Run: `cargo run --release -p nyquist-texture --example speed_vs_error`
//! (add `-- --print` to print the table without touching the README).

use nyquist_texture::fast::MipChain8;
use nyquist_texture::glam::Vec4;
use nyquist_texture::reference::{Scene, error_stats};
use nyquist_texture::{Cubic, Sampler};
use std::fmt::Write as _;
use std::time::Instant;

const BEGIN: &str = "<!-- speed-vs-error:begin -->";
const END: &str = "<!-- speed-vs-error:end -->";

fn main() {
    let print_only = std::env::args().any(|a| a == "--print");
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
    for scene in &scenes {
        let t = Instant::now();
        let reference = scene.reference();
        let ref_time = t.elapsed().as_secs_f64();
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
        for _ in 0..5 {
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
        for (name, sampler, quad) in &filters {
            let mut best = f64::MAX;
            let mut image = Vec::new();
            for _ in 0..5 {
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
        }
        if let Ok(chain) = MipChain8::new(scene.texture.image()) {
            let mut best = f64::MAX;
            let mut image = Vec::new();
            for _ in 0..5 {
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
    }
    let note = "\nTimes are per pixel and include computing its uv and derivatives (the first row); \
                measured on the shared 2-core machine while other builds ran, so they compare \
                within one table, not absolutely. The fast path's row samples the Box8Rounded \
                chain, which differs from the default pyramid by 8-bit rounding only.\n";
    table.push_str(note);
    if print_only {
        println!("{table}");
        return;
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let readme = std::fs::read_to_string(path).unwrap_or_default();
    let updated = match (readme.find(BEGIN), readme.find(END)) {
        (Some(b), Some(e)) if b < e => {
            format!("{}{BEGIN}\n{table}\n{}", &readme[..b], &readme[e..])
        }
        _ => format!("{readme}\n{BEGIN}\n{table}\n{END}\n"),
    };
    std::fs::write(path, updated).expect("write README.md");
    println!("{table}\nwrote {path}");
}
