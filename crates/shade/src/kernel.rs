//! The renderer's hot loop: point lights of grey intensity, a scalar ambient term, a specular
//! coefficient (grey, or a colour), an integer exponent, and per-fragment albedo; the benchmark
//! scene's shading formula (`peers/SCENES.md`, section 4) in its order of operations, summed
//! over the lights (coloured point lights and directional lights, where a scene has them, are
//! summed per channel after these, below):
//!
//! ```text
//! N = normalize(n);  V = normalize(eye - P)
//! per light i:  Lv = Lp_i - P;  d2 = Lv.Lv;  L = Lv / sqrt(d2);  H = normalize(L + V)
//!               a_i = I_i / d2;  ndl_i = max(N.L, 0);  spec_i = (ndl_i > 0) ? max(N.H, 0)^p : 0
//! c = albedo * (ambient + sum ndl_i a_i) + tint * sum specular spec_i a_i + ambient_colour
//! ```
//!
//! A coloured point light (`I` per channel) or a directional light (unit `L` towards it,
//! irradiance `E` per channel, `a = 1`) adds `albedo * (ndl I a)` and `tint * specular * spec
//! I a` per channel to those sums; a scene without such lights skips that loop, so its bits
//! are the grey formula's.
//!
//! `ambient` is the ambient intensity when the ambient coefficient is the albedo (`ka = kd`);
//! otherwise it is 0 and `ambient_colour` holds the constant `ka Ia`. With one light and no
//! ambient colour this is the benchmark's formula to the bit (adding +0 changes no sum here,
//! which is never -0). A grey specular coefficient is `specular` with a `tint` of 1 (multiplying
//! by 1 changes no bit); a coloured one is a `specular` of 1 and the colour as `tint`.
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
use crate::lanes::{Lanes, Vec3Lanes};
use crate::model::Vec3Soa;
use crate::pow::SpecularExponent;

/// Blinn-Phong lit by up to [`PointBlinnPhong::MAX_LIGHTS`] point and directional lights, in the benchmark
/// scene's form (see the module docs). The exponent may be any [`SpecularExponent`]; the
/// benchmark's 150 is an integer, so `x^p` is 10 multiplications.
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
    /// The lights' positions and intensities; the first `count` are lit.
    pub(crate) lights: [(Vec3, f32); PointBlinnPhong::MAX_LIGHTS],
    pub(crate) count: usize,
    /// The other lights, summed per channel after the grey point lights: coloured point
    /// lights and directional lights; the first `extra_count` are lit.
    pub(crate) extra: [Extra; PointBlinnPhong::MAX_LIGHTS],
    pub(crate) extra_count: usize,
    pub(crate) eye: Vec3,
    pub(crate) ambient: f32,
    pub(crate) ambient_colour: Vec3,
    pub(crate) specular: f32,
    /// What multiplies the highlight sum per channel: 1 for a grey specular coefficient.
    pub(crate) tint: Vec3,
    pub(crate) exponent: SpecularExponent,
}

/// A light the kernel sums per channel: a point light of coloured intensity, or a directional
/// light (any intensity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Extra {
    /// Position and intensity per channel (`I / d^2` at distance `d`).
    Point(Vec3, Vec3),
    /// Unit vector towards the light and irradiance per channel (no falloff).
    Directional(Vec3, Vec3),
}

