//! # nyquist-texture
//!
//! Texture storage and sampling: wrap modes, nearest, bilinear and bicubic magnification, mipmaps
//! with LOD from derivatives, trilinear, ripmaps, summed-area tables, anisotropic and EWA filtering,
//! and cube and latitude-longitude environment maps.
//!
//! Depends on `nyquist-math` (not on the rasterizer), and on `image` for decoding files.
#![forbid(unsafe_code)]
