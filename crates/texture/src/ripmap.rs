//! Ripmaps: a pyramid of every 2^-i x 2^-j reduction of the base (Larson and Shah 1990), for
//! axis-aligned rectangular footprints.
//!
//! In: the base image; then footprints. Out: a bilinear blend of the four (i, j) levels that
//! bracket the footprint's axis-aligned extents, each sampled bilinearly.
//!
//! Level (i, j) is max(1, w >> i) x max(1, h >> j), built from its left or upper neighbour by
//! the same exact-area box as the mip pyramid. Storage: about 4x the base (vs 4/3 for mipmaps),
//! and the footprint must be axis-aligned to gain anything: a diagonal footprint's bounding box
//! is as blurry as trilinear.

use crate::Image2D;
use crate::filter::{Addressing, bilinear};
use crate::lod::LodControl;
use crate::mipmap::{downsample_axis, level_count};
use crate::texture::StFootprint;
use nyquist_math::glam::Vec4;

/// The ripmap of one image: `levels_x * levels_y` images, (i, j) at index `j * levels_x + i`.
#[derive(Clone, Debug)]
pub struct RipMap {
    width: u32,
    height: u32,
    levels_x: usize,
    levels_y: usize,
    images: Vec<Image2D>,
}

impl RipMap {
    /// Builds every level of `base` (in linear light, re-encoded into the base's format).
    pub fn new(base: &Image2D) -> Self {
        let (w, h) = (base.width(), base.height());
        let (levels_x, levels_y) = (level_count(w, 1), level_count(1, h));
        let mut linear: Vec<Vec<Vec4>> = Vec::with_capacity(levels_x * levels_y);
        let mut images = Vec::with_capacity(levels_x * levels_y);
        for j in 0..levels_y {
            for i in 0..levels_x {
                let (lw, lh) = ((w >> i).max(1), (h >> j).max(1));
                let texels = match (i, j) {
                    (0, 0) => base.to_linear(),
                    (0, _) => {
                        let up = &linear[(j - 1) * levels_x];
                        downsample_axis(up, lw, (h >> (j - 1)).max(1), lh, false)
                    }
                    _ => {
                        let left = &linear[j * levels_x + i - 1];
                        downsample_axis(left, (w >> (i - 1)).max(1), lh, lw, true)
                    }
                };
                images.push(if (i, j) == (0, 0) {
                    base.clone()
                } else {
                    Image2D::from_linear(lw, lh, base.format(), &texels)
                        .expect("a level is never empty")
                });
                linear.push(texels);
            }
        }
        Self {
            width: w,
            height: h,
            levels_x,
            levels_y,
            images,
        }
    }

    /// Level (i, j), clamped to the last ones.
    pub fn level(&self, i: usize, j: usize) -> &Image2D {
        &self.images[j.min(self.levels_y - 1) * self.levels_x + i.min(self.levels_x - 1)]
    }

    /// Number of levels along x and along y.
    pub fn levels(&self) -> (usize, usize) {
        (self.levels_x, self.levels_y)
    }

    /// Bytes of texel storage (base included).
    pub fn byte_size(&self) -> usize {
        self.images.iter().map(Image2D::byte_size).sum()
    }

    /// The ripmap lookup: `lambda_x` = log2 of the footprint's extent along s in texels (the
    /// larger |ds/dx|, |ds/dy|), `lambda_y` likewise along t, each biased and clamped.
    pub(crate) fn sample(&self, fp: &StFootprint, addr: &Addressing, lod: &LodControl) -> Vec4 {
        let ex = fp.dx.x.abs().max(fp.dy.x.abs()) * self.width as f32;
        let ey = fp.dx.y.abs().max(fp.dy.y.abs()) * self.height as f32;
        let lx = lod.apply(ex.log2()).clamp(0.0, (self.levels_x - 1) as f32);
        let ly = lod.apply(ey.log2()).clamp(0.0, (self.levels_y - 1) as f32);
        let (i, j) = (lx.floor() as usize, ly.floor() as usize);
        let (fx, fy) = (lx.fract(), ly.fract());
        let at = |i, j| bilinear(self.level(i, j), fp.st, addr);
        let top = if fx > 0.0 {
            at(i, j).lerp(at(i + 1, j), fx)
        } else {
            at(i, j)
        };
        if fy == 0.0 {
            return top;
        }
        let bottom = if fx > 0.0 {
            at(i, j + 1).lerp(at(i + 1, j + 1), fx)
        } else {
            at(i, j + 1)
        };
        top.lerp(bottom, fy)
    }
}

/// Texels of a full ripmap over base texels (about 4 for large square textures).
pub fn storage_overhead(width: u32, height: u32) -> f64 {
    let sum = |n: u32| {
        (0..level_count(n, 1))
            .map(|l| f64::from((n >> l).max(1)))
            .sum::<f64>()
    };
    sum(width) * sum(height) / (f64::from(width) * f64::from(height))
}
