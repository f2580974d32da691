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
//! - **Vertex stage:** `clip = MVP p`, world position `M p` and normal `M n` per vertex, in f32,
//!   on the rasterizer's threads. The whole sphere lies inside the frustum (SCENES.md section 2),
//!   which the vertex stage checks each frame: a vertex outside the guard band or behind the near
//!   plane makes [`Benchmark::frame`] fail rather than draw wrong pixels.
//! - **Coverage and depth:** nyquist-raster's visibility buffer, cleared band by band.
//! - **Shading:** once per visible pixel (1x) or once per pixel per triangle at the pixel centre
//!   (4x), eight pixels at a time through nyquist-shade's [`PointBlinnPhong`] kernel.
//! - **Texture (textured variants):** nyquist-texture's [`MipChain8`], the llvmpipe-compatible
//!   `(a+b+c+d+2) >> 2` chain with trilinear filtering. The level of detail comes from
//!   derivatives of (u, v) computed **analytically** from the perspective-correct interpolation
//!   at each pixel, where llvmpipe takes finite differences over 2x2 quads.

use nyquist_geometry::primitives::benchmark_sphere;
use nyquist_math::glam::{DMat4, DVec4, Mat3, Mat4, Vec2, Vec3};
use nyquist_raster::{
    CullMode, DepthFunc, FrontFace, GUARD_BAND_PX, NO_TRIANGLE, RasterState, Rasterizer,
    SampleCount, ShadeRow, TriangleSetup, VisibilityBuffer, WindowVertex,
};
use nyquist_shade::{PointBlinnPhong, Vec3Soa};
use nyquist_texture::fast::{MipChain8, benchmark_checker};
use std::fmt;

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
    ((proj * view * model).as_mat4(), model.as_mat4())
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
    texture: Option<MipChain8>,
    kernel: PointBlinnPhong,
    raster: Rasterizer,
    vis: VisibilityBuffer,
    // Rewritten every frame.
    window: Vec<WindowVertex>,
    world: Vec<[Vec3; 2]>,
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
        let texture = if textured {
            Some(
                MipChain8::new(&benchmark_checker())
                    .map_err(|e| BenchError::Setup(e.to_string()))?,
            )
        } else {
            None
        };
        let raster = Rasterizer::new(threads).map_err(BenchError::Threads)?;
        let vis = VisibilityBuffer::new(width, height, scene.samples())
            .map_err(|e| BenchError::Setup(e.to_string()))?;
        let n = mesh.vertex_count();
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
            texture,
            kernel: PointBlinnPhong::benchmark_scene(),
            raster,
            vis,
            window: vec![WindowVertex::default(); n],
            world: vec![[Vec3::ZERO; 2]; n],
            pixels: vec![BACKGROUND; (width * height) as usize],
        })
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
    /// resolve for S1-4x).
    pub fn frame(&mut self) -> Result<(), BenchError> {
        self.vertex_stage()?;
        let state = RasterState {
            cull: CullMode::Back,
            front_face: FrontFace::CounterClockwise,
            depth_func: DepthFunc::Less,
            ..RasterState::default()
        };
        let shading = Shading {
            triangles: &self.triangles,
            world: &self.world,
            uvs: &self.uvs,
            texture: self.texture.as_ref(),
            kernel: &self.kernel,
        };
        let samples = self.scene.samples();
        self.raster.render(
            &mut self.vis,
            &self.window,
            &self.triangles,
            &state,
            1.0,
            &mut self.pixels,
            |row, out| {
                if samples == SampleCount::X1 {
                    shading.row_1x(row, out);
                } else {
                    shading.row_msaa(row, out);
                }
            },
        );
        Ok(())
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
                        *wo = [model * p, model * normals[i]];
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

/// Everything the fragment stage reads.
struct Shading<'a> {
    triangles: &'a [[u32; 3]],
    world: &'a [[Vec3; 2]],
    uvs: &'a [Vec2],
    texture: Option<&'a MipChain8>,
    kernel: &'a PointBlinnPhong,
}

/// Round half to even for `0 <= x < 2^22`, without a libm call: adding 2^23 leaves no
/// fraction bits, and the FPU's default rounding is to nearest even.
#[inline(always)]
fn round_half_even(x: f32) -> f32 {
    (x + 8_388_608.0) - 8_388_608.0
}

/// SCENES.md section 4: `round(clamp(c, 0, 1) * 255)`, half to even as llvmpipe does.
#[inline(always)]
fn to_unorm8(c: f32) -> u8 {
    round_half_even(c.clamp(0.0, 1.0) * 255.0) as u8
}

