//! How to render: resolution, antialiasing, texture filter, shader, shading frequency, depth,
//! color management and threads.

use crate::error::RenderError;
use crate::surface::SurfaceSettings;
use nyquist_math::glam::Vec3;
use nyquist_raster::{CullMode, DepthFormat, SampleCount};
use nyquist_shade::ShadingFrequency;
use nyquist_texture::Sampler;

/// How samples become pixels when there are several per pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Antialias {
    /// Multisampling: coverage and depth per sample, shading once per pixel per triangle at the
    /// pixel centre, box resolve.
    #[default]
    Msaa,
    /// Supersampling: every sample is shaded at its own position, box resolve.
    Ssaa,
}

/// A post-process antialiasing pass over the resolved linear image.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum PostProcess {
    /// None: the resolved samples are the image.
    #[default]
    None,
    /// FXAA 3.11 quality ([`crate::post::fxaa`]) on the linear RGBA image, after the resolve
    /// (so it combines with any sample count).
    Fxaa(crate::post::FxaaSettings),
}

impl PostProcess {
    /// The pass named `none` or `fxaa` (FXAA 3.11 defaults, preset 12); `fxaa-10`, `fxaa-12`,
    /// `fxaa-15`, `fxaa-20`, `fxaa-29`, `fxaa-39` choose the quality preset.
    ///
    /// ```
    /// use nyquist_render::PostProcess;
    /// use nyquist_render::post::{FxaaPreset, FxaaSettings};
    /// assert_eq!(PostProcess::parse("fxaa"), Some(PostProcess::Fxaa(FxaaSettings::default())));
    /// let p39 = FxaaSettings { preset: FxaaPreset::P39, ..FxaaSettings::default() };
    /// assert_eq!(PostProcess::parse("FXAA-39"), Some(PostProcess::Fxaa(p39)));
    /// assert_eq!(PostProcess::parse("smaa"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        use crate::post::{FxaaPreset, FxaaSettings};
        let name = name.to_ascii_lowercase();
        let preset = match name.as_str() {
            "none" | "off" => return Some(Self::None),
            "fxaa" | "fxaa-12" => FxaaPreset::P12,
            "fxaa-10" => FxaaPreset::P10,
            "fxaa-15" => FxaaPreset::P15,
            "fxaa-20" => FxaaPreset::P20,
            "fxaa-29" => FxaaPreset::P29,
            "fxaa-39" => FxaaPreset::P39,
            _ => return None,
        };
        Some(Self::Fxaa(FxaaSettings {
            preset,
            ..FxaaSettings::default()
        }))
    }
}

/// The texture filter, from cheapest to best: every filter of nyquist-texture, by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TextureFilter {
    /// Nearest texel of the base level, no pyramid (GL `NEAREST`).
    Nearest,
    /// Bilinear on the base level, no pyramid (GL `LINEAR`).
    Bilinear,
    /// Catmull-Rom bicubic (4 x 4 texels) on the base level, no pyramid.
    Bicubic,
    /// Nearest texel of the nearest mip level (GL `NEAREST_MIPMAP_NEAREST`).
    NearestMipNearest,
    /// Bilinear in the nearest mip level (GL `LINEAR_MIPMAP_NEAREST`).
    LinearMipNearest,
    /// Nearest texel in each of two mip levels, blended (GL `NEAREST_MIPMAP_LINEAR`).
    NearestMipLinear,
    /// Trilinear: bilinear in two mip levels, blended (GL `LINEAR_MIPMAP_LINEAR`).
    #[default]
    Trilinear,
    /// Ripmap: bilinear in the 2^-i x 2^-j levels that fit the footprint's axis-aligned box.
    Ripmap,
    /// Summed-area table: the exact box average over the footprint's axis-aligned box.
    SummedArea,
    /// Anisotropic: up to `N` trilinear probes along the footprint's major axis (1 to 16).
    Anisotropic(u8),
    /// Elliptical weighted average (pbrt's, at most 8:1 eccentricity; reads the pyramid).
    Ewa,
}

impl TextureFilter {
    /// Every filter, cheapest first, with anisotropic at 16 probes.
    pub const ALL: [TextureFilter; 11] = [
        Self::Nearest,
        Self::Bilinear,
        Self::Bicubic,
        Self::NearestMipNearest,
        Self::LinearMipNearest,
        Self::NearestMipLinear,
        Self::Trilinear,
        Self::Ripmap,
        Self::SummedArea,
        Self::Anisotropic(16),
        Self::Ewa,
    ];

