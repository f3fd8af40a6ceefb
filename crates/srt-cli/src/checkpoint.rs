//! `--checkpoint FILE`: finished tiles kept on disk while rendering, so that a render stopped
//! by SIGINT, SIGTERM, a kill or a crash continues where it stopped when the same command is
//! run again, with the same final bytes (a pixel depends only on the scene, the settings and
//! its position).
//!
//! # The file
//!
//! A text header, then one record per finished tile, appended as tiles finish:
//!
//! ```text
//! SRTCHECKPOINT 1
//! render 9f3c0a1b2c3d4e5f      the render hash of the .srtpart format (scene and settings)
//! size 640 480                 the whole image
//! end
//! ```
//!
//! A record is `x y width height` as little-endian `u32`s, the tile's pixels as in a
//! `.srtpart` file (four little-endian `f32`s each, rows from the top), then the FNV-1a hash
//! of all of the record's bytes before it (`u64`). A record cut short by a kill, or damaged,
//! ends the file: it and what follows are dropped when the file is opened again. A checkpoint
//! of another render (another hash or size) is refused, never mixed in. The file is removed
//! once the output has been written.

use crate::part::Fnv;
use srt_core::render::{PixelBounds, Tile};
use std::collections::HashMap;
use std::io::{self, Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The first line of a checkpoint file.
const MAGIC: &str = "SRTCHECKPOINT 1";

/// An open checkpoint: the tiles it held when opened, and the file that new tiles go to.
pub struct Checkpoint {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    /// Tiles finished by an earlier run, by their bounds.
    pub done: HashMap<PixelBounds, Vec<[f32; 4]>>,
}

impl Checkpoint {
    /// Opens (or creates) the checkpoint of the render with hash `render` of a
    /// `width`×`height` image, reading the tiles an earlier run finished.
    ///
    /// # Errors
    ///
    /// A message naming the file when it cannot be read or written, is not a checkpoint, or
    /// is the checkpoint of another render (changed scene, settings or size).
    pub fn open(path: &Path, render: u64, (width, height): (u32, u32)) -> Result<Self, String> {
        let name = path.display();
        let header = header_text(render, (width, height));
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| format!("cannot open the checkpoint {name}: {e}"))?;
        let io_err = |e: io::Error| format!("checkpoint {name}: {e}");
        let mut bytes = Vec::new();
        file.read_to_end(&mut bytes).map_err(io_err)?;
        let mut done = HashMap::new();
        if bytes.is_empty() {
            file.write_all(header.as_bytes()).map_err(io_err)?;
        } else {
            let Some(records) = bytes.strip_prefix(header.as_bytes()) else {
                let what = if bytes.starts_with(MAGIC.as_bytes()) {
                    "is the checkpoint of another render (the scene, the settings or the size changed)"
                } else {
                    "is not an SRT checkpoint"
                };
                return Err(format!(
                    "{name} {what}: remove it to start afresh, or name another --checkpoint"
                ));
            };
            let good = read_records(records, (width, height), &mut done);
            // Drop a record cut short (or anything damaged) so new records follow good ones.
            let end = (header.len() + good) as u64;
            file.set_len(end).map_err(io_err)?;
            file.seek(io::SeekFrom::Start(end)).map_err(io_err)?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            done,
        })
    }

    /// Appends a finished tile (one write, so a kill leaves at most one cut record).
    ///
    /// # Errors
    ///
    /// The write's error.
    pub fn record(&self, tile: &Tile) -> io::Result<()> {
        let mut rec = Vec::with_capacity(16 + tile.pixels.len() * 16 + 8);
        for v in [tile.x, tile.y, tile.width, tile.height] {
            rec.extend_from_slice(&v.to_le_bytes());
        }
        for p in &tile.pixels {
            for c in p {
                rec.extend_from_slice(&c.to_le_bytes());
            }
        }
        let check = Fnv::default().bytes(&rec).finish();
        rec.extend_from_slice(&check.to_le_bytes());
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        file.write_all(&rec)
    }

    /// The checkpoint's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Removes the file (the output is written: nothing is left to resume).
    ///
    /// # Errors
    ///
    /// The removal's error.
    pub fn remove(self) -> io::Result<()> {
        drop(self.file);
        std::fs::remove_file(&self.path)
    }
}

