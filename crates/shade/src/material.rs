//! Materials: the coefficients `ka`, `kd`, `ks`, the exponent `p`, and two options.
//!
//! In: coefficients per color channel in linear RGB. Out: a validated [`Material`].

use nyquist_math::glam::Vec3;

use crate::error::{ParameterError, check_non_negative};
use crate::pow::SpecularExponent;

/// Which vector the specular lobe is centred on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpecularModel {
    /// Blinn-Phong, the course's model: `max(0, n.h)^p` with `h = normalize(l + v)`.
    #[default]
    BlinnPhong,
    /// Phong's original model: `max(0, r.v)^p` with `r = 2 (n.l) n - l`, the mirror direction
    /// of `l`. For the same lobe width its exponent is about a quarter of Blinn-Phong's at
    /// normal incidence and in the plane of incidence; across that plane the ratio is
    /// `4 cos^2(incidence)` (measured in `tests/model.rs`, tabulated in the crate README).
    Phong,
}

/// Whether the lobes are scaled so that they reflect a bounded fraction of the light.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Normalization {
    /// The course's formula as written:
    /// `kd (I/r^2) max(0, n.l) + ks (I/r^2) max(0, n.h)^p`.
    #[default]
    Course,
    /// Energy-normalized: the lobes become BRDFs times the cosine of incidence,
    /// `(kd / pi) (I/r^2) max(0, n.l) + ks ((p + 8) / (8 pi)) (I/r^2) max(0, n.h)^p max(0, n.l)`
    /// (Phong: `(p + 2) / (2 pi)` in place of `(p + 8) / (8 pi)`).
    ///
    /// What it changes: the light a lobe reflects in total no longer falls as `1/p` when the
    /// highlight narrows (it stays near `ks`, measured in `tests/model.rs`), so `p` sets
    /// glossiness and `ks` sets brightness independently; with `kd + ks <= 1` a surface never
    /// reflects more light than it receives; and everything is `pi` times darker than the
    /// course's formula for the same intensities (multiply `I` by `pi` to compare images).
    Energy,
}

/// The reflection coefficients of a surface, each per color channel:
/// `L = ka Ia + kd (I/r^2) max(0, n.l) + ks (I/r^2) max(0, n.h)^p`.
///
/// Build it with [`Material::new`] (validating); change one coefficient per fragment (from a
/// texture, say) with [`Material::with_diffuse`] and friends, which clamp instead of failing.
///
/// ```
/// use nyquist_shade::Material;
/// use nyquist_shade::glam::Vec3;
/// // GAMES101 assignment 3: ka 0.005, kd the vertex color, ks 0.7937, p 150.
/// let kd = Vec3::new(148.0, 121.0, 92.0) / 255.0;
/// let m = Material::new(Vec3::splat(0.005), kd, Vec3::splat(0.7937), 150.0).unwrap();
/// assert_eq!(m.exponent().value(), 150.0);
/// assert!(Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ONE, f32::INFINITY).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    ka: Vec3,
    kd: Vec3,
    ks: Vec3,
    exponent: SpecularExponent,
    model: SpecularModel,
    normalization: Normalization,
}

impl Material {
    /// A Blinn-Phong material with the course's normalization. Each coefficient must be finite
    /// and non-negative (errors name `"ka"`, `"kd"`, `"ks"`), and so must `p` (`"exponent p"`).
    pub fn new(ka: Vec3, kd: Vec3, ks: Vec3, p: f32) -> Result<Self, ParameterError> {
        check_non_negative("ka", ka)?;
        check_non_negative("kd", kd)?;
        check_non_negative("ks", ks)?;
        Ok(Self {
            ka,
            kd,
            ks,
            exponent: SpecularExponent::new(p)?,
            model: SpecularModel::default(),
            normalization: Normalization::default(),
        })
    }

    /// The same material with another specular model.
    pub fn with_model(self, model: SpecularModel) -> Self {
        Self { model, ..self }
    }

