//! Run-time selected instruction sets: the crate's only `unsafe`.
//!
//! Two users. The 8-lane sampler of [`crate::batch`] runs as a [`Lanes`] task, compiled a
//! second time with AVX2 and FMA and picked at run time ([`run`]), with the texel and table
//! loads of its [`Isa`] as AVX2 gathers there; both copies perform the same IEEE operations, so
//! both give the same bits (FMA only where it is exact, see [`Isa::unorm8`]).
//!
//! And [`crate::fast::MipChain8`]:
//! The 8-lane filter in `fast.rs` is plain safe Rust over `[T; 8]` arrays, which LLVM
//! vectorizes, except for its texel fetches: loads at per-lane addresses, which portable Rust
//! can only write as scalar loads. The chain stores every row followed by a copy of its first
//! texel, so the two texels of a bilinear footprint's row are adjacent, and one 8-byte load
//! reads both: 16 loads per eight lanes and level. With AVX2 (detected at run time) they are
//! four `vpgatherdq` of four pairs each and four shuffles. Both fetchers read the same texels,
//! so both give the same bits; the tests compare them. `NYQUIST_SIMD=portable` forces the
//! portable fetcher, as it forces the rasterizer's portable loops.
#![allow(unsafe_code)]

/// Texel storage whose fetches need no bounds checks: `data.len() == mask + 2`, `mask + 1` a
/// power of two and `mask <= i32::MAX`, so that every index masked by `mask`, and the index
/// after it, lies inside `data`, and fits a gather's signed 32-bit index. Only [`Texels::new`]
/// makes one, which is what makes the fetches below sound.
#[derive(Clone, Debug)]
pub(crate) struct Texels {
    data: Vec<u32>,
    mask: u32,
}

impl Texels {
    /// Pads `data` with zeros to a power of two plus one texels; `None` beyond 2^31 + 1.
    pub(crate) fn new(mut data: Vec<u32>) -> Option<Self> {
        let pow2 = data.len().max(1).next_power_of_two();
        let mask = u32::try_from(pow2 - 1)
            .ok()
            .filter(|&m| m <= i32::MAX as u32)?;
        data.resize(pow2 + 1, 0);
        Some(Self { data, mask })
    }

    /// Every stored texel, padding included.
    pub(crate) fn as_slice(&self) -> &[u32] {
        &self.data
    }

    /// The texel at `i & mask`, as a fetch reads it.
    #[inline(always)]
    pub(crate) fn get(&self, i: u32) -> u32 {
        self.data[(i & self.mask) as usize]
    }
}

/// The texel pairs of eight lanes and two rows:
/// `out[2 r][k] = texels[p[r][k] & mask]` and `out[2 r + 1][k]` the texel after it.
pub(crate) trait Fetch: Copy {
    /// The fetches.
    fn pairs(self, texels: &Texels, p: &[[u32; 8]; 2]) -> [[u32; 8]; 4];
}

/// Scalar loads, on every target.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Portable;

impl Fetch for Portable {
    #[inline(always)]
    fn pairs(self, texels: &Texels, p: &[[u32; 8]; 2]) -> [[u32; 8]; 4] {
        let mut t = [[0u32; 8]; 4];
        for r in 0..2 {
            for k in 0..8 {
                let i = (p[r][k] & texels.mask) as usize;
                // One 8-byte load: `i + 1 <= mask + 1 < data.len()`.
                let pair = &texels.data[i..i + 2];
                t[2 * r][k] = pair[0];
                t[2 * r + 1][k] = pair[1];
            }
        }
        t
    }
}

/// AVX2 gathers. Only [`Avx2::detect`] makes one, after checking the CPU, which is what makes
/// its fetches sound.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// `Some` when this CPU has AVX2 and `NYQUIST_SIMD=portable` is not set.
    pub(crate) fn detect() -> Option<Self> {
        #[cfg(target_arch = "x86_64")]
        {
            let forced_portable = std::env::var("NYQUIST_SIMD").is_ok_and(|v| v == "portable");
            if std::is_x86_feature_detected!("avx2") && !forced_portable {
                return Some(Self(()));
            }
        }
        None
    }
}

