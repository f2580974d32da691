//! Mip pyramids ("multum in parvo", Williams 1983): each level half the size of the one before,
//! down to 1x1, built by a documented downsampling filter.
//!
//! In: the base [`Image2D`]. Out: levels 1.. (level 0 is the base itself, never copied).
//!
//! Level l has size max(1, w >> l) x max(1, h >> l) (the OpenGL/Vulkan rule: floor of the
//! half), and there are 1 + floor(log2(max(w, h))) levels in all.
//!
//! ## The default filter: exact area box in linear light ([`MipFilter::Box`])
//!
//! Each texel of the next level covers a rectangle of the previous level of n/m by n'/m'
//! texels (n -> m = max(1, floor(n/2)) per axis). It is the average of the previous level
//! over exactly that rectangle, each source texel weighted by its overlap. For even sizes this
//! is the familiar 2x2 box; for odd sizes the rectangle is 2.5 or 3 texels wide, so no column or
//! row is dropped or counted twice (the naive 2x2 box on odd sizes shifts the image and loses
//! the last column). The filter is separable, works on linear values (sRGB is decoded first and
//! re-encoded into the base's format after), and preserves the mean exactly: every source texel
//! distributes all of its weight. Rejected: a wider (Kaiser, Lanczos) kernel: sharper levels but
//! ringing and negative lobes, and the trilinear and EWA filters already blur by design.
//!
//! ## The benchmark filter: [`MipFilter::Box8Rounded`]
//!
//! For 8-bit power-of-two textures: each texel is `(a + b + c + d + 2) >> 2` of the stored bytes
//! of its 2x2 parent texels (`(a + b + 1) >> 1` once one dimension has reached 1), no colour
//! conversion. This is the chain that llvmpipe samples in the benchmark scene
//! (`/work/shared/peers/SCENES.md`, section 5).

use crate::format::TexelFormat;
use crate::{Image2D, TextureError};
use nyquist_math::glam::Vec4;

/// How each mip level is computed from the one before.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum MipFilter {
    /// Exact-area box filter in linear light, correct for odd and non-power-of-two sizes.
    #[default]
    Box,
    /// 2x2 box on the stored 8-bit values with rounding, `(a + b + c + d + 2) >> 2` per channel;
    /// only for 8-bit textures whose sides are powers of two.
    Box8Rounded,
}

impl MipFilter {
    /// Whether this filter can build a pyramid for `img`; the error says why not.
    pub fn check(self, img: &Image2D) -> Result<(), TextureError> {
        match self {
            Self::Box => Ok(()),
            Self::Box8Rounded => {
                if img.format().is_8bit()
                    && img.width().is_power_of_two()
                    && img.height().is_power_of_two()
                {
                    Ok(())
                } else {
                    Err(TextureError::UnsupportedMipFilter {
                        filter: self,
                        needs: "an 8-bit texture with power-of-two sides",
                        width: img.width(),
                        height: img.height(),
                        format: img.format(),
                    })
                }
            }
        }
    }
}

/// Number of levels of a full pyramid for a w x h base, 1 + floor(log2(max(w, h))).
///
/// ```
/// assert_eq!(nyquist_texture::mipmap::level_count(1024, 1024), 11);
/// assert_eq!(nyquist_texture::mipmap::level_count(5, 3), 3);
/// assert_eq!(nyquist_texture::mipmap::level_count(1, 1), 1);
/// ```
pub fn level_count(width: u32, height: u32) -> usize {
    (32 - width.max(height).max(1).leading_zeros()) as usize
}

/// Size of level `level` of a w x h base.
pub fn level_size(width: u32, height: u32, level: usize) -> (u32, u32) {
    let shift = level.min(31) as u32;
    ((width >> shift).max(1), (height >> shift).max(1))
}

/// Texels in the whole pyramid divided by texels in the base: 4/3 in the limit for square
/// power-of-two textures (1 + 1/4 + 1/16 + ...).
///
/// ```
/// let r = nyquist_texture::mipmap::storage_overhead(1024, 1024);
/// assert!((r - 4.0 / 3.0).abs() < 1e-6);
/// ```
pub fn storage_overhead(width: u32, height: u32) -> f64 {
    let total: u64 = (0..level_count(width, height))
        .map(|l| {
            let (w, h) = level_size(width, height, l);
            u64::from(w) * u64::from(h)
        })
        .sum();
    total as f64 / (f64::from(width) * f64::from(height))
}

/// The levels after the base, from level 1 down to 1x1.
/// `filter` must have passed [`MipFilter::check`] for `base`; if it has not, the exact box is used.
pub fn build_levels(base: &Image2D, filter: MipFilter) -> Vec<Image2D> {
    if filter == MipFilter::Box8Rounded && filter.check(base).is_ok() {
        return build_box8(base);
    }
    let mut levels = Vec::new();
    let (mut w, mut h) = (base.width(), base.height());
    let mut texels = base.to_linear();
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let across = downsample_axis(&texels, w, h, nw, true);
        texels = downsample_axis(&across, nw, h, nh, false);
        (w, h) = (nw, nh);
        levels.push(
            Image2D::from_linear(w, h, base.format(), &texels).expect("a level is never empty"),
        );
        if base.format() != TexelFormat::Rgba32F {
            // Continue from the stored (rounded) values, as a GPU or a file of levels would.
            texels = levels.last().map(Image2D::to_linear).unwrap_or_default();
        }
    }
    levels
}

