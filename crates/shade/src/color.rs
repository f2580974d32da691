//! Color encoding at the edges of the pipeline: linear RGB inside, 8-bit values outside.
//!
//! In: linear-light RGB as `f32` (what every shading function here returns). Out: 8-bit
//! channel values, either sRGB-encoded (the gamma-correct pipeline) or written straight
//! (the course's convention and the benchmark scene's).
//!
//! # What the gamma-correct pipeline changes
//!
//! The reflection model adds and scales *light*, which is only meaningful on values
//! proportional to radiance. A gamma-correct pipeline therefore
//! 1. decodes every sRGB input (texture texels, colors picked in an image editor) to linear
//!    with [`srgb_to_linear`] before shading (`kd = srgb_to_linear(texel)`),
//! 2. shades in linear space (this crate, unchanged), and
//! 3. encodes the result once, at the end, with [`Encoding::Srgb`].
//!
//! The course's pipeline skips steps 1 and 3 ([`Encoding::Linear`]: the value is written as
//! is). The visible differences: a surface lit at `n.l = 0.5` shows 50 % of its *linear*
//! value, which sRGB encodes as 188/255 rather than 128/255, so gamma-correct images have
//! softer, wider terminators and less saturated highlights; the falloff `1/r^2` looks like
//! `1/r^2` only after encoding; and sums of lights no longer clip as early. The tests in
//! `tests/model.rs` pin these numbers.
//!
//! Clamping here is `x.max(0.0).min(1.0)`, not `f32::clamp`, on purpose: it maps NaN to 0
//! (`f32::max` returns the non-NaN operand) where `clamp` would pass NaN through.
#![allow(clippy::manual_clamp)]

use nyquist_math::glam::Vec3;

/// How a linear value becomes an 8-bit channel value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Written as is: `round(clamp(c, 0, 1) * 255)`. The course's (and the benchmark scene's)
    /// convention: no color management.
    #[default]
    Linear,
    /// Encoded with the sRGB transfer function (IEC 61966-2-1) first: the gamma-correct
    /// pipeline.
    Srgb,
}