    /// The names [`TextureFilter::parse`] takes, as a list for messages.
    pub const NAMES: &'static str = "nearest, bilinear, bicubic, nearest-mipmap-nearest, \
        linear-mipmap-nearest, nearest-mipmap-linear, trilinear (linear-mipmap-linear), ripmap, \
        sat, aniso (anisotropic) or ewa";

    /// The filter named as in [`TextureFilter::NAMES`] (any case); `aniso` has 16 probes at
    /// most ([`TextureFilter::with_max_anisotropy`] changes it).
    ///
    /// ```
    /// use nyquist_render::TextureFilter;
    /// assert_eq!(TextureFilter::parse("aniso"), Some(TextureFilter::Anisotropic(16)));
    /// assert_eq!(TextureFilter::parse("LINEAR-MIPMAP-LINEAR"), Some(TextureFilter::Trilinear));
    /// assert_eq!(TextureFilter::parse("cubic"), None);
    /// for f in TextureFilter::ALL {
    ///     assert_eq!(TextureFilter::parse(f.name()), Some(f));
    /// }
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name.trim().to_ascii_lowercase().as_str() {
            "nearest" => Self::Nearest,
            "bilinear" | "linear" => Self::Bilinear,
            "bicubic" => Self::Bicubic,
            "nearest-mipmap-nearest" => Self::NearestMipNearest,
            "linear-mipmap-nearest" | "nearest-mipmap" => Self::LinearMipNearest,
            "nearest-mipmap-linear" => Self::NearestMipLinear,
            "trilinear" | "linear-mipmap-linear" => Self::Trilinear,
            "ripmap" => Self::Ripmap,
            "sat" | "summed-area" => Self::SummedArea,
            "aniso" | "anisotropic" => Self::Anisotropic(16),
            "ewa" => Self::Ewa,
            _ => return None,
        })
    }

    /// The name [`TextureFilter::parse`] reads back (`aniso` for every probe count).
    pub fn name(self) -> &'static str {
        match self {
            Self::Nearest => "nearest",
            Self::Bilinear => "bilinear",
            Self::Bicubic => "bicubic",
            Self::NearestMipNearest => "nearest-mipmap-nearest",
            Self::LinearMipNearest => "linear-mipmap-nearest",
            Self::NearestMipLinear => "nearest-mipmap-linear",
            Self::Trilinear => "trilinear",
            Self::Ripmap => "ripmap",
            Self::SummedArea => "sat",
            Self::Anisotropic(_) => "aniso",
            Self::Ewa => "ewa",
        }
    }

    /// The anisotropic filter with at most `n` probes (1 to 16).
    ///
    /// # Errors
    /// [`RenderError::Settings`] when `self` is not [`TextureFilter::Anisotropic`] or `n` is
    /// outside 1 to 16.
    ///
    /// ```
    /// use nyquist_render::TextureFilter;
    /// let f = TextureFilter::Anisotropic(16).with_max_anisotropy(4).unwrap();
    /// assert_eq!(f, TextureFilter::Anisotropic(4));
    /// assert!(TextureFilter::Anisotropic(16).with_max_anisotropy(17).is_err());
    /// assert!(TextureFilter::Trilinear.with_max_anisotropy(4).is_err());
    /// ```
    pub fn with_max_anisotropy(self, n: u32) -> Result<Self, RenderError> {
        match self {
            Self::Anisotropic(_) if (1..=16).contains(&n) => Ok(Self::Anisotropic(n as u8)),
            Self::Anisotropic(_) => Err(RenderError::Settings(format!(
                "max anisotropy {n} is outside 1 to 16"
            ))),
            other => Err(RenderError::Settings(format!(
                "max anisotropy applies to the aniso filter, not {}",
                other.name()
            ))),
        }
    }

    /// The nyquist-texture sampler (repeat wrap, v up).
    ///
    /// ```
    /// # use nyquist_render::TextureFilter;
    /// use nyquist_texture::Prefilter;
    /// assert_eq!(TextureFilter::Bilinear.sampler().prefilter(), Prefilter::None);
    /// assert_eq!(TextureFilter::Ewa.sampler().prefilter(), Prefilter::MipPyramid);
    /// assert_eq!(TextureFilter::SummedArea.sampler().prefilter(), Prefilter::SummedAreaTable);
    /// ```
    pub fn sampler(self) -> Sampler {
        use nyquist_texture::{Cubic, Filter, MipMode};
        let nearest_in_levels = |mip_mode| Sampler {
            mag_filter: Filter::Nearest,
            min_filter: Filter::Nearest,
            mip_mode,
            ..Sampler::bilinear()
        };
        match self {
            Self::Nearest => Sampler::nearest(),
            Self::Bilinear => Sampler::bilinear(),
            Self::Bicubic => Sampler::bicubic(Cubic::CatmullRom),
            Self::NearestMipNearest => nearest_in_levels(MipMode::Nearest),
            Self::LinearMipNearest => Sampler::nearest_mip(),
            Self::NearestMipLinear => nearest_in_levels(MipMode::Linear),
            Self::Trilinear => Sampler::trilinear(),
            Self::Ripmap => Sampler::ripmap(),
            Self::SummedArea => Sampler::summed_area(),
            Self::Anisotropic(n) => Sampler::anisotropic(f32::from(n)),
            Self::Ewa => Sampler::ewa(),
        }
    }

    /// What the filter reads besides the base level, built once per texture.
    pub fn prefilter(self) -> nyquist_texture::Prefilter {
        self.sampler().prefilter()
    }

    /// Whether the filter needs the derivatives of (u, v) (every filter that reads more than
    /// the base level).
    pub fn needs_derivatives(self) -> bool {
        self.prefilter() != nyquist_texture::Prefilter::None
    }
}

