//! `cargo bench -p srt-core`: BVH build and ray throughput on random spheres and triangles.

use divan::Bencher;
use srt_core::accel::Bvh;
use srt_core::camera::{Camera, Lens};
use srt_core::material::Material;
use srt_core::math::{Aabb, Mat4, Ray, Real, Transform, Vec3};
use srt_core::render::{hash3, render, RenderSettings};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::{Shape, Sphere, Triangle, TriangleAttributes};

fn main() {
    divan::main();
}

fn unit(i: u64, k: u64) -> Real {
    (hash3(5, i, k) >> 40) as Real / (1u64 << 24) as Real
}

fn spheres(n: u64) -> Vec<Shape> {
    let side = (n as Real).cbrt() * 2.0;
    (0..n)
        .map(|i| {
            let c = (Vec3::new(unit(i, 0), unit(i, 1), unit(i, 2)) - 0.5) * side;
            Shape::Sphere(Sphere::new(&Transform::IDENTITY, c, 0.5).unwrap())
        })
        .collect()
}

fn triangles(n: u64) -> Vec<Shape> {
    let side = (n as Real).cbrt() * 2.0;
    (0..n)
        .filter_map(|i| {
            let c = (Vec3::new(unit(i, 0), unit(i, 1), unit(i, 2)) - 0.5) * side;
            let a = Vec3::new(unit(i, 3), unit(i, 4), unit(i, 5)) - 0.5;
            let b = Vec3::new(unit(i, 6), unit(i, 7), unit(i, 8)) - 0.5;
            Triangle::new(
                &Transform::IDENTITY,
                [c, c + a, c + b],
                TriangleAttributes::default(),
            )
            .ok()
            .map(Shape::Triangle)
        })
        .collect()
}

#[divan::bench(args = [10_000, 100_000])]
fn bvh_build(bencher: Bencher, n: u64) {
    let bounds: Vec<Aabb> = triangles(n).iter().map(Shape::bounds).collect();
    bencher.bench(|| Bvh::build(divan::black_box(&bounds)));
}

fn scene_of(shapes: Vec<Shape>) -> Scene {
    let mut parts = SceneParts::default();
    let m = parts.add_material(Material::default());
    let side = (shapes.len() as Real).cbrt() * 2.0;
    for s in shapes {
        parts.add_shape(s, m);
    }
    parts.camera = Camera {
        pose: Mat4::from_translation(Vec3::new(0.0, 0.0, side)),
        lens: Lens::Perspective {
            fovy_degrees: 45.0,
            aspect: None,
            near: 0.1,
        },
    };
    Scene::new(parts).expect("consistent parts")
}

/// Random closest-hit rays from inside the cloud, 10,000 per iteration.
#[divan::bench(args = [10_000, 100_000])]
fn closest_random_rays_triangles(bencher: Bencher, n: u64) {
    let scene = scene_of(triangles(n));
    let side = (n as Real).cbrt() * 2.0;
    let rays: Vec<Ray> = (0..10_000u64)
        .map(|k| {
            let o = (Vec3::new(unit(k, 10), unit(k, 11), unit(k, 12)) - 0.5) * side;
            Ray::new(
                o,
                (Vec3::new(unit(k, 13), unit(k, 14), unit(k, 15)) - 0.5).normalize(),
            )
        })
        .collect();
    bencher
        .counter(divan::counter::ItemsCount::new(rays.len()))
        .bench(|| {
            rays.iter()
                .filter(|r| scene.intersect(r, 0.0, Real::INFINITY).is_some())
                .count()
        });
}

/// A 320x240 render (primary and shadow rays) of 100,000 spheres on all cores.
#[divan::bench(sample_count = 10)]
fn render_100k_spheres(bencher: Bencher) {
    let scene = scene_of(spheres(100_000));
    let settings = RenderSettings {
        width: 320,
        height: 240,
        ..RenderSettings::default()
    };
    bencher.bench(|| render(&scene, &settings).unwrap());
}
