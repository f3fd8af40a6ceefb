//! Closed-form checks of the lighting equation and the Whitted recursion.

use srt_api::{Context, MatrixMode};
use srt_core::math::{Ray, Real, Rgba, Vec3, Vec4};
use srt_core::render::Tracer;
use srt_core::scene::Scene;
use std::sync::Arc;

const TOL: Real = if cfg!(feature = "single") { 1e-4 } else { 1e-9 };

fn rgba(r: Real, g: Real, b: Real, a: Real) -> Rgba {
    Rgba::new(r, g, b, a)
}

/// A big floor in the plane y = 0, counter-clockwise from above.
fn floor(ctx: &mut Context, half: Real) {
    ctx.create_polygon(&[
        Vec3::new(-half, 0.0, -half),
        Vec3::new(-half, 0.0, half),
        Vec3::new(half, 0.0, half),
        Vec3::new(half, 0.0, -half),
    ])
    .unwrap();
}

fn trace(scene: &Arc<Scene>, depth: u32, origin: Vec3, target: Vec3) -> Rgba {
    Tracer::new(scene, depth, 1.0 / 255.0)
        .trace_primary(&Ray::new(origin, (target - origin).normalize()))
}

struct PointLightSetup {
    ka: Rgba,
    kd: Rgba,
    ks: Rgba,
    shininess: Real,
    la: Rgba,
    ld: Rgba,
    ls: Rgba,
    scene_ambient: Rgba,
    light: Vec3,
    k: [Real; 3],
}

fn setup() -> PointLightSetup {
    PointLightSetup {
        ka: rgba(0.3, 0.2, 0.1, 1.0),
        kd: rgba(0.5, 0.6, 0.4, 0.7),
        ks: rgba(0.4, 0.4, 0.2, 1.0),
        shininess: 12.0,
        la: rgba(0.1, 0.2, 0.3, 1.0),
        ld: rgba(0.9, 0.8, 0.7, 1.0),
        ls: rgba(0.6, 0.7, 0.8, 1.0),
        scene_ambient: rgba(0.15, 0.1, 0.05, 1.0),
        light: Vec3::new(0.5, 3.0, -0.25),
        k: [0.5, 0.2, 0.05],
    }
}

fn lit_scene(s: &PointLightSetup, blocker: bool) -> Arc<Scene> {
    let mut ctx = Context::default();
    ctx.light_model_ambient(s.scene_ambient).unwrap();
    ctx.begin_scene().unwrap();
    ctx.light_ambient(s.la).unwrap();
    ctx.light_diffuse(s.ld).unwrap();
    ctx.light_specular(s.ls).unwrap();
    ctx.light_position(s.light.extend(1.0)).unwrap();
    ctx.attenuation(s.k[0], s.k[1], s.k[2]).unwrap();
    ctx.mat_ambient(s.ka).unwrap();
    ctx.mat_diffuse(s.kd).unwrap();
    ctx.mat_specular(s.ks).unwrap();
    ctx.mat_shininess(s.shininess).unwrap();
    floor(&mut ctx, 50.0);
    if blocker {
        ctx.create_sphere(s.light * 0.5, 0.2).unwrap();
    }
    ctx.end_scene().unwrap()
}

#[test]
fn plane_under_point_light_matches_closed_form() {
    let s = setup();
    let scene = lit_scene(&s, false);
    let eye = Vec3::new(-2.0, 1.5, 3.0);
    for p in [
        Vec3::new(0.3, 0.0, 0.1),
        Vec3::new(-1.0, 0.0, -2.0),
        Vec3::new(2.5, 0.0, 1.0),
    ] {
        let got = trace(&scene, 1, eye, p);
        let n = Vec3::Y;
        let to_light = s.light - p;
        let d = to_light.length();
        let l = to_light / d;
        let v = (eye - p).normalize();
        let h = (l + v).normalize();
        let att = 1.0 / (s.k[0] + s.k[1] * d + s.k[2] * d * d);
        let rgb = |c: Rgba| c.truncate();
        let expected = rgb(s.ka) * rgb(s.scene_ambient)
            + (rgb(s.ka) * rgb(s.la)
                + rgb(s.kd) * rgb(s.ld) * n.dot(l)
                + rgb(s.ks) * rgb(s.ls) * n.dot(h).powf(s.shininess))
                * att;
        let expected = expected.clamp(Vec3::ZERO, Vec3::ONE);
        assert!(
            (got.truncate() - expected).abs().max_element() < TOL,
            "at {p:?}: {got:?} vs {expected:?}"
        );
        assert_eq!(got.w, s.kd.w, "alpha is the diffuse alpha");
    }
}

