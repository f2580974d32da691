//! The passes around the z-buffer: the textbook forward loop equals the visibility buffer, sorted
//! blending and what it gets wrong on intersecting surfaces, SSAA against MSAA, and resolve.

use nyquist_raster::blend::{blend_per_sample, blend_sorted};
use nyquist_raster::forward::{DepthBuffer, draw_forward};
use nyquist_raster::resolve::{ResolveFilter, SampleImage, resolve, shade_msaa, shade_ssaa};
use nyquist_raster::*;

use crate::common::{Rng, random_scene};

/// Triangle sizes of the random scenes, sub-pixel to larger than the target.
const SIZES: [f32; 4] = [0.8, 5.0, 25.0, 80.0];

const COUNTS: [SampleCount; 5] = [
    SampleCount::X1,
    SampleCount::X2,
    SampleCount::X4,
    SampleCount::X8,
    SampleCount::X16,
];

/// The forward loop's coverage, depths and winners are the visibility buffer's, bit for bit,
/// at every sample count, under culling, a scissor and several depth functions.
#[test]
fn forward_loop_equals_the_visibility_buffer() {
    let mut rng = Rng(21);
    let (v, t) = random_scene(&mut rng, 300, (70.0, 45.0), &SIZES);
    let mut r = Rasterizer::new(2).unwrap();
    let states = [
        RasterState::default(),
        RasterState {
            cull: CullMode::Back,
            depth_func: DepthFunc::LessEqual,
            scissor: Some(PixelRect::new(5, 3, 61, 40)),
            ..RasterState::default()
        },
        RasterState {
            depth_func: DepthFunc::Greater,
            depth_format: DepthFormat::Unorm24,
            ..RasterState::default()
        },
        RasterState {
            depth_func: DepthFunc::Always,
            depth_write: false,
            ..RasterState::default()
        },
    ];
    for n in COUNTS {
        for state in &states {
            let clear = state.depth_format.quantize(state.depth_func.far_value());
            let mut vis = VisibilityBuffer::new(70, 45, n).unwrap();
            vis.clear(clear);
            let stats_fast = r.draw(&mut vis, &v, &t, state);
            let mut depth = DepthBuffer::new(70, 45, n).unwrap();
            depth.clear(clear);
            let mut owner = vec![NO_TRIANGLE; 70 * 45 * n.get()];
            let mut fragments = 0usize;
            let stats = draw_forward(&mut depth, &v, &t, state, |f| {
                let b = f.barycentrics;
                assert!((b[0] + b[1] + b[2] - 1.0).abs() < 1e-4, "{b:?}");
                assert!(
                    b.iter().all(|&c| (-1e-3..=1.001).contains(&c)),
                    "{b:?} at {f:?}"
                );
                owner[(f.y as usize * 70 + f.x as usize) * n.get() + f.sample] = f.triangle;
                fragments += 1;
            });
            assert_eq!(stats.rasterized, stats_fast.rasterized);
            assert_eq!(stats.culled, stats_fast.culled);
            assert!(fragments > 0);
            for y in 0..45 {
                for x in 0..70 {
                    for s in 0..n.get() {
                        let k = (y as usize * 70 + x as usize) * n.get() + s;
                        let what = format!("{n:?} {state:?} at ({x}, {y}) sample {s}");
                        assert_eq!(owner[k], vis.id(x, y, s), "{what}");
                        assert_eq!(
                            depth.depth(x, y, s).to_bits(),
                            vis.depth(x, y, s).to_bits(),
                            "{what}"
                        );
                    }
                }
            }
        }
    }
}

fn flat(x: [(f32, f32, f32); 3]) -> [WindowVertex; 3] {
    x.map(|(x, y, z)| WindowVertex::new(x, y, z, 1.0))
}