impl PointBlinnPhong {
    /// The most lights one kernel sums (point and directional together).
    pub const MAX_LIGHTS: usize = 8;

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
            lights: [(light_position, intensity); Self::MAX_LIGHTS],
            count: 1,
            extra: [Extra::Point(Vec3::ZERO, Vec3::ZERO); Self::MAX_LIGHTS],
            extra_count: 0,
            eye,
            ambient,
            ambient_colour: Vec3::ZERO,
            specular,
            tint: Vec3::ONE,
            exponent,
        })
    }

    /// The same kernel with one more point light, summed after the others. Its position must
    /// be finite (`"light position"`), its intensity finite and non-negative
    /// (`"light intensity"`), and the kernel must hold fewer than [`Self::MAX_LIGHTS`]
    /// (`"point lights"`).
    ///
    /// ```
    /// use nyquist_shade::{PointBlinnPhong, SpecularExponent};
    /// use nyquist_shade::glam::Vec3;
    /// let p = SpecularExponent::integer(8);
    /// let one = PointBlinnPhong::new(Vec3::new(1.0, 2.0, 3.0), 4.0, Vec3::Z * 5.0, 0.1, 0.5, p).unwrap();
    /// let two = one.with_light(Vec3::new(-2.0, 1.0, 2.0), 3.0).unwrap();
    /// let (at, n, albedo) = (Vec3::ZERO, Vec3::Z, Vec3::splat(0.5));
    /// assert!(two.shade_one(at, n, albedo).x > one.shade_one(at, n, albedo).x);
    /// assert_eq!(two.lights(), 2);
    /// ```
    pub fn with_light(mut self, position: Vec3, intensity: f32) -> Result<Self, ParameterError> {
        if !position.is_finite() {
            return Err(ParameterError::NonFinite("light position"));
        }
        check_non_negative("light intensity", Vec3::splat(intensity))?;
        if self.lights() == Self::MAX_LIGHTS {
            return Err(ParameterError::TooMany("lights", Self::MAX_LIGHTS));
        }
        self.lights[self.count] = (position, intensity);
        self.count += 1;
        Ok(self)
    }

    /// The same kernel without its lights: [`Self::new`]'s parameters but for the light, for
    /// a scene whose lights are all coloured or directional (add them after).
    pub fn without_lights(mut self) -> Self {
        (self.count, self.extra_count) = (0, 0);
        self
    }

    /// The same kernel with a point light of intensity `intensity` per channel: a grey one is
    /// [`Self::with_light`] (to the bit); a coloured one is summed per channel after the grey
    /// lights. Position finite, intensity finite and non-negative, at most
    /// [`Self::MAX_LIGHTS`] lights in all (`"lights"`).
    pub fn with_coloured_light(
        self,
        position: Vec3,
        intensity: Vec3,
    ) -> Result<Self, ParameterError> {
        if intensity.x == intensity.y && intensity.y == intensity.z {
            return self.with_light(position, intensity.x);
        }
        if !position.is_finite() {
            return Err(ParameterError::NonFinite("light position"));
        }
        check_non_negative("light intensity", intensity)?;
        self.with_extra(Extra::Point(position, intensity))
    }

    /// The same kernel with a directional light: `to_light` the unit vector from the surface
    /// towards it (as [`crate::LightKind::Directional`] holds it), `intensity` its irradiance
    /// per channel, with no falloff. Finite, `to_light` of unit length within 1e-5
    /// (`"light direction"`), intensity non-negative, at most [`Self::MAX_LIGHTS`] lights in
    /// all (`"lights"`).
    ///
    /// ```
    /// use nyquist_shade::{PointBlinnPhong, SpecularExponent};
    /// use nyquist_shade::glam::Vec3;
    /// let p = SpecularExponent::integer(8);
    /// let base = PointBlinnPhong::new(Vec3::Y, 1.0, Vec3::Z * 4.0, 0.0, 0.0, p).unwrap();
    /// let sun = base.without_lights().with_directional(Vec3::Y, Vec3::new(1.0, 0.5, 0.0)).unwrap();
    /// let c = sun.shade_one(Vec3::ZERO, Vec3::Y, Vec3::ONE);
    /// assert_eq!(c, Vec3::new(1.0, 0.5, 0.0));
    /// ```
    pub fn with_directional(self, to_light: Vec3, intensity: Vec3) -> Result<Self, ParameterError> {
        if !to_light.is_finite() || (to_light.length() - 1.0).abs() > 1e-5 {
            return Err(ParameterError::NonFinite("light direction"));
        }
        check_non_negative("light intensity", intensity)?;
        self.with_extra(Extra::Directional(to_light, intensity))
    }

    fn with_extra(mut self, light: Extra) -> Result<Self, ParameterError> {
        if self.lights() == Self::MAX_LIGHTS {
            return Err(ParameterError::TooMany("lights", Self::MAX_LIGHTS));
        }
        self.extra[self.extra_count] = light;
        self.extra_count += 1;
        Ok(self)
    }

    /// The same kernel with `colour` added to every fragment's result: the ambient term
    /// `ka Ia` of a material whose ambient coefficient is not its albedo (give the kernel an
    /// `ambient` of 0 then). Finite and non-negative (`"ambient colour"`).
    pub fn with_ambient_colour(mut self, colour: Vec3) -> Result<Self, ParameterError> {
        check_non_negative("ambient colour", colour)?;
        self.ambient_colour = colour;
        Ok(self)
    }

    /// The same kernel with a specular coefficient of one value per channel, replacing
    /// `specular`: finite and non-negative (`"specular colour"`). A grey one gives the kernel
    /// [`Self::new`] gives for that scalar, to the bit; a coloured one multiplies the highlight
    /// sum by it per channel.
    ///
    /// ```
    /// use nyquist_shade::{PointBlinnPhong, SpecularExponent};
    /// use nyquist_shade::glam::Vec3;
    /// let p = SpecularExponent::integer(16);
    /// let (light, eye) = (Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.0, 1.0, 2.0));
    /// let grey = PointBlinnPhong::new(light, 4.0, eye, 0.0, 0.5, p).unwrap();
    /// assert_eq!(grey.with_specular_colour(Vec3::splat(0.5)).unwrap(), grey);
    /// let warm = grey.with_specular_colour(Vec3::new(0.5, 0.25, 0.0)).unwrap();
    /// let c = warm.shade_one(Vec3::ZERO, Vec3::Y, Vec3::ZERO);
    /// assert!(c.x > c.y && c.y > c.z && c.z == 0.0);
    /// ```
    pub fn with_specular_colour(mut self, colour: Vec3) -> Result<Self, ParameterError> {
        check_non_negative("specular colour", colour)?;
        (self.specular, self.tint) = if colour.x == colour.y && colour.y == colour.z {
            (colour.x, Vec3::ONE)
        } else {
            (1.0, colour)
        };
        Ok(self)
    }

    /// How many lights the kernel sums.
    pub fn lights(&self) -> usize {
        self.count + self.extra_count
    }

    /// The benchmark scene's parameters (`peers/SCENES.md`, section 4): light at (2, 2, 3) with
    /// intensity 10, eye at (0, 0, 2.7309506), ambient 0.08, specular 0.6, exponent 150.
    pub fn benchmark_scene() -> Self {
        Self {
            lights: [(Vec3::new(2.0, 2.0, 3.0), 10.0); Self::MAX_LIGHTS],
            count: 1,
            extra: [Extra::Point(Vec3::ZERO, Vec3::ZERO); Self::MAX_LIGHTS],
            extra_count: 0,
            eye: Vec3::new(0.0, 0.0, 2.730_950_6),
            ambient: 0.08,
            ambient_colour: Vec3::ZERO,
            specular: 0.6,
            tint: Vec3::ONE,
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
        // The view vector and the normal's length are the same for every light.
        let vv = Vec3Lanes::splat(self.eye) - p;
        let v2 = vv.dot(vv);
        let n2 = n.dot(n);
        // A zero normal or view vector gets a zero reciprocal (as normalize_or_zero gives a
        // zero vector); d2 = 0 makes N.L NaN, and max(NaN, 0) = 0 below makes that unlit.
        let rv = v2.map(|v2| 1.0 / v2.sqrt()).where_positive(v2);
        let rn = n2.map(|n2| 1.0 / n2.sqrt()).where_positive(n2);
        let nv = n.dot(vv) * rn * rv;
        let vv2 = v2 * rv * rv;
        let view = View {
            p,
            n,
            vv,
            rn,
            rv,
            nv,
            vv2,
        };
        // One loop over the lights, so the terms are compiled once in each caller; with one
        // light, `ambient + x` and `0 + h` are the one-light formula's values.
        let mut lit = Lanes::splat(self.ambient);
        let mut highlight = Lanes::splat(0.0);
        for &l in &self.lights[..self.count] {
            let (diffuse, specular) = self.light(&view, l);
            lit = lit + diffuse;
            highlight = highlight + specular;
        }
        let albedo = albedo.map(|c| c.max(0.0));
        let mut diffuse = albedo.scale(lit);
        let mut highlight = Vec3Lanes {
            x: highlight * self.tint.x,
            y: highlight * self.tint.y,
            z: highlight * self.tint.z,
        };
        // Coloured and directional lights, per channel (none in a scene of grey point
        // lights, whose sums above are then the result as before).
        if self.extra_count > 0 {
            let mut lit3 = Vec3Lanes::zero();
            let mut high3 = Vec3Lanes::zero();
            for &e in &self.extra[..self.extra_count] {
                let (d, h, intensity) = match e {
                    Extra::Point(position, intensity) => {
                        let (d, h) = self.light(&view, (position, 1.0));
                        (d, h, intensity)
                    }
                    Extra::Directional(to_light, intensity) => {
                        let (d, h) = self.directional(&view, to_light);
                        (d, h, intensity)
                    }
                };
                lit3 = lit3 + Vec3Lanes::uniform_times(intensity, d);
                high3 = high3 + Vec3Lanes::uniform_times(intensity, h);
            }
            diffuse = diffuse + albedo.mul(lit3);
            highlight = highlight + high3.mul_uniform(self.tint);
        }
        (diffuse + highlight + Vec3Lanes::splat(self.ambient_colour)).map(|c| c.min(f32::MAX))
    }
}

