//! `srt`: renders SRT's demo scene (no arguments) or a scene file (`srt render SCENE`).
//!
//! Exit codes: 0 once the image is written; 2 for usage errors (checked before anything is
//! rendered, the output file included); 3 for a scene file that cannot be read or parsed; 4
//! when rendering or writing the image fails.
//!
//! The steps: options → output decided and checked ([`output`]) → scene built (the view
//! options applied by [`view`]) → render → write, then `--stats` ([`stats`]).

mod output;
mod stats;
mod view;

use clap::{ArgAction, Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use srt_api::{Context, SuperSamplingMode};
use srt_core::image::{ImageFormat, PngOptions};
use srt_core::math::{Real, Vec3, Vec4};
use srt_core::render::{display_aov, Aov, RenderOutput, Tile, MAX_PIXELS, MAX_SIDE};
use srt_window::Window;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

mod safety;

const EXIT_USAGE: u8 = 2;
const EXIT_SCENE: u8 = 3;
const EXIT_RENDER: u8 = 4;

/// SRT, the Simple Ray Tracer. With no command, renders the built-in demo to ./srt.png.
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
    /// Output image: .png, .ppm, .pfm, .exr or .hdr (default: srt.png for the demo, the
    /// scene's name with .png for a file, in the current directory). Checked before rendering;
    /// an input of the render (an OBJ's texture, say) is never overwritten.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Image size, WIDTHxHEIGHT (default: the scene's, or 800x600); the aspect ratio follows it.
    #[arg(long, value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// N×N super sampling, 1 to 16 (1 turns it off).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16))]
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
    /// Encode PNG with the sRGB transfer curve (and mark it sRGB) instead of writing the
    /// linear values as they are, which is what OpenGL and the original SRT show. PNG only.
    #[arg(long)]
    srgb: bool,
    /// Transparent background: write RGBA (PNG, EXR) with alpha 0 where the camera sees no
    /// shape and the fraction of super samples that hit at edges; a surface keeps its
    /// material's alpha, reflections of the background included. PNG colours are straight
    /// (not premultiplied, as PNG defines); EXR colours are premultiplied (as OpenEXR defines).
    #[arg(long)]
    alpha: bool,
    /// Write a debug channel instead of the colour: depth, normal or id (raw values in .pfm,
    /// .exr or .hdr, depth as a one-channel Pf in .pfm; display colours in .png, depth
    /// grey from the nearest hit, white, to the farthest).
    #[arg(long, value_parser = ["depth", "normal", "id"])]
    aov: Option<String>,
    /// Show the image in a window as it renders (Esc or the close button ends).
    #[arg(long)]
    window: bool,
    /// Camera position X,Y,Z, replacing the file's (OBJ default: framing the mesh from the
    /// front). A view straight along the up direction gets another up vector.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    eye: Option<[f64; 3]>,
    /// Camera target X,Y,Z, replacing the file's (OBJ default: the centre of the bounds).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    target: Option<[f64; 3]>,
    /// Vertical field of view in degrees, replacing the file's (OBJ default: 45).
    #[arg(long, value_parser = parse_fov)]
    fov: Option<f64>,
    /// OBJ: a white point light at X,Y,Z instead of the default light (repeatable).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, action = ArgAction::Append)]
    light: Vec<[f64; 3]>,
    /// OBJ: smooth normals for faces without them, across edges whose faces meet at less
    /// than ANGLE degrees (default 60; write --smooth=ANGLE before the scene name).
    #[arg(long, num_args = 0..=1, default_missing_value = "60", value_parser = parse_angle)]
    smooth: Option<f64>,
    /// Print counts after the render: shapes by kind, lights, BVH nodes and depth, rays by
    /// kind, shape tests per camera ray (even with --quiet).
    #[arg(long)]
    stats: bool,
    /// No progress and no timing line.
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
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE || w as u64 * h as u64 > MAX_PIXELS {
        return Err(format!(
            "size {w}x{h} is out of range (1 to {MAX_SIDE} a side, {MAX_PIXELS} pixels in all)"
        ));
    }
    Ok((w, h))
}

fn parse_fov(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v < 180.0 => Ok(v),
        _ => Err(format!(
            "'{s}' is not a field of view between 0 and 180 degrees"
        )),
    }
}

fn parse_angle(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=180.0).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not an angle from 0 to 180 degrees")),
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

fn vec3(v: [f64; 3]) -> Vec3 {
    Vec3::new(v[0] as Real, v[1] as Real, v[2] as Real)
}

