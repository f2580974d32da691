//! Coverage and depth of small triangles at one sample per pixel, sixteen lanes at a time
//! with AVX-512F, detected at run time.
//!
//! In: a band's depth and id rows and the triangles of its bins. Out: the same depth and ids,
//! to the bit, as the 8-lane loops of `coverage.rs` and `DepthSink` (the tests compare them).
//!
//! Why: a small triangle (extent at most 16 pixels, [`SMALL_EXTENT`]) spans up to 18 columns,
//! so the 8-lane loop visits two or three runs per row, each with its own edge values, depth
//! formula, load, compare and store; sixteen lanes take one or two, and the AVX-512 mask
//! registers replace the sign-mask arithmetic, the lane limit and the selects (a masked load
//! and masked stores touch only the covered lanes). Everything is exact integer arithmetic or
//! the 8-lane path's f32 operations in its order, so the lanes give the same bits: the edge
//! values are the same integers, and the depth's lane offset `(x - x0 + 1/2) + k` is exact
//! for these small integers however the run is split.
//!
//! The `unsafe` here: the one call into the `#[target_feature]` loop, after [`Wide::detect`];
//! the masked loads and stores, inside rows that the band's slices hold (checked once per
//! triangle).
#![allow(unsafe_code)]

use core::arch::x86_64::{
    __m512, __mmask16, _CMP_EQ_OQ, _CMP_GT_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm512_add_epi32,
    _mm512_add_ps, _mm512_cmp_ps_mask, _mm512_mask_cmpge_epi32_mask, _mm512_mask_storeu_epi32,
    _mm512_mask_storeu_ps, _mm512_maskz_loadu_ps, _mm512_mul_ps, _mm512_mullo_epi32,
    _mm512_or_si512, _mm512_set1_epi32, _mm512_set1_ps, _mm512_setr_epi32, _mm512_setr_ps,
    _mm512_setzero_si512,
};

use crate::coverage::{SMALL_EXTENT, rasterize};
use crate::depth::Compare;
use crate::rasterizer::DepthSink;
use crate::sample::{SUBPIXEL_ONE, SampleCount};
use crate::setup::{PixelRect, TriangleSetup};

/// Proof that this CPU has AVX-512F: holding one lets the band loop take the 16-lane path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Wide(());

impl Wide {
    /// `Some` when `level` has AVX-512F.
    pub(crate) fn detect(level: nyquist_simd::Level) -> Option<Self> {
        // A level with AVX-512F is only made by detection (nyquist-simd).
        level.has_avx512().then_some(Self(()))
    }

    /// `band_loop` for one sample per pixel and f32 depth (the caller's conditions): small
    /// triangles on 16 lanes, the others through [`rasterize`] into `sink`.
    #[inline(always)]
    pub(crate) fn band_loop<'b, C: Compare, const UNORM: bool>(
        self,
        sink: &mut DepthSink<'_, C, UNORM>,
        rect: &PixelRect,
        setups: &[TriangleSetup],
        bins: impl Iterator<Item = &'b [u32]>,
    ) {
        // SAFETY: `self` exists, so detection found AVX-512F on this CPU.
        unsafe { band_loop_avx512(sink, rect, setups, bins) }
    }
}

#[target_feature(enable = "avx512f")]
fn band_loop_avx512<'b, C: Compare, const UNORM: bool>(
    sink: &mut DepthSink<'_, C, UNORM>,
    rect: &PixelRect,
    setups: &[TriangleSetup],
    bins: impl Iterator<Item = &'b [u32]>,
) {
    debug_assert_eq!(sink.samples(), SampleCount::X1);
    let lanes = Lanes::new();
    for bin in bins {
        for &id in bin {
            let t = &setups[id as usize];
            sink.id = id;
            // (The caller takes this path only for f32 depth, `!UNORM`.)
            if t.small && !UNORM {
                small(&lanes, sink, t, rect);
            } else {
                rasterize(t, rect, SampleCount::X1, sink);
            }
        }
    }
}

/// The lane constants: `k` and `k as f32` in lane `k`.
struct Lanes {
    k: core::arch::x86_64::__m512i,
    kf: __m512,
}

impl Lanes {
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn new() -> Self {
        Self {
            k: _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
            kf: _mm512_setr_ps(
                0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0,
                15.0,
            ),
        }
    }
}

/// `C::pass(a, b)` in every lane, as a mask: the union of the outcomes it accepts, each an
/// ordered compare or the unordered one (NaN), so NaN is treated as `<`, `==` and friends do.
#[target_feature(enable = "avx512f")]
#[inline]
fn passes<C: Compare>(a: __m512, b: __m512) -> __mmask16 {
    let [less, equal, greater, unordered] = C::OUTCOMES;
    let mut m = 0;
    if less {
        m |= _mm512_cmp_ps_mask::<_CMP_LT_OQ>(a, b);
    }
    if equal {
        m |= _mm512_cmp_ps_mask::<_CMP_EQ_OQ>(a, b);
    }
    if greater {
        m |= _mm512_cmp_ps_mask::<_CMP_GT_OQ>(a, b);
    }
    if unordered {
        m |= _mm512_cmp_ps_mask::<_CMP_UNORD_Q>(a, b);
    }
    m
}

