//! Sampler state: every knob of a texture lookup in one plain value, as GPUs describe it.
//!
//! In: choices (filters, mip mode, footprint filter, anisotropy, wrap, v orientation, LOD bias
//! and clamps). Out: nothing by itself; [`crate::Texture2D::sample`] reads it.

use crate::filter::{Addressing, Cubic};
use crate::lod::LodControl;
use crate::wrap::WrapMode;
use nyquist_math::glam::{Vec2, Vec4};

/// Reconstruction filter within one level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    /// The texel containing the position.
    Nearest,
    /// Bilinear interpolation of the 2x2 nearest texel centres.
    #[default]
    Bilinear,
    /// 4x4 separable cubic.
    Bicubic(Cubic),
}

/// How levels of the mip pyramid are chosen (GL's `*_MIPMAP_*` suffix).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum MipMode {
    /// No pyramid: always the base level (no pyramid is ever built).
    #[default]
    None,
    /// The level nearest lambda (GL `*_MIPMAP_NEAREST`): level ceil(lambda + 1/2) - 1.
    Nearest,
    /// Blend of levels floor(lambda) and floor(lambda) + 1 by the fraction (trilinear with a
    /// bilinear `min_filter`, GL `*_MIPMAP_LINEAR`).
    Linear,
}

/// Which footprint filter handles minification.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Footprint {
    /// One probe, lambda from the longer derivative (`min_filter` + `mip_mode`).
    #[default]
    Isotropic,
    /// `EXT_texture_filter_anisotropic`: N = min(ceil(Pmax / Pmin), `max_anisotropy`) isotropic probes
    /// along the major axis, each at lambda = log2(Pmax / N).
    Anisotropic,
    /// Ripmap: bilinear in the 2^-i x 2^-j levels that fit the axis-aligned footprint, blended
    /// between the four neighbouring (i, j) levels.
    Ripmap,
    /// Summed-area table: the exact box average over the footprint's axis-aligned bounding box.
    SummedArea,
    /// Elliptically weighted average (Greene and Heckbert 1986, as pbrt-v4 does it).
    Ewa,
}

/// What a sampler reads besides the base level: the structure a texture builds, once, before
/// that sampler's first lookup ([`crate::Texture2D::prepare`]).
///
/// ```
/// use nyquist_texture::{Cubic, Prefilter, Sampler};
/// assert_eq!(Sampler::bicubic(Cubic::CatmullRom).prefilter(), Prefilter::None);
/// assert_eq!(Sampler::anisotropic(4.0).prefilter(), Prefilter::MipPyramid);
/// assert_eq!(Sampler::ripmap().prefilter(), Prefilter::Ripmap);
/// assert_eq!(Sampler::summed_area().prefilter(), Prefilter::SummedAreaTable);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Prefilter {
    /// The base level only.
    #[default]
    None,
    /// The mip pyramid.
    MipPyramid,
    /// The ripmap (every 2^-i x 2^-j level).
    Ripmap,
    /// The summed-area table (f64 sums).
    SummedAreaTable,
}

impl Prefilter {
    /// The structure's name, as `--explain` shows it.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::MipPyramid => "mip pyramid",
            Self::Ripmap => "ripmap",
            Self::SummedAreaTable => "summed-area table",
        }
    }
}

/// Orientation of the texture's v axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum VAxis {
    /// v up, as OBJ and the course: texel row = (1 - v) * height (nyquist's convention).
    #[default]
    Up,
    /// v down: texel row = v * height (the benchmark scene, OpenGL with rows uploaded top first).
    Down,
}

impl VAxis {
    /// (u, v) to normalized image coordinates (s, t), t down the rows.
    #[inline]
    pub fn to_st(self, uv: Vec2) -> Vec2 {
        match self {
            Self::Up => Vec2::new(uv.x, 1.0 - uv.y),
            Self::Down => uv,
        }
    }

    /// A derivative of (u, v) to the derivative of (s, t).
    #[inline]
    pub fn to_st_vector(self, d: Vec2) -> Vec2 {
        match self {
            Self::Up => Vec2::new(d.x, -d.y),
            Self::Down => d,
        }
    }
}