impl Shading<'_> {
    /// Position, normal and albedo of triangle `t` at window point `(x, y)`.
    #[inline(always)]
    fn fragment(&self, t: &TriangleSetup, id: u32, x: f32, y: f32) -> [Vec3; 3] {
        let tri = self.triangles[id as usize];
        let [a, b, c] = tri.map(|v| self.world[v as usize]);
        let albedo = match self.texture {
            None => ALBEDO,
            Some(tex) => {
                let (origin, db1, db2, inv_w) = t.interp.planes();
                let (dx, dy) = (x - origin[0], y - origin[1]);
                let b1 = db1[0] * dx + db1[1] * dy;
                let b2 = db2[0] * dx + db2[1] * dy;
                let q = [(1.0 - b1 - b2) * inv_w[0], b1 * inv_w[1], b2 * inv_w[2]];
                let sum = q[0] + q[1] + q[2];
                let inv = 1.0 / sum;
                let uv = tri.map(|v| self.uvs[v as usize]);
                let num = uv[0] * q[0] + uv[1] * q[1] + uv[2] * q[2];
                let st = num * inv;
                // Quotient rule: d(N/Q) = (dN - st dQ) / Q, with d(b0) = -(d(b1) + d(b2)).
                let dq = |k: usize| {
                    let d0 = -(db1[k] + db2[k]);
                    (
                        uv[0] * (d0 * inv_w[0])
                            + uv[1] * (db1[k] * inv_w[1])
                            + uv[2] * (db2[k] * inv_w[2]),
                        d0 * inv_w[0] + db1[k] * inv_w[1] + db2[k] * inv_w[2],
                    )
                };
                let (dnx, dqx) = dq(0);
                let (dny, dqy) = dq(1);
                let dx_uv = (dnx - st * dqx) * inv;
                let dy_uv = (dny - st * dqy) * inv;
                let lambda = tex.lambda(dx_uv.x, dx_uv.y, dy_uv.x, dy_uv.y);
                let c = tex.sample_trilinear(st.x, st.y, lambda);
                Vec3::new(c[0], c[1], c[2])
            }
        };
        let p = t.interp.perspective_barycentrics(x, y);
        let pos = a[0] * p[0] + b[0] * p[1] + c[0] * p[2];
        let nrm = a[1] * p[0] + b[1] * p[1] + c[1] * p[2];
        [pos, nrm, albedo]
    }

    /// Shade 8 lanes given their ids ([`NO_TRIANGLE`] lanes get the background) at row `y`,
    /// columns `x .. x + 8`.
    #[inline(always)]
    fn shade8(&self, row: &ShadeRow<'_>, ids: &[u32; 8], x: usize) -> [[u8; 4]; 8] {
        let y = row.y as f32 + 0.5;
        let mut p = Vec3Soa::<8>::splat(Vec3::Z);
        let mut n = Vec3Soa::<8>::splat(Vec3::Z);
        let mut al = Vec3Soa::<8>::splat(Vec3::ZERO);
        for k in 0..8 {
            if ids[k] != NO_TRIANGLE {
                let t = row.setup(ids[k]);
                let [pos, nrm, albedo] = self.fragment(t, ids[k], (x + k) as f32 + 0.5, y);
                p.set(k, pos);
                n.set(k, nrm);
                al.set(k, albedo);
            }
        }
        let c = self.kernel.shade(&p, &n, &al);
        std::array::from_fn(|k| {
            if ids[k] == NO_TRIANGLE {
                BACKGROUND
            } else {
                [to_unorm8(c.x[k]), to_unorm8(c.y[k]), to_unorm8(c.z[k]), 255]
            }
        })
    }

    #[inline(always)]
    fn row_1x(&self, row: &ShadeRow<'_>, out: &mut [[u8; 4]]) {
        let ids = row.sample_ids(0);
        for (x, px) in (0..out.len()).step_by(8).zip(out.chunks_mut(8)) {
            let lane: &[u32; 8] = ids[x..x + 8].try_into().expect("rows are padded");
            if lane.iter().all(|&i| i == NO_TRIANGLE) {
                px.fill(BACKGROUND);
                continue;
            }
            let c = self.shade8(row, lane, x);
            px.copy_from_slice(&c[..px.len()]);
        }
    }

    /// 4x MSAA: shade once per pixel per triangle at the pixel centre, store the 8-bit colour
    /// to every covered sample, and resolve as llvmpipe's blit does (SCENES.md section 6).
    #[inline(always)]
    fn row_msaa(&self, row: &ShadeRow<'_>, out: &mut [[u8; 4]]) {
        let n = row.samples().get();
        let s0 = row.sample_ids(0);
        for (x, px) in (0..out.len()).step_by(8).zip(out.chunks_mut(8)) {
            let lane: &[u32; 8] = s0[x..x + 8].try_into().expect("rows are padded");
            let uniform = (1..n).all(|s| &row.sample_ids(s)[x..x + 8] == lane);
            if uniform && lane.iter().all(|&i| i == NO_TRIANGLE) {
                px.fill(BACKGROUND);
                continue;
            }
            let first = self.shade8(row, lane, x);
            for (k, p) in px.iter_mut().enumerate() {
                let mut colors = [first[k]; 16];
                if !uniform {
                    for s in 1..n {
                        let id = row.id(x + k, s);
                        colors[s] = if id == lane[k] {
                            first[k]
                        } else if let Some(j) = (1..s).find(|&j| row.id(x + k, j) == id) {
                            colors[j]
                        } else {
                            self.shade_pixel(row, id, x + k)
                        };
                    }
                }
                *p = resolve_box(&colors[..n]);
            }
        }
    }

    fn shade_pixel(&self, row: &ShadeRow<'_>, id: u32, x: usize) -> [u8; 4] {
        if id == NO_TRIANGLE {
            return BACKGROUND;
        }
        let t = row.setup(id);
        let [p, n, albedo] = self.fragment(t, id, x as f32 + 0.5, row.y as f32 + 0.5);
        let c = self.kernel.shade_one(p, n, albedo);
        [to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z), 255]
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
