//! Direct convolution, 1D and 2D, on f32 slices and on [`Image2D`]: the "blur" of "blur, then
//! sample".
//!
//! In: a signal (a slice, a row-major plane, or an image's linear RGBA), a kernel and a
//! [`Boundary`] mode. Out: the convolved signal, the same size as the input (or the shorter
//! "valid" part, where no boundary value is needed).
//!
//! ## Definition
//!
//! Convolution, not correlation: `out[x] = sum_j k[j] * s[x + c - j]`, with `c` the kernel's
//! centre tap ([`Kernel1D::centre`], `len / 2` unless given). Symmetric kernels (box, Gaussian)
//! give the same result either way. In 2D, `out[y][x] = sum_{j,i} k[j][i] * s[y + cy - j][x + cx - i]`.
//!
//! ## Boundaries
//!
//! Samples outside the signal are read through a [`Boundary`]: zero, clamp to the edge sample,
//! wrap (periodic) or mirror (`.. 1 0 | 0 1 .. n-1 | n-1 n-2 ..`, the edge sample repeated, as
//! [`crate::WrapMode::MirroredRepeat`]). The implementation pads the input once into a buffer
//! `kernel - 1` samples larger, filling the margin through the boundary rule, then runs the
//! boundary-free "valid" convolution over it: the inner loops have no branches and no read can
//! leave a buffer, whatever the kernel and image sizes (a kernel wider than the image included).
//!
//! ## The course's example
//!
//! Signal 1 3 5 3 7 1 3 8 6 4, filter 1/4 1/2 1/4: the notes list 3, 4, 4.5, 4.5, 3, 3.75, 6.25,
//! 6, which is the valid part (each output centred on samples 1 to 8, where no boundary rule is
//! needed): [`convolve_1d_valid`]. Any [`Boundary`] with [`convolve_1d`] gives the same eight
//! values at indices 1 to 8 and differs only at the two ends.
//!
//! ```
//! use nyquist_texture::convolve::{Boundary, Kernel1D, convolve_1d, convolve_1d_valid};
//! let s = [1.0, 3.0, 5.0, 3.0, 7.0, 1.0, 3.0, 8.0, 6.0, 4.0];
//! let k = Kernel1D::new(vec![0.25, 0.5, 0.25]).unwrap();
//! assert_eq!(convolve_1d_valid(&s, &k), [3.0, 4.0, 4.5, 4.5, 3.0, 3.75, 6.25, 6.0]);
//! let same = convolve_1d(&s, &k, Boundary::Zero);
//! assert_eq!((same[0], same[1], same[9]), (1.25, 3.0, 3.5));
//! ```
//!
//! ## Filters
//!
//! Low-pass: [`Kernel1D::box_filter`], [`Kernel1D::gaussian`], separable in 2D
//! ([`Separable`], two 1D passes: `kw + kh` multiplies per sample instead of `kw * kh`).
//! High-pass = identity minus low-pass ([`Kernel2D::high_pass`], [`high_pass_image`]);
//! band-pass = a narrow low-pass minus a wide one ([`Kernel2D::band_pass`], [`band_pass_image`]).
//! For large kernels the FFT is faster: the `fft` module (default feature `fft`).

use crate::{Image2D, TexelFormat};
use nyquist_math::glam::Vec4;

/// How samples outside the signal are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Boundary {
    /// Outside samples are 0 (the signal is extended by zeros).
    #[default]
    Zero,
    /// Outside samples repeat the nearest edge sample.
    Clamp,
    /// The signal is periodic: index mod n (what the FFT's circular convolution assumes).
    Wrap,
    /// The signal is reflected with the edge sample repeated: `.. 1 0 | 0 1 .. n-1 | n-1 ..`.
    Mirror,
}

