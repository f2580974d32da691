//! Triangle setup on the rasterizer's hot path: the same results as
//! [`TriangleSetup::from_snapped`], bit for bit, for less work per triangle.
//!
//! In: three snapped vertices and a draw's [`SetupParams`]. Out: the triangle's
//! [`TriangleSetup`], written straight into its slot, or the [`Rejection`] the reference gives.
//!
//! `from_snapped` stays the reference (readable, and what [`TriangleSetup::new`] calls); the
//! property tests below compare the two over random and adversarial inputs. What this version
//! does differently, none of it changing a result:
//! - **Per-draw constants are worked out once** ([`SetupParams`]): the sample pattern's extent
//!   folded into the bounding-box offsets, and the cull mode and winding turned into "culled when
//!   the area is positive / negative". The reference looks these up per triangle.
//! - **Rejected triangles leave early and cheaply.** The function is inlined into the chunk loop,
//!   so a culled triangle (half of a closed mesh's; 72 % of the benchmark scene S1's) costs the area and one test, with no call, no spills and no
//!   `Result<TriangleSetup, _>` moved through memory.
//! - **Edge coefficients in `i32`.** A snapped coordinate is at most 2^22 in magnitude (the guard
//!   band), so coordinate differences stay below 2^23 and the negations and differences that the
//!   reference does in `i64` fit `i32`. Likewise the bounding box's corner: a non-empty box's
//!   `x0` lies in `[floor(min_x / 256), max_x / 256]`, within 2^14 + 1 of zero, so `x0 * 256`
//!   minus a coordinate is below 2^24. Only the three products of the edge constants need `i64`
//!   (each below 2^47).
//! - **The fill rule in one compare**: `a > 0 || (a == 0 && b > 0)` is `a 2^25 + b > 0`, since
//!   `|b| < 2^23`.
//! - The planes use the reference's f64 operations in the reference's order, so they round the
//!   same.

use crate::coverage::SMALL_EXTENT;
use crate::sample::{SUBPIXEL_BITS, SUBPIXEL_ONE, SampleCount};
use crate::setup::{
    CullMode, FrontFace, Interpolator, PixelRect, Rejection, SnappedVertex, TriangleSetup,
};

/// What setup needs to know about a draw, computed once per draw.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SetupParams {
    /// The pixels that may be written.
    target: PixelRect,
    /// Added to the smallest snapped x before the floor shift: `256 - 1 - x_max` of the pattern.
    x0_bias: i32,
    /// The same for y.
    y0_bias: i32,
    /// Subtracted from the largest snapped x before the shift: the pattern's `x_min`.
    x1_bias: i32,
    /// The same for y.
    y1_bias: i32,
    /// A triangle of positive area (in window coordinates) is culled.
    cull_positive: bool,
    /// A triangle of negative area is culled.
    cull_negative: bool,
    /// A triangle of positive area is front-facing.
    front_positive: bool,
}

impl SetupParams {
    /// The constants of a draw with this cull mode, winding, target and sample count.
    pub(crate) fn new(
        cull: CullMode,
        front_face: FrontFace,
        target: PixelRect,
        samples: SampleCount,
    ) -> Self {
        let (sx_min, sx_max, sy_min, sy_max) = samples.fixed_extent();
        let front_positive = front_face == FrontFace::Clockwise;
        let culled = |front_facing: bool| match cull {
            CullMode::None => false,
            CullMode::Back => !front_facing,
            CullMode::Front => front_facing,
        };
        Self {
            target,
            x0_bias: SUBPIXEL_ONE - 1 - sx_max,
            y0_bias: SUBPIXEL_ONE - 1 - sy_max,
            x1_bias: sx_min,
            y1_bias: sy_min,
            cull_positive: culled(front_positive),
            cull_negative: culled(!front_positive),
            front_positive,
        }
    }
}

impl SetupParams {
    /// Whether a triangle of positive and of negative area is culled.
    #[inline(always)]
    pub(crate) fn culls(&self) -> (bool, bool) {
        (self.cull_positive, self.cull_negative)
    }
}

