//! The C install as a user runs it: install.sh into a fresh prefix, a program built with
//! nothing but `pkg-config`, run without LD_LIBRARY_PATH; and the static link through
//! `pkg-config --static`.

mod common;

use common::*;
use std::path::Path;
use std::process::Command;

fn have(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok()
}

fn sh(cmd: &str, pkg_config_path: &Path) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg(cmd)
        .env("PKG_CONFIG_PATH", pkg_config_path)
        .env_remove("LD_LIBRARY_PATH")
        .output()
        .unwrap()
}

#[test]
fn an_installed_libsrt_builds_and_runs_with_pkg_config_alone() {
    if !have("pkg-config") {
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "skipped: the install test (pkg-config is not installed)"
        );
        return;
    }
    let dir = out_dir("install");
    let prefix = dir.join("prefix");
    let _ = std::fs::remove_dir_all(&prefix);
    // The libraries this test run built (target/<profile>/deps), not a release build.
    let out = Command::new("bash")
        .arg(repo().join("crates/srt-capi/install.sh"))
        .arg(&prefix)
        .env("SRT_LIB_DIR", lib_dir())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lib = prefix.join("lib");
    let linked = std::fs::read_link(lib.join(soname())).unwrap();
    assert!(
        linked.to_string_lossy().starts_with("libsrt.so."),
        "{linked:?}"
    );
    let pc = std::fs::read_to_string(lib.join("pkgconfig/srt.pc")).unwrap();
    assert!(pc.contains("-Wl,-rpath,${libdir}"), "{pc}");

    let seed = repo().join("examples/c/seed.c");
    let flags = precision_flags().join(" ");
    let pkgconfig = lib.join("pkgconfig");
    let (shared, static_exe) = (dir.join("seed-shared"), dir.join("seed-static"));
    let out = sh(
        &format!(
            "{} {flags} {} $(pkg-config --cflags --libs srt) -o {}",
            cc(),
            seed.display(),
            shared.display()
        ),
        &pkgconfig,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The program asks for the SONAME and finds it through the rpath alone.
    let needed = Command::new("objdump").arg("-p").arg(&shared).output();
    if let Ok(needed) = needed {
        let text = String::from_utf8_lossy(&needed.stdout);
        assert!(
            text.contains(&format!("NEEDED               {}", soname())),
            "{text}"
        );
    }
    for exe in [&shared, &static_exe] {
        if exe == &static_exe {
            let out = sh(
                &format!(
                    "{} -static {flags} {} $(pkg-config --static --cflags --libs srt) -o {}",
                    cc(),
                    seed.display(),
                    static_exe.display()
                ),
                &pkgconfig,
            );
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let png = dir.join("seed.png");
        let _ = std::fs::remove_file(&png);
        let run = Command::new(exe)
            .arg(&png)
            .env("SRT_HEADLESS", "1")
            .env_remove("LD_LIBRARY_PATH")
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}: {}",
            exe.display(),
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    }
    let _ = std::fs::remove_dir_all(&prefix);
}

#[test]
fn the_examples_makefile_follows_cargo_target_dir() {
    if !have("make") {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "skipped: the Makefile test (no make)");
        return;
    }
    let out = Command::new("make")
        .args(["-n", "-B", "-C"])
        .arg(repo().join("examples/c"))
        .arg("seed")
        .env("CARGO_TARGET_DIR", "/elsewhere/target")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("/elsewhere/target/release/libsrt.a"),
        "{text}"
    );
}
