//! One 2D array of texels in one [`TexelFormat`]: the storage every texture, mip level, ripmap
//! level and cube face is made of, and the loader from files.
//!
//! In: texel buffers or image files. Out: linear RGBA texels by integer address ([`Image2D::fetch`]),
//! which is always inside the image: addressing outside it is the wrap modes' job ([`crate::wrap`]).

use crate::TextureError;
use crate::format::{
    ColorSpace, TexelFormat, encode_rgba8, f16_bits_to_f32, f32_to_f16_bits, srgb8_table, unorm8,
};
use nyquist_math::glam::Vec4;
#[cfg(feature = "image")]
use std::path::Path;

#[derive(Clone, Debug, PartialEq)]
enum Storage {
    Rgba8(Vec<[u8; 4]>),
    Rgba16F(Vec<[u16; 4]>),
    Rgba32F(Vec<Vec4>),
    R8(Vec<u8>),
    R32F(Vec<f32>),
}

/// A width x height array of texels, row 0 first in memory (the top row of the picture).
#[derive(Clone, Debug, PartialEq)]
pub struct Image2D {
    width: u32,
    height: u32,
    format: TexelFormat,
    storage: Storage,
}

fn check_size(width: u32, height: u32, bytes_per_texel: usize) -> Result<usize, TextureError> {
    if width == 0 || height == 0 {
        return Err(TextureError::ZeroSize { width, height });
    }
    // Texel indices are computed in usize and sizes in i64 by the wrap code: keep both safe.
    let n = (width as usize).checked_mul(height as usize);
    match n.and_then(|n| n.checked_mul(bytes_per_texel).map(|_| n)) {
        Some(n) if width <= 1 << 24 && height <= 1 << 24 => Ok(n),
        _ => Err(TextureError::TooLarge { width, height }),
    }
}

fn check_len(width: u32, height: u32, expected: usize, got: usize) -> Result<(), TextureError> {
    if expected == got {
        Ok(())
    } else {
        Err(TextureError::SizeMismatch {
            width,
            height,
            expected,
            got,
        })
    }
}

