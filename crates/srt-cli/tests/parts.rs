//! Parts of an image, frames and resumed renders, end to end through the `srt` binary: every
//! way of cutting a render up gives the bytes of the one-machine render.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::srt;

fn scratch(name: &str) -> PathBuf {
    common::scratch("parts", name)
}

/// A scene with what makes pixels differ from their neighbours: a mirror, glass, shadows,
/// and a silhouette against the background.
const SCENE: &str = "v\nfrom 0 -6 2\nat 0 0 0\nup 0 0 1\nangle 40\nhither 0.1\nresolution 64 48\n\
b 0.2 0.3 0.5\nl 4 -4 6\nl -4 -2 5\n\
f 0.9 0.2 0.1 0.7 0.3 20 0 1\ns -1.2 0 0 1\n\
f 0.8 0.8 0.8 0.1 0.9 60 0.9 1.5\ns 1.2 0.5 0 1\n\
f 0.3 0.9 0.3 0.8 0 1 0 1\np 4\n-5 -5 -1\n5 -5 -1\n5 5 -1\n-5 5 -1\n";

fn scene_in(dir: &Path) -> PathBuf {
    let path = dir.join("scene.nff");
    std::fs::write(&path, SCENE).unwrap();
    path
}

/// Runs `srt ARGS…` and insists that it succeeds.
fn run_ok(args: &[&std::ffi::OsStr]) -> Output {
    let out = srt().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "srt {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `srt render SCENE -o OUT ARGS… --quiet`.
fn render(scene: &Path, out: &Path, args: &[&str]) -> Output {
    let mut all: Vec<&std::ffi::OsStr> = vec!["render".as_ref(), scene.as_ref()];
    all.extend(["-o".as_ref(), out.as_os_str()]);
    all.extend(args.iter().map(std::ffi::OsStr::new));
    all.push("--quiet".as_ref());
    run_ok(&all)
}

/// `srt merge PARTS… -o OUT`, successful or not.
fn merge(parts: &[PathBuf], out: &Path) -> Output {
    srt()
        .arg("merge")
        .args(parts)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap()
}

fn assert_same_bytes(a: &Path, b: &Path) {
    let (x, y) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(
        x == y,
        "{} and {} differ ({} and {} bytes)",
        a.display(),
        b.display(),
        x.len(),
        y.len()
    );
}

#[test]
fn tiles_of_any_count_merge_into_the_one_machine_bytes() {
    let dir = scratch("tiles");
    let scene = scene_in(&dir);
    // Jittered super sampling (position-seeded), then sRGB PNG and an EXR with alpha.
    let cases: [(&str, &[&str], &[u32]); 3] = [
        (
            "png",
            &["--ss", "3", "--jitter", "--seed", "5"],
            &[1, 2, 5, 16],
        ),
        ("png", &["--ss", "2", "--srgb", "--adaptive", "0.1"], &[3]),
        ("exr", &["--ss", "2", "--alpha"], &[7]),
    ];
    for (ext, opts, counts) in cases {
        let whole = dir.join(format!("whole.{ext}"));
        render(&scene, &whole, opts);
        for &n in counts {
            let parts: Vec<PathBuf> = (0..n)
                .map(|i| {
                    let part = dir.join(format!("p{i}of{n}.srtpart"));
                    let tile = format!("{i}/{n}");
                    render(&scene, &part, &[opts, &["--tile", &tile]].concat());
                    part
                })
                .collect();
            let merged = dir.join(format!("merged{n}.{ext}"));
            let out = merge(&parts, &merged);
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert_same_bytes(&whole, &merged);
        }
    }
    // Regions cut anywhere merge the same way, and a region alone is a crop.
    let opts = ["--ss", "3", "--jitter"];
    let whole = dir.join("whole-jitter.ppm");
    render(&scene, &whole, &opts);
    let regions = ["0,0,64,20", "0,20,13,48", "13,20,64,48"];
    let parts: Vec<PathBuf> = regions
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let part = dir.join(format!("r{i}.srtpart"));
            render(&scene, &part, &[&opts[..], &["--region", r]].concat());
            part
        })
        .collect();
    let merged = dir.join("merged-regions.ppm");
    assert!(merge(&parts, &merged).status.success());
    assert_same_bytes(&whole, &merged);
    let crop = dir.join("crop.ppm");
    render(
        &scene,
        &crop,
        &[&opts[..], &["--region", "13,20,64,48"]].concat(),
    );
    let (w, c) = (
        std::fs::read(&whole).unwrap(),
        std::fs::read(&crop).unwrap(),
    );
    let header = |b: &[u8]| b.windows(4).position(|x| x == b"255\n").unwrap() + 4;
    assert!(c.starts_with(b"P6\n51 28\n255\n"), "{:?}", &c[..12]);
    let (wp, cp) = (&w[header(&w)..], &c[header(&c)..]);
    for row in 0..28 {
        let from = ((20 + row) * 64 + 13) * 3;
        assert_eq!(
            &cp[row * 51 * 3..(row + 1) * 51 * 3],
            &wp[from..from + 51 * 3],
            "row {row}"
        );
    }
}