#[test]
fn point_in_full_shadow_gets_exactly_the_ambient_terms() {
    let s = setup();
    let scene = lit_scene(&s, true);
    // The point straight below the blocker, on the line to the light.
    let p = Vec3::new(0.0, 0.0, 0.0);
    let blocker_centre = s.light * 0.5;
    let dir_to_light = (s.light - p).normalize();
    assert!(
        (blocker_centre - p).cross(dir_to_light).length() < 0.2,
        "the blocker is on the light's line"
    );
    let got = trace(&scene, 1, Vec3::new(-2.0, 1.5, 3.0), p);
    let d = (s.light - p).length();
    let att = 1.0 / (s.k[0] + s.k[1] * d + s.k[2] * d * d);
    let expected =
        s.ka.truncate() * s.scene_ambient.truncate() + s.ka.truncate() * s.la.truncate() * att;
    assert!(
        (got.truncate() - expected).abs().max_element() < TOL,
        "{got:?} vs {expected:?}"
    );
}

#[test]
fn spot_cone_and_directional_light() {
    // A spot pointing straight down with a 30° cutoff lights the floor inside the cone only;
    // outside it even the light's ambient term vanishes (GL's rule).
    let mut ctx = Context::default();
    ctx.begin_scene().unwrap();
    ctx.light_ambient(rgba(0.25, 0.25, 0.25, 1.0)).unwrap();
    ctx.light_position(Vec4::new(0.0, 2.0, 0.0, 1.0)).unwrap();
    ctx.spot_direction(Vec3::new(0.0, -1.0, 0.0)).unwrap();
    ctx.spot_cutoff(30.0).unwrap();
    ctx.spot_exponent(2.0).unwrap();
    ctx.mat_ambient(rgba(1.0, 1.0, 1.0, 1.0)).unwrap();
    floor(&mut ctx, 10.0);
    let scene = ctx.end_scene().unwrap();
    let eye = Vec3::new(0.0, 5.0, 5.0);
    let inside = trace(&scene, 1, eye, Vec3::new(0.5, 0.0, 0.0));
    let c = (2.0 / (0.25 as Real + 4.0).sqrt()).powf(2.0); // cos of the angle off the axis, ^2
    let expected = (0.25 + 0.8 * (2.0 / (4.25 as Real).sqrt())) * c;
    assert!(
        (inside.x - expected).abs() < TOL,
        "{inside:?} vs {expected}"
    );
    let outside = trace(&scene, 1, eye, Vec3::new(3.0, 0.0, 0.0));
    assert_eq!(outside.truncate(), Vec3::ZERO);
}

#[test]
fn lighting_disabled_returns_material_diffuse() {
    let mut ctx = Context::default();
    ctx.lighting_enabled(false).unwrap();
    ctx.begin_scene().unwrap();
    ctx.mat_diffuse(rgba(0.1, 0.7, 0.3, 0.5)).unwrap();
    floor(&mut ctx, 10.0);
    let scene = ctx.end_scene().unwrap();
    let c = trace(&scene, 6, Vec3::new(0.0, 2.0, 2.0), Vec3::ZERO);
    assert_eq!(c, rgba(0.1, 0.7, 0.3, 0.5));
}