/// Transparent red at depth 0.5 everywhere, and transparent blue tilted through it: nearer on
/// the left (x < 16), farther on the right. The blue centroid (0.45) is nearer, so the sort
/// draws blue last: right on the left half, wrong on the right half.
#[test]
fn sorted_blending_is_wrong_on_one_side_of_an_intersection() {
    let z = |x: f32| 0.2 + 0.6 * x / 32.0;
    let red = flat([(-40.0, -40.0, 0.5), (120.0, 16.0, 0.5), (-40.0, 72.0, 0.5)]);
    let blue = flat([
        (-40.0, -40.0, z(-40.0)),
        (120.0, 16.0, z(120.0)),
        (-40.0, 72.0, z(-40.0)),
    ]);
    let v = [red, blue].concat();
    let tris = [[0, 1, 2], [3, 4, 5]];
    let colors = [[1.0, 0.0, 0.0, 0.5], [0.0, 0.0, 1.0, 0.5]];
    let n = SampleCount::X4;
    let opaque = VisibilityBuffer::new(32, 32, n).unwrap();
    let grey = [0.2; 3];
    let mut sorted = SampleImage::new(32, 32, n, grey);
    let mut exact = sorted.clone();
    blend_sorted(
        &mut sorted,
        &opaque,
        &v,
        &tris,
        &colors,
        &RasterState::default(),
    );
    blend_per_sample(
        &mut exact,
        &opaque,
        &v,
        &tris,
        &colors,
        &RasterState::default(),
    );
    let (mut left_wrong, mut right_wrong) = (0, 0);
    for y in 0..32 {
        for x in 0..32 {
            for s in 0..4 {
                let sx = x as f32 + n.position(s).0;
                let differs = sorted.sample(x, y, s) != exact.sample(x, y, s);
                if sx < 15.9 {
                    left_wrong += usize::from(differs);
                } else if sx > 16.1 {
                    right_wrong += usize::from(differs);
                    assert!(
                        differs,
                        "({x}, {y}) {s}: the sorted order should be wrong here"
                    );
                }
            }
        }
    }
    assert_eq!(left_wrong, 0);
    assert!(right_wrong > 1000, "{right_wrong}");
    // The two answers on the right: blue over red (sorted) vs red over blue (exact).
    let red_over_blue = [0.5, 0.0, 0.25].map(|c: f32| c + 0.25 * 0.2);
    let got = exact.sample(30, 5, 0);
    for (g, w) in got.iter().zip(red_over_blue) {
        assert!((g - w).abs() < 1e-6, "{got:?}");
    }
}

/// Transparent surfaces behind opaque ones are hidden; in front they blend; nothing writes
/// depth.
#[test]
fn blending_is_depth_tested_against_the_opaque_pass() {
    let n = SampleCount::X1;
    let mut opaque = VisibilityBuffer::new(16, 16, n).unwrap();
    // Opaque wall on the right half at depth 0.4.
    let wall = flat([(8.0, -1.0, 0.4), (40.0, -1.0, 0.4), (8.0, 40.0, 0.4)]);
    Rasterizer::new(1)
        .unwrap()
        .draw(&mut opaque, &wall, &[[0, 1, 2]], &RasterState::default());
    let mut img = SampleImage::new(16, 16, n, [0.0; 3]);
    let glass = flat([(-1.0, -1.0, 0.6), (40.0, -1.0, 0.6), (-1.0, 40.0, 0.6)]);
    blend_sorted(
        &mut img,
        &opaque,
        &glass,
        &[[0, 1, 2]],
        &[[1.0, 1.0, 1.0, 0.5]],
        &RasterState::default(),
    );
    assert_eq!(img.sample(2, 2, 0), [0.5; 3]); // in front of nothing: blended
    assert_eq!(img.sample(10, 2, 0), [0.0; 3]); // behind the wall: hidden
    assert_eq!(opaque.depth(2, 2, 0), 1.0);
}

