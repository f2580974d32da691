//! Exact fixed-point window coordinates and edge functions: the scalar reference for coverage.
//!
//! In: window-space positions in pixels (x right, y down, origin at the top-left corner).
//! Out: positions snapped to 1/256 pixel ([`Fixed8`], [`FixedPoint`]) and exact `i64` edge
//! functions ([`orient2d_fixed`], [`edge_functions`]) with the top-left rule
//! ([`is_top_left`], [`top_left_bias`], [`inside_fixed`]).
//!
//! This module is the *definition* of coverage in nyquist: the rasterizer's fast paths (32-bit
//! stepping, SIMD, blocks) are tested against it.
//!
//! # Snapping
//!
//! A coordinate `x` in pixels snaps to the integer nearest to `x * 256`, **ties away from zero**
//! (`f64::round`). Multiplying by 256 is exact in binary floating point, so the only rounding is
//! the final one. This is the rule `nyquist-raster`'s own `snap` uses, so this module is the
//! scalar reference its fast paths are tested against. (Rejected: ties to even, which is what the
//! SSE/AVX conversion `cvtps2dq` does under the default rounding mode; a SIMD snap must then add
//! `copysign(0.5)` and truncate, in a precision where that sum is exact, as the rasterizer does in
//! `f64`.) Ties only occur at odd multiples of 1/512 px.
//!
//! # Range
//!
//! Snapped coordinates are limited to `|raw| <= 2^29`, that is +-2,097,152 px. Then every
//! coordinate difference fits in 31 bits, every product of two differences in 61 bits and an edge
//! function (the difference of two such products) in 62 bits: `i64` arithmetic never overflows.
//! The renderer's guard band (+-16384 px, `2^22` raw) is far inside this range; the extra range is
//! there so that the hard case "vertices 10^6 px apart" is still exact.
//!
//! # Orientation and the top-left rule in y-down window space
//!
//! `orient2d_fixed(a, b, c) = (b - a) x (c - a)` (the 2D cross product). It is positive when
//! `a, b, c` turn counter-clockwise in the axes' own sense; with y pointing down that is
//! **clockwise as seen on screen**. For a triangle with positive orientation, a point is inside
//! when all three edge functions are positive; a point exactly on an edge (edge function 0) is
//! inside only if that edge is a *top* edge (horizontal, interior below it) or a *left* edge
//! (interior to its right), as Direct3D and Vulkan define it. For an edge `a -> b` of a
//! positively oriented triangle that is `dy < 0 || (dy == 0 && dx > 0)` with `(dx, dy) = b - a`.
//! Two triangles that share an edge traverse it in opposite directions, so exactly one of them
//! owns the samples on it: no gaps, no double hits.

use nyquist_math::glam::{DVec2, Vec2};

/// Number of fractional bits of a snapped window coordinate.
pub const SUBPIXEL_BITS: u32 = 8;

/// Sub-pixel steps per pixel: `1 << SUBPIXEL_BITS` = 256.
pub const SUBPIXEL_SCALE: i32 = 1 << SUBPIXEL_BITS;

/// The largest magnitude of a raw snapped coordinate, `2^29` (= 2,097,152 px).
pub const MAX_RAW: i32 = 1 << 29;

/// A window coordinate in pixels with 8 fractional bits (1/256 pixel), exact.
///
/// The raw value is `round(pixels * 256)` (ties away from zero) and lies in `-MAX_RAW..=MAX_RAW`.
///
/// ```
/// use nyquist_geometry::fixed::Fixed8;
/// let x = Fixed8::from_f32(10.5).unwrap();
/// assert_eq!(x.raw(), 10 * 256 + 128);
/// assert_eq!(x.to_f32(), 10.5);
/// assert!(Fixed8::from_f32(f32::NAN).is_none());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Fixed8(i32);

impl Fixed8 {
    /// Zero pixels.
    pub const ZERO: Self = Self(0);

    /// The value with this raw representation (`raw / 256` pixels), or `None` when
    /// `|raw| > MAX_RAW`.
    #[must_use]
    pub const fn from_raw(raw: i32) -> Option<Self> {
        if raw >= -MAX_RAW && raw <= MAX_RAW {
            Some(Self(raw))
        } else {
            None
        }
    }

    /// A whole number of pixels, or `None` when out of range.
    #[must_use]
    pub const fn from_int(pixels: i32) -> Option<Self> {
        if pixels >= -(MAX_RAW >> SUBPIXEL_BITS) && pixels <= (MAX_RAW >> SUBPIXEL_BITS) {
            Some(Self(pixels << SUBPIXEL_BITS))
        } else {
            None
        }
    }

