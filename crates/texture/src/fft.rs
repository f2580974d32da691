//! Convolution through the FFT (the convolution theorem: convolution in space is a product of
//! spectra), with the same boundary modes and the same results as [`crate::convolve`].
//!
//! In: a plane, slice or image, a [`Kernel2D`] or [`Kernel1D`] and a [`Boundary`]. Out: the same
//! values as the direct convolution, to within f32 rounding (see Tolerance).
//!
//! ## Method
//!
//! 1. Pad the input by the kernel's margins through the boundary rule, exactly as the direct
//!    path does ([`crate::convolve`]), giving `pw x ph` samples.
//! 2. Zero-extend the padded input and the kernel (taps at the origin) to `nx x ny`, the smallest
//!    sizes `>= pw, ph` whose only prime factors are 2, 3 and 5 (fast for rustfft).
//!    As `nx >= pw`, the circular convolution of the two equals the linear one on the "valid"
//!    region `[kw - 1, pw) x [kh - 1, ph)`: that region is the same-size output.
//! 3. Forward 2D FFT (rows, transpose, rows), pointwise product, inverse, scale by `1 / (nx ny)`.
//!
//! The kernel is real, so two real channels ride in one complex FFT (`r + i g`): an RGBA image
//! costs two transforms, not four, plus one for the kernel.
//!
//! ## Tolerance
//!
//! The FFT's rounding error grows like `eps * log2(n)` relative to the signal's energy, not to
//! each output: outputs are within `1e-5 * sum|k| * max|s| * log2(nx * ny)` of the direct sum
//! (`tests/fft_conv.rs` checks it over random planes, kernels and every boundary). Direct
//! convolution is the exact-to-rounding reference.
//!
//! ## When it pays
//!
//! Direct dense convolution costs `kw * kh` multiply-adds per sample, separable `kw + kh`, the
//! FFT about `c * log2(nx * ny)` whatever the kernel. The crossover, measured by
//! `benches/convolution.rs`, is tabled in the crate's README ("Convolution: direct vs FFT").
//!
//! ```
//! use nyquist_texture::convolve::{Boundary, Separable, convolve_2d};
//! use nyquist_texture::fft::fft_convolve_2d;
//! let plane: Vec<f32> = (0..12 * 10).map(|i| ((i * 7) % 5) as f32).collect();
//! let k = Separable::gaussian(1.5).unwrap().to_kernel2d();
//! let direct = convolve_2d(&plane, 12, 10, &k, Boundary::Mirror).unwrap();
//! let fast = fft_convolve_2d(&plane, 12, 10, &k, Boundary::Mirror).unwrap();
//! assert!(direct.iter().zip(&fast).all(|(a, b)| (a - b).abs() < 1e-4));
//! ```

use crate::Image2D;
use crate::convolve::{
    Boundary, ConvolveError, Kernel1D, Kernel2D, check_plane, image_from_planes, image_planes,
    margins, pad_plane,
};
use rustfft::num_complex::Complex32;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// The smallest `m >= n` of the form `2^a 3^b 5^c` (1 for `n <= 1`): sizes rustfft transforms
/// fastest.
///
/// ```
/// use nyquist_texture::fft::fft_size;
/// assert_eq!(fft_size(7), 8);
/// assert_eq!(fft_size(97), 100);
/// assert_eq!(fft_size(256), 256);
/// ```
pub fn fft_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// Forward and inverse transforms of an `nx x ny` row-major complex grid.
pub(crate) struct Fft2D {
    nx: usize,
    ny: usize,
    row_forward: Arc<dyn Fft<f32>>,
    row_inverse: Arc<dyn Fft<f32>>,
    column_forward: Arc<dyn Fft<f32>>,
    column_inverse: Arc<dyn Fft<f32>>,
}

impl Fft2D {
    pub(crate) fn new(nx: usize, ny: usize) -> Self {
        let mut planner = FftPlanner::new();
        Self {
            nx,
            ny,
            row_forward: planner.plan_fft_forward(nx),
            row_inverse: planner.plan_fft_inverse(nx),
            column_forward: planner.plan_fft_forward(ny),
            column_inverse: planner.plan_fft_inverse(ny),
        }
    }

    /// The unnormalised 2D DFT in place (inverse: without the `1 / (nx ny)`).
    pub(crate) fn transform(&self, grid: &mut [Complex32], inverse: bool) {
        let (rows, columns) = if inverse {
            (&self.row_inverse, &self.column_inverse)
        } else {
            (&self.row_forward, &self.column_forward)
        };
        // rustfft transforms every consecutive chunk of its length in one call.
        rows.process(grid);
        let mut t = transpose(grid, self.nx, self.ny);
        columns.process(&mut t);
        grid.copy_from_slice(&transpose(&t, self.ny, self.nx));
    }
}

