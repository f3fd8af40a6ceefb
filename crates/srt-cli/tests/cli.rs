//! The `srt` binary end to end: what it writes, what it prints and its exit codes.

use std::path::PathBuf;
use std::process::Command;

fn srt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_srt"))
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
    let scene = dir.join("ball.nff");
    std::fs::write(&scene, SCENE).unwrap();
    let out = srt()
        .arg("render")
        .arg(&scene)
        .args(["--threads", "2", "--ss", "2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(dir.join("ball.png").exists());
    assert!(
        stderr.contains("parse") && stderr.contains("build") && stderr.contains("rays/s"),
        "{stderr}"
    );
    // PFM and an explicit name work too; no temporary files are left.
    let pfm = dir.join("ball.pfm");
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
    let leftovers = std::fs::read_dir(&dir)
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
fn an_unwritable_output_exits_4() {
    let dir = scratch("unwritable");
    let scene = dir.join("ball.nff");
    std::fs::write(&scene, SCENE).unwrap();
    let out = srt()
        .arg("render")
        .arg(&scene)
        .args(["-o", "/nonexistent/dir/out.png", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
}
