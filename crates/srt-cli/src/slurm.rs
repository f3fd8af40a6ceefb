//! `srt slurm SCENE --tasks N -o OUT [render options]`: renders a scene on a Slurm cluster, the
//! way its users expect: an array job of N tasks, task I running `srt render SCENE [render
//! options] --tile I/N` to write part I, and a merge job, submitted with
//! `--dependency=afterok:` on the array, running `srt merge` of the N parts into OUT. The
//! merged image has the bytes of `srt render SCENE [render options] -o OUT` on one machine.
//!
//! ```text
//! srt slurm scenes/balls.nff --tasks 8 -o balls.png --ss 3 --jitter --wait
//! srt slurm scenes/balls.nff --tasks 8 -o balls.png --ss 3 --jitter --print > submit.sh
//! srt slurm scenes/balls.nff --tasks 8 -o balls.png --ss 3 --jitter --resume --wait
//! ```
//!
//! - **Render options** are every option of `srt render` (`--size`, `--ss`, `--jitter`,
//!   `--seed`, `--srgb`, `--eye`, …), anywhere on the command line; they are passed to every
//!   task as written. Before anything is submitted they are checked as
//!   `srt render SCENE [render options] -o OUT` checks them, and as task 0 runs them (with
//!   `--tile 0/N`, the scene built: its errors, and its size, which must have N rows), so a
//!   bad option or scene fails here (exit 2, or 3 for the scene file), not in N tasks.
//! - **Files**, all under absolute paths since tasks run on other machines (the scene, OUT,
//!   the parts folder and the `srt` binary must be on a file system the nodes share): the
//!   parts folder (`--parts`, default `OUT`'s name with `.parts` beside it: `out.parts/` for
//!   `out.png`) holds `part-I-of-N.srtpart`, each task's `part-I-of-N.checkpoint` while it
//!   renders (srt render's `--checkpoint`: a task killed by its time limit or preempted goes
//!   on from its finished tiles when run again), the job scripts `render.sbatch` and
//!   `merge.sbatch`, the logs `task-I.log` and `merge.log`, and `jobs` (the ids of the last
//!   submission).
//! - **Submitting** runs `sbatch --parsable` twice and prints the two job ids. `--partition`,
//!   `--time`, `--account` and each `--sbatch-arg` go to both sbatch calls. `--print` writes
//!   nothing and submits nothing: it prints a shell script that writes the two job scripts
//!   and submits them, to be edited for a site's needs and run by hand.
//! - **`--wait`** polls `squeue` until both jobs have left the queue, then reports: the
//!   failed tasks by array index (their state and exit code from `sacct`, or `scontrol` where
//!   accounting is off) with the log to read, the parts missing, and whether the merge
//!   wrote OUT (exit 0) or not (exit 4, with the end of `merge.log`).
//! - **`--resume`** resubmits only the tasks whose part is missing or not of this render (its
//!   render hash differs: other options or scene files), e.g. `--array=1,4,6-9`, and a merge
//!   after them, or only the merge when every part is there; checkpoints of another render
//!   are removed first (the tasks would refuse them). A submission without `--resume` first
//!   removes the parts and checkpoints of an earlier one with the same N. Neither submits
//!   while a job of the last submission is still queued.
//!
//! Exit codes: 0 submitted (with `--wait`: OUT written); 2 usage (a bad option, no `sbatch`,
//! a job of the last submission still queued); 3 the scene file cannot be read; 4 sbatch
//! refused a job, a file could not be written, or (with `--wait`) the merge did not write
//! OUT.

use crate::part::{self, Part, Which};
use crate::{Cli, Failure};
use clap::{ArgAction, Args, Parser};
use std::ffi::OsString;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::Command as Process;
use std::time::{Duration, Instant, SystemTime};

/// The most tasks `--tasks` takes (a cluster's `MaxArraySize`, 1001 by default, is usually
/// lower; sbatch says so).
const MAX_TASKS: u32 = 100_000;

/// The clap ids of `srt slurm`'s own arguments; every other one is a render option.
const OWN: &[&str] = &[
    "scene",
    "tasks",
    "parts",
    "partition",
    "time",
    "account",
    "sbatch_arg",
    "print",
    "wait",
    "resume",
    "output",
];

/// Why srt slurm takes no `--frames`, and what does the job.
const FRAMES: &str = "--frames: srt slurm renders one image in tiles; an animation is an array job \
     of frames: sbatch --array=0-$((N-1)) --wrap 'srt render SCENE --frames N --frame $SLURM_ARRAY_TASK_ID'";

/// Render options a task must not be given (by clap id), and why.
const REFUSED: &[(&str, &str)] = &[
    ("window", "--window: a Slurm task has no display"),
    ("tile", "--tile: srt slurm gives each task its tile"),
    ("region", "--region: srt slurm renders the whole image"),
    (
        "checkpoint",
        "--checkpoint: srt slurm gives each task its own, beside its part",
    ),
    (
        "write_partial",
        "--write-partial: tasks write parts, the merge writes the image",
    ),
    ("frames", FRAMES),
    ("frame", FRAMES),
    ("orbit", FRAMES),
];

/// The options of `srt slurm`. Every option of `srt render` is accepted too and passed to
/// each task as written.
#[derive(Args, Debug, Clone)]
pub struct SlurmArgs {
    /// The scene file, on a file system the cluster's nodes share.
    scene: PathBuf,
    /// The number of array tasks: the image is rendered as this many parts (--tile I/N).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_TASKS as i64))]
    tasks: u32,
    /// The folder of the parts, job scripts and logs (default: OUT's name with .parts,
    /// beside OUT). It must be shared with the nodes.
    #[arg(long, value_name = "DIR")]
    parts: Option<PathBuf>,
    /// sbatch --partition for both jobs.
    #[arg(long)]
    partition: Option<String>,
    /// sbatch --time (the limit of each task and of the merge), e.g. 30 or 1:00:00.
    #[arg(long)]
    time: Option<String>,
    /// sbatch --account for both jobs.
    #[arg(long)]
    account: Option<String>,
    /// One more sbatch option for both jobs, e.g. --sbatch-arg=--cpus-per-task=8
    /// (repeatable).
    #[arg(long = "sbatch-arg", value_name = "ARG", allow_hyphen_values = true, action = ArgAction::Append)]
    sbatch_arg: Vec<String>,
    /// Submit nothing: print a shell script that writes the job scripts and submits them.
    #[arg(long, conflicts_with = "wait")]
    print: bool,
    /// Wait until both jobs have left the queue, report failed tasks, and exit 0 only if the
    /// merge wrote OUT.
    #[arg(long)]
    wait: bool,
    /// Resubmit only the tasks whose part is missing or of another render (other options or
    /// scene files), and the merge.
    #[arg(long)]
    resume: bool,
    /// The render options (and -o OUT, the merged image).
    #[command(flatten)]
    render: Box<crate::Output>,
}

/// `srt slurm`: decides the job from the command line, then prints it (`--print`) or
/// submits it (and with `--wait` waits for it).
pub fn run(args: SlurmArgs) -> Result<(), Failure> {
    let argv = command_line()?;
    let srt = std::env::current_exe()
        .map_err(|e| Failure::render(format!("cannot find the srt binary's path: {e}")))?;
    let job = plan(&args, &argv, srt)?;
    let spec = if args.resume {
        let mut notes = Vec::new();
        let todo = job.parts_to_do(&mut notes);
        for note in notes {
            eprintln!("srt: {note}: rendering it again");
        }
        Some(todo)
    } else {
        None
    };
    if args.print {
        print!("{}", job.submit_script(spec.as_deref()));
        return Ok(());
    }
    if !on_path("sbatch") {
        return Err(Failure::usage(
            "sbatch is not on PATH: srt slurm submits with Slurm's sbatch. Run it on a machine \
             of the cluster (a login node), install Slurm's client commands (Debian and Ubuntu: \
             apt-get install slurm-client, configured for the cluster), or use --print to write \
             the job scripts and submit them by hand",
        ));
    }
    check_last_jobs_left(&job)?;
    let before = modified(&job.out);
    let submitted = submit(&job, spec.as_deref())?;
    if args.wait {
        wait(&job, &submitted, before)
    } else {
        Ok(())
    }
}

