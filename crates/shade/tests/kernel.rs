//! The hot-loop kernel against an `f64` reference of the benchmark scene's formula
//! (`peers/SCENES.md`, section 4), at the scene's full 1920 x 1080, in 8-bit output.
//!
//! The fragments come from an analytic ray cast of the unit sphere through the scene's camera
//! (the same ~830k covered pixels as the rasterized mesh, up to the silhouette), with normals
//! made slightly non-unit as interpolated vertex normals are. Both sides get the same `f32`
//! inputs; the reference evaluates the formula in `f64` with `powf`.

use nyquist_shade::glam::{DVec3, Vec3};
use nyquist_shade::{PointBlinnPhong, Vec3Soa};

const WIDTH: usize = 1920;
const HEIGHT: usize = 1080;

/// (position, normal) of the sphere at every covered pixel centre, row by row.
fn sphere_fragments() -> Vec<(Vec3, Vec3)> {
    let eye = DVec3::new(0.0, 0.0, 2.730_950_566_551_633_6);
    let tan_half = (45f64.to_radians() / 2.0).tan();
    let aspect = WIDTH as f64 / HEIGHT as f64;
    let mut out = Vec::new();
    for j in 0..HEIGHT {
        for i in 0..WIDTH {
            let x = ((i as f64 + 0.5) / WIDTH as f64) * 2.0 - 1.0;
            let y = 1.0 - ((j as f64 + 0.5) / HEIGHT as f64) * 2.0;
            let d = DVec3::new(x * tan_half * aspect, y * tan_half, -1.0).normalize();
            // |eye + t d| = 1: t^2 + 2 b t + c = 0.
            let b = eye.dot(d);
            let c = eye.length_squared() - 1.0;
            let disc = b * b - c;
            if disc < 0.0 {
                continue;
            }
            let p = eye + d * (-b - disc.sqrt());
            // Interpolated normals are a little shorter than 1 between vertices.
            let shrink = 1.0 - 2e-3 * ((i as f64 * 0.37).sin() * (j as f64 * 0.23).cos()).abs();
            out.push((p.as_vec3(), (p * shrink).as_vec3()));
        }
    }
    out
}

/// The formula of SCENES.md section 4, in f64.
fn reference(p: Vec3, n: Vec3, albedo: Vec3) -> DVec3 {
    let (p, n, albedo) = (p.as_dvec3(), n.as_dvec3(), albedo.as_dvec3());
    let light = DVec3::new(2.0, 2.0, 3.0);
    let eye = DVec3::new(0.0, 0.0, f64::from(2.730_950_6f32));
    let n = n.normalize();
    let lv = light - p;
    let d2 = lv.dot(lv);
    let l = lv / d2.sqrt();
    let v = (eye - p).normalize();
    let h = (l + v).normalize();
    let a = 10.0 / d2;
    let ndl = n.dot(l).max(0.0);
    let spec = if ndl > 0.0 {
        n.dot(h).max(0.0).powf(150.0)
    } else {
        0.0
    };
    albedo * (0.08 + ndl * a) + DVec3::splat(0.6 * spec * a)
}