impl Fetch for Avx2 {
    #[inline(always)]
    fn pairs(self, texels: &Texels, p: &[[u32; 8]; 2]) -> [[u32; 8]; 4] {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: `self` exists, so `detect` found AVX2 on this CPU; `texels` upholds the
            // `Texels` invariant, as every `Texels` does.
            unsafe { pairs_avx2(texels, p) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        Portable.pairs(texels, p)
    }
}

/// Per row: the eight indices masked, split into lanes (0, 1, 4, 5) and (2, 3, 6, 7), one
/// `vpgatherdq` of four texel pairs for each half, and two shuffles that take the pairs' first
/// and second texels back to lane order.
///
/// # Safety
/// AVX2 must be present.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn pairs_avx2(texels: &Texels, p: &[[u32; 8]; 2]) -> [[u32; 8]; 4] {
    use std::arch::x86_64::{
        __m256i, _mm256_and_si256, _mm256_castps_si256, _mm256_castsi256_ps,
        _mm256_castsi256_si128, _mm256_extracti128_si256, _mm256_i32gather_epi64,
        _mm256_loadu_si256, _mm256_permute4x64_epi64, _mm256_set1_epi32, _mm256_shuffle_ps,
        _mm256_storeu_si256,
    };
    let mask = _mm256_set1_epi32(texels.mask as i32);
    let base = texels.data.as_ptr().cast::<i64>();
    let mut out = [[0u32; 8]; 4];
    for r in 0..2 {
        // SAFETY: `p[r]` and the `out` rows are 8 u32 (32 bytes) each, valid for an unaligned
        // load and store. Every masked index `i` is in `0..=mask`, non-negative as an i32
        // (`mask <= i32::MAX`), and a gather reads the 8 bytes at `base + 4 i`, that is
        // texels `i` and `i + 1 <= mask + 1 < data.len()`: inside the slice.
        unsafe {
            let i = _mm256_and_si256(_mm256_loadu_si256(p[r].as_ptr().cast::<__m256i>()), mask);
            // Index qwords (0, 2, 1, 3): lanes 0, 1, 4, 5 low, 2, 3, 6, 7 high.
            let i = _mm256_permute4x64_epi64::<0b11_01_10_00>(i);
            let lo =
                _mm256_castsi256_ps(_mm256_i32gather_epi64::<4>(base, _mm256_castsi256_si128(i)));
            let hi = _mm256_castsi256_ps(_mm256_i32gather_epi64::<4>(
                base,
                _mm256_extracti128_si256::<1>(i),
            ));
            // Per 128-bit half, (lo[0], lo[2], hi[0], hi[2]): lanes 0-3 low, 4-7 high.
            let left = _mm256_castps_si256(_mm256_shuffle_ps::<0b10_00_10_00>(lo, hi));
            let right = _mm256_castps_si256(_mm256_shuffle_ps::<0b11_01_11_01>(lo, hi));
            _mm256_storeu_si256(out[2 * r].as_mut_ptr().cast::<__m256i>(), left);
            _mm256_storeu_si256(out[2 * r + 1].as_mut_ptr().cast::<__m256i>(), right);
        }
    }
    out
}

/// A task on eight lanes that [`run`] compiles once per instruction set: `run` and everything
/// it calls on the hot path is `#[inline(always)]`, so that the whole body lands in the
/// `#[target_feature]` copy.
pub(crate) trait Lanes {
    /// What the task returns.
    type Output;
    /// The task, with the loads of `isa`.
    fn run<I: Isa>(self, isa: I) -> Self::Output;
}

/// What differs between the instruction sets of a [`Lanes`] task: loads at eight addresses,
/// and the one conversion with a cheaper exact form under FMA.
pub(crate) trait Isa: Copy {
    /// `texels[min(i, len - 1)]` of each lane, as a little-endian u32 (`texels` not empty).
    fn gather(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [u32; 8];
    /// `texels[j]` and `texels[j + 1]` of each lane, `j = min(i, len - 2)` (`texels` holding
    /// at least two): the two texels of a footprint's row.
    fn gather_pairs(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2];
    /// `table[i & 0xff]` of each lane.
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8];
    /// `c / 255` of each lane (`c` in 0..=255), correctly rounded: the 8-bit unorm decode.
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8];
}

