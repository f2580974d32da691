//! The viewport transform: NDC to window (pixel) coordinates.
//!
//! In: NDC, x and y in [-1, 1] with y up, z in whatever depth range the projection chose. Out:
//! window coordinates with the origin at the top-left corner of the image, x right, y down:
//! x in [0, width], y in [0, height], z passed through unchanged. Pixel `(i, j)` covers
//! `[i, i+1) x [j, j+1)` and its center is `(i + 0.5, j + 0.5)`.
//!
//! ```text
//! x_w = (x_ndc + 1) * width / 2
//! y_w = (1 - y_ndc) * height / 2
//! ```
//!
//! ([`Viewport::ndc_to_window`] evaluates exactly this, which is also `SCENES.md`'s formula; the
//! matrix form [`Viewport::matrix`] computes `x * w/2 + w/2`, which can differ in the last bit.)
//!
//! ```
//! use nyquist_math::{Viewport, glam::Vec3};
//! let vp = Viewport::new(2, 2).unwrap();
//! assert_eq!(vp.ndc_to_window(Vec3::new(-0.5, 0.5, 0.0)), Vec3::new(0.5, 0.5, 0.0)); // pixel (0, 0)'s center
//! ```

use glam::{Affine3A, Mat3, Vec2, Vec3, Vec4};

/// A window of `width x height` pixels, both at least 1 (the invariant of [`Viewport::new`]).
///
/// ```
/// use nyquist_math::{Viewport, glam::Vec3};
/// let vp = Viewport::new(700, 700).unwrap();
/// assert_eq!(vp.ndc_to_window(Vec3::new(-1.0, 1.0, 0.5)), Vec3::new(0.0, 0.0, 0.5));
/// assert!(Viewport::new(0, 10).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Viewport {
    width: u32,
    height: u32,
}

impl Viewport {
    /// A viewport of `width x height` pixels, or `None` when either is zero.
    ///
    /// ```
    /// use nyquist_math::Viewport;
    /// assert_eq!(Viewport::new(1920, 1080).map(|v| v.width()), Some(1920));
    /// assert_eq!(Viewport::new(1, 0), None);
    /// ```
    pub const fn new(width: u32, height: u32) -> Option<Self> {
        if width == 0 || height == 0 {
            None
        } else {
            Some(Self { width, height })
        }
    }

    /// Width in pixels (at least 1).
    ///
    /// ```
    /// assert_eq!(nyquist_math::Viewport::new(3, 2).unwrap().width(), 3);
    /// ```
    pub const fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels (at least 1).
    ///
    /// ```
    /// assert_eq!(nyquist_math::Viewport::new(3, 2).unwrap().height(), 2);
    /// ```
    pub const fn height(&self) -> u32 {
        self.height
    }

    /// `width / height`, the aspect ratio to give the projection.
    ///
    /// ```
    /// assert_eq!(nyquist_math::Viewport::new(640, 480).unwrap().aspect(), 4.0 / 3.0);
    /// ```
    pub fn aspect(&self) -> f32 {
        (f64::from(self.width) / f64::from(self.height)) as f32
    }

    /// NDC to window coordinates: `x: [-1, 1] -> [0, width]`, `y: [-1, 1] -> [height, 0]`
    /// (y down), z unchanged.
    ///
    /// ```
    /// use nyquist_math::{Viewport, glam::Vec3};
    /// let vp = Viewport::new(640, 480).unwrap();
    /// assert_eq!(vp.ndc_to_window(Vec3::new(1.0, -1.0, 0.0)), Vec3::new(640.0, 480.0, 0.0));
    /// assert_eq!(vp.ndc_to_window(Vec3::ZERO), Vec3::new(320.0, 240.0, 0.0));
    /// ```
    pub fn ndc_to_window(&self, ndc: Vec3) -> Vec3 {
        let (w, h) = (self.width as f32, self.height as f32);
        Vec3::new((ndc.x + 1.0) * w / 2.0, (1.0 - ndc.y) * h / 2.0, ndc.z)
    }

    /// Clip coordinates to window coordinates: the perspective divide, then
    /// [`Viewport::ndc_to_window`]. `None` when `w` is zero or the result is not finite (clip
    /// against the near plane first; a point with `w < 0` is behind the camera and maps
    /// mirrored).
    ///
    /// ```
    /// use nyquist_math::{Viewport, glam::{Vec3, Vec4}};
    /// let vp = Viewport::new(640, 480).unwrap();
    /// assert_eq!(vp.clip_to_window(Vec4::new(2.0, 2.0, 1.0, 2.0)), Some(Vec3::new(640.0, 0.0, 0.5)));
    /// assert_eq!(vp.clip_to_window(Vec4::new(1.0, 1.0, 1.0, 0.0)), None);
    /// ```
    pub fn clip_to_window(&self, clip: Vec4) -> Option<Vec3> {
        crate::homogeneous::divide(clip).map(|ndc| self.ndc_to_window(ndc))
    }

    /// The inverse of [`Viewport::ndc_to_window`].
    ///
    /// ```
    /// use nyquist_math::{Viewport, glam::Vec3};
    /// let vp = Viewport::new(640, 480).unwrap();
    /// assert_eq!(vp.window_to_ndc(Vec3::new(0.0, 0.0, 0.25)), Vec3::new(-1.0, 1.0, 0.25));
    /// ```
    pub fn window_to_ndc(&self, window: Vec3) -> Vec3 {
        let (w, h) = (self.width as f32, self.height as f32);
        Vec3::new(window.x * 2.0 / w - 1.0, 1.0 - window.y * 2.0 / h, window.z)
    }

    /// The matrix form of [`Viewport::ndc_to_window`]:
    /// `[w/2 0 0 w/2; 0 -h/2 0 h/2; 0 0 1 0]`.
    ///
    /// ```
    /// use nyquist_math::{Viewport, glam::Vec3};
    /// let vp = Viewport::new(700, 700).unwrap();
    /// let p = Vec3::new(0.25, -0.5, 0.9);
    /// assert_eq!(vp.matrix().transform_point3(p), vp.ndc_to_window(p));
    /// ```
    pub fn matrix(&self) -> Affine3A {
        let (hw, hh) = (self.width as f32 / 2.0, self.height as f32 / 2.0);
        Affine3A::from_mat3_translation(
            Mat3::from_diagonal(Vec3::new(hw, -hh, 1.0)),
            Vec3::new(hw, hh, 0.0),
        )
    }

    /// The window position of pixel `(i, j)`'s center, `(i + 0.5, j + 0.5)`: the single-sample
    /// position. `None` when the pixel lies outside the viewport.
    ///
    /// ```
    /// use nyquist_math::{Viewport, glam::Vec2};
    /// let vp = Viewport::new(4, 4).unwrap();
    /// assert_eq!(vp.pixel_center(0, 3), Some(Vec2::new(0.5, 3.5)));
    /// assert_eq!(vp.pixel_center(4, 0), None);
    /// ```
    pub fn pixel_center(&self, i: u32, j: u32) -> Option<Vec2> {
        (i < self.width && j < self.height).then(|| Vec2::new(i as f32 + 0.5, j as f32 + 0.5))
    }
}
