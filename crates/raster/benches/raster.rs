//! Criterion benches of nyquist-raster, inputs prepared outside the timed loops:
//! - `triangles`: triangles per second for small (12.5 px), medium (~1000 px) and large
//!   (~500,000 px, clipped to the target) triangles at 1920 x 1080, 1x, depth test on;
//! - `samples`: samples per second for a full-screen tessellated grid at 1x, 4x and 8x;
//! - `bandwidth`: clearing the visibility buffer and resolving 4x samples at 1920 x 1080,
//!   against a plain fill and a plain copy of the same bytes (the machine's bandwidth);
//! - `aa_modes`: the time half of the speed-against-error table (draw, shade every sample,
//!   resolve) on the scenes of `tests/speed_vs_error.rs`.
//!
//! Run: `cargo bench -p nyquist-raster --bench raster -- --warm-up-time 1 --measurement-time 3`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nyquist_raster::reference::FlatScene;
use nyquist_raster::resolve::{ResolveFilter, SampleImage, resolve, shade_ssaa};
use nyquist_raster::*;
use std::hint::black_box;

mod common;
use common::Lcg;

const W: u32 = 1920;
const H: u32 = 1080;

/// `count` right triangles with legs `leg` pixels (area leg^2 / 2), at random places, random
/// orientation of the legs, random constant depths.
fn scattered(count: usize, leg: f32) -> (Vec<WindowVertex>, Vec<[u32; 3]>) {
    let mut rng = Lcg(7);
    let mut v = Vec::with_capacity(count * 3);
    let mut t = Vec::with_capacity(count);
    for i in 0..count {
        let x = rng.unit() * (W as f32 - leg);
        let y = rng.unit() * (H as f32 - leg);
        let z = rng.unit();
        let first = (3 * i) as u32;
        let (sx, sy) = if i % 2 == 0 { (leg, leg) } else { (-leg, leg) };
        let x = if sx < 0.0 { x + leg } else { x };
        v.push(WindowVertex::new(x, y, z, 1.0));
        v.push(WindowVertex::new(x + sx, y, z, 1.0));
        v.push(WindowVertex::new(x, y + sy, z, 1.0));
        t.push([first, first + 1, first + 2]);
    }
    (v, t)
}

/// A `W` x `H` grid of `cell`-pixel squares, two triangles each, covering the target once.
fn grid(cell: f32) -> (Vec<WindowVertex>, Vec<[u32; 3]>) {
    let (cols, rows) = (
        (W as f32 / cell).ceil() as u32,
        (H as f32 / cell).ceil() as u32,
    );
    let mut v = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            v.push(WindowVertex::new(
                i as f32 * cell,
                j as f32 * cell,
                0.5,
                1.0,
            ));
        }
    }
    let at = |i: u32, j: u32| j * (cols + 1) + i;
    let mut t = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    (v, t)
}

fn triangles(c: &mut Criterion) {
    let mut g = c.benchmark_group("triangles");
    for threads in [1, 2] {
        let mut r = Rasterizer::new(threads).unwrap();
        let mut vis = VisibilityBuffer::new(W, H, SampleCount::X1).unwrap();
        for (name, count, leg) in [
            ("small_12px", 100_000, 5.0),
            ("medium_1000px", 4_000, 44.7),
            ("large_500kpx", 20, 1000.0),
        ] {
            let (v, t) = scattered(count, leg);
            g.throughput(Throughput::Elements(count as u64));
            g.bench_function(BenchmarkId::new(name, format!("{threads}t")), |b| {
                b.iter(|| {
                    vis.clear(1.0);
                    black_box(r.draw(&mut vis, &v, &t, &RasterState::default()))
                });
            });
        }
    }
    g.finish();
}

