//! `nyquist report`: speed against error for every approximate choice, in one run.
//!
//! Each experiment renders through the public API (the one [`Renderer`], or the crates' public
//! functions), times every method as the median of several runs after untimed warm-up runs,
//! and measures its error against a ground truth computed by a different function, named in
//! the report with how it is computed and at what resolution:
//!
//! | experiment | methods | ground truth |
//! |---|---|---|
//! | [`Experiment::Antialiasing`] | 1x, MSAA and SSAA 2 to 16, FXAA, TAA, prefilter | exact-area coverage; 256 samples per pixel |
//! | [`Experiment::Texture`] | every [`TextureFilter`](crate::render::TextureFilter) | the texture integrated over each pixel |
//! | [`Experiment::Shading`] | flat, Gouraud, Phong on 24 to 20,448 triangles | per-pixel shading of the exact sphere |
//! | [`Experiment::Convolution`] | direct dense, separable, FFT | the direct sum in f64 |
//! | [`Experiment::Surface`] | bump, normal map, displacement at 32 to 1 px edges | displacement at 0.5 px edges |
//! | [`Experiment::Depth`] | f32, reversed f32 and 24-bit unorm depth | exact visibility; exact depth stored once |
//!
//! [`run`] returns the [`Study`]s (one per experiment and scene); [`write()`] turns them into
//! `report.md`, `report.json` and one PNG plot per study, all in one folder.
//!
//! ```
//! use nyquist::report::{Experiment, parse_only};
//! assert_eq!(parse_only("texture,shading").unwrap(), [Experiment::Texture, Experiment::Shading]);
//! assert!(parse_only("nosuch").is_err());
//! ```

mod antialias;
mod budget;
mod convolution;
mod depth;
mod measure;
mod plot;
mod rays;
mod shading;
mod surface;
mod texture;
mod write;

pub use budget::{Picks, pareto_front, picks};
pub use write::{summary_table, write};

use crate::render::{RenderError, Renderer};
use serde::Serialize;
use std::fmt;

/// One experiment of the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Experiment {
    /// Antialiasing: sample counts, MSAA and SSAA, FXAA, TAA and prefiltering, on the
    /// exact-area edge scenes and on the default scene.
    Antialiasing,
    /// Texture filtering through the renderer, on a plane at a grazing angle and a minified one.
    Texture,
    /// Shading frequency on spheres of growing tessellation.
    Shading,
    /// Direct against FFT convolution over kernel sizes.
    Convolution,
    /// Bump, normal and displacement mapping against sub-pixel displacement.
    Surface,
    /// Depth precision: where two surfaces a fixed gap apart z-fight, per depth convention.
    Depth,
}

impl Experiment {
    /// Every experiment, in the order the report runs and shows them.
    pub const ALL: [Experiment; 6] = [
        Experiment::Antialiasing,
        Experiment::Texture,
        Experiment::Shading,
        Experiment::Convolution,
        Experiment::Surface,
        Experiment::Depth,
    ];

    /// The name `--only` takes.
    pub fn name(self) -> &'static str {
        match self {
            Experiment::Antialiasing => "antialiasing",
            Experiment::Texture => "texture",
            Experiment::Shading => "shading",
            Experiment::Convolution => "convolution",
            Experiment::Surface => "surface",
            Experiment::Depth => "depth",
        }
    }

    /// The experiment called `name` (see [`Experiment::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.name() == name.trim())
    }
}

/// The experiments named in a comma-separated list, in the list's order without repeats.
///
/// # Errors
/// [`ReportError::UnknownExperiment`] for a name that is not one of [`Experiment::ALL`], or an
/// empty list.
pub fn parse_only(list: &str) -> Result<Vec<Experiment>, ReportError> {
    let mut out = Vec::new();
    for name in list.split(',') {
        let e = Experiment::parse(name)
            .ok_or_else(|| ReportError::UnknownExperiment(name.trim().to_owned()))?;
        if !out.contains(&e) {
            out.push(e);
        }
    }
    Ok(out)
}

/// What to run and how big.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Config {
    /// Small images, few kernel sizes and tessellations, fewer timed runs: the whole report in
    /// seconds, for CI.
    pub quick: bool,
    /// Threads of the renderer (1 or more).
    pub threads: usize,
    /// The experiments to run.
    pub only: Vec<Experiment>,
}

impl Config {
    /// Every experiment at full size on one thread.
    pub fn new() -> Self {
        Self {
            quick: false,
            threads: 1,
            only: Experiment::ALL.to_vec(),
        }
    }

