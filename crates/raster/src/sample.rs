//! Sample counts and the standard sample positions.
//!
//! In: a requested sample count. Out: the positions of its samples inside a pixel, in pixel units
//! from the pixel's top-left corner (y down), and the same positions in 1/256-pixel fixed point.
//!
//! The positions are Vulkan's `standardSampleLocations` (the D3D standard pattern). Every position
//! is a multiple of 1/16 pixel, so the fixed-point table is exact.

/// Fractional bits of window positions after snapping: 8, so one unit is 1/256 pixel.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units (256).
pub const SUBPIXEL_ONE: i32 = 1 << SUBPIXEL_BITS;

/// The number of samples per pixel: 1, 2, 4, 8 or 16.
///
/// ```
/// use nyquist_raster::SampleCount;
/// assert_eq!(SampleCount::new(4), Some(SampleCount::X4));
/// assert_eq!(SampleCount::new(3), None);
/// assert_eq!(SampleCount::X8.get(), 8);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SampleCount(u8);

impl SampleCount {
    /// One sample, at the pixel centre.
    pub const X1: Self = Self(1);
    /// Two samples.
    pub const X2: Self = Self(2);
    /// Four samples (the rotated grid).
    pub const X4: Self = Self(4);
    /// Eight samples.
    pub const X8: Self = Self(8);
    /// Sixteen samples.
    pub const X16: Self = Self(16);

    /// The sample count `n`, or `None` unless `n` is 1, 2, 4, 8 or 16.
    ///
    /// ```
    /// # use nyquist_raster::SampleCount;
    /// assert!(SampleCount::new(16).is_some());
    /// assert!(SampleCount::new(0).is_none());
    /// ```
    pub const fn new(n: u32) -> Option<Self> {
        match n {
            1 | 2 | 4 | 8 | 16 => Some(Self(n as u8)),
            _ => None,
        }
    }

    /// The number of samples.
    ///
    /// ```
    /// # use nyquist_raster::SampleCount;
    /// assert_eq!(SampleCount::X2.get(), 2);
    /// ```
    pub const fn get(self) -> usize {
        self.0 as usize
    }

    /// Sample positions in 1/256-pixel units from the pixel's top-left corner, in sample order.
    ///
    /// ```
    /// # use nyquist_raster::SampleCount;
    /// assert_eq!(SampleCount::X1.fixed_positions(), &[(128, 128)]);
    /// ```
    pub const fn fixed_positions(self) -> &'static [(i32, i32)] {
        match self.0 {
            1 => &POSITIONS_1,
            2 => &POSITIONS_2,
            4 => &POSITIONS_4,
            8 => &POSITIONS_8,
            _ => &POSITIONS_16,
        }
    }

    /// The smallest and largest fixed-point offsets of the pattern's samples from the pixel
    /// corner, `(x_min, x_max, y_min, y_max)`: what triangle setup needs for a bounding box
    /// that holds every covered sample.
    ///
    /// ```
    /// # use nyquist_raster::SampleCount;
    /// assert_eq!(SampleCount::X1.fixed_extent(), (128, 128, 128, 128));
    /// assert_eq!(SampleCount::X4.fixed_extent(), (32, 224, 32, 224));
    /// ```
    pub const fn fixed_extent(self) -> (i32, i32, i32, i32) {
        const fn extent(p: &[(i32, i32)]) -> (i32, i32, i32, i32) {
            let (mut x0, mut x1, mut y0, mut y1) = (i32::MAX, i32::MIN, i32::MAX, i32::MIN);
            let mut i = 0;
            while i < p.len() {
                let (x, y) = p[i];
                if x < x0 {
                    x0 = x;
                }
                if x > x1 {
                    x1 = x;
                }
                if y < y0 {
                    y0 = y;
                }
                if y > y1 {
                    y1 = y;
                }
                i += 1;
            }
            (x0, x1, y0, y1)
        }
        const EXTENTS: [(i32, i32, i32, i32); 5] = [
            extent(&POSITIONS_1),
            extent(&POSITIONS_2),
            extent(&POSITIONS_4),
            extent(&POSITIONS_8),
            extent(&POSITIONS_16),
        ];
        EXTENTS[self.0.trailing_zeros() as usize]
    }

    /// Sample position `i` in pixel units from the pixel's top-left corner.
    ///
    /// # Panics
    /// If `i >= self.get()` (a caller's bug).
    ///
    /// ```
    /// # use nyquist_raster::SampleCount;
    /// assert_eq!(SampleCount::X4.position(0), (0.375, 0.125));
    /// ```
    pub fn position(self, i: usize) -> (f32, f32) {
        let (x, y) = self.fixed_positions()[i];
        (
            x as f32 / SUBPIXEL_ONE as f32,
            y as f32 / SUBPIXEL_ONE as f32,
        )
    }
}

