//! Triangle setup: from window-space vertices to integer edge equations.
//!
//! In: three [`WindowVertex`]es (pixel units, y down), the cull mode and the pixel rectangle that
//! may be written. Out: a [`TriangleSetup`] holding the snapped edge functions with the top-left
//! rule folded in, the sample-aware bounding box, the depth plane and the barycentric planes the
//! fragment stage interpolates with; or `None` when the triangle covers no sample (zero area after
//! snapping, culled, outside the rectangle, non-finite or outside the guard band).
//!
//! ## Edge functions
//! Positions are snapped to 1/256 pixel (round to nearest). For the edge from `a` to `b`,
//! `E(p) = (b.x - a.x)(p.y - a.y) - (b.y - a.y)(p.x - a.x)`: a cross product, exact in `i64`
//! (|coordinates| <= 2^22 inside the guard band, so |E| < 2^47). Edge `i` is the one opposite
//! vertex `i`, so `E_i(v_i)` is twice the signed area and `E_i / area2` is barycentric `i`.
//! Triangles wound the other way have their edge functions negated, so inside is always
//! `E_i > 0`.
//!
//! ## The top-left rule
//! A sample exactly on an edge (`E_i = 0`) belongs to the triangle only if the edge is a top edge
//! (horizontal, inside below it, y down) or a left edge (inside to its right). With
//! `E = A x + B y + C` and inside positive, that is `A > 0 || (A == 0 && B > 0)`. We fold it into
//! the constant: non-top-left edges get `C - 1`, and a sample is inside when every `E_i >= 0`.
//! Two triangles sharing an edge see it with opposite signs, so exactly one of them owns every
//! sample on it: no gaps, no double hits.

use crate::coverage::SMALL_EXTENT;
use crate::sample::{SUBPIXEL_BITS, SUBPIXEL_ONE, SampleCount};

/// Half-extent of the guard band in pixels: window positions must satisfy |x|, |y| <= this.
/// Primitives reaching further must be clipped before rasterization (nyquist-geometry does it in
/// clip space).
pub const GUARD_BAND_PX: f32 = 16384.0;

/// A vertex after the perspective divide and the viewport transform.
///
/// `x`, `y` are window coordinates in pixels (origin top-left, y down), `z` is the depth that is
/// interpolated linearly in window space and tested, and `inv_w` is `1 / w_clip`, used for
/// perspective-correct interpolation.
///
/// ```
/// use nyquist_raster::WindowVertex;
/// let v = WindowVertex::new(10.0, 20.0, 0.5, 1.0);
/// assert_eq!((v.x, v.y), (10.0, 20.0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowVertex {
    /// Window x in pixels, increasing to the right.
    pub x: f32,
    /// Window y in pixels, increasing downwards.
    pub y: f32,
    /// Depth, interpolated linearly in window space.
    pub z: f32,
    /// `1 / w` of the clip-space position.
    pub inv_w: f32,
}

impl WindowVertex {
    /// A window-space vertex.
    ///
    /// ```
    /// # use nyquist_raster::WindowVertex;
    /// assert_eq!(WindowVertex::new(1.0, 2.0, 3.0, 4.0).inv_w, 4.0);
    /// ```
    pub const fn new(x: f32, y: f32, z: f32, inv_w: f32) -> Self {
        Self { x, y, z, inv_w }
    }
}

/// Which winding counts as front-facing, as seen in y-up normalized device coordinates (which is
/// also how the triangle looks on screen).
///
/// OpenGL's default, and the course's, is counter-clockwise. Window y points down, so in window
/// coordinates a counter-clockwise triangle has a negative cross product
/// `(v1 - v0) x (v2 - v0)`.
///
/// ```
/// use nyquist_raster::*;
/// // Counter-clockwise as seen on screen: top, bottom-left, bottom-right.
/// let v = [WindowVertex::new(4.0, 0.0, 0.5, 1.0), WindowVertex::new(0.0, 8.0, 0.5, 1.0),
///          WindowVertex::new(8.0, 8.0, 0.5, 1.0)];
/// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
///     PixelRect::new(0, 0, 8, 8), SampleCount::X1).unwrap();
/// assert!(t.front_facing);
/// assert_eq!(TriangleSetup::new(&v, CullMode::Front, FrontFace::CounterClockwise,
///     PixelRect::new(0, 0, 8, 8), SampleCount::X1), Err(Rejection::Culled));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FrontFace {
    /// Counter-clockwise in y-up NDC (clockwise in the window) is front-facing.
    #[default]
    CounterClockwise,
    /// Clockwise in y-up NDC is front-facing.
    Clockwise,
}

