//! Prefilter, then sample: antialiasing as the sampling theorem states it. The coverage is
//! evaluated at a high rate (`rate x rate` samples per pixel on an ordered grid), convolved with
//! a pixel-sized low-pass filter (a box one pixel wide, or a tent two pixels wide), and only then
//! sampled at the pixel centres.
//!
//! In: a fine plane of `(rate W) x (rate H)` linear values (from [`coverage_at_rate`], or any
//! renderer run at `rate` times the resolution), the filter and the convolution method. Out:
//! the `W x H` image.
//!
//! The three [`ConvolutionMethod`]s give the same image (within f32 rounding, and the FFT's
//! tolerance in nyquist-texture) at very different costs: the full convolution by two 1D
//! passes ([`ConvolutionMethod::Separable`]) or by the FFT ([`ConvolutionMethod::Fft`]) computes
//! the blurred signal at every fine sample and then keeps one in `rate^2`, which is the textbook
//! "blur, then sample"; [`ConvolutionMethod::AtCentres`] evaluates the same convolution only at
//! the pixel centres, which is what a resolve does. With the box filter, the result is the
//! average of each pixel's `rate x rate` block: ordered-grid supersampling.
//!
//! Boundary: the fine plane is extended by clamping to its edge (nyquist-texture's
//! [`Boundary::Clamp`]); the box filter never reaches outside the image, the tent does at the
//! border pixels. No read leaves a buffer.
//!
//! ```
//! use nyquist_render::prefilter::{ConvolutionMethod, PixelFilter, prefilter_and_sample};
//! // Rate 2: each 2 x 2 block of the fine plane becomes one pixel (box filter).
//! let fine = [1.0, 0.0, 0.0, 0.0,
//!             1.0, 1.0, 0.0, 0.0];
//! let out = prefilter_and_sample(&fine, 2, 2, 1, PixelFilter::Box, ConvolutionMethod::Separable).unwrap();
//! assert_eq!(out, [0.75, 0.0]);
//! ```

use nyquist_raster::reference::FlatScene;
use nyquist_raster::{RasterState, Rasterizer, SampleCount, VisibilityBuffer};
use nyquist_texture::convolve::{Boundary, Kernel1D, Separable, convolve_separable};
use nyquist_texture::fft::fft_convolve_2d;

/// The pixel-sized low-pass filter applied to the fine signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PixelFilter {
    /// The pixel's own square, weight 1 inside: what the exact-area ground truth integrates.
    #[default]
    Box,
    /// `max(0, 1 - |d|)` per axis, `d` the distance from the pixel centre in pixels: two pixels
    /// wide, so each fine sample weighs in four pixels (less aliasing, more blur).
    Tent,
}

impl PixelFilter {
    /// The filter's weight at a distance of `d` pixels from the pixel centre along one axis
    /// (the box includes its left edge and excludes its right one, as pixels do).
    fn weight(self, d: f64) -> f64 {
        match self {
            PixelFilter::Box => {
                if (-0.5..0.5).contains(&d) {
                    1.0
                } else {
                    0.0
                }
            }
            PixelFilter::Tent => (1.0 - d.abs()).max(0.0),
        }
    }

    /// Half the filter's support, in pixels.
    fn radius(self) -> f64 {
        match self {
            PixelFilter::Box => 0.5,
            PixelFilter::Tent => 1.0,
        }
    }
}

/// How the convolution is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ConvolutionMethod {
    /// The full convolution of the fine plane by two 1D passes (nyquist-texture's
    /// `convolve_separable`), then one sample per pixel.
    #[default]
    Separable,
    /// The full convolution through the FFT (nyquist-texture's `fft_convolve_2d`, the dense
    /// outer-product kernel), then one sample per pixel.
    Fft,
    /// The convolution evaluated only at the pixel centres (direct, the same taps).
    AtCentres,
}

