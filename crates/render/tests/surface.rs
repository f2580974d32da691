//! Surface detail end to end: bump mapping leaves the silhouette alone and displacement does
//! not; flat, one-texel and degenerate inputs change nothing they should not; huge scales stay
//! finite; minified bumps do not alias; the plan reports what tessellation produced.
//! Procedural height maps only.

use nyquist_geometry::Mesh;
use nyquist_render::glam::{Affine3A, Vec2, Vec3, Vec4};
use nyquist_render::surface::{SurfaceMethod, SurfaceSettings, bump_grid};
use nyquist_render::{Camera, Frame, Material, RenderSettings, Renderer, Scene, Shader};
use nyquist_shade::Light;
use nyquist_texture::{HeightMap, HeightSource, Image2D, Prefilter, TexelFormat};
use std::sync::Arc;

const SIZE: u32 = 64;

fn lights() -> Vec<Light> {
    vec![
        Light::ambient(Vec3::splat(0.05)).unwrap(),
        Light::point(Vec3::new(3.0, 4.0, 5.0), Vec3::splat(40.0)).unwrap(),
    ]
}

/// A unit sphere (or `mesh`) seen from z = 3 with `heights` scaled by `scale`.
fn scene_with(mesh: Mesh, heights: HeightMap, scale: f32) -> Scene {
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y);
    let mut s = Scene::new(camera);
    s.lights = lights();
    let mut m = Material::diffuse("detail", Vec3::splat(0.7));
    m.height = Some(Arc::new(heights));
    m.bump.scale = scale;
    let m = s.add_material(m);
    s.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    s
}

fn bumpy_sphere(scale: f32) -> Scene {
    scene_with(
        Mesh::uv_sphere(32, 16).unwrap(),
        bump_grid(128, 64, 12, 6).unwrap(),
        scale,
    )
}

fn constant_heights(w: u32, h: u32, value: f32) -> HeightMap {
    let img = Image2D::from_fn(w, h, TexelFormat::R32F, |_, _| Vec4::splat(value)).unwrap();
    HeightMap::from_image(&img, HeightSource::Red)
}

fn render(scene: &Scene, shader: Shader, surface: SurfaceSettings) -> Frame {
    let settings = RenderSettings {
        shader,
        surface,
        ..RenderSettings::new(SIZE, SIZE)
    };
    Renderer::new(1).unwrap().render(scene, &settings).unwrap()
}

/// `scene` without its height map's effect, as the general kernel shades it (the bumped
/// renders' kernel), so that the two compare bit by bit: Blinn-Phong, the general kernel asked
/// for.
fn unbumped(scene: &Scene, surface: SurfaceSettings) -> Frame {
    let settings = RenderSettings {
        shader: Shader::BlinnPhong,
        surface,
        kernel: nyquist_render::KernelChoice::General,
        ..RenderSettings::new(SIZE, SIZE)
    };
    Renderer::new(1).unwrap().render(scene, &settings).unwrap()
}

fn coverage(f: &Frame) -> Vec<bool> {
    f.pixels.iter().map(|p| p[3] > 0.0).collect()
}

/// Pixels whose bits differ, and the largest difference.
fn differences(a: &Frame, b: &Frame) -> (usize, f32) {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .fold((0, 0.0f32), |(n, worst), (p, q)| {
            let d = (Vec4::from(*p) - Vec4::from(*q)).abs().max_element();
            let same = p.map(f32::to_bits) == q.map(f32::to_bits);
            (n + usize::from(!same), worst.max(d))
        })
}

#[test]
fn displaced_silhouette_changes_and_bumped_one_does_not() {
    let scene = bumpy_sphere(0.15);
    let general = SurfaceSettings::general(3.0);
    let silhouette = coverage(&unbumped(&scene, general));
    for method in [SurfaceMethod::General, SurfaceMethod::Course] {
        let s = SurfaceSettings { method, ..general };
        let bumped = render(&scene, Shader::Bump, s);
        assert_eq!(
            coverage(&bumped),
            silhouette,
            "{method:?} bump changed the silhouette"
        );
        let shading_changed = bumped
            .pixels
            .iter()
            .zip(&unbumped(&scene, s).pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            shading_changed > 300,
            "{method:?}: bump changed only {shading_changed} pixels"
        );
    }
    let displaced = coverage(&render(&scene, Shader::Displacement, general));
    let grown = silhouette
        .iter()
        .zip(&displaced)
        .filter(|&(&p, &d)| d && !p)
        .count();
    let lost = silhouette
        .iter()
        .zip(&displaced)
        .filter(|&(&p, &d)| p && !d)
        .count();
    // Heights are >= 0: the displaced silhouette only grows, by bumps all around.
    assert!(
        grown > 40,
        "displacement grew the silhouette by {grown} pixels only"
    );
    assert_eq!(
        lost, 0,
        "displacement uncovered {lost} pixels of the base sphere"
    );
    // The course's "displacement" only moves the shaded point: the silhouette stays.
    let course = coverage(&render(
        &scene,
        Shader::Displacement,
        SurfaceSettings::course(),
    ));
    assert_eq!(course, silhouette);
}

