//! How far a frame has got: a stage name and a fraction in `[0, 1]`, for progress bars.
//!
//! [`Progress`] is a set of atomics that the pipeline advances from its worker threads and that
//! anyone may read at any time from any thread (the CLI polls it from its main thread every
//! 20 ms). Optionally it calls a callback on every whole-percent step and on every stage change.
//!
//! ## What is counted
//! The frame is cut into [`Stage`]s, in the order the pipeline runs them, each owning a fixed
//! span of the overall fraction ([`Stage::span`]); the spans are a rough guess of where the time
//! goes (raster and shade dominate every scene we measured), not a measurement. Inside a stage
//! the fraction moves with the units the pipeline already loops over:
//! - [`Stage::Prepare`]: objects whose textures and surfaces are prepared (tessellation and
//!   displacement before that count as one step);
//! - [`Stage::Vertex`], [`Stage::Clip`]: one step each;
//! - [`Stage::Setup`]: triangles set up, counted one in every [`SETUP_STRIDE`] by id, so about
//!   as many as are set up (the rest are culled or off screen and jump at the stage's end);
//! - [`Stage::RasterShade`]: rows shaded (a band's rows are shaded after its coverage and depth,
//!   so rows track both);
//! - [`Stage::Post`]: one step.
//!
//! ## Laws (tested)
//! The overall fraction a reader sees never decreases (it is kept with `fetch_max`), and it is
//! exactly 1 once [`Progress::finish`] ran (the renderer calls it before returning a frame).
//! Callbacks are serialized by a lock and only ever see a larger percent or a later stage than
//! the call before, whichever thread makes them.
//!
//! ## Cost
//! [`Renderer::render`](crate::Renderer::render) passes no progress: the pipeline then pays one
//! predictable branch per shaded row and per set-up triangle. With a [`Progress`], a row costs
//! one relaxed `fetch_add` and one `fetch_max`; a callback is taken at most about 110 times a
//! frame.
//!
//! ```
//! use nyquist_render::progress::{Progress, Stage};
//! use std::sync::{Arc, Mutex};
//! let seen = Arc::new(Mutex::new(Vec::new()));
//! let log = Arc::clone(&seen);
//! let p = Progress::with_callback(move |r| log.lock().unwrap().push(r.percent()));
//! p.begin(Stage::RasterShade, 4);
//! p.advance(2);
//! assert_eq!(p.stage(), Stage::RasterShade);
//! assert!((p.fraction() - 0.6).abs() < 1e-6); // half of the span 0.25 .. 0.95
//! p.finish();
//! assert_eq!(p.fraction(), 1.0);
//! assert_eq!(seen.lock().unwrap().last(), Some(&100));
//! ```

use std::fmt;
use std::sync::Mutex;
use std::sync::PoisonError;
use std::sync::atomic::{AtomicU8, AtomicU32, AtomicU64, Ordering};

/// The overall fraction's fixed-point scale (millionths).
const SCALE: u32 = 1_000_000;

/// [`Stage::Setup`] counts a triangle whose id is a multiple of this as this many triangles.
pub const SETUP_STRIDE: u32 = 1024;

/// A stage of a frame, in the order the pipeline runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// Nothing started yet.
    Waiting,
    /// Tessellation and displacement, mip pyramids, surface tables.
    Prepare,
    /// The vertex stage.
    Vertex,
    /// Clipping and viewport.
    Clip,
    /// Triangle setup and binning.
    Setup,
    /// Coverage, depth and the fragment stage, by bands of rows.
    RasterShade,
    /// Post-process antialiasing.
    Post,
    /// The frame is finished.
    Done,
}

impl Stage {
    const ALL: [Stage; 8] = [
        Stage::Waiting,
        Stage::Prepare,
        Stage::Vertex,
        Stage::Clip,
        Stage::Setup,
        Stage::RasterShade,
        Stage::Post,
        Stage::Done,
    ];

