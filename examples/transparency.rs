//! Sorted against exact transparency on `nyquist_render::transparency_scene`: half-transparent
//! sticks that overlap cyclically (left) and two quads that intersect (right), over a light and
//! a dark backdrop. Sorting whole triangles by depth blends one crossing of the sticks and one
//! side of the intersection in the wrong order; the exact composite (every sample's fragments
//! sorted by depth) gets them right.
//!
//! ```text
//! cargo run --release --example transparency -- [--out DIR]
//! ```
//! Writes `DIR/transparency.png` (`--out`, default `out/`): sorted, exact, and eight times their
//! difference, and prints the time of each and the error of sorted against exact.

use nyquist::render::{
    RenderSettings, Renderer, Shader, Transparency, transparency_scene, write_png_atomically,
};
use std::path::PathBuf;
use std::time::Instant;

/// Sorted against exact transparency.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Folder for transparency.png (created if missing).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

const W: u32 = 480;
const H: u32 = 240;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = <Args as clap::Parser>::parse();
    let scene = transparency_scene::scene()?;
    let mut renderer = Renderer::new(0)?;
    let base = RenderSettings {
        shader: Shader::Unlit,
        ..RenderSettings::new(W, H).with_samples(4)?
    };
    let exact_settings = RenderSettings {
        transparency: Transparency::Exact,
        ..base
    };
    // The median of 9 frames each, after one warm-up.
    let mut time = |s: &RenderSettings| -> Result<_, Box<dyn std::error::Error>> {
        let mut frame = renderer.render(&scene, s)?;
        let mut ms = Vec::new();
        for _ in 0..9 {
            let t = Instant::now();
            frame = renderer.render(&scene, s)?;
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        ms.sort_by(f64::total_cmp);
        Ok((frame, ms[4]))
    };
    let (sorted, sorted_ms) = time(&base)?;
    let (exact, exact_ms) = time(&exact_settings)?;
    println!(
        "{W}x{H}, 4x MSAA, {} threads: sorted {sorted_ms:.2} ms, exact {exact_ms:.2} ms a frame",
        renderer.threads()
    );
    let (mut se, mut wrong) = (0.0f64, 0usize);
    let mut diff = Vec::with_capacity(sorted.pixels.len() * 4);
    for (a, b) in sorted.pixels.iter().zip(&exact.pixels) {
        let d: [f32; 3] = std::array::from_fn(|c| (a[c] - b[c]).abs());
        se += d.iter().map(|&d| f64::from(d).powi(2)).sum::<f64>();
        wrong += usize::from(d.iter().any(|&d| d > 1.0 / 255.0));
        diff.extend(d.map(|d| (d * 8.0 * 255.0).round().min(255.0) as u8));
        diff.push(255);
    }
    let rmse = (se / (3.0 * sorted.pixels.len() as f64)).sqrt();
    println!(
        "sorted against exact: RMSE {rmse:.4}, {wrong} of {} pixels off by more than 1/255 \
         ({:.1}%)",
        sorted.pixels.len(),
        100.0 * wrong as f64 / sorted.pixels.len() as f64
    );
    let panels = [
        sorted.to_rgba8(base.color),
        exact.to_rgba8(base.color),
        diff,
    ];
    let mut rgba = Vec::with_capacity(3 * panels[0].len());
    let row_bytes = W as usize * 4;
    for row in 0..H as usize {
        for p in &panels {
            rgba.extend_from_slice(&p[row * row_bytes..(row + 1) * row_bytes]);
        }
    }
    std::fs::create_dir_all(&args.out)?;
    let path = args.out.join("transparency.png");
    write_png_atomically(&path, 3 * W, H, &rgba)?;
    println!("wrote {}", path.display());
    Ok(())
}