/// How the nearest surface of each sample is found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Visibility {
    /// The z-buffer: a depth test per sample, in any drawing order.
    #[default]
    ZBuffer,
    /// The painter's algorithm: triangles sorted back to front by their centroid's depth
    /// (after clipping) and drawn in that order with the depth test off, so the last one drawn
    /// over a sample shows. Wrong where triangles interpenetrate or overlap cyclically
    /// (`nyquist_raster::painter`).
    Painter,
}

impl Visibility {
    /// `zbuffer` or `painter`.
    ///
    /// ```
    /// use nyquist_render::Visibility;
    /// assert_eq!(Visibility::parse("painter"), Some(Visibility::Painter));
    /// assert_eq!(Visibility::parse("z-buffer"), Some(Visibility::ZBuffer));
    /// assert_eq!(Visibility::parse("a-buffer"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "zbuffer" | "z-buffer" => Some(Self::ZBuffer),
            "painter" => Some(Self::Painter),
            _ => None,
        }
    }
}

/// How transparent surfaces (materials with an opacity below one, or a diffuse texture with
/// alpha) are composited over the opaque ones. Either way the opaque surfaces are drawn first
/// with the z-buffer, and the transparent fragments that pass its depth test, without writing
/// depth, are blended with "over" in linear light, per sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Transparency {
    /// Per triangle: the transparent triangles sorted back to front by their centroid's depth
    /// (after clipping), as a GPU draws them. Wrong where transparent triangles intersect or
    /// overlap cyclically (`nyquist_raster::blend`).
    #[default]
    Sorted,
    /// Per sample: every sample's transparent fragments sorted by their own depths (an
    /// unbounded A-buffer), the exact composite.
    Exact,
}

impl Transparency {
    /// `sorted` or `exact` (also `a-buffer`).
    ///
    /// ```
    /// use nyquist_render::Transparency;
    /// assert_eq!(Transparency::parse("exact"), Some(Transparency::Exact));
    /// assert_eq!(Transparency::parse("A-Buffer"), Some(Transparency::Exact));
    /// assert_eq!(Transparency::parse("sorted"), Some(Transparency::Sorted));
    /// assert_eq!(Transparency::parse("oit"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "sorted" => Some(Self::Sorted),
            "exact" | "a-buffer" | "abuffer" => Some(Self::Exact),
            _ => None,
        }
    }

    /// The name [`Self::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sorted => "sorted",
            Self::Exact => "exact",
        }
    }
}

/// Which fragment kernel draws the opaque triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum KernelChoice {
    /// The plan's choice: the point-light kernel wherever it serves the scene (`--explain`
    /// says which and why), the general kernel elsewhere.
    #[default]
    Auto,
    /// The general kernel for every scene: the reference the point-light kernel is tested
    /// against, and a way to compare the two.
    General,
}

impl KernelChoice {
    /// `auto` or `general` (any case).
    ///
    /// ```
    /// use nyquist_render::KernelChoice;
    /// assert_eq!(KernelChoice::parse("General"), Some(KernelChoice::General));
    /// assert_eq!(KernelChoice::parse("fast"), None);
    /// assert_eq!(KernelChoice::Auto.name(), "auto");
    /// ```
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "auto" => Some(Self::Auto),
            "general" => Some(Self::General),
            _ => None,
        }
    }

    /// The name [`Self::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::General => "general",
        }
    }
}

