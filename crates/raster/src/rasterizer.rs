//! The parallel rasterizer: setup, binning into bands of rows, coverage and depth per band.
//!
//! In: window-space vertices, index triples and a [`RasterState`]. Out: a filled
//! [`VisibilityBuffer`] and [`DrawStats`].
//!
//! 1. **Setup** runs on chunks of triangles in parallel. Each chunk writes its triangles'
//!    [`TriangleSetup`]s into their own slots and appends their ids to its own per-band bins.
//! 2. **Rasterization** runs on bands of [`band_rows`] rows in parallel. Each band owns a disjoint
//!    `&mut` slice of the depth and id planes and walks the bins chunk by chunk, so triangles
//!    reach every sample in submission order whatever the thread count: the output is the same
//!    bits with 1 thread or N.
//!
//! Bins and setups are kept between draws and only grow: no per-triangle heap allocation.

use crate::coverage::{ChunkSink, LANES};
use crate::cull::cull8;
use crate::depth::{
    CmpAlways, CmpEqual, CmpGreater, CmpGreaterEqual, CmpLess, CmpLessEqual, CmpNever, CmpNotEqual,
    Compare, DepthFormat, DepthFunc,
};
use crate::sample::{SUBPIXEL_ONE, SampleCount};
use crate::setup::{
    CullMode, FrontFace, PixelRect, Rejection, SnappedVertex, TriangleSetup, WindowVertex,
    snap_vertex,
};
use crate::setup_fast::{SetupParams, fetch, setup_fast};
use crate::target::{NO_TRIANGLE, TargetError, VisibilityBuffer, layout};
#[cfg(target_arch = "x86_64")]
use nyquist_simd::{Isa, Level, Task};
use rayon::prelude::*;
use std::fmt;
use std::sync::{Arc, Mutex, PoisonError};

/// Rows per band at one sample per pixel: the unit of parallel work and of binning.
pub const BAND_ROWS: usize = 32;

/// Rows per band at `samples` per pixel: fewer with more samples, so that a band's depth and
/// ids (1 MB at 1920 pixels and 4 samples) stay within a core's L2 cache with room to spare.
///
/// ```
/// use nyquist_raster::{band_rows, SampleCount, BAND_ROWS};
/// assert_eq!(band_rows(SampleCount::X1), BAND_ROWS);
/// assert_eq!(band_rows(SampleCount::X4), 16);
/// assert_eq!(band_rows(SampleCount::X16), 8);
/// ```
pub const fn band_rows(samples: SampleCount) -> usize {
    match samples.get() {
        1 | 2 => BAND_ROWS,
        4 => BAND_ROWS / 2,
        _ => BAND_ROWS / 4,
    }
}
// Setup bins by shifting, so every band height must be a power of two.
const _: () = assert!(BAND_ROWS.is_power_of_two() && BAND_ROWS >= 4);

/// Triangles per setup chunk.
const CHUNK: usize = 2048;

/// The fixed-function state of a draw.
///
/// ```
/// use nyquist_raster::{CullMode, DepthFunc, RasterState};
/// let s = RasterState { cull: CullMode::Back, ..RasterState::default() };
/// assert_eq!(s.depth_func, DepthFunc::Less);
/// assert!(s.depth_write);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterState {
    /// Faces to discard.
    pub cull: CullMode,
    /// Which winding is front-facing.
    pub front_face: FrontFace,
    /// The depth comparison.
    pub depth_func: DepthFunc,
    /// Whether passing samples write their depth.
    pub depth_write: bool,
    /// How depth is stored.
    pub depth_format: DepthFormat,
    /// Only pixels inside this rectangle are written (clipped to the target).
    pub scissor: Option<PixelRect>,
}

impl Default for RasterState {
    fn default() -> Self {
        Self {
            cull: CullMode::None,
            front_face: FrontFace::CounterClockwise,
            depth_func: DepthFunc::Less,
            depth_write: true,
            depth_format: DepthFormat::Float32,
            scissor: None,
        }
    }
}

/// What happened to the triangles of a draw.
///
/// ```
/// use nyquist_raster::DrawStats;
/// let s = DrawStats::default();
/// assert_eq!(s.submitted, 0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Triangles submitted.
    pub submitted: usize,
    /// Triangles that reached coverage.
    pub rasterized: usize,
    /// Removed by the cull mode.
    pub culled: usize,
    /// Zero area after snapping.
    pub degenerate: usize,
    /// No sample inside the target or scissor.
    pub outside: usize,
    /// An index out of range, a non-finite coordinate, or a position beyond the guard band.
    pub invalid: usize,
    /// Triangle-band pairs binned (a triangle spanning k bands counts k times).
    pub binned: usize,
}

impl DrawStats {
    /// Adds `o`'s counts to these (two draws of one frame).
    pub fn add(&mut self, o: &Self) {
        self.submitted += o.submitted;
        self.rasterized += o.rasterized;
        self.culled += o.culled;
        self.degenerate += o.degenerate;
        self.outside += o.outside;
        self.invalid += o.invalid;
        self.binned += o.binned;
    }
}

/// Why a [`Rasterizer`] could not be made.
#[derive(Debug)]
pub struct ThreadPoolError(rayon::ThreadPoolBuildError);

impl fmt::Display for ThreadPoolError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "could not start the rasterizer's threads: {}", self.0)
    }
}

impl std::error::Error for ThreadPoolError {}

/// Where a [`Rasterizer`]'s threads come from.
enum Pool {
    /// A pool of its own ([`Rasterizer::new`]).
    Own(rayon::ThreadPool),
    /// A pool the caller owns and may share ([`Rasterizer::with_pool`]).
    Shared(Arc<rayon::ThreadPool>),
    /// Whatever pool the calling thread is in, rayon's global one outside any
    /// ([`Rasterizer::global`]).
    Current,
}

impl Pool {
    fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match self {
            Self::Own(pool) => pool.install(f),
            Self::Shared(pool) => pool.install(f),
            Self::Current => f(),
        }
    }
}

/// The rasterizer: its threads and the setup and bin storage it reuses between draws.
pub struct Rasterizer {
    pool: Pool,
    threads: usize,
    setups: Vec<TriangleSetup>,
    /// The draw's vertices, snapped once each before triangle setup.
    snapped: Vec<SnappedVertex>,
    bins: Vec<Vec<Vec<u32>>>,
    /// One band's depth and ids per worker thread, for [`Rasterizer::render_transient`].
    scratch: Vec<Mutex<BandStore>>,
    simd: SimdLevel,
}

