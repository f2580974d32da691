//! The benchmark's hot path: trilinear filtering of an 8-bit RGBA power-of-two texture with the
//! llvmpipe-compatible mip chain, specialised for speed.
//!
//! In: (u, v) with v addressing rows downwards (row = v * height, the benchmark scene's mapping),
//! and lambda (or the derivatives, or a 2x2 quad of uvs). Out: linear RGBA in [0, 1] as
//! `[f32; 4]` (texel / 255, no sRGB decode).
//!
//! What makes it fast, compared with [`crate::Texture2D::sample`]:
//! - all levels in one `Vec<u32>` of packed texels, with each level's offset, size and wrap mask
//!   precomputed; repeat wrap is a bit mask (sides are powers of two);
//! - no allocation, no trait objects, no format dispatch: one fixed texel format;
//! - the float-to-integer floor is a truncating convert and a compare (no libm `floorf`, which
//!   the baseline x86-64 target lacks as an instruction);
//! - [`MipChain8::sample_quad`] shares the level selection and weights of lambda across a 2x2
//!   quad, as llvmpipe does.
//!
//! Semantics are exactly those of [`crate::Texture2D::sample`] with `Sampler::trilinear()`,
//! `VAxis::Down`, repeat wrap and a [`crate::MipFilter::Box8Rounded`] pyramid (a test checks this
//! to float rounding): `GL_LINEAR` magnification for lambda <= 0, `GL_LINEAR_MIPMAP_LINEAR` above,
//! texel centres at +0.5.

use crate::lod::{Derivatives, lod_from_derivatives};
use crate::mipmap::{MipFilter, build_levels};
use crate::{Image2D, TexelFormat, TextureError};
use nyquist_math::glam::Vec4;

/// Most levels a chain can have (sides up to 2^15).
const MAX_LEVELS: usize = 16;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Level {
    offset: usize,
    shift_w: u32,
    mask_w: i32,
    mask_h: i32,
    width: f32,
    height: f32,
}

/// An 8-bit RGBA power-of-two texture and its `(a + b + c + d + 2) >> 2` mip chain, packed for
/// fast repeat-wrapped trilinear sampling.
#[derive(Clone, Debug)]
pub struct MipChain8 {
    texels: Vec<u32>,
    levels: [Level; MAX_LEVELS],
    count: usize,
    width: u32,
    height: u32,
}

#[inline]
fn pack(t: [u8; 4]) -> u32 {
    u32::from_le_bytes(t)
}

/// floor(x) as i32 for |x| < 2^22, exactly; x is clamped to that range first (texel
/// coordinates beyond four million texels are clamped there), and NaN counts as its lower end.
///
/// No conversion instruction and no libm call: adding 1.5 * 2^23 to the clamped x leaves a float
/// in [2^23, 2^24), where the step is 1, so the sum is x rounded to an integer (to nearest) and
/// its bits minus the constant's bits are that integer. All plain float and integer lane
/// operations, so eight lanes are a handful of vector instructions.
#[inline(always)]
pub(crate) fn floor_i32(x: f32) -> i32 {
    const LIMIT: f32 = 4_194_303.0; // 2^22 - 1
    const MAGIC: f32 = 12_582_912.0; // 1.5 * 2^23
    // max/min rather than clamp: clamp keeps NaN.
    #[allow(clippy::manual_clamp)]
    let x = x.max(-LIMIT).min(LIMIT);
    let r = x + MAGIC;
    let nearest = (r.to_bits() as i32).wrapping_sub(MAGIC.to_bits() as i32);
    nearest - i32::from(r - MAGIC > x)
}

#[inline(always)]
fn unpack(t: u32) -> Vec4 {
    let [r, g, b, a] = t.to_le_bytes();
    Vec4::new(f32::from(r), f32::from(g), f32::from(b), f32::from(a))
}

#[inline(always)]
fn lerp4(a: Vec4, b: Vec4, t: f32) -> Vec4 {
    a + (b - a) * t
}

