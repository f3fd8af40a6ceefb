//! `srt`: renders SRT's demo scene (no arguments) or a scene file (`srt render SCENE`).
//!
//! Exit codes: 0 once the image is written; 2 for usage errors (checked before anything is
//! rendered, the output file included); 3 for a scene file that cannot be read or parsed; 4
//! when rendering or writing the image fails.
//!
//! The steps, one function each: [`parse_options`] (the options and the output decided and
//! checked by [`output`], the scene file read by [`safety`]) → [`build_scene`] (the view
//! options applied by [`view`]) → [`render`] → [`write`], then the summary and `--stats`
//! ([`stats`]).

mod bench;
mod output;
mod slurm;
mod stats;
mod view;

use clap::{ArgAction, Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use srt_api::{Context, SuperSamplingMode};
use srt_core::image::{Image, ImageFormat, PngOptions};
use srt_core::math::{Real, Vec3, Vec4};
use srt_core::render::{display_aov, Aov, RayCounts, RenderOutput, Tile, MAX_PIXELS, MAX_SIDE};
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
    /// Measure ray throughput on a mesh (OBJ): the workloads and camera of
    /// shared/bench/embree_bench.c, one line each, to compare with embree.sh.
    Bench(bench::BenchArgs),
    /// Render a scene file on a Slurm cluster: an array job of --tasks parts and a job that
    /// merges them into -o OUT (the bytes of srt render with the same options).
    Slurm(slurm::SlurmArgs),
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

/// Why `srt` stops before the image is written: the exit code and the message.
#[derive(Debug, PartialEq)]
struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    /// The command line's fault (exit 2).
    fn usage(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_USAGE,
            message: message.to_string(),
        }
    }

    /// The scene file's fault (exit 3).
    fn scene(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_SCENE,
            message: message.to_string(),
        }
    }

    /// Rendering or writing failed (exit 4).
    fn render(message: impl std::fmt::Display) -> Self {
        Self {
            code: EXIT_RENDER,
            message: message.to_string(),
        }
    }
}

/// A scene file named on the command line, read (by its file policy) but not yet parsed.
#[derive(Debug)]
struct SceneFile {
    path: PathBuf,
    text: String,
    policy: srt_io::FilePolicy,
}

/// What the command line asks for, checked: the scene (`None` for the demo), the options,
/// and where the image goes in which format.
#[derive(Debug)]
struct Plan {
    scene: Option<SceneFile>,
    opts: Output,
    out: PathBuf,
    format: ImageFormat,
}

/// How long the scene took: parsing the file, and building (the BVH for a file, all of the
/// API calls for the demo).
#[derive(Clone, Copy, Debug)]
struct BuildTimes {
    parse: Duration,
    build: Duration,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    safety::remove_temporary_files_on_signals();
    let result = match cli.command {
        Some(Command::Bench(args)) => bench::run(args),
        Some(Command::Slurm(args)) => slurm::run(args),
        command => run(Cli { command, ..cli }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure { code, message }) => fail(code, message),
    }
}

/// The steps: parse options → build scene → render → write, then the report.
fn run(cli: Cli) -> Result<(), Failure> {
    let plan = parse_options(cli)?;
    let opts = &plan.opts;
    let mut ctx = Context::default();
    let times = build_scene(&mut ctx, &plan)?;
    let (w, h) = ctx.size();
    let mut window = opts
        .window
        .then(|| Window::open("SRT: SDL Ray Tracer", w, h));
    if let Some(reason) = window.as_ref().and_then(Window::headless_reason) {
        eprintln!("srt: no window ({reason}); rendering to the file only");
    }
    let RenderOutput {
        image,
        rays,
        elapsed,
    } = render(&mut ctx, window.as_mut(), opts.quiet)?;
    write(image, ctx.render_settings().aov, &plan)?;
    safety::output_written();
    if !opts.quiet {
        eprintln!("{}", summary(&plan.out, (w, h), times, elapsed, rays));
    }
    if opts.stats {
        if let Some(scene) = ctx.scene() {
            eprintln!("{}", stats::gather(scene, rays, w, h));
        }
    }
    if let Some(win) = window.as_mut() {
        win.wait_close();
    }
    Ok(())
}

