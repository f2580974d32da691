//! Shading frequency: flat, Gouraud and Phong shading of UV spheres from 24 to 19,880
//! triangles, against Blinn-Phong evaluated per pixel on the exact sphere.
//!
//! The ground truth traces each pixel centre's ray to the unit sphere in f64 and evaluates the
//! course's Blinn-Phong model there (written here from its formula, not nyquist-shade's code):
//! `L = ka Ia + sum [kd E max(0, n.l) + ks E max(0, n.h)^p]` over the lights, `E` the
//! irradiance (`I / r^2` for the point light), the specular term only where `n.l > 0`. Pixels
//! are compared where both the exact sphere and the mesh cover the pixel centre, so the
//! figures measure shading, not the silhouette.

use super::measure::{image_error, time_frames};
use super::rays::Rays;
use super::{Bench, Config, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study};
use crate::geometry::Mesh;
use crate::math::glam::{Affine3A, DVec3, Vec3};
use crate::render::{Camera, Material, RenderError, RenderSettings, Renderer, Scene};
use crate::shade::{Light, ShadingFrequency};
use std::sync::Arc;

/// The frequencies, cheapest first.
const FREQUENCIES: [(ShadingFrequency, &str); 3] = [
    (ShadingFrequency::Flat, "flat"),
    (ShadingFrequency::Gouraud, "Gouraud"),
    (ShadingFrequency::Phong, "Phong"),
];

/// The material and lights of the scene, in f64 for the reference.
const KA: f64 = 0.1;
const KD: [f64; 3] = [0.7, 0.45, 0.25];
const KS: f64 = 0.5;
const SHININESS: f64 = 48.0;
const AMBIENT: f64 = 0.3;
const POINT_POSITION: [f64; 3] = [3.0, 3.0, 4.0];
const POINT_INTENSITY: f64 = 30.0;
/// The direction the directional light travels.
const SUN_DIRECTION: [f64; 3] = [0.6, -0.2, -0.7];
const SUN_INTENSITY: f64 = 0.25;

/// The eye; the sphere is the unit sphere at the origin.
const EYE: [f64; 3] = [0.0, 0.0, 3.2];

/// The sphere tessellations: `rings` rings of `2 rings` segments, `4 rings (rings - 1)`
/// triangles.
fn rings(config: &Config) -> &'static [u32] {
    if config.quick {
        &[3, 6, 12, 24]
    } else {
        &[3, 6, 12, 24, 48, 71]
    }
}

fn side(config: &Config) -> u32 {
    if config.quick { 96 } else { 256 }
}

pub(super) fn measurement_count(config: &Config) -> usize {
    FREQUENCIES.len() * rings(config).len() + 1
}

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

fn camera() -> Camera {
    Camera::look_at(v3(EYE), Vec3::ZERO, Vec3::Y).with_frustum(45f32.to_radians(), 0.1, 20.0)
}

/// The scene: a UV sphere of `rings` rings, the material and the lights above.
fn scene(rings: u32) -> Result<Scene, RenderError> {
    let mesh = Mesh::uv_sphere(2 * rings, rings)
        .map_err(|e| RenderError::Scene(format!("sphere: {e}")))?;
    let mut scene = Scene::new(camera());
    let m = scene.add_material(Material {
        ka: Vec3::splat(KA as f32),
        ks: Vec3::splat(KS as f32),
        shininess: SHININESS as f32,
        ..Material::diffuse("clay", v3(KD))
    });
    scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    let light = |e: crate::shade::ParameterError| RenderError::Scene(format!("light: {e}"));
    scene.lights = vec![
        Light::ambient(Vec3::splat(AMBIENT as f32)).map_err(light)?,
        Light::point(v3(POINT_POSITION), Vec3::splat(POINT_INTENSITY as f32)).map_err(light)?,
        Light::directional(v3(SUN_DIRECTION), Vec3::splat(SUN_INTENSITY as f32)).map_err(light)?,
    ];
    Ok(scene)
}

/// Blinn-Phong at point `p` of normal `n` seen from [`EYE`], in f64.
fn blinn_phong(p: DVec3, n: DVec3) -> DVec3 {
    let kd = DVec3::from_array(KD);
    let v = (DVec3::from_array(EYE) - p).normalize();
    let mut colour = DVec3::splat(KA * AMBIENT);
    let to_point = DVec3::from_array(POINT_POSITION) - p;
    let lights = [
        (
            to_point.normalize(),
            POINT_INTENSITY / to_point.length_squared(),
        ),
        (-DVec3::from_array(SUN_DIRECTION).normalize(), SUN_INTENSITY),
    ];
    for (l, irradiance) in lights {
        let ndl = n.dot(l);
        if ndl > 0.0 {
            let h = (l + v).normalize();
            let specular = KS * n.dot(h).max(0.0).powf(SHININESS);
            colour += (kd * ndl + DVec3::splat(specular)) * irradiance;
        }
    }
    colour
}

