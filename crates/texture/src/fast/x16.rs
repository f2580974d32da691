//! [`MipChain8`]'s trilinear filter on sixteen lanes with AVX-512 (x86-64 only).
//!
//! In: (u, v) and lambda of 16 samples as `__m512` registers. Out: their first three channels
//! in [0, 1], each lane equal to [`MipChain8::sample_trilinear`] to the bit.
//!
//! The arithmetic of `trilinear8_with` and `bilinear8` in `fast.rs`, operation for operation,
//! with two differences in how lanes get their level's constants and texels:
//! - a level's constants (offset, row shift, wrap masks, size) come from 16-entry tables, one
//!   `vpermd` per constant with the level index as the permutation, for lanes in one level or
//!   in several alike (a chain has at most 16 levels, exactly one register of entries);
//! - the texel pairs are gathered 8 at a time (`vpgatherdq`, 64-bit pairs) and split into left
//!   and right texels by two two-source permutes (`simd::avx512`).
//!
//! The functions are safe `#[target_feature(enable = "avx512f")]` functions: callers that lack
//! AVX-512F check the CPU first (`is_x86_feature_detected!`) and call them in `unsafe`.

use core::arch::x86_64::{
    __m512, __m512i, _CMP_EQ_OQ, _CMP_GT_OQ, _CMP_LT_OQ, _mm512_add_epi32, _mm512_add_ps,
    _mm512_and_si512, _mm512_castps_si512, _mm512_cmp_ps_mask, _mm512_cvtepi32_ps,
    _mm512_mask_blend_ps, _mm512_mask_sub_epi32, _mm512_max_ps, _mm512_min_epi32, _mm512_min_ps,
    _mm512_mul_ps, _mm512_permutexvar_epi32, _mm512_permutexvar_ps, _mm512_set1_epi32,
    _mm512_set1_ps, _mm512_setzero_ps, _mm512_setzero_si512, _mm512_sllv_epi32, _mm512_srli_epi32,
    _mm512_sub_epi32, _mm512_sub_ps, _mm512_test_epi32_mask,
};

use super::{Level, MAX_LEVELS, MipChain8};
use crate::simd::avx512;

/// Every level's addressing constants as 16-entry tables, entry `d` for level `d` (zeros past
/// the last level, which no lane selects).
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct LevelTables {
    offset: [i32; 16],
    shift_w: [i32; 16],
    mask_w: [i32; 16],
    mask_h: [i32; 16],
    width: [f32; 16],
    height: [f32; 16],
}

const _: () = assert!(MAX_LEVELS == 16, "one register holds a table of all levels");

impl LevelTables {
    pub(super) fn new(levels: &[Level; MAX_LEVELS]) -> Self {
        let mut t = Self::default();
        for (d, l) in levels.iter().enumerate() {
            // Offsets are below 2^31 (`Texels` holds at most 2^31 + 1 texels): the cast is the
            // same bits, and the address arithmetic wraps as u32 does.
            t.offset[d] = l.offset as i32;
            t.shift_w[d] = l.shift_w as i32;
            t.mask_w[d] = l.mask_w;
            t.mask_h[d] = l.mask_h;
            t.width[d] = l.width;
            t.height[d] = l.height;
        }
        t
    }
}

/// One level's constants in every lane, each lane its own level's.
#[derive(Clone, Copy)]
struct Lanes16 {
    offset: __m512i,
    shift_w: __m512i,
    mask_w: __m512i,
    mask_h: __m512i,
    width: __m512,
    height: __m512,
}

/// floor(x) as i32 for |x| < 2^22, lane by lane: `floor_i32` in `fast.rs`, the same steps.
#[target_feature(enable = "avx512f")]
#[inline]
fn floor16(x: __m512) -> __m512i {
    const LIMIT: f32 = 4_194_303.0; // 2^22 - 1
    const MAGIC: f32 = 12_582_912.0; // 1.5 * 2^23
    // max/min with the constant second: NaN becomes -LIMIT, as f32::max gives.
    let x = _mm512_min_ps(
        _mm512_max_ps(x, _mm512_set1_ps(-LIMIT)),
        _mm512_set1_ps(LIMIT),
    );
    let magic = _mm512_set1_ps(MAGIC);
    let r = _mm512_add_ps(x, magic);
    let nearest = _mm512_sub_epi32(
        _mm512_castps_si512(r),
        _mm512_set1_epi32(MAGIC.to_bits() as i32),
    );
    // Minus one where r - MAGIC > x.
    let above = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(_mm512_sub_ps(r, magic), x);
    _mm512_mask_sub_epi32(nearest, above, nearest, _mm512_set1_epi32(1))
}

/// `x` clamped to [0, 1], NaN to 0 (`f32::max(0.0)` then `f32::min(1.0)`).
#[target_feature(enable = "avx512f")]
#[inline]
fn clamp01(x: __m512) -> __m512 {
    _mm512_min_ps(_mm512_max_ps(x, _mm512_setzero_ps()), _mm512_set1_ps(1.0))
}

