//! The z-buffer: determinism across threads and SIMD levels, independence of draw order for
//! opaque geometry, every depth function and the write mask against a scalar model, reversed
//! depth, 24-bit unorm depth, and the cyclic overlap that the painter's algorithm cannot draw.

use nyquist_raster::painter::{SortKey, back_to_front, draw_painter};
use nyquist_raster::*;

use crate::common::{Rng, random_scene};

/// Triangle sizes of the random scenes, sub-pixel to larger than the target.
const SIZES: [f32; 4] = [0.7, 6.0, 30.0, 120.0];

fn assert_same(a: &VisibilityBuffer, b: &VisibilityBuffer, what: &str) {
    for y in 0..a.height() {
        for x in 0..a.width() {
            for s in 0..a.samples().get() {
                assert_eq!(
                    a.id(x, y, s),
                    b.id(x, y, s),
                    "{what}: id at ({x}, {y}) sample {s}"
                );
                assert_eq!(
                    a.depth(x, y, s).to_bits(),
                    b.depth(x, y, s).to_bits(),
                    "{what}: depth at ({x}, {y}) sample {s}"
                );
            }
        }
    }
}

/// The same bits with 1 and 2 threads, and with the portable, the AVX2 and the best SIMD
/// loops (16 lanes where the CPU has AVX-512F), over more than one setup chunk (2048
/// triangles) and several bands; at one sample, with every depth function and without the
/// depth write, which the 16-lane loop implements apart.
#[test]
fn deterministic_across_threads_and_simd() {
    let mut rng = Rng(11);
    let (v, t) = random_scene(&mut rng, 2600, (203.0, 150.0), &SIZES);
    let funcs = [
        DepthFunc::Never,
        DepthFunc::Less,
        DepthFunc::Equal,
        DepthFunc::LessEqual,
        DepthFunc::Greater,
        DepthFunc::NotEqual,
        DepthFunc::GreaterEqual,
        DepthFunc::Always,
    ];
    for n in [SampleCount::X1, SampleCount::X4, SampleCount::X16] {
        let mut states = vec![
            RasterState::default(),
            RasterState {
                depth_func: DepthFunc::Always,
                ..RasterState::default()
            },
        ];
        if n == SampleCount::X1 {
            for depth_func in funcs {
                for depth_write in [true, false] {
                    states.push(RasterState {
                        depth_func,
                        depth_write,
                        ..RasterState::default()
                    });
                }
            }
        }
        for state in states {
            let mut reference = None;
            for (threads, simd) in [
                (1, SimdLevel::Portable),
                (2, SimdLevel::Portable),
                (1, SimdLevel::Avx2),
                (1, SimdLevel::Auto),
                (2, SimdLevel::Auto),
            ] {
                let mut r = Rasterizer::new(threads).unwrap().with_simd(simd);
                let mut vis = VisibilityBuffer::new(203, 150, n).unwrap();
                r.draw(&mut vis, &v, &t, &state);
                match &reference {
                    None => reference = Some(vis),
                    Some(first) => assert_same(
                        first,
                        &vis,
                        &format!("{n:?} {:?}, {threads} threads, {simd:?}", state.depth_func),
                    ),
                }
            }
        }
    }
}

/// Opaque geometry with distinct constant depths (so no ties): the same visible triangle and
/// depth at every sample whatever the draw order, with standard and reversed depth.
#[test]
fn z_buffer_does_not_depend_on_draw_order() {
    let mut rng = Rng(12);
    let (mut v, t) = random_scene(&mut rng, 600, (90.0, 70.0), &SIZES);
    // Distinct depths per triangle: a shuffled ladder.
    let mut depths: Vec<f32> = (0..t.len())
        .map(|i| (i as f32 + 1.0) / (t.len() + 2) as f32)
        .collect();
    for i in (1..depths.len()).rev() {
        depths.swap(i, rng.below(i as u64 + 1) as usize);
    }
    for (tri, &z) in t.iter().zip(&depths) {
        for &i in tri {
            v[i as usize].z = z;
        }
    }
    let mut r = Rasterizer::new(2).unwrap();
    for (func, clear) in [(DepthFunc::Less, 1.0), (DepthFunc::Greater, 0.0)] {
        let state = RasterState {
            depth_func: func,
            ..RasterState::default()
        };
        let mut base = VisibilityBuffer::new(90, 70, SampleCount::X4).unwrap();
        base.clear(clear);
        r.draw(&mut base, &v, &t, &state);
        for round in 0..5 {
            let mut order: Vec<u32> = (0..t.len() as u32).collect();
            for i in (1..order.len()).rev() {
                order.swap(i, rng.below(i as u64 + 1) as usize);
            }
            let shuffled: Vec<[u32; 3]> = order.iter().map(|&i| t[i as usize]).collect();
            let mut vis = VisibilityBuffer::new(90, 70, SampleCount::X4).unwrap();
            vis.clear(clear);
            r.draw(&mut vis, &v, &shuffled, &state);
            for y in 0..70 {
                for x in 0..90 {
                    for s in 0..4 {
                        let id = vis.id(x, y, s);
                        let original = if id == NO_TRIANGLE {
                            id
                        } else {
                            order[id as usize]
                        };
                        assert_eq!(
                            original,
                            base.id(x, y, s),
                            "{func:?} round {round} ({x}, {y}) {s}"
                        );
                        assert_eq!(vis.depth(x, y, s), base.depth(x, y, s));
                    }
                }
            }
        }
    }
}