/// Four lanes of anything, from a function of the lane index.
#[inline(always)]
fn lanes<T>(f: impl FnMut(usize) -> T) -> [T; 4] {
    std::array::from_fn(f)
}

impl MipChain8 {
    /// Builds the chain from an 8-bit RGBA image with power-of-two sides (its stored bytes are
    /// used as linear values, whatever its colour space).
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D, fast::MipChain8};
    /// let img = Image2D::from_rgba8(4, 4, vec![[255, 0, 0, 255]; 16], ColorSpace::Linear).unwrap();
    /// let chain = MipChain8::new(&img).unwrap();
    /// assert_eq!(chain.level_count(), 3);
    /// assert_eq!(chain.sample_trilinear(0.3, 0.9, 1.5), [1.0, 0.0, 0.0, 1.0]);
    /// ```
    pub fn new(image: &Image2D) -> Result<Self, TextureError> {
        let not_rgba8 = !matches!(
            image.format(),
            TexelFormat::Rgba8Unorm | TexelFormat::Rgba8Srgb
        );
        MipFilter::Box8Rounded.check(image)?;
        let base =
            image
                .rgba8()
                .filter(|_| !not_rgba8)
                .ok_or(TextureError::UnsupportedMipFilter {
                    filter: MipFilter::Box8Rounded,
                    needs: "an RGBA8 texture",
                    width: image.width(),
                    height: image.height(),
                    format: image.format(),
                })?;
        let rest = build_levels(image, MipFilter::Box8Rounded);
        let mut texels: Vec<u32> = base.iter().copied().map(pack).collect();
        let mut levels = [Level::default(); MAX_LEVELS];
        let mut offset = 0;
        let all = std::iter::once(image).chain(rest.iter());
        let mut count = 0;
        for (l, img) in all.enumerate().take(MAX_LEVELS) {
            if l > 0 {
                texels.extend(img.rgba8().unwrap_or(&[]).iter().copied().map(pack));
            }
            let (w, h) = (img.width(), img.height());
            levels[l] = Level {
                offset,
                shift_w: w.trailing_zeros(),
                mask_w: (w - 1) as i32,
                mask_h: (h - 1) as i32,
                width: w as f32,
                height: h as f32,
            };
            offset += (w * h) as usize;
            count = l + 1;
        }
        // A power-of-two length, so that a fetch masks its index instead of checking it.
        texels.resize(texels.len().next_power_of_two(), 0);
        Ok(Self {
            texels,
            levels,
            count,
            width: image.width(),
            height: image.height(),
        })
    }

    /// Bytes of texel storage: every level (4/3 of the base level), rounded up to a power of
    /// two texels so that fetches need no bounds checks.
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D, fast::MipChain8};
    /// let img = Image2D::from_rgba8(4, 4, vec![[0; 4]; 16], ColorSpace::Linear).unwrap();
    /// // 16 + 4 + 1 = 21 texels, stored in 32.
    /// assert_eq!(MipChain8::new(&img).unwrap().memory_bytes(), 32 * 4);
    /// ```
    pub fn memory_bytes(&self) -> usize {
        self.texels.len() * 4
    }

    /// Base width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Base height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of levels (11 for 1024 x 1024).
    pub fn level_count(&self) -> usize {
        self.count
    }

    /// Stored texel (x, y) of level `level` as bytes (clamped addresses), for checks.
    pub fn texel(&self, level: usize, x: u32, y: u32) -> [u8; 4] {
        let l = &self.levels[level.min(self.count - 1)];
        let (x, y) = (x.min(l.mask_w as u32), y.min(l.mask_h as u32));
        self.texels[l.offset + ((y as usize) << l.shift_w) + x as usize].to_le_bytes()
    }

    /// lambda = log2(rho) of derivatives of (u, v) per pixel (Vulkan's scale factor, exact lengths).
    pub fn lambda(&self, dudx: f32, dvdx: f32, dudy: f32, dvdy: f32) -> f32 {
        lod_from_derivatives(
            &Derivatives {
                dudx,
                dvdx,
                dudy,
                dvdy,
            },
            self.width,
            self.height,
        )
    }

    /// lambda of a 2x2 quad of (u, v), in the order top-left, top-right, bottom-left,
    /// bottom-right: dx from the top row, dy from the left column (one lambda per quad, as llvmpipe).
    pub fn lambda_from_quad(&self, u: [f32; 4], v: [f32; 4]) -> f32 {
        self.lambda(u[1] - u[0], v[1] - v[0], u[2] - u[0], v[2] - v[0])
    }

    /// Bilinear in one level: x, y already in that level's texel space minus 0.5.
    #[inline(always)]
    fn bilinear(&self, l: &Level, x: f32, y: f32) -> Vec4 {
        let (ix, iy) = (floor_i32(x), floor_i32(y));
        // max/min rather than clamp: they also map a NaN weight to 0.
        #[allow(clippy::manual_clamp)]
        let (fx, fy) = (
            (x - ix as f32).max(0.0).min(1.0),
            (y - iy as f32).max(0.0).min(1.0),
        );
        let (x0, x1) = (
            (ix & l.mask_w) as usize,
            (ix.wrapping_add(1) & l.mask_w) as usize,
        );
        let (r0, r1) = (
            ((iy & l.mask_h) as usize) << l.shift_w,
            ((iy.wrapping_add(1) & l.mask_h) as usize) << l.shift_w,
        );
        let level = &self.texels[l.offset..];
        let (t00, t10) = (unpack(level[r0 + x0]), unpack(level[r0 + x1]));
        let (t01, t11) = (unpack(level[r1 + x0]), unpack(level[r1 + x1]));
        lerp4(lerp4(t00, t10, fx), lerp4(t01, t11, fx), fy)
    }

    #[inline(always)]
    fn bilinear_uv(&self, l: &Level, u: f32, v: f32) -> Vec4 {
        self.bilinear(l, u * l.width - 0.5, v * l.height - 0.5)
    }

    /// The level pair and blend weight for lambda: (level, next level, fraction).
    #[inline(always)]
    fn select(&self, lambda: f32) -> (usize, usize, f32) {
        // NaN and lambda <= 0: magnification from level 0.
        let last = (self.count - 1) as f32;
        let l = lambda.max(0.0).min(last);
        let d = floor_i32(l) as usize;
        (d, (d + 1).min(self.count - 1), l - d as f32)
    }

    /// One trilinear sample at (u, v) (v down: row = v * height) with lambda given, RGBA in [0, 1].
    // Always inlined, so that a caller compiled for AVX2 (the renderer's fragment stage) gets an
    // AVX2 copy.
    #[inline(always)]
    pub fn sample_trilinear(&self, u: f32, v: f32, lambda: f32) -> [f32; 4] {
        let (d0, d1, frac) = self.select(lambda);
        let c0 = self.bilinear_uv(&self.levels[d0], u, v);
        let c = if frac > 0.0 {
            lerp4(c0, self.bilinear_uv(&self.levels[d1], u, v), frac)
        } else {
            c0
        };
        (c * (1.0 / 255.0)).to_array()
    }

    /// Four trilinear samples sharing one lambda (a 2x2 quad, as llvmpipe samples), computed
    /// four lanes at a time (structure of arrays, which the compiler turns into SSE): the same
    /// values as four [`Self::sample_trilinear`] calls.
    #[inline]
    pub fn sample_quad(&self, u: [f32; 4], v: [f32; 4], lambda: f32) -> [[f32; 4]; 4] {
        let (d0, d1, frac) = self.select(lambda);
        let mut c = self.bilinear_lanes(&self.levels[d0], u, v);
        if frac > 0.0 {
            let c1 = self.bilinear_lanes(&self.levels[d1], u, v);
            for (ch, ch1) in c.iter_mut().zip(&c1) {
                *ch = lanes(|i| ch[i] + (ch1[i] - ch[i]) * frac);
            }
        }
        // Channels x lanes to lanes x channels, scaled to [0, 1].
        std::array::from_fn(|i| std::array::from_fn(|ch| c[ch][i] * (1.0 / 255.0)))
    }

    /// Bilinear of four positions in one level, as four channel arrays of four lanes.
    #[inline(always)]
    fn bilinear_lanes(&self, l: &Level, u: [f32; 4], v: [f32; 4]) -> [[f32; 4]; 4] {
        let x = lanes(|i| u[i] * l.width - 0.5);
        let y = lanes(|i| v[i] * l.height - 0.5);
        let ix = x.map(floor_i32);
        let iy = y.map(floor_i32);
        // max/min rather than clamp: they also map a NaN weight to 0.
        #[allow(clippy::manual_clamp)]
        let fx = lanes(|i| (x[i] - ix[i] as f32).max(0.0).min(1.0));
        #[allow(clippy::manual_clamp)]
        let fy = lanes(|i| (y[i] - iy[i] as f32).max(0.0).min(1.0));
        let level = &self.texels[l.offset..];
        let x0 = ix.map(|i| (i & l.mask_w) as usize);
        let x1 = ix.map(|i| (i.wrapping_add(1) & l.mask_w) as usize);
        let r0 = iy.map(|i| ((i & l.mask_h) as usize) << l.shift_w);
        let r1 = iy.map(|i| ((i.wrapping_add(1) & l.mask_h) as usize) << l.shift_w);
        let t00: [u32; 4] = lanes(|i| level[r0[i] + x0[i]]);
        let t10: [u32; 4] = lanes(|i| level[r0[i] + x1[i]]);
        let t01: [u32; 4] = lanes(|i| level[r1[i] + x0[i]]);
        let t11: [u32; 4] = lanes(|i| level[r1[i] + x1[i]]);
        std::array::from_fn(|ch| {
            let shift = 8 * ch as u32;
            let channel = |t: &[u32; 4]| lanes(|i| ((t[i] >> shift) & 0xff) as f32);
            let (a, b, c, d) = (channel(&t00), channel(&t10), channel(&t01), channel(&t11));
            let top = lanes(|i| a[i] + (b[i] - a[i]) * fx[i]);
            let bottom = lanes(|i| c[i] + (d[i] - c[i]) * fx[i]);
            lanes(|i| top[i] + (bottom[i] - top[i]) * fy[i])
        })
    }

    /// A 2x2 quad with lambda taken from the quad itself ([`Self::lambda_from_quad`]).
    pub fn sample_quad_auto(&self, u: [f32; 4], v: [f32; 4]) -> [[f32; 4]; 4] {
        self.sample_quad(u, v, self.lambda_from_quad(u, v))
    }

    /// Eight trilinear samples, each with its own lambda, structure of arrays: `out[channel][k]`
    /// for lane `k`. The same values as eight [`Self::sample_trilinear`] calls, to the bit (a
    /// test checks it): only the texel fetches are per lane; level selection, addressing,
    /// unpacking and the seven lerps run on whole lanes, which the compiler vectorizes.
    #[inline(always)]
    pub fn sample_trilinear8(
        &self,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
    ) -> [[f32; 8]; 4] {
        self.trilinear8(u, v, lambda)
    }

    /// [`Self::sample_trilinear8`] without the alpha channel, which an opaque shader never
    /// reads: a quarter less filtering arithmetic.
    #[inline(always)]
    pub fn sample_trilinear8_rgb(
        &self,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
    ) -> [[f32; 8]; 3] {
        self.trilinear8(u, v, lambda)
    }

    /// The first `C` channels of eight trilinear samples.
    #[inline(always)]
    fn trilinear8<const C: usize>(
        &self,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
    ) -> [[f32; 8]; C] {
        let last = (self.count - 1) as f32;
        let mut d0 = [0u32; 8];
        let mut d1 = [0u32; 8];
        let mut frac = [0.0f32; 8];
        for k in 0..8 {
            // NaN and lambda <= 0: magnification from level 0 (as `select`).
            let l = lambda[k].max(0.0).min(last);
            let d = floor_i32(l);
            d0[k] = d as u32;
            d1[k] = (d + 1).min(last as i32) as u32;
            frac[k] = l - d as f32;
        }
        let c0 = self.bilinear8_levels::<C>(&d0, u, v);
        // Where every lane is magnified or exactly on a level, the second level's weight is 0
        // in every lane and `c0 + (c1 - c0) * 0 = c0` (finite texels): skip it.
        if frac.iter().all(|&f| f == 0.0) {
            return c0.map(|ch| ch.map(|c| c * (1.0 / 255.0)));
        }
        let c1 = self.bilinear8_levels::<C>(&d1, u, v);
        let mut out = [[0.0f32; 8]; C];
        for ch in 0..C {
            for k in 0..8 {
                // With frac = 0 this is c0 exactly (finite texel values), as the scalar path's
                // skipped second level.
                let c = c0[ch][k] + (c1[ch][k] - c0[ch][k]) * frac[k];
                out[ch][k] = c * (1.0 / 255.0);
            }
        }
        out
    }

    /// [`Self::bilinear8`] with lane `k` in level `level[k]`; when all lanes share a level (the
    /// common case in a coherent run of pixels) the level's constants are the same for every
    /// lane, and the address arithmetic runs on whole vectors.
    #[inline(always)]
    fn bilinear8_levels<const C: usize>(
        &self,
        level: &[u32; 8],
        u: &[f32; 8],
        v: &[f32; 8],
    ) -> [[f32; 8]; C] {
        let level_at = |k: usize| self.levels[level[k] as usize % MAX_LEVELS];
        if level.iter().all(|&l| l == level[0]) {
            let l = level_at(0);
            self.bilinear8(|_| l, u, v)
        } else {
            self.bilinear8(level_at, u, v)
        }
    }

    /// Bilinear of eight positions, lane `k` in level `level(k)`, as `C` channel arrays.
    #[inline(always)]
    fn bilinear8<const C: usize>(
        &self,
        level: impl Fn(usize) -> Level,
        u: &[f32; 8],
        v: &[f32; 8],
    ) -> [[f32; 8]; C] {
        let l: [Level; 8] = std::array::from_fn(level);
        let mut fx = [0.0f32; 8];
        let mut fy = [0.0f32; 8];
        // u32 indices (a chain holds under 2^32 texels), so that eight fit a vector.
        let mut idx = [[0u32; 8]; 4];
        for k in 0..8 {
            let x = u[k] * l[k].width - 0.5;
            let y = v[k] * l[k].height - 0.5;
            let (ix, iy) = (floor_i32(x), floor_i32(y));
            // max/min rather than clamp: they also map a NaN weight to 0.
            #[allow(clippy::manual_clamp)]
            {
                fx[k] = (x - ix as f32).max(0.0).min(1.0);
                fy[k] = (y - iy as f32).max(0.0).min(1.0);
            }
            let x0 = (ix & l[k].mask_w) as u32;
            let x1 = (ix.wrapping_add(1) & l[k].mask_w) as u32;
            let r0 = ((iy & l[k].mask_h) as u32) << l[k].shift_w;
            let r1 = ((iy.wrapping_add(1) & l[k].mask_h) as u32) << l[k].shift_w;
            let o = l[k].offset as u32;
            idx[0][k] = o + r0 + x0;
            idx[1][k] = o + r0 + x1;
            idx[2][k] = o + r1 + x0;
            idx[3][k] = o + r1 + x1;
        }
        // The only per-lane part: the fetches. Every index is inside the chain, which has a
        // power-of-two length: masking changes no index and lets the compiler drop 32 bounds
        // checks (one slice check remains).
        let mask = self.texels.len() - 1;
        let texels = &self.texels[..=mask];
        let mut t = [[0u32; 8]; 4];
        for j in 0..4 {
            for k in 0..8 {
                t[j][k] = texels[idx[j][k] as usize & mask];
            }
        }
        let mut out = [[0.0f32; 8]; C];
        for (ch, out) in out.iter_mut().enumerate() {
            let shift = 8 * ch as u32;
            for k in 0..8 {
                let texel = |j: usize| ((t[j][k] >> shift) & 0xff) as f32;
                let top = texel(0) + (texel(1) - texel(0)) * fx[k];
                let bottom = texel(2) + (texel(3) - texel(2)) * fx[k];
                out[k] = top + (bottom - top) * fy[k];
            }
        }
        out
    }
}

