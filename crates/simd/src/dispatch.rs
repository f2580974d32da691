//! Run-time dispatch: a kernel written once, generic over the instruction set, compiled once
//! per level and picked by the [`Level`] the caller holds.
//!
//! In: a [`Task`] (the kernel's arguments) and a [`Level`]. Out: the task's output, computed
//! by a copy of its code compiled with that level's features. A task's `run` and everything it
//! calls on the hot path are `#[inline(always)]`, so the whole body lands inside the one
//! `#[target_feature]` function below (`run_avx2`) and LLVM vectorizes it for AVX2; the
//! [`Isa`] value it receives supplies what portable Rust cannot express (gathers, and the exact
//! FMA forms), as intrinsics at that level and as plain indexing at the baseline. Both copies
//! perform the same IEEE operations (Rust never contracts `a * b + c`), so both give the same
//! bits; each operation's test compares them.

use crate::Level;

/// A kernel compiled once per instruction set by [`dispatch`].
///
/// ```
/// use nyquist_simd::{Isa, Level, Task, dispatch};
/// struct Decode<'a>(&'a [u32; 8]);
/// impl Task for Decode<'_> {
///     type Output = [f32; 8];
///     #[inline(always)]
///     fn run<I: Isa>(self, isa: I) -> [f32; 8] {
///         isa.unorm8(self.0)
///     }
/// }
/// let c = dispatch(Level::detect(), Decode(&[0, 1, 2, 51, 128, 200, 254, 255]));
/// assert_eq!(c[3], 0.2);
/// assert_eq!(c[7], 1.0);
/// ```
pub trait Task {
    /// What the task returns.
    type Output;
    /// The task, with the operations of `isa`. Mark it `#[inline(always)]`.
    fn run<I: Isa>(self, isa: I) -> Self::Output;
}

/// The operations whose fastest form depends on the instruction set: loads at eight
/// addresses, and the one conversion with a cheaper exact form under FMA. Every
/// implementation gives the same bits ([`Portable`] is the reference).
///
/// Implemented by [`Portable`] and [`Avx2`](crate::Avx2) only; the trait is sealed.
pub trait Isa: Copy + sealed::Sealed {
    /// The level this copy of the task is compiled for.
    fn level(self) -> Level;
    /// `texels[min(i, len - 1)]` of each lane, as a little-endian u32 (`texels` not empty).
    ///
    /// # Panics
    /// If `texels` is empty.
    fn gather(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [u32; 8];
    /// `texels[j]` and `texels[j + 1]` of each lane, `j = min(i, len - 2)`: the two texels of a
    /// footprint's row.
    ///
    /// # Panics
    /// If `texels` holds fewer than two.
    fn gather_pairs(self, texels: &[[u8; 4]], i: &[u32; 8]) -> [[u32; 8]; 2];
    /// `table[i & 0xff]` of each lane.
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8];
    /// `c / 255` of each lane (`c` in 0..=255), correctly rounded: the 8-bit unorm decode.
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8];
}

mod sealed {
    /// Only this crate's instruction sets are [`super::Isa`]s: their gathers are what make
    /// them sound.
    pub trait Sealed {}
    impl Sealed for super::Portable {}
    #[cfg(target_arch = "x86_64")]
    impl Sealed for crate::Avx2 {}
}

/// The compile target's baseline: scalar loads and plain arithmetic, on every CPU.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Portable;

impl Isa for Portable {
    #[inline(always)]
    fn level(self) -> Level {
        Level::PORTABLE
    }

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

/// Runs `task` with the instruction set of `level`: at AVX2 and above, its copy compiled with
/// AVX2 and FMA; at the baseline, the portable copy.
#[inline(always)]
pub fn dispatch<T: Task>(level: Level, task: T) -> T::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(avx2) = level.avx2() {
        // SAFETY: an `Avx2` token exists only where detection found AVX2 and FMA.
        return unsafe { run_avx2(avx2, task) };
    }
    let _ = level;
    task.run(Portable)
}

/// `task` at every level up to `level`, portable first: for tests that compare the copies.
///
/// ```
/// # use nyquist_simd::{Isa, Level, Task, dispatch_each};
/// #[derive(Clone)]
/// struct Which;
/// impl Task for Which {
///     type Output = Level;
///     fn run<I: Isa>(self, isa: I) -> Level { isa.level() }
/// }
/// let levels = dispatch_each(Level::cpu(), Which);
/// assert_eq!(levels[0], Level::PORTABLE);
/// ```
pub fn dispatch_each<T: Task + Clone>(level: Level, task: T) -> Vec<T::Output> {
    let mut out = vec![task.clone().run(Portable)];
    #[cfg(target_arch = "x86_64")]
    if let Some(avx2) = level.avx2() {
        // SAFETY: as in `dispatch`.
        out.push(unsafe { run_avx2(avx2, task) });
    }
    out
}

/// `task` compiled with AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA (the token's existence proves it; the function is `unsafe`
/// because `#[target_feature]` functions must be).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2<T: Task>(avx2: crate::Avx2, task: T) -> T::Output {
    task.run(avx2)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        impl Task for All<'_> {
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
        for (unorm, looked_up, gathered, pairs) in
            dispatch_each(Level::cpu(), All(&codes, &table, &texels, idx))
        {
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
}
