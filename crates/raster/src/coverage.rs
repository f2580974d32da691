//! Coverage: which samples of a band of rows a triangle covers, eight or sixteen pixels at a
//! time.
//!
//! In: a [`TriangleSetup`] and the band of rows being rasterized. Out: calls to a [`ChunkSink`]
//! with runs of `N` pixels of one row and one sample index (`N` = 8, or 16 for small triangles
//! where the CPU has 16 lanes), and a lane mask: lane `k` is covered
//! when `inside[k] >= 0`. The mask stays a vector of signs (the OR of the edge values, whose
//! sign bit is set when any edge is negative): no bit mask is ever built lane by lane.
//!
//! Two traversals, both exact:
//! - **small triangles** (spanning at most [`SMALL_EXTENT`], 16 pixels, in x and in y, where every
//!   edge value provably fits in 32 bits): every row of the bounding box, `N` lanes at a time,
//!   in `i32`. One generic loop serves both widths: 8 lanes under AVX2 and the portable
//!   baseline, 16 under AVX-512, where a run covers a whole 16-pixel box row at once;
//! - **large triangles**: 8x8 blocks with trivial reject (some edge negative over the whole block)
//!   and trivial accept (every edge non-negative over it), as in the Larrabee rasterizer and
//!   llvmpipe; partial blocks are evaluated lane by lane in `i32` when every edge's range over
//!   a block fits (edges up to about 4096 pixels), else in `i64`.
//!
//! The scalar reference is [`TriangleSetup::covers_sample`]; tests compare every path with it
//! sample by sample.

use crate::sample::{SUBPIXEL_ONE, SampleCount};
use crate::setup::{PixelRect, TriangleSetup};

/// Lanes per chunk of the block traversal, and of the small one on 8-lane CPUs.
pub(crate) const LANES: usize = 8;
/// Block size of the large-triangle traversal, in pixels.
const BLOCK: i32 = 8;

/// Receives covered runs of pixels.
pub(crate) trait ChunkSink {
    /// Pixels `x .. x + N` of row `y`, sample `s`: lane `k` is covered when `inside[k] >= 0`.
    /// Lanes past the bounding box are never covered, and at least one lane is.
    fn chunk<const N: usize>(
        &mut self,
        setup: &TriangleSetup,
        y: i32,
        s: usize,
        x: i32,
        inside: &[i32; N],
    );
}

/// `-1` in lanes `n..N` (outside), `0` in lanes `0..n`.
#[inline(always)]
fn lane_limit<const N: usize>(n: i32) -> [i32; N] {
    std::array::from_fn(|k| if (k as i32) < n { 0 } else { -1 })
}

/// True when some lane is covered: the AND of the lanes has its sign bit clear.
#[inline(always)]
fn any_inside<const N: usize>(inside: &[i32; N]) -> bool {
    inside.iter().fold(-1i32, |acc, &v| acc & v) >= 0
}

/// The largest extent, in 1/256 pixel, of a triangle the small traversal takes: 16 pixels.
///
/// Its `i32` arithmetic is then exact. The edge coefficients are differences of vertex
/// coordinates, so `|a|, |b| <= 2^12`; the points evaluated lie within 35 pixels in x (a
/// bounding box at most 18 pixels wide, plus a run of up to 16 lanes and a sample offset) and
/// 19 in y of any vertex, under `2^14` fixed units; so every edge value, and every partial sum
/// of one, is below `2 * 2^12 * 2^14 = 2^27`, far from `2^31`. A larger triangle clipped to a small box
/// takes the block traversal, in `i64`.
pub(crate) const SMALL_EXTENT: i32 = 2 * BLOCK * SUBPIXEL_ONE;