/// A band's samples: depth and triangle ids.
#[derive(Default)]
struct BandStore {
    depth: Vec<f32>,
    ids: Vec<u32>,
    /// The row stride of the last band drawn here, and the columns `dirty.0..dirty.1` of its
    /// rows outside which every id is [`NO_TRIANGLE`] (in every row of `ids`).
    stride: usize,
    dirty: (usize, usize),
}

impl BandStore {
    /// At least `len` samples (new ones hold no triangle).
    fn fit(&mut self, len: usize) {
        if self.depth.len() < len {
            self.depth.resize(len, 0.0);
            self.ids.resize(len, NO_TRIANGLE);
        }
    }

    /// Make the first `len` samples a cleared band of rows `stride` long whose triangles reach
    /// only columns `columns.0..columns.1`: every id [`NO_TRIANGLE`] (only the columns the
    /// last band here wrote need it), and depth `z` in those columns alone (a scratch band's
    /// depth is read only by its own depth tests, and a covered sample lies inside its
    /// triangle's box, so a test outside them is masked off by coverage whatever it reads).
    fn clear(&mut self, len: usize, stride: usize, columns: (usize, usize), z: f32) {
        self.fit(len);
        if self.stride != stride {
            self.ids.fill(NO_TRIANGLE);
            (self.stride, self.dirty) = (stride, (0, 0));
        }
        // Every row of the store, not only the first `len`: the rows past them stay clean for
        // a taller band.
        let (d0, d1) = self.dirty;
        if d0 < d1 {
            for row in self.ids.chunks_mut(stride) {
                let n = row.len();
                row[d0.min(n)..d1.min(n)].fill(NO_TRIANGLE);
            }
        }
        self.dirty = columns;
        let (x0, x1) = columns;
        if x0 < x1 {
            for row in self.depth[..len].chunks_mut(stride) {
                row[x0..x1].fill(z);
            }
        }
    }
}

/// The columns `x0..x1` that band `band`'s triangles' boxes reach, clamped to `0..stride`
/// (`x0 >= x1` for a band without triangles).
fn band_columns(
    bins: &[Vec<Vec<u32>>],
    setups: &[TriangleSetup],
    band: usize,
    stride: usize,
) -> (usize, usize) {
    let (mut x0, mut x1) = (usize::MAX, 0);
    for bin in bins.iter().map(|b| b[band].as_slice()) {
        for &id in bin {
            let b = &setups[id as usize].bbox;
            x0 = x0.min(b.x0.max(0) as usize);
            x1 = x1.max(b.x1.max(0) as usize);
        }
    }
    (x0, x1.min(stride))
}

/// Where a frame's samples live.
enum Samples<'a> {
    /// In a visibility buffer that outlives the frame.
    Retained(&'a mut VisibilityBuffer),
    /// Only a band at a time, in each worker's scratch band.
    Transient {
        width: u32,
        height: u32,
        samples: SampleCount,
        stride: usize,
    },
}

impl Samples<'_> {
    fn size(&self) -> (u32, u32, SampleCount, usize) {
        match self {
            Self::Retained(t) => (t.width(), t.height(), t.samples(), t.stride()),
            Self::Transient {
                width,
                height,
                samples,
                stride,
            } => (*width, *height, *samples, *stride),
        }
    }
}

/// Which instruction set the rasterizer's loops (and the fragment stage it calls) use.
///
/// Every level gives the same bits; tests check it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SimdLevel {
    /// The best this CPU supports: AVX2 with FMA where present, and on CPUs with AVX-512F
    /// the 16-lane coverage of small triangles at one sample per pixel; unless the
    /// environment variable `NYQUIST_SIMD` asks for `portable` loops or at most `avx2`.
    #[default]
    Auto,
    /// At most AVX2 (8 lanes), even where the CPU has AVX-512F.
    Avx2,
    /// Only what the compile target guarantees (SSE2 on x86-64).
    Portable,
}

impl SimdLevel {
    fn resolve(self) -> Level {
        match self {
            Self::Auto => Level::detect(),
            Self::Avx2 => Level::detect().at_most_avx2(),
            Self::Portable => Level::PORTABLE,
        }
    }

    /// The 16-lane coverage, at [`SimdLevel::Auto`] on a CPU with AVX-512F.
    fn wide(self, level: Level) -> Option<Wide> {
        (self == Self::Auto && level.has_avx512()).then_some(Wide { level })
    }
}

impl fmt::Debug for Rasterizer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Rasterizer")
            .field("threads", &self.threads)
            .finish_non_exhaustive()
    }
}