/// The words after `srt slurm` on the command line (UTF-8, since they go into a script).
fn command_line() -> Result<Vec<String>, Failure> {
    let all: Vec<OsString> = std::env::args_os().collect();
    let words = all
        .into_iter()
        .skip(1)
        .map(|w| {
            w.into_string().map_err(|w| {
                Failure::usage(format!(
                    "{} is not UTF-8: srt slurm writes its arguments into a job script",
                    w.to_string_lossy()
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    match words.split_first() {
        Some((first, rest)) if first == "slurm" => Ok(rest.to_vec()),
        _ => Err(Failure::usage("write srt slurm's options after `slurm`")),
    }
}

/// One argument as the user wrote it: the clap ids it sets (several for a cluster of short
/// flags like `-qo`) and its words (`--size 8x8` is two words, `--size=8x8` one).
#[derive(Debug, PartialEq)]
struct Written {
    ids: Vec<String>,
    words: Vec<String>,
}

/// Splits `words` (what follows `slurm`) into the arguments they are, by `cmd`'s definitions,
/// the way clap reads them: `--long VALUE`, `--long=VALUE`, `-o VALUE`, `-oVALUE`, clusters of
/// short flags, an optional value only when the next word does not start with `-`, `--`
/// ending the options; a word that is no option is the positional (the scene). Run on words
/// clap has already accepted, so a word that fits no definition is an error only in theory.
fn split_words(cmd: &clap::Command, words: &[String]) -> Result<Vec<Written>, String> {
    let by_long = |name: &str| {
        cmd.get_arguments().find(|a| {
            a.get_long() == Some(name)
                || a.get_all_aliases()
                    .is_some_and(|aliases| aliases.contains(&name))
        })
    };
    let by_short = |c: char| cmd.get_arguments().find(|a| a.get_short() == Some(c));
    let positional = cmd
        .get_positionals()
        .next()
        .map(|a| a.get_id().to_string())
        .unwrap_or_default();
    // (fewest, most) values an option takes.
    let values = |a: &clap::Arg| {
        a.get_num_args()
            .map(|r| (r.min_values(), r.max_values()))
            .unwrap_or((0, 0))
    };
    let mut out = Vec::new();
    let mut i = 0;
    let mut options_ended = false;
    while i < words.len() {
        let word = &words[i];
        i += 1;
        if options_ended || word == "-" || !word.starts_with('-') {
            out.push(Written {
                ids: vec![positional.clone()],
                words: vec![word.clone()],
            });
            continue;
        }
        if word == "--" {
            options_ended = true;
            continue;
        }
        let mut taken = vec![word.clone()];
        let mut ids = Vec::new();
        // How many more words the option takes: `min` at least, one more if optional and
        // the next word is no option.
        let mut take_values = |min: usize, max: usize, i: &mut usize| -> Result<(), String> {
            for _ in 0..min {
                let v = words
                    .get(*i)
                    .ok_or_else(|| format!("{word} needs a value"))?;
                taken.push(v.clone());
                *i += 1;
            }
            if min == 0 && max > 0 {
                if let Some(v) = words.get(*i).filter(|v| !v.starts_with('-')) {
                    taken.push(v.clone());
                    *i += 1;
                }
            }
            Ok(())
        };
        if let Some(body) = word.strip_prefix("--") {
            let (name, inline) = match body.split_once('=') {
                Some((n, _)) => (n, true),
                None => (body, false),
            };
            let arg = by_long(name).ok_or_else(|| format!("unknown option --{name}"))?;
            ids.push(arg.get_id().to_string());
            if !inline {
                let (min, max) = values(arg);
                take_values(min, max, &mut i)?;
            }
        } else {
            let cluster: Vec<char> = word[1..].chars().collect();
            for (k, &c) in cluster.iter().enumerate() {
                let arg = by_short(c).ok_or_else(|| format!("unknown option -{c} in {word}"))?;
                ids.push(arg.get_id().to_string());
                let (min, max) = values(arg);
                if max > 0 {
                    // The rest of the word is the value (`-oOUT`, `-o=OUT`), else the next word.
                    if k + 1 == cluster.len() {
                        take_values(min, max, &mut i)?;
                    }
                    break;
                }
            }
        }
        out.push(Written { ids, words: taken });
    }
    Ok(out)
}

/// The render options among `written`, as written; refuses those a task cannot take and a
/// cluster of short flags that mixes render options with srt slurm's own.
fn render_words(written: &[Written]) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    for w in written {
        let own = w.ids.iter().filter(|id| OWN.contains(&id.as_str())).count();
        if own == w.ids.len() {
            continue;
        }
        if own > 0 {
            return Err(format!(
                "{}: write srt slurm's options and render options apart",
                w.words[0]
            ));
        }
        if let Some((_, why)) = REFUSED.iter().find(|(id, _)| w.ids.iter().any(|i| i == id)) {
            return Err(format!("srt slurm cannot pass {why}"));
        }
        words.extend(w.words.iter().cloned());
    }
    Ok(words)
}

/// A render to submit, decided and checked: absolute paths, the tasks, the render options as
/// written and the sbatch options.
#[derive(Debug, Clone, PartialEq)]
struct Job {
    /// The `srt` binary the tasks and the merge run.
    srt: PathBuf,
    scene: PathBuf,
    /// The merged image.
    out: PathBuf,
    /// The folder of parts, scripts and logs.
    parts: PathBuf,
    tasks: u32,
    /// The render options, passed to every task.
    render: Vec<String>,
    /// The options both sbatch calls get (`--partition=…`, `--sbatch-arg`s).
    sbatch: Vec<String>,
    /// The jobs' names: `srt-NAME` and `srt-merge-NAME`, NAME being OUT's stem.
    name: String,
    /// The render hash the parts carry (see [`part`]).
    hash: u64,
    /// The image's width and height.
    size: (u32, u32),
}

/// `srt render SCENE WORDS… EXTRA…` parsed as the command line.
fn render_cli<const N: usize>(
    scene: &Path,
    words: &[String],
    extra: [OsString; N],
) -> Result<Cli, Failure> {
    let args = [OsString::from("srt"), "render".into(), scene.into()]
        .into_iter()
        .chain(words.iter().map(OsString::from))
        .chain(extra);
    Cli::try_parse_from(args).map_err(|e| {
        Failure::usage(format!(
            "the render options are not srt render's: {}",
            e.render()
        ))
    })
}

/// Decides the job: splits the command line (`words`, what follows `slurm`) into srt slurm's
/// options and the render options, and checks the render options as `srt render` would
/// (reading the scene file) before anything is written or submitted.
fn plan(args: &SlurmArgs, words: &[String], srt: PathBuf) -> Result<Job, Failure> {
    let out =
        args.render.output.as_deref().ok_or_else(|| {
            Failure::usage("srt slurm needs -o OUT: the image the merge job writes")
        })?;
    let absolute = |p: &Path| {
        std::path::absolute(p)
            .map_err(|e| Failure::usage(format!("cannot make {} absolute: {e}", p.display())))
    };
    let (scene, out) = (absolute(&args.scene)?, absolute(out)?);
    let mut cmd = <SlurmArgs as Args>::augment_args(clap::Command::new("slurm"));
    cmd.build();
    let written = split_words(&cmd, words).map_err(Failure::usage)?;
    let render = render_words(&written).map_err(Failure::usage)?;
    // As the image `srt render` would write: the output's format, the scene's inputs.
    crate::parse_options(render_cli(
        &scene,
        &render,
        ["-o".into(), out.clone().into()],
    )?)?;
    // As task 0 runs it: the options of a part, the scene built (its errors, its size, which
    // the parts divide), and the render hash every part will carry.
    let probe = out.with_file_name("srt-slurm-check.srtpart");
    let tile = format!("0/{}", args.tasks);
    let task = render_cli(
        &scene,
        &render,
        ["--tile".into(), tile.into(), "-o".into(), probe.into()],
    )?;
    let task = crate::parse_options(task)?;
    let mut ctx = srt_api::Context::default();
    crate::build_scene(&mut ctx, &task, None)?;
    let (width, height) = ctx.size();
    drop(ctx);
    part::tile_rects(width, height, 0, args.tasks).map_err(|_| {
        Failure::usage(format!(
            "--tasks {}: more parts than the {width}x{height} image has rows",
            args.tasks
        ))
    })?;
    let hash = task.render_hash(None);
    let parts = match &args.parts {
        Some(p) => absolute(p)?,
        None => {
            let stem = out.file_stem().unwrap_or_default().to_string_lossy();
            out.with_file_name(format!("{stem}.parts"))
        }
    };
    if parts.exists() && !parts.is_dir() {
        return Err(Failure::usage(format!(
            "--parts {} is not a folder",
            parts.display()
        )));
    }
    let mut sbatch = Vec::new();
    for (flag, value) in [
        ("partition", &args.partition),
        ("time", &args.time),
        ("account", &args.account),
    ] {
        if let Some(v) = value {
            sbatch.push(format!("--{flag}={v}"));
        }
    }
    sbatch.extend(args.sbatch_arg.iter().cloned());
    let name = out.file_stem().unwrap_or_default().to_string_lossy().into();
    let job = Job {
        srt,
        scene,
        out,
        parts,
        tasks: args.tasks,
        render,
        sbatch,
        name,
        hash,
        size: (width, height),
    };
    job.check_words()?;
    Ok(job)
}

impl Job {
    /// Part `i`'s file.
    fn part(&self, i: u32) -> PathBuf {
        self.parts
            .join(format!("part-{i}-of-{}.srtpart", self.tasks))
    }

    /// Task `i`'s checkpoint (its finished tiles while it renders; removed by the task once
    /// the part is written).
    fn checkpoint(&self, i: u32) -> PathBuf {
        self.parts
            .join(format!("part-{i}-of-{}.checkpoint", self.tasks))
    }

    /// The checkpoints among those of parts `ids` that are of another render (or no
    /// checkpoint): srt render refuses them, so they go before the tasks run again.
    fn stale_checkpoints(&self, ids: &[u32]) -> Vec<PathBuf> {
        let header = crate::checkpoint::header_text(self.hash, self.size);
        ids.iter()
            .map(|&i| self.checkpoint(i))
            .filter(|path| {
                let Ok(file) = std::fs::File::open(path) else {
                    return path.exists();
                };
                let mut start = Vec::new();
                let read = file.take(header.len() as u64).read_to_end(&mut start);
                read.is_err() || start != header.as_bytes()
            })
            .collect()
    }

    /// The render job's script.
    fn render_path(&self) -> PathBuf {
        self.parts.join("render.sbatch")
    }

    /// The merge job's script.
    fn merge_path(&self) -> PathBuf {
        self.parts.join("merge.sbatch")
    }

    /// Task `i`'s log.
    fn log(&self, i: u32) -> PathBuf {
        self.parts.join(format!("task-{i}.log"))
    }

    /// The task logs, for messages.
    fn log_pattern(&self) -> String {
        self.parts.join("task-I.log").display().to_string()
    }

    /// The merge job's log.
    fn merge_log(&self) -> PathBuf {
        self.parts.join("merge.log")
    }

    /// Whether part `i` is done: its file holds part `i` of N of this render (a part file that
    /// exists is complete, as srt render writes it under a temporary name and renames it).
    /// `Err` says why not, for a file that is there.
    fn part_done(&self, i: u32) -> Result<bool, String> {
        let path = self.part(i);
        if !path.exists() {
            return Ok(false);
        }
        let part = Part::read(&path)?;
        let which = Which::Tile {
            index: i,
            count: self.tasks,
        };
        if part.header.render != self.hash {
            return Err(format!(
                "{} is of another render (other options or scene files)",
                path.display()
            ));
        }
        if part.header.which != which {
            return Err(format!(
                "{} is not part {i} of {}",
                path.display(),
                self.tasks
            ));
        }
        Ok(true)
    }

    /// The parts to render (again): those whose file is missing, and those whose file is no
    /// part of this render (each named in `notes`).
    fn parts_to_do(&self, notes: &mut Vec<String>) -> Vec<u32> {
        (0..self.tasks)
            .filter(|&i| match self.part_done(i) {
                Ok(done) => !done,
                Err(why) => {
                    notes.push(why);
                    true
                }
            })
            .collect()
    }

    /// Refuses a newline in any path or option, which no script line could hold.
    fn check_words(&self) -> Result<(), Failure> {
        let paths = [&self.srt, &self.scene, &self.out, &self.parts];
        let paths = paths.iter().map(|p| p.to_string_lossy().into_owned());
        let words = paths
            .chain(self.render.iter().cloned())
            .chain(self.sbatch.iter().cloned());
        for w in words {
            if w.contains(['\n', '\r']) {
                return Err(Failure::usage(format!(
                    "{w:?} holds a line break, which srt slurm cannot write into a job script"
                )));
            }
        }
        Ok(())
    }

    /// The render job's script: array task I renders part I.
    fn render_script(&self) -> String {
        let n = self.tasks;
        let mut render = vec![self.srt.to_string_lossy().into_owned(), "render".into()];
        render.push(self.scene.to_string_lossy().into_owned());
        render.extend(self.render.iter().cloned());
        format!(
            "#!/bin/sh\n\
             # Written by srt slurm: array task I of the job renders part I of {n} of the scene\n\
             # (srt render --tile I/{n}), keeping its finished tiles in part-I-of-{n}.checkpoint so\n\
             # that a task killed (time limit, preemption) and run again goes on from them.\n\
             # Submit it with sbatch --array (see srt slurm --print).\n\
             set -eu\n\
             i=${{SLURM_ARRAY_TASK_ID:?run this script as a Slurm array job: sbatch --array=0-{last}}}\n\
             exec {cmd} --tile \"$i/{n}\" --checkpoint {parts}/part-\"$i\"-of-{n}.checkpoint \\\n  \
               -o {parts}/part-\"$i\"-of-{n}.srtpart\n",
            last = n - 1,
            cmd = shell_words(&render),
            parts = quote(&self.parts.to_string_lossy()),
        )
    }

    /// The merge job's script: the parts, in order, into OUT.
    fn merge_script(&self) -> String {
        let n = self.tasks;
        format!(
            "#!/bin/sh\n\
             # Written by srt slurm: merges the {n} parts into the image, once every task of the\n\
             # render job has succeeded (sbatch --dependency=afterok:RENDER_JOB).\n\
             set -eu\n\
             parts={parts}\n\
             set --\n\
             i=0\n\
             while [ \"$i\" -lt {n} ]; do\n  \
               set -- \"$@\" \"$parts/part-$i-of-{n}.srtpart\"\n  \
               i=$((i + 1))\n\
             done\n\
             exec {srt} merge \"$@\" -o {out}\n",
            parts = quote(&self.parts.to_string_lossy()),
            srt = quote(&self.srt.to_string_lossy()),
            out = quote(&self.out.to_string_lossy()),
        )
    }

    /// `sbatch` arguments for the render job of the array `spec`.
    fn render_sbatch(&self, spec: &str) -> Vec<String> {
        let mut a = vec![
            "--parsable".to_string(),
            format!("--job-name=srt-{}", self.name),
            format!("--array={spec}"),
            format!(
                "--output={}",
                slurm_pattern(&self.parts.join("task-%a.log"))
            ),
        ];
        a.extend(self.sbatch.iter().cloned());
        a.push(self.render_path().to_string_lossy().into_owned());
        a
    }

    /// `sbatch` arguments for the merge job, after the render job `after` (none: at once).
    fn merge_sbatch(&self, after: Option<&str>) -> Vec<String> {
        let mut a = vec![
            "--parsable".to_string(),
            format!("--job-name=srt-merge-{}", self.name),
            format!("--output={}", slurm_pattern(&self.merge_log())),
        ];
        if let Some(id) = after {
            a.push(format!("--dependency=afterok:{id}"));
            a.push("--kill-on-invalid-dep=yes".into());
        }
        a.extend(self.sbatch.iter().cloned());
        a.push(self.merge_path().to_string_lossy().into_owned());
        a
    }

    /// What `--print` prints: a shell script that writes the two job scripts into the parts
    /// folder and submits them as srt slurm would; `resume` is the parts to rerun (`None`:
    /// all of them).
    fn submit_script(&self, resume: Option<&[u32]>) -> String {
        let parts = quote(&self.parts.to_string_lossy());
        let mut s = format!(
            "#!/bin/sh\n\
             # Written by srt slurm --print: renders {scene} as {n} parts on Slurm and merges\n\
             # them into {out}. Edit the sbatch options for your site, then run: sh THIS_FILE\n\
             set -eu\n\
             mkdir -p {parts}\n\
             cat > {render} <<'SRT_END_OF_SCRIPT'\n{rs}SRT_END_OF_SCRIPT\n\
             cat > {merge} <<'SRT_END_OF_SCRIPT'\n{ms}SRT_END_OF_SCRIPT\n",
            scene = self.scene.display(),
            n = self.tasks,
            out = self.out.display(),
            render = quote(&self.render_path().to_string_lossy()),
            merge = quote(&self.merge_path().to_string_lossy()),
            rs = self.render_script(),
            ms = self.merge_script(),
        );
        let ids: Vec<u32> = match resume {
            Some(missing) => {
                let stale = self.stale_checkpoints(missing);
                if !stale.is_empty() {
                    let stale: Vec<String> = stale
                        .iter()
                        .map(|p| p.to_string_lossy().into_owned())
                        .collect();
                    s += "# Checkpoints of another render, which the tasks would refuse.\n";
                    s += &format!("rm -f {}\n", shell_words(&stale));
                }
                missing.to_vec()
            }
            None => {
                s += &format!(
                    "# A fresh render: the parts and checkpoints of an earlier one go first.\n\
                     i=0\n\
                     while [ \"$i\" -lt {n} ]; do\n  \
                       rm -f {parts}/part-\"$i\"-of-{n}.srtpart {parts}/part-\"$i\"-of-{n}.checkpoint\n  \
                       i=$((i + 1))\n\
                     done\n",
                    n = self.tasks
                );
                (0..self.tasks).collect()
            }
        };
        if ids.is_empty() {
            s += "# Every part is there: only the merge.\n";
            s += &format!("sbatch {}\n", shell_words(&self.merge_sbatch(None)));
        } else {
            let spec = array_spec(&ids);
            s += &format!(
                "render=$(sbatch {})\n",
                shell_words(&self.render_sbatch(&spec))
            );
            s += "render=${render%%;*}\necho \"render job $render\"\n";
            let merge = shell_words(&self.merge_sbatch(Some("RENDER_JOB")));
            s += &format!(
                "sbatch {}\n",
                merge.replace("afterok:RENDER_JOB", "afterok:\"$render\"")
            );
        }
        s
    }
}

/// The ids of the jobs srt slurm submitted: the render job (none when only the merge was
/// resubmitted) with the parts it renders, and the merge job.
#[derive(Debug)]
struct Submitted {
    render: Option<(String, Vec<u32>)>,
    merge: String,
}

/// Writes the job scripts, removes the parts of an earlier submission (unless resuming) and
/// the log of an earlier merge,
/// submits the render job of `resume` (`None`: all parts) and the merge job after it, records
/// and prints their ids.
fn submit(job: &Job, resume: Option<&[u32]>) -> Result<Submitted, Failure> {
    let io = |what: &Path, e: std::io::Error| {
        Failure::render(format!("cannot write {}: {e}", what.display()))
    };
    std::fs::create_dir_all(&job.parts).map_err(|e| io(&job.parts, e))?;
    for (path, text) in [
        (job.render_path(), job.render_script()),
        (job.merge_path(), job.merge_script()),
    ] {
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
    }
    let remove = |path: &Path| match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Failure::render(format!(
            "cannot remove the earlier {}: {e}",
            path.display()
        ))),
        _ => Ok(()),
    };
    let ids: Vec<u32> = match resume {
        Some(missing) => {
            for path in job.stale_checkpoints(missing) {
                eprintln!("srt: {} is of another render: removed", path.display());
                remove(&path)?;
            }
            missing.to_vec()
        }
        None => {
            for i in 0..job.tasks {
                remove(&job.part(i))?;
                remove(&job.checkpoint(i))?;
            }
            (0..job.tasks).collect()
        }
    };
    let render = if ids.is_empty() {
        println!(
            "srt: all {} parts are in {}: submitting the merge only",
            job.tasks,
            job.parts.display()
        );
        None
    } else {
        let spec = array_spec(&ids);
        let id = sbatch(&job.render_sbatch(&spec))?;
        println!(
            "srt: render job {id}: {} of {} tasks (array {spec}), logs {}",
            ids.len(),
            job.tasks,
            job.log_pattern()
        );
        Some((id, ids))
    };
    let after = render.as_ref().map(|(id, _)| id.as_str());
    // The log of an earlier merge would tell of that one, should this one never run.
    remove(&job.merge_log())?;
    let merge = sbatch(&job.merge_sbatch(after)).map_err(|f| match after {
        Some(id) => Failure {
            message: format!(
                "{}; render job {id} was submitted: once it ends, srt slurm --resume with the same options submits the merge",
                f.message
            ),
            ..f
        },
        None => f,
    })?;
    let when = match after {
        Some(id) => format!("when every task of {id} has succeeded"),
        None => "now".into(),
    };
    println!(
        "srt: merge job {merge} ({when}): writes {}, log {}",
        job.out.display(),
        job.merge_log().display()
    );
    let record = job.parts.join("jobs");
    let ids = render
        .iter()
        .map(|(id, _)| id.as_str())
        .chain([merge.as_str()]);
    std::fs::write(&record, ids.collect::<Vec<_>>().join(" ") + "\n")
        .map_err(|e| io(&record, e))?;
    Ok(Submitted { render, merge })
}

/// Runs `sbatch ARGS` and returns the job id it prints (`--parsable`: `ID` or `ID;CLUSTER`).
fn sbatch(args: &[String]) -> Result<String, Failure> {
    let out = Process::new("sbatch")
        .args(args)
        .output()
        .map_err(|e| Failure::usage(format!("cannot run sbatch: {e}")))?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(Failure::render(format!(
            "sbatch refused the job ({}): {}",
            out.status,
            stderr.trim()
        )));
    }
    let id = stdout.trim().split(';').next().unwrap_or_default();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(Failure::render(format!(
            "sbatch printed no job id: {:?} {}",
            stdout.trim(),
            stderr.trim()
        )));
    }
    Ok(id.to_string())
}

/// Refuses to submit while a job of the last submission (recorded in the parts folder) is
/// still queued: its tasks would write the same parts.
fn check_last_jobs_left(job: &Job) -> Result<(), Failure> {
    let Ok(text) = std::fs::read_to_string(job.parts.join("jobs")) else {
        return Ok(());
    };
    let ids: Vec<&str> = text.split_whitespace().collect();
    if ids.is_empty() {
        return Ok(());
    }
    match queued(&ids) {
        Ok(q) if !q.is_empty() => Err(Failure::usage(format!(
            "job {} of the last submission into {} is still queued: wait until it ends \
             (squeue -j {}) or cancel it (scancel {}) first",
            q.join(", "),
            job.parts.display(),
            ids.join(","),
            ids.join(" ")
        ))),
        _ => Ok(()),
    }
}

/// The jobs among `ids` still in the queue (pending, running, completing). A job the
/// controller no longer knows has left.
fn queued(ids: &[&str]) -> Result<Vec<String>, String> {
    let out = Process::new("squeue")
        .args(["-h", "-o", "%A", "-j", &ids.join(",")])
        .output()
        .map_err(|e| format!("cannot run squeue: {e}"))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        if stderr.contains("Invalid job id") {
            return Ok(Vec::new());
        }
        return Err(format!("squeue failed ({}): {}", out.status, stderr.trim()));
    }
    let mut q: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(str::to_string)
        .collect();
    q.sort();
    q.dedup();
    Ok(q)
}

