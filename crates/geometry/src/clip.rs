//! Sutherland-Hodgman clipping of a triangle in homogeneous clip space, before any divide.
//!
//! In: the three clip-space positions of a triangle and the [`ClipPlanes`] to clip against.
//! Out: a [`ClippedPolygon`] of at most [`MAX_CLIPPED_VERTICES`] vertices, each with its clip-space
//! position and its barycentric weights relative to the input triangle, so the caller interpolates
//! only the attributes its shader reads (`attr = sum weight_i * attr_i`, linear in clip space).
//! No heap allocation.
//!
//! # Planes, in this fixed order
//!
//! A plane is a linear function `d(v)` of the clip-space vertex; `d >= 0` is inside.
//!
//! 1. `w >= W_MIN` (always): no vertex that leaves the clipper has `w <= 0`, whatever the input,
//!    so the perspective divide that follows is always safe. A triangle entirely behind the eye is
//!    discarded here; one that crosses or touches `w = 0` is cut.
//! 2. near: `z >= 0` for depth in `[0, w]` ([`DepthRange::ZeroToOne`], the renderer's), `z >= -w`
//!    for the `[-1, 1]` cube ([`DepthRange::MinusOneToOne`]), `z <= w` for reversed depth
//!    ([`DepthRange::Reversed`], near maps to 1).
//! 3. far (optional): `z <= w`, `z <= w`, `z >= 0` respectively.
//! 4. guard band (optional): `x >= -g w`, `x <= g w`, `y >= -g w`, `y <= g w`, with `g` in NDC
//!    units (`g = 1` is the viewport itself). A renderer whose fixed-point window coordinates must
//!    stay within `+-G` px of the image origin, on a `W x H` image, takes
//!    `g = 2 G / max(W, H) - 1`: then `x_px = (x_ndc + 1) W / 2` stays in `[-G, G]` on both axes.
//!
//! # Crack-free rules
//!
//! Neighbouring triangles share edges, and the pieces they keep must still share them bit for bit:
//!
//! - Vertices inside every plane are copied, never recomputed: they come out bit-exact.
//! - An edge that crosses a plane is always cut from its inside end towards its outside end,
//!   `t = d_in / (d_in - d_out)`, `v = v_in + t (v_out - v_in)`, whichever way the polygon walks
//!   it, so clipping AB and BA give the same point. The coordinate the plane constrains is then set
//!   exactly onto the plane (`z = 0` for the near plane, `x = g w` for the right guard band, ...),
//!   so a clipped vertex is exactly inside the plane that made it.
//! - The planes are applied in the fixed order above, so two triangles sharing an edge cut it by
//!   the same sequence of operations.
//! - Clipping is to the guard band, never to the viewport: an edge inside the guard band is never
//!   cut, so no slivers appear along the viewport's borders and the rasterizer's exact
//!   fixed-point edge functions decide coverage there.
//! - A vertex exactly on a plane counts as inside and produces no extra vertex, so the output has
//!   no zero-length edges from that plane; polygons with fewer than three vertices are dropped.

use nyquist_math::glam::{Vec3, Vec4};

/// The smallest clip-space `w` a vertex may have after clipping; the first plane is `w >= W_MIN`.
///
/// Any positive normal `f32` would do; this one is far below any sensible near distance
/// (`w = -z_view`) and far above the subnormals.
pub const W_MIN: f32 = 1.0e-20;

/// The most planes a triangle is clipped against: w, near, far and four guard-band planes.
pub const MAX_CLIP_PLANES: usize = 7;

/// The most vertices a clipped triangle can have: each plane adds at most one, `3 + 7`.
pub const MAX_CLIPPED_VERTICES: usize = 3 + MAX_CLIP_PLANES;

/// Which clip-space depth convention the near and far planes follow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DepthRange {
    /// Depth in `[0, w]`, near maps to 0 (the renderer's default; Vulkan, D3D).
    #[default]
    ZeroToOne,
    /// Depth in `[-w, w]`, near maps to -1 (OpenGL, the course's canonical cube).
    MinusOneToOne,
    /// Depth in `[0, w]` reversed: near maps to 1, far to 0 (for float depth precision).
    Reversed,
}