/// A glass sphere (transmission 1, no local colour) in front of a tiny bright target.
fn glass_scene(ior: Real) -> Arc<Scene> {
    let mut ctx = Context::default();
    ctx.begin_scene().unwrap();
    ctx.enable_light(0, false).unwrap();
    ctx.mat_ambient(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
    ctx.mat_diffuse(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
    ctx.mat_transmission(1.0).unwrap();
    ctx.mat_refraction(ior).unwrap();
    ctx.create_sphere(Vec3::new(0.0, 0.0, -5.0), 1.0).unwrap();
    ctx.mat_transmission(0.0).unwrap();
    ctx.mat_emission(rgba(0.0, 1.0, 0.0, 1.0)).unwrap();
    ctx.create_sphere(Vec3::new(0.0, 0.0, -20.0), 0.01).unwrap();
    ctx.end_scene().unwrap()
}

#[test]
fn ray_through_glass_sphere_centre_leaves_undeflected() {
    let scene = glass_scene(1.5);
    let c = trace(
        &scene,
        6,
        Vec3::new(0.0, 0.0, 10.0),
        Vec3::new(0.0, 0.0, -20.0),
    );
    assert_eq!(
        c.y, 1.0,
        "the target on the axis is seen through the sphere: {c:?}"
    );
    // A ray a little off the axis is bent away from the tiny target.
    let off = trace(
        &scene,
        6,
        Vec3::new(0.0, 0.0, 10.0),
        Vec3::new(0.0, 0.3, -5.0),
    );
    assert_eq!(off.y, 0.0);
}

#[test]
fn total_internal_reflection_past_the_critical_angle() {
    // A ray inside a glass slab (a wide box) meets the top face at angle a. Above the slab is
    // a green emitter. Below the critical angle asin(1/1.5) the ray leaves and sees green;
    // past it all of it is reflected and stays in the slab, which has no colour of its own.
    let mut ctx = Context::default();
    ctx.begin_scene().unwrap();
    ctx.enable_light(0, false).unwrap();
    ctx.mat_ambient(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
    ctx.mat_diffuse(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
    ctx.mat_transmission(1.0).unwrap();
    ctx.mat_refraction(1.5).unwrap();
    ctx.create_box(Vec3::ZERO, Vec3::new(1000.0, 1.0, 1000.0), None)
        .unwrap();
    ctx.mat_transmission(0.0).unwrap();
    ctx.mat_emission(rgba(0.0, 1.0, 0.0, 1.0)).unwrap();
    ctx.create_polygon(&[
        Vec3::new(-1e4, 5.0, -1e4),
        Vec3::new(-1e4, 5.0, 1e4),
        Vec3::new(1e4, 5.0, 1e4),
        Vec3::new(1e4, 5.0, -1e4),
    ])
    .unwrap();
    let scene = ctx.end_scene().unwrap();
    let critical = (1.0 / 1.5 as Real).asin();
    let at = |a: Real| {
        let dir = Vec3::new(a.sin(), a.cos(), 0.0);
        Tracer::new(&scene, 8, 1.0 / 255.0).trace_primary(&Ray::new(Vec3::ZERO, dir))
    };
    assert_eq!(at(critical - 0.02).y, 1.0);
    assert_eq!(at(critical + 0.02).y, 0.0);
}

#[test]
fn facing_mirrors_stop_at_the_depth_limit() {
    // Two parallel mirrors at z = ±1, unlit, with this emission and reflectivity.
    let mirrors = |emission: Real, reflectivity: Real| {
        let mut ctx = Context::default();
        ctx.begin_scene().unwrap();
        ctx.enable_light(0, false).unwrap();
        ctx.mat_ambient(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
        ctx.mat_emission(rgba(emission, 0.0, 0.0, 1.0)).unwrap();
        ctx.mat_reflectivity(reflectivity).unwrap();
        for z in [-1.0, 1.0] {
            let corner = |x: Real, y: Real| Vec3::new(x, y, z);
            ctx.create_polygon(&[
                corner(-5.0, -5.0),
                corner(5.0, -5.0),
                corner(5.0, 5.0),
                corner(-5.0, 5.0),
            ])
            .unwrap();
        }
        ctx.end_scene().unwrap()
    };
    // Emission 0.1 each: a ray bouncing between them collects 0.1 per hit, and there are
    // exactly `max_depth` hits.
    let scene = mirrors(0.1, 1.0);
    for depth in [1, 3, 6, 9] {
        let mut tracer = Tracer::new(&scene, depth, 1.0 / 255.0);
        let c = tracer.trace_primary(&Ray::new(Vec3::ZERO, Vec3::Z));
        assert!(
            (c.x - 0.1 * depth as Real).abs() < 1e-5,
            "depth {depth}: {c:?}"
        );
        assert_eq!(tracer.counts.secondary, depth as u64 - 1);
    }
    // The 1/255 cutoff stops a path whose weight falls below it: reflectivity 0.1 gives weights
    // 0.1, 0.01, 0.001 (< 1/255), so only three hits, whatever the depth limit.
    let scene = mirrors(0.0, 0.1);
    let mut tracer = Tracer::new(&scene, 20, 1.0 / 255.0);
    tracer.trace_primary(&Ray::new(Vec3::ZERO, Vec3::Z));
    assert_eq!(tracer.counts.secondary, 2);
}

#[test]
fn shadows_pass_through_transmitting_surfaces() {
    // A directional light straight down, a glass sphere (t = 0.5) above the floor: the floor
    // under the sphere gets diffuse × 0.5² (two crossings); the ambient is not shadowed.
    let mut ctx = Context::default();
    ctx.begin_scene().unwrap();
    ctx.light_ambient(rgba(0.1, 0.1, 0.1, 1.0)).unwrap();
    ctx.light_position(Vec4::new(0.0, 1.0, 0.0, 0.0)).unwrap();
    ctx.mat_ambient(rgba(1.0, 1.0, 1.0, 1.0)).unwrap();
    ctx.mat_diffuse(rgba(0.5, 0.5, 0.5, 1.0)).unwrap();
    floor(&mut ctx, 20.0);
    ctx.mat_transmission(0.5).unwrap();
    ctx.create_sphere(Vec3::new(0.0, 2.0, 0.0), 1.0).unwrap();
    let scene = ctx.end_scene().unwrap();
    let eye = Vec3::new(0.0, 0.5, 5.0);
    let shadowed = trace(&scene, 1, eye, Vec3::new(0.0, 0.0, 0.0));
    let lit = trace(&scene, 1, eye, Vec3::new(3.0, 0.0, 0.0));
    assert!((lit.x - (0.1 + 0.5)).abs() < TOL, "{lit:?}");
    assert!(
        (shadowed.x - (0.1 + 0.5 * 0.25)).abs() < TOL,
        "{shadowed:?}"
    );
}

#[test]
fn ellipsoid_under_nonuniform_modelview() {
    // scale(1, 2, 1) makes a unit sphere an ellipsoid 2 tall; a directional light along +x
    // lights it by n·l with the ellipsoid's normal.
    let mut ctx = Context::default();
    ctx.begin_scene().unwrap();
    ctx.light_position(Vec4::new(1.0, 0.0, 0.0, 0.0)).unwrap();
    ctx.mat_ambient(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
    ctx.mat_diffuse(rgba(1.0, 1.0, 1.0, 1.0)).unwrap();
    ctx.matrix_mode(MatrixMode::ModelView).unwrap();
    ctx.scale(1.0, 2.0, 1.0).unwrap();
    ctx.create_sphere(Vec3::ZERO, 1.0).unwrap();
    let scene = ctx.end_scene().unwrap();
    // The point (x, y, z) = (0.6, 1.0, sqrt(1 - 0.36 - 0.25)) on x² + y²/4 + z² = 1.
    let (x, y): (Real, Real) = (0.6, 1.0);
    let z: Real = (1.0 - x * x - y * y / 4.0).sqrt();
    let p = Vec3::new(x, y, z);
    let c = trace(&scene, 1, p + Vec3::new(0.0, 0.0, 5.0), p);
    let n = Vec3::new(x, y / 4.0, z).normalize();
    assert!((c.x - n.x).abs() < 1e-6, "{c:?} vs {n:?}");
}

#[test]
fn a_texture_modulates_ambient_and_diffuse() {
    // A checker (white / 0.5 grey, 4 squares per unit) on a floor lit straight from above: the
    // lit colour is (ka·a_cs + kd·l_d·n·l) × texel, square by square.
    use srt_core::texture::Texture;
    let mut ctx = Context::default();
    ctx.light_model_ambient(rgba(0.2, 0.2, 0.2, 1.0)).unwrap();
    ctx.begin_scene().unwrap();
    ctx.light_position(Vec4::new(0.0, 1.0, 0.0, 0.0)).unwrap();
    let checker =
        Texture::checker(rgba(1.0, 1.0, 1.0, 1.0), rgba(0.5, 0.5, 0.5, 1.0), 4.0).unwrap();
    let id = ctx.create_texture(checker).unwrap();
    assert_eq!(
        ctx.bind_texture(Some(id + 1)),
        Err(srt_api::ApiError::InvalidValue)
    );
    ctx.bind_texture(Some(id)).unwrap();
    floor(&mut ctx, 10.0);
    let scene = ctx.end_scene().unwrap();
    let base = 0.2 * 0.2 + 0.8;
    // The floor's uv is its plane coordinates from its first vertex: find a point in each kind
    // of square by probing along x.
    let eye = Vec3::new(0.0, 3.0, 0.0);
    let values: Vec<Real> = (0..16)
        .map(|k| {
            trace(
                &scene,
                1,
                eye,
                Vec3::new(0.03 + k as Real * 0.125, 0.0, 0.06),
            )
            .x
        })
        .collect();
    assert!(values.iter().any(|v| (v - base).abs() < TOL), "{values:?}");
    assert!(
        values.iter().any(|v| (v - base * 0.5).abs() < TOL),
        "{values:?}"
    );
    assert!(
        values
            .iter()
            .all(|v| (v - base).abs() < TOL || (v - base * 0.5).abs() < TOL),
        "{values:?}"
    );
}

#[test]
fn a_textured_sphere_shows_its_texture() {
    // The shader asks a sphere for its (trigonometric) texture coordinates only when the
    // material has a texture: a checker of 8 squares per unit of (u, v) on a sphere lit from
    // the eye must show both of its colours, and the same sphere untextured only one.
    use srt_core::texture::Texture;
    let render = |textured: bool| {
        let mut ctx = Context::default();
        ctx.light_model_ambient(rgba(0.0, 0.0, 0.0, 1.0)).unwrap();
        ctx.begin_scene().unwrap();
        ctx.light_position(Vec4::new(0.0, 0.0, 1.0, 0.0)).unwrap();
        if textured {
            let checker =
                Texture::checker(rgba(1.0, 1.0, 1.0, 1.0), rgba(0.25, 0.25, 0.25, 1.0), 8.0)
                    .unwrap();
            let id = ctx.create_texture(checker).unwrap();
            ctx.bind_texture(Some(id)).unwrap();
        }
        ctx.create_sphere(Vec3::new(0.0, 0.0, -5.0), 1.0).unwrap();
        let scene = ctx.end_scene().unwrap();
        // Rays at the sphere's centre region: the diffuse term is near its peak there, so the
        // checker's factor of four shows as two clusters of values.
        (0..64)
            .map(|k| {
                let x = (k % 8) as Real * 0.05 - 0.175;
                let y = (k / 8) as Real * 0.05 - 0.175;
                trace(&scene, 1, Vec3::ZERO, Vec3::new(x, y, -4.0)).x
            })
            .collect::<Vec<Real>>()
    };
    let bright = |v: &[Real]| v.iter().filter(|&&x| x > 0.6).count();
    let dark = |v: &[Real]| v.iter().filter(|&&x| x < 0.3).count();
    let with = render(true);
    assert!(bright(&with) > 0 && dark(&with) > 0, "{with:?}");
    let without = render(false);
    assert_eq!(dark(&without), 0, "{without:?}");
}

#[test]
fn aov_channels_give_depth_normal_and_id() {
    use srt_core::render::Aov;
    let mut ctx = Context::with_size(33, 33).unwrap();
    ctx.begin_scene().unwrap();
    ctx.matrix_mode(MatrixMode::Projection).unwrap();
    ctx.translate(0.0, 0.0, 5.0).unwrap();
    ctx.matrix_mode(MatrixMode::ModelView).unwrap();
    ctx.create_sphere(Vec3::new(3.0, 3.0, -20.0), 0.5).unwrap();
    ctx.create_sphere(Vec3::ZERO, 1.0).unwrap();
    ctx.end_scene().unwrap();
    let at_centre = |ctx: &mut Context, aov| {
        ctx.aov(Some(aov)).unwrap();
        let img = ctx.render().unwrap().image;
        (img.pixel(16, 16), img.pixel(0, 0))
    };
    let (depth, none) = at_centre(&mut ctx, Aov::Depth);
    assert!(
        (depth[0] - 4.0).abs() < 1e-5,
        "the front of the unit sphere is 4 in front of the camera: {depth:?}"
    );
    assert!(none[0].is_infinite());
    let (normal, _) = at_centre(&mut ctx, Aov::Normal);
    assert!((normal[2] - 1.0).abs() < 1e-5, "{normal:?}");
    let (id, none) = at_centre(&mut ctx, Aov::Id);
    assert_eq!(
        (id[0], none[0]),
        (2.0, 0.0),
        "the second shape, and nothing"
    );
}
