//! Environment mapping through the renderer: a mirror sphere against an independent reference
//! (per pixel, the exact ray-sphere intersection and the exact reflection of the analytic
//! sphere, sampling the same map with the same filter and a footprint from the exact
//! reflections at the neighbouring pixels), for a latitude-longitude and a cube map; the
//! seams of a cube map on a rendered mirror; cube images loaded in the right orientation;
//! the dynamic probe of a closed box; the plan of what is computed.

use nyquist_geometry::Mesh;
use nyquist_render::environment::{cube_from_image, reflect};
use nyquist_render::glam::{Affine3A, Vec3, Vec4};
use nyquist_render::{
    Camera, EnvironmentMap, Material, RenderSettings, Renderer, Scene, plan, scene_file,
};
use nyquist_texture::cube::{CubeFace, select_face};
use nyquist_texture::{CubeMap, Image2D, LatLongMap, TexelFormat};
use std::sync::Arc;

const N: u32 = 128;

/// A smooth environment of the direction (no detail finer than the maps resolve).
fn sky(d: Vec3) -> Vec4 {
    Vec4::new(
        0.5 + 0.4 * (3.0 * d.x).sin() * (2.0 * d.y).cos(),
        0.5 + 0.4 * d.y,
        0.5 + 0.3 * (2.0 * d.z + d.x).cos(),
        1.0,
    )
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.6, 3.0), Vec3::ZERO, Vec3::Y).with_frustum(
        45f32.to_radians(),
        0.1,
        100.0,
    )
}

/// A unit mirror sphere (a finely tessellated UV sphere with its exact vertex normals) at the
/// origin, in `env`.
fn mirror_scene(env: EnvironmentMap) -> Scene {
    let mut scene = Scene::new(camera());
    let mut m = Material::diffuse("mirror", Vec3::ZERO);
    m.ka = Vec3::ZERO;
    m.ks = Vec3::ZERO;
    m.reflect = Vec3::ONE;
    let m = scene.add_material(m);
    scene.add_object(
        Arc::new(Mesh::uv_sphere(256, 128).unwrap()),
        Affine3A::IDENTITY,
        m,
    );
    scene.environment = Some(env);
    scene
}

/// The world ray of pixel centre `(x, y)` (`x`, `y` may be fractional), from the camera's own
/// definition: 45 degrees vertical, square image, looking down its -Z.
fn ray(cam: &Camera, x: f32, y: f32) -> Vec3 {
    let t = (cam.fovy * 0.5).tan();
    let ndc = (2.0 * x / N as f32 - 1.0, 1.0 - 2.0 * y / N as f32);
    let view = cam.view().unwrap().inverse();
    view.transform_vector3(Vec3::new(ndc.0 * t, ndc.1 * t, -1.0))
        .normalize()
}

/// The exact reflection at pixel point `(x, y)` of the unit sphere, or `None` where the ray
/// misses it.
fn exact_reflection(cam: &Camera, x: f32, y: f32) -> Option<Vec3> {
    let d = ray(cam, x, y);
    let o = cam.eye;
    let b = o.dot(d);
    let c = o.length_squared() - 1.0;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    let n = (o + t * d).normalize();
    Some(reflect(d, n))
}

/// The reference image: per pixel the map along the exact reflection with the footprint of
/// the exact reflections one pixel right and down; `None` for pixels within one pixel of the
/// silhouette (or off the sphere).
fn reference(env: &EnvironmentMap) -> Vec<Option<Vec3>> {
    let cam = camera();
    let mut out = Vec::new();
    for y in 0..N {
        for x in 0..N {
            let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
            let around = [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)];
            let near_edge = around
                .iter()
                .any(|(dx, dy)| exact_reflection(&cam, fx + dx, fy + dy).is_none());
            let c = match exact_reflection(&cam, fx, fy) {
                Some(r) if !near_edge => {
                    let rx = exact_reflection(&cam, fx + 1.0, fy).unwrap();
                    let ry = exact_reflection(&cam, fx, fy + 1.0).unwrap();
                    Some(env.sample(r, rx - r, ry - r))
                }
                _ => None,
            };
            out.push(c);
        }
    }
    out
}

