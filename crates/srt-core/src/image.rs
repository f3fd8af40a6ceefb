//! The framebuffer and its files: PNG (8-bit RGB or RGBA, linear or sRGB), PFM and PPM.
//! Every file is written to a temporary file beside the target and renamed into place, so a
//! failed write never leaves a half-written image under the real name (see
//! [`write_atomically`] for the rules that make this safe in a directory others can write).
//!
//! ```no_run
//! use srt_core::image::{Image, PngOptions};
//! let img = Image::new(2, 2, [1.0, 0.0, 0.0, 1.0]);
//! img.write_png("red.png".as_ref(), PngOptions::default()).unwrap();
//! ```

use std::collections::HashSet;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Linear RGBA floats, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    width: u32,
    height: u32,
    pixels: Vec<[f32; 4]>,
}

/// How PNG output encodes the values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PngOptions {
    /// Write RGBA instead of RGB.
    pub alpha: bool,
    /// Encode with the sRGB transfer curve instead of writing the values as they are.
    pub srgb: bool,
}

impl Image {
    /// An image filled with one colour.
    pub fn new(width: u32, height: u32, fill: [f32; 4]) -> Self {
        Self {
            width,
            height,
            pixels: vec![fill; width as usize * height as usize],
        }
    }

    /// An image filled with one colour, or `None` when its `width × height × 16` bytes cannot
    /// be had (a size from user input must not abort the process).
    pub fn try_new(width: u32, height: u32, fill: [f32; 4]) -> Option<Self> {
        let n = (width as usize).checked_mul(height as usize)?;
        let mut pixels = Vec::new();
        pixels.try_reserve_exact(n).ok()?;
        pixels.resize(n, fill);
        Some(Self {
            width,
            height,
            pixels,
        })
    }

    /// The bytes an image of this size holds (16 a pixel), for messages and budgets.
    pub fn bytes_for(width: u32, height: u32) -> u64 {
        width as u64 * height as u64 * std::mem::size_of::<[f32; 4]>() as u64
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All pixels, row by row from the top.
    pub fn pixels(&self) -> &[[f32; 4]] {
        &self.pixels
    }

    /// The pixel at column `x`, row `y` (row 0 at the top).
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// Sets one pixel.
    pub fn set_pixel(&mut self, x: u32, y: u32, value: [f32; 4]) {
        self.pixels[y as usize * self.width as usize + x as usize] = value;
    }

    /// 8-bit RGBA, clamped, optionally sRGB encoded (alpha is never encoded).
    pub fn to_rgba8(&self, srgb: bool) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for p in &self.pixels {
            for (c, &v) in p.iter().enumerate() {
                let v = if srgb && c < 3 { srgb_encode(v) } else { v };
                out.push(quantize(v));
            }
        }
        out
    }

    /// The PNG file's bytes.
    pub fn encode_png(&self, options: PngOptions) -> io::Result<Vec<u8>> {
        let mut bytes = Vec::new();
        self.write_png_to(&mut bytes, options)?;
        Ok(bytes)
    }

    fn write_png_to(&self, w: impl Write, options: PngOptions) -> io::Result<()> {
        let mut enc = png::Encoder::new(w, self.width, self.height);
        enc.set_color(if options.alpha {
            png::ColorType::Rgba
        } else {
            png::ColorType::Rgb
        });
        enc.set_depth(png::BitDepth::Eight);
        // fdeflate's fast mode: several times faster than the default for a slightly larger
        // file; rendering, not compression, should be what a run spends its time on.
        enc.set_compression(png::Compression::Fast);
        if options.srgb {
            enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        let mut writer = enc.write_header().map_err(io::Error::other)?;
        // Row by row: the memory used is a row's, not a second copy of the image.
        let channels = if options.alpha { 4 } else { 3 };
        let mut stream = writer.stream_writer().map_err(io::Error::other)?;
        let mut row = Vec::with_capacity(self.width as usize * channels);
        for pixels in self.pixels.chunks_exact(self.width.max(1) as usize) {
            row.clear();
            for p in pixels {
                for (c, &v) in p[..channels].iter().enumerate() {
                    let v = if options.srgb && c < 3 {
                        srgb_encode(v)
                    } else {
                        v
                    };
                    row.push(quantize(v));
                }
            }
            stream.write_all(&row)?;
        }
        stream.finish().map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)
    }

    /// Writes a PNG file (atomically).
    pub fn write_png(&self, path: &Path, options: PngOptions) -> io::Result<()> {
        write_atomically(path, |w| self.write_png_to(w, options))
    }

    /// Writes a binary PPM (P6, 8-bit RGB as the values are) file (atomically).
    pub fn write_ppm(&self, path: &Path) -> io::Result<()> {
        write_atomically(path, |w| {
            write!(w, "P6\n{} {}\n255\n", self.width, self.height)?;
            for p in &self.pixels {
                w.write_all(&[quantize(p[0]), quantize(p[1]), quantize(p[2])])?;
            }
            Ok(())
        })
    }

    /// Writes a PFM file (linear float RGB, little-endian, rows bottom to top), atomically.
    pub fn write_pfm(&self, path: &Path) -> io::Result<()> {
        write_atomically(path, |w| {
            write!(w, "PF\n{} {}\n-1.0\n", self.width, self.height)?;
            for y in (0..self.height).rev() {
                for x in 0..self.width {
                    for v in &self.pixel(x, y)[..3] {
                        w.write_all(&v.to_le_bytes())?;
                    }
                }
            }
            Ok(())
        })
    }

