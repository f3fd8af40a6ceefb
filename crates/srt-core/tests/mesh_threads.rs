//! A mesh renders the same bytes with one thread and with two (the BVH build is parallel and
//! deterministic, the render's pixels depend only on their position). The Stanford bunny of
//! `../shared` when it is there, and always a mesh of the test's own (a bumpy torus).

use srt_core::camera::{Camera, Lens};
use srt_core::light::Light;
use srt_core::material::Material;
use srt_core::math::{Aabb, Mat4, Real, Transform, Vec3, Vec4};
use srt_core::render::{render, RenderSettings};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::MeshData;

/// A scene of one mesh, seen from the front, with a point light by the eye and a mirror-ish
/// material (so reflected and shadow rays run too).
fn scene_of(mesh: &MeshData) -> Scene {
    let mut parts = SceneParts::default();
    let m = parts.add_material(Material {
        reflectivity: 0.3,
        ..Material::default()
    });
    let dropped = parts.add_mesh(&Transform::IDENTITY, mesh, m).unwrap();
    assert!(dropped.len() < mesh.triangles.len() / 100);
    let b = Aabb::from_points(mesh.positions.iter().copied());
    let (c, r) = (b.center(), b.extent().length() * 0.5);
    let eye = c + Vec3::new(0.35, 0.25, 1.0).normalize() * (r / (20.0 as Real).to_radians().sin());
    // Camera to world, as gluLookAt's pose.
    let f = (c - eye).normalize();
    let side = f.cross(Vec3::Y).normalize();
    let up = side.cross(f);
    parts.camera = Camera {
        pose: Mat4::from_cols(
            side.extend(0.0),
            up.extend(0.0),
            (-f).extend(0.0),
            eye.extend(1.0),
        ),
        lens: Lens::Perspective {
            fovy_degrees: 40.0,
            aspect: None,
            near: r * 1e-3,
        },
    };
    let mut light = Light::gl_default(0);
    light.position = Vec4::from((eye + Vec3::new(0.0, r, r), 1.0));
    parts.lights = vec![light];
    Scene::new(parts).unwrap()
}

fn bytes(scene: &Scene, threads: usize) -> Vec<u8> {
    let settings = RenderSettings {
        width: 160,
        height: 120,
        threads,
        ..RenderSettings::default()
    };
    render(scene, &settings).unwrap().image.to_rgba8(false)
}

fn torus(n: u32) -> MeshData {
    let mut d = MeshData::default();
    let tau = std::f64::consts::TAU as Real;
    for i in 0..n {
        for j in 0..n {
            let (u, v) = (i as Real / n as Real * tau, j as Real / n as Real * tau);
            let r = 0.35 + 0.03 * (5.0 * u).sin() * (3.0 * v).cos();
            d.positions.push(Vec3::new(
                (1.0 + r * v.cos()) * u.cos(),
                r * v.sin(),
                (1.0 + r * v.cos()) * u.sin(),
            ));
        }
    }
    for i in 0..n {
        for j in 0..n {
            let at = |a: u32, b: u32| (a % n) * n + (b % n);
            d.triangles.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
            d.triangles.push([at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    d
}

/// The `v` and `f` lines of a triangle OBJ (what the bunny file holds).
fn read_obj(text: &str) -> MeshData {
    let mut d = MeshData::default();
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let c: Vec<Real> = w.map(|x| x.parse().unwrap()).collect();
                d.positions.push(Vec3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let i: Vec<u32> = w
                    .map(|x| x.split('/').next().unwrap().parse::<u32>().unwrap() - 1)
                    .collect();
                for k in 1..i.len() - 1 {
                    d.triangles.push([i[0], i[k], i[k + 1]]);
                }
            }
            _ => {}
        }
    }
    d
}

fn same_bytes_for_one_and_two_threads(mesh: &MeshData) {
    let one = bytes(&scene_of(mesh), 1);
    let two = bytes(&scene_of(mesh), 2);
    assert_eq!(one, two);
    // Something was hit: not all pixels are the background.
    let background = &one[..4];
    let lit = one.chunks(4).filter(|p| *p != background).count();
    assert!(lit > one.len() / 4 / 10, "{lit} pixels show the mesh");
}

#[test]
fn a_torus_renders_the_same_bytes_on_one_and_two_threads() {
    same_bytes_for_one_and_two_threads(&torus(120));
}

#[test]
fn the_bunny_renders_the_same_bytes_on_one_and_two_threads() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/meshes/bunny.obj");
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!(
            "skipped: {} is not there (the torus test covers the same)",
            path.display()
        );
        return;
    };
    let mesh = read_obj(&text);
    assert!(mesh.triangles.len() > 69_000);
    same_bytes_for_one_and_two_threads(&mesh);
}
