//! Each of the rasterizer's resolves against the exact area coverage
//! ([`nyquist_raster::reference`]) on three edge-heavy scenes, held to error bounds. Their time
//! is the `aa_modes` group of `benches/raster.rs` (timing never goes in a test); speed against
//! error through the renderer is `nyquist report --only antialiasing`.
//!
//! `cargo test -p nyquist-raster --test raster speed_vs_error -- --nocapture` prints the errors.

use nyquist_raster::reference::{FlatScene, ImageError};
use nyquist_raster::resolve::{ResolveFilter, resolve, shade_ssaa};
use nyquist_raster::*;

/// The scenes of the table, 128 x 128.
fn scenes() -> Vec<(&'static str, FlatScene)> {
    vec![
        ("slivers", FlatScene::slivers(128, 128, 40)),
        ("fan", FlatScene::fan(128, 128, 64)),
        ("checkerboard", FlatScene::checkerboard(128, 128, 5.3, 0.37)),
    ]
}

/// Render `scene` with `n` samples, flat colours, resolved by `filter`: the grey levels.
fn render(scene: &FlatScene, n: SampleCount, filter: ResolveFilter) -> Vec<f32> {
    let mut r = Rasterizer::new(1).unwrap();
    let mut vis = VisibilityBuffer::new(scene.width, scene.height, n).unwrap();
    r.draw(
        &mut vis,
        &scene.vertices,
        &scene.triangles,
        &RasterState::default(),
    );
    let bg = scene.background;
    let shaded = shade_ssaa(&vis, [bg; 3], |id, _, _| [scene.values[id as usize]; 3]);
    resolve(&shaded.image, filter)
        .iter()
        .map(|p| p[0])
        .collect()
}

/// The modes of the table: sample count and resolve filter.
fn modes() -> Vec<(SampleCount, ResolveFilter)> {
    let mut m: Vec<_> = [1, 2, 4, 8, 16]
        .map(|n| (SampleCount::new(n).unwrap(), ResolveFilter::Box))
        .to_vec();
    for filter in [ResolveFilter::Tent, ResolveFilter::MitchellNetravali] {
        m.push((SampleCount::X4, filter));
        m.push((SampleCount::X16, filter));
    }
    m
}

#[test]
fn error_against_exact_coverage() {
    println!("| scene | mode | RMSE | PSNR (dB) | max error |");
    println!("|---|---|---|---|---|");
    for (name, scene) in scenes() {
        let exact = scene.exact_image();
        let mut box_rmse = Vec::new();
        for (n, filter) in modes() {
            let e = ImageError::measure(&render(&scene, n, filter), &exact);
            println!(
                "| {name} | {}x {filter:?} | {:.4} | {:.1} | {:.3} |",
                n.get(),
                e.rmse,
                e.psnr,
                e.max
            );
            if filter == ResolveFilter::Box {
                box_rmse.push(e);
            }
        }
        // More samples, less error: each doubling of the box's samples lowers the RMSE, and 16x
        // is at least three times better than 1x.
        for pair in box_rmse.windows(2) {
            assert!(pair[1].rmse < pair[0].rmse, "{name}: {box_rmse:?}");
        }
        assert!(
            box_rmse[4].rmse * 3.0 < box_rmse[0].rmse,
            "{name}: {box_rmse:?}"
        );
        // The box error per pixel is a multiple of 1/n up to snapping: 16x stays under
        // 1/16 + the snapping slack wherever a pixel holds one edge; slivers and the fan's
        // centre hold many, so bound those loosely.
        assert!(box_rmse[4].max < 0.35, "{name}: {:?}", box_rmse[4]);
    }
}

/// The reference itself: a pixel-aligned checkerboard has an exact image of zeros and ones,
/// which 1x renders exactly.
#[test]
fn aligned_scene_is_exact_at_1x() {
    let scene = FlatScene::checkerboard(32, 32, 4.0, 0.0);
    let exact = scene.exact_image();
    let e = ImageError::measure(&render(&scene, SampleCount::X1, ResolveFilter::Box), &exact);
    assert!(e.max < 1e-9, "{e:?}");
}