    /// A short lower-case name for a progress bar.
    ///
    /// ```
    /// assert_eq!(nyquist_render::progress::Stage::RasterShade.name(), "raster+shade");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Stage::Waiting => "waiting",
            Stage::Prepare => "prepare",
            Stage::Vertex => "vertex",
            Stage::Clip => "clip",
            Stage::Setup => "setup",
            Stage::RasterShade => "raster+shade",
            Stage::Post => "post",
            Stage::Done => "done",
        }
    }

    /// The span `[start, end]` of the overall fraction this stage moves through. The spans
    /// tile `[0, 1]` in stage order.
    ///
    /// ```
    /// use nyquist_render::progress::Stage;
    /// assert_eq!(Stage::Prepare.span().0, 0.0);
    /// assert_eq!(Stage::Vertex.span().0, Stage::Prepare.span().1);
    /// assert_eq!(Stage::Done.span(), (1.0, 1.0));
    /// ```
    pub fn span(self) -> (f64, f64) {
        let (a, b) = self.span_fixed();
        (
            f64::from(a) / f64::from(SCALE),
            f64::from(b) / f64::from(SCALE),
        )
    }

    fn span_fixed(self) -> (u32, u32) {
        match self {
            Stage::Waiting => (0, 0),
            Stage::Prepare => (0, 50_000),
            Stage::Vertex => (50_000, 100_000),
            Stage::Clip => (100_000, 150_000),
            Stage::Setup => (150_000, 250_000),
            Stage::RasterShade => (250_000, 950_000),
            Stage::Post => (950_000, SCALE),
            Stage::Done => (SCALE, SCALE),
        }
    }

    fn from_index(i: u8) -> Stage {
        Stage::ALL[usize::from(i).min(Stage::ALL.len() - 1)]
    }
}

/// What a callback receives: the stage and the overall fraction when the call was made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Report {
    /// The stage running.
    pub stage: Stage,
    /// The overall fraction in `[0, 1]`.
    pub fraction: f64,
}

impl Report {
    /// The fraction as a whole percent, rounded down (100 only when finished).
    pub fn percent(&self) -> u32 {
        (self.fraction * 100.0).floor().clamp(0.0, 100.0) as u32
    }
}

type Callback = Box<dyn Fn(Report) + Send + Sync>;

/// A frame's progress, advanced by the pipeline and read from anywhere (see the
/// [module docs](self)).
pub struct Progress {
    stage: AtomicU8,
    /// Units done and to do in the current stage.
    done: AtomicU64,
    total: AtomicU64,
    /// The overall fraction in millionths; only ever raised.
    reached: AtomicU32,
    callback: Option<Callback>,
    /// The stage of the last callback (read without the lock, to skip it cheaply).
    reported_stage: AtomicU8,
    /// The last `(stage, percent)` given to the callback.
    reported: Mutex<(Stage, u32)>,
}

impl fmt::Debug for Progress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Progress")
            .field("stage", &self.stage())
            .field("fraction", &self.fraction())
            .field("callback", &self.callback.is_some())
            .finish()
    }
}

impl Default for Progress {
    fn default() -> Self {
        Self::new()
    }
}

impl Progress {
    /// A progress to poll, at [`Stage::Waiting`] and 0.
    pub fn new() -> Self {
        Self {
            stage: AtomicU8::new(0),
            done: AtomicU64::new(0),
            total: AtomicU64::new(0),
            reached: AtomicU32::new(0),
            callback: None,
            reported_stage: AtomicU8::new(0),
            reported: Mutex::new((Stage::Waiting, 0)),
        }
    }

    /// A progress that also calls `f` on every whole-percent step and stage change, from
    /// whichever thread made the step (one call at a time).
    pub fn with_callback(f: impl Fn(Report) + Send + Sync + 'static) -> Self {
        Self {
            callback: Some(Box::new(f)),
            ..Self::new()
        }
    }

    /// The stage running.
    pub fn stage(&self) -> Stage {
        Stage::from_index(self.stage.load(Ordering::Acquire))
    }

    /// The overall fraction in `[0, 1]`; it never decreases.
    pub fn fraction(&self) -> f64 {
        f64::from(self.reached.load(Ordering::Acquire)) / f64::from(SCALE)
    }

    /// The stage and fraction now.
    pub fn report(&self) -> Report {
        Report {
            stage: self.stage(),
            fraction: self.fraction(),
        }
    }

    /// Start `stage`, which will take `total` units of [`Progress::advance`] (0 for a stage
    /// counted as one step). The fraction moves to the stage's start. Stages only move forward:
    /// beginning an earlier stage than the current one changes neither name nor fraction (so
    /// use one `Progress` per frame).
    pub fn begin(&self, stage: Stage, total: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
        self.stage.fetch_max(stage as u8, Ordering::AcqRel);
        self.raise(stage.span_fixed().0);
    }

