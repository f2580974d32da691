//! Cost per sample of each filter, on a 1024x1024 RGBA8 checker, with positions and
//! footprints prepared outside the timed loop (a minifying perspective-like mix).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nyquist_texture::fast::{MipChain8, benchmark_checker};
use nyquist_texture::glam::Vec2;
use nyquist_texture::{Cubic, Derivatives, MipFilter, Sampler, Texture2D, VAxis};
use std::hint::black_box;

const N: usize = 4096;

/// Screen-coherent inputs, as a rasterizer produces them: a 64 x 64 pixel tile in 2x2 quads
/// (quad-major order: top-left, top-right, bottom-left, bottom-right), mapped to uv by a rotated,
/// slightly anisotropic affine map of about 1.5 texels per pixel.
fn inputs() -> Vec<(Vec2, Derivatives)> {
    let (dx, dy) = (Vec2::new(1.3, 0.45) / 1024.0, Vec2::new(-0.4, 1.7) / 1024.0);
    let d = Derivatives::from_vectors(dx, dy);
    let origin = Vec2::new(0.3, 0.6);
    let mut out = Vec::with_capacity(N);
    for qy in 0..32 {
        for qx in 0..32 {
            for (ox, oy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let (x, y) = ((2 * qx + ox) as f32 + 0.5, (2 * qy + oy) as f32 + 0.5);
                out.push((origin + dx * x + dy * y, d));
            }
        }
    }
    out
}

/// Random positions all over the texture (cache-hostile), footprints of 0.5 to 16 texels with
/// anisotropy up to 8: the general filters' workload.
fn random_inputs() -> Vec<(Vec2, Derivatives)> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..N)
        .map(|_| {
            let uv = Vec2::new(next(), next());
            let scale = (0.5 + 15.5 * next()) / 1024.0;
            let d = Derivatives {
                dudx: scale,
                dvdx: 0.1 * scale,
                dudy: 0.0,
                dvdy: scale / (1.0 + 7.0 * next()),
            };
            (uv, d)
        })
        .collect()
}

fn bench_general(c: &mut Criterion) {
    let tex = Texture2D::with_mip_filter(benchmark_checker(), MipFilter::Box8Rounded).unwrap();
    tex.build_mips();
    tex.ripmap();
    tex.summed_area_table();
    let data = random_inputs();
    let mut group = c.benchmark_group("filter");
    group.throughput(Throughput::Elements(N as u64));
    let samplers = [
        ("nearest", Sampler::nearest()),
        ("bilinear", Sampler::bilinear()),
        ("bicubic", Sampler::bicubic(Cubic::CatmullRom)),
        ("nearest_mip", Sampler::nearest_mip()),
        ("trilinear", Sampler::trilinear()),
        ("ripmap", Sampler::ripmap()),
        ("sat", Sampler::summed_area()),
        ("aniso2", Sampler::anisotropic(2.0)),
        ("aniso4", Sampler::anisotropic(4.0)),
        ("aniso8", Sampler::anisotropic(8.0)),
        ("aniso16", Sampler::anisotropic(16.0)),
        ("ewa", Sampler::ewa()),
    ];
    for (name, sampler) in samplers {
        let sampler = Sampler {
            v_axis: VAxis::Down,
            ..sampler
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0f32;
                for (uv, d) in &data {
                    acc += tex.sample(&sampler, *uv, *d).x;
                }
                black_box(acc)
            });
        });
    }
    group.finish();
}

fn bench_fast(c: &mut Criterion) {
    let chain = MipChain8::new(&benchmark_checker()).unwrap();
    let data = inputs();
    let lambdas: Vec<f32> = data
        .iter()
        .map(|(_, d)| chain.lambda(d.dudx, d.dvdx, d.dudy, d.dvdy))
        .collect();
    let mut group = c.benchmark_group("fast");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("trilinear_one", |b| {
        b.iter(|| {
            let mut acc = 0.0f32;
            for ((uv, _), &l) in data.iter().zip(&lambdas) {
                acc += chain.sample_trilinear(uv.x, uv.y, l)[0];
            }
            black_box(acc)
        });
    });
    let random = random_inputs();
    group.bench_function("trilinear_one_random", |b| {
        b.iter(|| {
            let mut acc = 0.0f32;
            for (uv, d) in &random {
                acc += chain.sample_trilinear(
                    uv.x,
                    uv.y,
                    chain.lambda(d.dudx, d.dvdx, d.dudy, d.dvdy),
                )[0];
            }
            black_box(acc)
        });
    });
    group.bench_function("trilinear_quad", |b| {
        b.iter(|| {
            let mut acc = 0.0f32;
            for (chunk, l) in data.chunks_exact(4).zip(lambdas.chunks_exact(4)) {
                let u = [chunk[0].0.x, chunk[1].0.x, chunk[2].0.x, chunk[3].0.x];
                let v = [chunk[0].0.y, chunk[1].0.y, chunk[2].0.y, chunk[3].0.y];
                let q = chain.sample_quad(u, v, l[0]);
                acc += q[0][0] + q[1][1] + q[2][2] + q[3][0];
            }
            black_box(acc)
        });
    });
    group.finish();
}

criterion_group!(benches, bench_fast, bench_general);
criterion_main!(benches);
