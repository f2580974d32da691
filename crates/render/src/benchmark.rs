//! The benchmark scenes S1, S1-4x and S2 of the peers' `SCENES.md`, exactly as defined there.
//!
//! In: a scene, textured or not, and a thread count. Out: frames rendered as SCENES.md sections
//! 1 to 6 define them (the f32 mesh and matrices, the viewport, culling and depth, the shading
//! formula and its rounding, the 4x pattern and box resolve), as RGBA8 pixels.
//!
//! This is the whole pipeline specialised to one scene, so that `nyquist bench` measures what
//! llvmpipe and euc measure: one frame = clear, vertex stage, setup and binning, coverage and
//! depth, shading (and resolve), with nothing kept from the previous frame except what an
//! application keeps (mesh, texture and mip chain, buffers, threads).
//!
//! - **Vertex stage:** `clip = MVP p` and the world normal `M n` per vertex, in f32, on the
//!   rasterizer's threads. The whole sphere lies inside the frustum (SCENES.md section 2),
//!   which the vertex stage checks each frame: a vertex outside the guard band or behind the near
//!   plane makes [`Benchmark::frame`] fail rather than draw wrong pixels.
//! - **Coverage and depth:** nyquist-raster's visibility buffer, cleared band by band.
//! - **Shading:** once per visible pixel (1x) or once per pixel per triangle at the pixel centre
//!   (4x), eight pixels at a time through nyquist-shade's [`PointBlinnPhong`] kernel. The world
//!   position is not interpolated: it is the point at depth `w` on the pixel's camera ray
//!   ([`PixelRays`]), the same point as the perspective-correct interpolation of `M p` in exact
//!   arithmetic, with `w` from the interpolated `1/w` that the other attributes need anyway.
//! - **Texture (textured variants):** nyquist-texture's [`MipChain8`], the llvmpipe-compatible
//!   `(a+b+c+d+2) >> 2` chain with trilinear filtering. The level of detail comes from
//!   derivatives of (u, v) computed **analytically** from the perspective-correct interpolation
//!   at each pixel, where llvmpipe takes finite differences over 2x2 quads.

use nyquist_geometry::primitives::benchmark_sphere;
use nyquist_math::glam::{DMat4, DVec4, Mat3, Mat4, Vec2, Vec3};
use nyquist_raster::{
    CullMode, DepthFunc, FragmentStage, FrontFace, GUARD_BAND_PX, NO_TRIANGLE, RasterState,
    Rasterizer, SampleCount, ShadeRow, TriangleSetup, WindowVertex, gather8_into,
};
use nyquist_shade::{PointBlinnPhong, Vec3Soa};
use nyquist_texture::fast::{MipChain8, benchmark_checker};
use std::fmt;

#[cfg(target_arch = "x86_64")]
mod x16;

/// One of the benchmark scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchScene {
    /// 1920x1080, 100,000 triangles, one sample per pixel.
    S1,
    /// S1 with 4x MSAA and a box resolve.
    S1x4,
    /// 640x480, 5,000 triangles, one sample per pixel.
    S2,
}

impl BenchScene {
    /// The scene named `S1`, `S1-4x` or `S2`.
    ///
    /// ```
    /// use nyquist_render::benchmark::BenchScene;
    /// assert_eq!(BenchScene::parse("S1-4x"), Some(BenchScene::S1x4));
    /// assert_eq!(BenchScene::parse("S3"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "S1" => Some(Self::S1),
            "S1-4x" => Some(Self::S1x4),
            "S2" => Some(Self::S2),
            _ => None,
        }
    }

    /// Frame size in pixels.
    ///
    /// ```
    /// # use nyquist_render::benchmark::BenchScene;
    /// assert_eq!(BenchScene::S2.size(), (640, 480));
    /// ```
    pub fn size(self) -> (u32, u32) {
        match self {
            Self::S1 | Self::S1x4 => (1920, 1080),
            Self::S2 => (640, 480),
        }
    }

    /// Sphere segments and rings.
    ///
    /// ```
    /// # use nyquist_render::benchmark::BenchScene;
    /// assert_eq!(BenchScene::S1.sphere(), (250, 201));
    /// ```
    pub fn sphere(self) -> (u32, u32) {
        match self {
            Self::S1 | Self::S1x4 => (250, 201),
            Self::S2 => (50, 51),
        }
    }

    /// Samples per pixel.
    ///
    /// ```
    /// # use nyquist_render::benchmark::BenchScene;
    /// assert_eq!(BenchScene::S1x4.samples().get(), 4);
    /// ```
    pub fn samples(self) -> SampleCount {
        match self {
            Self::S1x4 => SampleCount::X4,
            _ => SampleCount::X1,
        }
    }
}

/// Why a benchmark could not be set up or rendered.
#[derive(Debug)]
pub enum BenchError {
    /// The rasterizer's thread pool could not start.
    Threads(nyquist_raster::ThreadPoolError),
    /// A vertex fell outside the guard band or behind the near plane: the scene needs clipping.
    NeedsClipping {
        /// The first offending vertex.
        vertex: usize,
    },
    /// Building a resource failed (a message naming it).
    Setup(String),
}

impl fmt::Display for BenchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Threads(e) => write!(f, "{e}"),
            Self::NeedsClipping { vertex } => write!(
                f,
                "vertex {vertex} lies outside the guard band or behind the near plane; \
                 the benchmark path draws unclipped scenes only"
            ),
            Self::Setup(what) => write!(f, "benchmark setup failed: {what}"),
        }
    }
}

impl std::error::Error for BenchError {}

/// The background, 0x202028.
pub const BACKGROUND: [u8; 4] = [0x20, 0x20, 0x28, 0xff];
/// The untextured albedo.
const ALBEDO: Vec3 = Vec3::new(0.9, 0.45, 0.15);
/// [`ALBEDO`] in 8 bits, the flat colour of a frame timed without shading.
const FLAT: [u8; 4] = [230, 115, 38, 255];

