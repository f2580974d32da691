//! TAA through the renderer: camera motion vectors against their closed form, convergence to
//! the supersampled frame on a still camera, and the ghost that neighbourhood clamping bounds
//! when the camera moves past an occluder.

use nyquist_geometry::Mesh;
use nyquist_math::glam::{Affine3A, Vec3};
use nyquist_raster::reference::FlatScene;
use nyquist_render::flat::{flat_camera, scene_from_flat};
use nyquist_render::reference::{rgb_error, supersampled};
use nyquist_render::taa::{HistoryRule, HistorySampling, TemporalAa, camera_motion};
use nyquist_render::{Camera, Material, RenderError, RenderSettings, Renderer, Scene, Shader};
use std::sync::Arc;

fn settings(w: u32, h: u32) -> RenderSettings {
    RenderSettings {
        shader: Shader::Unlit,
        threads: 1,
        ..RenderSettings::new(w, h)
    }
}

fn moved(c: &Camera, d: Vec3) -> Camera {
    Camera {
        eye: c.eye + d,
        target: c.target + d,
        ..*c
    }
}

#[test]
fn camera_motion_of_a_plane_is_the_closed_form() {
    // The flat camera sees z = 0 at distance 1 with a 90 degree field of view: moving the
    // camera by d along x or y moves the image by d H / 2 pixels the other way (y down).
    let flat = FlatScene::checkerboard(40, 30, 5.0, 0.3);
    let mut scene = scene_from_flat(&flat).unwrap();
    let mut r = Renderer::new(1).unwrap();
    let c0 = flat_camera();
    for jitter in [[0.0, 0.0], [0.3, -0.2]] {
        let s = RenderSettings {
            jitter,
            depth_image: true,
            ..settings(40, 30)
        };
        for (d, expected) in [
            (Vec3::new(0.05, 0.0, 0.0), [-0.75f32, 0.0]),
            (Vec3::new(0.0, -0.1, 0.0), [0.0, -1.5]),
        ] {
            scene.camera = moved(&c0, d);
            let frame = r.render(&scene, &s).unwrap();
            let m = camera_motion(&frame.depth, &s, &scene.camera, &c0).unwrap();
            for v in &m {
                assert!(
                    (v[0] - expected[0]).abs() < 1e-3 && (v[1] - expected[1]).abs() < 1e-3,
                    "jitter {jitter:?}, d {d}: {v:?} vs {expected:?}"
                );
            }
        }
    }
    assert!(matches!(
        camera_motion(&[0.5; 3], &settings(40, 30), &c0, &c0),
        Err(RenderError::Size { .. })
    ));
}

#[test]
fn still_camera_converges_towards_the_supersampled_frame() {
    let flat = FlatScene::checkerboard(48, 32, 4.3, 0.37);
    let scene = scene_from_flat(&flat).unwrap();
    let base = settings(48, 32);
    let mut r = Renderer::new(1).unwrap();
    let reference = supersampled(&mut r, &scene, &base, 2).unwrap();
    let one = rgb_error(&r.render(&scene, &base).unwrap().pixels, &reference, None);
    for sampling in [HistorySampling::Bilinear, HistorySampling::CatmullRom] {
        let mut taa = TemporalAa::new(0.1, 8, HistoryRule::Clamp).with_sampling(sampling);
        let mut errors = Vec::new();
        for _ in 0..24 {
            let s = taa.next_settings(&base);
            let frame = r.render(&scene, &s).unwrap();
            let out = taa.accumulate(&frame, &scene.camera, &s).unwrap();
            // A still camera uncovers nothing after the first frame.
            if taa.frames() > 1 {
                assert!(out.disoccluded.iter().all(|&d| !d));
            }
            errors.push(rgb_error(&out.image, &reference, None).rmse);
        }
        let last = errors[errors.len() - 1];
        assert!(
            last < 0.6 * one.rmse,
            "{sampling:?}: TAA {errors:?}, 1x {one:?}"
        );
    }
}