    /// Snaps `pixels` to the nearest 1/256 (ties away from zero); `None` for NaN, infinities and values
    /// beyond +-2,097,152 px.
    #[must_use]
    pub fn from_f32(pixels: f32) -> Option<Self> {
        Self::from_f64(f64::from(pixels))
    }

    /// Snaps `pixels` to the nearest 1/256 (ties away from zero); `None` for NaN, infinities and values
    /// beyond +-2,097,152 px.
    #[must_use]
    pub fn from_f64(pixels: f64) -> Option<Self> {
        // Scaling by 256 is exact; the single rounding is round (half away from zero).
        let scaled = (pixels * f64::from(SUBPIXEL_SCALE)).round();
        if scaled.is_finite() && scaled.abs() <= f64::from(MAX_RAW) {
            // In range, so the conversion is exact.
            Some(Self(scaled as i32))
        } else {
            None
        }
    }

    /// The raw value in 1/256 pixel.
    #[must_use]
    pub const fn raw(self) -> i32 {
        self.0
    }

    /// The value in pixels: exact while `|raw| <= 2^24` (65,536 px), the nearest `f32` beyond.
    #[must_use]
    pub fn to_f32(self) -> f32 {
        self.0 as f32 / SUBPIXEL_SCALE as f32
    }

    /// The value in pixels, exact.
    #[must_use]
    pub fn to_f64(self) -> f64 {
        f64::from(self.0) / f64::from(SUBPIXEL_SCALE)
    }
}

/// A snapped window-space point (x right, y down), both coordinates [`Fixed8`].
///
/// ```
/// use nyquist_geometry::fixed::FixedPoint;
/// use nyquist_math::glam::Vec2;
/// let p = FixedPoint::snap(Vec2::new(1.0 / 512.0, 3.0)).unwrap(); // a tie: away from zero
/// assert_eq!((p.x.raw(), p.y.raw()), (1, 768));
/// assert_eq!(FixedPoint::pixel_center(2, 5).to_vec2(), Vec2::new(2.5, 5.5));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct FixedPoint {
    /// Horizontal coordinate, pixels to the right of the left edge of the image.
    pub x: Fixed8,
    /// Vertical coordinate, pixels down from the top edge of the image.
    pub y: Fixed8,
}

impl FixedPoint {
    /// The point from two coordinates.
    #[must_use]
    pub const fn new(x: Fixed8, y: Fixed8) -> Self {
        Self { x, y }
    }

    /// The point with these raw coordinates (1/256 px), or `None` when either is out of range.
    #[must_use]
    pub const fn from_raw(x: i32, y: i32) -> Option<Self> {
        match (Fixed8::from_raw(x), Fixed8::from_raw(y)) {
            (Some(x), Some(y)) => Some(Self { x, y }),
            _ => None,
        }
    }

    /// Snaps a window position to 1/256 px (ties away from zero); `None` for non-finite or
    /// out-of-range coordinates.
    #[must_use]
    pub fn snap(p: Vec2) -> Option<Self> {
        Some(Self {
            x: Fixed8::from_f32(p.x)?,
            y: Fixed8::from_f32(p.y)?,
        })
    }

    /// Snaps an `f64` window position to 1/256 px (ties away from zero).
    #[must_use]
    pub fn snap_f64(p: DVec2) -> Option<Self> {
        Some(Self {
            x: Fixed8::from_f64(p.x)?,
            y: Fixed8::from_f64(p.y)?,
        })
    }

    /// The single-sample position of pixel `(i, j)`: `(i + 0.5, j + 0.5)`.
    ///
    /// # Panics
    ///
    /// When the pixel lies beyond the representable range (|i|, |j| > 2,097,150).
    #[must_use]
    pub fn pixel_center(i: i32, j: i32) -> Self {
        let half = SUBPIXEL_SCALE / 2;
        Self::from_raw(i * SUBPIXEL_SCALE + half, j * SUBPIXEL_SCALE + half)
            .expect("pixel centre out of the fixed-point range")
    }

    /// The point in pixels.
    #[must_use]
    pub fn to_vec2(self) -> Vec2 {
        Vec2::new(self.x.to_f32(), self.y.to_f32())
    }

    /// The point in pixels, exact.
    #[must_use]
    pub fn to_dvec2(self) -> DVec2 {
        DVec2::new(self.x.to_f64(), self.y.to_f64())
    }
}