/// One plane of the clipper, in the order they are applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ClipPlane {
    /// `w >= W_MIN`.
    W,
    /// The near plane (see [`DepthRange`]).
    Near,
    /// The far plane (see [`DepthRange`]).
    Far,
    /// `x >= -g w`.
    Left,
    /// `x <= g w`.
    Right,
    /// `y >= -g w`.
    Bottom,
    /// `y <= g w`.
    Top,
}

impl ClipPlane {
    /// All planes in application order.
    pub const ALL: [Self; MAX_CLIP_PLANES] = [
        Self::W,
        Self::Near,
        Self::Far,
        Self::Left,
        Self::Right,
        Self::Bottom,
        Self::Top,
    ];

    /// The plane's bit in an outcode ([`ClipPlanes::outcode`]).
    #[must_use]
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// The set of planes to clip against: always `w >= W_MIN` and the near plane, optionally the far
/// plane and a guard band.
///
/// ```
/// use nyquist_geometry::clip::{ClipPlanes, DepthRange};
/// let planes = ClipPlanes::new(DepthRange::ZeroToOne).with_far(true).with_guard_band(16.0).unwrap();
/// assert_eq!(planes.guard_band(), Some(16.0));
/// assert!(ClipPlanes::default().with_guard_band(0.5).is_none()); // smaller than the viewport
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClipPlanes {
    depth: DepthRange,
    far: bool,
    guard_band: Option<f32>,
}

impl ClipPlanes {
    /// Near plane only (plus `w >= W_MIN`), for this depth convention.
    #[must_use]
    pub const fn new(depth: DepthRange) -> Self {
        Self {
            depth,
            far: false,
            guard_band: None,
        }
    }

    /// With or without the far plane.
    #[must_use]
    pub const fn with_far(self, far: bool) -> Self {
        Self { far, ..self }
    }

    /// With guard-band planes `|x| <= g w`, `|y| <= g w`; `None` unless `g` is finite and `>= 1`
    /// (a guard band never cuts into the viewport).
    #[must_use]
    pub fn with_guard_band(self, g: f32) -> Option<Self> {
        (g.is_finite() && g >= 1.0).then_some(Self {
            guard_band: Some(g),
            ..self
        })
    }

    /// Without guard-band planes: x and y are not clipped at all.
    #[must_use]
    pub const fn without_guard_band(self) -> Self {
        Self {
            guard_band: None,
            ..self
        }
    }

    /// The depth convention.
    #[must_use]
    pub const fn depth(&self) -> DepthRange {
        self.depth
    }

    /// Whether the far plane is clipped against.
    #[must_use]
    pub const fn far(&self) -> bool {
        self.far
    }

    /// The guard band `g` in NDC units, if any.
    #[must_use]
    pub const fn guard_band(&self) -> Option<f32> {
        self.guard_band
    }

    /// The outcode mask of the active planes.
    #[must_use]
    pub const fn active_mask(&self) -> u8 {
        let mut mask = ClipPlane::W.bit() | ClipPlane::Near.bit();
        if self.far {
            mask |= ClipPlane::Far.bit();
        }
        if self.guard_band.is_some() {
            mask |= ClipPlane::Left.bit()
                | ClipPlane::Right.bit()
                | ClipPlane::Bottom.bit()
                | ClipPlane::Top.bit();
        }
        mask
    }

    /// The signed distance-like value `d(v)` of `v` for `plane`; `d >= 0` is inside. An inactive
    /// guard-band plane uses `g = 1`.
    #[must_use]
    pub fn distance(&self, plane: ClipPlane, v: Vec4) -> f32 {
        let g = self.guard_band.unwrap_or(1.0);
        match (plane, self.depth) {
            (ClipPlane::W, _) => v.w - W_MIN,
            (ClipPlane::Near, DepthRange::ZeroToOne) | (ClipPlane::Far, DepthRange::Reversed) => {
                v.z
            }
            (ClipPlane::Near, DepthRange::MinusOneToOne) => v.z + v.w,
            (ClipPlane::Near, DepthRange::Reversed) | (ClipPlane::Far, _) => v.w - v.z,
            (ClipPlane::Left, _) => v.x + g * v.w,
            (ClipPlane::Right, _) => g * v.w - v.x,
            (ClipPlane::Bottom, _) => v.y + g * v.w,
            (ClipPlane::Top, _) => g * v.w - v.y,
        }
    }

