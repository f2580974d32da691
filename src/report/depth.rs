//! Depth precision: two surfaces a fixed gap apart, at view distances from 1 to 800, rendered
//! with each depth convention of the renderer (f32 `[0, 1]`, reversed f32 `[0, 1]`, 24-bit
//! unorm), and the fraction of pixels where the far surface wins (they z-fight) against the
//! prediction of exact depth rounded once into the stored format.
//!
//! The scene is a row of tiles, one per distance `d`, each a quad facing the camera and tilted
//! so that its view distance runs from `d (1 - TILT)` at the bottom row to `d (1 + TILT)` at the
//! top (many stored depth values per tile), and behind it the same quad [`GAP`] farther away.
//! The far quads are drawn first, black; the near ones after, white, with the depth test
//! `LESS` (`GREATER` reversed): where the two store the same depth the near one fails and the
//! pixel stays black. The camera sits at the origin looking down -z, so view distance is -z.
//!
//! The ground truth is the exact visibility (every pixel white). The prediction is per pixel:
//! the two view distances under the pixel centre in f64 (`1/z` is affine in screen space on a
//! plane), each through nyquist-math's exact f64 depth ([`ndc_depth`]) and stored once
//! ([`stored_key`]); the pixel is predicted to fight where the two keys are equal. The analytic
//! bound is [`resolvable_distance`]: two surfaces fight at half the pixels where it reaches twice
//! the gap.

use super::measure::{image_error, time_frames};
use super::{
    Bench, Config, Curve, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study,
};
use crate::geometry::Mesh;
use crate::math::depth_precision::{DepthStorage, ndc_depth, resolvable_distance, stored_key};
use crate::math::glam::{Affine3A, Vec3};
use crate::math::{DepthConvention, DepthRange};
use crate::raster::DepthFormat;
use crate::render::{Camera, Material, RenderError, RenderSettings, Renderer, Scene, Shader};
use std::sync::Arc;

/// The camera's planes and vertical field of view.
const NEAR: f32 = 0.1;
const FAR: f32 = 1000.0;
const FOVY_DEGREES: f32 = 60.0;
/// The distance between the two surfaces along the view axis, in world units.
const GAP: f64 = 0.01;
/// Each tile's view distance spans `d (1 - TILT)` to `d (1 + TILT)`.
const TILT: f64 = 0.05;
/// The nearest and farthest tile distances.
const D_FIRST: f64 = 1.0;
const D_LAST: f64 = 800.0;
/// Pixels across a tile.
const TILE_PX: u32 = 8;

/// One depth convention of the renderer, and its description in nyquist-math's terms.
struct Convention {
    name: &'static str,
    reversed: bool,
    format: DepthFormat,
    math: (DepthConvention, DepthStorage),
}

fn conventions() -> [Convention; 3] {
    [
        Convention {
            name: "f32 [0,1]",
            reversed: false,
            format: DepthFormat::Float32,
            math: (DepthRange::ZeroToOne.standard(), DepthStorage::F32),
        },
        Convention {
            name: "f32 [0,1] reversed",
            reversed: true,
            format: DepthFormat::Float32,
            math: (DepthRange::ZeroToOne.reversed(), DepthStorage::F32),
        },
        Convention {
            name: "unorm24 [0,1]",
            reversed: false,
            format: DepthFormat::Unorm24,
            math: (DepthRange::ZeroToOne.standard(), DepthStorage::Unorm24),
        },
    ]
}

/// Tiles across and rows of the image.
fn layout(config: &Config) -> (u32, u32) {
    if config.quick { (16, 32) } else { (64, 64) }
}

pub(super) fn measurement_count() -> usize {
    conventions().len()
}

/// The view distance of tile `i` of `n`: geometric from [`D_FIRST`] to [`D_LAST`].
fn tile_distance(i: u32, n: u32) -> f64 {
    D_FIRST * (D_LAST / D_FIRST).powf(f64::from(i) / f64::from(n - 1))
}

/// The near and far view distances at the bottom and top of tile distance `d`, for the near
/// surface (`offset` 0) or the far one (`offset` [`GAP`]).
fn tile_span(d: f64, offset: f64) -> [f64; 2] {
    [d * (1.0 - TILT) + offset, d * (1.0 + TILT) + offset]
}