/// Why a prefilter was rejected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PrefilterError {
    /// The rate must be 1 to 64 samples per pixel along each axis.
    #[error("rate {0} is not 1 to 64 samples per pixel along each axis")]
    Rate(u32),
    /// The fine plane does not hold `(rate W) x (rate H)` values, or a dimension is zero, or
    /// the fine size is beyond the rasterizer's limit.
    #[error(
        "a {width}x{height} image at rate {rate} needs {expected} fine values (no zero or oversized dimension), got {got}"
    )]
    Size {
        /// Output width in pixels.
        width: u32,
        /// Output height in pixels.
        height: u32,
        /// Samples per pixel along each axis.
        rate: u32,
        /// `rate^2 W H`.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

/// The filter as a 1D kernel over the fine samples and the fine index, within each pixel, of
/// the sample the kernel is centred on.
///
/// Pixel `i` spans fine samples `i r .. i r + r - 1` (fine sample `j` has its centre at
/// `j + 0.5`); its centre is at fine coordinate `(i + 0.5) r`. The kernel is evaluated at fine
/// index `m = i r + r / 2` (integer division), whose centre lies `delta = r / 2 + 0.5 - r / 2`
/// (0.5 for even `r`, 0 for odd) fine samples right of the pixel centre, so fine sample `m + o`
/// is at `(o + delta) / r` pixels from the centre and weighs `filter((o + delta) / r)`. As a
/// convolution `out[m] = sum_t k[t] s[m - (t - c)]`, offset `o` is tap `c - o`.
///
/// ```
/// use nyquist_render::prefilter::{PixelFilter, pixel_kernel};
/// let (k, offset) = pixel_kernel(PixelFilter::Box, 4);
/// assert_eq!((k.taps(), offset), (&[0.25f32; 4][..], 2));
/// let (t, _) = pixel_kernel(PixelFilter::Tent, 2);
/// // Fine samples at -0.75, -0.25, 0.25, 0.75 pixels from the centre: weights 1 3 3 1 (/8).
/// assert_eq!(t.taps(), [0.125, 0.375, 0.375, 0.125]);
/// ```
///
/// # Panics
/// If `rate` is 0 (a caller's bug; [`prefilter_and_sample`] checks it).
pub fn pixel_kernel(filter: PixelFilter, rate: u32) -> (Kernel1D, usize) {
    assert!(rate > 0, "rate 0");
    let r = f64::from(rate);
    let half = i64::from(rate / 2);
    let delta = half as f64 + 0.5 - r / 2.0;
    let reach = (filter.radius() * r).ceil() as i64 + 1;
    let offsets: Vec<(i64, f64)> = (-reach..=reach)
        .map(|o| (o, filter.weight((o as f64 + delta) / r)))
        .filter(|&(_, w)| w > 0.0)
        .collect();
    let (o_min, o_max) = (offsets[0].0, offsets[offsets.len() - 1].0);
    let sum: f64 = offsets.iter().map(|&(_, w)| w).sum();
    let mut taps = vec![0.0f32; (o_max - o_min + 1) as usize];
    // Tap c - o for offset o, with the centre c = o_max (the largest offset is tap 0).
    for &(o, w) in &offsets {
        taps[(o_max - o) as usize] = (w / sum) as f32;
    }
    let kernel = Kernel1D::with_centre(taps, o_max as usize).expect("finite taps, centre inside");
    (kernel, half as usize)
}

fn check(fine: usize, rate: u32, width: u32, height: u32) -> Result<(), PrefilterError> {
    if !(1..=64).contains(&rate) {
        return Err(PrefilterError::Rate(rate));
    }
    let (fw, fh) = (
        u64::from(width) * u64::from(rate),
        u64::from(height) * u64::from(rate),
    );
    let expected = (fw * fh) as usize;
    let max = u64::from(nyquist_raster::MAX_TARGET_SIZE);
    if width == 0 || height == 0 || fw > max || fh > max || fine != expected {
        return Err(PrefilterError::Size {
            width,
            height,
            rate,
            expected,
            got: fine,
        });
    }
    Ok(())
}

/// Convolve the fine plane (`rate x rate` values per pixel, row-major, `rate W` wide) by
/// `filter` with `method`, and sample the result at the `W x H` pixel centres.
///
/// # Errors
/// [`PrefilterError::Rate`] for a rate outside 1..=64, [`PrefilterError::Size`] when the
/// plane's length is not `rate^2 W H` or a dimension is zero.
pub fn prefilter_and_sample(
    fine: &[f32],
    rate: u32,
    width: u32,
    height: u32,
    filter: PixelFilter,
    method: ConvolutionMethod,
) -> Result<Vec<f32>, PrefilterError> {
    check(fine.len(), rate, width, height)?;
    let (kernel, offset) = pixel_kernel(filter, rate);
    let (r, w, h) = (rate as usize, width as usize, height as usize);
    let (fw, fh) = (w * r, h * r);
    let decimate = |full: &[f32]| -> Vec<f32> {
        let mut out = Vec::with_capacity(w * h);
        for y in 0..h {
            let row = &full[(y * r + offset) * fw..];
            out.extend((0..w).map(|x| row[x * r + offset]));
        }
        out
    };
    let separable = Separable::symmetric(kernel.clone());
    Ok(match method {
        ConvolutionMethod::Separable => decimate(
            &convolve_separable(fine, fw, fh, &separable, Boundary::Clamp)
                .expect("the plane and kernel were checked"),
        ),
        ConvolutionMethod::Fft => decimate(
            &fft_convolve_2d(fine, fw, fh, &separable.to_kernel2d(), Boundary::Clamp)
                .expect("the plane and kernel were checked"),
        ),
        ConvolutionMethod::AtCentres => at_centres(fine, (fw, fh), r, offset, &kernel, (w, h)),
    })
}

/// The separable convolution at the pixel centres only: per output row, the vertical taps
/// over the fine rows it needs (clamped), then the horizontal taps at each pixel's centre.
fn at_centres(
    fine: &[f32],
    (fw, fh): (usize, usize),
    r: usize,
    offset: usize,
    kernel: &Kernel1D,
    (w, h): (usize, usize),
) -> Vec<f32> {
    let taps = kernel.taps();
    let c = kernel.centre() as i64;
    // Fine index m - (t - c) for tap t, clamped into 0..n.
    let index =
        |m: usize, t: usize, n: usize| (m as i64 - (t as i64 - c)).clamp(0, n as i64 - 1) as usize;
    let mut column = vec![0.0f32; fw];
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        let my = y * r + offset;
        column.fill(0.0);
        for (t, &k) in taps.iter().enumerate() {
            let row = &fine[index(my, t, fh) * fw..][..fw];
            for (acc, &s) in column.iter_mut().zip(row) {
                *acc += k * s;
            }
        }
        for x in 0..w {
            let mx = x * r + offset;
            out.push(
                taps.iter()
                    .enumerate()
                    .map(|(t, &k)| k * column[index(mx, t, fw)])
                    .sum(),
            );
        }
    }
    out
}

