//! Resource limits: the memory budget a frame must fit in, the largest procedural texture and
//! the most threads, each checked before anything is allocated, with an error that says what
//! was too large and by how much.

use crate::error::RenderError;
use crate::plan::Plan;
use nyquist_texture::Prefilter;

/// The default memory budget: a quarter of the machine's memory or half of what is available
/// now, whichever is less (from `/proc/meminfo`); 4 GiB where that file cannot be read.
pub fn default_memory_budget() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| budget_from_meminfo(&text))
        .unwrap_or(4 << 30)
}

/// [`default_memory_budget`] from the text of `/proc/meminfo`.
///
/// ```
/// use nyquist_render::limits::budget_from_meminfo;
/// let text = "MemTotal:       16000000 kB\nMemFree: 1 kB\nMemAvailable:    2000000 kB\n";
/// assert_eq!(budget_from_meminfo(text), Some(1_000_000 * 1024));
/// assert_eq!(budget_from_meminfo("MemTotal: 400 kB\n"), Some(100 * 1024));
/// assert_eq!(budget_from_meminfo("nothing"), None);
/// ```
pub fn budget_from_meminfo(text: &str) -> Option<u64> {
    let field = |name: &str| -> Option<u64> {
        let line = text.lines().find(|l| l.starts_with(name))?;
        let kb: u64 = line[name.len()..]
            .trim_start_matches(':')
            .split_whitespace()
            .next()?
            .parse()
            .ok()?;
        Some(kb * 1024)
    };
    let total = field("MemTotal")? / 4;
    Some(field("MemAvailable").map_or(total, |a| total.min(a / 2)))
}

/// The largest side of a procedural texture (a scene file's `checker`), as for image targets.
pub const MAX_TEXTURE_SIDE: u32 = nyquist_raster::MAX_TARGET_SIZE;

/// The most threads a renderer may be asked for: four per available core.
pub fn max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// `threads` (0 = one per core) is at most [`max_threads`].
///
/// ```
/// use nyquist_render::limits::{check_threads, max_threads};
/// assert!(check_threads(0).is_ok() && check_threads(max_threads()).is_ok());
/// assert!(check_threads(max_threads() + 1).is_err());
/// ```
pub fn check_threads(threads: usize) -> Result<(), RenderError> {
    let max = max_threads();
    if threads > max {
        return Err(RenderError::Limit(format!(
            "{threads} threads is more than {max} (four per available core)"
        )));
    }
    Ok(())
}

/// The bytes a frame of `plan` needs at its peak: the plan's buffers, its textures with their
/// pyramids, ripmaps or tables (plus the f32 buffers of building the largest: 24 bytes a base
/// texel for a pyramid, see [`nyquist_texture::image2d::load_cost`], 16 a texel of every level
/// for a ripmap), and what the frame returns and writes (depth, 4 bytes a pixel, and the 8-bit
/// image, 4 more).
pub fn frame_bytes(plan: &Plan) -> u64 {
    let textures: u64 = plan.textures.iter().map(|t| t.bytes as u64).sum();
    let building = plan
        .textures
        .iter()
        .map(|t| {
            let texels = u64::from(t.width) * u64::from(t.height);
            match t.prefilter {
                Prefilter::None | Prefilter::SummedAreaTable => 0,
                Prefilter::MipPyramid => texels * 24,
                // Every level in linear f32 RGBA while the levels are made.
                Prefilter::Ripmap => {
                    nyquist_texture::texture::prefilter_bytes(t.width, t.height, 16, t.prefilter)
                        as u64
                }
            }
        })
        .max()
        .unwrap_or(0);
    let output = u64::from(plan.width) * u64::from(plan.height) * 8;
    plan.buffer_bytes() as u64 + textures + building + output
}

/// The frame of `plan` fits in `budget` bytes ([`frame_bytes`]).
pub fn check_plan(plan: &Plan, budget: u64) -> Result<(), RenderError> {
    check_bytes(
        &format!("a {}x{} frame", plan.width, plan.height),
        frame_bytes(plan),
        budget,
    )
}

/// `what` needs `needed` bytes, at most `budget`.
///
/// ```
/// use nyquist_render::limits::check_bytes;
/// assert!(check_bytes("x", 10, 10).is_ok());
/// let e = check_bytes("a checker texture", 3 << 20, 1 << 20).unwrap_err().to_string();
/// assert!(e.contains("3.0 MiB") && e.contains("by 2.0 MiB"), "{e}");
/// ```
pub fn check_bytes(what: &str, needed: u64, budget: u64) -> Result<(), RenderError> {
    if needed > budget {
        return Err(RenderError::Limit(format!(
            "{what} needs {}, over the memory budget of {} by {} (--max-memory sets it)",
            mib(needed),
            mib(budget),
            mib(needed - budget)
        )));
    }
    Ok(())
}

fn mib(bytes: u64) -> String {
    format!("{:.1} MiB", bytes as f64 / 1048576.0)
}
