//! The NFF loader, tested by the calls it makes (a recording sink, no rendering), by its
//! errors and warnings, and by fuzzing with arbitrary and mutated files.

use proptest::prelude::*;
use srt_api::Context;
use srt_core::light::Light;
use srt_core::material::{Material, SpecularModel};
use srt_core::math::{Real, Rgba, Vec3, Vec4};

mod common;

use common::{Call, Recorder};

const EVERY_ENTITY: &str = include_str!("data/every_entity.nff");

fn v(x: Real, y: Real, z: Real) -> Vec3 {
    Vec3::new(x, y, z)
}

#[test]
fn every_entity_makes_the_calls_a_user_would() {
    let mut rec = Recorder::default();
    let report = srt_io::load_nff(
        "every_entity.nff",
        EVERY_ENTITY,
        Default::default(),
        &mut rec,
    )
    .unwrap();
    assert_eq!(
        (report.shapes, report.lights, report.size),
        (4, 2, (64, 48))
    );
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    let calls = &rec.0;
    assert_eq!(calls[0], Call::Size(64, 48));
    // The angle spans the image rows from edge to edge, as the SPD's POV writer has it.
    assert_eq!(calls[1], Call::Perspective(40.0, 64.0 / 48.0, 0.5));
    assert_eq!(
        calls[2],
        Call::LookAt(v(0.0, -8.0, 3.0), v(0.0, 0.0, 0.0), v(0.0, 0.0, 1.0))
    );
    assert_eq!(calls[3], Call::Clear(Rgba::new(0.1, 0.2, 0.3, 1.0)));
    assert_eq!(calls[4], Call::Ambient(Rgba::new(0.0, 0.0, 0.0, 1.0)));
    assert_eq!(calls[5], Call::Depth(5));
    assert_eq!(calls[6], Call::Begin);
    assert_eq!(calls[7], Call::Enable(0, false), "only the file's lights");
    // Two lights of intensity 1/sqrt(2), the second tinted, with no ambient.
    let lights: Vec<&Light> = calls
        .iter()
        .filter_map(|c| match c {
            Call::AddLight(l) => Some(l),
            _ => None,
        })
        .collect();
    let i = 1.0 / (2.0 as Real).sqrt();
    assert_eq!(lights.len(), 2);
    assert_eq!(lights[0].diffuse, Rgba::new(i, i, i, 1.0));
    assert_eq!(lights[0].specular, lights[0].diffuse);
    assert_eq!(lights[1].diffuse, Rgba::new(i, i * 0.5, i * 0.25, 1.0));
    assert_eq!(lights[1].position, Vec4::new(-5.0, -5.0, 10.0, 1.0));
    assert!(lights.iter().all(|l| l.ambient.truncate() == Vec3::ZERO));
    // The fills, as the SPD's POV writer maps them: diffuse Kd·rgb, a white Phong highlight
    // Ks with the exponent as given, reflectivity Ks, transmission T through the filter rgb.
    let materials: Vec<&Material> = calls
        .iter()
        .filter_map(|c| {
            if let Call::Material(m) = c {
                Some(m)
            } else {
                None
            }
        })
        .collect();
    assert_eq!(materials.len(), 2);
    assert_eq!(materials[0].diffuse, Rgba::new(0.8, 0.0, 0.0, 1.0));
    assert_eq!(materials[0].specular, Rgba::new(0.2, 0.2, 0.2, 1.0));
    assert_eq!(
        (materials[0].reflectivity, materials[0].shininess),
        (0.2, 20.0)
    );
    assert_eq!(materials[0].specular_model, SpecularModel::Phong);
    assert_eq!(materials[0].ambient.truncate(), Vec3::ZERO);
    assert_eq!(
        (
            materials[1].transmission,
            materials[1].refraction_index,
            materials[1].shininess,
            materials[1].filter
        ),
        (0.5, 1.5, 100000.0, v(0.0, 1.0, 0.0))
    );
    assert!(calls.contains(&Call::Sphere(v(0.0, 0.0, 1.0), 1.0)));
    assert!(calls.contains(&Call::Cone(v(0.0, 0.0, -1.0), 0.5, v(0.0, 0.0, 0.0), 0.25)));
    assert!(calls
        .iter()
        .any(|c| matches!(c, Call::Polygon(p) if p.len() == 6)));
    assert!(
        calls.iter().any(|c| matches!(c, Call::Triangle(_, true))),
        "pp makes smooth triangles"
    );
    assert!(!calls.contains(&Call::End), "the caller ends the scene");
}