/// The flat scene's values at `rate x rate` ordered-grid samples per pixel (the sample centres
/// of a `rate W x rate H` image), rasterized by nyquist-raster with one sample per fine pixel:
/// the triangles are scaled by `rate`, snapped to 1/256 of a fine pixel.
///
/// # Errors
/// [`PrefilterError::Rate`] or [`PrefilterError::Size`] when the fine image would be beyond the
/// rasterizer's limit.
pub fn coverage_at_rate(
    scene: &FlatScene,
    rate: u32,
    raster: &mut Rasterizer,
) -> Result<Vec<f32>, PrefilterError> {
    if !(1..=64).contains(&rate) {
        return Err(PrefilterError::Rate(rate));
    }
    let fine_len = |n: u32| u64::from(n) * u64::from(rate);
    let expected = (fine_len(scene.width) * fine_len(scene.height)) as usize;
    check(expected, rate, scene.width, scene.height)?;
    let (fw, fh) = (scene.width * rate, scene.height * rate);
    let scale = rate as f32;
    let vertices: Vec<_> = scene
        .vertices
        .iter()
        .map(|v| nyquist_raster::WindowVertex::new(v.x * scale, v.y * scale, v.z, v.inv_w))
        .collect();
    let mut vis =
        VisibilityBuffer::new(fw, fh, SampleCount::X1).map_err(|_| PrefilterError::Size {
            width: scene.width,
            height: scene.height,
            rate,
            expected,
            got: 0,
        })?;
    raster.draw(
        &mut vis,
        &vertices,
        &scene.triangles,
        &RasterState::default(),
    );
    let mut fine = Vec::with_capacity(fw as usize * fh as usize);
    for y in 0..fh {
        for x in 0..fw {
            let id = vis.id(x, y, 0);
            fine.push(
                scene
                    .values
                    .get(id as usize)
                    .copied()
                    .unwrap_or(scene.background),
            );
        }
    }
    Ok(fine)
}
