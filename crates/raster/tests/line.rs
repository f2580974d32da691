//! Laws of nyquist-raster's lines: every octant against plain f64 references, reversal,
//! connectivity and counts, clipping equals drawing then masking, splitting a segment, degenerate
//! lines, huge and non-finite coordinates, and Wu's coverage.

use nyquist_raster::PixelRect;
use nyquist_raster::line::{
    LINE_COORD_LIMIT, LineError, LinePixel, bresenham, bresenham_clipped, draw_lines, line_pixels,
    wu_line,
};
use proptest::prelude::*;
use std::collections::BTreeSet;

/// A rectangle holding every pixel of every line the tests draw unclipped.
const EVERYWHERE: PixelRect = PixelRect::new(-(1 << 23), -(1 << 23), 1 << 23, 1 << 23);

/// The course's line by the textbook definition, in f64: for each major-axis pixel from one
/// endpoint to the other, the minor pixel nearest the exact line, ties to the larger index.
fn bresenham_reference(p0: (i32, i32), p1: (i32, i32)) -> BTreeSet<(i32, i32)> {
    let (dx, dy) = (p1.0 - p0.0, p1.1 - p0.1);
    let mut out = BTreeSet::new();
    if dx.abs() >= dy.abs() {
        if dx == 0 {
            out.insert(p0);
            return out;
        }
        for x in p0.0.min(p1.0)..=p0.0.max(p1.0) {
            let y = f64::from(p0.1) + f64::from(x - p0.0) * f64::from(dy) / f64::from(dx);
            out.insert((x, (y + 0.5).floor() as i32));
        }
    } else {
        for y in p0.1.min(p1.1)..=p0.1.max(p1.1) {
            let x = f64::from(p0.0) + f64::from(y - p0.1) * f64::from(dx) / f64::from(dy);
            out.insert(((x + 0.5).floor() as i32, y));
        }
    }
    out
}

/// The subpixel rule by its definition, in f64 on the snapped endpoints: one pixel per
/// major-axis centre in `[min, max)`, the minor index the floor of the exact line there.
fn subpixel_reference(p0: [f32; 2], p1: [f32; 2]) -> BTreeSet<(i32, i32)> {
    let snap = |v: f32| (f64::from(v) * 256.0).round() / 256.0;
    let (a, b) = ((snap(p0[0]), snap(p0[1])), (snap(p1[0]), snap(p1[1])));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let x_major = dx.abs() >= dy.abs();
    let (a, b) = if x_major {
        (a, b)
    } else {
        ((a.1, a.0), (b.1, b.0))
    };
    let mut out = BTreeSet::new();
    if a.0 == b.0 {
        return out;
    }
    let (lo, hi) = (a.0.min(b.0), a.0.max(b.0));
    let mut i = (lo - 0.5).ceil() as i64;
    while (i as f64) + 0.5 < hi {
        let c = i as f64 + 0.5;
        let v = a.1 + (c - a.0) * (b.1 - a.1) / (b.0 - a.0);
        let j = v.floor() as i64;
        out.insert(if x_major {
            (i as i32, j as i32)
        } else {
            (j as i32, i as i32)
        });
        i += 1;
    }
    out
}

fn subpixel(p0: [f32; 2], p1: [f32; 2], rect: PixelRect) -> Vec<LinePixel> {
    line_pixels([p0[0], p0[1], 0.0], [p1[0], p1[1], 1.0], rect)
        .unwrap()
        .collect()
}

fn set(p: &[LinePixel]) -> BTreeSet<(i32, i32)> {
    p.iter().map(|p| (p.x, p.y)).collect()
}

fn inside(r: &PixelRect, (x, y): (i32, i32)) -> bool {
    x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1
}

#[test]
fn bresenham_matches_the_reference_in_every_octant_and_on_the_axes() {
    // All endpoints within a 9 x 9 block around the origin: every octant, both diagonals, the
    // axes, ties (|dx| = 2 |dy| and friends) and zero length.
    for x1 in -8..=8 {
        for y1 in -8..=8 {
            for (x0, y0) in [(0, 0), (1, -2), (-3, 1)] {
                let got: Vec<(i32, i32)> = bresenham((x0, y0), (x1, y1)).collect();
                let want = bresenham_reference((x0, y0), (x1, y1));
                let got_set: BTreeSet<_> = got.iter().copied().collect();
                assert_eq!(got_set, want, "({x0}, {y0}) to ({x1}, {y1})");
                assert_eq!(got.len(), got_set.len(), "a pixel lit twice");
            }
        }
    }
}

