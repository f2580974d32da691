//! Direct (dense and separable) against FFT convolution of one 256 x 256 plane by square
//! Gaussian-shaped kernels of growing size, mirror boundary. Inputs are built outside the timed
//! loop; each timed call is the whole operation (padding, kernel transform and all).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nyquist_texture::convolve::{Boundary, Kernel1D, Separable, convolve_2d, convolve_separable};
use nyquist_texture::fft::fft_convolve_2d;
use std::hint::black_box;

const SIZE: usize = 256;

fn plane() -> Vec<f32> {
    // A deterministic hash noise in [0, 1).
    (0..SIZE * SIZE)
        .map(|i| ((i as u32).wrapping_mul(2_654_435_761) >> 8) as f32 / (1u32 << 24) as f32)
        .collect()
}

fn kernel(width: usize) -> Separable {
    Separable::symmetric(Kernel1D::gaussian_of_width(width).unwrap())
}

fn bench(c: &mut Criterion) {
    let input = plane();
    let mut group = c.benchmark_group("convolve_256");
    group.sample_size(10);
    for width in [3, 5, 7, 9, 11, 15, 21, 31, 45, 63] {
        let separable = kernel(width);
        let dense = separable.to_kernel2d();
        group.bench_with_input(BenchmarkId::new("direct_dense", width), &dense, |b, k| {
            b.iter(|| convolve_2d(black_box(&input), SIZE, SIZE, k, Boundary::Mirror).unwrap());
        });
        group.bench_with_input(
            BenchmarkId::new("direct_separable", width),
            &separable,
            |b, k| {
                b.iter(|| {
                    convolve_separable(black_box(&input), SIZE, SIZE, k, Boundary::Mirror).unwrap()
                });
            },
        );
        group.bench_with_input(BenchmarkId::new("fft", width), &dense, |b, k| {
            b.iter(|| fft_convolve_2d(black_box(&input), SIZE, SIZE, k, Boundary::Mirror).unwrap());
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
