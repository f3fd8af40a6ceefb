//! `srt`: renders SRT's demo scene (no arguments) or a scene file (`srt render SCENE`).
//!
//! Exit codes: 0 once the image is written; 2 for usage errors; 3 for a scene file that
//! cannot be read or parsed; 4 when rendering or writing the image fails.

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use srt::window::Window;
use srt_api::{Context, SuperSamplingMode};
use srt_core::image::PngOptions;
use srt_core::math::Real;
use srt_core::render::{display_aov, Aov, RenderOutput, Tile};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

mod safety;

const EXIT_SCENE: u8 = 3;
const EXIT_RENDER: u8 = 4;

/// SRT, the Simple Ray Tracer. With no command, renders the built-in demo to srt.png.
#[derive(Parser, Debug)]
#[command(version, about, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    output: Output,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene file (NFF or Wavefront OBJ, recognised from the content).
    Render {
        /// The scene file.
        scene: PathBuf,
        #[command(flatten)]
        output: Output,
    },
}

#[derive(Args, Debug, Clone)]
struct Output {
    /// Output image (.png, .ppm or .pfm); default: srt.png, or the scene's name with .png.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Image size, WIDTHxHEIGHT (default: the scene's, or 800x600).
    #[arg(long, value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// N×N super sampling (1 turns it off).
    #[arg(long)]
    ss: Option<u32>,
    /// Jitter the super samples (with --seed).
    #[arg(long)]
    jitter: bool,
    /// Adaptive super sampling with this POV-Ray threshold (0.3 is POV-Ray's default).
    #[arg(long)]
    adaptive: Option<f64>,
    /// Recursion depth limit (primary rays are depth 1).
    #[arg(long)]
    depth: Option<u32>,
    /// Seed of the jitter.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Encode sRGB on output instead of writing the values as they are.
    #[arg(long)]
    srgb: bool,
    /// Write RGBA (the clear colour's alpha where nothing is hit).
    #[arg(long)]
    alpha: bool,
    /// Write a debug channel instead of the colour: depth, normal or id (raw values in a .pfm,
    /// display colours in a .png).
    #[arg(long, value_parser = ["depth", "normal", "id"])]
    aov: Option<String>,
    /// Show the image in a window as it renders (Esc or the close button ends).
    #[arg(long)]
    window: bool,
    /// OBJ camera position, X,Y,Z (default: framing the bounds from the front).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    eye: Option<[f64; 3]>,
    /// OBJ camera target, X,Y,Z (default: the centre of the bounds).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    target: Option<[f64; 3]>,
    /// OBJ vertical field of view in degrees.
    #[arg(long, default_value_t = 45.0, value_parser = parse_fov)]
    fov: f64,
    /// No progress and no statistics.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    safety: safety::Safety,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT"))?;
    let (w, h): (u32, u32) = (
        w.parse().map_err(|_| format!("bad width in '{s}'"))?,
        h.parse().map_err(|_| format!("bad height in '{s}'"))?,
    );
    if w == 0 || h == 0 || w > 1 << 15 || h > 1 << 15 || w as u64 * h as u64 > 1 << 28 {
        return Err(format!(
            "size {w}x{h} is out of range (1 to 32768 a side, 2^28 pixels in all)"
        ));
    }
    Ok((w, h))
}

/// Builds the scene into the context; returns the time spent building the BVH.
type SceneBuilder = Box<dyn FnOnce(&mut Context) -> Result<std::time::Duration, String>>;

fn parse_fov(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v < 180.0 => Ok(v),
        _ => Err(format!(
            "'{s}' is not a field of view between 0 and 180 degrees"
        )),
    }
}

fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("'{s}' is not X,Y,Z"))?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([x, y, z]),
        _ => Err(format!("'{s}' is not X,Y,Z")),
    }
}