#[test]
fn displacement_is_crack_free_inside_the_silhouette() {
    // Fine tessellation near the camera, coarse far away: neighbours at different levels.
    // Heights >= 0, so every pixel well inside the base sphere's disc must stay covered.
    let mut scene = bumpy_sphere(0.1);
    scene.camera = Camera::look_at(Vec3::new(0.0, 0.0, 1.9), Vec3::ZERO, Vec3::Y);
    let f = render(&scene, Shader::Displacement, SurfaceSettings::general(6.0));
    let report = f.plan.tessellation.expect("the sphere is displaced");
    assert!(report.triangles_after > report.triangles_before);
    // The base sphere's disc: tan of its angular radius over tan(fov / 2).
    let d: f32 = 1.9;
    let r_px = (1.0 / (d * d - 1.0).sqrt()) / (22.5f32.to_radians().tan()) * SIZE as f32 * 0.5;
    let c = SIZE as f32 * 0.5;
    let mut holes = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = Vec2::new(x as f32 + 0.5 - c, y as f32 + 0.5 - c);
            if p.length() < 0.97 * r_px && f.pixels[(y * SIZE + x) as usize][3] == 0.0 {
                holes.push((x, y));
            }
        }
    }
    assert!(holes.is_empty(), "background seen through {holes:?}");
}

#[test]
fn flat_and_one_texel_height_maps_leave_normals_unchanged_exactly() {
    for heights in [
        || constant_heights(16, 8, 0.4),
        || constant_heights(1, 1, 0.9),
    ] {
        let scene = scene_with(Mesh::uv_sphere(24, 12).unwrap(), heights(), 0.2);
        let general = SurfaceSettings::default();
        let plain = unbumped(&scene, general);
        let bumped = render(&scene, Shader::Bump, general);
        assert_eq!(differences(&bumped, &plain), (0, 0.0), "general");
        // The course's differences go through bilinear interpolation, whose weights
        // (1 - t) a + t a round away from a by an ulp: unchanged up to rounding, not bits.
        let course = render(&scene, Shader::Bump, SurfaceSettings::course());
        let (_, worst) = differences(&course, &plain);
        assert!(worst < 1e-5, "course: {worst}");
    }
    // Flat at zero: displacement moves nothing and keeps every normal, so only the finer
    // triangles' interpolation differs from the base mesh.
    let scene = scene_with(
        Mesh::uv_sphere(24, 12).unwrap(),
        constant_heights(4, 4, 0.0),
        1.0,
    );
    let plain = unbumped(&scene, SurfaceSettings::default());
    let displaced = render(&scene, Shader::Displacement, SurfaceSettings::default());
    assert_eq!(coverage(&plain), coverage(&displaced));
    let (_, worst) = differences(&plain, &displaced);
    assert!(worst < 0.02, "flat displacement changed a pixel by {worst}");
}

#[test]
fn degenerate_tangents_give_finite_unchanged_or_bumped_normals() {
    // Zero-area uv triangles everywhere: no tangent frame, so the general bump leaves the
    // normal alone (exactly), and nothing is NaN.
    let sphere = Mesh::uv_sphere(24, 12).unwrap();
    let collapsed = Mesh::new(sphere.positions().to_vec(), sphere.indices().to_vec())
        .unwrap()
        .with_normals(sphere.normals().unwrap().to_vec())
        .unwrap()
        .with_uvs(vec![Vec2::splat(0.3); sphere.vertex_count()])
        .unwrap();
    let scene = scene_with(collapsed, bump_grid(64, 32, 8, 4).unwrap(), 0.2);
    let plain = unbumped(&scene, SurfaceSettings::default());
    let bumped = render(&scene, Shader::Bump, SurfaceSettings::default());
    assert_eq!(differences(&bumped, &plain), (0, 0.0));
    // A mirrored chart stitched to a normal one at a shared seam column (u runs 0..0.5..0 around
    // the sphere): the seam's averaged frame degenerates; every pixel stays finite.
    let mirrored: Vec<Vec2> = sphere
        .uvs()
        .unwrap()
        .iter()
        .map(|uv| Vec2::new(0.5 - (uv.x - 0.5).abs(), uv.y))
        .collect();
    let mirrored = sphere.clone().with_uvs(mirrored).unwrap();
    for mesh in [sphere, mirrored] {
        let scene = scene_with(mesh, bump_grid(64, 32, 8, 4).unwrap(), 0.2);
        for shader in [Shader::Bump, Shader::Displacement] {
            let f = render(&scene, shader, SurfaceSettings::default());
            assert!(
                f.pixels.iter().all(|p| p.iter().all(|c| c.is_finite())),
                "{shader:?}"
            );
        }
    }
}

