//! Rays through window points, for the ground truths that trace what the renderer rasterizes:
//! the inverse of the camera's view-projection in f64, applied to each window point at the near
//! and far planes.

use crate::math::glam::{DMat4, DVec2, DVec3, DVec4, Mat4};
use crate::render::{Camera, RenderError};

/// Window to world for a `width x height` image (origin top-left, y down).
pub(crate) struct Rays {
    inverse: DMat4,
    width: f64,
    height: f64,
}

impl Rays {
    pub(crate) fn new(camera: &Camera, width: u32, height: u32) -> Result<Self, RenderError> {
        let aspect = width as f32 / height as f32;
        let clip = camera.projection(aspect, false)? * Mat4::from(camera.view()?);
        Ok(Self {
            inverse: clip.as_dmat4().inverse(),
            width: f64::from(width),
            height: f64::from(height),
        })
    }

    /// The ray through window point `(x, y)`: its point on the near plane and its unit
    /// direction.
    pub(crate) fn ray(&self, x: f64, y: f64) -> (DVec3, DVec3) {
        let ndc = DVec2::new(2.0 * x / self.width - 1.0, 1.0 - 2.0 * y / self.height);
        let point = |z: f64| {
            let p = self.inverse * DVec4::new(ndc.x, ndc.y, z, 1.0);
            p.truncate() / p.w
        };
        let near = point(0.0);
        (near, (point(1.0) - near).normalize())
    }
}
