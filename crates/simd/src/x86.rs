//! x86-64: the AVX2 and AVX-512 tokens and the intrinsics behind their operations.
//!
//! Every `unsafe` block here rests on one of two facts, stated at the block: an [`Avx2`]
//! exists, so the CPU has AVX2, FMA and F16C ([`Level::avx2`] is its one constructor); and every
//! address a gather reads was clamped or masked into the slice it came from first. An
//! [`Avx512`] ([`Level::avx512`]) implies an `Avx2`, whose gathers it uses.

use crate::{Isa, Level, Portable, SnappedVertex};

/// Proof that this CPU has AVX2, FMA and F16C: [`Level::avx2`] makes one at AVX2 and above.
/// As an [`Isa`], its gathers are `vpgatherdd`, `vpgatherdq` and `vgatherdps`, and its half
/// decode `vcvtph2ps`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Avx2(pub(crate) ());

impl Isa for Avx2 {
    #[inline(always)]
    fn level(self) -> Level {
        Level::AVX2
    }

    #[inline(always)]
    fn gather(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [u32; 8] {
        // A gather's index is a signed i32: beyond 2^31 texels, scalar loads.
        if texels.len() > i32::MAX as usize {
            return Portable.gather(texels, i);
        }
        // SAFETY: `self` exists, so AVX2 is on this CPU; the length was just checked.
        unsafe { gather_avx2(texels, i) }
    }

    #[inline(always)]
    fn gather_pairs(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
        if texels.len() < 2 || texels.len() > i32::MAX as usize {
            return Portable.gather_pairs(texels, i);
        }
        // SAFETY: `self` exists, so AVX2 is on this CPU; the length was just checked.
        unsafe { pairs_of_texels_avx2(texels, i) }
    }

    #[inline(always)]
    fn gather_halves(self, texels: &[[u16; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
        // The gather's offsets count bytes, 8 per texel, in a signed i32.
        if texels.is_empty() || texels.len() > 1 << 30 {
            return Portable.gather_halves(texels, i);
        }
        // SAFETY: `self` exists, so AVX2 is on this CPU; the length was just checked.
        unsafe { halves_avx2(texels, i) }
    }

    #[inline(always)]
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8] {
        // SAFETY: `self` exists, so AVX2 is on this CPU.
        unsafe { lookup_avx2(table, i) }
    }

    #[inline(always)]
    fn rgb_of_texels(self, texels: &[[f32; 4]], i: &[u32; 8]) -> [[f32; 8]; 3] {
        assert!(!texels.is_empty(), "rgb_of_texels: no texels");
        // SAFETY: `self` exists, so AVX2 is on this CPU; the slice is not empty.
        unsafe { rgb_of_texels_avx2(texels, i) }
    }

    #[inline(always)]
    fn gather_xy(self, vertices: &[SnappedVertex], i: &[u32; 8]) -> [[i32; 8]; 2] {
        // The gather's offsets count bytes, 16 per vertex, in a signed i32.
        if vertices.is_empty() || vertices.len() > 1 << 29 {
            return Portable.gather_xy(vertices, i);
        }
        // SAFETY: `self` exists, so AVX2 is on this CPU; the length was just checked.
        unsafe { gather_xy_avx2(vertices, i) }
    }

    #[inline(always)]
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8] {
        // q = c (1/255) is within an ulp of c / 255; the residual c - 255 q is exact under
        // FMA, and one correction step rounds to the quotient (exhaustively tested: the same
        // bits as the division for every c in 0..=255).
        const R: f32 = 1.0 / 255.0;
        c.map(|c| {
            let c = c as f32;
            let q = c * R;
            let r = (-q).mul_add(255.0, c);
            r.mul_add(R, q)
        })
    }

    #[inline(always)]
    fn f16_to_f32(self, h: &[u32; 8]) -> [f32; 8] {
        // SAFETY: `self` exists, so AVX2 and F16C are on this CPU.
        unsafe { halves_to_f32_avx2(h) }
    }
}

/// Proof that this CPU has AVX-512F besides AVX2 and FMA: [`Level::avx512`] makes one. As an
/// [`Isa`] (the one [`crate::dispatch_wide`] passes), its lanes are 16 and its gathers those of
/// [`Avx2`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Avx512(pub(crate) ());

impl Avx512 {
    /// The AVX2 token this one implies.
    #[inline(always)]
    pub fn avx2(self) -> Avx2 {
        Avx2(())
    }
}

impl Isa for Avx512 {
    #[inline(always)]
    fn level(self) -> Level {
        Level::AVX512
    }