/// The f32 matrices of SCENES.md section 2: `(MVP, M)` for a `width` x `height` frame, built and
/// multiplied in f64 and rounded once.
///
/// ```
/// use nyquist_render::benchmark::scene_matrices;
/// let (mvp, m) = scene_matrices(1920, 1080);
/// assert_eq!(mvp.row(0).x, 1.1208017);
/// assert_eq!(mvp.row(3).w, 2.7309506);
/// assert_eq!(m.row(0).x, 0.8253356);
/// ```
pub fn scene_matrices(width: u32, height: u32) -> (Mat4, Mat4) {
    let (proj_view, model) = scene_matrices_f64(width, height);
    ((proj_view * model).as_mat4(), model.as_mat4())
}

/// [`scene_matrices`] before they are multiplied and rounded: projection x view, and model.
fn scene_matrices_f64(width: u32, height: u32) -> (DMat4, DMat4) {
    let fovy = 45.0f64.to_radians();
    let half = fovy / 2.0;
    let d = 1.0 / (0.95 * half.tan()).atan().sin();
    let model = DMat4::from_rotation_x(0.35) * DMat4::from_rotation_y(-0.6);
    let view = DMat4::from_translation((0.0, 0.0, -d).into());
    let f = half.cos() / half.sin();
    let (near, far) = (0.1f64, 100.0f64);
    let aspect = f64::from(width) / f64::from(height);
    let proj = DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, -(far + near) / (far - near), -1.0),
        DVec4::new(0.0, 0.0, -(2.0 * far * near) / (far - near), 0.0),
    );
    (proj * view, model)
}

/// The world-space point seen at a window position `(x, y)` at clip depth `w`, as
/// `origin + w (d0 + dx x + dy y)`, for a camera whose clip `w` is an affine function of the
/// world position (any perspective projection).
///
/// With `M = projection x view`, the clip rows x, y and w of a world point `P` are
/// `M_r . (P, 1)`, and at window `(x, y)` they equal `w x_ndc`, `w y_ndc` and `w`. These are
/// three linear equations in `P`; with `A` their 3x3 part and `t` their constant column,
/// `P = w A^-1 (x_ndc, y_ndc, 1) - A^-1 t`, and `x_ndc`, `y_ndc` are affine in `(x, y)`. Made
/// in f64 and rounded once. There is no cancellation: the origin is the eye, and `w` scales a
/// direction.
///
/// ```
/// use nyquist_math::glam::{DMat4, Vec3};
/// use nyquist_math::{DepthConvention, perspective_fov_f64};
/// use nyquist_render::benchmark::PixelRays;
/// // An eye at (0, 0, 5) looking down -z, 90 degrees, 200 x 100 pixels.
/// let fovy = std::f64::consts::FRAC_PI_2;
/// let proj = perspective_fov_f64(fovy, 200.0, 100.0, 0.1, 100.0, DepthConvention::OPENGL);
/// let view = DMat4::from_translation((0.0, 0.0, -5.0).into());
/// let rays = PixelRays::new(proj * view, 200, 100).unwrap();
/// assert_eq!(rays.origin, Vec3::new(0.0, 0.0, 5.0));
/// // The window centre at w = 2 is two units in front of the eye.
/// let p = rays.origin + 2.0 * (rays.d0 + rays.dx * 100.0 + rays.dy * 50.0);
/// assert!((p - Vec3::new(0.0, 0.0, 3.0)).length() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelRays {
    /// The point all rays start from (the eye).
    pub origin: Vec3,
    /// The direction per unit `w` at window `(0, 0)`.
    pub d0: Vec3,
    /// Its change per window pixel in x.
    pub dx: Vec3,
    /// Its change per window pixel in y (down).
    pub dy: Vec3,
}

impl PixelRays {
    /// The rays of `proj_view` over a `width` x `height` window (y down, as the viewport maps
    /// it), or `None` when clip `w` does not determine the point (an orthographic projection, or
    /// a degenerate matrix).
    pub fn new(proj_view: DMat4, width: u32, height: u32) -> Option<Self> {
        use nyquist_math::glam::{DMat3, DVec3};
        let m = proj_view.transpose(); // rows as columns
        let rows = [m.x_axis, m.y_axis, m.w_axis].map(DVec4::truncate);
        let a = DMat3::from_cols(rows[0], rows[1], rows[2]).transpose();
        let t = DVec3::new(m.x_axis.w, m.y_axis.w, m.w_axis.w);
        // Singular relative to the rows' lengths (which bound |det|), so that the test does not
        // depend on units: an orthographic w row is all zeros.
        let scale: f64 = rows.iter().map(|r| r.length()).product();
        let det = a.determinant();
        if !det.is_finite() || det.abs() <= 1e-12 * scale {
            return None;
        }
        let inv = a.inverse();
        // x_ndc = 2 x / width - 1, y_ndc = 1 - 2 y / height.
        let (sx, sy) = (2.0 / f64::from(width), -2.0 / f64::from(height));
        Some(Self {
            origin: (-(inv * t)).as_vec3(),
            d0: (inv.z_axis - inv.x_axis + inv.y_axis).as_vec3(),
            dx: (inv.x_axis * sx).as_vec3(),
            dy: (inv.y_axis * sy).as_vec3(),
        })
    }
}

/// How the textured variants filter the checkerboard.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BenchFilter {
    /// What SCENES.md requires of the renderer under test: llvmpipe's trilinear mipmapping.
    #[default]
    Trilinear,
    /// The euc harness's sampler: nearest texel of level 0, no mipmaps. Not a benchmark scene
    /// of SCENES.md; it measures nyquist doing the texture work euc does, for a like-for-like
    /// ratio.
    Nearest,
}

/// A benchmark scene ready to render frames.
pub struct Benchmark {
    scene: BenchScene,
    width: u32,
    height: u32,
    // What an application keeps between frames.
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    mvp: Mat4,
    model: Mat3,
    rays: PixelRays,
    texture: Option<MipChain8>,
    filter: BenchFilter,
    kernel: PointBlinnPhong,
    /// The 16-lane AVX-512 shading, where the CPU has it.
    #[cfg(target_arch = "x86_64")]
    sixteen: Option<x16::Sixteen>,
    uniform_resolve: [u8; 256],
    raster: Rasterizer,
    // Rewritten every frame.
    window: Vec<WindowVertex>,
    /// World-space normals.
    world: Vec<Vec3>,
    varyings: Vec<Varyings>,
    pixels: Vec<[u8; 4]>,
}

