//! The specular power `x^p` for `x` in [0, 1], fast, branch-free per lane, and accurate.
//!
//! In: a cosine `x` (clamped to [0, 1]) and the exponent `p >= 0`. Out: `x^p`.
//!
//! `f32::powf` calls the C library once per value, which stops LLVM from vectorizing a batch,
//! so the kernels use one of two methods, chosen once per material by [`SpecularExponent::new`]:
//!
//! - **Integer `p` up to 256** (every exponent the course uses: 150, 32, ...): repeated squaring,
//!   `x^150 = x^2 * x^4 * x^16 * x^128`, that is `floor(log2 p)` squarings and one multiply per
//!   further set bit of `p`; 10 multiplications for 150. The loop runs over the bits of `p`,
//!   which are the same for every lane, so the lanes never diverge. Each squaring doubles the
//!   relative error already present and adds half an ulp, so the bound is about `p` half-ulps;
//!   measured: see the table in the crate README (`tests/pow.rs` asserts it).
//! - **Any other `p`**: `x^p = 2^(p log2 x)`. `log2` from the float's exponent field plus the
//!   odd series of `atanh` on the mantissa reduced to [sqrt(1/2), sqrt(2)), which is accurate
//!   *relative to* `log2 x` near `x = 1` (where the specular peak lives); `exp2` by splitting
//!   `y = n + f`, `|f| <= 1/2`, a degree-7 Taylor polynomial for `2^f` and `2^n` built in the
//!   exponent bits. Above [`SpecularExponent::MAX_SQUARING`] integer exponents take this path
//!   too: its error grows with `|p log2 x|` (at most 126 before the result underflows), not
//!   with `p`.
//!
//! Results below `2^-126` are flushed to zero (an absolute error under 1.2e-38).

use crate::error::ParameterError;
use crate::lanes::Lanes;

/// A validated specular exponent `p`: finite and non-negative, with the method that evaluates
/// `x^p` chosen once (see the module docs).
///
/// ```
/// use nyquist_shade::SpecularExponent;
/// let p = SpecularExponent::new(150.0).unwrap();
/// assert_eq!(p.value(), 150.0);
/// let exact = f64::from(0.99f32).powf(150.0);
/// assert!((f64::from(p.pow(0.99)) - exact).abs() < 1e-5 * exact);
/// assert!(SpecularExponent::new(-1.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularExponent {
    p: f32,
    method: Method,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Method {
    RepeatedSquaring(u32),
    Exp2Log2,
}

impl SpecularExponent {
    /// The largest integer exponent evaluated by repeated squaring; larger ones, and every
    /// non-integer one, use `exp2(p * log2 x)`, whose error does not grow with `p`. 256 is
    /// where the two methods' measured worst relative errors cross (about 1.2e-5 each).
    pub const MAX_SQUARING: u32 = 256;

    /// Validates `p` (finite, `p >= 0`; the error names it `"exponent p"`) and picks the method.
    pub fn new(p: f32) -> Result<Self, ParameterError> {
        if !p.is_finite() {
            return Err(ParameterError::NonFinite("exponent p"));
        }
        if p < 0.0 {
            return Err(ParameterError::Negative("exponent p"));
        }
        // `p` is finite and non-negative, so the cast is exact whenever `fract() == 0`.
        let method = if p.fract() == 0.0 && p <= Self::MAX_SQUARING as f32 {
            Method::RepeatedSquaring(p as u32)
        } else {
            Method::Exp2Log2
        };
        Ok(Self { p, method })
    }

    /// An integer exponent, which needs no validation (exact in `f32` up to 2^24, rounded to
    /// the nearest `f32` beyond).
    ///
    /// ```
    /// use nyquist_shade::SpecularExponent;
    /// assert_eq!(SpecularExponent::integer(150), SpecularExponent::new(150.0).unwrap());
    /// ```
    pub const fn integer(e: u32) -> Self {
        let p = e as f32;
        let method = if e <= Self::MAX_SQUARING {
            Method::RepeatedSquaring(e)
        } else {
            Method::Exp2Log2
        };
        Self { p, method }
    }

    /// The exponent `p`.
    pub fn value(self) -> f32 {
        self.p
    }

    /// Whether `x^p` is evaluated by repeated squaring (true) or by `exp2(p * log2 x)`.
    pub fn uses_repeated_squaring(self) -> bool {
        matches!(self.method, Method::RepeatedSquaring(_))
    }