/// The `h x w` transpose of a row-major `w x h` grid, in cache-sized blocks.
fn transpose(src: &[Complex32], w: usize, h: usize) -> Vec<Complex32> {
    const BLOCK: usize = 16;
    let mut dst = vec![Complex32::new(0.0, 0.0); w * h];
    for by in (0..h).step_by(BLOCK) {
        for bx in (0..w).step_by(BLOCK) {
            for y in by..(by + BLOCK).min(h) {
                for x in bx..(bx + BLOCK).min(w) {
                    dst[x * h + y] = src[y * w + x];
                }
            }
        }
    }
    dst
}

/// A kernel's spectrum prepared for planes of one size and boundary.
struct Convolver {
    width: usize,
    height: usize,
    pad: (usize, usize, usize, usize),
    kernel_size: (usize, usize),
    boundary: Boundary,
    fft: Fft2D,
    kernel_spectrum: Vec<Complex32>,
}

impl Convolver {
    fn new(width: usize, height: usize, kernel: &Kernel2D, boundary: Boundary) -> Self {
        let (kw, kh) = (kernel.width(), kernel.height());
        let (cx, cy) = kernel.centre();
        let pad = margins(kw, kh, cx, cy);
        let (nx, ny) = (fft_size(width + kw - 1), fft_size(height + kh - 1));
        let fft = Fft2D::new(nx, ny);
        let mut kernel_spectrum = vec![Complex32::new(0.0, 0.0); nx * ny];
        for (j, row) in kernel.taps().chunks_exact(kw).enumerate() {
            for (i, &k) in row.iter().enumerate() {
                kernel_spectrum[j * nx + i] = Complex32::new(k, 0.0);
            }
        }
        fft.transform(&mut kernel_spectrum, false);
        Self {
            width,
            height,
            pad,
            kernel_size: (kw, kh),
            boundary,
            fft,
            kernel_spectrum,
        }
    }

    /// Convolves one plane, or two at once (real and imaginary parts of one transform).
    fn apply(&self, a: &[f32], b: Option<&[f32]>) -> (Vec<f32>, Option<Vec<f32>>) {
        let (w, h) = (self.width, self.height);
        let (nx, ny) = (self.fft.nx, self.fft.ny);
        let (kw, kh) = self.kernel_size;
        let pw = w + kw - 1;
        let pa = pad_plane(a, (w, h), self.pad, self.boundary);
        let pb = b.map(|b| pad_plane(b, (w, h), self.pad, self.boundary));
        let mut grid = vec![Complex32::new(0.0, 0.0); nx * ny];
        for (y, row) in pa.chunks_exact(pw).enumerate() {
            for (x, &v) in row.iter().enumerate() {
                grid[y * nx + x].re = v;
            }
        }
        if let Some(pb) = &pb {
            for (y, row) in pb.chunks_exact(pw).enumerate() {
                for (x, &v) in row.iter().enumerate() {
                    grid[y * nx + x].im = v;
                }
            }
        }
        self.fft.transform(&mut grid, false);
        for (g, k) in grid.iter_mut().zip(&self.kernel_spectrum) {
            *g *= *k;
        }
        self.fft.transform(&mut grid, true);
        let scale = 1.0 / (nx * ny) as f32;
        // The valid region starts at (kw - 1, kh - 1).
        let extract = |part: fn(&Complex32) -> f32| -> Vec<f32> {
            let mut out = Vec::with_capacity(w * h);
            for y in 0..h {
                let row = &grid[(y + kh - 1) * nx + kw - 1..][..w];
                out.extend(row.iter().map(|c| part(c) * scale));
            }
            out
        };
        let out_a = extract(|c| c.re);
        let out_b = b.map(|_| extract(|c| c.im));
        (out_a, out_b)
    }
}

/// [`crate::convolve::convolve_2d`] computed through the FFT.
pub fn fft_convolve_2d(
    plane: &[f32],
    width: usize,
    height: usize,
    kernel: &Kernel2D,
    boundary: Boundary,
) -> Result<Vec<f32>, ConvolveError> {
    check_plane(plane, width, height)?;
    Ok(Convolver::new(width, height, kernel, boundary)
        .apply(plane, None)
        .0)
}

/// [`crate::convolve::convolve_1d`] computed through the FFT.
pub fn fft_convolve_1d(signal: &[f32], kernel: &Kernel1D, boundary: Boundary) -> Vec<f32> {
    if signal.is_empty() {
        return Vec::new();
    }
    let k = Kernel2D::outer(kernel, &Kernel1D::identity());
    Convolver::new(signal.len(), 1, &k, boundary)
        .apply(signal, None)
        .0
}

/// [`crate::convolve::convolve_image`] computed through the FFT: the kernel is transformed once
/// and the four channels ride in two complex transforms. The result is `Rgba32F`.
pub fn fft_convolve_image(image: &Image2D, kernel: &Kernel2D, boundary: Boundary) -> Image2D {
    let (w, h) = (image.width() as usize, image.height() as usize);
    let [r, g, b, a] = image_planes(image);
    let conv = Convolver::new(w, h, kernel, boundary);
    let (r, g) = conv.apply(&r, Some(&g));
    let (b, a) = conv.apply(&b, Some(&a));
    let planes = [r, g.expect("paired"), b, a.expect("paired")];
    image_from_planes(image.width(), image.height(), &planes)
}