    /// Writes by extension: `.png` (with `options`), `.ppm`, or `.pfm`.
    pub fn save(&self, path: &Path, options: PngOptions) -> io::Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => self.write_png(path, options),
            Some("ppm") => self.write_ppm(path),
            Some("pfm") => self.write_pfm(path),
            _ => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{}: unknown image type (use .png, .ppm or .pfm)",
                    path.display()
                ),
            )),
        }
    }
}

/// Clamps to [0, 1] and rounds to 8 bits.
#[inline]
pub fn quantize(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The sRGB transfer function of a linear value.
#[inline]
pub fn srgb_encode(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The temporary files of writes in progress, so that a signal handler can remove them.
static UNFINISHED: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

fn unfinished() -> std::sync::MutexGuard<'static, Option<HashSet<PathBuf>>> {
    UNFINISHED.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes the temporary files of the writes in progress and keeps any other write from
/// finishing; returns how many were removed. For a program's SIGINT/SIGTERM handler thread,
/// which then exits: a stopped render leaves neither a hidden temporary file nor a
/// half-written image. Writes that finish after this call fail.
pub fn remove_unfinished_files() -> usize {
    let mut guard = unfinished();
    let files = guard.get_or_insert_with(HashSet::new);
    let removed = files.drain().filter(|p| fs::remove_file(p).is_ok()).count();
    // Poison the set: a write that is still going finds its name gone and fails.
    *guard = Some(HashSet::from([PathBuf::new()]));
    removed
}

/// Writes through `write` into a temporary file beside `path`, then renames it onto `path`.
/// On any error the temporary file is removed and `path` is untouched.
///
/// The rules, for a target directory that others may write to:
/// - the temporary file is created exclusively (`O_EXCL`, so never through a planted symlink or
///   FIFO) with an unpredictable name (`tempfile`'s `NamedTempFile::new_in`), short whatever
///   the target's name is, so a 250-character name works;
/// - an existing target's permissions are kept (a 0600 image stays 0600); a new file gets
///   0666 less the umask, as any other file the user creates;
/// - the rename replaces a symlink at `path` itself and never writes to its target;
/// - while the write is going its temporary name is registered, so that
///   [`remove_unfinished_files`] (called on SIGINT/SIGTERM) can remove it.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".srt-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let tmp = builder.tempfile_in(dir)?;
    let tmp_path = tmp.path().to_path_buf();
    {
        let mut guard = unfinished();
        let files = guard.get_or_insert_with(HashSet::new);
        if files.contains(Path::new("")) {
            return Err(io::Error::new(
                io::ErrorKind::Interrupted,
                "the program is stopping",
            ));
        }
        files.insert(tmp_path.clone());
    }
    let result = (|| {
        // Keep the permissions of the file being replaced (not following a symlink there).
        if let Ok(meta) = fs::symlink_metadata(path) {
            if meta.is_file() {
                tmp.as_file().set_permissions(meta.permissions())?;
            }
        }
        let mut w = BufWriter::new(tmp.as_file().try_clone()?);
        write(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        drop(w);
        // Renamed under the lock, so a signal handler sees either the temporary file or none.
        let mut guard = unfinished();
        let files = guard.get_or_insert_with(HashSet::new);
        if !files.remove(&tmp_path) {
            return Err(io::Error::new(
                io::ErrorKind::Interrupted,
                "the program is stopping",
            ));
        }
        tmp.persist(path).map(|_| ()).map_err(|e| e.error)
        // On an error the NamedTempFile (returned in `e.file`) is dropped: the file is removed.
    })();
    if result.is_err() {
        let mut guard = unfinished();
        if let Some(files) = guard.as_mut() {
            files.remove(&tmp_path);
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantize_and_srgb() {
        assert_eq!(quantize(-1.0), 0);
        assert_eq!(quantize(2.0), 255);
        assert_eq!(quantize(0.5), 128);
        assert!((srgb_encode(0.5) - 0.7354).abs() < 1e-3);
    }

    #[test]
    fn png_round_trip_header_and_atomic_write() {
        let dir = std::env::temp_dir().join(format!("srt-image-test-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let img = Image::new(3, 2, [0.25, 0.5, 1.0, 0.5]);
        let path = dir.join("a.png");
        img.write_png(
            &path,
            PngOptions {
                alpha: true,
                srgb: false,
            },
        )
        .unwrap();
        let bytes = fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(
            (info.width, info.height, info.color_type),
            (3, 2, png::ColorType::Rgba)
        );
        assert_eq!(&buf[..4], &[64, 128, 255, 128]);
        // A failed write (into a directory that does not exist) leaves nothing behind.
        let bad = dir.join("missing").join("b.png");
        assert!(img.write_png(&bad, PngOptions::default()).is_err());
        assert!(!bad.exists());
        // An existing file is replaced whole.
        img.write_pfm(&dir.join("a.pfm")).unwrap();
        let pfm = fs::read(dir.join("a.pfm")).unwrap();
        assert_eq!(pfm.len(), b"PF\n3 2\n-1.0\n".len() + 3 * 2 * 3 * 4);
        let leftovers: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }
}