#[test]
fn subpixel_lines_match_the_reference_in_every_octant() {
    // Sixteen directions around a circle, at subpixel offsets, both ways round.
    for k in 0..64 {
        let angle = k as f32 * std::f32::consts::TAU / 64.0;
        for (ox, oy) in [(10.0, 10.0), (10.3, 9.77), (9.5, 10.5)] {
            let p0 = [ox, oy];
            let p1 = [ox + 7.3 * angle.cos(), oy + 7.3 * angle.sin()];
            let got = subpixel(p0, p1, EVERYWHERE);
            assert_eq!(set(&got), subpixel_reference(p0, p1), "{p0:?} to {p1:?}");
            assert_eq!(got.len(), set(&got).len());
        }
    }
}

#[test]
fn subpixel_lines_between_centres_and_corners_match_the_reference_on_exact_ties() {
    // Endpoints on the half-pixel grid: the line often crosses a pixel boundary exactly at a
    // centre, where the half-open rule must give the pixel below or to the right.
    let grid: Vec<f32> = (0..=12).map(|k| k as f32 * 0.5).collect();
    let mut ties = 0;
    for &x1 in &grid {
        for &y1 in &grid {
            for p0 in [[3.0, 3.0], [2.5, 3.5], [0.5, 0.0]] {
                let p1 = [x1, y1];
                let got = subpixel(p0, p1, EVERYWHERE);
                assert_eq!(set(&got), subpixel_reference(p0, p1), "{p0:?} to {p1:?}");
                // Count the pixels whose centre line meets the segment on a boundary.
                let (dx, dy) = (p1[0] - p0[0], p1[1] - p0[1]);
                ties += got
                    .iter()
                    .filter(|p| {
                        let (c, v) = if dx.abs() >= dy.abs() {
                            (
                                p.x as f32 + 0.5,
                                p0[1] + (p.x as f32 + 0.5 - p0[0]) * dy / dx,
                            )
                        } else {
                            (
                                p.y as f32 + 0.5,
                                p0[0] + (p.y as f32 + 0.5 - p0[1]) * dx / dy,
                            )
                        };
                        c.is_finite() && v == v.floor()
                    })
                    .count();
            }
        }
    }
    assert!(ties > 100, "only {ties} exact ties exercised");
}

#[test]
fn degenerate_lines() {
    assert_eq!(bresenham((5, -7), (5, -7)).collect::<Vec<_>>(), [(5, -7)]);
    assert!(subpixel([3.3, 4.4], [3.3, 4.4], EVERYWHERE).is_empty());
    assert_eq!(
        wu_line([3.3, 4.4], [3.3, 4.4], EVERYWHERE).unwrap().count(),
        0
    );
    // Shorter than the distance between two centres, between them: nothing; across one: one.
    assert!(subpixel([3.6, 4.5], [4.4, 4.5], EVERYWHERE).is_empty());
    assert_eq!(set(&subpixel([3.4, 4.5], [3.6, 4.5], EVERYWHERE)).len(), 1);
    // An empty rectangle lights nothing.
    let empty = PixelRect::new(4, 4, 4, 9);
    assert_eq!(bresenham_clipped((0, 0), (9, 9), empty).count(), 0);
    assert!(subpixel([0.0, 0.0], [9.0, 9.0], empty).is_empty());
}

