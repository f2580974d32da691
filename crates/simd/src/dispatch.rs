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
/// Implemented by [`Portable`], [`Avx2`](crate::Avx2) and [`Avx512`](crate::Avx512) only; the
/// trait is sealed.
pub trait Isa: Copy + sealed::Sealed {
    /// The level this copy of the task is compiled for.
    fn level(self) -> Level;
    /// The lanes of 32 bits a kernel generic over its width takes here: 16 where the copy is
    /// compiled for AVX-512 ([`dispatch_wide`]), else 8 (one AVX2 register, two SSE2 ones).
    fn lanes(self) -> usize {
        8
    }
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
    /// `texels[min(i, len - 1)]` of each lane, 8 bytes as two little-endian u32 words: channels
    /// 0 and 1 in the first (channel 0 in the low half), 2 and 3 in the second (`texels` not
    /// empty, at most 2^30 long).
    ///
    /// # Panics
    /// If `texels` is empty or longer than 2^30.
    fn gather_halves(self, texels: &[[u16; 4]], i: &[u32; 8]) -> [[u32; 8]; 2];
    /// `table[i & 0xff]` of each lane.
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8];
    /// The first three floats of `texels[min(i, len - 1)]` of each lane, channel by channel
    /// in lanes: the RGB of eight float RGBA texels (`texels` not empty).
    ///
    /// # Panics
    /// If `texels` is empty.
    fn rgb_of_texels(self, texels: &[[f32; 4]], i: &[u32; 8]) -> [[f32; 8]; 3];
    /// The `x` and `y` of `vertices[min(i, len - 1)]` in each lane (`vertices` not empty).
    ///
    /// # Panics
    /// If `vertices` is empty.
    fn gather_xy(self, vertices: &[crate::SnappedVertex], i: &[u32; 8]) -> [[i32; 8]; 2];
    /// `c / 255` of each lane (`c` in 0..=255), correctly rounded: the 8-bit unorm decode.
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8];
    /// The IEEE binary16 in the low 16 bits of each lane as an f32 (exact: every half is an
    /// f32; a NaN keeps its sign and payload and is quieted). The high 16 bits are ignored.
    fn f16_to_f32(self, h: &[u32; 8]) -> [f32; 8];
}

mod sealed {
    /// Only this crate's instruction sets are [`super::Isa`]s: their gathers are what make
    /// them sound.
    pub trait Sealed {}
    impl Sealed for super::Portable {}
    #[cfg(target_arch = "x86_64")]
    impl Sealed for crate::Avx2 {}
    #[cfg(target_arch = "x86_64")]
    impl Sealed for crate::Avx512 {}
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
    fn gather_halves(self, texels: &[[u16; 4]], i: &[u32; 8]) -> [[u32; 8]; 2] {
        assert!(
            texels.len() <= 1 << 30,
            "gather_halves: more than 2^30 texels"
        );
        let last = texels.len() - 1;
        let mut out = [[0u32; 8]; 2];
        for k in 0..8 {
            let [a, b, c, d] = texels[(i[k] as usize).min(last)];
            out[0][k] = u32::from(a) | u32::from(b) << 16;
            out[1][k] = u32::from(c) | u32::from(d) << 16;
        }
        out
    }

    #[inline(always)]
    fn lookup(self, table: &[f32; 256], i: &[u32; 8]) -> [f32; 8] {
        i.map(|i| table[(i & 0xff) as usize])
    }

    #[inline(always)]
    fn rgb_of_texels(self, texels: &[[f32; 4]], i: &[u32; 8]) -> [[f32; 8]; 3] {
        let last = texels.len() - 1;
        let mut out = [[0.0f32; 8]; 3];
        for k in 0..8 {
            let t = texels[(i[k] as usize).min(last)];
            (out[0][k], out[1][k], out[2][k]) = (t[0], t[1], t[2]);
        }
        out
    }

    #[inline(always)]
    fn gather_xy(self, vertices: &[crate::SnappedVertex], i: &[u32; 8]) -> [[i32; 8]; 2] {
        let last = vertices.len() - 1;
        let v = i.map(|i| vertices[(i as usize).min(last)]);
        [v.map(|v| v.x), v.map(|v| v.y)]
    }

    #[inline(always)]
    fn unorm8(self, c: &[u32; 8]) -> [f32; 8] {
        c.map(|c| c as f32 / 255.0)
    }

