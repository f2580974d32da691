//! Barycentric coordinates of a point in a 2D triangle, in two forms, and the reconstruction.
//!
//! In: a triangle `[a, b, c]` and a point `p` in the same 2D space. Out: `(alpha, beta, gamma)`
//! with `p = alpha a + beta b + gamma c` and `alpha + beta + gamma = 1`, or `None` when the
//! triangle has zero (or non-finite) area, never NaN.
//!
//! # The two forms
//!
//! - [`barycentric_closed_form`]: the course notes' closed form (GAMES101 lecture 9), alpha and beta
//!   each from their own ratio of line equations, then `gamma = 1 - alpha - beta`. The sum is 1 by
//!   construction, but gamma inherits the rounding of both others.
//! - [`barycentric_area`]: the area-ratio form, each coordinate the edge function of the opposite
//!   edge at `p` divided by twice the area (one shared reciprocal). The three are rounded
//!   independently, so the sum is 1 only up to rounding.
//!
//! # Accuracy on slivers
//!
//! Both forms divide an edge function by twice the area. In `f32` the rounding error of an edge
//! function is about `eps * |edge| * |p - vertex|`, while twice the area is `|edge| * height`; on a
//! sliver of aspect ratio `k = |edge| / height` each coordinate is therefore off by about
//! `eps * k`, whichever form is used. Measured in `tests/barycentric_accuracy.rs` against an exact
//! integer reference (every `f32` input scaled to an exact integer, edge functions in `i128`);
//! maximum absolute error over 2,000 points inside each triangle, slivers at 30 degrees to the
//! axes, vertices near (1000, 600) px:
//!
//! | triangle | closed form f32 | area form f32 | closed form f64 | area form f64 |
//! |---|---:|---:|---:|---:|
//! | well shaped, 1000 px | 1.4e-7 | 1.0e-7 | 1.3e-16 | 1.1e-16 |
//! | sliver, aspect 1e3 (4000 x 4 px) | 3.8e-5 | 2.9e-5 | 1.3e-16 | 1.1e-16 |
//! | sliver, aspect 1e6 (4000 x 0.004 px) | 3.1e-2 | 3.1e-2 | 1.7e-16 | 1.1e-16 |
//! | the same, snapped to 1/256 px | 3.3e-2 | 3.7e-2 | 2.2e-16 | 2.2e-16 |
//!
//! The test asserts every entry against the model `16 eps L^2 / (2A)` (L the longest edge).
//! Conclusions:
//!
//! - In `f32` a sliver of aspect 1e6 has barycentrics right to only a few percent: the fill
//!   decision must never come from them (it comes from the exact fixed-point edge functions), and
//!   attributes on slivers are only that accurate.
//! - The `f64` versions fed with `f32` (or snapped) inputs are exact up to the final division:
//!   coordinate differences are exact, their products need at most 52 bits, and the two products
//!   of a near-degenerate edge function are within a factor 2 of each other, so their difference
//!   is exact too (Sterbenz). Use them where slivers matter.
//! - The two forms are equally accurate; the closed form sums to 1 exactly by construction, the
//!   area form's coordinates are each independently rounded.

use nyquist_math::glam::{DVec2, DVec3, Vec2, Vec3};

