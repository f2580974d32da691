//! # nyquist-raster
//!
//! The heart of nyquist: which samples a triangle covers (fixed-point edge functions with the
//! top-left rule), which one is nearest (the z-buffer), and how samples become pixels (SSAA, MSAA,
//! resolve). Tiles are rasterized in parallel on disjoint `&mut` slices.
//!
//! Depends on `nyquist-math` and `nyquist-geometry`, and on rayon for threads.
