//! Run-time selection of the instruction set for the coverage loops.
//!
//! The loops themselves are plain safe Rust over fixed 8-lane arrays, written so that LLVM
//! vectorizes them; this module compiles the same code a second time with AVX2 enabled and picks
//! it when the CPU has AVX2. It holds the crate's `unsafe` but for the 16-lane coverage of
//! `wide.rs`: the call into the AVX2 copy, after the run-time check; the 8-record gather; and
//! the streaming stores that write large frames. No fused multiply-add is used anywhere (Rust never contracts `a * b + c`), so both
//! copies produce the same bits; the tests check it.
#![allow(unsafe_code)]

use crate::setup::SnappedVertex;

/// An instruction-set level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Level {
    /// Whatever the compile target guarantees (SSE2 on x86-64).
    Portable,
    /// AVX2, detected at run time.
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Level {
    /// The best level this CPU supports. `NYQUIST_SIMD=portable` forces the portable loops.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
                && !forced_portable()
            {
                return Self::Avx2;
            }
        }
        Self::Portable
    }
}

fn forced_portable() -> bool {
    static FORCED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *FORCED.get_or_init(|| std::env::var("NYQUIST_SIMD").is_ok_and(|v| v == "portable"))
}

/// A unit of work compiled once per instruction-set level. Implementations mark `run` (and
/// everything it calls on the hot path) `#[inline(always)]`, so the whole body lands inside the
/// `#[target_feature]` copy.
pub(crate) trait Kernel {
    fn run(self);
}