/// Which faces are discarded before rasterization.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CullMode {
    /// Draw both faces.
    #[default]
    None,
    /// Discard back faces.
    Back,
    /// Discard front faces.
    Front,
}

/// A rectangle of pixels, `x0..x1` by `y0..y1` (ends exclusive), in window coordinates.
///
/// ```
/// use nyquist_raster::PixelRect;
/// let r = PixelRect::new(0, 0, 4, 2);
/// assert_eq!((r.width(), r.height()), (4, 2));
/// assert!(PixelRect::new(3, 0, 3, 5).is_empty());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PixelRect {
    /// First column.
    pub x0: i32,
    /// First row.
    pub y0: i32,
    /// One past the last column.
    pub x1: i32,
    /// One past the last row.
    pub y1: i32,
}

impl PixelRect {
    /// The rectangle `x0..x1` by `y0..y1`.
    ///
    /// ```
    /// # use nyquist_raster::PixelRect;
    /// assert_eq!(PixelRect::new(1, 2, 3, 4).x1, 3);
    /// ```
    pub const fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        Self { x0, y0, x1, y1 }
    }

    /// Width in pixels (0 when empty).
    ///
    /// ```
    /// # use nyquist_raster::PixelRect;
    /// assert_eq!(PixelRect::new(5, 0, 2, 1).width(), 0);
    /// ```
    pub const fn width(&self) -> i32 {
        if self.x1 > self.x0 {
            self.x1 - self.x0
        } else {
            0
        }
    }

    /// Height in pixels (0 when empty).
    ///
    /// ```
    /// # use nyquist_raster::PixelRect;
    /// assert_eq!(PixelRect::new(0, 1, 1, 4).height(), 3);
    /// ```
    pub const fn height(&self) -> i32 {
        if self.y1 > self.y0 {
            self.y1 - self.y0
        } else {
            0
        }
    }

    /// True when the rectangle holds no pixel.
    ///
    /// ```
    /// # use nyquist_raster::PixelRect;
    /// assert!(!PixelRect::new(0, 0, 1, 1).is_empty());
    /// ```
    pub const fn is_empty(&self) -> bool {
        self.x1 <= self.x0 || self.y1 <= self.y0
    }

    /// The overlap of two rectangles (possibly empty).
    ///
    /// ```
    /// # use nyquist_raster::PixelRect;
    /// let r = PixelRect::new(0, 0, 4, 4).intersect(&PixelRect::new(2, 1, 9, 3));
    /// assert_eq!(r, PixelRect::new(2, 1, 4, 3));
    /// ```
    pub fn intersect(&self, other: &Self) -> Self {
        Self {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        }
    }
}

/// Snap a window coordinate to 1/256 pixel, rounding to nearest (ties away from zero).
///
/// Returns `None` for NaN, infinities and values outside the guard band.
///
/// ```
/// use nyquist_raster::snap;
/// assert_eq!(snap(1.5), Some(384));
/// assert_eq!(snap(0.001953125), Some(1)); // exactly half a unit rounds up
/// assert_eq!(snap(f32::NAN), None);
/// assert_eq!(snap(1e6), None);
/// ```
pub fn snap(v: f32) -> Option<i32> {
    if v.is_finite() && v.abs() <= GUARD_BAND_PX {
        // Exact in f64: |t| < 2^23 with at most 24 significant bits, so t + 0.5 does not round;
        // truncation then rounds half away from zero. (No libm `roundf`, which baseline x86-64
        // lacks as an instruction.)
        let t = f64::from(v) * f64::from(SUBPIXEL_ONE);
        Some((t + 0.5f64.copysign(t)) as i32)
    } else {
        None
    }
}

