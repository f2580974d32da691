//! Lanes: `N` fragments' worth of one `f32` quantity, and the 3-vectors built from them.
//!
//! In: nothing but `f32` arrays. Out: element-wise arithmetic written as plain loops over a
//! fixed-size array, which LLVM turns into SIMD instructions (SSE2 by default: 4 lanes per
//! instruction; AVX2 or AVX-512 with `-C target-cpu=native`), with no `unsafe` and no intrinsics.
//!
//! The single-fragment API runs the same code with `N = 1`. That is what makes the batch and the
//! scalar results equal to the bit: every lane goes through exactly the same IEEE operations in
//! the same order (Rust never contracts `a * b + c` into a fused multiply-add on its own).
//! Every function is `#[inline(always)]` so that a whole shading kernel becomes one straight
//! block of vector code in which the intermediate arrays live in registers.

use core::ops::{Add, Mul, Sub};

use nyquist_math::glam::Vec3;

/// `N` values of one quantity, one per fragment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lanes<const N: usize>(pub(crate) [f32; N]);

impl<const N: usize> Lanes<N> {
    /// The same value in every lane.
    #[inline(always)]
    pub(crate) fn splat(value: f32) -> Self {
        Self([value; N])
    }

    /// `f` applied to every lane.
    #[inline(always)]
    pub(crate) fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut out = self.0;
        for x in &mut out {
            *x = f(*x);
        }
        Self(out)
    }

    /// `f` applied lane by lane to `self` and `other`.
    #[inline(always)]
    pub(crate) fn zip(self, other: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut out = self.0;
        for (x, y) in out.iter_mut().zip(other.0) {
            *x = f(*x, y);
        }
        Self(out)
    }

    /// Lane-wise maximum; a NaN lane in `self` yields `other` (IEEE `maxNum`, Rust's `f32::max`).
    #[inline(always)]
    pub(crate) fn max(self, other: f32) -> Self {
        self.map(|x| x.max(other))
    }

    /// Lane-wise minimum; a NaN lane in `self` yields `other`.
    #[inline(always)]
    pub(crate) fn min(self, other: f32) -> Self {
        self.map(|x| x.min(other))
    }

    /// Each lane of `self` where `condition` is positive, zero elsewhere (a NaN condition is
    /// not positive). Compute `self` for every lane first and select with this, rather than
    /// writing `if c > 0 { a / c } else { 0 }` in a lane closure: LLVM does not vectorize a
    /// division under a condition.
    #[inline(always)]
    pub(crate) fn where_positive(self, condition: Self) -> Self {
        self.zip(condition, |x, c| if c > 0.0 { x } else { 0.0 })
    }
}

impl<const N: usize> Add for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        self.zip(rhs, |a, b| a + b)
    }
}

impl<const N: usize> Sub for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        self.zip(rhs, |a, b| a - b)
    }
}

impl<const N: usize> Mul for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: Self) -> Self {
        self.zip(rhs, |a, b| a * b)
    }
}

impl<const N: usize> Mul<f32> for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: f32) -> Self {
        self.map(|a| a * rhs)
    }
}

/// `N` 3-vectors in structure-of-arrays form, the working type of the kernels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Vec3Lanes<const N: usize> {
    pub(crate) x: Lanes<N>,
    pub(crate) y: Lanes<N>,
    pub(crate) z: Lanes<N>,
}

impl<const N: usize> Vec3Lanes<N> {
    /// The same vector in every lane.
    #[inline(always)]
    pub(crate) fn splat(v: Vec3) -> Self {
        Self {
            x: Lanes::splat(v.x),
            y: Lanes::splat(v.y),
            z: Lanes::splat(v.z),
        }
    }

    /// The zero vector in every lane.
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self::splat(Vec3::ZERO)
    }

    /// `x*x' + y*y' + z*z'`, evaluated left to right.
    #[inline(always)]
    pub(crate) fn dot(self, other: Self) -> Lanes<N> {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// Every component times the lane's scalar.
    #[inline(always)]
    pub(crate) fn scale(self, s: Lanes<N>) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    /// Component-wise product with one vector shared by all lanes (per-channel colors).
    #[inline(always)]
    pub(crate) fn mul_uniform(self, v: Vec3) -> Self {
        Self {
            x: self.x * v.x,
            y: self.y * v.y,
            z: self.z * v.z,
        }
    }

    /// The colour `c` times each lane's scalar `s` (per-channel colors).
    #[inline(always)]
    pub(crate) fn uniform_times(c: Vec3, s: Lanes<N>) -> Self {
        Self {
            x: s * c.x,
            y: s * c.y,
            z: s * c.z,
        }
    }

    /// Component-wise product (per-channel colors).
    #[inline(always)]
    pub(crate) fn mul(self, other: Self) -> Self {
        Self {
            x: self.x * other.x,
            y: self.y * other.y,
            z: self.z * other.z,
        }
    }

    /// `f` applied to every component of every lane.
    #[inline(always)]
    pub(crate) fn map(self, f: impl Fn(f32) -> f32 + Copy) -> Self {
        Self {
            x: self.x.map(f),
            y: self.y.map(f),
            z: self.z.map(f),
        }
    }

    /// `v / |v|`, and the zero vector where `|v|^2` is zero (the rule for a zero-length normal):
    /// `v * (1 / sqrt(v.v))`, one square root and one division per lane.
    #[inline(always)]
    pub(crate) fn normalize_or_zero(self) -> Self {
        let len2 = self.dot(self);
        let inv_len = len2.map(|l2| 1.0 / l2.sqrt()).where_positive(len2);
        self.scale(inv_len)
    }
}

impl<const N: usize> Add for Vec3Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        Self {
            x: self.x + rhs.x,
            y: self.y + rhs.y,
            z: self.z + rhs.z,
        }
    }
}

impl<const N: usize> Sub for Vec3Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        Self {
            x: self.x - rhs.x,
            y: self.y - rhs.y,
            z: self.z - rhs.z,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_or_zero_maps_zero_to_zero_and_keeps_direction() {
        let v = Vec3Lanes::<2> {
            x: Lanes([0.0, 3.0]),
            y: Lanes([0.0, 0.0]),
            z: Lanes([0.0, 4.0]),
        }
        .normalize_or_zero();
        assert_eq!(v.x.0, [0.0, 0.6]);
        assert_eq!(v.z.0, [0.0, 0.8]);
    }

    #[test]
    fn where_positive_rejects_nan_and_zero_conditions() {
        let x = Lanes([1.0, 2.0, 3.0]).where_positive(Lanes([1.0, 0.0, f32::NAN]));
        assert_eq!(x.0, [1.0, 0.0, 0.0]);
    }
}
