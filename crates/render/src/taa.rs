//! Temporal antialiasing for a camera move: a jittered projection per frame, motion vectors
//! of the camera from the frame's depth, and the history resolve of [`crate::post`].
//!
//! In: the frames the [`crate::Renderer`] draws with [`crate::RenderSettings::jitter`] set from
//! [`crate::post::taa_jitter`], their depth, and the camera of each frame. Out: one antialiased
//! linear RGBA image per frame.

use nyquist_math::glam::{Mat4, Vec4};

/// The clip-space translation that moves the image by `jitter` pixels (x right, y down) on a
/// `width x height` target: `x_clip += 2 jx / W * w`, `y_clip -= 2 jy / H * w`, so that after
/// the divide and the viewport every vertex moves by exactly `jitter` in window space.
/// Multiply it on the left of the projection.
///
/// ```
/// use nyquist_render::glam::{Vec4, Vec4Swizzles};
/// use nyquist_render::taa::jitter_matrix;
/// let m = jitter_matrix([0.25, -0.5], 100, 50);
/// let c = m * Vec4::new(0.0, 0.0, 0.3, 2.0);
/// // NDC x moves by 2 * 0.25 / 100, NDC y by +2 * 0.5 / 50 (window y points down).
/// assert!((c.x / c.w - 0.005).abs() < 1e-7 && (c.y / c.w - 0.02).abs() < 1e-7);
/// assert_eq!(c.zw(), Vec4::new(0.0, 0.0, 0.3, 2.0).zw());
/// ```
pub fn jitter_matrix(jitter: [f32; 2], width: u32, height: u32) -> Mat4 {
    let a = 2.0 * jitter[0] / width.max(1) as f32;
    let b = -2.0 * jitter[1] / height.max(1) as f32;
    Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::Z, Vec4::new(a, b, 0.0, 1.0))
}
