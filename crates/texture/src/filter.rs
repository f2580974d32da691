//! Reconstruction filters on one image (one mip level): nearest, bilinear, bicubic.
//!
//! In: an [`Image2D`], a position `st` in normalized image coordinates (s right, t down: texel
//! row = t * height, see the crate's conventions) and an [`Addressing`]. Out: a linear RGBA value.
//! Texel centres sit at half-integers in texel space: texel (i, j) is centred on (i + 0.5, j + 0.5).

use crate::Image2D;
use crate::wrap::{WrapMode, sanitize, texel_index, wrap_index};
use nyquist_math::glam::{Vec2, Vec4};

/// Wrap modes per axis and the border colour: everything needed to turn any texel address into
/// a texel value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Addressing {
    /// Wrap mode along s (image x).
    pub wrap_s: WrapMode,
    /// Wrap mode along t (image y, rows).
    pub wrap_t: WrapMode,
    /// Linear RGBA read by [`WrapMode::ClampToBorder`] outside the image.
    pub border: Vec4,
}

impl Default for Addressing {
    fn default() -> Self {
        Self {
            wrap_s: WrapMode::Repeat,
            wrap_t: WrapMode::Repeat,
            border: Vec4::ZERO,
        }
    }
}

impl Addressing {
    /// The same wrap mode on both axes, transparent black border.
    pub const fn uniform(mode: WrapMode) -> Self {
        Self {
            wrap_s: mode,
            wrap_t: mode,
            border: Vec4::ZERO,
        }
    }

    /// Texel (i, j) of `img` after wrapping, or the border colour.
    #[inline]
    pub fn texel(&self, img: &Image2D, i: i64, j: i64) -> Vec4 {
        match (
            wrap_index(i, img.width(), self.wrap_s),
            wrap_index(j, img.height(), self.wrap_t),
        ) {
            (Some(x), Some(y)) => img.fetch(x, y),
            _ => self.border,
        }
    }
}

/// Texel-space position of `st` in `img`: (s * width, t * height), NaN and infinities to 0.
#[inline]
pub(crate) fn texel_space(img: &Image2D, st: Vec2) -> Vec2 {
    Vec2::new(
        sanitize(st.x) * img.width() as f32,
        sanitize(st.y) * img.height() as f32,
    )
}

/// The texel whose square contains `st`.
///
/// ```
/// use nyquist_math::glam::{Vec2, Vec4};
/// use nyquist_texture::{Image2D, TexelFormat, filter::{Addressing, nearest}};
/// let img = Image2D::from_fn(4, 1, TexelFormat::R32F, |x, _| Vec4::splat(x as f32)).unwrap();
/// assert_eq!(nearest(&img, Vec2::new(0.6, 0.5), &Addressing::default()).x, 2.0);
/// ```
#[inline]
pub fn nearest(img: &Image2D, st: Vec2, addr: &Addressing) -> Vec4 {
    let p = texel_space(img, st);
    addr.texel(img, texel_index(p.x), texel_index(p.y))
}

/// Bilinear interpolation as the course notes build it, from three lerps: two along s between
/// the four nearest texel centres, then one along t between those results.
///
/// With x = s * width - 0.5: i0 = floor(x), weight a = x - i0 (and the same along t).
///
/// ```
/// use nyquist_math::glam::{Vec2, Vec4};
/// use nyquist_texture::{Image2D, TexelFormat, WrapMode, filter::{Addressing, bilinear}};
/// let img = Image2D::from_fn(4, 1, TexelFormat::R32F, |x, _| Vec4::splat(x as f32)).unwrap();
/// let clamp = Addressing::uniform(WrapMode::ClampToEdge);
/// // Halfway between the centres of texels 1 (at 1.5) and 2 (at 2.5).
/// assert_eq!(bilinear(&img, Vec2::new(0.5, 0.5), &clamp).x, 1.5);
/// ```
#[inline]
pub fn bilinear(img: &Image2D, st: Vec2, addr: &Addressing) -> Vec4 {
    let p = texel_space(img, st) - 0.5;
    let (i0, j0) = (texel_index(p.x), texel_index(p.y));
    let a = (p.x - i0 as f32).clamp(0.0, 1.0);
    let b = (p.y - j0 as f32).clamp(0.0, 1.0);
    let u00 = addr.texel(img, i0, j0);
    let u10 = addr.texel(img, i0 + 1, j0);
    let u01 = addr.texel(img, i0, j0 + 1);
    let u11 = addr.texel(img, i0 + 1, j0 + 1);
    // The three lerps.
    let top = u00.lerp(u10, a);
    let bottom = u01.lerp(u11, a);
    top.lerp(bottom, b)
}

