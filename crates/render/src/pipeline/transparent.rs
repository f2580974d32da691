//! The transparent pass: after the opaque surfaces, the transparent triangles' fragments are
//! blended over them with "over", per sample, in linear light.
//!
//! The opaque pass keeps its frame-sized visibility buffer (each sample's depth and nearest
//! triangle). The transparent triangles, which the opaque pass never saw, are rasterized
//! against those depths without writing depth, and every fragment that passes is stored (16
//! bytes, within [`RenderSettings::transparency_budget`]): its pixel, sample, sort key and
//! triangle. Sorted by pixel, sample and key, each sample's fragments come back to front:
//!
//! - [`Transparency::Sorted`]: the key is the triangle's rank in the back-to-front order of
//!   centroid depths, so every sample sees the order a GPU drawing sorted triangles would
//!   (exactly what drawing them in that order with blending gives);
//! - [`Transparency::Exact`]: the key is the fragment's own depth (ties in the sorted rank), the
//!   A-buffer's order, right for intersecting and cyclically overlapping surfaces.
//!
//! Each touched pixel is then composited again from its samples: the opaque colour of each
//! sample (its triangle shaded as the opaque pass shaded it, once per triangle and pixel, or
//! per sample with SSAA; the background where none), the fragments blended over it, and the
//! samples resolved as the opaque pass resolves them. Pixels no transparent fragment touches
//! keep the opaque pass's value.

use super::{Clipped, Shading, Target, Varyings};
use crate::error::RenderError;
use crate::settings::{Antialias, OutputFormat, RenderSettings, SampleFormat, Transparency};
use nyquist_math::glam::Vec3;
use nyquist_raster::forward::{DepthBuffer, draw_forward_with_setup};
use nyquist_raster::{
    DepthFunc, DrawStats, FragmentStage, NO_TRIANGLE, RasterState, Rasterizer, VisibilityBuffer,
};
use rayon::prelude::*;

/// One stored transparent fragment, 16 bytes that sort as it must be composited: from the
/// high bits, its pixel, its sample (4 bits, under 16 samples), its key (ascending is back to
/// front, see the module docs) and its triangle's rank among the transparent ones (back to
/// front by centroid depth). One integer compares faster than the four fields would.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Stored(u128);

impl Stored {
    fn new(pixel: u32, sample: usize, key: u32, rank: u32) -> Self {
        let place = (u64::from(pixel) << 4) | sample as u64;
        Self((u128::from(place) << 64) | (u128::from(key) << 32) | u128::from(rank))
    }
    fn pixel(self) -> u32 {
        (self.0 >> 68) as u32
    }
    fn sample(self) -> usize {
        ((self.0 >> 64) & 15) as usize
    }
    fn rank(self) -> u32 {
        self.0 as u32
    }
}

/// `x`'s bits as an unsigned integer that orders as `x` does (IEEE total order).
fn ordered(x: f32) -> u32 {
    let b = x.to_bits();
    if b & 0x8000_0000 != 0 {
        !b
    } else {
        b | 0x8000_0000
    }
}

/// Composite the raster triangles `first..` of `clipped` (the transparent ones, back to front)
/// over the opaque samples of `vis` (whose triangles' records are `records`), shading with
/// `stage`, into `target`'s touched pixels.
#[allow(clippy::too_many_arguments)]
pub(super) fn composite(
    stage: &Shading<'_>,
    raster: &Rasterizer,
    vis: &VisibilityBuffer,
    records: &[Varyings],
    clipped: &Clipped,
    first: usize,
    state: &RasterState,
    settings: &RenderSettings,
    target: &mut Target<'_>,
) -> Result<DrawStats, RenderError> {
    let triangles = &clipped.triangles[first..];
    let max_fragments = (settings.transparency_budget / 16) as usize;
    let mut depth = DepthBuffer::from_visibility(vis);
    let test = RasterState {
        depth_write: false,
        // The z-buffer's test, also under the painter's algorithm, whose opaque pass leaves
        // the depth of the surface drawn last.
        depth_func: match settings.reversed_depth {
            true => DepthFunc::Greater,
            false => DepthFunc::Less,
        },
        ..*state
    };
    let sign = if settings.reversed_depth { -1.0 } else { 1.0 };
    let (w, n) = (vis.width() as usize, vis.samples().get());
    let mut varyings: Vec<Option<Varyings>> = vec![None; triangles.len()];
    let mut fragments: Vec<Stored> = Vec::new();
    let mut over_budget = 0usize;
    let stats =
        draw_forward_with_setup(&mut depth, &clipped.window, triangles, &test, |setup, f| {
            let rank = f.triangle;
            let v = &mut varyings[rank as usize];
            if v.is_none() {
                *v = Some(stage.setup_triangle(first as u32 + rank, setup));
            }
            if fragments.len() == max_fragments {
                over_budget += 1;
                return;
            }
            let key = match settings.transparency {
                Transparency::Sorted => rank,
                // Far first: the larger `sign * depth`, the smaller the key.
                Transparency::Exact => !ordered(sign * f.depth),
            };
            fragments.push(Stored::new(f.y * w as u32 + f.x, f.sample, key, rank));
        });
    if over_budget > 0 {
        return Err(RenderError::Limit(format!(
            "the transparent pass has {} fragments ({:.1} MiB at 16 bytes each), over its \
             budget of {:.1} MiB (--max-memory sets it)",
            fragments.len() + over_budget,
            (fragments.len() + over_budget) as f64 * 16.0 / 1048576.0,
            settings.transparency_budget as f64 / 1048576.0
        )));
    }
    let ssaa = settings.antialias == Antialias::Ssaa && n > 1;
    let pixels: Vec<(u32, [f32; 4])> = raster.install(|| {
        fragments.par_sort_unstable();
        fragments
            .par_chunk_by(|a, b| a.pixel() == b.pixel())
            .map(|group| {
                let pixel = group[0].pixel();
                let (x, y) = (pixel as usize % w, pixel as usize / w);
                let out = Pixel {
                    stage,
                    vis,
                    records,
                    varyings: &varyings,
                    x: x as u32,
                    y: y as u32,
                    n,
                    ssaa,
                    format: settings.sample_format,
                }
                .composite(group);
                (pixel, out)
            })
            .collect()
    });
    match target.format {
        OutputFormat::Linear => {
            for (k, p) in pixels {
                target.pixels[k as usize] = p;
            }
        }
        OutputFormat::Rgba8 => {
            for (k, p) in pixels {
                target.rgba8[k as usize] = super::encode(p, target.encoding);
            }
        }
    }
    Ok(stats)
}

