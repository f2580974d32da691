//! Post-process antialiasing on a finished linear RGBA image: FXAA, and the building blocks of
//! TAA (Halton jitter, reprojection by motion vectors, history blend with neighbourhood
//! clamping).
//!
//! In: `width x height` pixels, `[r, g, b, a]` linear f32, row 0 at the top. Out: a new image of
//! the same size. Every read goes through clamp-to-edge addressing, so nothing outside the
//! image is ever read, whatever its size (1 x 1 included).
//!
//! ## FXAA
//!
//! Timothy Lottes' FXAA 3.11, the "quality" (PC) path, transcribed from the shader with its
//! names (`lumaM`, `edgeHorz`, `subpixA`..`subpixH`, `lumaEndN`, `spanLength` become snake
//! case). Per pixel:
//!
//! 1. **Local contrast**: the luma range of the pixel and its 4 neighbours; below
//!    `max(edge_threshold_min, edge_threshold * max_luma)` the pixel is returned untouched (so a
//!    constant image is unchanged, bit for bit).
//! 2. **Edge direction**: horizontal against vertical second differences over the 3 x 3
//!    neighbourhood; the edge's side is the neighbour with the steeper gradient.
//! 3. **Sub-pixel aliasing**: the 3 x 3 low-pass luma against the centre's, normalised by the
//!    range and shaped by a smoothstep, gives `subpixH` (scaled by [`FxaaSettings::subpix`]).
//! 4. **End-of-edge search**: from the half-pixel between the pixel and its edge-side neighbour,
//!    step both ways along the edge with the preset's step lengths ([`FxaaPreset::steps`]),
//!    sampling the bilinear luma of the pixel pair, until the pair's average departs from the
//!    edge's by a quarter of the gradient.
//! 5. **Blend**: the nearer end decides the offset `0.5 - distance / span length` across the
//!    edge (0 if the luma there says it is the wrong end); the larger of it and `subpixH` moves
//!    the final bilinear colour fetch towards the neighbour.
//!
//! Luma is perceptual, as FXAA expects (it was tuned on gamma-encoded colours):
//! `sqrt(0.299 r + 0.587 g + 0.114 b)` of the linear values, a gamma-2 approximation. The colour
//! fetches and the blend stay linear.
//!
//! ```
//! use nyquist_render::post::{FxaaSettings, fxaa};
//! let flat = vec![[0.2, 0.4, 0.6, 1.0]; 16 * 9];
//! assert_eq!(fxaa(&flat, 16, 9, &FxaaSettings::default()).unwrap(), flat);
//! ```

/// Why a post-process rejected its input.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PostError {
    /// The pixel buffer does not hold `width * height` pixels, or a dimension is zero.
    #[error("a {width}x{height} image needs {expected} pixels (and no zero dimension), got {got}")]
    SizeMismatch {
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
        /// width * height.
        expected: usize,
        /// Pixels given.
        got: usize,
    },
}

/// The end-of-edge search step tables of FXAA 3.11's quality presets (`FXAA_QUALITY__PRESET`),
/// in pixels: more steps find longer edges, at more texture reads per edge pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FxaaPreset {
    /// Preset 10: 3 steps, the fastest.
    P10,
    /// Preset 12: 5 steps, FXAA's default.
    #[default]
    P12,
    /// Preset 15: 8 steps.
    P15,
    /// Preset 20: 3 steps, shorter reach than 10 at its last step.
    P20,
    /// Preset 29: 12 steps.
    P29,
    /// Preset 39: 12 steps, the first five of one pixel: "extreme quality".
    P39,
}

impl FxaaPreset {
    /// The step lengths `FXAA_QUALITY__P0..P(n-1)`, in pixels.
    ///
    /// ```
    /// use nyquist_render::post::FxaaPreset;
    /// assert_eq!(FxaaPreset::P12.steps(), [1.0, 1.5, 2.0, 4.0, 12.0]);
    /// ```
    pub fn steps(self) -> &'static [f32] {
        match self {
            FxaaPreset::P10 => &[1.5, 3.0, 12.0],
            FxaaPreset::P12 => &[1.0, 1.5, 2.0, 4.0, 12.0],
            FxaaPreset::P15 => &[1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 12.0],
            FxaaPreset::P20 => &[1.5, 2.0, 8.0],
            FxaaPreset::P29 => &[1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0],
            FxaaPreset::P39 => &[1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0],
        }
    }
}