/// What every light's term reads of a fragment: its position and normal, the view vector, the
/// reciprocal lengths of the normal and the view vector, `N.V` and `|V|^2`.
struct View<const N: usize> {
    p: Vec3Lanes<N>,
    n: Vec3Lanes<N>,
    vv: Vec3Lanes<N>,
    rn: Lanes<N>,
    rv: Lanes<N>,
    nv: Lanes<N>,
    vv2: Lanes<N>,
}

impl PointBlinnPhong {
    /// One light's `(ndl a, specular spec a)` on `N` lanes. A method, not a closure: a closure
    /// is compiled on its own, for the baseline instruction set, outside the caller's AVX2 code.
    #[inline(always)]
    fn light<const N: usize>(
        &self,
        f: &View<N>,
        (position, intensity): (Vec3, f32),
    ) -> (Lanes<N>, Lanes<N>) {
        let View {
            p,
            n,
            vv,
            rn,
            rv,
            nv,
            vv2,
        } = *f;
        let lv = Vec3Lanes::splat(position) - p;
        let d2 = lv.dot(lv);
        let rl = d2.map(|d2| 1.0 / d2.sqrt());
        let nl = n.dot(lv) * rn * rl;
        let t = nl + nv;
        let s = d2 * rl * rl + vv2 + lv.dot(vv) * rl * rv * 2.0;
        let a = d2
            .map(|d2| (intensity / d2).min(f32::MAX))
            .where_positive(d2);
        let (ndl, spec) = self.cosines(nl, t, s);
        (ndl * a, spec * self.specular * a)
    }

