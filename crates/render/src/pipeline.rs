//! The pipeline of a frame, as data flows through it:
//!
//! 1. **Vertex stage** (parallel over vertices): clip position `P V M p`; world position `M p`
//!    and normal `N n` (`N` the inverse transpose of `M`'s linear part) when the shader lights
//!    or shows normals; vertex colors and uvs are read in place.
//! 2. **Clip**: each triangle is classified against `w >= W_MIN`, near, far and a guard band
//!    (nyquist-geometry's clipper). Inside triangles keep their vertices; the others are cut, and
//!    each piece carries the barycentric weights of its corners with respect to the original
//!    triangle, so attributes are blended only for what the shader reads.
//! 3. **Viewport**: divide by `w`, map to window pixels (y down), keep `1/w`.
//! 4. **Rasterize** (nyquist-raster, per band of rows in parallel): setup, coverage, depth, then
//!    the fragment stage below on each finished row.
//! 5. **Fragment stage**: per triangle, [`FragmentStage::setup_triangle`] blends the corner
//!    attributes the shader reads (or shades the triangle or its vertices, for flat and Gouraud
//!    shading); per pixel, perspective-correct barycentrics, analytic uv derivatives for the
//!    texture LOD, the shader, and the box resolve of the samples, each clamped to `[0, 1]`
//!    first as a low-dynamic-range target's resolve does (MSAA: one shade per pixel per
//!    triangle at the pixel centre; SSAA: one per sample at its position).

use crate::error::RenderError;
use crate::output::Frame;
use crate::plan::{Needs, Plan, make_plan, needs};
use crate::progress::{Counted, Progress, Stage};
use crate::rays::PixelRays;
use crate::scene::{Material, Scene};
use crate::settings::{Antialias, OutputFormat, RenderSettings, SampleFormat, Shader, Visibility};
use crate::surface::{self, SurfaceMethod};
use nyquist_geometry::clip::{ClipPlanes, DepthRange, clip_triangle};
use nyquist_geometry::normals::{NormalWeighting, vertex_normals};
use nyquist_math::glam::{DMat4, Mat3, Vec2, Vec3, Vec4};
use nyquist_raster::painter::{SortKey, back_to_front_in};
use nyquist_raster::{
    DepthFormat, DepthFunc, DrawStats, FragmentStage, FrontFace, GUARD_BAND_PX, NO_TRIANGLE,
    RasterState, Rasterizer, SampleCount, ShadeRow, TriangleSetup, VisibilityBuffer, WindowVertex,
};
use nyquist_shade::color::{Encoding, SrgbEncoder};
use nyquist_shade::{
    Fragment, LightSet, LightSums, ShadingFrequency, ShadingTriangle, face_normal, light_sums,
    shade as shade_model,
};
use nyquist_texture::{Derivatives, Sampler};
use point::linear8;
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

mod batch;
pub(crate) mod point;
mod transparent;

/// The plan `scene` produces under `settings` (what `--explain` prints), without rendering.
///
/// ```
/// use nyquist_render::{default_scene, plan, RenderSettings};
/// let p = plan(&default_scene::scene().unwrap(), &RenderSettings::new(64, 64)).unwrap();
/// assert!(p.builds_prefilter()); // the default scene's checkerboards are minified
/// ```
pub fn plan(scene: &Scene, settings: &RenderSettings) -> Result<Plan, RenderError> {
    settings.validate()?;
    scene.validate()?;
    let displaced = surface::displace_scene(scene, settings)?;
    let mut plan = make_plan(displaced.scene.as_ref().unwrap_or(scene), settings);
    surface::annotate(&mut plan, displaced.report, settings);
    Ok(plan)
}

/// The (jittered) projection times the view of `scene` under `settings`, in f64. The renderer
/// multiplies it by each object's f64 transform and rounds the product once.
pub(crate) fn view_projection(
    scene: &Scene,
    settings: &RenderSettings,
) -> Result<DMat4, RenderError> {
    let (w, h) = (settings.width, settings.height);
    Ok(crate::taa::jitter_matrix(settings.jitter, w, h).as_dmat4()
        * scene
            .camera
            .projection_f64(f64::from(w) / f64::from(h), settings.reversed_depth)?
        * DMat4::from(scene.camera.view_f64()?))
}

/// A renderer: the rasterizer's threads and the buffers it reuses between frames.
#[derive(Debug)]
pub struct Renderer {
    raster: Rasterizer,
    vis: Option<VisibilityBuffer>,
    varyings: Vec<Varyings>,
    /// The point-light kernel's per-triangle records.
    point_records: Vec<point::Record>,
    /// The vertex stage's and the clipper's output, kept for their capacity.
    geometry: Geometry,
    clipped: Clipped,
    /// Pixel buffers handed back by [`Renderer::recycle`], for the next frame.
    pixels: Vec<[f32; 4]>,
    rgba8: Vec<[u8; 4]>,
    /// Shade one fragment at a time even where eight lanes would do (to test the lanes).
    #[cfg(test)]
    scalar_fragments: bool,
}

/// Wall-clock time of each stage of a frame, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameTimes {
    /// Tessellation and displacement (general displacement mapping), and building mip pyramids
    /// not built before.
    pub prepare_ms: f64,
    /// Vertex stage.
    pub vertex_ms: f64,
    /// Clipping and viewport.
    pub clip_ms: f64,
    /// Rasterization and fragment stage (fused per band).
    pub raster_shade_ms: f64,
    /// Post-process antialiasing (FXAA), 0 when there is none.
    pub post_ms: f64,
}

/// The size of the per-triangle record (for the plan's byte counts).
pub(crate) type VaryingsSize = Varyings;

impl Renderer {
    /// A renderer on a pool of its own of `threads` threads (0 = one per core).
    pub fn new(threads: usize) -> Result<Self, RenderError> {
        Ok(Self::on(Rasterizer::new(threads)?))
    }

    /// A renderer on a rayon pool the caller owns (shared with its other work or with other
    /// renderers); [`Renderer::threads`] is the pool's size.
    ///
    /// ```
    /// use nyquist_render::{default_scene, RenderSettings, Renderer};
    /// use nyquist_render::rayon::ThreadPoolBuilder;
    /// use std::sync::Arc;
    /// let pool = Arc::new(ThreadPoolBuilder::new().num_threads(2).build().unwrap());
    /// let mut renderer = Renderer::with_pool(Arc::clone(&pool));
    /// assert_eq!(renderer.threads(), 2);
    /// let scene = default_scene::scene().unwrap();
    /// let frame = renderer.render(&scene, &RenderSettings::new(32, 24)).unwrap();
    /// assert_eq!((frame.width, frame.height), (32, 24));
    /// ```
    pub fn with_pool(pool: std::sync::Arc<nyquist_raster::rayon::ThreadPool>) -> Self {
        Self::on(Rasterizer::with_pool(pool))
    }

    /// A renderer on rayon's global pool (or, made and used inside another rayon pool, on
    /// that one), as a library that leaves the threads to its caller would.
    pub fn global() -> Self {
        Self::on(Rasterizer::global())
    }

    fn on(raster: Rasterizer) -> Self {
        Self {
            raster,
            vis: None,
            varyings: Vec::new(),
            point_records: Vec::new(),
            geometry: Geometry::default(),
            clipped: Clipped::default(),
            pixels: Vec::new(),
            rgba8: Vec::new(),
            #[cfg(test)]
            scalar_fragments: false,
        }
    }

    /// Hand back a frame that is no longer needed, so that the next frame reuses its pixel
    /// buffer instead of allocating (and faulting in) a new one: what an application that
    /// renders frame after frame does.
    pub fn recycle(&mut self, frame: Frame) {
        if frame.pixels.capacity() > 0 {
            self.pixels = frame.pixels;
        }
        if frame.rgba8.capacity() > 0 {
            self.rgba8 = frame.rgba8;
        }
    }