/// One touched pixel's composite.
struct Pixel<'a> {
    stage: &'a Shading<'a>,
    vis: &'a VisibilityBuffer,
    /// The opaque pass's records, by raster triangle.
    records: &'a [Varyings],
    /// The transparent triangles' records, by rank (those with fragments).
    varyings: &'a [Option<Varyings>],
    x: u32,
    y: u32,
    n: usize,
    ssaa: bool,
    format: SampleFormat,
}

impl Pixel<'_> {
    /// The window point sample `s` is shaded at: its own position with SSAA, else the
    /// pixel's centre (one shade per triangle and pixel, as the opaque pass does).
    fn at(&self, s: usize) -> (f32, f32) {
        let (sx, sy) = if self.ssaa {
            self.vis.samples().position(s)
        } else {
            (0.5, 0.5)
        };
        (self.x as f32 + sx, self.y as f32 + sy)
    }

    /// The pixel's colour and coverage after `group`'s fragments (sorted by sample, then back
    /// to front) are blended over its opaque samples.
    fn composite(&self, group: &[Stored]) -> [f32; 4] {
        let n = self.n;
        let (cx, cy) = (self.x as f32 + 0.5, self.y as f32 + 0.5);
        let background = self.stage.background_at(cx, cy);
        // Shades once per (opaque or transparent) triangle of the pixel unless SSAA.
        let mut opaque_cache: Vec<(u32, Vec3)> = Vec::new();
        let mut clear_cache: Vec<(u32, Vec3, f32)> = Vec::new();
        let mut color = [Vec3::ZERO; 16];
        let mut alpha = [0.0f32; 16];
        for s in 0..n {
            let id = self.vis.id(self.x, self.y, s);
            if id == NO_TRIANGLE {
                color[s] = background;
                continue;
            }
            alpha[s] = 1.0;
            color[s] = match opaque_cache.iter().find(|(i, _)| *i == id && !self.ssaa) {
                Some(&(_, c)) => c,
                None => {
                    let (x, y) = self.at(s);
                    let c = self.stage.fragment(&self.records[id as usize], x, y);
                    opaque_cache.push((id, c));
                    c
                }
            };
        }
        for f in group {
            let s = f.sample();
            let Some(v) = &self.varyings[f.rank() as usize] else {
                continue;
            };
            let (c, a) = match clear_cache
                .iter()
                .find(|(r, ..)| *r == f.rank() && !self.ssaa)
            {
                Some(&(_, c, a)) => (c, a),
                None => {
                    let (x, y) = self.at(s);
                    let (c, a) = self.stage.fragment_alpha(v, x, y);
                    clear_cache.push((f.rank(), c, a));
                    (c, a)
                }
            };
            color[s] = c * a + color[s] * (1.0 - a);
            alpha[s] = a + alpha[s] * (1.0 - a);
        }
        let coverage = alpha[..n].iter().sum::<f32>() / n as f32;
        let c = if n == 1 {
            self.stage.one_sample(color[0])
        } else {
            let sum = color[..n]
                .iter()
                .fold(Vec3::ZERO, |acc, &c| acc + self.format.store(c));
            self.format.resolve(sum, n)
        };
        [c.x, c.y, c.z, coverage]
    }
}
