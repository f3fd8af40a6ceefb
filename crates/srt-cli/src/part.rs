//! Partial images: the pixels of part of a render, with their place in the whole image, so
//! that parts rendered apart (on the tasks of a cluster job, say) merge into the bytes of a
//! one-machine render.
//!
//! # The `.srtpart` format (version 1)
//!
//! A text header of `key value` lines, each ended by `\n`, then the pixels:
//!
//! ```text
//! SRTPART 1
//! size 640 480                       the whole image, width and height
//! render 9f3c0a1b2c3d4e5f            the hash of the scene and the settings (hex)
//! source balls.nff                   the scene file, for messages only
//! write srgb=0 alpha=0 aov=none      how the merged image is to be encoded
//! part 3 of 7                        which part (or "part region")
//! rect 0 48 640 64                   columns x0..x1, rows y0..y1 (half-open); one line each
//! rect 0 160 640 176
//! pixels 81920 5a1f0c3e77d2b811      bytes of pixel data, and their FNV-1a hash (hex)
//! end
//! ```
//!
//! After `end\n` come the pixels of each rectangle in the order listed, rows from the top,
//! each pixel four little-endian `f32`s (red, green, blue, alpha) as the renderer made them:
//! linear, clamped to [0, 1], straight alpha, before quantisation or sRGB encoding. So nothing
//! is lost between the render and the merge, which does the encoding once.
//!
//! The render hash covers what a pixel depends on: SRT's version and precision, the bytes of
//! the scene file and of every file it reads (MTL, textures), and every option that changes
//! pixels or their encoding (size, sampling, seed, depth, camera overrides, lights, frame, …),
//! not the thread count or the output name. Parts with the same hash come from the same
//! render.

use srt_core::render::{PixelBounds, MAX_PIXELS, MAX_SIDE};
use std::fmt::Write as _;
use std::io::{self, Read, Write};
use std::path::Path;

/// The first line of every part file.
const MAGIC: &str = "SRTPART 1";
/// The longest header a part file may have (a rectangle line per row of a 32768-pixel
/// image fits).
const MAX_HEADER: usize = 4 << 20;

/// FNV-1a, 64 bits: a stable hash (the same on every machine and build), for fingerprints.
#[derive(Clone, Copy, Debug)]
pub struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    /// Feeds bytes.
    pub fn bytes(&mut self, bytes: &[u8]) -> &mut Self {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
        self
    }

    /// Feeds a length-prefixed field, so that fields cannot run into each other.
    pub fn field(&mut self, bytes: &[u8]) -> &mut Self {
        self.bytes(&(bytes.len() as u64).to_le_bytes()).bytes(bytes)
    }

    /// The hash so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// How the merged image is encoded: the options of `srt render` that act at writing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WriteOptions {
    /// `--srgb`.
    pub srgb: bool,
    /// `--alpha`.
    pub alpha: bool,
    /// `--aov`: `depth`, `normal` or `id`; `None` for the colour.
    pub aov: Option<String>,
}

/// Which part of the image a part file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// `--tile I/N`.
    Tile {
        /// 0-based index.
        index: u32,
        /// Number of parts.
        count: u32,
    },
    /// `--region` (or a whole image).
    Region,
}

/// A part file's header: everything but the pixels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    /// The whole image's width and height.
    pub size: (u32, u32),
    /// The render hash.
    pub render: u64,
    /// The scene file's name, for messages.
    pub source: String,
    /// How to encode the merged image.
    pub write: WriteOptions,
    /// Which part.
    pub which: Which,
    /// The rectangles held, in the order of the pixels.
    pub rects: Vec<PixelBounds>,
}

impl Header {
    /// The number of pixels the rectangles hold.
    pub fn pixel_count(&self) -> u64 {
        self.rects.iter().map(PixelBounds::area).sum()
    }

    /// The header's text, up to and including `end\n`, for pixel data of `bytes` bytes with
    /// hash `check`.
    fn text(&self, bytes: u64, check: u64) -> String {
        let mut s = String::new();
        let w = &self.write;
        // Writing to a String cannot fail.
        let _ = writeln!(s, "{MAGIC}");
        let _ = writeln!(s, "size {} {}", self.size.0, self.size.1);
        let _ = writeln!(s, "render {:016x}", self.render);
        let _ = writeln!(s, "source {}", self.source.replace(['\n', '\r'], " "));
        let _ = writeln!(
            s,
            "write srgb={} alpha={} aov={}",
            w.srgb as u8,
            w.alpha as u8,
            w.aov.as_deref().unwrap_or("none")
        );
        match self.which {
            Which::Tile { index, count } => {
                let _ = writeln!(s, "part {index} of {count}");
            }
            Which::Region => s.push_str("part region\n"),
        }
        for r in &self.rects {
            let _ = writeln!(s, "rect {} {} {} {}", r.x0(), r.y0(), r.x1(), r.y1());
        }
        let _ = writeln!(s, "pixels {bytes} {check:016x}");
        s.push_str("end\n");
        s
    }
}

