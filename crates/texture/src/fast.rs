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
//! - every row is stored followed by a copy of its first texel (the repeat wrap's right
//!   neighbour of its last), so the two texels of a footprint's row are adjacent: one 8-byte
//!   load reads both, and the 8-lane path fetches 16 pairs per level instead of 32 texels (with
//!   AVX2, detected at run time, as four gathers: the crate's one `unsafe` module, `simd.rs`);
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
use crate::simd::{Avx2, Fetch, Portable, Texels};
use crate::{Image2D, TexelFormat, TextureError};
use nyquist_math::glam::Vec4;

#[cfg(target_arch = "x86_64")]
mod x16;

/// Most levels a chain can have (sides up to 2^15).
const MAX_LEVELS: usize = 16;

/// A level's place and addressing: row `y` starts at texel `offset + (y << shift_w) + y` (rows
/// of `width + 1` texels, the last a copy of the first).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Level {
    offset: u32,
    shift_w: u32,
    mask_w: i32,
    mask_h: i32,
    width: f32,
    height: f32,
}

impl Level {
    /// The index of texel (x, y), both already wrapped.
    #[inline(always)]
    fn index(&self, x: u32, y: u32) -> u32 {
        self.offset + (y << self.shift_w) + y + x
    }
}

/// A level's addressing constants, one per lane (the same in every lane when the lanes share
/// a level), structure of arrays so that the address arithmetic runs on whole vectors.
#[derive(Clone, Copy)]
struct LevelLanes {
    offset: [u32; 8],
    shift_w: [u32; 8],
    mask_w: [i32; 8],
    mask_h: [i32; 8],
    width: [f32; 8],
    height: [f32; 8],
}

impl LevelLanes {
    #[inline(always)]
    fn splat(l: &Level) -> Self {
        Self {
            offset: [l.offset; 8],
            shift_w: [l.shift_w; 8],
            mask_w: [l.mask_w; 8],
            mask_h: [l.mask_h; 8],
            width: [l.width; 8],
            height: [l.height; 8],
        }
    }

    #[inline(always)]
    fn per_lane(levels: &[Level; MAX_LEVELS], d: &[u32; 8]) -> Self {
        let l = |k: usize| &levels[d[k] as usize % MAX_LEVELS];
        Self {
            offset: std::array::from_fn(|k| l(k).offset),
            shift_w: std::array::from_fn(|k| l(k).shift_w),
            mask_w: std::array::from_fn(|k| l(k).mask_w),
            mask_h: std::array::from_fn(|k| l(k).mask_h),
            width: std::array::from_fn(|k| l(k).width),
            height: std::array::from_fn(|k| l(k).height),
        }
    }
}

