//! Stores that bypass the caches, and prefetches: for frames larger than the caches, and
//! records read in an order the hardware prefetchers cannot guess.

/// Copy `src` into `dst` with non-temporal (streaming) stores where the CPU has them: the
/// bytes go to memory without first reading the destination's cache lines, and without
/// evicting the band being worked on. Call [`stream_fence`] before another thread may read
/// `dst`. Elsewhere, a plain copy.
///
/// # Panics
/// If the lengths differ.
#[inline]
pub fn stream_copy<T: Copy>(src: &[T], dst: &mut [T]) {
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
pub fn stream_fence() {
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
pub fn prefetch<T>(value: &T) {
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
}
