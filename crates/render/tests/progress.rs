//! The progress a render reports: monotone, in stage order, finished at 1, from the renderer's
//! threads, and without changing a pixel.

use nyquist_render::progress::{Progress, Report, Stage};
use nyquist_render::{RenderSettings, Renderer, default_scene};
use std::sync::{Arc, Mutex};

#[test]
fn a_render_reports_increasing_progress_up_to_one_without_changing_the_image() {
    let scene = default_scene::scene().unwrap();
    let settings = RenderSettings::new(96, 200).with_samples(4).unwrap();
    let mut renderer = Renderer::new(2).unwrap();
    let plain = renderer.render(&scene, &settings).unwrap();

    let seen: Arc<Mutex<Vec<Report>>> = Arc::default();
    let log = Arc::clone(&seen);
    let progress = Progress::with_callback(move |r| log.lock().unwrap().push(r));
    let observed = renderer
        .render_with_progress(&scene, &settings, &progress)
        .unwrap();
    assert_eq!(plain.pixels, observed.pixels, "progress changed the image");
    assert_eq!((progress.stage(), progress.fraction()), (Stage::Done, 1.0));

    let seen = seen.lock().unwrap();
    for w in seen.windows(2) {
        assert!(
            (w[0].stage, w[0].percent()) < (w[1].stage, w[1].percent())
                && w[0].fraction <= w[1].fraction,
            "not increasing: {:?} then {:?}",
            w[0],
            w[1]
        );
    }
    let stages: Vec<Stage> = seen.iter().map(|r| r.stage).collect();
    for s in [
        Stage::Prepare,
        Stage::Vertex,
        Stage::Clip,
        Stage::Setup,
        Stage::RasterShade,
        Stage::Done,
    ] {
        assert!(stages.contains(&s), "{s:?} never reported: {seen:?}");
    }
    // 200 rows over a span of 70 %: every few rows move it a whole percent.
    let rows = seen
        .iter()
        .filter(|r| r.stage == Stage::RasterShade)
        .count();
    assert!(rows > 50, "only {rows} reports while shading: {seen:?}");
    assert_eq!(seen.last().map(Report::percent), Some(100));
}

#[test]
fn progress_can_be_polled_from_another_thread_while_rendering() {
    let scene = default_scene::scene().unwrap();
    let settings = RenderSettings::new(64, 64);
    let mut renderer = Renderer::new(1).unwrap();
    let progress = Progress::new();
    let polled = std::thread::scope(|s| {
        let job = s.spawn(|| renderer.render_with_progress(&scene, &settings, &progress));
        let mut polled = vec![progress.fraction()];
        while !job.is_finished() {
            polled.push(progress.fraction());
            std::thread::yield_now();
        }
        job.join().unwrap().unwrap();
        polled.push(progress.fraction());
        polled
    });
    assert!(polled.windows(2).all(|w| w[0] <= w[1]), "{polled:?}");
    assert_eq!(polled.last(), Some(&1.0));
}
