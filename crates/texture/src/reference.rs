//! Ground truth and the two test scenes of the speed-against-error table.
//!
//! In: a [`Scene`] (a texture and an exact pixel-to-uv mapping). Out: per-pixel linear RGBA
//! from the reference ([`Scene::reference`]) or from any [`Sampler`] ([`Scene::render`]), and
//! their difference ([`ErrorStats`]).
//!
//! ## The reference
//!
//! Each pixel's value is the average of the magnified texture over the pixel's true footprint:
//! the pixel square [i, i+1) x [j, j+1) is covered by an n x n grid of points, each mapped
//! exactly (in f64) to (u, v) and read through bilinear reconstruction. n grows with the
//! footprint (at least 4 points per texel the footprint spans along each axis, between 4 and
//! 96), so even the most minified pixels average thousands of texels. The reconstruction here is
//! its own code (f64 weights, repeat wrap), not the filters under test.
//!
//! ## The scenes
//!
//! - [`Scene::plane_checkerboard`]: a camera 1 unit above an infinite ground plane, looking
//!   slightly down, the horizon just above the top row; a 256 x 256 checker of 16-texel squares
//!   repeated every 4 world units. Minification goes from about 0.5 to several hundred texels per
//!   pixel, with footprints up to about 40:1 anisotropic.
//! - [`Scene::zone_plate`]: a 512 x 512 zone plate 0.5 + 0.5 cos(pi r^2 / 512) (its frequency
//!   reaches the texture's Nyquist limit at the edge), seen through a rotated (30 degrees),
//!   anisotropic (4 and 1.5 texels per pixel) affine map: diagonal footprints.
//!
//! Derivatives for the filters are analytic: the exact Jacobian of the mapping at the pixel
//! centre (central differences of the f64 mapping with a step of 1e-3 pixel). GPUs use 2x2-quad
//! differences instead; the table's "trilinear, quad derivatives" row measures the difference.

use crate::{Derivatives, Image2D, Sampler, TexelFormat, Texture2D, VAxis};
use nyquist_math::glam::{DVec2, DVec3, Vec2, Vec4};

/// How pixels map to texture coordinates.
#[derive(Clone, Copy, Debug)]
enum Mapping {
    /// Perspective view of the plane y = 0: camera at (0, height, 0), pitched down by `pitch`,
    /// focal length `focal` pixels; world (x, z) times `scale` is (u, v).
    Plane {
        height: f64,
        pitch: f64,
        focal: f64,
        scale: f64,
    },
    /// uv = origin + x * dx + y * dy.
    Affine { origin: DVec2, dx: DVec2, dy: DVec2 },
}

/// A procedural scene: a texture, a frame size and an exact pixel-to-uv map (v down).
#[derive(Clone, Debug)]
pub struct Scene {
    /// Name for tables.
    pub name: &'static str,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// The texture (sampled with v down: uv is (s, t)).
    pub texture: Texture2D,
    mapping: Mapping,
}

/// The 512 x 512 zone plate `0.5 + 0.5 cos(pi r^2 / 512)` (r in texels from the centre, in
/// f32 texels): its frequency grows linearly with r and reaches the Nyquist limit, half a cycle
/// per texel, at the middle of each edge.
///
/// ```
/// let t = nyquist_texture::reference::zone_plate_texture();
/// assert_eq!((t.width(), t.height()), (512, 512));
/// assert!((t.image().fetch(256, 256).x - 1.0).abs() < 1e-4);
/// ```
pub fn zone_plate_texture() -> Texture2D {
    let n = 512u32;
    let half = f64::from(n) / 2.0;
    let plate = Image2D::from_fn(n, n, TexelFormat::Rgba32F, |x, y| {
        let (dx, dy) = (f64::from(x) + 0.5 - half, f64::from(y) + 0.5 - half);
        let v =
            (0.5 + 0.5 * (std::f64::consts::PI * (dx * dx + dy * dy) / f64::from(n)).cos()) as f32;
        Vec4::new(v, v, v, 1.0)
    });
    Texture2D::new(plate.expect("512x512"))
}

/// The checker of the benchmark scenes (SCENES.md section 5): 1024 x 1024 linear RGBA8,
/// 64-texel squares, texel (x, y) = 0xEEEEEE where x / 64 + y / 64 is even and 0x3050A0
/// elsewhere, alpha 255. `nyquist bench --textured` filters it through a
/// [`MipFilter::Box8Rounded`](crate::MipFilter::Box8Rounded) pyramid, llvmpipe's.
///
/// ```
/// let img = nyquist_texture::reference::checker_1024();
/// assert_eq!((img.width(), img.height()), (1024, 1024));
/// assert_eq!(img.fetch(63, 0), img.fetch(0, 63));
/// assert_ne!(img.fetch(64, 0), img.fetch(0, 0));
/// ```
pub fn checker_1024() -> Image2D {
    let texels = (0..1024 * 1024)
        .map(|i| {
            let (x, y) = (i % 1024, i / 1024);
            if (x / 64 + y / 64) % 2 == 0 {
                [0xee, 0xee, 0xee, 0xff]
            } else {
                [0x30, 0x50, 0xa0, 0xff]
            }
        })
        .collect();
    Image2D::from_rgba8(1024, 1024, texels, crate::ColorSpace::Linear).expect("1024x1024 texels")
}