/// Run `k` with the instruction set of `level`: the AVX2 copy compiles `k.run()` (and
/// everything it inlines: the coverage loops, the depth test and the caller's fragment stage)
/// with AVX2 and FMA enabled. Fused multiply-adds change no result: Rust never contracts
/// `a * b + c`, and an explicit `mul_add` is correctly rounded with or without FMA.
#[inline(always)]
pub(crate) fn run_at<K: Kernel>(level: Level, k: K) {
    match level {
        Level::Portable => k.run(),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Level::Avx2` is only produced by `Level::detect` after
        // `is_x86_feature_detected!` confirmed AVX2 and FMA on this CPU.
        Level::Avx2 => unsafe { run_avx2(k) },
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2<K: Kernel>(k: K) {
    k.run();
}

/// Frames at least this large (in bytes) are written with streaming stores: they exceed the
/// caches, and nothing reads them back before the frame ends.
pub(crate) const STREAM_MIN_BYTES: usize = 2 << 20;

/// Copy `src` into `dst` with non-temporal (streaming) stores where the CPU has them: the
/// bytes go to memory without first reading the destination's cache lines, and without
/// evicting the band being worked on. Call [`stream_fence`] before another thread may read
/// `dst`. Elsewhere, a plain copy.
///
/// # Panics
/// If the lengths differ.
#[inline]
pub(crate) fn stream_copy<T: Copy>(src: &[T], dst: &mut [T]) {
    assert_eq!(src.len(), dst.len(), "stream_copy lengths");
    #[cfg(target_arch = "x86_64")]
    {
        let bytes = std::mem::size_of_val(src);
        // SAFETY: `src` and `dst` are distinct slices (one shared, one exclusive) of `bytes`
        // bytes each; `T: Copy`, so copying its bytes is a valid copy of the values.
        unsafe { stream_copy_sse2(src.as_ptr().cast(), dst.as_mut_ptr().cast(), bytes) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    dst.copy_from_slice(src);
}

/// Order every earlier [`stream_copy`] before the stores that follow (and so before the
/// synchronization that hands the frame to another thread).
#[inline]
pub(crate) fn stream_fence() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE2 (and so `sfence`) is part of the x86-64 baseline.
    unsafe {
        std::arch::x86_64::_mm_sfence();
    }
}

/// `n` bytes from `src` to `dst`: plain copies up to `dst`'s first 16-byte boundary and after
/// its last, 16-byte streaming stores (SSE2, in every x86-64) between.
///
/// # Safety
/// `src` must be valid for reading and `dst` for writing `n` bytes, and they must not overlap.
#[cfg(target_arch = "x86_64")]
#[inline]
unsafe fn stream_copy_sse2(src: *const u8, dst: *mut u8, n: usize) {
    use std::arch::x86_64::{__m128i, _mm_loadu_si128, _mm_stream_si128};
    let head = dst.align_offset(16).min(n);
    // SAFETY: every range below lies within the first `n` bytes of `src` and `dst` (the
    // caller's contract); the streamed addresses `dst + i` are 16-byte aligned, as
    // `_mm_stream_si128` requires, because `head` aligns `dst` and `i` advances by 16.
    unsafe {
        std::ptr::copy_nonoverlapping(src, dst, head);
        let mut i = head;
        while i + 16 <= n {
            let v = _mm_loadu_si128(src.add(i).cast::<__m128i>());
            _mm_stream_si128(dst.add(i).cast::<__m128i>(), v);
            i += 16;
        }
        std::ptr::copy_nonoverlapping(src.add(i), dst.add(i), n - i);
    }
}

/// Ask for the cache lines of `value` to be brought towards the core (into L2 and L1), without
/// waiting for them: for records that a later loop will read in an order the hardware
/// prefetchers cannot guess. A hint only; elsewhere than x86-64 it does nothing.
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let start = (value as *const T).cast::<i8>();
        let mut offset = 0;
        while offset < std::mem::size_of::<T>() {
            // SAFETY: a prefetch never faults and reads nothing architecturally; the address
            // lies inside `value` in any case. SSE (and so `prefetcht0`) is x86-64 baseline.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(offset)) };
            offset += 64;
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

/// Gather eight records into structure-of-arrays form: `out[f][k] = rows[k][f]`.
///
/// This is how a fragment stage turns per-triangle records (one per lane's triangle) into
/// lanes it can compute on. With AVX2 and `F` a multiple of 8, each group of 8 fields is
/// eight unaligned loads and an 8x8 transpose in registers, about a quarter of the
/// instructions of the scalar copy; elsewhere it is the scalar copy. Both give the same result
/// (tested).
///
/// ```
/// use nyquist_raster::gather8;
/// let records: Vec<[f32; 8]> = (0..10).map(|i| std::array::from_fn(|f| (10 * i + f) as f32)).collect();
/// let g = gather8([3, 1, 4, 1, 5, 9, 2, 6].map(|i| &records[i]));
/// assert_eq!(g[0], [30.0, 10.0, 40.0, 10.0, 50.0, 90.0, 20.0, 60.0]);
/// assert_eq!(g[7][5], 97.0);
/// ```
#[inline(always)]
pub fn gather8<const F: usize>(rows: [&[f32; F]; 8]) -> [[f32; 8]; F] {
    #[cfg(target_arch = "x86_64")]
    {
        if F.is_multiple_of(8) && F > 0 && avx2_available() {
            use std::mem::MaybeUninit;
            // Not zeroed first: every element is written (F is a multiple of 8), and zeroing a
            // kilobyte per call was a visible share of the shading pass.
            let mut out = MaybeUninit::<[[f32; 8]; F]>::uninit();
            // SAFETY: AVX2 is present (checked just above, cached after the first call), and
            // `out` has room for the F x 8 floats that `gather8_avx2` writes, every one of
            // them, so it is initialized afterwards.
            return unsafe {
                gather8_avx2(&rows, out.as_mut_ptr().cast());
                out.assume_init()
            };
        }
    }
    gather8_portable(&rows)
}

/// [`gather8`] into a buffer the caller keeps: for large records (a 40-field record is 1.25 KB
/// of lanes), returning the lanes by value cost a `memcpy` per call.
///
/// ```
/// use nyquist_raster::{gather8, gather8_into};
/// let records: Vec<[f32; 16]> = (0..9).map(|i| std::array::from_fn(|f| (i * 16 + f) as f32)).collect();
/// let rows = [8, 0, 3, 3, 1, 7, 2, 5].map(|i| &records[i]);
/// let mut lanes = [[0.0; 8]; 16];
/// gather8_into(rows, &mut lanes);
/// assert_eq!(lanes, gather8(rows));
/// ```
#[inline(always)]
pub fn gather8_into<const F: usize>(rows: [&[f32; F]; 8], out: &mut [[f32; 8]; F]) {
    #[cfg(target_arch = "x86_64")]
    {
        if F.is_multiple_of(8) && F > 0 && avx2_available() {
            // SAFETY: AVX2 is present (checked just above); `out` holds F x 8 floats.
            unsafe { gather8_avx2(&rows, out.as_mut_ptr().cast()) };
            return;
        }
    }
    *out = gather8_portable(&rows);
}

/// The scalar twin of [`gather8`].
#[inline(always)]
pub(crate) fn gather8_portable<const F: usize>(rows: &[&[f32; F]; 8]) -> [[f32; 8]; F] {
    let mut out = [[0.0f32; 8]; F];
    for f in 0..F {
        for k in 0..8 {
            out[f][k] = rows[k][f];
        }
    }
    out
}

#[cfg(target_arch = "x86_64")]
fn avx2_available() -> bool {
    std::is_x86_feature_detected!("avx2") && !forced_portable()
}

/// Eight loads and a 8x8 transpose (unpack, shuffle, permute: 24 shuffles) per group of eight
/// fields, stored to `base[8 f + k]`.
///
/// # Safety
/// AVX2 must be present, `F` a multiple of 8, and `base` valid for writing `8 F` floats.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn gather8_avx2<const F: usize>(rows: &[&[f32; F]; 8], base: *mut f32) {
    use std::arch::x86_64::*;
    for group in 0..F / 8 {
        let f0 = group * 8;
        // SAFETY: each row has F >= f0 + 8 floats, so every 8-float load stays inside it;
        // lane row `f0 + i` starts at `base + 8 (f0 + i)` and holds 8 floats inside the
        // caller's `8 F` (its contract).
        unsafe {
            let r: [__m256; 8] = std::array::from_fn(|k| _mm256_loadu_ps(rows[k].as_ptr().add(f0)));
            let t0 = _mm256_unpacklo_ps(r[0], r[1]);
            let t1 = _mm256_unpackhi_ps(r[0], r[1]);
            let t2 = _mm256_unpacklo_ps(r[2], r[3]);
            let t3 = _mm256_unpackhi_ps(r[2], r[3]);
            let t4 = _mm256_unpacklo_ps(r[4], r[5]);
            let t5 = _mm256_unpackhi_ps(r[4], r[5]);
            let t6 = _mm256_unpacklo_ps(r[6], r[7]);
            let t7 = _mm256_unpackhi_ps(r[6], r[7]);
            let s0 = _mm256_shuffle_ps::<0x44>(t0, t2);
            let s1 = _mm256_shuffle_ps::<0xEE>(t0, t2);
            let s2 = _mm256_shuffle_ps::<0x44>(t1, t3);
            let s3 = _mm256_shuffle_ps::<0xEE>(t1, t3);
            let s4 = _mm256_shuffle_ps::<0x44>(t4, t6);
            let s5 = _mm256_shuffle_ps::<0xEE>(t4, t6);
            let s6 = _mm256_shuffle_ps::<0x44>(t5, t7);
            let s7 = _mm256_shuffle_ps::<0xEE>(t5, t7);
            let c = [
                _mm256_permute2f128_ps::<0x20>(s0, s4),
                _mm256_permute2f128_ps::<0x20>(s1, s5),
                _mm256_permute2f128_ps::<0x20>(s2, s6),
                _mm256_permute2f128_ps::<0x20>(s3, s7),
                _mm256_permute2f128_ps::<0x31>(s0, s4),
                _mm256_permute2f128_ps::<0x31>(s1, s5),
                _mm256_permute2f128_ps::<0x31>(s2, s6),
                _mm256_permute2f128_ps::<0x31>(s3, s7),
            ];
            for (i, v) in c.iter().enumerate() {
                _mm256_storeu_ps(base.add(8 * (f0 + i)), *v);
            }
        }
    }
}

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
        if level == Level::Avx2 && !vertices.is_empty() && vertices.len() <= GATHER_MAX {
            // SAFETY: `Level::Avx2` is only produced by `Level::detect` after
            // `is_x86_feature_detected!` confirmed AVX2; `vertices` is non-empty and has at most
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

    #[test]
    fn stream_copy_copies_every_byte_at_every_alignment() {
        let src: Vec<u8> = (0..301u32).map(|i| (i * 7 + 3) as u8).collect();
        for offset in 0..17 {
            for len in [0, 1, 15, 16, 17, 31, 64, 200, 301 - offset] {
                let mut dst = vec![0u8; 320];
                stream_copy(&src[..len], &mut dst[offset..offset + len]);
                stream_fence();
                assert_eq!(
                    &dst[offset..offset + len],
                    &src[..len],
                    "offset {offset} len {len}"
                );
                assert!(
                    dst[..offset].iter().all(|&b| b == 0),
                    "wrote before the start"
                );
                assert!(
                    dst[offset + len..].iter().all(|&b| b == 0),
                    "wrote past the end"
                );
            }
        }
        let pixels: Vec<[f32; 4]> = (0..37).map(|i| [i as f32, 0.5, -1.0, 2.0]).collect();
        let mut out = vec![[0.0f32; 4]; 37];
        stream_copy(&pixels, &mut out);
        stream_fence();
        assert_eq!(out, pixels);
    }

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
                    proptest::prop_assert_eq!(cull8(Level::detect(), &vertices, &tris, cp, cn), want);
                }
            }
        }
    }

    /// An empty vertex array: every triangle is invalid, at every level.
    #[test]
    fn cull8_without_vertices() {
        let tris = [[0, 0, 0]; 8];
        for level in [Level::Portable, Level::detect()] {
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

    #[test]
    fn gather_matches_portable_twin() {
        let records: Vec<[f32; 32]> = (0..50)
            .map(|i| std::array::from_fn(|f| (i * 100 + f) as f32 + 0.25))
            .collect();
        let ids = [49, 0, 7, 7, 13, 2, 48, 30];
        let rows: [&[f32; 32]; 8] = std::array::from_fn(|k| &records[ids[k] as usize]);
        let g = gather8(rows);
        assert_eq!(g, gather8_portable(&rows));
        for f in 0..32 {
            for k in 0..8 {
                assert_eq!(g[f][k], records[ids[k] as usize][f]);
            }
        }
    }
}
