//! The renderer's hot loop: one point light, a scalar ambient term, white specular, an integer
//! exponent, and per-fragment albedo; exactly the benchmark scene's shading formula
//! (`peers/SCENES.md`, section 4), in its order of operations:
//!
//! ```text
//! N = normalize(n);  Lv = Lp - P;  d2 = Lv.Lv;  L = Lv / sqrt(d2)
//! V = normalize(eye - P);  H = normalize(L + V)
//! a = I / d2;  ndl = max(N.L, 0);  spec = (ndl > 0) ? max(N.H, 0)^p : 0
//! c = albedo * (ambient + ndl * a) + specular * spec * a        per channel
//! ```
//!
//! In: positions, normals and albedos of `N` fragments (structure of arrays). Out: linear RGB.
//!
//! Differences from the formula as written, none of which moves an 8-bit result in the
//! benchmark scene beyond 1 LSB (`tests/kernel.rs` measures that against an `f64` reference:
//! 35 of 826,836 pixels differ by 1 LSB untextured, 24 with the checker albedo):
//! - no vector is normalized: `N.L`, `N.H` and `|L + V|` come from dot products of the raw
//!   vectors `n`, `Lp - P`, `eye - P` and their three reciprocal lengths `1 / sqrt(x)`, which
//!   all start as soon as `P` and `n` are known (shorter chains of dependent operations);
//! - `max(N.H, 0)^p` is `(t^2 / s)^(p/2)` for `t = N.(L + V) > 0` and `s = |L + V|^2`
//!   ([`SpecularExponent::pow_of_square`]; repeated squaring for 150, `q^75 = q q^2 q^8
//!   q^64`): no square root for `H`, and one squaring fewer;
//! - the squared cosine is clamped to 1 before the power, so that huge exponents cannot
//!   overflow (it exceeds 1 by at most a few ulps);
//! - guards that change nothing for ordinary inputs: a zero normal gives the ambient term only,
//!   `d2 = 0` gives no light, `a` saturates at `f32::MAX`, a NaN or negative albedo counts as 0,
//!   and the result is clamped to at most `f32::MAX`, so no finite input yields NaN or infinity.

use nyquist_math::glam::Vec3;

use crate::error::{ParameterError, check_non_negative};
use crate::lanes::Vec3Lanes;
use crate::model::Vec3Soa;
use crate::pow::SpecularExponent;

/// Blinn-Phong lit by one point light, in the benchmark scene's form (see the module docs).
/// The exponent may be any [`SpecularExponent`]; the benchmark's 150 is an integer, so `x^p`
/// is 10 multiplications.
///
/// ```
/// use nyquist_shade::{PointBlinnPhong, Vec3Soa};
/// use nyquist_shade::glam::Vec3;
/// let kernel = PointBlinnPhong::benchmark_scene();
/// let p = Vec3::new(0.0, 0.0, 1.0); // the sphere point nearest the eye
/// let albedo = Vec3::new(0.9, 0.45, 0.15);
/// let one = kernel.shade_one(p, p, albedo);
/// let batch = kernel.shade(&Vec3Soa::<8>::splat(p), &Vec3Soa::splat(p), &Vec3Soa::splat(albedo));
/// assert_eq!(batch.get(5), one);
/// assert!(one.x > one.y && one.y > one.z);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointBlinnPhong {
    pub(crate) light_position: Vec3,
    pub(crate) intensity: f32,
    pub(crate) eye: Vec3,
    pub(crate) ambient: f32,
    pub(crate) specular: f32,
    pub(crate) exponent: SpecularExponent,
}

impl PointBlinnPhong {
    /// A kernel for one point light at `light_position` with intensity `intensity` (the same in
    /// every channel), seen from `eye`; `ambient` is added to `ndl * a` before the albedo
    /// multiplies, `specular` scales the white highlight, `exponent` is `p`. Positions must be
    /// finite (`"light position"`, `"eye"`), the three scalars finite and non-negative
    /// (`"light intensity"`, `"ambient"`, `"specular"`).
    pub fn new(
        light_position: Vec3,
        intensity: f32,
        eye: Vec3,
        ambient: f32,
        specular: f32,
        exponent: SpecularExponent,
    ) -> Result<Self, ParameterError> {
        if !light_position.is_finite() {
            return Err(ParameterError::NonFinite("light position"));
        }
        if !eye.is_finite() {
            return Err(ParameterError::NonFinite("eye"));
        }
        check_non_negative("light intensity", Vec3::splat(intensity))?;
        check_non_negative("ambient", Vec3::splat(ambient))?;
        check_non_negative("specular", Vec3::splat(specular))?;
        Ok(Self {
            light_position,
            intensity,
            eye,
            ambient,
            specular,
            exponent,
        })
    }

