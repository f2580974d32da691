//! Antialiasing: one sample; MSAA and SSAA at 2, 4, 8 and 16 samples; FXAA on one sample and
//! on MSAA 2x; TAA after 1, 4 and 16 frames of a still camera (and, on the default scene, of a
//! moving one, with each history rule, and the error on the ghost's trail); prefilter-then-sample.
//!
//! Scenes: nyquist-raster's three edge scenes as renderer scenes (`nyquist_render::flat`),
//! judged against their exact-area image (the area of each triangle clipped to each pixel, in
//! f64), and the default scene, judged against the same view rendered at 4 times the size with
//! 16 supersamples per fine pixel (256 shaded samples per pixel, box filtered).

use super::measure::{image_error, time_frames, time_median};
use super::{Bench, Config, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study};
use crate::math::glam::Vec3;
use crate::raster::reference::FlatScene;
use crate::render::post::FxaaSettings;
use crate::render::prefilter::{ConvolutionMethod, PixelFilter, prefilter_and_sample};
use crate::render::reference::supersampled;
use crate::render::taa::{HistoryRule, TemporalAa};
use crate::render::{
    Antialias, PostProcess, RenderSettings, Renderer, Scene, Shader, TextureFilter, default_scene,
    flat,
};

/// One way of antialiasing.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Method {
    /// `n` samples per pixel, multisampled or supersampled (`n = 1`: no antialiasing).
    Samples { n: u32, antialias: Antialias },
    /// FXAA 3.11 (preset 12) after the resolve of `n` samples.
    Fxaa { n: u32 },
    /// TAA (blend weight 0.1, Halton period 8, history `rule`) after `frames` frames of a
    /// still camera, or of one moving sideways by [`CAMERA_STEP`] a frame (the default scene
    /// only).
    Taa {
        frames: u32,
        moving: bool,
        rule: HistoryRule,
    },
    /// Coverage rendered at `rate x rate` samples per pixel (one sample each at `rate` times the
    /// size), low-passed by `filter` (evaluated at the pixel centres, or over the whole fine
    /// plane by `method`), then sampled at the pixel centres (flat scenes only).
    Prefilter {
        rate: u32,
        filter: PixelFilter,
        method: ConvolutionMethod,
    },
}

impl Method {
    fn name(self) -> String {
        match self {
            Method::Samples { n: 1, .. } => "1x".to_owned(),
            Method::Samples {
                n,
                antialias: Antialias::Msaa,
            } => format!("MSAA {n}x"),
            Method::Samples {
                n,
                antialias: Antialias::Ssaa,
            } => format!("SSAA {n}x"),
            Method::Fxaa { n: 1 } => "FXAA".to_owned(),
            Method::Fxaa { n } => format!("MSAA {n}x + FXAA"),
            Method::Taa {
                frames,
                moving,
                rule,
            } => format!(
                "TAA {}{frames} fr{}",
                if moving { "moving " } else { "" },
                rule_suffix(rule)
            ),
            Method::Prefilter {
                rate,
                filter,
                method,
            } => {
                let how = match method {
                    ConvolutionMethod::AtCentres => "",
                    ConvolutionMethod::Separable => ", full separable",
                    ConvolutionMethod::Fft => ", full FFT",
                };
                format!("prefilter {filter:?} {rate}x{rate}{how}")
            }
        }
    }

    fn family(self) -> &'static str {
        match self {
            Method::Samples { n: 1, .. } => "1x",
            Method::Samples {
                antialias: Antialias::Msaa,
                ..
            } => "MSAA",
            Method::Samples {
                antialias: Antialias::Ssaa,
                ..
            } => "SSAA",
            Method::Fxaa { .. } => "FXAA",
            Method::Taa { moving: false, .. } => "TAA",
            Method::Taa {
                moving: true,
                rule: HistoryRule::Clamp,
                ..
            } => "TAA, moving camera",
            Method::Taa { moving: true, .. } => "TAA, moving camera, other history rules",
            Method::Prefilter { .. } => "prefilter",
        }
    }
}