/// `--wait`: polls the queue until both jobs have left (every half second at first, then
/// less often, at most every 10 s), then reports the tasks that failed, the parts missing
/// and the merge's result. `before` is OUT's time of change before the submission.
fn wait(job: &Job, submitted: &Submitted, before: Option<SystemTime>) -> Result<(), Failure> {
    let mut ids: Vec<&str> = submitted.render.iter().map(|(id, _)| id.as_str()).collect();
    ids.push(&submitted.merge);
    eprintln!(
        "srt: waiting for job {} (Ctrl-C stops waiting, not the jobs)",
        ids.join(" and ")
    );
    crate::safety::say_on_signals(format!(
        "stopped waiting: jobs {} go on (squeue shows them; srt slurm --resume --wait waits again once they have left)",
        ids.join(" and ")
    ));
    let start = Instant::now();
    let mut pause = Duration::from_millis(500);
    let mut errors = 0;
    loop {
        match queued(&ids) {
            Ok(q) if q.is_empty() => break,
            Ok(_) => errors = 0,
            Err(e) => {
                errors += 1;
                if errors >= 5 {
                    return Err(Failure::render(format!("cannot follow the jobs: {e}")));
                }
            }
        }
        std::thread::sleep(pause);
        pause = (pause * 5 / 4).min(Duration::from_secs(10));
    }
    let merge_state = job_states(&submitted.merge)
        .into_iter()
        .next()
        .map(|(_, state, code)| (state, code));
    let written = modified(&job.out).is_some_and(|t| Some(t) != before);
    let completed = merge_state.as_ref().is_none_or(|(s, _)| s == "COMPLETED");
    if written && completed {
        println!(
            "srt: wrote {} (merge job {}, {:.1} s after submitting)",
            job.out.display(),
            submitted.merge,
            start.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let mut problems = Vec::new();
    if let Some((id, parts)) = &submitted.render {
        let mut states = job_states(id);
        states.sort();
        for (task, state, code) in &states {
            if parts.contains(task) && ended_badly(state) {
                problems.push(format!(
                    "task {task} of job {id}: {state} (exit code {code}); read {}",
                    job.log(*task).display()
                ));
            }
        }
    }
    let todo = job.parts_to_do(&mut problems);
    if !todo.is_empty() {
        let list: Vec<String> = todo.iter().map(u32::to_string).collect();
        problems.push(format!(
            "part{} {} of {} not done in {} (logs {}); srt slurm --resume with the same options reruns {}",
            if todo.len() == 1 { "" } else { "s" },
            list.join(", "),
            job.tasks,
            job.parts.display(),
            job.log_pattern(),
            if todo.len() == 1 { "it" } else { "them" }
        ));
    }
    let how = match merge_state {
        Some((state, code)) if state == "CANCELLED" && !problems.is_empty() => {
            format!("was cancelled as a task failed ({state}, exit code {code})")
        }
        Some((state, code)) => format!("ended {state} (exit code {code})"),
        None => "left the queue".into(),
    };
    let mut message = problems.join("\nsrt: ");
    if !message.is_empty() {
        message += "\nsrt: ";
    }
    message += &format!(
        "the merge job {} did not write {}: it {how}",
        submitted.merge,
        job.out.display()
    );
    if let Ok(log) = std::fs::read_to_string(job.merge_log()) {
        let lines: Vec<&str> = log.lines().collect();
        let tail = &lines[lines.len().saturating_sub(5)..];
        if !tail.is_empty() {
            message += &format!(
                "; {} ends:\n  {}",
                job.merge_log().display(),
                tail.join("\n  ")
            );
        }
    }
    Err(Failure::render(message))
}

/// The state and exit code of each task of job `id` (array index, or 0 for a job that is no
/// array): from `sacct` where accounting is on, else from `scontrol show job` (which knows a
/// job until `MinJobAge` after its end); empty when neither knows.
fn job_states(id: &str) -> Vec<(u32, String, String)> {
    let run = |cmd: &str, args: &[&str]| {
        Process::new(cmd)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
    };
    if let Some(text) = run(
        "sacct",
        &["-n", "-P", "-X", "-j", id, "-o", "JobID,State,ExitCode"],
    ) {
        let states = parse_sacct(&text);
        if !states.is_empty() {
            return states;
        }
    }
    run("scontrol", &["show", "job", "-o", id])
        .map(|t| parse_scontrol(&t))
        .unwrap_or_default()
}

/// Whether a job that has left the queue ended otherwise than by succeeding: any state but
/// `COMPLETED` and those of a job still under way (which `sacct` may show for a moment after
/// the controller let the job go).
fn ended_badly(state: &str) -> bool {
    let under_way = [
        "COMPLETED",
        "PENDING",
        "RUNNING",
        "COMPLETING",
        "CONFIGURING",
        "REQUEUED",
        "RESIZING",
        "SUSPENDED",
    ];
    !under_way.contains(&state)
}

/// `sacct -n -P -X -o JobID,State,ExitCode` lines (`123_4|FAILED|1:0`, `124|COMPLETED|0:0`)
/// as (array index or 0, state, exit code); pending ranges (`123_[5-9]`) are skipped. A state
/// like `CANCELLED by 0` keeps its first word.
fn parse_sacct(text: &str) -> Vec<(u32, String, String)> {
    text.lines()
        .filter_map(|line| {
            let mut f = line.split('|');
            let (job, state, code) = (f.next()?, f.next()?, f.next()?);
            let task = match job.split_once('_') {
                Some((_, t)) => t.parse().ok()?,
                None => 0,
            };
            let state = state.split_whitespace().next()?.to_string();
            Some((task, state, code.to_string()))
        })
        .collect()
}

/// `scontrol show job -o` lines (one a task: `… ArrayTaskId=4 … JobState=FAILED … ExitCode=1:0 …`)
/// as (array index or 0, state, exit code); lines of pending ranges are skipped.
fn parse_scontrol(text: &str) -> Vec<(u32, String, String)> {
    text.lines()
        .filter_map(|line| {
            let field = |key: &str| {
                line.split_whitespace()
                    .find_map(|w| w.strip_prefix(key).and_then(|v| v.strip_prefix('=')))
            };
            let task = match field("ArrayTaskId") {
                Some(t) => t.parse().ok()?,
                None => 0,
            };
            Some((
                task,
                field("JobState")?.to_string(),
                field("ExitCode")?.to_string(),
            ))
        })
        .collect()
}

/// A file's time of last change, if it exists.
fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// Whether `program` is an executable file in a folder of `PATH`.
fn on_path(program: &str) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::env::var_os("PATH").is_some_and(|path| {
        std::env::split_paths(&path).any(|dir| {
            std::fs::metadata(dir.join(program))
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
    })
}

/// A Slurm array spec for `ids` (ascending): runs of consecutive ids as ranges,
/// `[0, 1, 2, 4, 6, 7]` → `0-2,4,6-7`.
fn array_spec(ids: &[u32]) -> String {
    let mut runs: Vec<(u32, u32)> = Vec::new();
    for &i in ids {
        match runs.last_mut() {
            Some((_, end)) if *end + 1 == i => *end = i,
            _ => runs.push((i, i)),
        }
    }
    let runs: Vec<String> = runs
        .iter()
        .map(|&(a, b)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}-{b}")
            }
        })
        .collect();
    runs.join(",")
}