/// Step 1: the options that cannot work and the output are refused before anything is read
/// or rendered; then the scene file is read and the output checked against its inputs.
fn parse_options(cli: Cli) -> Result<Plan, Failure> {
    let (scene, opts) = match cli.command {
        None => (None, cli.output),
        Some(Command::Render { scene, output }) => (Some(scene), output),
        Some(Command::Bench(_)) => return Err(Failure::usage("srt bench does not render")),
        Some(Command::Slurm(_)) => return Err(Failure::usage("srt slurm renders on Slurm")),
    };
    check_options(&opts, scene.is_some()).map_err(Failure::usage)?;
    let (out, format) =
        output::decide(opts.output.as_deref(), scene.as_deref()).map_err(Failure::usage)?;
    check_format(&opts, format).map_err(Failure::usage)?;
    let scene = match scene {
        None => None,
        Some(path) => {
            let policy = opts.safety.policy(&path);
            let text = safety::read_scene(&path, &policy).map_err(Failure::scene)?;
            output::check_not_an_input(&out, &output::inputs(&path, &text, &policy))
                .map_err(Failure::usage)?;
            Some(SceneFile { path, text, policy })
        }
    };
    Ok(Plan {
        scene,
        opts,
        out,
        format,
    })
}

/// Step 2: the settings that the scene's aspect ratio and lens depend on, the scene (the
/// file through the view overrides, or the demo), then the render options.
fn build_scene(ctx: &mut Context, plan: &Plan) -> Result<BuildTimes, Failure> {
    let opts = &plan.opts;
    ctx.threads(opts.threads)
        .map_err(|e| Failure::usage(format!("--threads: {e}")))?;
    if let Some((w, h)) = opts.size {
        ctx.set_size(w, h)
            .map_err(|e| Failure::usage(format!("--size: {e}")))?;
    }
    ctx.transparent_background(opts.alpha)
        .map_err(Failure::usage)?;
    let start = Instant::now();
    let build = match &plan.scene {
        Some(file) => build_file(ctx, file, opts)?,
        None => {
            // The demo is built by API calls, not parsed: all of its time is "build".
            srt_api::demo::original_demo(ctx).map_err(Failure::scene)?;
            start.elapsed()
        }
    };
    let parse = start.elapsed().saturating_sub(build);
    apply_options(ctx, opts).map_err(Failure::usage)?;
    Ok(BuildTimes { parse, build })
}

