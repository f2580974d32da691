//! Cost per sample of each filter, on a 1024x1024 RGBA8 checker, with positions and
//! footprints prepared outside the timed loop (a minifying perspective-like mix).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nyquist_texture::glam::Vec2;
use nyquist_texture::reference::checker_1024;
use nyquist_texture::{Cubic, Derivatives, MipFilter, Sampler, Texture2D, VAxis};
use std::hint::black_box;

const N: usize = 4096;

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
    let tex = Texture2D::with_mip_filter(checker_1024(), MipFilter::Box8Rounded).unwrap();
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

criterion_group!(benches, bench_general);
criterion_main!(benches);
