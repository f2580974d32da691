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
#[inline(always)]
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
#[inline(always)]
pub fn lod_from_derivatives(d: &Derivatives, width: u32, height: u32) -> f32 {
    log2(scale_factor(d, width, height))
}

/// log2(x) for levels of detail, within 2 ulp (or 2^-25 near 1), exact at powers of two: the
/// crate's one logarithm of a footprint, so that [`crate::Texture2D::sample`] and the 8-lane
/// sampler of [`crate::batch`] share its bits.
///
/// Plain float and integer operations without branches or tables (no libm call), so eight
/// lanes of it are a few dozen vector instructions: x = 2^e m with m in [sqrt(1/2), sqrt(2)),
/// ln(m) from Cephes' `logf` polynomial in m - 1, and log2(x) = e + ln(m) log2(e). Zero gives
/// -inf, +inf gives +inf, negative numbers and NaN give NaN, as `f32::log2` does.
///
/// ```
/// use nyquist_texture::lod::log2;
/// assert_eq!(log2(8.0), 3.0);
/// assert_eq!(log2(0.25), -2.0);
/// assert!((log2(10.0) - 10f64.log2() as f32).abs() <= 2.0 * f32::EPSILON * 4.0);
/// assert_eq!(log2(0.0), f32::NEG_INFINITY);
/// assert!(log2(-1.0).is_nan() && log2(f32::NAN).is_nan());
/// ```
#[inline(always)]
pub fn log2(x: f32) -> f32 {
    const SQRT_2: f32 = std::f32::consts::SQRT_2;
    // Subnormals are scaled into the normal range first, by 2^23.
    let subnormal = x < f32::MIN_POSITIVE;
    let scaled = if subnormal { x * 8_388_608.0 } else { x };
    let bits = scaled.to_bits() as i32;
    let e = ((bits >> 23) & 0xff) - 127 - if subnormal { 23 } else { 0 };
    let m = f32::from_bits(((bits & 0x007f_ffff) | 0x3f80_0000) as u32);
    // m in [1, 2) to [sqrt(1/2), sqrt(2)); halving is exact, and so is m - 1 (Sterbenz).
    let high = m > SQRT_2;
    let (m, e) = if high { (m * 0.5, e + 1) } else { (m, e) };
    let f = m - 1.0;
    let z = f * f;
    // Cephes' polynomial c0 f^8 + c1 f^7 + ... + c8, by Estrin's scheme (a short dependency
    // chain: the lanes wait on it).
    let z2 = z * z;
    let q0 = -2.499_999_4e-1 * f + 3.333_333e-1;
    let q1 = -1.666_805_8e-1 * f + 2.000_071_4e-1;
    let q2 = -1.242_014_1e-1 * f + 1.424_932_3e-1;
    let q3 = -1.151_461e-1 * f + 1.167_699_9e-1;
    let r0 = q1 * z + q0;
    let r1 = q3 * z + q2;
    let poly = 7.037_683_6e-2 * (z2 * z2) + (r1 * z2 + r0);
    let p = poly * f * z;
    let ln = f + (p - 0.5 * z);
    let r = ln * std::f32::consts::LOG2_E + e as f32;
    if x > 0.0 && x < f32::INFINITY {
        r
    } else if x == 0.0 {
        f32::NEG_INFINITY
    } else if x == f32::INFINITY {
        x
    } else {
        f32::NAN
    }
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
    #[inline(always)]
    pub fn apply(&self, lambda: f32) -> f32 {
        let l = lambda + self.bias;
        // NaN sorts as "as sharp as allowed"; f32::max/min ignore a NaN operand and never panic,
        // so even NaN clamps in a sampler leave a usable value.
        let l = if l.is_nan() { f32::NEG_INFINITY } else { l };
        let clamped = l.max(self.min_lod).min(self.max_lod);
        if clamped.is_nan() { 0.0 } else { clamped }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`log2`] against f64 over every binade, subnormals included: within 2 ulp of the
    /// result, or 2^-25 where the result is near 0; exact at powers of two.
    #[test]
    fn log2_is_within_two_ulp() {
        let mut worst = 0.0f64;
        let mut x = f32::from_bits(1);
        while x < f32::MAX {
            for y in [
                x,
                x.next_up(),
                x * 1.000_3,
                x * 1.414,
                x * 1.415,
                x * 1.9999,
            ] {
                if !y.is_finite() {
                    continue;
                }
                let want = f64::from(y).log2();
                let got = f64::from(log2(y));
                let ulp = f64::from((want as f32).abs().next_up() - (want as f32).abs());
                let err = (got - want).abs() / ulp.max(2f64.powi(-25) / 2.0);
                worst = worst.max(err);
                assert!(err <= 2.0, "log2({y:e}) = {got}, want {want}");
            }
            // Subnormals advance by at least one step.
            x = (x * 1.013).max(x.next_up());
        }
        for e in -149i32..128 {
            let bits = if e < -126 {
                1 << (e + 149)
            } else {
                ((e + 127) as u32) << 23
            };
            assert_eq!(log2(f32::from_bits(bits)), e as f32);
        }
        assert!(worst > 0.0);
        assert_eq!(log2(f32::INFINITY), f32::INFINITY);
        assert_eq!(log2(-0.0), f32::NEG_INFINITY);
        assert!(log2(-1e-30).is_nan() && log2(f32::NEG_INFINITY).is_nan());
    }
}