#[test]
fn huge_and_non_finite_coordinates_are_rejected_or_clipped_without_walking() {
    let rect = PixelRect::new(0, 0, 64, 48);
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let e = line_pixels([bad, 1.0, 0.0], [3.0, 3.0, 0.0], rect).unwrap_err();
        assert_eq!(e, LineError::NonFinite);
        assert!(wu_line([1.0, 1.0], [3.0, bad], rect).is_err());
    }
    for big in [LINE_COORD_LIMIT * 1.01, -1e30, f32::MAX] {
        let e = line_pixels([1.0, 1.0, 0.0], [big, 3.0, 0.0], rect).unwrap_err();
        assert_eq!(e, LineError::OutOfRange, "{big}");
    }
    assert!(!LineError::OutOfRange.to_string().is_empty());
    // At the limit, the line is walked only inside the rectangle.
    let l = LINE_COORD_LIMIT;
    let p = subpixel([-l, -l], [l, l], rect);
    let diagonal: BTreeSet<_> = (0..48).map(|i| (i, i)).collect();
    assert_eq!(set(&p), diagonal);
    // Integer lines across the whole i32 range: the exact line through the rectangle.
    let far = bresenham_clipped((i32::MIN, i32::MIN), (i32::MAX, i32::MAX), rect);
    assert_eq!(far.len(), 48);
    let steep: Vec<_> = bresenham_clipped((10, i32::MIN), (11, i32::MAX), rect).collect();
    // x moves from 10 to 11 at y = 0 exactly (half-way): ties to the larger x there.
    assert_eq!(steep.len(), 48);
    assert!(steep.iter().all(|&(x, _)| x == 11), "{steep:?}");
    // draw_lines counts the bad ones and draws the rest.
    let lines = [
        [[0.0, 0.5, 0.0], [64.0, 0.5, 0.0]],
        [[f32::NAN, 0.0, 0.0], [1.0, 1.0, 0.0]],
        [[1e9, 0.0, 0.0], [1.0, 1.0, 0.0]],
    ];
    let mut count = 0;
    let stats = draw_lines(lines, rect, |_| count += 1);
    assert_eq!(
        (stats.drawn, stats.rejected, stats.pixels, count),
        (1, 2, 64, 64)
    );
}

#[test]
fn splitting_a_segment_at_a_point_on_it_partitions_its_pixels() {
    // A to C in 1/256-pixel steps of (37, 11); B on the segment at step m of n.
    let a = (3.0f32 + 5.0 / 256.0, 2.0f32 + 1.0 / 256.0);
    let step = (37.0f32 / 256.0, 11.0f32 / 256.0);
    let at = |k: f32| [a.0 + step.0 * k, a.1 + step.1 * k];
    let whole = set(&subpixel(at(0.0), at(100.0), EVERYWHERE));
    for m in [1.0, 13.0, 50.0, 99.0] {
        let first = set(&subpixel(at(0.0), at(m), EVERYWHERE));
        let second = set(&subpixel(at(m), at(100.0), EVERYWHERE));
        assert!(first.is_disjoint(&second), "split at {m}");
        let union: BTreeSet<_> = first.union(&second).copied().collect();
        assert_eq!(union, whole, "split at {m}");
    }
}

#[test]
fn wu_coverage_is_bounded_and_centred_on_the_line() {
    // Endpoints on the 1/256 grid, so snapping moves nothing.
    let (p0, p1) = ([2.25f32, 3.75], [40.625f32, 17.125]);
    let px: Vec<_> = wu_line(p0, p1, EVERYWHERE).unwrap().collect();
    assert!(px.iter().all(|p| p.coverage > 0.0 && p.coverage <= 1.0));
    let slope = (17.125 - 3.75) / (40.625 - 2.25);
    for col in 3..40 {
        let c: Vec<_> = px.iter().filter(|p| p.x == col).collect();
        let mass: f32 = c.iter().map(|p| p.coverage).sum();
        assert!((mass - 1.0).abs() < 1e-5, "column {col}: {mass}");
        let centre: f32 = c
            .iter()
            .map(|p| p.coverage * (p.y as f32 + 0.5))
            .sum::<f32>()
            / mass;
        let want = 3.75 + (col as f32 + 0.5 - 2.25) * slope;
        assert!(
            (centre - want).abs() < 1e-3,
            "column {col}: {centre} vs {want}"
        );
    }
    // The end columns fade with their overlap: column 2 holds 0.75 of a pixel, column 40 0.625.
    let mass = |col| {
        px.iter()
            .filter(|p| p.x == col)
            .map(|p| p.coverage)
            .sum::<f32>()
    };
    assert!((mass(2) - 0.75).abs() < 1e-6 && (mass(40) - 0.625).abs() < 1e-6);
}

fn endpoint() -> impl Strategy<Value = (i32, i32)> {
    (-40i32..80, -40i32..80)
}

fn subpixel_endpoint() -> impl Strategy<Value = [f32; 2]> {
    // Multiples of 1/64 pixel: exact in f32, and ties on pixel boundaries are common.
    (-2560i32..5120, -2560i32..5120).prop_map(|(x, y)| [x as f32 / 64.0, y as f32 / 64.0])
}

