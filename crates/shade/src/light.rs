//! Lights: ambient, point (with `1/r^2` falloff) and directional, any number of each.
//!
//! In: positions and directions in the space the fragments are shaded in (world or view space:
//! the crate does not care, as long as fragments, eye and lights share it), and intensities per
//! color channel in linear RGB. Out: a validated [`LightSet`] that the shading functions read.

use nyquist_math::glam::Vec3;

use crate::error::{ParameterError, check_non_negative};

/// One light. Build it with [`Light::ambient`], [`Light::point`] or [`Light::directional`],
/// which validate their inputs; read it back with [`Light::kind`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    kind: LightKind,
}

/// What a [`Light`] is, with its (validated) parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Light arriving equally from everywhere: contributes `ka * intensity`.
    Ambient {
        /// `Ia`, per channel.
        intensity: Vec3,
    },
    /// A point light: irradiance `intensity / r^2` at distance `r`.
    Point {
        /// The light's position.
        position: Vec3,
        /// `I`, per channel.
        intensity: Vec3,
    },
    /// A light at infinity: irradiance `intensity` from one direction, no falloff.
    Directional {
        /// Unit vector from the surface towards the light (minus the direction light travels).
        to_light: Vec3,
        /// Irradiance, per channel.
        intensity: Vec3,
    },
}

impl Light {
    /// An ambient light of intensity `Ia` per channel (finite, non-negative: `"ambient
    /// intensity"`).
    pub fn ambient(intensity: Vec3) -> Result<Self, ParameterError> {
        check_non_negative("ambient intensity", intensity)?;
        Ok(Self {
            kind: LightKind::Ambient { intensity },
        })
    }

    /// A point light at `position` (finite: `"light position"`) with intensity `I` per channel
    /// (finite, non-negative: `"light intensity"`).
    ///
    /// ```
    /// use nyquist_shade::{Light, LightKind};
    /// use nyquist_shade::glam::Vec3;
    /// // GAMES101 assignment 3's first light.
    /// let light = Light::point(Vec3::splat(20.0), Vec3::splat(500.0)).unwrap();
    /// assert!(matches!(light.kind(), LightKind::Point { .. }));
    /// assert!(Light::point(Vec3::ZERO, Vec3::splat(-1.0)).is_err());
    /// ```
    pub fn point(position: Vec3, intensity: Vec3) -> Result<Self, ParameterError> {
        if !position.is_finite() {
            return Err(ParameterError::NonFinite("light position"));
        }
        check_non_negative("light intensity", intensity)?;
        Ok(Self {
            kind: LightKind::Point {
                position,
                intensity,
            },
        })
    }

    /// A directional light whose light travels along `direction` (finite and non-zero:
    /// `"light direction"`; its length does not matter), with irradiance `intensity` per
    /// channel (`"light intensity"`).
    ///
    /// ```
    /// use nyquist_shade::{Light, LightKind};
    /// use nyquist_shade::glam::Vec3;
    /// let sun = Light::directional(Vec3::new(0.0, -2.0, 0.0), Vec3::ONE).unwrap();
    /// assert_eq!(sun.kind(), LightKind::Directional { to_light: Vec3::Y, intensity: Vec3::ONE });
    /// ```
    pub fn directional(direction: Vec3, intensity: Vec3) -> Result<Self, ParameterError> {
        if !direction.is_finite() {
            return Err(ParameterError::NonFinite("light direction"));
        }
        // Scale by the largest component first so that neither huge nor tiny directions
        // overflow or underflow when squared.
        let largest = direction.abs().max_element();
        if largest == 0.0 {
            return Err(ParameterError::ZeroLength("light direction"));
        }
        let to_light = -(direction / largest).normalize();
        check_non_negative("light intensity", intensity)?;
        Ok(Self {
            kind: LightKind::Directional {
                to_light,
                intensity,
            },
        })
    }

    /// The light's kind and parameters.
    pub fn kind(self) -> LightKind {
        self.kind
    }
}

/// The lights a fragment is shaded with, prepared once: the ambient intensities summed, the
/// point and directional lights kept in order.
///
/// ```
/// use nyquist_shade::{Light, LightSet};
/// use nyquist_shade::glam::Vec3;
/// let lights = LightSet::new(&[
///     Light::ambient(Vec3::splat(10.0)).unwrap(),
///     Light::point(Vec3::new(20.0, 20.0, 20.0), Vec3::splat(500.0)).unwrap(),
///     Light::point(Vec3::new(-20.0, 20.0, 0.0), Vec3::splat(500.0)).unwrap(),
/// ]);
/// assert_eq!(lights.ambient(), Vec3::splat(10.0));
/// assert_eq!(lights.direct().len(), 2);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSet {
    ambient: Vec3,
    direct: Vec<Light>,
}

impl LightSet {
    /// Collects `lights`. Ambient intensities are summed (saturating at `f32::MAX`, so many huge
    /// ambient lights cannot overflow to infinity).
    pub fn new(lights: &[Light]) -> Self {
        let mut ambient = Vec3::ZERO;
        let mut direct = Vec::new();
        for light in lights {
            match light.kind {
                LightKind::Ambient { intensity } => {
                    ambient = (ambient + intensity).min(Vec3::splat(f32::MAX));
                }
                _ => direct.push(*light),
            }
        }
        Self { ambient, direct }
    }

    /// The summed ambient intensity `Ia`.
    pub fn ambient(&self) -> Vec3 {
        self.ambient
    }

    /// The point and directional lights, in the order given.
    pub fn direct(&self) -> &[Light] {
        &self.direct
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directional_lights_accept_extreme_but_finite_directions() {
        for d in [Vec3::new(0.0, 0.0, 1e-45), Vec3::new(3e38, 3e38, 0.0)] {
            let LightKind::Directional { to_light, .. } =
                Light::directional(d, Vec3::ONE).unwrap().kind()
            else {
                panic!("not directional");
            };
            assert!((to_light.length() - 1.0).abs() < 1e-6, "{d} -> {to_light}");
            assert!(to_light.dot(d) < 0.0);
        }
    }

    #[test]
    fn invalid_parameters_are_named() {
        assert_eq!(
            Light::directional(Vec3::ZERO, Vec3::ONE),
            Err(ParameterError::ZeroLength("light direction"))
        );
        assert_eq!(
            Light::point(Vec3::splat(f32::INFINITY), Vec3::ONE),
            Err(ParameterError::NonFinite("light position"))
        );
        assert_eq!(
            Light::ambient(Vec3::new(0.0, f32::NAN, 0.0)),
            Err(ParameterError::NonFinite("ambient intensity"))
        );
    }
}
