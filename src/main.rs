//! The `nyquist` command.
#![forbid(unsafe_code)]

use clap::{Parser, Subcommand};
use nyquist::render::bench_scene::BenchScene;
use nyquist::render::glam::Vec3;
use nyquist::render::progress::Progress;
use nyquist::render::{
    Antialias, Camera, ColorMode, KernelChoice, Lighting, OutputFormat, PostProcess, Projection,
    RenderSettings, Renderer, Shader, SurfaceMethod, TextureFilter, Transparency, Visibility,
    default_scene, obj, scene_file,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

mod outputs;

/// nyquist: a CPU software rasterizer.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene to a PNG: the embedded default scene (no argument), a model
    /// (`MODEL.obj`, framed with a default light rig) or a TOML scene file (`SCENE.toml`).
    Render(RenderArgs),
    /// Render a benchmark scene of the peers' SCENES.md (`--scene`, section 9) or any TOML
    /// scene (`--scene-file`, section 10) and print its frame times as
    /// `RESULT median_ms=.. min_ms=.. frames_ms=..`.
    Bench(BenchArgs),
    /// Measure speed against error for every approximate choice (antialiasing, texture
    /// filters, shading frequency, convolution) and write DIR/report.md, DIR/report.json and
    /// one PNG plot per study.
    Report(ReportArgs),
}

#[derive(clap::Args, Debug)]
struct ReportArgs {
    /// The folder the report is written to (created if missing); nothing is written outside it.
    #[arg(long, default_value = "report")]
    out: PathBuf,
    /// Small sizes and few timed runs: every experiment in seconds (the figures only show that
    /// the report works).
    #[arg(long)]
    quick: bool,
    /// Renderer threads (1 or more; the times are for this many).
    #[arg(long, default_value_t = 1, value_parser = parse_report_threads)]
    threads: usize,
    /// Only these experiments, comma-separated: antialiasing, texture, shading, convolution,
    /// surface.
    #[arg(long, value_parser = parse_only)]
    only: Option<OnlyList>,
}

/// The experiments of `--only`.
#[derive(Clone, Debug)]
struct OnlyList(Vec<nyquist::report::Experiment>);

#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["scene", "scene_file"])))]
#[command(allow_negative_numbers = true)]
struct BenchArgs {
    /// The scene: S1, S1-4x or S2 (the peers' SCENES.md), or `default`: the embedded default
    /// scene at 1920x1080, as `nyquist render --width 1920 --height 1080` renders it.
    #[arg(long, value_parser = parse_scene)]
    scene: Option<BenchTarget>,
    /// Or any TOML scene file, rendered as `nyquist render FILE --samples S` renders it
    /// (SCENES.md section 10): loaded once, then warm-up and timed frames of the same renderer.
    #[arg(long, conflicts_with_all = ["textured", "filter"])]
    scene_file: Option<PathBuf>,
    /// Samples per pixel for `--scene-file` (overrides the file's `[render] samples`).
    #[arg(long, requires = "scene_file")]
    samples: Option<u32>,
    /// Render the textured variant (trilinear checkerboard).
    #[arg(long)]
    textured: bool,
    /// How the textured variant filters: `trilinear` (SCENES.md, the default) or `nearest`
    /// (the euc harness's sampler, for a like-for-like comparison with euc; not a SCENES.md
    /// scene).
    #[arg(long, default_value = "trilinear", value_parser = parse_bench_filter)]
    filter: TextureFilter,
    /// Threads busy at most at any moment (1 = single-threaded; at most four per core).
    #[arg(long, default_value_t = 1, value_parser = parse_bench_threads)]
    threads: usize,
    /// Timed frames (1 to 10000).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=MAX_FRAMES))]
    frames: u32,
    /// Untimed warm-up frames before the timed ones (0 to 10000).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(0..=MAX_FRAMES))]
    warmup: u32,
    /// Write the last frame to this PNG file, or `none`.
    #[arg(long, default_value = "none")]
    out: PathBuf,
    /// How drawn back faces are lit: two-sided (the default) or one-sided (SCENES.md section
    /// 10.2's convention). Overrides a scene file's `[render] lighting`.
    #[arg(long, value_parser = parse_lighting)]
    lighting: Option<Lighting>,
    /// Which fragment kernel draws the opaque triangles: auto (the plan's choice, the
    /// default) or general (the reference kernel, for any scene).
    #[arg(long, value_parser = parse_kernel)]
    kernel: Option<KernelChoice>,
    #[command(flatten)]
    camera: CameraArgs,
}

