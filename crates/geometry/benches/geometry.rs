//! Micro-benches of nyquist-geometry: barycentrics per point, clipping throughput, vertex normals
//! of a 1M-triangle mesh, tessellation. Inputs are prepared outside the timed loops.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nyquist_geometry::Mesh;
use nyquist_geometry::barycentric::{barycentric_area, barycentric_closed_form};
use nyquist_geometry::clip::{ClipPlanes, DepthRange, classify, clip_triangle};
use nyquist_geometry::fixed::{FixedPoint, inside_fixed};
use nyquist_geometry::normals::{NormalWeighting, vertex_normals};
use nyquist_geometry::tessellate::{AdaptiveOptions, subdivide_adaptive, subdivide_uniform};
use nyquist_math::glam::{Mat4, Vec2, Vec3, Vec4};
use std::hint::black_box;

/// A deterministic generator (64-bit LCG).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A right-handed perspective projection with depth in [0, w] (near -> 0), written out here
/// because the math crate's own is still being written.
fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (0.5 * fov_y).tan();
    let r = far / (near - far);
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

fn barycentrics(c: &mut Criterion) {
    let tri = [
        Vec2::new(10.5, 20.25),
        Vec2::new(900.0, 64.0),
        Vec2::new(300.0, 700.0),
    ];
    let mut rng = Lcg(1);
    let points: Vec<Vec2> = (0..4096)
        .map(|_| Vec2::new(rng.unit() * 1000.0, rng.unit() * 800.0))
        .collect();
    let fixed_tri = tri.map(|p| FixedPoint::snap(p).unwrap());
    let fixed_points: Vec<FixedPoint> = points
        .iter()
        .map(|&p| FixedPoint::snap(p).unwrap())
        .collect();
    let mut group = c.benchmark_group("barycentric");
    group.throughput(Throughput::Elements(points.len() as u64));
    group.bench_function("closed_form_f32", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&p| barycentric_closed_form(black_box(tri), p).map_or(0.0, |b| b.x))
                .sum::<f32>()
        });
    });
    group.bench_function("area_f32", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&p| barycentric_area(black_box(tri), p).map_or(0.0, |b| b.x))
                .sum::<f32>()
        });
    });
    group.bench_function("inside_fixed", |b| {
        b.iter(|| {
            fixed_points
                .iter()
                .filter(|&&p| inside_fixed(black_box(fixed_tri), p))
                .count()
        });
    });
    group.finish();
}

fn clipping(c: &mut Criterion) {
    let mut rng = Lcg(2);
    let planes = ClipPlanes::new(DepthRange::ZeroToOne)
        .with_far(true)
        .with_guard_band(8.0)
        .unwrap();
    let projection = perspective(1.0, 16.0 / 9.0, 0.1, 100.0);
    // Triangles around the camera, about a third of them crossing the near plane.
    let mut make = |spread: f32| -> Vec<[Vec4; 3]> {
        (0..4096)
            .map(|_| {
                let centre =
                    Vec3::new(rng.unit() - 0.5, rng.unit() - 0.5, -rng.unit() * 3.0) * spread;
                [0, 1, 2].map(|_| {
                    let p =
                        centre + Vec3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5);
                    projection * p.extend(1.0)
                })
            })
            .collect()
    };
    let inside: Vec<[Vec4; 3]> = make(0.2)
        .into_iter()
        .map(|t| t.map(|v| v + Vec4::new(0.0, 0.0, 3.0, 3.0)))
        .collect();
    let mixed = make(2.0);
    // Only triangles that cross the near plane (or leave the guard band): the clipping path itself.
    let mut crossing = Vec::with_capacity(4096);
    while crossing.len() < 4096 {
        crossing.extend(
            make(0.6).into_iter().filter(|t| {
                classify(*t, planes) == nyquist_geometry::clip::ClipClass::NeedsClipping
            }),
        );
    }
    crossing.truncate(4096);
    let mut group = c.benchmark_group("clip");
    group.throughput(Throughput::Elements(4096));
    for (name, tris) in [
        ("all_inside", &inside),
        ("mixed_near", &mixed),
        ("all_need_clipping", &crossing),
    ] {
        let needs = tris
            .iter()
            .filter(|t| classify(**t, planes) == nyquist_geometry::clip::ClipClass::NeedsClipping)
            .count();
        eprintln!(
            "clip/{name}: {needs} of {} triangles need clipping",
            tris.len()
        );
        group.bench_with_input(BenchmarkId::new("classify", name), tris, |b, tris| {
            b.iter(|| {
                tris.iter()
                    .filter(|&&t| classify(t, planes) == nyquist_geometry::clip::ClipClass::Inside)
                    .count()
            });
        });
        group.bench_with_input(BenchmarkId::new("clip_triangle", name), tris, |b, tris| {
            b.iter(|| {
                tris.iter()
                    .map(|&t| clip_triangle(t, black_box(planes)).len())
                    .sum::<usize>()
            });
        });
    }
    group.finish();
}

fn normals(c: &mut Criterion) {
    // 1000 x 501: 2 * 1000 * 500 = 1,000,000 triangles.
    let sphere = Mesh::uv_sphere(1000, 501).unwrap();
    assert_eq!(sphere.triangle_count(), 1_000_000);
    let mut group = c.benchmark_group("vertex_normals_1M");
    group.sample_size(10);
    group.throughput(Throughput::Elements(1_000_000));
    for w in [
        NormalWeighting::Uniform,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ] {
        group.bench_function(format!("{w:?}"), |b| {
            b.iter(|| vertex_normals(sphere.positions(), sphere.indices(), black_box(w)));
        });
    }
    group.finish();
}

fn tessellation(c: &mut Criterion) {
    let sphere = Mesh::uv_sphere(64, 32).unwrap();
    let mut group = c.benchmark_group("tessellate");
    group.sample_size(10);
    for levels in [1, 2, 3] {
        group.throughput(Throughput::Elements(
            (sphere.triangle_count() * 4usize.pow(levels)) as u64,
        ));
        group.bench_function(format!("uniform_level_{levels}"), |b| {
            b.iter(|| {
                subdivide_uniform(sphere.clone(), levels)
                    .unwrap()
                    .triangle_count()
            });
        });
    }
    let mvp = perspective(0.8, 1.0, 0.1, 10.0) * Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0));
    let project = |p: Vec3| {
        let clip = mvp * p.extend(1.0);
        (clip.w > 0.0).then(|| {
            Vec2::new(
                (clip.x / clip.w + 1.0) * 512.0,
                (1.0 - clip.y / clip.w) * 512.0,
            )
        })
    };
    let options = AdaptiveOptions {
        max_edge_px: 8.0,
        max_levels: 8,
    };
    let out = subdivide_adaptive(sphere.clone(), project, options)
        .unwrap()
        .triangle_count();
    group.throughput(Throughput::Elements(out as u64));
    group.bench_function("adaptive_8px_1024x1024", |b| {
        b.iter(|| {
            subdivide_adaptive(sphere.clone(), project, options)
                .unwrap()
                .triangle_count()
        });
    });
    group.finish();
}

criterion_group!(benches, barycentrics, clipping, normals, tessellation);
criterion_main!(benches);
