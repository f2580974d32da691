//! [`Texture2D`]: a base image plus the structures that minification filters need (mip pyramid,
//! ripmap, summed-area table), each built only when a filter first asks for it, and the
//! [`Texture2D::sample`] entry point that dispatches on a [`Sampler`].
//!
//! In: an [`Image2D`] (or a file), (u, v), derivatives. Out: linear RGBA.

use crate::filter::{Addressing, bicubic, bilinear, nearest};
use crate::lod::{self, Derivatives};
use crate::mipmap::{self, MipFilter};
use crate::ripmap::RipMap;
use crate::sampler::{Filter, Footprint, MipMode, Prefilter, Sampler};
use crate::sat::SummedAreaTable;
use crate::{Image2D, TextureError, aniso, ewa};
use nyquist_math::glam::{Vec2, Vec4};
use std::sync::OnceLock;

/// A 2D texture: the base level and, built lazily on first use, its mip pyramid, ripmap and
/// summed-area table. Sampling takes `&self` and is thread-safe (the lazy parts are `OnceLock`s).
#[derive(Clone, Debug)]
pub struct Texture2D {
    base: Image2D,
    mip_filter: MipFilter,
    mips: OnceLock<Vec<Image2D>>,
    rips: OnceLock<RipMap>,
    sat: OnceLock<SummedAreaTable>,
    opaque: OnceLock<bool>,
    /// The levels built when asked ([`Texture2D::build_decoded`]), decoded to linear float
    /// RGBA.
    decoded: OnceLock<Vec<Vec<[f32; 4]>>>,
}

/// A position and its footprint in normalized image coordinates (s right, t down, both in
/// [0, 1] over the image), derivatives per screen pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StFootprint {
    pub(crate) st: Vec2,
    pub(crate) dx: Vec2,
    pub(crate) dy: Vec2,
}

/// NaN derivatives become 0 (no footprint); infinities become 1e30 (the whole texture).
#[inline(always)]
pub(crate) fn sanitize_derivative(d: f32) -> f32 {
    if d.is_nan() {
        0.0
    } else {
        d.clamp(-1e30, 1e30)
    }
}

impl Texture2D {
    /// A texture over `image`, with the default linear-light [`MipFilter::Box`] pyramid.
    pub fn new(image: Image2D) -> Self {
        Self {
            base: image,
            mip_filter: MipFilter::Box,
            mips: OnceLock::new(),
            rips: OnceLock::new(),
            sat: OnceLock::new(),
            opaque: OnceLock::new(),
            decoded: OnceLock::new(),
        }
    }