/// An 8-bit RGBA power-of-two texture and its `(a + b + c + d + 2) >> 2` mip chain, packed for
/// fast repeat-wrapped trilinear sampling.
#[derive(Clone, Debug)]
pub struct MipChain8 {
    texels: Texels,
    levels: [Level; MAX_LEVELS],
    count: usize,
    width: u32,
    height: u32,
    /// The AVX2 texel fetcher, where the CPU has it.
    avx2: Option<Avx2>,
    /// The levels' constants as 16-lane tables, for [`MipChain8::sample_trilinear16_rgb`].
    #[cfg(target_arch = "x86_64")]
    tables16: x16::LevelTables,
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
        let too_large = || TextureError::TooLarge {
            width: image.width(),
            height: image.height(),
        };
        let rest = build_levels(image, MipFilter::Box8Rounded);
        let mut texels: Vec<u32> = Vec::new();
        let mut levels = [Level::default(); MAX_LEVELS];
        let all = std::iter::once(base).chain(rest.iter().map(|img| img.rgba8().unwrap_or(&[])));
        let sizes = std::iter::once(image).chain(rest.iter());
        let mut count = 0;
        for (l, (img, data)) in sizes.zip(all).enumerate().take(MAX_LEVELS) {
            let (w, h) = (img.width(), img.height());
            levels[l] = Level {
                offset: u32::try_from(texels.len()).map_err(|_| too_large())?,
                shift_w: w.trailing_zeros(),
                mask_w: (w - 1) as i32,
                mask_h: (h - 1) as i32,
                width: w as f32,
                height: h as f32,
            };
            // Each row, then its first texel again.
            for row in data.chunks_exact(w as usize) {
                texels.extend(row.iter().chain(&row[..1]).copied().map(pack));
            }
            count = l + 1;
        }
        // A power-of-two length plus one, so that a fetch masks its index instead of
        // checking it.
        let texels = Texels::new(texels).ok_or_else(too_large)?;
        Ok(Self {
            texels,
            levels,
            count,
            width: image.width(),
            height: image.height(),
            avx2: Avx2::detect(),
            #[cfg(target_arch = "x86_64")]
            tables16: x16::LevelTables::new(&levels),
        })
    }

    /// Bytes of texel storage: every level (4/3 of the base level), each row followed by a
    /// copy of its first texel, rounded up to a power of two plus one texels so that fetches
    /// need no bounds checks.
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D, fast::MipChain8};
    /// let img = Image2D::from_rgba8(4, 4, vec![[0; 4]; 16], ColorSpace::Linear).unwrap();
    /// // 5 x 4 + 3 x 2 + 2 x 1 = 28 texels, stored in 32 + 1.
    /// assert_eq!(MipChain8::new(&img).unwrap().memory_bytes(), 33 * 4);
    /// ```
    pub fn memory_bytes(&self) -> usize {
        self.texels.as_slice().len() * 4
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
        self.texels.get(l.index(x, y)).to_le_bytes()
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
        // Both neighbours wrapped here (not read from the copied column): the reference for
        // the 8-lane path, which reads them as pairs.
        let (x0, x1) = (
            (ix & l.mask_w) as u32,
            (ix.wrapping_add(1) & l.mask_w) as u32,
        );
        let (y0, y1) = (
            (iy & l.mask_h) as u32,
            (iy.wrapping_add(1) & l.mask_h) as u32,
        );
        let at = |x, y| unpack(self.texels.get(l.index(x, y)));
        let (t00, t10) = (at(x0, y0), at(x1, y0));
        let (t01, t11) = (at(x0, y1), at(x1, y1));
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
        let x0 = ix.map(|i| (i & l.mask_w) as u32);
        let x1 = ix.map(|i| (i.wrapping_add(1) & l.mask_w) as u32);
        let y0 = iy.map(|i| (i & l.mask_h) as u32);
        let y1 = iy.map(|i| (i.wrapping_add(1) & l.mask_h) as u32);
        let at = |x: &[u32; 4], y: &[u32; 4]| lanes(|i| self.texels.get(l.index(x[i], y[i])));
        let (t00, t10) = (at(&x0, &y0), at(&x1, &y0));
        let (t01, t11) = (at(&x0, &y1), at(&x1, &y1));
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

    /// Eight `GL_NEAREST` samples of level 0 with repeat wrap, as in
    /// [`Self::sample_trilinear8_rgb`]: texel `(floor(u w) & (w - 1), floor(v h) & (h - 1))`,
    /// its first three channels / 255. This is the euc harness's sampler (SCENES.md section 5),
    /// for measuring against an engine that filters this way; the benchmark scenes themselves
    /// are trilinear. Coordinates beyond 2^22 texels are clamped there first, and NaN counts as
    /// the lower end, as in the trilinear path.
    #[inline(always)]
    pub fn sample_nearest8_rgb(&self, u: &[f32; 8], v: &[f32; 8]) -> [[f32; 8]; 3] {
        let l = &self.levels[0];
        let mut at = [0u32; 8];
        for k in 0..8 {
            let x = (floor_i32(u[k] * l.width) & l.mask_w) as u32;
            let y = (floor_i32(v[k] * l.height) & l.mask_h) as u32;
            at[k] = l.index(x, y);
        }
        let t = at.map(|i| self.texels.get(i));
        let mut out = [[0.0f32; 8]; 3];
        for (ch, out) in out.iter_mut().enumerate() {
            let shift = 8 * ch as u32;
            for k in 0..8 {
                out[k] = ((t[k] >> shift) & 0xff) as f32 * (1.0 / 255.0);
            }
        }
        out
    }

    /// The first `C` channels of eight trilinear samples, with the best fetcher this CPU has.
    #[inline(always)]
    fn trilinear8<const C: usize>(
        &self,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
    ) -> [[f32; 8]; C] {
        // One branch, outside the lane code: each arm is a whole inlined copy.
        match self.avx2 {
            Some(avx2) => self.trilinear8_with(avx2, u, v, lambda),
            None => self.trilinear8_with(Portable, u, v, lambda),
        }
    }

    /// [`Self::trilinear8`] with the fetcher `F`.
    #[inline(always)]
    fn trilinear8_with<const C: usize, F: Fetch>(
        &self,
        fetch: F,
        u: &[f32; 8],
        v: &[f32; 8],
        lambda: &[f32; 8],
    ) -> [[f32; 8]; C] {
        let last = (self.count - 1) as f32;
        let mut d0 = [0u32; 8];
        let mut d1 = [0u32; 8];
        let mut frac = [0.0f32; 8];
        for k in 0..8 {
            // NaN and lambda <= 0: magnification from level 0 (as `select`). Selects rather
            // than max/min, which would also handle a NaN `last` (one instruction each).
            let l = if lambda[k] > 0.0 { lambda[k] } else { 0.0 };
            let l = if l < last { l } else { last };
            let d = floor_i32(l);
            d0[k] = d as u32;
            d1[k] = (d + 1).min(last as i32) as u32;
            frac[k] = l - d as f32;
        }
        let c0 = self.bilinear8_levels::<C, F>(fetch, &d0, u, v);
        // Where every lane is magnified or exactly on a level, the second level's weight is 0
        // in every lane and `c0 + (c1 - c0) * 0 = c0` (finite texels): skip it.
        if frac.iter().all(|&f| f == 0.0) {
            return c0.map(|ch| ch.map(|c| c * (1.0 / 255.0)));
        }
        let c1 = self.bilinear8_levels::<C, F>(fetch, &d1, u, v);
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
    /// lane, broadcast rather than looked up per lane.
    #[inline(always)]
    fn bilinear8_levels<const C: usize, F: Fetch>(
        &self,
        fetch: F,
        level: &[u32; 8],
        u: &[f32; 8],
        v: &[f32; 8],
    ) -> [[f32; 8]; C] {
        if level.iter().all(|&l| l == level[0]) {
            let l = LevelLanes::splat(&self.levels[level[0] as usize % MAX_LEVELS]);
            self.bilinear8(fetch, &l, u, v)
        } else {
            self.bilinear8(fetch, &LevelLanes::per_lane(&self.levels, level), u, v)
        }
    }

    /// Bilinear of eight positions, lane `k` in the level of `l`'s lane `k`, as `C` channel
    /// arrays: the arithmetic of [`Self::bilinear`] on whole lanes, and the footprint's two
    /// rows fetched as pairs (the wrapped right neighbour of a row's last texel is the copy
    /// stored after it, so `x0 + 1` needs no wrap).
    #[inline(always)]
    fn bilinear8<const C: usize, F: Fetch>(
        &self,
        fetch: F,
        l: &LevelLanes,
        u: &[f32; 8],
        v: &[f32; 8],
    ) -> [[f32; 8]; C] {
        let mut fx = [0.0f32; 8];
        let mut fy = [0.0f32; 8];
        // u32 indices (a chain holds at most 2^31 texels), so that eight fit a vector.
        let mut rows = [[0u32; 8]; 2];
        for k in 0..8 {
            let x = u[k] * l.width[k] - 0.5;
            let y = v[k] * l.height[k] - 0.5;
            let (ix, iy) = (floor_i32(x), floor_i32(y));
            // max/min rather than clamp: they also map a NaN weight to 0.
            #[allow(clippy::manual_clamp)]
            {
                fx[k] = (x - ix as f32).max(0.0).min(1.0);
                fy[k] = (y - iy as f32).max(0.0).min(1.0);
            }
            let x0 = (ix & l.mask_w[k]) as u32;
            let y0 = (iy & l.mask_h[k]) as u32;
            let y1 = (iy.wrapping_add(1) & l.mask_h[k]) as u32;
            rows[0][k] = l.offset[k] + (y0 << l.shift_w[k]) + y0 + x0;
            rows[1][k] = l.offset[k] + (y1 << l.shift_w[k]) + y1 + x0;
        }
        // The only per-lane part: the fetches.
        let t = fetch.pairs(&self.texels, &rows);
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

    /// Eight lanes through every fetcher this CPU has, RGBA and RGB, each equal to the scalar
    /// sample bit for bit.
    fn check8(chain: &MipChain8, u: &[f32; 8], v: &[f32; 8], lambda: &[f32; 8]) {
        let mut results = vec![chain.sample_trilinear8(u, v, lambda)];
        #[cfg(target_arch = "x86_64")]
        {
            // The 16-lane filter, on these eight lanes and then the same eight reversed.
            let wide = |a: &[f32; 8]| std::array::from_fn(|k| a[if k < 8 { k } else { 15 - k }]);
            if let Some(c) =
                crate::simd::avx512::trilinear16_rgb(chain, &wide(u), &wide(v), &wide(lambda))
            {
                let alpha = chain.sample_trilinear8(u, v, lambda)[3];
                let half = |h: usize| {
                    let lanes = |ch: usize| -> [f32; 8] {
                        std::array::from_fn(|k| c[ch][if h == 0 { k } else { 15 - k }])
                    };
                    [lanes(0), lanes(1), lanes(2), alpha]
                };
                results.push(half(0));
                results.push(half(1));
            }
        }
        results.push(chain.trilinear8_with::<4, _>(Portable, u, v, lambda));
        if let Some(avx2) = Avx2::detect() {
            results.push(chain.trilinear8_with::<4, _>(avx2, u, v, lambda));
        }
        for lanes in results {
            assert_eq!(
                chain.sample_trilinear8_rgb(u, v, lambda),
                [lanes[0], lanes[1], lanes[2]]
            );
            assert_eq!(
                chain.trilinear8_with::<3, _>(Portable, u, v, lambda),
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

    fn xorshift(seed: &mut u32) -> u32 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 17;
        *seed ^= *seed << 5;
        *seed
    }

    /// A power-of-two texture of random texels (so every footprint's four texels differ).
    fn noise(width: u32, height: u32, mut seed: u32) -> MipChain8 {
        let texels = (0..width * height)
            .map(|_| xorshift(&mut seed).to_le_bytes())
            .collect();
        let img = Image2D::from_rgba8(width, height, texels, crate::ColorSpace::Linear).unwrap();
        MipChain8::new(&img).unwrap()
    }

    /// Coordinates and lambdas that stress the edges: NaN, infinities, huge and tiny values,
    /// the floor's clamp limits, exact texel edges and exact levels.
    const SPECIAL: [f32; 16] = [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        1e30,
        -1e30,
        3e9,
        -4_194_304.0,
        4_194_303.5,
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-30,
        2.0,
        0.999_999_94,
    ];

    /// Nearest samples are the texel under `(u w, v h)`, found here in f64 with a Euclidean
    /// remainder, on noise (every texel differs), a non-square texture and exact texel edges.
    #[test]
    fn sample_nearest8_is_the_texel_under_the_point() {
        let chain = noise(64, 16, 7);
        let mut seed = 0x2545_f491u32;
        let mut next = || xorshift(&mut seed) as f32 / u32::MAX as f32;
        for round in 0..500 {
            let mut u: [f32; 8] = std::array::from_fn(|_| next() * 6.0 - 3.0);
            let v: [f32; 8] = std::array::from_fn(|_| next() * 6.0 - 3.0);
            if round % 5 == 0 {
                // Exact texel edges, where the floor decides.
                u = std::array::from_fn(|k| (k as f32 - 3.0) / 64.0);
            }
            let got = chain.sample_nearest8_rgb(&u, &v);
            for k in 0..8 {
                let x = (f64::from(u[k]) * 64.0).floor().rem_euclid(64.0) as u32;
                let y = (f64::from(v[k]) * 16.0).floor().rem_euclid(16.0) as u32;
                let t = chain.texel(0, x, y);
                for ch in 0..3 {
                    assert_eq!(
                        got[ch][k],
                        f32::from(t[ch]) * (1.0 / 255.0),
                        "u {} v {}",
                        u[k],
                        v[k]
                    );
                }
            }
        }
        // NaN reads the texel at the clamp's lower end, -(2^22 - 1), wrapped: no failure.
        let nan = chain.sample_nearest8_rgb(&[f32::NAN; 8], &[f32::NAN; 8]);
        let low = -4_194_303i64;
        let t = chain.texel(0, low.rem_euclid(64) as u32, low.rem_euclid(16) as u32);
        assert_eq!(nan[0], [f32::from(t[0]) * (1.0 / 255.0); 8]);
    }

    /// The 8-lane path equals eight scalar samples bit for bit, across levels, wraps and NaN.
    #[test]
    fn sample_trilinear8_matches_scalar() {
        let chain = MipChain8::new(&benchmark_checker()).unwrap();
        let mut seed = 0x9e37_79b9u32;
        let mut next = || xorshift(&mut seed) as f32 / u32::MAX as f32;
        for round in 0..500 {
            let u: [f32; 8] = std::array::from_fn(|_| next() * 6.0 - 3.0);
            let v: [f32; 8] = std::array::from_fn(|_| next() * 6.0 - 3.0);
            let mut lambda: [f32; 8] = std::array::from_fn(|_| next() * 14.0 - 2.0);
            if round % 7 == 0 {
                lambda[3] = f32::NAN;
                lambda[5] = 0.0;
            }
            check8(&chain, &u, &v, &lambda);
        }
    }

    /// The same on random texels, non-square and degenerate sizes (every wrap and every
    /// level matters there), with special coordinates and lambdas in every lane.
    #[test]
    fn sample_trilinear8_matches_scalar_on_noise_and_special_values() {
        let mut seed = 0x2545_f491u32;
        for (w, h) in [
            (64, 16),
            (16, 64),
            (1, 1),
            (1, 8),
            (8, 1),
            (2, 2),
            (256, 256),
        ] {
            let chain = noise(w, h, w * 7919 + h);
            let mut pick = |n: u32| xorshift(&mut seed) % n;
            for round in 0..300 {
                let mut lane = |scale: f32, offset: f32| -> f32 {
                    match pick(4) {
                        0 => SPECIAL[pick(16) as usize],
                        _ => (pick(1 << 20) as f32 / (1 << 20) as f32) * scale + offset,
                    }
                };
                let u: [f32; 8] = std::array::from_fn(|_| lane(8.0, -4.0));
                let v: [f32; 8] = std::array::from_fn(|_| lane(8.0, -4.0));
                let lambda: [f32; 8] = if round % 3 == 0 {
                    // All lanes on one level (the broadcast path), maybe exactly on it.
                    [lane(12.0, -2.0); 8]
                } else {
                    std::array::from_fn(|_| lane(12.0, -2.0))
                };
                check8(&chain, &u, &v, &lambda);
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// A coherent run of eight pixels (what the renderer feeds it), on random texels: the
        /// lanes share a level or straddle a level boundary, and cross texel and wrap edges.
        #[test]
        fn coherent_runs_match_scalar(
            u0 in -3.0f32..3.0, v0 in -3.0f32..3.0, du in -0.05f32..0.05, dv in -0.05f32..0.05,
            lambda0 in -1.5f32..9.0, dl in -0.3f32..0.3, size in 0usize..3,
        ) {
            static CHAINS: std::sync::OnceLock<[MipChain8; 3]> = std::sync::OnceLock::new();
            let chains = CHAINS.get_or_init(|| [noise(128, 128, 1), noise(64, 8, 2), noise(4, 32, 3)]);
            let u: [f32; 8] = std::array::from_fn(|k| u0 + du * k as f32);
            let v: [f32; 8] = std::array::from_fn(|k| v0 + dv * k as f32);
            let lambda: [f32; 8] = std::array::from_fn(|k| lambda0 + dl * k as f32);
            check8(&chains[size], &u, &v, &lambda);
        }
    }
}