/// Error of an image against a reference, over RGB in linear units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorStats {
    /// Root mean square error.
    pub rmse: f64,
    /// Peak signal-to-noise ratio, 20 log10(1 / RMSE) dB (peak 1).
    pub psnr: f64,
    /// Largest absolute error of any channel.
    pub max: f64,
}

/// RMSE, PSNR and maximum error of `image` against `reference` (RGB channels).
pub fn error_stats(image: &[Vec4], reference: &[Vec4]) -> ErrorStats {
    let (mut sum, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
    for (a, b) in image.iter().zip(reference) {
        for c in 0..3 {
            let e = f64::from(a[c]) - f64::from(b[c]);
            sum += e * e;
            max = max.max(e.abs());
            n += 1;
        }
    }
    let rmse = (sum / n.max(1) as f64).sqrt();
    ErrorStats {
        rmse,
        psnr: 20.0 * (1.0 / rmse).log10(),
        max,
    }
}

impl Scene {
    /// The plane to the horizon with a checkerboard, `width` x `height` pixels.
    pub fn plane_checkerboard(width: u32, height: u32) -> Self {
        let checker = Image2D::from_fn(256, 256, TexelFormat::Rgba8Unorm, |x, y| {
            if (x / 16 + y / 16) % 2 == 0 {
                Vec4::new(0.9, 0.9, 0.9, 1.0)
            } else {
                Vec4::new(0.1, 0.15, 0.3, 1.0)
            }
        })
        .expect("256x256");
        let focal = f64::from(height) * 1.2;
        // Horizon 2 pixels above the top row: pitch = atan((height / 2 + 2) / focal).
        let pitch = ((f64::from(height) / 2.0 + 2.0) / focal).atan();
        Self {
            name: "plane to the horizon, checkerboard",
            width,
            height,
            texture: Texture2D::new(checker),
            mapping: Mapping::Plane {
                height: 1.0,
                pitch,
                focal,
                scale: 0.25,
            },
        }
    }

    /// The zone plate under a rotated anisotropic affine map, `width` x `height` pixels.
    pub fn zone_plate(width: u32, height: u32) -> Self {
        let n = 512u32;
        let plate = zone_plate_texture();
        let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
        let dx = DVec2::new(c, s) * 4.0 / f64::from(n);
        let dy = DVec2::new(-s, c) * 1.5 / f64::from(n);
        Self {
            name: "zone plate, rotated anisotropic",
            width,
            height,
            texture: plate,
            mapping: Mapping::Affine {
                origin: DVec2::new(0.1, 0.2),
                dx,
                dy,
            },
        }
    }

    /// The exact uv of window position (x, y) (pixel centres at half-integers).
    pub fn uv(&self, x: f64, y: f64) -> DVec2 {
        match self.mapping {
            Mapping::Affine { origin, dx, dy } => origin + dx * x + dy * y,
            Mapping::Plane {
                height,
                pitch,
                focal,
                scale,
            } => {
                let (sx, sy) = (
                    x - f64::from(self.width) / 2.0,
                    f64::from(self.height) / 2.0 - y,
                );
                // Camera basis: forward pitched down, right = +X, up perpendicular.
                let forward = DVec3::new(0.0, -pitch.sin(), -pitch.cos());
                let up = DVec3::new(0.0, pitch.cos(), -pitch.sin());
                let dir = forward * focal + DVec3::X * sx + up * sy;
                // Rays at or above the horizon meet the plane "at infinity": clamp to far away.
                let t = height / (-dir.y).max(1e-9);
                let p = dir * t;
                DVec2::new(p.x, -p.z) * scale
            }
        }
    }

    /// Analytic derivatives of uv at window position (x, y).
    pub fn derivatives(&self, x: f64, y: f64) -> Derivatives {
        let h = 1e-3;
        let dx = (self.uv(x + h, y) - self.uv(x - h, y)) / (2.0 * h);
        let dy = (self.uv(x, y + h) - self.uv(x, y - h)) / (2.0 * h);
        Derivatives::from_vectors(dx.as_vec2(), dy.as_vec2())
    }

    /// Derivatives as a GPU takes them: differences across the pixel's 2x2 quad (x from the
    /// quad's top row, y from its left column), the same for all four pixels of the quad.
    pub fn quad_derivatives(&self, i: u32, j: u32) -> Derivatives {
        let (x0, y0) = (f64::from(i & !1) + 0.5, f64::from(j & !1) + 0.5);
        let base = self.uv(x0, y0);
        Derivatives::from_vectors(
            (self.uv(x0 + 1.0, y0) - base).as_vec2(),
            (self.uv(x0, y0 + 1.0) - base).as_vec2(),
        )
    }

    /// Calls `shade(uv, derivatives)` at every pixel centre (row by row) and collects the
    /// results; `quad_derivatives` picks 2x2-quad differences instead of analytic ones.
    pub fn render_fn(
        &self,
        quad_derivatives: bool,
        mut shade: impl FnMut(Vec2, Derivatives) -> Vec4,
    ) -> Vec<Vec4> {
        let mut out = Vec::with_capacity((self.width * self.height) as usize);
        for j in 0..self.height {
            for i in 0..self.width {
                let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
                let d = if quad_derivatives {
                    self.quad_derivatives(i, j)
                } else {
                    self.derivatives(x, y)
                };
                out.push(shade(self.uv(x, y).as_vec2(), d));
            }
        }
        out
    }

    /// Samples every pixel centre with `sampler` (v down) and the given derivative source.
    pub fn render_with(&self, sampler: &Sampler, quad_derivatives: bool) -> Vec<Vec4> {
        let s = Sampler {
            v_axis: VAxis::Down,
            ..*sampler
        };
        self.render_fn(quad_derivatives, |uv, d| self.texture.sample(&s, uv, d))
    }

    /// Samples every pixel centre with `sampler` and analytic derivatives.
    pub fn render(&self, sampler: &Sampler) -> Vec<Vec4> {
        self.render_with(sampler, false)
    }

    /// Repeat-wrapped bilinear reconstruction of the base level in f64 (the reference's own
    /// code, independent of [`crate::filter`]).
    fn reconstruct(&self, uv: DVec2) -> [f64; 4] {
        let img = self.texture.image();
        let (w, h) = (i64::from(img.width()), i64::from(img.height()));
        let x = uv.x * w as f64 - 0.5;
        let y = uv.y * h as f64 - 0.5;
        let (fx, fy) = (x.floor(), y.floor());
        let (a, b) = (x - fx, y - fy);
        let (i, j) = (fx as i64, fy as i64);
        let texel = |i: i64, j: i64| {
            img.fetch(i.rem_euclid(w) as u32, j.rem_euclid(h) as u32)
                .to_array()
                .map(f64::from)
        };
        let (t00, t10, t01, t11) = (
            texel(i, j),
            texel(i + 1, j),
            texel(i, j + 1),
            texel(i + 1, j + 1),
        );
        std::array::from_fn(|c| {
            let top = t00[c] * (1.0 - a) + t10[c] * a;
            let bottom = t01[c] * (1.0 - a) + t11[c] * a;
            top * (1.0 - b) + bottom * b
        })
    }

    /// The ground truth: each pixel the average of the magnified texture over its square.
    pub fn reference(&self) -> Vec<Vec4> {
        let img = self.texture.image();
        let texels = DVec2::new(f64::from(img.width()), f64::from(img.height()));
        let mut out = Vec::with_capacity((self.width * self.height) as usize);
        for j in 0..self.height {
            for i in 0..self.width {
                let (x0, y0) = (f64::from(i), f64::from(j));
                // Footprint extent in texels from the corners' spread.
                let corners = [
                    self.uv(x0, y0),
                    self.uv(x0 + 1.0, y0),
                    self.uv(x0, y0 + 1.0),
                    self.uv(x0 + 1.0, y0 + 1.0),
                ];
                let (lo, hi) = corners
                    .iter()
                    .fold((corners[0], corners[0]), |(lo, hi), &c| {
                        (lo.min(c), hi.max(c))
                    });
                let extent = ((hi - lo) * texels).max_element();
                let n = (4.0 * extent).ceil().clamp(4.0, 96.0) as u32;
                let mut sum = [0.0f64; 4];
                for sy in 0..n {
                    for sx in 0..n {
                        let x = x0 + (f64::from(sx) + 0.5) / f64::from(n);
                        let y = y0 + (f64::from(sy) + 0.5) / f64::from(n);
                        let c = self.reconstruct(self.uv(x, y));
                        for k in 0..4 {
                            sum[k] += c[k];
                        }
                    }
                }
                let k = f64::from(n * n);
                out.push(Vec4::from_array(sum.map(|s| (s / k) as f32)));
            }
        }
        out
    }
}
