//! Best-of-many timings of the shading APIs, in ns per fragment: a cross-check of the criterion
//! bench (`benches/shade.rs`) that holds up on a shared, loaded machine, because the minimum
//! over many repetitions excludes the time the process was preempted.
//!
//! ```sh
//! cargo run --release -p nyquist-shade --example ns_per_fragment [-- --repetitions N]
//! ```

use std::hint::black_box;
use std::time::Instant;

use nyquist_shade::glam::Vec3;
use nyquist_shade::{
    Fragment, Fragments, Light, LightSet, Material, PointBlinnPhong, Vec3Soa, shade, shade_batch,
};

const COUNT: usize = 4096;

/// Best-of-many timings of the shading APIs, in ns per fragment, as a table.
#[derive(clap::Parser, Debug)]
struct Args {
    /// Repetitions of each measurement; the table gives the fastest.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u32).range(1..))]
    repetitions: u32,
}

/// The minimum over `repetitions` runs of `f`, in ns per fragment.
fn best_ns(repetitions: u32, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..repetitions {
        let start = Instant::now();
        f();
        best = best.min(start.elapsed().as_secs_f64());
    }
    best * 1e9 / COUNT as f64
}

/// Fragments on the eye-facing hemisphere of the unit sphere, as in the criterion bench.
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

fn soa<const N: usize>(frags: &[(Vec3, Vec3, Vec3)]) -> Vec<[Vec3Soa<N>; 3]> {
    frags
        .chunks_exact(N)
        .map(|c| [0, 1, 2].map(|k| Vec3Soa::from_fn(|i| [c[i].0, c[i].1, c[i].2][k])))
        .collect()
}

fn model_batch<const N: usize>(
    repetitions: u32,
    frags: &[(Vec3, Vec3, Vec3)],
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
) -> f64 {
    let input = soa::<N>(frags);
    let mut out = vec![Vec3Soa::<N>::splat(Vec3::ZERO); input.len()];
    best_ns(repetitions, || {
        for (o, [p, n, a]) in out.iter_mut().zip(&input) {
            let f = Fragments {
                ka: Some(*a),
                kd: Some(*a),
                ..Fragments::new(*p, *n)
            };
            *o = shade_batch(material, lights, eye, &f);
        }
        black_box(&mut out);
    })
}

fn kernel_batch<const N: usize>(
    repetitions: u32,
    frags: &[(Vec3, Vec3, Vec3)],
    kernel: &PointBlinnPhong,
) -> f64 {
    let input = soa::<N>(frags);
    let mut out = vec![Vec3Soa::<N>::splat(Vec3::ZERO); input.len()];
    best_ns(repetitions, || {
        for (o, [p, n, a]) in out.iter_mut().zip(&input) {
            *o = kernel.shade(p, n, a);
        }
        black_box(&mut out);
    })
}

fn main() {
    let repetitions = <Args as clap::Parser>::parse().repetitions;
    let frags = fragments();
    let material = Material::new(Vec3::ONE, Vec3::ONE, Vec3::splat(0.6), 150.0).expect("valid");
    let eye = Vec3::new(0.0, 0.0, 2.730_950_6);
    let positions = [
        Vec3::new(2.0, 2.0, 3.0),
        Vec3::new(-3.0, 1.0, 2.0),
        Vec3::new(0.0, -3.0, 2.5),
        Vec3::new(1.0, 4.0, -1.0),
    ];

    println!("| ns per fragment (best of {repetitions}) | scalar | batch 4 | batch 8 | batch 16 |");
    println!("|---|---:|---:|---:|---:|");
    for light_count in [1usize, 4] {
        let mut list = vec![Light::ambient(Vec3::splat(0.08)).expect("valid")];
        for p in positions.iter().take(light_count) {
            list.push(Light::point(*p, Vec3::splat(10.0)).expect("valid"));
        }
        let lights = LightSet::new(&list);
        let mut out = vec![Vec3::ZERO; COUNT];
        let scalar = best_ns(repetitions, || {
            for (o, &(position, normal, albedo)) in out.iter_mut().zip(&frags) {
                let m = material.with_ambient(albedo).with_diffuse(albedo);
                *o = shade(&m, &lights, eye, Fragment { position, normal });
            }
            black_box(&mut out);
        });
        println!(
            "| model, {light_count} point light(s) + ambient, p = 150 | {scalar:.1} | {:.1} | {:.1} | {:.1} |",
            model_batch::<4>(repetitions, &frags, &material, &lights, eye),
            model_batch::<8>(repetitions, &frags, &material, &lights, eye),
            model_batch::<16>(repetitions, &frags, &material, &lights, eye),
        );
    }

    let kernel = PointBlinnPhong::benchmark_scene();
    let mut out = vec![Vec3::ZERO; COUNT];
    let scalar = best_ns(repetitions, || {
        for (o, &(p, n, a)) in out.iter_mut().zip(&frags) {
            *o = kernel.shade_one(p, n, a);
        }
        black_box(&mut out);
    });
    println!(
        "| benchmark-scene kernel (1 light) | {scalar:.1} | {:.1} | {:.1} | {:.1} |",
        kernel_batch::<4>(repetitions, &frags, &kernel),
        kernel_batch::<8>(repetitions, &frags, &kernel),
        kernel_batch::<16>(repetitions, &frags, &kernel),
    );
}
