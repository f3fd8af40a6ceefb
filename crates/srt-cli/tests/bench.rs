//! `srt bench` end to end on a mesh made here (a UV sphere, convex, whose hit fractions are
//! known in closed form): ray counts, hit percentages, thread-count independence, the camera
//! line, and clear errors for meshes that cannot be benchmarked.

mod common;

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    common::scratch("bench", name)
}

/// `srt bench MESH ARGS…`.
fn bench(mesh: &Path, args: &[&str]) -> Output {
    common::srt()
        .arg("bench")
        .arg(mesh)
        .args(args)
        .output()
        .unwrap()
}

/// A unit sphere at the origin, `seg` segments around y and `rings` rings, all triangles. Its
/// vertices reach ±1 on every axis (poles, and equator points at 0°, 90°, …), so its bounds
/// are the cube [-1, 1]³.
fn uv_sphere(seg: usize, rings: usize) -> String {
    let mut s = String::from("# UV sphere\nv 0 1 0\nv 0 -1 0\n");
    for r in 1..rings {
        let theta = PI * r as f64 / rings as f64;
        for k in 0..seg {
            let phi = 2.0 * PI * k as f64 / seg as f64;
            let (x, y, z) = (
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            s += &format!("v {x} {y} {z}\n");
        }
    }
    // Vertex k of ring r (1-based rings) is 3 + (r - 1)·seg + k.
    let at = |r: usize, k: usize| 3 + (r - 1) * seg + k % seg;
    for k in 0..seg {
        s += &format!("f 1 {} {}\n", at(1, k + 1), at(1, k));
        s += &format!("f 2 {} {}\n", at(rings - 1, k), at(rings - 1, k + 1));
    }
    for r in 1..rings - 1 {
        for k in 0..seg {
            let (a, b, c, d) = (at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r + 1, k));
            s += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
        }
    }
    s
}

/// One `RESULT` line: rays, hit % and Mrays/s.
#[derive(Debug, PartialEq)]
struct Line {
    rays: u64,
    hit: f64,
    mrays: f64,
}

/// The `RESULT` lines by workload name.
fn results(out: &Output) -> BTreeMap<String, Line> {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let mut lines = BTreeMap::new();
    for line in stdout.lines().filter(|l| l.starts_with("RESULT ")) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let value = |key: &str| {
            let i = words.iter().position(|w| w.starts_with(key)).unwrap();
            let w = words[i].trim_start_matches(key);
            if w.is_empty() { words[i + 1] } else { w }.to_string()
        };
        let mrays = words.iter().position(|w| *w == "Mrays/s").unwrap();
        lines.insert(
            words[3].to_string(),
            Line {
                rays: value("rays=").parse().unwrap(),
                hit: value("hit%=").parse().unwrap(),
                mrays: words[mrays - 1].parse().unwrap(),
            },
        );
    }
    lines
}

const SMALL: &[&str] = &[
    "--size",
    "128x128",
    "--runs",
    "1",
    "--build-runs",
    "1",
    "--random",
    "20000",
];

