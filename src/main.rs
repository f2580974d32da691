//! The `nyquist` command.
#![forbid(unsafe_code)]

use clap::{Parser, Subcommand};
use nyquist::render::benchmark::{BenchScene, Benchmark};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// nyquist: a CPU software rasterizer.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a benchmark scene of the peers' SCENES.md and print its frame times as
    /// `RESULT median_ms=.. min_ms=.. frames_ms=..` (SCENES.md section 9).
    Bench(BenchArgs),
}

#[derive(clap::Args, Debug)]
struct BenchArgs {
    /// The scene: S1, S1-4x or S2.
    #[arg(long, value_parser = parse_scene)]
    scene: BenchScene,
    /// Render the textured variant (trilinear checkerboard).
    #[arg(long)]
    textured: bool,
    /// Threads busy at most at any moment (1 = single-threaded).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    threads: u32,
    /// Timed frames.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    frames: u32,
    /// Untimed warm-up frames before the timed ones.
    #[arg(long, default_value_t = 2)]
    warmup: u32,
    /// Write the last frame to this PNG file, or `none`.
    #[arg(long, default_value = "none")]
    out: PathBuf,
}

fn parse_scene(s: &str) -> Result<BenchScene, String> {
    BenchScene::parse(s).ok_or_else(|| format!("unknown scene '{s}': expected S1, S1-4x or S2"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bench(args) => bench(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("nyquist: {e}");
            ExitCode::FAILURE
        }
    }
}

fn bench(args: &BenchArgs) -> Result<(), Box<dyn std::error::Error>> {
    let mut b = Benchmark::new(args.scene, args.textured, args.threads as usize)?;
    for _ in 0..args.warmup {
        b.frame()?;
    }
    let mut times = Vec::with_capacity(args.frames as usize);
    for _ in 0..args.frames {
        let t = Instant::now();
        b.frame()?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    if args.out != Path::new("none") {
        let (w, h) = b.size();
        let bytes: Vec<u8> = b.pixels().iter().flatten().copied().collect();
        write_png_atomically(&args.out, w, h, &bytes)?;
    }
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let median = if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    };
    let frames: Vec<String> = times.iter().map(|t| format!("{t:.3}")).collect();
    println!(
        "RESULT median_ms={median:.3} min_ms={:.3} frames_ms={}",
        sorted[0],
        frames.join(",")
    );
    Ok(())
}

/// Write an RGBA8 PNG next to `path` under a temporary name, then rename it into place, so a
/// failure never leaves a half-written file.
fn write_png_atomically(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), Box<dyn std::error::Error>> {
    let name = path
        .file_name()
        .ok_or_else(|| format!("'{}' names no file", path.display()))?;
    let tmp = path.with_file_name(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = image::save_buffer_with_format(
        &tmp,
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
        image::ImageFormat::Png,
    )
    .map_err(|e| format!("cannot write '{}': {e}", path.display()))
    .and_then(|()| {
        std::fs::rename(&tmp, path).map_err(|e| format!("cannot write '{}': {e}", path.display()))
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    Ok(result?)
}
