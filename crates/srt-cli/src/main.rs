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
mod checkpoint;
mod merge;
mod output;
mod part;
mod slurm;
mod stats;
mod tiled;
mod view;

use clap::{ArgAction, Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use output::Target;
use srt_api::{Context, SuperSamplingMode};
use srt_core::image::{Image, ImageFormat, PngOptions};
use srt_core::math::{Real, Vec3, Vec4};
use srt_core::render::{
    display_aov, Aov, PixelBounds, RayCounts, RenderOutput, Tile, MAX_PIXELS, MAX_SIDE,
};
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
        output: Box<Output>,
    },
    /// Measure ray throughput on a mesh (OBJ): the workloads and camera of
    /// shared/bench/embree_bench.c, one line each, to compare with embree.sh.
    Bench(bench::BenchArgs),
    /// Put partial images (.srtpart, from --tile or --region) together into the image a
    /// one-machine render writes, checking that they are of one render and cover it once.
    Merge(merge::MergeArgs),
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
    /// Render only the pixels of columns X0..X1 and rows Y0..Y1 of the image (half-open,
    /// counted from the top-left, as pbrt's --pixelbounds): to an image of the region's size,
    /// or to a .srtpart file for srt merge.
    #[arg(long, value_parser = parse_region, value_name = "X0,Y0,X1,Y1", conflicts_with = "tile")]
    region: Option<[u32; 4]>,
    /// Render part I of N (counted from 0) to a .srtpart file (default
    /// SCENE.part-I-of-N.srtpart) for srt merge: bands of rows dealt out in turn, so that the
    /// parts take about the same time.
    #[arg(long, value_parser = parse_tile, value_name = "I/N")]
    tile: Option<(u32, u32)>,
    /// Render N frames of a turntable, the camera orbiting the target (see --orbit), to
    /// NAME_0000.png, NAME_0001.png, ... (NAME from -o or the scene).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: Option<u32>,
    /// The turntable's sweep over all the frames, in degrees (default 360): frame I has the
    /// eye turned by I×DEGREES/N about the axis through the target along the up vector,
    /// counter-clockwise seen from above; the scene and its lights stay.
    #[arg(long, requires = "frames", allow_hyphen_values = true, value_parser = parse_orbit)]
    orbit: Option<f64>,
    /// Render only frame I (counted from 0) of --frames: one frame is one task.
    #[arg(long, requires = "frames")]
    frame: Option<u32>,
    /// Keep finished tiles in FILE as they are done; an interrupted render (Ctrl-C, a kill)
    /// run again with the same command and FILE continues from them, with the same bytes.
    /// Removed once the output is written.
    #[arg(long, value_name = "FILE")]
    checkpoint: Option<PathBuf>,
    /// Write the output every SECONDS (default 5) while rendering: the tiles done so far,
    /// black elsewhere (write --write-partial=SECONDS before the scene name).
    #[arg(long, value_name = "SECONDS", num_args = 0..=1, default_missing_value = "5", value_parser = parse_seconds)]
    write_partial: Option<f64>,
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

fn parse_region(s: &str) -> Result<[u32; 4], String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|x| x.trim().parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("'{s}' is not X0,Y0,X1,Y1 (pixel numbers)"))?;
    match v[..] {
        [x0, y0, x1, y1] if x0 < x1 && y0 < y1 => Ok([x0, y0, x1, y1]),
        [_, _, _, _] => Err(format!(
            "'{s}' is empty: X0 must be below X1 and Y0 below Y1 (the bounds are half-open)"
        )),
        _ => Err(format!("'{s}' is not X0,Y0,X1,Y1 (pixel numbers)")),
    }
}

fn parse_tile(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not I/N (part I of N, counted from 0)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (u32, u32) = (i.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if n == 0 || i >= n {
        return Err(format!(
            "'{s}': I counts from 0 and must be below N (0/{n} to {}/{n})",
            n.saturating_sub(1)
        ));
    }
    Ok((i, n))
}

fn parse_orbit(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= 36_000.0 => Ok(v),
        _ => Err(format!("'{s}' is not an angle in degrees (at most 36000)")),
    }
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=86_400.0).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not a number of seconds from 0 to 86400")),
    }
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
/// and where the image goes as what (for `--frames`, the name the frame names derive from).
#[derive(Debug)]
struct Plan {
    scene: Option<SceneFile>,
    opts: Output,
    out: PathBuf,
    target: Target,
}