#[test]
fn ray_counts_and_hit_fractions_on_a_sphere() {
    let dir = scratch("sphere");
    let mesh = dir.join("sphere.obj");
    std::fs::write(&mesh, uv_sphere(96, 48)).unwrap();
    let out = bench(&mesh, &[SMALL, &["--threads", "2"]].concat());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = results(&out);
    let names: Vec<&str> = r.keys().map(String::as_str).collect();
    assert_eq!(
        names,
        ["diffuse", "primary", "random", "random-occluded", "shadow"]
    );
    assert!(r.values().all(|l| l.mrays > 0.0), "{stdout}");

    // Primary: the sphere (radius 1) seen from the default distance sqrt(3)/sin 20° · 0.9 covers
    // a centred disc of radius tan(a)/tan(20°) of the half image, sin a = 1/distance.
    let dist = 3f64.sqrt() / 20f64.to_radians().sin() * 0.9;
    let disc = (1.0 / dist).asin().tan() / 20f64.to_radians().tan();
    let expected = 100.0 * PI * disc * disc / 4.0;
    let primary = &r["primary"];
    assert_eq!(primary.rays, 128 * 128);
    assert!(
        (primary.hit - expected).abs() < 1.0,
        "primary hit {}% vs {expected:.1}% for a sphere",
        primary.hit
    );

    // One shadow and one diffuse ray per primary hit.
    let primary_hits = (primary.rays as f64 * primary.hit / 100.0).round();
    for name in ["shadow", "diffuse"] {
        assert!(
            (r[name].rays as f64 - primary_hits).abs() <= primary.rays as f64 * 0.0005 + 1.0,
            "{name}: {} rays for {primary_hits} primary hits",
            r[name].rays
        );
    }
    // A convex mesh: rays leaving a face outward never come back to it.
    assert_eq!(r["diffuse"].hit, 0.0, "{stdout}");
    // Points turned away from the light (about 30° off the eye) are shadowed, not most.
    assert!(r["shadow"].hit > 0.5 && r["shadow"].hit < 30.0, "{stdout}");

    // Random rays: every origin inside the sphere (pi/6 of the cube) hits; some outside do.
    assert_eq!(
        (r["random"].rays, r["random-occluded"].rays),
        (20000, 20000)
    );
    assert!(
        r["random"].hit > 100.0 * PI / 6.0 - 2.0 && r["random"].hit < 95.0,
        "{stdout}"
    );
    assert_eq!(
        r["random"].hit, r["random-occluded"].hit,
        "any hit = closest hit's count"
    );

    // The build line: the shapes, and bytes per triangle that at least hold the triangles.
    let build = stdout.lines().find(|l| l.starts_with("BUILD ")).unwrap();
    let tris = 2 * 96 * (48 - 1);
    assert!(build.contains(&format!("tris={tris} ")), "{build}");
    let bytes: f64 = build
        .split_whitespace()
        .rev()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((36.0..1000.0).contains(&bytes), "{build}");
    assert!(stdout.contains(&format!("mesh {}: {tris} triangles", mesh.display())));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let dir = scratch("threads");
    let mesh = dir.join("sphere.obj");
    std::fs::write(&mesh, uv_sphere(24, 12)).unwrap();
    let counts = |threads: &str| -> Vec<(String, u64, f64)> {
        let out = bench(&mesh, &[SMALL, &["--threads", threads]].concat());
        assert!(out.status.success());
        results(&out)
            .into_iter()
            .map(|(k, l)| (k, l.rays, l.hit))
            .collect()
    };
    let one = counts("1");
    assert_eq!(one.len(), 5);
    assert_eq!(one, counts("2"));
    assert_eq!(one, counts("3"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn only_and_the_camera_options() {
    let dir = scratch("only");
    let mesh = dir.join("sphere.obj");
    std::fs::write(&mesh, uv_sphere(24, 12)).unwrap();
    let args = ["--only", "primary,random", "--eye", "0,0,-6", "--fov", "30"];
    let out = bench(&mesh, &[SMALL, &args].concat());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    let r = results(&out);
    assert_eq!(r.keys().collect::<Vec<_>>(), ["primary", "random"]);
    assert!(!stdout.contains("BUILD"), "build not selected: {stdout}");
    assert!(
        stdout.contains("camera eye (0 0 -6) target (0 0 0) fov 30"),
        "{stdout}"
    );
    // From 6 away with a 30° field: a disc of radius tan(asin(1/6))/tan(15°) of the half image.
    let disc = (1f64 / 6.0).asin().tan() / 15f64.to_radians().tan();
    let expected = 100.0 * PI * disc * disc / 4.0;
    assert!((r["primary"].hit - expected).abs() < 2.0, "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `srt bench` on `text` saved as `name` and expects a failure with `code` whose message
/// contains `says` (and no panic).
fn refused(name: &str, text: &[u8], args: &[&str], code: i32, says: &str) {
    let dir = scratch(name);
    let mesh = dir.join(name);
    if !text.is_empty() || name.ends_with(".obj") {
        std::fs::write(&mesh, text).unwrap();
    }
    let out = bench(&mesh, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{name}: {stderr}");
    assert!(stderr.contains(says), "{name}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn meshes_that_cannot_be_benchmarked_are_refused_clearly() {
    refused("missing", b"", &[], 3, "missing");
    refused(
        "ball.nff",
        b"v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 4 4\ns 0 0 0 1\n",
        &[],
        3,
        "NFF",
    );
    refused("junk.obj", b"hello world\n", &[], 3, "not a Wavefront OBJ");
    refused(
        "points.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\n",
        &[],
        3,
        "no triangles",
    );
    refused(
        "bad-index.obj",
        b"v 0 0 0\nv 1 0 0\nf 1 2 9\n",
        &[],
        3,
        "bad-index.obj",
    );
    let tri = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    refused("only.obj", tri, &["--only", "nosuch"], 2, "nosuch");
    refused("runs.obj", tri, &["--runs", "0"], 2, "--runs");
    refused("size.obj", tri, &["--size", "0x5"], 2, "size");
    refused(
        "view.obj",
        tri,
        &["--eye", "1,1,1", "--target", "1,1,1"],
        2,
        "eye is at the target",
    );
}