/// With a flat colour per triangle, MSAA and SSAA give the same samples; MSAA shades once per
/// pixel per triangle, SSAA once per covered sample. With a colour that varies over the
/// triangle, they differ, and SSAA matches the shader at each sample position.
#[test]
fn ssaa_and_msaa() {
    let mut rng = Rng(22);
    let (v, t) = random_scene(&mut rng, 120, (48.0, 40.0), &SIZES);
    let mut r = Rasterizer::new(2).unwrap();
    for n in COUNTS {
        let mut vis = VisibilityBuffer::new(48, 40, n).unwrap();
        r.draw(&mut vis, &v, &t, &RasterState::default());
        let colour = |id: u32| [id as f32 / 120.0, 1.0, 0.5];
        let ssaa = shade_ssaa(&vis, [0.0; 3], |id, _, _| colour(id));
        let msaa = shade_msaa(&vis, [0.0; 3], |id, _, _| colour(id));
        assert_eq!(ssaa.image, msaa.image, "{n:?}");
        let mut covered = 0;
        let mut pairs = 0;
        for y in 0..40 {
            for x in 0..48 {
                let mut ids: Vec<u32> = (0..n.get()).map(|s| vis.id(x, y, s)).collect();
                covered += ids.iter().filter(|&&i| i != NO_TRIANGLE).count();
                ids.sort_unstable();
                ids.dedup();
                pairs += ids.iter().filter(|&&i| i != NO_TRIANGLE).count();
            }
        }
        assert_eq!(ssaa.invocations, covered);
        assert_eq!(msaa.invocations, pairs);
        if n.get() >= 4 {
            assert!(msaa.invocations * 2 < ssaa.invocations, "{n:?}");
        }
        // A position-dependent shader: SSAA sees each sample's own position.
        let ssaa = shade_ssaa(&vis, [0.0; 3], |_, x, y| [x, y, 0.0]);
        let msaa = shade_msaa(&vis, [0.0; 3], |_, x, y| [x, y, 0.0]);
        let (sx, sy) = n.position(0);
        if vis.id(20, 20, 0) != NO_TRIANGLE {
            assert_eq!(ssaa.image.sample(20, 20, 0), [20.0 + sx, 20.0 + sy, 0.0]);
            assert_eq!(msaa.image.sample(20, 20, 0), [20.5, 20.5, 0.0]);
        }
    }
}

/// A vertical edge at x = 10.3: the box resolve at 16x is within one sixteenth of the exact
/// 0.3 coverage; the wider filters spread the edge over more pixels but keep it monotone.
#[test]
fn resolve_of_an_edge() {
    let n = SampleCount::X16;
    let mut vis = VisibilityBuffer::new(20, 4, n).unwrap();
    let v = flat([(10.3, -10.0, 0.5), (40.0, -10.0, 0.5), (10.3, 40.0, 0.5)]);
    Rasterizer::new(1)
        .unwrap()
        .draw(&mut vis, &v, &[[0, 1, 2]], &RasterState::default());
    let img = shade_ssaa(&vis, [0.0; 3], |_, _, _| [1.0; 3]).image;
    let boxed = resolve(&img, ResolveFilter::Box);
    let row = |p: &[[f32; 3]]| (0..20).map(|x| p[20 + x][0]).collect::<Vec<f32>>();
    let b = row(&boxed);
    assert_eq!(b[9], 0.0);
    assert!((b[10] - 0.7).abs() <= 1.0 / 16.0, "{}", b[10]);
    assert_eq!(b[11], 1.0);
    for filter in [ResolveFilter::Tent, ResolveFilter::MitchellNetravali] {
        let f = row(&resolve(&img, filter));
        // The tent is monotone across the edge; Mitchell-Netravali rings a little (its
        // negative lobes), which is its trade for sharpness.
        let slack = if filter == ResolveFilter::Tent {
            1e-6
        } else {
            0.05
        };
        for x in 1..20 {
            assert!(f[x] + slack >= f[x - 1], "{filter:?}: {f:?}");
        }
        assert!(f[9] > 0.0, "{filter:?} reaches the neighbours: {f:?}");
        assert!(
            (f[0] - 0.0).abs() < 0.05 && (f[19] - 1.0).abs() < 0.05,
            "{f:?}"
        );
    }
}