fn fail(code: u8, msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("srt: {msg}");
    ExitCode::from(code)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    safety::remove_temporary_files_on_signals();
    let mut ctx = Context::default();
    let parse_start = Instant::now();
    let (out, opts, build_scene): (PathBuf, Output, SceneBuilder) = match cli.command {
        None => {
            let out = cli
                .output
                .output
                .clone()
                .unwrap_or_else(|| PathBuf::from("srt.png"));
            (
                out,
                cli.output,
                // The demo is built by API calls, not parsed: all of its time is "build".
                Box::new(|ctx: &mut Context| {
                    let start = Instant::now();
                    srt_api::demo::original_demo(ctx)
                        .map(|_| start.elapsed())
                        .map_err(|e| e.to_string())
                }),
            )
        }
        Some(Command::Render { scene, output }) => {
            let out = output
                .output
                .clone()
                .unwrap_or_else(|| scene.with_extension("png"));
            let size = output.size;
            let vec3 =
                |v: [f64; 3]| srt_core::math::Vec3::new(v[0] as Real, v[1] as Real, v[2] as Real);
            let obj = srt_io::ObjOptions {
                size: size.unwrap_or((800, 600)),
                eye: output.eye.map(vec3),
                target: output.target.map(vec3),
                fov: output.fov as Real,
            };
            let policy = output.safety.policy(&scene);
            (
                out,
                output,
                Box::new(move |ctx: &mut Context| {
                    let text = safety::read_scene(&scene, &policy)?;
                    let name = scene.display().to_string();
                    match srt_io::detect_format(&text) {
                        Some(srt_io::Format::Nff) => {
                            let loaded =
                                srt_io::load_nff(&name, &text, srt_io::NffOptions { size }, ctx);
                            finish_load(ctx, loaded)
                        }
                        Some(srt_io::Format::Obj) => {
                            let loaded = srt_io::load_obj_with(&scene, &text, obj, &policy, ctx);
                            finish_load(ctx, loaded)
                        }
                        None => Err(format!(
                            "{name}: not a scene file SRT knows (NFF or Wavefront OBJ)"
                        )),
                    }
                }),
            )
        }
    };
    // Settings from the command line, before the scene so that the demo's own choices
    // (super sampling) can be overridden after.
    if let Err(e) = ctx.threads(opts.threads) {
        return fail(2, format!("--threads: {e}"));
    }
    let built = match build_scene(&mut ctx) {
        Ok(d) => d,
        Err(e) => return fail(EXIT_SCENE, e),
    };
    let parse = parse_start.elapsed().saturating_sub(built);
    if let Err(e) = apply_options(&mut ctx, &opts) {
        return fail(2, e);
    }
    let (w, h) = ctx.size();
    let mut window = opts
        .window
        .then(|| Window::open("SRT: SDL Ray Tracer", w, h));
    if let Some(reason) = window.as_ref().and_then(Window::headless_reason) {
        eprintln!("srt: no window ({reason}); rendering to the file only");
    }
    let rendered = match render(&mut ctx, window.as_mut(), opts.quiet) {
        Ok(r) => r,
        Err(srt_api::ApiError::OutOfMemory) => {
            let bytes = srt_core::image::Image::bytes_for(w, h);
            return fail(
                EXIT_RENDER,
                format!(
                    "rendering failed: out of memory for the {w}x{h} frame buffer ({bytes} bytes)"
                ),
            );
        }
        Err(e) => return fail(EXIT_RENDER, format!("rendering failed: {e}")),
    };
    let options = PngOptions {
        alpha: opts.alpha,
        srgb: opts.srgb,
    };
    let raw = out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pfm"));
    let image = match ctx.render_settings().aov {
        Some(aov) if !raw => display_aov(&rendered.image, aov),
        _ => rendered.image.clone(),
    };
    if let Err(e) = image.save(&out, options) {
        return fail(EXIT_RENDER, format!("cannot write {}: {e}", out.display()));
    }
    if !opts.quiet {
        let secs = rendered.elapsed.as_secs_f64();
        let rays = rendered.rays.total();
        eprintln!(
            "srt: wrote {} ({w}x{h}): parse {:.3} s, build {:.3} s, render {secs:.3} s, {rays} rays ({:.2} Mrays/s)",
            std::path::absolute(&out).unwrap_or_else(|_| out.clone()).display(),
            parse.as_secs_f64(),
            built.as_secs_f64(),
            rays as f64 / secs.max(1e-9) / 1e6
        );
    }
    if let Some(win) = window.as_mut() {
        win.wait_close();
    }
    ExitCode::SUCCESS
}

