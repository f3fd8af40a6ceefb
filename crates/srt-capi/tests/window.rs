//! The window under Xvfb: the C demo opens a real window, renders into it, and a screenshot
//! taken after the render matches the PNG it saved within 1/255. Skipped, with a message, when
//! Xvfb or xwd is not installed (`.ci/run` installs them: `apt-get install xvfb x11-apps`).

mod common;

use common::{build, lib_dir, on_path, Killed, Link};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;

/// An XWD screenshot as (width, height, 0xRRGGBB pixels).
fn parse_xwd(bytes: &[u8]) -> (usize, usize, Vec<u32>) {
    let be = u32::from_be_bytes(bytes[0..4].try_into().unwrap()) < 4096;
    let field = |i: usize| {
        let b: [u8; 4] = bytes[4 * i..4 * i + 4].try_into().unwrap();
        if be {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        }
    };
    let (header_size, width, height) = (field(0) as usize, field(4) as usize, field(5) as usize);
    let (byte_order, bits_per_pixel, bytes_per_line) = (field(7), field(11), field(12) as usize);
    let (red_mask, green_mask, blue_mask, ncolors) =
        (field(14), field(15), field(16), field(19) as usize);
    assert_eq!(bits_per_pixel, 32, "this test reads 32-bit XWD only");
    let data = &bytes[header_size + 12 * ncolors..];
    let channel = |v: u32, mask: u32| (v & mask) >> mask.trailing_zeros();
    let mut pixels = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            let p: [u8; 4] = data[y * bytes_per_line + 4 * x..][..4].try_into().unwrap();
            let v = if byte_order == 0 {
                u32::from_le_bytes(p)
            } else {
                u32::from_be_bytes(p)
            };
            pixels.push(
                (channel(v, red_mask) << 16)
                    | (channel(v, green_mask) << 8)
                    | channel(v, blue_mask),
            );
        }
    }
    (width, height, pixels)
}

#[test]
fn demo_window_shows_the_rendered_image() {
    for tool in ["Xvfb", "xwd"] {
        if !on_path(tool) {
            common::skipped(&format!(
                "the window test ({tool} is not installed: apt-get install xvfb x11-apps)"
            ));
            return;
        }
    }
    let (display, _xvfb) = common::start_xvfb();

    let png_path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("window/demo-window.png");
    let demo = Command::new(build("demo", Link::Shared, &common::out_dir("window")))
        .arg(&png_path)
        .env("DISPLAY", &display)
        .env_remove("SRT_HEADLESS")
        .env("LD_LIBRARY_PATH", lib_dir())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut demo = Killed(demo);
    let mut lines = BufReader::new(demo.0.stdout.take().unwrap()).lines();
    assert_eq!(
        lines.next().map(|l| l.unwrap()).as_deref(),
        Some("rendered"),
        "the demo did not finish rendering"
    );
    std::thread::sleep(Duration::from_millis(500));
    let shot = Command::new("xwd")
        .args([
            "-display",
            &display,
            "-name",
            "SRT: SDL Ray Tracer",
            "-silent",
        ])
        .output()
        .unwrap();
    assert!(
        shot.status.success(),
        "xwd found no SRT window: {}",
        String::from_utf8_lossy(&shot.stderr)
    );
    let (w, h, screen) = parse_xwd(&shot.stdout);
    assert_eq!((w, h), (800, 600), "window size");

    let decoder = png::Decoder::new(std::io::Cursor::new(std::fs::read(&png_path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    let mut worst = 0;
    for (i, rgb) in buf.chunks_exact(3).enumerate() {
        let s = screen[i];
        let got = [(s >> 16) as u8, (s >> 8) as u8, s as u8];
        for c in 0..3 {
            worst = worst.max(got[c].abs_diff(rgb[c]));
        }
    }
    assert!(
        worst <= 1,
        "the window differs from the saved image by up to {worst}/255"
    );
}