/// FXAA's knobs, defaults as FXAA 3.11 recommends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FxaaSettings {
    /// The search step table.
    pub preset: FxaaPreset,
    /// Amount of sub-pixel aliasing removal, 0 (off) to 1 (softest); default 0.75.
    pub subpix: f32,
    /// Minimum local contrast, relative to the local maximum luma, to process a pixel;
    /// default 0.166.
    pub edge_threshold: f32,
    /// Absolute minimum local contrast (skips dark areas); default 0.0833.
    pub edge_threshold_min: f32,
}

impl Default for FxaaSettings {
    fn default() -> Self {
        Self {
            preset: FxaaPreset::P12,
            subpix: 0.75,
            edge_threshold: 0.166,
            edge_threshold_min: 0.0833,
        }
    }
}

/// The perceptual luma FXAA works on: `sqrt` of the Rec. 601 weighted sum of linear RGB
/// (negative sums read as 0).
#[inline]
pub fn luma(c: [f32; 4]) -> f32 {
    (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]).max(0.0).sqrt()
}

fn check_size(len: usize, width: usize, height: usize) -> Result<(), PostError> {
    let expected = width.saturating_mul(height);
    if expected == 0 || len != expected {
        return Err(PostError::SizeMismatch {
            width,
            height,
            expected,
            got: len,
        });
    }
    Ok(())
}

/// A `width x height` grid of `T` read with clamp-to-edge addressing, bilinearly at fractional
/// positions (pixel units, centres at half-integers).
struct Clamped<'a, T> {
    data: &'a [T],
    width: usize,
    height: usize,
}

impl<T: Copy> Clamped<'_, T> {
    #[inline]
    fn at(&self, x: i64, y: i64) -> T {
        let x = x.clamp(0, self.width as i64 - 1) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        self.data[y * self.width + x]
    }

    /// The four texels and weights around position (x, y): texel (i, j) has its centre at
    /// (i + 0.5, j + 0.5).
    #[inline]
    fn bilinear(&self, x: f32, y: f32, lerp: impl Fn(T, T, f32) -> T) -> T {
        let (fx, fy) = (x - 0.5, y - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = lerp(self.at(x0, y0), self.at(x0 + 1, y0), tx);
        let bottom = lerp(self.at(x0, y0 + 1), self.at(x0 + 1, y0 + 1), tx);
        lerp(top, bottom, ty)
    }
}

fn lerp_f32(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

fn lerp_rgba(a: [f32; 4], b: [f32; 4], t: f32) -> [f32; 4] {
    std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t)
}

/// FXAA 3.11 (quality) over a whole image. See the module docs for the algorithm.
///
/// # Errors
/// [`PostError::SizeMismatch`] if `pixels.len() != width * height` or a dimension is 0.
pub fn fxaa(
    pixels: &[[f32; 4]],
    width: usize,
    height: usize,
    settings: &FxaaSettings,
) -> Result<Vec<[f32; 4]>, PostError> {
    check_size(pixels.len(), width, height)?;
    let lumas: Vec<f32> = pixels.iter().map(|&c| luma(c)).collect();
    let color = Clamped {
        data: pixels,
        width,
        height,
    };
    let luma_grid = Clamped {
        data: &lumas,
        width,
        height,
    };
    let mut out = Vec::with_capacity(pixels.len());
    for y in 0..height {
        for x in 0..width {
            out.push(fxaa_pixel(&color, &luma_grid, x as i64, y as i64, settings));
        }
    }
    Ok(out)
}