impl fmt::Debug for Benchmark {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Benchmark")
            .field("scene", &self.scene)
            .finish_non_exhaustive()
    }
}

impl Benchmark {
    /// Prepare `scene` (textured or not) for rendering on `threads` threads.
    pub fn new(scene: BenchScene, textured: bool, threads: usize) -> Result<Self, BenchError> {
        let (width, height) = scene.size();
        let (segments, rings) = scene.sphere();
        let mesh =
            benchmark_sphere(segments, rings).map_err(|e| BenchError::Setup(e.to_string()))?;
        let (mvp, model) = scene_matrices(width, height);
        let (proj_view, _) = scene_matrices_f64(width, height);
        let rays = PixelRays::new(proj_view, width, height)
            .ok_or_else(|| BenchError::Setup("the camera has no perspective rays".into()))?;
        let texture = if textured {
            Some(
                MipChain8::new(&benchmark_checker())
                    .map_err(|e| BenchError::Setup(e.to_string()))?,
            )
        } else {
            None
        };
        let raster = Rasterizer::new(threads).map_err(BenchError::Threads)?;
        let n = mesh.vertex_count();
        let kernel = PointBlinnPhong::benchmark_scene();
        Ok(Self {
            scene,
            width,
            height,
            positions: mesh.positions().to_vec(),
            normals: mesh.normals().map(<[Vec3]>::to_vec).unwrap_or_default(),
            uvs: mesh.uvs().map(<[Vec2]>::to_vec).unwrap_or_default(),
            triangles: mesh.indices().to_vec(),
            mvp,
            model: Mat3::from_mat4(model),
            rays,
            texture,
            filter: BenchFilter::Trilinear,
            kernel,
            #[cfg(target_arch = "x86_64")]
            sixteen: x16::Sixteen::detect(&kernel),
            uniform_resolve: std::array::from_fn(|b| {
                resolve_box(&vec![[b as u8, 0, 0, 255]; scene.samples().get()])[0]
            }),
            raster,
            window: vec![WindowVertex::default(); n],
            world: vec![Vec3::ZERO; n],
            varyings: Vec::new(),
            pixels: vec![BACKGROUND; (width * height) as usize],
        })
    }

    /// Filter the textured variant with `filter` from the next frame on (trilinear unless set;
    /// no effect untextured).
    pub fn set_filter(&mut self, filter: BenchFilter) {
        self.filter = filter;
    }

    /// Bytes of every buffer the benchmark keeps: mesh, per-vertex and per-triangle data, the
    /// texture, the frame and the rasterizer's storage. Compare with the process's peak
    /// resident memory (`/usr/bin/time -f %M`) to see what else a frame costs.
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of_val;
        let vecs = size_of_val(self.positions.as_slice())
            + size_of_val(self.normals.as_slice())
            + size_of_val(self.uvs.as_slice())
            + size_of_val(self.triangles.as_slice())
            + size_of_val(self.window.as_slice())
            + size_of_val(self.world.as_slice())
            + self.varyings.capacity() * std::mem::size_of::<Varyings>()
            + size_of_val(self.pixels.as_slice());
        vecs + self.texture.as_ref().map_or(0, MipChain8::memory_bytes) + self.raster.memory_bytes()
    }

    /// Frame size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The last frame, row 0 at the top, RGBA8.
    pub fn pixels(&self) -> &[[u8; 4]] {
        &self.pixels
    }

    /// Render one whole frame: clear, vertex stage, setup, coverage and depth, shading (and the
    /// resolve for S1-4x), each band fused while it is in cache.
    pub fn frame(&mut self) -> Result<(), BenchError> {
        self.vertex_stage()?;
        self.draw(true)
    }

    /// Render one frame in three timed steps: the vertex stage; a frame with a flat colour in
    /// place of shading (clear, setup, binning, coverage, depth, flat colour); and the whole fused frame
    /// again, whose extra time over the second step is the shading (and resolve). For the
    /// per-stage breakdown; [`Benchmark::frame`] is the frame that is timed end to end.
    pub fn frame_staged(&mut self) -> Result<StageTimes, BenchError> {
        use std::time::Instant;
        let t0 = Instant::now();
        self.vertex_stage()?;
        let t1 = Instant::now();
        self.draw(false)?;
        let t2 = Instant::now();
        self.draw(true)?;
        let t3 = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        Ok(StageTimes {
            vertex_ms: ms(t0, t1),
            raster_ms: ms(t1, t2),
            shade_ms: (ms(t2, t3) - ms(t1, t2)).max(0.0),
        })
    }

    /// Setup, coverage and depth of a frame whose vertex stage has run, each band shaded right
    /// after its depth tests when `shade`, or given a flat colour (a fragment stage that keeps
    /// nothing per triangle) to time rasterization alone. The samples live in per-thread
    /// scratch bands that stay in cache.
    fn draw(&mut self, shade: bool) -> Result<(), BenchError> {
        let frame = Frame {
            width: self.width,
            height: self.height,
            samples: self.scene.samples(),
            window: &self.window,
            triangles: &self.triangles,
            state: self.state(),
        };
        if shade {
            let stage = Shading {
                triangles: &self.triangles,
                world: &self.world,
                rays: self.rays,
                uvs: &self.uvs,
                texture: self.texture.as_ref(),
                filter: self.filter,
                kernel: &self.kernel,
                #[cfg(target_arch = "x86_64")]
                sixteen: self.sixteen,
                uniform_resolve: self.uniform_resolve,
                lane_x: std::hint::black_box(std::array::from_fn(|k| k as f32)),
            };
            frame.render(
                &mut self.raster,
                &stage,
                &mut self.varyings,
                &mut self.pixels,
            )
        } else {
            frame.render(
                &mut self.raster,
                &FlatColour,
                &mut Vec::new(),
                &mut self.pixels,
            )
        }
    }

    fn state(&self) -> RasterState {
        RasterState {
            cull: CullMode::Back,
            front_face: FrontFace::CounterClockwise,
            depth_func: DepthFunc::Less,
            ..RasterState::default()
        }
    }

    fn vertex_stage(&mut self) -> Result<(), BenchError> {
        use rayon::prelude::*;
        let (w, h) = (self.width as f32, self.height as f32);
        let (mvp, model) = (self.mvp, self.model);
        let positions = &self.positions;
        let normals = &self.normals;
        let bad = self.raster.install(|| {
            self.window
                .par_chunks_mut(4096)
                .zip(self.world.par_chunks_mut(4096))
                .enumerate()
                .map(|(c, (win, world))| {
                    let mut bad = None;
                    for (j, (wv, wo)) in win.iter_mut().zip(world).enumerate() {
                        let i = c * 4096 + j;
                        let p = positions[i];
                        let clip = mvp * p.extend(1.0);
                        let inv_w = 1.0 / clip.w;
                        let ndc = clip.truncate() * inv_w;
                        let x = (ndc.x + 1.0) * w * 0.5;
                        let y = (1.0 - ndc.y) * h * 0.5;
                        let inside = clip.w > 0.0
                            && clip.z >= -clip.w
                            && x.abs() <= GUARD_BAND_PX
                            && y.abs() <= GUARD_BAND_PX;
                        if !inside && bad.is_none() {
                            bad = Some(i);
                        }
                        *wv = WindowVertex::new(x, y, ndc.z, inv_w);
                        *wo = model * normals[i];
                    }
                    bad
                })
                .reduce(|| None, Option::or)
        });
        match bad {
            Some(vertex) => Err(BenchError::NeedsClipping { vertex }),
            None => Ok(()),
        }
    }
}

