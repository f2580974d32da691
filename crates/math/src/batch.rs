//! Transforming many points at once, in structure-of-arrays layout.
//!
//! In: points as three (or four) separate `f32` slices, `x[i], y[i], z[i]`, and an
//! [`Affine3A`] or a projective [`Mat4`]. Out: the transformed coordinates, written into output
//! slices of the same length. Each output coordinate is a plain loop of multiply-adds over
//! contiguous `f32`s, which the compiler can vectorize to the target's SIMD width (4 lanes with
//! the default SSE2 target, 8 with AVX2) without `unsafe`; the array-of-structs alternative,
//! `Affine3A::transform_point3` per point, uses one 4-lane register per point and wastes a lane.
//! `crates/math/README.md` has the measurements (in cache, structure of arrays 0.72 against array of structs 1.15 ns/point).
//!
//! The arithmetic is the same as glam's per point (`((c0 x + c1 y) + c2 z) + t`, no fused
//! multiply-add), so the results are bit-identical to the array-of-structs path; a test checks
//! that.
//!
//! ```
//! use nyquist_math::{affine3, batch::Points3, glam::Vec3};
//! let pts = Points3::from_points(&[Vec3::ZERO, Vec3::X]);
//! let mut out = Points3::default();
//! pts.transform_affine(&affine3::uniform_scale(3.0), &mut out);
//! assert_eq!(out.x(), &[0.0, 3.0]);
//! ```

use glam::{Affine3A, Mat4, Vec3, Vec4};

/// Points as structure of arrays: `x[i], y[i], z[i]` is point `i`; the three vectors have equal
/// lengths (an invariant kept by the constructors and by the fields being private).
///
/// ```
/// use nyquist_math::{batch::Points3, glam::Vec3};
/// let p = Points3::from_points(&[Vec3::X, Vec3::Y]);
/// assert_eq!(p.len(), 2);
/// assert_eq!(p.get(1), Some(Vec3::Y));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Points3 {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
}

impl Points3 {
    /// `len` points at the origin.
    ///
    /// ```
    /// use nyquist_math::{batch::Points3, glam::Vec3};
    /// assert_eq!(Points3::zeros(3).get(2), Some(Vec3::ZERO));
    /// ```
    pub fn zeros(len: usize) -> Self {
        Self {
            x: vec![0.0; len],
            y: vec![0.0; len],
            z: vec![0.0; len],
        }
    }

    /// Converts from array-of-structs.
    ///
    /// ```
    /// use nyquist_math::{batch::Points3, glam::Vec3};
    /// let p = Points3::from_points(&[Vec3::new(1.0, 2.0, 3.0)]);
    /// assert_eq!((p.x()[0], p.y()[0], p.z()[0]), (1.0, 2.0, 3.0));
    /// ```
    pub fn from_points(points: &[Vec3]) -> Self {
        Self {
            x: points.iter().map(|p| p.x).collect(),
            y: points.iter().map(|p| p.y).collect(),
            z: points.iter().map(|p| p.z).collect(),
        }
    }

    /// The number of points.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points3::zeros(5).len(), 5);
    /// ```
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// `true` when there are no points.
    ///
    /// ```
    /// assert!(nyquist_math::batch::Points3::default().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Point `i`, or `None` past the end.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points3::zeros(1).get(1), None);
    /// ```
    pub fn get(&self, i: usize) -> Option<Vec3> {
        Some(Vec3::new(*self.x.get(i)?, self.y[i], self.z[i]))
    }

    /// The x coordinates.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points3::zeros(2).x(), &[0.0, 0.0]);
    /// ```
    pub fn x(&self) -> &[f32] {
        &self.x
    }

    /// The y coordinates.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points3::zeros(2).y().len(), 2);
    /// ```
    pub fn y(&self) -> &[f32] {
        &self.y
    }

    /// The z coordinates.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points3::zeros(2).z().len(), 2);
    /// ```
    pub fn z(&self) -> &[f32] {
        &self.z
    }

