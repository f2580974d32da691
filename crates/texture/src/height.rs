//! Height maps for bump and displacement mapping: h(u, v) from an R8 / R32F image, or from an
//! RGB image through the course's "length of the texel colour".
//!
//! In: an image or a file. Out: heights as f32, with the course's differences (h at u + 1/w and
//! v + 1/h) one call each.

use crate::filter::{Addressing, bilinear};
use crate::surface::SlopeMap;
use crate::{Image2D, TexelFormat, WrapMode};
use nyquist_math::glam::{Vec2, Vec4};
use std::sync::OnceLock;

/// How a colour texel becomes a height.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum HeightSource {
    /// The red (or only) channel, in [0, 1].
    #[default]
    Red,
    /// Rec. 709 luminance of linear RGB, in [0, 1].
    Luminance,
    /// |(r, g, b)| of the stored 8-bit values in 0..=255 units, up to 441.7: what GAMES101's
    /// bump and displacement shaders use (`getColor(u, v).norm()`, no colour management).
    CourseRgbLength,
}

/// A single-channel f32 height field, v up (row = (1 - v) * height), clamped at the edges.
#[derive(Clone, Debug)]
pub struct HeightMap {
    image: Image2D,
    slopes: OnceLock<SlopeMap>,
}

impl HeightMap {
    /// Heights from an image (any format) through `source`. Colour images are read with their
    /// stored values: use a [`ColorSpace::Linear`](crate::ColorSpace::Linear) image for the course's heights.
    ///
    /// ```
    /// use nyquist_texture::height::{HeightMap, HeightSource};
    /// use nyquist_texture::{ColorSpace, Image2D};
    /// let img = Image2D::from_rgba8(1, 1, vec![[3, 4, 0, 255]], ColorSpace::Linear).unwrap();
    /// let h = HeightMap::from_image(&img, HeightSource::CourseRgbLength);
    /// assert!((h.h(0.5, 0.5) - 5.0).abs() < 1e-4);
    /// ```
    pub fn from_image(image: &Image2D, source: HeightSource) -> Self {
        let (w, h) = (image.width(), image.height());
        let heights = image
            .to_linear()
            .into_iter()
            .map(|c: Vec4| match source {
                HeightSource::Red => c.x,
                HeightSource::Luminance => 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z,
                HeightSource::CourseRgbLength => (c.truncate() * 255.0).length(),
            })
            .collect();
        let image = Image2D::from_r32f(w, h, heights).expect("same size as a valid image");
        Self {
            image,
            slopes: OnceLock::new(),
        }
    }

    /// Loads a file (read without colour management) and converts it through `source`. With the default feature `image`.
    #[cfg(feature = "image")]
    pub fn load(
        path: impl AsRef<std::path::Path>,
        source: HeightSource,
    ) -> Result<Self, crate::TextureError> {
        Image2D::load(path, crate::ColorSpace::Linear).map(|img| Self::from_image(&img, source))
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.image.width()
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.image.height()
    }

    /// The R32F image of heights.
    pub fn image(&self) -> &Image2D {
        &self.image
    }

    /// h(u, v), bilinear between texel centres, clamped to the edge.
    pub fn h(&self, u: f32, v: f32) -> f32 {
        bilinear(
            &self.image,
            Vec2::new(u, 1.0 - v),
            &Addressing::uniform(WrapMode::ClampToEdge),
        )
        .x
    }

    /// h(u, v) of the texel containing (u, v), clamped: the course's nearest lookup (done right:
    /// clamped, no half-texel shift).
    pub fn h_nearest(&self, u: f32, v: f32) -> f32 {
        crate::filter::nearest(
            &self.image,
            Vec2::new(u, 1.0 - v),
            &Addressing::uniform(WrapMode::ClampToEdge),
        )
        .x
    }

    /// The course's finite differences (h(u + 1/w, v) - h(u, v), h(u, v + 1/h) - h(u, v)),
    /// bilinear.
    pub fn differences(&self, u: f32, v: f32) -> (f32, f32) {
        let h0 = self.h(u, v);
        (
            self.h(u + 1.0 / self.width() as f32, v) - h0,
            self.h(u, v + 1.0 / self.height() as f32) - h0,
        )
    }

    /// The heights and their slopes as a filterable texture, differences taken with repeat
    /// wrapping (height maps tile like the renderer's other textures); built on first use and
    /// kept (see [`SlopeMap`]).
    pub fn slopes(&self) -> &SlopeMap {
        self.slopes
            .get_or_init(|| SlopeMap::new(self, WrapMode::Repeat))
    }

    /// Whether [`Self::slopes`] has been built.
    pub fn slopes_built(&self) -> bool {
        self.slopes.get().is_some()
    }

    /// The format of the stored heights (always [`TexelFormat::R32F`]).
    pub fn format(&self) -> TexelFormat {
        self.image.format()
    }
}
