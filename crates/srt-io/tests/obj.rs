#![allow(clippy::unnecessary_cast)] // `Real` is f32 or f64
//! The OBJ/MTL loader, tested by the calls it makes (a recording sink), its errors, and a
//! real mesh when ../shared/data/meshes is there.

mod common;

use common::{Call, Recorder};
use proptest::prelude::*;
use srt_api::Context;
use srt_core::material::Material;
use srt_core::math::Vec3;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn load(name: &str) -> (srt_io::LoadReport, Vec<Call>) {
    let path = data(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut rec = Recorder::default();
    let report = srt_io::load_obj(&path, &text, Default::default(), &mut rec).unwrap();
    (report, rec.0)
}

#[test]
fn faces_indices_materials_and_smoothing() {
    let (report, calls) = load("shapes.obj");
    let tris: Vec<&Call> = calls
        .iter()
        .filter(|c| matches!(c, Call::Triangle(..)))
        .collect();
    let polys: Vec<&Call> = calls
        .iter()
        .filter(|c| matches!(c, Call::Polygon(..)))
        .collect();
    // f v/t/n, f -7//1 (negative), f v/t in a smoothing group (computed normals): 3 triangles;
    // the planar quad in a smoothing group gets normals, so it is ear clipped (2 triangles);
    // the flat concave pentagon stays one polygon.
    assert_eq!(tris.len(), 5, "{calls:#?}");
    assert_eq!(polys.len(), 1);
    assert!(matches!(tris[0], Call::Triangle(_, true)), "explicit vn");
    assert!(
        matches!(tris[1], Call::Triangle(p, true) if p[0] == Vec3::ZERO && p[2] == Vec3::new(1.0, 1.0, 0.0)),
        "negative indices"
    );
    assert!(
        matches!(tris[2], Call::Triangle(_, true)),
        "smoothing group 1 computes normals"
    );
    assert!(
        matches!(polys[0], Call::Polygon(p) if p.len() == 5 && p[4] == Vec3::new(0.0, 2.0, 0.0)),
        "the continued vertex"
    );
    // Materials, in order: glass, the default for the unknown one, red.
    let ms: Vec<&Material> = calls
        .iter()
        .filter_map(|c| {
            if let Call::Material(m) = c {
                Some(m)
            } else {
                None
            }
        })
        .collect();
    assert_eq!(ms.len(), 3);
    let (glass, red) = (ms[0], ms[2]);
    assert!(
        (glass.reflectivity - 0.1).abs() < 1e-9
            && (glass.transmission - 0.9).abs() < 1e-9
            && glass.fresnel,
        "illum 7"
    );
    assert_eq!(
        (glass.refraction_index, glass.diffuse.w),
        (1.5, 0.75),
        "Tr alone gives d = 1 - Tr"
    );
    assert_eq!(glass.emission.x, 0.05);
    assert_eq!(
        glass.filter,
        Vec3::new(0.5, 1.0, 0.25),
        "Tf is the filter colour"
    );
    assert_eq!(*ms[1], Material::default());
    assert_eq!(
        (red.shininess, red.diffuse.w, red.ambient.x),
        (500.0, 0.5, 0.1),
        "Ns as given; d wins over Tr"
    );
    assert_eq!(
        red.specular.truncate(),
        Vec3::splat(0.2),
        "one value means grey"
    );
    let messages: Vec<String> = report.warnings.iter().map(|w| w.to_string()).collect();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("material 'nosuch' is not defined")),
        "{messages:?}"
    );
    assert!(
        messages.iter().any(|m| m.contains("unknown statement 'q'")),
        "{messages:?}"
    );
    assert!(
        messages
            .iter()
            .any(|m| m.contains("shapes.mtl:9:8: warning: cannot read the texture")),
        "{messages:?}"
    );
    assert!(
        !calls.iter().any(|c| matches!(c, Call::Texture(_))),
        "no texture is made for a material not used"
    );
}

#[test]
fn map_kd_textures_the_material_and_modulates_the_diffuse_colour() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("obj-texture");
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["shapes.mtl", "checker2.png"] {
        std::fs::copy(data(f), dir.join(f)).unwrap();
    }
    // A square facing +z with uv over [0,1]²; the camera looks straight at it.
    let obj = "mtllib shapes.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl textured\nf 1/1 2/2 3/3 4/4\n";
    let path = dir.join("square.obj");
    let mut rec = Recorder::default();
    srt_io::load_obj(&path, obj, Default::default(), &mut rec).unwrap();
    let textures = rec
        .0
        .iter()
        .filter(|c| matches!(c, Call::Texture(_)))
        .count();
    assert_eq!(textures, 1);
    let m = rec
        .0
        .iter()
        .find_map(|c| {
            if let Call::Material(m) = c {
                Some(*m)
            } else {
                None
            }
        })
        .unwrap();
    assert_eq!(m.texture, Some(0));
    // Rendered with lighting off, the texel colours come through: v = 0 is the image's bottom
    // row (white, blue), v = 1 its top row (red, white).
    let mut ctx = Context::default();
    let options = srt_io::ObjOptions {
        size: (64, 64),
        eye: Some(Vec3::new(0.0, 0.0, 5.0)),
        target: Some(Vec3::ZERO),
        fov: 30.0,
        ..Default::default()
    };
    srt_io::load_obj(&path, obj, options, &mut ctx).unwrap();
    ctx.lighting_enabled(false).unwrap();
    ctx.end_scene().unwrap();
    let img = ctx.render().unwrap().image;
    let near = |p: [f32; 4], c: [f32; 3]| (0..3).all(|i| (p[i] - c[i]).abs() < 0.06);
    // Square edges at ±1 are at pixels 32 ± 32·(1/5)/tan(15°) ≈ 32 ± 23.9: texel centres at ±12.
    assert!(
        near(img.pixel(20, 20), [1.0, 0.0, 0.0]),
        "top left: {:?}",
        img.pixel(20, 20)
    );
    assert!(
        near(img.pixel(44, 44), [0.0, 0.0, 1.0]),
        "bottom right: {:?}",
        img.pixel(44, 44)
    );
    assert!(
        near(img.pixel(44, 20), [1.0, 1.0, 1.0]),
        "top right: {:?}",
        img.pixel(44, 20)
    );
}

