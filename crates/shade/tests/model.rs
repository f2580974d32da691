//! The reflection model's laws, measured on the public API: diffuse is view-independent,
//! specular is not; the lobe narrows with `p` as the cosine-power plots say; Phong and
//! Blinn-Phong exponents relate by a factor measured here (about 4); energy normalization keeps
//! the reflected total near `ks`; and what the gamma-correct pipeline changes.
//!
//! Run with `--nocapture` to print the tables the crate README quotes.

use std::f64::consts::PI;

use nyquist_shade::color::{Encoding, from_unorm8, to_unorm8};
use nyquist_shade::glam::{Quat, Vec3};
use nyquist_shade::{Fragment, Light, LightSet, Material, Normalization, SpecularModel, shade};

/// A fragment at the origin facing +z.
const SURFACE: Fragment = Fragment {
    position: Vec3::ZERO,
    normal: Vec3::Z,
};

/// A unit-irradiance directional light arriving from `to_light`.
fn light_from(to_light: Vec3) -> LightSet {
    LightSet::new(&[Light::directional(-to_light, Vec3::ONE).unwrap()])
}

/// A specular-only material (ka = kd = 0, ks = 1), so that `shade` returns the lobe itself.
fn specular_only(p: f32, model: SpecularModel) -> Material {
    Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ONE, p)
        .unwrap()
        .with_model(model)
}

/// The lobe value seen from direction `v` (unit) with light from `l` (unit), at `SURFACE`.
fn lobe(material: &Material, l: Vec3, v: Vec3) -> f64 {
    f64::from(shade(material, &light_from(l), v, SURFACE).x)
}

/// A unit vector at polar angle `theta` from +z, in the xz-plane (azimuth 0).
fn polar(theta: f64) -> Vec3 {
    Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32)
}

#[test]
fn diffuse_does_not_depend_on_the_view_direction() {
    let material = Material::new(Vec3::splat(0.1), Vec3::new(0.8, 0.5, 0.2), Vec3::ZERO, 32.0)
        .unwrap()
        .with_normalization(Normalization::Course);
    let lights = LightSet::new(&[
        Light::ambient(Vec3::splat(0.2)).unwrap(),
        Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::splat(10.0)).unwrap(),
        Light::directional(Vec3::new(0.3, -0.2, -1.0), Vec3::splat(0.7)).unwrap(),
    ]);
    let fragment = Fragment {
        position: Vec3::new(0.1, 0.2, 0.0),
        normal: Vec3::new(0.1, 0.0, 1.0),
    };
    let reference = shade(&material, &lights, Vec3::new(0.0, 0.0, 5.0), fragment);
    assert!(reference.x > 0.3, "the fragment is lit: {reference}");
    for i in 0..200 {
        let theta = (i % 20) as f64 / 20.0 * 1.5;
        let phi = (i / 20) as f64 / 10.0 * std::f64::consts::TAU;
        let v = Vec3::new(
            (theta.sin() * phi.cos()) as f32,
            (theta.sin() * phi.sin()) as f32,
            theta.cos() as f32,
        );
        let eye = fragment.position + v * (1.0 + i as f32);
        assert_eq!(
            shade(&material, &lights, eye, fragment),
            reference,
            "eye {eye}"
        );
    }
}

#[test]
fn specular_depends_on_the_view_and_peaks_at_the_mirror_direction() {
    let l = polar(0.6);
    let mirror = polar(-0.6);
    for model in [SpecularModel::BlinnPhong, SpecularModel::Phong] {
        let m = specular_only(50.0, model);
        let peak = lobe(&m, l, mirror);
        assert!((peak - 1.0).abs() < 1e-5, "{model:?}: peak {peak}");
        let mut previous = peak;
        for k in 1..=10 {
            let v = polar(-0.6 + 0.05 * k as f64);
            let value = lobe(&m, l, v);
            assert!(
                value < previous,
                "{model:?}: lobe not decreasing away from the mirror"
            );
            previous = value;
        }
        assert!(previous < 0.5 * peak, "{model:?}: {previous}");
    }
}

