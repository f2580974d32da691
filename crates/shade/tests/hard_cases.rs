//! The hard cases and the rules the model takes for them (see `nyquist_shade::model`), and the
//! law that no finite input ever yields NaN or infinity (proptest, printing inputs on failure).

use nyquist_shade::glam::Vec3;
use nyquist_shade::{
    Fragment, Fragments, Light, LightSet, Material, Normalization, PointBlinnPhong,
    SpecularExponent, SpecularModel, Vec3Soa, shade, shade_batch,
};
use proptest::prelude::*;

const EYE: Vec3 = Vec3::new(0.0, 0.0, 5.0);

fn material(p: f32) -> Material {
    Material::new(Vec3::splat(0.1), Vec3::splat(0.5), Vec3::splat(0.8), p).unwrap()
}

fn lights(light: Light) -> LightSet {
    LightSet::new(&[Light::ambient(Vec3::splat(2.0)).unwrap(), light])
}

#[test]
fn a_zero_normal_gets_the_ambient_term_only() {
    let lights = lights(Light::point(Vec3::new(0.0, 0.0, 3.0), Vec3::splat(10.0)).unwrap());
    let c = shade(
        &material(32.0),
        &lights,
        EYE,
        Fragment {
            position: Vec3::ZERO,
            normal: Vec3::ZERO,
        },
    );
    assert_eq!(c, Vec3::splat(0.1 * 2.0));
}

#[test]
fn non_unit_normals_are_renormalized() {
    let lights = lights(Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::splat(10.0)).unwrap());
    let unit = shade(
        &material(32.0),
        &lights,
        EYE,
        Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Z,
        },
    );
    for scale in [1e-12f32, 0.01, 0.7, 3.0, 1e12] {
        let fragment = Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Z * scale,
        };
        let c = shade(&material(32.0), &lights, EYE, fragment);
        assert!(
            (c - unit).abs().max_element() < 1e-6 * unit.max_element(),
            "{scale}: {c} {unit}"
        );
    }
}

#[test]
fn a_light_exactly_at_the_point_contributes_nothing_and_a_near_one_saturates() {
    let at = lights(Light::point(Vec3::ZERO, Vec3::splat(10.0)).unwrap());
    let c = shade(
        &material(32.0),
        &at,
        EYE,
        Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Z,
        },
    );
    assert_eq!(c, Vec3::splat(0.1 * 2.0));
    let near = lights(Light::point(Vec3::new(0.0, 0.0, 1e-10), Vec3::splat(10.0)).unwrap());
    let c = shade(
        &material(32.0),
        &near,
        EYE,
        Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Z,
        },
    );
    assert!(c.is_finite() && c.min_element() > 1e20, "{c}");
    let nearer = lights(Light::point(Vec3::new(0.0, 0.0, 1e-18), Vec3::splat(1e38)).unwrap());
    let c = shade(
        &material(32.0),
        &nearer,
        EYE,
        Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Z,
        },
    );
    assert_eq!(c, Vec3::splat(f32::MAX), "saturated, not infinite");
    // Below about 1e-19, r^2 underflows to 0 in f32 and the documented r = 0 rule applies.
    let too_near = lights(Light::point(Vec3::new(0.0, 0.0, 1e-30), Vec3::splat(10.0)).unwrap());
    let c = shade(
        &material(32.0),
        &too_near,
        EYE,
        Fragment {
            position: Vec3::ZERO,
            normal: Vec3::Z,
        },
    );
    assert_eq!(c, Vec3::splat(0.1 * 2.0));
}

#[test]
fn light_behind_the_surface_leaks_no_specular() {
    // Light just below the horizon, viewer at grazing angle on the far side: the half vector
    // is above the surface (n.h > 0), so an unguarded Blinn-Phong would show a highlight.
    let to_light = Vec3::new(1.0, 0.0, -0.05).normalize();
    let v = Vec3::new(-1.0, 0.0, 0.3).normalize();
    assert!(
        (to_light + v).normalize().z > 0.0,
        "the half vector faces the normal"
    );
    let lights = LightSet::new(&[Light::directional(-to_light, Vec3::ONE).unwrap()]);
    for model in [SpecularModel::BlinnPhong, SpecularModel::Phong] {
        for p in [0.0f32, 1.0, 10.0] {
            let m = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ONE, p)
                .unwrap()
                .with_model(model);
            let c = shade(
                &m,
                &lights,
                v * 3.0,
                Fragment {
                    position: Vec3::ZERO,
                    normal: Vec3::Z,
                },
            );
            assert_eq!(c, Vec3::ZERO, "{model:?} p={p}");
        }
    }
}

