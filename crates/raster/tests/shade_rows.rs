//! `Rasterizer::shade_rows` (a separate shading pass) sees exactly what the fused band job of
//! `Rasterizer::render` saw: the same ids, rows and per-triangle records, across several bands;
//! and `Rasterizer::render_transient` (per-thread scratch bands) shades the same pixels.

use nyquist_raster::*;

/// Writes, per pixel, the sum over samples of (id + 1) plus the row index, and checks that the
/// per-triangle record matches the id.
struct Probe;

impl FragmentStage for Probe {
    type Triangle = u32;
    type Pixel = u64;
    fn setup_triangle(&self, id: u32, _setup: &TriangleSetup) -> u32 {
        id * 7 + 1
    }
    fn shade_row(&self, row: &ShadeRow<'_, u32>, out: &mut [u64]) {
        for (x, p) in out.iter_mut().enumerate() {
            let mut sum = u64::from(row.y) << 32;
            for s in 0..row.samples().get() {
                let id = row.id(x, s);
                if id != NO_TRIANGLE {
                    assert_eq!(*row.triangle(id), id * 7 + 1);
                    sum += u64::from(id) + 1;
                }
            }
            *p = sum;
        }
    }
}

#[test]
fn separate_pass_equals_fused_pass() {
    let (w, h) = (37u32, 101u32);
    let v = [
        WindowVertex::new(-3.0, -2.0, 0.3, 1.0),
        WindowVertex::new(40.0, 5.5, 0.6, 0.5),
        WindowVertex::new(10.25, 104.0, 0.2, 2.0),
        WindowVertex::new(33.0, 90.0, 0.1, 1.0),
    ];
    let tris = [[0, 1, 2], [1, 3, 2]];
    for samples in [SampleCount::X1, SampleCount::X4] {
        let mut r = Rasterizer::new(2).unwrap();
        let mut vis = VisibilityBuffer::new(w, h, samples).unwrap();
        let mut varyings = Vec::new();
        let mut fused = vec![0u64; (w * h) as usize];
        let state = RasterState::default();
        r.render(
            &mut vis,
            &v,
            &tris,
            &state,
            1.0,
            &Probe,
            &mut varyings,
            &mut fused,
        );
        let mut separate = vec![0u64; (w * h) as usize];
        r.shade_rows(&vis, &Probe, &varyings, &mut separate);
        assert_eq!(fused, separate, "{samples:?}");
        assert!(
            fused.iter().any(|&p| p & 0xffff_ffff != 0),
            "something was covered"
        );
        assert_eq!(fused[(w * (h - 1)) as usize] >> 32, u64::from(h - 1));

        // Twice, so that the second frame reuses scratch bands the first one left dirty.
        for threads in [1, 2] {
            let mut r = Rasterizer::new(threads).unwrap();
            for frame in 0..2 {
                let mut transient = vec![0u64; (w * h) as usize];
                let stats = r
                    .render_transient(
                        w,
                        h,
                        samples,
                        &v,
                        &tris,
                        &state,
                        1.0,
                        &Probe,
                        &mut varyings,
                        &mut transient,
                    )
                    .unwrap();
                assert_eq!(stats.rasterized, 2);
                assert_eq!(
                    fused, transient,
                    "{samples:?} {threads} threads, frame {frame}"
                );
            }
        }
    }
}

#[test]
fn transient_frames_reject_bad_sizes() {
    let mut r = Rasterizer::new(1).unwrap();
    let state = RasterState::default();
    for (w, h) in [(0, 4), (4, 0), (MAX_TARGET_SIZE + 1, 4)] {
        let err = r
            .render_transient(
                w,
                h,
                SampleCount::X1,
                &[],
                &[],
                &state,
                1.0,
                &Probe,
                &mut Vec::new(),
                &mut [],
            )
            .unwrap_err();
        assert!(err.to_string().contains(&format!("{w}x{h}")), "{err}");
    }
}

