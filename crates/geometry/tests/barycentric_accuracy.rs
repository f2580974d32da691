//! How accurate the two barycentric forms are, in f32 and f64, on well-shaped triangles and on
//! slivers, against an exact integer reference. Run with `--nocapture` to print the table that
//! the `barycentric` module docs and the crate README show.

use nyquist_geometry::barycentric::{
    barycentric_area, barycentric_area_f64, barycentric_closed_form, barycentric_closed_form_f64,
};
use nyquist_math::glam::{DVec2, Vec2, Vec3};

/// Every `f32` in [512, 8192) is an integer multiple of 2^-14, so scaling by 2^14 makes the
/// inputs exact integers and the edge functions exact `i128`s.
const SCALE: f64 = 16384.0;

fn raw(v: f32) -> i128 {
    let scaled = f64::from(v) * SCALE;
    assert!(
        scaled.fract() == 0.0 && (512.0..8192.0).contains(&v),
        "{v} is not exact at this scale"
    );
    scaled as i128
}

fn cross(a: Vec2, b: Vec2, p: Vec2) -> i128 {
    (raw(b.x) - raw(a.x)) * (raw(p.y) - raw(a.y)) - (raw(b.y) - raw(a.y)) * (raw(p.x) - raw(a.x))
}

/// The exact barycentric coordinates: exact integer ratios, each rounded once to f64.
fn exact(tri: [Vec2; 3], p: Vec2) -> [f64; 3] {
    let area2 = cross(tri[0], tri[1], tri[2]) as f64;
    [tri[1..].to_vec(), vec![tri[2], tri[0]], tri[..2].to_vec()]
        .map(|edge| cross(edge[0], edge[1], p) as f64 / area2)
}

/// A small deterministic generator (64-bit LCG, the high bits).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[derive(Default)]
struct Errors {
    closed_f32: f64,
    area_f32: f64,
    closed_f64: f64,
    area_f64: f64,
}

fn max_error(computed: [f64; 3], reference: [f64; 3]) -> f64 {
    computed
        .iter()
        .zip(reference)
        .map(|(c, r)| (c - r).abs())
        .fold(0.0, f64::max)
}

fn widen(b: Vec3) -> [f64; 3] {
    [f64::from(b.x), f64::from(b.y), f64::from(b.z)]
}

/// Maximum errors over 2,000 points inside the triangle (rounded to f32, so a few near the edges
/// of a sliver land just outside, which is fine: the formulas hold everywhere).
fn measure(tri: [Vec2; 3], snap: impl Fn(Vec2) -> Vec2) -> Errors {
    let mut rng = Lcg(0x5EED);
    let mut e = Errors::default();
    let tri64 = tri.map(Vec2::as_dvec2);
    for _ in 0..2000 {
        let (mut s, mut t) = (rng.unit(), rng.unit());
        if s + t > 1.0 {
            (s, t) = (1.0 - s, 1.0 - t);
        }
        let p64 = tri64[0] + (tri64[1] - tri64[0]) * s + (tri64[2] - tri64[0]) * t;
        let p = snap(p64.as_vec2());
        let reference = exact(tri, p);
        let p64 = p.as_dvec2();
        let b = barycentric_closed_form(tri, p).unwrap();
        e.closed_f32 = e.closed_f32.max(max_error(widen(b), reference));
        let b = barycentric_area(tri, p).unwrap();
        e.area_f32 = e.area_f32.max(max_error(widen(b), reference));
        let b = barycentric_closed_form_f64(tri64, p64).unwrap();
        e.closed_f64 = e.closed_f64.max(max_error(b.to_array(), reference));
        let b = barycentric_area_f64(tri64, p64).unwrap();
        e.area_f64 = e.area_f64.max(max_error(b.to_array(), reference));
    }
    e
}

/// The error model of the module docs: about `eps * L^2 / (2A)` (L the longest edge), with a
/// constant allowance of 16 for the handful of roundings in each formula.
fn bound(tri: [Vec2; 3], eps: f64) -> f64 {
    let t = tri.map(Vec2::as_dvec2);
    let l2 = t[0]
        .distance_squared(t[1])
        .max(t[1].distance_squared(t[2]))
        .max(t[2].distance_squared(t[0]));
    16.0 * eps * l2 / (cross(tri[0], tri[1], tri[2]) as f64 / (SCALE * SCALE)).abs()
}

/// A sliver of length `length` and height `height`, at 30 degrees to the x axis, its apex 40 %
/// along the base, placed at (1000, 600) px.
fn sliver(length: f64, height: f64) -> [Vec2; 3] {
    let a = DVec2::new(1000.0, 600.0);
    let (d, n) = (
        DVec2::from_angle(30f64.to_radians()),
        DVec2::from_angle(120f64.to_radians()),
    );
    [a, a + d * length, a + d * (0.4 * length) + n * height].map(DVec2::as_vec2)
}

#[test]
fn accuracy_table_on_slivers() {
    let grid = |p: Vec2| (p * 256.0).round() / 256.0;
    let cases: [(&str, [Vec2; 3], f64, bool); 4] = [
        ("well shaped, 1000 px", sliver(1000.0, 866.0), 1.0, false),
        (
            "sliver, aspect 1e3 (4000 x 4 px)",
            sliver(4000.0, 4.0),
            1e3,
            false,
        ),
        (
            "sliver, aspect 1e6 (4000 x 0.004 px)",
            sliver(4000.0, 0.004),
            1e6,
            false,
        ),
        (
            "the same, snapped to 1/256 px",
            sliver(4000.0, 0.004).map(grid),
            1e6,
            true,
        ),
    ];
    println!("| triangle | closed form f32 | area form f32 | closed form f64 | area form f64 |");
    println!("|---|---:|---:|---:|---:|");
    for (name, tri, aspect, snapped) in cases {
        let t = tri.map(Vec2::as_dvec2);
        let area2 = cross(tri[0], tri[1], tri[2]) as f64 / (SCALE * SCALE);
        let measured_aspect = t[0].distance_squared(t[1]) / area2;
        assert!(
            measured_aspect / aspect > 0.2 && measured_aspect / aspect < 5.0,
            "{name}: aspect {measured_aspect}"
        );
        let e = if snapped {
            measure(tri, grid)
        } else {
            measure(tri, |p| p)
        };
        println!(
            "| {name} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            e.closed_f32, e.area_f32, e.closed_f64, e.area_f64
        );
        let (b32, b64) = (
            bound(tri, f64::from(f32::EPSILON)),
            bound(tri, f64::EPSILON),
        );
        let rows = [
            ("closed f32", e.closed_f32, b32),
            ("area f32", e.area_f32, b32),
            ("closed f64", e.closed_f64, b64),
            ("area f64", e.area_f64, b64),
        ];
        for (form, err, b) in rows {
            // f64 errors of well-shaped triangles sit at the reference's own rounding (1e-16).
            assert!(
                err <= b.max(1e-15),
                "{name} {form}: error {err} above the model's {b}"
            );
        }
        if aspect >= 1e6 && !snapped {
            // f32 on the 1e6 sliver is good to percents at best; f64 to about 1e-9.
            assert!(
                e.area_f32 > 1e-3 && e.closed_f32 > 1e-3,
                "{name}: suspiciously accurate"
            );
            assert!(e.area_f64 < 1e-8 && e.closed_f64 < 1e-8);
        }
    }
}