/// A window vertex with its position snapped to 1/256 pixel (nyquist-simd's record, whose
/// layout its vertex gathers read). `x` is [`SnappedVertex::INVALID`] when a coordinate is not
/// finite or lies outside the guard band (a snapped coordinate is at most 2^22 in magnitude,
/// never `i32::MIN`).
pub(crate) use nyquist_simd::SnappedVertex;

/// Snap `v`; an invalid vertex makes every triangle that uses it [`Rejection::OutOfRange`].
#[inline]
pub(crate) fn snap_vertex(v: &WindowVertex) -> SnappedVertex {
    match (snap(v.x), snap(v.y)) {
        (Some(x), Some(y)) if v.z.is_finite() && v.inv_w.is_finite() => SnappedVertex {
            x,
            y,
            z: v.z,
            inv_w: v.inv_w,
        },
        _ => SnappedVertex::default(),
    }
}

/// Why [`TriangleSetup::new`] produced nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    /// A coordinate was NaN or infinite, or outside the guard band.
    OutOfRange,
    /// Zero area after snapping.
    Degenerate,
    /// Removed by the cull mode.
    Culled,
    /// No sample of the triangle lies inside the target rectangle.
    Outside,
}

/// A triangle ready for coverage: integer edge functions with the fill rule folded in, a
/// sample-aware bounding box, and the planes of depth and barycentrics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TriangleSetup {
    /// Pixels that may hold a covered sample (bounding box clipped to the target).
    pub bbox: PixelRect,
    /// Edge coefficient of x, per edge (inside positive).
    pub(crate) a: [i32; 3],
    /// Edge coefficient of y, per edge.
    pub(crate) b: [i32; 3],
    /// Edge value at the fixed-point point `(bbox.x0 * 256, bbox.y0 * 256)`, fill-rule biased.
    pub(crate) c: [i64; 3],
    /// Depth at the bounding box's top-left pixel corner.
    pub(crate) z_origin: f32,
    /// Depth change per pixel in x.
    pub(crate) dzdx: f32,
    /// Depth change per pixel in y.
    pub(crate) dzdy: f32,
    /// True if the triangle is front-facing.
    pub front_facing: bool,
    /// True if coverage takes the small-triangle path, in `i32`: the triangle spans at most
    /// [`SMALL_EXTENT`] in x and in y. Decided once here, not per band.
    pub(crate) small: bool,
    /// Interpolation planes for the fragment stage.
    pub interp: Interpolator,
}

impl TriangleSetup {
    /// Set up a triangle for rasterization into `target` with `samples` per pixel.
    ///
    /// ```
    /// use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
    /// let v = [
    ///     WindowVertex::new(0.0, 0.0, 0.5, 1.0),
    ///     WindowVertex::new(4.0, 0.0, 0.5, 1.0),
    ///     WindowVertex::new(0.0, 4.0, 0.5, 1.0),
    /// ];
    /// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
    ///     PixelRect::new(0, 0, 8, 8), SampleCount::X1).unwrap();
    /// assert!(t.covers_sample(0, 0, 0, SampleCount::X1));
    /// assert!(!t.covers_sample(3, 3, 0, SampleCount::X1));
    /// ```
    pub fn new(
        v: &[WindowVertex; 3],
        cull: CullMode,
        front_face: FrontFace,
        target: PixelRect,
        samples: SampleCount,
    ) -> Result<Self, Rejection> {
        let snapped = [0, 1, 2].map(|i| snap_vertex(&v[i]));
        Self::from_snapped(&snapped, cull, front_face, target, samples)
    }

