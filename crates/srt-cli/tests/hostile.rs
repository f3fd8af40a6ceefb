//! Hostile input end to end (issue 10): every case runs the `srt` binary with its address space
//! capped (`ulimit -v`, 1 GiB unless said) and a time guard, and must end with exit 0 and an
//! image, or exit 2/3/4 with a message naming the file; no file outside the output changes.
//! The bombs are made here, small on disk.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn srt_path() -> &'static str {
    env!("CARGO_BIN_EXE_srt")
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("hostile", name)
}

/// Address space for the capped runs, in KiB.
const CAP_KIB: u64 = 1 << 20;
/// A run that takes longer than this is a hang.
const GUARD: Duration = Duration::from_secs(120);

/// Runs `srt ARGS` in `dir` under `ulimit -v cap_kib`, killing it past [`GUARD`].
fn run_capped(dir: &Path, cap_kib: u64, args: &[&str]) -> Output {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {cap_kib} && exec \"$0\" \"$@\""))
        .arg(srt_path())
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > GUARD {
            let _ = child.kill();
            panic!("srt {args:?} hung for {GUARD:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let out = run_capped(dir, CAP_KIB, args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const VIEW: &str = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 32 24\nl 3 3 5\nf 1 0 0 0.8 0.2 20 0 1\n";

// ----- image bombs, by hand: a valid header over almost no data ----------------------------------

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn png_chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend((data.len() as u32).to_be_bytes());
    let mut body = kind.to_vec();
    body.extend(data);
    out.extend(&body);
    out.extend(crc32(&body).to_be_bytes());
}

/// A PNG of `w`×`h` RGBA pixels whose image data is `rows` rows of zeros (deflate "stored"
/// blocks): a header bomb when `rows` is far less than `h`.
fn png(w: u32, h: u32, rows: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    png_chunk(&mut out, b"IHDR", &ihdr);
    let raw = vec![0u8; (rows as usize) * (1 + 4 * w as usize)];
    let mut z = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = raw.chunks(65_535).collect();
    for (i, block) in blocks.iter().enumerate() {
        z.push(u8::from(i + 1 == blocks.len() && rows == h));
        z.extend((block.len() as u16).to_le_bytes());
        z.extend((!(block.len() as u16)).to_le_bytes());
        z.extend(*block);
    }
    if rows == h {
        let (mut a, mut b) = (1u32, 0u32);
        for &x in &raw {
            a = (a + x as u32) % 65_521;
            b = (b + a) % 65_521;
        }
        z.extend(((b << 16) | a).to_be_bytes());
    }
    png_chunk(&mut out, b"IDAT", &z);
    png_chunk(&mut out, b"IEND", &[]);
    out
}

/// A baseline greyscale JPEG header claiming `w`×`h`, with a few bytes of scan data.
fn jpeg(w: u16, h: u16) -> Vec<u8> {
    let mut out = vec![0xFF, 0xD8];
    // One quantisation table of ones.
    out.extend([0xFF, 0xDB, 0x00, 0x43, 0x00]);
    out.extend([1u8; 64]);
    // Start of frame: 8 bits, h, w, one component.
    out.extend([0xFF, 0xC0, 0x00, 0x0B, 0x08]);
    out.extend(h.to_be_bytes());
    out.extend(w.to_be_bytes());
    out.extend([0x01, 0x01, 0x11, 0x00]);
    // Huffman tables: DC and AC, each one code of length 1 (symbol 0: "no difference", "end").
    for class in [0x00, 0x10] {
        out.extend([0xFF, 0xC4, 0x00, 0x14, class, 1]);
        out.extend([0u8; 15]);
        out.push(0);
    }
    // Start of scan, a little data, end.
    out.extend([0xFF, 0xDA, 0x00, 0x08, 0x01, 0x01, 0x00, 0x00, 0x3F, 0x00]);
    out.extend([0u8; 16]);
    out.extend([0xFF, 0xD9]);
    out
}

/// An OBJ quad textured by `texture` through `scene.mtl`.
fn textured_obj(dir: &Path, texture: &str) {
    std::fs::write(
        dir.join("scene.mtl"),
        format!("newmtl t\nKd 1 1 1\nmap_Kd {texture}\n"),
    )
    .unwrap();
    std::fs::write(
        dir.join("scene.obj"),
        "mtllib scene.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl t\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
}

#[test]
fn image_bombs_are_skipped_with_a_warning_before_they_are_decoded() {
    let dir = scratch("bombs");
    let jpg = jpeg(13_000, 13_000);
    assert!(jpg.len() < 200, "{} bytes", jpg.len());
    std::fs::write(dir.join("big.jpg"), jpg).unwrap();
    let bomb = png(30_000, 30_000, 0);
    assert!(bomb.len() < 200, "{} bytes", bomb.len());
    std::fs::write(dir.join("big.png"), bomb).unwrap();
    for (texture, size) in [("big.jpg", "13000x13000"), ("big.png", "30000x30000")] {
        textured_obj(&dir, texture);
        let (code, err) = run(&dir, &["render", "scene.obj", "--size", "32x24", "--quiet"]);
        assert_eq!(code, Some(0), "{texture}: {err}");
        assert!(
            err.contains(&format!(
                "the texture {texture} is {size}, more than the limit"
            )),
            "{err}"
        );
        assert!(dir.join("scene.png").exists());
    }
    // A real texture within the limit is used; below a smaller limit it is skipped.
    std::fs::write(dir.join("small.png"), png(64, 64, 64)).unwrap();
    textured_obj(&dir, "small.png");
    let (code, err) = run(&dir, &["render", "scene.obj", "--size", "32x24", "--quiet"]);
    assert_eq!((code, err.contains("texture")), (Some(0), false), "{err}");
    let (code, err) = run(
        &dir,
        &[
            "render",
            "scene.obj",
            "--size",
            "32x24",
            "--quiet",
            "--texture-limit",
            "0.001",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("64x64, more than the limit of 1048 texels"),
        "{err}"
    );
}

#[test]
fn a_frame_buffer_that_cannot_be_had_exits_4_naming_its_size() {
    let dir = scratch("frame");
    std::fs::write(dir.join("ball.nff"), format!("{VIEW}s 0 0 0 1\n")).unwrap();
    let (code, err) = run(
        &dir,
        &["render", "ball.nff", "--size", "16384x16384", "--quiet"],
    );
    assert_eq!(code, Some(4), "{err}");
    assert!(
        err.contains("out of memory for the 16384x16384 frame buffer (4294967296 bytes)"),
        "{err}"
    );
    assert!(!dir.join("ball.png").exists());
}

#[test]
fn huge_polygons_blank_space_and_giant_tokens_stay_linear_and_short() {
    let dir = scratch("linear");
    // One OBJ face of 2^18 vertices (a circle), and one NFF polygon of 2^18.
    let n = 1usize << 18;
    let circle = |i: usize| {
        let a = i as f64 / n as f64 * std::f64::consts::TAU;
        (a.cos(), a.sin())
    };
    let mut obj = String::new();
    for i in 0..n {
        let (x, y) = circle(i);
        obj.push_str(&format!("v {x:.6} {y:.6} 0\n"));
    }
    obj.push('f');
    for i in 1..=n {
        obj.push_str(&format!(" {i}"));
    }
    obj.push('\n');
    std::fs::write(dir.join("face.obj"), obj).unwrap();
    let (code, err) = run(&dir, &["render", "face.obj", "--size", "32x24", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let mut nff = format!("{VIEW}p {n}\n");
    for i in 0..n {
        let (x, y) = circle(i);
        nff.push_str(&format!("{x:.6} {y:.6} 0\n"));
    }
    std::fs::write(dir.join("poly.nff"), nff).unwrap();
    let (code, err) = run(&dir, &["render", "poly.nff", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");

    // 64 MB of blank lines before a sphere, under a 256 MiB cap: the tokenizer keeps no table
    // of lines (it used to take 16 bytes a line).
    let mut blank = VIEW.as_bytes().to_vec();
    blank.resize(blank.len() + (64 << 20), b'\n');
    blank.extend(b"s 0 0 0 1\n");
    std::fs::write(dir.join("blank.nff"), &blank).unwrap();
    let out = run_capped(&dir, 256 << 10, &["render", "blank.nff", "--quiet"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A 16 MB token: the message quotes a short excerpt.
    let mut giant = format!("{VIEW}s 0 0 ").into_bytes();
    giant.resize(giant.len() + (16 << 20), b'7');
    giant.extend(b"x 1\n");
    std::fs::write(dir.join("giant.nff"), &giant).unwrap();
    let (code, err) = run(&dir, &["render", "giant.nff", "--quiet"]);
    assert_eq!(code, Some(3), "{}", &err[..err.len().min(2000)]);
    assert!(err.len() < 2000, "{} bytes on stderr", err.len());
    assert!(
        err.contains("giant.nff:10:7: expected the sphere centre z"),
        "{err}"
    );
}

#[test]
fn files_a_scene_names_are_regular_bounded_and_inside_its_folder() {
    let root = scratch("names");
    let dir = root.join("scene");
    std::fs::create_dir_all(&dir).unwrap();
    let secret = root.join("secret.txt");
    std::fs::write(&secret, "hunter2:the-password\n").unwrap();
    let fifo = dir.join("pipe.mtl");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let obj = |lib: &str| {
        std::fs::write(
            dir.join("m.obj"),
            format!("mtllib {lib}\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        )
        .unwrap();
    };
    let render = |extra: &[&str]| {
        let mut args = vec!["render", "m.obj", "--size", "16x12", "--quiet"];
        args.extend(extra);
        run(&dir, &args)
    };
    // Outside the folder: refused by the sandbox (the default), nothing of the file shown.
    obj("../secret.txt");
    let (code, err) = render(&[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("outside the scene's folder"), "{err}");
    assert!(
        !err.contains("hunter2") && !err.contains("password"),
        "{err}"
    );
    // Without the sandbox it is read, is not an MTL library, and is still not quoted.
    let (code, err) = render(&["--no-sandbox"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(
        err.contains("secret.txt:1:1: expected 'newmtl' first"),
        "{err}"
    );
    assert!(
        !err.contains("hunter2") && !err.contains("password"),
        "{err}"
    );
    // A symlink inside the folder to the file outside is outside too.
    std::os::unix::fs::symlink(&secret, dir.join("link.mtl")).unwrap();
    obj("link.mtl");
    let (code, err) = render(&[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("outside the scene's folder"), "{err}");
    // Devices and FIFOs are refused by name at once (a FIFO used to block forever).
    for (lib, what) in [
        ("/dev/zero", "a character device"),
        ("pipe.mtl", "a FIFO"),
        (".", "a directory"),
    ] {
        obj(lib);
        let (code, err) = render(&["--no-sandbox"]);
        assert_eq!(code, Some(0), "{lib}: {err}");
        assert!(err.contains(what), "{lib}: {err}");
    }
    // The scene file itself: a FIFO is refused with exit 3.
    let (code, err) = run(&dir, &["render", "pipe.mtl"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("pipe.mtl: it is a FIFO"), "{err}");
}

#[test]
fn encodings_bom_comments_and_bad_bytes() {
    let dir = scratch("utf8");
    let ball = format!("{VIEW}s 0 0 0 1\n");
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend(ball.as_bytes());
    std::fs::write(dir.join("bom.nff"), bom).unwrap();
    let (code, err) = run(&dir, &["render", "bom.nff", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let mut commented = b"# caf\xE9 (Latin-1)\n".to_vec();
    commented.extend(ball.as_bytes());
    std::fs::write(dir.join("latin1.nff"), commented).unwrap();
    let (code, err) = run(&dir, &["render", "latin1.nff", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let mut bad = VIEW.as_bytes().to_vec();
    bad.extend(b"s 0 0 \xE9 1\n");
    std::fs::write(dir.join("bad.nff"), bad).unwrap();
    let (code, err) = run(&dir, &["render", "bad.nff", "--quiet"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(
        err.contains("bad.nff:10:7: invalid UTF-8 (byte 0xE9)"),
        "{err}"
    );
}

#[test]
fn mirror_glass_at_depth_20_finishes() {
    // Reflectivity 1 and transmission 1 (f ... Ks=1 ... T=1): each hit spawns two rays of the
    // same weight; without the shared cutoff depth 20 meant 2^20 rays a pixel.
    let dir = scratch("depth");
    let scene = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 48 36\nl 3 3 5\nf 1 1 1 0.5 1 20 1 1.5\ns 0 0 0 1\ns 1.5 0 -1 1\ns -1.5 0 -1 1\np 4\n-5 -1 -5\n5 -1 -5\n5 -1 5\n-5 -1 5\n";
    std::fs::write(dir.join("glass.nff"), scene).unwrap();
    let (code, err) = run(&dir, &["render", "glass.nff", "--depth", "20"]);
    assert_eq!(code, Some(0), "{err}");
    // At most 1024 secondary rays per camera ray, and far fewer in fact.
    let rays: u64 = err
        .split(" rays (")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("statistics");
    assert!(rays < 48 * 36 * 1025, "{rays} rays");
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

#[test]
fn output_keeps_permissions_replaces_links_not_targets_and_takes_long_names() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("output");
    std::fs::write(dir.join("ball.nff"), format!("{VIEW}s 0 0 0 1\n")).unwrap();
    // A 0600 image stays 0600.
    let out = dir.join("private.png");
    std::fs::write(&out, "old").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o600)).unwrap();
    let (code, err) = run(
        &dir,
        &["render", "ball.nff", "-o", "private.png", "--quiet"],
    );
    assert_eq!(code, Some(0), "{err}");
    let meta = std::fs::metadata(&out).unwrap();
    assert_eq!(meta.permissions().mode() & 0o777, 0o600);
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89PNG"));
    // An output that is a symlink: the link is replaced by the image, its target untouched.
    let target = dir.join("target.txt");
    std::fs::write(&target, "keep me").unwrap();
    std::os::unix::fs::symlink(&target, dir.join("link.png")).unwrap();
    let (code, err) = run(&dir, &["render", "ball.nff", "-o", "link.png", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    assert!(!std::fs::symlink_metadata(dir.join("link.png"))
        .unwrap()
        .file_type()
        .is_symlink());
    // A 250-character name (the temporary name no longer grows with it).
    let long = format!("{}.png", "n".repeat(246));
    let (code, err) = run(&dir, &["render", "ball.nff", "-o", &long, "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(dir.join(&long).exists());
    assert!(leftovers(&dir).is_empty());
}

#[test]
fn a_signal_mid_write_leaves_no_temporary_file_and_the_old_image() {
    let dir = scratch("signal");
    // An empty scene renders at once; the large image then takes a while to write.
    std::fs::write(dir.join("empty.nff"), VIEW).unwrap();
    std::fs::write(dir.join("out.png"), "old image").unwrap();
    for attempt in 0..5 {
        let mut child = Command::new(srt_path())
            .args(["render", "empty.nff", "-o", "out.png", "--quiet"])
            .args(["--size", "8192x8192"])
            .current_dir(&dir)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let mut caught = false;
        while child.try_wait().unwrap().is_none() && start.elapsed() < GUARD {
            if !leftovers(&dir).is_empty() {
                let pid = child.id().to_string();
                assert!(Command::new("kill")
                    .args(["-TERM", &pid])
                    .status()
                    .unwrap()
                    .success());
                caught = true;
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let out = child.wait_with_output().unwrap();
        if !caught {
            eprintln!("attempt {attempt}: the write finished before the signal; again");
            std::fs::write(dir.join("out.png"), "old image").unwrap();
            continue;
        }
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(128 + 15), "{err}");
        assert!(err.contains("stopped by signal 15"), "{err}");
        assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
        assert_eq!(
            std::fs::read_to_string(dir.join("out.png")).unwrap(),
            "old image"
        );
        return;
    }
    panic!("never caught the write in progress");
}