impl Plan {
    /// The frames to render: `[None]` without `--frames`.
    fn frames(&self) -> Vec<Option<u32>> {
        match (self.opts.frames, self.opts.frame) {
            (None, _) => vec![None],
            (Some(_), Some(i)) => vec![Some(i)],
            (Some(n), None) => (0..n).map(Some).collect(),
        }
    }

    /// The output of `frame`: NAME_0007.EXT for frame 7 (more digits past 9999 frames).
    fn frame_path(&self, path: &Path, frame: Option<u32>) -> PathBuf {
        let (Some(i), Some(n)) = (frame, self.opts.frames) else {
            return path.to_path_buf();
        };
        let digits = (n.saturating_sub(1).max(1).ilog10() as usize + 1).max(4);
        let stem = path.file_stem().unwrap_or_default().to_string_lossy();
        let mut name = format!("{stem}_{i:0digits$}");
        if let Some(ext) = path.extension() {
            name = format!("{name}.{}", ext.to_string_lossy());
        }
        path.with_file_name(name)
    }

    /// The encoding options of the image (applied at merge for a part).
    fn write_options(&self) -> part::WriteOptions {
        part::WriteOptions {
            srgb: self.opts.srgb,
            alpha: self.opts.alpha,
            aov: self.opts.aov.clone(),
        }
    }

    /// Whether the render is one whole image in one go, shown in the window if asked: no
    /// region, part, checkpoint or partial writes.
    fn in_one_go(&self) -> bool {
        let o = &self.opts;
        o.region.is_none()
            && o.tile.is_none()
            && o.checkpoint.is_none()
            && o.write_partial.is_none()
            && self.target != Target::Part
    }

    /// The rectangles this render makes of a `width`×`height` image (never none).
    fn rects(&self, width: u32, height: u32) -> Result<Vec<PixelBounds>, Failure> {
        if let Some((i, n)) = self.opts.tile {
            return part::tile_rects(width, height, i, n).map_err(Failure::usage);
        }
        let Some([x0, y0, x1, y1]) = self.opts.region else {
            return PixelBounds::new(0, 0, width, height)
                .map(|whole| vec![whole])
                .ok_or_else(|| Failure::render(format!("the image {width}x{height} is empty")));
        };
        PixelBounds::new(x0, y0, x1, y1)
            .filter(|r| r.fits(width, height))
            .map(|r| vec![r])
            .ok_or_else(|| {
                Failure::usage(format!(
                    "--region {x0},{y0},{x1},{y1} is not inside the {width}x{height} image"
                ))
            })
    }

    /// The hash of what the pixels depend on (see [`part`]): SRT's version and precision,
    /// the scene's files, and the options that change pixels or their encoding, the frame
    /// included; not the threads, the output, the part or the reporting options.
    fn render_hash(&self, frame: Option<u32>) -> u64 {
        let mut h = part::Fnv::default();
        h.field(env!("CARGO_PKG_VERSION").as_bytes())
            .field(&(std::mem::size_of::<Real>() as u64).to_le_bytes());
        match &self.scene {
            None => {
                h.field(b"the demo");
            }
            Some(file) => {
                h.field(file.text.as_bytes());
                // The contents only: tasks may name the same files by other paths.
                for input in output::inputs(&file.path, &file.text, &file.policy)
                    .iter()
                    .skip(1)
                {
                    h.field(&std::fs::read(input).unwrap_or_default());
                }
            }
        }
        let o = Output {
            output: None,
            threads: 0,
            window: false,
            region: None,
            tile: None,
            frame,
            checkpoint: None,
            write_partial: None,
            stats: false,
            quiet: false,
            ..self.opts.clone()
        };
        h.field(format!("{o:?}").as_bytes());
        h.finish()
    }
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
        Some(Command::Merge(args)) => merge::run(args),
        Some(Command::Slurm(args)) => slurm::run(args),
        command => run(Cli { command, ..cli }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure { code, message }) => fail(code, message),
    }
}