impl Boundary {
    /// Maps index `i` of a signal of length `n` into `0..n`, or `None` for a zero sample.
    /// `n == 0` always gives `None`.
    ///
    /// ```
    /// use nyquist_texture::convolve::Boundary;
    /// assert_eq!(Boundary::Zero.index(-1, 4), None);
    /// assert_eq!(Boundary::Clamp.index(-3, 4), Some(0));
    /// assert_eq!(Boundary::Wrap.index(-1, 4), Some(3));
    /// assert_eq!(Boundary::Mirror.index(-1, 4), Some(0));
    /// assert_eq!(Boundary::Mirror.index(5, 4), Some(2));
    /// ```
    #[inline]
    pub fn index(self, i: i64, n: usize) -> Option<usize> {
        if n == 0 {
            return None;
        }
        let n = n as i64;
        if (0..n).contains(&i) {
            return Some(i as usize);
        }
        let mapped = match self {
            Boundary::Zero => return None,
            Boundary::Clamp => i.clamp(0, n - 1),
            Boundary::Wrap => i.rem_euclid(n),
            Boundary::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m >= n { 2 * n - 1 - m } else { m }
            }
        };
        Some(mapped as usize)
    }
}

/// Why a kernel or a convolution input was rejected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConvolveError {
    /// A kernel needs at least one tap.
    #[error("a kernel needs at least one tap")]
    EmptyKernel,
    /// A kernel of a given width needs an odd width.
    #[error("a kernel of {0} taps has no centre tap: the width must be odd")]
    EvenWidth(usize),
    /// A tap is NaN or infinite.
    #[error("kernel tap {index} is not finite")]
    NonFiniteTap {
        /// Row-major index of the offending tap.
        index: usize,
    },
    /// The centre tap lies outside the kernel.
    #[error("kernel centre {centre} is outside a kernel of {len} taps")]
    CentreOutside {
        /// The requested centre.
        centre: usize,
        /// The kernel's length along that axis.
        len: usize,
    },
    /// The tap buffer does not hold width * height taps.
    #[error("kernel of {width}x{height} taps needs {expected} values, got {got}")]
    KernelSizeMismatch {
        /// Kernel width.
        width: usize,
        /// Kernel height.
        height: usize,
        /// width * height.
        expected: usize,
        /// What was given.
        got: usize,
    },
    /// A plane's buffer does not hold width * height samples (or a dimension is zero).
    #[error(
        "plane of {width}x{height} needs {expected} samples (and no zero dimension), got {got}"
    )]
    PlaneSizeMismatch {
        /// Plane width.
        width: usize,
        /// Plane height.
        height: usize,
        /// width * height.
        expected: usize,
        /// What was given.
        got: usize,
    },
    /// A Gaussian's standard deviation must be finite and positive (and not absurdly large).
    #[error("Gaussian sigma {0} must be finite, positive and at most 4096")]
    InvalidSigma(f32),
    /// A box filter needs a width of at least 1.
    #[error("a box filter needs a width of at least 1")]
    ZeroWidthBox,
}

fn check_taps(taps: &[f32]) -> Result<(), ConvolveError> {
    if taps.is_empty() {
        return Err(ConvolveError::EmptyKernel);
    }
    match taps.iter().position(|t| !t.is_finite()) {
        Some(index) => Err(ConvolveError::NonFiniteTap { index }),
        None => Ok(()),
    }
}

/// A 1D kernel: finite taps and the index of the centre tap (the one that weighs `s[x]` for
/// `out[x]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Kernel1D {
    taps: Vec<f32>,
    centre: usize,
}

impl Kernel1D {
    /// A kernel centred on tap `len / 2` (the middle one for odd lengths).
    pub fn new(taps: Vec<f32>) -> Result<Self, ConvolveError> {
        let centre = taps.len() / 2;
        Self::with_centre(taps, centre)
    }

    /// A kernel with an explicit centre tap.
    pub fn with_centre(taps: Vec<f32>, centre: usize) -> Result<Self, ConvolveError> {
        check_taps(&taps)?;
        if centre >= taps.len() {
            return Err(ConvolveError::CentreOutside {
                centre,
                len: taps.len(),
            });
        }
        Ok(Self { taps, centre })
    }

    /// The one-tap kernel `[1]`: convolution by it is the identity.
    pub fn identity() -> Self {
        Self {
            taps: vec![1.0],
            centre: 0,
        }
    }

