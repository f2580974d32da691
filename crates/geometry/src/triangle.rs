//! Floating-point inside tests and orientation by the three cross products of the course notes.
//!
//! In: a triangle and a point in any 2D space (usually window space, y down). Out: the edge
//! functions, the orientation, and an inside test with the top-left rule.
//!
//! The edge function of edge `a -> b` at `p` is the 2D cross product `(b - a) x (p - a)`; a point is
//! inside when the three edge functions have the sign of the triangle's orientation. Floats round,
//! so an edge function near zero may have the wrong sign; the inside tests here still keep the
//! shared-edge guarantee, because each edge is evaluated from a canonical endpoint (the
//! lexicographically smaller one) and negated when traversed the other way: two triangles that
//! share an edge see bit-for-bit opposite values on it, and the top-left rule gives each sample on
//! it to exactly one of them. For coverage that is also *exact*, snap to fixed point and use
//! [`crate::fixed::inside_fixed`].

use nyquist_math::glam::{DVec2, Vec2};

/// The turning sense of a triangle `a, b, c`, from the sign of `(b - a) x (c - a)`.
///
/// The names are those of the axes' own sense (x right, y up). In y-down window space a
/// `CounterClockwise` triangle therefore looks **clockwise on screen**; the renderer's front faces,
/// counter-clockwise in y-up NDC, are `Clockwise` here once the viewport has flipped y.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// Positive signed area.
    CounterClockwise,
    /// Negative signed area.
    Clockwise,
    /// Zero area (collinear or coincident vertices), or a non-finite area.
    Degenerate,
}

impl Orientation {
    /// The orientation of a signed area with this sign (`> 0`, `< 0`, `0`).
    #[must_use]
    pub const fn from_sign(sign: i32) -> Self {
        if sign > 0 {
            Self::CounterClockwise
        } else if sign < 0 {
            Self::Clockwise
        } else {
            Self::Degenerate
        }
    }
}