    /// `x^p` for `x` clamped to [0, 1] (a NaN `x` counts as 0), with `0^0 = 1`.
    pub fn pow(self, x: f32) -> f32 {
        self.pow_lanes(Lanes([x])).0[0]
    }

    /// `x^p` on every lane, `x` clamped to [0, 1] first.
    #[inline(always)]
    pub(crate) fn pow_lanes<const N: usize>(self, x: Lanes<N>) -> Lanes<N> {
        let x = x.max(0.0).min(1.0);
        match self.method {
            Method::RepeatedSquaring(e) => pow_repeated_squaring_lanes(x, e),
            Method::Exp2Log2 => x.map(|x| exp2_log2_lane(x, self.p)),
        }
    }
}

impl SpecularExponent {
    /// `x^p` from `q = x^2` (`q` clamped to [0, 1] first, NaN to 0), for a caller that has
    /// the square of the cosine and not the cosine: Blinn-Phong's `(N.H)^p` as
    /// `((N.(L+V))^2 / |L+V|^2)^(p/2)`, which needs no square root for `H`. An even integer
    /// `p` is `q^(p/2)` by repeated squaring (one squaring fewer than `x^p`); an odd one is
    /// `q^((p-1)/2) sqrt(q)`; any other `p` is `2^((p/2) log2 q)`.
    ///
    /// ```
    /// use nyquist_shade::SpecularExponent;
    /// let p = SpecularExponent::integer(150);
    /// let exact = 0.99f64.powf(150.0);
    /// assert!((f64::from(p.pow_of_square(0.99 * 0.99)) - exact).abs() < 1e-5 * exact);
    /// assert_eq!(p.pow_of_square(0.0), 0.0);
    /// ```
    pub fn pow_of_square(self, q: f32) -> f32 {
        self.pow_of_square_lanes(Lanes([q])).0[0]
    }

    /// [`Self::pow_of_square`] on every lane.
    #[inline(always)]
    pub(crate) fn pow_of_square_lanes<const N: usize>(self, q: Lanes<N>) -> Lanes<N> {
        let q = q.max(0.0).min(1.0);
        match self.method {
            Method::RepeatedSquaring(e) if e % 2 == 0 => pow_repeated_squaring_lanes(q, e / 2),
            Method::RepeatedSquaring(e) => pow_repeated_squaring_lanes(q, e / 2) * q.map(f32::sqrt),
            Method::Exp2Log2 => q.map(|q| exp2_log2_lane(q, 0.5 * self.p)),
        }
    }
}

/// `x^e` by repeated squaring: the bits of `e` from the lowest, multiplying the running power of
/// `x` into the result at each set bit. `x^0 = 1` for every `x`, zero included.
///
/// ```
/// use nyquist_shade::pow::pow_repeated_squaring;
/// assert_eq!(pow_repeated_squaring(0.5, 10), 0.5f32.powi(10));
/// assert_eq!(pow_repeated_squaring(0.0, 0), 1.0);
/// ```
pub fn pow_repeated_squaring(x: f32, e: u32) -> f32 {
    pow_repeated_squaring_lanes(Lanes([x]), e).0[0]
}

/// `x^p = 2^(p log2 x)` for `x` in [0, 1] and `p > 0` (see the module docs); 0 for `x <= 0`.
///
/// ```
/// use nyquist_shade::pow::pow_exp2_log2;
/// let exact = f64::from(0.9f32).powf(2.5);
/// assert!((f64::from(pow_exp2_log2(0.9, 2.5)) - exact).abs() < 1e-6);
/// assert_eq!(pow_exp2_log2(0.0, 2.5), 0.0);
/// ```
pub fn pow_exp2_log2(x: f32, p: f32) -> f32 {
    exp2_log2_lane(x, p)
}

#[inline(always)]
pub(crate) fn pow_repeated_squaring_lanes<const N: usize>(x: Lanes<N>, e: u32) -> Lanes<N> {
    let mut result = Lanes::splat(1.0);
    let mut power = x; // x^(2^k) at bit k
    let mut bits = e;
    while bits != 0 {
        if bits & 1 == 1 {
            result = result * power;
        }
        bits >>= 1;
        if bits != 0 {
            power = power * power;
        }
    }
    result
}

