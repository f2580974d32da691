//! "Model only what a scene needs": the plan shows what a frame allocates and interpolates, and
//! a frame does what its plan says.

use nyquist_geometry::Mesh;
use nyquist_geometry::mesh::Attribute;
use nyquist_render::glam::{Affine3A, Vec3};
use nyquist_render::{
    Camera, Material, RenderSettings, Renderer, Scene, Shader, TextureFilter, default_scene, plan,
};
use nyquist_shade::{Light, ShadingFrequency};
use nyquist_texture::Prefilter;
use std::sync::Arc;

fn untextured_scene() -> Scene {
    let mut s = Scene::new(Camera::look_at(
        Vec3::new(0.0, 1.0, 4.0),
        Vec3::ZERO,
        Vec3::Y,
    ));
    let m = s.add_material(Material::diffuse("grey", Vec3::splat(0.6)));
    s.add_object(
        Arc::new(Mesh::uv_sphere(16, 8).unwrap()),
        Affine3A::IDENTITY,
        m,
    );
    s.lights
        .push(Light::point(Vec3::new(2.0, 3.0, 3.0), Vec3::splat(20.0)).unwrap());
    s
}

#[test]
fn untextured_flat_scene_allocates_no_pyramid_no_sample_buffer_and_interpolates_no_uv() {
    let scene = untextured_scene();
    let mut settings = RenderSettings::new(32, 32);
    settings.frequency = ShadingFrequency::Flat;
    let p = plan(&scene, &settings).unwrap();
    assert!(!p.builds_prefilter(), "{p}");
    assert!(!p.has_sample_buffer(), "{p}");
    assert!(!p.attributes.contains(&Attribute::Uv), "{p}");
    assert!(
        !p.attributes.contains(&Attribute::Position),
        "flat shades per triangle: {p}"
    );
    assert!(p.textures.is_empty());
    let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    assert_eq!(frame.plan, p);
}

#[test]
fn textured_trilinear_scene_builds_pyramids_and_interpolates_uv() {
    let scene = default_scene::scene().unwrap();
    let settings = RenderSettings::new(32, 32).with_samples(4).unwrap();
    let p = plan(&scene, &settings).unwrap();
    assert!(
        p.builds_prefilter() && p.has_sample_buffer() && p.uv_derivatives,
        "{p}"
    );
    assert!(p.attributes.contains(&Attribute::Uv));
    assert!(
        p.textures
            .iter()
            .any(|t| t.slot == "environment" && t.prefilter == Prefilter::MipPyramid),
        "{p}"
    );
    // The frame really builds the pyramids it announced, and only those.
    Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    for m in &scene.materials {
        if let Some(t) = &m.kd_texture {
            assert!(t.mips_built(), "{}", m.name);
        }
    }
}

#[test]
fn small_colour_textures_are_decoded_to_float_texels_and_large_ones_are_not() {
    let mut scene = default_scene::scene().unwrap();
    // A 512 x 512 texture: its decoded pyramid (5.6 MB) is over the budget.
    let big = default_scene::checker(512, 8, Vec3::ONE, Vec3::ZERO).unwrap();
    let m = scene.add_material(Material::diffuse("big", Vec3::ONE).with_kd_texture(Arc::new(big)));
    scene.add_object(
        Arc::new(Mesh::uv_sphere(8, 4).unwrap()),
        Affine3A::from_translation(Vec3::new(0.0, 1.0, 2.0)),
        m,
    );
    let settings = RenderSettings::new(32, 32);
    let p = plan(&scene, &settings).unwrap();
    let decoded = |material: &str, slot: &str| {
        let t = p
            .textures
            .iter()
            .find(|t| t.material == material && t.slot == slot);
        t.unwrap_or_else(|| panic!("{material}.{slot} not in the plan:\n{p}"))
            .decoded
    };
    assert!(decoded("ground", "kd") && decoded("planet", "kd"), "{p}");
    assert!(decoded("scene", "environment"), "{p}");
    assert!(!decoded("big", "kd"), "{p}");
    assert!(
        p.to_string().contains("levels decoded to float texels"),
        "{p}"
    );
    // The frame decodes what the plan says, and nothing else; the bytes count the copies.
    Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    for mat in &scene.materials {
        let Some(t) = &mat.kd_texture else { continue };
        assert_eq!(
            t.decoded().is_some(),
            decoded(&mat.name, "kd"),
            "{}",
            mat.name
        );
        let planned = p.textures.iter().find(|x| x.material == mat.name).unwrap();
        assert_eq!(planned.bytes, t.allocated_bytes(), "{}", mat.name);
    }
    // Without a filter that reads them in lanes (nearest texels), nothing is decoded.
    let mut nearest = settings;
    nearest.filter = TextureFilter::Nearest;
    let p = plan(&scene, &nearest).unwrap();
    assert!(
        p.textures
            .iter()
            .all(|t| t.slot == "environment" || !t.decoded),
        "{p}"
    );
}

#[test]
fn bilinear_builds_no_pyramid_and_computes_no_derivatives() {
    let mut scene = default_scene::scene().unwrap();
    scene.environment = None; // the environment map is always filtered trilinearly
    let mut settings = RenderSettings::new(16, 16);
    settings.filter = TextureFilter::Bilinear;
    let p = plan(&scene, &settings).unwrap();
    assert!(!p.builds_prefilter() && !p.uv_derivatives, "{p}");
    Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    assert!(
        scene
            .materials
            .iter()
            .all(|m| m.kd_texture.as_ref().is_none_or(|t| !t.mips_built()))
    );
}

#[test]
fn normal_shader_reads_normals_only_and_the_plan_prints() {
    let mut scene = default_scene::scene().unwrap();
    scene.environment = None;
    let settings = RenderSettings {
        shader: Shader::Normal,
        ..RenderSettings::new(16, 16)
    };
    let p = plan(&scene, &settings).unwrap();
    assert_eq!(p.attributes, vec![Attribute::Normal]);
    let text = p.to_string();
    assert!(
        text.contains("interpolated per fragment: normal") && text.contains("textures: none"),
        "{text}"
    );
}