impl Rasterizer {
    /// A rasterizer that uses at most `threads` threads (0 means one per core). The calling
    /// thread waits while they work, so at most `threads` are busy at any moment.
    ///
    /// ```
    /// use nyquist_raster::Rasterizer;
    /// assert_eq!(Rasterizer::new(2).unwrap().threads(), 2);
    /// ```
    pub fn new(threads: usize) -> Result<Self, ThreadPoolError> {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, usize::from)
        } else {
            threads
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("nyquist-raster-{i}"))
            .build()
            .map_err(ThreadPoolError)?;
        Ok(Self::on(Pool::Own(pool), threads))
    }

    /// A rasterizer on a thread pool the caller owns (and may share with other rasterizers or
    /// its own work); [`Rasterizer::threads`] is the pool's size.
    ///
    /// ```
    /// use nyquist_raster::{Rasterizer, rayon};
    /// use std::sync::Arc;
    /// let pool = Arc::new(rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap());
    /// let r = Rasterizer::with_pool(Arc::clone(&pool));
    /// assert_eq!(r.threads(), 3);
    /// ```
    pub fn with_pool(pool: Arc<rayon::ThreadPool>) -> Self {
        let threads = pool.current_num_threads();
        Self::on(Pool::Shared(pool), threads)
    }

    /// A rasterizer on rayon's global pool, or, when called from inside another rayon pool,
    /// on that one (as rayon's own parallel iterators are). [`Rasterizer::threads`] is the
    /// size of the pool it was made in.
    ///
    /// ```
    /// use nyquist_raster::{Rasterizer, rayon};
    /// assert_eq!(Rasterizer::global().threads(), rayon::current_num_threads());
    /// ```
    pub fn global() -> Self {
        Self::on(Pool::Current, rayon::current_num_threads())
    }

    fn on(pool: Pool, threads: usize) -> Self {
        Self {
            pool,
            threads,
            setups: Vec::new(),
            snapped: Vec::new(),
            bins: Vec::new(),
            scratch: (0..threads).map(|_| Mutex::default()).collect(),
            simd: SimdLevel::Auto,
        }
    }

    /// Bytes of the storage the rasterizer keeps between draws: triangle setups, snapped
    /// vertices, bins and the per-thread scratch bands of [`Rasterizer::render_transient`].
    ///
    /// ```
    /// use nyquist_raster::Rasterizer;
    /// assert_eq!(Rasterizer::new(1).unwrap().memory_bytes(), 0);
    /// ```
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        let bins: usize = self
            .bins
            .iter()
            .map(|chunk| {
                chunk.capacity() * size_of::<Vec<u32>>()
                    + chunk.iter().map(|b| b.capacity() * 4).sum::<usize>()
            })
            .sum();
        let scratch: usize = self
            .scratch
            .iter()
            .map(|s| {
                let s = s.lock().unwrap_or_else(PoisonError::into_inner);
                s.depth.capacity() * 4 + s.ids.capacity() * 4
            })
            .sum();
        self.setups.capacity() * size_of::<TriangleSetup>()
            + self.snapped.capacity() * size_of::<SnappedVertex>()
            + self.bins.capacity() * size_of::<Vec<Vec<u32>>>()
            + bins
            + scratch
    }

    /// Choose the instruction set (see [`SimdLevel`]).
    ///
    /// ```
    /// use nyquist_raster::{Rasterizer, SimdLevel};
    /// let r = Rasterizer::new(1).unwrap().with_simd(SimdLevel::Portable);
    /// assert_eq!(r.simd(), SimdLevel::Portable);
    /// ```
    #[must_use]
    pub fn with_simd(mut self, level: SimdLevel) -> Self {
        self.simd = level;
        self
    }

    /// The instruction-set choice.
    ///
    /// ```
    /// # use nyquist_raster::{Rasterizer, SimdLevel};
    /// assert_eq!(Rasterizer::new(1).unwrap().simd(), SimdLevel::Auto);
    /// ```
    pub fn simd(&self) -> SimdLevel {
        self.simd
    }

    /// Number of worker threads (for [`Rasterizer::global`], the pool's size when it was made).
    ///
    /// ```
    /// # use nyquist_raster::Rasterizer;
    /// assert_eq!(Rasterizer::new(1).unwrap().threads(), 1);
    /// ```
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Run `f` on the rasterizer's threads (for a caller's own parallel stages, such as the
    /// vertex stage, so they obey the same thread limit).
    ///
    /// ```
    /// # use nyquist_raster::Rasterizer;
    /// let r = Rasterizer::new(1).unwrap();
    /// assert_eq!(r.install(|| 6 * 7), 42);
    /// ```
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.install(f)
    }

    /// The setup of triangle `id` of the last draw (for the fragment stage: its barycentric
    /// planes). Only meaningful for ids found in the visibility buffer.
    ///
    /// # Panics
    /// If `id` is not a triangle index of the last draw.
    ///
    /// ```
    /// use nyquist_raster::*;
    /// let mut r = Rasterizer::new(1).unwrap();
    /// let mut vis = VisibilityBuffer::new(4, 4, SampleCount::X1).unwrap();
    /// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(4.0, 0.0, 0.5, 1.0),
    ///          WindowVertex::new(0.0, 4.0, 0.5, 1.0)];
    /// r.draw(&mut vis, &v, &[[0, 1, 2]], &RasterState::default());
    /// assert_eq!(vis.id(0, 0, 0), 0);
    /// assert_eq!(r.setup(0).bbox, PixelRect::new(0, 0, 4, 4));
    /// ```
    pub fn setup(&self, id: u32) -> &TriangleSetup {
        &self.setups[id as usize]
    }

    /// Rasterize `triangles` (indices into `vertices`) into `target`, testing and writing depth
    /// and storing the index of the winning triangle in every sample it owns.
    ///
    /// Invalid triangles (an index out of range, non-finite coordinates, positions beyond the
    /// guard band) are skipped and counted, never a panic.
    ///
    /// ```
    /// use nyquist_raster::*;
    /// let mut r = Rasterizer::new(2).unwrap();
    /// let mut vis = VisibilityBuffer::new(8, 8, SampleCount::X4).unwrap();
    /// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(8.0, 0.0, 0.5, 1.0),
    ///          WindowVertex::new(8.0, 8.0, 0.5, 1.0), WindowVertex::new(0.0, 8.0, 0.5, 1.0)];
    /// let stats = r.draw(&mut vis, &v, &[[0, 1, 2], [0, 2, 3], [0, 1, 9]], &RasterState::default());
    /// assert_eq!((stats.rasterized, stats.invalid), (2, 1));
    /// // The two halves of the square cover every sample exactly once.
    /// for y in 0..8 { for x in 0..8 { for s in 0..4 { assert_ne!(vis.id(x, y, s), NO_TRIANGLE); } } }
    /// ```
    pub fn draw(
        &mut self,
        target: &mut VisibilityBuffer,
        vertices: &[WindowVertex],
        triangles: &[[u32; 3]],
        state: &RasterState,
    ) -> DrawStats {
        let mut none = Vec::new();
        self.run(
            Samples::Retained(target),
            vertices,
            triangles,
            state,
            None,
            &NoStage,
            &mut none,
            None,
        )
    }

    /// A whole frame in one pass over each band while it is in cache: clear the band's samples
    /// to `clear_depth` (and no triangle), rasterize into it, then let `stage` shade each of its
    /// rows into the matching row of `out` (`width` elements per row, row-major). Each visible
    /// sample is shaded once, after all depth tests. `stage.setup_triangle` runs once per
    /// rasterized triangle during setup, and its results are kept in `varyings` (indexed by
    /// triangle id, reused between frames).
    ///
    /// # Panics
    /// If `out.len() != width * height`.
    ///
    /// ```
    /// use nyquist_raster::*;
    /// /// Writes 1 where triangle 0 owns the pixel centre.
    /// struct Mask;
    /// impl FragmentStage for Mask {
    ///     type Triangle = ();
    ///     type Pixel = u8;
    ///     fn setup_triangle(&self, _id: u32, _setup: &TriangleSetup) {}
    ///     fn shade_row(&self, row: &ShadeRow<'_, ()>, out: &mut [u8]) {
    ///         for (x, p) in out.iter_mut().enumerate() { *p = u8::from(row.id(x, 0) == 0); }
    ///     }
    /// }
    /// let mut r = Rasterizer::new(2).unwrap();
    /// let mut vis = VisibilityBuffer::new(8, 40, SampleCount::X1).unwrap();
    /// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(8.0, 0.0, 0.5, 1.0),
    ///          WindowVertex::new(0.0, 40.0, 0.5, 1.0)];
    /// let mut out = vec![0u8; 8 * 40];
    /// r.render(&mut vis, &v, &[[0, 1, 2]], &RasterState::default(), 1.0, &Mask, &mut Vec::new(), &mut out);
    /// // Row 10: the hypotenuse is at x = 5.9, so (0.5, 10.5) is in and (7.5, 10.5) is out.
    /// assert_eq!((out[80], out[87]), (1, 0));
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn render<S: FragmentStage>(
        &mut self,
        target: &mut VisibilityBuffer,
        vertices: &[WindowVertex],
        triangles: &[[u32; 3]],
        state: &RasterState,
        clear_depth: f32,
        stage: &S,
        varyings: &mut Vec<S::Triangle>,
        out: &mut [S::Pixel],
    ) -> DrawStats {
        let w = target.width() as usize;
        assert_eq!(out.len(), w * target.height() as usize, "output size");
        self.run(
            Samples::Retained(target),
            vertices,
            triangles,
            state,
            Some(clear_depth),
            stage,
            varyings,
            Some(out),
        )
    }

    /// [`Rasterizer::render`] without a visibility buffer that outlives the frame: each worker
    /// thread clears, rasterizes and shades one band at a time in its own scratch band (at
    /// 1920 pixels and one sample, 32 rows of depth and ids are 0.5 MB), which stays in its
    /// cache. Samples never travel to memory and back, and the only frame-sized store is `out`.
    /// The pixels are the same as [`Rasterizer::render`]'s (a test checks it).
    ///
    /// # Errors
    /// [`TargetError`] for a zero or oversized frame.
    ///
    /// # Panics
    /// If `out.len() != width * height`.
    ///
    /// ```
    /// use nyquist_raster::*;
    /// struct Mask;
    /// impl FragmentStage for Mask {
    ///     type Triangle = ();
    ///     type Pixel = u8;
    ///     fn setup_triangle(&self, _id: u32, _setup: &TriangleSetup) {}
    ///     fn shade_row(&self, row: &ShadeRow<'_, ()>, out: &mut [u8]) {
    ///         for (x, p) in out.iter_mut().enumerate() { *p = u8::from(row.id(x, 0) == 0); }
    ///     }
    /// }
    /// let mut r = Rasterizer::new(2).unwrap();
    /// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(8.0, 0.0, 0.5, 1.0),
    ///          WindowVertex::new(0.0, 40.0, 0.5, 1.0)];
    /// let mut out = vec![0u8; 8 * 40];
    /// let state = RasterState::default();
    /// r.render_transient(8, 40, SampleCount::X1, &v, &[[0, 1, 2]], &state, 1.0, &Mask,
    ///     &mut Vec::new(), &mut out).unwrap();
    /// assert_eq!((out[80], out[87]), (1, 0));
    /// assert!(r.render_transient(0, 40, SampleCount::X1, &v, &[], &state, 1.0, &Mask,
    ///     &mut Vec::new(), &mut []).is_err());
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn render_transient<S: FragmentStage>(
        &mut self,
        width: u32,
        height: u32,
        samples: SampleCount,
        vertices: &[WindowVertex],
        triangles: &[[u32; 3]],
        state: &RasterState,
        clear_depth: f32,
        stage: &S,
        varyings: &mut Vec<S::Triangle>,
        out: &mut [S::Pixel],
    ) -> Result<DrawStats, TargetError> {
        let (stride, _) = layout(width, height, samples)?;
        assert_eq!(out.len(), width as usize * height as usize, "output size");
        let frame = Samples::Transient {
            width,
            height,
            samples,
            stride,
        };
        Ok(self.run(
            frame,
            vertices,
            triangles,
            state,
            Some(clear_depth),
            stage,
            varyings,
            Some(out),
        ))
    }

    #[allow(clippy::too_many_arguments)]
    fn run<S: FragmentStage>(
        &mut self,
        mut frame: Samples<'_>,
        vertices: &[WindowVertex],
        triangles: &[[u32; 3]],
        state: &RasterState,
        clear_depth: Option<f32>,
        stage: &S,
        varyings: &mut Vec<S::Triangle>,
        out: Option<&mut [S::Pixel]>,
    ) -> DrawStats {
        let (frame_width, frame_height, samples, stride) = frame.size();
        let full = PixelRect::new(0, 0, frame_width as i32, frame_height as i32);
        let clip = state.scissor.map_or(full, |s| s.intersect(&full));
        let width = frame_width as usize;
        let height = frame_height as usize;
        let band_rows = band_rows(samples);
        let bands = height.div_ceil(band_rows);

        // Grow, never shrink, the reused storage.
        if self.setups.len() < triangles.len() {
            self.setups
                .resize(triangles.len(), TriangleSetup::default());
        }
        if varyings.len() < triangles.len() {
            varyings.resize(triangles.len(), S::Triangle::default());
        }
        let chunks = triangles.len().div_ceil(CHUNK);
        if self.bins.len() < chunks {
            self.bins.resize_with(chunks, Vec::new);
        }
        for chunk_bins in &mut self.bins[..chunks] {
            chunk_bins.resize_with(bands, Vec::new);
            chunk_bins.iter_mut().for_each(Vec::clear);
        }

        self.snapped
            .resize(vertices.len(), SnappedVertex::default());
        let snapped = &mut self.snapped[..];
        let setups = &mut self.setups[..triangles.len()];
        let varyings = &mut varyings[..triangles.len()];
        let bins = &mut self.bins[..chunks];
        let scratch = &self.scratch;
        let level = self.simd.resolve();
        let wide = self.simd.wide(level);
        let params = SetupParams::new(state.cull, state.front_face, clip, samples);
        self.pool.install(|| {
            // 0. Snap every vertex once (a vertex is shared by about six triangles).
            snapped
                .par_chunks_mut(4 * CHUNK)
                .zip(vertices.par_chunks(4 * CHUNK))
                .for_each(|(out, v)| {
                    for (o, v) in out.iter_mut().zip(v) {
                        *o = snap_vertex(v);
                    }
                });
            let snapped = &*snapped;
            // 1. Setup and binning, in chunks.
            let stats = setups
                .par_chunks_mut(CHUNK)
                .zip(varyings.par_chunks_mut(CHUNK))
                .zip(triangles.par_chunks(CHUNK))
                .zip(bins.par_iter_mut())
                .enumerate()
                .map(|(c, (((out, vary), tris), bins))| {
                    let mut stats = DrawStats::default();
                    let job = SetupJob {
                        chunk: Chunk {
                            first: c * CHUNK,
                            out,
                            vary,
                            tris,
                            bins,
                        },
                        stage,
                        vertices: snapped,
                        params,
                        band_shift: band_rows.trailing_zeros(),
                        stats: &mut stats,
                    };
                    nyquist_simd::dispatch(level, job);
                    stats
                })
                .reduce(DrawStats::default, |mut a, b| {
                    a.add(&b);
                    a
                });

            // 2. Per band: clear, coverage and depth, then the fragment stage.
            let setups = &*setups;
            let varyings = &*varyings;
            let bins = &*bins;
            let mut out_bands: Vec<&mut [S::Pixel]> = match out {
                Some(out) => out.chunks_mut(width * band_rows).collect(),
                None => Vec::new(),
            };
            out_bands.resize_with(bands, || &mut []);
            let job = |band: usize,
                       depth: &mut [f32],
                       ids: &mut [u32],
                       out: &mut [S::Pixel],
                       clear_depth: Option<f32>| {
                let job = BandJob {
                    band,
                    band_rows,
                    depth,
                    ids,
                    out,
                    clear_depth,
                    clip,
                    stride,
                    width,
                    height,
                    samples,
                    state,
                    setups,
                    varyings,
                    bins,
                    stage,
                    wide,
                };
                nyquist_simd::dispatch(level, job);
            };
            match &mut frame {
                Samples::Retained(target) => {
                    let band_len = target.band_len(band_rows);
                    target
                        .depth
                        .par_chunks_mut(band_len)
                        .zip(target.ids.par_chunks_mut(band_len))
                        .zip(out_bands.into_par_iter())
                        .enumerate()
                        .for_each(|(band, ((depth, ids), out))| {
                            job(band, depth, ids, out, clear_depth);
                        });
                }
                Samples::Transient { .. } => {
                    out_bands
                        .into_par_iter()
                        .enumerate()
                        .for_each(|(band, out)| {
                            let rows = band_rows.min(height - band * band_rows);
                            let len = rows * samples.get() * stride;
                            // One slot per worker thread, so the lock is never contended.
                            let slot = rayon::current_thread_index().unwrap_or(0) % scratch.len();
                            let mut store =
                                scratch[slot].lock().unwrap_or_else(PoisonError::into_inner);
                            // Cleared here rather than in the band job: only the columns
                            // that this band's triangles reach, or that the last band in
                            // this store wrote, need it.
                            let clear = match clear_depth {
                                Some(z) => {
                                    let columns = band_columns(bins, setups, band, stride);
                                    store.clear(len, stride, columns, z);
                                    None
                                }
                                None => {
                                    // Not cleared: the job may write ids anywhere.
                                    store.fit(len);
                                    store.dirty = (0, usize::MAX);
                                    None
                                }
                            };
                            let BandStore { depth, ids, .. } = &mut *store;
                            job(band, &mut depth[..len], &mut ids[..len], out, clear);
                        });
                }
            }
            stats
        })
    }

    /// Let `stage` shade every row of `target` again, as a separate pass after a
    /// [`Rasterizer::render`] (whose `varyings` it reads), in parallel by bands. For timing the
    /// stages apart, or for shading one visibility buffer more than once.
    ///
    /// # Panics
    /// If `out.len() != width * height`, or `varyings` is shorter than the last draw's
    /// triangle list.
    pub fn shade_rows<S: FragmentStage>(
        &self,
        target: &VisibilityBuffer,
        stage: &S,
        varyings: &[S::Triangle],
        out: &mut [S::Pixel],
    ) {
        let w = target.width() as usize;
        assert_eq!(out.len(), w * target.height() as usize, "output size");
        let level = self.simd.resolve();
        let setups = &self.setups[..];
        let (stride, samples) = (target.stride(), target.samples());
        self.pool.install(|| {
            out.par_chunks_mut(w * band_rows(target.samples()))
                .enumerate()
                .for_each(|(band, rows)| {
                    let job = ShadeJob {
                        band,
                        rows,
                        target,
                        stride,
                        samples,
                        setups,
                        varyings,
                        stage,
                    };
                    nyquist_simd::dispatch(level, job);
                });
        });
    }
}