macro_rules! barycentric_fns {
    ($float:ty, $vec2:ty, $vec3:ty, $closed:ident, $area:ident, $reconstruct:ident) => {
        /// The notes' closed form: alpha and beta from the lines through the opposite edges,
        /// `gamma = 1 - alpha - beta`. `None` for a zero-area or non-finite triangle or point.
        #[must_use]
        pub fn $closed(tri: [$vec2; 3], p: $vec2) -> Option<$vec3> {
            let [a, b, c] = tri;
            let (x, y) = (p.x, p.y);
            // alpha: the line through B and C, evaluated at P and at A.
            let alpha_den = -(a.x - b.x) * (c.y - b.y) + (a.y - b.y) * (c.x - b.x);
            let alpha_num = -(x - b.x) * (c.y - b.y) + (y - b.y) * (c.x - b.x);
            // beta: the line through C and A, evaluated at P and at B.
            let beta_den = -(b.x - c.x) * (a.y - c.y) + (b.y - c.y) * (a.x - c.x);
            let beta_num = -(x - c.x) * (a.y - c.y) + (y - c.y) * (a.x - c.x);
            if !(alpha_den != 0.0 && beta_den != 0.0) {
                return None;
            }
            let alpha = alpha_num / alpha_den;
            let beta = beta_num / beta_den;
            let gamma = 1.0 - alpha - beta;
            let result = <$vec3>::new(alpha, beta, gamma);
            result.is_finite().then_some(result)
        }

        /// The area-ratio form: each coordinate is the edge function of the opposite edge at `p`
        /// over twice the signed area. `None` for a zero-area or non-finite triangle or point.
        #[must_use]
        pub fn $area(tri: [$vec2; 3], p: $vec2) -> Option<$vec3> {
            let [a, b, c] = tri;
            let edge = |u: $vec2, v: $vec2, q: $vec2| {
                (v.x - u.x) * (q.y - u.y) - (v.y - u.y) * (q.x - u.x)
            };
            let area2 = edge(a, b, c);
            if area2 == 0.0 || !area2.is_finite() {
                return None;
            }
            let inv_area2 = 1.0 / area2;
            let result = <$vec3>::new(
                edge(b, c, p) * inv_area2,
                edge(c, a, p) * inv_area2,
                edge(a, b, p) * inv_area2,
            );
            result.is_finite().then_some(result)
        }

        /// The point with barycentric coordinates `bary`: `alpha a + beta b + gamma c`.
        #[must_use]
        pub fn $reconstruct(tri: [$vec2; 3], bary: $vec3) -> $vec2 {
            tri[0] * bary.x + tri[1] * bary.y + tri[2] * bary.z
        }
    };
}

barycentric_fns!(
    f32,
    Vec2,
    Vec3,
    barycentric_closed_form,
    barycentric_area,
    reconstruct
);
barycentric_fns!(
    f64,
    DVec2,
    DVec3,
    barycentric_closed_form_f64,
    barycentric_area_f64,
    reconstruct_f64
);

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [Vec2; 3] = [
        Vec2::new(1.0, 2.0),
        Vec2::new(9.0, 3.0),
        Vec2::new(4.0, 11.0),
    ];

    #[test]
    fn vertices_and_centroid() {
        for form in [barycentric_closed_form, barycentric_area] {
            assert!(form(TRI, TRI[0]).unwrap().abs_diff_eq(Vec3::X, 1e-6));
            assert!(form(TRI, TRI[1]).unwrap().abs_diff_eq(Vec3::Y, 1e-6));
            assert!(form(TRI, TRI[2]).unwrap().abs_diff_eq(Vec3::Z, 1e-6));
            let centroid = (TRI[0] + TRI[1] + TRI[2]) / 3.0;
            assert!(
                form(TRI, centroid)
                    .unwrap()
                    .abs_diff_eq(Vec3::splat(1.0 / 3.0), 1e-6)
            );
        }
    }

    #[test]
    fn reconstruction_and_sum() {
        let p = Vec2::new(5.25, 6.5);
        for form in [barycentric_closed_form, barycentric_area] {
            let b = form(TRI, p).unwrap();
            assert!((b.x + b.y + b.z - 1.0).abs() < 1e-6);
            assert!(reconstruct(TRI, b).abs_diff_eq(p, 1e-5));
        }
        assert_eq!(
            barycentric_closed_form(TRI, p).map(|b| b.x + b.y + b.z),
            Some(1.0)
        );
    }

    #[test]
    fn zero_area_and_non_finite_give_none() {
        let line = [Vec2::ZERO, Vec2::ONE, Vec2::splat(2.0)];
        let point = [Vec2::ONE; 3];
        for form in [barycentric_closed_form, barycentric_area] {
            assert_eq!(form(line, Vec2::ONE), None);
            assert_eq!(form(point, Vec2::ONE), None);
            assert_eq!(form(TRI, Vec2::NAN), None);
            assert_eq!(form(TRI, Vec2::new(f32::INFINITY, 0.0)), None);
            assert_eq!(form([TRI[0], TRI[1], Vec2::NAN], Vec2::ONE), None);
        }
        assert_eq!(barycentric_area_f64([DVec2::ZERO; 3], DVec2::ONE), None);
    }
}
