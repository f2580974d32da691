//! Lines in window space: which pixels a segment lights, exactly, and (optionally) how much.
//!
//! In: two endpoints in window pixels (x right, y down, pixel `(i, j)` covering
//! `[i, i+1) x [j, j+1)`), and a clip rectangle. Out: the pixels, in order along the line's major
//! axis, with depth interpolated linearly in window space (as for triangles).
//!
//! ## The rules
//! A line is **x-major** when `|dx| >= |dy|` and **y-major** otherwise; below, "major" and
//! "minor" are x and y for x-major lines and the other way round. Both rules are geometric (they
//! never look at which endpoint comes first), so reversing a line gives the same pixels, in the
//! same order, with bit-identical depths: every line is walked from its smaller endpoint in
//! (major, minor) order.
//!
//! - **Subpixel lines** ([`line_pixels`], [`draw_lines`]), the rule of GL's "diamond exit" family
//!   in its exact column form: endpoints are snapped to 1/256 pixel like triangle vertices
//!   (round half away from zero); the line lights one pixel per major-axis pixel centre `c`
//!   (`c = i + 0.5`) with `min <= c < max` along the major axis (half-open: where a polyline
//!   goes on in the same major direction, its shared vertex's column is lit by exactly one of the
//!   two edges; where it turns back, as at a triangle's left- or rightmost corner, by both or by
//!   neither, so a sharp tip may end one column short, as GL's lines do); that pixel's
//!   minor index is `floor(v(c))`, `v` the segment's exact minor coordinate at `c`
//!   (`v` exactly on a pixel boundary belongs to the pixel below or to the right, as pixel
//!   `(i, j)` owns `[j, j+1)`). A line shorter than the distance between two centres may light
//!   nothing; a zero-length line lights nothing. It differs from D3D's diamond-exit test only for
//!   lines that pass a pixel's diamond without crossing its major-axis centre line.
//! - **Integer Bresenham** ([`bresenham`], [`bresenham_clipped`]), the course's line: endpoints
//!   are pixels, both included, so a line lights exactly `max(|dx|, |dy|) + 1` pixels,
//!   8-connected. It is the subpixel rule applied to the two pixel centres, plus the far endpoint:
//!   when the exact line passes half-way between two pixels, the one with the larger minor index
//!   wins (`floor(v + 1/2)`, round half up). A zero-length line lights its one pixel.
//! - **Antialiased lines** ([`wu_line`], Xiaolin Wu 1991): per major-axis pixel column the line
//!   splits a coverage `g` between the two pixels whose centres bracket `v(c)`, in proportion to
//!   the distance (`1 - f` and `f`), so the column's weighted centre is exactly `v(c)`; `g` is the
//!   length of the column's overlap with the segment's major extent, so the end columns fade.
//!   Coverage is in `[0, 1]`.
//!
//! ## Exactness and limits
//! Every minor index comes from one exact integer division (`i128` where needed) or from the
//! integer stepping that reproduces it (a Bresenham error term); tests compare the two in every
//! octant. Coordinates must be finite and within [`LINE_COORD_LIMIT`] pixels: anything else is a
//! [`LineError`], and [`draw_lines`] counts it as rejected instead of drawing. (Clip in clip
//! space first, as for triangles.) Clipping to the rectangle first restricts the major range
//! to the rectangle, then finds the minor range by binary search on the exact formula, so a line
//! costs time only for the pixels it lights inside the rectangle, and clipping lights exactly
//! the pixels that drawing everything and masking would.
//!
//! ```
//! use nyquist_raster::PixelRect;
//! use nyquist_raster::line::{bresenham, line_pixels};
//! // The course's Bresenham: both ends, 8-connected, max(|dx|, |dy|) + 1 pixels; at x = 1 and
//! // x = 3 the line is exactly half-way between two rows, and the lower row (larger y) wins.
//! let px: Vec<(i32, i32)> = bresenham((0, 0), (4, 2)).collect();
//! assert_eq!(px, [(0, 0), (1, 1), (2, 1), (3, 2), (4, 2)]);
//! // Subpixel: one pixel per column centre in [0.5, 4.5): columns 0 to 3.
//! let rect = PixelRect::new(0, 0, 8, 8);
//! let ys: Vec<i32> = line_pixels([0.5, 0.5, 0.0], [4.5, 2.5, 1.0], rect).unwrap()
//!     .map(|p| p.y).collect();
//! assert_eq!(ys, [0, 1, 1, 2]);
//! ```

