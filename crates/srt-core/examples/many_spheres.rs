//! Builds and renders a scene of many random spheres, printing the build and render times:
//! `cargo run --release -p srt-core --example many_spheres -- [COUNT] [WIDTHxHEIGHT]`
//! (100,000 spheres at 640x480 by default). Writes `many_spheres.png`.

use srt_core::camera::{Camera, Lens};
use srt_core::image::PngOptions;
use srt_core::material::Material;
use srt_core::math::{Mat4, Real, Rgba, Transform, Vec3, Vec4};
use srt_core::render::{hash3, render, RenderSettings};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::{Shape, Sphere};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let count: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let (width, height) = args
        .next()
        .and_then(|s| {
            s.split_once('x')
                .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
        })
        .unwrap_or((640, 480));
    let start = Instant::now();
    let mut parts = SceneParts::default();
    let unit = |i: u64, k: u64| (hash3(1, i, k) >> 11) as Real / (1u64 << 53) as Real;
    let side = (count as Real).cbrt() * 2.0;
    for i in 0..count as u64 {
        let c = Vec3::new(unit(i, 0) - 0.5, unit(i, 1) - 0.5, unit(i, 2) - 0.5) * side;
        let m = Material {
            diffuse: Rgba::new(unit(i, 3), unit(i, 4), unit(i, 5), 1.0),
            reflectivity: if i % 7 == 0 { 0.5 } else { 0.0 },
            ..Material::default()
        };
        let id = parts.add_material(m);
        let sphere =
            Sphere::new(&Transform::IDENTITY, c, 0.3 + 0.4 * unit(i, 6)).expect("positive radius");
        parts.add_shape(Shape::Sphere(sphere), id);
    }
    parts.lights[0].position = Vec4::new(1.0, 2.0, 3.0, 0.0);
    parts.ambient = Rgba::new(0.2, 0.2, 0.2, 1.0);
    parts.camera = Camera {
        pose: Mat4::from_translation(Vec3::new(0.0, 0.0, side * 1.2)),
        lens: Lens::Perspective {
            fovy_degrees: 45.0,
            aspect: None,
            near: 0.1,
        },
    };
    let made = start.elapsed();
    let t = Instant::now();
    let scene = Scene::new(parts).expect("consistent parts");
    let built = t.elapsed();
    let out = render(
        &scene,
        &RenderSettings {
            width,
            height,
            ..RenderSettings::default()
        },
    )
    .expect("renders");
    out.image
        .write_png("many_spheres.png".as_ref(), PngOptions::default())
        .expect("writes");
    println!(
        "{count} spheres: made in {:.3} s, BVH ({} nodes) built in {:.3} s, {width}x{height} rendered in {:.3} s ({} rays, {:.2} Mrays/s)",
        made.as_secs_f64(),
        scene.bvh_nodes(),
        built.as_secs_f64(),
        out.elapsed.as_secs_f64(),
        out.rays.total(),
        out.rays.total() as f64 / out.elapsed.as_secs_f64() / 1e6
    );
}