#[test]
fn p_zero_is_a_uniform_specular_term_on_the_lit_side() {
    let m = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ONE, 0.0).unwrap();
    let lights =
        LightSet::new(&[Light::directional(-Vec3::new(0.3, 0.0, 1.0), Vec3::ONE).unwrap()]);
    for eye in [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(5.0, 1.0, 0.5),
        Vec3::new(-2.0, 0.0, -1.0),
    ] {
        let c = shade(
            &m,
            &lights,
            eye,
            Fragment {
                position: Vec3::ZERO,
                normal: Vec3::Z,
            },
        );
        assert_eq!(c, Vec3::ONE, "eye {eye}");
    }
}

#[test]
fn p_1e4_is_a_finite_spike_at_the_mirror_direction() {
    for model in [SpecularModel::BlinnPhong, SpecularModel::Phong] {
        let m = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ONE, 1e4)
            .unwrap()
            .with_model(model);
        let lights = LightSet::new(&[Light::directional(-Vec3::Z, Vec3::ONE).unwrap()]);
        let at = |eye: Vec3| {
            shade(
                &m,
                &lights,
                eye,
                Fragment {
                    position: Vec3::ZERO,
                    normal: Vec3::Z,
                },
            )
            .x
        };
        assert!(
            (at(Vec3::Z) - 1.0).abs() < 1e-5,
            "{model:?}: {}",
            at(Vec3::Z)
        );
        // 3 degrees off the peak: n.h = cos(1.5 deg) (Blinn), r.v = cos(3 deg) (Phong).
        let off = 3f64.to_radians();
        let cosine = if model == SpecularModel::BlinnPhong {
            (off / 2.0).cos()
        } else {
            off.cos()
        };
        let expected = cosine.powf(1e4);
        let got = f64::from(at(Vec3::new(off.sin() as f32, 0.0, off.cos() as f32)));
        assert!(
            (got - expected).abs() < 0.01 * expected,
            "{model:?}: {got} vs {expected}"
        );
        assert!(got < 0.04, "{model:?}: a spike, not a lobe: {got}");
    }
}

fn finite() -> impl Strategy<Value = f32> + Clone {
    prop_oneof![
        -10.0f32..10.0,
        -1e30f32..1e30,
        prop::num::f32::NORMAL | prop::num::f32::SUBNORMAL | prop::num::f32::ZERO,
        Just(0.0f32),
    ]
}

fn non_negative() -> impl Strategy<Value = f32> + Clone {
    finite().prop_map(f32::abs)
}

fn vec3(s: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = Vec3> {
    (s.clone(), s.clone(), s).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn exponent() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(1.0),
        Just(150.0),
        Just(1e4),
        0.0f32..2000.0,
        non_negative()
    ]
}

fn material_strategy() -> impl Strategy<Value = Material> {
    (
        vec3(non_negative()),
        vec3(non_negative()),
        vec3(non_negative()),
        exponent(),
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

fn light_strategy() -> impl Strategy<Value = Light> {
    prop_oneof![
        vec3(non_negative()).prop_map(|i| Light::ambient(i).unwrap()),
        (vec3(finite()), vec3(non_negative())).prop_map(|(p, i)| Light::point(p, i).unwrap()),
        (vec3(finite()), vec3(non_negative()))
            .prop_filter("non-zero direction", |(d, _)| *d != Vec3::ZERO)
            .prop_map(|(d, i)| Light::directional(d, i).unwrap()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn no_finite_input_gives_nan_or_infinity(
        material in material_strategy(),
        lights in prop::collection::vec(light_strategy(), 0..4),
        eye in vec3(finite()),
        position in vec3(finite()),
        normal in vec3(finite()),
        kd in vec3(finite()),
    ) {
        let lights = LightSet::new(&lights);
        let m = material.with_diffuse(kd);
        let c = shade(&m, &lights, eye, Fragment { position, normal });
        prop_assert!(c.is_finite() && c.min_element() >= 0.0, "{c}");

        let batch = shade_batch(
            &material,
            &lights,
            eye,
            &Fragments { kd: Some(Vec3Soa::<8>::splat(kd)), ..Fragments::new(Vec3Soa::splat(position), Vec3Soa::splat(normal)) },
        );
        prop_assert_eq!(batch.get(7), c);
    }

    #[test]
    fn the_kernel_never_gives_nan_or_infinity(
        light in vec3(finite()),
        intensity in non_negative(),
        eye in vec3(finite()),
        ambient in non_negative(),
        specular in non_negative(),
        p in 0u32..20_000,
        position in vec3(finite()),
        normal in vec3(finite()),
        albedo in vec3(finite()),
    ) {
        let kernel = PointBlinnPhong::new(light, intensity, eye, ambient, specular, SpecularExponent::integer(p)).unwrap();
        let c = kernel.shade_one(position, normal, albedo);
        prop_assert!(c.is_finite() && c.min_element() >= 0.0, "{c}");
    }
}