    #[inline(always)]
    fn lanes(self) -> usize {
        16
    }

    #[inline(always)]
    fn gather(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [u32; 8] {
        self.avx2().gather(texels, i)
    }

    #[inline(always)]
    fn gather_pairs(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
        self.avx2().gather_pairs(texels, i)
    }

    #[inline(always)]
    fn gather_halves(self, texels: &[[u16; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
        self.avx2().gather_halves(texels, i)
    }

    #[inline(always)]
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8] {
        self.avx2().lookup(table, i)
    }

    #[inline(always)]
    fn rgb_of_texels(self, texels: &[[f32; 4]], i: &[u32; 8]) -> [[f32; 8]; 3] {
        self.avx2().rgb_of_texels(texels, i)
    }

    #[inline(always)]
    fn gather_xy(self, vertices: &[SnappedVertex], i: &[u32; 8]) -> [[i32; 8]; 2] {
        self.avx2().gather_xy(vertices, i)
    }

    #[inline(always)]
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8] {
        self.avx2().unorm8(c)
    }

    #[inline(always)]
    fn f16_to_f32(self, h: &[u32; 8]) -> [f32; 8] {
        self.avx2().f16_to_f32(h)
    }
}

/// Eight texels by `vpgatherdd`, indices clamped to the slice first.
///
/// # Safety
/// AVX2 must be present, and `texels` must be non-empty with at most `i32::MAX` elements.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn gather_avx2(texels: &[[u8; 4]], i: &[u32; 8]) -> [u32; 8] {
    use std::arch::x86_64::{
        __m256i, _mm256_i32gather_epi32, _mm256_loadu_si256, _mm256_min_epu32, _mm256_set1_epi32,
        _mm256_storeu_si256,
    };
    let last = _mm256_set1_epi32(texels.len().saturating_sub(1) as i32);
    let mut out = [0u32; 8];
    // SAFETY: `i` and `out` are 32 bytes each, valid for an unaligned load and store. Every
    // index is clamped to `len - 1 <= i32::MAX - 1`, so it is non-negative as an i32 and the
    // gather reads the 4 bytes of texel `min(i, len - 1)`: inside the non-empty slice.
    unsafe {
        let i = _mm256_min_epu32(_mm256_loadu_si256(i.as_ptr().cast::<__m256i>()), last);
        let t = _mm256_i32gather_epi32::<4>(texels.as_ptr().cast::<i32>(), i);
        _mm256_storeu_si256(out.as_mut_ptr().cast::<__m256i>(), t);
    }
    out
}

/// The RGB of eight float RGBA texels, indices clamped to the slice: one 16-byte load per
/// texel (lanes `k` and `k + 4` in the two halves of one register) and a 4 x 4 transpose in
/// each half. No gather: on the AMD cores a `vgatherdps` of eight costs several times the
/// eight loads.
///
/// # Safety
/// AVX2 must be present, and `texels` must not be empty.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn rgb_of_texels_avx2(texels: &[[f32; 4]], i: &[u32; 8]) -> [[f32; 8]; 3] {
    use std::arch::x86_64::{
        _mm_loadu_ps, _mm256_castps128_ps256, _mm256_insertf128_ps, _mm256_shuffle_ps,
        _mm256_storeu_ps, _mm256_unpackhi_ps, _mm256_unpacklo_ps,
    };
    let last = texels.len() - 1;
    let at = |k: usize| texels[(i[k] as usize).min(last)].as_ptr();
    let mut out = [[0.0f32; 8]; 3];
    // SAFETY: every pointer is to a `[f32; 4]` of the slice (the index clamped to it), valid
    // for a 16-byte unaligned load; `out`'s rows are 32 bytes, valid for unaligned stores.
    unsafe {
        let row = |k: usize| {
            _mm256_insertf128_ps::<1>(
                _mm256_castps128_ps256(_mm_loadu_ps(at(k))),
                _mm_loadu_ps(at(k + 4)),
            )
        };
        // Rows: texel (r, g, b, a) of lanes k | k + 4.
        let (t0, t1, t2, t3) = (row(0), row(1), row(2), row(3));
        let lo01 = _mm256_unpacklo_ps(t0, t1); // r0 r1 g0 g1
        let lo23 = _mm256_unpacklo_ps(t2, t3); // r2 r3 g2 g3
        let hi01 = _mm256_unpackhi_ps(t0, t1); // b0 b1 a0 a1
        let hi23 = _mm256_unpackhi_ps(t2, t3); // b2 b3 a2 a3
        let r = _mm256_shuffle_ps::<0b01_00_01_00>(lo01, lo23);
        let g = _mm256_shuffle_ps::<0b11_10_11_10>(lo01, lo23);
        let b = _mm256_shuffle_ps::<0b01_00_01_00>(hi01, hi23);
        _mm256_storeu_ps(out[0].as_mut_ptr(), r);
        _mm256_storeu_ps(out[1].as_mut_ptr(), g);
        _mm256_storeu_ps(out[2].as_mut_ptr(), b);
    }
    out
}