/// A scalar model of the z-buffer, straight from the definitions: triangles in order, every
/// covered sample (by the scalar reference), the depth function, the write mask.
fn scalar_model(
    w: u32,
    h: u32,
    n: SampleCount,
    v: &[WindowVertex],
    t: &[[u32; 3]],
    state: &RasterState,
    clear: f32,
) -> (Vec<f32>, Vec<u32>) {
    let len = (w * h) as usize * n.get();
    let (mut depth, mut ids) = (vec![clear; len], vec![NO_TRIANGLE; len]);
    for (id, tri) in t.iter().enumerate() {
        let tv = tri.map(|i| v[i as usize]);
        let Ok(setup) = TriangleSetup::new(
            &tv,
            state.cull,
            state.front_face,
            PixelRect::new(0, 0, w as i32, h as i32),
            n,
        ) else {
            continue;
        };
        for y in 0..h as i32 {
            for x in 0..w as i32 {
                for s in 0..n.get() {
                    if !setup.covers_sample(x, y, s, n) {
                        continue;
                    }
                    let z = state.depth_format.quantize(setup.depth_at(x, y, s, n));
                    let k = (y as usize * w as usize + x as usize) * n.get() + s;
                    if state.depth_func.passes(z, depth[k]) {
                        if state.depth_write {
                            depth[k] = z;
                        }
                        ids[k] = id as u32;
                    }
                }
            }
        }
    }
    (depth, ids)
}

#[test]
fn every_depth_function_write_mask_and_format_matches_the_model() {
    let mut rng = Rng(13);
    let (mut v, t) = random_scene(&mut rng, 60, (40.0, 36.0), &SIZES);
    // Some triangles share one flat depth, so Equal, LessEqual and friends see ties.
    for tri in t.iter().step_by(3) {
        for &i in tri {
            v[i as usize].z = 0.5;
        }
    }
    let funcs = [
        DepthFunc::Never,
        DepthFunc::Less,
        DepthFunc::Equal,
        DepthFunc::LessEqual,
        DepthFunc::Greater,
        DepthFunc::NotEqual,
        DepthFunc::GreaterEqual,
        DepthFunc::Always,
    ];
    let mut r = Rasterizer::new(2).unwrap();
    for n in [SampleCount::X1, SampleCount::X4] {
        for func in funcs {
            for write in [true, false] {
                for format in [DepthFormat::Float32, DepthFormat::Unorm24] {
                    let state = RasterState {
                        depth_func: func,
                        depth_write: write,
                        depth_format: format,
                        ..RasterState::default()
                    };
                    // Clear to 0.5 (quantized for unorm) so Equal and the greater-family pass.
                    let clear = format.quantize(0.5);
                    let mut vis = VisibilityBuffer::new(40, 36, n).unwrap();
                    vis.clear(clear);
                    r.draw(&mut vis, &v, &t, &state);
                    let (depth, ids) = scalar_model(40, 36, n, &v, &t, &state, clear);
                    let what = format!("{n:?} {func:?} write {write} {format:?}");
                    let mut hits = 0;
                    for y in 0..36 {
                        for x in 0..40 {
                            for s in 0..n.get() {
                                let k = (y as usize * 40 + x as usize) * n.get() + s;
                                assert_eq!(vis.id(x, y, s), ids[k], "{what} ({x}, {y}) {s}");
                                assert_eq!(
                                    vis.depth(x, y, s).to_bits(),
                                    depth[k].to_bits(),
                                    "{what}"
                                );
                                hits += usize::from(ids[k] != NO_TRIANGLE);
                            }
                        }
                    }
                    // The test must see something, except where nothing can pass.
                    assert_eq!(hits == 0, func == DepthFunc::Never, "{what}: {hits} hits");
                }
            }
        }
    }
}

