//! The rasterizer's scalar coverage rule against nyquist-geometry's independent fixed-point
//! inside test (`inside_fixed`: exact `orient2d` on the snapped points with the top-left rule).
//! Both snap to 1/256 pixel, ties away from zero; they must agree on every sample.

use nyquist_geometry::fixed::{FixedPoint, inside_fixed};
use nyquist_math::glam::Vec2;
use nyquist_raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
use proptest::prelude::*;

fn check(v: [(f32, f32); 3], samples: SampleCount) -> Result<(), TestCaseError> {
    let target = PixelRect::new(0, 0, 24, 24);
    let verts = v.map(|(x, y)| WindowVertex::new(x, y, 0.5, 1.0));
    let snapped = v.map(|(x, y)| FixedPoint::snap(Vec2::new(x, y)).expect("in range"));
    let setup = TriangleSetup::new(
        &verts,
        CullMode::None,
        FrontFace::CounterClockwise,
        target,
        samples,
    );
    for py in target.y0..target.y1 {
        for px in target.x0..target.x1 {
            for (s, &(sx, sy)) in samples.fixed_positions().iter().enumerate() {
                let p = FixedPoint::from_raw(px * 256 + sx, py * 256 + sy).expect("in range");
                let oracle = inside_fixed(snapped, p);
                let ours = setup
                    .as_ref()
                    .is_ok_and(|t| t.covers_sample(px, py, s, samples));
                prop_assert_eq!(
                    ours,
                    oracle,
                    "triangle {:?}, pixel ({}, {}), sample {}",
                    v,
                    px,
                    py,
                    s
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Arbitrary triangles, vertices on and off the 1/256 grid, every sample count.
    #[test]
    fn scalar_rule_matches_exact_orient2d(
        p in prop::array::uniform3((-4.0f32..28.0, -4.0f32..28.0)),
        n in prop::sample::select(vec![1u32, 4, 16]),
    ) {
        check(p, SampleCount::new(n).unwrap())?;
    }

    /// Vertices on pixel centres and half-pixel points: samples exactly on edges and vertices.
    #[test]
    fn scalar_rule_matches_on_sample_points(p in prop::array::uniform3((0i32..48, 0i32..48))) {
        check(p.map(|(x, y)| (x as f32 * 0.5, y as f32 * 0.5)), SampleCount::X1)?;
    }
}