/// Why the scene could not be built: the command line's fault (exit 2) or the file's (3).
enum BuildError {
    Usage(String),
    Scene(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    safety::remove_temporary_files_on_signals();
    let (scene, opts) = match cli.command {
        None => (None, cli.output),
        Some(Command::Render { scene, output }) => (Some(scene), output),
    };
    // 1. Options that cannot work, and the output, before anything is read or rendered.
    if let Err(e) = check_options(&opts, scene.is_some()) {
        return fail(EXIT_USAGE, e);
    }
    let (out, format) = match output::decide(opts.output.as_deref(), scene.as_deref()) {
        Ok(o) => o,
        Err(e) => return fail(EXIT_USAGE, e),
    };
    if let Err(e) = check_format(&opts, format) {
        return fail(EXIT_USAGE, e);
    }
    let policy = scene.as_deref().map(|path| opts.safety.policy(path));
    let text = match (&scene, &policy) {
        (Some(path), Some(policy)) => match safety::read_scene(path, policy) {
            Ok(t) => Some(t),
            Err(e) => return fail(EXIT_SCENE, e),
        },
        _ => None,
    };
    if let (Some(path), Some(text), Some(policy)) = (&scene, &text, &policy) {
        if let Err(e) = output::check_not_an_input(&out, &output::inputs(path, text, policy)) {
            return fail(EXIT_USAGE, e);
        }
    }
    // 2. The context: settings that the scene's aspect ratio and lens depend on come first.
    let mut ctx = Context::default();
    let setup = ctx
        .threads(opts.threads)
        .map_err(|e| format!("--threads: {e}"))
        .and_then(|_| match opts.size {
            Some((w, h)) => ctx.set_size(w, h).map_err(|e| format!("--size: {e}")),
            None => Ok(()),
        })
        .and_then(|_| {
            ctx.transparent_background(opts.alpha)
                .map_err(|e| e.to_string())
        });
    if let Err(e) = setup {
        return fail(EXIT_USAGE, e);
    }
    // 3. The scene.
    let parse_start = Instant::now();
    let built = match (&scene, &text) {
        (Some(path), Some(text)) => {
            let policy = policy.as_ref().expect("a scene file has a policy");
            build_file(&mut ctx, path, text, policy, &opts)
        }
        _ => {
            // The demo is built by API calls, not parsed: all of its time is "build".
            let start = Instant::now();
            srt_api::demo::original_demo(&mut ctx)
                .map(|_| start.elapsed())
                .map_err(|e| BuildError::Scene(e.to_string()))
        }
    };
    let built = match built {
        Ok(d) => d,
        Err(BuildError::Usage(e)) => return fail(EXIT_USAGE, e),
        Err(BuildError::Scene(e)) => return fail(EXIT_SCENE, e),
    };
    let parse = parse_start.elapsed().saturating_sub(built);
    if let Err(e) = apply_options(&mut ctx, &opts) {
        return fail(EXIT_USAGE, e);
    }
    // 4. Render.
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
    // 5. Write.
    if let Err(e) = write(&rendered, ctx.render_settings().aov, &out, format, &opts) {
        return fail(EXIT_RENDER, format!("cannot write {}: {e}", out.display()));
    }
    safety::output_written();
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
    if opts.stats {
        if let Some(scene) = ctx.scene() {
            eprintln!("{}", stats::gather(scene, rendered.rays, w, h));
        }
    }
    if let Some(win) = window.as_mut() {
        win.wait_close();
    }
    ExitCode::SUCCESS
}

/// Options that make no sense together or for this kind of scene (never silently ignored).
fn check_options(o: &Output, file: bool) -> Result<(), String> {
    if !file {
        let given = [
            ("--eye", o.eye.is_some()),
            ("--target", o.target.is_some()),
            ("--fov", o.fov.is_some()),
            ("--light", !o.light.is_empty()),
            ("--smooth", o.smooth.is_some()),
        ];
        if let Some((name, _)) = given.iter().find(|(_, on)| *on) {
            return Err(format!(
                "{name} applies to scene files (srt render FILE); the demo's camera and lights are fixed"
            ));
        }
    }
    if let (Some(e), Some(t)) = (o.eye, o.target) {
        if e == t {
            return Err(format!(
                "--eye and --target are the same point ({},{},{})",
                e[0], e[1], e[2]
            ));
        }
    }
    if o.jitter && o.adaptive.is_some() {
        return Err("--jitter and --adaptive cannot be used together".into());
    }
    Ok(())
}

/// Options the chosen file format cannot honour.
fn check_format(o: &Output, format: ImageFormat) -> Result<(), String> {
    if o.alpha && !matches!(format, ImageFormat::Png | ImageFormat::Exr) {
        return Err(format!(
            "--alpha needs .png or .exr ({format:?} has no alpha channel)"
        ));
    }
    if o.srgb && format != ImageFormat::Png {
        return Err(format!(
            "--srgb applies to .png only ({format:?} holds linear values)"
        ));
    }
    Ok(())
}

/// Loads a scene file through the view overrides; returns the time the BVH build took.
fn build_file(
    ctx: &mut Context,
    path: &Path,
    text: &str,
    policy: &srt_io::FilePolicy,
    o: &Output,
) -> Result<Duration, BuildError> {
    let name = path.display().to_string();
    let view = view::ViewOverrides {
        size: o.size,
        eye: o.eye.map(vec3),
        target: o.target.map(vec3),
        fov: o.fov.map(|f| f as Real),
    };
    let mut sink = view::Overriding::new(ctx, view);
    let loaded = match srt_io::detect_format(text) {
        Some(srt_io::Format::Nff) => {
            if !o.light.is_empty() || o.smooth.is_some() {
                return Err(BuildError::Usage(format!(
                    "--light and --smooth are for OBJ files; {name} is NFF, which has its own lights ('l') and normals ('pp')"
                )));
            }
            srt_io::load_nff(&name, text, srt_io::NffOptions { size: o.size }, &mut sink)
        }
        Some(srt_io::Format::Obj) => {
            let options = srt_io::ObjOptions {
                size: o.size.unwrap_or((800, 600)),
                eye: view.eye,
                target: view.target,
                fov: o.fov.unwrap_or(45.0) as Real,
                smooth_angle: o.smooth.map(|a| a as Real),
            };
            srt_io::load_obj_with(path, text, options, policy, &mut sink)
        }
        None => {
            return Err(BuildError::Scene(format!(
                "{name}: not a scene file SRT knows (NFF or Wavefront OBJ)"
            )))
        }
    };
    if let Some(problem) = sink.problem.take() {
        return Err(BuildError::Usage(problem));
    }
    let report = loaded.map_err(|e| BuildError::Scene(e.to_string()))?;
    for w in &report.warnings {
        eprintln!("srt: {w}");
    }
    // Shapes the API refused (degenerate ones) were reported as warnings just above.
    ctx.get_error();
    if !o.light.is_empty() {
        add_lights(ctx, &o.light).map_err(BuildError::Usage)?;
    }
    let bvh = Instant::now();
    ctx.end_scene()
        .map_err(|e| BuildError::Scene(e.to_string()))?;
    Ok(bvh.elapsed())
}

/// `--light`: white point lights (GL light 0's colours) instead of the OBJ default light.
fn add_lights(ctx: &mut Context, lights: &[[f64; 3]]) -> Result<(), String> {
    if lights.len() > srt_api::MAX_LIGHTS {
        return Err(format!(
            "--light: {} lights, at most {}",
            lights.len(),
            srt_api::MAX_LIGHTS
        ));
    }
    let white = srt_core::math::Rgba::ONE;
    let r = (|| {
        ctx.enable_light(0, false)?;
        for (i, p) in lights.iter().enumerate() {
            ctx.light_index(i)?;
            ctx.enable_light(i, true)?;
            ctx.light_diffuse(white)?;
            ctx.light_specular(white)?;
            ctx.light_position(Vec4::from((vec3(*p), 1.0)))?;
        }
        ctx.light_index(0)
    })();
    r.map_err(|e| format!("--light: {e}"))
}

/// Writes the image in the decided format: debug channels as raw values in float formats
/// (depth as one channel in PFM) and as display colours otherwise.
fn write(
    rendered: &RenderOutput,
    aov: Option<Aov>,
    out: &Path,
    format: ImageFormat,
    o: &Output,
) -> std::io::Result<()> {
    let options = PngOptions {
        alpha: o.alpha,
        srgb: o.srgb,
    };
    match aov {
        Some(Aov::Depth) if format == ImageFormat::Pfm => rendered.image.write_pfm_channel(out, 0),
        Some(aov) if !format.is_float() => display_aov(&rendered.image, aov).save(out, options),
        _ => rendered.image.save(out, options),
    }
}

fn apply_options(ctx: &mut Context, o: &Output) -> Result<(), String> {
    if let Some(d) = o.depth {
        ctx.max_depth(d).map_err(|e| format!("--depth: {e}"))?;
    }
    if let Some(n) = o.ss {
        ctx.super_sampling(n).map_err(|e| format!("--ss: {e}"))?;
        ctx.super_sampling_enabled(n > 1)
            .map_err(|e| e.to_string())?;
    }
    let mode = match (o.jitter, o.adaptive) {
        (true, _) => Some(SuperSamplingMode::Jittered { seed: o.seed }),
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
        Some(w) => srt_window::render_into_with(w, ctx, &on_tile),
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
    fn ss_zero_is_refused_and_smooth_takes_an_optional_angle() {
        assert!(Cli::try_parse_from(["srt", "--ss", "0"]).is_err());
        assert!(Cli::try_parse_from(["srt", "--ss", "17"]).is_err());
        let smooth = |args: &[&str]| match Cli::try_parse_from(args).unwrap().command {
            Some(Command::Render { output, .. }) => output.smooth,
            None => None,
        };
        assert_eq!(smooth(&["srt", "render", "a.obj", "--smooth"]), Some(60.0));
        assert_eq!(
            smooth(&["srt", "render", "--smooth=30", "a.obj"]),
            Some(30.0)
        );
        assert_eq!(smooth(&["srt", "render", "a.obj"]), None);
    }
}
