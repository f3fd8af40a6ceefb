//! `srt`: renders the built-in demo scene to `srt.png` when run with no arguments.

use srt::window::Window;
use srt_api::Context;
use srt_core::image::PngOptions;
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: srt [-o OUT.png] [--threads N] [--window]\n\nWith no arguments, renders SRT's demo scene (800x600) to srt.png.\n--window shows the image as it renders (Esc or the close button ends).";

fn main() -> ExitCode {
    let mut out = String::from("srt.png");
    let mut threads = 0usize;
    let mut show = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-o" | "--output" => match args.next() {
                Some(v) => out = v,
                None => return usage("-o needs a file name"),
            },
            "--threads" => match args.next().and_then(|v| v.parse().ok()) {
                Some(n) => threads = n,
                None => return usage("--threads needs a number"),
            },
            "--window" => show = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => return usage(&format!("unknown argument '{other}'")),
        }
    }
    let mut ctx = Context::default();
    if let Err(e) = ctx
        .threads(threads)
        .and_then(|_| srt_api::demo::original_demo(&mut ctx))
    {
        eprintln!("srt: building the demo scene failed: {e}");
        return ExitCode::FAILURE;
    }
    let (w, h) = ctx.size();
    let mut window = show.then(|| Window::open("SRT: SDL Ray Tracer", w, h));
    if let Some(reason) = window.as_ref().and_then(Window::headless_reason) {
        eprintln!("srt: no window ({reason}); rendering to the file only");
    }
    let result = match window.as_mut() {
        Some(win) => srt::window::render_into(win, &mut ctx),
        None => ctx.render(),
    };
    let rendered = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("srt: rendering failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    let path = Path::new(&out);
    if let Err(e) = rendered.image.save(path, PngOptions::default()) {
        eprintln!("srt: cannot write {}: {e}", path.display());
        return ExitCode::FAILURE;
    }
    let secs = rendered.elapsed.as_secs_f64();
    let rays = rendered.rays.total();
    println!(
        "srt: wrote {} ({}x{}) in {:.2} s, {} rays ({:.1} Mrays/s)",
        std::path::absolute(path)
            .unwrap_or_else(|_| path.to_path_buf())
            .display(),
        rendered.image.width(),
        rendered.image.height(),
        secs,
        rays,
        rays as f64 / secs.max(1e-9) / 1e6
    );
    if let Some(win) = window.as_mut() {
        win.wait_close();
    }
    ExitCode::SUCCESS
}

fn usage(msg: &str) -> ExitCode {
    eprintln!("srt: {msg}\n{USAGE}");
    ExitCode::from(2)
}
