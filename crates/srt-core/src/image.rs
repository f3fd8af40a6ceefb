//! The framebuffer and its files: PNG (8-bit RGB or RGBA, linear or sRGB), PPM, PFM (colour
//! `PF` or one channel `Pf`), OpenEXR (32-bit float RGB or RGBA) and Radiance HDR.
//!
//! The framebuffer's alpha is straight (not premultiplied), as PNG defines it; OpenEXR defines
//! premultiplied colours, so [`Image::write_exr`] multiplies the colour by alpha as it writes.
//! The float formats (PFM, EXR, HDR) hold the linear values: `srgb` applies to PNG only.
//!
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

/// The image files [`Image::save`] writes, known by their extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// `.png`: 8-bit RGB, or RGBA with `alpha`.
    Png,
    /// `.ppm`: binary P6, 8-bit RGB.
    Ppm,
    /// `.pfm`: float RGB (`PF`).
    Pfm,
    /// `.exr`: OpenEXR, 32-bit float RGB, or premultiplied RGBA with `alpha`.
    Exr,
    /// `.hdr`: Radiance RGBE.
    Hdr,
}

impl ImageFormat {
    /// The format a path's extension names (any case), or `None`.
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "png" => Self::Png,
            "ppm" => Self::Ppm,
            "pfm" => Self::Pfm,
            "exr" => Self::Exr,
            "hdr" => Self::Hdr,
            _ => return None,
        })
    }

    /// Whether the format keeps float values (no clamping or quantising).
    pub fn is_float(self) -> bool {
        matches!(self, Self::Pfm | Self::Exr | Self::Hdr)
    }
}

