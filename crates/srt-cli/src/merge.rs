//! `srt merge PARTS... -o IMAGE`: partial images (`.srtpart`, see [`crate::part`]) put
//! together into the image a one-machine render writes, byte for byte: the parts hold the
//! renderer's own values, and the image is encoded once, here, as `srt render` encodes it.
//!
//! Checked before anything is written: every part reads whole and intact; all are of one
//! render (the same hash of the scene and the settings, hence the same size and encoding);
//! and together they cover the image exactly once. `--tile` parts are named by number when
//! missing or given twice; other gaps and overlaps are named by pixel and file.

use crate::output::{self, Target};
use crate::part::{Part, Which};
use crate::{check_format, write_image, Failure};
use clap::Args;
use srt_core::image::Image;
use std::path::{Path, PathBuf};

/// The arguments of `srt merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The parts (.srtpart files written by srt render --tile or --region).
    #[arg(required = true, num_args = 1..)]
    parts: Vec<PathBuf>,
    /// The image to write: .png, .ppm, .pfm, .exr or .hdr (encoded with the parts'
    /// --srgb, --alpha and --aov).
    #[arg(short, long)]
    output: PathBuf,
    /// No summary line.
    #[arg(short, long)]
    quiet: bool,
}

/// Runs `srt merge`: exit 2 for a bad output, 3 for parts that do not make one image (the
/// message names them), 4 when the image cannot be written.
///
/// # Errors
///
/// The failure, with its exit code and message.
pub fn run(args: MergeArgs) -> Result<(), Failure> {
    let (out, target) = output::decide(Some(&args.output), None).map_err(Failure::usage)?;
    let Target::Image(format) = target else {
        return Err(Failure::usage(format!(
            "srt merge writes an image, not a part: name a .png, .ppm, .pfm, .exr or .hdr output instead of {}",
            out.display()
        )));
    };
    let parts: Vec<(PathBuf, Part)> = args
        .parts
        .iter()
        .map(|p| Part::read(p).map(|part| (p.clone(), part)))
        .collect::<Result<_, _>>()
        .map_err(Failure::scene)?;
    let image = assemble(&parts).map_err(Failure::scene)?;
    let first = &parts[0].1.header;
    check_format(first.write.alpha, first.write.srgb, format).map_err(|e| {
        Failure::usage(format!(
            "the parts were rendered with options that {}: {e}",
            out.display()
        ))
    })?;
    let aov = crate::aov_named(first.write.aov.as_deref());
    write_image(image, aov, &first.write, format, &out)?;
    if !args.quiet {
        eprintln!(
            "srt: wrote {} ({}x{}) from {} parts of {}",
            out.display(),
            first.size.0,
            first.size.1,
            parts.len(),
            first.source
        );
    }
    Ok(())
}

/// The whole image from parts that are of one render and cover it exactly once.
///
/// # Errors
///
/// A message naming the part of another render, the missing or repeated `--tile` numbers,
/// or the first pixel covered twice (with both files) or not at all.
fn assemble(parts: &[(PathBuf, Part)]) -> Result<Image, String> {
    let (first_path, first) = &parts[0];
    let h0 = &first.header;
    for (path, part) in &parts[1..] {
        let h = &part.header;
        if h.render != h0.render || h.size != h0.size || h.write != h0.write {
            return Err(format!(
                "{} is of another render than {} (another scene, other settings or another SRT): render hashes {:016x} and {:016x}",
                path.display(),
                first_path.display(),
                h.render,
                h0.render
            ));
        }
    }
    check_tile_numbers(parts)?;
    let (w, h) = h0.size;
    let mut image = Image::try_new(w, h, [0.0; 4])
        .ok_or_else(|| format!("out of memory for the {w}x{h} image"))?;
    // Which part wrote each pixel (0: none yet), to name overlaps and gaps.
    let mut owner = vec![0u32; w as usize * h as usize];
    for (n, (path, part)) in parts.iter().enumerate() {
        let mut pixels = part.pixels.iter();
        for r in &part.header.rects {
            for y in r.y0()..r.y1() {
                for x in r.x0()..r.x1() {
                    let at = y as usize * w as usize + x as usize;
                    if owner[at] != 0 {
                        return Err(format!(
                            "{} and {} both hold pixel {x},{y}: parts must not overlap",
                            parts[owner[at] as usize - 1].0.display(),
                            path.display()
                        ));
                    }
                    owner[at] = n as u32 + 1;
                    if let Some(p) = pixels.next() {
                        image.set_pixel(x, y, *p);
                    }
                }
            }
        }
    }
    let missing = owner.iter().filter(|&&o| o == 0).count();
    if let Some(at) = owner.iter().position(|&o| o == 0) {
        let (x, y) = (at % w as usize, at / w as usize);
        return Err(format!(
            "the parts leave {missing} of the {w}x{h} pixels uncovered, the first at {x},{y}: a part is missing"
        ));
    }
    Ok(image)
}

/// For `--tile` parts: all of one count, none twice, none missing (named by number).
fn check_tile_numbers(parts: &[(PathBuf, Part)]) -> Result<(), String> {
    let Which::Tile { count, .. } = parts[0].1.header.which else {
        return Ok(());
    };
    let mut seen: Vec<Option<&Path>> = vec![None; count as usize];
    for (path, part) in parts {
        match part.header.which {
            Which::Tile { index, count: c } if c == count && index < count => {
                if let Some(other) = seen[index as usize] {
                    return Err(format!(
                        "part {index} of {count} is given twice: {} and {}",
                        other.display(),
                        path.display()
                    ));
                }
                seen[index as usize] = Some(path);
            }
            Which::Tile { index, count: c } => {
                return Err(format!(
                    "{} is part {index} of {c}, the others are parts of {count}",
                    path.display()
                ))
            }
            Which::Region => {
                return Err(format!(
                    "{} is a --region part, {} a --tile part: merge one kind",
                    path.display(),
                    parts[0].0.display()
                ))
            }
        }
    }
    let missing: Vec<String> = seen
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_none())
        .map(|(i, _)| i.to_string())
        .collect();
    match missing.len() {
        0 => Ok(()),
        1 => Err(format!(
            "part {} of {count} is missing (render it with srt render --tile {}/{count})",
            missing[0], missing[0]
        )),
        _ => Err(format!(
            "parts {} of {count} are missing (render them with srt render --tile I/{count})",
            missing.join(", ")
        )),
    }
}
