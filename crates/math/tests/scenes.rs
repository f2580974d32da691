//! Reproduces the f32 matrices printed in `SCENES.md` section 2 (the peers' benchmark scenes)
//! from this crate's f64 constructors: built and multiplied in f64, rounded to f32 once.

use nyquist_math::glam::{DMat4, DVec3, Mat4};
use nyquist_math::{DepthConvention, affine3, perspective_fov_f64, try_look_at_f64};

/// `SCENES.md` section 2: rows of MVP for S1 (1920 x 1080) and S2 (640 x 480), and of M.
const S1_ROW0: [f32; 4] = [1.1208017, 0.0, -0.76678175, 0.0];
const S2_ROW0: [f32; 4] = [1.4944023, 0.0, -1.0223756, 0.0];
const MVP_ROWS_1_TO_3: [[f32; 4]; 3] = [
    [-0.46742716, 2.2678463, -0.68323636, 0.0],
    [-0.5314716, -0.3435843, -0.7768499, 2.5362177],
    [-0.53040975, -0.3428978, -0.77529776, 2.7309506],
];
const MODEL_ROWS: [[f32; 4]; 4] = [
    [0.8253356, 0.0, -0.5646425, 0.0],
    [-0.19361466, 0.9393727, -0.28300577, 0.0],
    [0.53040975, 0.3428978, 0.77529776, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// The scene's camera distance: the unit sphere spans 95 % of the frame height.
fn eye_distance(fovy: f64) -> f64 {
    1.0 / (0.95 * (fovy * 0.5).tan()).atan().sin()
}

fn scene_matrices(width: f64, height: f64) -> (Mat4, Mat4, DVec3) {
    let fovy = 45f64.to_radians();
    let eye = DVec3::new(0.0, 0.0, eye_distance(fovy));
    let model = affine3::rotation_x_f64(0.35) * affine3::rotation_y_f64(-0.6);
    let view = try_look_at_f64(eye, DVec3::ZERO, DVec3::Y).expect("camera is not degenerate");
    let proj = perspective_fov_f64(fovy, width, height, 0.1, 100.0, DepthConvention::OPENGL);
    // P * V * M in f64, associated left to right as the peers' harnesses do.
    let mvp = proj * DMat4::from(view) * DMat4::from(model);
    (mvp.as_mat4(), DMat4::from(model).as_mat4(), eye)
}

fn assert_rows(label: &str, m: &Mat4, expected: &[[f32; 4]], first_row: usize) {
    for (k, row) in expected.iter().enumerate() {
        let got = m.row(first_row + k).to_array();
        // `==` on f32: equal values (SCENES.md prints shortest round-trip decimals, so parsing
        // them gives the exact f32s; 0 and -0 compare equal, as printed).
        assert_eq!(&got, row, "{label}: row {} differs", first_row + k);
    }
}

#[test]
fn s1_mvp_model_and_eye_match_scenes_md_bit_for_bit() {
    let (mvp, model, eye) = scene_matrices(1920.0, 1080.0);
    assert_rows("S1 MVP", &mvp, &[S1_ROW0], 0);
    assert_rows("S1 MVP", &mvp, &MVP_ROWS_1_TO_3, 1);
    assert_rows("M", &model, &MODEL_ROWS, 0);
    assert_eq!(eye.z, 2.7309505665516336);
    assert_eq!(eye.z as f32, 2.7309506);
}

#[test]
fn s2_mvp_matches_scenes_md_bit_for_bit() {
    let (mvp, _, _) = scene_matrices(640.0, 480.0);
    assert_rows("S2 MVP", &mvp, &[S2_ROW0], 0);
    assert_rows("S2 MVP", &mvp, &MVP_ROWS_1_TO_3, 1);
}

#[test]
fn scenes_focal_length_is_the_printed_one() {
    let p = perspective_fov_f64(
        45f64.to_radians(),
        1.0,
        1.0,
        0.1,
        100.0,
        DepthConvention::OPENGL,
    );
    assert_eq!(p.y_axis.y, 2.414213562373095);
}
