//! The batch API against the one-fragment API (equal to the bit, lane by lane, for 8 and 16
//! lanes), and the one-fragment API against an independent `f64` implementation of the formula.

use nyquist_shade::glam::{DVec3, Vec3};
use nyquist_shade::{
    Fragment, Fragments, Light, LightKind, LightSet, Material, Normalization, PointBlinnPhong,
    SpecularModel, Vec3Soa, shade, shade_batch,
};
use proptest::prelude::*;

fn vec3(range: std::ops::Range<f32>) -> impl Strategy<Value = Vec3> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn material() -> impl Strategy<Value = Material> {
    (
        vec3(0.0..1.0),
        vec3(0.0..1.0),
        vec3(0.0..1.0),
        prop_oneof![
            Just(0.0f32),
            Just(1.0),
            Just(32.0),
            Just(150.0),
            0.0f32..300.0
        ],
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(ka, kd, ks, p, phong, energy)| {
            let m = Material::new(ka, kd, ks, p).unwrap();
            let m = if phong {
                m.with_model(SpecularModel::Phong)
            } else {
                m
            };
            if energy {
                m.with_normalization(Normalization::Energy)
            } else {
                m
            }
        })
}

fn light() -> impl Strategy<Value = Light> {
    prop_oneof![
        vec3(0.0..0.5).prop_map(|i| Light::ambient(i).unwrap()),
        (vec3(-6.0..6.0), vec3(0.0..20.0)).prop_map(|(p, i)| Light::point(p, i).unwrap()),
        (vec3(-1.0..1.0), vec3(0.0..2.0))
            .prop_filter("non-zero direction", |(d, _)| d.length() > 0.1)
            .prop_map(|(d, i)| Light::directional(d, i).unwrap()),
    ]
}

/// `N` fragments near the unit sphere with normals of varying length.
fn soa<const N: usize>(seed: &[(Vec3, f32)]) -> (Vec3Soa<N>, Vec3Soa<N>) {
    let position = Vec3Soa::from_fn(|i| seed[i % seed.len()].0);
    let normal = Vec3Soa::from_fn(|i| seed[i % seed.len()].0 * seed[i % seed.len()].1);
    (position, normal)
}