macro_rules! float_triangle_fns {
    ($float:ty, $vec:ty, $edge:ident, $orientation:ident, $inside:ident, $edge_canonical:ident) => {
        /// The edge function of edge `a -> b` at `p`: `(b - a) x (p - a)`, twice the signed area
        /// of `a, b, p` (the notes' cross product).
        #[must_use]
        pub fn $edge(a: $vec, b: $vec, p: $vec) -> $float {
            (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
        }

        /// The orientation of `tri` from the sign of its edge function; a non-finite coordinate
        /// (or a non-finite area) gives [`Orientation::Degenerate`].
        #[must_use]
        pub fn $orientation(tri: [$vec; 3]) -> Orientation {
            if !tri.iter().all(|v| v.is_finite()) {
                return Orientation::Degenerate;
            }
            let area2 = $edge(tri[0], tri[1], tri[2]);
            if area2 > 0.0 {
                Orientation::CounterClockwise
            } else if area2 < 0.0 {
                Orientation::Clockwise
            } else {
                Orientation::Degenerate
            }
        }

        /// The edge function evaluated from the lexicographically smaller endpoint, so that
        /// `f(a, b, p) == -f(b, a, p)` bit for bit.
        fn $edge_canonical(a: $vec, b: $vec, p: $vec) -> $float {
            if (a.x, a.y) <= (b.x, b.y) {
                $edge(a, b, p)
            } else {
                -$edge(b, a, p)
            }
        }

        /// Inside test with the top-left rule (y-down window space), for either winding.
        /// Degenerate triangles and non-finite input contain nothing.
        #[must_use]
        pub fn $inside(tri: [$vec; 3], p: $vec) -> bool {
            if !(p.is_finite() && tri.iter().all(|v| v.is_finite())) {
                return false;
            }
            let [a, mut b, mut c] = tri;
            let area2 = $edge(a, b, c);
            if !(area2.is_finite() && area2 != 0.0) {
                return false;
            }
            if area2 < 0.0 {
                std::mem::swap(&mut b, &mut c);
            }
            [(b, c), (c, a), (a, b)].iter().all(|&(e0, e1)| {
                let e = $edge_canonical(e0, e1, p);
                let (dx, dy) = (e1.x - e0.x, e1.y - e0.y);
                e > 0.0 || (e == 0.0 && (dy < 0.0 || (dy == 0.0 && dx > 0.0)))
            })
        }
    };
}

float_triangle_fns!(
    f32,
    Vec2,
    edge_function,
    orientation,
    inside,
    edge_function_canonical
);
float_triangle_fns!(
    f64,
    DVec2,
    edge_function_f64,
    orientation_f64,
    inside_f64,
    edge_function_canonical_f64
);

/// Inside test exactly as the notes write it: the three cross products all have the same sign,
/// edges included (no fill rule). Kept as the textbook baseline that the top-left versions refine;
/// it double-counts samples on shared edges.
///
/// ```
/// use nyquist_geometry::triangle::{inside, inside_inclusive};
/// use nyquist_math::glam::Vec2;
/// let tri = [Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0), Vec2::new(0.0, 4.0)];
/// let on_hypotenuse = Vec2::new(2.0, 2.0);
/// assert!(inside_inclusive(tri, on_hypotenuse));
/// assert!(!inside(tri, on_hypotenuse)); // a bottom-right edge: not owned
/// ```
#[must_use]
pub fn inside_inclusive(tri: [Vec2; 3], p: Vec2) -> bool {
    let [a, b, c] = tri;
    let (e0, e1, e2) = (
        edge_function(a, b, p),
        edge_function(b, c, p),
        edge_function(c, a, p),
    );
    (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_signs() {
        let (a, b, c) = (Vec2::ZERO, Vec2::X, Vec2::Y);
        assert_eq!(orientation([a, b, c]), Orientation::CounterClockwise);
        assert_eq!(orientation([a, c, b]), Orientation::Clockwise);
        assert_eq!(orientation([a, b, b * 2.0]), Orientation::Degenerate);
        assert_eq!(orientation([a, b, Vec2::NAN]), Orientation::Degenerate);
        assert_eq!(
            orientation_f64([DVec2::ZERO, DVec2::X, DVec2::Y]),
            Orientation::CounterClockwise
        );
    }

    #[test]
    fn canonical_edge_is_antisymmetric_bitwise() {
        let (a, b) = (Vec2::new(0.1, 0.7), Vec2::new(123.456, -9.87));
        for p in [
            Vec2::new(3.3, 1.1),
            Vec2::new(-7.0, 1e3),
            Vec2::new(61.0, -4.5),
        ] {
            let f = edge_function_canonical(a, b, p);
            let g = edge_function_canonical(b, a, p);
            assert_eq!(f.to_bits(), (-g).to_bits());
        }
    }

    #[test]
    fn shared_diagonal_in_float_is_covered_once() {
        // An irrational-looking diagonal: samples near it must be claimed by exactly one side.
        let (a, b, c, d) = (
            Vec2::new(0.3, 0.1),
            Vec2::new(97.7, 3.9),
            Vec2::new(101.1, 88.3),
            Vec2::new(-2.2, 91.7),
        );
        for j in 0..100 {
            for i in 0..100 {
                let s = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let hits = u32::from(inside([a, b, c], s)) + u32::from(inside([a, c, d], s));
                let in_quad = inside_inclusive([a, b, c], s) || inside_inclusive([a, c, d], s);
                assert!(hits <= 1, "double hit at {s}");
                if in_quad {
                    let strictly = [a, b, c, d]
                        .iter()
                        .zip([b, c, d, a])
                        .all(|(&e0, e1)| edge_function(e0, e1, s).abs() > 1e-3);
                    if strictly {
                        assert_eq!(hits, 1, "crack at {s}");
                    }
                }
            }
        }
    }
}