use crate::sample::SUBPIXEL_ONE;
use crate::setup::PixelRect;
use std::fmt;

/// The largest `|x|` or `|y|` of a line's endpoint, in pixels (2^22): snapped to 1/256 pixel a
/// coordinate then fits 31 bits, and the exact divisions fit `i128`.
pub const LINE_COORD_LIMIT: f32 = 4_194_304.0;

/// Why a line cannot be drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LineError {
    /// An endpoint coordinate is NaN or infinite.
    NonFinite,
    /// An endpoint coordinate lies beyond [`LINE_COORD_LIMIT`] pixels.
    OutOfRange,
}

impl fmt::Display for LineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => write!(f, "line endpoint is not finite"),
            Self::OutOfRange => write!(
                f,
                "line endpoint lies beyond {LINE_COORD_LIMIT} pixels (clip it in clip space first)"
            ),
        }
    }
}

impl std::error::Error for LineError {}

/// One lit pixel of a subpixel line, with its window-space depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinePixel {
    /// Column.
    pub x: i32,
    /// Row.
    pub y: i32,
    /// Depth, linear in window space between the endpoints' at the pixel's major-axis centre.
    pub depth: f32,
}

/// One pixel of an antialiased line and how much of it the line covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WuPixel {
    /// Column.
    pub x: i32,
    /// Row.
    pub y: i32,
    /// Coverage in `(0, 1]`.
    pub coverage: f32,
}

/// What [`draw_lines`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LineStats {
    /// Lines walked (drawn, even if no pixel of them was inside the rectangle).
    pub drawn: usize,
    /// Pixels lit inside the rectangle.
    pub pixels: usize,
    /// Lines rejected for a non-finite or out-of-range endpoint.
    pub rejected: usize,
}

/// The exact walk every line here shares: for major index `i` in `i..end`, the minor index
/// `floor((a + b i) / d)`, with `d > 0` and `|b| <= d` so that each step moves it by at most one.
/// `q` and `r` are that quotient and its remainder at `i`: a Bresenham error term.
#[derive(Clone, Debug)]
struct Walk {
    x_major: bool,
    i: i64,
    end: i64,
    q: i64,
    r: i64,
    b: i64,
    d: i64,
}

/// A line in the walk's terms before any range is chosen (coordinates in units of `1/s` pixel,
/// pixel centres at `s i + s/2`), ordered from its smaller endpoint in (major, minor) order.
#[derive(Clone, Copy, Debug)]
struct Setup {
    x_major: bool,
    /// The ordered endpoints along (major, minor).
    u0: i64,
    u1: i64,
    v0: i64,
    v1: i64,
    a: i128,
    b: i64,
    d: i64,
    s: i64,
}

impl Setup {
    fn new(p0: (i64, i64), p1: (i64, i64), s: i64) -> Self {
        let x_major = (p1.0 - p0.0).abs() >= (p1.1 - p0.1).abs();
        let swap = |p: (i64, i64)| if x_major { p } else { (p.1, p.0) };
        let (q0, q1) = (swap(p0), swap(p1));
        let ((u0, v0), (u1, v1)) = if q0 <= q1 { (q0, q1) } else { (q1, q0) };
        let (du, dv) = (u1 - u0, v1 - v0);
        let (a, b, d) = if du == 0 {
            // A point: the minor index is floor(v0 / s) everywhere.
            (i128::from(v0), 0, s)
        } else {
            // v(c) = v0 + (c - u0) dv / du at c = s i + s/2; minor index floor(v(c) / s).
            let a = i128::from(v0) * i128::from(du) + i128::from(s / 2 - u0) * i128::from(dv);
            (a, s * dv, s * du)
        };
        Self {
            x_major,
            u0,
            u1,
            v0,
            v1,
            a,
            b,
            d,
            s,
        }
    }

    /// The exact minor index at major index `i`.
    fn minor_at(&self, i: i64) -> i64 {
        floor_div_rem(self.a + i128::from(self.b) * i128::from(i), self.d).0
    }