    /// Puts the coordinate that `plane` constrains exactly onto the plane, so that
    /// `distance(plane, v) == 0` (bit-exactly for every plane but `W`, where `w = W_MIN`).
    fn project_onto(&self, plane: ClipPlane, v: &mut Vec4) {
        let g = self.guard_band.unwrap_or(1.0);
        match (plane, self.depth) {
            (ClipPlane::W, _) => v.w = W_MIN,
            (ClipPlane::Near, DepthRange::ZeroToOne) | (ClipPlane::Far, DepthRange::Reversed) => {
                v.z = 0.0;
            }
            (ClipPlane::Near, DepthRange::MinusOneToOne) => v.z = -v.w,
            (ClipPlane::Near, DepthRange::Reversed) | (ClipPlane::Far, _) => v.z = v.w,
            (ClipPlane::Left, _) => v.x = -(g * v.w),
            (ClipPlane::Right, _) => v.x = g * v.w,
            (ClipPlane::Bottom, _) => v.y = -(g * v.w),
            (ClipPlane::Top, _) => v.y = g * v.w,
        }
    }

    /// The outcode of `v`: bit [`ClipPlane::bit`] set for each active plane that `v` is outside
    /// of (`d < 0`). A NaN coordinate makes it outside of every plane that reads it.
    ///
    /// Written out plane by plane (the same expressions as [`ClipPlanes::distance`], so the two
    /// always agree bit for bit) because it runs three times per triangle on the fast path.
    #[must_use]
    pub fn outcode(&self, v: Vec4) -> u8 {
        let outside = |d: f32| u8::from(d < 0.0 || d.is_nan());
        let (near, far) = match self.depth {
            DepthRange::ZeroToOne => (v.z, v.w - v.z),
            DepthRange::MinusOneToOne => (v.z + v.w, v.w - v.z),
            DepthRange::Reversed => (v.w - v.z, v.z),
        };
        let mut code = outside(v.w - W_MIN) | outside(near) << 1;
        if self.far {
            code |= outside(far) << 2;
        }
        if let Some(g) = self.guard_band {
            let gw = g * v.w;
            code |= outside(v.x + gw) << 3
                | outside(gw - v.x) << 4
                | outside(v.y + gw) << 5
                | outside(gw - v.y) << 6;
        }
        code
    }
}

/// The cheap classification that decides the fast path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ClipClass {
    /// Every vertex is inside every plane: draw the triangle as it is.
    Inside,
    /// Every vertex is outside one same plane: discard the triangle.
    Outside,
    /// Some plane separates the vertices: call [`clip_triangle`].
    NeedsClipping,
    /// A coordinate is NaN or infinite: discard the triangle (it has no meaningful clip).
    NonFinite,
}

/// Classifies a triangle by the outcodes of its vertices (three outcodes, an AND and an OR).
///
/// ```
/// use nyquist_geometry::clip::{classify, ClipClass, ClipPlanes};
/// use nyquist_math::glam::Vec4;
/// let planes = ClipPlanes::default();
/// let front = [Vec4::new(0.0, 0.0, 0.5, 1.0), Vec4::new(1.0, 0.0, 0.5, 1.0), Vec4::new(0.0, 1.0, 0.5, 1.0)];
/// assert_eq!(classify(front, planes), ClipClass::Inside);
/// let behind = front.map(|v| Vec4::new(v.x, v.y, -v.z, -v.w));
/// assert_eq!(classify(behind, planes), ClipClass::Outside);
/// ```
#[must_use]
pub fn classify(clip: [Vec4; 3], planes: ClipPlanes) -> ClipClass {
    if !clip.iter().all(|v| v.is_finite()) {
        return ClipClass::NonFinite;
    }
    let codes = clip.map(|v| planes.outcode(v));
    if codes[0] | codes[1] | codes[2] == 0 {
        ClipClass::Inside
    } else if codes[0] & codes[1] & codes[2] != 0 {
        ClipClass::Outside
    } else {
        ClipClass::NeedsClipping
    }
}