/// The camera flags, applied over the scene's camera (a scene file's, the auto-framed one of a
/// model, or the default scene's).
#[derive(clap::Args, Debug, Default)]
struct CameraArgs {
    /// The eye position, `X,Y,Z` in world units.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point, allow_hyphen_values = true)]
    eye: Option<Vec3>,
    /// The point looked at, `X,Y,Z`.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point, allow_hyphen_values = true)]
    target: Option<Vec3>,
    /// The up direction, `X,Y,Z` (need not be orthogonal to the view direction).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point, allow_hyphen_values = true)]
    up: Option<Vec3>,
    /// A perspective camera with this vertical field of view, in degrees (0 to 180, both
    /// excluded).
    #[arg(long, value_name = "DEG", value_parser = parse_fov, conflicts_with = "ortho")]
    fov: Option<f32>,
    /// An orthographic camera (parallel rays along the view direction) whose view is HEIGHT
    /// world units tall; the width follows the image's aspect ratio.
    #[arg(long, value_name = "HEIGHT", value_parser = parse_ortho_height)]
    ortho: Option<f32>,
}

impl CameraArgs {
    /// `camera` with the flags' values, checked for an image of `aspect` = width / height.
    fn apply(&self, camera: &mut Camera, aspect: f32) -> Result<(), String> {
        if let Some(e) = self.eye {
            camera.eye = e;
        }
        if let Some(t) = self.target {
            camera.target = t;
        }
        if let Some(u) = self.up {
            camera.up = u;
        }
        if let Some(f) = self.fov {
            camera.fovy = f.to_radians();
            camera.projection = Projection::Perspective;
        }
        if let Some(h) = self.ortho {
            *camera = camera.orthographic(h);
        }
        camera
            .view()
            .and_then(|_| camera.projection(aspect, false))
            .map(|_| ())
            .map_err(|e| {
                let e = e.to_string();
                let e = e.trim_start_matches("camera: ");
                format!("--eye/--target/--up/--fov/--ortho: {e}")
            })
    }
}

/// `X,Y,Z`: three finite numbers of at most 1e16 in magnitude.
fn parse_point(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || format!("'{s}': expected X,Y,Z (three finite numbers separated by commas)");
    let [x, y, z] = parts[..] else {
        return Err(bad());
    };
    let mut v = [0f32; 3];
    for (o, p) in v.iter_mut().zip([x, y, z]) {
        *o = p.parse::<f32>().map_err(|_| bad())?;
        if !o.is_finite() || o.abs() > obj::MAX_COORDINATE {
            return Err(bad());
        }
    }
    Ok(Vec3::from_array(v))
}

fn parse_fov(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(f) if f > 0.0 && f < 180.0 => Ok(f),
        _ => Err(format!(
            "'{s}': expected a field of view in degrees, above 0 and below 180"
        )),
    }
}

fn parse_ortho_height(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(h) if h > 0.0 && h.is_finite() => Ok(h),
        _ => Err(format!(
            "'{s}': expected a positive view height in world units"
        )),
    }
}

/// The most timed or warm-up frames `bench` runs.
const MAX_FRAMES: i64 = 10_000;