    /// Major indices whose centres `s i + s/2` lie in `[u0, u1)` (`inclusive`: `[u0, u1]`).
    fn major_range(&self, inclusive: bool) -> (i64, i64) {
        let half = self.s / 2;
        let ceil_div = |n: i64, d: i64| -(-n).div_euclid(d);
        let start = ceil_div(self.u0 - half, self.s);
        let end = if inclusive {
            (self.u1 - half).div_euclid(self.s) + 1
        } else {
            ceil_div(self.u1 - half, self.s)
        };
        (start, end.max(start))
    }

    /// The walk over `range` of major indices, cut to `rect` (major range, then the minor range
    /// by binary search: the minor index is monotone along the walk).
    fn walk(&self, range: (i64, i64), rect: Option<PixelRect>) -> Walk {
        let (mut start, mut end) = range;
        if let Some(r) = rect {
            let (m0, m1, n0, n1) = if self.x_major {
                (r.x0, r.x1, r.y0, r.y1)
            } else {
                (r.y0, r.y1, r.x0, r.x1)
            };
            start = start.max(i64::from(m0));
            end = end.min(i64::from(m1)).max(start);
            let (n0, n1) = (i64::from(n0), i64::from(n1));
            // Every minor index lies between the endpoints' (the centres lie between them).
            let inside = self.v0.min(self.v1).div_euclid(self.s) >= n0
                && self.v0.max(self.v1).div_euclid(self.s) < n1;
            let first = |past: &dyn Fn(i64) -> bool| first_where(start, end, past);
            let (lo, hi) = if inside {
                (start, end)
            } else if self.b >= 0 {
                (
                    first(&|i| self.minor_at(i) >= n0),
                    first(&|i| self.minor_at(i) >= n1),
                )
            } else {
                (
                    first(&|i| self.minor_at(i) < n1),
                    first(&|i| self.minor_at(i) < n0),
                )
            };
            start = lo;
            end = hi.max(lo);
        }
        let (q, r) = floor_div_rem(self.a + i128::from(self.b) * i128::from(start), self.d);
        Walk {
            x_major: self.x_major,
            i: start,
            end,
            q,
            r,
            b: self.b,
            d: self.d,
        }
    }
}

/// The first index in `lo..hi` where `past` holds, `past` holding on a suffix of the range
/// (`hi` if nowhere): a binary search.
fn first_where(mut lo: i64, mut hi: i64, past: &dyn Fn(i64) -> bool) -> i64 {
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if past(mid) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo
}

/// `floor(num / d)` and the remainder in `[0, d)`, for `d > 0`; in `i64` when `num` fits (a
/// 128-bit division is a slow library call).
#[inline]
fn floor_div_rem(num: i128, d: i64) -> (i64, i64) {
    match i64::try_from(num) {
        Ok(n) => (n.div_euclid(d), n.rem_euclid(d)),
        Err(_) => {
            let d = i128::from(d);
            (num.div_euclid(d) as i64, num.rem_euclid(d) as i64)
        }
    }
}

impl Walk {
    /// The next `(major, minor)` index pair.
    #[inline]
    fn step(&mut self) -> Option<(i64, i64)> {
        if self.i >= self.end {
            return None;
        }
        let out = (self.i, self.q);
        self.i += 1;
        self.r += self.b;
        if self.r >= self.d {
            self.r -= self.d;
            self.q += 1;
        } else if self.r < 0 {
            self.r += self.d;
            self.q -= 1;
        }
        Some(out)
    }

    /// `(x, y)` of a `(major, minor)` pair.
    #[inline]
    fn xy(&self, (u, v): (i64, i64)) -> (i32, i32) {
        let (x, y) = if self.x_major { (u, v) } else { (v, u) };
        (x as i32, y as i32)
    }

    fn len(&self) -> usize {
        (self.end - self.i).max(0) as usize
    }
}

/// The pixels of an integer Bresenham line (see [`bresenham`]).
#[derive(Clone, Debug)]
pub struct Bresenham {
    walk: Walk,
}

impl Iterator for Bresenham {
    type Item = (i32, i32);

    #[inline]
    fn next(&mut self) -> Option<(i32, i32)> {
        let p = self.walk.step()?;
        Some(self.walk.xy(p))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.walk.len();
        (n, Some(n))
    }
}

impl ExactSizeIterator for Bresenham {}

