//! Nanoseconds per shaded fragment: the one-fragment API against the batch API (4, 8 and 16
//! lanes), with 1 and 4 point lights, and the benchmark scene's kernel.
//!
//! Inputs (4096 fragments on the visible half of a unit sphere, in structure-of-arrays
//! chunks) are prepared outside the timed loop; every result is written to an output buffer,
//! as a renderer would. Criterion reports elements per second; ns per fragment = 1e9 / that.
//! Figures and the machine are in the crate README.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nyquist_shade::glam::Vec3;
use nyquist_shade::{
    Fragment, Fragments, Light, LightSet, Material, PointBlinnPhong, Vec3Soa, shade, shade_batch,
};

const COUNT: usize = 4096;

/// Points on the eye-facing hemisphere of the unit sphere (normal = position, slightly
/// non-unit as interpolated normals are), and an albedo varying across them.
fn fragments() -> Vec<(Vec3, Vec3, Vec3)> {
    (0..COUNT)
        .map(|i| {
            let t = i as f32 / COUNT as f32;
            let phi = t * 97.0 * std::f32::consts::TAU;
            let z = 1.0 - t;
            let r = (1.0 - z * z).sqrt();
            let p = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            (p, p * 0.999, Vec3::new(0.9, 0.45 + 0.1 * t, 0.15))
        })
        .collect()
}

fn chunks<const N: usize>(frags: &[(Vec3, Vec3, Vec3)]) -> Vec<[Vec3Soa<N>; 3]> {
    frags
        .chunks_exact(N)
        .map(|c| {
            [
                Vec3Soa::from_fn(|i| c[i].0),
                Vec3Soa::from_fn(|i| c[i].1),
                Vec3Soa::from_fn(|i| c[i].2),
            ]
        })
        .collect()
}

fn lights(count: usize) -> LightSet {
    let mut lights = vec![Light::ambient(Vec3::splat(0.08)).unwrap()];
    let positions = [
        Vec3::new(2.0, 2.0, 3.0),
        Vec3::new(-3.0, 1.0, 2.0),
        Vec3::new(0.0, -3.0, 2.5),
        Vec3::new(1.0, 4.0, -1.0),
    ];
    for p in positions.iter().take(count) {
        lights.push(Light::point(*p, Vec3::splat(10.0)).unwrap());
    }
    LightSet::new(&lights)
}

/// Times `shade_batch` on `N`-lane chunks, ka and kd per fragment (the scene's albedo).
fn bench_model_batch<const N: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    frags: &[(Vec3, Vec3, Vec3)],
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
) {
    let input = chunks::<N>(frags);
    let mut out = vec![Vec3Soa::<N>::splat(Vec3::ZERO); input.len()];
    group.bench_function(BenchmarkId::new("batch", N), |b| {
        b.iter(|| {
            for (o, [p, n, a]) in out.iter_mut().zip(&input) {
                let f = Fragments {
                    ka: Some(*a),
                    kd: Some(*a),
                    ..Fragments::new(*p, *n)
                };
                *o = shade_batch(material, lights, eye, &f);
            }
            black_box(&mut out);
        });
    });
}

/// Times the benchmark scene's kernel on `N`-lane chunks.
fn bench_kernel_batch<const N: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    frags: &[(Vec3, Vec3, Vec3)],
    kernel: &PointBlinnPhong,
) {
    let input = chunks::<N>(frags);
    let mut out = vec![Vec3Soa::<N>::splat(Vec3::ZERO); input.len()];
    group.bench_function(BenchmarkId::new("batch", N), |b| {
        b.iter(|| {
            for (o, [p, n, a]) in out.iter_mut().zip(&input) {
                *o = kernel.shade(p, n, a);
            }
            black_box(&mut out);
        });
    });
}

fn bench_model(c: &mut Criterion) {
    let frags = fragments();
    let material =
        Material::new(Vec3::ONE, Vec3::ONE, Vec3::splat(0.6), 150.0).expect("valid material");
    let eye = Vec3::new(0.0, 0.0, 2.730_950_6);

    for light_count in [1usize, 4] {
        let lights = lights(light_count);
        let mut group = c.benchmark_group(format!("model, {light_count} light(s)"));
        group.throughput(Throughput::Elements(COUNT as u64));
        let mut out = vec![Vec3::ZERO; COUNT];
        group.bench_function("scalar", |b| {
            b.iter(|| {
                for (o, &(position, normal, albedo)) in out.iter_mut().zip(&frags) {
                    let m = material.with_ambient(albedo).with_diffuse(albedo);
                    *o = shade(&m, &lights, eye, Fragment { position, normal });
                }
                black_box(&mut out);
            });
        });
        bench_model_batch::<4>(&mut group, &frags, &material, &lights, eye);
        bench_model_batch::<8>(&mut group, &frags, &material, &lights, eye);
        bench_model_batch::<16>(&mut group, &frags, &material, &lights, eye);
        group.finish();
    }
}

fn bench_kernel(c: &mut Criterion) {
    let frags = fragments();
    let kernel = PointBlinnPhong::benchmark_scene();
    let mut group = c.benchmark_group("benchmark-scene kernel, 1 light");
    group.throughput(Throughput::Elements(COUNT as u64));
    let mut out = vec![Vec3::ZERO; COUNT];
    group.bench_function("scalar", |b| {
        b.iter(|| {
            for (o, &(p, n, a)) in out.iter_mut().zip(&frags) {
                *o = kernel.shade_one(p, n, a);
            }
            black_box(&mut out);
        });
    });
    bench_kernel_batch::<4>(&mut group, &frags, &kernel);
    bench_kernel_batch::<8>(&mut group, &frags, &kernel);
    bench_kernel_batch::<16>(&mut group, &frags, &kernel);
    group.finish();
}

criterion_group!(benches, bench_model, bench_kernel);
criterion_main!(benches);