/// How a drawn back face (no culling) is lit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Lighting {
    /// A triangle seen from behind by both its winding and its normals is lit with its normals
    /// turned towards the viewer, so a single-sided floor or wall seen from behind is lit as
    /// seen from its front.
    #[default]
    TwoSided,
    /// Every triangle is lit with its normals as they are: a back face whose normals face away
    /// from the lights gets the ambient term alone, as a GL fixed-function or a plain fragment
    /// shader lights it (SCENES.md section 10.2 defines the real scenes so).
    OneSided,
}

impl Lighting {
    /// `two-sided` or `one-sided`.
    ///
    /// ```
    /// use nyquist_render::Lighting;
    /// assert_eq!(Lighting::parse("one-sided"), Some(Lighting::OneSided));
    /// assert_eq!(Lighting::parse("Two-Sided"), Some(Lighting::TwoSided));
    /// assert_eq!(Lighting::parse("both"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "two-sided" | "two_sided" => Some(Self::TwoSided),
            "one-sided" | "one_sided" => Some(Self::OneSided),
            _ => None,
        }
    }

    /// The name [`Self::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Self::TwoSided => "two-sided",
            Self::OneSided => "one-sided",
        }
    }
}

/// The default [`RenderSettings::transparency_budget`]: 1 GiB, 64 Mi transparent fragments.
pub const DEFAULT_TRANSPARENCY_BUDGET: u64 = 1 << 30;

/// What the fragment stage computes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shader {
    /// The diffuse color as is (vertex color, diffuse texture or `kd`), no lighting.
    Unlit,
    /// The world-space normal as a color, `(n + 1) / 2`.
    Normal,
    /// Blinn-Phong with the scene's lights; `kd`/`ks` from the material's textures when it has
    /// them (the course's "phong" and "texture" shaders), its normal map applied.
    #[default]
    BlinnPhong,
    /// Blinn-Phong with the normal perturbed by the material's height map: the course's bump
    /// mapping or the general one ([`crate::surface::SurfaceMethod`]).
    Bump,
    /// Displacement mapping: with [`crate::surface::SurfaceMethod::General`], the mesh is
    /// tessellated and displaced as geometry; with `Course`, bump mapping plus the shaded point
    /// moved along the normal by `kn h` in the fragment stage, as the course does.
    Displacement,
}

impl Shader {
    /// The shader named `unlit`, `normal`, `phong` (or `blinn-phong`), `bump`, `displacement`.
    ///
    /// ```
    /// use nyquist_render::Shader;
    /// assert_eq!(Shader::parse("bump"), Some(Shader::Bump));
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name.to_ascii_lowercase().as_str() {
            "unlit" | "color" => Self::Unlit,
            "normal" => Self::Normal,
            "phong" | "blinn-phong" | "blinnphong" | "texture" => Self::BlinnPhong,
            "bump" => Self::Bump,
            "displacement" => Self::Displacement,
            _ => return None,
        })
    }

    /// Whether the shader uses the lights.
    pub fn is_lit(self) -> bool {
        matches!(self, Self::BlinnPhong | Self::Bump | Self::Displacement)
    }
}

/// Color management.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColorMode {
    /// sRGB textures are decoded to linear, shading is linear, output is sRGB-encoded.
    #[default]
    Managed,
    /// As the course does: texel values used as they are, output written without encoding.
    Course,
}

/// What a frame's pixels are stored as.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OutputFormat {
    /// Linear RGBA f32 ([`crate::Frame::pixels`]), alpha the covered fraction: what
    /// post-processing, TAA and further arithmetic need.
    #[default]
    Linear,
    /// RGBA8 ([`crate::Frame::rgba8`]), encoded as [`RenderSettings::color`] says, written by
    /// each band as it is shaded: a quarter of the bytes, and no pass over the frame after it.
    Rgba8,
}