/// The pixels of the integer Bresenham line from pixel `p0` to pixel `p1`, both included: exactly
/// `max(|dx|, |dy|) + 1` pixels, 8-connected, the same set (and order) for `p1` to `p0`; ties go
/// to the larger minor index (see the [module docs](self)).
///
/// ```
/// use nyquist_raster::line::bresenham;
/// assert_eq!(bresenham((0, 0), (2, 1)).collect::<Vec<_>>(), [(0, 0), (1, 1), (2, 1)]);
/// assert_eq!(bresenham((3, 3), (3, 3)).len(), 1);
/// ```
pub fn bresenham(p0: (i32, i32), p1: (i32, i32)) -> Bresenham {
    let (setup, range) = bresenham_setup(p0, p1);
    Bresenham {
        walk: setup.walk(range, None),
    }
}

/// [`bresenham`] restricted to the pixels inside `rect`, found without walking the others.
///
/// ```
/// use nyquist_raster::{PixelRect, line::bresenham_clipped};
/// let far = bresenham_clipped((-1_000_000_000, 5), (1_000_000_000, 5), PixelRect::new(0, 0, 4, 8));
/// assert_eq!(far.collect::<Vec<_>>(), [(0, 5), (1, 5), (2, 5), (3, 5)]);
/// ```
pub fn bresenham_clipped(p0: (i32, i32), p1: (i32, i32), rect: PixelRect) -> Bresenham {
    let (setup, range) = bresenham_setup(p0, p1);
    Bresenham {
        walk: setup.walk(range, Some(rect)),
    }
}

fn bresenham_setup(p0: (i32, i32), p1: (i32, i32)) -> (Setup, (i64, i64)) {
    // Pixel centres in half-pixel units: 2 x + 1.
    let half = |p: (i32, i32)| (2 * i64::from(p.0) + 1, 2 * i64::from(p.1) + 1);
    let setup = Setup::new(half(p0), half(p1), 2);
    // The far centre is included; with endpoints on centres, ties (v(c) on a pixel boundary,
    // i.e. half-way between two centres) go to the larger index, as floor does.
    let range = setup.major_range(true);
    (setup, range)
}

/// The pixels of a subpixel line (see [`line_pixels`]).
#[derive(Clone, Debug)]
pub struct LinePixels {
    walk: Walk,
    /// Depth at the first endpoint (in walk order) and its slope per 1/256 pixel of major axis.
    z0: f64,
    dz: f64,
    u0: i64,
}

impl Iterator for LinePixels {
    type Item = LinePixel;

    #[inline]
    fn next(&mut self) -> Option<LinePixel> {
        let p = self.walk.step()?;
        let (x, y) = self.walk.xy(p);
        let centre = i64::from(SUBPIXEL_ONE) * p.0 + i64::from(SUBPIXEL_ONE / 2);
        let depth = (self.z0 + (centre - self.u0) as f64 * self.dz) as f32;
        Some(LinePixel { x, y, depth })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.walk.len();
        (n, Some(n))
    }
}

impl ExactSizeIterator for LinePixels {}

/// Snap a window coordinate to 1/256 pixel (round half away from zero, as triangle vertices).
fn snap_line(v: f32) -> Result<i64, LineError> {
    if !v.is_finite() {
        return Err(LineError::NonFinite);
    }
    if v.abs() > LINE_COORD_LIMIT {
        return Err(LineError::OutOfRange);
    }
    let t = f64::from(v) * f64::from(SUBPIXEL_ONE);
    Ok((t + 0.5f64.copysign(t)) as i64)
}

