//! Texture filtering through the renderer: every [`TextureFilter`] the renderer exposes, on a
//! checkered plane seen at a grazing angle and one seen from above, minified; and beside them
//! nyquist-texture's other filters (bicubic, nearest-mipmap, ripmap, summed-area table,
//! anisotropic 2x to 8x), which the renderer does not expose, run by [`Texture2D::sample`] on
//! the same pixels without rasterization (one thread; the time is the lookups' alone).
//!
//! The ground truth integrates the texture over each pixel's exact footprint: the pixel's
//! square is sampled on an `n x n` grid (`n` at least 16, and at least the number of texels
//! the pixel spans, so that every lookup is a magnification), each grid point's ray is
//! intersected with the plane in f64, and the texture is read there with a bilinear lookup
//! written here (texel centres at half-integers, repeat wrap, `row = (1 - v) h`), not with
//! nyquist-texture's filters. Only pixels whose four corners lie on the plane are compared.

use super::measure::{image_error, time_frames, time_median};
use super::rays::Rays;
use super::{Bench, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study};
use crate::geometry::Mesh;
use crate::math::glam::{Affine3A, DVec2, DVec3, Vec2, Vec3};
use crate::render::{
    Camera, Material, RenderError, RenderSettings, Renderer, Scene, Shader, TextureFilter,
    default_scene,
};
use crate::texture::{Cubic, Derivatives, Sampler, Texture2D};
use std::sync::Arc;

/// Every filter of [`TextureFilter`], cheapest first.
const FILTERS: [(TextureFilter, &str); 5] = [
    (TextureFilter::Nearest, "nearest"),
    (TextureFilter::Bilinear, "bilinear"),
    (TextureFilter::Trilinear, "trilinear"),
    (TextureFilter::Anisotropic, "anisotropic 16x"),
    (TextureFilter::Ewa, "EWA"),
];

