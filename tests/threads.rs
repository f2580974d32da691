//! The thread count does not change a single bit of the image: bands are owned by one thread at
//! a time and every per-pixel result depends only on that pixel's samples. Nor does where the
//! threads come from: a pool of the renderer's own, a caller's shared pool, or rayon's global one.

use nyquist::raster::Rasterizer;
use nyquist::render::rayon::ThreadPoolBuilder;
use nyquist::render::{Antialias, RenderSettings, Renderer, default_scene};
use std::sync::Arc;

fn bits(threads: usize, settings: &RenderSettings) -> Vec<u32> {
    let scene = default_scene::scene().unwrap();
    let frame = Renderer::new(threads)
        .unwrap()
        .render(&scene, settings)
        .unwrap();
    frame.pixels.iter().flatten().map(|c| c.to_bits()).collect()
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    // Tall enough for several bands of rows.
    for settings in [
        RenderSettings::new(80, 100).with_samples(4).unwrap(),
        RenderSettings {
            antialias: Antialias::Ssaa,
            ..RenderSettings::new(48, 70).with_samples(2).unwrap()
        },
    ] {
        let one = bits(1, &settings);
        assert_eq!(one, bits(2, &settings), "{settings:?}");
        assert_eq!(one, bits(3, &settings), "{settings:?}");
    }
}

fn bits_on(renderer: &mut Renderer) -> Vec<u32> {
    let scene = default_scene::scene().unwrap();
    let settings = RenderSettings::new(64, 80).with_samples(4).unwrap();
    let frame = renderer.render(&scene, &settings).unwrap();
    frame.pixels.iter().flatten().map(|c| c.to_bits()).collect()
}

#[test]
fn a_caller_pool_and_the_global_pool_give_the_bits_of_an_own_pool() {
    let own = bits_on(&mut Renderer::new(2).unwrap());
    let pool = Arc::new(ThreadPoolBuilder::new().num_threads(3).build().unwrap());
    let mut shared = Renderer::with_pool(Arc::clone(&pool));
    assert_eq!(shared.threads(), 3);
    assert_eq!(own, bits_on(&mut shared));
    // Two renderers on one pool, the pool still the caller's afterwards.
    let mut second = Renderer::with_pool(Arc::clone(&pool));
    assert_eq!(own, bits_on(&mut second));
    drop((shared, second));
    assert_eq!(Arc::strong_count(&pool), 1);
    assert_eq!(own, bits_on(&mut Renderer::global()));
}

#[test]
fn the_work_runs_on_the_callers_threads() {
    let pool = Arc::new(
        ThreadPoolBuilder::new()
            .num_threads(2)
            .thread_name(|i| format!("caller-{i}"))
            .build()
            .unwrap(),
    );
    let name = Rasterizer::with_pool(Arc::clone(&pool))
        .install(|| std::thread::current().name().map(str::to_owned));
    assert!(
        name.as_deref().is_some_and(|n| n.starts_with("caller-")),
        "{name:?}"
    );
    // Made inside the caller's pool, the global renderer follows rayon and uses that pool.
    let (threads, name) = pool.install(|| {
        let r = Rasterizer::global();
        (
            r.threads(),
            r.install(|| std::thread::current().name().map(str::to_owned)),
        )
    });
    assert_eq!(threads, 2);
    assert!(
        name.as_deref().is_some_and(|n| n.starts_with("caller-")),
        "{name:?}"
    );
    // An own pool names its threads after the rasterizer.
    let name = Rasterizer::new(1)
        .unwrap()
        .install(|| std::thread::current().name().map(str::to_owned));
    assert_eq!(name.as_deref(), Some("nyquist-raster-0"));
}