    /// A box of `width` equal taps summing to 1 (centre `width / 2`).
    ///
    /// ```
    /// use nyquist_texture::convolve::Kernel1D;
    /// assert_eq!(Kernel1D::box_filter(4).unwrap().taps(), [0.25; 4]);
    /// ```
    pub fn box_filter(width: usize) -> Result<Self, ConvolveError> {
        if width == 0 {
            return Err(ConvolveError::ZeroWidthBox);
        }
        Self::new(vec![1.0 / width as f32; width])
    }

    /// A sampled Gaussian `exp(-x^2 / (2 sigma^2))`, truncated at radius `ceil(3 sigma)` and
    /// normalised to sum 1 (so it keeps the mean). `sigma` in samples, in `(0, 4096]`.
    ///
    /// ```
    /// use nyquist_texture::convolve::Kernel1D;
    /// let g = Kernel1D::gaussian(1.0).unwrap();
    /// assert_eq!(g.len(), 7);
    /// assert!((g.taps().iter().sum::<f32>() - 1.0).abs() < 1e-6);
    /// ```
    pub fn gaussian(sigma: f32) -> Result<Self, ConvolveError> {
        if !(sigma.is_finite() && sigma > 0.0 && sigma <= 4096.0) {
            return Err(ConvolveError::InvalidSigma(sigma));
        }
        let radius = (3.0 * sigma).ceil() as i64;
        let two_sigma2 = 2.0 * f64::from(sigma) * f64::from(sigma);
        let raw: Vec<f64> = (-radius..=radius)
            .map(|x| (-(x * x) as f64 / two_sigma2).exp())
            .collect();
        let sum: f64 = raw.iter().sum();
        Self::new(raw.iter().map(|w| (w / sum) as f32).collect())
    }

    /// A Gaussian cut to exactly `width` taps (odd, from 1), with `sigma = width / 6` so that
    /// the cut is at three sigma, normalised in f32: a kernel of a given width, as the
    /// benchmarks and the report sweep them.
    ///
    /// ```
    /// use nyquist_texture::convolve::Kernel1D;
    /// let g = Kernel1D::gaussian_of_width(15).unwrap();
    /// assert_eq!(g.len(), 15);
    /// assert!(Kernel1D::gaussian_of_width(4).is_err());
    /// ```
    pub fn gaussian_of_width(width: usize) -> Result<Self, ConvolveError> {
        if width.is_multiple_of(2) {
            return Err(ConvolveError::EvenWidth(width));
        }
        let sigma = width as f32 / 6.0;
        let r = (width / 2) as i32;
        let taps: Vec<f32> = (-r..=r)
            .map(|x| (-(x * x) as f32 / (2.0 * sigma * sigma)).exp())
            .collect();
        let sum: f32 = taps.iter().sum();
        Self::new(taps.iter().map(|t| t / sum).collect())
    }

    /// The taps, first to last.
    pub fn taps(&self) -> &[f32] {
        &self.taps
    }

    /// The index of the centre tap.
    pub fn centre(&self) -> usize {
        self.centre
    }

    /// The number of taps (never 0).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.taps.len()
    }
}

/// A dense 2D kernel, row-major, with its centre tap.
#[derive(Clone, Debug, PartialEq)]
pub struct Kernel2D {
    width: usize,
    height: usize,
    taps: Vec<f32>,
    centre_x: usize,
    centre_y: usize,
}

impl Kernel2D {
    /// A `width` x `height` kernel (row-major taps) centred on (`width / 2`, `height / 2`).
    pub fn new(width: usize, height: usize, taps: Vec<f32>) -> Result<Self, ConvolveError> {
        Self::with_centre(width, height, taps, width / 2, height / 2)
    }