    /// The number of threads.
    pub fn threads(&self) -> usize {
        self.raster.threads()
    }

    /// Render `scene` under `settings` (its `threads` field is ignored: the renderer's threads
    /// are fixed when it is made).
    pub fn render(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
    ) -> Result<Frame, RenderError> {
        self.render_observed(scene, settings, None)
    }

    /// [`Renderer::render`], advancing `progress` as the frame goes (see [`crate::progress`]);
    /// poll it from another thread or give it a callback. It is finished (1, [`Stage::Done`])
    /// when a frame is returned.
    ///
    /// ```
    /// use nyquist_render::{default_scene, progress::Progress, RenderSettings, Renderer};
    /// let p = Progress::new();
    /// let scene = default_scene::scene().unwrap();
    /// Renderer::new(1).unwrap().render_with_progress(&scene, &RenderSettings::new(32, 24), &p)
    ///     .unwrap();
    /// assert_eq!(p.fraction(), 1.0);
    /// ```
    pub fn render_with_progress(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress,
    ) -> Result<Frame, RenderError> {
        let frame = self.render_observed(scene, settings, Some(progress))?;
        progress.finish();
        Ok(frame)
    }

    fn render_observed(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: Option<&Progress>,
    ) -> Result<Frame, RenderError> {
        let step = |stage: Stage, total: usize| {
            if let Some(p) = progress {
                p.begin(stage, total as u64);
            }
        };
        let tick = || {
            if let Some(p) = progress {
                p.advance(1);
            }
        };
        step(Stage::Prepare, scene.objects.len() + 1);
        settings.validate()?;
        scene.validate()?;
        let t0 = Instant::now();
        // General displacement: tessellate and displace before anything else sees the meshes.
        let displaced = surface::displace_scene(scene, settings)?;
        let scene = displaced.scene.as_ref().unwrap_or(scene);
        let mut plan = make_plan(scene, settings);
        surface::annotate(&mut plan, displaced.report, settings);
        // Environment probes are whole renders of their own, made before this frame's.
        let reflections = crate::environment::reflections(self, scene, settings)?;
        tick();
        let (w, h) = (settings.width, settings.height);
        let view_proj = view_projection(scene, settings)?;

        // Pyramids, ripmaps and tables are built once, outside the per-band work, and only
        // where the plan says.
        for (o, m) in scene
            .objects
            .iter()
            .map(|o| (o, &scene.materials[o.material]))
        {
            let need = needs(o, m, settings);
            if need.uv_derivatives {
                let prefilter = settings.filter.prefilter();
                m.textures().for_each(|(_, t)| t.prepare(prefilter));
            }
            if need.uv {
                // The textures the plan lists as decoded: kd, and ka and ks when lit.
                let (sampler, lit) = (settings.filter.sampler(), settings.shader.is_lit());
                m.textures()
                    .filter(|&(slot, t)| {
                        (slot == "kd" || lit) && crate::plan::decodes(t, slot, &sampler)
                    })
                    .for_each(|(_, t)| t.build_decoded());
            }
            surface::prepare(m, &need, settings);
            tick();
        }
        let t1 = Instant::now();

        step(Stage::Vertex, 0);
        let mut geometry = std::mem::take(&mut self.geometry);
        self.vertex_stage(scene, settings, view_proj, &mut geometry)?;
        let t2 = Instant::now();
        step(Stage::Clip, 0);
        let mut clipped = std::mem::take(&mut self.clipped);
        clip_and_project(&geometry, settings, &self.raster, &mut clipped);
        if settings.visibility == Visibility::Painter {
            clipped.sort_back_to_front(settings.reversed_depth);
        }
        let opaque = transparent_last(&mut clipped, &geometry, scene, settings);
        let t3 = Instant::now();

        let depth_func = match (settings.visibility, settings.reversed_depth) {
            (Visibility::Painter, _) => DepthFunc::Always,
            (Visibility::ZBuffer, true) => DepthFunc::Greater,
            (Visibility::ZBuffer, false) => DepthFunc::Less,
        };
        let state = RasterState {
            cull: settings.cull,
            front_face: FrontFace::CounterClockwise,
            depth_func,
            depth_write: true,
            depth_format: settings.depth_format,
            scissor: None,
        };
        let clear = settings.depth_format.quantize(depth_func.far_value());
        let lights = LightSet::new(&scene.lights);
        let sampler = settings.filter.sampler();
        let env = match &scene.environment {
            None => None,
            Some(map) => {
                map.prepare();
                let rays =
                    PixelRays::at_infinity(&scene.camera, view_proj, w, h).ok_or_else(|| {
                        RenderError::Camera(
                            "an environment map needs a perspective or orthographic camera \
                         (this projection matrix has no rays)"
                                .into(),
                        )
                    })?;
                Some(Environment { map, rays })
            }
        };
        let kernel = point::select(scene, settings, view_proj);
        // Every pixel of every row is written by the fragment stage: no clear needed.
        let n_pixels = w as usize * h as usize;
        let mut pixels = std::mem::take(&mut self.pixels);
        let mut rgba8 = std::mem::take(&mut self.rgba8);
        match settings.output {
            OutputFormat::Linear => {
                pixels.resize(n_pixels, [0.0; 4]);
                rgba8.clear();
            }
            OutputFormat::Rgba8 => {
                rgba8.resize(n_pixels, [0; 4]);
                pixels.clear();
            }
        }
        let mut target = Target {
            pixels: &mut pixels,
            rgba8: &mut rgba8,
            format: settings.output,
            encoding: crate::output::encoding(settings.color),
        };
        step(Stage::Setup, 0);
        let triangles = clipped.triangles.len();
        let draw = Draw {
            window: &clipped.window,
            triangles: &clipped.triangles[..opaque],
            state: &state,
            clear,
            settings,
            // The transparent pass reads the opaque samples after the bands.
            whole_frame: settings.depth_image || opaque < clipped.triangles.len(),
        };
        let stats = match kernel {
            Ok(params) => {
                let rays = PixelRays::new(view_proj, w, h).ok_or(RenderError::Camera(
                    "the projection has no perspective rays".into(),
                ))?;
                let (raster, vis) = (&mut self.raster, &mut self.vis);
                let records = &mut self.point_records;
                let inputs = point::Inputs {
                    geometry: &geometry,
                    clipped: &clipped,
                    rays,
                    params: &params,
                    settings,
                    background: scene.background,
                    env: env.as_ref(),
                };
                if target.format == OutputFormat::Rgba8 && target.encoding == Encoding::Linear {
                    // Linear 8-bit pixels are written by the kernel's lanes themselves.
                    let stage = point::PointShading::<[u8; 4]>::new(inputs);
                    let stage = Counted::new(&stage, progress, triangles, h);
                    draw.run(raster, vis, &stage, records, target.rgba8)?
                } else {
                    let stage = point::PointShading::<[f32; 4]>::new(inputs);
                    let stage = Counted::new(&stage, progress, triangles, h);
                    target.draw(&draw, raster, vis, &stage, records)?
                }
            }
            Err(_) => {
                // Tangent frames (normal maps, general bump) live in their own per-triangle
                // table, so frames that read none pay nothing for them in every record.
                let tangent_frames = tangent_frame_table(&geometry, &clipped, &self.raster);
                let shading = Shading {
                    tangent_frames,
                    env,
                    reflections,
                    scene,
                    settings,
                    geometry: &geometry,
                    clipped: &clipped,
                    lights: &lights,
                    sampler,
                    eye: scene.camera.shading_eye(),
                    background: scene.background,
                    materials: scene.materials.iter().map(material_for).collect(),
                    #[cfg(test)]
                    scalar_only: self.scalar_fragments,
                };
                let stage = Counted::new(&shading, progress, triangles, h);
                let mut stats = target.draw(
                    &draw,
                    &mut self.raster,
                    &mut self.vis,
                    &stage,
                    &mut self.varyings,
                )?;
                if let (true, Some(vis)) = (opaque < triangles, &self.vis) {
                    let see_through = transparent::composite(
                        &shading,
                        &self.raster,
                        vis,
                        &self.varyings,
                        &clipped,
                        opaque,
                        &state,
                        settings,
                        &mut target,
                    )?;
                    stats.add(&see_through);
                }
                stats
            }
        };
        // Kept for their capacity: the next frame refills them without allocating.
        self.geometry = geometry;
        self.clipped = clipped;
        let t4 = Instant::now();
        if let crate::settings::PostProcess::Fxaa(fxaa) = settings.post {
            step(Stage::Post, 0);
            pixels = crate::post::fxaa(&pixels, w as usize, h as usize, &fxaa)?;
        }
        let t5 = Instant::now();
        let mut depth = Vec::new();
        if let (true, Some(vis)) = (settings.depth_image, &self.vis) {
            depth.reserve_exact(n_pixels);
            for y in 0..h {
                for x in 0..w {
                    let z = vis.depth(x, y, 0);
                    let z = if settings.depth_format == DepthFormat::Unorm24 {
                        z / 16_777_215.0
                    } else {
                        z
                    };
                    depth.push(if vis.id(x, y, 0) == NO_TRIANGLE {
                        f32::NAN
                    } else {
                        z
                    });
                }
            }
        }
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        Ok(Frame {
            width: w,
            height: h,
            pixels,
            rgba8,
            depth,
            stats,
            plan,
            times: FrameTimes {
                prepare_ms: ms(t0, t1),
                vertex_ms: ms(t1, t2),
                clip_ms: ms(t2, t3),
                raster_shade_ms: ms(t3, t4),
                post_ms: ms(t4, t5),
            },
        })
    }