impl Image2D {
    /// 8-bit RGBA texels, row-major from the top row, in the given colour space.
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D};
    /// let img = Image2D::from_rgba8(2, 1, vec![[255, 0, 0, 255], [0, 0, 0, 255]], ColorSpace::Linear).unwrap();
    /// assert_eq!(img.fetch(0, 0).x, 1.0);
    /// assert!(Image2D::from_rgba8(2, 2, vec![[0; 4]], ColorSpace::Linear).is_err());
    /// ```
    pub fn from_rgba8(
        width: u32,
        height: u32,
        texels: Vec<[u8; 4]>,
        space: ColorSpace,
    ) -> Result<Self, TextureError> {
        let n = check_size(width, height, 4)?;
        check_len(width, height, n, texels.len())?;
        let format = match space {
            ColorSpace::Srgb => TexelFormat::Rgba8Srgb,
            ColorSpace::Linear => TexelFormat::Rgba8Unorm,
        };
        Ok(Self {
            width,
            height,
            format,
            storage: Storage::Rgba8(texels),
        })
    }

    /// Linear float RGBA texels, stored as 32-bit floats.
    pub fn from_rgba32f(width: u32, height: u32, texels: Vec<Vec4>) -> Result<Self, TextureError> {
        let n = check_size(width, height, 16)?;
        check_len(width, height, n, texels.len())?;
        Ok(Self {
            width,
            height,
            format: TexelFormat::Rgba32F,
            storage: Storage::Rgba32F(texels),
        })
    }

    /// Linear float RGBA texels, stored as half floats (rounded to nearest even).
    pub fn from_rgba16f(width: u32, height: u32, texels: &[Vec4]) -> Result<Self, TextureError> {
        let n = check_size(width, height, 8)?;
        check_len(width, height, n, texels.len())?;
        let halves = texels
            .iter()
            .map(|c| c.to_array().map(f32_to_f16_bits))
            .collect();
        Ok(Self {
            width,
            height,
            format: TexelFormat::Rgba16F,
            storage: Storage::Rgba16F(halves),
        })
    }

    /// One 8-bit linear channel (a height map).
    pub fn from_r8(width: u32, height: u32, texels: Vec<u8>) -> Result<Self, TextureError> {
        let n = check_size(width, height, 1)?;
        check_len(width, height, n, texels.len())?;
        Ok(Self {
            width,
            height,
            format: TexelFormat::R8,
            storage: Storage::R8(texels),
        })
    }

    /// One 32-bit float channel (a height map).
    pub fn from_r32f(width: u32, height: u32, texels: Vec<f32>) -> Result<Self, TextureError> {
        let n = check_size(width, height, 4)?;
        check_len(width, height, n, texels.len())?;
        Ok(Self {
            width,
            height,
            format: TexelFormat::R32F,
            storage: Storage::R32F(texels),
        })
    }

    /// Linear texel values from a function of the texel address (x right, y down), stored in
    /// `format` (encoded and rounded as that format requires).
    ///
    /// ```
    /// use nyquist_math::glam::Vec4;
    /// use nyquist_texture::{Image2D, TexelFormat};
    /// let img = Image2D::from_fn(3, 2, TexelFormat::R32F, |x, y| Vec4::splat((x + 10 * y) as f32)).unwrap();
    /// assert_eq!(img.fetch(2, 1), Vec4::new(12.0, 12.0, 12.0, 1.0));
    /// ```
    pub fn from_fn(
        width: u32,
        height: u32,
        format: TexelFormat,
        mut f: impl FnMut(u32, u32) -> Vec4,
    ) -> Result<Self, TextureError> {
        check_size(width, height, format.bytes_per_texel())?;
        let mut texels = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                texels.push(f(x, y));
            }
        }
        Self::from_linear(width, height, format, &texels)
    }

    /// Linear texel values, row-major, encoded into `format`.
    pub fn from_linear(
        width: u32,
        height: u32,
        format: TexelFormat,
        texels: &[Vec4],
    ) -> Result<Self, TextureError> {
        let n = check_size(width, height, format.bytes_per_texel())?;
        check_len(width, height, n, texels.len())?;
        let storage = match format {
            TexelFormat::Rgba8Srgb => Storage::Rgba8(
                texels
                    .iter()
                    .map(|&c| encode_rgba8(c, ColorSpace::Srgb))
                    .collect(),
            ),
            TexelFormat::Rgba8Unorm => Storage::Rgba8(
                texels
                    .iter()
                    .map(|&c| encode_rgba8(c, ColorSpace::Linear))
                    .collect(),
            ),
            TexelFormat::Rgba16F => Storage::Rgba16F(
                texels
                    .iter()
                    .map(|c| c.to_array().map(f32_to_f16_bits))
                    .collect(),
            ),
            TexelFormat::Rgba32F => Storage::Rgba32F(texels.to_vec()),
            TexelFormat::R8 => Storage::R8(texels.iter().map(|c| unorm8(c.x)).collect()),
            TexelFormat::R32F => Storage::R32F(texels.iter().map(|c| c.x).collect()),
        };
        Ok(Self {
            width,
            height,
            format,
            storage,
        })
    }

    /// Decodes any file the `image` crate reads (with the default feature `image`) (PNG, JPEG, TIFF, BMP, TGA, HDR, EXR, GIF, PNM).
    ///
    /// 8-bit colour files become [`TexelFormat::Rgba8Srgb`] or [`TexelFormat::Rgba8Unorm`] as
    /// `space` says; 16-bit and float files become [`TexelFormat::Rgba32F`] (16-bit integer data
    /// decoded through `space` too; float data is taken as linear). Grey files become RGBA with
    /// r = g = b.
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D, TextureError};
    /// let err = Image2D::load("no/such/file.png", ColorSpace::Srgb).unwrap_err();
    /// assert!(matches!(err, TextureError::Io { .. }));
    /// assert!(err.to_string().contains("no/such/file.png"));
    /// ```
    #[cfg(feature = "image")]
    pub fn load(path: impl AsRef<Path>, space: ColorSpace) -> Result<Self, TextureError> {
        Self::load_within(path, space, u64::MAX)
    }

    /// [`Image2D::load`], refusing before it decodes a file whose declared size would need
    /// more than `max_bytes` ([`load_cost`]): the decoded pixels, the texels made of them and
    /// the mip pyramid with the buffers that building it uses. The decoder is also held to
    /// `max_bytes` (the `image` crate's [`image::Limits`]).
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D, TextureError};
    /// let path = std::env::temp_dir().join(format!("nyquist-doc-within-{}.png", std::process::id()));
    /// image::GrayImage::new(64, 64).save(&path).unwrap();
    /// assert!(Image2D::load_within(&path, ColorSpace::Srgb, 1 << 20).is_ok());
    /// let err = Image2D::load_within(&path, ColorSpace::Srgb, 1 << 10).unwrap_err();
    /// assert!(matches!(err, TextureError::OverBudget { width: 64, height: 64, .. }), "{err}");
    /// std::fs::remove_file(&path).unwrap();
    /// ```
    #[cfg(feature = "image")]
    pub fn load_within(
        path: impl AsRef<Path>,
        space: ColorSpace,
        max_bytes: u64,
    ) -> Result<Self, TextureError> {
        let path = path.as_ref();
        let decoded = decode(path, max_bytes)?;
        let (w, h) = (decoded.width(), decoded.height());
        use image::DynamicImage as D;
        match decoded {
            D::ImageRgb32F(_) | D::ImageRgba32F(_) => {
                let rgba = decoded.into_rgba32f();
                let texels = rgba.pixels().map(|p| Vec4::from_array(p.0)).collect();
                Self::from_rgba32f(w, h, texels)
            }
            D::ImageLuma16(_) | D::ImageLumaA16(_) | D::ImageRgb16(_) | D::ImageRgba16(_) => {
                let rgba = decoded.into_rgba16();
                let decode_channel = |c: u16| {
                    let c = f32::from(c) / 65535.0;
                    match space {
                        ColorSpace::Srgb => crate::format::srgb_to_linear(c),
                        ColorSpace::Linear => c,
                    }
                };
                let texels = rgba
                    .pixels()
                    .map(|p| {
                        let [r, g, b, a] = p.0;
                        Vec4::new(
                            decode_channel(r),
                            decode_channel(g),
                            decode_channel(b),
                            f32::from(a) / 65535.0,
                        )
                    })
                    .collect();
                Self::from_rgba32f(w, h, texels)
            }
            _ => {
                let rgba = decoded.into_rgba8();
                Self::from_rgba8(w, h, rgba.pixels().map(|p| p.0).collect(), space)
            }
        }
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// How the texels are stored.
    pub fn format(&self) -> TexelFormat {
        self.format
    }

    /// Bytes of texel storage.
    pub fn byte_size(&self) -> usize {
        self.texel_count() * self.format.bytes_per_texel()
    }

    /// width * height.
    pub fn texel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The linear RGBA value of texel (x, y), x right and y down from the top-left texel.
    /// Addresses outside the image are clamped to its edge (callers wrap first; this never
    /// reads outside the buffer).
    #[inline]
    pub fn fetch(&self, x: u32, y: u32) -> Vec4 {
        let x = x.min(self.width - 1) as usize;
        let y = y.min(self.height - 1) as usize;
        let i = y * self.width as usize + x;
        match &self.storage {
            Storage::Rgba8(t) => {
                let [r, g, b, a] = t[i];
                if self.format == TexelFormat::Rgba8Srgb {
                    let lut = srgb8_table();
                    Vec4::new(
                        lut[r as usize],
                        lut[g as usize],
                        lut[b as usize],
                        f32::from(a) / 255.0,
                    )
                } else {
                    Vec4::new(f32::from(r), f32::from(g), f32::from(b), f32::from(a)) / 255.0
                }
            }
            Storage::Rgba16F(t) => Vec4::from_array(t[i].map(f16_bits_to_f32)),
            Storage::Rgba32F(t) => t[i],
            Storage::R8(t) => {
                let r = f32::from(t[i]) / 255.0;
                Vec4::new(r, r, r, 1.0)
            }
            Storage::R32F(t) => Vec4::new(t[i], t[i], t[i], 1.0),
        }
    }

    /// Whether every texel's alpha is one (single-channel formats always are). Reads every
    /// texel; [`crate::Texture2D::is_opaque`] keeps the answer.
    ///
    /// ```
    /// use nyquist_texture::{ColorSpace, Image2D};
    /// let a = Image2D::from_rgba8(2, 1, vec![[9, 9, 9, 255], [0, 0, 0, 254]], ColorSpace::Linear).unwrap();
    /// assert!(!a.is_opaque());
    /// assert!(Image2D::from_r8(1, 1, vec![0]).unwrap().is_opaque());
    /// ```
    pub fn is_opaque(&self) -> bool {
        match &self.storage {
            Storage::Rgba8(t) => t.iter().all(|p| p[3] == 255),
            Storage::Rgba16F(t) => t.iter().all(|p| f16_bits_to_f32(p[3]) >= 1.0),
            Storage::Rgba32F(t) => t.iter().all(|p| p.w >= 1.0),
            Storage::R8(_) | Storage::R32F(_) => true,
        }
    }

    /// The stored 8-bit texels, if the format is 8-bit RGBA.
    pub fn rgba8(&self) -> Option<&[[u8; 4]]> {
        match &self.storage {
            Storage::Rgba8(t) => Some(t),
            _ => None,
        }
    }

    /// The stored binary16 texels (IEEE half-precision bits), if the format is
    /// [`TexelFormat::Rgba16F`].
    pub fn rgba16f(&self) -> Option<&[[u16; 4]]> {
        match &self.storage {
            Storage::Rgba16F(t) => Some(t),
            _ => None,
        }
    }

    /// The stored 8-bit single channel, if the format is [`TexelFormat::R8`].
    pub fn r8(&self) -> Option<&[u8]> {
        match &self.storage {
            Storage::R8(t) => Some(t),
            _ => None,
        }
    }

    /// Every texel, linear, row-major.
    pub fn to_linear(&self) -> Vec<Vec4> {
        let mut out = Vec::with_capacity(self.texel_count());
        for y in 0..self.height {
            for x in 0..self.width {
                out.push(self.fetch(x, y));
            }
        }
        out
    }

    /// The mean of all texels (in f64, then rounded).
    pub fn mean(&self) -> Vec4 {
        let mut sum = [0.0f64; 4];
        for y in 0..self.height {
            for x in 0..self.width {
                let c = self.fetch(x, y);
                for (s, v) in sum.iter_mut().zip(c.to_array()) {
                    *s += f64::from(v);
                }
            }
        }
        let n = self.texel_count() as f64;
        Vec4::from_array(sum.map(|s| (s / n) as f32))
    }

    /// Saves the image as an 8-bit RGBA PNG (or any format the extension names), encoding
    /// linear values to sRGB for sRGB textures and writing the others' values as they are
    /// (with the default feature `image`).
    #[cfg(feature = "image")]
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), TextureError> {
        let path = path.as_ref();
        let space = if self.format == TexelFormat::Rgba8Srgb {
            ColorSpace::Srgb
        } else {
            ColorSpace::Linear
        };
        let bytes: Vec<u8> = self
            .to_linear()
            .into_iter()
            .flat_map(|c| encode_rgba8(c, space))
            .collect();
        let buffer = image::RgbaImage::from_raw(self.width, self.height, bytes)
            .expect("the buffer holds width * height * 4 bytes by construction");
        buffer.save(path).map_err(|source| TextureError::Decode {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// The bytes loading and filtering a `width x height` file of `decoded_bytes_per_pixel` takes
/// at its peak: while loading, the decoded pixels, their RGBA conversion and the texels (`2 x`
/// the texel size); while building the pyramid, the texels, the levels (a third more) and the
/// two f32 buffers of the downsampling (24 bytes a texel). Texels are 16 bytes when the file
/// holds more than 8 bits a channel, else 4.
///
/// ```
/// use nyquist_texture::image2d::load_cost;
/// // 8-bit grey: 1 + 2 * 4 while loading; 4 + 4 / 3 + 24 while building the pyramid.
/// assert_eq!(load_cost(3, 3, 1), 9 * (4 + 4 / 3 + 24));
/// ```
pub fn load_cost(width: u32, height: u32, decoded_bytes_per_pixel: u64) -> u64 {
    let n = u64::from(width) * u64::from(height);
    let texel = if decoded_bytes_per_pixel > 4 { 16 } else { 4 };
    let loading = n.saturating_mul(decoded_bytes_per_pixel + 2 * texel);
    let pyramid = n.saturating_mul(texel + texel / 3 + 24);
    loading.max(pyramid)
}

/// Reads and decodes a file, telling a missing file from a corrupt one. The format comes from
/// the content when it has a signature, else from the extension (TGA has no signature). A file
/// whose [`load_cost`] is over `max_bytes` is refused from its header, before decoding.
#[cfg(feature = "image")]
fn decode(path: &Path, max_bytes: u64) -> Result<image::DynamicImage, TextureError> {
    use image::ImageDecoder;
    let io = |source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    };
    let decode_err = |source| TextureError::Decode {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = image::ImageReader::open(path)
        .map_err(io)?
        .with_guessed_format()
        .map_err(io)?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(max_bytes);
    reader.limits(limits.clone());
    let mut decoder = reader.into_decoder().map_err(decode_err)?;
    let (width, height) = decoder.dimensions();
    let needed = load_cost(width, height, decoder.color_type().bytes_per_pixel().into());
    if needed > max_bytes {
        return Err(TextureError::OverBudget {
            path: path.to_path_buf(),
            width,
            height,
            needed,
            budget: max_bytes,
        });
    }
    decoder.set_limits(limits).map_err(decode_err)?;
    image::DynamicImage::from_decoder(decoder).map_err(decode_err)
}