/// Rasterize `t` into the rows of `band`, calling `sink` for every chunk with a covered lane:
/// runs of `N` lanes for a small triangle, of 8 for a large one.
#[inline(always)]
pub(crate) fn rasterize<S: ChunkSink, const N: usize>(
    t: &TriangleSetup,
    band: &PixelRect,
    samples: SampleCount,
    sink: &mut S,
) {
    let r = t.bbox.intersect(band);
    if r.is_empty() {
        return;
    }
    if t.small {
        // One sample gets a copy whose sample loop the compiler removes.
        if samples == SampleCount::X1 {
            rasterize_small::<1, S, N>(t, &r, samples, sink);
        } else {
            rasterize_small::<16, S, N>(t, &r, samples, sink);
        }
    } else {
        rasterize_blocks(t, &r, samples, sink);
    }
}

/// Every row of `r`, `N` lanes at a time, in `i32`: the edge values at each run's pixel
/// corners, then each sample's as a constant offset from them.
/// `MAX` bounds the sample count.
#[inline(always)]
fn rasterize_small<const MAX: usize, S: ChunkSink, const N: usize>(
    t: &TriangleSetup,
    r: &PixelRect,
    samples: SampleCount,
    sink: &mut S,
) {
    let a = t.a;
    let b = t.b;
    let c = t.c.map(|c| c as i32);
    // Lane offsets: a_i * 256 * k.
    let step: [[i32; N]; 3] =
        [0, 1, 2].map(|i| std::array::from_fn(|k| a[i] * SUBPIXEL_ONE * k as i32));
    // Each sample's offset from its pixel's corner, per edge.
    let positions = samples.fixed_positions();
    let mut offset = [[0i32; 3]; MAX];
    for (o, &(sx, sy)) in offset.iter_mut().zip(positions) {
        *o = [0, 1, 2].map(|i| a[i] * sx + b[i] * sy);
    }
    let offset = &offset[..positions.len().min(MAX)];
    for y in r.y0..r.y1 {
        let dy = (y - t.bbox.y0) * SUBPIXEL_ONE;
        let mut x = r.x0;
        while x < r.x1 {
            let dx = (x - t.bbox.x0) * SUBPIXEL_ONE;
            let corner: [i32; 3] = [0, 1, 2].map(|i| c[i] + a[i] * dx + b[i] * dy);
            let limit = lane_limit::<N>(r.x1 - x);
            for (s, o) in offset.iter().enumerate() {
                let e = [0, 1, 2].map(|i| corner[i] + o[i]);
                let mut inside = limit;
                for k in 0..N {
                    inside[k] |= (e[0] + step[0][k]) | (e[1] + step[1][k]) | (e[2] + step[2][k]);
                }
                if any_inside(&inside) {
                    sink.chunk(t, y, s, x, &inside);
                }
            }
            x += N as i32;
        }
    }
}