/// Prints a loader's warnings and ends the scene; returns the time the BVH build took.
fn finish_load(
    ctx: &mut Context,
    loaded: Result<srt_io::LoadReport, srt_io::LoadError>,
) -> Result<std::time::Duration, String> {
    let report = loaded.map_err(|e| e.to_string())?;
    for w in &report.warnings {
        eprintln!("srt: {w}");
    }
    // Shapes the API refused (degenerate ones) were reported as warnings just above.
    ctx.get_error();
    let bvh = Instant::now();
    ctx.end_scene().map_err(|e| e.to_string())?;
    Ok(bvh.elapsed())
}

fn apply_options(ctx: &mut Context, o: &Output) -> Result<(), String> {
    if let Some((w, h)) = o.size {
        ctx.set_size(w, h).map_err(|e| format!("--size: {e}"))?;
    }
    if let Some(d) = o.depth {
        ctx.max_depth(d).map_err(|e| format!("--depth: {e}"))?;
    }
    if let Some(n) = o.ss {
        ctx.super_sampling(n.max(1))
            .map_err(|e| format!("--ss: {e}"))?;
        ctx.super_sampling_enabled(n > 1)
            .map_err(|e| e.to_string())?;
    }
    let mode = match (o.jitter, o.adaptive) {
        (true, Some(_)) => return Err("--jitter and --adaptive cannot be used together".into()),
        (true, None) => Some(SuperSamplingMode::Jittered { seed: o.seed }),
        (false, Some(t)) => Some(SuperSamplingMode::Adaptive {
            threshold: t as srt_core::math::Real,
        }),
        (false, None) => None,
    };
    if let Some(m) = mode {
        ctx.super_sampling_mode(m)
            .map_err(|e| format!("super sampling: {e}"))?;
        if o.ss.is_none() {
            ctx.super_sampling_enabled(true)
                .map_err(|e| e.to_string())?;
        }
    }
    let aov = match o.aov.as_deref() {
        Some("depth") => Some(Aov::Depth),
        Some("normal") => Some(Aov::Normal),
        Some("id") => Some(Aov::Id),
        _ => None,
    };
    ctx.aov(aov).map_err(|e| format!("--aov: {e}"))?;
    Ok(())
}

/// Renders with a progress bar on a terminal, plain lines otherwise, nothing when quiet.
fn render(
    ctx: &mut Context,
    window: Option<&mut Window>,
    quiet: bool,
) -> Result<RenderOutput, srt_api::ApiError> {
    let terminal = std::io::stderr().is_terminal();
    let bar = (!quiet && terminal).then(|| {
        let bar = ProgressBar::new(1);
        if let Ok(style) = ProgressStyle::with_template(
            "{bar:40} {percent:>3}% {elapsed_precise} ETA {eta_precise}",
        ) {
            bar.set_style(style);
        }
        bar
    });
    let last_quarter = AtomicUsize::new(0);
    let start = Instant::now();
    let on_tile = |_: &Tile, done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        } else if !quiet {
            let quarter = done * 4 / total;
            if quarter > last_quarter.fetch_max(quarter, Ordering::Relaxed) {
                eprintln!(
                    "srt: {}% rendered ({:.1} s)",
                    quarter * 25,
                    start.elapsed().as_secs_f64()
                );
            }
        }
    };
    let out = match window {
        Some(w) => srt::window::render_into_with(w, ctx, &on_tile),
        None => ctx.render_with(&on_tile),
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn sizes_parse_and_bad_ones_are_refused() {
        assert_eq!(parse_size("1024x768"), Ok((1024, 768)));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("10").is_err());
        assert!(parse_size("axb").is_err());
        assert!(
            parse_size("32768x32768").is_err(),
            "more pixels than a context takes"
        );
        assert!(parse_fov("0").is_err() && parse_fov("180").is_err() && parse_fov("60").is_ok());
    }

    #[test]
    fn cli_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }

    #[test]
    fn output_defaults_to_the_scene_name() {
        let cli =
            Cli::try_parse_from(["srt", "render", "scenes/balls.nff", "--size", "64x64"]).unwrap();
        match cli.command {
            Some(Command::Render { scene, output }) => {
                assert_eq!(scene.with_extension("png"), Path::new("scenes/balls.png"));
                assert_eq!(output.size, Some((64, 64)));
            }
            other => panic!("{other:?}"),
        }
    }
}
