//! The one error type of the crate: every fallible constructor and loader returns it.

#[cfg(feature = "image")]
use std::path::PathBuf;

/// Why a texture could not be created or loaded.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// A width or height of zero: a texture has at least one texel.
    #[error("texture size {width}x{height} has a zero dimension")]
    ZeroSize {
        /// Requested width in texels.
        width: u32,
        /// Requested height in texels.
        height: u32,
    },
    /// The size overflows the address space (width * height * texel size does not fit).
    #[error("texture size {width}x{height} is too large")]
    TooLarge {
        /// Requested width in texels.
        width: u32,
        /// Requested height in texels.
        height: u32,
    },
    /// The texel buffer does not hold exactly width * height texels.
    #[error("texel buffer holds {got} texels, a {width}x{height} texture needs {expected}")]
    SizeMismatch {
        /// Requested width in texels.
        width: u32,
        /// Requested height in texels.
        height: u32,
        /// width * height.
        expected: usize,
        /// What the buffer holds.
        got: usize,
    },
    /// The file could not be read (missing, unreadable, or a directory).
    #[cfg(feature = "image")]
    #[error("cannot read texture file {}: {source}", path.display())]
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but `image` could not decode it (corrupt, truncated or unsupported).
    #[cfg(feature = "image")]
    #[error("cannot decode texture file {}: {source}", path.display())]
    Decode {
        /// The file that was asked for.
        path: PathBuf,
        /// What the decoder said.
        #[source]
        source: image::ImageError,
    },
    /// A file whose declared size needs more memory than the loader may use
    /// ([`crate::Image2D::load_within`]).
    #[cfg(feature = "image")]
    #[error(
        "texture file {} is {width}x{height}: loading and filtering it needs {}, over the memory budget of {} by {}",
        path.display(),
        crate::error::mib(*needed),
        crate::error::mib(*budget),
        crate::error::mib(needed.saturating_sub(*budget))
    )]
    OverBudget {
        /// The file.
        path: PathBuf,
        /// Its declared width.
        width: u32,
        /// Its declared height.
        height: u32,
        /// The bytes it would need ([`crate::image2d::load_cost`]).
        needed: u64,
        /// The bytes allowed.
        budget: u64,
    },
    /// A mip filter that only works on some textures was asked for another one.
    #[error("mip filter {filter:?} needs {needs}, but the texture is {width}x{height} {format:?}")]
    UnsupportedMipFilter {
        /// The filter that was asked for.
        filter: crate::MipFilter,
        /// What that filter needs.
        needs: &'static str,
        /// The texture's width.
        width: u32,
        /// The texture's height.
        height: u32,
        /// The texture's texel format.
        format: crate::TexelFormat,
    },
    /// Six cube faces must be square and of one size.
    #[error(
        "cube map faces must be square and equal: face {face} is {width}x{height}, face 0 is {size}x{size}"
    )]
    CubeFaceSize {
        /// Index of the offending face (0..6 in +X, -X, +Y, -Y, +Z, -Z order).
        face: usize,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The size of face 0.
        size: u32,
    },
}

/// `bytes` in MiB with one decimal, for messages.
#[cfg(feature = "image")]
pub(crate) fn mib(bytes: u64) -> String {
    format!("{:.1} MiB", bytes as f64 / 1048576.0)
}
