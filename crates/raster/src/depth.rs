//! Depth tests and depth formats.
//!
//! In: an incoming sample depth and the stored one. Out: pass or fail. The z-buffer of the course
//! notes is `Less` with the buffer cleared to the far value (1.0); reversed depth (near -> 1,
//! far -> 0) is `Greater` with the buffer cleared to 0.0, which spends f32's dense exponents on
//! the far range where perspective depth needs them.

/// The comparison a sample's depth must pass against the stored depth to be written.
///
/// ```
/// use nyquist_raster::DepthFunc;
/// assert!(DepthFunc::Less.passes(0.25, 0.5));
/// assert!(!DepthFunc::Less.passes(0.5, 0.5));
/// assert!(DepthFunc::LessEqual.passes(0.5, 0.5));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DepthFunc {
    /// Never passes.
    Never,
    /// Passes if incoming < stored (the course's z-buffer).
    #[default]
    Less,
    /// Passes if incoming == stored.
    Equal,
    /// Passes if incoming <= stored.
    LessEqual,
    /// Passes if incoming > stored (reversed depth).
    Greater,
    /// Passes if incoming != stored.
    NotEqual,
    /// Passes if incoming >= stored.
    GreaterEqual,
    /// Always passes (no depth test).
    Always,
}

impl DepthFunc {
    /// Does `incoming` pass against `stored`? NaN never passes except with `Always` and
    /// `NotEqual`.
    ///
    /// ```
    /// # use nyquist_raster::DepthFunc;
    /// assert!(DepthFunc::Always.passes(f32::NAN, 0.0));
    /// assert!(!DepthFunc::Never.passes(0.0, 1.0));
    /// ```
    #[inline(always)]
    pub fn passes(self, incoming: f32, stored: f32) -> bool {
        match self {
            Self::Never => false,
            Self::Less => incoming < stored,
            Self::Equal => incoming == stored,
            Self::LessEqual => incoming <= stored,
            Self::Greater => incoming > stored,
            Self::NotEqual => incoming != stored,
            Self::GreaterEqual => incoming >= stored,
            Self::Always => true,
        }
    }

    /// The value a depth buffer is cleared to for this test to keep the nearest surface:
    /// 1.0 (far) for the less-family, 0.0 for the greater-family (reversed depth).
    ///
    /// ```
    /// # use nyquist_raster::DepthFunc;
    /// assert_eq!(DepthFunc::Less.far_value(), 1.0);
    /// assert_eq!(DepthFunc::Greater.far_value(), 0.0);
    /// ```
    pub fn far_value(self) -> f32 {
        match self {
            Self::Greater | Self::GreaterEqual => 0.0,
            _ => 1.0,
        }
    }
}

/// How depth values are stored.
///
/// Both formats live in the same `f32` buffer: `Unorm24` stores `round(clamp(z, 0, 1) * (2^24 -
/// 1))`, an integer that f32 holds exactly, so comparisons behave as on 24-bit integer hardware.
///
/// ```
/// use nyquist_raster::DepthFormat;
/// assert_eq!(DepthFormat::Float32.quantize(0.3), 0.3);
/// assert_eq!(DepthFormat::Unorm24.quantize(1.0), 16_777_215.0);
/// assert_eq!(DepthFormat::Unorm24.quantize(-2.0), 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DepthFormat {
    /// 32-bit float, stored as computed.
    #[default]
    Float32,
    /// 24-bit unsigned normalized integer.
    Unorm24,
}

impl DepthFormat {
    /// The stored form of depth `z`.
    ///
    /// ```
    /// # use nyquist_raster::DepthFormat;
    /// assert_eq!(DepthFormat::Unorm24.quantize(0.5), 8_388_608.0);
    /// ```
    #[inline(always)]
    pub fn quantize(self, z: f32) -> f32 {
        match self {
            Self::Float32 => z,
            Self::Unorm24 => (z.clamp(0.0, 1.0) * 16_777_215.0).round(),
        }
    }
}

/// Zero-sized comparison types, so the hot loop is compiled once per depth function.
pub(crate) trait Compare {
    fn pass(incoming: f32, stored: f32) -> bool;
}

macro_rules! compare {
    ($($name:ident => |$a:ident, $b:ident| $e:expr;)*) => {
        $(
            pub(crate) struct $name;
            impl Compare for $name {
                #[inline(always)]
                fn pass($a: f32, $b: f32) -> bool { $e }
            }
        )*
    };
}

compare! {
    CmpNever => |_a, _b| false;
    CmpLess => |a, b| a < b;
    CmpEqual => |a, b| a == b;
    CmpLessEqual => |a, b| a <= b;
    CmpGreater => |a, b| a > b;
    CmpNotEqual => |a, b| a != b;
    CmpGreaterEqual => |a, b| a >= b;
    CmpAlways => |_a, _b| true;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The monomorphized comparisons agree with the enum on awkward values.
    #[test]
    fn compare_types_match_enum() {
        let vals = [0.0f32, -0.0, 0.5, 1.0, f32::NAN, f32::INFINITY, -1.0];
        type Pass = fn(f32, f32) -> bool;
        let funcs: [(DepthFunc, Pass); 8] = [
            (DepthFunc::Never, CmpNever::pass),
            (DepthFunc::Less, CmpLess::pass),
            (DepthFunc::Equal, CmpEqual::pass),
            (DepthFunc::LessEqual, CmpLessEqual::pass),
            (DepthFunc::Greater, CmpGreater::pass),
            (DepthFunc::NotEqual, CmpNotEqual::pass),
            (DepthFunc::GreaterEqual, CmpGreaterEqual::pass),
            (DepthFunc::Always, CmpAlways::pass),
        ];
        for (f, g) in funcs {
            for a in vals {
                for b in vals {
                    assert_eq!(f.passes(a, b), g(a, b), "{f:?} {a} {b}");
                }
            }
        }
    }

    #[test]
    fn unorm24_is_monotone_and_exact() {
        let mut last = -1.0;
        for i in 0..=1000 {
            let q = DepthFormat::Unorm24.quantize(i as f32 / 1000.0);
            assert!(q >= last && q.fract() == 0.0);
            last = q;
        }
    }
}