/// One band's work in [`Rasterizer::render`]: clear, coverage and depth, fragment stage.
struct BandJob<'a, S: FragmentStage> {
    band: usize,
    band_rows: usize,
    depth: &'a mut [f32],
    ids: &'a mut [u32],
    out: &'a mut [S::Pixel],
    /// Clear every sample to this depth (and no triangle) first; `None` when the band's
    /// samples are already as they should be.
    clear_depth: Option<f32>,
    clip: PixelRect,
    stride: usize,
    width: usize,
    height: usize,
    samples: SampleCount,
    state: &'a RasterState,
    setups: &'a [TriangleSetup],
    varyings: &'a [S::Triangle],
    bins: &'a [Vec<Vec<u32>>],
    stage: &'a S,
    /// The 16-lane coverage of small triangles, where the CPU has it.
    wide: Option<Wide>,
}

/// The 16-lane coverage of small triangles: a band's coverage loop run by
/// [`nyquist_simd::dispatch_wide`] at `level`, whose small triangles take runs of 16 lanes.
/// The rasterizer makes one only at one sample per pixel and f32 depth on a CPU with
/// AVX-512F, where a run covers a whole row of a small triangle's box; the loop is the same
/// generic code as the 8-lane one, so tests run it at every level.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Wide {
    level: Level,
}