    #[inline(always)]
    fn f16_to_f32(self, h: &[u32; 8]) -> [f32; 8] {
        let mut out = [0.0f32; 8];
        for k in 0..8 {
            // Selects instead of branches, so the lanes stay in vectors.
            let h = h[k] & 0xffff;
            let sign = (h >> 15) << 31;
            let exp = (h >> 10) & 0x1f;
            let man = h & 0x3ff;
            // Normal: rebias the exponent. Zero and subnormal: man * 2^-24 (exact), signed.
            // Infinity and NaN: all-ones exponent, NaN quieted.
            let normal = sign | ((exp + 127 - 15) << 23) | (man << 13);
            let small = sign | (man as f32 * (1.0 / 16_777_216.0)).to_bits();
            let special = sign | 0x7f80_0000 | if man == 0 { 0 } else { 0x40_0000 | (man << 13) };
            let bits = match exp {
                0 => small,
                0x1f => special,
                _ => normal,
            };
            out[k] = f32::from_bits(bits);
        }
        out
    }
}

/// Runs `task` with the instruction set of `level`: at AVX2 and above, its copy compiled with
/// AVX2, FMA and F16C; at the baseline, the portable copy.
#[inline(always)]
pub fn dispatch<T: Task>(level: Level, task: T) -> T::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(avx2) = level.avx2() {
        // SAFETY: an `Avx2` token exists only where detection found AVX2, FMA and F16C.
        return unsafe { run_avx2(avx2, task) };
    }
    let _ = level;
    task.run(Portable)
}

/// [`dispatch`], except that at AVX-512 the task runs compiled with AVX-512F too, its [`Isa`]
/// an [`Avx512`](crate::Avx512) whose [`lanes`](Isa::lanes) is 16: for the kernels that gain
/// from 16 lanes. Below AVX-512, exactly [`dispatch`].
///
/// ```
/// # use nyquist_simd::{Isa, Level, Task, dispatch_wide};
/// struct Lanes;
/// impl Task for Lanes {
///     type Output = usize;
///     fn run<I: Isa>(self, isa: I) -> usize { isa.lanes() }
/// }
/// let want = if Level::detect().has_avx512() { 16 } else { 8 };
/// assert_eq!(dispatch_wide(Level::detect(), Lanes), want);
/// ```
#[inline(always)]
pub fn dispatch_wide<T: Task>(level: Level, task: T) -> T::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(avx512) = level.avx512() {
        // SAFETY: an `Avx512` token exists only where detection found AVX-512F, AVX2, FMA and F16C.
        return unsafe { run_avx512(avx512, task) };
    }
    dispatch(level, task)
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
        out.push(unsafe { run_avx2(avx2, task.clone()) });
    }
    #[cfg(target_arch = "x86_64")]
    if let Some(avx512) = level.avx512() {
        // SAFETY: as in `dispatch_wide`.
        out.push(unsafe { run_avx512(avx512, task) });
    }
    #[cfg(not(target_arch = "x86_64"))]
    drop(task);
    out
}

/// `task` compiled with AVX2, FMA and F16C.
///
/// # Safety
/// The CPU must have AVX2, FMA and F16C (the token's existence proves it; the function is `unsafe`
/// because `#[target_feature]` functions must be).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,f16c")]
unsafe fn run_avx2<T: Task>(avx2: crate::Avx2, task: T) -> T::Output {
    task.run(avx2)
}

