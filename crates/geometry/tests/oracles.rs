//! Laws checked against independent oracles: the exact `robust::orient2d` predicate for the
//! fixed-point inside test, exact signs for barycentrics, and a sampled reference for clipping.
//! Every property prints its inputs on failure (proptest shrinks them first).

use nyquist_geometry::barycentric::{
    barycentric_area, barycentric_area_f64, barycentric_closed_form, reconstruct,
};
use nyquist_geometry::clip::{ClipPlane, ClipPlanes, DepthRange, W_MIN, clip_triangle};
use nyquist_geometry::fixed::{FixedPoint, inside_fixed, is_top_left, orient2d_fixed};
use nyquist_math::glam::{DVec2, DVec4, Vec2, Vec3, Vec4};
use proptest::prelude::*;
use robust::{Coord, orient2d};

fn exact_orient(a: FixedPoint, b: FixedPoint, c: FixedPoint) -> f64 {
    let coord = |p: FixedPoint| Coord {
        x: p.x.to_f64(),
        y: p.y.to_f64(),
    };
    orient2d(coord(a), coord(b), coord(c))
}

/// The inside test written from the oracle's signs alone: orient the triangle positively, then a
/// point is inside when every edge is positive, or zero on a top-left edge.
fn oracle_inside(tri: [FixedPoint; 3], p: FixedPoint) -> bool {
    let [a, mut b, mut c] = tri;
    let area = exact_orient(a, b, c);
    if area == 0.0 {
        return false;
    }
    if area < 0.0 {
        std::mem::swap(&mut b, &mut c);
    }
    [(b, c), (c, a), (a, b)].iter().all(|&(e0, e1)| {
        let e = exact_orient(e0, e1, p);
        e > 0.0 || (e == 0.0 && is_top_left(e0, e1))
    })
}

/// Window positions anywhere in +-1e6 px (the hard case "vertices 1e6 px apart").
fn wide_point() -> impl Strategy<Value = Vec2> {
    (-1.0e6f32..1.0e6, -1.0e6f32..1.0e6).prop_map(|(x, y)| Vec2::new(x, y))
}

/// Positions on a coarse 1/4 px grid in a 16 px box, so that collinear points, points exactly on
/// edges and coincident vertices are frequent.
fn coarse_point() -> impl Strategy<Value = Vec2> {
    (-32i32..32, -32i32..32).prop_map(|(x, y)| Vec2::new(x as f32 * 0.25, y as f32 * 0.25))
}

fn snap(p: Vec2) -> FixedPoint {
    FixedPoint::snap(p).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn fixed_orientation_agrees_with_exact_orient2d(a in wide_point(), b in wide_point(), c in wide_point()) {
        let (a, b, c) = (snap(a), snap(b), snap(c));
        // robust's orient2d is positive for counter-clockwise (x right, y up), as ours is.
        prop_assert_eq!(orient2d_fixed(a, b, c).signum() as f64, exact_orient(a, b, c).signum_or_zero());
    }

    #[test]
    fn fixed_inside_agrees_with_the_oracle_wide(a in wide_point(), b in wide_point(), c in wide_point(), p in wide_point()) {
        let tri = [snap(a), snap(b), snap(c)];
        // Use the centroid too, which is usually inside.
        let centroid = snap((a + b + c) / 3.0);
        for q in [snap(p), centroid] {
            prop_assert_eq!(inside_fixed(tri, q), oracle_inside(tri, q), "tri {:?} p {:?}", tri, q);
        }
    }

    #[test]
    fn fixed_inside_agrees_with_the_oracle_on_edges(a in coarse_point(), b in coarse_point(), c in coarse_point(), p in coarse_point()) {
        let tri = [snap(a), snap(b), snap(c)];
        let midpoint = snap((a + b) * 0.5); // exactly on edge ab
        for q in [snap(p), midpoint, tri[0]] {
            prop_assert_eq!(inside_fixed(tri, q), oracle_inside(tri, q), "tri {:?} p {:?}", tri, q);
        }
    }

    #[test]
    fn barycentrics_sum_reproduce_and_sign_exactly(a in coarse_point(), b in coarse_point(), c in coarse_point(), p in coarse_point()) {
        let tri = [a, b, c];
        let area = exact_orient(snap(a), snap(b), snap(c));
        if area == 0.0 {
            prop_assert!(barycentric_area(tri, p).is_none() && barycentric_closed_form(tri, p).is_none());
            return Ok(());
        }
        for bary in [barycentric_area(tri, p).unwrap(), barycentric_closed_form(tri, p).unwrap()] {
            // Far outside a thin triangle the coordinates are large and the tolerance scales with
            // them (the rounding is relative).
            let magnitude = bary.abs().element_sum().max(1.0);
            prop_assert!((bary.x + bary.y + bary.z - 1.0).abs() < 1e-5 * magnitude, "{bary}");
            prop_assert!(reconstruct(tri, bary).abs_diff_eq(p, 1e-4 * magnitude * 8.0), "{bary}");
        }
        // On these inputs the f64 area form is exact in sign: all >= 0 exactly when the point is
        // inside or on the boundary by the exact predicate.
        let d = |v: Vec2| v.as_dvec2();
        let bary = barycentric_area_f64([d(a), d(b), d(c)], d(p)).unwrap();
        let s = area.signum();
        let fp = |v: Vec2| snap(v);
        let exact_inside = [(b, c), (c, a), (a, b)].iter().all(|&(e0, e1)| exact_orient(fp(e0), fp(e1), fp(p)) * s >= 0.0);
        prop_assert_eq!(bary.min_element() >= 0.0, exact_inside, "{}", bary);
    }
}