/// A dark checkerboard on z = 0 with a white square at z = 0.5 in front of it.
fn occluder_scene() -> Scene {
    let flat = FlatScene::checkerboard(64, 40, 6.0, 0.2);
    let mut flat = flat;
    flat.values.iter_mut().for_each(|v| *v = 0.1 + 0.2 * *v);
    let mut scene = scene_from_flat(&flat).unwrap();
    let white = scene.add_material(Material::diffuse("white", Vec3::ONE));
    let quad = Mesh::new(
        vec![
            Vec3::new(-0.3, -0.25, 0.5),
            Vec3::new(0.3, -0.25, 0.5),
            Vec3::new(0.3, 0.25, 0.5),
            Vec3::new(-0.3, 0.25, 0.5),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    scene.add_object(Arc::new(quad), Affine3A::IDENTITY, white);
    scene
}

#[test]
fn clamping_bounds_the_ghost_of_a_moving_occluder() {
    let mut scene = occluder_scene();
    let base = settings(64, 40);
    let c0 = scene.camera;
    let mut r = Renderer::new(1).unwrap();
    let rules = [
        HistoryRule::Blend,
        HistoryRule::Clamp,
        HistoryRule::ClampAndReject,
    ];
    let mut taa: Vec<TemporalAa> = rules
        .iter()
        .map(|&rule| TemporalAa::new(0.1, 8, rule))
        .collect();
    let mut trail_error = [0.0f64; 3];
    let mut uncovered = 0;
    for f in 0..16 {
        // Still for 4 frames, then sideways by 0.1 a frame: the square (at distance 0.5)
        // moves 4 px a frame on screen, the board (distance 1) 2 px, so the board is uncovered
        // by 2 px a frame (the disocclusion test sees bands wider than about 1.5 px).
        scene.camera = moved(&c0, Vec3::new(0.1 * f.max(4) as f32 - 0.4, 0.0, 0.0));
        let reference = supersampled(&mut r, &scene, &base, 2).unwrap();
        let mut trail = None;
        for (i, t) in taa.iter_mut().enumerate() {
            let s = t.next_settings(&base);
            let frame = r.render(&scene, &s).unwrap();
            let out = t.accumulate(&frame, &scene.camera, &s).unwrap();
            let mask: Vec<bool> = out.since_disocclusion.iter().map(|&a| a < 8).collect();
            if f >= 8 {
                trail_error[i] += rgb_error(&out.image, &reference, Some(&mask)).rmse;
            }
            if i == 1 {
                uncovered += out.disoccluded.iter().filter(|&&d| d).count() * usize::from(f > 0);
                trail = Some(mask);
            }
        }
        if f >= 8 {
            assert!(trail.unwrap().iter().any(|&t| t), "frame {f}: no trail");
        }
    }
    assert!(uncovered > 0);
    // The white square's ghost over the dark board: clamping cuts it by at least a third,
    // rejecting the history where the depth says it was hidden cuts it further.
    let [blend, clamp, reject] = trail_error;
    println!(
        "trail RMSE summed over frames 8-15: blend {blend:.3}, clamp {clamp:.3}, clamp+reject {reject:.3}"
    );
    assert!(clamp < 0.67 * blend, "blend {blend}, clamp {clamp}");
    assert!(reject < clamp, "clamp {clamp}, clamp+reject {reject}");
}

#[test]
fn accumulate_rejects_frames_of_another_size() {
    let flat = FlatScene::fan(16, 12, 8);
    let scene = scene_from_flat(&flat).unwrap();
    let mut r = Renderer::new(1).unwrap();
    let mut taa = TemporalAa::new(0.1, 8, HistoryRule::Clamp);
    let s = taa.next_settings(&settings(16, 12));
    let frame = r.render(&scene, &s).unwrap();
    let wrong = RenderSettings { width: 8, ..s };
    assert!(matches!(
        taa.accumulate(&frame, &scene.camera, &wrong),
        Err(RenderError::Size { .. })
    ));
    // A frame of a new size starts the history over.
    assert_eq!(
        taa.accumulate(&frame, &scene.camera, &s).unwrap().image,
        frame.pixels
    );
}

#[test]
fn tiny_frames_never_read_outside() {
    // 1 x 1, 1 x N and N x 1 frames through a moving camera: every history read is clamped
    // or reported as missing, nothing panics, values stay finite.
    let flat = FlatScene::fan(9, 7, 6);
    let mut scene = scene_from_flat(&flat).unwrap();
    let c0 = scene.camera;
    let mut r = Renderer::new(1).unwrap();
    for (w, h) in [(1, 1), (1, 5), (6, 1)] {
        for sampling in [HistorySampling::Bilinear, HistorySampling::CatmullRom] {
            let mut taa =
                TemporalAa::new(0.1, 8, HistoryRule::ClampAndReject).with_sampling(sampling);
            for f in 0..6 {
                scene.camera = moved(&c0, Vec3::new(0.3 * f as f32, -0.2 * f as f32, 0.0));
                let s = taa.next_settings(&settings(w, h));
                let frame = r.render(&scene, &s).unwrap();
                let out = taa.accumulate(&frame, &scene.camera, &s).unwrap();
                assert_eq!(out.image.len(), (w * h) as usize);
                assert!(out.image.iter().flatten().all(|v| v.is_finite()));
            }
        }
    }
}