/// Which cubic kernel [`bicubic`] uses: two members of the Mitchell-Netravali (B, C) family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Cubic {
    /// Catmull-Rom (B = 0, C = 1/2): interpolating, sharp, may overshoot (ring) at edges.
    #[default]
    CatmullRom,
    /// Uniform cubic B-spline (B = 1, C = 0): smooth, never overshoots, does not interpolate.
    BSpline,
}

impl Cubic {
    /// The four weights of the texels at offsets -1, 0, 1, 2 from floor(x), for fraction `t`.
    /// They sum to 1 for every t.
    ///
    /// ```
    /// use nyquist_texture::filter::Cubic;
    /// assert_eq!(Cubic::CatmullRom.weights(0.0), [0.0, 1.0, 0.0, 0.0]);
    /// let w = Cubic::BSpline.weights(0.0);
    /// assert!((w[0] - 1.0 / 6.0).abs() < 1e-7 && (w[1] - 2.0 / 3.0).abs() < 1e-7);
    /// ```
    pub fn weights(self, t: f32) -> [f32; 4] {
        let (t2, t3) = (t * t, t * t * t);
        match self {
            // Keys (1981) with a = -1/2, written as polynomials in t.
            Self::CatmullRom => [
                0.5 * (-t3 + 2.0 * t2 - t),
                0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                0.5 * (-3.0 * t3 + 4.0 * t2 + t),
                0.5 * (t3 - t2),
            ],
            Self::BSpline => {
                let s = 1.0 - t;
                [
                    s * s * s / 6.0,
                    (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
                    (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
                    t3 / 6.0,
                ]
            }
        }
    }
}

/// Separable bicubic filtering over the 4x4 texels around `st`, texel centres at half-integers.
pub fn bicubic(img: &Image2D, st: Vec2, addr: &Addressing, kind: Cubic) -> Vec4 {
    let p = texel_space(img, st) - 0.5;
    let (i0, j0) = (texel_index(p.x), texel_index(p.y));
    let wx = kind.weights((p.x - i0 as f32).clamp(0.0, 1.0));
    let wy = kind.weights((p.y - j0 as f32).clamp(0.0, 1.0));
    let mut sum = Vec4::ZERO;
    for (dj, &wyj) in wy.iter().enumerate() {
        let mut row = Vec4::ZERO;
        for (di, &wxi) in wx.iter().enumerate() {
            row += wxi * addr.texel(img, i0 - 1 + di as i64, j0 - 1 + dj as i64);
        }
        sum += wyj * row;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TexelFormat;

    #[test]
    fn bilinear_hits_texel_centres_exactly() {
        let img = Image2D::from_fn(5, 3, TexelFormat::Rgba32F, |x, y| {
            Vec4::new(x as f32, y as f32, 1.0, 1.0)
        })
        .unwrap();
        let addr = Addressing::default();
        for y in 0..3 {
            for x in 0..5 {
                let st = Vec2::new((x as f32 + 0.5) / 5.0, (y as f32 + 0.5) / 3.0);
                assert_eq!(bilinear(&img, st, &addr), img.fetch(x, y));
                assert_eq!(nearest(&img, st, &addr), img.fetch(x, y));
                let c = bicubic(&img, st, &addr, Cubic::CatmullRom);
                assert!(
                    (c - img.fetch(x, y)).abs().max_element() < 1e-5,
                    "{c} at {x},{y}"
                );
            }
        }
    }

    #[test]
    fn cubic_weights_sum_to_one() {
        for kind in [Cubic::CatmullRom, Cubic::BSpline] {
            for k in 0..=64 {
                let w = kind.weights(k as f32 / 64.0);
                assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{kind:?} {k}");
            }
        }
    }

    #[test]
    fn border_colour_outside() {
        let img = Image2D::from_fn(2, 2, TexelFormat::Rgba32F, |_, _| Vec4::ONE).unwrap();
        let addr = Addressing {
            border: Vec4::new(0.0, 0.0, 1.0, 0.5),
            ..Addressing::uniform(WrapMode::ClampToBorder)
        };
        assert_eq!(nearest(&img, Vec2::new(-0.1, 0.5), &addr), addr.border);
        // At the left edge, bilinear blends half the edge texel with half the border.
        let c = bilinear(&img, Vec2::new(0.0, 0.25), &addr);
        assert_eq!(c, Vec4::ONE.lerp(addr.border, 0.5));
    }
}