/// What every frame of a benchmark draws, whatever its fragment stage.
struct Frame<'a> {
    width: u32,
    height: u32,
    samples: SampleCount,
    window: &'a [WindowVertex],
    triangles: &'a [[u32; 3]],
    state: RasterState,
}

impl Frame<'_> {
    /// Clear, rasterize and run `stage` into `pixels`, band by band in scratch bands.
    fn render<S: FragmentStage<Pixel = [u8; 4]>>(
        &self,
        raster: &mut Rasterizer,
        stage: &S,
        varyings: &mut Vec<S::Triangle>,
        pixels: &mut [[u8; 4]],
    ) -> Result<(), BenchError> {
        raster
            .render_transient(
                self.width,
                self.height,
                self.samples,
                self.window,
                self.triangles,
                &self.state,
                1.0,
                stage,
                varyings,
                pixels,
            )
            .map_err(|e| BenchError::Setup(e.to_string()))?;
        Ok(())
    }
}

/// Wall-clock time of each stage of one frame, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Vertex stage.
    pub vertex_ms: f64,
    /// Clear, setup (with the fragment stage's per-triangle setup), binning, coverage and depth.
    pub raster_ms: f64,
    /// Shading and resolve.
    pub shade_ms: f64,
}

/// Everything the fragment stage reads.
struct Shading<'a> {
    triangles: &'a [[u32; 3]],
    /// World-space normals.
    world: &'a [Vec3],
    /// World-space positions from window positions and `w`.
    rays: PixelRays,
    uvs: &'a [Vec2],
    texture: Option<&'a MipChain8>,
    filter: BenchFilter,
    kernel: &'a PointBlinnPhong,
    /// The 16-lane AVX-512 shading of 1x rows, where the CPU has it.
    #[cfg(target_arch = "x86_64")]
    sixteen: Option<x16::Sixteen>,
    /// `resolve_box` of n equal samples of each 8-bit value, for the scene's sample count n.
    uniform_resolve: [u8; 256],
    /// `0, 1, ..., 7`: lane `k`'s column offset, hidden from the optimizer (see
    /// [`Shading::interpolate`]).
    lane_x: [f32; 8],
}

/// What the fragment stage keeps per triangle, as one flat record so that eight lanes gather
/// it field by field: planes over the window, relative to vertex 0, of `1/w` and of every
/// attribute divided by `w` (as llvmpipe's setup makes them). A fragment at `(dx, dy)` from
/// vertex 0 evaluates `q = q0 + qx dx + qy dy` and each `a = (A0 + Ax dx + Ay dy) / q`: three
/// numbers per attribute, where barycentric weights and vertex values took more fields and
/// more arithmetic. Field offsets are the `V_*` constants.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
struct Varyings([f32; V_LEN]);

impl Default for Varyings {
    fn default() -> Self {
        Self([0.0; V_LEN])
    }
}

/// Window position of vertex 0 (x, y), the planes' origin.
const V_ORIGIN: usize = 0;
/// The plane of 1/w: its value at the origin, d/dx, d/dy.
const V_Q: usize = 2;
/// The planes of normal / w, one (value, d/dx, d/dy) triple per component.
const V_N: usize = 5;
/// The same for (u, v) (2 triples).
const V_UV: usize = 14;
/// Fields gathered without a texture (14 used, rounded up to a multiple of 8).
const V_UNTEXTURED: usize = 16;
/// Fields in a record, gathered with a texture (20 used).
const V_LEN: usize = 24;

impl AsRef<[f32; V_UNTEXTURED]> for Varyings {
    fn as_ref(&self) -> &[f32; V_UNTEXTURED] {
        self.0[..V_UNTEXTURED]
            .try_into()
            .expect("a record holds V_UNTEXTURED fields")
    }
}

impl AsRef<[f32; V_LEN]> for Varyings {
    fn as_ref(&self) -> &[f32; V_LEN] {
        &self.0
    }
}

/// Round half to even for `0 <= x < 2^22`, without a libm call: adding 2^23 leaves no
/// fraction bits, and the FPU's default rounding is to nearest even.
#[inline(always)]
fn round_half_even(x: f32) -> f32 {
    (x + 8_388_608.0) - 8_388_608.0
}

/// SCENES.md section 4: `round(clamp(c, 0, 1) * 255)`, half to even as llvmpipe does, as the
/// low byte of a `u32`. After the clamp (which maps NaN to 0), `x + 2^23` holds the rounded
/// integer in its low mantissa bits: no float-to-int conversion, so the lanes vectorize.
#[inline(always)]
// Not `clamp`: it propagates NaN, and NaN must become 0 here.
#[allow(clippy::manual_clamp)]
fn unorm8_bits(c: f32) -> u32 {
    (c.max(0.0).min(1.0) * 255.0 + 8_388_608.0).to_bits() & 0xff
}