fn fxaa_pixel(
    color: &Clamped<'_, [f32; 4]>,
    luma: &Clamped<'_, f32>,
    x: i64,
    y: i64,
    settings: &FxaaSettings,
) -> [f32; 4] {
    // Local contrast: early exit for flat areas.
    let luma_m = luma.at(x, y);
    let mut luma_s = luma.at(x, y + 1);
    let luma_e = luma.at(x + 1, y);
    let mut luma_n = luma.at(x, y - 1);
    let luma_w = luma.at(x - 1, y);
    let range_max = luma_m.max(luma_s).max(luma_e).max(luma_n).max(luma_w);
    let range_min = luma_m.min(luma_s).min(luma_e).min(luma_n).min(luma_w);
    let range = range_max - range_min;
    if range
        < settings
            .edge_threshold_min
            .max(range_max * settings.edge_threshold)
    {
        return color.at(x, y);
    }

    // Edge direction from second differences over the 3 x 3 neighbourhood.
    let luma_nw = luma.at(x - 1, y - 1);
    let luma_se = luma.at(x + 1, y + 1);
    let luma_ne = luma.at(x + 1, y - 1);
    let luma_sw = luma.at(x - 1, y + 1);
    let luma_ns = luma_n + luma_s;
    let luma_we = luma_w + luma_e;
    let subpix_rcp_range = 1.0 / range;
    let subpix_nswe = luma_ns + luma_we;
    let edge_horz1 = -2.0 * luma_m + luma_ns;
    let edge_vert1 = -2.0 * luma_m + luma_we;
    let luma_nese = luma_ne + luma_se;
    let luma_nwne = luma_nw + luma_ne;
    let edge_horz2 = -2.0 * luma_e + luma_nese;
    let edge_vert2 = -2.0 * luma_n + luma_nwne;
    let luma_nwsw = luma_nw + luma_sw;
    let luma_swse = luma_sw + luma_se;
    let edge_horz4 = edge_horz1.abs() * 2.0 + edge_horz2.abs();
    let edge_vert4 = edge_vert1.abs() * 2.0 + edge_vert2.abs();
    let edge_horz3 = -2.0 * luma_w + luma_nwsw;
    let edge_vert3 = -2.0 * luma_s + luma_swse;
    let edge_horz = edge_horz3.abs() + edge_horz4;
    let edge_vert = edge_vert3.abs() + edge_vert4;
    let subpix_nwswnese = luma_nwsw + luma_nese;
    // A horizontal edge (luma changes along y) is searched along x, and blended along y.
    let horz_span = edge_horz >= edge_vert;
    let subpix_a = subpix_nswe * 2.0 + subpix_nwswnese;
    if !horz_span {
        luma_n = luma_w;
        luma_s = luma_e;
    }
    let subpix_b = subpix_a * (1.0 / 12.0) - luma_m;
    let gradient_n = luma_n - luma_m;
    let gradient_s = luma_s - luma_m;
    let mut luma_nn = luma_n + luma_m;
    let luma_ss = luma_s + luma_m;
    let pair_n = gradient_n.abs() >= gradient_s.abs();
    let gradient = gradient_n.abs().max(gradient_s.abs());
    // Towards the edge-side neighbour: -1 (north / west) or +1 (south / east), in pixels.
    let length_sign = if pair_n { -1.0 } else { 1.0 };
    let subpix_c = (subpix_b.abs() * subpix_rcp_range).clamp(0.0, 1.0);

    // Start half a pixel towards the neighbour, step along the edge both ways.
    let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
    let (off_x, off_y) = if horz_span { (1.0, 0.0) } else { (0.0, 1.0) };
    let (bx, by) = if horz_span {
        (px, py + length_sign * 0.5)
    } else {
        (px + length_sign * 0.5, py)
    };
    let steps = settings.preset.steps();
    let (mut nx, mut ny) = (bx - off_x * steps[0], by - off_y * steps[0]);
    let (mut qx, mut qy) = (bx + off_x * steps[0], by + off_y * steps[0]);
    let subpix_d = -2.0 * subpix_c + 3.0;
    let subpix_e = subpix_c * subpix_c;
    if !pair_n {
        luma_nn = luma_ss;
    }
    let gradient_scaled = gradient * 0.25;
    let luma_mm = luma_m - luma_nn * 0.5;
    let subpix_f = subpix_d * subpix_e;
    let luma_m_lt_zero = luma_mm < 0.0;
    let sample = |sx: f32, sy: f32| luma.bilinear(sx, sy, lerp_f32) - luma_nn * 0.5;
    let mut luma_end_n = sample(nx, ny);
    let mut luma_end_p = sample(qx, qy);
    let mut done_n = luma_end_n.abs() >= gradient_scaled;
    let mut done_p = luma_end_p.abs() >= gradient_scaled;
    for (i, &step) in steps.iter().enumerate().skip(1) {
        if !done_n {
            nx -= off_x * step;
            ny -= off_y * step;
        }
        if !done_p {
            qx += off_x * step;
            qy += off_y * step;
        }
        // As in the shader, the last step moves the ends without reading there.
        if (done_n && done_p) || i + 1 == steps.len() {
            break;
        }
        if !done_n {
            luma_end_n = sample(nx, ny);
            done_n = luma_end_n.abs() >= gradient_scaled;
        }
        if !done_p {
            luma_end_p = sample(qx, qy);
            done_p = luma_end_p.abs() >= gradient_scaled;
        }
    }

    // Blend towards the neighbour by how near the pixel is to the end that closes the edge.
    let (dst_n, dst_p) = if horz_span {
        (px - nx, qx - px)
    } else {
        (py - ny, qy - py)
    };
    let good_span_n = (luma_end_n < 0.0) != luma_m_lt_zero;
    let good_span_p = (luma_end_p < 0.0) != luma_m_lt_zero;
    let span_length_rcp = 1.0 / (dst_p + dst_n);
    let direction_n = dst_n < dst_p;
    let dst = dst_n.min(dst_p);
    let good_span = if direction_n {
        good_span_n
    } else {
        good_span_p
    };
    let subpix_g = subpix_f * subpix_f;
    let pixel_offset = dst * -span_length_rcp + 0.5;
    let subpix_h = subpix_g * settings.subpix;
    let pixel_offset_good = if good_span { pixel_offset } else { 0.0 };
    let pixel_offset_subpix = pixel_offset_good.max(subpix_h);
    let (fx, fy) = if horz_span {
        (px, py + pixel_offset_subpix * length_sign)
    } else {
        (px + pixel_offset_subpix * length_sign, py)
    };
    color.bilinear(fx, fy, lerp_rgba)
}