/// A part: its header and pixels (the rectangles' pixels in order, rows from the top).
#[derive(Clone, Debug)]
pub struct Part {
    /// What the part is.
    pub header: Header,
    /// RGBA pixels, `header.pixel_count()` of them.
    pub pixels: Vec<[f32; 4]>,
}

/// The pixels as the file stores them.
fn pixel_bytes(pixels: &[[f32; 4]]) -> Vec<u8> {
    pixels
        .iter()
        .flat_map(|p| p.iter().flat_map(|c| c.to_le_bytes()))
        .collect()
}

impl Part {
    /// Writes the part to `path` atomically (a part file that exists is complete).
    ///
    /// # Errors
    ///
    /// The error of [`srt_core::image::write_atomically`]; nothing is left at `path` then.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        let data = pixel_bytes(&self.pixels);
        let check = Fnv::default().bytes(&data).finish();
        let head = self.header.text(data.len() as u64, check);
        srt_core::image::write_atomically(path, |w| {
            w.write_all(head.as_bytes())?;
            w.write_all(&data)
        })
    }

    /// Reads a part file, checking everything: the header's form, that the rectangles lie in
    /// the image and do not overlap, the pixel count and the pixels' hash.
    ///
    /// # Errors
    ///
    /// A message naming the file and what is wrong with it (not a part file, a bad line with
    /// its number, truncated or corrupt pixels).
    pub fn read(path: &Path) -> Result<Part, String> {
        let name = path.display();
        let file = std::fs::File::open(path).map_err(|e| format!("cannot read {name}: {e}"))?;
        let mut reader = io::BufReader::new(file);
        let (header, bytes, check) =
            read_header(&mut reader).map_err(|e| format!("{name}: {e}"))?;
        if bytes != header.pixel_count() * 16 {
            return Err(format!(
                "{name}: the header says {bytes} bytes of pixels, its rectangles hold {}",
                header.pixel_count() * 16
            ));
        }
        let mut data = Vec::new();
        reader
            .take(bytes + 1)
            .read_to_end(&mut data)
            .map_err(|e| format!("cannot read {name}: {e}"))?;
        if data.len() as u64 != bytes {
            return Err(format!(
                "{name}: {} bytes of pixels where the header says {bytes} (truncated or padded)",
                data.len()
            ));
        }
        if Fnv::default().bytes(&data).finish() != check {
            return Err(format!(
                "{name}: the pixels do not match their hash (corrupt)"
            ));
        }
        let pixels = data
            .chunks_exact(16)
            .map(|p| {
                let c = |i: usize| f32::from_le_bytes([p[i], p[i + 1], p[i + 2], p[i + 3]]);
                [c(0), c(4), c(8), c(12)]
            })
            .collect();
        Ok(Part { header, pixels })
    }
}

/// Reads the header lines up to `end`; returns the header, the pixel bytes and their hash.
fn read_header<R: io::BufRead>(r: &mut R) -> Result<(Header, u64, u64), String> {
    let mut lines = Vec::new();
    let mut total = 0;
    loop {
        let mut line = Vec::new();
        let n = io::BufRead::read_until(
            &mut r.by_ref().take((MAX_HEADER - total) as u64 + 1),
            b'\n',
            &mut line,
        )
        .map_err(|e| e.to_string())?;
        total += n;
        if n == 0 || total > MAX_HEADER || line.last() != Some(&b'\n') {
            return Err("not an SRT part file (no complete header)".into());
        }
        line.pop();
        let line = String::from_utf8(line).map_err(|_| "not an SRT part file (not text)")?;
        if lines.is_empty() && line != MAGIC {
            return Err(format!(
                "not an SRT part file (it does not start with '{MAGIC}')"
            ));
        }
        if line == "end" {
            break;
        }
        lines.push(line);
    }
    parse_header(&lines[1..])
}