    /// A texture whose pyramid (when one is needed) is built with `filter`.
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D, MipFilter, Texture2D};
    /// let odd = Image2D::from_rgba8(3, 3, vec![[0; 4]; 9], ColorSpace::Linear).unwrap();
    /// assert!(Texture2D::with_mip_filter(odd, MipFilter::Box8Rounded).is_err());
    /// ```
    pub fn with_mip_filter(image: Image2D, filter: MipFilter) -> Result<Self, TextureError> {
        filter.check(&image)?;
        Ok(Self {
            mip_filter: filter,
            ..Self::new(image)
        })
    }

    /// Loads an image file (see [`Image2D::load`]). With the default feature `image`.
    #[cfg(feature = "image")]
    pub fn load(
        path: impl AsRef<std::path::Path>,
        space: crate::ColorSpace,
    ) -> Result<Self, TextureError> {
        Image2D::load(path, space).map(Self::new)
    }

    /// Base width in texels.
    pub fn width(&self) -> u32 {
        self.base.width()
    }

    /// Base height in texels.
    pub fn height(&self) -> u32 {
        self.base.height()
    }

    /// The base level.
    pub fn image(&self) -> &Image2D {
        &self.base
    }

    /// Whether every texel of the base level has alpha one ([`Image2D::is_opaque`]), computed
    /// on the first call and kept.
    pub fn is_opaque(&self) -> bool {
        *self.opaque.get_or_init(|| self.base.is_opaque())
    }

    /// The filter the pyramid is (or will be) built with.
    pub fn mip_filter(&self) -> MipFilter {
        self.mip_filter
    }

    /// Number of levels of the full pyramid (whether or not it is built yet).
    pub fn level_count(&self) -> usize {
        mipmap::level_count(self.width(), self.height())
    }

    /// Whether the pyramid has been built (only minifying samplers, or [`Self::build_mips`], do).
    pub fn mips_built(&self) -> bool {
        self.mips.get().is_some()
    }

    /// Builds the pyramid now, if it is not built yet (e.g. outside a timed loop).
    pub fn build_mips(&self) {
        self.mips();
    }

    fn mips(&self) -> &[Image2D] {
        self.mips
            .get_or_init(|| mipmap::build_levels(&self.base, self.mip_filter))
    }

    /// Level `i` of the pyramid (0 is the base), clamped to the last level; builds the pyramid
    /// on first use of a level above 0.
    pub fn level(&self, i: usize) -> &Image2D {
        if i == 0 || self.level_count() == 1 {
            &self.base
        } else {
            &self.mips()[(i - 1).min(self.level_count() - 2)]
        }
    }

    /// Builds a copy of the levels built so far (every level of the pyramid once it is built,
    /// else the base alone) decoded to linear float RGBA, texel for texel the values
    /// [`Image2D::fetch`] gives, for the eight-lane sampler ([`crate::batch`]) to read instead
    /// of the stored texels: eight 16-byte loads and a transpose per corner of eight lanes
    /// rather than gathers of the texels and of the sRGB table, with the same results. A texture of another format than 8-bit
    /// RGBA or 16-bit float RGBA keeps none (its lookups take the scalar path). Costs
    /// [`Self::decoded_bytes`]; later calls do nothing.
    ///
    /// ```
    /// use nyquist_texture::{Image2D, TexelFormat, Texture2D};
    /// let img = Image2D::from_fn(4, 2, TexelFormat::Rgba8Srgb, |x, _| [x as f32 / 3.0; 4].into()).unwrap();
    /// let t = Texture2D::new(img);
    /// assert!(t.decoded().is_none());
    /// t.build_mips();
    /// t.build_decoded();
    /// let levels = t.decoded().unwrap();
    /// assert_eq!(levels.len(), t.level_count());
    /// assert_eq!(levels[0][3], t.image().fetch(3, 0).to_array());
    /// assert_eq!(t.decoded_bytes(true), (8 + 2 + 1) * 16);
    /// assert_eq!(t.allocated_bytes(), 8 * 4 + 3 * 4 + t.decoded_bytes(true));
    /// ```
    pub fn build_decoded(&self) {
        if self.base.rgba8().is_none() && self.base.rgba16f().is_none() {
            return;
        }
        let levels = if self.mips_built() {
            self.level_count()
        } else {
            1
        };
        self.decoded.get_or_init(|| {
            (0..levels)
                .map(|i| {
                    let img = self.level(i);
                    (0..img.height())
                        .flat_map(|y| (0..img.width()).map(move |x| img.fetch(x, y).to_array()))
                        .collect()
                })
                .collect()
        });
    }

    /// The decoded levels, level 0 first, once [`Self::build_decoded`] has built them.
    pub fn decoded(&self) -> Option<&[Vec<[f32; 4]>]> {
        self.decoded.get().map(Vec::as_slice)
    }

    /// Bytes that [`Self::build_decoded`] keeps: 16 per texel of the base level, and of every
    /// level above it with `pyramid`.
    pub fn decoded_bytes(&self, pyramid: bool) -> usize {
        let above = if pyramid {
            prefilter_bytes(self.width(), self.height(), 1, Prefilter::MipPyramid)
        } else {
            0
        };
        16 * (self.base.texel_count() + above)
    }

    /// The ripmap, built on first use.
    pub fn ripmap(&self) -> &RipMap {
        self.rips.get_or_init(|| RipMap::new(&self.base))
    }

    /// The summed-area table, built on first use.
    pub fn summed_area_table(&self) -> &SummedAreaTable {
        self.sat.get_or_init(|| SummedAreaTable::new(&self.base))
    }

    /// Builds what `prefilter` names now, if it is not built yet (e.g. outside a timed loop,
    /// before threads share the texture).
    pub fn prepare(&self, prefilter: Prefilter) {
        match prefilter {
            Prefilter::None => {}
            Prefilter::MipPyramid => self.build_mips(),
            Prefilter::Ripmap => {
                self.ripmap();
            }
            Prefilter::SummedAreaTable => {
                self.summed_area_table();
            }
        }
    }

    /// Bytes that `prefilter`'s structure keeps once built (the pyramid's levels above the base,
    /// the ripmap's levels with its own copy of the base, or the table), whether or not it is
    /// built yet.
    ///
    /// ```
    /// use nyquist_texture::{Image2D, Prefilter, TexelFormat, Texture2D};
    /// let img = Image2D::from_fn(4, 2, TexelFormat::Rgba8Srgb, |_, _| Default::default()).unwrap();
    /// let t = Texture2D::new(img);
    /// assert_eq!(t.prefilter_bytes(Prefilter::None), 0);
    /// assert_eq!(t.prefilter_bytes(Prefilter::MipPyramid), (2 + 1) * 4);
    /// // Levels 4x2, 2x2, 1x2, 4x1, 2x1 and 1x1.
    /// assert_eq!(t.prefilter_bytes(Prefilter::Ripmap), (8 + 4 + 2 + 4 + 2 + 1) * 4);
    /// assert_eq!(t.prefilter_bytes(Prefilter::SummedAreaTable), 5 * 3 * 32);
    /// t.prepare(Prefilter::Ripmap);
    /// assert_eq!(t.allocated_bytes(), t.image().byte_size() + t.prefilter_bytes(Prefilter::Ripmap));
    /// ```
    pub fn prefilter_bytes(&self, prefilter: Prefilter) -> usize {
        prefilter_bytes(
            self.width(),
            self.height(),
            self.base.format().bytes_per_texel(),
            prefilter,
        )
    }

    /// Bytes of texel storage now allocated: base, plus whatever lazy structures exist.
    pub fn allocated_bytes(&self) -> usize {
        self.base.byte_size()
            + self
                .mips
                .get()
                .map_or(0, |m| m.iter().map(Image2D::byte_size).sum())
            + self.rips.get().map_or(0, RipMap::byte_size)
            + self.sat.get().map_or(0, SummedAreaTable::byte_size)
            + self
                .decoded
                .get()
                .map_or(0, |d| d.iter().map(|l| 16 * l.len()).sum())
    }

    /// Nearest texel at `uv` (v up, repeat).
    pub fn sample_nearest(&self, uv: Vec2) -> Vec4 {
        self.sample(&Sampler::nearest(), uv, Derivatives::ZERO)
    }

    /// Bilinear at `uv` on the base level (v up, repeat).
    ///
    /// ```
    /// use nyquist_math::glam::{Vec2, Vec4};
    /// use nyquist_texture::{Image2D, TexelFormat, Texture2D};
    /// let ramp = Image2D::from_fn(8, 1, TexelFormat::R32F, |x, _| Vec4::splat(x as f32)).unwrap();
    /// let tex = Texture2D::new(ramp);
    /// assert_eq!(tex.sample_bilinear(Vec2::new(0.5, 0.5)).x, 3.5);
    /// ```
    pub fn sample_bilinear(&self, uv: Vec2) -> Vec4 {
        self.sample(&Sampler::bilinear(), uv, Derivatives::ZERO)
    }

    /// Trilinear at `uv` with the caller's lambda (v up, repeat, no bias or clamp beyond the
    /// pyramid's range; lambda <= 0 magnifies bilinearly).
    pub fn sample_trilinear(&self, uv: Vec2, lambda: f32) -> Vec4 {
        let s = Sampler::trilinear();
        self.sample_isotropic(&s, s.v_axis.to_st(uv), lambda)
    }

    /// lambda = log2(rho) for derivatives of (u, v) per pixel, rho in base-level texels
    /// (the Vulkan scale-factor rule, before bias and clamps).
    ///
    /// ```
    /// use nyquist_math::glam::Vec4;
    /// use nyquist_texture::{Image2D, TexelFormat, Texture2D};
    /// let tex = Texture2D::new(Image2D::from_fn(256, 256, TexelFormat::R8, |_, _| Vec4::ONE).unwrap());
    /// assert_eq!(tex.lod_from_derivatives(4.0 / 256.0, 0.0, 0.0, 1.0 / 256.0), 2.0);
    /// ```
    pub fn lod_from_derivatives(&self, dudx: f32, dvdx: f32, dudy: f32, dvdy: f32) -> f32 {
        lod::lod_from_derivatives(
            &Derivatives {
                dudx,
                dvdx,
                dudy,
                dvdy,
            },
            self.width(),
            self.height(),
        )
    }

    /// The general entry point: samples at `uv` with footprint `d` (derivatives of uv per pixel)
    /// under `sampler`. Any input is accepted: NaN coordinates read the texture origin, NaN
    /// derivatives mean no footprint, huge ones the coarsest level.
    pub fn sample(&self, sampler: &Sampler, uv: Vec2, d: Derivatives) -> Vec4 {
        let v = sampler.v_axis;
        let fp = StFootprint {
            st: v.to_st(uv),
            dx: v.to_st_vector(d.dx()).map(sanitize_derivative),
            dy: v.to_st_vector(d.dy()).map(sanitize_derivative),
        };
        match sampler.footprint {
            Footprint::Isotropic => {
                let lambda = sampler.lod.apply(self.lambda(&fp));
                self.sample_isotropic(sampler, fp.st, lambda)
            }
            Footprint::Anisotropic => aniso::sample(self, sampler, &fp),
            Footprint::Ripmap => self.ripmap().sample(&fp, &sampler.addressing, &sampler.lod),
            Footprint::SummedArea => self.summed_area_table().sample(&fp, &sampler.addressing),
            Footprint::Ewa => ewa::sample(self, sampler, &fp),
        }
    }

    /// lambda of a footprint before bias and clamps.
    #[inline(always)]
    pub(crate) fn lambda(&self, fp: &StFootprint) -> f32 {
        let d = Derivatives::from_vectors(fp.dx, fp.dy);
        lod::lod_from_derivatives(&d, self.width(), self.height())
    }

    /// One isotropic probe at final (biased, clamped) `lambda`, as OpenGL 4.6 section 8.14
    /// describes: magnification for lambda <= 0, else the min filter in the chosen level(s).
    pub(crate) fn sample_isotropic(&self, sampler: &Sampler, st: Vec2, lambda: f32) -> Vec4 {
        let addr = &sampler.addressing;
        if lambda.is_nan() || lambda <= 0.0 {
            return filter_level(&self.base, st, addr, sampler.mag_filter);
        }
        let last = (self.level_count() - 1) as f32;
        match sampler.mip_mode {
            MipMode::None => filter_level(&self.base, st, addr, sampler.min_filter),
            MipMode::Nearest => {
                let d = if lambda <= 0.5 {
                    0.0
                } else {
                    ((lambda + 0.5).ceil() - 1.0).min(last)
                };
                filter_level(self.level(d as usize), st, addr, sampler.min_filter)
            }
            MipMode::Linear => {
                let l = lambda.min(last);
                let d1 = l.floor();
                let frac = l - d1;
                let c1 = filter_level(self.level(d1 as usize), st, addr, sampler.min_filter);
                if frac == 0.0 {
                    return c1;
                }
                let c2 = filter_level(self.level(d1 as usize + 1), st, addr, sampler.min_filter);
                c1.lerp(c2, frac)
            }
        }
    }
}

