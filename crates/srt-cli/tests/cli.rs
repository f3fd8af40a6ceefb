//! The `srt` binary end to end: what it writes, what it prints and its exit codes.

mod common;

use std::path::{Path, PathBuf};

use common::srt;

/// `srt render SCENE -o OUT ARGS…`.
fn render_to(scene: &Path, out: &Path, args: &[&str]) -> std::process::Output {
    srt()
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli", name)
}

const SCENE: &str = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 40 30\nb 0 0 0.5\nl 3 3 5\nf 1 0 0 0.8 0.2 20 0 1\ns 0 0 0 1\n";

#[test]
fn no_arguments_render_the_demo_to_srt_png() {
    let dir = scratch("demo");
    let out = srt()
        .current_dir(&dir)
        .args(["--size", "80x60", "--quiet"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(dir.join("srt.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn render_writes_the_scene_name_with_png_and_reports_statistics() {
    let dir = scratch("render");
    let data = dir.join("data");
    std::fs::create_dir_all(&data).unwrap();
    let scene = data.join("ball.nff");
    std::fs::write(&scene, SCENE).unwrap();
    let out = srt()
        .current_dir(&dir)
        .arg("render")
        .arg(&scene)
        .args(["--threads", "2", "--ss", "2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // The default output goes to the current directory, not beside the scene.
    assert!(dir.join("ball.png").exists());
    assert!(!data.join("ball.png").exists());
    assert!(
        stderr.contains("parse") && stderr.contains("build") && stderr.contains("rays/s"),
        "{stderr}"
    );
    // PFM and an explicit name work too; no temporary files are left.
    let pfm = data.join("ball.pfm");
    assert!(srt()
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(&pfm)
        .arg("--quiet")
        .status()
        .unwrap()
        .success());
    assert!(std::fs::read(&pfm).unwrap().starts_with(b"PF\n40 30\n"));
    let leftovers = std::fs::read_dir(&data)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".tmp")
        })
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn a_bad_scene_exits_3_with_its_location_and_keeps_the_old_image() {
    let dir = scratch("bad");
    let scene = dir.join("bad.nff");
    std::fs::write(&scene, SCENE.replace("s 0 0 0 1", "s 0 0 zero 1")).unwrap();
    let old = dir.join("bad.png");
    std::fs::write(&old, b"previous image").unwrap();
    let out = srt().arg("render").arg(&scene).output().unwrap();
    assert_eq!(out.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("bad.nff:11:7: expected the sphere centre z (a number), found 'zero'"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&old).unwrap(), b"previous image");
    let missing = srt()
        .args(["render", "/nonexistent/scene.nff"])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(3));
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["--size", "0x10"][..],
        &["--bogus"],
        &["render"],
        &["--jitter", "--adaptive", "0.3"],
    ] {
        let out = srt()
            .args(args)
            .current_dir(scratch("usage"))
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn an_output_that_cannot_be_written_is_refused_before_rendering() {
    let dir = scratch("unwritable");
    let scene = dir.join("ball.nff");
    std::fs::write(&scene, SCENE).unwrap();
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let sub = dir.join("sub").display().to_string();
    for (output, says) in [
        ("/nonexistent/dir/out.png", "does not exist"),
        (sub.as_str(), "is a directory"),
        ("out.tiff", "unknown extension '.tiff'"),
        ("out", "has no extension"),
    ] {
        // A size that would take minutes to render: the refusal comes first.
        let out = srt()
            .current_dir(&dir)
            .arg("render")
            .arg(&scene)
            .args(["-o", output, "--size", "8000x8000", "--ss", "8"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{output}: {stderr}");
        assert!(stderr.contains(says), "{output}: {stderr}");
        assert!(!stderr.contains("rendered"), "{output}: {stderr}");
    }
    // A directory that exists but refuses the file is still a write failure (exit 4).
    let out = srt()
        .arg("render")
        .arg(&scene)
        .args(["-o", "/proc/srt-cannot-write.png", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
}

/// A unit square facing +z (two triangles), with a material.
const SQUARE: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";

fn decode_png(path: &std::path::Path) -> (png::OutputInfo, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info, buf)
}

#[test]
fn alpha_makes_the_background_transparent() {
    let dir = scratch("alpha");
    let obj = dir.join("square.obj");
    std::fs::write(&obj, SQUARE).unwrap();
    let png = dir.join("a.png");
    let status = render_to(
        &obj,
        &png,
        &[
            "--alpha", "--size", "64x48", "--ss", "3", "--eye", "0,0,6", "--quiet",
        ],
    )
    .status;
    assert!(status.success());
    let (info, px) = decode_png(&png);
    assert_eq!(info.color_type, png::ColorType::Rgba);
    let alpha = |x: usize, y: usize| px[(y * 64 + x) * 4 + 3];
    assert_eq!(alpha(0, 0), 0, "corner: background");
    assert_eq!(alpha(32, 24), 255, "centre: the square");
    let partial = (0..64 * 48)
        .filter(|i| (1..255).contains(&px[i * 4 + 3]))
        .count();
    assert!(partial > 10, "{partial} edge pixels with partial coverage");
    // EXR keeps the alpha (and floats): the magic number and the channel names.
    let exr = dir.join("a.exr");
    let status = render_to(&obj, &exr, &["--alpha", "--size", "16x12", "--quiet"]).status;
    assert!(status.success());
    let bytes = std::fs::read(&exr).unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01]);
    assert!(bytes.windows(2).any(|w| w == b"A\0"), "an alpha channel");
    // A format without alpha is refused rather than ignoring --alpha.
    let out = srt()
        .arg("render")
        .arg(&obj)
        .arg("-o")
        .arg(dir.join("a.ppm"))
        .arg("--alpha")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn the_default_output_never_overwrites_an_input() {
    let dir = scratch("inputs");
    std::fs::write(
        dir.join("model.obj"),
        format!("mtllib model.mtl\nusemtl t\n{SQUARE}"),
    )
    .unwrap();
    std::fs::write(
        dir.join("model.mtl"),
        "newmtl t\nKd 1 1 1\nmap_Kd model.png\n",
    )
    .unwrap();
    std::fs::write(dir.join("model.png"), b"the texture").unwrap();
    let out = srt()
        .current_dir(&dir)
        .args(["render", "model.obj", "--size", "16x16"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("model.png") && stderr.contains("input"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read(dir.join("model.png")).unwrap(),
        b"the texture"
    );
}

/// Reads a PFM (`PF` or `Pf`): (width, height, channels, values top row first).
fn read_pfm(path: &std::path::Path) -> (usize, usize, usize, Vec<f32>) {
    let bytes = std::fs::read(path).unwrap();
    let mut lines = bytes.splitn(4, |&b| b == b'\n');
    let channels = match lines.next().unwrap() {
        b"PF" => 3,
        b"Pf" => 1,
        other => panic!("{other:?}"),
    };
    let size = String::from_utf8(lines.next().unwrap().to_vec()).unwrap();
    let (w, h) = size.split_once(' ').unwrap();
    let (w, h): (usize, usize) = (w.parse().unwrap(), h.parse().unwrap());
    lines.next().unwrap();
    let data = lines.next().unwrap();
    let mut v = vec![0.0; w * h * channels];
    for row in 0..h {
        for i in 0..w * channels {
            let at = 4 * ((h - 1 - row) * w * channels + i);
            v[row * w * channels + i] = f32::from_le_bytes(data[at..at + 4].try_into().unwrap());
        }
    }
    (w, h, channels, v)
}

/// Width and height of the box around the pixels of shape `id` in an id AOV.
fn extent_of(path: &std::path::Path, id: f32) -> (usize, usize) {
    let (w, _, c, v) = read_pfm(path);
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    for (i, px) in v.chunks(c).enumerate() {
        if px[0] == id {
            let (x, y) = (i % w, i / w);
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    assert!(x1 >= x0, "shape {id} not in the image");
    (x1 - x0 + 1, y1 - y0 + 1)
}

fn render_ids(dir: &std::path::Path, scene: Option<&std::path::Path>, args: &[&str]) -> PathBuf {
    let out = dir.join("ids.pfm");
    let mut cmd = srt();
    if let Some(s) = scene {
        cmd.arg("render").arg(s);
    }
    let o = cmd
        .current_dir(dir)
        .arg("-o")
        .arg(&out)
        .args(["--aov", "id", "--quiet"])
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

#[test]
fn the_aspect_ratio_follows_the_final_size() {
    let dir = scratch("aspect");
    // The demo: a wider image shows more at the sides, and the red sphere (id 2, partly
    // behind the glass one) keeps its size in pixels.
    let square = extent_of(&render_ids(&dir, None, &["--size", "150x150"]), 2.0);
    let wide = extent_of(&render_ids(&dir, None, &["--size", "400x150"]), 2.0);
    assert!(
        wide.0.abs_diff(square.0) <= 1 && wide.1.abs_diff(square.1) <= 1,
        "demo sphere {wide:?} at 400x150, {square:?} at 150x150"
    );
    // NFF (the file says 40x30) and OBJ.
    let nff = dir.join("ball.nff");
    std::fs::write(&nff, SCENE).unwrap();
    let (w, h) = extent_of(&render_ids(&dir, Some(&nff), &["--size", "120x40"]), 1.0);
    assert!(w.abs_diff(h) <= 1, "NFF sphere {w}x{h}");
    let obj = dir.join("square.obj");
    std::fs::write(&obj, SQUARE).unwrap();
    for size in ["120x40", "40x120"] {
        let ids = render_ids(&dir, Some(&obj), &["--size", size, "--eye", "0,0,8"]);
        let (a, b) = (extent_of(&ids, 1.0), extent_of(&ids, 2.0));
        let (w, h) = (a.0.max(b.0), a.1.max(b.1));
        assert!(w.abs_diff(h) <= 1, "OBJ square {w}x{h} at {size}");
    }
}

#[test]
fn view_options_apply_to_nff_and_never_blame_the_scene() {
    let dir = scratch("view");
    let nff = dir.join("ball.nff");
    std::fs::write(&nff, SCENE).unwrap();
    // The file's eye is at distance 5: from 10 the unit sphere's width shrinks by
    // tan(asin(1/10)) / tan(asin(1/5)) = 0.492, and a narrower field of view makes it wider
    // again. At 200x150 the sphere spans about 74 pixels, so whole pixels cost < 3 %.
    let width = |args: &[&str]| {
        let args: Vec<&str> = args.iter().copied().chain(["--size", "200x150"]).collect();
        extent_of(&render_ids(&dir, Some(&nff), &args), 1.0).0
    };
    let (file, far, narrow) = (
        width(&[]),
        width(&["--eye", "0,0,10"]),
        width(&["--fov", "20"]),
    );
    assert!(
        (far as f64 / file as f64 - 0.492).abs() < 0.03,
        "{file} -> {far}"
    );
    assert!(narrow as f64 > 1.9 * file as f64, "{file} -> {narrow}");
    // A target moved aside moves the sphere off centre.
    let (_, _, c, v) = read_pfm(&render_ids(&dir, Some(&nff), &["--target", "1,0,0"]));
    let centre = v[(15 * 40 + 20) * c];
    assert_eq!(centre, 0.0, "looking beside the sphere");
    // Straight down, for OBJ and NFF: another up vector is picked.
    let obj = dir.join("square.obj");
    std::fs::write(&obj, SQUARE).unwrap();
    for scene in [&obj, &nff] {
        render_ids(&dir, Some(scene), &["--eye", "0,6,0", "--target", "0,0,0"]);
    }
    // The eye on the target is the command line's fault, not teapot.obj:1:1's.
    let out = srt()
        .arg("render")
        .arg(&obj)
        .args(["--eye", "0,0,0", "--target", "0,0,0"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--eye") && !stderr.contains(":1:1"),
        "{stderr}"
    );
    // Options that do not apply are refused, not ignored.
    for args in [
        &["--eye", "1,2,3"][..],
        &["--light", "1,2,3"],
        &["--ss", "0"],
    ] {
        let out = srt().args(args).current_dir(&dir).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
    let out = srt()
        .arg("render")
        .arg(&nff)
        .args(["--light", "1,2,3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn depth_goes_to_a_one_channel_pfm_and_stats_are_printed() {
    let dir = scratch("depth");
    let nff = dir.join("ball.nff");
    std::fs::write(&nff, SCENE).unwrap();
    let pfm = dir.join("depth.pfm");
    let out = render_to(&nff, &pfm, &["--aov", "depth", "--stats", "--quiet"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let (w, h, c, v) = read_pfm(&pfm);
    assert_eq!((w, h, c), (40, 30, 1));
    // The eye is 5 from the centre of a unit sphere: the nearest point is at depth 4.
    let nearest = v.iter().copied().fold(f32::INFINITY, f32::min);
    assert!((nearest - 4.0).abs() < 0.01, "{nearest}");
    for want in [
        "shapes 1 (spheres 1",
        "lights 1",
        "BVH 1 nodes, depth 0",
        "primary 1200",
        "shape tests per camera ray",
    ] {
        assert!(stderr.contains(want), "{want}: {stderr}");
    }
}

#[test]
fn the_shipped_scenes_render() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let dir = scratch("scenes");
    for name in [
        "balls.nff",
        "mount.nff",
        "teapot.nff",
        "tetra.nff",
        "teapot.obj",
    ] {
        let out = srt()
            .current_dir(&dir)
            .arg("render")
            .arg(scenes.join(name))
            .args(["--size", "48x48", "--quiet"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // The Cornell box with its materials and floor texture: red on the left, green on the
    // right, both checker colours on the floor.
    let out = srt()
        .current_dir(&dir)
        .arg("render")
        .arg(scenes.join("cornell_box.obj"))
        .args([
            "--eye",
            "278,273,-800",
            "--target",
            "278,273,0",
            "--fov",
            "40",
        ])
        .args(["--size", "96x96", "--quiet"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (info, px) = decode_png(&dir.join("cornell_box.png"));
    let at = |x: usize, y: usize| {
        let i = (y * info.width as usize + x) * 3;
        [px[i] as i32, px[i + 1] as i32, px[i + 2] as i32]
    };
    let (left, right) = (at(6, 48), at(89, 48));
    assert!(left[0] > 2 * left[1] && left[0] > 20, "left wall {left:?}");
    assert!(
        right[1] > 2 * right[0] && right[1] > 20,
        "right wall {right:?}"
    );
    let floor: Vec<[i32; 3]> = (10..86).map(|x| at(x, 86)).collect();
    let reddish = floor.iter().filter(|c| c[0] > c[2] + 40).count();
    let pale = floor.iter().filter(|c| (c[0] - c[2]).abs() < 40).count();
    assert!(reddish > 5 && pale > 5, "the checker floor: {floor:?}");
}
