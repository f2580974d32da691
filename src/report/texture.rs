//! Texture filtering through the renderer: every [`TextureFilter`], anisotropic at 2 to 16
//! probes, on a checkered plane seen at a grazing angle, one seen from above, minified, and a
//! zone plate on a tilted plane.
//!
//! The ground truth integrates the texture over each pixel's exact footprint: the pixel's
//! square is sampled on an `n x n` grid (`n` at least 16, and at least the number of texels
//! the pixel spans, so that every lookup is a magnification), each grid point's ray is
//! intersected with the plane in f64, and the texture is read there with a bilinear lookup
//! written here (texel centres at half-integers, repeat wrap, `row = (1 - v) h`), not with
//! nyquist-texture's filters. Only pixels whose four corners lie on the plane are compared.

use super::measure::{image_error, time_frames};
use super::rays::Rays;
use super::{Bench, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study};
use crate::geometry::Mesh;
use crate::math::glam::{Affine3A, DVec2, DVec3, Vec2, Vec3};
use crate::render::{
    Camera, Material, RenderError, RenderSettings, Renderer, Scene, Shader, TextureFilter,
    default_scene,
};
use crate::texture::Texture2D;
use crate::texture::reference::zone_plate_texture;
use std::sync::Arc;

/// Every filter of [`TextureFilter`], cheapest first, anisotropic at 2, 4, 8 and 16 probes.
fn filters() -> Vec<(TextureFilter, String)> {
    let mut out = Vec::new();
    for f in TextureFilter::ALL {
        if let TextureFilter::Anisotropic(_) = f {
            for n in [2u8, 4, 8, 16] {
                out.push((TextureFilter::Anisotropic(n), format!("anisotropic {n}x")));
            }
        } else {
            let name = match f {
                TextureFilter::SummedArea => "SAT".to_owned(),
                TextureFilter::Ewa => "EWA".to_owned(),
                other => other.name().to_owned(),
            };
            out.push((f, name));
        }
    }
    out
}

/// The most grid points per pixel side of the reference; pixels spanning more texels than
/// this are left out of the comparison (and counted).
const MAX_RATE: u32 = 128;

/// The side of the checker texture in texels, and of its cells.
const TEXTURE_SIDE: u32 = 128;
const CELL: u32 = 16;

/// The texture of a view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pattern {
    /// The sRGB checker of [`TEXTURE_SIDE`] texels in cells of [`CELL`].
    Checker,
    /// nyquist-texture's 512 x 512 zone plate (f32 texels).
    ZonePlate,
}

/// A plane `y = 0`, `x` in `[-HALF_X, HALF_X]`, `z` in `[z_far, Z_NEAR]`, textured with
/// `pattern` repeating every `period` world units, and the camera that sees it.
#[derive(Clone, Copy, Debug)]
struct PlaneView {
    name: &'static str,
    what: &'static str,
    camera: Camera,
    z_far: f64,
    period: f64,
    pattern: Pattern,
}

const HALF_X: f64 = 12.0;
const Z_NEAR: f64 = 1.0;

fn views(quick: bool) -> [PlaneView; 3] {
    [
        PlaneView {
            name: "grazing",
            what: "a checkered plane from 1 unit above, looking 6 degrees down, to 12 units away",
            camera: Camera::look_at(Vec3::new(0.0, 1.0, 1.0), Vec3::new(0.0, 0.0, -8.0), Vec3::Y),
            // Near enough that a pixel spans at most about 40 texels at either size.
            z_far: if quick { -5.0 } else { -11.0 },
            period: 2.0,
            pattern: Pattern::Checker,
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
            pattern: Pattern::Checker,
        },
        PlaneView {
            name: "zone-plate",
            what: "a zone plate on a plane from 3 units above, looking 27 degrees down",
            camera: Camera::look_at(Vec3::new(0.0, 3.0, 1.0), Vec3::new(0.0, 0.0, -5.0), Vec3::Y),
            z_far: -11.0,
            period: 3.0,
            pattern: Pattern::ZonePlate,
        },
    ]
}

/// Image size.
fn size(quick: bool) -> [u32; 2] {
    if quick { [160, 90] } else { [320, 180] }
}

pub(super) fn measurement_count() -> usize {
    views(false).len() * (filters().len() + 1)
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
    let checker = Arc::new(default_scene::checker(
        TEXTURE_SIDE,
        TEXTURE_SIDE / CELL,
        Vec3::splat(0.8),
        Vec3::splat(0.05),
    )?);
    let zone_plate = Arc::new(zone_plate_texture());
    let mut studies = Vec::new();
    for view in views(bench.config.quick) {
        let texture = match view.pattern {
            Pattern::Checker => &checker,
            Pattern::ZonePlate => &zone_plate,
        };
        let id = format!("texture-{}", view.name);
        bench.step(&format!("{id}: the footprint reference"));
        let truth = footprint_reference(&view, texture, w, h)?;
        let settings = RenderSettings {
            shader: Shader::Unlit,
            threads: bench.config.threads,
            ..RenderSettings::new(w, h)
        };
        let scene = view.scene(texture)?;
        let mut measurements = Vec::new();
        for (filter, name) in filters() {
            bench.step(&format!("{id}: {name}"));
            let s = RenderSettings { filter, ..settings };
            let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, &scene, &s)?;
            measurements.push(Measurement {
                method: name.clone(),
                family: match filter {
                    TextureFilter::Anisotropic(_) => "anisotropic".to_owned(),
                    _ => name,
                },
                function: super::function_name(&Renderer::render),
                time_ms: ms,
                error: image_error(&frame.pixels, &truth.image, Some(&truth.mask)),
                parameter: match filter {
                    TextureFilter::Anisotropic(n) => Some(f64::from(n)),
                    _ => None,
                },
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
            "The reference is the box average over the pixel's footprint; a filter with a wider \
             kernel (EWA's Gaussian reaches beyond the pixel) blurs more than the box, and that \
             blur counts as error here, as does the box blur that SAT and ripmap add across an \
             oblique footprint's bounding box."
                .to_owned(),
        );
        let what = match view.pattern {
            Pattern::Checker => {
                format!("a {TEXTURE_SIDE} x {TEXTURE_SIDE} sRGB checker of {CELL}-texel cells")
            }
            Pattern::ZonePlate => "the 512 x 512 f32 zone plate 0.5 + 0.5 cos(pi r^2 / 512) \
                 (`nyquist_texture::reference::zone_plate_texture`)"
                .to_owned(),
        };
        studies.push(Study {
            id,
            experiment: Experiment::Texture,
            title: format!("Texture filtering: {} plane", view.name.replace('-', " ")),
            scene: format!(
                "{}: {what}, repeating every {} units, unlit, one sample per pixel",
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
            curves: Vec::new(),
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