/// `task` compiled with AVX-512F, AVX2, FMA and F16C.
///
/// # Safety
/// The CPU must have AVX-512F, AVX2, FMA and F16C (the token's existence proves it).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma,f16c")]
unsafe fn run_avx512<T: Task>(avx512: crate::Avx512, task: T) -> T::Output {
    task.run(avx512)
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

    /// Every binary16 decodes to the same bits at every level, high bits ignored, and to the
    /// value sign * 2^(e - 15) * (1 + m / 1024) (subnormals: 2^-14 * m / 1024) computed in f64.
    #[test]
    fn every_half_decodes_alike() {
        #[derive(Clone)]
        struct Halves;
        impl Task for Halves {
            type Output = Vec<u32>;
            fn run<I: Isa>(self, isa: I) -> Vec<u32> {
                (0..0x1_0000u32 / 8)
                    .flat_map(|j| {
                        // Garbage in the high halves, which the decode ignores.
                        let h = std::array::from_fn(|k| (8 * j + k as u32) | 0xdead_0000);
                        isa.f16_to_f32(&h).map(f32::to_bits)
                    })
                    .collect()
            }
        }
        for got in dispatch_each(Level::cpu(), Halves) {
            for (h, &bits) in got.iter().enumerate() {
                let (sign, e, m) = ((h >> 15) & 1, (h >> 10) & 0x1f, h & 0x3ff);
                let f = f32::from_bits(bits);
                if e == 0x1f {
                    // Infinity, or a quiet NaN with the half's payload on top.
                    let want = (sign as u32) << 31
                        | 0x7f80_0000
                        | if m == 0 {
                            0
                        } else {
                            0x40_0000 | (m as u32) << 13
                        };
                    assert_eq!(bits, want, "{h:#06x}");
                    continue;
                }
                let magnitude = if e == 0 {
                    (m as f64 / 1024.0) * 2f64.powi(-14)
                } else {
                    (1.0 + m as f64 / 1024.0) * 2f64.powi(e as i32 - 15)
                };
                let want = if sign == 1 { -magnitude } else { magnitude };
                assert_eq!(f64::from(f), want, "{h:#06x}");
                assert_eq!(f.is_sign_negative(), sign == 1, "{h:#06x}");
            }
        }
    }

    /// The vertex gathers read what indexing reads, clamped indices included, at every level.
    #[test]
    fn vertex_gathers_agree() {
        use crate::SnappedVertex;
        let vertices: Vec<SnappedVertex> = (0..37i32)
            .map(|i| SnappedVertex {
                x: i.wrapping_mul(-3_635_641),
                y: i * 1000 - 7,
                z: i as f32,
                inv_w: -1.0,
            })
            .collect();
        let idx = [0, 36, 37, u32::MAX, i32::MAX as u32, 5, 1 << 31, 3];
        let want = idx.map(|i| vertices[(i as usize).min(36)]);
        #[derive(Clone)]
        struct Xy<'a>(&'a [SnappedVertex], [u32; 8]);
        impl Task for Xy<'_> {
            type Output = [[i32; 8]; 2];
            fn run<I: Isa>(self, isa: I) -> Self::Output {
                isa.gather_xy(self.0, &self.1)
            }
        }
        for got in dispatch_each(Level::cpu(), Xy(&vertices, idx)) {
            assert_eq!(got, [want.map(|v| v.x), want.map(|v| v.y)]);
        }
        // One vertex: every lane reads it.
        for got in dispatch_each(Level::cpu(), Xy(&vertices[..1], idx)) {
            assert_eq!(got, [[0; 8], [-7; 8]]);
        }
    }

    /// The 8-byte texel gather reads what indexing reads, clamped indices included, at every
    /// level.
    #[test]
    fn half_texel_gathers_agree() {
        let texels: Vec<[u16; 4]> = (0..29u16)
            .map(|i| [i, i.wrapping_mul(40_503), 0x8000 | i, 0xffff - i])
            .collect();
        let idx = [0, 28, 29, u32::MAX, i32::MAX as u32, 5, 1 << 31, 3];
        let word = |t: [u16; 4]| {
            [
                u32::from(t[0]) | u32::from(t[1]) << 16,
                u32::from(t[2]) | u32::from(t[3]) << 16,
            ]
        };
        let want = idx.map(|i| word(texels[(i as usize).min(28)]));
        #[derive(Clone)]
        struct Halves<'a>(&'a [[u16; 4]], [u32; 8]);
        impl Task for Halves<'_> {
            type Output = [[u32; 8]; 2];
            fn run<I: Isa>(self, isa: I) -> Self::Output {
                isa.gather_halves(self.0, &self.1)
            }
        }
        for got in dispatch_each(Level::cpu(), Halves(&texels, idx)) {
            assert_eq!(got, [want.map(|w| w[0]), want.map(|w| w[1])]);
        }
        for got in dispatch_each(Level::cpu(), Halves(&texels[..1], idx)) {
            assert_eq!(got, [[word(texels[0])[0]; 8], [word(texels[0])[1]; 8]]);
        }
    }

    /// The float texels' RGB is what indexing reads, clamped indices included, at every level;
    /// every lane lands in its own place (a transpose that swapped two would show).
    #[test]
    fn float_texel_loads_agree() {
        let texels: Vec<[f32; 4]> = (0..23)
            .map(|i| [i as f32, -(i as f32) - 0.5, 1e3 + i as f32, f32::NAN])
            .collect();
        let idx = [7, 22, 23, u32::MAX, 0, 5, 1 << 31, 3];
        #[derive(Clone)]
        struct Rgb<'a>(&'a [[f32; 4]], [u32; 8]);
        impl Task for Rgb<'_> {
            type Output = [[f32; 8]; 3];
            fn run<I: Isa>(self, isa: I) -> Self::Output {
                isa.rgb_of_texels(self.0, &self.1)
            }
        }
        let want: [[f32; 8]; 3] =
            std::array::from_fn(|ch| idx.map(|i| texels[(i as usize).min(22)][ch]));
        for got in dispatch_each(Level::cpu(), Rgb(&texels, idx)) {
            assert_eq!(got, want);
        }
        for got in dispatch_each(Level::cpu(), Rgb(&texels[..1], idx)) {
            assert_eq!(got, [[0.0; 8], [-0.5; 8], [1e3; 8]]);
        }
    }
}