#[test]
fn a_three_vertex_polygon_is_a_flat_triangle_and_a_degenerate_one_a_polygon() {
    // Triangles take the watertight test; a `p 3` the triangle test refuses is handed to
    // create_polygon, which tells why (the degenerate-entity test reads that message).
    let text = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 8\n\
                p 3\n0 0 0\n1 0 0\n0 1 0\np 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    let mut sink = Recorder::default();
    srt_io::load_nff("t.nff", text, Default::default(), &mut sink).unwrap();
    let shapes: Vec<&Call> = sink
        .0
        .iter()
        .filter(|c| matches!(c, Call::Triangle(..) | Call::Polygon(..)))
        .collect();
    let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
    assert_eq!(shapes.len(), 2, "{shapes:?}");
    assert_eq!(*shapes[0], Call::Triangle([a, b, c], false));
    assert!(matches!(shapes[1], Call::Polygon(p) if p.len() == 4));
    let degenerate = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 8\n\
                      p 3\n0 0 0\n1 0 0\n2 0 0\n";
    let mut ctx = Context::default();
    let report = srt_io::load_nff("d.nff", degenerate, Default::default(), &mut ctx).unwrap();
    assert_eq!(report.shapes, 0);
    assert_eq!(ctx.end_scene().unwrap().primitive_count(), 0);
    // The polygon's reason, not the triangle test's: the fallback was taken.
    assert_eq!(
        report
            .warnings
            .iter()
            .map(|w| w.to_string())
            .collect::<Vec<_>>(),
        ["d.nff:8:1: warning: degenerate polygon skipped: \
          polygon has zero area (collinear or repeated vertices)"]
    );
}

#[test]
fn the_fixture_renders() {
    let mut ctx = Context::default();
    srt_io::load_nff(
        "every_entity.nff",
        EVERY_ENTITY,
        Default::default(),
        &mut ctx,
    )
    .unwrap();
    let scene = ctx.end_scene().unwrap();
    assert_eq!(scene.shapes().len(), 4);
    let img = ctx.render().unwrap().image;
    assert_eq!((img.width(), img.height()), (64, 48));
    assert!(img.pixels().iter().flatten().all(|v| v.is_finite()));
    let c = img.pixel(32, 20);
    assert!(
        c[0] > c[1] && c[0] > c[2],
        "the red sphere is in the middle: {c:?}"
    );
}

fn error_of(text: &str) -> String {
    srt_io::load_nff(
        "bad.nff",
        text,
        Default::default(),
        &mut Recorder::default(),
    )
    .unwrap_err()
    .to_string()
}

#[test]
fn malformed_files_say_where_and_what_was_expected() {
    let view = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 8\n";
    let cases = [
        (
            "v\nfrom 0 0\nat 0 0 0\n",
            "bad.nff:3:1: expected the eye (from) z (a number), found 'at'",
        ),
        (
            "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\n",
            "bad.nff:6:9: expected 'resolution' in the view ('v'), found the end of the file",
        ),
        ("s 0 0 0 1\n", "bad.nff:1:10: no view ('v') in the file"),
        (
            "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 200\nhither 1\nresolution 8 8\n",
            "bad.nff:5:1: the view angle must be between 0 and 180 degrees, not 200",
        ),
        ("nff\nversion 2.0\n", "bad.nff:1:1: this is Sense8's NFF"),
    ];
    for (text, expected) in cases {
        let e = error_of(text);
        assert!(
            e.starts_with(expected),
            "{text:?}:\n got {e}\nwant {expected}"
        );
    }
    let e =
        error_of("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 30000 30000\n");
    assert!(
        e.starts_with("bad.nff:1:1: the resolution 30000x30000 is out of range"),
        "{e}"
    );
    let e = error_of(&format!("{view}s 1 2 x 4\n"));
    assert!(
        e.starts_with("bad.nff:8:7: expected the sphere centre z (a number), found 'x'"),
        "{e}"
    );
    assert!(
        e.contains("\n    s 1 2 x 4\n          ^"),
        "the line and a caret: {e}"
    );
    let e = error_of(&format!("{view}p 4\n0 0 0\n1 0 0\n"));
    assert!(
        e.contains("expected a polygon vertex x, found the end of the file"),
        "{e}"
    );
    let e = error_of(&format!("{view}p 99999999999\n"));
    assert!(
        e.contains("the polygon's vertex count 99999999999 is more than"),
        "{e}"
    );
    let e = error_of(&format!("{view}f 1 1 1 1 0 0 0.5 0\n"));
    assert!(
        e.contains("a transmitting surface needs a positive index of refraction"),
        "{e}"
    );
}