    fn vertex_stage(
        &self,
        scene: &Scene,
        settings: &RenderSettings,
        view_proj: DMat4,
        g: &mut Geometry,
    ) -> Result<(), RenderError> {
        let world_needed = settings.shader != Shader::Unlit;
        g.clear();
        for (index, o) in scene.objects.iter().enumerate() {
            let base = g.clip.len() as u32;
            let mesh = &o.mesh;
            let mvp = (view_proj * DMat4::from(o.transform)).as_mat4();
            let model = o.transform.as_affine3a();
            let normal_matrix = nyquist_math::shading_normal_matrix_f64(&o.transform)
                .map(|m| m.as_mat3())
                .ok_or_else(|| {
                    RenderError::Scene(format!("object {index} has a singular transform"))
                })?;
            let positions = mesh.positions();
            let computed;
            let normals = match mesh.normals() {
                Some(n) => n,
                None => {
                    computed = vertex_normals(positions, mesh.indices(), NormalWeighting::Angle);
                    &computed[..]
                }
            };
            let start = g.clip.len();
            g.clip.resize(start + positions.len(), Vec4::ZERO);
            if world_needed {
                g.world.resize(start + positions.len(), [Vec3::ZERO; 2]);
            }
            let clip = &mut g.clip[start..];
            let world = &mut g.world;
            self.raster.install(|| {
                clip.par_chunks_mut(4096)
                    .zip(positions.par_chunks(4096))
                    .for_each(|(c, p)| {
                        for (c, p) in c.iter_mut().zip(p) {
                            *c = mvp * p.extend(1.0);
                        }
                    });
                if world_needed {
                    world[start..]
                        .par_chunks_mut(4096)
                        .zip(positions.par_chunks(4096).zip(normals.par_chunks(4096)))
                        .for_each(|(w, (p, n))| {
                            for (w, (p, n)) in w.iter_mut().zip(p.iter().zip(n)) {
                                *w = [model.transform_point3(*p), normal_matrix * *n];
                            }
                        });
                }
            });
            let material = &scene.materials[o.material];
            if needs(o, material, settings).tangents
                && let Some(frames) = surface::world_tangent_frames(mesh, normals, &model)
            {
                g.tangents.resize(start, [Vec3::ZERO; 2]);
                g.tangents.extend(frames);
            }
            g.objects.push(ObjectRange {
                base,
                mesh: Arc::clone(&o.mesh),
                mirrored: o.transform.matrix3.determinant() < 0.0,
            });
            for t in mesh.indices() {
                g.triangles.push(t.map(|i| i + base));
                g.triangle_object.push(index as u32);
            }
        }
        g.world_needed = world_needed;
        Ok(())
    }
}

/// What one frame hands the rasterizer, whichever fragment stage shades it.
struct Draw<'a> {
    window: &'a [WindowVertex],
    triangles: &'a [[u32; 3]],
    state: &'a RasterState,
    clear: f32,
    settings: &'a RenderSettings,
    /// Whether the visibility buffer is frame-sized and kept (a depth image or the
    /// transparent pass reads it), rather than band-sized and transient.
    whole_frame: bool,
}

impl Draw<'_> {
    /// Rasterize and shade into `pixels`: into a frame-sized visibility buffer kept in `vis`
    /// when the frame reads it afterwards ([`Draw::whole_frame`]), otherwise band by band in transient storage
    /// (and `vis` is released).
    fn run<S: FragmentStage>(
        &self,
        raster: &mut Rasterizer,
        vis: &mut Option<VisibilityBuffer>,
        stage: &S,
        records: &mut Vec<S::Triangle>,
        pixels: &mut [S::Pixel],
    ) -> Result<DrawStats, RenderError> {
        let (w, h, samples) = (
            self.settings.width,
            self.settings.height,
            self.settings.samples,
        );
        let size_error = |_| RenderError::Size {
            width: w,
            height: h,
        };
        if !self.whole_frame {
            // No frame-sized sample buffer: release one kept from an earlier frame.
            *vis = None;
            return raster
                .render_transient(
                    w,
                    h,
                    samples,
                    self.window,
                    self.triangles,
                    self.state,
                    self.clear,
                    stage,
                    records,
                    pixels,
                )
                .map_err(size_error);
        }
        let reuse = vis
            .as_ref()
            .is_some_and(|v| v.width() == w && v.height() == h && v.samples() == samples);
        if !reuse {
            *vis = None;
            *vis = Some(VisibilityBuffer::new(w, h, samples).map_err(size_error)?);
        }
        let vis = vis.as_mut().ok_or(RenderError::Size {
            width: w,
            height: h,
        })?;
        Ok(raster.render(
            vis,
            self.window,
            self.triangles,
            self.state,
            self.clear,
            stage,
            records,
            pixels,
        ))
    }
}

/// Where a frame's pixels go: the linear f32 image, or its 8-bit encoding written by each band.
struct Target<'a> {
    pixels: &'a mut Vec<[f32; 4]>,
    rgba8: &'a mut Vec<[u8; 4]>,
    format: OutputFormat,
    encoding: Encoding,
}

impl Target<'_> {
    /// [`Draw::run`] with `stage`, into the pixels of the target's format.
    fn draw<S: FragmentStage<Pixel = [f32; 4]>>(
        &mut self,
        draw: &Draw<'_>,
        raster: &mut Rasterizer,
        vis: &mut Option<VisibilityBuffer>,
        stage: &S,
        records: &mut Vec<S::Triangle>,
    ) -> Result<DrawStats, RenderError> {
        match self.format {
            OutputFormat::Linear => draw.run(raster, vis, stage, records, self.pixels),
            OutputFormat::Rgba8 => {
                let encoded = Encoded {
                    inner: stage,
                    encoding: self.encoding,
                };
                draw.run(raster, vis, &encoded, records, self.rgba8)
            }
        }
    }
}

thread_local! {
    /// A band thread's linear row, which [`Encoded`] shades into before encoding it.
    static LINEAR_ROW: std::cell::RefCell<Vec<[f32; 4]>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A fragment stage whose rows are encoded to 8 bits as they leave it, while the row is in L1.
struct Encoded<'a, S> {
    inner: &'a S,
    encoding: Encoding,
}

