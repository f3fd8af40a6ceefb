//! The original SRT's API from C, through the compatibility headers in include/compat: they
//! compile cleanly as C89, C99, C11, C++98 and C++11, each on its own; a program in the shape
//! of the original demo builds without warnings, runs headless through its SDL 1.2 loop and
//! renders the demo; the helpers print the values worked out by hand from ORIGINAL_API.md;
//! every one of the original's 135 user-facing names is declared and used by a compiled file;
//! under Xvfb (with xdotool) the program keeps its window up until Esc ends its SDL loop.

mod common;

use common::{cc, compile, include_dir, lib_dir, on_path, precision_flags, Killed};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn out_dir() -> PathBuf {
    common::out_dir("compat")
}

fn compat_include() -> PathBuf {
    include_dir().join("compat")
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/compat")
        .join(name)
}

/// The 14 headers with the original's names.
const HEADERS: [&str; 14] = [
    "srtAssert.h",
    "srtBuffer.h",
    "srtColor.h",
    "srtDynamicArray.h",
    "srtEntity.h",
    "srtLighting.h",
    "srtMaterial.h",
    "srtMath.h",
    "srtMatrix.h",
    "srtRay.h",
    "srtReal.h",
    "srtScene.h",
    "srtShapes.h",
    "srtVector.h",
];

