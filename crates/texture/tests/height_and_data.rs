//! Height maps, and the course's real files when ../shared/data is present (skipped otherwise).

use nyquist_texture::glam::Vec4;
use nyquist_texture::{HeightMap, HeightSource, Image2D, TexelFormat};
#[test]
fn height_map_is_v_up_and_clamped() {
    // Row 0 (the top of the picture, v = 1) is 1.0, the bottom row 0.0.
    let img = Image2D::from_fn(4, 2, TexelFormat::R8, |_, y| {
        Vec4::splat(if y == 0 { 1.0 } else { 0.0 })
    })
    .unwrap();
    let h = HeightMap::from_image(&img, HeightSource::Red);
    assert_eq!(h.h_nearest(0.5, 0.9), 1.0);
    assert_eq!(h.h_nearest(0.5, 0.1), 0.0);
    assert_eq!(h.h(0.5, 0.5), 0.5);
    // Clamped, not wrapped: past the top edge still reads the top row.
    assert_eq!(h.h(0.5, 1.4), 1.0);
    let (du, dv) = h.differences(0.5, 0.5);
    assert_eq!(du, 0.0);
    assert!(dv > 0.0);
    let lum = HeightMap::from_image(&img, HeightSource::Luminance);
    assert!((lum.h(0.1, 0.9) - 1.0).abs() < 1e-5);
}

#[cfg(feature = "image")]
mod course_files {
    use super::*;
    use nyquist_texture::glam::Vec2;
    use nyquist_texture::{ColorSpace, Sampler, Texture2D};
    use std::path::Path;

    fn data(path: &str) -> Option<std::path::PathBuf> {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/data")
            .join(path);
        if p.exists() {
            Some(p)
        } else {
            eprintln!(
                "skipping: {} not found (the shared data folder is absent)",
                p.display()
            );
            None
        }
    }

    #[test]
    fn course_files_load_when_present() {
        if let Some(hmap) = data("games101_a3/spot/hmap.jpg") {
            let h = HeightMap::load(&hmap, HeightSource::CourseRgbLength).unwrap();
            assert!(h.width() > 0 && h.height() > 0);
            let max = 255.0 * 3f32.sqrt() + 1e-3;
            for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7)] {
                let x = h.h(u, v);
                assert!((0.0..=max).contains(&x), "h({u}, {v}) = {x}");
            }
        }
        if let Some(tex) = data("games101_a3/spot/spot_texture.png") {
            let t = Texture2D::load(&tex, ColorSpace::Srgb).unwrap();
            let c = t.sample(
                &Sampler::trilinear(),
                Vec2::new(0.5, 0.5),
                Default::default(),
            );
            assert!(c.is_finite() && c.max_element() <= 1.0);
        }
    }
}
