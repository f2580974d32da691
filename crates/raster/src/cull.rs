//! The early tests of eight triangles at once ([`cull8`]): index range, invalid vertices, zero
//! area and the cull mode, with AVX2 gathers of the vertices' `(x, y)` where the [`Level`]
//! has AVX2, and the scalar twin [`cull8_portable`] elsewhere. Both give the same masks
//! (proptest). With `wide.rs`, the crate's `unsafe`: the gathers read a raster type's fields,
//! so they live beside it rather than in nyquist-simd.
#![allow(unsafe_code)]

use crate::setup::SnappedVertex;
use nyquist_simd::Level;

/// Which of eight triangles setup rejects before their bounding boxes, and why: bit `k` of
/// each mask stands for triangle `k`. The reasons are the reference's
/// ([`TriangleSetup::from_snapped`](crate::setup::TriangleSetup::from_snapped)), in its order: an
/// index out of range or an invalid vertex, then zero area, then the cull mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Cull8 {
    /// [`Rejection::OutOfRange`](crate::setup::Rejection::OutOfRange).
    pub(crate) invalid: u8,
    /// [`Rejection::Degenerate`](crate::setup::Rejection::Degenerate).
    pub(crate) degenerate: u8,
    /// [`Rejection::Culled`](crate::setup::Rejection::Culled).
    pub(crate) culled: u8,
}

impl Cull8 {
    /// The triangles that go on to the full setup.
    #[inline(always)]
    pub(crate) fn survivors(&self) -> u8 {
        !(self.invalid | self.degenerate | self.culled)
    }
}

/// [`Cull8`] of the triangles `tris` (indices into `vertices`), culled as `cull_positive` and
/// `cull_negative` say (a triangle of positive, negative window-space area). With AVX2, the
/// eight areas are computed at once (`vpmuldq`, the vertices fetched by `vpgatherdq`); elsewhere,
/// and for vertex arrays beyond 2^30 entries, by [`cull8_portable`]. Both give the same masks
/// (tested).
#[inline(always)]
pub(crate) fn cull8(
    level: Level,
    vertices: &[SnappedVertex],
    tris: &[[u32; 3]; 8],
    cull_positive: bool,
    cull_negative: bool,
) -> Cull8 {
    #[cfg(target_arch = "x86_64")]
    {
        if level.avx2().is_some() && !vertices.is_empty() && vertices.len() <= GATHER_MAX {
            // SAFETY: a level with AVX2 is only made by detection (nyquist-simd);
            // `vertices` is non-empty and has at most
            // 2^30 entries, as `cull8_avx2` requires.
            return unsafe { cull8_avx2(vertices, tris, cull_positive, cull_negative) };
        }
    }
    let _ = level;
    cull8_portable(vertices, tris, cull_positive, cull_negative)
}

/// The most vertices [`cull8_avx2`] addresses: the gather's 32-bit offsets count 8-byte units,
/// two per 16-byte vertex, so the index must stay below 2^30.
#[cfg(target_arch = "x86_64")]
const GATHER_MAX: usize = 1 << 30;

/// The scalar twin of [`cull8`]: the rasterizer's early tests, one triangle at a time.
#[inline(always)]
pub(crate) fn cull8_portable(
    vertices: &[SnappedVertex],
    tris: &[[u32; 3]; 8],
    cull_positive: bool,
    cull_negative: bool,
) -> Cull8 {
    use crate::setup::Rejection;
    let mut out = Cull8::default();
    for (k, tri) in tris.iter().enumerate() {
        let bit = 1 << k;
        let why = match crate::setup_fast::fetch(vertices, tri) {
            None => Err(Rejection::OutOfRange),
            Some(v) => crate::setup_fast::early_rejection(&v, cull_positive, cull_negative),
        };
        match why {
            Err(Rejection::OutOfRange) => out.invalid |= bit,
            Err(Rejection::Degenerate) => out.degenerate |= bit,
            Err(Rejection::Culled) => out.culled |= bit,
            Err(Rejection::Outside) | Ok(_) => {}
        }
    }
    out
}