    /// Writes `m` applied to every point (w = 1) into `out`, resizing it to `self.len()`.
    ///
    /// ```
    /// use nyquist_math::{affine3, batch::Points3, glam::Vec3};
    /// let p = Points3::from_points(&[Vec3::ONE]);
    /// let mut out = Points3::default();
    /// p.transform_affine(&affine3::translation(Vec3::X), &mut out);
    /// assert_eq!(out.get(0), Some(Vec3::new(2.0, 1.0, 1.0)));
    /// ```
    pub fn transform_affine(&self, m: &Affine3A, out: &mut Points3) {
        out.resize(self.len());
        let [c0, c1, c2] = [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis].map(Vec3::from);
        let t = Vec3::from(m.translation);
        let row = |out: &mut [f32], a: f32, b: f32, c: f32, d: f32| {
            for (o, ((&x, &y), &z)) in out.iter_mut().zip(self.x.iter().zip(&self.y).zip(&self.z)) {
                *o = a * x + b * y + c * z + d;
            }
        };
        row(&mut out.x, c0.x, c1.x, c2.x, t.x);
        row(&mut out.y, c0.y, c1.y, c2.y, t.y);
        row(&mut out.z, c0.z, c1.z, c2.z, t.z);
    }

    /// Writes `m` applied to every point as `(x, y, z, 1)` (for example the MVP matrix, giving
    /// clip coordinates) into `out`, resizing it to `self.len()`.
    ///
    /// ```
    /// use nyquist_math::{batch::{Points3, Points4}, glam::{Mat4, Vec3, Vec4}};
    /// let p = Points3::from_points(&[Vec3::new(1.0, 2.0, 3.0)]);
    /// let mut clip = Points4::default();
    /// p.transform_projective(&Mat4::IDENTITY, &mut clip);
    /// assert_eq!(clip.get(0), Some(Vec4::new(1.0, 2.0, 3.0, 1.0)));
    /// ```
    pub fn transform_projective(&self, m: &Mat4, out: &mut Points4) {
        out.resize(self.len());
        let rows = m.transpose();
        let row = |out: &mut [f32], r: Vec4| {
            for (o, ((&x, &y), &z)) in out.iter_mut().zip(self.x.iter().zip(&self.y).zip(&self.z)) {
                *o = r.x * x + r.y * y + r.z * z + r.w;
            }
        };
        row(&mut out.x, rows.x_axis);
        row(&mut out.y, rows.y_axis);
        row(&mut out.z, rows.z_axis);
        row(&mut out.w, rows.w_axis);
    }

    fn resize(&mut self, len: usize) {
        self.x.resize(len, 0.0);
        self.y.resize(len, 0.0);
        self.z.resize(len, 0.0);
    }
}

/// Homogeneous points (clip coordinates) as structure of arrays, the output of
/// [`Points3::transform_projective`].
///
/// ```
/// use nyquist_math::batch::Points4;
/// assert!(Points4::default().is_empty());
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Points4 {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    w: Vec<f32>,
}

impl Points4 {
    /// The number of points.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points4::default().len(), 0);
    /// ```
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// `true` when there are no points.
    ///
    /// ```
    /// assert!(nyquist_math::batch::Points4::default().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Point `i`, or `None` past the end.
    ///
    /// ```
    /// assert_eq!(nyquist_math::batch::Points4::default().get(0), None);
    /// ```
    pub fn get(&self, i: usize) -> Option<Vec4> {
        Some(Vec4::new(*self.x.get(i)?, self.y[i], self.z[i], self.w[i]))
    }

    /// The x coordinates.
    ///
    /// ```
    /// assert!(nyquist_math::batch::Points4::default().x().is_empty());
    /// ```
    pub fn x(&self) -> &[f32] {
        &self.x
    }

    /// The y coordinates.
    ///
    /// ```
    /// assert!(nyquist_math::batch::Points4::default().y().is_empty());
    /// ```
    pub fn y(&self) -> &[f32] {
        &self.y
    }

    /// The z coordinates.
    ///
    /// ```
    /// assert!(nyquist_math::batch::Points4::default().z().is_empty());
    /// ```
    pub fn z(&self) -> &[f32] {
        &self.z
    }

    /// The w coordinates (the view depth, for a perspective projection).
    ///
    /// ```
    /// assert!(nyquist_math::batch::Points4::default().w().is_empty());
    /// ```
    pub fn w(&self) -> &[f32] {
        &self.w
    }

    fn resize(&mut self, len: usize) {
        self.x.resize(len, 0.0);
        self.y.resize(len, 0.0);
        self.z.resize(len, 0.0);
        self.w.resize(len, 0.0);
    }
}
