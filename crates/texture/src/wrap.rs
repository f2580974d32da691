//! Wrap modes: how an integer texel address outside the image maps back into it.
//!
//! In: a texel index of any size (from any coordinate, NaN and 1e7 included). Out: an index in
//! `0..n`, or `None` for "outside, use the border colour". Nothing here can produce an address
//! outside the image, and [`texel_index`] turns any float into a finite integer first.

/// What happens to texel addresses outside the image, per axis (OpenGL / Vulkan semantics).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum WrapMode {
    /// The image tiles the plane: index mod n.
    #[default]
    Repeat,
    /// Every other tile is mirrored: 0 1 .. n-1 n-1 .. 1 0 0 1 ..
    MirroredRepeat,
    /// Addresses stick to the first or last texel.
    ClampToEdge,
    /// Addresses outside the image read the sampler's border colour.
    ClampToBorder,
}

/// Maps texel index `i` into `0..n` under `mode`; `None` means the border colour.
/// `n` must be at least 1 (images never have a zero dimension).
///
/// ```
/// use nyquist_texture::{WrapMode, wrap::wrap_index};
/// assert_eq!(wrap_index(-1, 4, WrapMode::Repeat), Some(3));
/// assert_eq!(wrap_index(-1, 4, WrapMode::MirroredRepeat), Some(0));
/// assert_eq!(wrap_index(4, 4, WrapMode::MirroredRepeat), Some(3));
/// assert_eq!(wrap_index(9, 4, WrapMode::ClampToEdge), Some(3));
/// assert_eq!(wrap_index(4, 4, WrapMode::ClampToBorder), None);
/// ```
#[inline]
pub fn wrap_index(i: i64, n: u32, mode: WrapMode) -> Option<u32> {
    let n = i64::from(n.max(1));
    // Most addresses are already inside: skip the (slow) integer division for them.
    if (0..n).contains(&i) {
        return Some(i as u32);
    }
    let wrapped = match mode {
        WrapMode::Repeat => i.rem_euclid(n),
        WrapMode::MirroredRepeat => {
            let m = i.rem_euclid(2 * n);
            if m >= n { 2 * n - 1 - m } else { m }
        }
        WrapMode::ClampToEdge => i.clamp(0, n - 1),
        WrapMode::ClampToBorder => {
            if !(0..n).contains(&i) {
                return None;
            }
            i
        }
    };
    Some(wrapped as u32)
}

/// The floor of a texel-space coordinate as an integer address: NaN gives 0 and infinities
/// saturate, so every float has an address (then [`wrap_index`] brings it into the image).
#[inline]
pub fn texel_index(x: f32) -> i64 {
    // `as` saturates and maps NaN to 0; the i32 range keeps `2 * n` and friends far from overflow.
    x.floor().clamp(i32::MIN as f32, i32::MAX as f32) as i64
}

/// A coordinate made safe for filtering: NaN and infinities become 0 (the texture's origin),
/// which keeps every weight finite. Finite values pass unchanged.
#[inline]
pub fn sanitize(x: f32) -> f32 {
    if x.is_finite() { x } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_stays_inside_for_extreme_indices() {
        for mode in [
            WrapMode::Repeat,
            WrapMode::MirroredRepeat,
            WrapMode::ClampToEdge,
            WrapMode::ClampToBorder,
        ] {
            for n in [1u32, 2, 3, 7, 1024] {
                for i in [
                    i64::MIN / 4,
                    -1_000_000_007,
                    -1,
                    0,
                    1,
                    5,
                    1_000_000_007,
                    i64::MAX / 4,
                ] {
                    if let Some(w) = wrap_index(i, n, mode) {
                        assert!(w < n, "{mode:?} n={n} i={i} -> {w}");
                    }
                }
            }
        }
    }

    #[test]
    fn texel_index_of_odd_floats() {
        assert_eq!(texel_index(f32::NAN), 0);
        assert_eq!(texel_index(-0.5), -1);
        assert_eq!(texel_index(1e7), 10_000_000);
        assert_eq!(texel_index(f32::INFINITY), i64::from(i32::MAX) + 1);
    }
}