/// RMSE (linear) of `frame` against `reference` over the pixels the reference keeps, and the
/// largest error with its pixel.
fn errors(
    pixels: &[[f32; 4]],
    reference: &[Option<Vec3>],
    keep: impl Fn(usize) -> bool,
) -> (f64, f64, usize) {
    let (mut sum, mut count, mut max, mut at) = (0.0f64, 0usize, 0.0f64, 0);
    for (i, (p, r)) in pixels.iter().zip(reference).enumerate() {
        let Some(r) = r else { continue };
        if !keep(i) {
            continue;
        }
        let d = Vec3::new(p[0], p[1], p[2]) - *r;
        sum += f64::from(d.length_squared()) / 3.0;
        count += 1;
        let m = f64::from(d.abs().max_element());
        if m > max {
            max = m;
            at = i;
        }
    }
    assert!(count > 5000, "only {count} pixels compared");
    ((sum / count as f64).sqrt(), max, at)
}

fn render(scene: &Scene) -> Vec<[f32; 4]> {
    Renderer::new(2)
        .unwrap()
        .render(scene, &RenderSettings::new(N, N))
        .unwrap()
        .pixels
}

/// The RMSE of the mirror sphere in `env` against the exact reflection, printed with the
/// largest error as `what`.
fn mirror_rmse(env: &EnvironmentMap, what: &str) -> f64 {
    env.prepare();
    let scene = mirror_scene(env.clone());
    let (rmse, max, at) = errors(&render(&scene), &reference(env), |_| true);
    println!("{what} mirror: RMSE {rmse:.2e}, max {max:.2e} at pixel {at}");
    rmse
}

#[test]
fn a_mirror_sphere_in_a_latitude_longitude_map_matches_the_exact_reflection() {
    let map = LatLongMap::from_fn(256, 128, TexelFormat::Rgba32F, sky).unwrap();
    let rmse = mirror_rmse(&EnvironmentMap::LatLong(Arc::new(map)), "lat-long");
    // Measured: RMSE 4.1e-4, max 2.1e-2 (the sphere's tessellation: interpolated positions
    // and normals of a 256 x 128 UV sphere); bound 1.4 times the RMSE.
    assert!(rmse < 5.8e-4, "RMSE {rmse}");
}

#[test]
fn a_mirror_sphere_in_a_cube_map_matches_the_exact_reflection() {
    let cube = CubeMap::from_fn(64, TexelFormat::Rgba32F, sky).unwrap();
    let rmse = mirror_rmse(&EnvironmentMap::Cube(Arc::new(cube)), "cube");
    // Measured: RMSE 5.3e-4, max 2.7e-2; bound 1.4 times the RMSE.
    assert!(rmse < 7.4e-4, "RMSE {rmse}");
}

/// Whether `r` lies within `margin` of a cube edge (its two largest components nearly equal).
fn near_seam(r: Vec3, margin: f32) -> bool {
    let mut a = r.abs().to_array();
    a.sort_by(f32::total_cmp);
    (a[2] - a[1]) / a[2] < margin
}

#[test]
fn a_mirror_shows_no_seam_across_cube_faces() {
    // A coarse cube of a function linear in the direction: bilinear reproduces it nearly
    // exactly inside a face, and clamping at a face edge instead of reading the neighbour face
    // would be off by about half a texel's change (0.5 * 2 / 16 / 2 = 0.03).
    let linear = |d: Vec3| Vec4::new(0.5 + 0.5 * d.x, 0.5 + 0.5 * d.y, 0.5 + 0.5 * d.z, 1.0);
    let cube = CubeMap::from_fn(16, TexelFormat::Rgba32F, linear).unwrap();
    let env = EnvironmentMap::Cube(Arc::new(cube));
    let pixels = render(&mirror_scene(env));
    let cam = camera();
    let (mut seam_max, mut inside_max, mut seams) = (0.0f32, 0.0f32, 0);
    for y in 0..N {
        for x in 0..N {
            let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
            let around = [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)];
            if around
                .iter()
                .any(|(dx, dy)| exact_reflection(&cam, fx + dx, fy + dy).is_none())
            {
                continue;
            }
            let Some(r) = exact_reflection(&cam, fx, fy) else {
                continue;
            };
            let p = pixels[(y * N + x) as usize];
            let want = linear(r.normalize()).truncate();
            // The map's own bilinear error of a direction-linear function (the face
            // parametrization is not linear), at the texel centre nearest r, is below 0.01.
            let e = (Vec3::new(p[0], p[1], p[2]) - want).abs().max_element();
            if near_seam(r, 0.03) {
                seams += 1;
                seam_max = seam_max.max(e);
            } else {
                inside_max = inside_max.max(e);
            }
        }
    }
    println!("seam pixels {seams}: max error {seam_max:.3e}; elsewhere {inside_max:.3e}");
    assert!(seams > 50, "{seams} pixels near a seam");
    // Measured: 1.0e-2 near the seams, 7.2e-3 elsewhere; bounds 1.4 and 2 times those.
    assert!(seam_max < 0.0143, "max error {seam_max} near a seam");
    assert!(
        seam_max < 2.0 * inside_max.max(1e-3),
        "the seams stand out: {seam_max} vs {inside_max}"
    );
}