#[test]
fn huge_kh_and_scales_stay_finite() {
    let mut scene = bumpy_sphere(1e30);
    for kh in [1e6f32, 1e30, f32::MAX] {
        scene.materials[0].bump.kh = kh;
        for (shader, surface) in [
            (Shader::Bump, SurfaceSettings::course()),
            (Shader::Displacement, SurfaceSettings::course()),
            (Shader::Bump, SurfaceSettings::default()),
        ] {
            let f = render(&scene, shader, surface);
            let lit = f.pixels.iter().filter(|p| p[3] > 0.0).count();
            assert!(lit > 500, "{kh} {shader:?}");
            assert!(
                f.pixels.iter().all(|p| p.iter().all(|c| c.is_finite())),
                "{kh} {shader:?} {surface:?}"
            );
        }
    }
    // Geometric displacement by 1e30: positions beyond any frustum; the frame is empty or an
    // error, never a panic or a NaN pixel.
    let settings = RenderSettings {
        shader: Shader::Displacement,
        ..RenderSettings::new(SIZE, SIZE)
    };
    if let Ok(f) = Renderer::new(1).unwrap().render(&scene, &settings) {
        assert!(f.pixels.iter().all(|p| p.iter().all(|c| c.is_finite())));
    }
}

#[test]
fn minified_bumps_average_out_instead_of_aliasing() {
    // Texel-sized noise heights on a sphere about 1/12 of the map's resolution on screen: the
    // course's base-level differences alias into noise, the filtered slopes average towards
    // the smooth sphere.
    let img = Image2D::from_fn(512, 256, TexelFormat::R32F, |x, y| {
        let hash = (x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663)) % 1000;
        Vec4::splat(hash as f32 / 1000.0)
    })
    .unwrap();
    let scene = scene_with(
        Mesh::uv_sphere(32, 16).unwrap(),
        HeightMap::from_image(&img, HeightSource::Red),
        0.002,
    );
    let diff_to_plain = |f: &Frame, plain: &Frame| -> f32 {
        let d: f32 = f
            .pixels
            .iter()
            .zip(&plain.pixels)
            .map(|(a, b)| (Vec4::from(*a) - Vec4::from(*b)).truncate().length())
            .sum();
        d / f.pixels.len() as f32
    };
    let plain = unbumped(&scene, SurfaceSettings::default());
    let general = diff_to_plain(
        &render(&scene, Shader::Bump, SurfaceSettings::default()),
        &plain,
    );
    let mut course_scene = scene.clone();
    // The course's tilt for the same displacement at the equator: kh kn = scale w / |dP/du|.
    course_scene.materials[0].bump.kh = 1.0;
    course_scene.materials[0].bump.kn = 0.002 * 512.0 / std::f32::consts::TAU;
    let course = diff_to_plain(
        &render(&course_scene, Shader::Bump, SurfaceSettings::course()),
        &plain,
    );
    assert!(
        general * 4.0 < course,
        "filtered slopes {general} vs base-level differences {course}"
    );
}

#[test]
fn plan_reports_tessellation_slopes_and_tangents() {
    let scene = bumpy_sphere(0.1);
    let settings = RenderSettings {
        shader: Shader::Displacement,
        ..RenderSettings::new(SIZE, SIZE)
    };
    let plan = nyquist_render::plan(&scene, &settings).unwrap();
    let t = plan.tessellation.expect("displacement tessellates");
    assert_eq!(t.triangles_before, scene.triangle_count());
    assert_eq!(plan.triangles, t.triangles_after);
    assert!(t.triangles_after > 2 * t.triangles_before);
    let text = plan.to_string();
    assert!(text.contains("tessellation: 1 object(s)"), "{text}");
    // The frame tessellates exactly as the plan says.
    let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    assert_eq!(frame.stats.submitted, t.triangles_after);

    let bump = RenderSettings {
        shader: Shader::Bump,
        ..settings
    };
    let plan = nyquist_render::plan(&scene, &bump).unwrap();
    assert!(plan.tessellation.is_none());
    assert!(
        plan.textures
            .iter()
            .any(|t| t.slot == "height (+ slope map)" && t.prefilter == Prefilter::MipPyramid),
        "{plan}"
    );
    let course = RenderSettings {
        surface: SurfaceSettings::course(),
        ..bump
    };
    let plan = nyquist_render::plan(&scene, &course).unwrap();
    assert!(
        plan.textures
            .iter()
            .any(|t| t.slot == "height" && t.prefilter == Prefilter::None)
    );
}