/// nyquist-texture's filters that the renderer does not expose, run by [`Texture2D::sample`]
/// on each pixel centre's exact uv and its differences across the pixel.
fn samplers() -> [(&'static str, Sampler); 7] {
    [
        ("bicubic", Sampler::bicubic(Cubic::CatmullRom)),
        ("nearest-mipmap", Sampler::nearest_mip()),
        ("ripmap", Sampler::ripmap()),
        ("SAT", Sampler::summed_area()),
        ("anisotropic 2x", Sampler::anisotropic(2.0)),
        ("anisotropic 4x", Sampler::anisotropic(4.0)),
        ("anisotropic 8x", Sampler::anisotropic(8.0)),
    ]
}

/// The most grid points per pixel side of the reference; pixels spanning more texels than
/// this are left out of the comparison (and counted).
const MAX_RATE: u32 = 128;

/// The side of the checker texture in texels, and of its cells.
const TEXTURE_SIDE: u32 = 128;
const CELL: u32 = 16;

/// A plane `y = 0`, `x` in `[-HALF_X, HALF_X]`, `z` in `[z_far, Z_NEAR]`, textured with the
/// checker repeating every `period` world units, and the camera that sees it.
#[derive(Clone, Copy, Debug)]
struct PlaneView {
    name: &'static str,
    what: &'static str,
    camera: Camera,
    z_far: f64,
    period: f64,
}

const HALF_X: f64 = 12.0;
const Z_NEAR: f64 = 1.0;

fn views(quick: bool) -> [PlaneView; 2] {
    [
        PlaneView {
            name: "grazing",
            what: "a checkered plane from 1 unit above, looking 6 degrees down, to 12 units away",
            camera: Camera::look_at(Vec3::new(0.0, 1.0, 1.0), Vec3::new(0.0, 0.0, -8.0), Vec3::Y),
            // Near enough that a pixel spans at most about 40 texels at either size.
            z_far: if quick { -5.0 } else { -11.0 },
            period: 2.0,
        },
        PlaneView {
            name: "minified",
            what: "a fine checkered plane seen from 6 units straight above",
            camera: Camera::look_at(
                Vec3::new(0.0, 6.0, -3.0),
                Vec3::new(0.0, 0.0, -3.0),
                Vec3::new(0.0, 0.0, -1.0),
            ),
            z_far: -11.0,
            period: 0.5,
        },
    ]
}

/// Image size.
fn size(quick: bool) -> [u32; 2] {
    if quick { [160, 90] } else { [320, 180] }
}

pub(super) fn measurement_count() -> usize {
    2 * (FILTERS.len() + samplers().len() + 1)
}

/// Per pixel whose centre sees the plane: its index, the exact uv there and the uv
/// differences across the pixel (`uv(x + 1/2) - uv(x - 1/2)`, the same along y).
fn pixel_footprints(
    view: &PlaneView,
    width: u32,
    height: u32,
) -> Result<Vec<(usize, Vec2, Derivatives)>, RenderError> {
    let rays = Rays::new(&view.camera, width, height)?;
    let uv_at = |x: f64, y: f64| ground(&rays, x, y).map(|p| view.uv(p.x, p.z));
    let mut out = Vec::new();
    for j in 0..height {
        for i in 0..width {
            let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
            let points = (
                uv_at(x, y),
                uv_at(x + 0.5, y),
                uv_at(x - 0.5, y),
                uv_at(x, y + 0.5),
                uv_at(x, y - 0.5),
            );
            if let (Some(c), Some(r), Some(l), Some(d), Some(u)) = points {
                let (dx, dy) = (r - l, d - u);
                let duv = Derivatives {
                    dudx: dx.x as f32,
                    dvdx: dx.y as f32,
                    dudy: dy.x as f32,
                    dvdy: dy.y as f32,
                };
                let k = (j * width + i) as usize;
                out.push((k, Vec2::new(c.x as f32, c.y as f32), duv));
            }
        }
    }
    Ok(out)
}

impl PlaneView {
    /// The plane as a mesh (uv = `((x + HALF_X) / period, (Z_NEAR - z) / period)`).
    fn mesh(&self) -> Result<Mesh, RenderError> {
        let (x0, x1, z0, z1) = (-HALF_X, HALF_X, Z_NEAR, self.z_far);
        let corner = |x: f64, z: f64| (Vec3::new(x as f32, 0.0, z as f32), self.uv(x, z));
        let corners = [
            corner(x0, z0),
            corner(x1, z0),
            corner(x1, z1),
            corner(x0, z1),
        ];
        let bad = |e: crate::geometry::MeshError| RenderError::Scene(format!("plane: {e}"));
        Mesh::new(corners.map(|c| c.0).to_vec(), vec![[0, 1, 2], [0, 2, 3]])
            .and_then(|m| m.with_normals(vec![Vec3::Y; 4]))
            .and_then(|m| {
                m.with_uvs(
                    corners
                        .map(|c| Vec2::new(c.1.x as f32, c.1.y as f32))
                        .to_vec(),
                )
            })
            .map_err(bad)
    }

    /// The texture coordinates of the plane point `(x, 0, z)`.
    fn uv(&self, x: f64, z: f64) -> DVec2 {
        DVec2::new((x + HALF_X) / self.period, (Z_NEAR - z) / self.period)
    }

    /// The scene: the plane, unlit, with `texture`.
    fn scene(&self, texture: &Arc<Texture2D>) -> Result<Scene, RenderError> {
        let mut scene = Scene::new(self.camera);
        let m = scene.add_material(
            Material::diffuse("checker", Vec3::ONE).with_kd_texture(Arc::clone(texture)),
        );
        scene.add_object(Arc::new(self.mesh()?), Affine3A::IDENTITY, m);
        Ok(scene)
    }
}

/// The point of `y = 0` that the ray through window point `(x, y)` reaches, if it goes down.
fn ground(rays: &Rays, x: f64, y: f64) -> Option<DVec3> {
    let (o, d) = rays.ray(x, y);
    (d.y < 0.0 && o.y > 0.0).then(|| o + d * (-o.y / d.y))
}

/// The reference's own bilinear lookup: texel centres at half-integers, repeat wrap, v up.
fn bilinear(texture: &Texture2D, uv: DVec2) -> DVec3 {
    let image = texture.image();
    let (w, h) = (i64::from(image.width()), i64::from(image.height()));
    let x = uv.x * w as f64 - 0.5;
    let y = (1.0 - uv.y) * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |i: i64, j: i64| {
        let t = image.fetch(i.rem_euclid(w) as u32, j.rem_euclid(h) as u32);
        DVec3::new(f64::from(t.x), f64::from(t.y), f64::from(t.z))
    };
    let (i, j) = (x0 as i64, y0 as i64);
    let top = texel(i, j).lerp(texel(i + 1, j), fx);
    let bottom = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
    top.lerp(bottom, fy)
}

/// The reference image, the mask of pixels compared, the largest footprint in texels and the
/// number of pixels left out for spanning more than [`MAX_RATE`] texels.
struct Footprints {
    image: Vec<[f32; 4]>,
    mask: Vec<bool>,
    max_texels: f64,
    too_wide: usize,
}

/// Integrate `texture` over each pixel's footprint on the plane of `view` (see the module
/// docs).
fn footprint_reference(
    view: &PlaneView,
    texture: &Texture2D,
    width: u32,
    height: u32,
) -> Result<Footprints, RenderError> {
    let rays = Rays::new(&view.camera, width, height)?;
    let texels = DVec2::new(f64::from(texture.width()), f64::from(texture.height()));
    let on_plane = |p: DVec3| p.x.abs() <= HALF_X && p.z <= Z_NEAR && p.z >= view.z_far;
    let uv_at = |x: f64, y: f64| {
        ground(&rays, x, y)
            .filter(|&p| on_plane(p))
            .map(|p| view.uv(p.x, p.z))
    };
    let n_pixels = (width * height) as usize;
    let mut out = Footprints {
        image: vec![[0.0; 4]; n_pixels],
        mask: vec![false; n_pixels],
        max_texels: 0.0,
        too_wide: 0,
    };
    for j in 0..height {
        for i in 0..width {
            let (x, y) = (f64::from(i), f64::from(j));
            let corners = [
                uv_at(x, y),
                uv_at(x + 1.0, y),
                uv_at(x + 1.0, y + 1.0),
                uv_at(x, y + 1.0),
            ];
            let Some(c) = corners.into_iter().collect::<Option<Vec<DVec2>>>() else {
                continue;
            };
            // The longest pixel edge on the texture, in texels.
            let span = (0..4)
                .map(|k| ((c[(k + 1) % 4] - c[k]) * texels).abs().max_element())
                .fold(0.0f64, f64::max);
            out.max_texels = out.max_texels.max(span);
            if span > f64::from(MAX_RATE) {
                out.too_wide += 1;
                continue;
            }
            let n = (span.ceil() as u32).clamp(16, MAX_RATE);
            let mut sum = DVec3::ZERO;
            let mut count = 0u32;
            for b in 0..n {
                for a in 0..n {
                    let sx = x + (f64::from(a) + 0.5) / f64::from(n);
                    let sy = y + (f64::from(b) + 0.5) / f64::from(n);
                    if let Some(uv) = uv_at(sx, sy) {
                        sum += bilinear(texture, uv);
                        count += 1;
                    }
                }
            }
            let mean = sum / f64::from(count.max(1));
            let k = (j * width + i) as usize;
            out.image[k] = [mean.x as f32, mean.y as f32, mean.z as f32, 1.0];
            out.mask[k] = true;
        }
    }
    Ok(out)
}

pub(super) fn run(bench: &mut Bench<'_>) -> Result<Vec<Study>, ReportError> {
    let [w, h] = size(bench.config.quick);
    let texture = Arc::new(default_scene::checker(
        TEXTURE_SIDE,
        TEXTURE_SIDE / CELL,
        Vec3::splat(0.8),
        Vec3::splat(0.05),
    )?);
    let mut studies = Vec::new();
    for view in views(bench.config.quick) {
        let id = format!("texture-{}", view.name);
        bench.step(&format!("{id}: the footprint reference"));
        let truth = footprint_reference(&view, &texture, w, h)?;
        let settings = RenderSettings {
            shader: Shader::Unlit,
            threads: bench.config.threads,
            ..RenderSettings::new(w, h)
        };
        let scene = view.scene(&texture)?;
        let mut measurements = Vec::new();
        for (filter, name) in FILTERS {
            bench.step(&format!("{id}: {name}"));
            let s = RenderSettings { filter, ..settings };
            let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, &scene, &s)?;
            measurements.push(Measurement {
                method: name.to_owned(),
                family: name.to_owned(),
                function: super::function_name(&Renderer::render),
                time_ms: ms,
                error: image_error(&frame.pixels, &truth.image, Some(&truth.mask)),
                parameter: None,
            });
        }
        let footprints = pixel_footprints(&view, w, h)?;
        for (name, sampler) in samplers() {
            bench.step(&format!("{id}: {name} (sampler)"));
            let mut image = vec![[0.0f32; 4]; (w * h) as usize];
            let (ms, ()) = time_median(bench.timing, || {
                for &(k, uv, duv) in &footprints {
                    let c = texture.sample(&sampler, uv, duv);
                    image[k] = [c.x, c.y, c.z, 1.0];
                }
                Ok(())
            })?;
            measurements.push(Measurement {
                method: format!("{name} (sampler)"),
                family: "sampler only".to_owned(),
                function: super::function_name(&Texture2D::sample),
                time_ms: ms,
                error: image_error(&image, &truth.image, Some(&truth.mask)),
                parameter: None,
            });
        }
        let mut findings = vec![format!(
            "The reference took 16 x 16 to {MAX_RATE} x {MAX_RATE} lookups per pixel; the widest \
             pixel spans {:.1} texels{}.",
            truth.max_texels,
            match truth.too_wide {
                0 => String::new(),
                n => format!(" ({n} pixels spanning more than {MAX_RATE} were left out)"),
            }
        )];
        findings.extend(default_filter_finding(&measurements));
        findings.push(
            "Methods marked (sampler) are nyquist-texture filters the renderer does not expose, \
             timed as the lookups alone on one thread (no rasterization, no interpolation), so \
             their times are lower bounds beside the renderer's frames."
                .to_owned(),
        );
        findings.push(
            "The reference is the box average over the pixel's footprint; a filter with a wider \
             kernel (EWA's Gaussian reaches beyond the pixel) blurs more than the box, and that \
             blur counts as error here."
                .to_owned(),
        );
        studies.push(Study {
            id,
            experiment: Experiment::Texture,
            title: format!("Texture filtering: {} plane", view.name),
            scene: format!(
                "{}: a {TEXTURE_SIDE} x {TEXTURE_SIDE} sRGB checker of {CELL}-texel cells, \
                 repeating every {} units, unlit, one sample per pixel",
                view.what, view.period
            ),
            size: [w, h],
            ground_truth: GroundTruth {
                function: super::function_name(&footprint_reference),
                description: format!(
                    "the texture integrated over each pixel's footprint: n x n rays per pixel \
                     (n from 16 up to the texels the pixel spans, at most {MAX_RATE}) intersected \
                     with the plane in f64, each read by a bilinear lookup of the base level \
                     written for the reference; pixels whose corners all lie on the plane, \
                     {} x {} pixels",
                    w, h
                ),
            },
            measurements,
            plot: PlotKind::TimeVsError,
            findings,
        });
    }
    Ok(studies)
}

/// Which filter the renderer uses by default, and what the figures say about it.
fn default_filter_finding(ms: &[Measurement]) -> Option<String> {
    let get = |name: &str| ms.iter().find(|m| m.method == name);
    let (tri, aniso) = (get("trilinear")?, get("anisotropic 16x")?);
    Some(format!(
        "`RenderSettings::new` uses trilinear, the cheapest filter that reads the pyramid and so \
         does not alias when minified; `nyquist render` uses anisotropic 16x for the default \
         scene, whose plane reaches the horizon, where trilinear blurs along the view. Here \
         anisotropic's RMSE is {:.4} against trilinear's {:.4}, at {:.2}x its time.",
        aniso.error.rmse,
        tri.error.rmse,
        aniso.time_ms / tri.time_ms
    ))
}
