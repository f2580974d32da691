//! Surface detail: bump mapping (general and the course's), normal mapping and displacement
//! at several tessellation levels, on a sphere covered with round bumps, against the same
//! bumps as geometry tessellated to sub-pixel edges.
//!
//! The ground truth tessellates the sphere until every edge is at most half a pixel on screen
//! and moves the vertices by the height map ([`tessellate_and_displace`], once, outside the
//! renderer), then renders that static mesh with plain Blinn-Phong; every frame, the truth
//! included, uses 4x SSAA. The error counts every pixel, so the silhouette, which bump and
//! normal mapping cannot change, is part of it.

use super::measure::{image_error, time_frames};
use super::{Bench, Config, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study};
use crate::geometry::Mesh;
use crate::geometry::tessellate::AdaptiveOptions;
use crate::math::glam::{Affine3A, Mat4, Vec2, Vec3};
use crate::render::surface::{SurfaceMethod, SurfaceSettings, bump_grid, tessellate_and_displace};
use crate::render::{
    Antialias, Camera, Material, RenderError, RenderSettings, Renderer, Scene, Shader,
};
use crate::shade::Light;
use crate::texture::surface::{NormalMapConvention, bake_normal_map};
use crate::texture::{Texture2D, WrapMode};
use std::sync::Arc;

/// The displacement of a height of 1, in object-space units.
const SCALE: f32 = 0.08;

/// The truth's longest edge on screen, in pixels.
const TRUTH_EDGE_PX: f32 = 0.5;

fn side(config: &Config) -> u32 {
    if config.quick { 96 } else { 384 }
}

/// The displacement rows: the longest edge on screen after tessellation, in pixels.
fn edges_px(config: &Config) -> &'static [f32] {
    if config.quick {
        &[16.0, 4.0, 1.0]
    } else {
        &[32.0, 16.0, 8.0, 4.0, 2.0, 1.0]
    }
}

pub(super) fn measurement_count(config: &Config) -> usize {
    3 + edges_px(config).len() + 1
}

/// The scene without its sphere, the bumpy material and the normal-mapped one.
fn scene() -> Result<(Scene, Material, Material), RenderError> {
    let camera = Camera::look_at(Vec3::new(0.0, 0.35, 3.1), Vec3::ZERO, Vec3::Y);
    let mut s = Scene::new(camera);
    s.background = Vec3::new(0.02, 0.02, 0.03);
    let light = |e: crate::shade::ParameterError| RenderError::Scene(format!("light: {e}"));
    s.lights = vec![
        Light::ambient(Vec3::splat(0.05)).map_err(light)?,
        Light::point(Vec3::new(4.0, 3.0, 4.0), Vec3::splat(30.0)).map_err(light)?,
        Light::point(Vec3::new(-4.0, 1.0, -2.0), Vec3::splat(12.0)).map_err(light)?,
    ];
    let heights = Arc::new(bump_grid(512, 256, 16, 8)?);
    let mut bumpy = Material::diffuse("bumpy", Vec3::new(0.75, 0.55, 0.35));
    bumpy.ks = Vec3::splat(0.3);
    bumpy.shininess = 40.0;
    bumpy.height = Some(Arc::clone(&heights));
    bumpy.bump.scale = SCALE;
    // The normal map the same heights give on the equator's frame: |dP/du| = 2 pi, |dP/dv| = pi.
    let mut mapped = bumpy.clone();
    mapped.height = None;
    mapped.normal_convention = NormalMapConvention::OpenGl;
    mapped.normal_texture = Some(Arc::new(Texture2D::new(bake_normal_map(
        &heights,
        WrapMode::Repeat,
        SCALE,
        std::f32::consts::TAU,
        std::f32::consts::PI,
        NormalMapConvention::OpenGl,
    ))));
    Ok((s, bumpy, mapped))
}

/// `base` with one object, `mesh` in `material`.
fn with_mesh(base: &Scene, mesh: Mesh, material: Material) -> Scene {
    let mut s = base.clone();
    let m = s.add_material(material);
    s.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    s
}

fn sphere() -> Result<Mesh, RenderError> {
    Mesh::uv_sphere(64, 32).map_err(|e| RenderError::Scene(format!("sphere: {e}")))
}