/// The three vertices of `tri`, or `None` when an index is out of range.
#[inline(always)]
pub(crate) fn fetch(vertices: &[SnappedVertex], tri: &[u32; 3]) -> Option<[SnappedVertex; 3]> {
    Some([
        *vertices.get(tri[0] as usize)?,
        *vertices.get(tri[1] as usize)?,
        *vertices.get(tri[2] as usize)?,
    ])
}

/// The rejections the reference decides before the bounding box, in its order (an invalid
/// vertex, then zero area, then the cull mode); otherwise twice the signed area.
///
/// The vertices must come from [`snap_vertex`](crate::setup::snap_vertex): either `x` is
/// [`SnappedVertex::INVALID`], or both coordinates are at most 2^22 in magnitude.
#[inline(always)]
pub(crate) fn early_rejection(
    v: &[SnappedVertex; 3],
    cull_positive: bool,
    cull_negative: bool,
) -> Result<i64, Rejection> {
    let [v0, v1, v2] = v;
    // One branch for the three tests (`|` evaluates all of them).
    if (v0.x == SnappedVertex::INVALID)
        | (v1.x == SnappedVertex::INVALID)
        | (v2.x == SnappedVertex::INVALID)
    {
        return Err(Rejection::OutOfRange);
    }
    let (x0, y0, x1, y1, x2, y2) = (v0.x, v0.y, v1.x, v1.y, v2.x, v2.y);
    debug_assert!(
        [x0, y0, x1, y1, x2, y2]
            .iter()
            .all(|q| q.unsigned_abs() <= 1 << 22)
    );
    // Twice the signed area, as in the reference (each product below 2^46).
    let area2 = i64::from(x1 - x0) * i64::from(y2 - y0) - i64::from(y1 - y0) * i64::from(x2 - x0);
    if area2 == 0 {
        return Err(Rejection::Degenerate);
    }
    let positive = area2 > 0;
    if (positive & cull_positive) | (!positive & cull_negative) {
        return Err(Rejection::Culled);
    }
    Ok(area2)
}

