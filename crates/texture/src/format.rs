//! Texel formats and their conversions to and from linear f32: sRGB transfer functions, 8-bit
//! unorm and IEEE half floats.
//!
//! In: stored texels (bytes, halves, floats). Out: linear RGBA as [`Vec4`]. Every filter works on
//! the linear values, so that averages are averages of light, not of encoded numbers.

use nyquist_math::glam::Vec4;
use std::sync::OnceLock;

/// How a texture's texels are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexelFormat {
    /// 8-bit RGBA, RGB sRGB-encoded (decoded to linear on fetch), alpha linear.
    Rgba8Srgb,
    /// 8-bit RGBA, values are linear (texel / 255), no colour management.
    Rgba8Unorm,
    /// 16-bit IEEE half float RGBA, linear.
    Rgba16F,
    /// 32-bit float RGBA, linear.
    Rgba32F,
    /// One 8-bit channel (height maps), linear; fetched as (r, r, r, 1).
    R8,
    /// One 32-bit float channel (height maps), linear; fetched as (r, r, r, 1).
    R32F,
}

impl TexelFormat {
    /// Bytes per stored texel.
    ///
    /// ```
    /// use nyquist_texture::TexelFormat;
    /// assert_eq!(TexelFormat::Rgba16F.bytes_per_texel(), 8);
    /// ```
    pub const fn bytes_per_texel(self) -> usize {
        match self {
            Self::Rgba8Srgb | Self::Rgba8Unorm | Self::R32F => 4,
            Self::Rgba16F => 8,
            Self::Rgba32F => 16,
            Self::R8 => 1,
        }
    }

    /// True for the formats whose channels are 8-bit integers.
    pub const fn is_8bit(self) -> bool {
        matches!(self, Self::Rgba8Srgb | Self::Rgba8Unorm | Self::R8)
    }
}

/// Whether 8-bit colour data is sRGB-encoded or already linear.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ColorSpace {
    /// sRGB-encoded (the usual case for colour images): decoded to linear for filtering.
    #[default]
    Srgb,
    /// Linear values, used as they are (normal maps, height maps, "as the course does").
    Linear,
}

/// sRGB electro-optical transfer function, encoded [0, 1] to linear [0, 1] (IEC 61966-2-1).
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Inverse of [`srgb_to_linear`]: linear [0, 1] to encoded [0, 1].
///
/// ```
/// use nyquist_texture::format::{linear_to_srgb, srgb_to_linear};
/// assert!((srgb_to_linear(linear_to_srgb(0.2)) - 0.2).abs() < 1e-6);
/// ```
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Decoding table for 8-bit sRGB: 256 linear values, computed once.
pub(crate) fn srgb8_table() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0)))
}

/// Linear [0, 1] to an 8-bit unorm, rounded to nearest, NaN to 0.
pub(crate) fn unorm8(c: f32) -> u8 {
    // `as u8` saturates and maps NaN to 0.
    (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// Linear [0, 1] to an 8-bit sRGB code, rounded to nearest.
pub(crate) fn srgb8(c: f32) -> u8 {
    unorm8(linear_to_srgb(c.clamp(0.0, 1.0)))
}

/// IEEE 754 binary16 bits to f32 (exact: every half is an f32).
///
/// ```
/// use nyquist_texture::format::{f16_bits_to_f32, f32_to_f16_bits};
/// assert_eq!(f16_bits_to_f32(f32_to_f16_bits(1.5)), 1.5);
/// assert_eq!(f16_bits_to_f32(0x7c00), f32::INFINITY);
/// ```
pub fn f16_bits_to_f32(h: u16) -> f32 {
    let sign = u32::from(h >> 15) << 31;
    let exp = u32::from((h >> 10) & 0x1f);
    let man = u32::from(h & 0x3ff);
    let bits = match (exp, man) {
        (0, 0) => sign,
        (0, _) => {
            // Subnormal half: value = man * 2^-24, normalise it into an f32.
            let value = man as f32 * (1.0 / 16_777_216.0);
            return if sign != 0 { -value } else { value };
        }
        (0x1f, 0) => sign | 0x7f80_0000,
        (0x1f, _) => sign | 0x7fc0_0000 | (man << 13),
        _ => sign | ((exp + 127 - 15) << 23) | (man << 13),
    };
    f32::from_bits(bits)
}

/// f32 to IEEE 754 binary16 bits, rounded to nearest even; overflow to infinity, NaN stays NaN.
pub fn f32_to_f16_bits(x: f32) -> u16 {
    let bits = x.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let exp = ((bits >> 23) & 0xff) as i32;
    let man = bits & 0x7f_ffff;
    if exp == 0xff {
        return sign | 0x7c00 | if man != 0 { 0x200 } else { 0 };
    }
    let e = exp - 127 + 15;
    if e >= 0x1f {
        return sign | 0x7c00;
    }
    if e <= 0 {
        // Subnormal or zero half: shift the full mantissa (with its implicit 1) into place.
        if e < -10 {
            return sign;
        }
        let m = man | 0x80_0000;
        let shift = (14 - e) as u32;
        let half = 1u32 << (shift - 1);
        let rounded = (m + half - 1 + ((m >> shift) & 1)) >> shift;
        return sign | rounded as u16;
    }
    let rounded = man + 0xfff + ((man >> 13) & 1);
    // A carry out of the mantissa bumps the exponent, which is what rounding up must do.
    let value = ((e as u32) << 10) + (rounded >> 13);
    if value >= 0x7c00 {
        sign | 0x7c00
    } else {
        sign | value as u16
    }
}

/// A linear RGBA value to stored 8-bit RGBA under a colour space (alpha always linear).
pub(crate) fn encode_rgba8(c: Vec4, space: ColorSpace) -> [u8; 4] {
    match space {
        ColorSpace::Srgb => [srgb8(c.x), srgb8(c.y), srgb8(c.z), unorm8(c.w)],
        ColorSpace::Linear => [unorm8(c.x), unorm8(c.y), unorm8(c.z), unorm8(c.w)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_round_trips_every_finite_half() {
        for h in 0..=u16::MAX {
            let f = f16_bits_to_f32(h);
            if f.is_nan() {
                assert!(f16_bits_to_f32(f32_to_f16_bits(f)).is_nan());
            } else {
                assert_eq!(f32_to_f16_bits(f), h, "half {h:#06x} = {f}");
            }
        }
    }

    #[test]
    fn half_rounds_to_nearest_even() {
        // 1 + 2^-11 is halfway between 1 and the next half: ties go to the even mantissa (1).
        assert_eq!(f32_to_f16_bits(1.0 + 1.0 / 2048.0), 0x3c00);
        assert_eq!(f32_to_f16_bits(1.0 + 3.0 / 2048.0), 0x3c02);
        assert_eq!(f32_to_f16_bits(1e6), 0x7c00);
        assert_eq!(f32_to_f16_bits(65504.0), 0x7bff);
    }

    #[test]
    fn srgb8_round_trips_every_code() {
        let table = srgb8_table();
        for (i, &l) in table.iter().enumerate() {
            assert_eq!(usize::from(srgb8(l)), i);
        }
    }
}
