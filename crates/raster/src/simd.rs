//! Run-time selection of the instruction set for the coverage loops.
//!
//! The loops themselves are plain safe Rust over fixed 8-lane arrays, written so that LLVM
//! vectorizes them; this module compiles the same code a second time with AVX2 enabled and picks
//! it when the CPU has AVX2. It holds the crate's only `unsafe`: the call into the AVX2 copy,
//! after the run-time check; the 8-record gather; and the streaming stores that write large
//! frames. No fused multiply-add is used anywhere (Rust never contracts `a * b + c`), so both
//! copies produce the same bits; the tests check it.
#![allow(unsafe_code)]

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
        if F % 8 == 0 && F > 0 && avx2_available() {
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
        if F % 8 == 0 && F > 0 && avx2_available() {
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