/// With the write mask off, the depth buffer keeps its clear value and every triangle passes
/// against it, so the last one drawn wins even when it is the farthest.
#[test]
fn write_mask_off_keeps_the_clear_depth() {
    let tri =
        |z| [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0));
    let v = [tri(0.2), tri(0.7)].concat();
    let mut vis = VisibilityBuffer::new(8, 8, SampleCount::X1).unwrap();
    let state = RasterState {
        depth_write: false,
        ..RasterState::default()
    };
    Rasterizer::new(1)
        .unwrap()
        .draw(&mut vis, &v, &[[0, 1, 2], [3, 4, 5]], &state);
    assert_eq!((vis.id(1, 1, 0), vis.depth(1, 1, 0)), (1, 1.0));
}

/// Reversed depth: cleared to 0, Greater keeps the largest z (the nearest under near -> 1).
#[test]
fn reversed_depth_keeps_the_largest() {
    let tri =
        |z| [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0));
    let v = [tri(0.9), tri(0.3), tri(0.6)].concat();
    let mut vis = VisibilityBuffer::new(8, 8, SampleCount::X2).unwrap();
    vis.clear(DepthFunc::Greater.far_value());
    let state = RasterState {
        depth_func: DepthFunc::Greater,
        ..RasterState::default()
    };
    let mut r = Rasterizer::new(1).unwrap();
    r.draw(&mut vis, &v, &[[3, 4, 5], [0, 1, 2], [6, 7, 8]], &state);
    assert_eq!((vis.id(0, 0, 1), vis.depth(0, 0, 1)), (1, 0.9));
}

/// Unorm24 cannot tell depths apart that are closer than 2^-24: two surfaces one f32 ulp apart
/// at 0.5 tie, so under Less the first drawn wins even when it is the farther; f32 depth keeps
/// the nearer.
#[test]
fn unorm24_ties_where_float_separates() {
    let near = 0.5f32;
    let far = f32::from_bits(near.to_bits() + 1);
    let tri =
        |z| [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0));
    let v = [tri(far), tri(near)].concat();
    let mut r = Rasterizer::new(1).unwrap();
    for (format, winner) in [(DepthFormat::Float32, 1), (DepthFormat::Unorm24, 0)] {
        let mut vis = VisibilityBuffer::new(8, 8, SampleCount::X1).unwrap();
        vis.clear(format.quantize(1.0));
        let state = RasterState {
            depth_format: format,
            ..RasterState::default()
        };
        r.draw(&mut vis, &v, &[[0, 1, 2], [3, 4, 5]], &state);
        assert_eq!(vis.id(1, 1, 0), winner, "{format:?}");
    }
    assert_eq!(
        DepthFormat::Unorm24.quantize(near),
        DepthFormat::Unorm24.quantize(far)
    );
}

// ---- The painter's algorithm and the cyclic overlap ----

/// Three bars along the sides of a triangle, each crossing the next: bar k runs from beyond
/// corner k (depth 0.2, near) to beyond corner k+1 (depth 0.8, far), so at corner k bar k is in
/// front of bar k-1: 1 over 0, 2 over 1, 0 over 2. Each bar is a quad of two triangles.
fn three_bars() -> (Vec<WindowVertex>, Vec<[u32; 3]>) {
    let c = (32.0f32, 34.0f32);
    let corner = |k: usize| {
        let a = std::f32::consts::TAU * k as f32 / 3.0 - std::f32::consts::FRAC_PI_2;
        (c.0 + 22.0 * a.cos(), c.1 + 22.0 * a.sin())
    };
    let mut verts = Vec::new();
    let mut tris = Vec::new();
    for k in 0..3 {
        let (p, q) = (corner(k), corner((k + 1) % 3));
        let len = ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt();
        let (dx, dy) = ((q.0 - p.0) / len, (q.1 - p.1) / len);
        let (nx, ny) = (-dy * 2.5, dx * 2.5);
        let s = (p.0 - 8.0 * dx, p.1 - 8.0 * dy);
        let e = (q.0 + 8.0 * dx, q.1 + 8.0 * dy);
        let first = verts.len() as u32;
        verts.push(WindowVertex::new(s.0 + nx, s.1 + ny, 0.2, 1.0));
        verts.push(WindowVertex::new(s.0 - nx, s.1 - ny, 0.2, 1.0));
        verts.push(WindowVertex::new(e.0 - nx, e.1 - ny, 0.8, 1.0));
        verts.push(WindowVertex::new(e.0 + nx, e.1 + ny, 0.8, 1.0));
        tris.push([first, first + 1, first + 2]);
        tris.push([first, first + 2, first + 3]);
    }
    (verts, tris)
}