#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
struct RenderArgs {
    /// An OBJ model or a TOML scene file; omit for the embedded default scene.
    scene: Option<PathBuf>,
    /// The output PNG.
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// Image width in pixels (1 to 16384).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE))]
    width: Option<u32>,
    /// Image height in pixels (1 to 16384).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE))]
    height: Option<u32>,
    /// Samples per pixel: 1, 2, 4, 8 or 16.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16))]
    samples: Option<u32>,
    /// Shade every sample (supersampling) instead of once per pixel per triangle (MSAA).
    #[arg(long)]
    ssaa: bool,
    /// Post-process antialiasing, applied to the linear image after the resolve (so it
    /// combines with --samples): none, or fxaa (FXAA 3.11 quality, preset 12; fxaa-10, fxaa-15,
    /// fxaa-20, fxaa-29, fxaa-39 choose another preset). `--samples 1 --post fxaa` is FXAA alone.
    #[arg(long, value_parser = parse_post)]
    post: Option<PostProcess>,
    /// Texture filter: nearest, bilinear, bicubic, nearest-mipmap-nearest,
    /// linear-mipmap-nearest, nearest-mipmap-linear, trilinear, ripmap, sat, aniso or ewa.
    #[arg(long, value_parser = parse_filter)]
    filter: Option<TextureFilter>,
    /// The most probes of the aniso filter, 1 to 16 (16 unless given); needs the aniso filter.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16))]
    max_aniso: Option<u32>,
    /// Face size, in pixels, of the cube-map probe each reflective object renders when the
    /// scene has no environment (1 to 4096; default 128): six views of the scene from the
    /// object's centre, which it then reflects. Reflective materials: TOML `reflect` or `ior`,
    /// MTL `illum 3`, `5` (mirror, weight Ks) and `7` (glass, Ni and Tf).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    probe_size: Option<u32>,
    /// Visibility: zbuffer (the default), or painter (triangles sorted back to front by
    /// centroid depth and drawn without a depth test).
    #[arg(long, value_parser = parse_visibility)]
    visibility: Option<Visibility>,
    /// Transparency (materials with opacity below 1, MTL `d`/`Tr`, kd textures with alpha):
    /// sorted (the default: triangles blended back to front by centroid depth) or exact
    /// (every sample's fragments sorted by depth, an A-buffer).
    #[arg(long, value_parser = parse_transparency)]
    transparency: Option<Transparency>,
    /// The side an auto-framed OBJ model faces, seen from there: +z (the default, the usual
    /// OBJ convention), -z, +x or -x. Only for an .obj given directly; a model framed from
    /// inside (an enclosure such as Sponza) ignores it.
    #[arg(long, value_name = "AXIS", value_parser = parse_front, allow_hyphen_values = true)]
    front: Option<obj::Front>,
    /// Shader: unlit, normal, phong, bump or displacement.
    #[arg(long, value_parser = parse_shader)]
    shader: Option<Shader>,
    /// How drawn back faces are lit: two-sided (the default: a face seen from behind by its
    /// winding and its normals is lit with its normals turned towards the viewer) or one-sided
    /// (normals as they are).
    #[arg(long, value_parser = parse_lighting)]
    lighting: Option<Lighting>,
    /// Which fragment kernel draws the opaque triangles: auto (the plan's choice, which
    /// `--explain` shows; the default) or general (the reference kernel, for any scene).
    #[arg(long, value_parser = parse_kernel)]
    kernel: Option<KernelChoice>,
    /// Shading frequency: flat, gouraud or phong.
    #[arg(long)]
    frequency: Option<String>,
    /// Render as the course does: no color management (textures and output as stored).
    #[arg(long)]
    course_color: bool,
    /// Bump and displacement formulas: general (mesh tangents, filtered slopes, displacement
    /// as tessellated geometry) or course (GAMES101's exact variant).
    #[arg(long, value_parser = parse_surface)]
    surface: Option<SurfaceMethod>,
    /// General displacement: the longest triangle edge on screen after tessellation, in pixels.
    #[arg(long)]
    max_edge_px: Option<f32>,
    /// Threads (0 = one per core; at most four per core).
    #[arg(long, default_value_t = 0, value_parser = outputs::parse_threads)]
    threads: usize,
    /// The memory the render may use (`512M`, `4G`; default: a quarter of the machine's memory
    /// or half of what is available, whichever is less). Checked before anything is allocated:
    /// the frame's buffers, each texture decoded and the pyramids built from it.
    #[arg(long, value_parser = outputs::parse_bytes)]
    max_memory: Option<u64>,
    /// Also write the depth buffer as a grey PNG to this path.
    #[arg(long)]
    depth: Option<PathBuf>,
    /// Also write the normals (the normal shader) as a PNG to this path.
    #[arg(long)]
    normals: Option<PathBuf>,
    /// Print the plan (buffers, attributes, textures and pyramids, passes) and render nothing.
    #[arg(long)]
    explain: bool,
    #[command(flatten)]
    camera: CameraArgs,
}

/// The largest image side.
const MAX_SIDE: i64 = nyquist::raster::MAX_TARGET_SIZE as i64;

