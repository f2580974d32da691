//! The thread count does not change a single bit of the image: bands are owned by one thread at
//! a time and every per-pixel result depends only on that pixel's samples.

use nyquist::render::{Antialias, RenderSettings, Renderer, default_scene};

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
