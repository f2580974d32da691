//! Resolve: from per-sample linear RGB to pixels, and the two ways of filling the samples.
//!
//! In: a [`VisibilityBuffer`] (which triangle owns each sample) and a shader. Out: a
//! [`SampleImage`] of linear RGB per sample, then a pixel image through a [`ResolveFilter`].
//!
//! - **SSAA** ([`shade_ssaa`]) runs the shader at every covered sample, at the sample's own
//!   position: `samples` invocations per covered pixel.
//! - **MSAA** ([`shade_msaa`]) runs it once per pixel per triangle that owns at least one of the
//!   pixel's samples, at the pixel centre (no centroid adjustment, as GPUs do by default), and
//!   copies the colour to that triangle's samples. Edges are as smooth as SSAA's; the interior
//!   costs one shade per pixel.
//!
//! Filters all work in linear light and are normalized by the weights that fall inside the
//! image, so a flat image stays flat up to its borders:
//! - **box**: the average of a pixel's own samples (the exact-area ground truth's filter);
//! - **tent**: `max(0, 1 - |d|)` per axis, radius one pixel, so it reaches the neighbours'
//!   samples;
//! - **Mitchell-Netravali** with `B = C = 1/3` (Mitchell & Netravali 1988, "Reconstruction
//!   filters in computer graphics"), radius two pixels, with its small negative lobes.

use crate::sample::SampleCount;
use crate::target::{NO_TRIANGLE, VisibilityBuffer};

/// Linear RGB.
pub type Rgb = [f32; 3];

/// Per-sample linear RGB: sample `s` of pixel `(x, y)` at `(y * width + x) * samples + s`.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleImage {
    width: u32,
    height: u32,
    samples: SampleCount,
    data: Vec<Rgb>,
}

impl SampleImage {
    /// A `width` x `height` image with `samples` per pixel, every sample `fill`.
    ///
    /// ```
    /// use nyquist_raster::{SampleCount, resolve::SampleImage};
    /// let img = SampleImage::new(4, 2, SampleCount::X4, [0.5; 3]);
    /// assert_eq!(img.data().len(), 4 * 2 * 4);
    /// ```
    pub fn new(width: u32, height: u32, samples: SampleCount, fill: Rgb) -> Self {
        let len = width as usize * height as usize * samples.get();
        Self {
            width,
            height,
            samples,
            data: vec![fill; len],
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Samples per pixel.
    pub fn samples(&self) -> SampleCount {
        self.samples
    }

    /// All samples, pixel-major (see the type's doc for the layout).
    pub fn data(&self) -> &[Rgb] {
        &self.data
    }

    /// All samples, mutably.
    pub fn data_mut(&mut self) -> &mut [Rgb] {
        &mut self.data
    }

    /// Sample `s` of pixel `(x, y)`.
    ///
    /// # Panics
    /// If the pixel or sample is out of range.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, resolve::SampleImage};
    /// let mut img = SampleImage::new(2, 2, SampleCount::X2, [0.0; 3]);
    /// *img.sample_mut(1, 1, 1) = [1.0, 0.0, 0.0];
    /// assert_eq!(img.sample(1, 1, 1), [1.0, 0.0, 0.0]);
    /// ```
    pub fn sample(&self, x: u32, y: u32, s: usize) -> Rgb {
        self.data[self.index(x, y, s)]
    }

    /// Sample `s` of pixel `(x, y)`, mutably.
    ///
    /// # Panics
    /// If the pixel or sample is out of range.
    pub fn sample_mut(&mut self, x: u32, y: u32, s: usize) -> &mut Rgb {
        let i = self.index(x, y, s);
        &mut self.data[i]
    }

    fn index(&self, x: u32, y: u32, s: usize) -> usize {
        assert!(x < self.width && y < self.height && s < self.samples.get());
        (y as usize * self.width as usize + x as usize) * self.samples.get() + s
    }
}

/// A resolve filter (all separable, evaluated at each sample's distance from the pixel centre).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ResolveFilter {
    /// The average of the pixel's own samples.
    #[default]
    Box,
    /// `max(0, 1 - |d|)` per axis: radius one pixel.
    Tent,
    /// Mitchell-Netravali with `B = C = 1/3`: radius two pixels.
    MitchellNetravali,
}

impl ResolveFilter {
    /// Half-width of the filter's support in pixels.
    ///
    /// ```
    /// use nyquist_raster::resolve::ResolveFilter;
    /// assert_eq!(ResolveFilter::MitchellNetravali.radius(), 2.0);
    /// ```
    pub fn radius(self) -> f32 {
        match self {
            Self::Box => 0.5,
            Self::Tent => 1.0,
            Self::MitchellNetravali => 2.0,
        }
    }

