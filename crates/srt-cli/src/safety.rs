//! What `srt` does for scenes from strangers: the files a scene may name (the sandbox, on by
//! default), texture limits, reading the scene file itself, and signals.
//!
//! - **Sandbox (default on):** files an OBJ names (`mtllib`, `map_Kd`) must be inside the
//!   scene file's folder tree, symlinks resolved; `--no-sandbox` lifts this. The scene file
//!   itself may be anywhere the user names.
//! - Every file is read only if it is a regular file (a FIFO, device or directory is refused
//!   by name) and at most 1 GiB; errors name the file and never show a library's content.
//! - Textures over `--texture-limit` megatexels (64 by default: 1 GiB as RGBA floats) or past
//!   `--texture-budget` in all (128) are skipped with a warning naming the file, and the flat
//!   colour is used.
//! - SIGINT and SIGTERM remove the temporary file of an image being written, then `srt` exits
//!   with 128 + the signal's number; the output file is left as it was, and a
//!   `--checkpoint` keeps the tiles finished so far.

use clap::Args;
use srt_io::FilePolicy;
use std::path::Path;

/// The options that bound what a scene may read.
#[derive(Args, Debug, Clone)]
pub struct Safety {
    /// Let an OBJ's mtllib and map_Kd name files outside the scene's folder (refused by
    /// default).
    #[arg(long)]
    no_sandbox: bool,
    /// The most megatexels (2^20 texels) one texture may have; larger ones are skipped.
    #[arg(long, default_value_t = 64.0, value_parser = parse_megatexels)]
    texture_limit: f64,
    /// The most megatexels all of a scene's textures may have together.
    #[arg(long, default_value_t = 128.0, value_parser = parse_megatexels)]
    texture_budget: f64,
}

fn parse_megatexels(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=1e6).contains(&v) => Ok(v),
        _ => Err(format!(
            "'{s}' is not a number of megatexels from 0 to 1000000"
        )),
    }
}

impl Safety {
    /// The file policy for loading `scene`.
    pub fn policy(&self, scene: &Path) -> FilePolicy {
        let base = if self.no_sandbox {
            FilePolicy::default()
        } else {
            FilePolicy::sandboxed_to(scene)
        };
        FilePolicy {
            max_texture_texels: (self.texture_limit * (1u64 << 20) as f64) as u64,
            texture_budget_texels: (self.texture_budget * (1u64 << 20) as f64) as u64,
            ..base
        }
    }
}

/// Reads the scene file named on the command line as text, by the policy's rules for files
/// (a regular file, the size cap; UTF-8 with comments opaque); the message names the file.
pub fn read_scene(scene: &Path, policy: &FilePolicy) -> Result<String, String> {
    let anywhere = FilePolicy {
        sandbox: None,
        ..policy.clone()
    };
    let bytes = srt_io::read_file(scene, &anywhere).map_err(|e| e.to_string())?;
    let name = scene.display().to_string();
    srt_io::decode_text_owned(&name, bytes, true).map_err(|e| e.to_string())
}

/// Set once the output file is complete, so that a signal after it says so.
static OUTPUT_WRITTEN: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Records that the output file is complete (a later signal no longer claims otherwise).
pub fn output_written() {
    OUTPUT_WRITTEN.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// The checkpoint of the render going on, named when a signal stops it.
static CHECKPOINT: std::sync::Mutex<Option<std::path::PathBuf>> = std::sync::Mutex::new(None);

/// Records that finished tiles are kept in the checkpoint `path`, so that a signal says how
/// to continue.
pub fn keep_on_signals(path: &Path) {
    *CHECKPOINT.lock().unwrap_or_else(|e| e.into_inner()) = Some(path.to_path_buf());
}

/// What a signal says instead of the output's fate, for a command that writes no output
/// itself (`srt slurm --wait`).
static INSTEAD: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Makes a signal say `note` (after "stopped by signal N; ") instead of whether the output
/// was written.
pub fn say_on_signals(note: impl Into<String>) {
    *INSTEAD.lock().unwrap_or_else(|e| e.into_inner()) = Some(note.into());
}

/// On SIGINT or SIGTERM: remove the temporary file of an image being written, say so (and
/// where a checkpoint keeps the finished tiles), and exit with 128 + the signal. Without the
/// handler the process would die leaving the temporary file behind.
pub fn remove_temporary_files_on_signals() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            srt_core::image::remove_unfinished_files();
            let instead = INSTEAD.lock().unwrap_or_else(|e| e.into_inner()).clone();
            if let Some(note) = instead {
                eprintln!("srt: stopped by signal {signal}; {note}");
            } else if OUTPUT_WRITTEN.load(std::sync::atomic::Ordering::SeqCst) {
                eprintln!("srt: stopped by signal {signal}; the output was already written");
            } else {
                eprintln!("srt: stopped by signal {signal}; no output was written");
                if let Some(cp) = CHECKPOINT
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .as_ref()
                {
                    eprintln!(
                        "srt: the finished tiles are kept in {}: run the same command again to continue",
                        cp.display()
                    );
                }
            }
            std::process::exit(128 + signal);
        }
    });
}