/// The methods measured on every scene, and on the flat ones the prefilters too.
fn methods(flat: bool) -> Vec<Method> {
    let mut m = vec![Method::Samples {
        n: 1,
        antialias: Antialias::Msaa,
    }];
    for antialias in [Antialias::Msaa, Antialias::Ssaa] {
        for n in [2, 4, 8, 16] {
            m.push(Method::Samples { n, antialias });
        }
    }
    m.extend([Method::Fxaa { n: 1 }, Method::Fxaa { n: 2 }]);
    m.extend(TAA_FRAMES.map(|frames| Method::Taa {
        frames,
        moving: false,
        rule: HistoryRule::Clamp,
    }));
    if !flat {
        for rule in MOVING_RULES {
            m.extend(TAA_FRAMES.map(|frames| Method::Taa {
                frames,
                moving: true,
                rule,
            }));
        }
    }
    if flat {
        let prefilter = |rate, filter, method| Method::Prefilter {
            rate,
            filter,
            method,
        };
        for rate in [2, 4, 8, 16] {
            m.push(prefilter(
                rate,
                PixelFilter::Box,
                ConvolutionMethod::AtCentres,
            ));
        }
        m.extend([
            prefilter(4, PixelFilter::Box, ConvolutionMethod::Separable),
            prefilter(4, PixelFilter::Box, ConvolutionMethod::Fft),
            prefilter(4, PixelFilter::Tent, ConvolutionMethod::AtCentres),
        ]);
    }
    m
}

/// The frame counts after which TAA's image is judged.
const TAA_FRAMES: [u32; 3] = [1, 4, 16];

/// The history rules compared on the moving camera, the default first.
const MOVING_RULES: [HistoryRule; 3] = [
    HistoryRule::Clamp,
    HistoryRule::Blend,
    HistoryRule::ClampAndReject,
];

/// Frames a disocclusion counts as part of the ghost's trail (about 1 / alpha).
const TRAIL: u16 = 8;

/// How a method's name tells its history rule (nothing for the default).
fn rule_suffix(rule: HistoryRule) -> &'static str {
    match rule {
        HistoryRule::Clamp => "",
        HistoryRule::Blend => ", blend",
        HistoryRule::ClampAndReject => ", clamp+reject",
    }
}

/// How far the moving camera (eye and target) goes each frame, in world units: on the default
/// scene the sphere and torus move by about 1 to 3 pixels a frame at 480 x 270.
const CAMERA_STEP: Vec3 = Vec3::new(0.04, 0.0, 0.0);

