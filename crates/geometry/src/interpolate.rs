//! Attribute interpolation across a projected triangle: perspective-correct for attributes, linear
//! in window space for depth.
//!
//! In: the screen-space barycentric coordinates of a sample (from the window-space triangle), the
//! clip-space `w` of the three vertices, and per-vertex values. Out: the value at the sample.
//!
//! Barycentric coordinates are not invariant under projection (the course notes, lecture 9): the
//! weights measured on screen are not the weights of the 3D point that projects to the sample.
//! An attribute `A` that varies linearly on the 3D triangle makes `A / w` and `1 / w` vary linearly
//! on screen, so with screen weights `b_i` the 3D weights are
//!
//! ```text
//! b'_i = (b_i / w_i) / sum_j (b_j / w_j)
//! ```
//!
//! ([`perspective_weights`]) and `A = sum b'_i A_i`. Window-space depth `z_ndc = z_clip / w`, on the
//! other hand, is an affine function of the screen position (a projective map sends planes to
//! planes), so it is interpolated with the screen weights directly ([`window_depth`]), exactly as
//! GPUs do; this is what makes depth-buffer values linear across a triangle and cheap to step.

use core::ops::{Add, Mul};

use nyquist_math::glam::Vec3;

/// The perspective-correct (3D) weights from screen weights `bary` and clip-space `w` of the
/// vertices: `b'_i = (b_i / w_i) / sum (b_j / w_j)`. They sum to 1.
///
/// `None` when a `w` is not strictly positive or the result is not finite: clip first (see
/// [`crate::clip`]), never divide by `w <= 0`.
///
/// ```
/// use nyquist_geometry::interpolate::perspective_weights;
/// use nyquist_math::glam::Vec3;
/// // Halfway on screen between a near vertex (w = 1) and a far one (w = 3) is a quarter of the
/// // way in 3D.
/// let b = perspective_weights(Vec3::new(0.5, 0.5, 0.0), [1.0, 3.0, 2.0]).unwrap();
/// assert!((b.y - 0.25).abs() < 1e-6);
/// assert!(perspective_weights(Vec3::ONE / 3.0, [1.0, 0.0, 1.0]).is_none());
/// ```
#[must_use]
pub fn perspective_weights(bary: Vec3, w: [f32; 3]) -> Option<Vec3> {
    if !w.iter().all(|&wi| wi > 0.0 && wi.is_finite()) {
        return None;
    }
    let over_w = Vec3::new(bary.x / w[0], bary.y / w[1], bary.z / w[2]);
    let sum = over_w.x + over_w.y + over_w.z;
    let result = over_w / sum;
    (sum != 0.0 && result.is_finite()).then_some(result)
}

/// `sum b_i v_i`: linear interpolation of any attribute with weights `bary`.
///
/// ```
/// use nyquist_geometry::interpolate::interpolate;
/// use nyquist_math::glam::{Vec2, Vec3};
/// let uv = interpolate(Vec3::new(0.5, 0.25, 0.25), [Vec2::ZERO, Vec2::X, Vec2::Y]);
/// assert_eq!(uv, Vec2::new(0.25, 0.25));
/// ```
#[must_use]
pub fn interpolate<T>(bary: Vec3, values: [T; 3]) -> T
where
    T: Copy + Add<Output = T> + Mul<f32, Output = T>,
{
    values[0] * bary.x + values[1] * bary.y + values[2] * bary.z
}

/// Perspective-correct interpolation of an attribute from screen weights and clip-space `w`:
/// [`interpolate`] with [`perspective_weights`]. `None` when a `w <= 0`.
#[must_use]
pub fn interpolate_perspective<T>(bary: Vec3, w: [f32; 3], values: [T; 3]) -> Option<T>
where
    T: Copy + Add<Output = T> + Mul<f32, Output = T>,
{
    perspective_weights(bary, w).map(|b| interpolate(b, values))
}

/// Window-space depth at a sample: the screen weights applied to the vertices' NDC depths
/// `z_clip / w_clip`, linearly (no perspective correction: depth is affine on screen).
#[must_use]
pub fn window_depth(bary: Vec3, z_ndc: [f32; 3]) -> f32 {
    interpolate(bary, z_ndc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_w_is_plain_interpolation() {
        let b = Vec3::new(0.2, 0.3, 0.5);
        let p = perspective_weights(b, [4.0, 4.0, 4.0]).unwrap();
        assert!(p.abs_diff_eq(b, 1e-7));
    }

    #[test]
    fn weights_sum_to_one_and_vertices_are_fixed() {
        let w = [0.1, 7.0, 250.0];
        for b in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(0.1, 0.6, 0.3)] {
            let p = perspective_weights(b, w).unwrap();
            assert!((p.x + p.y + p.z - 1.0).abs() < 1e-6);
            if b.max_element() == 1.0 {
                assert_eq!(p, b);
            }
        }
    }

    #[test]
    fn non_positive_or_non_finite_w_is_rejected() {
        let b = Vec3::splat(1.0 / 3.0);
        for w in [
            [0.0, 1.0, 1.0],
            [1.0, -1.0, 1.0],
            [1.0, 1.0, f32::NAN],
            [f32::INFINITY, 1.0, 1.0],
        ] {
            assert_eq!(perspective_weights(b, w), None, "{w:?}");
        }
        assert_eq!(
            interpolate_perspective(b, [1.0, 0.0, 1.0], [1.0f32, 2.0, 3.0]),
            None
        );
    }
}
