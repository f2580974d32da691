//! The reference and the scenes: sanity of the ground truth, and the ordering of filters that
//! the speed-against-error table shows (on small frames, so the test stays fast).

use nyquist_texture::reference::{Scene, error_stats};
use nyquist_texture::{Sampler, glam::Vec4};

#[test]
fn better_filters_are_closer_to_the_reference_on_the_plane() {
    let scene = Scene::plane_checkerboard(48, 36);
    let reference = scene.reference();
    let rmse = |s: &Sampler| error_stats(&scene.render(s), &reference).rmse;
    let (near, bil, tri, aniso) = (
        rmse(&Sampler::nearest()),
        rmse(&Sampler::bilinear()),
        rmse(&Sampler::trilinear()),
        rmse(&Sampler::anisotropic(16.0)),
    );
    assert!(
        tri < 0.6 * bil && tri < near,
        "trilinear {tri}, bilinear {bil}, nearest {near}"
    );
    assert!(aniso < 0.5 * tri, "anisotropic 16 {aniso}, trilinear {tri}");
    // The near rows (magnified) agree with bilinear closely: the reference is a box of the
    // bilinear reconstruction, which at magnification is nearly the centre value.
    let bilinear = scene.render(&Sampler::bilinear());
    let last_row = (35 * 48) as usize..(36 * 48) as usize;
    let e = error_stats(&bilinear[last_row.clone()], &reference[last_row]);
    assert!(e.rmse < 0.05, "magnified rows: {e:?}");
}

#[test]
fn reference_of_the_zone_plate_is_a_proper_average() {
    let scene = Scene::zone_plate(24, 24);
    let reference = scene.reference();
    // Averages of values in [0, 1] stay in [0, 1], and the grey level is near the mean 0.5.
    assert!(
        reference
            .iter()
            .all(|c| (0.0..=1.0).contains(&c.x) && c.w == 1.0)
    );
    let mean = reference.iter().map(|c| c.x).sum::<f32>() / reference.len() as f32;
    assert!((mean - 0.5).abs() < 0.1, "{mean}");
    let e = error_stats(&reference, &reference);
    assert_eq!(e.rmse, 0.0);
    assert!(error_stats(&[Vec4::ONE], &[Vec4::ZERO]).max == 1.0);
}