// ---------------------------------------------------------------------------------------------
// TAA.

/// Element `index` (from 1) of the Halton low-discrepancy sequence in `base` (the radical
/// inverse: the digits of `index` in `base`, mirrored after the point), in `[0, 1)`.
/// `base < 2` gives 0.
///
/// ```
/// use nyquist_render::post::halton;
/// assert_eq!([halton(1, 2), halton(2, 2), halton(3, 2)], [0.5, 0.25, 0.75]);
/// assert!((halton(4, 3) - 4.0 / 9.0).abs() < 1e-6);
/// ```
pub fn halton(mut index: u32, base: u32) -> f32 {
    if base < 2 {
        return 0.0;
    }
    let mut f = 1.0f64;
    let mut r = 0.0f64;
    while index > 0 {
        f /= f64::from(base);
        r += f * f64::from(index % base);
        index /= base;
    }
    r as f32
}

/// The sub-pixel jitter of frame `frame` in a cycle of `period` frames: Halton (2, 3) points
/// 1..=period, centred, in pixels in `[-0.5, 0.5)^2`. Add it to the window-space sample position
/// (or, in the projection, translate clip x and y by `2 * jitter / size * w`). `period` 0 is
/// taken as 1 (no jitter cycle: always the first point). The usual period is 8 or 16.
pub fn taa_jitter(frame: u32, period: u32) -> [f32; 2] {
    let i = frame % period.max(1) + 1;
    [halton(i, 2) - 0.5, halton(i, 3) - 0.5]
}