/// `log2(x)` for the level of detail, without a libm call so that it vectorizes: the exponent
/// from the bits, and for the mantissa `m` in [1, 2) the series
/// `log2 m = (2 / ln 2) (s + s^3/3 + s^5/5 + ...)`, `s = (m - 1) / (m + 1)`, to `s^9`
/// (|s| <= 1/3: error below 1e-6). Zero gives about -127 (a magnified level, clamped to 0 by
/// the sampler); NaN gives a finite value, also clamped.
#[inline(always)]
fn log2_lanes(x: f32) -> f32 {
    let bits = x.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 127;
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let series = s
        * (2.885_39
            + s2 * (0.961_796_7 + s2 * (0.577_078 + s2 * (0.412_198_57 + s2 * 0.320_598_9))));
    exponent as f32 + series
}

/// [`BACKGROUND`] as a little-endian `u32`.
const BACKGROUND_BITS: u32 = u32::from_le_bytes(BACKGROUND);

/// Eight fragments' interpolated inputs, structure of arrays.
struct Lanes8 {
    p: Vec3Soa<8>,
    n: Vec3Soa<8>,
    albedo: Vec3Soa<8>,
}

impl FragmentStage for Shading<'_> {
    type Triangle = Varyings;
    type Pixel = [u8; 4];

    // Inlined into the setup job, so that it is compiled at the job's SIMD level: as a call
    // it was compiled for the x86-64 baseline, scalar SSE2 f64 arithmetic.
    #[inline(always)]
    fn setup_triangle(&self, id: u32, setup: &TriangleSetup) -> Varyings {
        let (origin, db1, db2, inv_w) = setup.interp.planes();
        let tri = self.triangles[id as usize];
        let q = inv_w.map(f64::from);
        let (b1, b2) = (db1.map(f64::from), db2.map(f64::from));
        let mut f = [0.0f32; V_LEN];
        f[V_ORIGIN..V_ORIGIN + 2].copy_from_slice(&origin);
        // The plane through the three vertices' values `v` (each already divided by w), in
        // f64 and rounded once: the value at vertex 0 and the gradient of the screen-space
        // barycentric interpolation, `(v1 - v0) grad(b1) + (v2 - v0) grad(b2)`.
        let mut plane = |at: usize, v: [f64; 3]| {
            let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
            f[at] = v[0] as f32;
            f[at + 1] = (e1 * b1[0] + e2 * b2[0]) as f32;
            f[at + 2] = (e1 * b1[1] + e2 * b2[1]) as f32;
        };
        plane(V_Q, q);
        let normal = tri.map(|v| self.world[v as usize]);
        for c in 0..3 {
            plane(
                V_N + 3 * c,
                [0, 1, 2].map(|i| f64::from(normal[i][c]) * q[i]),
            );
        }
        if self.texture.is_some() {
            let uv = tri.map(|v| self.uvs[v as usize]);
            for c in 0..2 {
                plane(V_UV + 3 * c, [0, 1, 2].map(|i| f64::from(uv[i][c]) * q[i]));
            }
        }
        Varyings(f)
    }

    #[inline(always)]
    fn shade_row(&self, row: &ShadeRow<'_, Varyings>, out: &mut [[u8; 4]]) {
        // Texturing is a type, not a branch inside the 8-lane code: a value that crosses a
        // branch is split into scalars by LLVM, and the lanes would be rebuilt one by one.
        let x1 = row.samples() == SampleCount::X1;
        // At 1x, the 16-lane path (where the CPU has it) shades the row in groups of 16 and
        // the 8-lane path the rest.
        match (self.texture, self.filter) {
            (None, _) if x1 => {
                let done = self.row_1x_sixteen::<false>(row, out, None);
                self.row_1x::<V_UNTEXTURED, _>(row, out, done, Untextured);
            }
            (None, _) => self.row_msaa::<V_UNTEXTURED, _>(row, out, Untextured),
            (Some(t), BenchFilter::Trilinear) if x1 => {
                let done = self.row_1x_sixteen::<true>(row, out, Some(t));
                self.row_1x::<V_LEN, _>(row, out, done, Textured(t));
            }
            (Some(t), BenchFilter::Trilinear) => self.row_msaa::<V_LEN, _>(row, out, Textured(t)),
            (Some(t), BenchFilter::Nearest) if x1 => {
                self.row_1x::<V_LEN, _>(row, out, 0, Nearest(t));
            }
            (Some(t), BenchFilter::Nearest) => self.row_msaa::<V_LEN, _>(row, out, Nearest(t)),
        }
    }
}

/// Without x86-64 there is no 16-lane path: every row is shaded on 8 lanes.
#[cfg(not(target_arch = "x86_64"))]
impl Shading<'_> {
    #[inline(always)]
    fn row_1x_sixteen<const TEXTURED: bool>(
        &self,
        _row: &ShadeRow<'_, Varyings>,
        _out: &mut [[u8; 4]],
        _texture: Option<&MipChain8>,
    ) -> usize {
        0
    }
}

/// Coverage, depth and a flat colour: [`FLAT`] where sample 0 is covered. Nothing is kept
/// per triangle.
struct FlatColour;

impl FragmentStage for FlatColour {
    type Triangle = ();
    type Pixel = [u8; 4];

    fn setup_triangle(&self, _id: u32, _setup: &TriangleSetup) {}

    #[inline(always)]
    fn shade_row(&self, row: &ShadeRow<'_, ()>, out: &mut [[u8; 4]]) {
        let flat = u32::from_le_bytes(FLAT);
        for (px, &id) in out.iter_mut().zip(row.sample_ids(0)) {
            let background = u32::from(id == NO_TRIANGLE).wrapping_neg();
            *px = ((BACKGROUND_BITS & background) | (flat & !background)).to_le_bytes();
        }
    }
}