    /// [`TriangleSetup::new`] of vertices snapped beforehand (each vertex once, however many
    /// triangles share it).
    pub(crate) fn from_snapped(
        v: &[SnappedVertex; 3],
        cull: CullMode,
        front_face: FrontFace,
        target: PixelRect,
        samples: SampleCount,
    ) -> Result<Self, Rejection> {
        if v.iter().any(|v| v.x == SnappedVertex::INVALID) {
            return Err(Rejection::OutOfRange);
        }
        let x = [v[0].x, v[1].x, v[2].x];
        let y = [v[0].y, v[1].y, v[2].y];

        // Twice the signed area in window coordinates. Window y points down, so a positive area
        // is a triangle that is clockwise in y-up NDC, and counter-clockwise triangles (OpenGL's
        // front faces) have a negative area here.
        let area2 = i64::from(x[1] - x[0]) * i64::from(y[2] - y[0])
            - i64::from(y[1] - y[0]) * i64::from(x[2] - x[0]);
        if area2 == 0 {
            return Err(Rejection::Degenerate);
        }
        let positive = area2 > 0;
        let front_facing = match front_face {
            FrontFace::CounterClockwise => !positive,
            FrontFace::Clockwise => positive,
        };
        match cull {
            CullMode::Back if !front_facing => return Err(Rejection::Culled),
            CullMode::Front if front_facing => return Err(Rejection::Culled),
            _ => {}
        }

        // Sample-aware bounding box: pixel i holds samples at i*256 + [smin, smax].
        let (sx_min, sx_max, sy_min, sy_max) = samples.fixed_extent();
        let (min_x, max_x) = (x[0].min(x[1]).min(x[2]), x[0].max(x[1]).max(x[2]));
        let (min_y, max_y) = (y[0].min(y[1]).min(y[2]), y[0].max(y[1]).max(y[2]));
        // Floor division by 256 is an arithmetic shift; ceil(q / 256) = (q + 255) >> 8.
        let bbox = PixelRect {
            x0: (min_x - sx_max + SUBPIXEL_ONE - 1) >> SUBPIXEL_BITS,
            y0: (min_y - sy_max + SUBPIXEL_ONE - 1) >> SUBPIXEL_BITS,
            x1: ((max_x - sx_min) >> SUBPIXEL_BITS) + 1,
            y1: ((max_y - sy_min) >> SUBPIXEL_BITS) + 1,
        }
        .intersect(&target);
        if bbox.is_empty() {
            return Err(Rejection::Outside);
        }

        // Edge i runs from vertex i+1 to vertex i+2 (opposite vertex i).
        let sign: i64 = if positive { 1 } else { -1 };
        let ox = i64::from(bbox.x0) * i64::from(SUBPIXEL_ONE);
        let oy = i64::from(bbox.y0) * i64::from(SUBPIXEL_ONE);
        let mut a = [0i32; 3];
        let mut b = [0i32; 3];
        let mut c = [0i64; 3];
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let ai = -sign * i64::from(y[k] - y[j]);
            let bi = sign * i64::from(x[k] - x[j]);
            let ci = ai * (ox - i64::from(x[j])) + bi * (oy - i64::from(y[j]));
            let top_left = ai > 0 || (ai == 0 && bi > 0);
            a[i] = ai as i32;
            b[i] = bi as i32;
            c[i] = ci - i64::from(!top_left);
        }

        // Planes in f64 from the snapped positions, relative to vertex 0, rounded once to f32.
        let area = (area2 * sign) as f64; // > 0
        let px: [f64; 3] = x.map(|q| f64::from(q) / f64::from(SUBPIXEL_ONE));
        let py: [f64; 3] = y.map(|q| f64::from(q) / f64::from(SUBPIXEL_ONE));
        // d(bary_i)/dx = A_i * 256 / area (A in fixed units per fixed unit of x; area in fixed^2).
        let scale = f64::from(SUBPIXEL_ONE) / area;
        let dbdx = [0, 1, 2].map(|i| f64::from(a[i]) * scale);
        let dbdy = [0, 1, 2].map(|i| f64::from(b[i]) * scale);
        let z = [v[0].z, v[1].z, v[2].z].map(f64::from);
        let dzdx = z[0] * dbdx[0] + z[1] * dbdx[1] + z[2] * dbdx[2];
        let dzdy = z[0] * dbdy[0] + z[1] * dbdy[1] + z[2] * dbdy[2];
        let z_origin =
            z[0] + dzdx * (f64::from(bbox.x0) - px[0]) + dzdy * (f64::from(bbox.y0) - py[0]);
        let interp = Interpolator {
            origin: [px[0] as f32, py[0] as f32],
            db1: [dbdx[1] as f32, dbdy[1] as f32],
            db2: [dbdx[2] as f32, dbdy[2] as f32],
            inv_w: [v[0].inv_w, v[1].inv_w, v[2].inv_w],
        };