/// Twice the signed area of `a, b, c`, exactly: `(b - a) x (c - a)` in units of (1/256 px)^2.
///
/// Positive when the points turn counter-clockwise in the axes' own sense, which in y-down window
/// space is clockwise on screen; zero exactly when they are collinear. Never overflows (see the
/// module docs on range).
///
/// ```
/// use nyquist_geometry::fixed::{orient2d_fixed, FixedPoint};
/// let p = |x, y| FixedPoint::from_raw(x, y).unwrap();
/// assert_eq!(orient2d_fixed(p(0, 0), p(256, 0), p(0, 256)), 65536);
/// assert_eq!(orient2d_fixed(p(0, 0), p(256, 256), p(512, 512)), 0);
/// ```
#[must_use]
pub fn orient2d_fixed(a: FixedPoint, b: FixedPoint, c: FixedPoint) -> i64 {
    let (ax, ay) = (i64::from(a.x.raw()), i64::from(a.y.raw()));
    let (bx, by) = (i64::from(b.x.raw()), i64::from(b.y.raw()));
    let (cx, cy) = (i64::from(c.x.raw()), i64::from(c.y.raw()));
    (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
}

/// The edge function of edge `a -> b` at `p`: [`orient2d_fixed`]`(a, b, p)`.
#[must_use]
pub fn edge_function_fixed(a: FixedPoint, b: FixedPoint, p: FixedPoint) -> i64 {
    orient2d_fixed(a, b, p)
}

/// The three edge functions of `tri` at `p`, edge `i` opposite vertex `i`:
/// `[E(v1, v2), E(v2, v0), E(v0, v1)]`. For a positively oriented triangle they are the unnormalized
/// barycentric coordinates of `p` (their sum is `orient2d_fixed(v0, v1, v2)`).
#[must_use]
pub fn edge_functions(tri: [FixedPoint; 3], p: FixedPoint) -> [i64; 3] {
    let [a, b, c] = tri;
    [
        orient2d_fixed(b, c, p),
        orient2d_fixed(c, a, p),
        orient2d_fixed(a, b, p),
    ]
}

/// Whether edge `a -> b` of a positively oriented triangle (see [`orient2d_fixed`]) is a top or
/// a left edge in y-down window space: `dy < 0 || (dy == 0 && dx > 0)` with `(dx, dy) = b - a`.
///
/// ```
/// use nyquist_geometry::fixed::{is_top_left, FixedPoint};
/// let p = |x, y| FixedPoint::from_raw(x, y).unwrap();
/// assert!(is_top_left(p(0, 0), p(256, 0)));   // going right: interior below, a top edge
/// assert!(!is_top_left(p(256, 0), p(0, 0)));  // the same edge seen from the other side
/// assert!(is_top_left(p(0, 256), p(0, 0)));   // going up: interior to the right, a left edge
/// ```
#[must_use]
pub fn is_top_left(a: FixedPoint, b: FixedPoint) -> bool {
    let dx = i64::from(b.x.raw()) - i64::from(a.x.raw());
    let dy = i64::from(b.y.raw()) - i64::from(a.y.raw());
    dy < 0 || (dy == 0 && dx > 0)
}

/// The bias that turns the top-left rule into one comparison: `0` for a top-left edge, `-1`
/// otherwise, so that a sample is inside the edge exactly when `edge + bias >= 0`.
///
/// Rasterizers add it to the edge function at setup and then test `>= 0` (or `> -1`) at every
/// sample.
#[must_use]
pub fn top_left_bias(a: FixedPoint, b: FixedPoint) -> i64 {
    if is_top_left(a, b) { 0 } else { -1 }
}

/// The orientation of a snapped triangle, exactly (see [`crate::Orientation`]).
#[must_use]
pub fn orientation_fixed(tri: [FixedPoint; 3]) -> crate::Orientation {
    crate::Orientation::from_sign(orient2d_fixed(tri[0], tri[1], tri[2]).signum() as i32)
}

/// Exact inside test of a snapped sample against a snapped triangle of either winding, with the
/// top-left rule for samples exactly on an edge. Degenerate (zero-area) triangles contain nothing.
///
/// ```
/// use nyquist_geometry::fixed::{inside_fixed, FixedPoint};
/// let p = |x, y| FixedPoint::from_raw(x * 256, y * 256).unwrap();
/// let tri = [p(0, 0), p(4, 0), p(0, 4)];
/// assert!(inside_fixed(tri, FixedPoint::pixel_center(0, 0)));
/// assert!(inside_fixed(tri, p(1, 0)));  // on the top edge: owned
/// assert!(!inside_fixed(tri, p(2, 2))); // on the hypotenuse, a right/bottom edge: not owned
/// assert!(inside_fixed([tri[0], tri[2], tri[1]], p(1, 0))); // winding does not matter
/// ```
#[must_use]
pub fn inside_fixed(tri: [FixedPoint; 3], p: FixedPoint) -> bool {
    let [a, mut b, mut c] = tri;
    let area2 = orient2d_fixed(a, b, c);
    if area2 == 0 {
        return false;
    }
    if area2 < 0 {
        std::mem::swap(&mut b, &mut c);
    }
    let edges = [(b, c), (c, a), (a, b)];
    edges
        .iter()
        .all(|&(e0, e1)| edge_function_fixed(e0, e1, p) + top_left_bias(e0, e1) >= 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i32, y: i32) -> FixedPoint {
        FixedPoint::from_raw(x, y).unwrap()
    }

    #[test]
    fn snapping_rounds_to_nearest_ties_away_from_zero() {
        assert_eq!(Fixed8::from_f32(0.5 / 256.0).unwrap().raw(), 1);
        assert_eq!(Fixed8::from_f32(-0.5 / 256.0).unwrap().raw(), -1);
        assert_eq!(Fixed8::from_f32(1.5 / 256.0).unwrap().raw(), 2);
        assert_eq!(Fixed8::from_f32(2.5 / 256.0).unwrap().raw(), 3);
        assert_eq!(Fixed8::from_f32(-2.5 / 256.0).unwrap().raw(), -3);
        assert_eq!(Fixed8::from_f32(0.49 / 256.0).unwrap().raw(), 0);
        assert_eq!(Fixed8::from_f32(0.6 / 256.0).unwrap().raw(), 1);
        assert_eq!(Fixed8::from_f32(-0.6 / 256.0).unwrap().raw(), -1);
        // The largest f32 below a tie must not be pushed over it (no f32 `x + 0.5` shortcut).
        let below_tie = f32::from_bits((0.5f32 / 256.0).to_bits() - 1);
        assert_eq!(Fixed8::from_f32(below_tie).unwrap().raw(), 0);
        assert_eq!(Fixed8::from_f32(16384.0).unwrap().raw(), 16384 * 256);
    }

    #[test]
    fn snapping_rejects_non_finite_and_out_of_range() {
        for v in [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            3.0e6,
            -3.0e6,
            f32::MAX,
        ] {
            assert_eq!(Fixed8::from_f32(v), None, "{v}");
        }
        assert_eq!(Fixed8::from_f64(2_097_152.0).unwrap().raw(), MAX_RAW);
        assert_eq!(Fixed8::from_f64(-2_097_152.0).unwrap().raw(), -MAX_RAW);
        assert_eq!(Fixed8::from_f64(2_097_152.01), None);
        assert_eq!(Fixed8::from_raw(MAX_RAW + 1), None);
        assert_eq!(Fixed8::from_int(2_097_152).unwrap().raw(), MAX_RAW);
        assert_eq!(Fixed8::from_int(-2_097_152).unwrap().raw(), -MAX_RAW);
        assert_eq!(Fixed8::from_int(2_097_153), None);
    }

    #[test]
    fn extreme_edge_function_does_not_overflow() {
        let m = MAX_RAW;
        let (a, b, c) = (p(-m, -m), p(m, -m), p(-m, m));
        let expected = (2 * i64::from(m)) * (2 * i64::from(m));
        assert_eq!(orient2d_fixed(a, b, c), expected);
        assert_eq!(orient2d_fixed(a, c, b), -expected);
        assert_eq!(edge_function_fixed(b, c, a), expected);
    }

    #[test]
    fn edge_functions_sum_to_twice_the_area() {
        let tri = [p(10, 20), p(900, -40), p(-300, 700)];
        let e = edge_functions(tri, p(123, 456));
        assert_eq!(
            e.iter().sum::<i64>(),
            orient2d_fixed(tri[0], tri[1], tri[2])
        );
    }

    #[test]
    fn shared_edge_samples_are_owned_exactly_once() {
        // A square split along its diagonal, samples on a fine grid including every edge.
        let (a, b, c, d) = (p(0, 0), p(1024, 0), p(1024, 1024), p(0, 1024));
        let t1 = [a, b, c];
        let t2 = [a, c, d];
        for y in (0..=1024).step_by(32) {
            for x in (0..=1024).step_by(32) {
                let s = p(x, y);
                let hits = u32::from(inside_fixed(t1, s)) + u32::from(inside_fixed(t2, s));
                let strictly_inside_square = x < 1024 && y < 1024;
                // The square's own top and left edges are owned; its right and bottom are not.
                assert_eq!(hits, u32::from(strictly_inside_square), "sample ({x}, {y})");
            }
        }
    }

    #[test]
    fn degenerate_triangles_cover_nothing() {
        let tri = [p(0, 0), p(256, 256), p(512, 512)];
        assert!(!inside_fixed(tri, p(256, 256)));
        assert!(!inside_fixed([p(5, 5); 3], p(5, 5)));
        assert_eq!(orientation_fixed(tri), crate::Orientation::Degenerate);
    }
}