/// The tiles at `offset` as one mesh, in front of a camera at the origin looking down -z.
fn tiles(tiles: u32, width: u32, height: u32, offset: f64) -> Result<Mesh, RenderError> {
    let ky = f64::from(FOVY_DEGREES.to_radians() / 2.0).tan();
    let kx = ky * f64::from(width) / f64::from(height);
    let point =
        |xn: f64, yn: f64, z: f64| Vec3::new((xn * kx * z) as f32, (yn * ky * z) as f32, -z as f32);
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for i in 0..tiles {
        let [bottom, top] = tile_span(tile_distance(i, tiles), offset);
        let x0 = -1.0 + 2.0 * f64::from(i) / f64::from(tiles);
        let x1 = -1.0 + 2.0 * f64::from(i + 1) / f64::from(tiles);
        let base = positions.len() as u32;
        positions.extend([
            point(x0, -1.0, bottom),
            point(x1, -1.0, bottom),
            point(x1, 1.0, top),
            point(x0, 1.0, top),
        ]);
        triangles.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
    }
    Mesh::new(positions, triangles).map_err(|e| RenderError::Scene(format!("depth tiles: {e}")))
}

/// The scene: the far tiles (black) first, then the near ones (white).
fn scene(n: u32, width: u32, height: u32) -> Result<Scene, RenderError> {
    let camera = Camera::look_at(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y).with_frustum(
        FOVY_DEGREES.to_radians(),
        NEAR,
        FAR,
    );
    let mut scene = Scene::new(camera);
    let far = scene.add_material(Material::diffuse("far", Vec3::ZERO));
    let near = scene.add_material(Material::diffuse("near", Vec3::ONE));
    scene.add_object(
        Arc::new(tiles(n, width, height, GAP)?),
        Affine3A::IDENTITY,
        far,
    );
    scene.add_object(
        Arc::new(tiles(n, width, height, 0.0)?),
        Affine3A::IDENTITY,
        near,
    );
    Ok(scene)
}

/// Whether pixel `(x, y)` is judged: inside its tile by a pixel, off the first and last rows.
fn judged(x: u32, y: u32, height: u32) -> bool {
    let column = x % TILE_PX;
    column != 0 && column != TILE_PX - 1 && y != 0 && y != height - 1
}

/// The fraction of judged pixels of each tile where `fights(x, y)`.
fn tile_fractions(n: u32, height: u32, mut fights: impl FnMut(u32, u32) -> bool) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let (mut hit, mut all) = (0u32, 0u32);
            for y in 0..height {
                for x in i * TILE_PX..(i + 1) * TILE_PX {
                    if judged(x, y, height) {
                        all += 1;
                        hit += u32::from(fights(x, y));
                    }
                }
            }
            [tile_distance(i, n), f64::from(hit) / f64::from(all.max(1))]
        })
        .collect()
}

/// The prediction: exact depth of both surfaces under each pixel centre, stored once.
fn predicted_fight(c: &Convention, n: u32, height: u32, x: u32, y: u32) -> bool {
    let (near, far) = (f64::from(NEAR), f64::from(FAR));
    let (depth, storage) = c.math;
    let d = tile_distance(x / TILE_PX, n);
    // 0 at the bottom row's edge, 1 at the top's.
    let t = 1.0 - (f64::from(y) + 0.5) / f64::from(height);
    let distance = |[bottom, top]: [f64; 2]| 1.0 / ((1.0 - t) / bottom + t / top);
    let key = |z: f64| stored_key(ndc_depth(near, far, depth, z), depth.range, storage);
    key(distance(tile_span(d, 0.0))) == key(distance(tile_span(d, GAP)))
}

/// The first distance of `curve` where the fraction reaches one half.
fn onset(curve: &[[f64; 2]]) -> Option<f64> {
    curve.iter().find(|p| p[1] >= 0.5).map(|p| p[0])
}

/// The first tile distance where [`resolvable_distance`] reaches twice the gap.
fn analytic_onset(depth: DepthConvention, storage: DepthStorage, n: u32) -> Option<f64> {
    let (near, far) = (f64::from(NEAR), f64::from(FAR));
    (0..n)
        .map(|i| tile_distance(i, n))
        .find(|&d| resolvable_distance(near, far, depth, storage, d) >= 2.0 * GAP)
}