    /// The untimed warm-up runs and the timed runs of each method.
    fn timing(&self) -> measure::Timing {
        if self.quick {
            measure::Timing {
                warmup: 1,
                runs: 3,
                min_total_ms: 0.0,
            }
        } else {
            measure::Timing {
                warmup: 2,
                runs: 7,
                min_total_ms: 200.0,
            }
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Self::new()
    }
}

/// Why a report could not be made.
#[derive(Debug)]
pub enum ReportError {
    /// `--only` named no experiment of [`Experiment::ALL`].
    UnknownExperiment(String),
    /// The thread count is 0 or beyond the machine's limit.
    Threads(String),
    /// A render failed.
    Render(RenderError),
    /// A measurement other than a render failed (convolution, prefilter).
    Measure(String),
    /// A plot could not be drawn.
    Plot(String),
    /// An output could not be written.
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReportError::UnknownExperiment(name) => {
                let names: Vec<&str> = Experiment::ALL.iter().map(|e| e.name()).collect();
                write!(
                    f,
                    "unknown experiment '{name}': expected a comma-separated list of {}",
                    names.join(", ")
                )
            }
            ReportError::Threads(message) => write!(f, "{message}"),
            ReportError::Render(e) => write!(f, "render: {e}"),
            ReportError::Measure(message) => write!(f, "measurement: {message}"),
            ReportError::Plot(message) => write!(f, "plot: {message}"),
            ReportError::Write { path, message } => {
                write!(f, "cannot write {}: {message}", path.display())
            }
        }
    }
}

impl std::error::Error for ReportError {}

impl From<RenderError> for ReportError {
    fn from(e: RenderError) -> Self {
        ReportError::Render(e)
    }
}

/// How a study's plot shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    /// Time (x) against RMSE (y), both logarithmic, the Pareto front drawn.
    TimeVsError,
    /// Time (y) against each measurement's parameter (x), one line per family: the crossover.
    TimeVsParameter,
    /// The study's [`Curve`]s: the fraction of pixels that z-fight (y) against view distance
    /// (x, logarithmic).
    FightVsDistance,
}

/// A series of a study's plot beyond its measurements: points `[x, y]`, drawn as a line or as
/// dots, coloured by family.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve {
    /// The legend's label.
    pub label: String,
    /// The family, coloured as its measurements.
    pub family: String,
    /// The points, in order of x.
    pub points: Vec<[f64; 2]>,
    /// A line (else dots).
    pub line: bool,
}

/// The reference a study's errors are measured against.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroundTruth {
    /// The function that computes it (its Rust path, from [`std::any::type_name_of_val`]).
    pub function: String,
    /// How it is computed and at what resolution.
    pub description: String,
}

/// The error of one method's output against the ground truth.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ErrorFigures {
    /// Root-mean-square error in linear values (RGB clamped to `[0, 1]` for images).
    pub rmse: f64,
    /// PSNR in dB for a peak of 1; `None` when the RMSE is 0.
    pub psnr_db: Option<f64>,
    /// The largest absolute error: the worst pixel's worst channel, linear.
    pub max: f64,
    /// RMSE of the 8-bit sRGB-encoded output against the encoded reference, in 8-bit steps
    /// (images only).
    pub rmse_srgb8: Option<f64>,
    /// PSNR of the 8-bit sRGB output in dB for a peak of 255 (images only; `None` when exact).
    pub psnr_srgb8_db: Option<f64>,
    /// How many values (pixels, or plane samples) were compared.
    pub compared: usize,
}

/// One method's figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Measurement {
    /// The method, as the report names it ("MSAA 4x", "Gouraud, 528 triangles").
    pub method: String,
    /// Its family, which the plot colours alike ("MSAA", "Gouraud", "FFT").
    pub family: String,
    /// The function that computes the method's output (its Rust path).
    pub function: String,
    /// The median time of the timed runs, in milliseconds.
    pub time_ms: f64,
    /// The error against the study's ground truth.
    pub error: ErrorFigures,
    /// The quantity the method varies along, where there is one (triangles, kernel width).
    pub parameter: Option<f64>,
}