impl<S: FragmentStage> Task for BandJob<'_, S> {
    type Output = ();

    #[inline(always)]
    fn run<I: Isa>(self, _isa: I) {
        let Self {
            band,
            band_rows,
            depth,
            ids,
            out,
            clear_depth,
            clip,
            stride,
            width,
            height,
            samples,
            state,
            ..
        } = self;
        if let Some(z) = clear_depth {
            depth.fill(z);
            ids.fill(NO_TRIANGLE);
        }
        let y0 = (band * band_rows) as i32;
        let rect = PixelRect::new(
            clip.x0,
            y0.max(clip.y0),
            clip.x1,
            (y0 + band_rows as i32).min(clip.y1),
        );
        if !rect.is_empty() {
            // The band's setups and per-triangle records were written during setup, long
            // enough ago to have left the core's caches; coverage reads the setups in bin
            // order, the fragment stage the records in pixel order. Ask for both now, so they
            // arrive while the first triangles are covered (the setups' cache misses were
            // about 4 % of the textured S1 frame's `perf` samples).
            for bin in self.bins.iter().map(|b| b[band].as_slice()) {
                for &id in bin {
                    nyquist_simd::prefetch(&self.setups[id as usize]);
                    if std::mem::size_of::<S::Triangle>() > 0 {
                        nyquist_simd::prefetch(&self.varyings[id as usize]);
                    }
                }
            }
            let band_bins = self.bins.iter().map(|b| b[band].as_slice());
            let args = BandArgs {
                depth: &mut *depth,
                ids: &mut *ids,
                y0,
                stride,
                samples,
                rect,
                write: state.depth_write,
            };
            raster_band(
                args,
                self.wide,
                state.depth_func,
                state.depth_format,
                self.setups,
                band_bins,
            );
        }
        let rows = BandRows {
            y0: y0 as u32,
            height,
            ids,
            width,
            stride,
            samples,
        };
        let empty = self.bins.iter().all(|b| b[band].is_empty());
        let background = if empty { self.stage.background() } else { None };
        shade_band(
            self.stage,
            &rows,
            out,
            self.setups,
            self.varyings,
            background,
        );
    }
}