/// The sRGB transfer function (IEC 61966-2-1): linear light in [0, 1] to the encoded value.
/// Inputs outside [0, 1] are clamped; NaN gives 0.
///
/// ```
/// use nyquist_shade::color::srgb_from_linear;
/// assert!((srgb_from_linear(0.5) - 0.735_356_7).abs() < 1e-6);
/// assert_eq!(srgb_from_linear(0.0), 0.0);
/// ```
pub fn srgb_from_linear(linear: f32) -> f32 {
    let c = linear.max(0.0).min(1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse sRGB transfer function: an encoded value in [0, 1] to linear light. Inputs
/// outside [0, 1] are clamped; NaN gives 0.
///
/// ```
/// use nyquist_shade::color::srgb_to_linear;
/// assert!((srgb_to_linear(0.735_356_7) - 0.5).abs() < 1e-6);
/// ```
pub fn srgb_to_linear(encoded: f32) -> f32 {
    let c = encoded.max(0.0).min(1.0);
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A linear value in [0, 1] to an 8-bit channel value: clamp, encode, `floor(v * 255 + 0.5)`.
/// NaN gives 0.
///
/// ```
/// use nyquist_shade::color::{to_unorm8, Encoding};
/// assert_eq!(to_unorm8(0.5, Encoding::Linear), 128);
/// assert_eq!(to_unorm8(0.5, Encoding::Srgb), 188);
/// assert_eq!(to_unorm8(7.0, Encoding::Linear), 255);
/// ```
pub fn to_unorm8(linear: f32, encoding: Encoding) -> u8 {
    match encoding {
        Encoding::Linear => (linear.max(0.0).min(1.0) * 255.0 + 0.5).floor() as u8,
        Encoding::Srgb => SrgbEncoder::get().encode(linear),
    }
}

/// `to_unorm8(c, Encoding::Srgb)` by the formula, for `c` already in [0, 1].
fn srgb_unorm8_direct(c: f32) -> u8 {
    (srgb_from_linear(c) * 255.0 + 0.5).floor() as u8
}

/// Bit pattern of 2^-13, below the first code boundary (about 1.52e-4): every input below it
/// encodes to 0.
const LOW_BITS: u32 = 0x3900_0000;
/// Bucket width in bit patterns: 2^7 buckets per octave, so that no bucket holds two code
/// boundaries (the densest octave, [1/2, 1], holds 67; tested).
const BUCKET_SHIFT: u32 = 16;
/// Buckets from 2^-13 to 1.0 inclusive.
const BUCKETS: usize = ((0x3F80_0000 - LOW_BITS) >> BUCKET_SHIFT) as usize + 1;

/// The sRGB 8-bit encoding by table, equal to the formula `floor(srgb(c) * 255 + 0.5)` to the
/// bit (tested), at a table read and one comparison per channel.
///
/// The encoding is non-decreasing in its input, so the code of `c` is the number of the 255
/// code boundaries at or below `c`. Non-negative floats order as their bit patterns do; the
/// patterns from 2^-13 to 1 fall into 1,665 buckets of 2^16 patterns, each holding at
/// most one boundary. So the code is the code of the bucket's first value, plus one if `c` has
/// reached the next boundary.
///
/// ```
/// use nyquist_shade::color::SrgbEncoder;
/// let srgb = SrgbEncoder::get();
/// assert_eq!([srgb.encode(0.0), srgb.encode(0.5), srgb.encode(1.0)], [0, 188, 255]);
/// assert_eq!(srgb.encode(f32::NAN), 0);
/// ```
pub struct SrgbEncoder {
    /// `boundary[b]`: the smallest input that encodes to `b + 1` or more; `boundary[255]` is
    /// infinite.
    boundary: [f32; 256],
    /// The code of each bucket's first bit pattern.
    start: [u8; BUCKETS],
}

impl SrgbEncoder {
    /// The tables, built on first use.
    pub fn get() -> &'static SrgbEncoder {
        static TABLES: std::sync::OnceLock<SrgbEncoder> = std::sync::OnceLock::new();
        TABLES.get_or_init(|| {
            let found = srgb_boundaries();
            SrgbEncoder {
                boundary: std::array::from_fn(|b| found.get(b).copied().unwrap_or(f32::INFINITY)),
                start: std::array::from_fn(|i| {
                    srgb_unorm8_direct(f32::from_bits(LOW_BITS + ((i as u32) << BUCKET_SHIFT)))
                }),
            }
        })
    }

    /// The bucket of `c` in [0, 1] (inputs below 2^-13 share the first).
    #[inline(always)]
    fn bucket(c: f32) -> usize {
        ((c.to_bits().saturating_sub(LOW_BITS) >> BUCKET_SHIFT) as usize).min(BUCKETS - 1)
    }

    /// `to_unorm8(linear, Encoding::Srgb)`: clamp to [0, 1] (NaN to 0), encode, round.
    #[inline(always)]
    pub fn encode(&self, linear: f32) -> u8 {
        let c = linear.max(0.0).min(1.0);
        let code = self.start[Self::bucket(c)];
        code + u8::from(c >= self.boundary[usize::from(code)])
    }
}

/// `boundaries[b - 1]` is the smallest `f32` in [0, 1] that [`srgb_unorm8_direct`] maps to `b`
/// or more, for `b` in 1..=255, found by bisection on the bit patterns.
fn srgb_boundaries() -> [f32; 255] {
    std::array::from_fn(|i| {
        let code = i as u8 + 1;
        // The smallest bit pattern in (lo, hi] whose value encodes to `code` or more.
        let (mut lo, mut hi) = (0.0f32.to_bits(), 1.0f32.to_bits());
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if srgb_unorm8_direct(f32::from_bits(mid)) >= code {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        f32::from_bits(hi)
    })
}

/// [`to_unorm8`] on each channel of a linear RGB color.
///
/// ```
/// use nyquist_shade::color::{to_rgb8, Encoding};
/// use nyquist_shade::glam::Vec3;
/// assert_eq!(to_rgb8(Vec3::new(0.0, 0.5, 1.0), Encoding::Linear), [0, 128, 255]);
/// ```
pub fn to_rgb8(linear: Vec3, encoding: Encoding) -> [u8; 3] {
    [
        to_unorm8(linear.x, encoding),
        to_unorm8(linear.y, encoding),
        to_unorm8(linear.z, encoding),
    ]
}

/// An 8-bit channel value to linear: `v / 255` for [`Encoding::Linear`], decoded for
/// [`Encoding::Srgb`] (what a texture loader does with sRGB texels before they become `kd`).
///
/// ```
/// use nyquist_shade::color::{from_unorm8, Encoding};
/// assert_eq!(from_unorm8(255, Encoding::Srgb), 1.0);
/// assert!((from_unorm8(188, Encoding::Srgb) - 0.5).abs() < 0.003);
/// ```
pub fn from_unorm8(value: u8, encoding: Encoding) -> f32 {
    let v = f32::from(value) / 255.0;
    match encoding {
        Encoding::Linear => v,
        Encoding::Srgb => srgb_to_linear(v),
    }
}

#[cfg(test)]
mod tests {
    /// The table's encoding equals the formula's: on 4 million evenly spaced inputs, on every
    /// bit pattern within 64 ulps of each boundary, and on the special values.
    #[test]
    fn srgb_table_equals_the_formula() {
        use super::{Encoding, srgb_boundaries, srgb_unorm8_direct, to_unorm8};
        let check = |c: f32| {
            let want = srgb_unorm8_direct(c.max(0.0).min(1.0));
            assert_eq!(to_unorm8(c, Encoding::Srgb), want, "input {c:e}");
        };
        let n = 1u32 << 22;
        for i in 0..=n {
            check(i as f32 / n as f32);
        }
        for t in srgb_boundaries() {
            for d in 0..64u32 {
                check(f32::from_bits(t.to_bits() + d));
                check(f32::from_bits(t.to_bits().saturating_sub(d)));
            }
        }
        for c in [
            f32::NAN,
            -1.0,
            -0.0,
            0.0,
            1.0,
            1.5,
            f32::INFINITY,
            f32::MIN_POSITIVE,
        ] {
            check(c);
        }
        assert_eq!(to_unorm8(f32::NAN, Encoding::Srgb), 0);
        assert_eq!(to_unorm8(2.0, Encoding::Srgb), 255);
    }

    use super::*;

    /// Each bucket holds at most one boundary, and none lies below the first bucket's start:
    /// what lets [`SrgbEncoder::encode`] stop after one comparison.
    #[test]
    fn no_bucket_holds_two_boundaries() {
        let b = srgb_boundaries();
        assert!(b[0].to_bits() > LOW_BITS, "{:e}", b[0]);
        for w in b.windows(2) {
            assert!(
                SrgbEncoder::bucket(w[1]) > SrgbEncoder::bucket(w[0]),
                "{:e} and {:e}",
                w[0],
                w[1]
            );
        }
    }

    #[test]
    fn every_8bit_value_survives_a_round_trip_in_both_encodings() {
        for encoding in [Encoding::Linear, Encoding::Srgb] {
            for v in 0..=255u8 {
                assert_eq!(
                    to_unorm8(from_unorm8(v, encoding), encoding),
                    v,
                    "{encoding:?} {v}"
                );
            }
        }
    }

    #[test]
    fn the_transfer_function_is_continuous_at_its_knee() {
        let below = srgb_from_linear(0.003_130_8);
        let above = srgb_from_linear(0.003_130_9);
        assert!((above - below).abs() < 1e-5, "{below} {above}");
    }
}