/// How the samples of a pixel are stored before the box resolve, and so how the resolved
/// pixel is rounded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SampleFormat {
    /// Linear f32, each sample clamped to [0, 1] before the average (a low-dynamic-range
    /// target, so bright edges stay antialiased); the pixel keeps its f32 value.
    #[default]
    Float,
    /// 8-bit unorm per channel, as an RGBA8 (multisample) renderbuffer of OpenGL stores it:
    /// each sample rounded to 8 bits (half to even), the resolve
    /// `round(255 (1/n) sum_s b_s / 255)` summed in sample order in f32 (llvmpipe's
    /// `glBlitFramebuffer`, SCENES.md section 6), and the pixel the resulting 8-bit value. At
    /// one sample, the pixel is its shade rounded to 8 bits.
    Unorm8,
}

impl SampleFormat {
    /// The format named `float` or `unorm8`.
    ///
    /// ```
    /// use nyquist_render::SampleFormat;
    /// assert_eq!(SampleFormat::parse("unorm8"), Some(SampleFormat::Unorm8));
    /// assert_eq!(SampleFormat::parse("rgba8"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "float" => Some(Self::Float),
            "unorm8" => Some(Self::Unorm8),
            _ => None,
        }
    }

    /// One sample's colour as this format stores it.
    ///
    /// ```
    /// use nyquist_render::SampleFormat;
    /// use nyquist_render::glam::Vec3;
    /// assert_eq!(SampleFormat::Float.store(Vec3::new(2.0, -1.0, 0.3)), Vec3::new(1.0, 0.0, 0.3));
    /// // 0.5 * 255 = 127.5 rounds to the even 128.
    /// assert_eq!(SampleFormat::Unorm8.store(Vec3::splat(0.5)).x * 255.0, 128.0);
    /// ```
    #[inline]
    pub fn store(self, c: Vec3) -> Vec3 {
        match self {
            Self::Float => c.clamp(Vec3::ZERO, Vec3::ONE),
            Self::Unorm8 => Vec3::new(unorm8(c.x), unorm8(c.y), unorm8(c.z)),
        }
    }

    /// The resolved pixel from the sum, in sample order, of its `n` stored samples.
    #[inline]
    pub fn resolve(self, sum: Vec3, n: usize) -> Vec3 {
        match self {
            Self::Float => sum / n as f32,
            Self::Unorm8 => self.store(sum * (1.0 / n as f32)),
        }
    }

    /// The resolved pixel whose `n` samples all hold the colour `c` (one triangle covers it).
    #[inline]
    pub fn resolve_uniform(self, c: Vec3, n: usize) -> Vec3 {
        match self {
            Self::Float => self.store(c),
            Self::Unorm8 => {
                let stored = self.store(c);
                let mut sum = Vec3::ZERO;
                for _ in 0..n {
                    sum += stored;
                }
                self.resolve(sum, n)
            }
        }
    }
}

/// `c` rounded to 8 bits (clamped to [0, 1], half to even; NaN to 0), as an f32 `b / 255`.
#[inline]
// Not `clamp`: it propagates NaN, and NaN must become 0 here.
#[allow(clippy::manual_clamp)]
fn unorm8(c: f32) -> f32 {
    // After the clamp, `x + 2^23` holds the rounded integer in its low mantissa bits.
    let b = (c.max(0.0).min(1.0) * 255.0 + 8_388_608.0).to_bits() & 0xff;
    b as f32 * (1.0 / 255.0)
}