/// The exact sphere shaded per pixel centre: the image and where the sphere covers it.
fn exact_sphere_image(width: u32, height: u32) -> Result<(Vec<[f32; 4]>, Vec<bool>), RenderError> {
    let rays = Rays::new(&camera(), width, height)?;
    let mut image = vec![[0.0; 4]; (width * height) as usize];
    let mut hit = vec![false; image.len()];
    for j in 0..height {
        for i in 0..width {
            let (o, d) = rays.ray(f64::from(i) + 0.5, f64::from(j) + 0.5);
            // |o + t d| = 1 with |d| = 1: t^2 + 2 (o.d) t + |o|^2 - 1 = 0, the nearer root.
            let b = o.dot(d);
            let disc = b * b - (o.length_squared() - 1.0);
            if disc < 0.0 {
                continue;
            }
            let t = -b - disc.sqrt();
            if t <= 0.0 {
                continue;
            }
            let p = o + d * t;
            let c = blinn_phong(p, p.normalize());
            let k = (j * width + i) as usize;
            image[k] = [c.x as f32, c.y as f32, c.z as f32, 1.0];
            hit[k] = true;
        }
    }
    Ok((image, hit))
}

pub(super) fn run(bench: &mut Bench<'_>) -> Result<Study, ReportError> {
    let side = side(&bench.config);
    bench.step("shading: the exact sphere");
    let (reference, exact_hit) = exact_sphere_image(side, side)?;
    let base = RenderSettings {
        threads: bench.config.threads,
        ..RenderSettings::new(side, side)
    };
    let mut measurements = Vec::new();
    for &r in rings(&bench.config) {
        let scene = scene(r)?;
        let triangles = scene.triangle_count();
        for (frequency, name) in FREQUENCIES {
            bench.step(&format!("shading: {name}, {triangles} triangles"));
            let s = RenderSettings { frequency, ..base };
            let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, &scene, &s)?;
            let mask: Vec<bool> = exact_hit
                .iter()
                .zip(&frame.pixels)
                .map(|(&hit, p)| hit && p[3] > 0.5)
                .collect();
            measurements.push(Measurement {
                method: format!("{name} {triangles}"),
                family: name.to_owned(),
                function: super::function_name(&Renderer::render),
                time_ms: ms,
                error: image_error(&frame.pixels, &reference, Some(&mask)),
                parameter: Some(triangles as f64),
            });
        }
    }
    let findings = findings(&measurements);
    Ok(Study {
        id: "shading".to_owned(),
        experiment: Experiment::Shading,
        title: "Shading frequency: flat, Gouraud, Phong".to_owned(),
        scene: "a unit UV sphere (rings r, 2r segments) 3.2 units from the eye, Blinn-Phong \
                (p = 48) under an ambient, a point and a directional light; one sample per pixel"
            .to_owned(),
        size: [side, side],
        ground_truth: GroundTruth {
            function: super::function_name(&exact_sphere_image),
            description: format!(
                "each pixel centre's ray intersected with the exact unit sphere in f64 and shaded \
                 there by Blinn-Phong written from its formula, {side} x {side} pixels; compared \
                 where both the sphere and the mesh cover the pixel centre"
            ),
        },
        measurements,
        curves: Vec::new(),
        plot: PlotKind::TimeVsError,
        findings,
    })
}

/// For each frequency, the fewest triangles whose RMSE is below [`THRESHOLD`], and its time.
const THRESHOLD: f64 = 0.01;

fn findings(ms: &[Measurement]) -> Vec<String> {
    FREQUENCIES
        .iter()
        .map(|&(_, name)| {
            let first = ms
                .iter()
                .filter(|m| m.family == name && m.error.rmse < THRESHOLD)
                .min_by(|a, b| a.time_ms.total_cmp(&b.time_ms));
            match first {
                Some(m) => format!(
                    "{name}: RMSE below {THRESHOLD} fastest with {} triangles, {:.2} ms \
                     (RMSE {:.4}).",
                    m.parameter.unwrap_or(0.0),
                    m.time_ms,
                    m.error.rmse
                ),
                None => {
                    format!("{name}: no tessellation measured reaches an RMSE below {THRESHOLD}.")
                }
            }
        })
        .collect()
}