impl Isa for Portable {
    #[inline(always)]
    fn gather(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [u32; 8] {
        let last = texels.len().saturating_sub(1);
        i.map(|i| u32::from_le_bytes(texels[(i as usize).min(last)]))
    }

    #[inline(always)]
    fn gather_pairs(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
        let last = texels.len().saturating_sub(2);
        let at = |i: u32, n: usize| u32::from_le_bytes(texels[(i as usize).min(last) + n]);
        [i.map(|i| at(i, 0)), i.map(|i| at(i, 1))]
    }

    #[inline(always)]
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8] {
        i.map(|i| table[(i & 0xff) as usize])
    }

    #[inline(always)]
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8] {
        c.map(|c| c as f32 / 255.0)
    }
}

/// AVX2 and FMA. Only `run_avx2_fma` makes one, which its callers reach after checking the
/// CPU: that is what makes its gathers sound.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2Fma(());

#[cfg(target_arch = "x86_64")]
impl Isa for Avx2Fma {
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
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8] {
        // SAFETY: `self` exists, so AVX2 is on this CPU.
        unsafe { lookup_avx2(table, i) }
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
}

/// Eight texels by `vpgatherdd`, indices clamped to the slice first.
///
/// # Safety
/// AVX2 must be present, and `texels` must be non-empty with at most `i32::MAX` elements.
#[cfg(target_arch = "x86_64")]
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

/// Eight texel pairs by two `vpgatherdq` of four (lanes 0, 1, 4, 5 and 2, 3, 6, 7), indices
/// clamped to the slice first, and two shuffles that take the pairs' first and second texels
/// back to lane order.
///
/// # Safety
/// AVX2 must be present, and `texels` must have at least 2 and at most `i32::MAX` elements.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn pairs_of_texels_avx2(texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
    use std::arch::x86_64::{
        __m256i, _mm256_castps_si256, _mm256_castsi256_ps, _mm256_castsi256_si128,
        _mm256_extracti128_si256, _mm256_i32gather_epi64, _mm256_loadu_si256, _mm256_min_epu32,
        _mm256_permute4x64_epi64, _mm256_set1_epi32, _mm256_shuffle_ps, _mm256_storeu_si256,
    };
    let last = _mm256_set1_epi32((texels.len() - 2) as i32);
    let base = texels.as_ptr().cast::<i64>();
    let mut out = [[0u32; 8]; 2];
    // SAFETY: `i` and the `out` rows are 32 bytes each, valid for an unaligned load and store.
    // Every index is clamped to `len - 2 < i32::MAX`, so it is non-negative as an i32 and a
    // gather reads the 8 bytes at `base + 4 j`, texels `j` and `j + 1 <= len - 1`: inside the
    // slice.
    unsafe {
        let j = _mm256_min_epu32(_mm256_loadu_si256(i.as_ptr().cast::<__m256i>()), last);
        // Index qwords (0, 2, 1, 3): lanes 0, 1, 4, 5 low, 2, 3, 6, 7 high.
        let j = _mm256_permute4x64_epi64::<0b11_01_10_00>(j);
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

/// Eight table entries by `vgatherdps`, indices masked to the table first.
///
/// # Safety
/// AVX2 must be present.
#[cfg(target_arch = "x86_64")]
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

/// Whether [`run`] picks the AVX2 copy: the CPU has AVX2 and FMA, and `NYQUIST_SIMD` is not
/// `portable` (read once).
fn avx2_fma() -> bool {
    static LEVEL: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            let forced_portable = std::env::var("NYQUIST_SIMD").is_ok_and(|v| v == "portable");
            std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
                && !forced_portable
        }
        #[cfg(not(target_arch = "x86_64"))]
        false
    })
}

/// Runs `task` with the best instruction set this CPU has.
#[inline]
pub(crate) fn run<L: Lanes>(task: L) -> L::Output {
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: `avx2_fma` confirmed AVX2 and FMA on this CPU.
        return unsafe { run_avx2_fma(task) };
    }
    task.run(Portable)
}

/// `task` compiled with AVX2 and FMA.
///
/// # Safety
/// AVX2 and FMA must be present.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2_fma<L: Lanes>(task: L) -> L::Output {
    task.run(Avx2Fma(()))
}