    /// `(max(N.L, 0), (N.H)^p)` from `N.L`, `t = N.(L + V)` and `s = |L + V|^2`: the power is
    /// `(t^2 / s)^(p/2)` where `t > 0` and `N.L > 0`, 0 elsewhere (`s = 0` included).
    #[inline(always)]
    fn cosines<const N: usize>(
        &self,
        nl: Lanes<N>,
        t: Lanes<N>,
        s: Lanes<N>,
    ) -> (Lanes<N>, Lanes<N>) {
        let cos2 = (t * t).zip(s, |t2, s| t2 / s).where_positive(t);
        let ndl = nl.max(0.0);
        // pow_of_square_lanes clamps the squared cosine to [0, 1] (NaN to 0) first.
        let spec = self.exponent.pow_of_square_lanes(cos2).where_positive(ndl);
        (ndl, spec)
    }

    /// A directional light's `(ndl, specular spec)` towards unit `l` on `N` lanes: the point
    /// light's terms with `L` constant and no falloff.
    #[inline(always)]
    fn directional<const N: usize>(&self, f: &View<N>, l: Vec3) -> (Lanes<N>, Lanes<N>) {
        let lv = Vec3Lanes::splat(l);
        let nl = f.n.dot(lv) * f.rn;
        let t = nl + f.nv;
        let s = Lanes::splat(l.length_squared()) + f.vv2 + lv.dot(f.vv) * f.rv * 2.0;
        let (ndl, spec) = self.cosines(nl, t, s);
        (ndl, spec * self.specular)
    }
}
