//! The exact ground truth of antialiasing: the area of each pixel a triangle covers.
//!
//! In: triangles in window coordinates (the unsnapped `f32` positions, widened to `f64`) with a
//! flat value each. Out: per pixel, the exact box-filtered image, `sum_t area(t ∩ pixel) *
//! value_t + (1 - sum_t area(t ∩ pixel)) * background`, valid for scenes whose triangles do not
//! overlap (the edge-heavy scenes below are tilings or disjoint shapes).
//!
//! This module shares no code with the rasterizer: it clips each triangle against each pixel
//! square it touches (Sutherland-Hodgman, Sutherland & Hodgman 1974, "Reentrant polygon
//! clipping") and takes the area of the clipped polygon with the shoelace formula, in `f64`.
//! It is the reference every antialiasing mode is measured against ([`FlatScene`]), so the
//! measured error includes everything the rasterizer does, snapping to 1/256 pixel included.

use crate::setup::WindowVertex;

/// A point of the plane in window coordinates (pixels, y down), in `f64`.
pub type Point = [f64; 2];

/// Clip a convex or concave polygon to the axis-aligned rectangle `[x0, x1] x [y0, y1]`
/// (Sutherland-Hodgman: one pass per side, each keeping the part on the inner side).
///
/// ```
/// use nyquist_raster::reference::{clip_to_rect, polygon_area};
/// // A triangle half inside the unit square.
/// let tri = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]];
/// let clipped = clip_to_rect(&tri, 0.0, 0.0, 1.0, 1.0);
/// assert_eq!(polygon_area(&clipped), 1.0);
/// ```
pub fn clip_to_rect(polygon: &[Point], x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point> {
    let mut poly = polygon.to_vec();
    // Each side as (axis, bound, keep-if-greater).
    for (axis, bound, keep_greater) in
        [(0, x0, true), (0, x1, false), (1, y0, true), (1, y1, false)]
    {
        if poly.is_empty() {
            break;
        }
        let inside = |p: &Point| {
            if keep_greater {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 2);
        for i in 0..poly.len() {
            let cur = poly[i];
            let prev = poly[(i + poly.len() - 1) % poly.len()];
            let (cur_in, prev_in) = (inside(&cur), inside(&prev));
            if cur_in != prev_in {
                // The crossing of segment prev -> cur with the line p[axis] = bound.
                let t = (bound - prev[axis]) / (cur[axis] - prev[axis]);
                let mut q = [
                    prev[0] + t * (cur[0] - prev[0]),
                    prev[1] + t * (cur[1] - prev[1]),
                ];
                q[axis] = bound;
                out.push(q);
            }
            if cur_in {
                out.push(cur);
            }
        }
        poly = out;
    }
    poly
}

/// The unsigned area of a simple polygon (shoelace formula).
///
/// ```
/// use nyquist_raster::reference::polygon_area;
/// assert_eq!(polygon_area(&[[0.0, 0.0], [3.0, 0.0], [3.0, 2.0], [0.0, 2.0]]), 6.0);
/// assert_eq!(polygon_area(&[]), 0.0);
/// ```
pub fn polygon_area(polygon: &[Point]) -> f64 {
    let n = polygon.len();
    let mut twice = 0.0;
    for i in 0..n {
        let (p, q) = (polygon[i], polygon[(i + 1) % n]);
        twice += p[0] * q[1] - q[0] * p[1];
    }
    (twice * 0.5).abs()
}

/// The fraction of pixel `(px, py)`, the square `[px, px+1) x [py, py+1)`, that `triangle`
/// covers, in `[0, 1]`.
///
/// ```
/// use nyquist_raster::reference::pixel_coverage;
/// let tri = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]];
/// assert_eq!(pixel_coverage(&tri, 0, 0), 1.0);
/// assert_eq!(pixel_coverage(&tri, 3, 0), 0.5); // the hypotenuse is the pixel's diagonal
/// assert_eq!(pixel_coverage(&tri, 3, 3), 0.0);
/// ```
pub fn pixel_coverage(triangle: &[Point; 3], px: i32, py: i32) -> f64 {
    let (x0, y0) = (f64::from(px), f64::from(py));
    polygon_area(&clip_to_rect(triangle, x0, y0, x0 + 1.0, y0 + 1.0))
}

/// A scene of flat-valued, non-overlapping triangles in window coordinates, with its exact
/// image: the edge-heavy test scenes of the speed-against-error table.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatScene {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Window-space vertices (depth 0.5, `1/w` = 1).
    pub vertices: Vec<WindowVertex>,
    /// Index triples into `vertices`.
    pub triangles: Vec<[u32; 3]>,
    /// The flat value (a grey level in linear light) of each triangle.
    pub values: Vec<f32>,
    /// The value where no triangle is.
    pub background: f32,
}

impl FlatScene {
    fn push(&mut self, tri: [Point; 3], value: f32) {
        let first = self.vertices.len() as u32;
        for p in tri {
            self.vertices
                .push(WindowVertex::new(p[0] as f32, p[1] as f32, 0.5, 1.0));
        }
        self.triangles.push([first, first + 1, first + 2]);
        self.values.push(value);
    }

    fn empty(width: u32, height: u32, background: f32) -> Self {
        Self {
            width,
            height,
            vertices: Vec::new(),
            triangles: Vec::new(),
            values: Vec::new(),
            background,
        }
    }

    /// Thin slivers: `count` white needles on black, each alone in its cell of a square grid,
    /// at angles spread by the golden angle, 0.1 to 0.8 pixel wide at the base and tapering to
    /// a point over 90% of the cell (aspect up to ~100 at 128 x 128 with 64 needles).
    ///
    /// ```
    /// use nyquist_raster::reference::FlatScene;
    /// let s = FlatScene::slivers(64, 64, 12);
    /// assert_eq!(s.triangles.len(), 12);
    /// ```
    pub fn slivers(width: u32, height: u32, count: usize) -> Self {
        let mut s = Self::empty(width, height, 0.0);
        let grid = (count as f64).sqrt().ceil().max(1.0) as usize;
        let (cw, ch) = (
            f64::from(width) / grid as f64,
            f64::from(height) / grid as f64,
        );
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        for i in 0..count {
            let c = [
                ((i % grid) as f64 + 0.5) * cw + 0.17,
                ((i / grid) as f64 + 0.5) * ch + 0.29,
            ];
            let (sin, cos) = (golden * i as f64).sin_cos();
            let half = 0.45 * cw.min(ch);
            let thick = 0.1 + 0.7 * (i as f64 + 0.5) / count as f64;
            let base = [c[0] - cos * half, c[1] - sin * half];
            let side = [-sin * thick * 0.5, cos * thick * 0.5];
            s.push(
                [
                    [base[0] + side[0], base[1] + side[1]],
                    [c[0] + cos * half, c[1] + sin * half],
                    [base[0] - side[0], base[1] - side[1]],
                ],
                1.0,
            );
        }
        s
    }

    /// A fan of `wedges` triangles around the image centre, alternating black and white, out to
    /// beyond the image (a Siemens star: edges at every angle, converging to sub-pixel width).
    ///
    /// ```
    /// use nyquist_raster::reference::FlatScene;
    /// let s = FlatScene::fan(64, 64, 48);
    /// assert_eq!(s.triangles.len(), 48);
    /// ```
    pub fn fan(width: u32, height: u32, wedges: usize) -> Self {
        let mut s = Self::empty(width, height, 0.5);
        let c = [
            f64::from(width) * 0.5 + 0.13,
            f64::from(height) * 0.5 + 0.07,
        ];
        let r = f64::from(width.max(height));
        for i in 0..wedges {
            let a0 = std::f64::consts::TAU * i as f64 / wedges as f64;
            let a1 = std::f64::consts::TAU * (i + 1) as f64 / wedges as f64;
            let p = |a: f64| [c[0] + r * a.cos(), c[1] + r * a.sin()];
            s.push([c, p(a0), p(a1)], if i % 2 == 0 { 1.0 } else { 0.0 });
        }
        s
    }

    /// A checkerboard of `cell`-pixel squares rotated by `angle` radians about the image centre,
    /// each square two triangles of the same value, covering the whole image.
    ///
    /// ```
    /// use nyquist_raster::reference::FlatScene;
    /// let s = FlatScene::checkerboard(32, 32, 5.0, 0.3);
    /// assert_eq!(s.triangles.len() % 2, 0);
    /// ```
    pub fn checkerboard(width: u32, height: u32, cell: f64, angle: f64) -> Self {
        let mut s = Self::empty(width, height, 0.5);
        let c = [f64::from(width) * 0.5, f64::from(height) * 0.5];
        let (sin, cos) = angle.sin_cos();
        let rot = |u: f64, v: f64| [c[0] + cos * u - sin * v, c[1] + sin * u + cos * v];
        // Enough cells to cover the image's circumscribed circle.
        let half = (f64::from(width.max(height)) * 0.75 / cell).ceil() as i32;
        for j in -half..half {
            for i in -half..half {
                let (u0, v0) = (f64::from(i) * cell, f64::from(j) * cell);
                let q = [
                    rot(u0, v0),
                    rot(u0 + cell, v0),
                    rot(u0 + cell, v0 + cell),
                    rot(u0, v0 + cell),
                ];
                let value = if (i + j).rem_euclid(2) == 0 { 1.0 } else { 0.0 };
                s.push([q[0], q[1], q[2]], value);
                s.push([q[0], q[2], q[3]], value);
            }
        }
        s
    }

    /// The triangle `t` as `f64` points, exactly the `f32` positions given to the rasterizer.
    ///
    /// # Panics
    /// If `t` is out of range or its indices are.
    pub fn triangle(&self, t: usize) -> [Point; 3] {
        self.triangles[t].map(|i| {
            let v = self.vertices[i as usize];
            [f64::from(v.x), f64::from(v.y)]
        })
    }

    /// The exact image, row-major, `width * height` values: each pixel the area-weighted sum
    /// of the values of the triangles over it, plus the background over the rest.
    ///
    /// ```
    /// use nyquist_raster::reference::FlatScene;
    /// let s = FlatScene::checkerboard(16, 16, 4.0, 0.0);
    /// let img = s.exact_image();
    /// // Unrotated cells of 4 pixels centred on the image: every pixel is one cell's value.
    /// assert!(img.iter().all(|&v| v.abs() < 1e-12 || (v - 1.0).abs() < 1e-12));
    /// ```
    pub fn exact_image(&self) -> Vec<f64> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut value = vec![0.0f64; w * h];
        let mut area = vec![0.0f64; w * h];
        for t in 0..self.triangles.len() {
            let tri = self.triangle(t);
            let (min_x, max_x) = (
                tri.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
                tri.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max),
            );
            let (min_y, max_y) = (
                tri.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min),
                tri.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max),
            );
            let x0 = min_x.floor().max(0.0) as usize;
            let y0 = min_y.floor().max(0.0) as usize;
            let x1 = (max_x.ceil().max(0.0) as usize).min(w);
            let y1 = (max_y.ceil().max(0.0) as usize).min(h);
            for y in y0..y1 {
                for x in x0..x1 {
                    let a = pixel_coverage(&tri, x as i32, y as i32);
                    value[y * w + x] += a * f64::from(self.values[t]);
                    area[y * w + x] += a;
                }
            }
        }
        let bg = f64::from(self.background);
        value
            .iter()
            .zip(&area)
            .map(|(&v, &a)| v + (1.0 - a).max(0.0) * bg)
            .collect()
    }
}