/// The pixels inside `rect` of the line from `p0` to `p1` (`[x, y, depth]` in window space),
/// by the subpixel rule of the [module docs](self): one pixel per major-axis pixel centre in
/// the half-open major extent, depth interpolated linearly.
///
/// # Errors
/// [`LineError`] for a NaN or infinite coordinate or one beyond [`LINE_COORD_LIMIT`] pixels
/// (depth is not checked: a NaN depth gives NaN depths).
///
/// ```
/// use nyquist_raster::{PixelRect, line::{line_pixels, LineError}};
/// let rect = PixelRect::new(0, 0, 16, 16);
/// let p: Vec<_> = line_pixels([1.5, 0.5, 0.0], [1.5, 4.5, 1.0], rect).unwrap().collect();
/// assert_eq!(p.len(), 4); // rows 0..4; row 4's centre is the far end, excluded
/// assert_eq!((p[2].x, p[2].y, p[2].depth), (1, 2, 0.5));
/// assert_eq!(line_pixels([f32::NAN, 0.0, 0.0], [1.0, 1.0, 0.0], rect).unwrap_err(),
///     LineError::NonFinite);
/// ```
pub fn line_pixels(p0: [f32; 3], p1: [f32; 3], rect: PixelRect) -> Result<LinePixels, LineError> {
    let a = (snap_line(p0[0])?, snap_line(p0[1])?);
    let b = (snap_line(p1[0])?, snap_line(p1[1])?);
    let setup = Setup::new(a, b, i64::from(SUBPIXEL_ONE));
    let range = setup.major_range(false);
    // The depth of the walk's first endpoint: the one Setup put first.
    let major = |p: (i64, i64)| if setup.x_major { p } else { (p.1, p.0) };
    let (first, second) = if major(a) <= major(b) {
        (p0[2], p1[2])
    } else {
        (p1[2], p0[2])
    };
    let du = setup.u1 - setup.u0;
    let dz = if du == 0 {
        0.0
    } else {
        (f64::from(second) - f64::from(first)) / du as f64
    };
    Ok(LinePixels {
        walk: setup.walk(range, Some(rect)),
        z0: f64::from(first),
        dz,
        u0: setup.u0,
    })
}

/// Draw `lines` (`[p0, p1]`, each `[x, y, depth]`) with [`line_pixels`], calling `plot` for each
/// pixel inside `rect`; lines with a bad endpoint are skipped and counted.
///
/// ```
/// use nyquist_raster::{PixelRect, line::draw_lines};
/// let rect = PixelRect::new(0, 0, 8, 8);
/// let mut lit = 0;
/// let lines = [[[0.0, 0.5, 0.0], [8.0, 0.5, 0.0]], [[f32::INFINITY, 0.0, 0.0], [1.0, 1.0, 0.0]]];
/// let stats = draw_lines(lines, rect, |_| lit += 1);
/// assert_eq!((stats.drawn, stats.pixels, stats.rejected, lit), (1, 8, 1, 8));
/// ```
pub fn draw_lines(
    lines: impl IntoIterator<Item = [[f32; 3]; 2]>,
    rect: PixelRect,
    mut plot: impl FnMut(LinePixel),
) -> LineStats {
    let mut stats = LineStats::default();
    for [p0, p1] in lines {
        match line_pixels(p0, p1, rect) {
            Ok(pixels) => {
                stats.drawn += 1;
                stats.pixels += pixels.len();
                pixels.for_each(&mut plot);
            }
            Err(_) => stats.rejected += 1,
        }
    }
    stats
}

/// The pixels of an antialiased line (see [`wu_line`]).
#[derive(Clone, Debug)]
pub struct WuPixels {
    x_major: bool,
    /// The next column and one past the last.
    i: i64,
    end: i64,
    /// The segment's major extent in 1/256 pixel, and its minor coordinate (in pixels, relative
    /// to pixel centres) at major coordinate 0, with the slope.
    u0: i64,
    u1: i64,
    v_at_0: f64,
    slope: f64,
    /// The rectangle's minor range.
    n0: i64,
    n1: i64,
    /// The second pixel of the current column, when it is still to come.
    pending: Option<WuPixel>,
}

impl WuPixels {
    /// The pixel row (minor index) just above or left of the line at column `i`'s centre, and
    /// the line's distance past that pixel's centre, in `[0, 1)`. Monotone in `i`.
    #[inline]
    fn minor(&self, i: i64) -> (i64, f64) {
        // The floor without a libm call (baseline x86-64 has no rounding instruction).
        let v = self.v_at_0 + (i as f64 + 0.5) * self.slope;
        let t = v as i64;
        let j = if (t as f64) > v { t - 1 } else { t };
        (j, v - j as f64)
    }

    /// Cut the columns to those with a pixel inside the rectangle's minor range, by binary
    /// search on [`WuPixels::minor`] (the same arithmetic as the walk, so nothing moves).
    fn clip_minor(&mut self) {
        let first = |past: &dyn Fn(i64) -> bool| first_where(self.i, self.end, past);
        let (n0, n1) = (self.n0, self.n1);
        let (lo, hi) = if self.slope >= 0.0 {
            (
                first(&|i| self.minor(i).0 + 1 >= n0),
                first(&|i| self.minor(i).0 >= n1),
            )
        } else {
            (
                first(&|i| self.minor(i).0 < n1),
                first(&|i| self.minor(i).0 + 1 < n0),
            )
        };
        self.i = lo;
        self.end = hi.max(lo);
    }