/// Weights of the exact-area box from `n` source texels to `m` destination texels: for each
/// destination texel, (first source index, weights of the consecutive source texels).
fn area_weights(n: u32, m: u32) -> Vec<(usize, Vec<f32>)> {
    let scale = f64::from(n) / f64::from(m);
    (0..m)
        .map(|i| {
            let (lo, hi) = (f64::from(i) * scale, f64::from(i + 1) * scale);
            let first = lo.floor() as usize;
            let last = (hi.ceil() as usize).min(n as usize);
            let weights = (first..last)
                .map(|j| ((hi.min(j as f64 + 1.0) - lo.max(j as f64)) / scale) as f32)
                .collect();
            (first, weights)
        })
        .collect()
}

/// Downsamples rows (`horizontal`) or columns of a w x h buffer to `m` texels along that axis.
pub(crate) fn downsample_axis(src: &[Vec4], w: u32, h: u32, m: u32, horizontal: bool) -> Vec<Vec4> {
    let (w, h) = (w as usize, h as usize);
    let n = if horizontal { w } else { h };
    if m as usize == n {
        return src.to_vec();
    }
    let weights = area_weights(n as u32, m);
    let (ow, oh) = if horizontal {
        (m as usize, h)
    } else {
        (w, m as usize)
    };
    let mut out = vec![Vec4::ZERO; ow * oh];
    for y in 0..oh {
        for x in 0..ow {
            let (first, ws) = &weights[if horizontal { x } else { y }];
            let mut sum = Vec4::ZERO;
            for (k, &wk) in ws.iter().enumerate() {
                let j = first + k;
                sum += wk
                    * if horizontal {
                        src[y * w + j]
                    } else {
                        src[j * w + x]
                    };
            }
            out[y * ow + x] = sum;
        }
    }
    out
}

/// The llvmpipe-compatible integer chain: `(a + b + c + d + 2) >> 2` on stored bytes.
fn build_box8(base: &Image2D) -> Vec<Image2D> {
    let space = if base.format() == TexelFormat::Rgba8Srgb {
        crate::ColorSpace::Srgb
    } else {
        crate::ColorSpace::Linear
    };
    let (mut w, mut h) = (base.width() as usize, base.height() as usize);
    // Work on 4 channels; R8 is widened and narrowed around the loop.
    let mut texels: Vec<[u8; 4]> = match (base.rgba8(), base.r8()) {
        (Some(t), _) => t.to_vec(),
        (None, Some(r)) => r.iter().map(|&v| [v, 0, 0, 0]).collect(),
        (None, None) => return build_levels(base, MipFilter::Box),
    };
    let mut levels = Vec::new();
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let mut next = Vec::with_capacity(nw * nh);
        for y in 0..nh {
            for x in 0..nw {
                let (x0, y0) = (2 * x.min(w / 2), 2 * y.min(h / 2));
                let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
                let (x0, y0) = (x0.min(w - 1), y0.min(h - 1));
                let quad = [
                    texels[y0 * w + x0],
                    texels[y0 * w + x1],
                    texels[y1 * w + x0],
                    texels[y1 * w + x1],
                ];
                let two_by_two = w > 1 && h > 1;
                next.push(std::array::from_fn(|c| {
                    if two_by_two {
                        ((u16::from(quad[0][c])
                            + u16::from(quad[1][c])
                            + u16::from(quad[2][c])
                            + u16::from(quad[3][c])
                            + 2)
                            >> 2) as u8
                    } else {
                        // One side is 1: quad holds each texel twice, average the pair.
                        let (a, b) = if w > 1 {
                            (quad[0][c], quad[1][c])
                        } else {
                            (quad[0][c], quad[2][c])
                        };
                        ((u16::from(a) + u16::from(b) + 1) >> 1) as u8
                    }
                }));
            }
        }
        (w, h, texels) = (nw, nh, next);
        let level = if base.format() == TexelFormat::R8 {
            Image2D::from_r8(w as u32, h as u32, texels.iter().map(|t| t[0]).collect())
        } else {
            Image2D::from_rgba8(w as u32, h as u32, texels.clone(), space)
        };
        levels.push(level.expect("a level is never empty"));
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_weights_cover_every_source_texel_once() {
        for n in 1..40u32 {
            let m = (n / 2).max(1);
            let mut per_source = vec![0.0f64; n as usize];
            for (first, ws) in area_weights(n, m) {
                assert!((ws.iter().map(|&w| f64::from(w)).sum::<f64>() - 1.0).abs() < 1e-6);
                for (k, w) in ws.iter().enumerate() {
                    per_source[first + k] += f64::from(*w);
                }
            }
            for s in per_source {
                assert!((s - f64::from(m) / f64::from(n)).abs() < 1e-6, "n={n}");
            }
        }
    }

    #[test]
    fn five_to_two_weights() {
        let w = area_weights(5, 2);
        assert_eq!(w[0].0, 0);
        assert_eq!(w[0].1, vec![0.4, 0.4, 0.2]);
        assert_eq!(w[1].0, 2);
        assert_eq!(w[1].1, vec![0.2, 0.4, 0.4]);
    }
}
