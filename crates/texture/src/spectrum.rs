//! Magnitude spectra: what an image is made of, frequency by frequency, to see aliasing (copies
//! of the spectrum overlapping) and prefiltering (the spectrum cut before it can overlap).
//!
//! In: an [`Image2D`] (its linear luminance) or a plane. Out: a [`Spectrum`], the DFT's
//! magnitude `|F(u, v)| / (w h)` (so the DC term is the mean), centred: zero frequency at
//! (`w / 2`, `h / 2`), frequency `(x - w / 2) / w` cycles per sample across. As an image
//! ([`Spectrum::to_image`]) it is on a log scale.
//!
//! The DFT treats the image as periodic: a picture whose left and right edges differ shows a
//! bright cross through the centre (the seams' spectrum). That is the DFT's nature, not aliasing.
//!
//! ```
//! use nyquist_math::glam::Vec4;
//! use nyquist_texture::spectrum::Spectrum;
//! use nyquist_texture::{Image2D, TexelFormat};
//! // A cosine of 4 cycles across 32 pixels: two peaks at +-4 / 32 cycles per sample.
//! let img = Image2D::from_fn(32, 32, TexelFormat::Rgba32F, |x, _| {
//!     Vec4::splat(0.5 + 0.5 * (std::f32::consts::TAU * 4.0 * x as f32 / 32.0).cos())
//! })
//! .unwrap();
//! let s = Spectrum::of_image(&img);
//! assert!((s.at(0, 0) - 0.5).abs() < 1e-5);
//! assert!((s.at(4, 0) - 0.25).abs() < 1e-5 && (s.at(-4, 0) - 0.25).abs() < 1e-5);
//! assert!(s.at(3, 0) < 1e-5);
//! ```

use crate::convolve::{ConvolveError, check_plane};
use crate::fft::Fft2D;
use crate::{Image2D, TexelFormat};
use nyquist_math::glam::Vec4;
use rustfft::num_complex::Complex32;

/// Rec. 709 / sRGB luminance weights of linear RGB.
const LUMINANCE: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// The centred magnitude spectrum of a `width` x `height` image.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    width: usize,
    height: usize,
    /// `|F| / (w h)`, row-major, zero frequency at (`width / 2`, `height / 2`).
    magnitude: Vec<f32>,
}

impl Spectrum {
    /// The spectrum of an image's linear luminance (Rec. 709 weights).
    pub fn of_image(image: &Image2D) -> Self {
        let plane: Vec<f32> = image
            .to_linear()
            .iter()
            .map(|t| t.x * LUMINANCE[0] + t.y * LUMINANCE[1] + t.z * LUMINANCE[2])
            .collect();
        Self::of_plane(&plane, image.width() as usize, image.height() as usize)
            .expect("an image's luminance plane has its size")
    }

    /// The spectrum of a row-major plane (any size: no padding, so the frequencies are exactly
    /// the image's own `k / w` cycles per sample).
    pub fn of_plane(plane: &[f32], width: usize, height: usize) -> Result<Self, ConvolveError> {
        check_plane(plane, width, height)?;
        let mut grid: Vec<Complex32> = plane.iter().map(|&v| Complex32::new(v, 0.0)).collect();
        Fft2D::new(width, height).transform(&mut grid, false);
        let scale = 1.0 / (width * height) as f32;
        // Centre: output (x, y) holds frequency (x - w/2, y - h/2), i.e. DFT bin
        // ((x + w - w/2) mod w, (y + h - h/2) mod h).
        let mut magnitude = vec![0.0; width * height];
        for y in 0..height {
            let sy = (y + height - height / 2) % height;
            for x in 0..width {
                let sx = (x + width - width / 2) % width;
                magnitude[y * width + x] = grid[sy * width + sx].norm() * scale;
            }
        }
        Ok(Self {
            width,
            height,
            magnitude,
        })
    }

    /// Width in frequency bins (the image's width).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in frequency bins (the image's height).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The centred magnitudes, row-major.
    pub fn magnitude(&self) -> &[f32] {
        &self.magnitude
    }

    /// The magnitude at signed frequency bin (`fx`, `fy`) (`fx / width` cycles per sample);
    /// bins wrap, as the DFT's frequencies do.
    pub fn at(&self, fx: i64, fy: i64) -> f32 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = (fx + w / 2).rem_euclid(w) as usize;
        let y = (fy + h / 2).rem_euclid(h) as usize;
        self.magnitude[y * self.width + x]
    }

    /// The energy `sum |F|^2 / (w h)^2` over the frequencies whose radius
    /// `sqrt((fx / w)^2 + (fy / h)^2)` exceeds `cutoff` cycles per sample (at most about 0.707,
    /// the corners; 0.5 is the Nyquist limit along an axis).
    pub fn energy_above(&self, cutoff: f32) -> f64 {
        let mut sum = 0.0f64;
        for y in 0..self.height {
            let fy = (y as f32 - (self.height / 2) as f32) / self.height as f32;
            for x in 0..self.width {
                let fx = (x as f32 - (self.width / 2) as f32) / self.width as f32;
                if fx.hypot(fy) > cutoff {
                    sum += f64::from(self.magnitude[y * self.width + x]).powi(2);
                }
            }
        }
        sum
    }

    /// A grey [`TexelFormat::Rgba32F`] picture of the spectrum on a log scale spanning `decades`
    /// powers of ten: the largest magnitude is white, `max / 10^decades` and below black.
    /// `decades` is clamped to at least 0.5.
    pub fn to_image(&self, decades: f32) -> Image2D {
        let decades = if decades.is_finite() {
            decades.max(0.5)
        } else {
            4.0
        };
        let max = self.magnitude.iter().fold(0.0f32, |m, &v| m.max(v));
        let texels: Vec<Vec4> = self
            .magnitude
            .iter()
            .map(|&m| {
                let v = if max > 0.0 && m > 0.0 {
                    (1.0 + (m / max).log10() / decades).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                Vec4::new(v, v, v, 1.0)
            })
            .collect();
        Image2D::from_linear(
            self.width as u32,
            self.height as u32,
            TexelFormat::Rgba32F,
            &texels,
        )
        .expect("the spectrum has its image's valid size")
    }
}