impl<S: FragmentStage<Pixel = [f32; 4]>> FragmentStage for Encoded<'_, S> {
    type Triangle = S::Triangle;
    type Pixel = [u8; 4];

    #[inline(always)]
    fn setup_triangle(&self, id: u32, setup: &TriangleSetup) -> S::Triangle {
        self.inner.setup_triangle(id, setup)
    }

    #[inline(always)]
    fn shade_row(&self, row: &ShadeRow<'_, S::Triangle>, out: &mut [[u8; 4]]) {
        // Taken out of the thread's slot and put back, rather than borrowed inside a closure:
        // the inner stage is inlined here, and a closure that big would be left as a call,
        // compiled for the baseline instead of the band job's SIMD level.
        let mut linear = LINEAR_ROW.take();
        linear.resize(out.len(), [0.0; 4]);
        self.inner.shade_row(row, &mut linear);
        match self.encoding {
            // A plain loop LLVM vectorizes.
            Encoding::Linear => {
                for (o, p) in out.iter_mut().zip(linear.iter()) {
                    *o = encode(*p, Encoding::Linear);
                }
            }
            Encoding::Srgb => {
                let srgb = SrgbEncoder::get();
                for (o, p) in out.iter_mut().zip(linear.iter()) {
                    *o = [srgb.encode(p[0]), srgb.encode(p[1]), srgb.encode(p[2]), 255];
                }
            }
        }
        LINEAR_ROW.set(linear);
    }
}

/// A linear pixel as the 8-bit output stores it: the rounding of `to_unorm8`'s linear case,
/// or the sRGB encoding; alpha 255.
#[inline(always)]
fn encode(p: [f32; 4], encoding: Encoding) -> [u8; 4] {
    match encoding {
        Encoding::Linear => [linear8(p[0]), linear8(p[1]), linear8(p[2]), 255],
        Encoding::Srgb => crate::output::rgba8(p, Encoding::Srgb),
    }
}

impl Geometry {
    fn clear(&mut self) {
        self.clip.clear();
        self.world.clear();
        self.tangents.clear();
        self.objects.clear();
        self.triangles.clear();
        self.triangle_object.clear();
    }
}

/// The vertex stage's output, all objects concatenated.
#[derive(Debug, Default)]
struct Geometry {
    clip: Vec<Vec4>,
    /// World position and normal per vertex (when the shader reads them).
    world: Vec<[Vec3; 2]>,
    /// World `dP/du`, `dP/dv` per vertex, up to the last object that needs them.
    tangents: Vec<[Vec3; 2]>,
    world_needed: bool,
    /// Per object: first vertex, and its uvs and colors (by local index).
    objects: Vec<ObjectRange>,
    /// Triangles in global vertex indices.
    triangles: Vec<[u32; 3]>,
    triangle_object: Vec<u32>,
}

#[derive(Debug)]
struct ObjectRange {
    base: u32,
    /// The object's mesh, whose uvs and colors are read by local index.
    mesh: Arc<nyquist_geometry::Mesh>,
    /// Whether the object's transform mirrors it (a negative determinant), which turns its
    /// front faces clockwise on screen.
    mirrored: bool,
}

/// Two-sided lighting ([`crate::Lighting::TwoSided`]): whether a drawn triangle, its corners' world `[position, normal]`, seen
/// from behind by its winding or not (`back`), is lit from its other side, its normals turned
/// towards the viewer. It is when both its winding and its normals say the viewer sees its
/// back: the sum of the corners' normals faces away from the eye at the centroid. So a
/// single-sided floor or wall seen from behind is lit as seen from its front; a mesh wound
/// inconsistently but with outward normals keeps its lighting; and a front face near a
/// silhouette, whose interpolated normals may lean away from the eye, is lit as it is.
#[inline(always)]
pub(crate) fn lit_from_behind(back: bool, corners: [[Vec3; 2]; 3], eye: Vec3) -> bool {
    let centroid = (corners[0][0] + corners[1][0] + corners[2][0]) / 3.0;
    let normal = corners[0][1] + corners[1][1] + corners[2][1];
    back && normal.dot(eye - centroid) < 0.0
}

impl ObjectRange {
    /// Whether a triangle of this object set up as `setup` shows its back (its counter-clockwise
    /// side faces away from the viewer, for an object that is not mirrored).
    #[inline(always)]
    fn seen_from_behind(&self, setup: &TriangleSetup) -> bool {
        setup.front_facing == self.mirrored
    }

    fn uvs(&self) -> Option<&[Vec2]> {
        self.mesh.uvs()
    }

    fn colors(&self) -> Option<&[Vec3]> {
        self.mesh.colors()
    }
}

/// Triangles ready for the rasterizer.
#[derive(Debug, Default)]
struct Clipped {
    window: Vec<WindowVertex>,
    triangles: Vec<[u32; 3]>,
    /// Per raster triangle: the source triangle, and for a piece of a clipped one the index of
    /// its corners' weights in `weights` ([`UNCLIPPED`] for a triangle drawn as it is).
    sources: Vec<(u32, u32)>,
    /// Per piece of a clipped triangle: its corners' weights with respect to the source.
    weights: Vec<[Vec3; 3]>,
    /// Per vertex: the clip planes it lies outside of (bit [`NON_FINITE`]: not finite).
    outcodes: Vec<u8>,
}

/// Moves the raster triangles of transparent objects ([`crate::plan::transparent`]) after the
/// opaque ones, which keep their order, and sorts them back to front by centroid depth (ties
/// in submission order). Returns the number of opaque triangles; every triangle when none is
/// transparent, and then nothing moves.
fn transparent_last(
    clipped: &mut Clipped,
    g: &Geometry,
    scene: &Scene,
    settings: &RenderSettings,
) -> usize {
    let see_through: Vec<bool> = scene
        .objects
        .iter()
        .map(|o| crate::plan::transparent(o, &scene.materials[o.material], settings))
        .collect();
    if !see_through.contains(&true) {
        return clipped.triangles.len();
    }
    let is_clear =
        |i: usize| see_through[g.triangle_object[clipped.sources[i].0 as usize] as usize];
    let n = clipped.triangles.len() as u32;
    let mut order: Vec<u32> = (0..n).filter(|&i| !is_clear(i as usize)).collect();
    let opaque = order.len();
    let clear: Vec<u32> = (0..n).filter(|&i| is_clear(i as usize)).collect();
    let tris: Vec<[u32; 3]> = clear
        .iter()
        .map(|&i| clipped.triangles[i as usize])
        .collect();
    let back_first = back_to_front_in(
        &clipped.window,
        &tris,
        SortKey::Centroid,
        settings.reversed_depth,
    );
    order.extend(back_first.iter().map(|&j| clear[j as usize]));
    clipped.reorder(&order);
    opaque
}

/// [`Clipped::sources`] of a triangle that was not clipped: its corners are its vertices.
const UNCLIPPED: u32 = u32::MAX;
/// The outcode bit of a vertex with a non-finite coordinate (the planes use the low six).
const NON_FINITE: u8 = 0x80;

impl Clipped {
    /// The painter's order: the raster triangles (and their sources) sorted back to front by
    /// their centroid's window depth, ties in submission order (`nyquist_raster::painter`).
    fn sort_back_to_front(&mut self, reversed: bool) {
        let order = back_to_front_in(&self.window, &self.triangles, SortKey::Centroid, reversed);
        self.reorder(&order);
    }

    /// The raster triangles (and their sources) in the order `order` lists them.
    fn reorder(&mut self, order: &[u32]) {
        self.triangles = order.iter().map(|&i| self.triangles[i as usize]).collect();
        self.sources = order.iter().map(|&i| self.sources[i as usize]).collect();
    }

