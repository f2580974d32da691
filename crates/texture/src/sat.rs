//! Summed-area tables (Crow 1984): the exact box average of any axis-aligned rectangle in O(1).
//!
//! In: the base image; then footprints. Out: the average of the piecewise-constant texture over
//! the footprint's axis-aligned bounding box (at least one texel wide on each axis).
//!
//! ## Precision
//!
//! The table holds S(x, y) = sum of all texels left of x and above y, so a box sum is a
//! difference of four large numbers. In f32 a 1024x1024 table's corner is ~1e6 and its ulp is
//! 0.06: a box of a few texels loses most of its digits. The table is therefore kept in f64
//! (53 bits: a 1024x1024 8-bit texture's largest sum needs 28 bits, leaving 25 for the
//! fraction), tested against a brute-force f64 sum on a 1024x1024 texture, and the f32 failure
//! is shown by a test too. Rejected: integer (u64) sums, exact for 8-bit data, but they need a
//! second code path for float formats and sRGB-decoded values are not integers anyway.
//!
//! ## Between texel corners
//!
//! Because the texture is constant over each texel, S is bilinear inside each texel cell, so
//! interpolating the table bilinearly gives the exact integral over rectangles with fractional
//! corners. A one-texel box centred anywhere is therefore exactly bilinear interpolation.
//!
//! ## Wrap modes
//!
//! Repeat is exact: the rectangle is shifted into the first period and S is extended
//! periodically (S(x + w, y) = S(x, y) + row sums). The other modes clamp the rectangle to the
//! image (mirrored repeat is treated as clamp-to-edge, and clamp-to-border ignores the border):
//! a documented approximation at the edges only. Boxes are at most 64 periods wide.

use crate::Image2D;
use crate::filter::Addressing;
use crate::texture::StFootprint;
use crate::wrap::{WrapMode, sanitize};
use nyquist_math::glam::Vec4;

/// A summed-area table of linear RGBA in f64, (w + 1) x (h + 1) entries.
#[derive(Clone, Debug)]
pub struct SummedAreaTable {
    width: u32,
    height: u32,
    sums: Vec<[f64; 4]>,
}

fn add(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    std::array::from_fn(|c| a[c] + b[c])
}

fn sub(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    std::array::from_fn(|c| a[c] - b[c])
}

fn scale(a: [f64; 4], k: f64) -> [f64; 4] {
    a.map(|v| v * k)
}

impl SummedAreaTable {
    /// Builds the table of `img` (one pass, running row sums).
    pub fn new(img: &Image2D) -> Self {
        let (w, h) = (img.width() as usize, img.height() as usize);
        let stride = w + 1;
        let mut sums = vec![[0.0f64; 4]; stride * (h + 1)];
        for y in 0..h {
            let mut row = [0.0f64; 4];
            for x in 0..w {
                let c = img.fetch(x as u32, y as u32).to_array().map(f64::from);
                row = add(row, c);
                sums[(y + 1) * stride + x + 1] = add(sums[y * stride + x + 1], row);
            }
        }
        Self {
            width: img.width(),
            height: img.height(),
            sums,
        }
    }

    /// Bytes of the table.
    pub fn byte_size(&self) -> usize {
        self.sums.len() * std::mem::size_of::<[f64; 4]>()
    }

    fn at(&self, x: usize, y: usize) -> [f64; 4] {
        self.sums[y * (self.width as usize + 1) + x]
    }