    /// A kernel with an explicit centre tap (`centre_x`, `centre_y`).
    pub fn with_centre(
        width: usize,
        height: usize,
        taps: Vec<f32>,
        centre_x: usize,
        centre_y: usize,
    ) -> Result<Self, ConvolveError> {
        let expected = width.saturating_mul(height);
        if expected != taps.len() {
            return Err(ConvolveError::KernelSizeMismatch {
                width,
                height,
                expected,
                got: taps.len(),
            });
        }
        check_taps(&taps)?;
        if centre_x >= width {
            return Err(ConvolveError::CentreOutside {
                centre: centre_x,
                len: width,
            });
        }
        if centre_y >= height {
            return Err(ConvolveError::CentreOutside {
                centre: centre_y,
                len: height,
            });
        }
        Ok(Self {
            width,
            height,
            taps,
            centre_x,
            centre_y,
        })
    }

    /// The outer product `vertical[j] * horizontal[i]`: the dense form of a [`Separable`] kernel.
    pub fn outer(horizontal: &Kernel1D, vertical: &Kernel1D) -> Self {
        let taps = vertical
            .taps
            .iter()
            .flat_map(|&v| horizontal.taps.iter().map(move |&h| v * h))
            .collect();
        Self {
            width: horizontal.len(),
            height: vertical.len(),
            taps,
            centre_x: horizontal.centre,
            centre_y: vertical.centre,
        }
    }

    /// `a - b` with the two centres aligned, on the smallest kernel holding both.
    pub fn difference(a: &Kernel2D, b: &Kernel2D) -> Self {
        // Extent left/above and right/below the centre of the union.
        let left = a.centre_x.max(b.centre_x);
        let top = a.centre_y.max(b.centre_y);
        let right = (a.width - a.centre_x).max(b.width - b.centre_x);
        let bottom = (a.height - a.centre_y).max(b.height - b.centre_y);
        let (width, height) = (left + right, top + bottom);
        let mut taps = vec![0.0; width * height];
        for (k, sign) in [(a, 1.0), (b, -1.0)] {
            let (ox, oy) = (left - k.centre_x, top - k.centre_y);
            for j in 0..k.height {
                for i in 0..k.width {
                    taps[(oy + j) * width + ox + i] += sign * k.taps[j * k.width + i];
                }
            }
        }
        Self {
            width,
            height,
            taps,
            centre_x: left,
            centre_y: top,
        }
    }

    /// Identity minus `low`: keeps what the low-pass removes.
    ///
    /// ```
    /// use nyquist_texture::convolve::{Kernel2D, Separable};
    /// let hp = Kernel2D::high_pass(&Separable::box_filter(3).unwrap().to_kernel2d());
    /// // A high-pass kills constants: its taps sum to 0.
    /// assert!(hp.taps().iter().sum::<f32>().abs() < 1e-6);
    /// assert!((hp.taps()[4] - 8.0 / 9.0).abs() < 1e-6);
    /// ```
    pub fn high_pass(low: &Kernel2D) -> Self {
        let identity = Kernel2D::outer(&Kernel1D::identity(), &Kernel1D::identity());
        Self::difference(&identity, low)
    }

    /// `narrow - wide`: passes the frequencies the narrow low-pass keeps and the wide one removes
    /// (a difference of Gaussians when both are Gaussian).
    pub fn band_pass(narrow: &Kernel2D, wide: &Kernel2D) -> Self {
        Self::difference(narrow, wide)
    }

    /// Width in taps.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in taps.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The taps, row-major.
    pub fn taps(&self) -> &[f32] {
        &self.taps
    }

    /// The centre tap (x, y).
    pub fn centre(&self) -> (usize, usize) {
        (self.centre_x, self.centre_y)
    }
}

/// A separable 2D kernel: a horizontal pass, then a vertical one.
#[derive(Clone, Debug, PartialEq)]
pub struct Separable {
    /// The kernel along x (applied to rows).
    pub horizontal: Kernel1D,
    /// The kernel along y (applied to columns).
    pub vertical: Kernel1D,
}

impl Separable {
    /// The same 1D kernel along both axes.
    pub fn symmetric(kernel: Kernel1D) -> Self {
        Self {
            horizontal: kernel.clone(),
            vertical: kernel,
        }
    }