#[test]
fn unknown_statements_warn_once_per_kind_and_degenerate_shapes_are_skipped() {
    let text = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 8\n\
                zz 1 2 3\nzz 4\nqq\ns 0 0 0 1\n";
    let mut ctx = Context::default();
    let report = srt_io::load_nff("w.nff", text, Default::default(), &mut ctx).unwrap();
    let messages: Vec<String> = report.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(messages.len(), 2, "{messages:?}");
    assert!(messages[0].starts_with("w.nff:8:1: warning: unknown statement 'zz'"));
    assert!(messages[1].starts_with("w.nff:10:1: warning: unknown statement 'qq'"));
    assert_eq!(report.shapes, 1);
    let text = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 8\ns 0 0 0 0\np 3\n0 0 0\n1 0 0\n2 0 0\n";
    let report =
        srt_io::load_nff("d.nff", text, Default::default(), &mut Context::default()).unwrap();
    assert_eq!(report.shapes, 0);
    assert_eq!(report.warnings.len(), 2, "{:?}", report.warnings);
    assert_eq!(
        report.warnings[0].to_string(),
        "d.nff:8:1: warning: degenerate sphere skipped: sphere radius must be positive and finite"
    );
    assert_eq!(
        report.warnings[1].to_string(),
        "d.nff:9:1: warning: degenerate polygon skipped: \
         polygon has zero area (collinear or repeated vertices)"
    );
}

#[test]
fn degenerate_obj_faces_are_told_with_the_first_ones_line_and_why() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n\
                f 1 2 3\nf 1 2 4\nf 1 1 2\nf 1 2 3\n";
    let mut ctx = Context::default();
    let report = srt_io::load_obj(
        std::path::Path::new("m.obj"),
        text,
        Default::default(),
        &mut ctx,
    )
    .unwrap();
    assert_eq!(report.shapes, 2);
    let messages: Vec<String> = report.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(
        messages,
        [
            "m.obj:6:1: warning: degenerate face skipped (and 1 more face): \
          zero area (repeated or collinear vertices)"
        ]
    );
}

#[test]
fn format_is_detected_from_the_content() {
    use srt_io::{detect_format, Format};
    assert_eq!(detect_format(EVERY_ENTITY), Some(Format::Nff));
    assert_eq!(detect_format("# x\nv 1 2 3\nf 1 2 3\n"), Some(Format::Obj));
    assert_eq!(detect_format("mtllib a.mtl\n"), Some(Format::Obj));
    assert_eq!(detect_format("hello\n"), None);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Arbitrary text never panics or hangs: it loads or gives an error with a location.
    #[test]
    fn arbitrary_text_never_panics(text in "[ -~\n]{0,400}") {
        let mut ctx = Context::with_size(8, 8).unwrap();
        if let Err(e) = srt_io::load_nff("fuzz.nff", &text, Default::default(), &mut ctx) {
            prop_assert!(e.to_string().starts_with("fuzz.nff:"));
        }
    }

    /// The fixture with bytes replaced, inserted or deleted loads or fails cleanly, and what
    /// loads renders without NaN.
    #[test]
    fn mutated_files_fail_cleanly(edits in prop::collection::vec((0usize..2000, 0u8..3, "[ -~\n]{1,3}"), 1..6)) {
        let mut text = EVERY_ENTITY.to_string();
        for (pos, kind, s) in edits {
            let mut p = pos % (text.len() + 1);
            while !text.is_char_boundary(p) { p -= 1; }
            match kind {
                0 => text.insert_str(p, &s),
                1 => { let end = (p + s.len()).min(text.len()); if text.is_char_boundary(end) { text.replace_range(p..end, ""); } }
                _ => { let end = (p + s.len()).min(text.len()); if text.is_char_boundary(end) { text.replace_range(p..end, &s); } }
            }
        }
        let mut ctx = Context::default();
        match srt_io::load_nff("m.nff", &text, srt_io::NffOptions { size: Some((16, 12)) }, &mut ctx) {
            Ok(_) => {
                ctx.get_error();
                if ctx.end_scene().is_ok() {
                    if let Ok(out) = ctx.render() {
                        prop_assert!(out.image.pixels().iter().flatten().all(|v| v.is_finite()));
                    }
                }
            }
            Err(e) => prop_assert!(e.to_string().starts_with("m.nff:")),
        }
    }
}