/// One small triangle `t` clipped to `band`, 16 pixels at a time: the 8-lane
/// `rasterize_small::<1>` and `DepthSink::chunk`, operation for operation.
///
/// The edge values are exact in `i32`: as `SMALL_EXTENT` argues for 8 lanes, with the box at
/// most 18 pixels wide and a run of 16 lanes every point lies within 35 pixels (under 2^14
/// fixed units) of a vertex, and `2 * 2^12 * 2^14 = 2^27 < 2^31`.
#[target_feature(enable = "avx512f")]
#[inline]
fn small<C: Compare, const UNORM: bool>(
    lanes: &Lanes,
    sink: &mut DepthSink<'_, C, UNORM>,
    t: &TriangleSetup,
    band: &PixelRect,
) {
    const { assert!(SMALL_EXTENT <= 16 * SUBPIXEL_ONE) };
    let r = t.bbox.intersect(band);
    if r.is_empty() {
        return;
    }
    let id = _mm512_set1_epi32(sink.id as i32);
    let (depth, ids, y0, stride, write, [ox, oy]) = sink.band_x1();
    // Every lane touched lies in rows `r.y0 .. r.y1`, columns `r.x0 .. r.x1` of the band.
    let end = (r.y1 - 1 - y0) as usize * stride + r.x1 as usize;
    assert!(
        r.y0 >= y0 && r.x0 >= 0 && end <= depth.len() && end <= ids.len(),
        "a triangle's box lies inside its band"
    );
    let (a, b, c) = (t.a, t.b, t.c.map(|c| c as i32));
    let (sx, sy) = SampleCount::X1.fixed_positions()[0];
    let offset = [0, 1, 2].map(|i| a[i] * sx + b[i] * sy);
    let step =
        [0, 1, 2].map(|i| _mm512_mullo_epi32(_mm512_set1_epi32(a[i] * SUBPIXEL_ONE), lanes.k));
    let (add, mul) = (_mm512_add_ps, _mm512_mul_ps);
    for y in r.y0..r.y1 {
        let dy = (y - t.bbox.y0) * SUBPIXEL_ONE;
        let row = (y - y0) as usize * stride;
        let y_term = t.dzdy * ((y - t.bbox.y0) as f32 + oy);
        let mut x = r.x0;
        while x < r.x1 {
            let dx = (x - t.bbox.x0) * SUBPIXEL_ONE;
            let e = [0, 1, 2].map(|i| {
                let corner = c[i] + a[i] * dx + b[i] * dy;
                _mm512_add_epi32(_mm512_set1_epi32(corner + offset[i]), step[i])
            });
            let limit = (((1u32 << (r.x1 - x).min(16)) - 1) & 0xffff) as __mmask16;
            let inside = _mm512_mask_cmpge_epi32_mask(
                limit,
                _mm512_or_si512(_mm512_or_si512(e[0], e[1]), e[2]),
                _mm512_setzero_si512(),
            );
            if inside != 0 {
                let at = row + x as usize;
                let fx = (x - t.bbox.x0) as f32 + ox;
                let z = add(
                    add(
                        _mm512_set1_ps(t.z_origin),
                        mul(_mm512_set1_ps(t.dzdx), add(_mm512_set1_ps(fx), lanes.kf)),
                    ),
                    _mm512_set1_ps(y_term),
                );
                // SAFETY: the lanes in `inside` are columns below `r.x1` of row `y`, inside
                // both slices by the check above; masked-off lanes are not accessed.
                unsafe {
                    let d = depth.as_mut_ptr().add(at);
                    let pass = inside & passes::<C>(z, _mm512_maskz_loadu_ps(inside, d));
                    if write {
                        _mm512_mask_storeu_ps(d, pass, z);
                    }
                    _mm512_mask_storeu_epi32(ids.as_mut_ptr().add(at).cast(), pass, id);
                }
            }
            x += 16;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::depth::{
        CmpAlways, CmpEqual, CmpGreater, CmpGreaterEqual, CmpLess, CmpLessEqual, CmpNever,
        CmpNotEqual,
    };

    /// Each comparison's outcomes give its `pass`, NaN included.
    #[test]
    fn outcomes_are_the_comparisons() {
        fn check<C: Compare>() {
            let vals = [0.0f32, -0.0, 0.5, 1.0, f32::NAN, f32::INFINITY, -1.0];
            for a in vals {
                for b in vals {
                    let [lt, eq, gt, un] = C::OUTCOMES;
                    let want = (lt && a < b)
                        || (eq && a == b)
                        || (gt && a > b)
                        || (un && (a.is_nan() || b.is_nan()));
                    assert_eq!(C::pass(a, b), want, "{a} {b}");
                }
            }
        }
        check::<CmpNever>();
        check::<CmpLess>();
        check::<CmpEqual>();
        check::<CmpLessEqual>();
        check::<CmpGreater>();
        check::<CmpNotEqual>();
        check::<CmpGreaterEqual>();
        check::<CmpAlways>();
    }
}