fn distance_text(d: Option<f64>) -> String {
    d.map_or_else(
        || format!("nowhere up to {D_LAST}"),
        |d| format!("from {d:.1}"),
    )
}

pub(super) fn run(bench: &mut Bench<'_>) -> Result<Study, ReportError> {
    let (n, h) = layout(&bench.config);
    let w = n * TILE_PX;
    let scene = scene(n, w, h)?;
    let truth = vec![[1.0f32, 1.0, 1.0, 1.0]; (w * h) as usize];
    let mask: Vec<bool> = (0..w * h).map(|k| judged(k % w, k / w, h)).collect();
    let mut measurements = Vec::new();
    let mut curves = Vec::new();
    let mut findings = Vec::new();
    for c in conventions() {
        bench.step(&format!("depth: {}", c.name));
        let settings = RenderSettings {
            shader: Shader::Unlit,
            depth_format: c.format,
            reversed_depth: c.reversed,
            threads: bench.config.threads,
            ..RenderSettings::new(w, h)
        };
        let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, &scene, &settings)?;
        let measured = tile_fractions(n, h, |x, y| frame.pixels[(y * w + x) as usize][0] < 0.5);
        let predicted = tile_fractions(n, h, |x, y| predicted_fight(&c, n, h, x, y));
        let (depth, storage) = c.math;
        let mean_gap = measured
            .iter()
            .zip(&predicted)
            .map(|(m, p)| (m[1] - p[1]).abs())
            .sum::<f64>()
            / f64::from(n);
        findings.push(format!(
            "{}: surfaces {GAP} apart fight at half the pixels {} as rendered, {} as predicted \
             by exact depth stored once, and {} by the analytic bound; per tile the rendered \
             fraction is within {:.3} of the prediction on average.",
            c.name,
            distance_text(onset(&measured)),
            distance_text(onset(&predicted)),
            distance_text(analytic_onset(depth, storage, n)),
            mean_gap
        ));
        measurements.push(Measurement {
            method: c.name.to_owned(),
            family: c.name.to_owned(),
            function: super::function_name(&Renderer::render),
            time_ms: ms,
            error: image_error(&frame.pixels, &truth, Some(&mask)),
            parameter: onset(&measured),
        });
        curves.push(Curve {
            label: format!("{} rendered", c.name),
            family: c.name.to_owned(),
            points: measured,
            line: false,
        });
        curves.push(Curve {
            label: format!("{} predicted", c.name),
            family: c.name.to_owned(),
            points: predicted,
            line: true,
        });
    }
    let gl = DepthRange::NegOneToOne.standard();
    findings.push(format!(
        "The renderer clips to a [0, 1] depth range (Vulkan's and Direct3D's); OpenGL's [-1, 1] \
         with f32 NDC depth has the analytic bound alone here: surfaces {GAP} apart fight {}.",
        distance_text(analytic_onset(gl, DepthStorage::F32, n))
    ));
    findings.push(
        "The error columns count the pixels where the far surface shows: the RMSE is the square \
         root of their fraction over the whole row of tiles; `parameter` in report.json is the \
         rendered onset distance."
            .to_owned(),
    );
    Ok(Study {
        id: "depth".to_owned(),
        experiment: Experiment::Depth,
        title: "Depth precision: where surfaces 0.01 apart fight".to_owned(),
        scene: format!(
            "{n} tiles at view distances {D_FIRST} to {D_LAST} (geometric), each a quad tilted \
             over +-{}% of its distance with a second quad {GAP} behind it, drawn first; camera \
             near {NEAR}, far {FAR}, {FOVY_DEGREES} degrees; unlit, one sample per pixel",
            TILT * 100.0
        ),
        size: [w, h],
        ground_truth: GroundTruth {
            function: super::function_name(&predicted_fight),
            description: format!(
                "the exact visibility (the near surface everywhere); the plot's prediction: \
                 both surfaces' view distances under each pixel centre in f64, through \
                 nyquist-math's f64 depth of the same projection, stored once in the format, a \
                 fight where the two stored values are equal; {w} x {h} pixels, the pixels on \
                 tile borders and the first and last rows left out"
            ),
        },
        measurements,
        curves,
        plot: PlotKind::FightVsDistance,
        findings,
    })
}