/// Parses the header lines after the first; errors name the line.
fn parse_header(lines: &[String]) -> Result<(Header, u64, u64), String> {
    let mut size = None;
    let mut render = None;
    let mut source = String::new();
    let mut write = None;
    let mut which = None;
    let mut rects: Vec<PixelBounds> = Vec::new();
    let mut pixels = None;
    for (i, line) in lines.iter().enumerate() {
        let at = || format!("header line {} ('{line}')", i + 2);
        let (key, rest) = line.split_once(' ').unwrap_or((line, ""));
        let words: Vec<&str> = rest.split(' ').collect();
        let num = |s: &str| {
            s.parse::<u32>()
                .map_err(|_| format!("{}: bad number '{s}'", at()))
        };
        let hex = |s: &str| u64::from_str_radix(s, 16).map_err(|_| format!("{}: bad hash", at()));
        match (key, &words[..]) {
            ("size", [w, h]) => size = Some((num(w)?, num(h)?)),
            ("render", [h]) => render = Some(hex(h)?),
            ("source", _) => source = rest.to_string(),
            ("write", [s, a, v]) => {
                let flag = |word: &str, key: &str| match word.strip_prefix(key) {
                    Some("0") => Ok(false),
                    Some("1") => Ok(true),
                    _ => Err(format!("{}: expected {key}0 or {key}1", at())),
                };
                let aov = match v.strip_prefix("aov=") {
                    Some("none") => None,
                    Some(a @ ("depth" | "normal" | "id")) => Some(a.to_string()),
                    _ => return Err(format!("{}: expected aov=none, depth, normal or id", at())),
                };
                write = Some(WriteOptions {
                    srgb: flag(s, "srgb=")?,
                    alpha: flag(a, "alpha=")?,
                    aov,
                });
            }
            ("part", ["region"]) => which = Some(Which::Region),
            ("part", [i, "of", n]) => {
                which = Some(Which::Tile {
                    index: num(i)?,
                    count: num(n)?,
                })
            }
            ("rect", [x0, y0, x1, y1]) => {
                let r = PixelBounds::new(num(x0)?, num(y0)?, num(x1)?, num(y1)?)
                    .ok_or_else(|| format!("{}: an empty rectangle", at()))?;
                rects.push(r);
            }
            ("pixels", [n, h]) => {
                let n = n
                    .parse::<u64>()
                    .map_err(|_| format!("{}: bad byte count", at()))?;
                pixels = Some((n, hex(h)?));
            }
            _ => return Err(format!("{}: not a header line SRT writes", at())),
        }
    }
    let missing = |what: &str| format!("the header has no '{what}' line");
    let size = size.ok_or_else(|| missing("size"))?;
    let (bytes, check) = pixels.ok_or_else(|| missing("pixels"))?;
    let header = Header {
        size,
        render: render.ok_or_else(|| missing("render"))?,
        source,
        write: write.ok_or_else(|| missing("write"))?,
        which: which.ok_or_else(|| missing("part"))?,
        rects,
    };
    let (w, h) = size;
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE || w as u64 * h as u64 > MAX_PIXELS {
        return Err(format!("the image size {w}x{h} is not one SRT renders"));
    }
    if let Some(r) = header.rects.iter().find(|r| !r.fits(size.0, size.1)) {
        return Err(format!(
            "rect {} {} {} {} is outside the {}x{} image",
            r.x0(),
            r.y0(),
            r.x1(),
            r.y1(),
            size.0,
            size.1
        ));
    }
    // SRT writes bands from the top down (a region is one band), which makes the check for
    // overlaps a single pass.
    if let Some(pair) = header.rects.windows(2).find(|p| p[1].y0() < p[0].y1()) {
        return Err(format!(
            "its rectangles {:?} and {:?} are not bands from the top down, as SRT writes them",
            pair[0], pair[1]
        ));
    }
    Ok((header, bytes, check))
}