    /// A `width` x `width` box, each tap `1 / width^2`.
    pub fn box_filter(width: usize) -> Result<Self, ConvolveError> {
        Kernel1D::box_filter(width).map(Self::symmetric)
    }

    /// An isotropic Gaussian of standard deviation `sigma` samples.
    pub fn gaussian(sigma: f32) -> Result<Self, ConvolveError> {
        Kernel1D::gaussian(sigma).map(Self::symmetric)
    }

    /// The dense outer-product kernel.
    pub fn to_kernel2d(&self) -> Kernel2D {
        Kernel2D::outer(&self.horizontal, &self.vertical)
    }
}

// ---------------------------------------------------------------------------------------------
// Slices.

/// Pads a row-major `width` x `height` plane by the given margins, reading through `boundary`.
/// The result is `(width + left + right)` x `(height + top + bottom)`.
pub(crate) fn pad_plane(
    plane: &[f32],
    (width, height): (usize, usize),
    (left, right, top, bottom): (usize, usize, usize, usize),
    boundary: Boundary,
) -> Vec<f32> {
    let pw = width + left + right;
    let ph = height + top + bottom;
    // Source column of every padded column, computed once.
    let columns: Vec<Option<usize>> = (0..pw)
        .map(|x| boundary.index(x as i64 - left as i64, width))
        .collect();
    let mut out = vec![0.0; pw * ph];
    for (py, row) in out.chunks_exact_mut(pw).enumerate() {
        let Some(sy) = boundary.index(py as i64 - top as i64, height) else {
            continue;
        };
        let src = &plane[sy * width..(sy + 1) * width];
        // The interior is a straight copy; only the margins go through the column map.
        row[left..left + width].copy_from_slice(src);
        for (x, dst) in row.iter_mut().enumerate() {
            if x < left || x >= left + width {
                *dst = columns[x].map_or(0.0, |sx| src[sx]);
            }
        }
    }
    out
}

/// The margins (left, right, top, bottom) a kernel needs for a same-size output.
pub(crate) fn margins(kw: usize, kh: usize, cx: usize, cy: usize) -> (usize, usize, usize, usize) {
    (kw - 1 - cx, cx, kh - 1 - cy, cy)
}

/// `out[x] += sum_j k[j] * src[x + len - 1 - j]` for every `x` of `out`.
fn valid_row(src: &[f32], taps: &[f32], out: &mut [f32]) {
    let len = taps.len();
    for (j, &k) in taps.iter().enumerate() {
        let shifted = &src[len - 1 - j..len - 1 - j + out.len()];
        for (o, &s) in out.iter_mut().zip(shifted) {
            *o += k * s;
        }
    }
}

pub(crate) fn check_plane(plane: &[f32], width: usize, height: usize) -> Result<(), ConvolveError> {
    let expected = width.saturating_mul(height);
    if expected == 0 || plane.len() != expected {
        return Err(ConvolveError::PlaneSizeMismatch {
            width,
            height,
            expected,
            got: plane.len(),
        });
    }
    Ok(())
}

/// The same-length convolution of `signal` by `kernel`, outside samples read through `boundary`.
/// An empty signal gives an empty output.
pub fn convolve_1d(signal: &[f32], kernel: &Kernel1D, boundary: Boundary) -> Vec<f32> {
    if signal.is_empty() {
        return Vec::new();
    }
    let (left, right, _, _) = margins(kernel.len(), 1, kernel.centre, 0);
    let padded = pad_plane(signal, (signal.len(), 1), (left, right, 0, 0), boundary);
    let mut out = vec![0.0; signal.len()];
    valid_row(&padded, &kernel.taps, &mut out);
    out
}

/// The "valid" convolution: only the `signal.len() - kernel.len() + 1` outputs that need no
/// sample outside the signal (empty when the kernel is longer than the signal). Output `i` is
/// `sum_j k[j] * s[i + len - 1 - j]`, which is centred on sample `i + len - 1 - centre`.
pub fn convolve_1d_valid(signal: &[f32], kernel: &Kernel1D) -> Vec<f32> {
    let Some(n) = (signal.len() + 1).checked_sub(kernel.len()) else {
        return Vec::new();
    };
    let mut out = vec![0.0; n];
    if n > 0 {
        valid_row(signal, &kernel.taps, &mut out);
    }
    out
}