fn error(text: &str) -> String {
    srt_io::load_obj(
        Path::new("bad.obj"),
        text,
        Default::default(),
        &mut Recorder::default(),
    )
    .unwrap_err()
    .to_string()
}

#[test]
fn malformed_obj_says_where_and_what() {
    let e = error("v 0 0 0\nv 1 0 x\n");
    assert!(
        e.starts_with("bad.obj:2:7: expected a number in a vertex (v x y z), found 'x'"),
        "{e}"
    );
    let e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    assert!(
        e.starts_with(
            "bad.obj:4:7: expected a vertex index from 1 to 3 (or -1 to -3) in the face vertex '4'"
        ),
        "{e}"
    );
    let e = error("v 0 0 0\nv 1 0 0\nf 1 2\n");
    assert!(
        e.starts_with("bad.obj:3:6: a face needs at least 3 vertices, found 2"),
        "{e}"
    );
    let e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n");
    assert!(e.contains("expected a texture index from 1 to 0"), "{e}");
    let e = error("v 0 0\n");
    assert!(
        e.starts_with("bad.obj:1:6: expected 3 numbers for a vertex (v x y z), found 2"),
        "{e}"
    );
}

#[test]
fn a_missing_material_library_is_a_warning() {
    let mut rec = Recorder::default();
    let report = srt_io::load_obj(
        Path::new("/nonexistent/m.obj"),
        "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        Default::default(),
        &mut rec,
    )
    .unwrap();
    assert_eq!(report.shapes, 1);
    assert!(report.warnings[0]
        .to_string()
        .contains("cannot read the material library"));
}

#[test]
fn the_bunny_loads_and_renders_with_a_plausible_camera() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/meshes/bunny.obj");
    let Ok(text) = std::fs::read_to_string(&path) else {
        // Written to the terminal directly: the test harness would hide an eprintln.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "skipped: the bunny test (../shared/data/meshes is not here)"
        );
        return;
    };
    let mut ctx = Context::default();
    let options = srt_io::ObjOptions {
        size: (160, 120),
        ..Default::default()
    };
    let report = srt_io::load_obj(&path, &text, options, &mut ctx).unwrap();
    assert!(report.shapes > 69_000, "{} triangles", report.shapes);
    let scene = ctx.end_scene().unwrap();
    let img = ctx.render().unwrap().image;
    let bg = scene.parts().background;
    let covered = img
        .pixels()
        .iter()
        .filter(|p| (p[0] - bg.x as f32).abs() > 0.01)
        .count();
    let fraction = covered as f64 / (160.0 * 120.0);
    // Framed: the bunny fills a good part of the image but does not spill off it.
    assert!(
        (0.1..0.7).contains(&fraction),
        "the bunny covers {:.0}% of the image",
        100.0 * fraction
    );
    for x in 0..160 {
        assert!(
            (img.pixel(x, 0)[0] - bg.x as f32).abs() < 0.01
                && (img.pixel(x, 119)[0] - bg.x as f32).abs() < 0.01,
            "touches the edge"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Mutated OBJ text loads or fails with a location; never a panic.
    #[test]
    fn mutated_obj_fails_cleanly(edits in prop::collection::vec((0usize..400, "[ -~\n/]{1,3}"), 1..6)) {
        let mut text = std::fs::read_to_string(data("shapes.obj")).unwrap();
        for (pos, s) in edits {
            let mut p = pos % (text.len() + 1);
            while !text.is_char_boundary(p) { p -= 1; }
            text.insert_str(p, &s);
        }
        let mut ctx = Context::with_size(16, 12).unwrap();
        match srt_io::load_obj(&data("shapes.obj"), &text, srt_io::ObjOptions { size: (16, 12), ..Default::default() }, &mut ctx) {
            Ok(_) => {
                ctx.get_error();
                prop_assert!(ctx.end_scene().is_ok());
            }
            Err(e) => prop_assert!(e.to_string().contains(".obj:") || e.to_string().contains(".mtl:"), "{}", e),
        }
    }
}