/// The sample rows of one band, from row `y0` on, of a frame `height` rows high.
struct BandRows<'a> {
    y0: u32,
    height: usize,
    ids: &'a [u32],
    width: usize,
    stride: usize,
    samples: SampleCount,
}

/// Frames at least this large (in bytes) are written with streaming stores: they exceed the
/// caches, and nothing reads them back before the frame ends.
const STREAM_MIN_BYTES: usize = 2 << 20;

/// Run the fragment stage on every row of a band; `out` holds the band's pixels. With
/// `background`, the band has no triangle and every pixel is that one.
#[inline(always)]
fn shade_band<S: FragmentStage>(
    stage: &S,
    rows: &BandRows<'_>,
    out: &mut [S::Pixel],
    setups: &[TriangleSetup],
    varyings: &[S::Triangle],
    background: Option<S::Pixel>,
) {
    let row_len = rows.samples.get() * rows.stride;
    // A large frame is written with streaming stores from a row that stays in L1: its cache
    // lines are never read in only to be overwritten, and they do not evict the band.
    let frame_bytes = rows.width * rows.height * std::mem::size_of::<S::Pixel>();
    let mut staging = if frame_bytes >= STREAM_MIN_BYTES {
        vec![S::Pixel::default(); rows.width]
    } else {
        Vec::new()
    };
    if let Some(p) = background {
        if staging.is_empty() {
            out.fill(p);
        } else {
            staging.fill(p);
            for px in out.chunks_mut(rows.width.max(1)) {
                nyquist_simd::stream_copy(&staging[..px.len()], px);
            }
            nyquist_simd::stream_fence();
        }
        return;
    }
    for (j, px) in out.chunks_mut(rows.width.max(1)).enumerate() {
        let row = ShadeRow {
            y: rows.y0 + j as u32,
            ids: &rows.ids[j * row_len..(j + 1) * row_len],
            stride: rows.stride,
            samples: rows.samples,
            setups,
            varyings,
        };
        if staging.is_empty() {
            stage.shade_row(&row, px);
        } else {
            let staged = &mut staging[..px.len()];
            stage.shade_row(&row, staged);
            nyquist_simd::stream_copy(staged, px);
        }
    }
    if !staging.is_empty() {
        nyquist_simd::stream_fence();
    }
}

/// One band's work in [`Rasterizer::shade_rows`].
struct ShadeJob<'a, S: FragmentStage> {
    band: usize,
    rows: &'a mut [S::Pixel],
    target: &'a VisibilityBuffer,
    stride: usize,
    samples: SampleCount,
    setups: &'a [TriangleSetup],
    varyings: &'a [S::Triangle],
    stage: &'a S,
}

impl<S: FragmentStage> Task for ShadeJob<'_, S> {
    type Output = ();

    #[inline(always)]
    fn run<I: Isa>(self, _isa: I) {
        let band_rows = band_rows(self.samples);
        let band_len = self.target.band_len(band_rows);
        let start = self.band * band_len;
        let ids = &self.target.ids[start..(start + band_len).min(self.target.ids.len())];
        let rows = BandRows {
            y0: (self.band * band_rows) as u32,
            height: self.target.height() as usize,
            ids,
            width: self.target.width() as usize,
            stride: self.stride,
            samples: self.samples,
        };
        shade_band(
            self.stage,
            &rows,
            self.rows,
            self.setups,
            self.varyings,
            None,
        );
    }
}

/// One chunk's share of the setup phase.
struct Chunk<'a, T> {
    first: usize,
    out: &'a mut [TriangleSetup],
    vary: &'a mut [T],
    tris: &'a [[u32; 3]],
    bins: &'a mut [Vec<u32>],
}

/// One chunk's setup and binning, compiled at each instruction-set level like the band jobs:
/// with AVX2 the edge products are `vpmuldq` and the bounding box `vpminsd`, where the x86-64
/// baseline emulates both (same results: integer arithmetic, and f64 operations without
/// contraction).
struct SetupJob<'a, S: FragmentStage> {
    chunk: Chunk<'a, S::Triangle>,
    stage: &'a S,
    vertices: &'a [SnappedVertex],
    params: SetupParams,
    /// Rows per band, as a shift: `band_rows` is a power of two, and a division by a value
    /// known only at run time is a `div` (26 cycles), twice per triangle.
    band_shift: u32,
    stats: &'a mut DrawStats,
}

/// A setup job's counts.
#[derive(Default)]
struct Tally {
    /// Rejections by kind, indexed by `Rejection as usize`: an add, not a branch.
    rejected: [usize; 4],
    rasterized: usize,
    binned: usize,
}

impl<S: FragmentStage> SetupJob<'_, S> {
    /// Set up triangle `j` of the chunk and bin it. A method, not a closure: a closure is
    /// compiled on its own, outside the AVX2 copy of the job.
    #[inline(always)]
    fn one(&mut self, j: usize, tally: &mut Tally) {
        let Chunk {
            first,
            out,
            vary,
            tris,
            bins,
        } = &mut self.chunk;
        let slot = &mut out[j];
        let Some(v) = fetch(self.vertices, &tris[j]) else {
            tally.rejected[Rejection::OutOfRange as usize] += 1;
            return;
        };
        match setup_fast(&v, &self.params) {
            Ok(setup) => {
                let id = (*first + j) as u32;
                vary[j] = self.stage.setup_triangle(id, &setup);
                *slot = setup;
                tally.rasterized += 1;
                let b0 = setup.bbox.y0 as usize >> self.band_shift;
                let b1 = (setup.bbox.y1 as usize - 1) >> self.band_shift;
                for band in &mut bins[b0..=b1] {
                    band.push(id);
                }
                tally.binned += b1 - b0 + 1;
            }
            Err(why) => tally.rejected[why as usize] += 1,
        }
    }
}