/// A vertex of a clipped polygon.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position. `w >= W_MIN > 0`.
    pub position: Vec4,
    /// Weights of the input triangle's vertices (they sum to 1 up to rounding; an input vertex
    /// that was kept has exactly `Vec3::X`, `Vec3::Y` or `Vec3::Z`).
    pub barycentric: Vec3,
}

impl ClipVertex {
    /// An attribute at this vertex from its values at the input triangle's vertices:
    /// `sum barycentric_i * values_i` (attributes are linear in clip space, so this is exact up to
    /// rounding, and it is what the rasterizer then interpolates perspective-correctly).
    ///
    /// ```
    /// use nyquist_geometry::clip::{clip_triangle, ClipPlanes};
    /// use nyquist_math::glam::{Vec2, Vec4};
    /// let tri = [Vec4::new(0.0, 0.0, -1.0, 1.0), Vec4::new(1.0, 0.0, 1.0, 1.0), Vec4::new(0.0, 1.0, 1.0, 1.0)];
    /// let uvs = [Vec2::ZERO, Vec2::X, Vec2::Y];
    /// let polygon = clip_triangle(tri, ClipPlanes::default());
    /// assert_eq!(polygon.vertices()[0].interpolate(uvs), Vec2::new(0.0, 0.5));
    /// ```
    #[must_use]
    pub fn interpolate<T>(&self, values: [T; 3]) -> T
    where
        T: Copy + core::ops::Add<Output = T> + core::ops::Mul<f32, Output = T>,
    {
        crate::interpolate::interpolate(self.barycentric, values)
    }
}

/// A convex polygon of 0 or 3 to [`MAX_CLIPPED_VERTICES`] vertices, in the input's winding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClippedPolygon {
    vertices: [ClipVertex; MAX_CLIPPED_VERTICES],
    len: usize,
}

impl Default for ClippedPolygon {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl ClippedPolygon {
    /// No vertices.
    pub const EMPTY: Self = Self {
        vertices: [ClipVertex {
            position: Vec4::ZERO,
            barycentric: Vec3::ZERO,
        }; MAX_CLIPPED_VERTICES],
        len: 0,
    };

    /// The input triangle unchanged, with unit barycentric weights.
    #[must_use]
    pub fn from_triangle(clip: [Vec4; 3]) -> Self {
        let mut polygon = Self::EMPTY;
        for (i, (position, barycentric)) in clip
            .into_iter()
            .zip([Vec3::X, Vec3::Y, Vec3::Z])
            .enumerate()
        {
            polygon.vertices[i] = ClipVertex {
                position,
                barycentric,
            };
        }
        polygon.len = 3;
        polygon
    }

    /// The number of vertices (0, or 3 to [`MAX_CLIPPED_VERTICES`]).
    #[must_use]
    pub const fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is left.
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The vertices in order.
    #[must_use]
    pub fn vertices(&self) -> &[ClipVertex] {
        &self.vertices[..self.len]
    }

    /// The polygon as a fan of triangles around its first vertex (`len - 2` of them), in the
    /// input's winding.
    pub fn triangles(&self) -> impl Iterator<Item = [ClipVertex; 3]> + '_ {
        let v = self.vertices();
        (2..v.len()).map(move |i| [v[0], v[i - 1], v[i]])
    }

    fn push(&mut self, vertex: ClipVertex) {
        // The Sutherland-Hodgman bound (one extra vertex per plane) keeps this in capacity.
        self.vertices[self.len] = vertex;
        self.len += 1;
    }
}

/// Cuts the edge from the inside vertex towards the outside one (never the other way, so the
/// result does not depend on the direction the edge is walked).
fn intersect(
    planes: &ClipPlanes,
    plane: ClipPlane,
    inside: (ClipVertex, f32),
    outside: (ClipVertex, f32),
) -> ClipVertex {
    let ((v_in, d_in), (v_out, d_out)) = (inside, outside);
    let t = d_in / (d_in - d_out);
    let mut position = v_in.position + (v_out.position - v_in.position) * t;
    planes.project_onto(plane, &mut position);
    let barycentric = v_in.barycentric + (v_out.barycentric - v_in.barycentric) * t;
    ClipVertex {
        position,
        barycentric,
    }
}