fn parse_bench_threads(s: &str) -> Result<usize, String> {
    match outputs::parse_threads(s)? {
        0 => Err("0 threads: bench needs 1 or more".into()),
        n => Ok(n),
    }
}

fn parse_report_threads(s: &str) -> Result<usize, String> {
    match outputs::parse_threads(s)? {
        0 => Err("0 threads: the report times a fixed number of threads, 1 or more".into()),
        n => Ok(n),
    }
}

fn parse_only(s: &str) -> Result<OnlyList, String> {
    nyquist::report::parse_only(s)
        .map(OnlyList)
        .map_err(|e| e.to_string())
}

/// `nyquist report`: run the experiments with a progress bar on stderr, write the files, print
/// the summary table.
fn report(args: &ReportArgs) -> Result<(), Box<dyn std::error::Error>> {
    // Refused before the experiments run, not after.
    if args.out.exists() && !args.out.is_dir() {
        return Err(format!("--out {}: not a folder", args.out.display()).into());
    }
    let config = nyquist::report::Config {
        quick: args.quick,
        threads: args.threads,
        only: args.only.as_ref().map_or_else(
            || nyquist::report::Experiment::ALL.to_vec(),
            |o| o.0.clone(),
        ),
    };
    let bar = indicatif::ProgressBar::new(0).with_style(
        indicatif::ProgressStyle::with_template(
            "report [{wide_bar}] {pos:>3}/{len:3} {elapsed:>4} {msg:40}",
        )?
        .progress_chars("=> "),
    );
    let t0 = Instant::now();
    let report = nyquist::report::run(&config, &mut |p| {
        bar.set_length(p.total as u64);
        bar.set_position(p.done as u64);
        if bar.is_hidden() {
            eprintln!("report: [{}/{}] {}", p.done + 1, p.total, p.what);
        } else {
            bar.set_message(p.what.to_owned());
        }
    })?;
    bar.finish_and_clear();
    let mut command = String::from("nyquist report");
    if args.quick {
        command.push_str(" --quick");
    }
    if args.threads != 1 {
        command.push_str(&format!(" --threads {}", args.threads));
    }
    if let Some(only) = &args.only {
        let names: Vec<&str> = only.0.iter().map(|e| e.name()).collect();
        command.push_str(&format!(" --only {}", names.join(",")));
    }
    let written = nyquist::report::write(&report, &args.out, &command)?;
    println!("{}", nyquist::report::summary_table(&report));
    println!(
        "wrote {} files to {} in {:.1} s ({})",
        written.len(),
        args.out.display(),
        t0.elapsed().as_secs_f64(),
        report.cpu
    );
    Ok(())
}

fn parse_filter(s: &str) -> Result<TextureFilter, String> {
    TextureFilter::parse(s)
        .ok_or_else(|| format!("unknown filter '{s}': expected {}", TextureFilter::NAMES))
}

fn parse_visibility(s: &str) -> Result<Visibility, String> {
    Visibility::parse(s)
        .ok_or_else(|| format!("unknown visibility '{s}': expected zbuffer or painter"))
}

fn parse_lighting(s: &str) -> Result<Lighting, String> {
    Lighting::parse(s)
        .ok_or_else(|| format!("unknown lighting '{s}': expected two-sided or one-sided"))
}

fn parse_kernel(s: &str) -> Result<KernelChoice, String> {
    KernelChoice::parse(s).ok_or_else(|| format!("unknown kernel '{s}': expected auto or general"))
}

fn parse_transparency(s: &str) -> Result<Transparency, String> {
    Transparency::parse(s)
        .ok_or_else(|| format!("unknown transparency '{s}': expected sorted or exact"))
}

fn parse_post(s: &str) -> Result<PostProcess, String> {
    PostProcess::parse(s).ok_or_else(|| {
        format!("unknown post-process '{s}': expected none, fxaa or fxaa-10/12/15/20/29/39")
    })
}

fn parse_shader(s: &str) -> Result<Shader, String> {
    Shader::parse(s).ok_or_else(|| {
        format!("unknown shader '{s}': expected unlit, normal, phong, bump or displacement")
    })
}