impl<S: FragmentStage> Task for SetupJob<'_, S> {
    type Output = ();

    /// Set up the chunk's triangles and bin them: eight at a time through the early tests
    /// (invalid, degenerate, culled: 72 % of S1's triangles stop there), the rest one by one
    /// through the full setup, which repeats those tests and so gives the reference's result
    /// whatever [`cull8`] let through.
    #[inline(always)]
    fn run<I: Isa>(mut self, isa: I) {
        let tris = self.chunk.tris;
        let (cull_positive, cull_negative) = self.params.culls();
        let mut tally = Tally::default();
        let groups = tris.len() / 8;
        for (g, group) in tris.chunks_exact(8).enumerate() {
            let Ok(group) = <&[[u32; 3]; 8]>::try_from(group) else {
                continue; // never: the chunk has 8 elements
            };
            let c = cull8(isa, self.vertices, group, cull_positive, cull_negative);
            let r = &mut tally.rejected;
            r[Rejection::OutOfRange as usize] += c.invalid.count_ones() as usize;
            r[Rejection::Degenerate as usize] += c.degenerate.count_ones() as usize;
            r[Rejection::Culled as usize] += c.culled.count_ones() as usize;
            let mut survivors = c.survivors();
            while survivors != 0 {
                self.one(8 * g + survivors.trailing_zeros() as usize, &mut tally);
                survivors &= survivors - 1;
            }
        }
        for j in 8 * groups..tris.len() {
            self.one(j, &mut tally);
        }
        let Tally {
            rejected,
            rasterized,
            binned,
        } = tally;
        *self.stats = DrawStats {
            submitted: tris.len(),
            rasterized,
            culled: rejected[Rejection::Culled as usize],
            degenerate: rejected[Rejection::Degenerate as usize],
            outside: rejected[Rejection::Outside as usize],
            invalid: rejected[Rejection::OutOfRange as usize],
            binned,
        };
    }
}

/// One band's slices and geometry.
pub(crate) struct BandArgs<'a> {
    pub(crate) depth: &'a mut [f32],
    pub(crate) ids: &'a mut [u32],
    pub(crate) y0: i32,
    pub(crate) stride: usize,
    pub(crate) samples: SampleCount,
    pub(crate) rect: PixelRect,
    pub(crate) write: bool,
}

/// Pick the monomorphized band loop for the depth function and format.
#[inline(always)]
fn raster_band<'b>(
    args: BandArgs<'_>,
    wide: Option<Wide>,
    func: DepthFunc,
    format: DepthFormat,
    setups: &[TriangleSetup],
    bins: impl Iterator<Item = &'b [u32]>,
) {
    macro_rules! go {
        ($cmp:ty) => {
            match format {
                DepthFormat::Float32 => band_loop::<$cmp, false>(args, wide, setups, bins),
                DepthFormat::Unorm24 => band_loop::<$cmp, true>(args, wide, setups, bins),
            }
        };
    }
    match func {
        DepthFunc::Never => go!(CmpNever),
        DepthFunc::Less => go!(CmpLess),
        DepthFunc::Equal => go!(CmpEqual),
        DepthFunc::LessEqual => go!(CmpLessEqual),
        DepthFunc::Greater => go!(CmpGreater),
        DepthFunc::NotEqual => go!(CmpNotEqual),
        DepthFunc::GreaterEqual => go!(CmpGreaterEqual),
        DepthFunc::Always => go!(CmpAlways),
    }
}

#[inline(always)]
fn band_loop<'b, C: Compare, const UNORM: bool>(
    args: BandArgs<'_>,
    wide: Option<Wide>,
    setups: &[TriangleSetup],
    bins: impl Iterator<Item = &'b [u32]>,
) {
    let samples = args.samples;
    let rect = args.rect;
    let mut sink = DepthSink::<C, UNORM> {
        offsets: sample_offsets(samples),
        // Opaque to the optimizer: with the constant in view, LLVM assembles `fx + k` from
        // scalar adds, blends and permutes instead of one vector add (seen in perf annotate).
        lane_x: std::hint::black_box(LANE_X),
        args,
        id: 0,
        _cmp: std::marker::PhantomData,
    };
    if let Some(wide) = wide.filter(|_| samples == SampleCount::X1 && !UNORM) {
        nyquist_simd::dispatch_wide(
            wide.level,
            CoverLoop::<_, C, UNORM, 16> {
                sink: &mut sink,
                rect: &rect,
                setups,
                bins,
            },
        );
        return;
    }
    (CoverLoop::<_, C, UNORM, LANES> {
        sink: &mut sink,
        rect: &rect,
        setups,
        bins,
    })
    .run(nyquist_simd::Portable);
}

/// A band's coverage and depth loop, small triangles in runs of `N` lanes: a [`Task`] so that
/// [`Wide`] can run it compiled for AVX-512 (the 8-lane loop runs inline, in the band job's
/// own copy).
struct CoverLoop<'s, 'a, 'r, I, C, const UNORM: bool, const N: usize> {
    sink: &'s mut DepthSink<'a, C, UNORM>,
    rect: &'r PixelRect,
    setups: &'r [TriangleSetup],
    bins: I,
}

impl<'b, It, C, const UNORM: bool, const N: usize> Task for CoverLoop<'_, '_, '_, It, C, UNORM, N>
where
    It: Iterator<Item = &'b [u32]>,
    C: Compare,
{
    type Output = ();

    #[inline(always)]
    fn run<I: Isa>(self, _isa: I) {
        let samples = self.sink.args.samples;
        for bin in self.bins {
            for &id in bin {
                self.sink.id = id;
                let t = &self.setups[id as usize];
                crate::coverage::rasterize::<_, N>(t, self.rect, samples, self.sink);
            }
        }
    }
}

/// Each sample's offset from its pixel's corner in pixels, as the depth formula takes it.
fn sample_offsets(samples: SampleCount) -> [[f32; 2]; 16] {
    let inv = 1.0 / SUBPIXEL_ONE as f32;
    let mut out = [[0.0; 2]; 16];
    for (o, &(sx, sy)) in out.iter_mut().zip(samples.fixed_positions()) {
        *o = [sx as f32 * inv, sy as f32 * inv];
    }
    out
}

/// `0, 1, ..., 15`: lane `k`'s column offset.
const LANE_X: [f32; 16] = [
    0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0,
];

/// Depth test and id write for covered lanes.
pub(crate) struct DepthSink<'a, C, const UNORM: bool> {
    args: BandArgs<'a>,
    /// [`sample_offsets`] of `args.samples`, computed once per band.
    offsets: [[f32; 2]; 16],
    /// [`LANE_X`].
    lane_x: [f32; 16],
    pub(crate) id: u32,
    _cmp: std::marker::PhantomData<C>,
}