/// How a frame is rendered.
///
/// ```
/// use nyquist_render::RenderSettings;
/// let s = RenderSettings::new(64, 48).with_samples(4).unwrap();
/// assert_eq!(s.samples.get(), 4);
/// assert!(RenderSettings::new(64, 48).with_samples(3).is_err());
/// assert!(RenderSettings::new(0, 48).validate().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel: 1, 2, 4, 8 or 16.
    pub samples: SampleCount,
    /// MSAA or SSAA when `samples > 1`.
    pub antialias: Antialias,
    /// Texture filter.
    pub filter: TextureFilter,
    /// Shader.
    pub shader: Shader,
    /// Flat, Gouraud or Phong (lit shaders only; textures and height maps need Phong).
    pub frequency: ShadingFrequency,
    /// Drawn back faces lit two-sided or one-sided.
    pub lighting: Lighting,
    /// Which fragment kernel draws the opaque triangles (the plan's choice by default).
    pub kernel: KernelChoice,
    /// f32 or 24-bit unorm depth.
    pub depth_format: DepthFormat,
    /// Reversed depth (near -> 1, test GREATER), for float depth precision.
    pub reversed_depth: bool,
    /// Which faces to discard.
    pub cull: CullMode,
    /// The z-buffer or the painter's algorithm.
    pub visibility: Visibility,
    /// Sorted or exact compositing of transparent surfaces (frames without any read neither).
    pub transparency: Transparency,
    /// Bytes the transparent pass may store for its fragments (16 bytes each, both modes);
    /// a frame with more fails with [`RenderError::Limit`]. [`DEFAULT_TRANSPARENCY_BUDGET`]
    /// by default; `nyquist render` sets it to its `--max-memory`.
    pub transparency_budget: u64,
    /// Threads (0 = one per core).
    pub threads: usize,
    /// Color management.
    pub color: ColorMode,
    /// Post-process antialiasing after the resolve.
    pub post: PostProcess,
    /// Sub-pixel offset of the whole image, in pixels (x right, y down): the projection is
    /// translated so that geometry moves by this much on screen. TAA sets it per frame
    /// ([`crate::taa`]); `[0, 0]` otherwise.
    pub jitter: [f32; 2],
    /// Bump, normal and displacement mapping: the course's formulas or the general ones, and
    /// the tessellation of displaced meshes.
    pub surface: SurfaceSettings,
    /// Keep the depth of each pixel's first sample in [`crate::Frame::depth`] (a depth image,
    /// TAA's motion vectors). Without it no frame-sized sample buffer exists: each thread
    /// clears, rasterizes, shades and resolves one band of rows at a time in a scratch band
    /// that stays in its cache, and `Frame::depth` is empty.
    pub depth_image: bool,
    /// How samples are stored before the resolve (f32, or 8 bits as an RGBA8 target).
    pub sample_format: SampleFormat,
    /// Linear f32 or 8-bit pixels.
    pub output: OutputFormat,
    /// The face size, in pixels, of the environment probe a reflective object renders when
    /// the scene has no environment ([`crate::environment`]): six renders of
    /// `probe_size x probe_size` per reflective object (1 to 4096).
    pub probe_size: u32,
}

/// The default [`RenderSettings::probe_size`].
pub const DEFAULT_PROBE_SIZE: u32 = 128;

impl RenderSettings {
    /// `width x height`, one sample, trilinear, Blinn-Phong, Phong frequency, two-sided
    /// lighting, f32 depth, no culling, the z-buffer, sorted transparency, one thread per core,
    /// color-managed, no post-process, no jitter, general surface detail, no depth image, f32
    /// samples, linear f32 output, 128-pixel probes.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            samples: SampleCount::X1,
            antialias: Antialias::Msaa,
            filter: TextureFilter::Trilinear,
            shader: Shader::BlinnPhong,
            frequency: ShadingFrequency::Phong,
            lighting: Lighting::TwoSided,
            kernel: KernelChoice::Auto,
            depth_format: DepthFormat::Float32,
            reversed_depth: false,
            cull: CullMode::None,
            visibility: Visibility::ZBuffer,
            transparency: Transparency::Sorted,
            transparency_budget: DEFAULT_TRANSPARENCY_BUDGET,
            threads: 0,
            color: ColorMode::Managed,
            post: PostProcess::None,
            jitter: [0.0, 0.0],
            surface: SurfaceSettings::default(),
            depth_image: false,
            sample_format: SampleFormat::Float,
            output: OutputFormat::Linear,
            probe_size: DEFAULT_PROBE_SIZE,
        }
    }

    /// The same settings with `n` samples per pixel (1, 2, 4, 8 or 16).
    pub fn with_samples(self, n: u32) -> Result<Self, RenderError> {
        let samples = SampleCount::new(n).ok_or(RenderError::Samples(n))?;
        Ok(Self { samples, ..self })
    }

    /// Checks the size and the jitter (finite, at most one pixel).
    pub fn validate(&self) -> Result<(), RenderError> {
        let max = nyquist_raster::MAX_TARGET_SIZE;
        if self.width == 0 || self.height == 0 || self.width > max || self.height > max {
            return Err(RenderError::Size {
                width: self.width,
                height: self.height,
            });
        }
        if !self.jitter.iter().all(|j| j.is_finite() && j.abs() <= 1.0) {
            return Err(RenderError::Jitter(self.jitter));
        }
        if !(1..=4096).contains(&self.probe_size) {
            return Err(RenderError::Settings(format!(
                "probe size {}: expected 1 to 4096 pixels",
                self.probe_size
            )));
        }
        if self.output == OutputFormat::Rgba8 && self.post != PostProcess::None {
            return Err(RenderError::Scene(
                "post-processing reads the linear image: it needs OutputFormat::Linear".into(),
            ));
        }
        Ok(())
    }
}