impl MipChain8 {
    /// Sixteen trilinear samples, each with its own lambda, first three channels:
    /// `out[channel]` lane `k` is channel `channel` of
    /// [`Self::sample_trilinear`]`(u[k], v[k], lambda[k])`, to the bit (a test checks it).
    /// The 16-lane twin of [`Self::sample_trilinear8_rgb`], for a caller compiled with
    /// AVX-512F.
    ///
    /// # Safety
    /// Safe to call from code compiled with AVX-512F. Elsewhere the call is `unsafe`, and
    /// sound once `is_x86_feature_detected!("avx512f")` is true.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub fn sample_trilinear16_rgb(&self, u: __m512, v: __m512, lambda: __m512) -> [__m512; 3] {
        let last = _mm512_set1_ps((self.count - 1) as f32);
        let zero = _mm512_setzero_ps();
        // NaN and lambda <= 0: level 0; then at most the last level (selects, as fast.rs).
        let l = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_GT_OQ>(lambda, zero), zero, lambda);
        let l = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(l, last), last, l);
        let d = floor16(l);
        let d1 = _mm512_min_epi32(
            _mm512_add_epi32(d, _mm512_set1_epi32(1)),
            _mm512_set1_epi32(self.count as i32 - 1),
        );
        let frac = _mm512_sub_ps(l, _mm512_cvtepi32_ps(d));
        let scale = _mm512_set1_ps(1.0 / 255.0);
        // Level 0 first, whatever lambda: it is the first level of most groups (magnified,
        // in the benchmark 85 % of them), and so its texel fetches need not wait for lambda.
        let c0 = self.bilinear16(_mm512_setzero_si512(), u, v);
        let c0 = if _mm512_test_epi32_mask(d, d) == 0 {
            c0
        } else {
            self.bilinear16(d, u, v)
        };
        // Every lane magnified or exactly on a level: the second level's weight is 0
        // everywhere, and c0 + (c1 - c0) * 0 = c0 (finite texels).
        if _mm512_cmp_ps_mask::<_CMP_EQ_OQ>(frac, zero) == 0xffff {
            return c0.map(|c| _mm512_mul_ps(c, scale));
        }
        let c1 = self.bilinear16(d1, u, v);
        [0, 1, 2].map(|ch| {
            let c = _mm512_add_ps(c0[ch], _mm512_mul_ps(_mm512_sub_ps(c1[ch], c0[ch]), frac));
            _mm512_mul_ps(c, scale)
        })
    }

    /// The constants of level `d[k]` in lane `k`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn level_lanes(&self, d: __m512i) -> Lanes16 {
        let t = &self.tables16;
        let int = |table: &[i32; 16]| _mm512_permutexvar_epi32(d, avx512::load_i32(table));
        let float = |table: &[f32; 16]| _mm512_permutexvar_ps(d, avx512::load_f32(table));
        Lanes16 {
            offset: int(&t.offset),
            shift_w: int(&t.shift_w),
            mask_w: int(&t.mask_w),
            mask_h: int(&t.mask_h),
            width: float(&t.width),
            height: float(&t.height),
        }
    }

    /// Bilinear of 16 positions, lane `k` in level `d[k]`, as three channel registers in
    /// [0, 255]: `bilinear8` in `fast.rs`, the same steps.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn bilinear16(&self, d: __m512i, u: __m512, v: __m512) -> [__m512; 3] {
        let l = self.level_lanes(d);
        let half = _mm512_set1_ps(0.5);
        let x = _mm512_sub_ps(_mm512_mul_ps(u, l.width), half);
        let y = _mm512_sub_ps(_mm512_mul_ps(v, l.height), half);
        let (ix, iy) = (floor16(x), floor16(y));
        let fx = clamp01(_mm512_sub_ps(x, _mm512_cvtepi32_ps(ix)));
        let fy = clamp01(_mm512_sub_ps(y, _mm512_cvtepi32_ps(iy)));
        let x0 = _mm512_and_si512(ix, l.mask_w);
        let y0 = _mm512_and_si512(iy, l.mask_h);
        let y1 = _mm512_and_si512(_mm512_add_epi32(iy, _mm512_set1_epi32(1)), l.mask_h);
        // offset + (y << shift) + y + x0, wrapping as u32.
        let row = |y: __m512i| {
            _mm512_add_epi32(
                _mm512_add_epi32(
                    _mm512_add_epi32(l.offset, _mm512_sllv_epi32(y, l.shift_w)),
                    y,
                ),
                x0,
            )
        };
        let t = avx512::pairs16(&self.texels, [row(y0), row(y1)]);
        let byte = _mm512_set1_epi32(0xff);
        [0, 1, 2].map(|ch| {
            let texel = |j: usize| {
                let shifted = match ch {
                    0 => t[j],
                    1 => _mm512_srli_epi32::<8>(t[j]),
                    _ => _mm512_srli_epi32::<16>(t[j]),
                };
                _mm512_cvtepi32_ps(_mm512_and_si512(shifted, byte))
            };
            let (t0, t1, t2, t3) = (texel(0), texel(1), texel(2), texel(3));
            let top = _mm512_add_ps(t0, _mm512_mul_ps(_mm512_sub_ps(t1, t0), fx));
            let bottom = _mm512_add_ps(t2, _mm512_mul_ps(_mm512_sub_ps(t3, t2), fx));
            _mm512_add_ps(top, _mm512_mul_ps(_mm512_sub_ps(bottom, top), fy))
        })
    }
}
