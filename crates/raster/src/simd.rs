//! Run-time selection of the instruction set for the coverage loops.
//!
//! The loops themselves are plain safe Rust over fixed 8-lane arrays, written so that LLVM
//! vectorizes them; this module compiles the same code a second time with AVX2 enabled and picks
//! it when the CPU has AVX2. It holds the crate's only `unsafe`: the call into the AVX2 copy,
//! after the run-time check. No fused multiply-add is used anywhere (Rust never contracts
//! `a * b + c`), so both copies produce the same bits; the tests check it.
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

/// Run `f` with the instruction set of `level`: the AVX2 copy compiles `f` (and everything it
/// inlines: the coverage loops, the depth test and the caller's fragment stage) with AVX2 and FMA
/// enabled. Fused multiply-adds change no result: Rust never contracts `a * b + c`, and an
/// explicit `mul_add` is correctly rounded with or without FMA.
#[inline(always)]
pub(crate) fn dispatch<R>(level: Level, f: impl FnOnce() -> R) -> R {
    match level {
        Level::Portable => f(),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Level::Avx2` is only produced by `Level::detect` after
        // `is_x86_feature_detected!` confirmed AVX2 and FMA on this CPU.
        Level::Avx2 => unsafe { run_avx2(f) },
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}
