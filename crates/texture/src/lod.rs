//! Level of detail from screen-space derivatives (the Vulkan / OpenGL scale-factor rule).
//!
//! In: derivatives of the texture coordinates along screen x and y. Out: lambda, the
//! (fractional) mip level: lambda = log2(rho) + bias, clamped, where
//! rho = max(|(du/dx, dv/dx)|, |(du/dy, dv/dy)|) measured in level-0 texels.

use nyquist_math::glam::Vec2;

/// Derivatives of the texture coordinates (u, v) along screen x and y, in uv units per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Derivatives {
    /// du/dx.
    pub dudx: f32,
    /// dv/dx.
    pub dvdx: f32,
    /// du/dy.
    pub dudy: f32,
    /// dv/dy.
    pub dvdy: f32,
}

impl Derivatives {
    /// No footprint at all (a point sample): every filter magnifies.
    pub const ZERO: Self = Self {
        dudx: 0.0,
        dvdx: 0.0,
        dudy: 0.0,
        dvdy: 0.0,
    };

    /// From the two screen-axis vectors d(uv)/dx and d(uv)/dy.
    pub const fn from_vectors(duv_dx: Vec2, duv_dy: Vec2) -> Self {
        Self {
            dudx: duv_dx.x,
            dvdx: duv_dx.y,
            dudy: duv_dy.x,
            dvdy: duv_dy.y,
        }
    }

    /// d(uv)/dx.
    pub const fn dx(&self) -> Vec2 {
        Vec2::new(self.dudx, self.dvdx)
    }

    /// d(uv)/dy.
    pub const fn dy(&self) -> Vec2 {
        Vec2::new(self.dudy, self.dvdy)
    }

    /// Derivatives from a 2x2 quad of uvs, as GPUs take them: `quad` is in the order
    /// top-left, top-right, bottom-left, bottom-right; dx from the top row, dy from the left column
    /// (OpenGL's "coarse" derivatives, one footprint for the whole quad).
    pub fn from_quad(quad: [Vec2; 4]) -> Self {
        Self::from_vectors(quad[1] - quad[0], quad[2] - quad[0])
    }
}

/// The scale factor rho in texels: the longer of the two screen-axis derivative vectors, each
/// scaled by the level-0 size (u by the width, v by the height).
///
/// ```
/// use nyquist_texture::lod::{Derivatives, scale_factor};
/// let d = Derivatives { dudx: 1.0 / 64.0, dvdx: 0.0, dudy: 0.0, dvdy: 1.0 / 128.0 };
/// assert_eq!(scale_factor(&d, 256, 256), 4.0);
/// ```
pub fn scale_factor(d: &Derivatives, width: u32, height: u32) -> f32 {
    let (w, h) = (width as f32, height as f32);
    let px = Vec2::new(d.dudx * w, d.dvdx * h).length();
    let py = Vec2::new(d.dudy * w, d.dvdy * h).length();
    px.max(py)
}

/// lambda = log2(rho) before bias and clamps (may be -inf for a zero footprint, NaN for NaN input).
///
/// ```
/// use nyquist_texture::lod::{Derivatives, lod_from_derivatives};
/// let d = Derivatives { dudx: 4.0 / 1024.0, dvdx: 0.0, dudy: 0.0, dvdy: 1.0 / 1024.0 };
/// assert_eq!(lod_from_derivatives(&d, 1024, 1024), 2.0);
/// ```
pub fn lod_from_derivatives(d: &Derivatives, width: u32, height: u32) -> f32 {
    scale_factor(d, width, height).log2()
}

/// The cheaper scale factor that llvmpipe uses by default (without `GALLIVM_PERF=no_rho_approx`):
/// the largest absolute texel-space derivative component, max(|du/dx|, |dv/dx|, |du/dy|, |dv/dy|)
/// in texels. It equals [`scale_factor`] for axis-aligned footprints and is up to sqrt(2) smaller
/// (half a level sharper) on diagonals.
pub fn scale_factor_max_component(d: &Derivatives, width: u32, height: u32) -> f32 {
    let (w, h) = (width as f32, height as f32);
    (d.dudx * w)
        .abs()
        .max((d.dudy * w).abs())
        .max((d.dvdx * h).abs())
        .max((d.dvdy * h).abs())
}

/// Bias and clamps applied to lambda, as a sampler states them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LodControl {
    /// Added to lambda before clamping (positive: blurrier).
    pub bias: f32,
    /// Smallest lambda (0 = never sharper than the base level).
    pub min_lod: f32,
    /// Largest lambda; it is also clamped to the last level of the texture.
    pub max_lod: f32,
}

impl Default for LodControl {
    fn default() -> Self {
        Self {
            bias: 0.0,
            min_lod: -1000.0,
            max_lod: 1000.0,
        }
    }
}

impl LodControl {
    /// Applies bias and clamps. NaN (from NaN derivatives) becomes `min_lod`, the sharpest
    /// allowed level; -inf (a zero footprint) clamps to `min_lod` and +inf to `max_lod`.
    ///
    /// ```
    /// use nyquist_texture::lod::LodControl;
    /// let c = LodControl { bias: 0.5, min_lod: 0.0, max_lod: 4.0 };
    /// assert_eq!(c.apply(1.0), 1.5);
    /// assert_eq!(c.apply(f32::NAN), 0.0);
    /// assert_eq!(c.apply(f32::INFINITY), 4.0);
    /// ```
    pub fn apply(&self, lambda: f32) -> f32 {
        let l = lambda + self.bias;
        // NaN sorts as "as sharp as allowed"; f32::max/min ignore a NaN operand and never panic,
        // so even NaN clamps in a sampler leave a usable value.
        let l = if l.is_nan() { f32::NEG_INFINITY } else { l };
        let clamped = l.max(self.min_lod).min(self.max_lod);
        if clamped.is_nan() { 0.0 } else { clamped }
    }
}
