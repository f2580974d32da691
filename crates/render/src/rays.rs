//! Camera rays through the pixels: the world point a window position shows at a given clip
//! `w`, for any perspective camera. The point-light kernel places each fragment on its ray
//! instead of interpolating its world position.

use nyquist_math::glam::{DMat4, DVec4, Vec3};

/// The world-space point seen at a window position `(x, y)` at clip depth `w`, as
/// `origin + w (d0 + dx x + dy y)`, for a camera whose clip `w` is an affine function of the
/// world position (any perspective projection).
///
/// With `M = projection x view`, the clip rows x, y and w of a world point `P` are
/// `M_r . (P, 1)`, and at window `(x, y)` they equal `w x_ndc`, `w y_ndc` and `w`. These are
/// three linear equations in `P`; with `A` their 3x3 part and `t` their constant column,
/// `P = w A^-1 (x_ndc, y_ndc, 1) - A^-1 t`, and `x_ndc`, `y_ndc` are affine in `(x, y)`. Made
/// in f64 and rounded once. There is no cancellation: the origin is the eye, and `w` scales a
/// direction.
///
/// ```
/// use nyquist_math::glam::{DMat4, Vec3};
/// use nyquist_math::{DepthConvention, perspective_fov_f64};
/// use nyquist_render::rays::PixelRays;
/// // An eye at (0, 0, 5) looking down -z, 90 degrees, 200 x 100 pixels.
/// let fovy = std::f64::consts::FRAC_PI_2;
/// let proj = perspective_fov_f64(fovy, 200.0, 100.0, 0.1, 100.0, DepthConvention::OPENGL);
/// let view = DMat4::from_translation((0.0, 0.0, -5.0).into());
/// let rays = PixelRays::new(proj * view, 200, 100).unwrap();
/// assert_eq!(rays.origin, Vec3::new(0.0, 0.0, 5.0));
/// // The window centre at w = 2 is two units in front of the eye.
/// let p = rays.origin + 2.0 * (rays.d0 + rays.dx * 100.0 + rays.dy * 50.0);
/// assert!((p - Vec3::new(0.0, 0.0, 3.0)).length() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelRays {
    /// The point all rays start from (the eye).
    pub origin: Vec3,
    /// The direction per unit `w` at window `(0, 0)`.
    pub d0: Vec3,
    /// Its change per window pixel in x.
    pub dx: Vec3,
    /// Its change per window pixel in y (down).
    pub dy: Vec3,
}

impl PixelRays {
    /// The rays of `proj_view` over a `width` x `height` window (y down, as the viewport maps
    /// it), or `None` when clip `w` does not determine the point (an orthographic projection, or
    /// a degenerate matrix).
    pub fn new(proj_view: DMat4, width: u32, height: u32) -> Option<Self> {
        use nyquist_math::glam::{DMat3, DVec3};
        let m = proj_view.transpose(); // rows as columns
        let rows = [m.x_axis, m.y_axis, m.w_axis].map(DVec4::truncate);
        let a = DMat3::from_cols(rows[0], rows[1], rows[2]).transpose();
        let t = DVec3::new(m.x_axis.w, m.y_axis.w, m.w_axis.w);
        // Singular relative to the rows' lengths (which bound |det|), so that the test does not
        // depend on units: an orthographic w row is all zeros.
        let scale: f64 = rows.iter().map(|r| r.length()).product();
        let det = a.determinant();
        if !det.is_finite() || det.abs() <= 1e-12 * scale {
            return None;
        }
        let inv = a.inverse();
        // x_ndc = 2 x / width - 1, y_ndc = 1 - 2 y / height.
        let (sx, sy) = (2.0 / f64::from(width), -2.0 / f64::from(height));
        Some(Self {
            origin: (-(inv * t)).as_vec3(),
            d0: (inv.z_axis - inv.x_axis + inv.y_axis).as_vec3(),
            dx: (inv.x_axis * sx).as_vec3(),
            dy: (inv.y_axis * sy).as_vec3(),
        })
    }

    /// The directions of an orthographic camera: every pixel looks along `direction` (what
    /// it sees at infinity, such as an environment map, is one direction). Only the
    /// directions mean anything: the rays start at different points, which `origin` is not.
    pub fn parallel(origin: Vec3, direction: Vec3) -> Self {
        Self {
            origin,
            d0: direction,
            dx: Vec3::ZERO,
            dy: Vec3::ZERO,
        }
    }

    /// The rays of `camera` seen through `proj_view` (the camera's jittered projection times
    /// its view), for what it sees at infinity: [`PixelRays::new`], or for an orthographic
    /// camera [`PixelRays::parallel`] along its gaze.
    pub fn at_infinity(
        camera: &crate::Camera,
        proj_view: DMat4,
        width: u32,
        height: u32,
    ) -> Option<Self> {
        if camera.is_orthographic() {
            let gaze = (camera.target - camera.eye).normalize_or_zero();
            return Some(Self::parallel(camera.eye, gaze));
        }
        Self::new(proj_view, width, height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_math::DepthConvention;

    /// A world point projected to its window position and clip w comes back from the rays,
    /// at every variant's size, over the whole sphere (front and back) and points near the
    /// near plane; an orthographic camera has no rays.
    #[test]
    fn pixel_rays_invert_the_projection() {
        use nyquist_math::glam::DVec3;
        for (w, h) in [(1920, 1080), (640, 480)] {
            let proj_view = crate::bench_scene::proj_view_f64(w, h);
            let rays = PixelRays::new(proj_view, w, h).unwrap();
            let eye = DVec3::new(0.0, 0.0, rays.origin.z.into());
            for i in 0..2000 {
                let (a, b) = (f64::from(i) * 0.618_034, f64::from(i) * 0.137_5);
                let on_sphere = DVec3::new(a.sin() * b.cos(), a.cos(), a.sin() * b.sin());
                // Every fourth point sits just past the near plane, on the way to the sphere.
                let p = if i % 4 == 0 {
                    eye + (on_sphere - eye).normalize() * 0.1001
                } else {
                    on_sphere
                };
                let clip = proj_view * p.extend(1.0);
                let x = (clip.x / clip.w + 1.0) * f64::from(w) * 0.5;
                let y = (1.0 - clip.y / clip.w) * f64::from(h) * 0.5;
                let (x, y, cw) = (x as f32, y as f32, clip.w as f32);
                let back = rays.origin + cw * (rays.d0 + rays.dx * x + rays.dy * y);
                let err = (back.as_dvec3() - p).length();
                assert!(
                    err < 2e-6,
                    "{w}x{h}: point {p} came back as {back}: {err:e}"
                );
            }
        }
        let ortho = nyquist_math::orthographic_f64(
            -1.0,
            1.0,
            -1.0,
            1.0,
            0.1,
            10.0,
            DepthConvention::OPENGL,
        );
        assert_eq!(PixelRays::new(ortho, 64, 64), None);
        // Units do not matter: the S2 camera scaled by 1e-9 still has rays.
        let proj_view = crate::bench_scene::proj_view_f64(640, 480);
        assert!(PixelRays::new(proj_view * 1e-9, 640, 480).is_some());
    }
}