        let mut setup = Self {
            bbox,
            a,
            b,
            c,
            z_origin: z_origin as f32,
            dzdx: dzdx as f32,
            dzdy: dzdy as f32,
            front_facing,
            small: false,
            interp,
        };
        setup.small = max_x - min_x <= SMALL_EXTENT && max_y - min_y <= SMALL_EXTENT;
        Ok(setup)
    }

    /// The fill-rule-biased edge values at sample `s` of pixel `(px, py)`, exactly, in `i64`.
    /// The sample is covered when all three are `>= 0`.
    fn edge_values(&self, px: i32, py: i32, s: usize, samples: SampleCount) -> [i64; 3] {
        let (sx, sy) = samples.fixed_positions()[s];
        let dx = i64::from(px - self.bbox.x0) * i64::from(SUBPIXEL_ONE) + i64::from(sx);
        let dy = i64::from(py - self.bbox.y0) * i64::from(SUBPIXEL_ONE) + i64::from(sy);
        [0, 1, 2].map(|i| self.c[i] + i64::from(self.a[i]) * dx + i64::from(self.b[i]) * dy)
    }

    /// The plain scalar coverage test: is sample `s` of pixel `(px, py)` inside the triangle?
    /// Every fast path is checked against this.
    ///
    /// Pixels outside [`TriangleSetup::bbox`] are never covered.
    ///
    /// ```
    /// # use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
    /// let v = [WindowVertex::new(0.0, 0.0, 0.0, 1.0), WindowVertex::new(2.0, 0.0, 0.0, 1.0),
    ///          WindowVertex::new(0.0, 2.0, 0.0, 1.0)];
    /// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
    ///     PixelRect::new(0, 0, 4, 4), SampleCount::X1).unwrap();
    /// // The pixel centre (1.5, 0.5) lies on the hypotenuse x + y = 2, a right edge: not covered.
    /// assert!(!t.covers_sample(1, 0, 0, SampleCount::X1));
    /// assert!(!t.covers_sample(0, 1, 0, SampleCount::X1));
    /// assert!(t.covers_sample(0, 0, 0, SampleCount::X1));
    /// ```
    pub fn covers_sample(&self, px: i32, py: i32, s: usize, samples: SampleCount) -> bool {
        let r = self.bbox;
        if px < r.x0 || px >= r.x1 || py < r.y0 || py >= r.y1 {
            return false;
        }
        self.edge_values(px, py, s, samples).iter().all(|&e| e >= 0)
    }

    /// Depth at sample `s` of pixel `(px, py)`, by the same formula the fast paths use.
    ///
    /// ```
    /// # use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
    /// let v = [WindowVertex::new(0.0, 0.0, 0.25, 1.0), WindowVertex::new(8.0, 0.0, 0.25, 1.0),
    ///          WindowVertex::new(0.0, 8.0, 0.25, 1.0)];
    /// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
    ///     PixelRect::new(0, 0, 8, 8), SampleCount::X1).unwrap();
    /// assert_eq!(t.depth_at(1, 1, 0, SampleCount::X1), 0.25);
    /// ```
    pub fn depth_at(&self, px: i32, py: i32, s: usize, samples: SampleCount) -> f32 {
        let (sx, sy) = samples.fixed_positions()[s];
        let fx = (px - self.bbox.x0) as f32 + sx as f32 * (1.0 / SUBPIXEL_ONE as f32);
        let fy = (py - self.bbox.y0) as f32 + sy as f32 * (1.0 / SUBPIXEL_ONE as f32);
        depth_formula(self.z_origin, self.dzdx, self.dzdy, fx, fy)
    }
}

/// The depth formula. The rasterizer's depth test evaluates the same operations on 8 lanes
/// (with the y term computed once), so that every path agrees bit for bit; tests compare them.
#[inline(always)]
pub(crate) fn depth_formula(z0: f32, dzdx: f32, dzdy: f32, fx: f32, fy: f32) -> f32 {
    z0 + dzdx * fx + dzdy * fy
}

/// The planes a fragment stage needs to interpolate attributes: screen-space barycentrics as
/// linear functions of the pixel position, and `1/w` per vertex for perspective correction.
///
/// Screen-space barycentrics are linear in window space; attributes are not. Perspective-correct
/// barycentrics divide each by its vertex's `w` and renormalize:
/// `b'_i = (b_i / w_i) / sum_j (b_j / w_j)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Interpolator {
    origin: [f32; 2],
    db1: [f32; 2],
    db2: [f32; 2],
    inv_w: [f32; 3],
}

