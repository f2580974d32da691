//! Per-triangle records to lanes: `out[f][k] = rows[k][f]` for eight records.
//!
//! In: eight references to records of `F` floats (one per lane's triangle). Out: `F` lanes of
//! eight. This is how a fragment stage turns the records of the triangles its lanes hit into
//! values it can compute on.

/// Gather eight records into structure-of-arrays form: `out[f][k] = rows[k][f]`.
///
/// This is how a fragment stage turns per-triangle records (one per lane's triangle) into
/// lanes it can compute on. With AVX2 and `F` a multiple of 8, each group of 8 fields is
/// eight unaligned loads and an 8x8 transpose in registers, about a quarter of the
/// instructions of the scalar copy; elsewhere it is the scalar copy. Both give the same result
/// (tested).
///
/// ```
/// use nyquist_simd::gather8;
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
/// use nyquist_simd::{gather8, gather8_into};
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
pub fn gather8_portable<const F: usize>(rows: &[&[f32; F]; 8]) -> [[f32; 8]; F] {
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
    crate::Level::detect().avx2().is_some()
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