fn samples(c: &mut Criterion) {
    let mut g = c.benchmark_group("samples");
    let (v, t) = grid(24.0);
    let mut r = Rasterizer::new(1).unwrap();
    for n in [SampleCount::X1, SampleCount::X4, SampleCount::X8] {
        let mut vis = VisibilityBuffer::new(W, H, n).unwrap();
        g.throughput(Throughput::Elements(u64::from(W * H) * n.get() as u64));
        g.bench_function(
            BenchmarkId::new("grid_24px_1t", format!("{}x", n.get())),
            |b| {
                b.iter(|| {
                    vis.clear(1.0);
                    black_box(r.draw(&mut vis, &v, &t, &RasterState::default()))
                });
            },
        );
    }
    g.finish();
}

fn bandwidth(c: &mut Criterion) {
    let mut g = c.benchmark_group("bandwidth");
    for n in [SampleCount::X1, SampleCount::X4] {
        let mut vis = VisibilityBuffer::new(W, H, n).unwrap();
        let bytes = vis.memory_bytes();
        g.throughput(Throughput::Bytes(bytes as u64));
        g.bench_function(BenchmarkId::new("clear", format!("{}x", n.get())), |b| {
            b.iter(|| vis.clear(black_box(1.0)));
        });
        // The same bytes with a plain fill: what the memory system allows.
        let mut plain = vec![0u32; bytes / 4];
        g.bench_function(BenchmarkId::new("memset", format!("{}x", n.get())), |b| {
            b.iter(|| plain.fill(black_box(0x3f80_0000)));
        });
    }
    // Resolve 4x linear RGB (f32) to pixels: reads 4 samples x 12 bytes and writes 12 per pixel.
    let img = SampleImage::new(W, H, SampleCount::X4, [0.25, 0.5, 0.75]);
    let read = img.data().len() * 12;
    let written = (W * H) as usize * 12;
    g.throughput(Throughput::Bytes((read + written) as u64));
    g.bench_function("resolve_box_4x", |b| {
        b.iter(|| black_box(resolve(black_box(&img), ResolveFilter::Box)));
    });
    g.bench_function("resolve_tent_4x", |b| {
        b.iter(|| black_box(resolve(black_box(&img), ResolveFilter::Tent)));
    });
    // A plain copy moving the same number of bytes (half read, half written).
    let src = vec![1u8; (read + written) / 2];
    let mut dst = vec![0u8; (read + written) / 2];
    g.bench_function("memcpy", |b| {
        b.iter(|| dst.copy_from_slice(black_box(&src)));
    });
    g.finish();
}

fn aa_modes(c: &mut Criterion) {
    let mut g = c.benchmark_group("aa_modes");
    let scenes = [
        ("slivers", FlatScene::slivers(128, 128, 40)),
        ("fan", FlatScene::fan(128, 128, 64)),
        ("checkerboard", FlatScene::checkerboard(128, 128, 5.3, 0.37)),
    ];
    let mut modes: Vec<(SampleCount, ResolveFilter)> = [1, 2, 4, 8, 16]
        .map(|n| (SampleCount::new(n).unwrap(), ResolveFilter::Box))
        .to_vec();
    for filter in [ResolveFilter::Tent, ResolveFilter::MitchellNetravali] {
        modes.push((SampleCount::X4, filter));
        modes.push((SampleCount::X16, filter));
    }
    let mut r = Rasterizer::new(1).unwrap();
    for (name, scene) in &scenes {
        for &(n, filter) in &modes {
            let mut vis = VisibilityBuffer::new(scene.width, scene.height, n).unwrap();
            let id = BenchmarkId::new(*name, format!("{}x_{filter:?}", n.get()));
            g.bench_function(id, |b| {
                b.iter(|| {
                    vis.clear(1.0);
                    r.draw(
                        &mut vis,
                        &scene.vertices,
                        &scene.triangles,
                        &RasterState::default(),
                    );
                    let bg = scene.background;
                    let shaded =
                        shade_ssaa(&vis, [bg; 3], |id, _, _| [scene.values[id as usize]; 3]);
                    black_box(resolve(&shaded.image, filter))
                });
            });
        }
    }
    g.finish();
}

criterion_group!(benches, triangles, samples, bandwidth, aa_modes);
criterion_main!(benches);
