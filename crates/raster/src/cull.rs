//! The early tests of eight triangles at once ([`cull8`]): index range, invalid vertices, zero
//! area and the cull mode, as lane arithmetic over the vertices' `(x, y)`, which
//! [`Isa::gather_xy`] fetches (two `vpgatherdq` per vertex slot with AVX2). The masks are the
//! reference's, triangle by triangle (proptest, at every level).

use crate::setup::SnappedVertex;
use nyquist_simd::Isa;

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

/// Bit `k` set where `f(k)` holds.
#[inline(always)]
fn bits(f: impl Fn(usize) -> bool) -> u8 {
    (0..8).fold(0, |m, k| m | (u8::from(f(k)) << k))
}

/// [`Cull8`] of the triangles `tris` (indices into `vertices`), culled as `cull_positive` and
/// `cull_negative` say (a triangle of positive, negative window-space area). An index out of
/// range reads the last vertex instead (the gather clamps it) and marks its triangle invalid.
/// Twice the signed area is `dx1 dy2 - dy1 dx2` in `i64`, exact: a valid snapped coordinate
/// is at most 2^22 in magnitude, so the differences fit in `i32`.
#[inline(always)]
pub(crate) fn cull8<I: Isa>(
    isa: I,
    vertices: &[SnappedVertex],
    tris: &[[u32; 3]; 8],
    cull_positive: bool,
    cull_negative: bool,
) -> Cull8 {
    if vertices.is_empty() {
        return Cull8 {
            invalid: 0xFF,
            ..Cull8::default()
        };
    }
    let len = vertices.len();
    // Index `j` of each of the eight triangles, one array per vertex slot.
    let idx: [[u32; 8]; 3] = std::array::from_fn(|j| std::array::from_fn(|k| tris[k][j]));
    // Three calls rather than `idx.map(..)`: LLVM leaves an array map's closure as a call,
    // compiled for the baseline, where the gathers cannot be inlined.
    let p0 = isa.gather_xy(vertices, &idx[0]);
    let p1 = isa.gather_xy(vertices, &idx[1]);
    let p2 = isa.gather_xy(vertices, &idx[2]);
    let out_of_range = bits(|k| idx.iter().any(|i| i[k] as usize >= len));
    let invalid = out_of_range
        | bits(|k| {
            (p0[0][k] == SnappedVertex::INVALID)
                | (p1[0][k] == SnappedVertex::INVALID)
                | (p2[0][k] == SnappedVertex::INVALID)
        });
    let mut area = [0i64; 8];
    for k in 0..8 {
        // Wrapping: an invalid vertex's `x` is `i32::MIN`, and its lane is discarded.
        let dx1 = p1[0][k].wrapping_sub(p0[0][k]);
        let dy1 = p1[1][k].wrapping_sub(p0[1][k]);
        let dx2 = p2[0][k].wrapping_sub(p0[0][k]);
        let dy2 = p2[1][k].wrapping_sub(p0[1][k]);
        area[k] = i64::from(dx1) * i64::from(dy2) - i64::from(dy1) * i64::from(dx2);
    }
    let degenerate = bits(|k| area[k] == 0) & !invalid;
    let positive = bits(|k| area[k] > 0) & !invalid;
    let negative = !positive & !degenerate & !invalid;
    let culled = (positive & if cull_positive { 0xFF } else { 0 })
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
    use nyquist_simd::{Level, Task, dispatch_each};

    /// [`cull8`] as a task, to run it at every level.
    #[derive(Clone)]
    struct Cull<'a>(&'a [SnappedVertex], [[u32; 3]; 8], bool, bool);
    impl Task for Cull<'_> {
        type Output = Cull8;
        fn run<I: Isa>(self, isa: I) -> Cull8 {
            cull8(isa, self.0, &self.1, self.2, self.3)
        }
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
                    for got in dispatch_each(Level::cpu(), Cull(&vertices, tris, cp, cn)) {
                        proptest::prop_assert_eq!(got, want);
                    }
                }
            }
        }
    }

    /// An empty vertex array: every triangle is invalid, at every level.
    #[test]
    fn cull8_without_vertices() {
        let tris = [[0, 0, 0]; 8];
        for c in dispatch_each(Level::cpu(), Cull(&[], tris, true, false)) {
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
}