/// The rectangles of part `index` of `count` of a `width`×`height` image: horizontal bands
/// dealt out in turn (band k to part k mod `count`), so that every part gets some of the
/// sky and some of the busy middle and the parts take about the same time. A band is
/// `height / (4 count)` rows, from 1 to 16: four or more bands a part where the image is tall
/// enough. The split depends only on the size and `count`.
///
/// # Errors
///
/// When `count` is 0, `index` is not below `count`, or `count` exceeds the height (a part
/// would be empty).
pub fn tile_rects(
    width: u32,
    height: u32,
    index: u32,
    count: u32,
) -> Result<Vec<PixelBounds>, String> {
    if count == 0 || index >= count {
        return Err(format!(
            "--tile {index}/{count}: the index counts from 0 and must be below the count"
        ));
    }
    if count > height {
        return Err(format!(
            "--tile {index}/{count}: more parts than the image's {height} rows"
        ));
    }
    let band = (height / (4 * count)).clamp(1, 16);
    let bands = height.div_ceil(band);
    Ok((index..bands)
        .step_by(count as usize)
        .filter_map(|k| PixelBounds::new(0, k * band, width, ((k + 1) * band).min(height)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(rects: Vec<PixelBounds>) -> Header {
        Header {
            size: (8, 6),
            render: 0x1234_5678_9abc_def0,
            source: "a b.nff".into(),
            write: WriteOptions {
                srgb: true,
                alpha: false,
                aov: Some("depth".into()),
            },
            which: Which::Tile { index: 1, count: 3 },
            rects,
        }
    }

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("srt-part-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_part_reads_back_as_written_and_damage_is_named() {
        let dir = scratch("roundtrip");
        let rects = vec![
            PixelBounds::new(0, 0, 8, 2).unwrap(),
            PixelBounds::new(2, 4, 5, 6).unwrap(),
        ];
        let pixels: Vec<[f32; 4]> = (0..22)
            .map(|i| [i as f32 / 22.0, 0.5, f32::INFINITY, 1.0])
            .collect();
        let part = Part {
            header: header(rects),
            pixels,
        };
        let path = dir.join("p.srtpart");
        part.write(&path).unwrap();
        let back = Part::read(&path).unwrap();
        assert_eq!(back.header, part.header);
        assert_eq!(back.pixels, part.pixels);
        let bytes = std::fs::read(&path).unwrap();
        // Truncated, a flipped pixel bit, and no part file at all.
        std::fs::write(&path, &bytes[..bytes.len() - 1]).unwrap();
        let e = Part::read(&path).unwrap_err();
        assert!(e.contains("truncated"), "{e}");
        let mut flipped = bytes.clone();
        let last = flipped.len() - 3;
        flipped[last] ^= 1;
        std::fs::write(&path, &flipped).unwrap();
        assert!(Part::read(&path).unwrap_err().contains("corrupt"));
        std::fs::write(&path, b"P6\n8 6\n255\n").unwrap();
        let e = Part::read(&path).unwrap_err();
        assert!(
            e.contains("not an SRT part file") && e.contains("p.srtpart"),
            "{e}"
        );
        // A bad header line is named by its number.
        let text = String::from_utf8_lossy(&bytes).replace("size 8 6", "size 8 x");
        std::fs::write(&path, text.as_bytes()).unwrap();
        let e = Part::read(&path).unwrap_err();
        assert!(e.contains("header line 2"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn rectangles_out_of_order_or_outside_and_bad_sizes_are_refused() {
        let parse = |h: Header| {
            let lines: Vec<String> = h
                .text(0, 0)
                .lines()
                .skip(1)
                .take_while(|l| *l != "end")
                .map(String::from)
                .collect();
            parse_header(&lines)
        };
        let r = |x0, y0, x1, y1| PixelBounds::new(x0, y0, x1, y1).unwrap();
        assert!(parse(header(vec![r(0, 0, 8, 2), r(0, 2, 8, 3)])).is_ok());
        let e = parse(header(vec![r(0, 0, 8, 2), r(0, 1, 8, 3)])).unwrap_err();
        assert!(e.contains("not bands from the top down"), "{e}");
        let e = parse(header(vec![r(0, 3, 8, 4), r(0, 0, 8, 1)])).unwrap_err();
        assert!(e.contains("not bands from the top down"), "{e}");
        let e = parse(header(vec![r(0, 0, 9, 1)])).unwrap_err();
        assert!(e.contains("outside the 8x6 image"), "{e}");
        let huge = Header {
            size: (1 << 16, 1 << 16),
            ..header(vec![])
        };
        assert!(parse(huge).unwrap_err().contains("not one SRT renders"));
    }

    #[test]
    fn the_tiles_of_any_count_cover_the_image_once() {
        for (w, h) in [(1, 1), (7, 5), (64, 48), (100, 333)] {
            for n in 1..=h.min(40) {
                let mut rows = vec![0u32; h as usize];
                let mut sizes = Vec::new();
                for i in 0..n {
                    let rects = tile_rects(w, h, i, n).unwrap();
                    assert!(!rects.is_empty(), "{w}x{h} part {i}/{n} is empty");
                    sizes.push(rects.iter().map(PixelBounds::area).sum::<u64>());
                    for r in rects {
                        assert_eq!((r.x0(), r.x1()), (0, w));
                        for y in r.y0()..r.y1() {
                            rows[y as usize] += 1;
                        }
                    }
                }
                assert!(rows.iter().all(|&c| c == 1), "{w}x{h} in {n}: {rows:?}");
                // Balanced: no part more than two bands bigger than another.
                let band = (h / (4 * n)).clamp(1, 16) as u64 * w as u64;
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 2 * band, "{w}x{h} in {n}: {sizes:?}");
            }
        }
        assert!(tile_rects(10, 10, 3, 3).is_err());
        assert!(tile_rects(10, 10, 0, 0).is_err());
        assert!(tile_rects(10, 10, 0, 11).is_err());
    }
}