/// [`TriangleSetup::from_snapped`] with `params`' draw state.
///
/// The setup is returned by value, not written through a reference: the caller's fragment
/// stage reads it right away, and a read of fields just stored to memory in pieces stalls on
/// store forwarding (the largest item of the setup job's `perf` samples when it was written
/// in place).
///
/// The vertices must come from [`snap_vertex`](crate::setup::snap_vertex), as for [`early_rejection`].
#[inline(always)]
pub(crate) fn setup_fast(
    v: &[SnappedVertex; 3],
    params: &SetupParams,
) -> Result<TriangleSetup, Rejection> {
    let area2 = early_rejection(v, params.cull_positive, params.cull_negative)?;
    let positive = area2 > 0;
    let [v0, v1, v2] = v;
    let (x0, y0, x1, y1, x2, y2) = (v0.x, v0.y, v1.x, v1.y, v2.x, v2.y);

    // The sample-aware bounding box, clipped to the target.
    let (min_x, max_x) = (x0.min(x1).min(x2), x0.max(x1).max(x2));
    let (min_y, max_y) = (y0.min(y1).min(y2), y0.max(y1).max(y2));
    let t = &params.target;
    let bbox = PixelRect {
        x0: ((min_x + params.x0_bias) >> SUBPIXEL_BITS).max(t.x0),
        y0: ((min_y + params.y0_bias) >> SUBPIXEL_BITS).max(t.y0),
        x1: (((max_x - params.x1_bias) >> SUBPIXEL_BITS) + 1).min(t.x1),
        y1: (((max_y - params.y1_bias) >> SUBPIXEL_BITS) + 1).min(t.y1),
    };
    if bbox.is_empty() {
        return Err(Rejection::Outside);
    }

    // Edge i runs from vertex i+1 to vertex i+2 (opposite vertex i); inside positive.
    // Negative area flips every edge: `neg` is 0 or -1, and `(d ^ neg) - neg` is `d` or `-d`.
    let neg = -i32::from(!positive);
    let flip = |d: i32| (d ^ neg) - neg;
    let (ox, oy) = (bbox.x0 << SUBPIXEL_BITS, bbox.y0 << SUBPIXEL_BITS);
    let a = [flip(y1 - y2), flip(y2 - y0), flip(y0 - y1)];
    let b = [flip(x2 - x1), flip(x0 - x2), flip(x1 - x0)];
    let (xj, yj) = ([x1, x2, x0], [y1, y2, y0]);
    let c: [i64; 3] = std::array::from_fn(|i| {
        let e = i64::from(a[i]) * i64::from(ox - xj[i]) + i64::from(b[i]) * i64::from(oy - yj[i]);
        // The top-left rule: keep E = 0 only on a left edge (a > 0) or a top edge (a = 0,
        // b > 0), that is when (a, b) > (0, 0) in lexicographic order. As |b| < 2^23, that is
        // the sign of a 2^25 + b: one compare instead of three.
        let top_left = (i64::from(a[i]) << 25) + i64::from(b[i]) > 0;
        e - i64::from(!top_left)
    });

    // Planes in f64, the reference's operations in its order.
    let area = if positive { area2 } else { -area2 } as f64;
    let px0 = f64::from(x0) / f64::from(SUBPIXEL_ONE);
    let py0 = f64::from(y0) / f64::from(SUBPIXEL_ONE);
    let scale = f64::from(SUBPIXEL_ONE) / area;
    let dbdx = a.map(|a| f64::from(a) * scale);
    let dbdy = b.map(|b| f64::from(b) * scale);
    let z = [v0.z, v1.z, v2.z].map(f64::from);
    let dzdx = z[0] * dbdx[0] + z[1] * dbdx[1] + z[2] * dbdx[2];
    let dzdy = z[0] * dbdy[0] + z[1] * dbdy[1] + z[2] * dbdy[2];
    let z_origin = z[0] + dzdx * (f64::from(bbox.x0) - px0) + dzdy * (f64::from(bbox.y0) - py0);

    Ok(TriangleSetup {
        bbox,
        a,
        b,
        c,
        z_origin: z_origin as f32,
        dzdx: dzdx as f32,
        dzdy: dzdy as f32,
        front_facing: positive == params.front_positive,
        small: (max_x - min_x <= SMALL_EXTENT) & (max_y - min_y <= SMALL_EXTENT),
        interp: Interpolator::from_parts(
            [px0 as f32, py0 as f32],
            [dbdx[1] as f32, dbdy[1] as f32],
            [dbdx[2] as f32, dbdy[2] as f32],
            [v0.inv_w, v1.inv_w, v2.inv_w],
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{WindowVertex, snap_vertex};
    use proptest::prelude::*;

    const SAMPLES: [SampleCount; 5] = [
        SampleCount::X1,
        SampleCount::X2,
        SampleCount::X4,
        SampleCount::X8,
        SampleCount::X16,
    ];
    const CULLS: [CullMode; 3] = [CullMode::None, CullMode::Back, CullMode::Front];
    const FRONTS: [FrontFace; 2] = [FrontFace::CounterClockwise, FrontFace::Clockwise];
    /// The largest snapped coordinate (the guard band, 16384 px, in 1/256 px).
    const EDGE: i32 = 1 << 22;

    /// Every field of a setup as bits, so that NaN planes compare too.
    fn bits(t: &TriangleSetup) -> impl PartialEq + std::fmt::Debug + use<> {
        let (origin, db1, db2, inv_w) = t.interp.planes();
        let f = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        (
            (t.bbox, t.a, t.b, t.c, t.front_facing, t.small),
            f(&[t.z_origin, t.dzdx, t.dzdy]),
            (f(&origin), f(&db1), f(&db2), f(&inv_w)),
        )
    }

    /// Compare the fast path with the reference for one triangle in every mode.
    fn check_all_modes(v: &[SnappedVertex; 3], target: PixelRect) -> Result<(), TestCaseError> {
        for samples in SAMPLES {
            for cull in CULLS {
                for front in FRONTS {
                    let want = TriangleSetup::from_snapped(v, cull, front, target, samples);
                    let params = SetupParams::new(cull, front, target, samples);
                    let got = setup_fast(v, &params);
                    let ctx = format!("{v:?} {target:?} {samples:?} {cull:?} {front:?}");
                    match (want, got) {
                        (Ok(want), Ok(got)) => {
                            prop_assert_eq!(bits(&got), bits(&want), "{}", ctx);
                        }
                        (want, got) => {
                            prop_assert_eq!(got.err(), want.err(), "{}", ctx);
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn snapped(x: i32, y: i32, z: f32, inv_w: f32) -> SnappedVertex {
        SnappedVertex { x, y, z, inv_w }
    }

    /// Depth and 1/w values: ordinary, tiny, huge (overflowing the planes to infinity and NaN),
    /// signed zeros.
    fn depth() -> impl Strategy<Value = f32> {
        prop_oneof![
            4 => -2.0f32..2.0,
            1 => Just(0.0f32),
            1 => Just(-0.0f32),
            1 => prop_oneof![Just(f32::MAX), Just(-f32::MAX), Just(f32::MIN_POSITIVE), Just(1e-45)],
            1 => any::<f32>().prop_filter("finite", |z| z.is_finite()),
        ]
    }

    /// A snapped coordinate: near the target, anywhere in the guard band, or at its edge.
    fn coordinate() -> impl Strategy<Value = i32> {
        prop_oneof![
            4 => -2048i32..(300 << 8),
            2 => -EDGE..=EDGE,
            1 => prop_oneof![Just(EDGE), Just(-EDGE), Just(EDGE - 1), Just(1 - EDGE), Just(0)],
        ]
    }

    /// A vertex as the snapping pre-pass leaves it: valid, or invalid.
    fn vertex() -> impl Strategy<Value = SnappedVertex> {
        prop_oneof![
            12 => (coordinate(), coordinate(), depth(), depth())
                .prop_map(|(x, y, z, w)| snapped(x, y, z, w)),
            1 => Just(SnappedVertex::default()),
            // Through the real pre-pass, from any window vertex (NaN, infinite, beyond the
            // guard band, or fine).
            2 => (any::<f32>(), any::<f32>(), depth(), depth())
                .prop_map(|(x, y, z, w)| snap_vertex(&WindowVertex::new(x, y, z, w))),
            2 => (-17000.0f32..17000.0, -17000.0f32..17000.0, any::<f32>(), depth())
                .prop_map(|(x, y, z, w)| snap_vertex(&WindowVertex::new(x, y, z, w))),
        ]
    }

    /// Target rectangles: the benchmark's frame, small, shifted, empty, inverted and extreme.
    fn target() -> impl Strategy<Value = PixelRect> {
        prop_oneof![
            3 => Just(PixelRect::new(0, 0, 1920, 1080)),
            3 => (-40i32..300, -40i32..300, 0i32..400, 0i32..400)
                .prop_map(|(x, y, w, h)| PixelRect::new(x, y, x + w, y + h)),
            1 => (any::<i32>(), any::<i32>(), any::<i32>(), any::<i32>())
                .prop_map(|(a, b, c, d)| PixelRect::new(a, b, c, d)),
            1 => Just(PixelRect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX)),
            1 => Just(PixelRect::new(5, 5, 5, 9)),
        ]
    }

    /// Triangles that are degenerate or nearly so: repeated vertices, collinear ones, and
    /// slivers one unit off a line.
    fn thin_triangle() -> impl Strategy<Value = [SnappedVertex; 3]> {
        (
            vertex(),
            -4096i32..4096,
            -4096i32..4096,
            -3i32..4,
            -1i32..2,
            0usize..3,
        )
            .prop_map(|(v, dx, dy, k, off, rot)| {
                let p = |m: i32, e: i32| {
                    let x = v.x.saturating_add(m * dx + e).clamp(-EDGE, EDGE);
                    let y = v.y.saturating_add(m * dy).clamp(-EDGE, EDGE);
                    snapped(x, y, v.z, v.inv_w)
                };
                let mut t = if v.x == SnappedVertex::INVALID {
                    [v, p(1, 0), p(k, off)]
                } else {
                    [p(0, 0), p(1, 0), p(k, off)]
                };
                t.rotate_left(rot);
                t
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        /// The fast path gives the reference's result, every field to the bit, and writes
        /// nothing on rejection, for random triangles in every sample count, cull mode and
        /// winding.
        #[test]
        fn fast_setup_is_the_reference(v in [vertex(), vertex(), vertex()], target in target()) {
            check_all_modes(&v, target)?;
        }

        /// The same for small triangles around the origin of a small target, where edges pass
        /// through samples and the fill rule decides.
        #[test]
        fn fast_setup_is_the_reference_for_small_triangles(
            p in prop::array::uniform6(-1024i32..1024),
            z in prop::array::uniform3(depth()),
            target in (-4i32..4, -4i32..4, 0i32..8, 0i32..8)
                .prop_map(|(x, y, w, h)| PixelRect::new(x, y, x + w, y + h)),
        ) {
            let v = [0, 1, 2].map(|i| snapped(p[2 * i], p[2 * i + 1], z[i], 1.0));
            check_all_modes(&v, target)?;
        }

        /// The same for degenerate and sliver triangles.
        #[test]
        fn fast_setup_is_the_reference_for_thin_triangles(v in thin_triangle(), target in target()) {
            check_all_modes(&v, target)?;
        }
    }

    /// Triangles like the benchmark's (a few pixels across, anywhere in a 1080p frame, depths in
    /// `[0, 1)` with every mantissa bit random): nearly all are accepted, so the planes' rounding
    /// is compared on many triangles, not only the rejections.
    #[test]
    fn fast_setup_is_the_reference_for_benchmark_like_triangles() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let frame = PixelRect::new(0, 0, 1920, 1080);
        let mut accepted = 0;
        let n = 20_000;
        for _ in 0..n {
            let (cx, cy) = ((next() % (1920 << 8)) as i32, (next() % (1080 << 8)) as i32);
            let v = [0; 3].map(|_| {
                let dx = (next() % 2049) as i32 - 1024;
                let dy = (next() % 2049) as i32 - 1024;
                let z = f32::from_bits(0x3f80_0000 | (next() as u32 >> 9)) - 1.0;
                snapped(cx + dx, cy + dy, z, 1.0 / (1.0 + z))
            });
            check_all_modes(&v, frame).unwrap();
            let ok = TriangleSetup::from_snapped(
                &v,
                CullMode::None,
                FrontFace::CounterClockwise,
                frame,
                SampleCount::X1,
            );
            accepted += usize::from(ok.is_ok());
        }
        assert!(accepted > n * 9 / 10, "only {accepted} of {n} accepted");
    }

    /// Every triangle on a 3 x 3 grid of pixel corners and centres (729 of them, degenerate and
    /// both windings included), in every mode.
    #[test]
    fn fast_setup_is_the_reference_on_a_grid() {
        let grid: Vec<(i32, i32)> = (0..9).map(|i| (i % 3 * 128, i / 3 * 128)).collect();
        for &a in &grid {
            for &b in &grid {
                for &c in &grid {
                    let v = [a, b, c].map(|(x, y)| snapped(x, y, 0.5, 1.0));
                    for target in [PixelRect::new(0, 0, 2, 2), PixelRect::new(1, 0, 3, 1)] {
                        check_all_modes(&v, target).unwrap();
                    }
                }
            }
        }
    }

    /// The largest triangles the guard band allows, every corner combination.
    #[test]
    fn fast_setup_is_the_reference_at_the_guard_band() {
        let corners = [
            (-EDGE, -EDGE),
            (EDGE, -EDGE),
            (EDGE, EDGE),
            (-EDGE, EDGE),
            (0, 0),
        ];
        let target = PixelRect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX);
        for &a in &corners {
            for &b in &corners {
                for &c in &corners {
                    let v = [a, b, c].map(|(x, y)| snapped(x, y, f32::MAX, -1.0));
                    check_all_modes(&v, target).unwrap();
                    check_all_modes(&v, PixelRect::new(0, 0, 1920, 1080)).unwrap();
                }
            }
        }
    }
}