    /// Raster triangle `id`'s source triangle and, when it is a piece of a clipped one, its
    /// corners' weights.
    #[inline(always)]
    fn source(&self, id: u32) -> (u32, Option<&[Vec3; 3]>) {
        let (source, w) = self.sources[id as usize];
        (source, (w != UNCLIPPED).then(|| &self.weights[w as usize]))
    }

    fn clear(&mut self) {
        self.window.clear();
        self.triangles.clear();
        self.sources.clear();
        self.weights.clear();
        self.outcodes.clear();
    }
}

/// An attribute's values at a raster triangle's corners from its values at the source
/// triangle's vertices: the same values for an unclipped triangle, blended by the corners'
/// weights for a piece of a clipped one.
#[inline(always)]
fn at_corners<T>(weights: Option<&[Vec3; 3]>, values: [T; 3]) -> [T; 3]
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f32, Output = T>,
{
    match weights {
        None => values,
        Some(w) => blend(w, values),
    }
}

fn to_window(c: Vec4, w: f32, h: f32) -> WindowVertex {
    let inv_w = 1.0 / c.w;
    WindowVertex::new(
        (c.x * inv_w + 1.0) * w * 0.5,
        (1.0 - c.y * inv_w) * h * 0.5,
        c.z * inv_w,
        inv_w,
    )
}

/// Classify, clip and project `g`'s triangles into `out` (cleared first): window positions and
/// outcodes per vertex in parallel, then per triangle the three outcodes decide, in submission
/// order, whether it is drawn as it is, dropped, or clipped into pieces.
fn clip_and_project(
    g: &Geometry,
    settings: &RenderSettings,
    raster: &Rasterizer,
    out: &mut Clipped,
) {
    let (w, h) = (settings.width as f32, settings.height as f32);
    let depth = if settings.reversed_depth {
        DepthRange::Reversed
    } else {
        DepthRange::ZeroToOne
    };
    // |x_px| <= G when |x_ndc| <= 2 G / W - 1; keep a margin below the rasterizer's limit.
    let gb = 2.0 * (GUARD_BAND_PX - 256.0) / w.max(h) - 1.0;
    let base = ClipPlanes::new(depth).with_far(true);
    let planes = base.with_guard_band(gb.max(1.0)).unwrap_or(base);
    out.clear();
    let n = g.clip.len();
    out.window.resize(n, WindowVertex::default());
    out.outcodes.resize(n, 0);
    raster.install(|| {
        out.window
            .par_chunks_mut(4096)
            .zip(out.outcodes.par_chunks_mut(4096))
            .zip(g.clip.par_chunks(4096))
            .for_each(|((win, codes), clip)| {
                for ((wv, code), &c) in win.iter_mut().zip(codes).zip(clip) {
                    *wv = to_window(c, w, h);
                    *code = if c.is_finite() {
                        planes.outcode(c)
                    } else {
                        NON_FINITE
                    };
                }
            });
    });
    out.triangles.reserve(g.triangles.len());
    out.sources.reserve(g.triangles.len());
    for (i, t) in g.triangles.iter().enumerate() {
        let codes = t.map(|v| out.outcodes[v as usize]);
        let any = codes[0] | codes[1] | codes[2];
        if any == 0 {
            out.triangles.push(*t);
            out.sources.push((i as u32, UNCLIPPED));
            continue;
        }
        if any & NON_FINITE != 0 || codes[0] & codes[1] & codes[2] != 0 {
            continue;
        }
        let c = t.map(|v| g.clip[v as usize]);
        let poly = clip_triangle(c, planes);
        for tri in poly.triangles() {
            let first = out.window.len() as u32;
            for v in &tri {
                out.window.push(to_window(v.position, w, h));
            }
            out.triangles.push([first, first + 1, first + 2]);
            out.sources.push((i as u32, out.weights.len() as u32));
            out.weights.push(tri.map(|v| v.barycentric));
        }
    }
}

/// What the fragment stage keeps per triangle: the barycentric planes, and for each attribute
/// the shader reads its value at corner 0 and the differences to corners 1 and 2, so a fragment
/// interpolates `a0 + p1 (a1 - a0) + p2 (a2 - a0)` from one record.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Varyings {
    origin: [f32; 2],
    db1: [f32; 2],
    db2: [f32; 2],
    inv_w: [f32; 3],
    material: u32,
    needs: u8,
    /// World position; with [`N_SUMS`], the diffuse light sum (no position is read then).
    p: [Vec3; 3],
    /// World normal; with [`N_SUMS`], the specular light sum.
    n: [Vec3; 3],
    uv: [Vec2; 3],
    c: [Vec3; 3],
    /// The raster triangle's index (into the frame's tangent-frame table, when it has one).
    id: u32,
}

impl Varyings {
    /// Perspective-correct barycentrics `(p1, p2)` of the window point `(x, y)`, and
    /// `1 / sum(q_i)` (which the uv derivatives reuse): the one formula that the one-fragment
    /// and the 8-lane paths both use, so that they agree to the bit.
    #[inline(always)]
    fn perspective_barycentrics(&self, x: f32, y: f32) -> (f32, f32, f32) {
        let (dx, dy) = (x - self.origin[0], y - self.origin[1]);
        let b1 = self.db1[0] * dx + self.db1[1] * dy;
        let b2 = self.db2[0] * dx + self.db2[1] * dy;
        let q = [
            (1.0 - b1 - b2) * self.inv_w[0],
            b1 * self.inv_w[1],
            b2 * self.inv_w[2],
        ];
        let inv = 1.0 / (q[0] + q[1] + q[2]);
        (q[1] * inv, q[2] * inv, inv)
    }
}

const N_POS: u8 = 1;
const N_NRM: u8 = 2;
const N_UV: u8 = 4;
const N_VCOLOR: u8 = 8;
const N_FINAL: u8 = 16;
const N_DERIV: u8 = 32;
const N_TAN: u8 = 64;
/// Flat or Gouraud lighting sums in `p` (diffuse) and `n` (specular), textures per pixel.
const N_SUMS: u8 = 128;

fn needs_bits(n: Needs) -> u8 {
    [
        (n.position, N_POS),
        (n.normal, N_NRM),
        (n.uv, N_UV),
        (n.vertex_color, N_VCOLOR),
        (n.final_color, N_FINAL),
        (n.uv_derivatives, N_DERIV),
        (n.tangents, N_TAN),
        (n.light_sums, N_SUMS),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |acc, (_, bit)| acc | bit)
}

fn deltas<T: Copy + std::ops::Sub<Output = T>>(a: [T; 3]) -> [T; 3] {
    [a[0], a[1] - a[0], a[2] - a[0]]
}

fn blend<T>(weights: &[Vec3; 3], values: [T; 3]) -> [T; 3]
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f32, Output = T>,
{
    weights.map(|b| values[0] * b.x + values[1] * b.y + values[2] * b.z)
}

/// The environment map and the camera rays through the pixels.
struct Environment<'a> {
    map: &'a crate::environment::EnvironmentMap,
    /// The rays of the (jittered) camera: the ray through window point `p` of a jittered
    /// image is the unjittered one through `p - jitter`.
    rays: PixelRays,
}

impl Environment<'_> {
    /// The environment seen through window point `(x, y)`, with the ray footprint of a pixel.
    fn sample(&self, x: f32, y: f32) -> Vec3 {
        let r = &self.rays;
        let dir = r.d0 + r.dx * x + r.dy * y;
        self.map.sample(dir, r.dx, r.dy)
    }

    /// [`Environment::sample`] at window points `(x[k], y)`, to the bit.
    #[inline(always)]
    fn sample8(&self, x: &[f32; 8], y: f32) -> [Vec3; 8] {
        let r = &self.rays;
        let mut dir = [[0.0f32; 8]; 3];
        for k in 0..8 {
            // The same operations as `sample`: (d0 + dx x) + dy y.
            let d = r.d0 + r.dx * x[k] + r.dy * y;
            (dir[0][k], dir[1][k], dir[2][k]) = (d.x, d.y, d.z);
        }
        self.map.sample8(&dir, r.dx, r.dy)
    }
}