    /// `units` more units of the current stage are done (clamped to the stage's total).
    pub fn advance(&self, units: u64) {
        let total = self.total.load(Ordering::Relaxed);
        if total == 0 {
            return;
        }
        let done = self
            .done
            .fetch_add(units, Ordering::Relaxed)
            .saturating_add(units);
        self.reach(self.stage(), done, total);
    }

    /// `done` of `total` units of `stage` are done, counted by the caller (for loops that keep
    /// their own counters). Moves the stage forward to `stage` if it was earlier.
    pub fn reach(&self, stage: Stage, done: u64, total: u64) {
        self.stage.fetch_max(stage as u8, Ordering::AcqRel);
        let (a, b) = stage.span_fixed();
        let within = if total == 0 {
            0
        } else {
            (u128::from(b - a) * u128::from(done.min(total)) / u128::from(total)) as u32
        };
        self.raise(a + within);
    }

    /// The frame is finished: [`Stage::Done`] and a fraction of exactly 1.
    pub fn finish(&self) {
        self.begin(Stage::Done, 0);
    }

    /// Raise the overall fraction to `value` (never lower it) and tell the callback when a
    /// whole percent or the stage changed.
    fn raise(&self, value: u32) {
        let before = self.reached.fetch_max(value, Ordering::AcqRel);
        let Some(callback) = &self.callback else {
            return;
        };
        let percent = |v: u32| v / (SCALE / 100);
        let stage = self.stage();
        if percent(value) <= percent(before)
            && self.reported_stage.load(Ordering::Acquire) == stage as u8
        {
            return;
        }
        // Serialize the calls, and give each a later state than the one before.
        let mut last = self.reported.lock().unwrap_or_else(PoisonError::into_inner);
        let now = self.reached.load(Ordering::Acquire);
        let stage = self.stage();
        if (stage, percent(now)) > *last {
            *last = (stage, percent(now));
            self.reported_stage.store(stage as u8, Ordering::Release);
            callback(Report {
                stage,
                fraction: f64::from(now) / f64::from(SCALE),
            });
        }
    }
}

/// A fragment stage that counts set-up triangles ([`Stage::Setup`]) and shaded rows
/// ([`Stage::RasterShade`]) into an optional [`Progress`], and otherwise is `inner`.
pub(crate) struct Counted<'a, S> {
    inner: &'a S,
    progress: Option<&'a Progress>,
    triangles: u64,
    rows: u64,
    set_up: AtomicU64,
    shaded: AtomicU64,
}

impl<'a, S> Counted<'a, S> {
    /// `inner`, counting into `progress` a frame of `triangles` raster triangles and `rows` rows.
    pub(crate) fn new(
        inner: &'a S,
        progress: Option<&'a Progress>,
        triangles: usize,
        rows: u32,
    ) -> Self {
        Self {
            inner,
            progress,
            triangles: triangles as u64,
            rows: u64::from(rows),
            set_up: AtomicU64::new(0),
            shaded: AtomicU64::new(0),
        }
    }
}