    /// Exact sum of texels x0..x1, y0..y1 (half-open, clamped to the image).
    ///
    /// ```
    /// use nyquist_math::glam::Vec4;
    /// use nyquist_texture::{Image2D, TexelFormat, sat::SummedAreaTable};
    /// let img = Image2D::from_fn(4, 4, TexelFormat::R32F, |x, y| Vec4::splat((x + y) as f32)).unwrap();
    /// let sat = SummedAreaTable::new(&img);
    /// assert_eq!(sat.box_sum(1, 1, 3, 2)[0], 2.0 + 3.0);
    /// ```
    pub fn box_sum(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> [f64; 4] {
        let (w, h) = (self.width, self.height);
        let (x0, x1) = (x0.min(w) as usize, x1.min(w) as usize);
        let (y0, y1) = (y0.min(h) as usize, y1.min(h) as usize);
        if x1 <= x0 || y1 <= y0 {
            return [0.0; 4];
        }
        sub(
            add(self.at(x1, y1), self.at(x0, y0)),
            add(self.at(x0, y1), self.at(x1, y0)),
        )
    }

    /// The integral of the texture over [0, x] x [0, y] (texel units) for x in [0, w], y in [0, h]:
    /// the table interpolated bilinearly, exact for a piecewise-constant texture.
    fn integral(&self, x: f64, y: f64) -> [f64; 4] {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let (x, y) = (x.clamp(0.0, w), y.clamp(0.0, h));
        let (i, j) = (
            (x.floor() as usize).min(self.width as usize - 1),
            (y.floor() as usize).min(self.height as usize - 1),
        );
        let (a, b) = (x - i as f64, y - j as f64);
        let top = add(scale(self.at(i, j), 1.0 - a), scale(self.at(i + 1, j), a));
        let bottom = add(
            scale(self.at(i, j + 1), 1.0 - a),
            scale(self.at(i + 1, j + 1), a),
        );
        add(scale(top, 1.0 - b), scale(bottom, b))
    }

    /// The integral over [0, x] x [0, y] of the texture repeated over the plane, x, y >= 0.
    fn integral_periodic(&self, x: f64, y: f64) -> [f64; 4] {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let (qx, qy) = ((x / w).floor(), (y / h).floor());
        let (rx, ry) = (x - qx * w, y - qy * h);
        if qx == 0.0 && qy == 0.0 {
            return self.integral(rx, ry);
        }
        let total = self.integral(w, h);
        let full_columns = self.integral(w, ry);
        let full_rows = self.integral(rx, h);
        add(
            add(scale(total, qx * qy), scale(full_columns, qx)),
            add(scale(full_rows, qy), self.integral(rx, ry)),
        )
    }

    /// The exact average over the rectangle [x0, x1] x [y0, y1] in texel units (fractional
    /// corners allowed) of the texture repeated (`repeat`) or clamped to the image.
    pub fn box_average(&self, x0: f64, y0: f64, x1: f64, y1: f64, repeat: [bool; 2]) -> Vec4 {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let (mut x0, mut x1, mut y0, mut y1) = (x0.min(x1), x0.max(x1), y0.min(y1), y0.max(y1));
        // Shift repeated axes into the first period; clamp the others to the image, keeping at
        // least a sliver inside so that an off-image box reads the edge texels.
        let place = |lo: &mut f64, hi: &mut f64, n: f64, rep: bool| {
            if rep {
                let shift = (*lo / n).floor() * n;
                *lo -= shift;
                *hi = (*hi - shift).clamp(*lo + 1.0 / 1024.0, *lo + 64.0 * n);
            } else {
                *lo = lo.clamp(0.0, n - 1.0 / 1024.0);
                *hi = hi.clamp(*lo + 1.0 / 1024.0, n);
            }
        };
        place(&mut x0, &mut x1, w, repeat[0]);
        place(&mut y0, &mut y1, h, repeat[1]);
        let f = |x, y| self.integral_periodic_axes(x, y, repeat);
        let sum = sub(add(f(x1, y1), f(x0, y0)), add(f(x0, y1), f(x1, y0)));
        let area = (x1 - x0) * (y1 - y0);
        Vec4::from_array(sum.map(|s| (s / area) as f32))
    }

    /// Periodic extension only along the repeated axes (the others are already inside).
    fn integral_periodic_axes(&self, x: f64, y: f64, repeat: [bool; 2]) -> [f64; 4] {
        match repeat {
            [true, true] => self.integral_periodic(x, y),
            [true, false] => {
                let w = f64::from(self.width);
                let qx = (x / w).floor();
                add(scale(self.integral(w, y), qx), self.integral(x - qx * w, y))
            }
            [false, true] => {
                let h = f64::from(self.height);
                let qy = (y / h).floor();
                add(scale(self.integral(x, h), qy), self.integral(x, y - qy * h))
            }
            [false, false] => self.integral(x, y),
        }
    }

    /// The SAT filter: box average over the footprint's bounding box, at least 1x1 texel.
    pub(crate) fn sample(&self, fp: &StFootprint, addr: &Addressing) -> Vec4 {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let cx = f64::from(sanitize(fp.st.x)) * w;
        let cy = f64::from(sanitize(fp.st.y)) * h;
        let ex = (f64::from(fp.dx.x.abs().max(fp.dy.x.abs())) * w).clamp(1.0, 64.0 * w);
        let ey = (f64::from(fp.dx.y.abs().max(fp.dy.y.abs())) * h).clamp(1.0, 64.0 * h);
        let repeat = [
            addr.wrap_s == WrapMode::Repeat,
            addr.wrap_t == WrapMode::Repeat,
        ];
        // Bring far-away centres near the image first (exact for repeat, where the answer is
        // periodic; for the clamping modes anything beyond the box's reach reads the edge), so
        // that a centre of 1e30 does not swallow the box's width in rounding.
        let near = |c: f64, n: f64, e: f64, rep: bool| {
            if rep {
                c.rem_euclid(n)
            } else {
                c.clamp(-e, n + e)
            }
        };
        let (cx, cy) = (near(cx, w, ex, repeat[0]), near(cy, h, ey, repeat[1]));
        self.box_average(
            cx - ex / 2.0,
            cy - ey / 2.0,
            cx + ex / 2.0,
            cy + ey / 2.0,
            repeat,
        )
    }
}