#[test]
fn normal_maps_follow_the_convention_and_the_charts_handedness() {
    // A square facing the camera, u along +x, v along +y (or mirrored: v along -y), a constant
    // normal map tilted towards +v, and a light from above: the normal leans towards the light
    // exactly when the map's +v points up the screen.
    let tilt = Vec3::new(0.0, 0.6, 0.8);
    let texel = nyquist_texture::surface::NormalMapConvention::OpenGl.encode(tilt);
    let map = Image2D::from_fn(4, 4, TexelFormat::Rgba32F, |_, _| texel.extend(1.0)).unwrap();
    let map = Arc::new(nyquist_texture::Texture2D::new(map));
    let brightness = |mirrored: bool, convention| -> f32 {
        let p = vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let uv: Vec<Vec2> = p
            .iter()
            .map(|q| {
                let v = (q.y + 1.0) * 0.5;
                Vec2::new((q.x + 1.0) * 0.5, if mirrored { 1.0 - v } else { v })
            })
            .collect();
        let mesh = Mesh::new(p, vec![[0, 1, 2], [0, 2, 3]])
            .unwrap()
            .with_normals(vec![Vec3::Z; 4])
            .unwrap()
            .with_uvs(uv)
            .unwrap();
        let camera = Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, Vec3::Y);
        let mut s = Scene::new(camera);
        s.lights = vec![Light::directional(Vec3::new(0.0, -1.0, -0.2), Vec3::ONE).unwrap()];
        let mut m = Material::diffuse("mapped", Vec3::splat(0.8));
        m.ks = Vec3::ZERO;
        m.normal_texture = Some(map.clone());
        m.normal_convention = convention;
        let m = s.add_material(m);
        s.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
        let f = render(&s, Shader::BlinnPhong, SurfaceSettings::default());
        f.pixels[(SIZE / 2 * SIZE + SIZE / 2) as usize][1]
    };
    use nyquist_texture::surface::NormalMapConvention::{DirectX, OpenGl};
    let up = brightness(false, OpenGl);
    assert!(
        up > 1.5 * brightness(false, DirectX),
        "DirectX maps are read flipped"
    );
    assert!(
        up > 1.5 * brightness(true, OpenGl),
        "a mirrored chart flips the bitangent"
    );
    assert!(
        (up - brightness(true, DirectX)).abs() < 1e-5,
        "flipped twice is the original"
    );
}

#[test]
fn bump_heights_scale_with_the_object_like_displacement_does() {
    // Heights are in object units: a sphere scaled by 2 and seen from twice as far is the same
    // picture as the unit one, bumps included (the frame is rescaled by the transform).
    let near = bumpy_sphere(0.1);
    let mut far = bumpy_sphere(0.1);
    far.objects[0].transform = Affine3A::from_scale(Vec3::splat(2.0)).as_daffine3();
    far.camera = Camera::look_at(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO, Vec3::Y);
    far.lights = vec![
        Light::ambient(Vec3::splat(0.05)).unwrap(),
        Light::point(Vec3::new(6.0, 8.0, 10.0), Vec3::splat(160.0)).unwrap(),
    ];
    let a = render(&near, Shader::Bump, SurfaceSettings::default());
    let b = render(&far, Shader::Bump, SurfaceSettings::default());
    let plain = render(&near, Shader::BlinnPhong, SurfaceSettings::default());
    let (_, bump_effect) = differences(&a, &plain);
    let (_, worst) = differences(&a, &b);
    assert!(bump_effect > 0.1, "the bumps show: {bump_effect}");
    assert!(
        worst < 0.01 * bump_effect.max(1.0),
        "scaled sphere differs by {worst}"
    );
}

#[test]
fn tangent_frames_are_allocated_only_when_read() {
    let scene = bumpy_sphere(0.1);
    let has_table = |shader, surface| {
        let s = RenderSettings {
            shader,
            surface,
            ..RenderSettings::new(SIZE, SIZE)
        };
        nyquist_render::plan(&scene, &s)
            .unwrap()
            .buffers
            .iter()
            .any(|b| b.name.starts_with("per-triangle tangent frames"))
    };
    assert!(has_table(Shader::Bump, SurfaceSettings::default()));
    assert!(!has_table(Shader::Bump, SurfaceSettings::course()));
    assert!(!has_table(Shader::BlinnPhong, SurfaceSettings::default()));
    assert!(!has_table(Shader::Displacement, SurfaceSettings::default()));
}