fn rect() -> impl Strategy<Value = PixelRect> {
    (-10i32..40, -10i32..40, 0i32..50, 0i32..50)
        .prop_map(|(x, y, w, h)| PixelRect::new(x, y, x + w, y + h))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn bresenham_laws(p0 in endpoint(), p1 in endpoint()) {
        let fwd: Vec<_> = bresenham(p0, p1).collect();
        let back: Vec<_> = bresenham(p1, p0).collect();
        // The same pixels in the same order, whichever way the line is given.
        prop_assert_eq!(&fwd, &back, "{:?} {:?}", p0, p1);
        let n = (p1.0 - p0.0).abs().max((p1.1 - p0.1).abs()) as usize + 1;
        prop_assert_eq!(fwd.len(), n);
        prop_assert!(fwd.contains(&p0) && fwd.contains(&p1));
        for w in fwd.windows(2) {
            let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            prop_assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0), "{:?}", w);
        }
        let want = bresenham_reference(p0, p1);
        prop_assert_eq!(fwd.iter().copied().collect::<BTreeSet<_>>(), want);
    }

    #[test]
    fn subpixel_laws(p0 in subpixel_endpoint(), p1 in subpixel_endpoint()) {
        let fwd = subpixel(p0, p1, EVERYWHERE);
        let back = line_pixels([p1[0], p1[1], 1.0], [p0[0], p0[1], 0.0], EVERYWHERE).unwrap();
        // Reversed (with the depths swapped too): the same pixels, order and depth bits.
        prop_assert_eq!(&fwd, &back.collect::<Vec<_>>(), "{:?} {:?}", p0, p1);
        prop_assert_eq!(set(&fwd), subpixel_reference(p0, p1), "{:?} {:?}", p0, p1);
        for w in fwd.windows(2) {
            let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
            prop_assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
        }
        prop_assert!(fwd.iter().all(|p| (0.0..=1.0).contains(&p.depth)), "{:?}", fwd);
        prop_assert!(fwd.windows(2).all(|w| w[0].depth <= w[1].depth)
            || fwd.windows(2).all(|w| w[0].depth >= w[1].depth));
    }

    #[test]
    fn clipping_equals_drawing_then_masking(
        p0 in endpoint(), p1 in endpoint(), q0 in subpixel_endpoint(), q1 in subpixel_endpoint(),
        r in rect(),
    ) {
        let clipped: Vec<_> = bresenham_clipped(p0, p1, r).collect();
        let masked: Vec<_> = bresenham(p0, p1).filter(|&p| inside(&r, p)).collect();
        prop_assert_eq!(clipped, masked, "{:?} {:?} {:?}", p0, p1, r);
        let clipped = subpixel(q0, q1, r);
        let masked: Vec<_> = subpixel(q0, q1, EVERYWHERE)
            .into_iter()
            .filter(|p| inside(&r, (p.x, p.y)))
            .collect();
        prop_assert_eq!(clipped, masked, "{:?} {:?} {:?}", q0, q1, r);
        let wu_clipped: Vec<_> = wu_line(q0, q1, r).unwrap().collect();
        let wu_masked: Vec<_> = wu_line(q0, q1, EVERYWHERE)
            .unwrap()
            .filter(|p| inside(&r, (p.x, p.y)))
            .collect();
        prop_assert_eq!(wu_clipped, wu_masked);
    }

    #[test]
    fn wu_laws(p0 in subpixel_endpoint(), p1 in subpixel_endpoint()) {
        let fwd: Vec<_> = wu_line(p0, p1, EVERYWHERE).unwrap().collect();
        let back: Vec<_> = wu_line(p1, p0, EVERYWHERE).unwrap().collect();
        prop_assert_eq!(&fwd, &back);
        prop_assert!(fwd.iter().all(|p| p.coverage > 0.0 && p.coverage <= 1.0));
        // Total coverage is the major extent (each column holds its overlap).
        let (dx, dy) = ((p1[0] - p0[0]).abs(), (p1[1] - p0[1]).abs());
        let total: f32 = fwd.iter().map(|p| p.coverage).sum();
        prop_assert!((total - dx.max(dy)).abs() < 1e-3 * (1.0 + dx.max(dy)), "{} {} {}", total, dx, dy);
    }
}