/// Per raster triangle, the corner-0-and-differences form of `dP/du` and `dP/dv` (as
/// [`Varyings`] stores attributes), or nothing when no object reads tangent frames.
fn tangent_frame_table(
    g: &Geometry,
    clipped: &Clipped,
    raster: &Rasterizer,
) -> Vec<[[Vec3; 3]; 2]> {
    if g.tangents.is_empty() {
        return Vec::new();
    }
    let frame = |id: u32| {
        let (source, weights) = clipped.source(id);
        let src = g.triangles[source as usize];
        let t = src.map(|i| g.tangents.get(i as usize).copied().unwrap_or_default());
        [
            deltas(at_corners(weights, t.map(|t| t[0]))),
            deltas(at_corners(weights, t.map(|t| t[1]))),
        ]
    };
    let mut table = vec![[[Vec3::ZERO; 3]; 2]; clipped.sources.len()];
    raster.install(|| {
        table
            .par_chunks_mut(4096)
            .enumerate()
            .for_each(|(chunk, out)| {
                for (i, o) in out.iter_mut().enumerate() {
                    *o = frame((chunk * 4096 + i) as u32);
                }
            });
    });
    table
}

/// Everything the fragment stage reads.
struct Shading<'a> {
    /// Per raster triangle `[dP/du, dP/dv]` (see [`tangent_frame_table`]); empty when unused.
    tangent_frames: Vec<[[Vec3; 3]; 2]>,
    env: Option<Environment<'a>>,
    /// What reflective materials reflect (empty for a scene without them).
    reflections: crate::environment::Reflections,
    scene: &'a Scene,
    settings: &'a RenderSettings,
    geometry: &'a Geometry,
    clipped: &'a Clipped,
    lights: &'a LightSet,
    sampler: Sampler,
    eye: Vec3,
    background: Vec3,
    /// Each scene material as nyquist-shade's (made once per frame, not per fragment).
    materials: Vec<nyquist_shade::Material>,
    #[cfg(test)]
    scalar_only: bool,
}

/// A fragment's interpolated inputs.
struct Inputs {
    p: Vec3,
    n: Vec3,
    uv: Vec2,
    duv: Derivatives,
    c: Vec3,
    tu: Vec3,
    tv: Vec3,
}

impl Shading<'_> {
    fn material(&self, v: &Varyings) -> &Material {
        &self.scene.materials[v.material as usize]
    }

    /// The per-vertex color the lit or unlit shader starts from (vertex color or `kd`).
    fn base_colors(&self, object: &ObjectRange, src: [u32; 3], m: &Material) -> [Vec3; 3] {
        match object.colors() {
            Some(c) => src.map(|i| c[(i - object.base) as usize]),
            None => [m.kd; 3],
        }
    }

    fn interpolate(&self, v: &Varyings, x: f32, y: f32) -> Inputs {
        let (p1, p2, inv) = v.perspective_barycentrics(x, y);
        let lerp3 = |a: &[Vec3; 3]| a[0] + a[1] * p1 + a[2] * p2;
        let mut f = Inputs {
            p: Vec3::ZERO,
            n: Vec3::ZERO,
            uv: Vec2::ZERO,
            duv: Derivatives::ZERO,
            c: v.c[0],
            tu: Vec3::ZERO,
            tv: Vec3::ZERO,
        };
        if v.needs & N_TAN != 0
            && let Some([tu, tv]) = self.tangent_frames.get(v.id as usize)
        {
            f.tu = lerp3(tu);
            f.tv = lerp3(tv);
        }
        if v.needs & (N_POS | N_SUMS) != 0 {
            f.p = lerp3(&v.p);
        }
        if v.needs & (N_NRM | N_SUMS) != 0 {
            f.n = lerp3(&v.n);
        }
        if v.needs & (N_VCOLOR | N_FINAL) != 0 {
            f.c = lerp3(&v.c);
        }
        if v.needs & N_UV != 0 {
            f.uv = v.uv[0] + v.uv[1] * p1 + v.uv[2] * p2;
            if v.needs & N_DERIV != 0 {
                // Analytic derivatives by the quotient rule: with Q = sum q_i and
                // p_i = q_i / Q, d(p_i)/dx = (dq_i/dx - p_i dQ/dx) / Q.
                let dq1 = [v.db1[0] * v.inv_w[1], v.db1[1] * v.inv_w[1]];
                let dq2 = [v.db2[0] * v.inv_w[2], v.db2[1] * v.inv_w[2]];
                let dq0 = [
                    -(v.db1[0] + v.db2[0]) * v.inv_w[0],
                    -(v.db1[1] + v.db2[1]) * v.inv_w[0],
                ];
                let mut d = [Vec2::ZERO; 2];
                for axis in 0..2 {
                    let dsum = dq0[axis] + dq1[axis] + dq2[axis];
                    let dp1 = (dq1[axis] - p1 * dsum) * inv;
                    let dp2 = (dq2[axis] - p2 * dsum) * inv;
                    d[axis] = v.uv[1] * dp1 + v.uv[2] * dp2;
                }
                f.duv = Derivatives {
                    dudx: d[0].x,
                    dvdx: d[0].y,
                    dudy: d[1].x,
                    dvdy: d[1].y,
                };
            }
        }
        f
    }

    /// Flat or Gouraud lighting finished at a pixel: the interpolated `diffuse` and `specular`
    /// sums of triangle `v` times the pixel's coefficients `[ka, kd, ks]`, plus `ka` times
    /// the ambient light.
    pub(super) fn lit_by_sums(
        &self,
        v: &Varyings,
        diffuse: Vec3,
        specular: Vec3,
        [ka, kd, ks]: [Vec3; 3],
    ) -> Vec3 {
        let sums = LightSums {
            ambient: self.lights.ambient(),
            diffuse,
            specular,
        };
        let lit = sums.color(
            &self.materials[v.material as usize]
                .with_ambient(ka)
                .with_diffuse(kd)
                .with_specular(ks),
        );
        with_emission(lit, self.material(v))
    }

    /// What a sample that no triangle covers shows at window point `(x, y)`: the environment
    /// map, or the background colour.
    fn background_at(&self, x: f32, y: f32) -> Vec3 {
        match &self.env {
            Some(env) => env.sample(x, y),
            None => self.background,
        }
    }

    /// [`Self::fragment`] and the fragment's alpha: the material's opacity, times the diffuse
    /// texture's alpha where the texture is read and has any ([`crate::plan::transparent`]).
    fn fragment_alpha(&self, v: &Varyings, x: f32, y: f32) -> (Vec3, f32) {
        let c = self.fragment(v, x, y);
        let m = self.material(v);
        let mut a = m.opacity;
        if v.needs & N_UV != 0
            && self.settings.shader != Shader::Normal
            && let Some(t) = m.kd_texture.as_ref().filter(|t| !t.is_opaque())
        {
            let f = self.interpolate(v, x, y);
            a *= t.sample(&self.sampler, f.uv, f.duv).w;
        }
        (c, a)
    }

    fn sample(&self, tex: &nyquist_texture::Texture2D, f: &Inputs) -> Vec3 {
        tex.sample(&self.sampler, f.uv, f.duv).truncate()
    }

    /// The linear color of triangle `v` at window point `(x, y)`.
    fn fragment(&self, v: &Varyings, x: f32, y: f32) -> Vec3 {
        let f = self.interpolate(v, x, y);
        if v.needs & N_FINAL != 0 {
            return f.c;
        }
        let m = self.material(v);
        let uv_ok = v.needs & N_UV != 0;
        match self.settings.shader {
            Shader::Unlit => match (&m.kd_texture, uv_ok) {
                (Some(t), true) => self.sample(t, &f) * m.kd_texture_factor,
                _ => f.c,
            },
            Shader::Normal => f.n.normalize_or_zero() * 0.5 + 0.5,
            Shader::BlinnPhong | Shader::Bump | Shader::Displacement => {
                let mut n = f.n.normalize_or_zero();
                let mut p = f.p;
                let kd = match (&m.kd_texture, uv_ok) {
                    (Some(t), true) => self.sample(t, &f) * m.kd_texture_factor,
                    _ if v.needs & N_VCOLOR != 0 => f.c,
                    _ => m.kd,
                };
                let ks = match (&m.ks_texture, uv_ok) {
                    (Some(t), true) => self.sample(t, &f),
                    _ => m.ks,
                };
                let ka = match (&m.ka_texture, uv_ok) {
                    (Some(t), true) => self.sample(t, &f) * m.ka_texture_factor,
                    _ => m.ka,
                };
                if v.needs & N_SUMS != 0 {
                    return self.lit_by_sums(v, f.p, f.n, [ka, kd, ks]);
                }
                if let (Some(t), true) = (&m.normal_texture, uv_ok) {
                    let c = self.sample(t, &f);
                    n = surface::mapped_normal(c, m.normal_convention, n, f.tu, f.tv);
                }
                let height = match (&m.height, uv_ok, self.settings.shader) {
                    (_, _, Shader::BlinnPhong) | (_, false, _) => None,
                    (h, true, _) => h.as_ref(),
                };
                let method = self.settings.surface.method;
                if let (Some(hm), Shader::Bump, SurfaceMethod::General) =
                    (height, self.settings.shader, method)
                {
                    n = surface::general_bump(
                        hm,
                        m.bump.scale,
                        &self.sampler,
                        f.uv,
                        f.duv,
                        n,
                        f.tu,
                        f.tv,
                    );
                } else if let (Some(hm), SurfaceMethod::Course) = (height, method) {
                    let BumpCourse { normal, point } = bump(
                        hm,
                        m.bump,
                        n,
                        p,
                        f.uv,
                        self.settings.shader == Shader::Displacement,
                    );
                    n = normal;
                    p = point;
                }
                let material = self.materials[v.material as usize]
                    .with_ambient(ka)
                    .with_diffuse(kd)
                    .with_specular(ks);
                let lit = shade_model(
                    &material,
                    self.lights,
                    self.eye,
                    Fragment {
                        position: p,
                        normal: n,
                    },
                );
                let lit = with_emission(lit, m);
                if self.reflects(m) {
                    lit + self.reflection(v, m, &f, x, y, n)
                } else {
                    lit
                }
            }
        }
    }

    /// Whether fragments of `m` add a reflection.
    #[inline]
    fn reflects(&self, m: &Material) -> bool {
        m.reflects()
            && !self.reflections.is_empty()
            && crate::environment::reflection_drawn(m, self.settings)
    }

    /// What material `m` of triangle `v` reflects at window `(x, y)`, whose interpolated
    /// inputs are `f` and shading normal `n`: the environment along the reflected view
    /// vector, with the footprint from the same attributes interpolated one pixel to the
    /// right and one below ([`crate::environment`]).
    fn reflection(&self, v: &Varyings, m: &Material, f: &Inputs, x: f32, y: f32, n: Vec3) -> Vec3 {
        use crate::environment::SurfacePoint;
        let (source, _) = self.clipped.source(v.id);
        let object = self.geometry.triangle_object[source as usize] as usize;
        let at = |g: &Inputs| SurfacePoint { p: g.p, n: g.n };
        let (fx, fy) = (
            self.interpolate(v, x + 1.0, y),
            self.interpolate(v, x, y + 1.0),
        );
        self.reflections
            .shade(object, m, self.eye, [at(f), at(&fx), at(&fy)], n)
    }
}