trait SignumOrZero {
    fn signum_or_zero(self) -> f64;
}
impl SignumOrZero for f64 {
    fn signum_or_zero(self) -> f64 {
        if self == 0.0 { 0.0 } else { self.signum() }
    }
}

// ---------------------------------------------------------------------------------------------
// Clipping

const GUARD: f32 = 4.0;

fn planes() -> ClipPlanes {
    ClipPlanes::new(DepthRange::ZeroToOne)
        .with_far(true)
        .with_guard_band(GUARD)
        .unwrap()
}

/// Clip-space vertices around the frustum: some behind the eye (w < 0), some beyond the guard
/// band, some past the far plane.
fn clip_vertex() -> impl Strategy<Value = Vec4> {
    (-12.0f32..12.0, -12.0f32..12.0, -2.0f32..6.0, -1.0f32..5.0)
        .prop_map(|(x, y, z, w)| Vec4::new(x, y, z, w))
}

/// The exact (f64) inside test of a clip-space point against every active plane.
fn inside_volume(v: DVec4) -> bool {
    let g = f64::from(GUARD);
    v.w >= f64::from(W_MIN)
        && v.z >= 0.0
        && v.z <= v.w
        && v.x.abs() <= g * v.w
        && v.y.abs() <= g * v.w
}

/// The visible fraction of the triangle, sampled on a 256 x 256 grid of its barycentric domain.
fn sampled_visible_fraction(tri: [Vec4; 3]) -> f64 {
    let [a, b, c] = tri.map(Vec4::as_dvec4);
    let n = 256;
    let (mut visible, mut total) = (0u32, 0u32);
    for i in 0..n {
        for j in 0..n - i {
            let (u, v) = (
                (i as f64 + 1.0 / 3.0) / n as f64,
                (j as f64 + 1.0 / 3.0) / n as f64,
            );
            total += 1;
            if inside_volume(a * (1.0 - u - v) + b * u + c * v) {
                visible += 1;
            }
        }
    }
    f64::from(visible) / f64::from(total)
}