/// Where a fragment's albedo comes from; `F` is how many record fields it gathers.
trait Albedo: Copy {
    /// The albedo of 8 lanes, from their gathered records, their offsets `(dx, dy)` from the
    /// planes' origin and `w` (1 / the plane of 1/w).
    fn albedo<const F: usize>(
        self,
        g: &[[f32; 8]; F],
        dx: &[f32; 8],
        dy: &[f32; 8],
        w: &[f32; 8],
    ) -> Vec3Soa<8>;
}

/// The untextured scene's constant albedo.
#[derive(Clone, Copy)]
struct Untextured;

impl Albedo for Untextured {
    #[inline(always)]
    fn albedo<const F: usize>(
        self,
        _g: &[[f32; 8]; F],
        _dx: &[f32; 8],
        _dy: &[f32; 8],
        _w: &[f32; 8],
    ) -> Vec3Soa<8> {
        Vec3Soa::splat(ALBEDO)
    }
}

/// The perspective-correct (u, v) of 8 lanes, from the planes of u/w and v/w.
#[inline(always)]
fn tex_coords<const F: usize>(
    g: &[[f32; 8]; F],
    dx: &[f32; 8],
    dy: &[f32; 8],
    w: &[f32; 8],
) -> [[f32; 8]; 2] {
    let mut st = [[0.0f32; 8]; 2];
    for (c, st) in st.iter_mut().enumerate() {
        let at = V_UV + 3 * c;
        for k in 0..8 {
            st[k] = (g[at][k] + g[at + 1][k] * dx[k] + g[at + 2][k] * dy[k]) * w[k];
        }
    }
    st
}

/// The checkerboard filtered as euc's harness does it ([`BenchFilter::Nearest`]).
#[derive(Clone, Copy)]
struct Nearest<'a>(&'a MipChain8);

impl Albedo for Nearest<'_> {
    #[inline(always)]
    fn albedo<const F: usize>(
        self,
        g: &[[f32; 8]; F],
        dx: &[f32; 8],
        dy: &[f32; 8],
        w: &[f32; 8],
    ) -> Vec3Soa<8> {
        let [u, v] = tex_coords(g, dx, dy, w);
        let [x, y, z] = self.0.sample_nearest8_rgb(&u, &v);
        Vec3Soa { x, y, z }
    }
}

/// The textured scene's checkerboard, trilinear with lambda from analytic derivatives.
#[derive(Clone, Copy)]
struct Textured<'a>(&'a MipChain8);

impl Albedo for Textured<'_> {
    #[inline(always)]
    fn albedo<const F: usize>(
        self,
        g: &[[f32; 8]; F],
        dx: &[f32; 8],
        dy: &[f32; 8],
        w: &[f32; 8],
    ) -> Vec3Soa<8> {
        // Texture coordinates, their analytic derivatives and the level of detail, on whole
        // lanes. Quotient rule: with u = U / Q for the planes U (of u/w) and Q (of 1/w),
        // du/dx = (dU/dx - u dQ/dx) / Q.
        let tex = self.0;
        let size = [tex.width() as f32, tex.height() as f32];
        let st = tex_coords(g, dx, dy, w);
        let mut lambda = [0.0f32; 8];
        for k in 0..8 {
            let mut len2 = [0.0f32; 2];
            for axis in 0..2 {
                let dq = g[V_Q + 1 + axis][k];
                let d = [0, 1]
                    .map(|c| (g[V_UV + 3 * c + 1 + axis][k] - st[c][k] * dq) * w[k] * size[c]);
                len2[axis] = d[0] * d[0] + d[1] * d[1];
            }
            // The Vulkan scale factor: lambda = log2(max(|d/dx|, |d/dy|)) in texels.
            lambda[k] = 0.5 * log2_lanes(len2[0].max(len2[1]));
        }
        let [x, y, z] = tex.sample_trilinear8_rgb(&st[0], &st[1], &lambda);
        Vec3Soa { x, y, z }
    }
}