fn unorm8(c: f64) -> i32 {
    (c.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as i32
}

/// Shades all fragments with the 8-lane kernel, compares with the reference, and returns
/// (pixels, pixels differing, largest difference in LSB).
fn compare(albedo_of: impl Fn(usize) -> Vec3) -> (usize, usize, i32) {
    let kernel = PointBlinnPhong::benchmark_scene();
    let frags = sphere_fragments();
    let mut differing = 0;
    let mut worst = 0;
    for (chunk_index, chunk) in frags.chunks(8).enumerate() {
        let lane = |i: usize| chunk[i.min(chunk.len() - 1)];
        let base = chunk_index * 8;
        let position = Vec3Soa::<8>::from_fn(|i| lane(i).0);
        let normal = Vec3Soa::<8>::from_fn(|i| lane(i).1);
        let albedo = Vec3Soa::<8>::from_fn(|i| albedo_of(base + i.min(chunk.len() - 1)));
        let colors = kernel.shade(&position, &normal, &albedo);
        for (i, &(p, n)) in chunk.iter().enumerate() {
            let got = colors.get(i).as_dvec3();
            let expected = reference(p, n, albedo.get(i));
            let diff = (0..3)
                .map(|k| (unorm8(got[k]) - unorm8(expected[k])).abs())
                .max()
                .unwrap_or(0);
            if diff > 0 {
                differing += 1;
            }
            worst = worst.max(diff);
        }
    }
    (frags.len(), differing, worst)
}

#[test]
fn the_kernel_matches_the_f64_reference_within_one_lsb_in_almost_all_pixels() {
    for (name, albedo_of) in [
        (
            "untextured",
            Box::new(|_| Vec3::new(0.9, 0.45, 0.15)) as Box<dyn Fn(usize) -> Vec3>,
        ),
        (
            "checker albedo",
            Box::new(|i| {
                if (i / 64 + i / (64 * WIDTH)).is_multiple_of(2) {
                    Vec3::splat(238.0 / 255.0)
                } else {
                    Vec3::new(48.0, 80.0, 160.0) / 255.0
                }
            }),
        ),
    ] {
        let (pixels, differing, worst) = compare(albedo_of);
        let fraction = differing as f64 / pixels as f64;
        println!(
            "{name}: {pixels} pixels, {differing} differ ({:.4} %), at most {worst} LSB",
            fraction * 100.0
        );
        assert!(
            pixels > 800_000,
            "the sphere covers about 830k pixels: {pixels}"
        );
        assert!(worst <= 1, "{name}: {worst} LSB");
        assert!(
            fraction < 1e-3,
            "{name}: {differing} of {pixels} pixels differ"
        );
    }
}

#[test]
fn the_highlight_and_the_terminator_are_where_the_formula_puts_them() {
    let kernel = PointBlinnPhong::benchmark_scene();
    let albedo = Vec3::new(0.9, 0.45, 0.15);
    // Facing the light: bright, with the white highlight nearby.
    let towards_light = Vec3::new(2.0, 2.0, 3.0).normalize();
    let lit = kernel.shade_one(towards_light, towards_light, albedo);
    assert!(lit.z > albedo.z * 0.08 + 0.1, "{lit}");
    // Facing away from the light: the ambient term alone, exactly.
    let dark = -towards_light;
    assert_eq!(kernel.shade_one(dark, dark, albedo), albedo * 0.08);
}

/// Three point lights and an ambient colour of the material's own, with a grey and with a
/// coloured specular coefficient: the kernel against the general model
/// ([`nyquist_shade::shade`], `ka Ia + kd D + ks S` over a `LightSet`) on the sphere's
/// fragments. The two differ only in the order of their roundings, so every channel agrees to
/// a few ulps of the result (a wrong term would be off by orders more).
#[test]
fn several_lights_an_own_ambient_and_a_coloured_ks_match_the_general_model() {
    use nyquist_shade::{Light, LightSet, Material, SpecularExponent};
    let eye = Vec3::new(0.0, 0.0, 2.730_950_6);
    let lights = [
        (Vec3::new(2.0, 2.0, 3.0), 10.0),
        (Vec3::new(-3.0, 0.5, 1.0), 4.0),
        (Vec3::new(1.5, -2.0, 2.0), 2.5),
    ];
    let (ka, ia) = (Vec3::new(0.05, 0.02, 0.01), Vec3::new(1.0, 0.5, 2.0));
    let kd = Vec3::new(0.9, 0.45, 0.15);
    let p = 48;
    let exponent = SpecularExponent::integer(p);
    for ks in [Vec3::splat(0.6), Vec3::new(0.6, 0.3, 0.05)] {
        let mut kernel = PointBlinnPhong::new(lights[0].0, lights[0].1, eye, 0.0, 0.0, exponent)
            .and_then(|k| k.with_ambient_colour(ka * ia))
            .and_then(|k| k.with_specular_colour(ks))
            .unwrap();
        for &(at, i) in &lights[1..] {
            kernel = kernel.with_light(at, i).unwrap();
        }
        assert_eq!(kernel.lights(), 3);
        let matte = kernel.with_specular_colour(Vec3::ZERO).unwrap();
        let material = Material::new(ka, kd, ks, p as f32).unwrap();
        let mut set: Vec<Light> = lights
            .iter()
            .map(|&(at, i)| Light::point(at, Vec3::splat(i)).unwrap())
            .collect();
        set.push(Light::ambient(ia).unwrap());
        let set = LightSet::new(&set);
        let mut worst = 0.0f32;
        let mut highlights = 0;
        for (position, normal, ours, general) in against_general(&kernel, &material, &set, eye, kd)
        {
            // The highlight, ks times the same sum in every channel.
            let highlight = ours - matte.shade_one(position, normal, kd);
            if highlight.x > 0.05 {
                highlights += 1;
                let hue = highlight / highlight.x;
                assert!(
                    (hue - ks / ks.x).abs().max_element() < 1e-4,
                    "{hue} for ks {ks}"
                );
            }
            let err = ((ours - general).abs() / general.max(Vec3::splat(1e-3))).max_element();
            worst = worst.max(err);
        }
        assert!(worst < 2e-5, "ks {ks}: worst relative difference {worst:e}");
        assert!(highlights > 0, "ks {ks}: no highlight seen");
    }
}

/// Every seventh fragment of the sphere shaded by `kernel` and by the general model:
/// (position, normal, the kernel's colour, the model's colour).
fn against_general(
    kernel: &PointBlinnPhong,
    material: &nyquist_shade::Material,
    set: &nyquist_shade::LightSet,
    eye: Vec3,
    kd: Vec3,
) -> Vec<(Vec3, Vec3, Vec3, Vec3)> {
    use nyquist_shade::{Fragment, shade};
    sphere_fragments()
        .into_iter()
        .step_by(7)
        .map(|(position, normal)| {
            let fragment = Fragment {
                position,
                normal: normal.normalize(),
            };
            let general = shade(material, set, eye, fragment);
            (
                position,
                normal,
                kernel.shade_one(position, normal, kd),
                general,
            )
        })
        .collect()
}

/// Coloured point lights and directional lights (summed per channel), with grey point lights
/// or alone, give the general model's colour, for a grey and a coloured ks; a grey light
/// through `with_coloured_light` is `with_light` to the bit.
#[test]
fn coloured_and_directional_lights_match_the_general_model() {
    use nyquist_shade::{Light, LightSet, Material, SpecularExponent};
    let eye = Vec3::new(0.0, 0.0, 2.730_950_6);
    let p = 24;
    let exponent = SpecularExponent::integer(p);
    let kd = Vec3::new(0.9, 0.45, 0.15);
    let ia = Vec3::splat(0.1);
    let sun = Light::directional(Vec3::new(0.6, -1.0, -0.4), Vec3::new(0.5, 0.45, 0.4)).unwrap();
    let nyquist_shade::LightKind::Directional {
        to_light,
        intensity,
    } = sun.kind()
    else {
        panic!("a directional light");
    };
    let warm = (Vec3::new(-3.0, 0.5, 1.0), Vec3::new(4.0, 2.0, 1.0));
    let grey = (Vec3::new(2.0, 2.0, 3.0), 10.0);
    for with_grey in [true, false] {
        for ks in [Vec3::splat(0.6), Vec3::new(0.6, 0.3, 0.05)] {
            let base = PointBlinnPhong::new(grey.0, grey.1, eye, ia.x, 0.0, exponent)
                .and_then(|k| k.with_specular_colour(ks))
                .unwrap();
            let base = if with_grey {
                base
            } else {
                base.without_lights()
            };
            let kernel = base
                .with_coloured_light(warm.0, warm.1)
                .and_then(|k| k.with_directional(to_light, intensity))
                .unwrap();
            assert_eq!(kernel.lights(), 2 + usize::from(with_grey));
            let material = Material::new(kd, kd, ks, p as f32).unwrap();
            let mut set = vec![Light::point(warm.0, warm.1).unwrap(), sun];
            if with_grey {
                set.push(Light::point(grey.0, Vec3::splat(grey.1)).unwrap());
            }
            set.push(Light::ambient(ia).unwrap());
            let set = LightSet::new(&set);
            let mut worst = 0.0f32;
            for (_, _, ours, general) in against_general(&kernel, &material, &set, eye, kd) {
                let err = ((ours - general).abs() / general.max(Vec3::splat(1e-3))).max_element();
                worst = worst.max(err);
            }
            assert!(
                worst < 2e-5,
                "grey {with_grey}, ks {ks}: worst relative difference {worst:e}"
            );
        }
    }
    let k = PointBlinnPhong::new(grey.0, grey.1, eye, 0.1, 0.5, exponent).unwrap();
    assert_eq!(
        k.with_coloured_light(warm.0, Vec3::splat(3.0)).unwrap(),
        k.with_light(warm.0, 3.0).unwrap()
    );
    assert!(
        k.with_directional(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE)
            .is_err()
    );
    assert!(
        k.with_directional(Vec3::Y, Vec3::new(0.0, -1.0, 0.0))
            .is_err()
    );
    assert!(k.with_coloured_light(Vec3::NAN, Vec3::X).is_err());
}

/// The kernel holds at most `MAX_LIGHTS` lights, each finite and non-negative.
#[test]
fn lights_beyond_the_kernels_size_or_invalid_are_errors() {
    use nyquist_shade::{ParameterError, SpecularExponent};
    let p = SpecularExponent::integer(8);
    let mut k = PointBlinnPhong::new(Vec3::ONE, 1.0, Vec3::Z, 0.1, 0.5, p).unwrap();
    for _ in 1..PointBlinnPhong::MAX_LIGHTS {
        k = k.with_light(Vec3::X, 2.0).unwrap();
    }
    assert_eq!(
        k.with_light(Vec3::X, 2.0),
        Err(ParameterError::TooMany(
            "lights",
            PointBlinnPhong::MAX_LIGHTS
        ))
    );
    let k = PointBlinnPhong::new(Vec3::ONE, 1.0, Vec3::Z, 0.1, 0.5, p).unwrap();
    assert_eq!(
        k.with_light(Vec3::new(f32::NAN, 0.0, 0.0), 1.0),
        Err(ParameterError::NonFinite("light position"))
    );
    assert_eq!(
        k.with_light(Vec3::X, -1.0),
        Err(ParameterError::Negative("light intensity"))
    );
    assert_eq!(
        k.with_ambient_colour(Vec3::new(0.0, f32::INFINITY, 0.0)),
        Err(ParameterError::NonFinite("ambient colour"))
    );
    assert_eq!(
        k.with_specular_colour(Vec3::new(0.5, -0.1, 0.0)),
        Err(ParameterError::Negative("specular colour"))
    );
}
