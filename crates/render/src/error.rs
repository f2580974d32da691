//! The one error type of the renderer and its loaders.

use std::path::PathBuf;

/// Why a scene could not be loaded or rendered. Every message names the file (and line where
/// known).
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// An image size of zero or beyond the rasterizer's limit.
    #[error("image size {width}x{height} is invalid (each side must be 1 to 16384 pixels)")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A sample count other than 1, 2, 4, 8, 16.
    #[error("{0} samples per pixel is not supported (use 1, 2, 4, 8 or 16)")]
    Samples(u32),
    /// A sub-pixel jitter that is not finite or is larger than a pixel.
    #[error("jitter {0:?} must be finite and within one pixel")]
    Jitter([f32; 2]),
    /// A post-process or TAA step was given buffers of the wrong size.
    #[error("{0}")]
    Post(#[from] crate::post::PostError),
    /// A setting is out of its range or does not apply to the others.
    #[error("{0}")]
    Settings(String),
    /// The camera does not define a view or projection.
    #[error("camera: {0}")]
    Camera(String),
    /// The scene is inconsistent.
    #[error("scene: {0}")]
    Scene(String),
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// A file was read but its content is wrong.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The 1-based line, where known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// A texture could not be loaded.
    #[error("texture {} (named in {}): {source}", path.display(), referenced_by.display())]
    Texture {
        /// The texture file.
        path: PathBuf,
        /// The file that names it (MTL or scene file).
        referenced_by: PathBuf,
        /// The texture crate's error.
        #[source]
        source: Box<nyquist_texture::TextureError>,
    },
    /// The rasterizer's threads could not start.
    #[error("{0}")]
    Threads(#[from] nyquist_raster::ThreadPoolError),
    /// A light or material parameter is invalid.
    #[error("{0}")]
    Parameter(#[from] nyquist_shade::ParameterError),
    /// Something is larger than nyquist allows (memory budget, threads, counts).
    #[error("{0}")]
    Limit(String),
    /// The output image could not be written.
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}