    fn pixel(&self, i: i64, j: i64, coverage: f64) -> Option<WuPixel> {
        if coverage <= 0.0 || j < self.n0 || j >= self.n1 {
            return None;
        }
        let (x, y) = if self.x_major { (i, j) } else { (j, i) };
        Some(WuPixel {
            x: x as i32,
            y: y as i32,
            coverage: coverage.min(1.0) as f32,
        })
    }
}

impl Iterator for WuPixels {
    type Item = WuPixel;

    fn next(&mut self) -> Option<WuPixel> {
        if let Some(p) = self.pending.take() {
            return Some(p);
        }
        let one = i64::from(SUBPIXEL_ONE);
        while self.i < self.end {
            let i = self.i;
            self.i += 1;
            // The column's overlap with the segment, in pixels.
            let lo = (i * one).max(self.u0);
            let hi = ((i + 1) * one).min(self.u1);
            let g = (hi - lo) as f64 * (1.0 / f64::from(SUBPIXEL_ONE));
            let (j, f) = self.minor(i);
            let first = self.pixel(i, j, g * (1.0 - f));
            self.pending = self.pixel(i, j + 1, g * f);
            match first {
                Some(p) => return Some(p),
                None => {
                    if let Some(p) = self.pending.take() {
                        return Some(p);
                    }
                }
            }
        }
        None
    }
}

/// The pixels inside `rect` of Xiaolin Wu's antialiased line from `p0` to `p1` (`[x, y]` in
/// window space), with coverage in `(0, 1]` (see the [module docs](self)); pixels of zero
/// coverage are left out. In a column both of whose pixels are inside, coverages sum to the
/// column's overlap with the line and are centred exactly on the line.
///
/// # Errors
/// [`LineError`] as for [`line_pixels`].
///
/// ```
/// use nyquist_raster::{PixelRect, line::wu_line};
/// let rect = PixelRect::new(0, 0, 8, 8);
/// // Horizontal at y = 2.25: a quarter pixel above row 2's centre, so 3/4 in row 2, 1/4 in 1.
/// let p: Vec<_> = wu_line([0.0, 2.25], [8.0, 2.25], rect).unwrap().collect();
/// assert_eq!(p.len(), 16);
/// assert_eq!((p[0].y, p[0].coverage, p[1].y, p[1].coverage), (1, 0.25, 2, 0.75));
/// ```
pub fn wu_line(p0: [f32; 2], p1: [f32; 2], rect: PixelRect) -> Result<WuPixels, LineError> {
    let a = (snap_line(p0[0])?, snap_line(p0[1])?);
    let b = (snap_line(p1[0])?, snap_line(p1[1])?);
    let one = i64::from(SUBPIXEL_ONE);
    let setup = Setup::new(a, b, one);
    let x_major = setup.x_major;
    let (m0, m1, n0, n1) = if x_major {
        (rect.x0, rect.x1, rect.y0, rect.y1)
    } else {
        (rect.y0, rect.y1, rect.x0, rect.x1)
    };
    let (u0, u1) = (setup.u0, setup.u1);
    let du = u1 - u0;
    // Columns the major extent [u0, u1] overlaps with positive length, cut to the rectangle.
    let first = u0.div_euclid(one).max(i64::from(m0));
    let end = if du == 0 {
        first
    } else {
        ((u1 - 1).div_euclid(one) + 1).min(i64::from(m1)).max(first)
    };
    let slope = if du == 0 {
        0.0
    } else {
        (setup.v1 - setup.v0) as f64 / du as f64
    };
    let (v0, u0p) = (setup.v0 as f64 / one as f64, u0 as f64 / one as f64);
    let mut pixels = WuPixels {
        x_major,
        i: first,
        end,
        u0,
        u1,
        v_at_0: v0 - u0p * slope - 0.5,
        slope,
        n0: i64::from(n0),
        n1: i64::from(n1),
        pending: None,
    };
    pixels.clip_minor();
    Ok(pixels)
}