/// The result of the course's bump or displacement step.
#[derive(Clone, Copy, Debug)]
pub struct BumpCourse {
    /// The perturbed normal.
    pub normal: Vec3,
    /// The shaded point (moved along the normal for displacement).
    pub point: Vec3,
}

/// The course's tangent frame from the normal alone: `t = (x y / sqrt(x^2 + z^2),
/// sqrt(x^2 + z^2), z y / sqrt(x^2 + z^2))`, `b = n x t`, `TBN = [t b n]`.
///
/// ```
/// use nyquist_render::pipeline::course_tbn;
/// use nyquist_render::glam::Vec3;
/// let tbn = course_tbn(Vec3::Z);
/// assert!((tbn * Vec3::Z - Vec3::Z).length() < 1e-6);
/// ```
pub fn course_tbn(n: Vec3) -> Mat3 {
    let (x, y, z) = (n.x, n.y, n.z);
    let r = (x * x + z * z).sqrt();
    let t = if r > 0.0 {
        Vec3::new(x * y / r, r, z * y / r)
    } else {
        Vec3::X
    };
    let b = n.cross(t);
    Mat3::from_cols(t, b, n)
}

/// The course's bump mapping (and, with `displace`, displacement mapping) at `uv`:
/// `dU = kh kn (h(u + 1/w, v) - h(u, v))`, `dV = kh kn (h(u, v + 1/h) - h(u, v))`,
/// `n' = normalize(TBN (-dU, -dV, 1))`; displacement also moves the point by `kn n h(u, v)`.
///
/// This is the hook issue 8 builds on: a function of the shading normal, point and uv.
pub fn bump(
    height: &nyquist_texture::HeightMap,
    params: crate::scene::BumpParams,
    n: Vec3,
    p: Vec3,
    uv: Vec2,
    displace: bool,
) -> BumpCourse {
    let (du, dv) = height.differences(uv.x, uv.y);
    let k = params.kh * params.kn;
    let point = if displace {
        p + n * (params.kn * height.h(uv.x, uv.y))
    } else {
        p
    };
    // A flat height map leaves the normal as it was, bit for bit; huge kh tilts it towards
    // the tangent plane instead of overflowing to a zero normal.
    let (su, sv) = (-k * du, -k * dv);
    let normal = if su == 0.0 && sv == 0.0 {
        n
    } else {
        let tbn = course_tbn(n);
        nyquist_texture::surface::direction(tbn.x_axis * su + tbn.y_axis * sv + tbn.z_axis)
            .unwrap_or(n)
    };
    BumpCourse { normal, point }
}

/// `lit` plus what `m` emits (negative and NaN components read as 0); `lit` itself, to the
/// bit, for a material that emits nothing.
#[inline(always)]
pub(super) fn with_emission(lit: Vec3, m: &Material) -> Vec3 {
    if m.emission == Vec3::ZERO {
        lit
    } else {
        lit + m.emission.max(Vec3::ZERO)
    }
}

/// Where and with which normal flat shading lights triangle `tri`: its centroid, and its face
/// normal turned towards its vertex normals (the first vertex normal for a degenerate one).
fn flat_fragment(tri: &ShadingTriangle) -> Fragment {
    let [a, b, c] = tri.positions;
    let normal = if face_normal(a, b, c) == Vec3::ZERO {
        tri.normals[0]
    } else {
        tri.flat_normal()
    };
    Fragment {
        position: tri.centroid(),
        normal,
    }
}

/// A nyquist-shade material from the scene's (coefficients already validated at load time;
/// invalid ones fall back to black rather than fail mid-frame).
fn material_for(m: &Material) -> nyquist_shade::Material {
    let clean = |v: Vec3| {
        if v.is_finite() {
            v.max(Vec3::ZERO)
        } else {
            Vec3::ZERO
        }
    };
    let p = if m.shininess.is_finite() && m.shininess >= 0.0 {
        m.shininess
    } else {
        1.0
    };
    nyquist_shade::Material::new(clean(m.ka), clean(m.kd), clean(m.ks), p)
        .expect("cleaned coefficients are valid")
}