/// Eight texel pairs by [`words_avx2`], indices clamped to the slice first: texels `j` and
/// `j + 1` are the 8-byte word at `4 j` bytes.
///
/// # Safety
/// AVX2 must be present, and `texels` must have at least 2 and at most `i32::MAX` elements.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn pairs_of_texels_avx2(texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
    use std::arch::x86_64::{__m256i, _mm256_loadu_si256, _mm256_min_epu32, _mm256_set1_epi32};
    let last = _mm256_set1_epi32((texels.len() - 2) as i32);
    // SAFETY: `i` is 32 bytes, valid for an unaligned load. Every index is clamped to
    // `len - 2 < i32::MAX`, so it is non-negative as an i32, and the word at `4 j` bytes holds
    // texels `j` and `j + 1 <= len - 1`: inside the slice.
    unsafe {
        let j = _mm256_min_epu32(_mm256_loadu_si256(i.as_ptr().cast::<__m256i>()), last);
        words_avx2(texels.as_ptr().cast::<i64>(), j).map(|w| w.map(|w| w as u32))
    }
}

/// The two 32-bit halves of the eight 8-byte words at `4 j` bytes from `base` (each lane of
/// `j` a non-negative i32, scaled in 64-bit address arithmetic), by two
/// `vpgatherdq` of four (lanes 0, 1, 4, 5 and 2, 3, 6, 7) and two shuffles that take the
/// words' low and high halves back to lane order.
///
/// # Safety
/// AVX2 must be present, and each of the eight words must lie inside one Rust object.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn words_avx2(base: *const i64, j: std::arch::x86_64::__m256i) -> [[i32; 8]; 2] {
    use std::arch::x86_64::{
        __m256i, _mm256_castps_si256, _mm256_castsi256_ps, _mm256_castsi256_si128,
        _mm256_extracti128_si256, _mm256_i32gather_epi64, _mm256_permute4x64_epi64,
        _mm256_shuffle_ps, _mm256_storeu_si256,
    };
    let mut out = [[0i32; 8]; 2];
    // Index qwords (0, 2, 1, 3): lanes 0, 1, 4, 5 low, 2, 3, 6, 7 high.
    let j = _mm256_permute4x64_epi64::<0b11_01_10_00>(j);
    // SAFETY: the caller vouches for the eight words; the `out` rows are 32 bytes each, valid
    // for an unaligned store.
    unsafe {
        let lo = _mm256_castsi256_ps(_mm256_i32gather_epi64::<4>(base, _mm256_castsi256_si128(j)));
        let hi = _mm256_castsi256_ps(_mm256_i32gather_epi64::<4>(
            base,
            _mm256_extracti128_si256::<1>(j),
        ));
        // Per 128-bit half, (lo[0], lo[2], hi[0], hi[2]): lanes 0-3 low, 4-7 high.
        let first = _mm256_castps_si256(_mm256_shuffle_ps::<0b10_00_10_00>(lo, hi));
        let second = _mm256_castps_si256(_mm256_shuffle_ps::<0b11_01_11_01>(lo, hi));
        _mm256_storeu_si256(out[0].as_mut_ptr().cast::<__m256i>(), first);
        _mm256_storeu_si256(out[1].as_mut_ptr().cast::<__m256i>(), second);
    }
    out
}