/// The area of the clipped polygon in the barycentric domain, relative to the whole triangle's.
fn polygon_fraction(bary: &[Vec3]) -> f64 {
    let pts: Vec<DVec2> = bary
        .iter()
        .map(|b| DVec2::new(f64::from(b.y), f64::from(b.z)))
        .collect();
    let twice_area: f64 = (0..pts.len())
        .map(|i| pts[i].perp_dot(pts[(i + 1) % pts.len()]))
        .sum();
    twice_area.abs() // the whole domain has twice-area 1
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn clipped_polygons_are_inside_and_keep_the_visible_area(a in clip_vertex(), b in clip_vertex(), c in clip_vertex()) {
        let tri = [a, b, c];
        let polygon = clip_triangle(tri, planes());
        let p = planes();
        for v in polygon.vertices() {
            prop_assert!(v.position.w >= W_MIN, "{:?}", v);
            let scale = v.position.abs().max_element().max(1.0);
            for plane in ClipPlane::ALL {
                prop_assert!(p.distance(plane, v.position) >= -2e-6 * scale, "{:?} outside {:?}", v, plane);
            }
            let w = v.barycentric;
            prop_assert!((w.x + w.y + w.z - 1.0).abs() < 1e-5, "{:?}", v);
            let rebuilt = a * w.x + b * w.y + c * w.z;
            let tol = 1e-4 * tri.iter().map(|t| t.abs().max_element()).fold(1.0, f32::max);
            prop_assert!(rebuilt.abs_diff_eq(v.position, tol), "{:?} rebuilt {}", v, rebuilt);
        }
        // Input vertices inside every plane come out bit-exactly.
        for (i, input) in tri.iter().enumerate() {
            if inside_volume(input.as_dvec4()) {
                prop_assert!(polygon.vertices().iter().any(|v| v.position.to_array().map(f32::to_bits) == input.to_array().map(f32::to_bits)), "vertex {} lost", i);
            }
        }
        let bary: Vec<Vec3> = polygon.vertices().iter().map(|v| v.barycentric).collect();
        let fraction = polygon_fraction(&bary);
        let reference = sampled_visible_fraction(tri);
        prop_assert!((fraction - reference).abs() < 0.02, "clipped {} vs sampled {}", fraction, reference);
    }

    #[test]
    fn a_shared_edge_is_cut_identically_from_both_sides(a in clip_vertex(), b in clip_vertex(), c in clip_vertex(), d in clip_vertex()) {
        // (a, b, c) and (b, a, d) share edge ab, walked in opposite directions.
        let on_edge = |tri: [Vec4; 3]| {
            let mut bits: Vec<[u32; 4]> = clip_triangle(tri, planes())
                .vertices()
                .iter()
                .filter(|v| v.barycentric.z == 0.0)
                .map(|v| v.position.to_array().map(f32::to_bits))
                .collect();
            bits.sort_unstable();
            bits
        };
        let first = on_edge([a, b, c]);
        let second = on_edge([b, a, d]);
        // Each polygon keeps the visible part of ab; when both keep a non-degenerate piece of it,
        // its end points must be the same bits.
        if first.len() >= 2 && second.len() >= 2 {
            prop_assert_eq!(first, second);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The float inside test keeps the shared-edge guarantee

fn exact_orient_f32(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    let coord = |p: Vec2| Coord {
        x: f64::from(p.x),
        y: f64::from(p.y),
    };
    orient2d(coord(a), coord(b), coord(c))
}

/// Checks that the quad a b c d, split along a c, covers every sample at least `margin` inside
/// its outline exactly once, and no sample twice.
fn check_float_quad(quad: [Vec2; 4], margin: f64) -> Result<(), TestCaseError> {
    use nyquist_geometry::triangle::inside;
    let [a, b, c, d] = quad;
    let outline = [(a, b), (b, c), (c, d), (d, a)];
    let sign = exact_orient_f32(a, b, c).signum();
    // Only strictly convex quads (both triangles the same winding, no reflex corner).
    let convex = [(a, b, c), (b, c, d), (c, d, a), (d, a, b)]
        .iter()
        .all(|&(p, q, r)| exact_orient_f32(p, q, r) * sign > 0.0);
    prop_assume!(convex);
    // Pixel centres, plus points on the diagonal rounded to f32 (within an ulp of it, where the
    // two triangles' edge functions must still agree).
    let centres =
        (-1..18).flat_map(|j| (-1..18).map(move |i| Vec2::new(i as f32 + 0.5, j as f32 + 0.5)));
    let on_diagonal = (1..64).map(|k| a + (c - a) * (k as f32 / 64.0));
    for s in centres.chain(on_diagonal) {
        let hits = usize::from(inside([a, b, c], s)) + usize::from(inside([a, c, d], s));
        prop_assert!(hits <= 1, "double hit at {} in {:?}", s, quad);
        let deep = outline.iter().all(|&(p, q)| {
            let length = f64::from(p.distance(q));
            exact_orient_f32(p, q, s) * sign > margin * length
        });
        if deep {
            prop_assert_eq!(hits, 1, "crack at {} in {:?}", s, quad);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn float_inside_covers_a_shared_diagonal_once_on_a_half_pixel_grid(
        q in proptest::array::uniform4((0i32..34, 0i32..34))
    ) {
        // Coordinates on a 1/2 px grid: diagonals often pass exactly through sample points.
        let quad = q.map(|(x, y)| Vec2::new(x as f32 * 0.5, y as f32 * 0.5));
        check_float_quad(quad, 0.0)?;
    }

    #[test]
    fn float_inside_covers_a_shared_diagonal_once_anywhere(
        q in proptest::array::uniform4((0.0f32..17.0, 0.0f32..17.0))
    ) {
        // Arbitrary f32 corners: the float edge functions round, so the outline gets a margin of
        // 1e-3 px; the diagonal gets none, since both sides see bit-opposite values on it. (With
        // the plain, non-canonical edge function this fails within a few cases: checked.)
        check_float_quad(q.map(|(x, y)| Vec2::new(x, y)), 1e-3)?;
    }
}