/// The extensions [`Image::save`] knows, for messages.
pub const KNOWN_EXTENSIONS: &str = ".png, .ppm, .pfm, .exr or .hdr";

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
    ///
    /// # Panics
    ///
    /// When `width × height × 16` bytes exceed `isize::MAX` (the allocation would overflow), and
    /// the process aborts when the memory cannot be had: for a size from user input use
    /// [`Image::try_new`].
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

    /// All pixels, mutable, row by row from the top (for conversions in place).
    pub fn pixels_mut(&mut self) -> &mut [[f32; 4]] {
        &mut self.pixels
    }

    /// The index of pixel (`x`, `y`) in [`Image::pixels`]; panics outside the image (an `x`
    /// past the row would otherwise name a pixel of the next row).
    fn index(&self, x: u32, y: u32) -> usize {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside a {}x{} image",
            self.width,
            self.height
        );
        y as usize * self.width as usize + x as usize
    }

    /// The pixel at column `x`, row `y` (row 0 at the top).
    ///
    /// # Panics
    ///
    /// When `x ≥ width` or `y ≥ height`.
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[self.index(x, y)]
    }

    /// Sets one pixel.
    ///
    /// # Panics
    ///
    /// When `x ≥ width` or `y ≥ height`.
    pub fn set_pixel(&mut self, x: u32, y: u32, value: [f32; 4]) {
        let i = self.index(x, y);
        self.pixels[i] = value;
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
    ///
    /// # Errors
    ///
    /// An [`io::ErrorKind::Other`] error when the PNG encoder refuses the image: a width or height
    /// of 0 (PNG has no empty image).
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
    ///
    /// # Errors
    ///
    /// As [`Image::encode_png`] for the encoding, and as [`write_atomically`] for the file: the
    /// directory cannot take the temporary file, a write, `fsync` or the rename fails, or the
    /// program is stopping. `path` is untouched on any error.
    pub fn write_png(&self, path: &Path, options: PngOptions) -> io::Result<()> {
        write_atomically(path, |w| self.write_png_to(w, options))
    }

    /// Writes a binary PPM (P6, 8-bit RGB as the values are) file (atomically).
    ///
    /// # Errors
    ///
    /// As [`write_atomically`]: the temporary file cannot be created, a write, `fsync` or the
    /// rename fails, or the program is stopping. `path` is untouched on any error.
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
    ///
    /// # Errors
    ///
    /// As [`write_atomically`]: the temporary file cannot be created, a write, `fsync` or the
    /// rename fails, or the program is stopping. `path` is untouched on any error.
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

    /// Writes a one-channel PFM (`Pf`: channel `channel` of each pixel, little-endian, rows
    /// bottom to top), atomically: what depth buffers are stored as.
    ///
    /// # Errors
    ///
    /// As [`write_atomically`]: the temporary file cannot be created, a write, `fsync` or the
    /// rename fails, or the program is stopping. `path` is untouched on any error.
    pub fn write_pfm_channel(&self, path: &Path, channel: usize) -> io::Result<()> {
        let channel = channel.min(3);
        write_atomically(path, |w| {
            write!(w, "Pf\n{} {}\n-1.0\n", self.width, self.height)?;
            for y in (0..self.height).rev() {
                for x in 0..self.width {
                    w.write_all(&self.pixel(x, y)[channel].to_le_bytes())?;
                }
            }
            Ok(())
        })
    }

    /// Writes an OpenEXR file of 32-bit floats, atomically: RGB, or with `alpha` RGBA with the
    /// colour premultiplied by alpha (OpenEXR's convention).
    ///
    /// # Errors
    ///
    /// An [`io::ErrorKind::Other`] error when the OpenEXR encoder refuses the image, and the
    /// errors of [`write_atomically`]. `path` is untouched on any error.
    pub fn write_exr(&self, path: &Path, alpha: bool) -> io::Result<()> {
        use image::ImageEncoder;
        let (data, color): (Vec<f32>, _) = if alpha {
            let premultiplied = self
                .pixels
                .iter()
                .flat_map(|p| [p[0] * p[3], p[1] * p[3], p[2] * p[3], p[3]]);
            (premultiplied.collect(), image::ExtendedColorType::Rgba32F)
        } else {
            let rgb = self.pixels.iter().flat_map(|p| [p[0], p[1], p[2]]);
            (rgb.collect(), image::ExtendedColorType::Rgb32F)
        };
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_ne_bytes()).collect();
        write_atomically(path, |w| {
            image::codecs::openexr::OpenExrEncoder::new(w)
                .write_image(&bytes, self.width, self.height, color)
                .map_err(io::Error::other)
        })
    }

    /// Writes a Radiance HDR (RGBE) file, atomically; negative values become 0.
    ///
    /// # Errors
    ///
    /// An [`io::ErrorKind::Other`] error when the Radiance encoder refuses the image, and the
    /// errors of [`write_atomically`]. `path` is untouched on any error.
    pub fn write_hdr(&self, path: &Path) -> io::Result<()> {
        let rgb: Vec<image::Rgb<f32>> = self
            .pixels
            .iter()
            .map(|p| image::Rgb([p[0].max(0.0), p[1].max(0.0), p[2].max(0.0)]))
            .collect();
        write_atomically(path, |w| {
            image::codecs::hdr::HdrEncoder::new(w)
                .encode(&rgb, self.width as usize, self.height as usize)
                .map_err(io::Error::other)
        })
    }

    /// Writes by extension ([`ImageFormat::from_path`]): `.png` (with `options`), `.ppm`,
    /// `.pfm`, `.exr` (with `options.alpha`) or `.hdr`.
    ///
    /// # Errors
    ///
    /// [`io::ErrorKind::InvalidInput`] when the extension of `path` is none of
    /// [`KNOWN_EXTENSIONS`] (nothing is written); otherwise the errors of the writer it picks.
    pub fn save(&self, path: &Path, options: PngOptions) -> io::Result<()> {
        match ImageFormat::from_path(path) {
            Some(ImageFormat::Png) => self.write_png(path, options),
            Some(ImageFormat::Ppm) => self.write_ppm(path),
            Some(ImageFormat::Pfm) => self.write_pfm(path),
            Some(ImageFormat::Exr) => self.write_exr(path, options.alpha),
            Some(ImageFormat::Hdr) => self.write_hdr(path),
            None => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{}: unknown image type (use {KNOWN_EXTENSIONS})",
                    path.display()
                ),
            )),
        }
    }
}