/// The edge scenes (name, scene) at `side x side`.
fn flat_scenes(side: u32) -> [(&'static str, FlatScene); 3] {
    [
        ("slivers", FlatScene::slivers(side, side, 40)),
        ("fan", FlatScene::fan(side, side, 64)),
        (
            "checkerboard",
            FlatScene::checkerboard(side, side, 5.3, 0.37),
        ),
    ]
}

/// The side of the edge scenes, and the default scene's size and reference factor.
fn sizes(config: &Config) -> (u32, [u32; 2], u32) {
    if config.quick {
        (48, [96, 54], 2)
    } else {
        (128, [480, 270], 4)
    }
}

/// The progress steps of [`run`]: every method on every scene, and the default scene's
/// reference.
pub(super) fn measurement_count() -> usize {
    3 * methods(true).len() + methods(false).len() + 1
}

pub(super) fn run(bench: &mut Bench<'_>) -> Result<Vec<Study>, ReportError> {
    let (side, [w, h], factor) = sizes(&bench.config);
    let mut studies = Vec::new();
    for (name, f) in flat_scenes(side) {
        let reference: Vec<[f32; 4]> = f
            .exact_image()
            .iter()
            .map(|&v| [v as f32, v as f32, v as f32, 1.0])
            .collect();
        let settings = RenderSettings {
            shader: Shader::Unlit,
            threads: bench.config.threads,
            ..RenderSettings::new(f.width, f.height)
        };
        let scene = flat::scene_from_flat(&f)?;
        let truth = GroundTruth {
            function: super::function_name(&FlatScene::exact_image),
            description: format!(
                "the exact area of each triangle clipped to each pixel (polygon clipping in f64), \
                 times its grey value, over the background; {side} x {side} pixels"
            ),
        };
        let case = Case {
            id: format!("antialiasing-{name}"),
            title: format!("Antialiasing: {name} (exact area)"),
            description: format!(
                "nyquist-raster's `{name}` edge scene: {} unlit grey triangles in window space",
                f.triangles.len()
            ),
            scene,
            settings,
            reference,
            truth,
            flat: true,
            factor: 1,
        };
        studies.push(study(bench, case)?);
    }
    let scene = default_scene::scene()?;
    let settings = RenderSettings {
        filter: TextureFilter::Anisotropic(16),
        threads: bench.config.threads,
        ..RenderSettings::new(w, h)
    };
    let samples = 16 * factor * factor;
    bench.step(&format!(
        "antialiasing-default: the {samples}-sample reference"
    ));
    let reference = supersampled(&mut bench.renderer, &scene, &settings, factor)?;
    let truth = GroundTruth {
        function: super::function_name(&supersampled),
        description: format!(
            "the same view rendered at {factor} x {factor} times the size ({} x {}) with 16x SSAA, \
             box-downsampled: {samples} shaded samples per pixel (for TAA with a moving camera, each \
             judged frame's own unjittered view, the same way)",
            w * factor,
            h * factor
        ),
    };
    let case = Case {
        id: "antialiasing-default".to_owned(),
        title: "Antialiasing: the default scene".to_owned(),
        description: "the default scene (textured sphere, torus, checkered plane to the horizon, \
                      sky; 16x anisotropic filtering, Blinn-Phong)"
            .to_owned(),
        scene,
        settings,
        reference,
        truth,
        flat: false,
        factor,
    };
    studies.push(study(bench, case)?);
    Ok(studies)
}

/// One scene to antialias, with its reference.
struct Case {
    id: String,
    title: String,
    description: String,
    scene: Scene,
    settings: RenderSettings,
    reference: Vec<[f32; 4]>,
    truth: GroundTruth,
    /// A flat (grey, exact-area) scene, which the prefilters also run on.
    flat: bool,
    /// The reference's supersampling factor, for the references of a moving camera.
    factor: u32,
}

/// Every method on one scene.
fn study(bench: &mut Bench<'_>, case: Case) -> Result<Study, ReportError> {
    let Case {
        id,
        title,
        description,
        scene,
        settings: base,
        reference,
        truth: ground_truth,
        flat,
        factor,
    } = case;
    let (scene, base, reference, id) = (&scene, &base, &reference[..], id.as_str());
    let mut measurements = Vec::new();
    // The moving camera's judged views, shared by the history rules: each one's reference and
    // its one-sample frame.
    let mut views: Vec<MovingView> = Vec::new();
    let mut trails: Vec<(HistoryRule, Trail)> = Vec::new();
    for method in methods(flat) {
        if matches!(method, Method::Taa { frames, .. } if frames != TAA_FRAMES[0]) {
            continue; // measured with the first
        }
        bench.step(&format!("{id}: {}", method.name()));
        let renders = super::function_name(&Renderer::render);
        let mut record = |method: Method,
                          time_ms: f64,
                          image: &[[f32; 4]],
                          function: &str,
                          reference: &[[f32; 4]]| {
            measurements.push(Measurement {
                method: method.name(),
                family: method.family().to_owned(),
                function: function.to_owned(),
                time_ms,
                error: image_error(image, reference, None),
                parameter: None,
            });
        };
        match method {
            Method::Samples { n, antialias } => {
                let s = RenderSettings {
                    antialias,
                    ..base.with_samples(n)?
                };
                let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, scene, &s)?;
                record(method, ms, &frame.pixels, &renders, reference);
            }
            Method::Fxaa { n } => {
                let s = RenderSettings {
                    post: PostProcess::Fxaa(FxaaSettings::default()),
                    ..base.with_samples(n)?
                };
                let (ms, frame) = time_frames(&mut bench.renderer, bench.timing, scene, &s)?;
                record(method, ms, &frame.pixels, &renders, reference);
            }
            Method::Taa { moving, rule, .. } => {
                let motion = moving.then_some((factor, &mut views));
                for out in taa(&mut bench.renderer, scene, base, rule, motion)? {
                    let function = super::function_name(&TemporalAa::accumulate);
                    let method = Method::Taa {
                        frames: out.frames,
                        moving,
                        rule,
                    };
                    let judge = out.reference.as_deref().unwrap_or(reference);
                    record(method, out.ms, &out.image, &function, judge);
                    if let Some(trail) = out.trail {
                        trails.retain(|(r, _)| *r != rule);
                        trails.push((rule, trail));
                    }
                    if out.frames != TAA_FRAMES[0] {
                        bench.step(&format!("{id}: {}", method.name()));
                    }
                }
            }
            Method::Prefilter {
                rate,
                filter,
                method: convolution,
            } => {
                let fine = RenderSettings {
                    width: base.width * rate,
                    height: base.height * rate,
                    ..*base
                };
                let renderer = &mut bench.renderer;
                let (ms, grey) = time_median(bench.timing, || {
                    let frame = renderer.render(scene, &fine)?;
                    let plane: Vec<f32> = frame.pixels.iter().map(|p| p[0]).collect();
                    renderer.recycle(frame);
                    prefilter_and_sample(&plane, rate, base.width, base.height, filter, convolution)
                        .map_err(|e| ReportError::Measure(e.to_string()))
                })?;
                let image: Vec<[f32; 4]> = grey.iter().map(|&v| [v, v, v, 1.0]).collect();
                let function = super::function_name(&prefilter_and_sample);
                record(method, ms, &image, &function, reference);
            }
        }
    }
    let mut findings = findings(&measurements);
    findings.extend(trail_finding(&trails));
    Ok(Study {
        id: id.to_owned(),
        experiment: Experiment::Antialiasing,
        title,
        scene: description,
        size: [base.width, base.height],
        ground_truth,
        measurements,
        curves: Vec::new(),
        plot: PlotKind::TimeVsError,
        findings,
    })
}