/// The colour a procedural cube stores at direction `d`: the direction itself, `0.5 + 0.5 d`.
fn direction_colour(d: Vec3) -> Vec4 {
    (0.5 + 0.5 * d.normalize()).extend(1.0)
}

/// Writes `img` (values in [0, 1], linear) as an 8-bit RGB PNG.
fn write_png(path: &std::path::Path, w: u32, h: u32, f: impl Fn(u32, u32) -> Vec4) {
    let img = image::RgbImage::from_fn(w, h, |x, y| {
        let c = f(x, y);
        image::Rgb([c.x, c.y, c.z].map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))
    });
    img.save(path).unwrap();
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("nyquist-env-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The scene file naming `environment` (a TOML value or table body) in `dir`, read without
/// colour management (so a texel reads back as its byte / 255).
fn load_environment(dir: &std::path::Path, environment: &str) -> EnvironmentMap {
    let text = format!(
        "{environment}\n\n[camera]\neye = [0.0, 0.0, 3.0]\n\n[render]\ncolor = \"course\"\n\n\
         [[material]]\nname = \"m\"\n\n[[object]]\nprimitive = \"sphere\"\nmaterial = \"m\"\n"
    );
    let path = dir.join("s.toml");
    std::fs::write(&path, &text).unwrap();
    scene_file::load(&path)
        .unwrap_or_else(|e| panic!("{e}"))
        .scene
        .environment
        .expect("an environment")
}

/// Every direction reads back its own colour (within the faces' texel size).
fn assert_oriented(env: &EnvironmentMap, what: &str) {
    let mut worst = 0.0f32;
    for i in 0..500 {
        // A spread of directions over the sphere (a Fibonacci lattice).
        let z = 1.0 - 2.0 * (i as f32 + 0.5) / 500.0;
        let phi = i as f32 * 2.399_963;
        let r = (1.0 - z * z).sqrt();
        let d = Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let got = env.sample(d, Vec3::ZERO, Vec3::ZERO);
        let e = (got - direction_colour(d).truncate()).abs().max_element();
        worst = worst.max(e);
    }
    // 16-texel faces: a texel spans up to 2/16 of the face plane, so a direction is at most
    // ~0.07 from its texel's centre direction; a flipped or swapped face is off by up to 1.
    assert!(
        worst < 0.08,
        "{what}: a direction reads a colour {worst} away from its own"
    );
}

#[test]
fn cube_images_load_in_the_orientation_of_the_cube_map_table() {
    let n = 16;
    let face_colour = |face: CubeFace, x: u32, y: u32| {
        let sc = 2.0 * (x as f32 + 0.5) / n as f32 - 1.0;
        let tc = 2.0 * (y as f32 + 0.5) / n as f32 - 1.0;
        direction_colour(face.direction(sc, tc))
    };
    let dir = scratch("orientation");
    let names = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"];
    for (face, name) in CubeFace::ALL.iter().zip(names) {
        write_png(&dir.join(name), n, n, |x, y| face_colour(*face, x, y));
    }
    let faces = load_environment(
        &dir,
        "[environment]\ncube = [\"px.png\", \"nx.png\", \"py.png\", \"ny.png\", \"pz.png\", \"nz.png\"]",
    );
    assert!(matches!(faces, EnvironmentMap::Cube(_)));
    assert_oriented(&faces, "six faces");
    write_png(&dir.join("strip.png"), n, 6 * n, |x, y| {
        face_colour(CubeFace::ALL[(y / n) as usize], x, y % n)
    });
    let strip = load_environment(&dir, "[environment]\ncube_strip = \"strip.png\"");
    assert_oriented(&strip, "a vertical strip");
    write_png(&dir.join("row.png"), 6 * n, n, |x, y| {
        face_colour(CubeFace::ALL[(x / n) as usize], x % n, y)
    });
    assert_oriented(
        &load_environment(&dir, "[environment]\ncube_strip = \"row.png\""),
        "a horizontal strip",
    );
    // A horizontal cross: +Y above +Z, then -X +Z +X -Z, then -Y.
    let cells = [
        (CubeFace::PosX, 2, 1),
        (CubeFace::NegX, 0, 1),
        (CubeFace::PosY, 1, 0),
        (CubeFace::NegY, 1, 2),
        (CubeFace::PosZ, 1, 1),
        (CubeFace::NegZ, 3, 1),
    ];
    write_png(&dir.join("cross.png"), 4 * n, 3 * n, |x, y| {
        cells
            .iter()
            .find(|(_, cx, cy)| x / n == *cx && y / n == *cy)
            .map_or(Vec4::ZERO, |(f, _, _)| face_colour(*f, x % n, y % n))
    });
    assert_oriented(
        &load_environment(&dir, "[environment]\ncube_strip = \"cross.png\""),
        "a horizontal cross",
    );
    // The plain string is a latitude-longitude map, as the table's latlong key.
    write_png(&dir.join("ll.png"), 64, 32, |x, y| {
        direction_colour(nyquist_texture::latlong::st_to_direction(
            nyquist_render::glam::Vec2::new((x as f32 + 0.5) / 64.0, (y as f32 + 0.5) / 32.0),
        ))
    });
    for text in [
        "environment = \"ll.png\"",
        "[environment]\nlatlong = \"ll.png\"",
    ] {
        let env = load_environment(&dir, text);
        assert!(matches!(env, EnvironmentMap::LatLong(_)), "{text}");
        let got = env.sample(Vec3::X, Vec3::ZERO, Vec3::ZERO);
        assert!(
            (got - Vec3::new(1.0, 0.5, 0.5)).abs().max_element() < 0.06,
            "{text}: {got}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_cube_strip_of_the_wrong_shape_is_refused_naming_its_size() {
    let img = Image2D::from_fn(4, 20, TexelFormat::Rgba32F, |_, _| Vec4::ONE).unwrap();
    let e = cube_from_image(&img).unwrap_err();
    assert!(e.contains("4x20") && e.contains("1:6"), "{e}");
}

/// Six emissive walls of distinct colours around the origin (a box of half-size 4, lit by
/// nothing: each wall shows its emission), and a unit mirror sphere at `centre`.
fn box_scene(centre: Vec3) -> (Scene, [Vec3; 6]) {
    let colours = [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
    ];
    let mut scene = Scene::new(
        Camera::look_at(Vec3::new(0.0, 0.6, 3.0), centre, Vec3::Y).with_frustum(
            45f32.to_radians(),
            0.1,
            100.0,
        ),
    );
    for (face, colour) in CubeFace::ALL.iter().zip(colours) {
        let mut m = Material::diffuse(&format!("wall {face:?}"), Vec3::ZERO);
        m.ka = Vec3::ZERO;
        m.ks = Vec3::ZERO;
        m.emission = colour;
        let m = scene.add_material(m);
        let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(s, t)| face.direction(s, t) * 4.0);
        let mesh = Mesh::new(corners.to_vec(), vec![[0, 1, 2], [0, 2, 3]])
            .and_then(|m| m.with_normals(vec![-face.direction(0.0, 0.0); 4]))
            .unwrap();
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    }
    let mut mirror = Material::diffuse("mirror", Vec3::ZERO);
    mirror.ka = Vec3::ZERO;
    mirror.ks = Vec3::ZERO;
    mirror.reflect = Vec3::ONE;
    let m = scene.add_material(mirror);
    scene.add_object(
        Arc::new(Mesh::uv_sphere(128, 64).unwrap()),
        Affine3A::from_translation(centre),
        m,
    );
    (scene, colours)
}

#[test]
fn a_mirror_in_a_closed_box_reflects_each_wall_in_its_direction() {
    let (scene, colours) = box_scene(Vec3::ZERO);
    let mut settings = RenderSettings::new(N, N);
    settings.probe_size = 32;
    let frame = Renderer::new(2).unwrap().render(&scene, &settings).unwrap();
    assert_eq!(frame.plan.probes.len(), 1);
    assert_eq!(frame.plan.probes[0].object, 6);
    let cam = scene.camera;
    let (mut right, mut total) = (0, 0);
    for y in 0..N {
        for x in 0..N {
            let Some(r) = exact_reflection(&cam, x as f32 + 0.5, y as f32 + 0.5) else {
                continue;
            };
            // Seen from the sphere's centre, the wall a direction hits; far from the wall
            // edges, the point on the sphere sees the same wall (it is 4 units away).
            if near_seam(r, 0.3) {
                continue;
            }
            let (face, _) = select_face(r).unwrap();
            let p = frame.pixels[(y * N + x) as usize];
            let got = Vec3::new(p[0], p[1], p[2]);
            total += 1;
            if (got - colours[face.index()]).abs().max_element() < 0.1 {
                right += 1;
            }
        }
    }
    println!("{right} of {total} mirror pixels show the wall in their reflected direction");
    assert!(total > 3000, "{total} pixels compared");
    // Measured: 5629 of 5632 (99.9 %); the rest lie on the sphere's silhouette.
    assert!(right as f64 > 0.98 * total as f64, "{right} of {total}");
}

#[test]
fn the_plan_shows_the_probe_and_adds_nothing_without_reflections() {
    let (scene, _) = box_scene(Vec3::ZERO);
    let mut settings = RenderSettings::new(64, 64);
    settings.probe_size = 48;
    let p = plan(&scene, &settings).unwrap();
    let text = p.to_string();
    assert!(
        text.contains("environment probe of object 6 ('mirror')"),
        "{text}"
    );
    assert!(text.contains("48x48"), "{text}");
    assert!(text.contains("reflections of mirror"), "{text}");
    // Without the mirror's reflection: no probe, no reflection pass.
    let mut plain = scene.clone();
    plain.materials[6].reflect = Vec3::ZERO;
    let p = plan(&plain, &settings).unwrap();
    assert!(p.probes.is_empty());
    assert!(!p.to_string().contains("probe") && !p.to_string().contains("reflection"));
    // With an environment, the mirror reflects it instead of a probe.
    let mut lit = scene.clone();
    let cube = CubeMap::from_fn(8, TexelFormat::Rgba32F, sky).unwrap();
    lit.environment = Some(EnvironmentMap::Cube(Arc::new(cube)));
    let p = plan(&lit, &settings).unwrap();
    assert!(p.probes.is_empty());
    let text = p.to_string();
    assert!(
        text.contains("cube map 6 x 8x8") && text.contains("reflections of mirror"),
        "{text}"
    );
}

#[test]
fn the_point_light_kernel_leaves_mirrors_to_the_general_one() {
    let mut scene = Scene::new(camera());
    let mut m = Material::diffuse("grey", Vec3::splat(0.5));
    m.ka = m.kd;
    let id = scene.add_material(m);
    scene.add_object(
        Arc::new(Mesh::uv_sphere(32, 16).unwrap()),
        Affine3A::IDENTITY,
        id,
    );
    scene
        .lights
        .push(nyquist_shade::Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::splat(20.0)).unwrap());
    let settings = RenderSettings::new(32, 32);
    assert!(plan(&scene, &settings).unwrap().kernel.is_point_light());
    scene.materials[0].reflect = Vec3::splat(0.5);
    let k = plan(&scene, &settings).unwrap().kernel;
    assert!(!k.is_point_light());
    assert!(k.to_string().contains("reflects"), "{k}");
}

/// The Ryfjallet cube map (optional data): as a strip and as six faces it is the same map.
#[test]
fn the_ryfjallet_strip_and_faces_are_the_same_cube() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/textures/cubemap_ryfjallet");
    if !root.join("Ryfjallet_cubemap.png").exists() {
        eprintln!("skipped: {} is absent", root.display());
        return;
    }
    let dir = scratch("ryfjallet");
    let file = |p: &str| root.join(p).display().to_string();
    let strip = load_environment(
        &dir,
        &format!(
            "[environment]\ncube_strip = {:?}",
            file("Ryfjallet_cubemap.png")
        ),
    );
    let names =
        ["posx", "negx", "posy", "negy", "posz", "negz"].map(|f| file(&format!("faces/{f}.png")));
    let faces = load_environment(&dir, &format!("[environment]\ncube = {names:?}"));
    let _ = std::fs::remove_dir_all(&dir);
    for d in [
        Vec3::X,
        -Vec3::X,
        Vec3::Y,
        -Vec3::Y,
        Vec3::Z,
        -Vec3::Z,
        Vec3::ONE,
    ] {
        let (a, b) = (
            strip.sample(d, Vec3::ZERO, Vec3::ZERO),
            faces.sample(d, Vec3::ZERO, Vec3::ZERO),
        );
        assert!(
            (a - b).abs().max_element() < 0.03,
            "{d}: strip {a}, faces {b}"
        );
    }
}