// Vulkan 1.3 spec, "Multisampling", table "Standard sample locations", times 256.
const POSITIONS_1: [(i32, i32); 1] = [(128, 128)];
const POSITIONS_2: [(i32, i32); 2] = [(192, 192), (64, 64)];
const POSITIONS_4: [(i32, i32); 4] = [(96, 32), (224, 96), (32, 160), (160, 224)];
const POSITIONS_8: [(i32, i32); 8] = [
    (144, 80),
    (112, 176),
    (208, 144),
    (80, 48),
    (48, 208),
    (16, 112),
    (176, 240),
    (240, 16),
];
const POSITIONS_16: [(i32, i32); 16] = [
    (144, 144),
    (112, 80),
    (80, 160),
    (192, 112),
    (48, 96),
    (160, 208),
    (208, 176),
    (176, 48),
    (96, 224),
    (128, 16),
    (64, 32),
    (32, 192),
    (0, 128),
    (240, 64),
    (224, 240),
    (16, 0),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of design.md, typed as decimals, against our fixed-point table.
    #[test]
    fn positions_match_the_standard_table() {
        let expected: [&[(f32, f32)]; 5] = [
            &[(0.5, 0.5)],
            &[(0.75, 0.75), (0.25, 0.25)],
            &[
                (0.375, 0.125),
                (0.875, 0.375),
                (0.125, 0.625),
                (0.625, 0.875),
            ],
            &[
                (0.5625, 0.3125),
                (0.4375, 0.6875),
                (0.8125, 0.5625),
                (0.3125, 0.1875),
                (0.1875, 0.8125),
                (0.0625, 0.4375),
                (0.6875, 0.9375),
                (0.9375, 0.0625),
            ],
            &[
                (0.5625, 0.5625),
                (0.4375, 0.3125),
                (0.3125, 0.625),
                (0.75, 0.4375),
                (0.1875, 0.375),
                (0.625, 0.8125),
                (0.8125, 0.6875),
                (0.6875, 0.1875),
                (0.375, 0.875),
                (0.5, 0.0625),
                (0.25, 0.125),
                (0.125, 0.75),
                (0.0, 0.5),
                (0.9375, 0.25),
                (0.875, 0.9375),
                (0.0625, 0.0),
            ],
        ];
        for (n, table) in [1, 2, 4, 8, 16].into_iter().zip(expected) {
            let count = SampleCount::new(n).unwrap();
            assert_eq!(count.get(), table.len());
            for (i, &p) in table.iter().enumerate() {
                assert_eq!(count.position(i), p, "count {n}, sample {i}");
            }
        }
    }

    #[test]
    fn positions_are_distinct_and_inside_the_pixel() {
        for n in [1, 2, 4, 8, 16] {
            let p = SampleCount::new(n).unwrap().fixed_positions();
            for (i, a) in p.iter().enumerate() {
                assert!((0..SUBPIXEL_ONE).contains(&a.0) && (0..SUBPIXEL_ONE).contains(&a.1));
                assert!(p[i + 1..].iter().all(|b| b != a), "duplicate in {n}");
            }
        }
    }
}
