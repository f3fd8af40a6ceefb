//! Building the C examples against the libsrt that `cargo test` just built (shared by the
//! test binaries; each uses part of it).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// target/<profile>/deps, where `cargo test` leaves libsrt.a and libsrt.so built from the
/// same sources as the test (target/<profile> itself may hold older ones from `cargo build`).
pub fn lib_dir() -> PathBuf {
    std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// crates/srt-capi/include.
pub fn include_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("include")
}

/// The C compiler: $CC or cc.
pub fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".into())
}

/// A scratch directory for this test binary.
pub fn out_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// -DSRT_SINGLE when the library is single precision.
pub fn precision_flags() -> Vec<&'static str> {
    if cfg!(feature = "single") {
        vec!["-DSRT_SINGLE"]
    } else {
        vec![]
    }
}

/// libsrt.so's SONAME, as build.rs sets it.
pub fn soname() -> String {
    match env!("CARGO_PKG_VERSION_MAJOR") {
        "0" => format!("libsrt.so.0.{}", env!("CARGO_PKG_VERSION_MINOR")),
        major => format!("libsrt.so.{major}"),
    }
}

/// How a C program links libsrt.
#[derive(Clone, Copy, Debug)]
pub enum Link {
    /// libsrt.a
    Static,
    /// libsrt.so, found through an rpath
    Shared,
}

/// Compiles examples/c/NAME.c against the library into `dir`, warnings as errors.
pub fn build(name: &str, link: Link, dir: &Path) -> PathBuf {
    let src = repo().join("examples/c").join(format!("{name}.c"));
    let exe = dir.join(format!("{name}-{link:?}"));
    let lib = lib_dir();
    let mut cmd = Command::new(cc());
    cmd.args([
        "-std=c89",
        "-Wall",
        "-Wextra",
        "-pedantic",
        "-Werror",
        "-O1",
    ])
    .args(precision_flags());
    cmd.arg("-I")
        .arg(include_dir())
        .arg(&src)
        .arg("-o")
        .arg(&exe);
    match link {
        Link::Static => {
            let a = lib.join("libsrt.a");
            assert!(
                a.exists(),
                "{} is missing: cargo builds it with the tests",
                a.display()
            );
            cmd.arg(a).args(["-lpthread", "-ldl", "-lm"]);
        }
        Link::Shared => {
            assert!(lib.join("libsrt.so").exists());
            // The program records the library's SONAME: let that name reach this build.
            let _ = std::os::unix::fs::symlink("libsrt.so", lib.join(soname()));
            cmd.arg("-L")
                .arg(&lib)
                .arg("-lsrt")
                .arg(format!("-Wl,-rpath,{}", lib.display()));
        }
    }
    let out = cmd.output().expect("a C compiler (cc) runs");
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Compiles C `sources` (with `-std=<std>` and the include directories) into `exe`, linked
/// against libsrt.a, warnings as errors.
pub fn compile(sources: &[PathBuf], includes: &[PathBuf], std: &str, exe: &Path) {
    let a = lib_dir().join("libsrt.a");
    assert!(
        a.exists(),
        "{} is missing: cargo builds it with the tests",
        a.display()
    );
    let mut cmd = Command::new(cc());
    cmd.arg(format!("-std={std}"))
        .args(["-Wall", "-Wextra", "-pedantic", "-Werror", "-O1"])
        .args(precision_flags());
    for dir in includes {
        cmd.arg("-I").arg(dir);
    }
    cmd.args(sources)
        .arg("-o")
        .arg(exe)
        .arg(a)
        .args(["-lpthread", "-ldl", "-lm"]);
    let out = cmd.output().expect("a C compiler (cc) runs");
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The stdout of a finished program, failing the test (with its stdout and stderr) unless it
/// exited successfully.
pub fn stdout_of_success(exe: &Path, out: std::process::Output) -> String {
    assert!(
        out.status.success(),
        "{} failed:\n{}{}",
        exe.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Whether `program` is an executable file on PATH.
pub fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
}

/// Says on the terminal that a test skipped and why (the test harness would hide an
/// `eprintln!` of a passing test).
pub fn skipped(why: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "skipped: {why}");
}

/// Kills the child when dropped, so that a failing test leaves no process behind.
pub struct Killed(pub std::process::Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts a throwaway X server on a free display that the server picks itself (`-displayfd`)
/// and waits (20 s at most) until it says it is ready for clients; returns the display name
/// and the server, which is killed when dropped.
///
/// Letting Xvfb choose keeps a test off a display that another server holds, and off the
/// socket file a killed server left behind (which exists before a new server on that number
/// listens, so waiting for the file alone let a client connect too early and fail).
pub fn start_xvfb() -> (String, Killed) {
    use std::io::BufRead;
    use std::process::Stdio;
    use std::time::Duration;
    let mut xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1024x768x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let stdout = xvfb.stdout.take().unwrap();
    let server = Killed(xvfb);
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufReader::new(stdout).read_line(&mut line);
        let _ = sender.send(line);
    });
    let line = receiver
        .recv_timeout(Duration::from_secs(20))
        .expect("Xvfb did not say it was ready within 20 s");
    let number: u32 = line
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("Xvfb ended or printed no display number: {line:?}"));
    (format!(":{number}"), server)
}