/// A complete sampler description. Build one from a preset and adjust fields:
///
/// ```
/// use nyquist_texture::{Sampler, VAxis, WrapMode};
/// let s = Sampler { v_axis: VAxis::Down, ..Sampler::trilinear() }.with_wrap(WrapMode::ClampToEdge);
/// assert_eq!(s.addressing.wrap_t, WrapMode::ClampToEdge);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler {
    /// Filter when lambda <= 0 (the texture is magnified).
    pub mag_filter: Filter,
    /// Filter within a level when lambda > 0 (minified).
    pub min_filter: Filter,
    /// How mip levels are used under minification.
    pub mip_mode: MipMode,
    /// Which footprint filter handles minification.
    pub footprint: Footprint,
    /// Anisotropy limit for [`Footprint::Anisotropic`] (N probes, 1 to 16) and
    /// [`Footprint::Ewa`] (largest major/minor ratio); values outside are clamped.
    pub max_anisotropy: f32,
    /// Wrap modes and border colour.
    pub addressing: Addressing,
    /// Orientation of v.
    pub v_axis: VAxis,
    /// LOD bias and clamps.
    pub lod: LodControl,
}

impl Default for Sampler {
    fn default() -> Self {
        Self::bilinear()
    }
}

impl Sampler {
    /// Nearest texel, no mipmaps.
    pub fn nearest() -> Self {
        Self {
            mag_filter: Filter::Nearest,
            min_filter: Filter::Nearest,
            ..Self::bilinear()
        }
    }

    /// Bilinear, no mipmaps.
    pub fn bilinear() -> Self {
        Self {
            mag_filter: Filter::Bilinear,
            min_filter: Filter::Bilinear,
            mip_mode: MipMode::None,
            footprint: Footprint::Isotropic,
            max_anisotropy: 16.0,
            addressing: Addressing::default(),
            v_axis: VAxis::Up,
            lod: LodControl::default(),
        }
    }

    /// Bicubic, no mipmaps.
    pub fn bicubic(kind: Cubic) -> Self {
        Self {
            mag_filter: Filter::Bicubic(kind),
            min_filter: Filter::Bicubic(kind),
            ..Self::bilinear()
        }
    }

    /// Bilinear within the nearest mip level (GL `LINEAR_MIPMAP_NEAREST`).
    pub fn nearest_mip() -> Self {
        Self {
            mip_mode: MipMode::Nearest,
            ..Self::bilinear()
        }
    }

    /// Trilinear (GL `LINEAR_MIPMAP_LINEAR` with `LINEAR` magnification).
    pub fn trilinear() -> Self {
        Self {
            mip_mode: MipMode::Linear,
            ..Self::bilinear()
        }
    }

    /// N-probe anisotropic over trilinear probes, `max` = 1 to 16.
    pub fn anisotropic(max: f32) -> Self {
        Self {
            footprint: Footprint::Anisotropic,
            max_anisotropy: max,
            ..Self::trilinear()
        }
    }

    /// Ripmap filtering.
    pub fn ripmap() -> Self {
        Self {
            footprint: Footprint::Ripmap,
            ..Self::trilinear()
        }
    }

    /// Summed-area-table box filtering.
    pub fn summed_area() -> Self {
        Self {
            footprint: Footprint::SummedArea,
            ..Self::trilinear()
        }
    }

    /// EWA with pbrt's default anisotropy limit of 8.
    pub fn ewa() -> Self {
        Self {
            footprint: Footprint::Ewa,
            max_anisotropy: 8.0,
            ..Self::trilinear()
        }
    }

    /// The structure this sampler reads besides the base level.
    pub fn prefilter(&self) -> Prefilter {
        match self.footprint {
            Footprint::Ripmap => Prefilter::Ripmap,
            Footprint::SummedArea => Prefilter::SummedAreaTable,
            Footprint::Isotropic | Footprint::Anisotropic if self.mip_mode == MipMode::None => {
                Prefilter::None
            }
            Footprint::Isotropic | Footprint::Anisotropic | Footprint::Ewa => Prefilter::MipPyramid,
        }
    }

    /// The same wrap mode on both axes.
    pub fn with_wrap(mut self, mode: WrapMode) -> Self {
        self.addressing.wrap_s = mode;
        self.addressing.wrap_t = mode;
        self
    }

    /// A border colour (for [`WrapMode::ClampToBorder`]).
    pub fn with_border(mut self, color: Vec4) -> Self {
        self.addressing.border = color;
        self
    }

    /// The anisotropy limit clamped to [1, 16] (NaN to 1).
    pub(crate) fn anisotropy_limit(&self) -> f32 {
        if self.max_anisotropy.is_nan() {
            1.0
        } else {
            self.max_anisotropy.clamp(1.0, 16.0)
        }
    }
}