/// TAA's image after `frames` frames, the median time of a frame, and for a moving camera the
/// reference of that frame's view and the error on the ghost's trail.
struct TaaImage {
    frames: u32,
    ms: f64,
    image: Vec<[f32; 4]>,
    reference: Option<Vec<[f32; 4]>>,
    trail: Option<Trail>,
}

/// A judged view of the moving camera: its reference and its one-sample frame (untimed).
struct MovingView {
    reference: Vec<[f32; 4]>,
    one_sample: Vec<[f32; 4]>,
}

/// The ghost's trail in a moving camera's judged frame: the pixels disoccluded in the last
/// [`TRAIL`] frames, and the RMSE there of TAA and of one sample against the reference.
#[derive(Clone, Copy, Debug)]
struct Trail {
    frames: u32,
    pixels: usize,
    taa_rmse: f64,
    one_sample_rmse: f64,
}

/// TAA with history `rule` over `TAA_FRAMES`' last count of frames: for each count, the
/// median time of a frame (render plus accumulate, over every frame after the first) and the
/// image. With `moving = Some((factor, views))` the camera moves by [`CAMERA_STEP`] each frame,
/// and each judged frame gets its own reference (its unjittered view supersampled by `factor`,
/// untimed, made once into `views` for every rule).
fn taa(
    renderer: &mut Renderer,
    scene: &Scene,
    base: &RenderSettings,
    rule: HistoryRule,
    mut moving: Option<(u32, &mut Vec<MovingView>)>,
) -> Result<Vec<TaaImage>, ReportError> {
    let mut taa = TemporalAa::new(0.1, 8, rule);
    let last = TAA_FRAMES[TAA_FRAMES.len() - 1];
    let mut times = Vec::new();
    let mut images = Vec::new();
    let mut view = scene.clone();
    for frame_number in 1..=last {
        if moving.is_some() {
            let step = CAMERA_STEP * (frame_number - 1) as f32;
            view.camera.eye = scene.camera.eye + step;
            view.camera.target = scene.camera.target + step;
        }
        let s = taa.next_settings(base);
        let t = std::time::Instant::now();
        let frame = renderer.render(&view, &s)?;
        let out = taa.accumulate(&frame, &view.camera, &s)?;
        let ms = t.elapsed().as_secs_f64() * 1e3;
        renderer.recycle(frame);
        // The first frame only copies itself into the history (and warms up).
        if frame_number > 1 {
            times.push(ms);
        }
        let Some(judged) = TAA_FRAMES.iter().position(|&f| f == frame_number) else {
            continue;
        };
        let (reference, trail) = match &mut moving {
            None => (None, None),
            Some((factor, views)) => {
                if views.len() <= judged {
                    views.push(MovingView {
                        reference: supersampled(renderer, &view, base, *factor)?,
                        one_sample: renderer.render(&view, base)?.pixels,
                    });
                }
                let v = &views[judged];
                let mask: Vec<bool> = out.since_disocclusion.iter().map(|&a| a < TRAIL).collect();
                let pixels = mask.iter().filter(|&&m| m).count();
                let trail = (pixels > 0).then(|| Trail {
                    frames: frame_number,
                    pixels,
                    taa_rmse: image_error(&out.image, &v.reference, Some(&mask)).rmse,
                    one_sample_rmse: image_error(&v.one_sample, &v.reference, Some(&mask)).rmse,
                });
                (Some(v.reference.clone()), trail)
            }
        };
        images.push((frame_number, out.image, reference, trail));
    }
    let ms = super::measure::median(&times);
    Ok(images
        .into_iter()
        .map(|(frames, image, reference, trail)| TaaImage {
            frames,
            ms,
            image,
            reference,
            trail,
        })
        .collect())
}

