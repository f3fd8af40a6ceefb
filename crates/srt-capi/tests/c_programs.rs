//! The C API from C: the header compiles cleanly as C89/C99/C11 and C++, is current, and the
//! example programs in examples/c build against both libsrt.a and libsrt.so, run headless, and
//! produce the same bytes as the Rust API; the error and memory programs pass.

mod common;

use common::{build, cc, include_dir, lib_dir, precision_flags, Link};
use std::path::{Path, PathBuf};
use std::process::Command;

fn out_dir() -> PathBuf {
    common::out_dir("c_programs")
}

fn run(exe: &Path, args: &[&Path]) -> String {
    // cargo's LD_LIBRARY_PATH may name target/<profile>, whose libsrt.so can be an older or
    // other-precision build: load the one this test was built with.
    let out = Command::new(exe)
        .args(args)
        .env("SRT_HEADLESS", "1")
        .env("LD_LIBRARY_PATH", lib_dir())
        .output()
        .unwrap();
    common::stdout_of_success(exe, out)
}

#[test]
fn header_is_current() {
    let generated = std::fs::read_to_string(Path::new(env!("OUT_DIR")).join("srt.h")).unwrap();
    let checked_in = std::fs::read_to_string(include_dir().join("srt.h")).unwrap();
    assert!(
        generated == checked_in,
        "include/srt.h is stale: run `SRT_UPDATE_HEADER=1 cargo build -p srt-capi` and commit it"
    );
}

#[test]
fn header_compiles_as_c89_c99_c11_and_cpp_without_warnings() {
    let dir = out_dir();
    let src = dir.join("header.c");
    std::fs::write(&src, "#include \"srt.h\"\nint main(void) { srtVector3 v; v.x = 1; (void)v; return srtRealSize() == (int)sizeof(srtReal) ? 0 : 1; }\n").unwrap();
    let cpp = dir.join("header.cpp");
    std::fs::copy(&src, &cpp).unwrap();
    for (compiler, std, file) in [
        (cc(), "-std=c89", &src),
        (cc(), "-std=c99", &src),
        (cc(), "-std=c11", &src),
        ("c++".into(), "-std=c++11", &cpp),
    ] {
        let out = Command::new(&compiler)
            .args([
                std,
                "-Wall",
                "-Wextra",
                "-pedantic",
                "-Werror",
                "-fsyntax-only",
            ])
            .args(precision_flags())
            .arg("-I")
            .arg(include_dir())
            .arg(file)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{compiler} {std}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// The Rust API's PNG of the same scene.
fn rust_png(build: fn(&mut srt_api::Context) -> srt_api::ApiResult) -> Vec<u8> {
    let mut ctx = srt_api::Context::with_size(800, 600).unwrap();
    build(&mut ctx).unwrap();
    ctx.render()
        .unwrap()
        .image
        .encode_png(Default::default())
        .unwrap()
}

#[test]
fn seed_program_matches_the_rust_api_byte_for_byte() {
    let expected = rust_png(srt_api::demo::seed);
    for link in [Link::Static, Link::Shared] {
        let exe = build("seed", link, &out_dir());
        let png = out_dir().join(format!("seed-{link:?}.png"));
        run(&exe, &[&png]);
        assert!(
            std::fs::read(&png).unwrap() == expected,
            "{link:?}: the C seed's image differs from Rust's"
        );
    }
}

#[test]
fn original_demo_matches_the_rust_api_byte_for_byte() {
    let expected = rust_png(srt_api::demo::original_demo);
    for link in [Link::Static, Link::Shared] {
        let exe = build("demo", link, &out_dir());
        let png = out_dir().join(format!("demo-{link:?}.png"));
        let stdout = run(&exe, &[&png]);
        assert!(stdout.contains("rendered"));
        assert!(
            std::fs::read(&png).unwrap() == expected,
            "{link:?}: the C demo's image differs from Rust's"
        );
    }
}

#[test]
fn every_error_case_sets_its_code_and_nothing_crashes() {
    let out = run(&build("errors", Link::Static, &out_dir()), &[]);
    assert!(out.contains("all error checks passed"), "{out}");
}

#[test]
fn a_thousand_scenes_do_not_grow_the_process() {
    let out = run(&build("many_scenes", Link::Shared, &out_dir()), &[]);
    assert!(out.contains("after 1000"), "{out}");
}

#[test]
fn hostile_sizes_short_buffers_odd_names_and_threads() {
    // Under a 1 GiB address space: the sizes that cannot be had must be SRT_OUT_OF_MEMORY,
    // never an abort (see examples/c/hostile.c for every check).
    let dir = out_dir().join("hostile");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let exe = build("hostile", Link::Static, &out_dir());
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 1048576 && exec \"$0\" \"$1\"")
        .arg(&exe)
        .arg(&dir)
        .env("SRT_HEADLESS", "1")
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{:?}: {text}", out.status);
    assert!(text.contains("all hostile checks passed"), "{text}");
}