/// The benchmark scene's texture (SCENES.md section 5): 1024 x 1024 RGBA8, 64-texel squares,
/// texel (x, y) = 0xEEEEEE if (x / 64 + y / 64) is even, else 0x3050A0, alpha 255.
pub fn benchmark_checker() -> Image2D {
    let texels = (0..1024 * 1024)
        .map(|i| {
            let (x, y) = (i % 1024, i / 1024);
            if (x / 64 + y / 64) % 2 == 0 {
                [0xee, 0xee, 0xee, 0xff]
            } else {
                [0x30, 0x50, 0xa0, 0xff]
            }
        })
        .collect();
    Image2D::from_rgba8(1024, 1024, texels, crate::ColorSpace::Linear).expect("1024x1024 texels")
}

#[cfg(test)]
mod lane_tests {
    use super::*;

    /// The conversion-free floor equals `f32::floor` wherever it promises to, and clamps beyond.
    #[test]
    fn floor_i32_is_floor_within_range() {
        let limit = 4_194_303.0f32;
        let mut cases = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            0.999_999_94,
            -0.999_999_94,
            limit,
        ];
        cases.extend([
            -limit,
            2_097_151.5,
            -2_097_151.5,
            1e-30,
            -1e-30,
            123.456,
            -123.456,
        ]);
        let mut x = 1.0e-3f32;
        while x < limit {
            cases.extend([x, -x, x.next_up(), -x.next_up()]);
            x *= 1.37;
        }
        for x in cases {
            assert_eq!(floor_i32(x), x.floor() as i32, "floor({x})");
        }
        assert_eq!(floor_i32(1e9), limit as i32);
        assert_eq!(floor_i32(-1e9), -limit as i32);
        assert_eq!(floor_i32(f32::INFINITY), limit as i32);
        assert_eq!(floor_i32(f32::NAN), -limit as i32);
    }

    /// The 8-lane path equals eight scalar samples bit for bit, across levels, wraps and NaN.
    #[test]
    fn sample_trilinear8_matches_scalar() {
        let chain = MipChain8::new(&benchmark_checker()).unwrap();
        let mut seed = 0x9e37_79b9u32;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32
        };
        for round in 0..500 {
            let u: [f32; 8] = std::array::from_fn(|_| next() * 6.0 - 3.0);
            let v: [f32; 8] = std::array::from_fn(|_| next() * 6.0 - 3.0);
            let mut lambda: [f32; 8] = std::array::from_fn(|_| next() * 14.0 - 2.0);
            if round % 7 == 0 {
                lambda[3] = f32::NAN;
                lambda[5] = 0.0;
            }
            let lanes = chain.sample_trilinear8(&u, &v, &lambda);
            assert_eq!(
                chain.sample_trilinear8_rgb(&u, &v, &lambda),
                [lanes[0], lanes[1], lanes[2]]
            );
            for k in 0..8 {
                let one = chain.sample_trilinear(u[k], v[k], lambda[k]);
                for ch in 0..4 {
                    assert_eq!(
                        lanes[ch][k].to_bits(),
                        one[ch].to_bits(),
                        "u {} v {} lambda {} channel {ch}",
                        u[k],
                        v[k],
                        lambda[k]
                    );
                }
            }
        }
    }
}