impl<C: Compare, const UNORM: bool> ChunkSink for DepthSink<'_, C, UNORM> {
    #[inline(always)]
    fn chunk<const N: usize>(
        &mut self,
        t: &TriangleSetup,
        y: i32,
        s: usize,
        x: i32,
        inside: &[i32; N],
    ) {
        let a = &mut self.args;
        let n = a.samples.get();
        let row = ((y - a.y0) as usize * n + s) * a.stride + x as usize;
        // Whole runs, covered or not: `layout` pads every row by at least 16 entries past
        // the last pixel, and the lanes a triangle does not cover keep their values.
        let depth: &mut [f32; N] = (&mut a.depth[row..row + N]).try_into().unwrap();
        let ids: &mut [u32; N] = (&mut a.ids[row..row + N]).try_into().unwrap();
        let [ox, oy] = self.offsets[s];
        let fx = (x - t.bbox.x0) as f32 + ox;
        let fy = (y - t.bbox.y0) as f32 + oy;
        let id = self.id;
        // `depth_formula(z0, dzdx, dzdy, fx + k, fy)` lane by lane, with the y term (the same
        // in every lane) computed once: the same operations on the same values, so the same
        // bits, as plain vector arithmetic. Whole-lane masks, bitwise operations, selects and
        // unconditional stores follow, so every loop is a few vector instructions (a `&&`
        // here would become a branch per lane).
        let y_term = t.dzdy * fy;
        let mut z = [0.0f32; N];
        for k in 0..N {
            z[k] = t.z_origin + t.dzdx * (fx + self.lane_x[k]) + y_term;
            if UNORM {
                z[k] = DepthFormat::Unorm24.quantize(z[k]);
            }
        }
        // The old ids, read before the branch below: a select between a value and what was
        // loaded from the same address in the same block becomes a masked store
        // (`vpmaskmovd`), which on AMD cores costs more than the whole depth test.
        let old_ids = *ids;
        let mut pass = [0u32; N];
        let mut any = 0u32;
        for k in 0..N {
            // All ones where the depth test passes and the lane is covered (`inside` >= 0).
            pass[k] = (-i32::from(C::pass(z[k], depth[k])) & !(inside[k] >> 31)) as u32;
            any |= pass[k];
        }
        // A run that no lane passes (hidden, or uncovered) stores nothing.
        if any == 0 {
            return;
        }
        // Selects by bit masks: LLVM keeps an `if` that reads the old value as a branch.
        if a.write {
            for k in 0..N {
                let bits = (z[k].to_bits() & pass[k]) | (depth[k].to_bits() & !pass[k]);
                depth[k] = f32::from_bits(bits);
            }
        }
        let mut new_ids = [0u32; N];
        for k in 0..N {
            new_ids[k] = (id & pass[k]) | (old_ids[k] & !pass[k]);
        }
        *ids = new_ids;
    }
}

/// The programmable part of a frame: what a shader keeps per triangle, and how it shades rows.
///
/// `setup_triangle` runs once per rasterized triangle, during setup (in parallel chunks); it is
/// where a shader computes the attribute planes it will interpolate, so that only what it reads
/// is set up. `shade_row` runs once per row after the row's depth tests, with every sample's
/// triangle id. Implement both with `#[inline(always)]`, so that they are compiled into the
/// rasterizer's setup and band loops at the run-time SIMD level; a method the compiler leaves
/// as a call is compiled for the target's baseline instruction set.
pub trait FragmentStage: Sync {
    /// What the shader keeps per triangle (attribute planes, material index...).
    type Triangle: Copy + Default + Send + Sync;
    /// One output pixel. `Copy + Default`: a large frame is shaded into a staging row and
    /// leaves it by streaming stores.
    type Pixel: Copy + Default + Send;
    /// Prepare triangle `id`, which will be rasterized with `setup`.
    fn setup_triangle(&self, id: u32, setup: &TriangleSetup) -> Self::Triangle;
    /// Shade one row into `out` (`width` pixels).
    fn shade_row(&self, row: &ShadeRow<'_, Self::Triangle>, out: &mut [Self::Pixel]);

    /// The pixel `shade_row` writes wherever no sample is covered, if it is the same at every
    /// pixel (a plain background colour): then a band that no triangle reaches is filled with
    /// it and not shaded. `None` (the default) shades every row.
    #[inline(always)]
    fn background(&self) -> Option<Self::Pixel> {
        None
    }
}

/// A fragment stage that does nothing (for [`Rasterizer::draw`]).
struct NoStage;

impl FragmentStage for NoStage {
    type Triangle = ();
    type Pixel = ();
    fn setup_triangle(&self, _id: u32, _setup: &TriangleSetup) {}
    fn shade_row(&self, _row: &ShadeRow<'_, ()>, _out: &mut [()]) {}
}

/// One row of a visibility buffer, as the fragment stage sees it.
#[derive(Clone, Copy, Debug)]
pub struct ShadeRow<'a, T> {
    /// The row's y coordinate.
    pub y: u32,
    ids: &'a [u32],
    stride: usize,
    samples: SampleCount,
    setups: &'a [TriangleSetup],
    varyings: &'a [T],
}

impl<'a, T> ShadeRow<'a, T> {
    /// The triangle owning sample `s` of column `x`, or [`NO_TRIANGLE`].
    ///
    /// # Panics
    /// If `x` or `s` is out of range.
    pub fn id(&self, x: usize, s: usize) -> u32 {
        self.ids[s * self.stride + x]
    }

    /// The ids of sample `s` across the row (the slice is padded past the width; read only the
    /// first `width` entries as pixels, or 8-lane runs that start inside the row).
    ///
    /// # Panics
    /// If `s` is out of range.
    pub fn sample_ids(&self, s: usize) -> &'a [u32] {
        &self.ids[s * self.stride..(s + 1) * self.stride]
    }

    /// Samples per pixel.
    pub fn samples(&self) -> SampleCount {
        self.samples
    }

    /// The setup (and so the interpolation planes) of triangle `id`.
    ///
    /// # Panics
    /// If `id` is [`NO_TRIANGLE`] or not a triangle of this draw.
    pub fn setup(&self, id: u32) -> &'a TriangleSetup {
        &self.setups[id as usize]
    }

    /// Every triangle's record from the fragment stage's `setup_triangle`, indexed by id (for
    /// [`crate::gather8`]).
    #[inline(always)]
    pub fn triangles(&self) -> &'a [T] {
        self.varyings
    }

    /// What the fragment stage's `setup_triangle` returned for triangle `id`.
    ///
    /// # Panics
    /// If `id` is [`NO_TRIANGLE`] or not a triangle of this draw.
    #[inline(always)]
    pub fn triangle(&self, id: u32) -> &'a T {
        &self.varyings[id as usize]
    }
}