/// A view from `from` at `at` with `up`, `angle` and `hither`, at 9×9 (an odd size, so the
/// centre pixel's ray is the view direction), a light above and a red sphere at the target.
fn scene_with_view(from: &str, at: &str, up: &str, angle: &str, hither: &str) -> String {
    format!(
        "v\nfrom {from}\nat {at}\nup {up}\nangle {angle}\nhither {hither}\nresolution 9 9\n\
         l 0 0 10\nf 1 0 0 1 0 0 0 0\ns 0 0 0 1\n"
    )
}

#[test]
fn hither_zero_or_negative_means_no_near_clipping() {
    // A small sphere 0.05 in front of the eye: a near plane of 1 clips it, none does not.
    let text = |hither: &str| {
        format!(
            "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither {hither}\nresolution 9 9\n\
             l 0 0 10\nf 1 0 0 1 0 0 0 0\ns 0 0 4.9 0.05\n"
        )
    };
    let centre = |hither: &str| {
        let mut ctx = Context::default();
        srt_io::load_nff("h.nff", &text(hither), Default::default(), &mut ctx).unwrap();
        ctx.end_scene().unwrap();
        ctx.render().unwrap().image.pixel(4, 4)
    };
    assert_eq!(centre("1")[0], 0.0, "hither 1 clips the sphere");
    // A hither nearer than none is none: 1e-320 would make the lens singular.
    for hither in ["0", "-1", "1e-320"] {
        let c = centre(hither);
        assert!(c[0] > 0.5 && c[1] == 0.0, "hither {hither}: {c:?}");
        let mut rec = Recorder::default();
        srt_io::load_nff("h.nff", &text(hither), Default::default(), &mut rec).unwrap();
        let Call::Perspective(_, _, near) = rec.0[1] else {
            panic!("{:?}", rec.0[1])
        };
        assert_eq!(near, 5.0 * Real::EPSILON.cbrt(), "hither {hither}");
    }
}

#[test]
fn files_may_have_more_lights_than_the_numbered_ones() {
    let n = srt_api::MAX_LIGHTS + 8;
    let mut text =
        String::from("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 9 9\n");
    let lights: Vec<Vec3> = (0..n).map(|i| v(i as Real * 0.25, 0.0, 10.0)).collect();
    for l in &lights {
        text += &format!("l {} {} {}\n", l.x, l.y, l.z);
    }
    text += "f 1 1 1 0.01 0 0 0 0\np 4\n-10 -10 0\n10 -10 0\n10 10 0\n-10 10 0\n";
    let mut ctx = Context::default();
    let report = srt_io::load_nff("many.nff", &text, Default::default(), &mut ctx).unwrap();
    assert_eq!(report.lights, n);
    let scene = ctx.end_scene().unwrap();
    assert_eq!(
        scene.parts().lights.len(),
        n,
        "every light of the file, none other"
    );
    // The centre pixel sees the origin of the plane z = 0: Kd · Σ (N·L) / sqrt(n).
    let expected: Real = lights
        .iter()
        .map(|l| 0.01 * l.normalize().z / (n as Real).sqrt())
        .sum();
    let got = ctx.render().unwrap().image.pixel(4, 4)[0] as Real;
    assert!((got - expected).abs() < 1e-5, "{got} vs {expected}");
}