/// Convolves a row-major `width` x `height` plane by a dense 2D kernel (same-size output).
///
/// ```
/// use nyquist_texture::convolve::{Boundary, Kernel2D, convolve_2d};
/// // A kernel whose only tap is one to the right of its centre shifts the image right by one.
/// let k = Kernel2D::with_centre(2, 1, vec![0.0, 1.0], 0, 0).unwrap();
/// let out = convolve_2d(&[1.0, 2.0, 3.0, 4.0], 2, 2, &k, Boundary::Zero).unwrap();
/// assert_eq!(out, [0.0, 1.0, 0.0, 3.0]);
/// ```
pub fn convolve_2d(
    plane: &[f32],
    width: usize,
    height: usize,
    kernel: &Kernel2D,
    boundary: Boundary,
) -> Result<Vec<f32>, ConvolveError> {
    check_plane(plane, width, height)?;
    let m = margins(
        kernel.width,
        kernel.height,
        kernel.centre_x,
        kernel.centre_y,
    );
    let padded = pad_plane(plane, (width, height), m, boundary);
    let pw = width + kernel.width - 1;
    let mut out = vec![0.0; width * height];
    for (y, out_row) in out.chunks_exact_mut(width).enumerate() {
        for (j, k_row) in kernel.taps.chunks_exact(kernel.width).enumerate() {
            let py = y + kernel.height - 1 - j;
            valid_row(&padded[py * pw..(py + 1) * pw], k_row, out_row);
        }
    }
    Ok(out)
}

