//! Closed-form checks of the specular models and of coloured transmission, through the API a
//! user calls: each rendered pixel of a plane against the formula at the point its ray hits.

use srt_api::{ApiError, Context, MatrixMode};
use srt_core::light::Light;
use srt_core::material::{Material, SpecularModel};
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::scene::Scene;
use std::sync::Arc;

/// Images hold `f32`; with `Real = f32` the exponent amplifies rounding more.
const TOL: Real = if cfg!(feature = "single") { 2e-4 } else { 2e-6 };
const SIZE: u32 = 33;
const BLACK: Rgba = Rgba::new(0.0, 0.0, 0.0, 1.0);

/// A context with a 40° lens looking from `eye` at the origin with `up` upward.
fn context(eye: Vec3, up: Vec3) -> Context {
    let mut ctx = Context::with_size(SIZE, SIZE).unwrap();
    ctx.perspective(40.0, 1.0, 0.1).unwrap();
    ctx.look_at(eye, Vec3::ZERO, up).unwrap();
    ctx
}

/// The square `[-half, half]²` in the plane `z`, facing +z.
fn square(ctx: &mut Context, half: Real, z: Real) {
    ctx.create_polygon(&[
        Vec3::new(-half, -half, z),
        Vec3::new(half, -half, z),
        Vec3::new(half, half, z),
        Vec3::new(-half, half, z),
    ])
    .unwrap();
}

/// Renders the ended scene; for every pixel whose ray hits shape 0, the plane z = 0, calls
/// `check(point, eye, pixel)`.
fn each_plane_pixel(ctx: &mut Context, mut check: impl FnMut(Vec3, Vec3, [f32; 4])) -> usize {
    let scene: Arc<Scene> = ctx.scene().unwrap().clone();
    let image = ctx.render().unwrap().image;
    let rays = scene.camera().ray_generator(SIZE, SIZE).unwrap();
    let mut seen = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let ray = rays.ray(x as Real + 0.5, y as Real + 0.5);
            let Some((0, t)) = scene.intersect(&ray, 0.0, Real::INFINITY) else {
                continue;
            };
            seen += 1;
            check(ray.at(t), ray.origin, image.pixel(x, y));
        }
    }
    seen
}

/// A plane lit only by a white specular light at (1, 1, 2), seen from (-1, -1, 2): the mirror
/// point is the origin, in the middle of the image.
fn highlight(setup: impl FnOnce(&mut Context)) -> Context {
    let mut ctx = context(Vec3::new(-1.0, -1.0, 2.0), Vec3::Z);
    ctx.begin_scene().unwrap();
    ctx.light_position(Vec4::new(1.0, 1.0, 2.0, 1.0)).unwrap();
    ctx.light_diffuse(BLACK).unwrap();
    ctx.light_specular(Rgba::ONE).unwrap();
    ctx.mat_ambient(BLACK).unwrap();
    ctx.mat_diffuse(BLACK).unwrap();
    ctx.mat_specular(Rgba::new(0.9, 0.9, 0.9, 1.0)).unwrap();
    setup(&mut ctx);
    square(&mut ctx, 50.0, 0.0);
    ctx.end_scene().unwrap();
    ctx
}

#[test]
fn phong_highlight_is_the_mirrored_light_against_the_viewer() {
    let mut ctx = highlight(|ctx| {
        ctx.mat_specular_model(SpecularModel::Phong).unwrap();
        // Above GL's 128: the material has no limit, only the GL-style call does.
        assert_eq!(ctx.mat_shininess(200.0), Err(ApiError::InvalidValue));
        ctx.get_error();
        ctx.mat_specular_exponent(200.0).unwrap();
    });
    let light = Vec3::new(1.0, 1.0, 2.0);
    let (mut brightest, mut darkest): (Real, Real) = (0.0, 1.0);
    let seen = each_plane_pixel(&mut ctx, |p, eye, c| {
        let (l, v) = ((light - p).normalize(), (eye - p).normalize());
        let r = Vec3::Z * (2.0 * l.z) - l; // 2 (N·L) N - L
        let expected = 0.9 * r.dot(v).max(0.0).powf(200.0);
        brightest = brightest.max(expected);
        darkest = darkest.min(expected);
        for ch in 0..3 {
            assert!(
                (c[ch] as Real - expected).abs() < TOL,
                "at {p}: {c:?} against {expected}"
            );
        }
    });
    assert!(seen > 500, "the plane fills the view ({seen} pixels)");
    assert!(
        brightest > 0.85 && darkest < 0.01,
        "the highlight and its falloff are in view: {brightest} .. {darkest}"
    );
}