    /// The benchmark scene's parameters (`peers/SCENES.md`, section 4): light at (2, 2, 3) with
    /// intensity 10, eye at (0, 0, 2.7309506), ambient 0.08, specular 0.6, exponent 150.
    pub fn benchmark_scene() -> Self {
        Self {
            light_position: Vec3::new(2.0, 2.0, 3.0),
            intensity: 10.0,
            eye: Vec3::new(0.0, 0.0, 2.730_950_6),
            ambient: 0.08,
            specular: 0.6,
            exponent: SpecularExponent::integer(150),
        }
    }

    /// The exponent `p`.
    pub fn exponent(&self) -> SpecularExponent {
        self.exponent
    }

    /// Shades `N` fragments (8 or 16 suit SSE2, AVX2 and AVX-512). Lane `i` equals
    /// [`PointBlinnPhong::shade_one`] on fragment `i`, to the bit.
    #[inline]
    pub fn shade<const N: usize>(
        &self,
        position: &Vec3Soa<N>,
        normal: &Vec3Soa<N>,
        albedo: &Vec3Soa<N>,
    ) -> Vec3Soa<N> {
        Vec3Soa::from_lanes(self.shade_lanes(position.lanes(), normal.lanes(), albedo.lanes()))
    }

    /// Shades one fragment: the batch code with one lane.
    pub fn shade_one(&self, position: Vec3, normal: Vec3, albedo: Vec3) -> Vec3 {
        let c = self.shade::<1>(
            &Vec3Soa::splat(position),
            &Vec3Soa::splat(normal),
            &Vec3Soa::splat(albedo),
        );
        c.get(0)
    }

    #[inline(always)]
    fn shade_lanes<const N: usize>(
        &self,
        p: Vec3Lanes<N>,
        n: Vec3Lanes<N>,
        albedo: Vec3Lanes<N>,
    ) -> Vec3Lanes<N> {
        // No vector is normalized: the cosines come from dot products of the unnormalized
        // vectors and the three reciprocal lengths, which all start as soon as P and n are
        // known. With L = lv / |lv|, V = vv / |vv| and N = n / |n|:
        // N.L = (n.lv) / (|n| |lv|), N.(L + V) = N.L + (n.vv) / (|n| |vv|), and
        // |L + V|^2 = |L|^2 + |V|^2 + 2 (lv.vv) / (|lv| |vv|).
        let lv = Vec3Lanes::splat(self.light_position) - p;
        let vv = Vec3Lanes::splat(self.eye) - p;
        let d2 = lv.dot(lv);
        let v2 = vv.dot(vv);
        let n2 = n.dot(n);
        // A zero normal or view vector gets a zero reciprocal (as normalize_or_zero gives a
        // zero vector); d2 = 0 makes N.L NaN, and max(NaN, 0) = 0 below makes that unlit.
        let rl = d2.map(|d2| 1.0 / d2.sqrt());
        let rv = v2.map(|v2| 1.0 / v2.sqrt()).where_positive(v2);
        let rn = n2.map(|n2| 1.0 / n2.sqrt()).where_positive(n2);
        let nl = n.dot(lv) * rn * rl;
        let t = nl + n.dot(vv) * rn * rv;
        let s = d2 * rl * rl + v2 * rv * rv + lv.dot(vv) * rl * rv * 2.0;
        // (N.H)^p = (t^2 / s)^(p/2) where t > 0, and 0 elsewhere (s = 0 included).
        let cos2 = (t * t).zip(s, |t2, s| t2 / s).where_positive(t);

        let intensity = self.intensity;
        let a = d2
            .map(|d2| (intensity / d2).min(f32::MAX))
            .where_positive(d2);
        let ndl = nl.max(0.0);
        // pow_of_square_lanes clamps the squared cosine to [0, 1] (NaN to 0) first.
        let spec = self.exponent.pow_of_square_lanes(cos2).where_positive(ndl);

        let ambient = self.ambient;
        let lit = (ndl * a).map(|x| ambient + x);
        let highlight = spec * self.specular * a;
        let albedo = albedo.map(|c| c.max(0.0));
        (albedo.scale(lit)
            + Vec3Lanes {
                x: highlight,
                y: highlight,
                z: highlight,
            })
        .map(|c| c.min(f32::MAX))
    }
}