/// The ghosting each history rule leaves: its error on the trail of the last judged frame.
fn trail_finding(trails: &[(HistoryRule, Trail)]) -> Option<String> {
    let (_, first) = trails.first()?;
    let rules: Vec<String> = trails
        .iter()
        .map(|(rule, t)| {
            let name = match rule {
                HistoryRule::Clamp => "clamp (the default)",
                HistoryRule::Blend => "blend",
                HistoryRule::ClampAndReject => "clamp+reject",
            };
            format!("{name} {:.4}", t.taa_rmse)
        })
        .collect();
    Some(format!(
        "Ghosting: on the trail of the moving camera's frame {} (the {} pixels disoccluded in \
         the last {TRAIL} frames, whose history still holds the occluder) TAA's RMSE is {}, \
         against {:.4} for one sample without TAA.",
        first.frames,
        first.pixels,
        rules.join(", "),
        first.one_sample_rmse
    ))
}

/// What the figures say: MSAA against SSAA at equal samples, and TAA's convergence.
fn findings(ms: &[Measurement]) -> Vec<String> {
    let get = |name: &str| ms.iter().find(|m| m.method == name);
    let mut out = Vec::new();
    if let (Some(one), Some(m4), Some(s4)) = (get("1x"), get("MSAA 4x"), get("SSAA 4x")) {
        out.push(format!(
            "4 samples cut the RMSE from {:.4} (1x) to {:.4} with MSAA and {:.4} with SSAA, \
             MSAA at {:.2}x and SSAA at {:.2}x the time of one sample.",
            one.error.rmse,
            m4.error.rmse,
            s4.error.rmse,
            m4.time_ms / one.time_ms,
            s4.time_ms / one.time_ms
        ));
    }
    if let (Some(m16), Some(s16)) = (get("MSAA 16x"), get("SSAA 16x"))
        && s16.error.rmse > m16.error.rmse * 1.05
    {
        out.push(format!(
            "SSAA 16x is less accurate than MSAA 16x here (RMSE {:.4} against {:.4}): each \
             supersample's texture lookup uses the pixel's uv derivatives, not the sample \
             spacing's, so textures are filtered over the whole pixel and then averaged over it \
             again.",
            s16.error.rmse, m16.error.rmse
        ));
    }
    if let (Some(t1), Some(t16), Some(fx)) = (get("TAA 1 fr"), get("TAA 16 fr"), get("FXAA")) {
        out.push(format!(
            "With a still camera TAA's RMSE goes from {:.4} after 1 frame to {:.4} after 16; \
             FXAA on one sample gives {:.4}.",
            t1.error.rmse, t16.error.rmse, fx.error.rmse
        ));
    }
    if let (Some(m1), Some(m16)) = (get("TAA moving 1 fr"), get("TAA moving 16 fr")) {
        out.push(format!(
            "With the camera moving {} units a frame, TAA's RMSE goes from {:.4} after 1 frame \
             to {:.4} after 16: the history is reprojected along the motion, and what it cannot \
             follow (newly uncovered pixels, the resampling's blur) stays as error.",
            CAMERA_STEP.length(),
            m1.error.rmse,
            m16.error.rmse
        ));
    }
    out
}