#[test]
fn blinn_phong_is_the_default_and_differs_from_phong() {
    let mut ctx = highlight(|ctx| ctx.mat_shininess(100.0).unwrap());
    assert_eq!(
        ctx.material().specular_model,
        SpecularModel::BlinnPhong,
        "GL's model unless asked"
    );
    let light = Vec3::new(1.0, 1.0, 2.0);
    let mut most_apart: Real = 0.0;
    each_plane_pixel(&mut ctx, |p, eye, c| {
        let (l, v) = ((light - p).normalize(), (eye - p).normalize());
        let blinn = 0.9 * (l + v).normalize().z.max(0.0).powf(100.0);
        let r = Vec3::Z * (2.0 * l.z) - l;
        let phong = 0.9 * r.dot(v).max(0.0).powf(100.0);
        most_apart = most_apart.max((blinn - phong).abs());
        assert!(
            (c[0] as Real - blinn).abs() < TOL,
            "at {p}: {c:?} against {blinn}"
        );
    });
    assert!(most_apart > 0.3, "the two models differ here: {most_apart}");
}

/// A white floor lit by a white point light at (0, 0, 10) through a filter of transmission
/// 0.5 and colour (1, 0.5, 0.25) made by `filter`; each floor pixel is `(N·L) · S` with `S` the
/// product of `0.5 · colour` over the crossings that `crossings(p)` counts, or `None` for a
/// point too near the filter's edge to say.
fn tinted_shadow(filter: impl FnOnce(&mut Context), crossings: impl Fn(Vec3) -> Option<i32>) {
    let light = Vec3::new(0.0, 0.0, 10.0);
    let mut ctx = context(Vec3::new(0.0, -4.0, 3.0), Vec3::Z);
    ctx.begin_scene().unwrap();
    ctx.light_position(light.extend(1.0)).unwrap();
    ctx.light_specular(BLACK).unwrap();
    ctx.mat_ambient(BLACK).unwrap();
    ctx.mat_diffuse(Rgba::ONE).unwrap();
    square(&mut ctx, 50.0, 0.0);
    ctx.mat_diffuse(BLACK).unwrap();
    ctx.mat_transmission(0.5).unwrap();
    ctx.mat_filter(Vec3::new(1.0, 0.5, 0.25)).unwrap();
    filter(&mut ctx);
    ctx.end_scene().unwrap();
    let tint = Vec3::new(1.0, 0.5, 0.25) * 0.5;
    let mut shadowed = 0;
    let mut lit = 0;
    each_plane_pixel(&mut ctx, |p, _, c| {
        let Some(n) = crossings(p) else { return };
        let s = Vec3::new(tint.x.powi(n), tint.y.powi(n), tint.z.powi(n));
        let expected = s * (light - p).normalize().z;
        if n > 0 {
            shadowed += 1;
        } else {
            lit += 1;
        }
        for ch in 0..3 {
            assert!(
                (c[ch] as Real - expected[ch]).abs() < TOL,
                "at {p} ({n} crossings): {c:?} against {expected}"
            );
        }
    });
    assert!(shadowed > 20 && lit > 20, "{shadowed} shadowed, {lit} lit");
}

#[test]
fn a_filter_tints_the_shadow_once_per_crossing() {
    // A square at z = 1: the segment to the light crosses it at 0.9 · p.
    tinted_shadow(
        |ctx| square(ctx, 1.0, 1.0),
        |p| {
            let edge = (p * 0.9).truncate().abs().max_element();
            match edge {
                e if (e - 1.0).abs() < 0.02 => None,
                e => Some(i32::from(e < 1.0)),
            }
        },
    );
}