fn parse_front(s: &str) -> Result<obj::Front, String> {
    obj::Front::parse(s).ok_or_else(|| {
        let names: Vec<&str> = obj::Front::ALL.iter().map(|f| f.name()).collect();
        format!("unknown front '{s}': expected {}", names.join(", "))
    })
}

fn parse_surface(s: &str) -> Result<SurfaceMethod, String> {
    SurfaceMethod::parse(s)
        .ok_or_else(|| format!("unknown surface method '{s}': expected general or course"))
}

fn render(args: &RenderArgs) -> Result<(), Box<dyn std::error::Error>> {
    let t0 = Instant::now();
    let mut settings = RenderSettings::new(960, 540);
    let course = args.course_color;
    let space = if course {
        nyquist::texture::ColorSpace::Linear
    } else {
        nyquist::texture::ColorSpace::Srgb
    };
    let budget = args
        .max_memory
        .unwrap_or_else(nyquist::render::limits::default_memory_budget);
    let loader = nyquist::render::input::Loader::new(budget);
    let mut warnings = Vec::new();
    let (scene, what) = match &args.scene {
        None if args.front.is_some() => {
            return Err(
                "--front turns the auto-framing of an .obj model; the default scene \
                        has its own camera"
                    .into(),
            );
        }
        None => {
            settings = default_scene::settings(settings.width, settings.height)?;
            (default_scene::scene()?, "the default scene".to_owned())
        }
        Some(path) => {
            let ext = path
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                .unwrap_or_default();
            match ext.as_str() {
                "obj" => {
                    settings = settings.with_samples(4)?;
                    let mut model =
                        obj::load_obj_in(path, space, &loader, obj::ObjOptions::default())?;
                    warnings.append(&mut model.warnings);
                    let front = args.front.unwrap_or_default();
                    (
                        obj::framed_scene_facing(model, front)?,
                        path.display().to_string(),
                    )
                }
                "toml" if args.front.is_some() => {
                    return Err(format!(
                        "--front: '{}' is a scene file, which names its own camera; --front \
                         turns the auto-framing of an .obj model",
                        path.display()
                    )
                    .into());
                }
                "toml" => {
                    let file = scene_file::load_in(path, &loader)?;
                    file.render.apply(&mut settings, path)?;
                    warnings.extend(file.warnings);
                    (file.scene, path.display().to_string())
                }
                _ => {
                    return Err(format!(
                        "'{}': expected an .obj model or a .toml scene file",
                        path.display()
                    )
                    .into());
                }
            }
        }
    };
    if let Some(w) = args.width {
        settings.width = w;
    }
    if let Some(h) = args.height {
        settings.height = h;
    }
    if let Some(n) = args.samples {
        settings = settings.with_samples(n)?;
    }
    if args.ssaa {
        settings.antialias = Antialias::Ssaa;
    }
    if let Some(p) = args.post {
        settings.post = p;
    }
    if let Some(f) = args.filter {
        settings.filter = f;
    }
    if let Some(n) = args.max_aniso {
        settings.filter = settings
            .filter
            .with_max_anisotropy(n)
            .map_err(|e| format!("--max-aniso {n}: {e} (add --filter aniso)"))?;
    }
    if let Some(s) = args.shader {
        settings.shader = s;
    }
    if let Some(v) = args.visibility {
        settings.visibility = v;
    }
    if let Some(l) = args.lighting {
        settings.lighting = l;
    }
    if let Some(k) = args.kernel {
        settings.kernel = k;
    }
    if let Some(t) = args.transparency {
        settings.transparency = t;
    }
    settings.transparency_budget = budget;
    if let Some(n) = args.probe_size {
        settings.probe_size = n;
    }
    if let Some(f) = &args.frequency {
        settings.frequency = scene_file::parse_frequency(f)
            .ok_or_else(|| format!("unknown frequency '{f}': expected flat, gouraud or phong"))?;
    }
    if course {
        settings.color = ColorMode::Course;
    }
    if let Some(m) = args.surface {
        settings.surface.method = m;
    }
    if let Some(e) = args.max_edge_px {
        if !(e > 0.0 && e.is_finite()) {
            return Err(format!("--max-edge-px {e}: expected a positive number of pixels").into());
        }
        settings.surface.tessellation.max_edge_px = e;
    }
    settings.threads = args.threads;
    settings.depth_image = args.depth.is_some();
    let mut scene = scene;
    let aspect = settings.width as f32 / settings.height as f32;
    args.camera.apply(&mut scene.camera, aspect)?;
    // Only an 8-bit image is written: the bands encode it as they go, unless a post-process
    // needs the linear image first.
    if settings.post == PostProcess::None {
        settings.output = OutputFormat::Rgba8;
    }
    let plan = nyquist::render::plan(&scene, &settings)?;
    let source = args
        .scene
        .as_deref()
        .unwrap_or(Path::new("the default scene"));
    warnings.extend(nyquist::render::warning::settings_warnings(
        &scene, &settings, source,
    ));
    for w in &warnings {
        eprintln!("nyquist: warning: {w}");
    }
    if args.explain {
        print!("{plan}");
        return Ok(());
    }
    // A second frame is kept beside the first for --normals: its image, depth and 8-bit copy.
    let pixels = u64::from(settings.width) * u64::from(settings.height);
    let normals_bytes = if args.normals.is_some() {
        pixels * 24
    } else {
        0
    };
    nyquist::render::limits::check_bytes(
        &format!("a {}x{} frame", settings.width, settings.height),
        nyquist::render::limits::frame_bytes(&plan) + normals_bytes,
        budget,
    )?;
    let mut outputs = vec![("-o", args.output.as_path())];
    outputs.extend(args.depth.as_deref().map(|p| ("--depth", p)));
    outputs.extend(args.normals.as_deref().map(|p| ("--normals", p)));
    outputs::check_output_paths(&loader.files_read(), &outputs)?;
    let load_ms = t0.elapsed().as_secs_f64() * 1e3;
    let mut renderer = Renderer::new(settings.threads)?;
    let t1 = Instant::now();
    let frame = render_with_progress_bar(&mut renderer, &scene, &settings)?;
    let render_ms = t1.elapsed().as_secs_f64() * 1e3;
    // Every image is staged before any is renamed into place: all of them, or none.
    let mut staged = nyquist::render::output::PendingOutputs::new();
    let (w, h) = (frame.width, frame.height);
    staged.stage_png(&args.output, w, h, &frame.to_rgba8(settings.color))?;
    if let Some(p) = &args.depth {
        staged.stage_png(p, w, h, &frame.depth_rgba8())?;
    }
    if let Some(p) = &args.normals {
        let normals = RenderSettings {
            shader: Shader::Normal,
            color: ColorMode::Course,
            ..settings
        };
        let n = renderer.render(&scene, &normals)?;
        staged.stage_png(p, w, h, &n.to_rgba8(ColorMode::Course))?;
    }
    staged.commit()?;
    let t = frame.times;
    let threads = match renderer.threads() {
        1 => "1 thread".to_owned(),
        n => format!("{n} threads"),
    };
    let samples = match (settings.samples.get(), settings.antialias) {
        (1, _) => "1 sample".to_owned(),
        (n, Antialias::Msaa) => format!("{n}x MSAA"),
        (n, Antialias::Ssaa) => format!("{n}x SSAA"),
    };
    println!(
        "wrote {} ({}x{}, {samples}{}, {} triangles) from {} in {:.1} ms \
         (load {load_ms:.1} ms; render {render_ms:.1} ms: prepare {:.1}, vertex {:.1}, clip {:.1}, raster+shade {:.1}, post {:.1}; {threads})",
        args.output.display(),
        settings.width,
        settings.height,
        match settings.post {
            PostProcess::None => "",
            PostProcess::Fxaa(_) => " + FXAA",
        },
        frame.plan.triangles,
        what,
        t0.elapsed().as_secs_f64() * 1e3,
        t.prepare_ms,
        t.vertex_ms,
        t.clip_ms,
        t.raster_shade_ms,
        t.post_ms,
    );
    Ok(())
}

