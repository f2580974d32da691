//! Transforming 1M points: `Affine3A` against `Mat4`, array-of-structs against structure-of-arrays,
//! and composing chains of transforms. Inputs are prepared outside the timed loops; the output
//! buffers are reused, so the loops measure arithmetic and memory traffic only.
//!
//! `cargo bench -p nyquist-math --bench transform -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use nyquist_math::batch::{Points3, Points4};
use nyquist_math::glam::{Affine3A, Mat4, Vec3, Vec3A, Vec4};
use nyquist_math::{DepthRange, affine3, look_at, perspective};

const POINTS: usize = 1_000_000;

/// A cache-resident batch (16K points: 192 KiB in, 192 KiB out, inside L2), where arithmetic
/// rather than memory bandwidth decides.
const CACHED_POINTS: usize = 16_384;

/// Deterministic points in [-1, 1]^3 (a small LCG: no dependency, same input every run).
fn points() -> Vec<Vec3> {
    points_n(POINTS)
}

fn points_n(n: usize) -> Vec<Vec3> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    (0..n).map(|_| Vec3::new(next(), next(), next())).collect()
}

fn model_view() -> Affine3A {
    let model = affine3::uniform_scale(2.5) * affine3::rotation_y(140f32.to_radians());
    look_at(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y) * model
}

fn bench_points(c: &mut Criterion) {
    bench_points_n(c, "transform_1M_points", POINTS);
    bench_points_n(c, "transform_16K_points_in_cache", CACHED_POINTS);
}

fn bench_points_n(c: &mut Criterion, name: &str, n: usize) {
    let input = points_n(n);
    let input_a: Vec<Vec3A> = input.iter().map(|&p| Vec3A::from(p)).collect();
    let soa = Points3::from_points(&input);
    let affine = model_view();
    let affine_mat4 = Mat4::from(affine);
    let mvp = perspective(45f32.to_radians(), 1.0, 0.1, 50.0, DepthRange::ZeroToOne) * affine_mat4;

    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(n as u64));

    let mut out3 = vec![Vec3::ZERO; n];
    group.bench_function("aos_affine3a_vec3", |b| {
        b.iter(|| {
            for (o, p) in out3.iter_mut().zip(&input) {
                *o = affine.transform_point3(*p);
            }
            black_box(&out3);
        });
    });
    let mut out3a = vec![Vec3A::ZERO; n];
    group.bench_function("aos_affine3a_vec3a", |b| {
        b.iter(|| {
            for (o, p) in out3a.iter_mut().zip(&input_a) {
                *o = affine.transform_point3a(*p);
            }
            black_box(&out3a);
        });
    });
    group.bench_function("aos_mat4_affine_vec3", |b| {
        b.iter(|| {
            for (o, p) in out3.iter_mut().zip(&input) {
                *o = affine_mat4.transform_point3(*p);
            }
            black_box(&out3);
        });
    });
    let mut out4 = vec![Vec4::ZERO; n];
    group.bench_function("aos_mat4_clip_vec4", |b| {
        b.iter(|| {
            for (o, p) in out4.iter_mut().zip(&input) {
                *o = mvp * p.extend(1.0);
            }
            black_box(&out4);
        });
    });
    let mut soa_out = Points3::zeros(n);
    group.bench_function("soa_affine3a", |b| {
        b.iter(|| {
            soa.transform_affine(&affine, &mut soa_out);
            black_box(&soa_out);
        });
    });
    let mut clip = Points4::default();
    soa.transform_projective(&mvp, &mut clip);
    group.bench_function("soa_mat4_clip", |b| {
        b.iter(|| {
            soa.transform_projective(&mvp, &mut clip);
            black_box(&clip);
        });
    });
    group.finish();
}

/// Eight transforms: the chain a scene graph would build for one object.
fn chain() -> Vec<Affine3A> {
    vec![
        affine3::translation(Vec3::new(0.0, 0.0, -10.0)),
        affine3::rotation_x(0.35),
        affine3::rotation_y(-0.6),
        affine3::translation(Vec3::new(1.0, 2.0, 3.0)),
        affine3::rotation_axis(Vec3::new(1.0, 1.0, 0.0), 0.3).expect("nonzero axis"),
        affine3::scale(Vec3::new(2.0, 1.0, 0.5)),
        affine3::rotation_z(1.2),
        affine3::uniform_scale(2.5),
    ]
}

fn bench_compose(c: &mut Criterion) {
    let chain = chain();
    let chain4: Vec<Mat4> = chain.iter().map(|&m| Mat4::from(m)).collect();
    let mut group = c.benchmark_group("compose_chain_of_8");
    group.bench_function("affine3a", |b| {
        b.iter(|| black_box(affine3::compose(black_box(&chain))));
    });
    group.bench_function("mat4", |b| {
        b.iter(|| {
            black_box(
                black_box(&chain4)
                    .iter()
                    .fold(Mat4::IDENTITY, |acc, m| acc * *m),
            )
        });
    });
    group.finish();

    // Applying the chain point by point against composing once and applying the product.
    let input = points();
    let mut group = c.benchmark_group("apply_chain_of_8_to_1M_points");
    group.throughput(Throughput::Elements(POINTS as u64));
    group.bench_function("each_transform_per_point", |b| {
        b.iter_batched_ref(
            || input.clone(),
            |pts| {
                for p in pts.iter_mut() {
                    for m in chain.iter().rev() {
                        *p = m.transform_point3(*p);
                    }
                }
                black_box(&pts);
            },
            BatchSize::LargeInput,
        );
    });
    let mut out = vec![Vec3::ZERO; POINTS];
    group.bench_function("composed_once", |b| {
        b.iter(|| {
            let m = affine3::compose(&chain);
            for (o, p) in out.iter_mut().zip(&input) {
                *o = m.transform_point3(*p);
            }
            black_box(&out);
        });
    });
    group.finish();
}

criterion_group!(benches, bench_points, bench_compose);
criterion_main!(benches);