/// Clamps to [0, 1] and rounds to 8 bits: `(v · 255).round()`, halves away from zero, and 0
/// for NaN. Computed as the truncation of `v · 255 + 0.5` in `f64`, where the sum of an `f32`
/// in [0, 255] and 0.5 is exact (at most 32 significant bits) or, below 0.5, stays below 1:
/// the same bytes as `f32::round`, which on x86_64 without SSE4.1 is a call into libm (2.6 %
/// of a whole render of tetra in callgrind).
#[inline]
pub fn quantize(v: f32) -> u8 {
    (f64::from(v.clamp(0.0, 1.0) * 255.0) + 0.5) as u8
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
///
/// # Errors
///
/// Nothing is left under `path` or beside it on any of these:
/// - the error of creating the temporary file in the directory of `path` (missing,
///   not writable);
/// - [`io::ErrorKind::Interrupted`] when [`remove_unfinished_files`] has been called, before
///   the write starts or while it is going;
/// - the error of `write`, of copying the permissions of an existing target, of the flush, of
///   `fsync`, or of the rename onto `path` (e.g. `path` is a directory).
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
    fn a_pixel_past_the_row_is_refused_not_taken_from_the_next_row() {
        let mut img = Image::new(2, 2, [0.0; 4]);
        img.set_pixel(1, 1, [1.0; 4]);
        assert_eq!(img.pixel(1, 1), [1.0; 4]);
        let past_row = std::panic::catch_unwind(|| img.pixel(2, 0));
        assert!(past_row.is_err(), "(2, 0) would be (0, 1) by index");
        let below = std::panic::catch_unwind(|| img.pixel(0, 2));
        assert!(below.is_err());
        let mut copy = img.clone();
        let set = std::panic::catch_unwind(move || copy.set_pixel(2, 1, [0.5; 4]));
        assert!(set.is_err());
    }

    #[test]
    fn quantize_and_srgb() {
        assert_eq!(quantize(-1.0), 0);
        assert_eq!(quantize(2.0), 255);
        assert_eq!(quantize(0.5), 128);
        assert_eq!(quantize(f32::NAN), 0);
        assert!((srgb_encode(0.5) - 0.7354).abs() < 1e-3);
    }

    /// `quantize` is `(v · 255).round()` (halves away from zero): on the values next to every
    /// rounding boundary `(k + 0.5) / 255`, on every 997th `f32` in [0, 1] and on the values
    /// whose product is just below 0.5, where adding 0.5 in `f32` would round up to 1.
    #[test]
    fn quantize_rounds_as_f32_round_does() {
        let reference = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        let mut values = Vec::new();
        for k in 0..256 {
            let b = (k as f32 + 0.5) / 255.0;
            let mut up = b;
            let mut down = b;
            for _ in 0..64 {
                values.extend([up, down]);
                up = up.next_up();
                down = down.next_down();
            }
        }
        values.extend((0..=1.0f32.to_bits()).step_by(997).map(f32::from_bits));
        let below_half = 0.5f32.next_down() / 255.0;
        let mut v = below_half;
        for _ in 0..64 {
            values.extend([v, v.next_up()]);
            v = v.next_down();
        }
        for v in values {
            assert_eq!(quantize(v), reference(v), "{v:e} ({:#x})", v.to_bits());
        }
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

    #[test]
    fn formats_are_known_by_extension() {
        assert_eq!(
            ImageFormat::from_path("a/B.EXR".as_ref()),
            Some(ImageFormat::Exr)
        );
        assert_eq!(
            ImageFormat::from_path("x.hdr".as_ref()),
            Some(ImageFormat::Hdr)
        );
        assert_eq!(ImageFormat::from_path("x.jpg".as_ref()), None);
        assert_eq!(ImageFormat::from_path("x".as_ref()), None);
        assert!(ImageFormat::Exr.is_float() && !ImageFormat::Png.is_float());
    }

    #[test]
    fn exr_hdr_and_one_channel_pfm_round_trip() {
        let dir = std::env::temp_dir().join(format!("srt-image-float-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let mut img = Image::new(3, 2, [0.0, 0.0, 0.0, 0.0]);
        img.set_pixel(0, 0, [2.0, 0.5, 0.25, 1.0]);
        img.set_pixel(2, 1, [0.8, 0.4, 0.2, 0.5]);
        // EXR with alpha: float values kept, colour premultiplied by alpha.
        let exr = dir.join("a.exr");
        img.write_exr(&exr, true).unwrap();
        let back = image::open(&exr).unwrap().into_rgba32f();
        assert_eq!(back.dimensions(), (3, 2));
        assert_eq!(back.get_pixel(0, 0).0, [2.0, 0.5, 0.25, 1.0]);
        assert_eq!(back.get_pixel(2, 1).0, [0.4, 0.2, 0.1, 0.5]);
        assert_eq!(back.get_pixel(1, 0).0[3], 0.0);
        // HDR: RGBE keeps about 1 % and values above 1.
        let hdr = dir.join("a.hdr");
        img.save(&hdr, PngOptions::default()).unwrap();
        let back = image::open(&hdr).unwrap().into_rgb32f();
        let p = back.get_pixel(0, 0).0;
        assert!(
            (p[0] - 2.0).abs() < 0.02 && (p[1] - 0.5).abs() < 0.01,
            "{p:?}"
        );
        // One-channel PFM: header Pf, bottom row first.
        let pfm = dir.join("d.pfm");
        img.write_pfm_channel(&pfm, 0).unwrap();
        let bytes = fs::read(&pfm).unwrap();
        let header = b"Pf\n3 2\n-1.0\n";
        assert_eq!(&bytes[..header.len()], header);
        assert_eq!(bytes.len(), header.len() + 3 * 2 * 4);
        let value = |i: usize| {
            let at = header.len() + 4 * i;
            f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
        };
        assert_eq!((value(3), value(2)), (2.0, 0.8), "row 0 comes last");
        assert!(img
            .save(&dir.join("a.tiff"), PngOptions::default())
            .is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
