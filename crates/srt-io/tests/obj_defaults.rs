//! What an OBJ file gets when it says nothing about the camera, the lights or its normals:
//! a view that fills the image, a light that follows the camera, and smoothing on request.

use srt_api::Context;
use srt_core::math::{Ray, Real, Vec3};
use srt_core::render::Aov;
use std::path::Path;

fn load(text: &str, options: srt_io::ObjOptions) -> Context {
    let mut ctx = Context::default();
    srt_io::load_obj(Path::new("test.obj"), text, options, &mut ctx).unwrap();
    ctx.end_scene().unwrap();
    ctx
}

/// A closed axis-aligned box from `lo` to `hi` as 12 triangles, faces toward the inside.
fn closed_box(lo: Vec3, hi: Vec3) -> String {
    let mut s = String::new();
    for k in 0..8 {
        let p = |bit: usize, a: Real, b: Real| if k & bit != 0 { b } else { a };
        let (x, y, z) = (p(1, lo.x, hi.x), p(2, lo.y, hi.y), p(4, lo.z, hi.z));
        s += &format!("v {x} {y} {z}\n");
    }
    for f in [
        "1 2 4 3", "5 7 8 6", "1 5 6 2", "3 4 8 7", "1 3 7 5", "2 6 8 4",
    ] {
        let i: Vec<&str> = f.split(' ').collect();
        s += &format!(
            "f {} {} {}\nf {} {} {}\n",
            i[0], i[1], i[2], i[0], i[2], i[3]
        );
    }
    s
}

#[test]
fn the_default_view_fills_the_image_with_the_mesh() {
    // A long bar: framing its bounding sphere would leave most of the width empty.
    let text = closed_box(Vec3::new(-2.0, -0.25, -0.25), Vec3::new(2.0, 0.25, 0.25));
    let mut ctx = load(&text, srt_io::ObjOptions::default());
    ctx.aov(Some(Aov::Id)).unwrap();
    let img = ctx.render().unwrap().image;
    let (w, h) = (img.width(), img.height());
    let hit = |x: u32, y: u32| img.pixel(x, y)[0] > 0.0;
    let columns = (0..w).filter(|&x| (0..h).any(|y| hit(x, y))).count();
    let fill = columns as f64 / w as f64;
    assert!(
        fill > 0.85,
        "the bar fills {:.0} % of the width",
        fill * 100.0
    );
    // ... and nothing is cut off at the borders.
    assert!((0..h).all(|y| !hit(0, y) && !hit(w - 1, y)));
    assert!((0..w).all(|x| !hit(x, 0) && !hit(x, h - 1)));
}

#[test]
fn the_default_light_follows_the_camera_into_a_box() {
    // The camera inside a closed room: a light from outside would leave only the ambient.
    let text = closed_box(Vec3::splat(-5.0), Vec3::splat(5.0));
    let options = srt_io::ObjOptions {
        size: (40, 30),
        eye: Some(Vec3::new(0.0, 0.0, 4.0)),
        target: Some(Vec3::ZERO),
        ..Default::default()
    };
    let mut ctx = load(&text, options);
    let img = ctx.render().unwrap().image;
    let centre = img.pixel(20, 15);
    // Material default: diffuse 0.8 lit head-on, against an ambient of 0.2 × 0.2.
    assert!(centre[0] > 0.5, "the far wall is lit: {centre:?}");
}

/// Two triangles meeting along the x axis at 30 degrees.
const RIDGE: &str = "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 -0.5 -0.8660254\nf 1 3 2\nf 1 2 4\n";

fn shading_normal_near_the_ridge(smooth_angle: Option<Real>) -> Vec3 {
    let options = srt_io::ObjOptions {
        smooth_angle,
        ..Default::default()
    };
    let ctx = load(RIDGE, options);
    let scene = ctx.scene().unwrap();
    let ray = Ray::new(Vec3::new(0.3, 1.0, 0.05), Vec3::new(0.0, -1.0, 0.0));
    let (id, t) = scene.intersect(&ray, 0.0, Real::INFINITY).unwrap();
    assert_eq!(id, 0);
    scene.surface(id, &ray, t).shading_normal.normalize()
}

#[test]
fn smoothing_by_angle_joins_faces_below_the_angle_only() {
    // Flat without smoothing, and with an angle below the ridge's 30 degrees.
    for angle in [None, Some(20.0)] {
        let n = shading_normal_near_the_ridge(angle);
        assert!((n - Vec3::Y).length() < 1e-6, "{angle:?}: {n}");
    }
    // Smoothed at 60: near the shared edge the normal leans halfway (15 degrees) to the
    // other face.
    let n = shading_normal_near_the_ridge(Some(60.0));
    let lean = n.dot(Vec3::Y).acos().to_degrees();
    assert!(
        n.z < 0.0 && (lean - 15.0).abs() < 2.0,
        "{n}: {lean} degrees"
    );
}