// log2(m) = (2 / ln 2) atanh(s) = (2 / ln 2) (s + s^3/3 + s^5/5 + ...), s = (m - 1) / (m + 1).
// With m in [sqrt(1/2), sqrt(2)), |s| <= 0.1716 and the first omitted term is below 2e-9 of the
// sum, relative.
const LOG2_C1: f32 = 2.885_39; // 2 / ln 2
const LOG2_C3: f32 = 0.961_796_7; // 2 / (3 ln 2)
const LOG2_C5: f32 = 0.577_078; // 2 / (5 ln 2)
const LOG2_C7: f32 = 0.412_198_57; // 2 / (7 ln 2)
const LOG2_C9: f32 = 0.320_598_9; // 2 / (9 ln 2)

// 2^f = e^(f ln 2) = sum (ln 2)^k / k! f^k; for |f| <= 1/2 the first omitted term (k = 8) is
// below 6e-9.
const EXP2_C1: f32 = core::f32::consts::LN_2;
const EXP2_C2: f32 = 0.240_226_5;
const EXP2_C3: f32 = 0.055_504_11;
const EXP2_C4: f32 = 0.009_618_129;
const EXP2_C5: f32 = 0.001_333_355_8;
const EXP2_C6: f32 = 0.000_154_035_3;
const EXP2_C7: f32 = 0.000_015_252_734;

/// One lane of `2^(p log2 x)`; branch-free (the `if`s become selects).
#[inline(always)]
fn exp2_log2_lane(x: f32, p: f32) -> f32 {
    // Split x = m 2^e, m in [sqrt(1/2), sqrt(2)); subnormal x is first scaled by 2^24.
    let subnormal = x < f32::MIN_POSITIVE;
    let scaled = if subnormal { x * 16_777_216.0 } else { x };
    let bits = scaled.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127 - if subnormal { 24 } else { 0 };
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > core::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }

    // log2 x = e + log2 m.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let log2_m = s * (LOG2_C1 + s2 * (LOG2_C3 + s2 * (LOG2_C5 + s2 * (LOG2_C7 + s2 * LOG2_C9))));
    let y = p * (e as f32 + log2_m);

    // 2^y = 2^n 2^f with n = round(y) and f = y - n in [-1/2, 1/2]. Adding 1.5 * 2^23 rounds
    // to an integer (the float's ulp there is 1), and leaves the integer in the low mantissa
    // bits: no float-to-int conversion, which would not vectorize on SSE2.
    const ROUNDER: f32 = 12_582_912.0; // 1.5 * 2^23
    let y_clamped = y.max(-126.0);
    let shifted = y_clamped + ROUNDER;
    let f = y_clamped - (shifted - ROUNDER);
    let two_f = 1.0
        + f * (EXP2_C1
            + f * (EXP2_C2
                + f * (EXP2_C3 + f * (EXP2_C4 + f * (EXP2_C5 + f * (EXP2_C6 + f * EXP2_C7))))));
    // n + 127 in the exponent field; n is in [-126, 0], so the field is in [1, 127].
    let biased = shifted
        .to_bits()
        .wrapping_sub(ROUNDER.to_bits())
        .wrapping_add(127);
    let two_n = f32::from_bits(biased << 23);
    if x > 0.0 && y >= -126.0 {
        two_f * two_n
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_choice_follows_integrality_and_size() {
        assert!(
            SpecularExponent::new(150.0)
                .unwrap()
                .uses_repeated_squaring()
        );
        assert!(SpecularExponent::new(0.0).unwrap().uses_repeated_squaring());
        assert!(
            !SpecularExponent::new(150.5)
                .unwrap()
                .uses_repeated_squaring()
        );
        assert!(!SpecularExponent::new(1e4).unwrap().uses_repeated_squaring());
        assert_eq!(
            SpecularExponent::new(f32::NAN),
            Err(ParameterError::NonFinite("exponent p"))
        );
    }

    #[test]
    fn zero_to_the_zero_is_one_and_x_is_clamped() {
        let p0 = SpecularExponent::new(0.0).unwrap();
        assert_eq!(p0.pow(0.0), 1.0);
        assert_eq!(p0.pow(f32::NAN), 1.0);
        let p = SpecularExponent::new(2.5).unwrap();
        assert_eq!(p.pow(-3.0), 0.0);
        assert_eq!(p.pow(1.5), 1.0);
        assert_eq!(p.pow(f32::NAN), 0.0);
    }
}