/// One experiment on one scene: the methods' figures against one ground truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Study {
    /// A short identifier, also the plot's file name (`antialiasing-fan` -> `antialiasing-fan.png`).
    pub id: String,
    /// The experiment.
    pub experiment: Experiment,
    /// The title of its section and plot.
    pub title: String,
    /// What the scene is.
    pub scene: String,
    /// Image (or plane) width and height.
    pub size: [u32; 2],
    /// The reference.
    pub ground_truth: GroundTruth,
    /// The measurements, in the order run.
    pub measurements: Vec<Measurement>,
    /// Further series the plot draws (empty for most studies).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<Curve>,
    /// How the plot shows it.
    pub plot: PlotKind,
    /// What the figures say that the table alone does not (computed from them).
    pub findings: Vec<String>,
}

/// The whole report: the machine, the settings and every study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The CPU's model name (from `/proc/cpuinfo`, else "unknown CPU").
    pub cpu: String,
    /// Whether the small sizes of `--quick` were used.
    pub quick: bool,
    /// The renderer's threads.
    pub threads: usize,
    /// Untimed warm-up runs per method.
    pub warmup_runs: u32,
    /// Timed runs per method at least (the median is reported).
    pub timed_runs: u32,
    /// More timed runs while a method's add up to less than this (milliseconds).
    pub min_timed_ms: f64,
    /// The studies.
    pub studies: Vec<Study>,
}

/// Where a running report is: the study being measured (0-based) of how many, and what.
#[derive(Clone, Copy, Debug)]
pub struct ProgressEvent<'a> {
    /// Measurements done so far.
    pub done: usize,
    /// Measurements in the whole report.
    pub total: usize,
    /// The study and method just started.
    pub what: &'a str,
}

/// What every experiment measures with: the renderer, the timing rule and the progress sink.
pub(crate) struct Bench<'a> {
    pub(crate) renderer: Renderer,
    pub(crate) config: Config,
    pub(crate) timing: measure::Timing,
    done: usize,
    total: usize,
    progress: &'a mut dyn FnMut(ProgressEvent<'_>),
}

impl Bench<'_> {
    /// Tell the progress sink that `what` starts.
    pub(crate) fn step(&mut self, what: &str) {
        (self.progress)(ProgressEvent {
            done: self.done,
            total: self.total,
            what,
        });
        self.done += 1;
    }
}

/// The CPU's model name.
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned())
}

/// Run the experiments of `config`, calling `progress` before each measurement.
///
/// # Errors
/// [`ReportError::Threads`] for a thread count of 0 or beyond the machine's limit; the first
/// failure of a render or a measurement.
pub fn run(
    config: &Config,
    progress: &mut dyn FnMut(ProgressEvent<'_>),
) -> Result<Report, ReportError> {
    if config.threads == 0 {
        return Err(ReportError::Threads(
            "0 threads: the report times a fixed number of threads, 1 or more".to_owned(),
        ));
    }
    crate::render::limits::check_threads(config.threads)
        .map_err(|e| ReportError::Threads(e.to_string()))?;
    let total = config
        .only
        .iter()
        .map(|&e| match e {
            Experiment::Antialiasing => antialias::measurement_count(),
            Experiment::Texture => texture::measurement_count(),
            Experiment::Shading => shading::measurement_count(config),
            Experiment::Convolution => convolution::measurement_count(config),
            Experiment::Surface => surface::measurement_count(config),
            Experiment::Depth => depth::measurement_count(),
        })
        .sum();
    let mut bench = Bench {
        renderer: Renderer::new(config.threads)?,
        config: config.clone(),
        timing: config.timing(),
        done: 0,
        total,
        progress,
    };
    let mut studies = Vec::new();
    for &e in &config.only {
        match e {
            Experiment::Antialiasing => studies.extend(antialias::run(&mut bench)?),
            Experiment::Texture => studies.extend(texture::run(&mut bench)?),
            Experiment::Shading => studies.push(shading::run(&mut bench)?),
            Experiment::Convolution => studies.push(convolution::run(&mut bench)?),
            Experiment::Surface => studies.push(surface::run(&mut bench)?),
            Experiment::Depth => studies.push(depth::run(&mut bench)?),
        }
    }
    Ok(Report {
        cpu: cpu_model(),
        quick: config.quick,
        threads: config.threads,
        warmup_runs: bench.timing.warmup,
        timed_runs: bench.timing.runs,
        min_timed_ms: bench.timing.min_total_ms,
        studies,
    })
}

/// The Rust path of a function, for [`GroundTruth::function`] and [`Measurement::function`].
pub(crate) fn function_name<F>(f: &F) -> String {
    std::any::type_name_of_val(f).to_owned()
}