/// `task` with every instruction set this CPU has, for the tests that compare them.
#[cfg(test)]
pub(crate) fn run_each<L: Lanes + Clone>(task: L) -> Vec<L::Output> {
    let mut out = vec![task.clone().run(Portable)];
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        // SAFETY: AVX2 and FMA were just detected.
        out.push(unsafe { run_avx2_fma(task) });
    }
    out
}

/// The 16-lane fetches and loads of `fast/x16.rs`, for callers compiled with AVX-512F.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512 {
    use super::Texels;
    use core::arch::x86_64::{
        __m512, __m512i, _mm512_and_si512, _mm512_castsi512_si256, _mm512_extracti64x4_epi64,
        _mm512_i32gather_epi64, _mm512_loadu_ps, _mm512_loadu_si512, _mm512_permutex2var_epi32,
        _mm512_set1_epi32, _mm512_setr_epi32,
    };

    /// Sixteen `i32` from memory.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn load_i32(a: &[i32; 16]) -> __m512i {
        // SAFETY: `a` is 64 readable bytes; the load is unaligned.
        unsafe { _mm512_loadu_si512(a.as_ptr().cast()) }
    }

    /// Sixteen `f32` from memory.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn load_f32(a: &[f32; 16]) -> __m512 {
        // SAFETY: `a` is 64 readable bytes; the load is unaligned.
        unsafe { _mm512_loadu_ps(a.as_ptr()) }
    }

    /// The texel pairs of sixteen lanes and two rows, as [`super::Fetch::pairs`] gives them
    /// for eight: `out[2 r]` lane `k` is `texels[p[r][k] & mask]`, `out[2 r + 1]` the texel
    /// after it. Per row, two `vpgatherdq` of eight pairs (lanes 0-7 and 8-15), and two
    /// two-source permutes that take the pairs' first and second texels to lane order.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn pairs16(texels: &Texels, p: [__m512i; 2]) -> [__m512i; 4] {
        let mask = _mm512_set1_epi32(texels.mask as i32);
        let base = texels.data.as_ptr().cast::<i64>();
        let first = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
        let second = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
        let mut out = [p[0]; 4];
        for r in 0..2 {
            let i = _mm512_and_si512(p[r], mask);
            // SAFETY: every masked index `i` is in `0..=mask`, non-negative as an i32
            // (`mask <= i32::MAX`), and a gather reads the 8 bytes at `base + 4 i`, texels `i`
            // and `i + 1 <= mask + 1 < data.len()`: inside the slice (the `Texels` invariant).
            let (lo, hi) = unsafe {
                (
                    _mm512_i32gather_epi64::<4>(_mm512_castsi512_si256(i), base),
                    _mm512_i32gather_epi64::<4>(_mm512_extracti64x4_epi64::<1>(i), base),
                )
            };
            out[2 * r] = _mm512_permutex2var_epi32(lo, first, hi);
            out[2 * r + 1] = _mm512_permutex2var_epi32(lo, second, hi);
        }
        out
    }

    /// [`crate::fast::MipChain8::sample_trilinear16_rgb`] on lanes from memory, or `None`
    /// without AVX-512F: for the tests, which compare it with the scalar sample.
    #[cfg(test)]
    pub(crate) fn trilinear16_rgb(
        chain: &crate::fast::MipChain8,
        u: &[f32; 16],
        v: &[f32; 16],
        lambda: &[f32; 16],
    ) -> Option<[[f32; 16]; 3]> {
        #[target_feature(enable = "avx512f")]
        fn run(
            chain: &crate::fast::MipChain8,
            u: &[f32; 16],
            v: &[f32; 16],
            lambda: &[f32; 16],
        ) -> [[f32; 16]; 3] {
            let c = chain.sample_trilinear16_rgb(load_f32(u), load_f32(v), load_f32(lambda));
            let mut out = [[0.0f32; 16]; 3];
            for (o, c) in out.iter_mut().zip(c) {
                // SAFETY: `o` is 64 writable bytes; the store is unaligned.
                unsafe { core::arch::x86_64::_mm512_storeu_ps(o.as_mut_ptr(), c) };
            }
            out
        }
        // SAFETY: AVX-512F was just detected.
        std::is_x86_feature_detected!("avx512f").then(|| unsafe { run(chain, u, v, lambda) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both fetchers read the same pairs, for indices anywhere in a u32 (masked), the last
    /// index included (its pair reaches the padding).
    #[test]
    fn fetchers_agree() {
        for len in [1usize, 2, 5, 4096, 5000] {
            let data: Vec<u32> = (0..len as u32)
                .map(|i| i.wrapping_mul(0x9e37_79b9))
                .collect();
            let texels = Texels::new(data).unwrap();
            assert!(
                texels.as_slice().len() > len && (texels.mask as usize) + 2 == texels.data.len()
            );
            let mut seed = 0x1234_5678u32;
            for round in 0..200 {
                let mut p: [[u32; 8]; 2] = std::array::from_fn(|_| {
                    std::array::from_fn(|_| {
                        seed ^= seed << 13;
                        seed ^= seed >> 17;
                        seed ^= seed << 5;
                        seed
                    })
                });
                if round == 0 {
                    p[1] = [
                        texels.mask,
                        u32::MAX,
                        0,
                        1,
                        i32::MAX as u32,
                        2,
                        3,
                        texels.mask.saturating_sub(1),
                    ];
                }
                let want: [[u32; 8]; 4] = std::array::from_fn(|j| {
                    std::array::from_fn(|k| {
                        texels.data[(p[j / 2][k] & texels.mask) as usize + j % 2]
                    })
                });
                assert_eq!(Portable.pairs(&texels, &p), want);
                if let Some(avx2) = Avx2::detect() {
                    assert_eq!(avx2.pairs(&texels, &p), want);
                }
            }
        }
    }

    /// The FMA decode of 8-bit unorm channels is the division, for every code; the gathers
    /// read what indexing reads, clamped indices included.
    #[test]
    fn isas_agree() {
        let codes: Vec<[u32; 8]> = (0..32u32)
            .map(|j| std::array::from_fn(|k| 8 * j + k as u32))
            .collect();
        let table: [f32; 256] = std::array::from_fn(|i| i as f32 * 0.37 - 9.0);
        let texels: Vec<[u8; 4]> = (0..77u32)
            .map(|i| i.wrapping_mul(0x9e37_79b9).to_le_bytes())
            .collect();
        let idx = [0, 1, 76, 77, u32::MAX, i32::MAX as u32, 40, 3];
        let want_texels = idx.map(|i| u32::from_le_bytes(texels[(i as usize).min(76)]));
        let want_pairs =
            [0, 1].map(|n| idx.map(|i| u32::from_le_bytes(texels[(i as usize).min(75) + n])));
        #[derive(Clone)]
        struct All<'a>(&'a [[u32; 8]], &'a [f32; 256], &'a [[u8; 4]], [u32; 8]);
        impl Lanes for All<'_> {
            type Output = (Vec<[f32; 8]>, Vec<[f32; 8]>, [u32; 8], [[u32; 8]; 2]);
            fn run<I: Isa>(self, isa: I) -> Self::Output {
                let unorm = self.0.iter().map(|c| isa.unorm8(c)).collect();
                let table = self
                    .0
                    .iter()
                    .map(|c| isa.lookup(self.1, &c.map(|c| c + 512)))
                    .collect();
                let pairs = isa.gather_pairs(self.2, &self.3);
                (unorm, table, isa.gather(self.2, &self.3), pairs)
            }
        }
        for (unorm, looked_up, gathered, pairs) in run_each(All(&codes, &table, &texels, idx)) {
            for (got, c) in unorm.iter().zip(&codes) {
                assert_eq!(
                    got.map(f32::to_bits),
                    c.map(|c| (c as f32 / 255.0).to_bits())
                );
            }
            for (got, c) in looked_up.iter().zip(&codes) {
                assert_eq!(*got, c.map(|c| table[c as usize]));
            }
            assert_eq!(gathered, want_texels);
            assert_eq!(pairs, want_pairs);
        }
    }

    /// Beyond 2^31 texels, no storage (a gather's index is signed).
    #[test]
    fn storage_is_bounded() {
        assert_eq!(Texels::new(Vec::new()).unwrap().as_slice().len(), 2);
        assert_eq!(
            Texels::new(vec![7; 3]).unwrap().as_slice(),
            &[7, 7, 7, 0, 0]
        );
    }
}
