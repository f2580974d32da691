//! The rasterizer's snapped vertex record, whose layout the [`Isa::gather_xy`](crate::Isa::gather_xy)
//! gathers read.
//!
//! In: nothing; out: the record type. It lives here rather than in nyquist-raster because an
//! AVX2 gather reads its `x` and `y` as one 8-byte word at a known offset, which only a type
//! of this crate can promise without `unsafe` in the caller.

/// A window vertex with its position snapped to fixed point: 16 bytes, so that four share a
/// cache line and none straddles two; `x` and `y` first, read together by
/// [`Isa::gather_xy`](crate::Isa::gather_xy).
///
/// ```
/// let v = nyquist_simd::SnappedVertex::default();
/// assert_eq!(v.x, nyquist_simd::SnappedVertex::INVALID);
/// assert_eq!(std::mem::size_of::<nyquist_simd::SnappedVertex>(), 16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct SnappedVertex {
    /// Snapped x, or [`SnappedVertex::INVALID`] for a vertex no triangle may use.
    pub x: i32,
    /// Snapped y.
    pub y: i32,
    /// Window-space depth.
    pub z: f32,
    /// `1 / w` of the clip-space position.
    pub inv_w: f32,
}

impl SnappedVertex {
    /// The `x` of a vertex no triangle may use (a snapped coordinate never takes it).
    pub const INVALID: i32 = i32::MIN;
}

impl Default for SnappedVertex {
    /// The invalid vertex.
    fn default() -> Self {
        Self {
            x: Self::INVALID,
            y: 0,
            z: 0.0,
            inv_w: 0.0,
        }
    }
}