/// Render on a helper thread; if it takes more than a moment, show a progress bar on stderr
/// (percent, elapsed time, stage) fed by the pipeline's [`Progress`]. indicatif hides it when
/// stderr is not a terminal.
fn render_with_progress_bar(
    renderer: &mut Renderer,
    scene: &nyquist::render::Scene,
    settings: &RenderSettings,
) -> Result<nyquist::render::Frame, Box<dyn std::error::Error>> {
    const STEPS: u64 = 1000;
    let progress = Progress::new();
    let style = indicatif::ProgressStyle::with_template(
        "{prefix} [{wide_bar}] {percent:>3}% {elapsed:>4} {msg:12}",
    )?
    .progress_chars("=> ");
    std::thread::scope(|s| {
        // The job says when it is done, so waiting for it costs no polling interval.
        let (done, finished) = std::sync::mpsc::channel::<()>();
        let progress = &progress;
        let job = s.spawn(move || {
            let frame = renderer.render_with_progress(scene, settings, progress);
            let _ = done.send(());
            frame
        });
        let start = Instant::now();
        let mut bar: Option<indicatif::ProgressBar> = None;
        while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
            finished.recv_timeout(std::time::Duration::from_millis(20))
        {
            if bar.is_none() && start.elapsed().as_millis() > 400 {
                let b = indicatif::ProgressBar::new(STEPS)
                    .with_style(style.clone())
                    .with_prefix(format!(
                        "{}x{}, {} triangles",
                        settings.width,
                        settings.height,
                        scene.triangle_count()
                    ));
                b.enable_steady_tick(std::time::Duration::from_millis(100));
                bar = Some(b);
            }
            if let Some(b) = &bar {
                let r = progress.report();
                b.set_position((r.fraction * STEPS as f64) as u64);
                b.set_message(r.stage.name());
            }
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        match job.join() {
            Ok(frame) => Ok(frame?),
            Err(_) => Err("the render thread panicked".into()),
        }
    })
}

/// What `nyquist bench --scene` renders.
#[derive(Clone, Copy, Debug)]
enum BenchTarget {
    /// A scene of SCENES.md section 9.
    Peers(BenchScene),
    /// The embedded default scene at 1920x1080.
    Default,
}

fn parse_scene(s: &str) -> Result<BenchTarget, String> {
    if s == "default" {
        return Ok(BenchTarget::Default);
    }
    BenchScene::parse(s)
        .map(BenchTarget::Peers)
        .ok_or_else(|| format!("unknown scene '{s}': expected S1, S1-4x, S2 or default"))
}

fn parse_bench_filter(s: &str) -> Result<TextureFilter, String> {
    match s {
        "trilinear" => Ok(TextureFilter::Trilinear),
        "nearest" => Ok(TextureFilter::Nearest),
        _ => Err(format!(
            "unknown filter '{s}': expected trilinear or nearest"
        )),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = outputs::remove_temp_files_on_signal() {
        eprintln!("nyquist: cannot handle signals: {e}");
        return ExitCode::FAILURE;
    }
    let result = match cli.command {
        Command::Bench(args) => bench(&args),
        Command::Render(args) => render(&args),
        Command::Report(args) => report(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("nyquist: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The median of `times` (not empty).
fn median(times: &[f64]) -> f64 {
    let mut sorted = times.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// The `RESULT` line of SCENES.md sections 9.4 and 10.4, with `extra` fields after it.
fn print_result(times: &[f64], extra: &str) {
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    let frames: Vec<String> = times.iter().map(|t| format!("{t:.3}")).collect();
    println!(
        "RESULT median_ms={:.3} min_ms={min:.3} frames_ms={}{extra}",
        median(times),
        frames.join(",")
    );
}

/// `nyquist bench --scene-file`: SCENES.md section 10 for any scene file.
fn bench_scene_file(args: &BenchArgs, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let budget = nyquist::render::limits::default_memory_budget();
    let loader = nyquist::render::input::Loader::new(budget);
    let file = scene_file::load_in(path, &loader)?;
    for w in &file.warnings {
        eprintln!("nyquist: warning: {w}");
    }
    let mut settings = RenderSettings::new(960, 540);
    file.render.apply(&mut settings, path)?;
    if let Some(n) = args.samples {
        settings = settings.with_samples(n)?;
    }
    settings.threads = args.threads;
    if let Some(l) = args.lighting {
        settings.lighting = l;
    }
    if let Some(k) = args.kernel {
        settings.kernel = k;
    }
    if settings.post == PostProcess::None {
        settings.output = OutputFormat::Rgba8;
    }
    let mut scene = file.scene;
    let aspect = settings.width as f32 / settings.height as f32;
    args.camera.apply(&mut scene.camera, aspect)?;
    nyquist::render::limits::check_plan(&nyquist::render::plan(&scene, &settings)?, budget)?;
    if args.out != Path::new("none") {
        outputs::check_output_paths(&loader.files_read(), &[("--out", args.out.as_path())])?;
    }
    time_frames(args, &scene, &settings)
}

/// Warm-up and timed frames of one renderer (SCENES.md sections 9.4 and 10.3): the buffers and
/// pyramids of the first frame are reused, every frame's buffer is recycled, the last frame
/// is written to `--out`, and the `RESULT` line gives the stage medians as extra fields.
fn time_frames(
    args: &BenchArgs,
    scene: &nyquist::render::Scene,
    settings: &RenderSettings,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut renderer = Renderer::new(settings.threads)?;
    // The first frame builds the mip pyramids and allocates the buffers; SCENES.md 10.3 leaves
    // both untimed, so at least one warm-up frame runs whatever --warmup says.
    for _ in 0..args.warmup.max(1) {
        let frame = renderer.render(scene, settings)?;
        renderer.recycle(frame);
    }
    let mut times = Vec::new();
    let mut stages: Vec<nyquist::render::FrameTimes> = Vec::new();
    let mut last: Option<nyquist::render::Frame> = None;
    for _ in 0..args.frames {
        if let Some(previous) = last.take() {
            renderer.recycle(previous);
        }
        let t = Instant::now();
        let frame = renderer.render(scene, settings)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        stages.push(frame.times);
        last = Some(frame);
    }
    if let (Some(frame), true) = (&last, args.out != Path::new("none")) {
        frame.write_png(&args.out, settings.color)?;
    }
    let stage = |f: fn(&nyquist::render::FrameTimes) -> f64| {
        median(&stages.iter().map(f).collect::<Vec<_>>())
    };
    print_result(
        &times,
        &format!(
            // `lighting`: SCENES.md 10.2 lights back faces one-sided; nyquist by default turns
            // the normals of a drawn back face whose normals face away towards the viewer.
            " samples={} threads={} triangles={} prepare_ms={:.3} vertex_ms={:.3} clip_ms={:.3} raster_shade_ms={:.3} post_ms={:.3} lighting={}",
            settings.samples.get(),
            renderer.threads(),
            scene.triangle_count(),
            stage(|t| t.prepare_ms),
            stage(|t| t.vertex_ms),
            stage(|t| t.clip_ms),
            stage(|t| t.raster_shade_ms),
            stage(|t| t.post_ms),
            settings.lighting.name(),
        ),
    );
    Ok(())
}

fn bench(args: &BenchArgs) -> Result<(), Box<dyn std::error::Error>> {
    let scene = match (&args.scene_file, args.scene) {
        (Some(path), _) => return bench_scene_file(args, path),
        (None, Some(scene)) => scene,
        (None, None) => {
            return Err("bench: give --scene S1|S1-4x|S2|default or --scene-file F.toml".into());
        }
    };
    // The scene as an ordinary scene, drawn by the renderer `nyquist render` uses.
    let (mut scene, mut settings) = match scene {
        BenchTarget::Peers(scene) => {
            let (scene, mut settings) = BenchScene::scene(scene, args.textured)?;
            settings.filter = args.filter;
            (scene, settings)
        }
        BenchTarget::Default if args.textured || args.filter != TextureFilter::Trilinear => {
            return Err(
                "bench: --textured and --filter belong to S1, S1-4x and S2; the \
                        default scene has its own textures and filter"
                    .into(),
            );
        }
        BenchTarget::Default => {
            let mut settings = default_scene::settings(1920, 1080)?;
            settings.output = OutputFormat::Rgba8;
            (default_scene::scene()?, settings)
        }
    };
    let aspect = settings.width as f32 / settings.height as f32;
    args.camera.apply(&mut scene.camera, aspect)?;
    settings.threads = args.threads;
    if let Some(l) = args.lighting {
        settings.lighting = l;
    }
    if let Some(k) = args.kernel {
        settings.kernel = k;
    }
    if args.out != Path::new("none") {
        outputs::check_output_paths(&[], &[("--out", args.out.as_path())])?;
    }
    time_frames(args, &scene, &settings)
}