/// Eight 8-byte texels by [`words_avx2`], indices clamped to the slice first: texel `j` is the
/// 8-byte word at `4 (2 j)` bytes.
///
/// # Safety
/// AVX2 must be present, and `texels` must have between 1 and 2^30 elements.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn halves_avx2(texels: &[[u16; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
    use std::arch::x86_64::{
        __m256i, _mm256_loadu_si256, _mm256_min_epu32, _mm256_set1_epi32, _mm256_slli_epi32,
    };
    let last = _mm256_set1_epi32((texels.len() - 1) as i32);
    // SAFETY: `i` is 32 bytes, valid for an unaligned load. Every index is clamped to
    // `len - 1 < 2^30`, so `2 j` is a non-negative i32, and the word at `4 (2 j)` bytes is
    // texel `j`, inside the slice.
    unsafe {
        let j = _mm256_min_epu32(_mm256_loadu_si256(i.as_ptr().cast::<__m256i>()), last);
        words_avx2(texels.as_ptr().cast::<i64>(), _mm256_slli_epi32::<1>(j))
            .map(|w| w.map(|w| w as u32))
    }
}

/// Eight table entries by `vgatherdps`, indices masked to the table first.
///
/// # Safety
/// AVX2 must be present.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn lookup_avx2(table: &[f32; 256], i: &[u32; 8]) -> [f32; 8] {
    use std::arch::x86_64::{
        __m256i, _mm256_and_si256, _mm256_i32gather_ps, _mm256_loadu_si256, _mm256_set1_epi32,
        _mm256_storeu_ps,
    };
    let mut out = [0.0f32; 8];
    // SAFETY: `i` and `out` are 32 bytes each, valid for an unaligned load and store; every
    // masked index is in 0..=255, an entry of the table.
    unsafe {
        let i = _mm256_and_si256(
            _mm256_loadu_si256(i.as_ptr().cast::<__m256i>()),
            _mm256_set1_epi32(0xff),
        );
        let t = _mm256_i32gather_ps::<4>(table.as_ptr(), i);
        _mm256_storeu_ps(out.as_mut_ptr(), t);
    }
    out
}

/// The `(x, y)` words of eight vertices by [`words_avx2`], indices clamped to the slice
/// first: vertex `j`'s `x` and `y` are the 8-byte word at `16 j` bytes.
///
/// # Safety
/// AVX2 must be present, and `vertices` must have between 1 and 2^29 elements.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn gather_xy_avx2(vertices: &[SnappedVertex], i: &[u32; 8]) -> [[i32; 8]; 2] {
    use std::arch::x86_64::{
        __m256i, _mm256_loadu_si256, _mm256_min_epu32, _mm256_set1_epi32, _mm256_slli_epi32,
    };
    let last = _mm256_set1_epi32((vertices.len() - 1) as i32);
    // SAFETY: `i` is 32 bytes, valid for an unaligned load. Every index is clamped to
    // `len - 1 < 2^29`, so `4 j` is a non-negative i32, and the word at `4 (4 j)` bytes is the
    // `x` and `y` of vertex `j`, the first two fields of the 16-byte
    // `repr(C)` record: inside the slice.
    unsafe {
        let j = _mm256_min_epu32(_mm256_loadu_si256(i.as_ptr().cast::<__m256i>()), last);
        words_avx2(vertices.as_ptr().cast::<i64>(), _mm256_slli_epi32::<2>(j))
    }
}

/// Eight binary16 (the low halves of the lanes) by `vcvtph2ps`: the lanes packed to 16 bits
/// (`vpackusdw` of the masked lanes, then qwords 0 and 2 together) and converted, which is
/// exact and quiets a NaN keeping its payload, as the portable decode does.
///
/// # Safety
/// AVX2 and F16C must be present.
#[target_feature(enable = "avx2,f16c")]
#[inline]
unsafe fn halves_to_f32_avx2(h: &[u32; 8]) -> [f32; 8] {
    use std::arch::x86_64::{
        __m256i, _mm256_and_si256, _mm256_castsi256_si128, _mm256_cvtph_ps, _mm256_loadu_si256,
        _mm256_packus_epi32, _mm256_permute4x64_epi64, _mm256_set1_epi32, _mm256_storeu_ps,
    };
    let mut out = [0.0f32; 8];
    // SAFETY: `h` and `out` are 32 bytes each, valid for an unaligned load and store.
    unsafe {
        let v = _mm256_and_si256(
            _mm256_loadu_si256(h.as_ptr().cast::<__m256i>()),
            _mm256_set1_epi32(0xffff),
        );
        // Per 128-bit half: lanes 0-3 (4-7) as u16, twice; qwords 0 and 2 are lanes 0-7.
        let packed = _mm256_permute4x64_epi64::<0b11_01_10_00>(_mm256_packus_epi32(v, v));
        _mm256_storeu_ps(
            out.as_mut_ptr(),
            _mm256_cvtph_ps(_mm256_castsi256_si128(packed)),
        );
    }
    out
}
