//! A textured floor quad seen at a grazing angle: perspective-correct uv and window-linear depth
//! against the analytic answer from ray casting, and the affine (screen-linear) uv that the notes
//! warn about, which is far off.

use nyquist_geometry::barycentric::barycentric_area_f64;
use nyquist_geometry::interpolate::{
    interpolate, interpolate_perspective, perspective_weights, window_depth,
};
use nyquist_geometry::triangle::inside_f64;
use nyquist_math::glam::{DVec2, Mat4, Vec2, Vec3, Vec4};

const SIZE: f64 = 256.0;
const NEAR: f32 = 0.1;
const FAR: f32 = 100.0;

/// Right-handed perspective, fov 90 degrees, aspect 1, depth in [0, w] (near -> 0).
fn projection() -> Mat4 {
    let r = FAR / (NEAR - FAR);
    Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * NEAR, 0.0),
    )
}

/// The floor y = -1 from z = -1 to z = -50, x in [-1, 1]: u = (x + 1) / 2, v = (-z - 1) / 49.
fn floor() -> [(Vec3, Vec2); 4] {
    let uv = |p: Vec3| Vec2::new((p.x + 1.0) / 2.0, (-p.z - 1.0) / 49.0);
    [
        Vec3::new(-1.0, -1.0, -1.0),
        Vec3::new(1.0, -1.0, -1.0),
        Vec3::new(1.0, -1.0, -50.0),
        Vec3::new(-1.0, -1.0, -50.0),
    ]
    .map(|p| (p, uv(p)))
}

/// The exact uv and NDC depth at a window position, by casting the ray through it.
fn analytic(window: DVec2) -> Option<(DVec2, f64)> {
    let ndc = DVec2::new(window.x / SIZE * 2.0 - 1.0, 1.0 - window.y / SIZE * 2.0);
    let dir = ndc.extend(-1.0); // tan(45 degrees) = 1
    if dir.y >= 0.0 {
        return None;
    }
    let p = dir * (-1.0 / dir.y);
    let uv = DVec2::new((p.x + 1.0) / 2.0, (-p.z - 1.0) / 49.0);
    let (near, far) = (f64::from(NEAR), f64::from(FAR));
    let r = far / (near - far);
    let z_ndc = (r * p.z + r * near) / -p.z;
    Some((uv, z_ndc))
}

#[test]
fn grazing_floor_perspective_correct_uv_and_linear_depth_match_the_analytic_answer() {
    let proj = projection();
    let verts = floor();
    let clip: Vec<Vec4> = verts.iter().map(|(p, _)| proj * p.extend(1.0)).collect();
    let window: Vec<DVec2> = clip
        .iter()
        .map(|c| {
            DVec2::new(
                (f64::from(c.x / c.w) + 1.0) * SIZE / 2.0,
                (1.0 - f64::from(c.y / c.w)) * SIZE / 2.0,
            )
        })
        .collect();
    let (mut worst_perspective, mut worst_affine, mut worst_depth, mut worst_depth_perspective) =
        (0f64, 0f64, 0f64, 0f64);
    let mut samples = 0;
    for [i0, i1, i2] in [[0usize, 1, 2], [0, 2, 3]] {
        let tri_window = [window[i0], window[i1], window[i2]];
        let w = [clip[i0].w, clip[i1].w, clip[i2].w];
        let uvs = [verts[i0].1, verts[i1].1, verts[i2].1];
        let z_ndc = [
            clip[i0].z / clip[i0].w,
            clip[i1].z / clip[i1].w,
            clip[i2].z / clip[i2].w,
        ];
        for j in 0..SIZE as i32 {
            for i in 0..SIZE as i32 {
                let s = DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5);
                if !inside_f64(tri_window, s) {
                    continue;
                }
                let Some((uv_exact, z_exact)) = analytic(s) else {
                    continue;
                };
                let bary = barycentric_area_f64(tri_window, s).unwrap().as_vec3();
                let uv = interpolate_perspective(bary, w, uvs).unwrap();
                let affine = interpolate(bary, uvs);
                let depth = window_depth(bary, z_ndc);
                let depth_wrong = interpolate(perspective_weights(bary, w).unwrap(), z_ndc);
                worst_perspective =
                    worst_perspective.max((uv.as_dvec2() - uv_exact).abs().max_element());
                worst_affine = worst_affine.max((affine.as_dvec2() - uv_exact).abs().max_element());
                worst_depth = worst_depth.max((f64::from(depth) - z_exact).abs());
                worst_depth_perspective =
                    worst_depth_perspective.max((f64::from(depth_wrong) - z_exact).abs());
                samples += 1;
            }
        }
    }
    println!(
        "{samples} samples: uv error perspective-correct {worst_perspective:.2e}, affine {worst_affine:.2e}; \
         depth error window-linear {worst_depth:.2e}, perspective-interpolated {worst_depth_perspective:.2e}"
    );
    assert!(
        samples > 10_000,
        "the floor covers the lower half of the image"
    );
    assert!(
        worst_perspective < 1e-6,
        "perspective-correct uv off by {worst_perspective}"
    );
    assert!(
        worst_affine > 0.1,
        "affine uv should be visibly wrong at a grazing angle: {worst_affine}"
    );
    assert!(
        worst_depth < 1e-6,
        "window-linear depth off by {worst_depth}"
    );
    assert!(
        worst_depth_perspective > 100.0 * worst_depth,
        "depth is affine on screen, not in 3D"
    );
}