/// The true nearest triangle per sample, by the scalar reference and exact depths.
fn nearest(v: &[WindowVertex], t: &[[u32; 3]], n: SampleCount) -> Vec<u32> {
    let setups: Vec<_> = t
        .iter()
        .map(|tri| {
            TriangleSetup::new(
                &tri.map(|i| v[i as usize]),
                CullMode::None,
                FrontFace::CounterClockwise,
                PixelRect::new(0, 0, 64, 64),
                n,
            )
            .ok()
        })
        .collect();
    let mut out = Vec::new();
    for y in 0..64 {
        for x in 0..64 {
            for s in 0..n.get() {
                let mut best = (f32::INFINITY, NO_TRIANGLE);
                for (i, st) in setups.iter().enumerate() {
                    if let Some(st) = st.filter(|st| st.covers_sample(x, y, s, n)) {
                        let z = st.depth_at(x, y, s, n);
                        assert_ne!(
                            z, best.0,
                            "a depth tie at ({x}, {y}): the scene is ambiguous"
                        );
                        if z < best.0 {
                            best = (z, i as u32);
                        }
                    }
                }
                out.push(best.1);
            }
        }
    }
    out
}

fn wrong_samples(vis: &VisibilityBuffer, truth: &[u32], map: impl Fn(u32) -> u32) -> usize {
    let n = vis.samples().get();
    let mut wrong = 0;
    for y in 0..64 {
        for x in 0..64 {
            for s in 0..n {
                let k = (y as usize * 64 + x as usize) * n + s;
                wrong += usize::from(map(vis.id(x, y, s)) != truth[k]);
            }
        }
    }
    wrong
}

#[test]
fn cyclic_overlap_defeats_the_painter_not_the_z_buffer() {
    let (v, t) = three_bars();
    let n = SampleCount::X4;
    let truth = nearest(&v, &t, n);
    let mut r = Rasterizer::new(1).unwrap();

    // The z-buffer: right at every sample.
    let mut vis = VisibilityBuffer::new(64, 64, n).unwrap();
    r.draw(&mut vis, &v, &t, &RasterState::default());
    assert_eq!(wrong_samples(&vis, &truth, |id| id), 0);

    // The painter with either sort key: wrong somewhere.
    for key in [SortKey::Centroid, SortKey::Farthest] {
        let mut vis = VisibilityBuffer::new(64, 64, n).unwrap();
        let d = draw_painter(&mut r, &mut vis, &v, &t, &RasterState::default(), key);
        let wrong = wrong_samples(&vis, &truth, |id| d.original(id));
        assert!(wrong > 20, "{key:?}: painter wrong at only {wrong} samples");
    }

    // And every order of the three bars is wrong somewhere: the overlap is cyclic, so no sort
    // can fix it (a painter must split the bars).
    let always = RasterState {
        depth_func: DepthFunc::Always,
        ..RasterState::default()
    };
    for order in [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ] {
        let seq: Vec<u32> = order.iter().flat_map(|&b| [2 * b, 2 * b + 1]).collect();
        let tris: Vec<[u32; 3]> = seq.iter().map(|&i| t[i as usize]).collect();
        let mut vis = VisibilityBuffer::new(64, 64, n).unwrap();
        r.draw(&mut vis, &v, &tris, &always);
        let wrong = wrong_samples(&vis, &truth, |id| {
            if id == NO_TRIANGLE {
                id
            } else {
                seq[id as usize]
            }
        });
        assert!(
            wrong > 20,
            "bar order {order:?}: wrong at only {wrong} samples"
        );
    }
}

/// Where there is no cycle (layered, disjoint depth ranges), the painter equals the z-buffer.
#[test]
fn painter_is_right_on_layered_scenes() {
    let mut rng = Rng(14);
    let (mut v, t) = random_scene(&mut rng, 200, (64.0, 64.0), &SIZES);
    for (k, tri) in t.iter().enumerate() {
        let z = (k as f32 * 7.0 % 200.0 + 1.0) / 202.0;
        for &i in tri {
            v[i as usize].z = z;
        }
    }
    let n = SampleCount::X2;
    let mut r = Rasterizer::new(2).unwrap();
    let mut zbuf = VisibilityBuffer::new(64, 64, n).unwrap();
    r.draw(&mut zbuf, &v, &t, &RasterState::default());
    let mut painted = VisibilityBuffer::new(64, 64, n).unwrap();
    let d = draw_painter(
        &mut r,
        &mut painted,
        &v,
        &t,
        &RasterState::default(),
        SortKey::Centroid,
    );
    assert_eq!(d.order, back_to_front(&v, &t, SortKey::Centroid));
    for y in 0..64 {
        for x in 0..64 {
            for s in 0..n.get() {
                assert_eq!(
                    d.original(painted.id(x, y, s)),
                    zbuf.id(x, y, s),
                    "({x}, {y}) {s}"
                );
            }
        }
    }
}