/// Reprojects last frame's resolved image: pixel (x, y) reads `history` bilinearly at its
/// centre minus its motion vector (`motion[i]`, in pixels, from the previous frame's position
/// to this one's). Positions that fall outside the image return `None` (disocclusion at the
/// border: the caller uses the current colour there).
///
/// # Errors
/// [`PostError::SizeMismatch`] if either buffer is not `width * height`.
pub fn reproject(
    history: &[[f32; 4]],
    motion: &[[f32; 2]],
    width: usize,
    height: usize,
) -> Result<Vec<Option<[f32; 4]>>, PostError> {
    check_size(history.len(), width, height)?;
    check_size(motion.len(), width, height)?;
    let grid = Clamped {
        data: history,
        width,
        height,
    };
    let mut out = Vec::with_capacity(history.len());
    for y in 0..height {
        for x in 0..width {
            let [mx, my] = motion[y * width + x];
            let (hx, hy) = (x as f32 + 0.5 - mx, y as f32 + 0.5 - my);
            let inside = (0.0..width as f32).contains(&hx) && (0.0..height as f32).contains(&hy);
            out.push(inside.then(|| grid.bilinear(hx, hy, lerp_rgba)));
        }
    }
    Ok(out)
}

/// One TAA resolve: `alpha * current + (1 - alpha) * history` (an exponential moving average
/// over frames), after the history colour is clamped to the per-channel min/max box of the current frame's 3 x 3 neighbourhood
/// (Karis 2014, "High quality temporal supersampling"; the box, not the `YCoCg` clip). The clamp
/// is what limits ghosting: a history colour the current neighbourhood cannot produce (an
/// object that moved away) is pulled into its range. Pixels without history (`None`) take the
/// current colour. `alpha` (clamped to [0, 1]) is the weight of the new frame, usually 0.1.
///
/// # Errors
/// [`PostError::SizeMismatch`] if a buffer is not `width * height`.
pub fn taa_resolve(
    current: &[[f32; 4]],
    history: &[Option<[f32; 4]>],
    width: usize,
    height: usize,
    alpha: f32,
) -> Result<Vec<[f32; 4]>, PostError> {
    taa_resolve_weighted(current, history, width, height, |_| alpha)
}

/// [`taa_resolve`] with a weight of the new frame per pixel: `alpha(i)` for pixel `i` (row-major),
/// clamped to `[0, 1]`, NaN taken as 1. Used to shorten the history where it is less reliable
/// (fast motion: each frame's resampling blurs it).
///
/// # Errors
/// [`PostError::SizeMismatch`] if a buffer is not `width * height`.
pub fn taa_resolve_weighted(
    current: &[[f32; 4]],
    history: &[Option<[f32; 4]>],
    width: usize,
    height: usize,
    alpha: impl Fn(usize) -> f32,
) -> Result<Vec<[f32; 4]>, PostError> {
    check_size(current.len(), width, height)?;
    check_size(history.len(), width, height)?;
    let grid = Clamped {
        data: current,
        width,
        height,
    };
    let mut out = Vec::with_capacity(current.len());
    for y in 0..height as i64 {
        for x in 0..width as i64 {
            let c = grid.at(x, y);
            let Some(h) = history[y as usize * width + x as usize] else {
                out.push(c);
                continue;
            };
            // Neighbourhood box of the current frame.
            let (mut lo, mut hi) = (c, c);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let n = grid.at(x + dx, y + dy);
                    for k in 0..4 {
                        lo[k] = lo[k].min(n[k]);
                        hi[k] = hi[k].max(n[k]);
                    }
                }
            }
            let a = alpha(y as usize * width + x as usize);
            let alpha = if a.is_nan() { 1.0 } else { a.clamp(0.0, 1.0) };
            out.push(std::array::from_fn(|k| {
                let clamped = h[k].clamp(lo[k], hi[k]);
                alpha * c[k] + (1.0 - alpha) * clamped
            }));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_reads_centres_exactly_and_clamps() {
        let data = [0.0, 1.0, 2.0, 3.0];
        let g = Clamped {
            data: &data,
            width: 2,
            height: 2,
        };
        assert_eq!(g.bilinear(0.5, 0.5, lerp_f32), 0.0);
        assert_eq!(g.bilinear(1.0, 0.5, lerp_f32), 0.5);
        assert_eq!(g.bilinear(-10.0, 50.0, lerp_f32), 2.0);
    }
}