    /// The same material with another normalization.
    pub fn with_normalization(self, normalization: Normalization) -> Self {
        Self {
            normalization,
            ..self
        }
    }

    /// The same material with `ka` replaced, each component clamped to [0, `f32::MAX`] (NaN
    /// becomes 0): for per-fragment values, which must not fail.
    pub fn with_ambient(self, ka: Vec3) -> Self {
        Self {
            ka: sanitize(ka),
            ..self
        }
    }

    /// The same material with `kd` replaced (a texel, say), clamped like
    /// [`Material::with_ambient`].
    ///
    /// ```
    /// use nyquist_shade::Material;
    /// use nyquist_shade::glam::Vec3;
    /// let m = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
    /// assert_eq!(m.with_diffuse(Vec3::new(-1.0, f32::NAN, 0.5)).kd(), Vec3::new(0.0, 0.0, 0.5));
    /// ```
    pub fn with_diffuse(self, kd: Vec3) -> Self {
        Self {
            kd: sanitize(kd),
            ..self
        }
    }

    /// The same material with `ks` replaced, clamped like [`Material::with_ambient`].
    pub fn with_specular(self, ks: Vec3) -> Self {
        Self {
            ks: sanitize(ks),
            ..self
        }
    }

    /// The ambient coefficient `ka`.
    pub fn ka(&self) -> Vec3 {
        self.ka
    }

    /// The diffuse coefficient `kd`.
    pub fn kd(&self) -> Vec3 {
        self.kd
    }

    /// The specular coefficient `ks`.
    pub fn ks(&self) -> Vec3 {
        self.ks
    }

    /// The specular exponent `p`.
    pub fn exponent(&self) -> SpecularExponent {
        self.exponent
    }

    /// The specular model.
    pub fn model(&self) -> SpecularModel {
        self.model
    }

    /// The normalization.
    pub fn normalization(&self) -> Normalization {
        self.normalization
    }

    /// The factor the diffuse term is scaled by: 1, or `1 / pi` when energy-normalized.
    pub fn diffuse_scale(&self) -> f32 {
        match self.normalization {
            Normalization::Course => 1.0,
            Normalization::Energy => core::f32::consts::FRAC_1_PI,
        }
    }

    /// The factor the specular term is scaled by: 1, or `(p + 8) / (8 pi)` (Blinn-Phong) and
    /// `(p + 2) / (2 pi)` (Phong) when energy-normalized.
    ///
    /// ```
    /// use nyquist_shade::{Material, Normalization};
    /// use nyquist_shade::glam::Vec3;
    /// let m = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ONE, 8.0).unwrap();
    /// assert_eq!(m.specular_scale(), 1.0);
    /// let e = m.with_normalization(Normalization::Energy).specular_scale();
    /// assert!((e - 2.0 / std::f32::consts::PI).abs() < 1e-6);
    /// ```
    pub fn specular_scale(&self) -> f32 {
        let p = self.exponent.value();
        match (self.normalization, self.model) {
            (Normalization::Course, _) => 1.0,
            (Normalization::Energy, SpecularModel::BlinnPhong) => {
                (p + 8.0) / (8.0 * core::f32::consts::PI)
            }
            (Normalization::Energy, SpecularModel::Phong) => {
                (p + 2.0) / (2.0 * core::f32::consts::PI)
            }
        }
    }
}

/// Clamps each component to [0, `f32::MAX`]; NaN becomes 0 (`f32::max` returns the non-NaN
/// operand).
pub(crate) fn sanitize(v: Vec3) -> Vec3 {
    Vec3::new(sanitize_f32(v.x), sanitize_f32(v.y), sanitize_f32(v.z))
}

#[allow(clippy::manual_clamp)] // NaN must become 0, which `clamp` would not do
#[inline(always)]
pub(crate) fn sanitize_f32(x: f32) -> f32 {
    x.max(0.0).min(f32::MAX)
}