/// The line after a render: where the image went and how long each step took.
fn summary(
    out: &Path,
    (w, h): (u32, u32),
    times: BuildTimes,
    elapsed: Duration,
    rays: RayCounts,
) -> String {
    let secs = elapsed.as_secs_f64();
    let rays = rays.total();
    format!(
        "srt: wrote {} ({w}x{h}): parse {:.3} s, build {:.3} s, render {secs:.3} s, {rays} rays ({:.2} Mrays/s)",
        std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf()).display(),
        times.parse.as_secs_f64(),
        times.build.as_secs_f64(),
        rays as f64 / secs.max(1e-9) / 1e6
    )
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
fn build_file(ctx: &mut Context, file: &SceneFile, o: &Output) -> Result<Duration, Failure> {
    let SceneFile { path, text, policy } = file;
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
                return Err(Failure::usage(format!(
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
            return Err(Failure::scene(format!(
                "{name}: not a scene file SRT knows (NFF or Wavefront OBJ)"
            )))
        }
    };
    if let Some(problem) = sink.problem.take() {
        return Err(Failure::usage(problem));
    }
    let report = loaded.map_err(Failure::scene)?;
    for w in &report.warnings {
        eprintln!("srt: {w}");
    }
    // Shapes the API refused (degenerate ones) were reported as warnings just above.
    ctx.get_error();
    if !o.light.is_empty() {
        add_lights(ctx, &o.light).map_err(Failure::usage)?;
    }
    let bvh = Instant::now();
    ctx.end_scene().map_err(Failure::scene)?;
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

/// Step 4: writes the image in the decided format: debug channels as raw values in float
/// formats (depth as one channel in PFM) and as display colours, converted in place,
/// otherwise.
fn write(image: Image, aov: Option<Aov>, plan: &Plan) -> Result<(), Failure> {
    let options = PngOptions {
        alpha: plan.opts.alpha,
        srgb: plan.opts.srgb,
    };
    let out = plan.out.as_path();
    let written = match aov {
        Some(Aov::Depth) if plan.format == ImageFormat::Pfm => image.write_pfm_channel(out, 0),
        Some(aov) if !plan.format.is_float() => display_aov(image, aov).save(out, options),
        _ => image.save(out, options),
    };
    written.map_err(|e| Failure::render(format!("cannot write {}: {e}", out.display())))
}

/// The render options (depth, super sampling, debug channel), applied after the scene.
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
            threshold: t as Real,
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

/// Step 3: renders with a progress bar on a terminal, plain lines otherwise, nothing when
/// quiet.
fn render(
    ctx: &mut Context,
    window: Option<&mut Window>,
    quiet: bool,
) -> Result<RenderOutput, Failure> {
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
    out.map_err(|e| match e {
        srt_api::ApiError::OutOfMemory => {
            let (w, h) = ctx.size();
            let bytes = Image::bytes_for(w, h);
            Failure::render(format!(
                "rendering failed: out of memory for the {w}x{h} frame buffer ({bytes} bytes)"
            ))
        }
        e => Failure::render(format!("rendering failed: {e}")),
    })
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

    const SCENE: &str = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 40 30\nb 0 0 0.5\nl 3 3 5\nf 1 0 0 0.8 0.2 20 0 1\ns 0 0 0 1\n";

    /// A fresh folder for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("srt-main-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// `parse_options` of `srt ARGS…`.
    fn plan(args: &[&str]) -> Result<Plan, Failure> {
        let args = std::iter::once("srt").chain(args.iter().copied());
        parse_options(Cli::try_parse_from(args).unwrap())
    }

    /// A scene file `name` holding `text` in `dir`, as a string for the command line.
    fn scene_file(dir: &Path, name: &str, text: &str) -> String {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    }

    #[test]
    fn parse_options_refuses_the_command_line_before_reading_the_scene() {
        let err = plan(&["--eye", "1,2,3"]).unwrap_err();
        assert_eq!(err.code, EXIT_USAGE);
        assert!(
            err.message.contains("--eye applies to scene files"),
            "{err:?}"
        );
        // A bad output is refused before the (missing) scene is read: exit 2, not 3.
        let missing = "/no-such-dir-srt/scene.nff";
        assert_eq!(
            plan(&["render", missing, "-o", "x.tiff"]).unwrap_err().code,
            EXIT_USAGE
        );
        let dir = scratch("parse");
        let out = dir.join("out.png");
        let out = out.to_str().unwrap();
        let err = plan(&["render", missing, "-o", out]).unwrap_err();
        assert_eq!(err.code, EXIT_SCENE);
        assert!(err.message.contains("scene.nff"), "{err:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn parse_options_reads_the_scene_and_decides_the_output() {
        let dir = scratch("read");
        let scene = scene_file(&dir, "ball.nff", SCENE);
        let out = dir.join("ball.pfm");
        let p = plan(&["render", &scene, "-o", out.to_str().unwrap()]).unwrap();
        assert_eq!(
            (p.out.as_path(), p.format),
            (out.as_path(), ImageFormat::Pfm)
        );
        assert_eq!(p.scene.as_ref().map(|f| f.text.as_str()), Some(SCENE));
        // The demo has no scene file.
        assert!(plan(&["-o", out.to_str().unwrap()])
            .unwrap()
            .scene
            .is_none());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn build_scene_applies_the_options_and_blames_the_right_side() {
        let dir = scratch("build");
        let scene = scene_file(&dir, "ball.nff", SCENE);
        let out = dir.join("ball.png");
        let out = out.to_str().unwrap();
        let mut ctx = Context::default();
        let p = plan(&["render", &scene, "-o", out, "--size", "20x10", "--ss", "3"]).unwrap();
        build_scene(&mut ctx, &p).unwrap();
        assert_eq!(
            ctx.size(),
            (20, 10),
            "--size replaces the file's resolution"
        );
        assert_eq!(ctx.scene().map(|s| s.shapes().len()), Some(1));
        assert!(
            ctx.render_settings().sampling != Default::default(),
            "--ss applied"
        );
        // --light is an OBJ option: the command line's fault.
        let p = plan(&["render", &scene, "-o", out, "--light", "1,2,3"]).unwrap();
        let err = build_scene(&mut Context::default(), &p).unwrap_err();
        assert_eq!(err.code, EXIT_USAGE);
        assert!(
            err.message.contains("--light and --smooth are for OBJ"),
            "{err:?}"
        );
        // A file that is no scene: the file's fault.
        let junk = scene_file(&dir, "junk.txt", "hello\n");
        let p = plan(&["render", &junk, "-o", out]).unwrap();
        let err = build_scene(&mut Context::default(), &p).unwrap_err();
        assert_eq!(err.code, EXIT_SCENE);
        assert!(err.message.contains("not a scene file"), "{err:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn render_and_write_a_depth_channel_as_raw_values_and_as_grey() {
        let dir = scratch("write");
        let scene = scene_file(&dir, "ball.nff", SCENE);
        for name in ["depth.pfm", "depth.png"] {
            let out = dir.join(name);
            let args = ["render", &scene, "-o", out.to_str().unwrap()];
            let p = plan(&[&args[..], &["--size", "16x12", "--aov", "depth", "--quiet"]].concat())
                .unwrap();
            let mut ctx = Context::default();
            build_scene(&mut ctx, &p).unwrap();
            let rendered = render(&mut ctx, None, true).unwrap();
            assert_eq!((rendered.image.width(), rendered.image.height()), (16, 12));
            write(rendered.image, ctx.render_settings().aov, &p).unwrap();
        }
        // PFM: one channel (Pf) of raw eye-space depth.
        let pfm = std::fs::read(dir.join("depth.pfm")).unwrap();
        assert!(pfm.starts_with(b"Pf\n16 12\n-1.0\n"));
        assert_eq!(pfm.len(), b"Pf\n16 12\n-1.0\n".len() + 16 * 12 * 4);
        // PNG: display grey, the nearest hit white and the background (the corners) black.
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(dir.join("depth.png")).unwrap(),
        ));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        let reds: Vec<u8> = buf[..info.buffer_size()]
            .iter()
            .step_by(3)
            .copied()
            .collect();
        assert_eq!(reds.len(), 16 * 12);
        assert_eq!((reds[0], reds.iter().max().copied()), (0, Some(255)));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_summary_names_the_file_the_size_and_the_rays() {
        let times = BuildTimes {
            parse: Duration::from_millis(20),
            build: Duration::from_millis(5),
        };
        let rays = RayCounts {
            primary: 1_000_000,
            ..RayCounts::default()
        };
        let line = summary(
            Path::new("/tmp/a.png"),
            (8, 4),
            times,
            Duration::from_secs(2),
            rays,
        );
        assert_eq!(
            line,
            "srt: wrote /tmp/a.png (8x4): parse 0.020 s, build 0.005 s, render 2.000 s, 1000000 rays (0.50 Mrays/s)"
        );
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
            _ => None,
        };
        assert_eq!(smooth(&["srt", "render", "a.obj", "--smooth"]), Some(60.0));
        assert_eq!(
            smooth(&["srt", "render", "--smooth=30", "a.obj"]),
            Some(30.0)
        );
        assert_eq!(smooth(&["srt", "render", "a.obj"]), None);
    }
}