/// The bumps as geometry with edges of at most [`TRUTH_EDGE_PX`] on a `side x side` image,
/// rendered as a plain mesh: the image and its triangle count.
fn subpixel_displacement(
    base: &Scene,
    bumpy: &Material,
    settings: &RenderSettings,
    renderer: &mut Renderer,
) -> Result<(Vec<[f32; 4]>, usize), ReportError> {
    let (w, h) = (settings.width as f32, settings.height as f32);
    let clip = base.camera.projection(w / h, false)? * Mat4::from(base.camera.view()?);
    let project = |p: Vec3| {
        let c = clip * p.extend(1.0);
        (c.w > 0.0).then(|| Vec2::new((c.x / c.w + 1.0) * 0.5 * w, (1.0 - c.y / c.w) * 0.5 * h))
    };
    let heights = bumpy
        .height
        .as_ref()
        .ok_or_else(|| ReportError::Measure("the bumpy material has no height map".into()))?;
    let options = AdaptiveOptions {
        max_edge_px: TRUTH_EDGE_PX,
        max_levels: 16,
    };
    let fine = tessellate_and_displace(&sphere()?, heights, SCALE, project, None, options)?;
    let triangles = fine.triangle_count();
    let plain = Material {
        height: None,
        ..bumpy.clone()
    };
    let scene = with_mesh(base, fine, plain);
    let frame = renderer.render(
        &scene,
        &RenderSettings {
            shader: Shader::BlinnPhong,
            ..*settings
        },
    )?;
    Ok((frame.pixels, triangles))
}

pub(super) fn run(bench: &mut Bench<'_>) -> Result<Study, ReportError> {
    let side = side(&bench.config);
    let (base, bumpy, mapped) = scene()?;
    let settings = RenderSettings {
        antialias: Antialias::Ssaa,
        threads: bench.config.threads,
        ..RenderSettings::new(side, side).with_samples(4)?
    };
    bench.step("surface: the sub-pixel displacement");
    let (reference, truth_triangles) =
        subpixel_displacement(&base, &bumpy, &settings, &mut bench.renderer)?;
    let bump_scene = with_mesh(&base, sphere()?, bumpy);
    let normal_scene = with_mesh(&base, sphere()?, mapped);
    let course = SurfaceSettings {
        method: SurfaceMethod::Course,
        ..SurfaceSettings::default()
    };
    let mut rows: Vec<(String, &str, &Scene, Shader, SurfaceSettings)> = vec![
        (
            "bump, general".to_owned(),
            "bump",
            &bump_scene,
            Shader::Bump,
            SurfaceSettings::default(),
        ),
        (
            "bump, course".to_owned(),
            "bump",
            &bump_scene,
            Shader::Bump,
            course,
        ),
        (
            "normal map".to_owned(),
            "normal map",
            &normal_scene,
            Shader::BlinnPhong,
            SurfaceSettings::default(),
        ),
    ];
    for &px in edges_px(&bench.config) {
        rows.push((
            format!("displacement {px} px"),
            "displacement",
            &bump_scene,
            Shader::Displacement,
            SurfaceSettings::general(px),
        ));
    }
    let mut measurements = Vec::new();
    for (method, family, scene, shader, surface) in rows {
        bench.step(&format!("surface: {method}"));
        let s = RenderSettings {
            shader,
            surface,
            ..settings
        };
        let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, scene, &s)?;
        measurements.push(Measurement {
            method,
            family: family.to_owned(),
            function: super::function_name(&Renderer::render),
            time_ms: ms,
            error: image_error(&frame.pixels, &reference, None),
            parameter: Some(frame.stats.submitted as f64),
        });
    }
    Ok(Study {
        id: "surface".to_owned(),
        experiment: Experiment::Surface,
        title: "Surface detail: bump, normal map, displacement".to_owned(),
        scene: "a UV sphere (64 x 32) under a grid of round bumps (displacement 0.08 of the \
                radius), Blinn-Phong, two point lights; 4x SSAA"
            .to_owned(),
        size: [side, side],
        ground_truth: GroundTruth {
            function: super::function_name(&subpixel_displacement),
            description: format!(
                "the bumps as geometry: the sphere tessellated until every edge is at most \
                 {TRUTH_EDGE_PX} px on screen and displaced by the height map \
                 (`tessellate_and_displace`, {truth_triangles} triangles), rendered as a plain \
                 mesh at 4x SSAA, {side} x {side} pixels; every pixel compared, the silhouette \
                 included"
            ),
        },
        measurements,
        curves: Vec::new(),
        plot: PlotKind::TimeVsError,
        findings: Vec::new(),
    })
}