/// Clips `polygon` against one plane (Sutherland-Hodgman), in place.
fn clip_against(planes: &ClipPlanes, plane: ClipPlane, polygon: &mut ClippedPolygon) {
    let vertices = polygon.vertices();
    let mut distances = [0.0f32; MAX_CLIPPED_VERTICES];
    let (mut any_in, mut any_out) = (false, false);
    for (d, v) in distances.iter_mut().zip(vertices) {
        *d = planes.distance(plane, v.position);
        if *d >= 0.0 {
            any_in = true;
        } else {
            any_out = true;
        }
    }
    if !any_out {
        return;
    }
    if !any_in {
        polygon.len = 0;
        return;
    }
    let mut out = ClippedPolygon::EMPTY;
    // Walk the edges (S, E) = (v[n-1], v[0]), (v[0], v[1]), ... without a modulo per step.
    let mut previous = vertices.len() - 1;
    for i in 0..vertices.len() {
        let (s, d_s) = (vertices[previous], distances[previous]);
        let (e, d_e) = (vertices[i], distances[i]);
        previous = i;
        match (d_s >= 0.0, d_e >= 0.0) {
            (true, true) => out.push(e),
            (true, false) => {
                // Leaving: the crossing, unless S lies on the plane (then S already is it).
                if d_s > 0.0 {
                    out.push(intersect(planes, plane, (s, d_s), (e, d_e)));
                }
            }
            (false, true) => {
                if d_e > 0.0 {
                    out.push(intersect(planes, plane, (e, d_e), (s, d_s)));
                }
                out.push(e);
            }
            (false, false) => {}
        }
    }
    if out.len < 3 {
        out.len = 0;
    }
    *polygon = out;
}