/// A frame larger than the caches is written with streaming stores from a staging row: every
/// pixel must still land in its place, at 1 and 2 threads, and equal the scalar coverage test.
#[test]
fn large_frames_streamed_out_hold_every_pixel() {
    let (w, h) = (700u32, 400u32); // 2.2 MB of u64 pixels
    let v = [
        WindowVertex::new(-3.0, -2.0, 0.3, 1.0),
        WindowVertex::new(690.5, 5.5, 0.6, 0.5),
        WindowVertex::new(10.25, 395.0, 0.2, 2.0),
        WindowVertex::new(650.0, 380.75, 0.1, 1.0),
    ];
    let tris = [[0, 1, 2], [1, 3, 2]];
    for threads in [1, 2] {
        let mut r = Rasterizer::new(threads).unwrap();
        let out = scratch(&mut r, w, h, SampleCount::X1, &(v.to_vec(), tris.to_vec()));
        for y in 0..h {
            for x in 0..w {
                let mut want = u64::from(y) << 32;
                for id in 0..2u32 {
                    if r.setup(id)
                        .covers_sample(x as i32, y as i32, 0, SampleCount::X1)
                    {
                        want += u64::from(id) + 1;
                    }
                }
                let got = out[(y * w + x) as usize];
                assert_eq!(got, want, "pixel ({x}, {y}), {threads} threads");
            }
        }
    }
}

/// `Probe`'s pixels of the triangles `t` over `v`, drawn into a fresh, cleared visibility
/// buffer of `w x h` pixels.
fn cleared(
    w: u32,
    h: u32,
    samples: SampleCount,
    (v, t): &(Vec<WindowVertex>, Vec<[u32; 3]>),
) -> Vec<u64> {
    let mut out = vec![0u64; (w * h) as usize];
    let mut vis = VisibilityBuffer::new(w, h, samples).unwrap();
    let state = RasterState::default();
    Rasterizer::new(1).unwrap().render(
        &mut vis,
        v,
        t,
        &state,
        1.0,
        &Probe,
        &mut Vec::new(),
        &mut out,
    );
    out
}

/// `Probe`'s pixels of the same draw through `r`'s scratch bands, into pixels that start as
/// `u64::MAX` (so a pixel the draw never writes shows).
fn scratch(
    r: &mut Rasterizer,
    w: u32,
    h: u32,
    samples: SampleCount,
    (v, t): &(Vec<WindowVertex>, Vec<[u32; 3]>),
) -> Vec<u64> {
    let mut out = vec![u64::MAX; (w * h) as usize];
    let state = RasterState::default();
    r.render_transient(
        w,
        h,
        samples,
        v,
        t,
        &state,
        1.0,
        &Probe,
        &mut Vec::new(),
        &mut out,
    )
    .unwrap();
    out
}

/// A scratch band clears its depth only in the columns its triangles' boxes reach. Frames of
/// small far triangles scattered over the frame (in several setup chunks) drawn right after
/// frames of near ones, which leave nearer depths everywhere in the scratch bands, must equal
/// the same frames drawn into a cleared visibility buffer.
#[test]
fn scratch_depth_left_by_an_earlier_frame_never_shows() {
    let (w, h) = (300u32, 200u32);
    let mut seed = 0x1234_5678u32;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed as f32 / u32::MAX as f32
    };
    let mut scatter = |count: usize, z: f32| {
        let mut v = Vec::new();
        let mut t = Vec::new();
        for i in 0..count as u32 {
            let (x, y, r) = (
                next() * 320.0 - 10.0,
                next() * 220.0 - 10.0,
                1.0 + next() * 12.0,
            );
            let z = z + next() * 0.05;
            v.push(WindowVertex::new(x, y, z, 1.0));
            v.push(WindowVertex::new(x + r, y + 0.3 * r, z, 1.0));
            v.push(WindowVertex::new(x + 0.2 * r, y + r, z, 1.0));
            t.push([3 * i, 3 * i + 1, 3 * i + 2]);
        }
        (v, t)
    };
    let near = scatter(3000, 0.05);
    let far = scatter(2500, 0.9);
    for samples in [SampleCount::X1, SampleCount::X4] {
        let want = cleared(w, h, samples, &far);
        assert!(want.iter().filter(|&&p| p & 0xffff_ffff != 0).count() > 10_000);
        for threads in [1, 2] {
            let mut r = Rasterizer::new(threads).unwrap();
            for frame in [&near, &far, &near, &far] {
                let got = scratch(&mut r, w, h, samples, frame);
                if frame.1.len() == far.1.len() {
                    assert_eq!(got, want, "{samples:?}, {threads} threads");
                }
            }
        }
    }
}