/// A path in a Slurm file name pattern (`--output`): `%` written `%%`, since Slurm replaces
/// `%a`, `%j` and the like; the pattern's own `%a` is added after.
fn slurm_pattern(path: &Path) -> String {
    let s = path.to_string_lossy();
    match s.rsplit_once('/') {
        Some((dir, file)) => format!("{}/{file}", dir.replace('%', "%%")),
        None => s.into_owned(),
    }
}

/// `word` as one POSIX shell word: as it is when it holds only characters no shell treats
/// specially, else in single quotes (a `'` written `'\''`).
fn quote(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "_-+=/.,:@%".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// Words as a shell command line.
fn shell_words(words: &[String]) -> String {
    words.iter().map(|w| quote(w)).collect::<Vec<_>>().join(" ")
}

/// Parses `srt ARGS…` and returns the `srt slurm` options, for tests.
#[cfg(test)]
fn parse(args: &[&str]) -> Result<SlurmArgs, clap::Error> {
    let cli = Cli::try_parse_from(std::iter::once("srt").chain(args.iter().copied()))?;
    match cli.command {
        Some(crate::Command::Slurm(a)) => Ok(a),
        other => panic!("not srt slurm: {other:?}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 40 30\nb 0 0 0.5\nl 3 3 5\nf 1 0 0 0.8 0.2 20 0 1\ns 0 0 0 1\n";

    /// A fresh folder for one test, with the scene `ball.nff` in it.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("srt-slurm-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("ball.nff"), SCENE).unwrap();
        dir
    }

    /// The job of `srt slurm ARGS…`, with `/opt/srt/bin/srt` as the binary.
    fn job(args: &[String]) -> Result<Job, Failure> {
        let strs: Vec<&str> = args.iter().map(String::as_str).collect();
        let parsed = parse(&[&["slurm"][..], &strs].concat()).map_err(Failure::usage)?;
        plan(&parsed, args, PathBuf::from("/opt/srt/bin/srt"))
    }

    /// `words` with `{dir}` replaced by `dir`.
    fn words(dir: &Path, words: &[&str]) -> Vec<String> {
        let d = dir.to_str().unwrap();
        words.iter().map(|w| w.replace("{dir}", d)).collect()
    }

    #[test]
    fn render_options_are_passed_as_written_wherever_they_are() {
        let dir = scratch("split");
        let args = words(
            &dir,
            &[
                "--ss",
                "3",
                "{dir}/ball.nff",
                "--tasks",
                "4",
                "--jitter",
                "-o",
                "{dir}/out.png",
                "--seed=7",
                "--eye",
                "-1,2,3",
                "--wait",
                "--sbatch-arg",
                "--mem=1G",
                "--size",
                "20x10",
                "--partition",
                "gpu",
                "-q",
            ],
        );
        let job = job(&args).unwrap();
        assert_eq!(
            job.render,
            ["--ss", "3", "--jitter", "--seed=7", "--eye", "-1,2,3", "--size", "20x10", "-q"]
        );
        assert_eq!(job.sbatch, ["--partition=gpu", "--mem=1G"]);
        assert_eq!(job.scene, dir.join("ball.nff"));
        assert_eq!(job.out, dir.join("out.png"));
        assert_eq!(job.parts, dir.join("out.parts"));
        assert_eq!(job.tasks, 4);
        assert_eq!(job.name, "out");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn split_words_reads_clusters_inline_values_and_optional_values() {
        let mut cmd = <SlurmArgs as Args>::augment_args(clap::Command::new("slurm"));
        cmd.build();
        let w: Vec<String> = [
            "-qoout.png",
            "--smooth",
            "30",
            "--smooth",
            "-q",
            "--",
            "-x.obj",
        ]
        .map(String::from)
        .into();
        let split = split_words(&cmd, &w).unwrap();
        let ids: Vec<Vec<&str>> = split
            .iter()
            .map(|s| s.ids.iter().map(String::as_str).collect())
            .collect();
        assert_eq!(
            ids,
            [
                vec!["quiet", "output"],
                vec!["smooth"],
                vec!["smooth"],
                vec!["quiet"],
                vec!["scene"]
            ]
        );
        assert_eq!(split[1].words, ["--smooth", "30"]);
        assert_eq!(
            split[2].words,
            ["--smooth"],
            "an optional value is no option"
        );
        assert_eq!(
            split[4].words,
            ["-x.obj"],
            "after --, a word is the positional"
        );
        // A cluster mixing a render flag (-q) and srt slurm's -o cannot be split.
        let err = render_words(&split).unwrap_err();
        assert!(err.contains("-qoout.png"), "{err}");
    }

    #[test]
    fn bad_render_options_fail_before_anything_is_submitted() {
        let dir = scratch("bad");
        let base = ["{dir}/ball.nff", "--tasks", "2", "-o", "{dir}/out.png"];
        let fails = |extra: &[&str]| job(&words(&dir, &[&base[..], extra].concat())).unwrap_err();
        // Values clap refuses, options srt render refuses together, the output's format.
        assert_eq!(fails(&["--ss", "0"]).code, crate::EXIT_USAGE);
        let err = fails(&["--jitter", "--adaptive", "0.3"]);
        assert_eq!(err.code, crate::EXIT_USAGE);
        assert!(err.message.contains("--jitter and --adaptive"), "{err:?}");
        let err = job(&words(
            &dir,
            &[
                "{dir}/ball.nff",
                "--tasks",
                "2",
                "-o",
                "{dir}/o.pfm",
                "--srgb",
            ],
        ))
        .unwrap_err();
        assert!(err.message.contains("--srgb applies to .png"), "{err:?}");
        // Options a task cannot take.
        let err = fails(&["--window"]);
        assert!(err.message.contains("no display"), "{err:?}");
        let err = fails(&["--tile", "0/2"]);
        assert!(err.message.contains("gives each task its tile"), "{err:?}");
        let err = fails(&["--frames", "3"]);
        assert!(
            err.message.contains("--frame $SLURM_ARRAY_TASK_ID"),
            "{err:?}"
        );
        // More parts than the image has rows, found by building the scene as a task would.
        let err = job(&words(
            &dir,
            &["{dir}/ball.nff", "--tasks", "31", "-o", "{dir}/o.png"],
        ))
        .unwrap_err();
        assert_eq!(err.code, crate::EXIT_USAGE);
        assert!(
            err.message
                .contains("more parts than the 40x30 image has rows"),
            "{err:?}"
        );
        assert!(job(&words(
            &dir,
            &["{dir}/ball.nff", "--tasks", "30", "-o", "{dir}/o.png"]
        ))
        .is_ok());
        // A scene that does not parse fails here, as the scene's fault.
        std::fs::write(dir.join("bad.nff"), "v\nfrom 0 0 x\n").unwrap();
        let err = job(&words(
            &dir,
            &["{dir}/bad.nff", "--tasks", "2", "-o", "{dir}/o.png"],
        ))
        .unwrap_err();
        assert_eq!(err.code, crate::EXIT_SCENE, "{err:?}");
        // No -o, no tasks, a missing scene (exit 3, the scene's fault).
        let err = job(&words(&dir, &["{dir}/ball.nff", "--tasks", "2"])).unwrap_err();
        assert!(err.message.contains("needs -o OUT"), "{err:?}");
        assert!(
            parse(&["slurm", "a.nff", "-o", "a.png"]).is_err(),
            "--tasks is required"
        );
        assert!(parse(&["slurm", "a.nff", "--tasks", "0", "-o", "a.png"]).is_err());
        let err = job(&words(
            &dir,
            &["{dir}/none.nff", "--tasks", "2", "-o", "{dir}/o.png"],
        ))
        .unwrap_err();
        assert_eq!(err.code, crate::EXIT_SCENE, "{err:?}");
        // --print and --wait contradict each other.
        assert!(
            parse(&["slurm", "a.nff", "--tasks", "2", "-o", "a.png", "--print", "--wait"]).is_err()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_render_script_runs_the_task_s_tile_with_the_options_quoted() {
        let dir = scratch("script");
        let d = dir.to_str().unwrap();
        let args = words(
            &dir,
            &[
                "{dir}/ball.nff",
                "--tasks",
                "7",
                "-o",
                "{dir}/it's.png",
                "--ss",
                "3",
                "--jitter",
            ],
        );
        let job = job(&args).unwrap();
        let script = job.render_script();
        assert!(script.starts_with("#!/bin/sh\n"), "{script}");
        let exec = script.lines().rev().take(2).collect::<Vec<_>>();
        let parts = format!("'{d}/it'\\''s.parts'");
        assert_eq!(
            exec,
            [
                format!("  -o {parts}/part-\"$i\"-of-7.srtpart"),
                format!(
                    "exec /opt/srt/bin/srt render {d}/ball.nff --ss 3 --jitter --tile \"$i/7\" \
                     --checkpoint {parts}/part-\"$i\"-of-7.checkpoint \\"
                ),
            ]
        );
        assert!(script.contains("i=${SLURM_ARRAY_TASK_ID:?"), "{script}");
        let merge = job.merge_script();
        assert!(merge.contains("while [ \"$i\" -lt 7 ]"), "{merge}");
        assert!(
            merge.ends_with(&format!(
                "exec /opt/srt/bin/srt merge \"$@\" -o '{d}/it'\\''s.png'\n"
            )),
            "{merge}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_scripts_run_in_a_shell_give_the_commands_of_each_task_and_of_the_merge() {
        let dir = scratch("sh");
        let args = words(
            &dir,
            &[
                "{dir}/ball.nff",
                "--tasks",
                "3",
                "-o",
                "{dir}/a b.png",
                "--eye",
                "1,2,3",
                "-q",
            ],
        );
        let mut job = job(&args).unwrap();
        // A stand-in for srt that prints its arguments one a line.
        let echo = dir.join("echo-args");
        std::fs::write(
            &echo,
            "#!/bin/sh\nfor a in \"$@\"; do echo \"[$a]\"; done\n",
        )
        .unwrap();
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&echo, std::fs::Permissions::from_mode(0o755)).unwrap();
        job.srt = echo;
        let run = |script: &str, task: &str| {
            let path = dir.join("job.sh");
            std::fs::write(&path, script).unwrap();
            let out = Process::new("sh")
                .arg(&path)
                .env("SLURM_ARRAY_TASK_ID", task)
                .output()
                .unwrap();
            assert!(out.status.success(), "{out:?}");
            String::from_utf8(out.stdout).unwrap()
        };
        let d = dir.to_str().unwrap();
        assert_eq!(
            run(&job.render_script(), "2"),
            format!(
                "[render]\n[{d}/ball.nff]\n[--eye]\n[1,2,3]\n[-q]\n[--tile]\n[2/3]\n[--checkpoint]\n[{d}/a b.parts/part-2-of-3.checkpoint]\n[-o]\n[{d}/a b.parts/part-2-of-3.srtpart]\n"
            )
        );
        let parts: String = (0..3)
            .map(|i| format!("[{d}/a b.parts/part-{i}-of-3.srtpart]\n"))
            .collect();
        assert_eq!(
            run(&job.merge_script(), ""),
            format!("[merge]\n{parts}[-o]\n[{d}/a b.png]\n")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sbatch_gets_the_array_the_logs_the_dependency_and_the_site_options() {
        let dir = scratch("sbatch");
        let args = words(
            &dir,
            &[
                "{dir}/ball.nff",
                "--tasks",
                "4",
                "-o",
                "{dir}/out.png",
                "--parts",
                "{dir}/p%q",
                "--time",
                "10",
                "--account",
                "lab",
                "--sbatch-arg=--qos=low",
            ],
        );
        let job = job(&args).unwrap();
        let d = dir.to_str().unwrap();
        assert_eq!(
            job.render_sbatch("0-3"),
            [
                "--parsable".to_string(),
                "--job-name=srt-out".into(),
                "--array=0-3".into(),
                format!("--output={d}/p%%q/task-%a.log"),
                "--time=10".into(),
                "--account=lab".into(),
                "--qos=low".into(),
                format!("{d}/p%q/render.sbatch"),
            ]
        );
        let merge = job.merge_sbatch(Some("41"));
        assert_eq!(
            merge[1..5],
            [
                "--job-name=srt-merge-out".to_string(),
                format!("--output={d}/p%%q/merge.log"),
                "--dependency=afterok:41".into(),
                "--kill-on-invalid-dep=yes".into(),
            ]
        );
        assert!(!job
            .merge_sbatch(None)
            .iter()
            .any(|a| a.starts_with("--dependency")));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn array_specs_join_runs_of_parts() {
        assert_eq!(array_spec(&[0, 1, 2, 3]), "0-3");
        assert_eq!(array_spec(&[1, 4, 6]), "1,4,6");
        assert_eq!(array_spec(&[0, 1, 2, 4, 6, 7, 9]), "0-2,4,6-7,9");
        assert_eq!(array_spec(&[5]), "5");
        assert_eq!(array_spec(&[]), "");
    }

    #[test]
    fn resume_submits_the_parts_missing_or_not_of_this_render() {
        let dir = scratch("resume");
        let args = words(
            &dir,
            &[
                "{dir}/ball.nff",
                "--tasks",
                "7",
                "-o",
                "{dir}/out.png",
                "--size",
                "16x14",
            ],
        );
        let job = job(&args).unwrap();
        std::fs::create_dir_all(&job.parts).unwrap();
        // Parts as the tasks write them (part 5 of another size: another render).
        let render_part = |i: u32, size: &str| {
            let (scene, part) = (job.scene.to_str().unwrap(), job.part(i));
            let tile = format!("{i}/7");
            let a = [
                "srt", "render", scene, "--size", size, "--quiet", "--tile", &tile, "-o",
            ];
            let a = a.iter().map(OsString::from).chain([part.into_os_string()]);
            crate::run(Cli::try_parse_from(a).unwrap()).unwrap();
        };
        for i in [0, 2, 3] {
            render_part(i, "16x14");
        }
        render_part(5, "16x15");
        // Junk in part 1's place, a folder in part 6's, nothing in part 4's.
        std::fs::write(job.part(1), "junk").unwrap();
        std::fs::create_dir_all(job.part(6)).unwrap();
        let mut notes = Vec::new();
        assert_eq!(job.parts_to_do(&mut notes), [1, 4, 5, 6]);
        assert_eq!(notes.len(), 3, "{notes:?}");
        assert!(
            notes[1].contains("part-5-of-7.srtpart is of another render"),
            "{notes:?}"
        );
        assert_eq!(job.part_done(0), Ok(true));
        assert_eq!(job.part_done(4), Ok(false));
        // A checkpoint of this render stays for its task to go on from; one of another
        // render (part 5's size), or junk, would be refused by the task, so it goes.
        let checkpoint = |i: u32, size: (u32, u32)| {
            let c = crate::checkpoint::Checkpoint::open(&job.checkpoint(i), job.hash, size);
            drop(c.unwrap());
        };
        checkpoint(4, (16, 14));
        checkpoint(5, (16, 15));
        std::fs::write(job.checkpoint(6), "SRTCHECKPOINT 1\nrender 0").unwrap();
        assert_eq!(
            job.stale_checkpoints(&[1, 4, 5, 6]),
            [job.checkpoint(5), job.checkpoint(6)]
        );
        let script = job.submit_script(Some(&[1, 4, 5, 6]));
        let rm = script
            .lines()
            .find(|l| l.starts_with("rm -f"))
            .unwrap_or_default();
        assert_eq!(
            rm,
            format!(
                "rm -f {} {}",
                job.checkpoint(5).display(),
                job.checkpoint(6).display()
            )
        );
        // The lines of the printed script that submit.
        let submits = |script: &str| -> Vec<String> {
            let lines = script.lines().filter(|l| l.contains("sbatch --parsable"));
            lines.map(str::to_string).collect()
        };
        let script = job.submit_script(Some(&job.parts_to_do(&mut notes)));
        let lines = submits(&script);
        assert_eq!(lines.len(), 2, "{script}");
        assert!(lines[0].contains(" --array=1,4-6 "), "{script}");
        assert!(
            lines[1].contains(" --dependency=afterok:\"$render\" "),
            "{script}"
        );
        assert!(
            !script
                .lines()
                .any(|l| l.contains("rm -f") && l.contains(".srtpart")),
            "resuming keeps the parts: {script}"
        );
        // Every part there: the merge alone, at once.
        let all = job.submit_script(Some(&[]));
        let lines = submits(&all);
        assert_eq!(lines.len(), 1, "{all}");
        assert!(
            !lines[0].contains("--array") && !lines[0].contains("--dependency"),
            "{all}"
        );
        assert!(lines[0].ends_with("/merge.sbatch"), "{all}");
        // A fresh submission removes the earlier parts and renders all of them.
        let fresh = job.submit_script(None);
        assert!(
            fresh.contains("--array=0-6 ") && fresh.contains("rm -f "),
            "{fresh}"
        );
        assert!(fresh.contains("while [ \"$i\" -lt 7 ]"), "{fresh}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_printed_script_writes_the_job_scripts_and_submits_them_after_one_another() {
        let dir = scratch("print");
        let args = words(
            &dir,
            &[
                "{dir}/ball.nff",
                "--tasks",
                "2",
                "-o",
                "{dir}/out.png",
                "--ss",
                "2",
            ],
        );
        let job = job(&args).unwrap();
        let script = job.submit_script(None);
        // Run it with stand-ins for sbatch (printing its arguments, then a job id).
        let bin = dir.join("bin");
        std::fs::create_dir_all(&bin).unwrap();
        let log = dir.join("sbatch.log");
        std::fs::write(
            bin.join("sbatch"),
            format!(
                "#!/bin/sh\necho \"$*\" >> '{}'\necho '17;cluster'\n",
                log.display()
            ),
        )
        .unwrap();
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(bin.join("sbatch"), std::fs::Permissions::from_mode(0o755))
            .unwrap();
        let path = format!(
            "{}:{}",
            bin.display(),
            std::env::var("PATH").unwrap_or_default()
        );
        let out = Process::new("sh")
            .arg("-c")
            .arg(&script)
            .env("PATH", path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        assert_eq!(
            std::fs::read_to_string(job.render_path()).unwrap(),
            job.render_script()
        );
        assert_eq!(
            std::fs::read_to_string(job.merge_path()).unwrap(),
            job.merge_script()
        );
        let calls = std::fs::read_to_string(&log).unwrap();
        let calls: Vec<&str> = calls.lines().collect();
        assert_eq!(calls.len(), 2, "{calls:?}");
        assert_eq!(calls[0], job.render_sbatch("0-1").join(" "));
        assert_eq!(calls[1], job.merge_sbatch(Some("17")).join(" "));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn job_states_are_read_from_sacct_and_scontrol() {
        let sacct =
            "41_0|COMPLETED|0:0\n41_1|FAILED|4:0\n41_[2-3]|PENDING|0:0\n42|CANCELLED by 0|0:0\n";
        assert_eq!(
            parse_sacct(sacct),
            [
                (0, "COMPLETED".to_string(), "0:0".to_string()),
                (1, "FAILED".into(), "4:0".into()),
                (0, "CANCELLED".into(), "0:0".into()),
            ]
        );
        let scontrol = "JobId=43 ArrayJobId=41 ArrayTaskId=3 JobName=srt-out JobState=FAILED Reason=NonZeroExitCode ExitCode=4:0 RunTime=00:00:01\n\
                        JobId=41 ArrayJobId=41 ArrayTaskId=4-6 JobState=PENDING ExitCode=0:0\n\
                        JobId=44 JobName=srt-merge-out JobState=CANCELLED Reason=Dependency ExitCode=0:0\n";
        assert_eq!(
            parse_scontrol(scontrol),
            [
                (3, "FAILED".to_string(), "4:0".to_string()),
                (0, "CANCELLED".into(), "0:0".into())
            ]
        );
    }

    #[test]
    fn failed_states_are_those_of_jobs_that_ended_otherwise_than_well() {
        for bad in [
            "FAILED",
            "CANCELLED",
            "TIMEOUT",
            "OUT_OF_MEMORY",
            "NODE_FAIL",
            "PREEMPTED",
        ] {
            assert!(ended_badly(bad), "{bad}");
        }
        for fine in ["COMPLETED", "RUNNING", "PENDING", "COMPLETING"] {
            assert!(!ended_badly(fine), "{fine}");
        }
    }

    #[test]
    fn words_are_quoted_for_the_shell_only_when_needed() {
        assert_eq!(quote("--size=8x8"), "--size=8x8");
        assert_eq!(quote("/a/b c"), "'/a/b c'");
        assert_eq!(quote("it's"), "'it'\\''s'");
        assert_eq!(quote(""), "''");
        assert_eq!(quote("$HOME"), "'$HOME'");
        assert_eq!(
            slurm_pattern(Path::new("/a%b/task-%a.log")),
            "/a%%b/task-%a.log"
        );
    }
}