impl Shading<'_> {
    /// Interpolate the inputs of 8 fragments at `(x + k + 0.5, y + 0.5)`, lane `k` on triangle
    /// `ids[k]` (all valid): first gather the first `F` fields of their records into lanes (in
    /// `g`, which the row keeps, so that the lanes are not copied on return), then do the
    /// arithmetic on whole lanes, which vectorizes.
    #[inline(always)]
    fn interpolate<const F: usize, A: Albedo>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        ids: &[u32; 8],
        x: usize,
        albedo: A,
        g: &mut [[f32; 8]; F],
    ) -> Lanes8
    where
        Varyings: AsRef<[f32; F]>,
    {
        if ids.iter().all(|&i| i == ids[0]) {
            // Eight pixels of one triangle (common where triangles are large): its record
            // broadcast, without the transposes of a gather. The same values, so the same bits.
            let record: &[f32; F] = row.triangle(ids[0]).as_ref();
            for (lanes, &field) in g.iter_mut().zip(record) {
                *lanes = [field; 8];
            }
        } else {
            gather8_into(ids.map(|i| row.triangle(i).as_ref()), g);
        }
        let g = &*g;
        // The offsets from the planes' origin, and w from the plane of 1/w.
        let y = row.y as f32 + 0.5;
        // (x + k) + 0.5 as (x + 0.5) + k: the same exact value (x < 2^22), and one integer
        // conversion instead of eight. The lane offsets k come from `lane_x`, which the
        // optimizer cannot see through: with the constants in view, LLVM assembles `x + k`
        // lane by lane from scalar adds, inserts and permutes, for what is one vector add
        // (as in the rasterizer's depth sink).
        let x = x as f32 + 0.5;
        let mut xk = [0.0f32; 8];
        for k in 0..8 {
            xk[k] = x + self.lane_x[k];
        }
        let mut dx = [0.0f32; 8];
        let mut dy = [0.0f32; 8];
        let mut w = [0.0f32; 8];
        for k in 0..8 {
            dx[k] = xk[k] - g[V_ORIGIN][k];
            dy[k] = y - g[V_ORIGIN + 1][k];
            w[k] = 1.0 / (g[V_Q][k] + g[V_Q + 1][k] * dx[k] + g[V_Q + 2][k] * dy[k]);
        }
        let lerp = |base: usize, c: usize| -> [f32; 8] {
            let at = base + 3 * c;
            let mut out = [0.0f32; 8];
            for k in 0..8 {
                out[k] = (g[at][k] + g[at + 1][k] * dx[k] + g[at + 2][k] * dy[k]) * w[k];
            }
            out
        };
        // The world position on the pixel's ray at depth w: origin + w (d0 + dy y + dx x).
        let rays = &self.rays;
        let ray = |c: usize| -> [f32; 8] {
            let (o, d, dx_c) = (rays.origin[c], rays.d0[c] + rays.dy[c] * y, rays.dx[c]);
            let mut out = [0.0f32; 8];
            for k in 0..8 {
                out[k] = o + w[k] * (d + dx_c * xk[k]);
            }
            out
        };
        let p = Vec3Soa {
            x: ray(0),
            y: ray(1),
            z: ray(2),
        };
        let n = Vec3Soa {
            x: lerp(V_N, 0),
            y: lerp(V_N, 1),
            z: lerp(V_N, 2),
        };
        let albedo = albedo.albedo(g, &dx, &dy, &w);
        Lanes8 { p, n, albedo }
    }

    /// Shade 8 lanes given their ids ([`NO_TRIANGLE`] lanes get the background) at row `y`,
    /// columns `x .. x + 8`, into `out` (up to 8 pixels).
    #[inline(always)]
    fn shade8<const F: usize, A: Albedo>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        ids: &[u32; 8],
        x: usize,
        out: &mut [[u8; 4]],
        albedo: A,
        lanes: &mut [[f32; 8]; F],
    ) where
        Varyings: AsRef<[f32; F]>,
    {
        // Background lanes borrow a valid lane's triangle, and are overwritten below.
        let any = ids.iter().copied().find(|&i| i != NO_TRIANGLE).unwrap_or(0);
        let safe = ids.map(|i| if i == NO_TRIANGLE { any } else { i });
        let f = self.interpolate::<F, A>(row, &safe, x, albedo, lanes);
        let c = self.kernel.shade(&f.p, &f.n, &f.albedo);
        // One channel per loop, so that each is a plain 8-lane vector loop.
        let mut packed = [0xff00_0000u32; 8];
        for (shift, channel) in [(0, &c.x), (8, &c.y), (16, &c.z)] {
            for k in 0..8 {
                packed[k] |= unorm8_bits(channel[k]) << shift;
            }
        }
        for k in 0..8 {
            // A bit-mask select: all ones on background lanes.
            let background = u32::from(ids[k] == NO_TRIANGLE).wrapping_neg();
            packed[k] = (BACKGROUND_BITS & background) | (packed[k] & !background);
        }
        for (px, p) in out.iter_mut().zip(packed) {
            *px = p.to_le_bytes();
        }
    }

    /// A 1x row from column `start` (a multiple of 8) on.
    #[inline(always)]
    fn row_1x<const F: usize, A: Albedo>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        out: &mut [[u8; 4]],
        start: usize,
        albedo: A,
    ) where
        Varyings: AsRef<[f32; F]>,
    {
        let ids = row.sample_ids(0);
        let mut lanes = [[0.0f32; 8]; F];
        let width = out.len();
        let rest = out.get_mut(start..).unwrap_or_default();
        for (x, px) in (start..width).step_by(8).zip(rest.chunks_mut(8)) {
            let lane: &[u32; 8] = ids[x..x + 8].try_into().expect("rows are padded");
            if lane.iter().all(|&i| i == NO_TRIANGLE) {
                px.fill(BACKGROUND);
            } else {
                self.shade8::<F, A>(row, lane, x, px, albedo, &mut lanes);
            }
        }
    }

    /// 4x MSAA: shade once per pixel per triangle at the pixel centre, store the 8-bit colour
    /// to every covered sample, and resolve as llvmpipe's blit does (SCENES.md section 6).
    #[inline(always)]
    fn row_msaa<const F: usize, A: Albedo>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        out: &mut [[u8; 4]],
        albedo: A,
    ) where
        Varyings: AsRef<[f32; F]>,
    {
        let n = row.samples().get();
        let s0 = row.sample_ids(0);
        let mut lanes = [[0.0f32; 8]; F];
        for (x, px) in (0..out.len()).step_by(8).zip(out.chunks_mut(8)) {
            let lane: &[u32; 8] = s0[x..x + 8].try_into().expect("rows are padded");
            // Lane k is `same[k]` when all its samples belong to sample 0's triangle.
            let mut same = [true; 8];
            for s in 1..n {
                let ids: &[u32; 8] = row.sample_ids(s)[x..x + 8]
                    .try_into()
                    .expect("rows are padded");
                for k in 0..8 {
                    same[k] &= ids[k] == lane[k];
                }
            }
            let uniform = same.iter().all(|&u| u);
            if uniform && lane.iter().all(|&i| i == NO_TRIANGLE) {
                px.fill(BACKGROUND);
                continue;
            }
            let mut first = [BACKGROUND; 8];
            self.shade8::<F, A>(row, lane, x, &mut first, albedo, &mut lanes);
            for (k, p) in px.iter_mut().enumerate() {
                // A pixel whose samples all belong to one triangle (the common case) resolves
                // through the table of n equal samples.
                if same[k] {
                    let c = first[k];
                    let lut = &self.uniform_resolve;
                    *p = [
                        lut[c[0] as usize],
                        lut[c[1] as usize],
                        lut[c[2] as usize],
                        255,
                    ];
                    continue;
                }
                let mut colors = [first[k]; 16];
                for s in 1..n {
                    let id = row.id(x + k, s);
                    colors[s] = if id == lane[k] {
                        first[k]
                    } else if let Some(j) = (1..s).find(|&j| row.id(x + k, j) == id) {
                        colors[j]
                    } else {
                        self.shade_pixel::<F, A>(row, id, x + k, albedo, &mut lanes)
                    };
                }
                *p = resolve_box(&colors[..n]);
            }
        }
    }

    /// One pixel of triangle `id` (or the background), through the same 8-lane code.
    fn shade_pixel<const F: usize, A: Albedo>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        id: u32,
        x: usize,
        albedo: A,
        lanes: &mut [[f32; 8]; F],
    ) -> [u8; 4]
    where
        Varyings: AsRef<[f32; F]>,
    {
        let mut px = [BACKGROUND; 1];
        let mut ids = [NO_TRIANGLE; 8];
        ids[0] = id;
        self.shade8::<F, A>(row, &ids, x, &mut px, albedo, lanes);
        px[0]
    }
}