impl<S: nyquist_raster::FragmentStage> nyquist_raster::FragmentStage for Counted<'_, S> {
    type Triangle = S::Triangle;
    type Pixel = S::Pixel;

    #[inline(always)]
    fn setup_triangle(&self, id: u32, setup: &nyquist_raster::TriangleSetup) -> S::Triangle {
        if let Some(p) = self.progress
            && id.is_multiple_of(SETUP_STRIDE)
        {
            let stride = u64::from(SETUP_STRIDE);
            let done = self.set_up.fetch_add(stride, Ordering::Relaxed) + stride;
            p.reach(Stage::Setup, done, self.triangles);
        }
        self.inner.setup_triangle(id, setup)
    }

    #[inline(always)]
    fn shade_row(&self, row: &nyquist_raster::ShadeRow<'_, S::Triangle>, out: &mut [Self::Pixel]) {
        self.inner.shade_row(row, out);
        if let Some(p) = self.progress {
            let done = self.shaded.fetch_add(1, Ordering::Relaxed) + 1;
            p.reach(Stage::RasterShade, done, self.rows);
        }
    }

    /// The inner stage's, when no progress is counted (a filled band shades no rows to count).
    #[inline(always)]
    fn background(&self) -> Option<Self::Pixel> {
        self.progress
            .is_none()
            .then(|| self.inner.background())
            .flatten()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    #[test]
    fn spans_tile_the_unit_interval_in_stage_order() {
        let mut end = 0.0;
        for s in Stage::ALL {
            let (a, b) = s.span();
            assert_eq!(a, end, "{s:?}");
            assert!(b >= a, "{s:?}");
            end = b;
        }
        assert_eq!(end, 1.0);
    }

    #[test]
    fn stages_and_units_move_the_fraction_monotonically_to_one() {
        let p = Progress::new();
        assert_eq!(p.fraction(), 0.0);
        let mut last = 0.0;
        for s in &Stage::ALL[1..7] {
            p.begin(*s, 10);
            for _ in 0..12 {
                p.advance(1);
                assert!(p.fraction() >= last);
                last = p.fraction();
            }
            // Clamped to the stage's end, not beyond.
            assert_eq!(p.fraction(), s.span().1, "{s:?}");
        }
        // An earlier stage never lowers the fraction nor changes the name.
        p.begin(Stage::Prepare, 1);
        p.advance(1);
        assert_eq!((p.stage(), p.fraction()), (Stage::Post, last));
        p.finish();
        assert_eq!((p.stage(), p.fraction()), (Stage::Done, 1.0));
    }

    #[test]
    fn a_stage_without_units_stays_at_its_start() {
        let p = Progress::new();
        p.begin(Stage::Vertex, 0);
        p.advance(5);
        assert_eq!(p.fraction(), Stage::Vertex.span().0);
    }

    #[test]
    fn callbacks_from_several_threads_see_increasing_states() {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let log = Arc::clone(&seen);
        let p = Progress::with_callback(move |r| {
            log.lock()
                .unwrap()
                .push((r.stage, r.percent(), std::thread::current().id()));
        });
        p.begin(Stage::RasterShade, 4000);
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| {
                    for _ in 0..1000 {
                        p.advance(1);
                    }
                });
            }
        });
        assert_eq!(p.fraction(), Stage::RasterShade.span().1);
        p.finish();
        let seen = seen.lock().unwrap();
        let states: Vec<(Stage, u32)> = seen.iter().map(|&(s, pc, _)| (s, pc)).collect();
        assert!(
            states.windows(2).all(|w| w[0] < w[1]),
            "callbacks out of order: {states:?}"
        );
        assert_eq!(states.first(), Some(&(Stage::RasterShade, 25)));
        assert_eq!(states.last(), Some(&(Stage::Done, 100)));
        // The span's last whole percent is reported (by whichever thread reached it).
        assert!(states.contains(&(Stage::RasterShade, 95)), "{states:?}");
        assert!(states.len() > 10, "too few reports: {states:?}");
    }

    #[test]
    fn counted_stage_counts_setup_then_rows() {
        struct Nothing;
        impl nyquist_raster::FragmentStage for Nothing {
            type Triangle = ();
            type Pixel = ();
            fn setup_triangle(&self, _: u32, _: &nyquist_raster::TriangleSetup) {}
            fn shade_row(&self, _: &nyquist_raster::ShadeRow<'_, ()>, _: &mut [()]) {}
        }
        use nyquist_raster::{
            RasterState, Rasterizer, SampleCount, VisibilityBuffer, WindowVertex,
        };
        let p = Progress::new();
        let stage = Counted::new(&Nothing, Some(&p), 1, 40);
        let mut raster = Rasterizer::new(2).unwrap();
        let mut vis = VisibilityBuffer::new(4, 40, SampleCount::X1).unwrap();
        let v = [
            WindowVertex::new(0.0, 0.0, 0.5, 1.0),
            WindowVertex::new(4.0, 0.0, 0.5, 1.0),
            WindowVertex::new(0.0, 40.0, 0.5, 1.0),
        ];
        let mut out = vec![(); 4 * 40];
        let state = RasterState::default();
        raster.render(
            &mut vis,
            &v,
            &[[0, 1, 2]],
            &state,
            1.0,
            &stage,
            &mut Vec::new(),
            &mut out,
        );
        // Forty rows over (probably) both threads, each counted once: the stage's end exactly.
        assert_eq!(p.stage(), Stage::RasterShade);
        assert_eq!(p.fraction(), Stage::RasterShade.span().1);
        assert_eq!(
            stage.set_up.load(Ordering::Relaxed),
            u64::from(SETUP_STRIDE)
        );
    }
}