/// A scratch band clears only the ids that the last band drawn in it wrote: frames that cover
/// the whole width, then only a strip at one side, then the other, in any order and with a
/// shorter last band, each equal to the same frame drawn into a cleared visibility buffer.
#[test]
fn scratch_ids_of_wider_bands_never_show_in_narrower_ones() {
    let (w, h) = (203u32, 150u32);
    let quad = |x0: f32, x1: f32, z: f32| {
        let v = vec![
            WindowVertex::new(x0, -1.0, z, 1.0),
            WindowVertex::new(x1, -1.0, z, 1.0),
            WindowVertex::new(x1, h as f32 + 1.0, z, 1.0),
            WindowVertex::new(x0, h as f32 + 1.0, z, 1.0),
        ];
        (v, vec![[0, 1, 2], [0, 2, 3]])
    };
    let frames = [
        quad(-5.0, 210.0, 0.5),
        quad(3.5, 20.25, 0.7),
        quad(180.0, 199.5, 0.2),
        quad(-5.0, 210.0, 0.9),
        quad(90.0, 91.5, 0.4),
        (Vec::new(), Vec::new()),
        quad(3.5, 20.25, 0.7),
    ];
    for samples in [SampleCount::X1, SampleCount::X4] {
        for threads in [1, 2] {
            let mut r = Rasterizer::new(threads).unwrap();
            for (i, frame) in frames.iter().enumerate() {
                let want = cleared(w, h, samples, frame);
                let got = scratch(&mut r, w, h, samples, frame);
                assert_eq!(got, want, "frame {i}, {samples:?}, {threads} threads");
            }
        }
    }
}

/// Writes 1 + the first sample's triangle where a triangle covers it and 0 elsewhere, and says
/// so with `background` (or not, `fill` false): bands without triangles are filled, not shaded.
struct Plain {
    fill: bool,
}

impl FragmentStage for Plain {
    type Triangle = ();
    type Pixel = u32;
    fn setup_triangle(&self, _id: u32, _setup: &TriangleSetup) {}
    fn shade_row(&self, row: &ShadeRow<'_, ()>, out: &mut [u32]) {
        for (x, p) in out.iter_mut().enumerate() {
            let id = row.id(x, 0);
            *p = if id == NO_TRIANGLE { 0 } else { id + 1 };
        }
    }
    fn background(&self) -> Option<u32> {
        self.fill.then_some(0)
    }
}

/// A stage's background fills the bands no triangle reaches: the same pixels as shading them,
/// in small frames and in streamed ones, with a frame of only empty bands and one of some.
#[test]
fn bands_without_triangles_take_the_background() {
    for (w, h) in [(40u32, 150u32), (1100, 700)] {
        let strip = [
            WindowVertex::new(0.0, 50.0, 0.5, 1.0),
            WindowVertex::new(w as f32, 52.0, 0.5, 1.0),
            WindowVertex::new(3.0, 90.0, 0.5, 1.0),
        ];
        for tris in [&[][..], &[[0u32, 1, 2]][..]] {
            for samples in [SampleCount::X1, SampleCount::X4] {
                let mut frames = Vec::new();
                for fill in [false, true] {
                    let mut out = vec![7u32; (w * h) as usize];
                    let state = RasterState::default();
                    let stage = Plain { fill };
                    Rasterizer::new(2)
                        .unwrap()
                        .render_transient(
                            w,
                            h,
                            samples,
                            &strip,
                            tris,
                            &state,
                            1.0,
                            &stage,
                            &mut Vec::new(),
                            &mut out,
                        )
                        .unwrap();
                    frames.push(out);
                }
                assert_eq!(
                    frames[0],
                    frames[1],
                    "{w}x{h} {samples:?} {} triangles",
                    tris.len()
                );
                assert!(frames[1].iter().all(|&p| p < 7));
                assert_eq!(frames[1].contains(&1), !tris.is_empty());
            }
        }
    }
}
