//! The one error type of the crate's fallible constructors.

use thiserror::Error;

/// Why a material, light or kernel parameter was rejected. The string names the parameter, as
/// the constructor's documentation spells it (for example `"kd"` or `"light intensity"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
pub enum ParameterError {
    /// A component is NaN or infinite.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// A quantity that must be non-negative (a coefficient, an intensity, an exponent) is not.
    #[error("{0} is negative")]
    Negative(&'static str),
    /// A direction has zero length, so it points nowhere.
    #[error("{0} has zero length")]
    ZeroLength(&'static str),
    /// More items than a fixed-size kernel holds (the string names them, the number is the
    /// most it takes).
    #[error("more {0} than the {1} this kernel takes")]
    TooMany(&'static str, usize),
}

/// Checks that every component of `v` is finite and non-negative.
pub(crate) fn check_non_negative(
    name: &'static str,
    v: nyquist_math::glam::Vec3,
) -> Result<(), ParameterError> {
    if !v.is_finite() {
        Err(ParameterError::NonFinite(name))
    } else if v.min_element() < 0.0 {
        Err(ParameterError::Negative(name))
    } else {
        Ok(())
    }
}