/// The steps: parse options → build scene → render → write, then the report; once for each
/// frame.
fn run(cli: Cli) -> Result<(), Failure> {
    let plan = parse_options(cli)?;
    for frame in plan.frames() {
        render_frame(&plan, frame)?;
    }
    Ok(())
}

/// Renders one frame (or the only image) and writes it.
fn render_frame(plan: &Plan, frame: Option<u32>) -> Result<(), Failure> {
    let opts = &plan.opts;
    let out = plan.frame_path(&plan.out, frame);
    if let (Some(file), Some(_)) = (&plan.scene, frame) {
        output::check_not_an_input(&out, &output::inputs(&file.path, &file.text, &file.policy))
            .map_err(Failure::usage)?;
    }
    let mut ctx = Context::default();
    let times = build_scene(&mut ctx, plan, frame)?;
    let (w, h) = ctx.size();
    let rects = plan.rects(w, h)?;
    let mut window = opts
        .window
        .then(|| Window::open("SRT: SDL Ray Tracer", w, h));
    if let Some(reason) = window.as_ref().and_then(Window::headless_reason) {
        eprintln!("srt: no window ({reason}); rendering to the file only");
    }
    let (rays, elapsed) = if plan.in_one_go() {
        let RenderOutput {
            image,
            rays,
            elapsed,
        } = render(&mut ctx, window.as_mut(), opts.quiet)?;
        write(image, ctx.render_settings().aov, plan, &out)?;
        (rays, elapsed)
    } else {
        render_tiled(&mut ctx, plan, frame, &rects, window.as_mut(), &out)?
    };
    safety::output_written();
    if !opts.quiet {
        eprintln!("{}", summary(&out, (w, h), times, elapsed, rays));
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

/// Step 3 and 4 for a region, a part, a checkpoint or partial writes: renders the rectangles
/// tile by tile (through the checkpoint, showing them in the window for a whole image) and
/// writes the image or the part.
fn render_tiled(
    ctx: &mut Context,
    plan: &Plan,
    frame: Option<u32>,
    rects: &[PixelBounds],
    window: Option<&mut Window>,
    out: &Path,
) -> Result<(RayCounts, Duration), Failure> {
    let opts = &plan.opts;
    let start = Instant::now();
    let (w, h) = ctx.size();
    let hash = plan.render_hash(frame);
    let settings = ctx.render_settings();
    let scene = ctx
        .scene()
        .cloned()
        .ok_or_else(|| Failure::render("no scene was built"))?;
    let checkpoint = match &opts.checkpoint {
        Some(path) => {
            let path = plan.frame_path(path, frame);
            let cp = checkpoint::Checkpoint::open(&path, hash, (w, h)).map_err(Failure::usage)?;
            safety::keep_on_signals(&path);
            if !cp.done.is_empty() && !opts.quiet {
                eprintln!(
                    "srt: resuming from {}: {} tiles already rendered",
                    path.display(),
                    cp.done.len()
                );
            }
            Some(cp)
        }
        None => None,
    };
    let partial_failed = std::sync::atomic::AtomicBool::new(false);
    let write_partial = |image: Option<Image>| {
        let written = match image {
            Some(image) => write(image, settings.aov, plan, out),
            None => Err(Failure::render("out of memory for the partial image")),
        };
        if let Err(f) = written {
            if !partial_failed.swap(true, Ordering::Relaxed) {
                eprintln!("srt: --write-partial: {}", f.message);
            }
        }
    };
    let progress = Progress::new(opts.quiet);
    let on_tile = |t: &Tile, done: usize, total: usize| progress.tile(t, done, total);
    let run = |observer: &(dyn Fn(&Tile, usize, usize) + Sync)| {
        let extras = tiled::Extras {
            checkpoint: checkpoint.as_ref(),
            partial: opts
                .write_partial
                .map(|s| (Duration::from_secs_f64(s), &write_partial as _)),
            on_tile: observer,
        };
        tiled::render(&scene, &settings, rects, extras)
    };
    let rendered = match window {
        // A whole image, shown as it renders: the window wants it as a render's output.
        Some(win) => {
            let mut kept = None;
            srt_window::render_showing(win, &on_tile, |observer| {
                let r = run(observer).map_err(srt_api::ApiError::from)?;
                let out = RenderOutput {
                    image: r
                        .canvas
                        .first_image()
                        .ok_or(srt_api::ApiError::OutOfMemory)?,
                    rays: r.rays,
                    elapsed: start.elapsed(),
                };
                kept = Some(r);
                Ok(out)
            })
            .map_err(|e| Failure::render(format!("rendering failed: {e}")))?;
            kept.ok_or_else(|| Failure::render("rendering failed"))?
        }
        None => run(&on_tile).map_err(|e| Failure::render(format!("rendering failed: {e}")))?,
    };
    progress.finish();
    if let Some(e) = &rendered.checkpoint_error {
        eprintln!("srt: warning: could not record every tile in the checkpoint: {e}");
    }
    let rays = rendered.rays;
    match plan.target {
        Target::Image(_) => {
            let image = rendered
                .canvas
                .first_image()
                .ok_or_else(|| Failure::render(format!("out of memory for the {w}x{h} image")))?;
            write(image, settings.aov, plan, out)?
        }
        Target::Part => {
            let header = part::Header {
                size: (w, h),
                render: hash,
                source: plan
                    .scene
                    .as_ref()
                    .map_or("the demo".into(), |f| f.path.display().to_string()),
                write: plan.write_options(),
                which: match opts.tile {
                    Some((index, count)) => part::Which::Tile { index, count },
                    None => part::Which::Region,
                },
                rects: rects.to_vec(),
            };
            let part = part::Part {
                header,
                pixels: rendered.canvas.into_pixels(),
            };
            part.write(out)
                .map_err(|e| Failure::render(format!("cannot write {}: {e}", out.display())))?;
        }
    }
    if let Some(cp) = checkpoint {
        let path = cp.path().to_path_buf();
        if let Err(e) = cp.remove() {
            eprintln!(
                "srt: warning: cannot remove the checkpoint {}: {e}",
                path.display()
            );
        }
    }
    Ok((rays, start.elapsed()))
}

/// Step 1: the options that cannot work and the output are refused before anything is read
/// or rendered; then the scene file is read and the output checked against its inputs.
fn parse_options(cli: Cli) -> Result<Plan, Failure> {
    let (scene, opts) = match cli.command {
        None => (None, cli.output),
        Some(Command::Render { scene, output }) => (Some(scene), *output),
        Some(Command::Bench(_) | Command::Merge(_) | Command::Slurm(_)) => {
            return Err(Failure::usage("srt bench, merge and slurm do not render"))
        }
    };
    check_options(&opts, scene.is_some()).map_err(Failure::usage)?;
    // A part's default name says which part it is.
    let default_part = opts.tile.filter(|_| opts.output.is_none()).map(|(i, n)| {
        let stem = scene
            .as_deref()
            .and_then(Path::file_stem)
            .map_or("srt".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from(format!("{stem}.part-{i}-of-{n}.{}", output::PART_EXTENSION))
    });
    let explicit = opts.output.as_deref().or(default_part.as_deref());
    let (out, target) = output::decide(explicit, scene.as_deref()).map_err(Failure::usage)?;
    check_target(&opts, target).map_err(Failure::usage)?;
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
        target,
    })
}

/// Step 2: the settings that the scene's aspect ratio and lens depend on, the scene (the
/// file through the view overrides, or the demo), then the render options.
fn build_scene(ctx: &mut Context, plan: &Plan, frame: Option<u32>) -> Result<BuildTimes, Failure> {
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
        Some(file) => build_file(ctx, file, opts, orbit_angle(opts, frame))?,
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
            ("--frames", o.frames.is_some()),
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
    if let (Some(i), Some(n)) = (o.frame, o.frames) {
        if i >= n {
            return Err(format!(
                "--frame {i}: frames count from 0, so the last of --frames {n} is {}",
                n - 1
            ));
        }
    }
    if o.window && (o.region.is_some() || o.tile.is_some()) {
        return Err("--window shows whole images: drop it for --region or --tile".into());
    }
    Ok(())
}

/// Options the output cannot honour: a part is a .srtpart file, and an image's format has to
/// hold what is asked of it.
fn check_target(o: &Output, target: Target) -> Result<(), String> {
    match target {
        Target::Image(format) => {
            if let Some((i, n)) = o.tile {
                return Err(format!(
                    "--tile writes a part: name a .srtpart output (-o part-{i}-of-{n}.srtpart) and put the parts together with srt merge"
                ));
            }
            check_format(o.alpha, o.srgb, format)
        }
        Target::Part => {
            if o.write_partial.is_some() {
                return Err(
                    "--write-partial writes images: a .srtpart is written once, complete (use --checkpoint to keep tiles while rendering)"
                        .into(),
                );
            }
            if o.window {
                return Err("--window shows whole images, not .srtpart parts".into());
            }
            Ok(())
        }
    }
}

/// Encodings the chosen file format cannot honour (`--alpha`, `--srgb`).
fn check_format(alpha: bool, srgb: bool, format: ImageFormat) -> Result<(), String> {
    if alpha && !matches!(format, ImageFormat::Png | ImageFormat::Exr) {
        return Err(format!(
            "--alpha needs .png or .exr ({format:?} has no alpha channel)"
        ));
    }
    if srgb && format != ImageFormat::Png {
        return Err(format!(
            "--srgb applies to .png only ({format:?} holds linear values)"
        ));
    }
    Ok(())
}

/// The turntable angle of `frame` in degrees: I×`--orbit`/N.
fn orbit_angle(o: &Output, frame: Option<u32>) -> Option<Real> {
    let (i, n) = (frame?, o.frames?);
    Some((o.orbit.unwrap_or(360.0) * i as f64 / n as f64) as Real)
}

/// Loads a scene file through the view overrides (the turntable angle among them); returns
/// the time the BVH build took.
fn build_file(
    ctx: &mut Context,
    file: &SceneFile,
    o: &Output,
    orbit: Option<Real>,
) -> Result<Duration, Failure> {
    let SceneFile { path, text, policy } = file;
    let name = path.display().to_string();
    let view = view::ViewOverrides {
        size: o.size,
        eye: o.eye.map(vec3),
        target: o.target.map(vec3),
        fov: o.fov.map(|f| f as Real),
        orbit,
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

/// Step 4: writes the image to `out` in the plan's format (a part is written by
/// [`render_tiled`]).
fn write(image: Image, aov: Option<Aov>, plan: &Plan, out: &Path) -> Result<(), Failure> {
    match plan.target {
        Target::Image(format) => write_image(image, aov, &plan.write_options(), format, out),
        Target::Part => Err(Failure::render("a part is not an image")),
    }
}

/// Writes an image in `format`: debug channels as raw values in float formats (depth as one
/// channel in PFM) and as display colours, converted in place, otherwise. `srt render` and
/// `srt merge` both write through here, so their bytes agree.
fn write_image(
    image: Image,
    aov: Option<Aov>,
    options: &part::WriteOptions,
    format: ImageFormat,
    out: &Path,
) -> Result<(), Failure> {
    let png = PngOptions {
        alpha: options.alpha,
        srgb: options.srgb,
    };
    let written = match aov {
        Some(Aov::Depth) if format == ImageFormat::Pfm => image.write_pfm_channel(out, 0),
        Some(aov) if !format.is_float() => display_aov(image, aov).save(out, png),
        _ => image.save(out, png),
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
    ctx.aov(aov_named(o.aov.as_deref()))
        .map_err(|e| format!("--aov: {e}"))?;
    Ok(())
}

/// The debug channel of an `--aov` name (`None` for the colour).
fn aov_named(name: Option<&str>) -> Option<Aov> {
    match name {
        Some("depth") => Some(Aov::Depth),
        Some("normal") => Some(Aov::Normal),
        Some("id") => Some(Aov::Id),
        _ => None,
    }
}

/// Progress on stderr: a bar on a terminal, a line at each quarter otherwise, nothing when
/// quiet.
struct Progress {
    bar: Option<ProgressBar>,
    quiet: bool,
    last_quarter: AtomicUsize,
    start: Instant,
}

impl Progress {
    fn new(quiet: bool) -> Self {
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
        Self {
            bar,
            quiet,
            last_quarter: AtomicUsize::new(0),
            start: Instant::now(),
        }
    }

    /// A tile is done: `done` of `total`.
    fn tile(&self, _: &Tile, done: usize, total: usize) {
        if let Some(b) = &self.bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        } else if !self.quiet {
            let quarter = done * 4 / total.max(1);
            if quarter > self.last_quarter.fetch_max(quarter, Ordering::Relaxed) {
                eprintln!(
                    "srt: {}% rendered ({:.1} s)",
                    quarter * 25,
                    self.start.elapsed().as_secs_f64()
                );
            }
        }
    }

    /// The render is over: the bar goes.
    fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}

/// Step 3: renders with a progress bar on a terminal, plain lines otherwise, nothing when
/// quiet.
fn render(
    ctx: &mut Context,
    window: Option<&mut Window>,
    quiet: bool,
) -> Result<RenderOutput, Failure> {
    let progress = Progress::new(quiet);
    let on_tile = |t: &Tile, done: usize, total: usize| progress.tile(t, done, total);
    let out = match window {
        Some(w) => srt_window::render_into_with(w, ctx, &on_tile),
        None => ctx.render_with(&on_tile),
    };
    progress.finish();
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
            (p.out.as_path(), p.target),
            (out.as_path(), Target::Image(ImageFormat::Pfm))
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
        build_scene(&mut ctx, &p, None).unwrap();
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
        let err = build_scene(&mut Context::default(), &p, None).unwrap_err();
        assert_eq!(err.code, EXIT_USAGE);
        assert!(
            err.message.contains("--light and --smooth are for OBJ"),
            "{err:?}"
        );
        // A file that is no scene: the file's fault.
        let junk = scene_file(&dir, "junk.txt", "hello\n");
        let p = plan(&["render", &junk, "-o", out]).unwrap();
        let err = build_scene(&mut Context::default(), &p, None).unwrap_err();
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
            build_scene(&mut ctx, &p, None).unwrap();
            let rendered = render(&mut ctx, None, true).unwrap();
            assert_eq!((rendered.image.width(), rendered.image.height()), (16, 12));
            write(rendered.image, ctx.render_settings().aov, &p, &out).unwrap();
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
    fn the_render_hash_follows_the_pixels_not_the_run() {
        let dir = scratch("hash");
        let scene = scene_file(&dir, "ball.nff", SCENE);
        let other = scene_file(
            &dir,
            "other.nff",
            &SCENE.replace("s 0 0 0 1", "s 0 0 0 0.9"),
        );
        let hash = |args: &[&str]| {
            let p = plan(&[&["render", &scene][..], args].concat()).unwrap();
            p.render_hash(p.opts.frame)
        };
        let base = hash(&["-o", "a.srtpart"]);
        // Not the threads, the output, the part, the checkpoint or the reporting.
        for same in [
            &["-o", "b.srtpart", "--threads", "3", "--quiet", "--stats"][..],
            &["--tile", "2/5"],
            &[
                "-o",
                "c.srtpart",
                "--region",
                "0,0,4,4",
                "--checkpoint",
                "x.ckpt",
            ],
        ] {
            assert_eq!(hash(same), base, "{same:?}");
        }
        // Every option that changes pixels or their encoding, the frame and the scene's bytes.
        for differs in [
            &["-o", "a.srtpart", "--ss", "2"][..],
            &["-o", "a.srtpart", "--seed", "2"],
            &["-o", "a.srtpart", "--srgb"],
            &["-o", "a.srtpart", "--size", "41x30"],
            &["-o", "a.srtpart", "--eye", "0,0,6"],
            &["-o", "a.srtpart", "--frames", "4", "--frame", "1"],
        ] {
            assert_ne!(hash(differs), base, "{differs:?}");
        }
        let p = plan(&["render", &other, "-o", "a.srtpart"]).unwrap();
        assert_ne!(p.render_hash(None), base, "another scene");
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