impl FragmentStage for Shading<'_> {
    type Triangle = Varyings;
    type Pixel = [f32; 4];

    #[inline(always)]
    fn setup_triangle(&self, id: u32, setup: &TriangleSetup) -> Varyings {
        let (origin, db1, db2, inv_w) = setup.interp.planes();
        let (source, weights) = self.clipped.source(id);
        let g = self.geometry;
        let src = g.triangles[source as usize];
        let object_index = g.triangle_object[source as usize] as usize;
        let object = &self.scene.objects[object_index];
        let range = &g.objects[object_index];
        let m = &self.scene.materials[object.material];
        let need = needs(object, m, self.settings);
        let mut v = Varyings {
            origin,
            db1,
            db2,
            inv_w,
            material: object.material as u32,
            needs: needs_bits(need),
            ..Varyings::default()
        };
        let flip = self.settings.shader.is_lit()
            && self.settings.lighting == crate::settings::Lighting::TwoSided
            && g.world_needed
            && lit_from_behind(
                range.seen_from_behind(setup),
                src.map(|i| g.world[i as usize]),
                self.eye,
            );
        let world = || -> [[Vec3; 3]; 2] {
            if g.world_needed {
                let w = src.map(|i| g.world[i as usize]);
                let n = [w[0][1], w[1][1], w[2][1]];
                [
                    [w[0][0], w[1][0], w[2][0]],
                    if flip { n.map(|n| -n) } else { n },
                ]
            } else {
                [[Vec3::ZERO; 3]; 2]
            }
        };
        if need.position || need.normal {
            let [p, n] = world();
            v.p = deltas(at_corners(weights, p));
            v.n = deltas(at_corners(weights, n));
        }
        if need.uv
            && let Some(uvs) = range.uvs()
        {
            let uv = src.map(|i| uvs[(i - range.base) as usize]);
            v.uv = deltas(at_corners(weights, uv));
        }
        if need.vertex_color {
            v.c = deltas(at_corners(weights, self.base_colors(range, src, m)));
        }
        v.id = id;
        if need.light_sums {
            let [p, n] = world();
            let tri = ShadingTriangle {
                positions: p,
                normals: n,
            };
            let base_m = &self.materials[object.material];
            let sums = match self.settings.frequency {
                ShadingFrequency::Gouraud => tri.vertex_light_sums(base_m, self.lights, self.eye),
                _ => [light_sums(base_m, self.lights, self.eye, flat_fragment(&tri)); 3],
            };
            v.p = deltas(at_corners(weights, sums.map(|s| s.diffuse)));
            v.n = deltas(at_corners(weights, sums.map(|s| s.specular)));
        }
        if need.final_color {
            let base = self.base_colors(range, src, m);
            let colors: [Vec3; 3] = match self.settings.shader {
                Shader::Unlit => at_corners(weights, base),
                Shader::Normal => {
                    let [p, n] = world();
                    let tri = ShadingTriangle {
                        positions: p,
                        normals: n,
                    };
                    [tri.flat_normal() * 0.5 + 0.5; 3]
                }
                _ => {
                    let [p, n] = world();
                    let tri = ShadingTriangle {
                        positions: p,
                        normals: n,
                    };
                    let base_m = material_for(m);
                    match self.settings.frequency {
                        ShadingFrequency::Gouraud => {
                            let c: [Vec3; 3] = core::array::from_fn(|i| {
                                shade_model(
                                    &base_m.with_diffuse(base[i]),
                                    self.lights,
                                    self.eye,
                                    Fragment {
                                        position: p[i],
                                        normal: n[i],
                                    },
                                )
                            });
                            at_corners(weights, c)
                        }
                        _ => {
                            let kd = (base[0] + base[1] + base[2]) / 3.0;
                            [shade_model(
                                &base_m.with_diffuse(kd),
                                self.lights,
                                self.eye,
                                flat_fragment(&tri),
                            ); 3]
                        }
                    }
                }
            };
            v.c = deltas(if self.settings.shader.is_lit() {
                colors.map(|c| with_emission(c, m))
            } else {
                colors
            });
        }
        v
    }

    #[inline(always)]
    fn shade_row(&self, row: &ShadeRow<'_, Varyings>, out: &mut [[f32; 4]]) {
        let ssaa = self.settings.antialias == Antialias::Ssaa && row.samples().get() > 1;
        #[cfg(test)]
        let ssaa = ssaa || self.scalar_only;
        if ssaa {
            self.shade_row_scalar(row, out);
        } else {
            self.shade_row_batched(row, out);
        }
    }
}

impl Shading<'_> {
    /// One fragment at a time: SSAA (one shade per sample, at the sample), and the reference
    /// the lanes of [`batch`] are tested against.
    fn shade_row_scalar(&self, row: &ShadeRow<'_, Varyings>, out: &mut [[f32; 4]]) {
        let n = row.samples().get();
        let y = row.y as f32;
        let ssaa = self.settings.antialias == Antialias::Ssaa && n > 1;
        let positions: Vec<(f32, f32)> = (0..n).map(|s| row.samples().position(s)).collect();
        let format = self.settings.sample_format;
        for (x, px) in out.iter_mut().enumerate() {
            let fx = x as f32;
            let bg = match &self.env {
                Some(env) if (0..n).any(|s| row.id(x, s) == NO_TRIANGLE) => {
                    env.sample(fx + 0.5, y + 0.5)
                }
                _ => self.background,
            };
            if n == 1 {
                let id = row.id(x, 0);
                *px = if id == NO_TRIANGLE {
                    [bg.x, bg.y, bg.z, 0.0]
                } else {
                    let c = self.one_sample(self.fragment(row.triangle(id), fx + 0.5, y + 0.5));
                    [c.x, c.y, c.z, 1.0]
                };
                continue;
            }
            // MSAA: a pixel that one triangle covers entirely resolves to its one shade.
            let first = row.id(x, 0);
            if !ssaa && first != NO_TRIANGLE && (1..n).all(|s| row.id(x, s) == first) {
                let c = self.fragment(row.triangle(first), fx + 0.5, y + 0.5);
                let c = self.settings.sample_format.resolve_uniform(c, n);
                *px = [c.x, c.y, c.z, 1.0];
                continue;
            }
            let mut sum = Vec3::ZERO;
            let mut covered = 0u32;
            // MSAA: one shade per distinct triangle of the pixel, at the pixel centre.
            let mut cache: [(u32, Vec3); 16] = [(NO_TRIANGLE, Vec3::ZERO); 16];
            let mut cached = 0;
            for (s, &(sx, sy)) in positions.iter().enumerate() {
                let id = row.id(x, s);
                if id == NO_TRIANGLE {
                    sum += format.store(bg);
                    continue;
                }
                covered += 1;
                let c = if ssaa {
                    self.fragment(row.triangle(id), fx + sx, y + sy)
                } else if let Some(&(_, c)) = cache[..cached].iter().find(|(i, _)| *i == id) {
                    c
                } else {
                    let c = self.fragment(row.triangle(id), fx + 0.5, y + 0.5);
                    cache[cached] = (id, c);
                    cached += 1;
                    c
                };
                sum += format.store(c);
            }
            let c = format.resolve(sum, n);
            *px = [c.x, c.y, c.z, covered as f32 / n as f32];
        }
    }
}

impl Shading<'_> {
    /// A one-sample pixel's colour: as shaded, or rounded to 8 bits
    /// ([`crate::SampleFormat::Unorm8`]).
    #[inline]
    fn one_sample(&self, c: Vec3) -> Vec3 {
        match self.settings.sample_format {
            SampleFormat::Float => c,
            SampleFormat::Unorm8 => SampleFormat::Unorm8.store(c),
        }
    }
}

/// Samples per pixel as the rasterizer's type (re-exported for callers that build settings).
pub fn sample_count(n: u32) -> Option<SampleCount> {
    SampleCount::new(n)
}