/// The angle from the peak at which the lobe falls to half its peak, rotating `v` away from the
/// mirror direction about `axis`; bisection on the model's own output.
fn half_width(material: &Material, l: Vec3, axis: Vec3, max_angle: f64) -> f64 {
    let mirror = Vec3::new(-l.x, -l.y, l.z);
    let peak = lobe(material, l, mirror);
    let at = |t: f64| lobe(material, l, Quat::from_axis_angle(axis, t as f32) * mirror);
    let (mut lo, mut hi) = (0.0f64, max_angle);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if at(mid) > 0.5 * peak {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_lobe_narrows_as_p_grows_like_the_cosine_power_plots() {
    println!("| p | measured half width at half max (rad) | 2 acos(0.5^(1/p)) | width * sqrt(p) |");
    println!("|---:|---:|---:|---:|");
    let m_blinn = |p| specular_only(p, SpecularModel::BlinnPhong);
    let mut previous = f64::INFINITY;
    for p in [
        1.0f32, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 150.0, 500.0, 1000.0,
    ] {
        // Normal incidence: n.h = cos(theta_v / 2), so the half width is 2 acos(0.5^(1/p)).
        // (The widest lobe, p = 1, reaches 2.09 rad: beyond the horizon, which the model does not
        // test for the viewer.)
        let measured = half_width(&m_blinn(p), Vec3::Z, Vec3::Y, 3.0);
        let analytic = 2.0 * (0.5f64).powf(1.0 / f64::from(p)).acos();
        let scaled = measured * f64::from(p).sqrt();
        println!("| {p} | {measured:.5} | {analytic:.5} | {scaled:.4} |");
        assert!(
            (measured - analytic).abs() < 2e-3 * analytic,
            "p={p}: {measured} vs {analytic}"
        );
        assert!(measured < previous, "the lobe must narrow as p grows");
        previous = measured;
        if p >= 100.0 {
            // Small angles: cos^p(t/2) ~ exp(-p t^2 / 8), half width 2 sqrt(2 ln 2 / p).
            let limit = 2.0 * (2.0 * std::f64::consts::LN_2).sqrt();
            assert!(
                (scaled - limit).abs() < 0.01 * limit,
                "p={p}: {scaled} vs {limit}"
            );
        }
    }
}

/// The Blinn-Phong exponent whose half width equals that of Phong with exponent `q`, measured
/// in the plane of rotation given by `axis`, with light from `l`; bisection on `p`.
fn matching_blinn_exponent(q: f32, l: Vec3, axis: Vec3) -> f64 {
    let target = half_width(&specular_only(q, SpecularModel::Phong), l, axis, 1.5);
    let (mut lo, mut hi) = (0.5f64, 64.0 * f64::from(q) + 64.0);
    for _ in 0..50 {
        let mid = (lo * hi).sqrt();
        // Use a non-integer exponent path as well: the bisection needs a continuous p.
        let blinn = specular_only(mid as f32, SpecularModel::BlinnPhong);
        let width = half_width(&blinn, l, axis, 1.5);
        if width > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

#[test]
fn blinn_phong_needs_about_four_times_the_phong_exponent_measured() {
    println!("| Phong q | incidence | Blinn p, in plane | p/q | Blinn p, across | p/q |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for q in [5.0f32, 10.0, 40.0, 150.0] {
        for incidence_deg in [0.0f64, 45.0, 70.0] {
            let l = polar(incidence_deg.to_radians());
            let mirror = Vec3::new(-l.x, -l.y, l.z);
            let in_plane = matching_blinn_exponent(q, l, Vec3::Y);
            let across_axis = mirror.cross(Vec3::Y).normalize();
            let across = matching_blinn_exponent(q, l, across_axis);
            let (r_in, r_across) = (in_plane / f64::from(q), across / f64::from(q));
            println!(
                "| {q} | {incidence_deg} deg | {in_plane:.1} | {r_in:.3} | {across:.1} | {r_across:.3} |"
            );
            if incidence_deg == 0.0 {
                // At normal incidence the two planes agree and the ratio tends to 4.
                assert!(
                    (r_in - r_across).abs() < 0.02 * r_in,
                    "q={q}: {r_in} vs {r_across}"
                );
                assert!((3.5..4.3).contains(&r_in), "q={q}: p/q = {r_in}");
                if q >= 40.0 {
                    assert!((r_in - 4.0).abs() < 0.05, "q={q}: p/q = {r_in}");
                }
            } else {
                // In the plane of incidence the half-angle argument still gives about 4;
                // across it, the Blinn lobe is narrower, so a smaller p matches.
                assert!(
                    (3.5..4.3).contains(&r_in),
                    "q={q} at {incidence_deg}: {r_in}"
                );
                assert!(
                    r_across < r_in,
                    "q={q} at {incidence_deg}: {r_across} vs {r_in}"
                );
                // Measured: for narrow lobes, across the plane the ratio is 4 cos^2(incidence).
                let expected = 4.0 * incidence_deg.to_radians().cos().powi(2);
                if q >= 40.0 {
                    assert!(
                        (r_across - expected).abs() < 0.05 * expected,
                        "{r_across} {expected}"
                    );
                }
            }
        }
    }
}

/// Directional albedo at normal incidence: the fraction of the incident light reflected, the
/// integral over the hemisphere of `L_o(v) cos(theta_v)` for unit irradiance from +z (the lobe
/// is symmetric about the normal here, so the azimuth integrates to 2 pi).
fn albedo(material: &Material) -> f64 {
    let steps = 20_000;
    let d_theta = PI / 2.0 / steps as f64;
    (0..steps)
        .map(|i| {
            let theta = (i as f64 + 0.5) * d_theta;
            let radiance =
                f64::from(shade(material, &light_from(Vec3::Z), polar(theta), SURFACE).x);
            2.0 * PI * radiance * theta.cos() * theta.sin() * d_theta
        })
        .sum()
}

#[test]
fn energy_normalization_keeps_the_reflected_total_near_ks() {
    println!("| p | albedo, course formula | albedo, energy-normalized |");
    println!("|---:|---:|---:|");
    for p in [0.0f32, 1.0, 4.0, 10.0, 30.0, 100.0, 1000.0, 10000.0] {
        let course = specular_only(p, SpecularModel::BlinnPhong);
        let energy = course.with_normalization(Normalization::Energy);
        let (a_course, a_energy) = (albedo(&course), albedo(&energy));
        println!("| {p} | {a_course:.4} | {a_energy:.4} |");
        // (p + 8) / (8 pi) is an approximation (Sloan and Hoffman): exact at p = 0 and as p
        // grows, up to 8 % high in between (measured: the table).
        assert!((0.99..1.09).contains(&a_energy), "p={p}: {a_energy}");
        if p >= 100.0 {
            // The course's lobe reflects about 8 pi / p of the light: it vanishes as p grows.
            let expected = 8.0 * PI / f64::from(p);
            assert!(
                (a_course - expected).abs() < 0.1 * expected,
                "p={p}: {a_course}"
            );
        }
    }
    // Lambert, energy-normalized: kd / pi times the cosine integrates to kd exactly.
    let lambert = Material::new(Vec3::ZERO, Vec3::splat(0.7), Vec3::ZERO, 1.0)
        .unwrap()
        .with_normalization(Normalization::Energy);
    assert!((albedo(&lambert) - 0.7).abs() < 1e-4);
}

#[test]
fn the_gamma_correct_pipeline_changes_these_numbers() {
    // Lambert at n.l = 0.5 with kd = 1: half the light, which sRGB encodes as 188, not 128.
    let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
    let lights = light_from(polar(PI / 3.0));
    let c = shade(&material, &lights, Vec3::Z, SURFACE).x;
    assert!((c - 0.5).abs() < 1e-6);
    assert_eq!(to_unorm8(c, Encoding::Linear), 128);
    assert_eq!(to_unorm8(c, Encoding::Srgb), 188);

    // A texel of 128 as kd: the course multiplies the encoded value (64 out); the
    // gamma-correct pipeline decodes it to 0.216 linear, shades, and encodes (92 out).
    let course = material.with_diffuse(Vec3::splat(from_unorm8(128, Encoding::Linear)));
    let linear = material.with_diffuse(Vec3::splat(from_unorm8(128, Encoding::Srgb)));
    let c_course = shade(&course, &lights, Vec3::Z, SURFACE).x;
    let c_linear = shade(&linear, &lights, Vec3::Z, SURFACE).x;
    assert_eq!(to_unorm8(c_course, Encoding::Linear), 64);
    assert_eq!(to_unorm8(c_linear, Encoding::Srgb), 92);
    // Fully lit, both give the texel back: only the mid-tones move.
    assert_eq!(
        to_unorm8(from_unorm8(128, Encoding::Srgb), Encoding::Srgb),
        128
    );
}