/// The header of the checkpoint of the render with hash `render` of a `width`×`height` image
/// (a file that starts otherwise is of another render).
pub fn header_text(render: u64, (width, height): (u32, u32)) -> String {
    format!("{MAGIC}\nrender {render:016x}\nsize {width} {height}\nend\n")
}

/// Reads whole, intact records into `done`; returns the bytes they take.
fn read_records(
    mut bytes: &[u8],
    (width, height): (u32, u32),
    done: &mut HashMap<PixelBounds, Vec<[f32; 4]>>,
) -> usize {
    let mut good = 0;
    let u32_at = |b: &[u8], i: usize| u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    while bytes.len() >= 16 {
        let (x, y, w, h) = (
            u32_at(bytes, 0),
            u32_at(bytes, 4),
            u32_at(bytes, 8),
            u32_at(bytes, 12),
        );
        let Some(bounds) = PixelBounds::new(x, y, x.saturating_add(w), y.saturating_add(h))
            .filter(|b| b.fits(width, height))
        else {
            break;
        };
        let len = 16 + bounds.area() as usize * 16;
        if bytes.len() < len + 8 {
            break;
        }
        let check = u64::from_le_bytes(bytes[len..len + 8].try_into().unwrap_or([0; 8]));
        if Fnv::default().bytes(&bytes[..len]).finish() != check {
            break;
        }
        let pixels = bytes[16..len]
            .chunks_exact(16)
            .map(|p| {
                let c = |i: usize| f32::from_le_bytes([p[i], p[i + 1], p[i + 2], p[i + 3]]);
                [c(0), c(4), c(8), c(12)]
            })
            .collect();
        done.insert(bounds, pixels);
        good += len + 8;
        bytes = &bytes[len + 8..];
    }
    good
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tile(x: u32, y: u32, w: u32, h: u32, v: f32) -> Tile {
        Tile {
            x,
            y,
            width: w,
            height: h,
            pixels: vec![[v, 0.25, 0.5, 1.0]; (w * h) as usize],
            rays: Default::default(),
        }
    }

    #[test]
    fn tiles_survive_a_cut_record_and_other_renders_are_refused() {
        let dir = std::env::temp_dir().join(format!("srt-checkpoint-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.ckpt");
        let cp = Checkpoint::open(&path, 7, (32, 32)).unwrap();
        assert!(cp.done.is_empty());
        cp.record(&tile(0, 0, 16, 16, 0.1)).unwrap();
        cp.record(&tile(16, 0, 16, 16, 0.2)).unwrap();
        drop(cp);
        // A kill in the middle of the third record.
        let full = std::fs::read(&path).unwrap();
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap();
        f.write_all(&[1, 0, 0, 0, 9]).unwrap();
        drop(f);
        let cp = Checkpoint::open(&path, 7, (32, 32)).unwrap();
        assert_eq!(cp.done.len(), 2);
        let b = PixelBounds::new(16, 0, 32, 16).unwrap();
        assert_eq!(cp.done[&b][0], [0.2, 0.25, 0.5, 1.0]);
        assert_eq!(
            std::fs::read(&path).unwrap(),
            full,
            "the cut record dropped"
        );
        cp.record(&tile(0, 16, 16, 16, 0.3)).unwrap();
        drop(cp);
        assert_eq!(Checkpoint::open(&path, 7, (32, 32)).unwrap().done.len(), 3);
        // A damaged record ends what is kept.
        let mut bytes = std::fs::read(&path).unwrap();
        let header = bytes.len() - 3 * (16 + 256 * 16 + 8);
        bytes[header + 20] ^= 0x40;
        std::fs::write(&path, &bytes).unwrap();
        assert!(Checkpoint::open(&path, 7, (32, 32))
            .unwrap()
            .done
            .is_empty());
        // Another render's checkpoint, or no checkpoint at all.
        let e = Checkpoint::open(&path, 8, (32, 32)).err().unwrap();
        assert!(e.contains("another render"), "{e}");
        std::fs::write(&path, b"hello").unwrap();
        let e = Checkpoint::open(&path, 7, (32, 32)).err().unwrap();
        assert!(e.contains("not an SRT checkpoint"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