#[test]
fn a_glass_sphere_tints_the_shadow_twice() {
    let (centre, radius) = (Vec3::new(0.0, 0.0, 2.0), 0.5);
    tinted_shadow(
        |ctx| ctx.create_sphere(centre, radius).unwrap(),
        |p| {
            // The distance from the sphere's centre to the segment from p to the light.
            let d = (Vec3::new(0.0, 0.0, 10.0) - p).normalize();
            let closest = p + d * (centre - p).dot(d);
            match (closest - centre).length() {
                r if (r - radius).abs() < 0.02 => None,
                r => Some(if r < radius { 2 } else { 0 }),
            }
        },
    );
}

#[test]
fn a_filter_tints_what_is_seen_through_it() {
    let mut ctx = context(Vec3::new(0.0, 0.0, 5.0), Vec3::Y);
    ctx.clear_color(Rgba::ONE).unwrap();
    ctx.begin_scene().unwrap();
    ctx.mat_ambient(BLACK).unwrap();
    ctx.mat_diffuse(BLACK).unwrap();
    ctx.mat_transmission(0.5).unwrap();
    ctx.mat_filter(Vec3::new(1.0, 0.5, 0.25)).unwrap();
    square(&mut ctx, 1.0, 0.0);
    ctx.end_scene().unwrap();
    let c = ctx.render().unwrap().image.pixel(SIZE / 2, SIZE / 2);
    let expected = [0.5, 0.25, 0.125];
    for ch in 0..3 {
        assert!((c[ch] - expected[ch]).abs() < 1e-6, "{c:?}");
    }
}

#[test]
fn material_setters_check_their_values() {
    let mut ctx = Context::default();
    assert_eq!(ctx.mat_specular_exponent(-1.0), Err(ApiError::InvalidValue));
    assert_eq!(
        ctx.mat_specular_exponent(Real::NAN),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(
        ctx.mat_filter(Vec3::new(1.0, -0.5, 0.0)),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(
        ctx.material().filter,
        Vec3::ONE,
        "a refused call changes nothing"
    );
    ctx.get_error();
    let m = Material {
        shininess: 100000.0,
        specular_model: SpecularModel::Phong,
        filter: Vec3::new(0.2, 0.4, 0.6),
        ..Material::default()
    };
    ctx.set_material(m).unwrap();
    assert_eq!(
        *ctx.material(),
        m,
        "a loader's material is not held to GL's 128"
    );
    let bad = Material {
        filter: Vec3::new(Real::INFINITY, 0.0, 0.0),
        ..m
    };
    assert_eq!(ctx.set_material(bad), Err(ApiError::InvalidValue));
}

#[test]
fn added_lights_join_the_numbered_ones_for_one_scene() {
    let mut ctx = Context::default();
    let light = Light {
        position: Vec4::new(1.0, 2.0, 3.0, 1.0),
        ..Light::gl_default(0)
    };
    assert_eq!(ctx.add_light(light), Err(ApiError::InvalidOperation));
    ctx.get_error();
    ctx.begin_scene().unwrap();
    ctx.translate(10.0, 0.0, 0.0).unwrap();
    for _ in 0..40 {
        ctx.add_light(light).unwrap();
    }
    let bad = Light {
        spot_cutoff: 100.0,
        ..light
    };
    assert_eq!(ctx.add_light(bad), Err(ApiError::InvalidValue));
    ctx.matrix_mode(MatrixMode::ModelView).unwrap();
    let scene = ctx.end_scene().unwrap();
    let lights = &scene.parts().lights;
    assert_eq!(lights.len(), 41, "light 0 and the 40 added");
    assert_eq!(
        lights[1].position,
        Vec4::new(11.0, 2.0, 3.0, 1.0),
        "moved by the modelview"
    );
    ctx.begin_scene().unwrap();
    let next = ctx.end_scene().unwrap();
    assert_eq!(
        next.parts().lights.len(),
        1,
        "added lights belong to their scene"
    );
}
