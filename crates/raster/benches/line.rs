//! Criterion benches of nyquist-raster's lines, inputs prepared outside the timed loops: lines
//! per second for short (8 px) and long (1000 px, partly outside the target) lines at random
//! places and directions on a 1920 x 1080 target, by the subpixel rule (`draw_lines`, with
//! depth), the course's Bresenham (`bresenham_clipped`) and Xiaolin Wu's coverage (`wu_line`).
//! Each pixel goes into a running checksum rather than a frame buffer, so the figures are the
//! lines' own cost: a 2 MB buffer written at random rows costs a cache miss per pixel of a steep
//! line, and Wu's read-modify-write exposes it (about 25 ns a pixel here).
//!
//! Run: `cargo bench -p nyquist-raster --bench line -- --warm-up-time 1 --measurement-time 3`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nyquist_raster::PixelRect;
use nyquist_raster::line::{bresenham_clipped, draw_lines, wu_line};
use std::hint::black_box;

mod common;
use common::Lcg;

const W: usize = 1920;
const H: usize = 1080;
const LINES: usize = 4096;

/// `LINES` lines of length `len` pixels from random points of the target, random directions.
fn lines(len: f32) -> Vec<[[f32; 3]; 2]> {
    let mut rng = Lcg(11);
    (0..LINES)
        .map(|_| {
            let (x, y) = (rng.unit() * W as f32, rng.unit() * H as f32);
            let a = rng.unit() * std::f32::consts::TAU;
            [
                [x, y, rng.unit()],
                [x + len * a.cos(), y + len * a.sin(), rng.unit()],
            ]
        })
        .collect()
}

fn bench_lines(c: &mut Criterion) {
    let rect = PixelRect::new(0, 0, W as i32, H as i32);
    let mut g = c.benchmark_group("lines");
    g.throughput(Throughput::Elements(LINES as u64));
    for (name, len) in [("short_8px", 8.0), ("long_1000px", 1000.0)] {
        let input = lines(len);
        g.bench_with_input(BenchmarkId::new("subpixel", name), &input, |b, input| {
            b.iter(|| {
                let mut sum = 0u32;
                let stats = draw_lines(input.iter().copied(), rect, |p| {
                    sum = sum.wrapping_add((p.x ^ p.y) as u32 ^ p.depth.to_bits());
                });
                black_box((stats, sum))
            });
        });
        let ints: Vec<[(i32, i32); 2]> = input
            .iter()
            .map(|l| l.map(|p| (p[0].floor() as i32, p[1].floor() as i32)))
            .collect();
        g.bench_with_input(BenchmarkId::new("bresenham", name), &ints, |b, ints| {
            b.iter(|| {
                let mut sum = 0u32;
                for &[p0, p1] in ints {
                    for (x, y) in bresenham_clipped(p0, p1, rect) {
                        sum = sum.wrapping_add((x ^ y) as u32);
                    }
                }
                black_box(sum)
            });
        });
        g.bench_with_input(BenchmarkId::new("wu", name), &input, |b, input| {
            b.iter(|| {
                let mut sum = 0u32;
                for l in input {
                    let line = wu_line([l[0][0], l[0][1]], [l[1][0], l[1][1]], rect);
                    for p in line.into_iter().flatten() {
                        sum = sum.wrapping_add((p.x ^ p.y) as u32 ^ p.coverage.to_bits());
                    }
                }
                black_box(sum)
            });
        });
        // Pixels per line inside the target, for turning lines/s into pixels/s.
        let mut pixels = 0;
        draw_lines(input.iter().copied(), rect, |_| pixels += 1);
        println!(
            "{name}: {:.1} pixels per line inside the target",
            pixels as f64 / LINES as f64
        );
    }
    g.finish();
}

criterion_group!(benches, bench_lines);
criterion_main!(benches);