/// Error of an image against a reference: the three figures of every speed-against-error table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    /// Root-mean-square error.
    pub rmse: f64,
    /// Peak signal-to-noise ratio in dB for a peak of 1 (infinite when exact).
    pub psnr: f64,
    /// Largest absolute error.
    pub max: f64,
}

impl ImageError {
    /// Compare `image` with `reference` (same length, values in linear light, peak 1).
    ///
    /// # Panics
    /// If the lengths differ (a caller's bug).
    ///
    /// ```
    /// use nyquist_raster::reference::ImageError;
    /// let e = ImageError::measure(&[0.0, 0.5], &[0.0, 0.4]);
    /// assert!((e.max - 0.1).abs() < 1e-9 && e.psnr > 20.0);
    /// ```
    pub fn measure(image: &[f32], reference: &[f64]) -> Self {
        assert_eq!(image.len(), reference.len(), "image sizes differ");
        let mut sq = 0.0;
        let mut max = 0.0f64;
        for (&a, &b) in image.iter().zip(reference) {
            let d = f64::from(a) - b;
            sq += d * d;
            max = max.max(d.abs());
        }
        let rmse = (sq / image.len().max(1) as f64).sqrt();
        Self {
            rmse,
            psnr: -20.0 * rmse.log10(),
            max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coverage of a pixel grid by a triangle sums to the triangle's area.
    #[test]
    fn areas_add_up() {
        let tri = [[0.3, 0.7], [9.9, 2.1], [4.2, 7.77]];
        let full = polygon_area(&tri);
        let mut sum = 0.0;
        for y in -1..10 {
            for x in -1..11 {
                sum += pixel_coverage(&tri, x, y);
            }
        }
        assert!((sum - full).abs() < 1e-12, "{sum} vs {full}");
    }

    /// Tiling scenes cover every pixel exactly once.
    #[test]
    fn tilings_cover_every_pixel_once() {
        for s in [
            FlatScene::checkerboard(24, 20, 3.3, 0.4),
            FlatScene::fan(24, 20, 30),
        ] {
            let mut area = vec![0.0; 24 * 20];
            for t in 0..s.triangles.len() {
                let tri = s.triangle(t);
                for y in 0..20 {
                    for x in 0..24 {
                        area[y * 24 + x] += pixel_coverage(&tri, x as i32, y as i32);
                    }
                }
            }
            assert!(area.iter().all(|a| (a - 1.0).abs() < 1e-9));
        }
    }

    #[test]
    fn clipping_a_square_inside_keeps_it() {
        let sq = [[0.25, 0.25], [0.75, 0.25], [0.75, 0.75], [0.25, 0.75]];
        assert_eq!(clip_to_rect(&sq, 0.0, 0.0, 1.0, 1.0), sq.to_vec());
        assert!(clip_to_rect(&sq, 2.0, 2.0, 3.0, 3.0).is_empty());
    }
}