/// Clips a clip-space triangle against `planes` (Sutherland-Hodgman, planes in the fixed order of
/// the module docs). Inside triangles come back unchanged, triangles outside one plane or with a
/// non-finite coordinate come back empty. Every output vertex has `w >= W_MIN`.
///
/// ```
/// use nyquist_geometry::clip::{clip_triangle, ClipPlanes, DepthRange};
/// use nyquist_math::glam::Vec4;
/// // One vertex behind the near plane z = 0: the triangle becomes a quadrilateral.
/// let tri = [Vec4::new(0.0, 0.0, -1.0, 1.0), Vec4::new(1.0, 0.0, 1.0, 1.0), Vec4::new(0.0, 1.0, 1.0, 1.0)];
/// let polygon = clip_triangle(tri, ClipPlanes::new(DepthRange::ZeroToOne));
/// assert_eq!(polygon.len(), 4);
/// assert!(polygon.vertices().iter().all(|v| v.position.z >= 0.0));
/// let v = polygon.vertices()[0]; // the cut of edge (v0, v2), halfway
/// assert_eq!(v.position, Vec4::new(0.0, 0.5, 0.0, 1.0));
/// assert_eq!(v.barycentric.to_array(), [0.5, 0.0, 0.5]);
/// ```
#[must_use]
pub fn clip_triangle(clip: [Vec4; 3], planes: ClipPlanes) -> ClippedPolygon {
    match classify(clip, planes) {
        ClipClass::Inside => return ClippedPolygon::from_triangle(clip),
        ClipClass::Outside | ClipClass::NonFinite => return ClippedPolygon::EMPTY,
        ClipClass::NeedsClipping => {}
    }
    // Every active plane is tried, not only those an input vertex is outside of: a vertex made by
    // an earlier cut can be an ulp outside a plane all inputs are inside, and whether it is cut
    // must depend on that vertex alone, not on the triangle's third vertex, so that both
    // triangles of a shared edge do the same.
    let active = planes.active_mask();
    let mut polygon = ClippedPolygon::from_triangle(clip);
    for plane in ClipPlane::ALL {
        if active & plane.bit() != 0 {
            clip_against(&planes, plane, &mut polygon);
            if polygon.is_empty() {
                break;
            }
        }
    }
    polygon
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32, w: f32) -> Vec4 {
        Vec4::new(x, y, z, w)
    }

    #[test]
    fn one_and_two_vertices_behind_the_near_plane() {
        let planes = ClipPlanes::new(DepthRange::ZeroToOne);
        let one = clip_triangle(
            [v(0., 0., -1., 1.), v(1., 0., 1., 1.), v(0., 1., 1., 1.)],
            planes,
        );
        assert_eq!(one.len(), 4);
        let two = clip_triangle(
            [v(0., 0., 1., 1.), v(1., 0., -1., 1.), v(0., 1., -1., 1.)],
            planes,
        );
        assert_eq!(two.len(), 3);
        for polygon in [one, two] {
            for vertex in polygon.vertices() {
                assert!(vertex.position.z >= 0.0);
                let b = vertex.barycentric;
                assert!((b.x + b.y + b.z - 1.0).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn behind_the_eye_is_empty_and_w_zero_is_cut() {
        let planes = ClipPlanes::new(DepthRange::MinusOneToOne);
        let behind = [v(0., 0., 1., -1.), v(1., 0., 1., -2.), v(0., 1., 1., -3.)];
        assert!(clip_triangle(behind, planes).is_empty());
        // Touching w = 0 at one vertex, which is also on the near plane z = -w.
        let touching = [v(0., 0., 0., 0.), v(1., 0., 0.5, 1.), v(0., 1., 0.5, 1.)];
        let polygon = clip_triangle(touching, planes);
        assert!(!polygon.is_empty());
        assert!(polygon.vertices().iter().all(|v| v.position.w >= W_MIN));
    }

    #[test]
    fn capacity_is_enough_for_every_plane() {
        // A big triangle around the eye cut by all seven planes.
        let planes = ClipPlanes::new(DepthRange::ZeroToOne)
            .with_far(true)
            .with_guard_band(1.0)
            .unwrap();
        let tri = [
            v(-50., -3., 0.5, 1.),
            v(40., -45., 2., 1.),
            v(7., 60., -1., 1.),
        ];
        let polygon = clip_triangle(tri, planes);
        assert!(polygon.len() >= 3 && polygon.len() <= MAX_CLIPPED_VERTICES);
        assert_eq!(polygon.triangles().count(), polygon.len() - 2);
    }

    #[test]
    fn outcode_agrees_with_distance_on_every_plane() {
        let configs = [
            ClipPlanes::new(DepthRange::ZeroToOne),
            ClipPlanes::new(DepthRange::MinusOneToOne).with_far(true),
            ClipPlanes::new(DepthRange::Reversed)
                .with_far(true)
                .with_guard_band(3.0)
                .unwrap(),
            ClipPlanes::new(DepthRange::ZeroToOne)
                .with_guard_band(1.5)
                .unwrap(),
        ];
        let mut seed = 7u32;
        let mut next = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32 * 8.0 - 4.0
        };
        for planes in configs {
            for _ in 0..2000 {
                let v = Vec4::new(next(), next(), next(), next());
                let expected = ClipPlane::ALL.iter().fold(0, |code, &plane| {
                    let active = planes.active_mask() & plane.bit() != 0;
                    let inside = planes.distance(plane, v) >= 0.0;
                    if active && !inside {
                        code | plane.bit()
                    } else {
                        code
                    }
                });
                assert_eq!(planes.outcode(v), expected, "{planes:?} {v}");
            }
            assert_eq!(planes.outcode(Vec4::NAN), planes.active_mask());
        }
    }

    #[test]
    fn non_finite_input_is_rejected() {
        let planes = ClipPlanes::default();
        let tri = [
            v(f32::NAN, 0., 0.5, 1.),
            v(1., 0., 0.5, 1.),
            v(0., 1., 0.5, 1.),
        ];
        assert_eq!(classify(tri, planes), ClipClass::NonFinite);
        assert!(clip_triangle(tri, planes).is_empty());
        let inf = [
            v(0., 0., 0.5, f32::INFINITY),
            v(1., 0., 0.5, 1.),
            v(0., 1., 0.5, 1.),
        ];
        assert!(clip_triangle(inf, planes).is_empty());
    }
}