/// Runs a program headless and returns its stdout; a program still running after two
/// minutes (an event loop that never sees SDL_QUIT) is killed and fails the test.
fn run(exe: &Path, envs: &[(&str, &Path)]) -> String {
    let mut cmd = Command::new(exe);
    cmd.env("SRT_HEADLESS", "1")
        .env("LD_LIBRARY_PATH", lib_dir())
        .env_remove("SRT_SAVE_ON_QUIT")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in envs {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(120) {
            child.kill().unwrap();
            panic!("{} did not exit: its event loop never ended", exe.display());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    common::stdout_of_success(exe, child.wait_with_output().unwrap())
}

#[test]
fn headers_compile_alone_and_together_as_c89_c99_c11_and_cpp_without_warnings() {
    let dir = out_dir();
    let mut all: String = HEADERS
        .iter()
        .chain(["SDL/SDL.h"].iter())
        .map(|h| format!("#include \"{h}\"\n"))
        .collect();
    all.push_str(
        "int main(void) { srtVector3 v = SRT_VECTOR3_UNIT_Z; srtColor c = SRT_RED; \
         SRT_ASSERT(sizeof v == 12); return (int)(v.x + c.b) + (sizeof(srtReal) == (size_t)srtRealSize() ? 0 : 1); }\n",
    );
    let mut cases = Vec::new();
    let c = dir.join("all.c");
    std::fs::write(&c, &all).unwrap();
    let cpp = dir.join("all.cpp");
    std::fs::write(&cpp, &all).unwrap();
    for std in ["c89", "c99", "c11"] {
        cases.push((cc(), std.to_string(), c.clone()));
    }
    for std in ["c++98", "c++11"] {
        cases.push(("c++".to_string(), std.to_string(), cpp.clone()));
    }
    // Each header is self-contained (the original's needed a certain order).
    for h in HEADERS.iter().chain(["SDL/SDL.h"].iter()) {
        let one = dir.join(format!("one_{}.c", h.replace(['/', '.'], "_")));
        std::fs::write(
            &one,
            format!("#include \"{h}\"\nint main(void) {{ return 0; }}\n"),
        )
        .unwrap();
        cases.push((cc(), "c89".into(), one));
    }
    for (compiler, std, file) in cases {
        let out = Command::new(&compiler)
            .arg(format!("-std={std}"))
            .args(["-Wall", "-Wextra", "-pedantic", "-Werror", "-fsyntax-only"])
            .args(precision_flags())
            .arg("-I")
            .arg(compat_include())
            .arg(&file)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{compiler} -std={std} {}: {}",
            file.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn including_srt_h_first_is_refused_with_a_clear_message() {
    let src = out_dir().join("srt_first.c");
    std::fs::write(
        &src,
        "#include \"srt.h\"\n#include \"srtScene.h\"\nint main(void) { return 0; }\n",
    )
    .unwrap();
    let out = Command::new(cc())
        .args(["-fsyntax-only", "-I"])
        .arg(include_dir())
        .arg("-I")
        .arg(compat_include())
        .arg(&src)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("srt.h was included before"));
}

/// Every line helpers.c prints, as worked out by hand from ORIGINAL_API.md (the reasoning is
/// beside the lines that need it).
const EXPECTED_HELPERS: &str = "\
pi 3.141593
trig 1.000000 1.000000 1.000000 1.414214
minmax 1 2 3 2 2
clamp 0 1 0.25
angles 1.570796 45.000000
sizeof srtVector3 12
add { 1.500000, 1.000000, 7.000000 }
sub { 0.500000, 3.000000, -1.000000 }
mult { 2.000000, 4.000000, 6.000000 }
dot 10.500000
equals 1 0
cross { 11.000000, -2.500000, -2.000000 }
cross x y { 0.000000, 0.000000, 1.000000 }
normalize { 0.600000, 0.000000, 0.800000 }
normalize zero { 0.000000, 0.000000, 0.000000 }
reflect { 1.000000, 1.000000, 0.000000 }
unit z { 0.000000, 0.000000, 1.000000 }
second unit { 1.000000, 1.000000, 0.000000 }
map FFFF0000 FF00FF00 FF0000FF FFFFFFFF FF000000 00000000 FFFFFF00 FFFF00FF 7FFF3F00
purple { 1.000000, 1.000000, 0.000000, 1.000000 }
cmult { 0.250000, 1.000000, 0.062500, 0.000000 }
cscale { 1.000000, 2.000000, 0.500000, 0.000000 }
cadd { 1.500000, 2.000000, 1.250000, 1.000000 }
saturate { 0.000000, 1.000000, 0.500000, 1.000000 }
cequals 1 0
translate then turn { 3.000000, 2.000000, -11.000000 }
turn then translate { 13.000000, 2.000000, -1.000000 }
scaled normal { 2.000000, 3.000000, 4.000000 }
rot x { 0.000000, 0.866025, 0.500000 }
rot y { 0.500000, 0.000000, 0.866025 }
rot z { 0.866025, 0.500000, 0.000000 }
{ 1.000000, 0.000000, 0.000000, 10.000000 }
{ 0.000000, 1.000000, 0.000000, 0.000000 }
{ 0.000000, 0.000000, 1.000000, 0.000000 }
{ 0.000000, 0.000000, 0.000000, 1.000000 }
add 2 0
inverse 1 0.333333
singular 0 7
inverse in place 1 -10
transpose in place -10 1
centroid { 1.000000, 1.000000, -1.000000 }
plane 0.000000 1.000000 0.000000 1.000000
ccw 1 0
area 2.000000
tri centroid { 1.333333, 1.000000, -0.666667 }
one third 0.333333
contains 1 0 1
sphere 1 4.000000 { 0.000000, 0.000000, -4.000000 } { 0.000000, 0.000000, 1.000000 }
sphere away 0
sphere inside 1 0.000000 { 0.000000, 1.000000, 0.000000 }
plane hit 1 3.000000
plane behind 0 -3.000000
plane parallel 0 99.000000
polygon 1 4.600000 { 0.000000, -1.000000, 0.000000 }
aabb 1 0.500000 { 0.000000, 0.000000, 1.000000 } { 0.000000, 0.000000, 1.000000 }
aabb too short 0
box 1 3.000000 -3.000000 1.000000
assertions enabled
silent without a hook 0
assert 1 2 + 2 == 5
assert msg 2 evaluated > 0 [1+2, evaluated]
unused 0
defaults 45 1 6
clear { 1.000000, 0.250000, 0.500000, 0.750000 }
put pixel read back 255 0 0 255
pointer write after paint { 1.000000, 0.250000, 1.000000, 0.750000 }
outside 1
outside error 0x501
buffer error 0x0
lights 0 1 2 3 4
lights error 0x0
modes 0 1
literal modes error 0x0
bad mode hook 3 mode == SRT_MODELVIEW || mode == SRT_PROJECTION
bad mode error 0x500
depth outside a scene hook 3
pointer forms agree 1
sphere lit 1
small scene error 0x0
depth inside a scene hook 4 SRT_SCENE_STATE != SRT_BEGUN_STATE
depth zero hook 5
depth zero error 0x501
scene error 0x0
quit after 1 polls
again 1 1 then 0 null 1
";

// How the less obvious lines follow from ORIGINAL_API.md:
// - minmax: srtMin(NaN, 2) and srtMax(NaN, 2) return the second argument (§1.2).
// - cross: (1, 2, 3) × (0.5, −1, 4) = (2·4 − 3·(−1), 3·0.5 − 1·4, 1·(−1) − 2·0.5).
// - map: 0xAARRGGBB with channels × 255 truncated: {a 0.5, r 1, g 0.25, b 0} is 7F FF 3F 00.
// - translate then turn: srtMat44_Mult(T(10,0,0), RotY(90°)) applies T first: (1,2,3) →
//   (11,2,3) → (z, y, −x) = (3, 2, −11); the other order gives (3, 2, −1) + (10, 0, 0).
// - rotations by SRT_PI/6: X sends +y to (0, cos, sin), Y sends +z to (sin, 0, cos), Z sends
//   +x to (cos, sin, 0): cos 30° = 0.866025, sin 30° = 0.5.
// - srtMat44_Print prints rows: row 0 of T(10, 0, 0) is m[0], m[4], m[8], m[12] = 1 0 0 10.
// - the square (0,1,0) (2,1,0) (2,1,−2) (0,1,−2) runs counter-clockwise seen from +y: its
//   plane is y = 1, the fan's area-weighted centroid (1, 1, −1); triangle 0,1,2 has area 2 and
//   centroid (4/3, 1, −2/3); wound the other way it still contains (1, 1, −1) (the fix).
// - sphere at (0,0,−5) radius 1 from the origin along −z: t = 4, point (0,0,−4), normal +z;
//   from (0, 0.5, −5) inside: t clamped to 0, normal (point − centre) normalised = +y.
// - plane y = 2 from (0,5,0): t = (2 − 5)/(−1) = 3 going down, −3 going up (written, miss),
//   untouched when parallel. The ceiling y = 2.6 hit from y = −2 going up: t = 4.6, and the
//   normal faces the origin, −y (the fixed side rule).
// - aabb: the segment (0,0,3) → (0,0,−1) enters z = 1 at half its length.
// - box: 2 × 0.5 × 0.5 half extents turned 90° about y, centred at z = −5: its long side lies
//   along z, so the ray from the origin along −z enters at z = −3, t = 3, normal +z.
// - the hook counts: SRT_ASSERT(2 + 2 == 5) is the first call (none while the hook is NULL),
//   SRT_ASSERT_MSG the second with the text "1+2, evaluated"; srtMatrixMode(7) the third;
//   srtRecursiveDepth(3) outside a scene none, inside a scene the fourth, (0) the fifth.
// - errors: srtGetPixel(8, 0) on an 8-wide image and srtRecursiveDepth(0) are
//   SRT_INVALID_VALUE (0x501); mode 7 is SRT_INVALID_ENUM (0x500).
// - the SDL loop headless: the first poll returns SDL_QUIT, the next none, then SDL_QUIT again.

#[test]
fn helpers_print_the_values_worked_out_by_hand() {
    let exe = out_dir().join("helpers");
    compile(
        &[fixture("helpers.c"), fixture("second_unit.c")],
        &[compat_include()],
        "c99",
        &exe,
    );
    let out = run(&exe, &[]);
    let mut lines = out.lines();
    // srtReal.h follows the library's precision.
    let (precision, epsilon) = if cfg!(feature = "single") {
        ("precision 0 1 4", "limits 1 1 1.19209e-07")
    } else {
        ("precision 1 0 8", "limits 1 1 2.22045e-16")
    };
    assert_eq!(lines.next(), Some(precision));
    assert_eq!(lines.next(), Some(epsilon));
    for (i, want) in EXPECTED_HELPERS.lines().enumerate() {
        assert_eq!(
            lines.next(),
            Some(want),
            "line {} of the expected output",
            i + 3
        );
    }
    assert_eq!(lines.next(), None, "more output than expected:\n{out}");
}

/// The Rust API's rendering of the original demo.
fn rust_demo() -> Vec<[u8; 4]> {
    let mut ctx = srt_api::Context::with_size(800, 600).unwrap();
    srt_api::demo::original_demo(&mut ctx).unwrap();
    let rgba = ctx.render().unwrap().image.to_rgba8(false);
    rgba.chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

fn read_png(path: &Path) -> (u32, u32, Vec<[u8; 4]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .map(|c| [c[0], c[1], c[2], if channels == 4 { c[3] } else { 255 }])
        .collect();
    (info.width, info.height, pixels)
}

#[test]
fn the_original_demo_builds_unchanged_runs_its_sdl_loop_headless_and_renders_the_demo() {
    let exe = out_dir().join("original_demo");
    // The original falls off the end of main, which needs C99.
    compile(
        &[fixture("original_demo.c")],
        &[compat_include()],
        "c99",
        &exe,
    );
    let png = out_dir().join("original_demo.png");
    let _ = std::fs::remove_file(&png);
    let out = run(&exe, &[("SRT_SAVE_ON_QUIT", &png)]);
    // T(0.65, −1.15, −1.05) applied to the origin; RotY(−20°) applied to +z is
    // (sin −20°, 0, cos −20°).
    assert_eq!(
        out,
        "box at { 0.650000, -1.150000, -1.050000 }, facing { -0.342020, 0.000000, 0.939693 }\n"
    );
    let (w, h, c_pixels) = read_png(&png);
    assert_eq!((w, h), (800, 600));
    // The saved PNG is RGB. The same scene as srt_api::demo::original_demo, except that the
    // box's centre is rounded to float and its rotation comes from srtMat44_RotationY with
    // SRT_PI's ten decimals: measured, not one pixel differs (in both precisions).
    let rust = rust_demo();
    let differing: Vec<u8> = c_pixels
        .iter()
        .zip(&rust)
        .map(|(a, b)| (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap())
        .filter(|&d| d > 0)
        .collect();
    let worst = differing.iter().copied().max().unwrap_or(0);
    assert!(
        differing.is_empty(),
        "{} of {} pixels differ from the Rust demo, by at most {worst}/255",
        differing.len(),
        rust.len()
    );
}

/// Names declared in a C header: every identifier that appears in it.
fn words(text: &str) -> std::collections::HashSet<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect()
}

#[test]
fn every_original_name_is_declared_by_its_header_and_used_by_a_compiled_c_file() {
    let list = std::fs::read_to_string(fixture("original_names.txt")).unwrap();
    let names: Vec<(&str, &str)> = list
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_once(' ').expect("`header name` lines"))
        .collect();
    assert_eq!(names.len(), 135, "ORIGINAL_API.md counts 135 (a) names");
    let srt_h = std::fs::read_to_string(include_dir().join("srt.h")).unwrap();
    let compiled: String = ["original_demo.c", "helpers.c", "second_unit.c"]
        .iter()
        .map(|f| std::fs::read_to_string(fixture(f)).unwrap())
        .collect();
    let used = words(&compiled);
    let native = words(&srt_h);
    let mut missing = Vec::new();
    for (header, name) in &names {
        assert!(HEADERS.contains(header), "{header} is not one of the 14");
        let text = std::fs::read_to_string(compat_include().join(header)).unwrap();
        if !words(&text).contains(name) && !native.contains(name) {
            missing.push(format!("{name} is declared by neither {header} nor srt.h"));
        }
        if !used.contains(name) {
            missing.push(format!("{name} is used by no compiled C file"));
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

#[test]
fn every_symbol_of_the_compat_module_is_declared_by_a_compat_header() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/compat");
    let mut headers = String::new();
    for dir in [compat_include(), compat_include().join("SDL")] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "h") {
                headers += &std::fs::read_to_string(p).unwrap();
            }
        }
    }
    let declared = words(&headers);
    let mut symbols = Vec::new();
    for e in std::fs::read_dir(src).unwrap() {
        let text = std::fs::read_to_string(e.unwrap().path()).unwrap();
        let mut lines = text.lines();
        while let Some(l) = lines.next() {
            if l.trim() != "#[no_mangle]" {
                continue;
            }
            // The item follows, possibly after an attribute.
            let item = lines
                .by_ref()
                .find(|l| !l.trim().starts_with("#["))
                .unwrap();
            let name = item
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .skip_while(|w| !matches!(*w, "fn" | "static"))
                .skip(1)
                .find(|w| !w.is_empty() && *w != "mut")
                .unwrap_or_else(|| panic!("no name in {item}"));
            symbols.push(name.to_string());
        }
    }
    assert!(symbols.len() > 80, "too few symbols found: {symbols:?}");
    let undeclared: Vec<_> = symbols
        .iter()
        .filter(|s| !declared.contains(s.as_str()))
        .collect();
    assert!(
        undeclared.is_empty(),
        "not in any compat header: {undeclared:?}"
    );
}

#[test]
fn with_a_window_the_sdl_loop_runs_until_esc_is_pressed() {
    for tool in ["Xvfb", "xdotool"] {
        if !on_path(tool) {
            common::skipped(&format!(
                "the compat window test ({tool} is not installed: apt-get install xvfb xdotool)"
            ));
            return;
        }
    }
    let exe = out_dir().join("original_demo_window");
    compile(
        &[fixture("original_demo.c")],
        &[compat_include()],
        "c99",
        &exe,
    );
    let (display, _xvfb) = common::start_xvfb();
    let demo = Command::new(&exe)
        .env("DISPLAY", &display)
        .env_remove("SRT_HEADLESS")
        .env_remove("SRT_SAVE_ON_QUIT")
        .env("LD_LIBRARY_PATH", lib_dir())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut demo = Killed(demo);
    let xdotool = |args: &[&str]| {
        Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &display)
            .output()
            .unwrap()
    };
    let start = Instant::now();
    while !xdotool(&["search", "--name", "SRT: SDL Ray Tracer"])
        .status
        .success()
    {
        if let Some(status) = demo.0.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(&mut demo.0.stderr.take().unwrap(), &mut err).unwrap();
            panic!("the program ended ({status}) before its window appeared:\n{err}");
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no SRT window appeared"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    // Time to render; then the SDL loop must keep polling while the window is open.
    std::thread::sleep(Duration::from_secs(4));
    assert!(
        demo.0.try_wait().unwrap().is_none(),
        "the program ended with its window open"
    );
    xdotool(&["keydown", "Escape"]);
    std::thread::sleep(Duration::from_millis(300));
    xdotool(&["keyup", "Escape"]);
    let start = Instant::now();
    let status = loop {
        if let Some(s) = demo.0.try_wait().unwrap() {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "Esc did not end the SDL loop"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "{status}");
    let mut out = String::new();
    std::io::Read::read_to_string(&mut demo.0.stdout.take().unwrap(), &mut out).unwrap();
    assert!(out.starts_with("box at "), "{out}");
}