/// 8x8 blocks of `r` with trivial reject and accept; partial blocks in `i32` where it is
/// exact, else `i64`.
#[inline(always)]
fn rasterize_blocks<S: ChunkSink>(
    t: &TriangleSetup,
    r: &PixelRect,
    samples: SampleCount,
    sink: &mut S,
) {
    let one = i64::from(SUBPIXEL_ONE);
    let a = t.a.map(i64::from);
    let b = t.b.map(i64::from);
    // The farthest a sample can lie from its block's corner, in fixed point.
    let reach = i64::from(BLOCK) * one - 1;
    let step: [[i64; LANES]; 3] = [0, 1, 2].map(|i| std::array::from_fn(|k| a[i] * one * k as i64));
    // Within a partial block an edge's values lie between its minimum and maximum over the
    // block's square, a range that holds 0 and is (|a| + |b|) reach wide: below 2^31, every
    // value and partial sum evaluated there fits in i32 (edges shorter than about 2^20 fixed
    // units, 4096 pixels, in both axes together).
    let narrow = (0..3).all(|i| (a[i].abs() + b[i].abs()) * reach < i64::from(i32::MAX));
    let step32: [[i32; LANES]; 3] = step.map(|s| s.map(|v| v as i32));
    let positions = samples.fixed_positions();
    let mut by = r.y0;
    while by < r.y1 {
        let by1 = (by + BLOCK).min(r.y1);
        let mut bx = r.x0;
        while bx < r.x1 {
            let bx1 = (bx + BLOCK).min(r.x1);
            let ox = i64::from(bx - t.bbox.x0) * one;
            let oy = i64::from(by - t.bbox.y0) * one;
            // Classify each edge over the block's square.
            let mut reject = false;
            let mut partial = [false; 3];
            for i in 0..3 {
                let e = t.c[i] + a[i] * ox + b[i] * oy;
                let e_max = e + a[i].max(0) * reach + b[i].max(0) * reach;
                let e_min = e + a[i].min(0) * reach + b[i].min(0) * reach;
                reject |= e_max < 0;
                partial[i] = e_min < 0;
            }
            if !reject {
                let limit = lane_limit::<LANES>(bx1 - bx);
                for y in by..by1 {
                    for (s, &(sx, sy)) in positions.iter().enumerate() {
                        let mut inside = limit;
                        if partial.iter().any(|&p| p) {
                            let dx = ox + i64::from(sx);
                            let dy = i64::from(y - t.bbox.y0) * one + i64::from(sy);
                            for i in 0..3 {
                                if !partial[i] {
                                    continue;
                                }
                                let e = t.c[i] + a[i] * dx + b[i] * dy;
                                if narrow {
                                    // The value's own sign bit, as the small traversal ORs it.
                                    let e = e as i32;
                                    for k in 0..LANES {
                                        inside[k] |= e + step32[i][k];
                                    }
                                } else {
                                    for k in 0..LANES {
                                        // Only the sign matters: -1 where this edge is negative.
                                        inside[k] |= -i32::from(e + step[i][k] < 0);
                                    }
                                }
                            }
                        }
                        if any_inside(&inside) {
                            sink.chunk(t, y, s, bx, &inside);
                        }
                    }
                }
            }
            bx = bx1;
        }
        by = by1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{CullMode, FrontFace, WindowVertex};
    use proptest::prelude::*;

    /// Collects every covered sample as (x, y, s).
    struct Collect(Vec<(i32, i32, usize)>);
    impl ChunkSink for Collect {
        fn chunk<const N: usize>(
            &mut self,
            _t: &TriangleSetup,
            y: i32,
            s: usize,
            x: i32,
            inside: &[i32; N],
        ) {
            assert!(any_inside(inside), "chunk without a covered lane");
            for k in 0..N {
                if inside[k] >= 0 {
                    self.0.push((x + k as i32, y, s));
                }
            }
        }
    }

    fn reference(t: &TriangleSetup, r: &PixelRect, n: SampleCount) -> Vec<(i32, i32, usize)> {
        let mut out = Vec::new();
        for y in r.y0..r.y1 {
            for s in 0..n.get() {
                for x in r.x0..r.x1 {
                    if t.covers_sample(x, y, s, n) {
                        out.push((x, y, s));
                    }
                }
            }
        }
        out
    }

    fn check(v: [(f32, f32); 3], n: SampleCount, target: PixelRect) -> Result<(), TestCaseError> {
        let verts = v.map(|(x, y)| WindowVertex::new(x, y, 0.5, 1.0));
        let Ok(t) = TriangleSetup::new(
            &verts,
            CullMode::None,
            FrontFace::CounterClockwise,
            target,
            n,
        ) else {
            return Ok(());
        };
        // Bands of 16 rows, as the rasterizer uses them, must add up to the reference, in
        // runs of 8 lanes and of 16.
        let mut want = reference(&t, &target, n);
        want.sort_unstable();
        for lanes in [8, 16] {
            let mut got = Collect(Vec::new());
            let mut y = target.y0;
            while y < target.y1 {
                let band = PixelRect::new(target.x0, y, target.x1, (y + 16).min(target.y1));
                match lanes {
                    8 => rasterize::<_, 8>(&t, &band, n, &mut got),
                    _ => rasterize::<_, 16>(&t, &band, n, &mut got),
                }
                y += 16;
            }
            let mut got = got.0;
            got.sort_unstable();
            prop_assert_eq!(&got, &want, "triangle {:?}, {:?}, {} lanes", v, n, lanes);
        }
        Ok(())
    }

    fn samples() -> impl Strategy<Value = SampleCount> {
        prop::sample::select(vec![
            SampleCount::X1,
            SampleCount::X2,
            SampleCount::X4,
            SampleCount::X8,
            SampleCount::X16,
        ])
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Small triangles (the i32 path), vertices on a 1/256 grid and off it.
        #[test]
        fn small_path_matches_scalar(
            p in prop::array::uniform3((-2.0f32..18.0, -2.0f32..18.0)),
            n in samples(),
        ) {
            check(p, n, PixelRect::new(0, 0, 19, 21))?;
        }

        /// Triangles spanning up to exactly 16 pixels (the small path's limit), far from the
        /// origin and overhanging the target, in every sample pattern: the i32 path stays exact.
        #[test]
        fn small_path_limit_far_from_origin(
            base in (16_000i32..16_360, 15_990i32..16_360),
            p in prop::array::uniform3((0i32..=4096, 0i32..=4096)),
            n in samples(),
        ) {
            let v = p.map(|(x, y)| {
                ((base.0 * 256 + x) as f32 / 256.0, (base.1 * 256 + y) as f32 / 256.0)
            });
            let target = PixelRect::new(base.0 + 3, base.1 - 2, base.0 + 20, base.1 + 11);
            let verts = v.map(|(x, y)| WindowVertex::new(x, y, 0.5, 1.0));
            if let Ok(t) = TriangleSetup::new(&verts, CullMode::None, FrontFace::CounterClockwise,
                target, n) {
                prop_assert!(t.small, "a 16-pixel triangle takes the small path");
            }
            check(v, n, target)?;
        }

        /// Large triangles (the block path) crossing the target's edges.
        #[test]
        fn block_path_matches_scalar(
            p in prop::array::uniform3((-60.0f32..120.0, -60.0f32..120.0)),
            n in samples(),
        ) {
            check(p, n, PixelRect::new(3, 5, 70, 61))?;
        }

        /// Vertices snapped to pixel centres and sample points exercise the fill rule.
        #[test]
        fn vertices_on_sample_points(
            p in prop::array::uniform3((0i32..40, 0i32..40)),
            n in samples(),
        ) {
            let v = p.map(|(x, y)| (x as f32 * 0.5, y as f32 * 0.5));
            check(v, n, PixelRect::new(0, 0, 24, 24))?;
        }
    }

    /// Edges at the limit of the block path's i32 form (|a| + |b| of 4098 pixels, where the
    /// range over a block reaches 2^31) on either side of it, and at random around it, cover
    /// exactly the scalar reference's samples.
    #[test]
    fn block_path_at_the_i32_limit() {
        for extent in [4096.0f32, 4097.5, 4098.0, 4098.5, 4100.0, 8200.0, 16400.0] {
            for n in [SampleCount::X1, SampleCount::X4] {
                // One edge spans `extent` pixels in x and y together and crosses the target.
                let v = [
                    (-extent * 0.5 + 30.0, 20.3),
                    (extent * 0.5 + 30.0, 27.7),
                    (31.0, 9000.0),
                ];
                check(v, n, PixelRect::new(0, 0, 64, 48)).unwrap();
                let w = [
                    (30.5, -extent * 0.25),
                    (34.5, extent * 0.75),
                    (-4000.0, 24.0),
                ];
                check(w, n, PixelRect::new(0, 0, 64, 48)).unwrap();
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Large triangles with edges of up to twice the i32 limit, crossing a target near
        /// the origin.
        #[test]
        fn block_path_near_the_i32_limit(
            p in prop::array::uniform3((-4200.0f32..4200.0, -4200.0f32..4200.0)),
            n in samples(),
        ) {
            check(p, n, PixelRect::new(-20, -20, 44, 28))?;
        }
    }

    /// Huge triangles spanning the guard band take the i64 path and stay exact.
    #[test]
    fn guard_band_triangle_matches_scalar() {
        check(
            [(-16000.0, -15000.0), (16380.0, 3.25), (-9000.5, 16384.0)],
            SampleCount::X4,
            PixelRect::new(0, 0, 64, 48),
        )
        .unwrap();
    }
}