fn check_batch<const N: usize>(
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
    seed: &[(Vec3, f32)],
    kd: Option<Vec3>,
) -> Result<(), TestCaseError> {
    let (position, normal) = soa::<N>(seed);
    let kd_lanes = kd.map(|kd| Vec3Soa::<N>::from_fn(|i| kd * (i as f32 / N as f32)));
    let fragments = Fragments {
        kd: kd_lanes,
        ..Fragments::new(position, normal)
    };
    let batch = shade_batch(material, lights, eye, &fragments);
    for i in 0..N {
        let m = match kd_lanes {
            Some(k) => material.with_diffuse(k.get(i)),
            None => *material,
        };
        let one = shade(
            &m,
            lights,
            eye,
            Fragment {
                position: position.get(i),
                normal: normal.get(i),
            },
        );
        let lane = batch.get(i);
        // Bitwise: compare the bits, so that -0.0 vs 0.0 or NaN would show.
        prop_assert_eq!(
            lane.to_array().map(f32::to_bits),
            one.to_array().map(f32::to_bits),
            "lane {} of {}",
            i,
            N
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn batch_lanes_equal_the_scalar_api_to_the_bit(
        material in material(),
        lights in prop::collection::vec(light(), 0..5),
        eye in vec3(-6.0..6.0),
        seed in prop::collection::vec((vec3(-1.0..1.0), 0.5f32..2.0), 1..16),
        kd in prop::option::of(vec3(0.0..1.0)),
    ) {
        let lights = LightSet::new(&lights);
        check_batch::<8>(&material, &lights, eye, &seed, kd)?;
        check_batch::<16>(&material, &lights, eye, &seed, kd)?;
        check_batch::<1>(&material, &lights, eye, &seed, kd)?;
    }

    #[test]
    fn kernel_batch_lanes_equal_its_scalar_api_to_the_bit(
        seed in prop::collection::vec((vec3(-1.0..1.0), 0.5f32..2.0), 1..16),
        albedo in vec3(0.0..1.0),
    ) {
        let kernel = PointBlinnPhong::benchmark_scene();
        let (p8, n8) = soa::<8>(&seed);
        let (p16, n16) = soa::<16>(&seed);
        let b8 = kernel.shade(&p8, &n8, &Vec3Soa::splat(albedo));
        let b16 = kernel.shade(&p16, &n16, &Vec3Soa::splat(albedo));
        for i in 0..16 {
            let one = kernel.shade_one(p16.get(i), n16.get(i), albedo);
            prop_assert_eq!(b16.get(i), one);
            if i < 8 {
                prop_assert_eq!(b8.get(i), one);
            }
        }
    }

    #[test]
    fn scalar_api_matches_an_independent_f64_implementation(
        material in material(),
        lights in prop::collection::vec(light(), 0..5),
        eye in vec3(-6.0..6.0),
        position in vec3(-1.0..1.0),
        normal in vec3(-1.0..1.0).prop_filter("a usable normal", |n| n.length() > 0.1),
    ) {
        let lights = LightSet::new(&lights);
        let got = shade(&material, &lights, eye, Fragment { position, normal });
        // The sums-then-color route is the same computation.
        let sums = nyquist_shade::light_sums(&material, &lights, eye, Fragment { position, normal });
        prop_assert_eq!(sums.color(&material), got);
        let (expected, magnitude, conditioning) = reference(&material, &lights, eye, position, normal);
        // f32 rounding of each term (relative 2e-5 covers pow's error), p times the cosine's error,
        // plus a margin for the specular cutoff at n.l = 0, where the reference and f32 can
        // disagree on the sign.
        let tolerance = magnitude * (2e-5 + 1e-6 * conditioning);
        let error = (got.as_dvec3() - expected).abs().max_element();
        prop_assert!(error <= tolerance, "got {} expected {} (error {:e}, tolerance {:e})", got, expected, error, tolerance);
    }
}

/// The model in f64, written from the formula rather than from the crate's code. Returns the
/// color, the sum of the magnitudes of its terms (the scale of f32 rounding), and the
/// exponent-weighted conditioning of the specular terms.
fn reference(m: &Material, lights: &LightSet, eye: Vec3, p: Vec3, n: Vec3) -> (DVec3, f64, f64) {
    let n = n.as_dvec3().normalize();
    let pos = p.as_dvec3();
    let v = (eye.as_dvec3() - pos).normalize_or_zero();
    let exponent = f64::from(m.exponent().value());
    let mut color = m.ka().as_dvec3() * lights.ambient().as_dvec3();
    let mut magnitude = color.max_element();
    let mut conditioning = 0.0f64;
    for light in lights.direct() {
        let (l, e) = match light.kind() {
            LightKind::Point {
                position,
                intensity,
            } => {
                let lv = position.as_dvec3() - pos;
                (lv.normalize(), intensity.as_dvec3() / lv.length_squared())
            }
            LightKind::Directional {
                to_light,
                intensity,
            } => (to_light.as_dvec3(), intensity.as_dvec3()),
            LightKind::Ambient { .. } => continue,
        };
        let ndl = n.dot(l).max(0.0);
        let (diffuse_scale, specular_scale) = match m.normalization() {
            Normalization::Course => (1.0, 1.0),
            Normalization::Energy => match m.model() {
                SpecularModel::BlinnPhong => (
                    1.0 / std::f64::consts::PI,
                    (exponent + 8.0) / (8.0 * std::f64::consts::PI),
                ),
                SpecularModel::Phong => (
                    1.0 / std::f64::consts::PI,
                    (exponent + 2.0) / (2.0 * std::f64::consts::PI),
                ),
            },
        };
        let cosine = match m.model() {
            SpecularModel::BlinnPhong => n.dot((l + v).normalize_or_zero()),
            SpecularModel::Phong => (2.0 * n.dot(l) * n - l).dot(v),
        }
        .clamp(0.0, 1.0);
        let mut lobe = if ndl > 0.0 {
            cosine.powf(exponent)
        } else {
            0.0
        };
        if m.normalization() == Normalization::Energy {
            lobe *= ndl;
        }
        let diffuse = m.kd().as_dvec3() * e * ndl * diffuse_scale;
        let specular = m.ks().as_dvec3() * e * lobe * specular_scale;
        color += diffuse + specular;
        magnitude += diffuse.max_element() + specular.max_element();
        // Near n.l = 0 the f32 and f64 decisions can differ: count the whole specular term.
        if ndl < 1e-5 {
            magnitude += (m.ks().as_dvec3() * e * specular_scale).max_element();
        }
        conditioning = conditioning.max(exponent);
    }
    (color, magnitude.max(1e-30), conditioning)
}