/// One reconstruction filter on one level.
#[inline]
pub(crate) fn filter_level(img: &Image2D, st: Vec2, addr: &Addressing, filter: Filter) -> Vec4 {
    match filter {
        Filter::Nearest => nearest(img, st, addr),
        Filter::Bilinear => bilinear(img, st, addr),
        Filter::Bicubic(kind) => bicubic(img, st, addr, kind),
    }
}

/// [`Texture2D::prefilter_bytes`] of a `width x height` texture of `bytes_per_texel`, before
/// the texture exists.
pub fn prefilter_bytes(
    width: u32,
    height: u32,
    bytes_per_texel: usize,
    prefilter: Prefilter,
) -> usize {
    let (w, h) = (width, height);
    let texels = |(lw, lh): (u32, u32)| lw as usize * lh as usize;
    match prefilter {
        Prefilter::None => 0,
        Prefilter::MipPyramid => (1..mipmap::level_count(w, h))
            .map(|l| texels(mipmap::level_size(w, h, l)))
            .sum::<usize>()
            .saturating_mul(bytes_per_texel),
        Prefilter::Ripmap => {
            let (nx, ny) = (mipmap::level_count(w, 1), mipmap::level_count(1, h));
            (0..ny)
                .flat_map(|j| (0..nx).map(move |i| texels(((w >> i).max(1), (h >> j).max(1)))))
                .sum::<usize>()
                .saturating_mul(bytes_per_texel)
        }
        Prefilter::SummedAreaTable => {
            (w as usize + 1) * (h as usize + 1) * std::mem::size_of::<[f64; 4]>()
        }
    }
}