impl Interpolator {
    /// The planes from their parts, for the crate's other setup paths.
    pub(crate) const fn from_parts(
        origin: [f32; 2],
        db1: [f32; 2],
        db2: [f32; 2],
        inv_w: [f32; 3],
    ) -> Self {
        Self {
            origin,
            db1,
            db2,
            inv_w,
        }
    }

    /// Screen-space (linear in window space) barycentrics at the window point `(x, y)`.
    ///
    /// ```
    /// # use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
    /// let v = [WindowVertex::new(0.0, 0.0, 0.0, 1.0), WindowVertex::new(3.0, 0.0, 0.0, 1.0),
    ///          WindowVertex::new(0.0, 3.0, 0.0, 1.0)];
    /// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
    ///     PixelRect::new(0, 0, 4, 4), SampleCount::X1).unwrap();
    /// let b = t.interp.screen_barycentrics(1.0, 1.0);
    /// assert!((b[0] - 1.0 / 3.0).abs() < 1e-6 && (b[1] - 1.0 / 3.0).abs() < 1e-6);
    /// ```
    #[inline]
    pub fn screen_barycentrics(&self, x: f32, y: f32) -> [f32; 3] {
        let (dx, dy) = (x - self.origin[0], y - self.origin[1]);
        let b1 = self.db1[0] * dx + self.db1[1] * dy;
        let b2 = self.db2[0] * dx + self.db2[1] * dy;
        [1.0 - b1 - b2, b1, b2]
    }

    /// Perspective-correct barycentrics at the window point `(x, y)`, summing to 1.
    ///
    /// ```
    /// # use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
    /// // Vertex 1 is four times as far away (w = 4): it pulls less than its screen share.
    /// let v = [WindowVertex::new(0.0, 0.0, 0.0, 1.0), WindowVertex::new(4.0, 0.0, 0.0, 0.25),
    ///          WindowVertex::new(0.0, 4.0, 0.0, 1.0)];
    /// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
    ///     PixelRect::new(0, 0, 4, 4), SampleCount::X1).unwrap();
    /// let s = t.interp.screen_barycentrics(2.0, 0.0);
    /// let p = t.interp.perspective_barycentrics(2.0, 0.0);
    /// assert!((s[1] - 0.5).abs() < 1e-6);
    /// assert!((p[1] - 0.2).abs() < 1e-6); // (0.5/4) / (0.5/1 + 0.5/4)
    /// ```
    #[inline]
    pub fn perspective_barycentrics(&self, x: f32, y: f32) -> [f32; 3] {
        let [b0, b1, b2] = self.screen_barycentrics(x, y);
        let q = [b0 * self.inv_w[0], b1 * self.inv_w[1], b2 * self.inv_w[2]];
        let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
        let p1 = q[1] * inv_sum;
        let p2 = q[2] * inv_sum;
        [1.0 - p1 - p2, p1, p2]
    }

    /// The planes as raw coefficients for SIMD shading loops: `(origin, d(b1)/d(x,y),
    /// d(b2)/d(x,y), 1/w per vertex)`, where `b1 = db1.x (x - origin.x) + db1.y (y - origin.y)`.
    ///
    /// ```
    /// # use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
    /// let v = [WindowVertex::new(0.0, 0.0, 0.0, 1.0), WindowVertex::new(2.0, 0.0, 0.0, 1.0),
    ///          WindowVertex::new(0.0, 2.0, 0.0, 1.0)];
    /// let t = TriangleSetup::new(&v, CullMode::None, FrontFace::CounterClockwise,
    ///     PixelRect::new(0, 0, 4, 4), SampleCount::X1).unwrap();
    /// let (origin, db1, db2, inv_w) = t.interp.planes();
    /// assert_eq!((origin, db1, db2, inv_w), ([0.0, 0.0], [0.5, 0.0], [0.0, 0.5], [1.0; 3]));
    /// ```
    pub fn planes(&self) -> ([f32; 2], [f32; 2], [f32; 2], [f32; 3]) {
        (self.origin, self.db1, self.db2, self.inv_w)
    }
}