/// The box resolve of llvmpipe's `glBlitFramebuffer` (SCENES.md section 6): per channel,
/// `round_half_even(255 * (1/n) * sum_s f32(b_s) * f32(1/255))`, summed in sample order in f32.
///
/// ```
/// use nyquist_render::benchmark::resolve_box;
/// assert_eq!(resolve_box(&[[255, 0, 1, 255]; 4]), [255, 0, 1, 255]);
/// assert_eq!(resolve_box(&[[1, 0, 0, 255], [0, 0, 0, 255], [1, 0, 0, 255], [0, 0, 0, 255]])[0], 0);
/// ```
pub fn resolve_box(samples: &[[u8; 4]]) -> [u8; 4] {
    let scale = 1.0 / samples.len() as f32;
    let mut out = [255u8; 4];
    for (c, o) in out.iter_mut().enumerate().take(3) {
        let mut sum = 0.0f32;
        for s in samples {
            sum += f32::from(s[c]) * (1.0f32 / 255.0);
        }
        *o = round_half_even(sum * scale * 255.0) as u8;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_math::DepthConvention;

    #[test]
    fn flat_colour_is_the_albedo_in_8_bits() {
        let [r, g, b] = ALBEDO.to_array().map(|c| unorm8_bits(c) as u8);
        assert_eq!(FLAT, [r, g, b, 255]);
    }

    /// A world point projected to its window position and clip w comes back from the rays,
    /// at every variant's size, over the whole sphere (front and back) and points near the
    /// near plane; an orthographic camera has no rays.
    #[test]
    fn pixel_rays_invert_the_projection() {
        use nyquist_math::glam::DVec3;
        for scene in [BenchScene::S1, BenchScene::S2] {
            let (w, h) = scene.size();
            let (proj_view, _) = scene_matrices_f64(w, h);
            let rays = PixelRays::new(proj_view, w, h).unwrap();
            let eye = DVec3::new(0.0, 0.0, rays.origin.z.into());
            for i in 0..2000 {
                let (a, b) = (f64::from(i) * 0.618_034, f64::from(i) * 0.137_5);
                let on_sphere = DVec3::new(a.sin() * b.cos(), a.cos(), a.sin() * b.sin());
                // Every fourth point sits just past the near plane, on the way to the sphere.
                let p = if i % 4 == 0 {
                    eye + (on_sphere - eye).normalize() * 0.1001
                } else {
                    on_sphere
                };
                let clip = proj_view * p.extend(1.0);
                let x = (clip.x / clip.w + 1.0) * f64::from(w) * 0.5;
                let y = (1.0 - clip.y / clip.w) * f64::from(h) * 0.5;
                let (x, y, cw) = (x as f32, y as f32, clip.w as f32);
                let back = rays.origin + cw * (rays.d0 + rays.dx * x + rays.dy * y);
                let err = (back.as_dvec3() - p).length();
                assert!(
                    err < 2e-6,
                    "{scene:?} point {p} came back as {back}: {err:e}"
                );
            }
        }
        let ortho = nyquist_math::orthographic_f64(
            -1.0,
            1.0,
            -1.0,
            1.0,
            0.1,
            10.0,
            DepthConvention::OPENGL,
        );
        assert_eq!(PixelRays::new(ortho, 64, 64), None);
        // Units do not matter: the S2 camera scaled by 1e-9 still has rays.
        let (proj_view, _) = scene_matrices_f64(640, 480);
        assert!(PixelRays::new(proj_view * 1e-9, 640, 480).is_some());
    }

    /// The nearest filter covers the same pixels as trilinear and, inside the checker's
    /// squares (uniform at every level either reads), gives the same colours: a wrong texel
    /// address (a flipped or scaled axis) would mismatch about half of them.
    #[test]
    fn nearest_filter_agrees_with_trilinear_inside_the_squares() {
        let mut b = Benchmark::new(BenchScene::S2, true, 1).unwrap();
        b.frame().unwrap();
        let trilinear = b.pixels().to_vec();
        b.set_filter(BenchFilter::Nearest);
        b.frame().unwrap();
        let nearest = b.pixels();
        let covered = |p: &[u8; 4]| *p != BACKGROUND;
        let n_covered = trilinear.iter().filter(|p| covered(p)).count();
        assert_eq!(n_covered, nearest.iter().filter(|p| covered(p)).count());
        let same = trilinear
            .iter()
            .zip(nearest)
            .filter(|(t, n)| covered(t) && t == n)
            .count();
        let fraction = same as f64 / n_covered as f64;
        assert!(fraction > 0.9, "only {fraction:.3} of covered pixels agree");
        assert!(
            fraction < 1.0,
            "the filters never differ: is the filter applied?"
        );
    }

    /// The staged frame's raster-only step writes the flat colour exactly where the shaded
    /// frame covers the sphere, and the shaded step then overwrites it.
    #[test]
    fn raster_only_frame_is_flat_where_the_shaded_frame_is_covered() {
        let mut b = Benchmark::new(BenchScene::S2, false, 2).unwrap();
        b.vertex_stage().unwrap();
        b.draw(false).unwrap();
        let flat = b.pixels().to_vec();
        assert!(flat.iter().all(|&p| p == FLAT || p == BACKGROUND));
        b.draw(true).unwrap();
        let shaded = b.pixels();
        let covered = |p: &[[u8; 4]]| p.iter().filter(|&&p| p != BACKGROUND).count();
        assert_eq!(covered(&flat), covered(shaded));
        // SCENES.md section 7: both engines cover 163,027 pixels of S2.
        assert_eq!(covered(shaded), 163_027);
        assert!(shaded.iter().any(|&p| p != FLAT && p != BACKGROUND));
    }
}