/// Convolves a row-major plane by a separable kernel: a horizontal pass over the padded rows,
/// then a vertical pass. Equal to [`convolve_2d`] with [`Separable::to_kernel2d`] up to
/// rounding.
pub fn convolve_separable(
    plane: &[f32],
    width: usize,
    height: usize,
    kernel: &Separable,
    boundary: Boundary,
) -> Result<Vec<f32>, ConvolveError> {
    check_plane(plane, width, height)?;
    let (h, v) = (&kernel.horizontal, &kernel.vertical);
    let m = margins(h.len(), v.len(), h.centre, v.centre);
    let padded = pad_plane(plane, (width, height), m, boundary);
    let pw = width + h.len() - 1;
    let ph = height + v.len() - 1;
    // Horizontal pass: every padded row (the vertical pass needs the top and bottom margins).
    let mut rows = vec![0.0; width * ph];
    for (src, dst) in padded.chunks_exact(pw).zip(rows.chunks_exact_mut(width)) {
        valid_row(src, &h.taps, dst);
    }
    // Vertical pass: out row y = sum_j v[j] * rows[y + len - 1 - j], a whole row at a time.
    let mut out = vec![0.0; width * height];
    for (y, out_row) in out.chunks_exact_mut(width).enumerate() {
        for (j, &k) in v.taps.iter().enumerate() {
            let r = y + v.len() - 1 - j;
            for (o, &s) in out_row.iter_mut().zip(&rows[r * width..(r + 1) * width]) {
                *o += k * s;
            }
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Images.

/// The four linear channels of an image as row-major planes.
pub(crate) fn image_planes(image: &Image2D) -> [Vec<f32>; 4] {
    let texels = image.to_linear();
    std::array::from_fn(|c| texels.iter().map(|t| t[c]).collect())
}

/// An [`TexelFormat::Rgba32F`] image from four row-major planes of `width` x `height`.
pub(crate) fn image_from_planes(width: u32, height: u32, planes: &[Vec<f32>; 4]) -> Image2D {
    let texels: Vec<Vec4> = (0..planes[0].len())
        .map(|i| Vec4::new(planes[0][i], planes[1][i], planes[2][i], planes[3][i]))
        .collect();
    Image2D::from_linear(width, height, TexelFormat::Rgba32F, &texels)
        .expect("the planes have the source image's valid size")
}

fn map_planes(
    image: &Image2D,
    mut f: impl FnMut(&[f32], usize, usize) -> Result<Vec<f32>, ConvolveError>,
) -> Image2D {
    let (w, h) = (image.width() as usize, image.height() as usize);
    let planes = image_planes(image).map(|p| f(&p, w, h).expect("an image's planes are valid"));
    image_from_planes(image.width(), image.height(), &planes)
}

/// Convolves every linear channel (alpha too) of an image by a dense kernel. The result is
/// [`TexelFormat::Rgba32F`] whatever the input format, so negative and out-of-range values
/// (high-pass, band-pass) survive.
pub fn convolve_image(image: &Image2D, kernel: &Kernel2D, boundary: Boundary) -> Image2D {
    map_planes(image, |p, w, h| convolve_2d(p, w, h, kernel, boundary))
}

/// Convolves every linear channel of an image by a separable kernel (the fast low-pass).
///
/// ```
/// use nyquist_math::glam::Vec4;
/// use nyquist_texture::convolve::{Boundary, Separable, convolve_image_separable};
/// use nyquist_texture::{Image2D, TexelFormat};
/// let img = Image2D::from_fn(8, 8, TexelFormat::Rgba32F, |x, _| Vec4::splat((x % 2) as f32)).unwrap();
/// let blurred = convolve_image_separable(&img, &Separable::box_filter(2).unwrap(), Boundary::Wrap);
/// // A 2-wide box averages each pair of columns: the stripes become flat grey.
/// assert!((blurred.fetch(3, 3) - Vec4::splat(0.5)).abs().max_element() < 1e-6);
/// ```
pub fn convolve_image_separable(
    image: &Image2D,
    kernel: &Separable,
    boundary: Boundary,
) -> Image2D {
    map_planes(image, |p, w, h| {
        convolve_separable(p, w, h, kernel, boundary)
    })
}

/// `image - low_pass(image)`: the detail a low-pass removes (identity minus low-pass), computed
/// with the separable low-pass.
pub fn high_pass_image(image: &Image2D, low: &Separable, boundary: Boundary) -> Image2D {
    let low_passed = convolve_image_separable(image, low, boundary);
    combine(image, &low_passed, |a, b| a - b)
}

/// `narrow(image) - wide(image)`: the band between two low-pass cut-offs.
pub fn band_pass_image(
    image: &Image2D,
    narrow: &Separable,
    wide: &Separable,
    boundary: Boundary,
) -> Image2D {
    let a = convolve_image_separable(image, narrow, boundary);
    let b = convolve_image_separable(image, wide, boundary);
    combine(&a, &b, |a, b| a - b)
}

fn combine(a: &Image2D, b: &Image2D, f: impl Fn(Vec4, Vec4) -> Vec4) -> Image2D {
    let texels: Vec<Vec4> = a
        .to_linear()
        .into_iter()
        .zip(b.to_linear())
        .map(|(x, y)| f(x, y))
        .collect();
    Image2D::from_linear(a.width(), a.height(), TexelFormat::Rgba32F, &texels)
        .expect("same size as a valid image")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn difference_aligns_centres() {
        let a = Kernel2D::new(1, 1, vec![1.0]).unwrap();
        let b = Kernel2D::new(3, 1, vec![1.0, 2.0, 3.0]).unwrap();
        let d = Kernel2D::difference(&a, &b);
        assert_eq!((d.width(), d.height(), d.centre()), (3, 1, (1, 0)));
        assert_eq!(d.taps(), [-1.0, -1.0, -3.0]);
    }

    #[test]
    fn pad_mirror_wider_than_signal() {
        let p = pad_plane(&[1.0, 2.0], (2, 1), (3, 3, 0, 0), Boundary::Mirror);
        // .. 2 1 | 1 2 | 2 1 ..
        assert_eq!(p, [2.0, 2.0, 1.0, 1.0, 2.0, 2.0, 1.0, 1.0]);
    }
}