    /// The one-dimensional weight at distance `d` pixels from the centre.
    ///
    /// ```
    /// use nyquist_raster::resolve::ResolveFilter;
    /// assert_eq!(ResolveFilter::Tent.weight(0.25), 0.75);
    /// // Mitchell-Netravali B = C = 1/3 peaks at 8/9 and has a negative lobe past one pixel.
    /// assert!((ResolveFilter::MitchellNetravali.weight(0.0) - 8.0 / 9.0).abs() < 1e-6);
    /// assert!(ResolveFilter::MitchellNetravali.weight(1.5) < 0.0);
    /// ```
    pub fn weight(self, d: f32) -> f32 {
        let d = d.abs();
        match self {
            Self::Box => f32::from(u8::from(d <= 0.5)),
            Self::Tent => (1.0 - d).max(0.0),
            Self::MitchellNetravali => {
                // Mitchell & Netravali 1988, eq. 8, with B = C = 1/3.
                let (b, c) = (1.0 / 3.0, 1.0 / 3.0);
                let (d2, d3) = (d * d, d * d * d);
                if d < 1.0 {
                    ((12.0 - 9.0 * b - 6.0 * c) * d3
                        + (-18.0 + 12.0 * b + 6.0 * c) * d2
                        + (6.0 - 2.0 * b))
                        / 6.0
                } else if d < 2.0 {
                    ((-b - 6.0 * c) * d3
                        + (6.0 * b + 30.0 * c) * d2
                        + (-12.0 * b - 48.0 * c) * d
                        + (8.0 * b + 24.0 * c))
                        / 6.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// Resolve `image` to one linear RGB value per pixel, row-major.
///
/// ```
/// use nyquist_raster::{SampleCount, resolve::{ResolveFilter, SampleImage, resolve}};
/// // A white pixel between two black ones.
/// let mut img = SampleImage::new(3, 1, SampleCount::X4, [0.0; 3]);
/// for s in 0..4 {
///     *img.sample_mut(1, 0, s) = [1.0; 3];
/// }
/// let boxed = resolve(&img, ResolveFilter::Box);
/// assert_eq!(boxed, vec![[0.0; 3], [1.0; 3], [0.0; 3]]);
/// // The tent reaches into the neighbours: it blurs.
/// let tent = resolve(&img, ResolveFilter::Tent);
/// assert!(tent[0][0] > 0.0 && tent[2][0] > 0.0 && tent[1][0] < 1.0);
/// ```
pub fn resolve(image: &SampleImage, filter: ResolveFilter) -> Vec<Rgb> {
    match filter {
        ResolveFilter::Box => resolve_box(image),
        _ => resolve_wide(image, filter),
    }
}

/// The box resolve: the average of each pixel's samples.
///
/// ```
/// use nyquist_raster::{SampleCount, resolve::{SampleImage, resolve_box}};
/// let img = SampleImage::new(2, 2, SampleCount::X4, [0.25, 0.5, 1.0]);
/// assert_eq!(resolve_box(&img), vec![[0.25, 0.5, 1.0]; 4]);
/// ```
pub fn resolve_box(image: &SampleImage) -> Vec<Rgb> {
    let n = image.samples.get();
    let inv = 1.0 / n as f32;
    image
        .data
        .chunks_exact(n)
        .map(|px| {
            let mut sum = [0.0f32; 3];
            for c in px {
                sum[0] += c[0];
                sum[1] += c[1];
                sum[2] += c[2];
            }
            sum.map(|v| v * inv)
        })
        .collect()
}

/// A filter wider than a pixel: each output pixel is the weighted mean of every sample within
/// the filter's radius of its centre, normalized by the weights inside the image.
fn resolve_wide(image: &SampleImage, filter: ResolveFilter) -> Vec<Rgb> {
    let (w, h, n) = (image.width as i32, image.height as i32, image.samples.get());
    // Weights depend only on the neighbour's offset and the sample index: tabulate them.
    let reach = filter.radius().ceil() as i32;
    let side = (2 * reach + 1) as usize;
    let mut table = vec![0.0f32; side * side * n];
    for oy in -reach..=reach {
        for ox in -reach..=reach {
            for s in 0..n {
                let (sx, sy) = image.samples.position(s);
                let dx = ox as f32 + sx - 0.5;
                let dy = oy as f32 + sy - 0.5;
                let k = (((oy + reach) as usize * side) + (ox + reach) as usize) * n + s;
                table[k] = filter.weight(dx) * filter.weight(dy);
            }
        }
    }
    // For a pixel whose whole neighbourhood is inside the image, the samples of one
    // neighbour row are contiguous (`side` pixels of `n` samples), and so are their weights:
    // each row is one dot product. Pixels near the border take the checked path and are
    // normalized by the weights that fall inside.
    let row_len = side * n;
    let interior_total: f32 = table.iter().sum();
    let mut out = vec![[0.0f32; 3]; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let interior = x >= reach && x + reach < w && y >= reach && y + reach < h;
            let mut sum = [0.0f32; 3];
            let mut total = 0.0f32;
            if interior {
                for oy in -reach..=reach {
                    let start = (((y + oy) * w + x - reach) as usize) * n;
                    let src = &image.data[start..start + row_len];
                    let k = (oy + reach) as usize * row_len;
                    let weights = &table[k..k + row_len];
                    for (c, &wgt) in src.iter().zip(weights) {
                        sum[0] += wgt * c[0];
                        sum[1] += wgt * c[1];
                        sum[2] += wgt * c[2];
                    }
                }
                total = interior_total;
            } else {
                for oy in -reach..=reach {
                    let ny = y + oy;
                    if ny < 0 || ny >= h {
                        continue;
                    }
                    for ox in -reach..=reach {
                        let nx = x + ox;
                        if nx < 0 || nx >= w {
                            continue;
                        }
                        let base = (ny * w + nx) as usize * n;
                        let k = (((oy + reach) as usize * side) + (ox + reach) as usize) * n;
                        for s in 0..n {
                            let wgt = table[k + s];
                            let c = image.data[base + s];
                            sum[0] += wgt * c[0];
                            sum[1] += wgt * c[1];
                            sum[2] += wgt * c[2];
                            total += wgt;
                        }
                    }
                }
            }
            let inv = if total != 0.0 { 1.0 / total } else { 0.0 };
            out[(y * w + x) as usize] = sum.map(|v| v * inv);
        }
    }
    out
}

/// Samples shaded from a visibility buffer, and how many shader invocations it took.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaded {
    /// The per-sample colours.
    pub image: SampleImage,
    /// Shader invocations.
    pub invocations: usize,
}

/// SSAA: shade every covered sample at its own position. `shade(id, x, y)` gets the triangle
/// and the window position of the sample; uncovered samples get `background`.
///
/// ```
/// use nyquist_raster::*;
/// use nyquist_raster::resolve::shade_ssaa;
/// let mut r = Rasterizer::new(1).unwrap();
/// let mut vis = VisibilityBuffer::new(4, 4, SampleCount::X4).unwrap();
/// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(4.0, 0.0, 0.5, 1.0),
///          WindowVertex::new(0.0, 4.0, 0.5, 1.0)];
/// r.draw(&mut vis, &v, &[[0, 1, 2]], &RasterState::default());
/// let s = shade_ssaa(&vis, [0.0; 3], |_id, x, _y| [x, 0.0, 0.0]);
/// assert_eq!(s.invocations, 32); // half of the 64 samples
/// assert_eq!(s.image.sample(0, 0, 0)[0], 0.375); // sample 0 sits at x = 0.375
/// ```
pub fn shade_ssaa(
    vis: &VisibilityBuffer,
    background: Rgb,
    mut shade: impl FnMut(u32, f32, f32) -> Rgb,
) -> Shaded {
    let (w, h, samples) = (vis.width(), vis.height(), vis.samples());
    let (n, stride) = (samples.get(), vis.stride());
    let mut image = SampleImage::new(w, h, samples, background);
    let mut invocations = 0;
    for y in 0..h {
        let ids = vis.id_row(y);
        for x in 0..w {
            for s in 0..n {
                let id = ids[s * stride + x as usize];
                if id != NO_TRIANGLE {
                    let (sx, sy) = samples.position(s);
                    image.data[(y as usize * w as usize + x as usize) * n + s] =
                        shade(id, x as f32 + sx, y as f32 + sy);
                    invocations += 1;
                }
            }
        }
    }
    Shaded { image, invocations }
}

/// MSAA: shade once per pixel per triangle owning any of its samples, at the pixel centre, and
/// give that colour to all of the triangle's samples in the pixel.
///
/// ```
/// use nyquist_raster::*;
/// use nyquist_raster::resolve::shade_msaa;
/// let mut r = Rasterizer::new(1).unwrap();
/// let mut vis = VisibilityBuffer::new(4, 4, SampleCount::X4).unwrap();
/// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(4.0, 0.0, 0.5, 1.0),
///          WindowVertex::new(0.0, 4.0, 0.5, 1.0)];
/// r.draw(&mut vis, &v, &[[0, 1, 2]], &RasterState::default());
/// let s = shade_msaa(&vis, [0.0; 3], |_id, x, _y| [x, 0.0, 0.0]);
/// assert_eq!(s.invocations, 10); // the pixels with at least one covered sample
/// assert_eq!(s.image.sample(0, 0, 0)[0], 0.5); // shaded at the pixel centre
/// ```
pub fn shade_msaa(
    vis: &VisibilityBuffer,
    background: Rgb,
    mut shade: impl FnMut(u32, f32, f32) -> Rgb,
) -> Shaded {
    let (w, h, samples) = (vis.width(), vis.height(), vis.samples());
    let (n, stride) = (samples.get(), vis.stride());
    let mut image = SampleImage::new(w, h, samples, background);
    let mut invocations = 0;
    let mut done = [false; 16];
    for y in 0..h {
        let ids = vis.id_row(y);
        for x in 0..w {
            let base = (y as usize * w as usize + x as usize) * n;
            done[..n].fill(false);
            for s in 0..n {
                let id = ids[s * stride + x as usize];
                if id == NO_TRIANGLE || done[s] {
                    continue;
                }
                let c = shade(id, x as f32 + 0.5, y as f32 + 0.5);
                invocations += 1;
                for t in s..n {
                    if ids[t * stride + x as usize] == id {
                        image.data[base + t] = c;
                        done[t] = true;
                    }
                }
            }
        }
    }
    Shaded { image, invocations }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every filter keeps a flat image flat, borders included.
    #[test]
    fn flat_stays_flat() {
        for filter in [
            ResolveFilter::Box,
            ResolveFilter::Tent,
            ResolveFilter::MitchellNetravali,
        ] {
            for n in [1, 2, 4, 8, 16] {
                let img = SampleImage::new(5, 3, SampleCount::new(n).unwrap(), [0.3, 0.6, 0.9]);
                for p in resolve(&img, filter) {
                    for (c, want) in p.iter().zip([0.3, 0.6, 0.9]) {
                        assert!((c - want).abs() < 1e-6, "{filter:?} x{n}: {p:?}");
                    }
                }
            }
        }
    }

    /// The tabulated, row-sliced resolve equals the filter's definition evaluated directly: every
    /// sample of the image weighted by its distance from the pixel centre, normalized.
    #[test]
    fn wide_resolve_matches_the_definition() {
        let (w, h) = (9u32, 7u32);
        for filter in [ResolveFilter::Tent, ResolveFilter::MitchellNetravali] {
            for n in [1, 4, 16] {
                let samples = SampleCount::new(n).unwrap();
                let mut img = SampleImage::new(w, h, samples, [0.0; 3]);
                for (i, c) in img.data_mut().iter_mut().enumerate() {
                    let v = ((i * 7919) % 101) as f32 / 100.0;
                    *c = [v, 1.0 - v, v * v];
                }
                let got = resolve(&img, filter);
                for y in 0..h {
                    for x in 0..w {
                        let (mut sum, mut total) = ([0.0f64; 3], 0.0f64);
                        for sy in 0..h {
                            for sx in 0..w {
                                for s in 0..n as usize {
                                    let (px, py) = samples.position(s);
                                    let dx = sx as f32 + px - (x as f32 + 0.5);
                                    let dy = sy as f32 + py - (y as f32 + 0.5);
                                    let wgt = f64::from(filter.weight(dx) * filter.weight(dy));
                                    let c = img.sample(sx, sy, s);
                                    for k in 0..3 {
                                        sum[k] += wgt * f64::from(c[k]);
                                    }
                                    total += wgt;
                                }
                            }
                        }
                        let p = got[(y * w + x) as usize];
                        for k in 0..3 {
                            let want = sum[k] / total;
                            assert!(
                                (f64::from(p[k]) - want).abs() < 1e-5,
                                "{filter:?} x{n} ({x}, {y}): {p:?} vs {want}"
                            );
                        }
                    }
                }
            }
        }
    }

    /// The filters' one-dimensional weights integrate to one over a unit grid (partition of
    /// unity), which is what keeps a flat image flat without renormalization inside the image.
    #[test]
    fn weights_partition_unity() {
        for filter in [ResolveFilter::Tent, ResolveFilter::MitchellNetravali] {
            for i in 0..16 {
                let t = i as f32 / 16.0;
                let sum: f32 = (-3..=3).map(|k| filter.weight(k as f32 + t)).sum();
                assert!((sum - 1.0).abs() < 1e-5, "{filter:?} at {t}: {sum}");
            }
        }
    }
}