/// Loads `text` and renders it: `Err` with the loader's message, or `Ok` once a render with
/// finite pixels succeeded. Panics when the renderer refuses what the loader accepted.
fn load_and_render(text: &str) -> Result<(), String> {
    let mut ctx = Context::default();
    srt_io::load_nff("bad.nff", text, Default::default(), &mut ctx).map_err(|e| e.to_string())?;
    ctx.end_scene().unwrap();
    let out = ctx
        .render()
        .expect("the renderer takes what the loader accepts");
    assert!(out.image.pixels().iter().flatten().all(|v| v.is_finite()));
    Ok(())
}

#[test]
fn views_the_renderer_cannot_use_are_errors_at_the_value() {
    let cases = [
        // (from, at, up, angle, hither), the line to blame, a word of the message
        (("0 0 5", "0 0 0", "0 1 0", "1e-320", "1"), 5, "angle"),
        (("0 0 5", "0 0 0", "0 1 0", "45", "1e308"), 6, "hither"),
        (
            ("0 0 5", "0 0 5", "0 1 0", "45", "1"),
            3,
            "'at' equals 'from'",
        ),
        (("1e200 0 5", "0 0 0", "0 1 0", "45", "1"), 0, "large"),
        (("0 0 5", "0 0 0", "0 1e300 0", "45", "1"), 4, "up"),
        (("0 0 5", "0 0 0", "0 0 1", "45", "1"), 4, "'up'"),
    ];
    for ((from, at, up, angle, hither), line, word) in cases {
        let text = scene_with_view(from, at, up, angle, hither);
        let what = format!("from {from} at {at} up {up} angle {angle} hither {hither}");
        let e = load_and_render(&text).expect_err(&what);
        // 1e200 is too large for f32 at 'from', and its distance too large for f64 at 'at'.
        let line = if line == 0 {
            if cfg!(feature = "single") {
                2
            } else {
                3
            }
        } else {
            line
        };
        assert!(
            e.starts_with(&format!("bad.nff:{line}:")) && e.contains(word),
            "{what}:\n{e}"
        );
    }
    // Views at the edge of the range either load and render or fail with a location; the
    // renderer never refuses what the loader accepted (`from 1e30` renders: the near plane
    // is kept at a distance the precision can resolve).
    let edges = [
        ("1e30 0 5", "0 0 0", "0 1 0", "45", "1"),
        ("1e30 0 5", "1e30 0 0", "0 1 0", "45", "1"),
        ("0 0 5", "1e30 0 0", "0 1 0", "45", "1"),
        ("1e300 1e300 1e300", "0 0 0", "0 0 1", "45", "1"),
        ("0 0 1e-300", "0 0 0", "0 1 0", "45", "1"),
        ("0 0 5", "0 0 0", "0 1 0", "1e-300", "1"),
        ("0 0 5", "0 0 0", "0 1 0", "179.999999", "1"),
        ("0 0 5", "0 0 0", "0 1 0", "45", "1e200"),
        ("0 0 5", "0 0 0", "0 1 0", "45", "1e-320"),
        ("0 0 5", "0 0 0", "1e-300 1 0", "45", "1"),
    ];
    for (from, at, up, angle, hither) in edges {
        let text = scene_with_view(from, at, up, angle, hither);
        if let Err(e) = load_and_render(&text) {
            assert!(
                e.starts_with("bad.nff:") && !e.starts_with("bad.nff:1:1"),
                "{e}"
            );
        }
    }
    // The ordinary view next to them loads and renders the sphere.
    let text = scene_with_view("0 0 5", "0 0 0", "0 1 0", "45", "1");
    let mut ctx = Context::default();
    srt_io::load_nff("good.nff", &text, Default::default(), &mut ctx).unwrap();
    ctx.end_scene().unwrap();
    assert!(ctx.render().unwrap().image.pixel(4, 4)[0] > 0.5);
}

#[test]
fn numbers_beyond_the_precision_are_errors() {
    let view = scene_with_view("0 0 5", "0 0 0", "0 1 0", "45", "1");
    let text = format!("{view}s 0 0 0 1e39\n");
    let r = srt_io::load_nff(
        "big.nff",
        &text,
        Default::default(),
        &mut Context::default(),
    );
    if cfg!(feature = "single") {
        let e = r.unwrap_err().to_string();
        assert!(
            e.starts_with("big.nff:11:9: the sphere radius 1e39 is too large for SRT's precision"),
            "{e}"
        );
    } else {
        assert!(r.is_ok(), "1e39 is an f64");
    }
}