/// [`cull8`] in AVX2: the 24 indices deinterleaved into one vector per vertex slot, checked
/// against the length, the `(x, y)` pairs gathered four triangles to a vector (x in the low
/// half of each 64-bit lane), and twice the signed area `dx1 dy2 - dy1 dx2` from two `vpmuldq`
/// (signed 32 x 32 -> 64: exact, as the reference's `i64` products). A lane whose index is out
/// of range reads vertex 0 instead and is marked invalid.
///
/// # Safety
/// AVX2 must be present, and `vertices` must hold between 1 and 2^30 entries.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn cull8_avx2(
    vertices: &[SnappedVertex],
    tris: &[[u32; 3]; 8],
    cull_positive: bool,
    cull_negative: bool,
) -> Cull8 {
    use std::arch::x86_64::*;
    debug_assert!(!vertices.is_empty() && vertices.len() <= GATHER_MAX);
    let last = _mm256_set1_epi32((vertices.len() - 1) as i32);
    let ptr = tris.as_ptr().cast::<__m256i>();
    // SAFETY: `tris` is 24 consecutive `u32`s, three unaligned 32-byte loads.
    let idx = unsafe {
        [
            _mm256_loadu_si256(ptr),
            _mm256_loadu_si256(ptr.add(1)),
            _mm256_loadu_si256(ptr.add(2)),
        ]
    };
    // Index `3 k + j` is vertex `j` of triangle `k`: per slot `j`, pick lanes from each of the
    // three loads (`_` lanes are overwritten by the blends).
    let pick = |p: [i32; 8]| _mm256_setr_epi32(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]);
    let pick3 = |a: [i32; 8], b: [i32; 8], c: [i32; 8]| {
        (
            _mm256_permutevar8x32_epi32(idx[0], pick(a)),
            _mm256_permutevar8x32_epi32(idx[1], pick(b)),
            _mm256_permutevar8x32_epi32(idx[2], pick(c)),
        )
    };
    let z = 0;
    let (a0, b0, c0) = pick3(
        [0, 3, 6, z, z, z, z, z],
        [z, z, z, 1, 4, 7, z, z],
        [z, z, z, z, z, z, 2, 5],
    );
    let (a1, b1, c1) = pick3(
        [1, 4, 7, z, z, z, z, z],
        [z, z, z, 2, 5, z, z, z],
        [z, z, z, z, z, 0, 3, 6],
    );
    let (a2, b2, c2) = pick3(
        [2, 5, z, z, z, z, z, z],
        [z, z, 0, 3, 6, z, z, z],
        [z, z, z, z, z, 1, 4, 7],
    );
    let index = [
        _mm256_blend_epi32::<0xC0>(_mm256_blend_epi32::<0x38>(a0, b0), c0),
        _mm256_blend_epi32::<0xE0>(_mm256_blend_epi32::<0x18>(a1, b1), c1),
        _mm256_blend_epi32::<0xE0>(_mm256_blend_epi32::<0x1C>(a2, b2), c2),
    ];
    // In range when `index <= len - 1`, unsigned; out-of-range lanes read vertex 0.
    let in_range = index.map(|i| _mm256_cmpeq_epi32(_mm256_max_epu32(i, last), last));
    let all_in_range = _mm256_and_si256(_mm256_and_si256(in_range[0], in_range[1]), in_range[2]);
    let bad_index = !(_mm256_movemask_ps(_mm256_castsi256_ps(all_in_range)) as u8);
    let base = vertices.as_ptr().cast::<i64>();
    let invalid_x = _mm256_set1_epi32(SnappedVertex::INVALID);
    let zero = _mm256_setzero_si256();
    // Four triangles per half: `(invalid vertex, zero area, positive area)` as 4-bit masks.
    let half = |h: usize| {
        let v = [0, 1, 2].map(|j| {
            let offsets = _mm256_slli_epi32::<1>(_mm256_and_si256(index[j], in_range[j]));
            let offsets = if h == 0 {
                _mm256_castsi256_si128(offsets)
            } else {
                _mm256_extracti128_si256::<1>(offsets)
            };
            // SAFETY: every offset is `2 i` with `i < len` (or 0), and vertex `i` is the 16 bytes
            // at `base + 2 i` eight-byte units: the gather reads its first 8 bytes, `(x, y)`.
            unsafe { _mm256_i32gather_epi64::<8>(base, offsets) }
        });
        let is_invalid = v.map(|v| _mm256_cmpeq_epi32(v, invalid_x));
        let any_invalid =
            _mm256_or_si256(_mm256_or_si256(is_invalid[0], is_invalid[1]), is_invalid[2]);
        // x is the low half of each lane: move its test to the sign bit.
        let invalid = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_slli_epi64::<32>(any_invalid)));
        let d1 = _mm256_sub_epi32(v[1], v[0]);
        let d2 = _mm256_sub_epi32(v[2], v[0]);
        // (dx, dy) -> (dy, dx) within each lane, so that `vpmuldq` multiplies dx1 by dy2.
        let swap = |d| _mm256_shuffle_epi32::<0xB1>(d);
        let area2 = _mm256_sub_epi64(
            _mm256_mul_epi32(d1, swap(d2)),
            _mm256_mul_epi32(swap(d1), d2),
        );
        let mask = |m| _mm256_movemask_pd(_mm256_castsi256_pd(m)) as u8;
        (
            invalid as u8,
            mask(_mm256_cmpeq_epi64(area2, zero)),
            mask(_mm256_cmpgt_epi64(area2, zero)),
        )
    };
    let (lo, hi) = (half(0), half(1));
    let invalid = bad_index | lo.0 | (hi.0 << 4);
    let degenerate = (lo.1 | (hi.1 << 4)) & !invalid;
    let positive = lo.2 | (hi.2 << 4);
    let negative = !positive & !degenerate & !invalid;
    let culled = ((positive & !invalid) & if cull_positive { 0xFF } else { 0 })
        | (negative & if cull_negative { 0xFF } else { 0 });
    Cull8 {
        invalid,
        degenerate,
        culled,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference's early verdict on triangle `tri`, as a [`Cull8`] bit.
    fn reference_cull(
        vertices: &[SnappedVertex],
        tris: &[[u32; 3]; 8],
        cull: crate::setup::CullMode,
        front: crate::setup::FrontFace,
    ) -> Cull8 {
        use crate::sample::SampleCount;
        use crate::setup::{PixelRect, Rejection, TriangleSetup};
        let mut out = Cull8::default();
        for (k, tri) in tris.iter().enumerate() {
            let v = tri.map(|i| vertices.get(i as usize).copied());
            let why = match v {
                [Some(a), Some(b), Some(c)] => {
                    // An all-covering target: the reference never stops at its bounding box.
                    let all = PixelRect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX);
                    TriangleSetup::from_snapped(&[a, b, c], cull, front, all, SampleCount::X1).err()
                }
                _ => Some(Rejection::OutOfRange),
            };
            match why {
                Some(Rejection::OutOfRange) => out.invalid |= 1 << k,
                Some(Rejection::Degenerate) => out.degenerate |= 1 << k,
                Some(Rejection::Culled) => out.culled |= 1 << k,
                _ => {}
            }
        }
        out
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]

        /// `cull8` at every level gives the reference's early rejections: indices out of range
        /// (up to `u32::MAX`), invalid vertices, zero and tiny areas, both windings, every cull
        /// mode.
        #[test]
        fn cull8_is_the_reference(
            coords in proptest::collection::vec(
                (-(1i32 << 22)..=(1 << 22), -(1i32 << 22)..=(1 << 22), 0u8..8), 1..40),
            picks in proptest::array::uniform24(0u32..48),
            far in proptest::array::uniform24(proptest::prelude::any::<u32>()),
            wild in 0u32..24,
        ) {
            use crate::setup::{CullMode, FrontFace};
            let n = coords.len();
            // Small coordinates (few distinct values) make repeated and collinear vertices common.
            let vertices: Vec<SnappedVertex> = coords
                .iter()
                .map(|&(x, y, kind)| match kind {
                    0 => SnappedVertex::default(),
                    1..=3 => SnappedVertex { x: x % 4, y: y % 3, z: 0.5, inv_w: 1.0 },
                    _ => SnappedVertex { x, y, z: 0.5, inv_w: 1.0 },
                })
                .collect();
            // Indices mostly in range, some just past the end, `wild` of them anywhere.
            let mut flat: Vec<u32> = picks.iter().map(|&p| p % (n as u32 + 2)).collect();
            for (i, f) in far.iter().enumerate().take(wild as usize) {
                flat[(i * 7) % 24] = *f;
            }
            let tris: [[u32; 3]; 8] = std::array::from_fn(|k| [flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]]);
            for cull in [CullMode::None, CullMode::Back, CullMode::Front] {
                for front in [FrontFace::CounterClockwise, FrontFace::Clockwise] {
                    let want = reference_cull(&vertices, &tris, cull, front);
                    let params = crate::setup_fast::SetupParams::new(
                        cull, front, crate::setup::PixelRect::new(0, 0, 1, 1),
                        crate::sample::SampleCount::X1);
                    let (cp, cn) = params.culls();
                    proptest::prop_assert_eq!(cull8_portable(&vertices, &tris, cp, cn), want);
                    proptest::prop_assert_eq!(cull8(Level::cpu(), &vertices, &tris, cp, cn), want);
                }
            }
        }
    }

    /// An empty vertex array: every triangle is invalid, at every level.
    #[test]
    fn cull8_without_vertices() {
        let tris = [[0, 0, 0]; 8];
        for level in Level::cpu().and_below() {
            let c = cull8(level, &[], &tris, true, false);
            assert_eq!(
                c,
                Cull8 {
                    invalid: 0xFF,
                    degenerate: 0,
                    culled: 0
                }
            );
        }
    }
}
