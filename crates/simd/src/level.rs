//! Which instruction set this CPU has, and the one reading of `NYQUIST_SIMD`.
//!
//! In: the CPU's feature flags (`is_x86_feature_detected!`) and the environment variable
//! `NYQUIST_SIMD`, both read once per process. Out: a [`Level`], the proof a caller needs to
//! enter code compiled for that level ([`crate::dispatch`], [`Level::avx2`]).

use std::sync::OnceLock;

/// An instruction-set level that this CPU supports.
///
/// A value is a proof: only detection makes a level above [`Level::PORTABLE`], so holding
/// `Level` with AVX2 means this CPU runs AVX2, FMA and F16C code. Levels are ordered, portable
/// lowest.
///
/// ```
/// use nyquist_simd::Level;
/// let best = Level::cpu();
/// assert!(Level::PORTABLE <= best && best.at_most_avx2() <= best);
/// assert_eq!(Level::PORTABLE.avx2(), None);
/// assert_eq!(Level::PORTABLE.name(), "portable");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Level(Kind);

/// The levels, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Kind {
    /// What the compile target guarantees (SSE2 on x86-64).
    Portable,
    /// AVX2, FMA and F16C (x86-64-v3's vector part): 8 lanes of 32 bits.
    Avx2,
    /// AVX2, FMA, F16C and AVX-512F: 16 lanes of 32 bits.
    Avx512,
}

impl Level {
    /// The compile target's baseline, on every CPU.
    pub const PORTABLE: Self = Self(Kind::Portable);

    /// AVX2, FMA and F16C, for the [`crate::Avx2`] token to report (not a proof by itself).
    #[cfg(target_arch = "x86_64")]
    pub(crate) const AVX2: Self = Self(Kind::Avx2);

    /// AVX-512F, for the [`crate::Avx512`] token to report (not a proof by itself).
    #[cfg(target_arch = "x86_64")]
    pub(crate) const AVX512: Self = Self(Kind::Avx512);

    /// The best level of this CPU, lowered as `NYQUIST_SIMD` asks: `portable` forces the
    /// baseline, `avx2` at most AVX2 (8 lanes); unset or anything else changes nothing. Both
    /// are read once per process.
    pub fn detect() -> Self {
        static LEVEL: OnceLock<Level> = OnceLock::new();
        *LEVEL.get_or_init(|| Self::cpu().capped_by(std::env::var("NYQUIST_SIMD").ok().as_deref()))
    }

    /// The best level of this CPU, whatever the environment says: for tests that compare
    /// every level.
    pub fn cpu() -> Self {
        static CPU: OnceLock<Level> = OnceLock::new();
        *CPU.get_or_init(|| {
            #[cfg(target_arch = "x86_64")]
            {
                let avx2 = std::is_x86_feature_detected!("avx2")
                    && std::is_x86_feature_detected!("fma")
                    && std::is_x86_feature_detected!("f16c");
                if avx2 && std::is_x86_feature_detected!("avx512f") {
                    return Self(Kind::Avx512);
                }
                if avx2 {
                    return Self(Kind::Avx2);
                }
            }
            Self::PORTABLE
        })
    }

    /// `self`, lowered as the value of `NYQUIST_SIMD` (`None` when unset) asks.
    fn capped_by(self, env: Option<&str>) -> Self {
        match env {
            Some("portable") => Self::PORTABLE,
            Some("avx2") => self.at_most_avx2(),
            _ => self,
        }
    }

    /// `self`, at most AVX2: 8 lanes even where the CPU has 16.
    pub fn at_most_avx2(self) -> Self {
        self.min(Self(Kind::Avx2))
    }

    /// Every level up to this one, portable first: for tests that compare them.
    ///
    /// ```
    /// let all = nyquist_simd::Level::cpu().and_below();
    /// assert_eq!(all[0], nyquist_simd::Level::PORTABLE);
    /// assert!(all.windows(2).all(|w| w[0] < w[1]));
    /// ```
    pub fn and_below(self) -> Vec<Self> {
        [Kind::Portable, Kind::Avx2, Kind::Avx512]
            .into_iter()
            .map(Self)
            .filter(|&l| l <= self)
            .collect()
    }

    /// The AVX2 token, at AVX2 and above.
    #[cfg(target_arch = "x86_64")]
    pub fn avx2(self) -> Option<crate::Avx2> {
        // The token's one constructor: `self` proves the CPU has AVX2, FMA and F16C.
        (self >= Self(Kind::Avx2)).then_some(crate::Avx2(()))
    }

    /// Without x86-64 there is no AVX2.
    #[cfg(not(target_arch = "x86_64"))]
    pub fn avx2(self) -> Option<crate::Avx2> {
        None
    }

    /// The AVX-512 token, at AVX-512.
    #[cfg(target_arch = "x86_64")]
    pub fn avx512(self) -> Option<crate::Avx512> {
        // The token's one constructor: `self` proves the CPU has AVX-512F, AVX2, FMA and F16C.
        (self >= Self(Kind::Avx512)).then_some(crate::Avx512(()))
    }

    /// Without x86-64 there is no AVX-512.
    #[cfg(not(target_arch = "x86_64"))]
    pub fn avx512(self) -> Option<crate::Avx512> {
        None
    }

    /// Whether this level has AVX-512F (16 lanes).
    pub fn has_avx512(self) -> bool {
        self >= Self(Kind::Avx512)
    }

    /// `portable`, `avx2` or `avx512`: the values `NYQUIST_SIMD` takes, and what `--explain`
    /// prints.
    pub fn name(self) -> &'static str {
        match self.0 {
            Kind::Portable => "portable",
            Kind::Avx2 => "avx2",
            Kind::Avx512 => "avx512",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `NYQUIST_SIMD` only ever lowers the level, and only for the two values it knows.
    #[test]
    fn environment_lowers_only() {
        let levels = [Kind::Portable, Kind::Avx2, Kind::Avx512].map(Level);
        for cpu in levels {
            assert_eq!(cpu.capped_by(None), cpu);
            assert_eq!(cpu.capped_by(Some("")), cpu);
            assert_eq!(cpu.capped_by(Some("avx512")), cpu);
            assert_eq!(cpu.capped_by(Some("portable")), Level::PORTABLE);
            assert_eq!(cpu.capped_by(Some("avx2")), cpu.min(Level(Kind::Avx2)));
        }
        assert!(Level::detect() <= Level::cpu());
        assert_eq!(Level(Kind::Avx512).and_below(), levels);
    }
}