#[test]
fn merge_names_missing_repeated_overlapping_and_foreign_parts() {
    let dir = scratch("merge-errors");
    let scene = scene_in(&dir);
    let part = |name: &str, args: &[&str]| {
        let p = dir.join(name);
        render(&scene, &p, args);
        p
    };
    let p0 = part("a0.srtpart", &["--tile", "0/3"]);
    let p1 = part("a1.srtpart", &["--tile", "1/3"]);
    let p2 = part("a2.srtpart", &["--tile", "2/3"]);
    let other = part("b2.srtpart", &["--tile", "2/3", "--ss", "2"]);
    let out = dir.join("out.png");
    let fails = |parts: &[PathBuf], wanted: &str| {
        let o = merge(parts, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{err}");
        assert!(err.contains(wanted), "wanted '{wanted}' in: {err}");
        assert!(!out.exists(), "nothing written on failure");
    };
    fails(&[p0.clone(), p2.clone()], "part 1 of 3 is missing");
    fails(
        &[p0.clone(), p1.clone(), p1.clone(), p2.clone()],
        "part 1 of 3 is given twice",
    );
    fails(
        &[p0.clone(), p1.clone(), other],
        "b2.srtpart is of another render",
    );
    let r1 = part("r1.srtpart", &["--region", "0,0,64,30"]);
    let r2 = part("r2.srtpart", &["--region", "0,29,64,48"]);
    fails(&[r1.clone(), r2], "both hold pixel 0,29");
    fails(std::slice::from_ref(&r1), "the first at 0,30");
    std::fs::write(dir.join("junk.srtpart"), b"hello\n").unwrap();
    fails(&[dir.join("junk.srtpart")], "not an SRT part file");
    // A part must be named as one, and srt merge writes images only.
    let o = srt()
        .args(["render"])
        .arg(&scene)
        .args(["--tile", "1/3", "-o"])
        .arg(dir.join("x.png"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("name a .srtpart output"));
    let o = merge(&[p0, p1, p2], &dir.join("all.srtpart"));
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn frames_orbit_the_target_and_one_frame_is_a_task() {
    let dir = scratch("frames");
    let scene = scene_in(&dir);
    render(&scene, &dir.join("t.png"), &["--frames", "3"]);
    let names: Vec<String> = {
        let mut v: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("t_"))
            .collect();
        v.sort();
        v
    };
    assert_eq!(names, ["t_0000.png", "t_0001.png", "t_0002.png"]);
    // Frame 0 is the file's camera; frame 1 alone is frame 1 of the whole run.
    render(&scene, &dir.join("plain.png"), &[]);
    assert_same_bytes(&dir.join("t_0000.png"), &dir.join("plain.png"));
    render(
        &scene,
        &dir.join("one.png"),
        &["--frames", "3", "--frame", "1"],
    );
    assert_same_bytes(&dir.join("t_0001.png"), &dir.join("one_0001.png"));
    assert!(!dir.join("one_0000.png").exists());
    let frame = |n: &str| std::fs::read(dir.join(n)).unwrap();
    assert_ne!(frame("t_0000.png"), frame("t_0001.png"), "the camera moved");
    // A full turn's frame 3 of 3 would be frame 0 again: --orbit 360 --frames 3 --frame 2
    // differs from frame 0, and --orbit 0 keeps the camera.
    render(
        &scene,
        &dir.join("still.png"),
        &["--frames", "2", "--orbit", "0", "--frame", "1"],
    );
    assert_same_bytes(&dir.join("still_0001.png"), &dir.join("plain.png"));
}

/// Starts `srt render` with a checkpoint on one thread and kills it once `enough` bytes of
/// tiles are in the checkpoint; returns the killed process's output.
fn start_and_kill(
    mut cmd: Command,
    checkpoint: &Path,
    enough: u64,
    signal: Option<&str>,
) -> Output {
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let size = std::fs::metadata(checkpoint).map(|m| m.len()).unwrap_or(0);
        if size >= enough {
            break;
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the render ended ({status}) before it could be stopped: make the scene slower");
        }
        assert!(
            Instant::now() < deadline,
            "no tiles in the checkpoint after 120 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    match signal {
        Some(sig) => {
            let pid = child.id().to_string();
            assert!(Command::new("kill")
                .args([sig, &pid])
                .status()
                .unwrap()
                .success());
        }
        None => child.kill().unwrap(),
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_killed_render_resumes_from_its_checkpoint_with_the_same_bytes() {
    let dir = scratch("resume");
    let scene = scene_in(&dir);
    let opts = ["--size", "160x120", "--ss", "4", "--threads", "1"];
    let whole = dir.join("whole.png");
    render(&scene, &whole, &opts);
    let out = dir.join("out.png");
    let ckpt = dir.join("render.ckpt");
    let command = |extra: &[&str]| {
        let mut c = srt();
        c.arg("render").arg(&scene).arg("-o").arg(&out).args(opts);
        c.arg("--checkpoint").arg(&ckpt).args(extra);
        c
    };
    // A tile record is 16 + 16·16·16 + 8 bytes: kill after a few, mid-write or not.
    let tile = 16 + 16 * 16 * 16 + 8;
    let killed = start_and_kill(command(&["--write-partial=0"]), &ckpt, 3 * tile, None);
    assert!(!killed.status.success());
    // --write-partial left a whole-size image of the tiles done so far.
    let partial = std::fs::read(&out).expect("--write-partial wrote the output");
    assert_eq!(&partial[..8], b"\x89PNG\r\n\x1a\n");
    // SIGINT keeps the tiles and says so.
    let stopped = start_and_kill(command(&[]), &ckpt, 8 * tile, Some("-INT"));
    let err = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(130), "{err}");
    assert!(err.contains("finished tiles are kept in"), "{err}");
    let done = command(&[]).output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{err}");
    assert!(err.contains("resuming from"), "{err}");
    assert_same_bytes(&whole, &out);
    assert!(
        !ckpt.exists(),
        "the checkpoint is removed once the image is written"
    );
    // A checkpoint of other settings is refused, not mixed in.
    std::fs::write(&ckpt, b"").unwrap();
    start_and_kill(command(&[]), &ckpt, 2 * tile, None);
    let mut other = command(&["--seed", "9", "--jitter"]);
    let o = other.output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another render"));
}
