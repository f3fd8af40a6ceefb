//! Wavefront OBJ and MTL (SPEC.md §5), read by SRT's own parser.
//!
//! SRT does not use `tobj` here, although DESIGN.md names it: tobj reports errors without a
//! line or column and does not expose smoothing groups, and both are required (errors at
//! `file:line:column`; missing normals computed per smoothing group). The format is small.
//!
//! What is read:
//! - `v`, `vt`, `vn`, and `f` with every index form (`i`, `i/j`, `i//k`, `i/j/k`), negative
//!   (relative) indices, any number of vertices; `\` line continuations and CRLF;
//! - `s` smoothing groups: faces without `vn` get normals averaged over the faces of their
//!   group that share the vertex (flat for `s off`);
//! - `mtllib` (paths relative to the OBJ file) and `usemtl`; `o`, `g` are accepted silently;
//!   anything else gets one warning per kind.
//! - Faces: triangles stay triangles; a flat, planar n-gon stays one SRT polygon; others are
//!   triangulated by ear clipping, never by a fan (concave faces are common).
//! - MTL: `Ka Kd Ks Ke Ns Ni d Tr Tf illum map_Kd` (PNG or JPEG, relative to the MTL file;
//!   `-clamp on` clamps, otherwise it repeats; other options are ignored); `Ns` is used as
//!   given (the format's range is 0 to 1000; GL's 128 limits only `srtMatShininess`); `Tf` is
//!   the filter colour of transmitted light (illum 6, 7); `d` is the diffuse
//!   alpha (`Tr = 1 - d`, and `d` wins when both appear); illum 3, 4, 5 reflect with the
//!   luminance of Ks; 6 and 7 also refract with transmission 1 - luminance(Ks), 7 with Fresnel.
//!   A missing MTL file, material or texture is a warning and a flat colour.
//! - Files the OBJ names are read by [`crate::files`]' rules (regular files, a size cap, the
//!   sandbox). An MTL library is a foreign file: its errors give the place and what was
//!   expected but quote none of its lines, only words that look like keywords or numbers, and
//!   a file whose first statement is not `newmtl` is refused as not an MTL library.
//! - Textures: the header is read first, and a texture of more than
//!   [`FilePolicy::max_texture_texels`] texels, or past the load's
//!   [`FilePolicy::texture_budget_texels`] in all, is a warning naming the file and is skipped
//!   (the flat colour is used), as is one the decoder or the memory refuses (the decoder runs
//!   under `image`'s `Limits` for the size the header gave). Each texture file is decoded once
//!   however many materials or libraries name it.
//! - Parsing is linear: lines are read one at a time (blank lines cost nothing), columns are
//!   counted as the words go, and faces of more than 16 vertices are triangulated (by
//!   `earcut` past 64), never kept as one polygon whose every ray would test all its edges.
//! - OBJ has no camera or lights: the default camera looks at the centre of the bounds from the
//!   front and a little above (+z, +y), as close as it can with every vertex inside the view
//!   and a 5 % margin; the default light is a white point light just above and left of the
//!   eye, so it follows the camera (into a Cornell box too), with a scene ambient of 0.2;
//!   `eye`, `target` and `fov` override the camera.
//! - `smooth_angle`: faces without normals get normals averaged over the faces around each
//!   vertex that meet theirs at less than that angle (sharp edges stay sharp), instead of
//!   their smoothing group's.

use crate::error::{excerpt, FileLoc, LoadError, Warning};
use crate::files::{self, FilePolicy};
use crate::nff::LoadReport;
use crate::triangulate::ear_clip;
use srt_api::SceneSink;
use srt_core::material::Material;
use srt_core::math::{Real, Rgba, Vec2, Vec3, Vec4};
use srt_core::shape::MeshData;
use srt_core::texture::{self, Texture, Wrap};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// Options for OBJ files.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjOptions {
    /// Image size (800×600 by default).
    pub size: (u32, u32),
    /// Camera position instead of the default framing.
    pub eye: Option<Vec3>,
    /// Point looked at instead of the bounds' centre.
    pub target: Option<Vec3>,
    /// Vertical field of view in degrees (45 by default).
    pub fov: Real,
    /// Smooth the normals of faces without `vn` across edges sharper than this many degrees
    /// (`None`: smoothing groups decide, as the file says).
    pub smooth_angle: Option<Real>,
}

impl Default for ObjOptions {
    fn default() -> Self {
        Self {
            size: (800, 600),
            eye: None,
            target: None,
            fov: 45.0,
            smooth_angle: None,
        }
    }
}

/// Faces with more vertices than this are triangulated (as NFF's large polygons are).
const LARGE_FACE: usize = 16;

#[derive(Clone, Copy, Debug)]
struct Corner {
    v: usize,
    t: Option<usize>,
    n: Option<usize>,
}

struct Face {
    corners: Vec<Corner>,
    material: usize,
    smoothing: u32,
    /// The line the face starts on, for warnings.
    line: usize,
}

/// The faces of which no triangle could be made: how many, and the first in the file.
#[derive(Default)]
struct Skipped {
    count: usize,
    first: Option<usize>,
}

impl Skipped {
    fn add(&mut self, face: usize) {
        self.count += 1;
        self.first = Some(self.first.map_or(face, |f| f.min(face)));
    }
}

/// A logical line (continuations joined) with the number of its first physical line.
struct Line<'a> {
    number: usize,
    text: std::borrow::Cow<'a, str>,
}

/// The logical lines of `text`, one at a time (no table of lines is kept).
fn logical_lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    let mut physical = text.split('\n').enumerate();
    std::iter::from_fn(move || {
        let mut pending: Option<(usize, String)> = None;
        for (i, raw) in physical.by_ref() {
            let raw = raw.strip_suffix('\r').unwrap_or(raw);
            let (body, continued) = match raw.strip_suffix('\\') {
                Some(b) => (b, true),
                None => (raw, false),
            };
            match (&mut pending, continued) {
                (Some((_, acc)), true) => {
                    acc.push(' ');
                    acc.push_str(body);
                }
                (Some(_), false) => {
                    let (n, mut acc) = pending.take().expect("some");
                    acc.push(' ');
                    acc.push_str(body);
                    return Some(Line {
                        number: n,
                        text: acc.into(),
                    });
                }
                (None, true) => pending = Some((i + 1, body.to_owned())),
                (None, false) => {
                    return Some(Line {
                        number: i + 1,
                        text: raw.into(),
                    })
                }
            }
        }
        pending.map(|(n, acc)| Line {
            number: n,
            text: acc.into(),
        })
    })
}

/// Words of a line with their 1-based columns, up to a `#` comment (columns are counted as
/// the scan goes: linear in the line's length).
fn words(text: &str) -> Vec<(usize, &str)> {
    let text = text.split('#').next().unwrap_or("");
    let mut out = Vec::new();
    let mut start = None;
    for (column, (i, ch)) in text.char_indices().enumerate() {
        match (ch.is_whitespace(), start) {
            (false, None) => start = Some((i, column + 1)),
            (true, Some((s, c))) => {
                out.push((c, &text[s..i]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some((s, c)) = start {
        out.push((c, &text[s..]));
    }
    out
}

struct Ctx<'a> {
    file: &'a str,
    /// Whether the file's content may be quoted (not for a library the scene names).
    quote: bool,
}

impl Ctx<'_> {
    fn err(&self, line: &Line, column: usize, message: String) -> LoadError {
        LoadError {
            loc: FileLoc {
                file: self.file.to_owned(),
                line: line.number,
                column,
            },
            message,
            line_text: if self.quote {
                line.text.to_string()
            } else {
                String::new()
            },
        }
    }

    /// A word of the file for a message: a short excerpt, or for a foreign file only a word
    /// that looks like a keyword or a number (a secret never does), else "a word".
    fn word(&self, w: &str) -> String {
        let plain = w.len() <= 32
            && w.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"_.+-".contains(&b));
        if self.quote {
            format!("'{}'", excerpt(w))
        } else if plain {
            format!("'{w}'")
        } else {
            "a word".to_owned()
        }
    }
    fn loc(&self, line: &Line, column: usize) -> FileLoc {
        FileLoc {
            file: self.file.to_owned(),
            line: line.number,
            column,
        }
    }
}

fn numbers(
    c: &Ctx,
    line: &Line,
    w: &[(usize, &str)],
    min: usize,
    max: usize,
    what: &str,
) -> Result<Vec<Real>, LoadError> {
    let args = &w[1..];
    if args.len() < min {
        let col = w.last().map_or(1, |(c, s)| c + s.chars().count());
        return Err(c.err(
            line,
            col,
            format!("expected {min} numbers for {what}, found {}", args.len()),
        ));
    }
    args.iter()
        .take(max)
        .map(|&(col, s)| match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v as Real),
            _ => Err(c.err(
                line,
                col,
                format!("expected a number in {what}, found {}", c.word(s)),
            )),
        })
        .collect()
}

/// Appends to an array whose size comes from the file: running out of memory is an error at
/// the line, never an abort.
fn push<T>(c: &Ctx, line: &Line, v: &mut Vec<T>, x: T) -> Result<(), LoadError> {
    v.try_reserve(1).map_err(|_| {
        c.err(
            line,
            1,
            format!(
                "out of memory for {} elements of {} bytes",
                v.len() + 1,
                std::mem::size_of::<T>()
            ),
        )
    })?;
    v.push(x);
    Ok(())
}

/// Resolves a 1-based or negative OBJ index against `count` elements.
fn index(s: &str, count: usize) -> Option<usize> {
    let i: i64 = s.parse().ok()?;
    let n = count as i64;
    let r = if i > 0 {
        i - 1
    } else if i < 0 {
        n + i
    } else {
        return None;
    };
    (0..n).contains(&r).then_some(r as usize)
}

fn luminance(c: Rgba) -> Real {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// A material from an MTL file, with its texture's slot in the [`TextureCache`].
type NamedMaterial = (String, Material, Option<usize>);

/// The textures of one load: each file decoded once (by real path and wrap), within the
/// policy's per-texture limit and total budget.
struct TextureCache<'p> {
    policy: &'p FilePolicy,
    /// Texels decoded so far.
    texels: u64,
    /// Slot of each decoded file.
    by_file: HashMap<(PathBuf, bool), usize>,
    /// Decoded textures, taken when the sink makes them.
    slots: Vec<Option<Texture>>,
}

impl<'p> TextureCache<'p> {
    fn new(policy: &'p FilePolicy) -> Self {
        Self {
            policy,
            texels: 0,
            by_file: HashMap::new(),
            slots: Vec::new(),
        }
    }

    /// The slot of the texture in `path`, decoding it the first time.
    fn get(&mut self, path: &Path, wrap: Wrap) -> Result<usize, String> {
        let real = std::fs::canonicalize(path)
            .map_err(|e| format!("cannot read the texture {}: {e}", path.display()))?;
        if let Some(&slot) = self.by_file.get(&(real.clone(), wrap == Wrap::Clamp)) {
            return Ok(slot);
        }
        let texture = self.load(path, wrap)?;
        self.slots.push(Some(texture));
        self.by_file
            .insert((real, wrap == Wrap::Clamp), self.slots.len() - 1);
        Ok(self.slots.len() - 1)
    }

    /// Reads an image file as a texture (PNG or JPEG), within the policy's limit and the
    /// load's budget (both checked from the header, before decoding).
    fn load(&mut self, path: &Path, wrap: Wrap) -> Result<Texture, String> {
        let name = path.display().to_string();
        let bytes = files::read_file(path, self.policy)
            .map_err(|e| format!("cannot read the texture {name}: {}", e.reason()))?;
        let (w, h) = texture::texture_size(&bytes, &name).map_err(|e| e.0)?;
        let n = w as u64 * h as u64;
        if n > self.policy.max_texture_texels {
            return Err(format!(
                "the texture {name} is {w}x{h}, more than the limit of {} texels a texture",
                self.policy.max_texture_texels
            ));
        }
        if self.texels + n > self.policy.texture_budget_texels {
            return Err(format!(
                "the texture {name} ({w}x{h}) would take the textures past their budget of {} texels",
                self.policy.texture_budget_texels
            ));
        }
        let texture = texture::decode_texture(&bytes, &name, self.policy.max_texture_texels, wrap)
            .map_err(|e| e.0)?;
        self.texels += n;
        Ok(texture)
    }
}

/// A material being read: what `d`, `Tr` and `illum` said is applied when it ends.
struct PendingMaterial {
    name: String,
    material: Material,
    texture: Option<usize>,
    dissolve: Option<Real>,
    transparency: Option<Real>,
    illum: u32,
}

/// Parses an MTL file into named materials, with warnings. Its lines are never quoted (it is
/// a file the scene names, perhaps not an MTL file at all).
fn load_mtl(
    file: &str,
    text: &str,
    materials: &mut Vec<NamedMaterial>,
    textures: &mut TextureCache,
    warnings: &mut Vec<Warning>,
) -> Result<(), LoadError> {
    let c = Ctx { file, quote: false };
    let mut unknown = BTreeSet::new();
    let mut current: Option<PendingMaterial> = None;
    let finish = |cur: Option<PendingMaterial>, out: &mut Vec<NamedMaterial>| {
        if let Some(PendingMaterial {
            name,
            material: mut m,
            texture,
            dissolve: d,
            transparency: tr,
            illum,
        }) = cur
        {
            // d wins over Tr when both are given (tinyobjloader's rule).
            let alpha = d.or(tr.map(|t| 1.0 - t)).unwrap_or(1.0);
            m.diffuse.w = alpha.clamp(0.0, 1.0);
            let ks = luminance(m.specular).clamp(0.0, 1.0);
            match illum {
                3..=5 => m.reflectivity = ks,
                6 | 7 => {
                    m.reflectivity = ks;
                    m.transmission = 1.0 - ks;
                    m.fresnel = illum == 7;
                }
                _ => {}
            }
            out.push((name, m, texture));
        }
    };
    for line in logical_lines(text) {
        let w = words(&line.text);
        let Some(&(col, key)) = w.first() else {
            continue;
        };
        let colour = |w: &[(usize, &str)]| -> Result<Rgba, LoadError> {
            let v = numbers(&c, &line, w, 1, 3, key)?;
            let (r, g, b) = (v[0], *v.get(1).unwrap_or(&v[0]), *v.get(2).unwrap_or(&v[0]));
            Ok(Rgba::new(r, g, b, 1.0))
        };
        if key == "newmtl" {
            finish(current.take(), materials);
            let name = w.get(1).map(|x| x.1).ok_or_else(|| {
                c.err(&line, col, "expected a material name after 'newmtl'".into())
            })?;
            // An MTL material starts from OBJ's defaults: Kd 0.8 grey as GL's, ambient 0.2.
            current = Some(PendingMaterial {
                name: name.to_owned(),
                material: Material::default(),
                texture: None,
                dissolve: None,
                transparency: None,
                illum: 2,
            });
            continue;
        }
        let Some(PendingMaterial {
            material: m,
            texture,
            dissolve: d,
            transparency: tr,
            illum,
            ..
        }) = current.as_mut()
        else {
            return Err(c.err(
                &line,
                col,
                format!(
                    "expected 'newmtl' first, found {}: this does not look like an MTL library",
                    c.word(key)
                ),
            ));
        };
        match key {
            "Ka" => m.ambient = colour(&w)?,
            "Kd" => m.diffuse = colour(&w)?.truncate().extend(m.diffuse.w),
            "Ks" => m.specular = colour(&w)?,
            "Ke" => m.emission = colour(&w)?,
            "Ns" => m.shininess = numbers(&c, &line, &w, 1, 1, "Ns")?[0].max(0.0),
            "Tf" => m.filter = colour(&w)?.truncate().max(Vec3::ZERO),
            "Ni" => {
                let v = numbers(&c, &line, &w, 1, 1, "Ni")?[0];
                m.refraction_index = if v > 0.0 { v } else { 1.0 };
            }
            "d" => {
                let args: Vec<(usize, &str)> =
                    w.iter().copied().filter(|x| x.1 != "-halo").collect();
                *d = Some(numbers(&c, &line, &args, 1, 1, "d")?[0]);
            }
            "Tr" => *tr = Some(numbers(&c, &line, &w, 1, 1, "Tr")?[0]),
            "illum" => {
                let (col, s) = *w.get(1).ok_or_else(|| {
                    c.err(
                        &line,
                        col,
                        "expected an illumination model after 'illum'".into(),
                    )
                })?;
                *illum = s.parse().map_err(|_| {
                    c.err(
                        &line,
                        col,
                        format!("expected a whole number after 'illum', found {}", c.word(s)),
                    )
                })?;
            }
            "map_Kd" => {
                // Options (-s, -o, -clamp …) are not read: the file is the last word.
                let Some(&(tcol, name)) = w.last().filter(|x| x.0 != col) else {
                    return Err(c.err(&line, col, "expected a texture file after 'map_Kd'".into()));
                };
                let clamp = w.windows(2).any(|p| p[0].1 == "-clamp" && p[1].1 == "on");
                let tex_path = Path::new(file)
                    .parent()
                    .unwrap_or(Path::new("."))
                    .join(name);
                match textures.get(&tex_path, if clamp { Wrap::Clamp } else { Wrap::Repeat }) {
                    Ok(t) => *texture = Some(t),
                    Err(e) => warnings.push(Warning {
                        loc: c.loc(&line, tcol),
                        message: format!("{e}; the flat Kd colour is used"),
                    }),
                }
            }
            other => {
                if unknown.insert(other.to_owned()) {
                    warnings.push(Warning {
                        loc: c.loc(&line, col),
                        message: format!(
                            "MTL statement {} is not used (and any more like it)",
                            c.word(other)
                        ),
                    });
                }
            }
        }
    }
    finish(current.take(), materials);
    Ok(())
}

/// Loads OBJ `text` from `path` (for `mtllib` lookups and messages) into `sink`: size, lens,
/// camera, a light, then the faces. The scene is left open for the caller to end. Files it
/// names are read with [`FilePolicy::default`] (no sandbox).
///
/// # Errors
/// A [`LoadError`] at `file:line:col` saying what was expected: a malformed statement or
/// number, an index out of range, more vertices or faces than the limits allow, an MTL file
/// that is read but is not text or does not parse, or a call the sink refused (its
/// `ApiError`). An MTL file or texture that cannot be read, degenerate faces and unknown
/// statements are warnings in the report, not errors.
pub fn load_obj(
    path: &Path,
    text: &str,
    options: ObjOptions,
    sink: &mut dyn SceneSink,
) -> Result<LoadReport, LoadError> {
    load_obj_with(path, text, options, &FilePolicy::default(), sink)
}

/// [`load_obj`], reading the files the OBJ names (MTL libraries, textures) by `policy`.
///
/// # Errors
/// As [`load_obj`]. A file the OBJ names that `policy` refuses (outside the sandbox, not a
/// regular file, too large) is a warning naming it, as an unreadable one is.
pub fn load_obj_with(
    path: &Path,
    text: &str,
    options: ObjOptions,
    policy: &FilePolicy,
    sink: &mut dyn SceneSink,
) -> Result<LoadReport, LoadError> {
    let file = path.display().to_string();
    let c = Ctx {
        file: &file,
        quote: true,
    };
    let mut textures = TextureCache::new(policy);
    let mut report = LoadReport {
        size: options.size,
        ..LoadReport::default()
    };
    let (mut positions, mut uvs, mut normals) =
        (Vec::<Vec3>::new(), Vec::<Vec2>::new(), Vec::<Vec3>::new());
    let mut faces: Vec<Face> = Vec::new();
    let mut materials: Vec<NamedMaterial> = vec![("(default)".into(), Material::default(), None)];
    let mut by_name: HashMap<String, usize> = HashMap::new();
    let mut current_material = 0;
    let mut smoothing = 0u32;
    let mut unknown = BTreeSet::new();
    let mut missing_materials = BTreeSet::new();
    for line in logical_lines(text) {
        let w = words(&line.text);
        let Some(&(col, key)) = w.first() else {
            continue;
        };
        match key {
            "v" => {
                let v = numbers(&c, &line, &w, 3, 3, "a vertex (v x y z)")?;
                push(&c, &line, &mut positions, Vec3::new(v[0], v[1], v[2]))?;
            }
            "vt" => {
                let v = numbers(&c, &line, &w, 1, 2, "a texture coordinate (vt u v)")?;
                push(
                    &c,
                    &line,
                    &mut uvs,
                    Vec2::new(v[0], *v.get(1).unwrap_or(&0.0)),
                )?;
            }
            "vn" => {
                let v = numbers(&c, &line, &w, 3, 3, "a normal (vn x y z)")?;
                push(&c, &line, &mut normals, Vec3::new(v[0], v[1], v[2]))?;
            }
            "f" => {
                if w.len() < 4 {
                    let end = w.last().map_or(1, |(c, s)| c + s.chars().count());
                    return Err(c.err(
                        &line,
                        end,
                        format!("a face needs at least 3 vertices, found {}", w.len() - 1),
                    ));
                }
                let mut corners = Vec::with_capacity(w.len() - 1);
                for &(col, s) in &w[1..] {
                    let mut parts = s.split('/');
                    let bad = |what: &str| {
                        c.err(
                            &line,
                            col,
                            format!("expected {what} in the face vertex '{s}'"),
                        )
                    };
                    let v =
                        index(parts.next().unwrap_or(""), positions.len()).ok_or_else(|| {
                            bad(&format!(
                                "a vertex index from 1 to {} (or -1 to -{0})",
                                positions.len()
                            ))
                        })?;
                    let t = match parts.next() {
                        None | Some("") => None,
                        Some(x) => Some(index(x, uvs.len()).ok_or_else(|| {
                            bad(&format!("a texture index from 1 to {}", uvs.len()))
                        })?),
                    };
                    let n = match parts.next() {
                        None | Some("") => None,
                        Some(x) => Some(index(x, normals.len()).ok_or_else(|| {
                            bad(&format!("a normal index from 1 to {}", normals.len()))
                        })?),
                    };
                    if parts.next().is_some() {
                        return Err(bad("at most three indices (v/t/n)"));
                    }
                    corners.push(Corner { v, t, n });
                }
                let face = Face {
                    corners,
                    material: current_material,
                    smoothing,
                    line: line.number,
                };
                push(&c, &line, &mut faces, face)?;
            }
            "s" => {
                smoothing = match w.get(1).map(|x| x.1) {
                    Some("off") | Some("0") | None => 0,
                    Some(x) => x.parse().map_err(|_| {
                        c.err(
                            &line,
                            w[1].0,
                            format!("expected a smoothing group number or 'off', found '{x}'"),
                        )
                    })?,
                };
            }
            "mtllib" => {
                for &(col, name) in &w[1..] {
                    let mtl_path = path.parent().unwrap_or(Path::new(".")).join(name);
                    match files::read_file(&mtl_path, policy) {
                        Ok(bytes) => {
                            let before = materials.len();
                            let mtl_file = mtl_path.display().to_string();
                            let mtl = files::decode_text(&mtl_file, &bytes, false)?;
                            load_mtl(
                                &mtl_file,
                                &mtl,
                                &mut materials,
                                &mut textures,
                                &mut report.warnings,
                            )?;
                            for (k, (name, _, _)) in materials.iter().enumerate().skip(before) {
                                by_name.insert(name.clone(), k);
                            }
                        }
                        Err(e) => report.warnings.push(Warning {
                            loc: c.loc(&line, col),
                            message: format!(
                                "cannot read the material library {}: {}; flat colours are used",
                                mtl_path.display(),
                                e.reason()
                            ),
                        }),
                    }
                }
            }
            "usemtl" => {
                let name = w.get(1).map_or("", |x| x.1);
                current_material = match by_name.get(name) {
                    Some(&k) => k,
                    None => {
                        if missing_materials.insert(name.to_owned()) {
                            report.warnings.push(Warning {
                                loc: c.loc(&line, col),
                                message: format!(
                                    "material '{name}' is not defined; the default is used"
                                ),
                            });
                        }
                        0
                    }
                };
            }
            "o" | "g" => {}
            other => {
                if unknown.insert(other.to_owned()) {
                    report.warnings.push(Warning {
                        loc: c.loc(&line, col),
                        message: format!(
                            "unknown statement '{other}' skipped (and any more like it)"
                        ),
                    });
                }
            }
        }
    }

    // Normals for faces without them: per smoothing group, area-weighted, shared by position.
    let face_normal = |f: &Face| {
        let mut n = Vec3::ZERO;
        let k = f.corners.len();
        for i in 0..k {
            let (a, b) = (
                positions[f.corners[i].v],
                positions[f.corners[(i + 1) % k].v],
            );
            n += a.cross(b);
        }
        n
    };
    let mut smooth: HashMap<(u32, usize), Vec3> = HashMap::new();
    for f in faces
        .iter()
        .filter(|f| f.smoothing != 0 && f.corners.iter().any(|c| c.n.is_none()))
    {
        let n = face_normal(f);
        for corner in &f.corners {
            *smooth.entry((f.smoothing, corner.v)).or_insert(Vec3::ZERO) += n;
        }
    }

    // With `smooth_angle`: the faces without normals around each vertex, with their normals.
    let cos_limit = options
        .smooth_angle
        .map(|a| a.clamp(0.0, 180.0).to_radians().cos());
    // Vertices are matched by position, not index, so that patches whose seams repeat a
    // vertex (the Utah teapot's) are smoothed across.
    let key = |v: usize| {
        let p = positions[v];
        [
            p.x.to_bits() as u64,
            p.y.to_bits() as u64,
            p.z.to_bits() as u64,
        ]
    };
    let mut around: HashMap<[u64; 3], Vec<Vec3>> = HashMap::new();
    if cos_limit.is_some() {
        for f in faces
            .iter()
            .filter(|f| f.corners.iter().any(|c| c.n.is_none()))
        {
            let n = face_normal(f);
            for corner in &f.corners {
                around.entry(key(corner.v)).or_default().push(n);
            }
        }
    }
    let by_angle = |own: Vec3, v: usize| -> Vec3 {
        let (unit, cos_limit) = (own.normalize_or_zero(), cos_limit.unwrap_or(1.0));
        around[&key(v)]
            .iter()
            .filter(|n| n.normalize_or_zero().dot(unit) >= cos_limit - 1e-9)
            .sum()
    };

    // Lens, camera and light.
    let bounds = srt_core::math::Aabb::from_points(positions.iter().copied());
    let centre = if positions.is_empty() {
        Vec3::ZERO
    } else {
        bounds.center()
    };
    let radius = if positions.is_empty() {
        1.0
    } else {
        (bounds.extent().length() * 0.5).max(1e-6)
    };
    let api = |e: srt_api::ApiError| LoadError::refused(&file, "setup", e);
    let (w, h) = options.size;
    if !(options.fov > 0.0 && options.fov < 180.0) {
        return Err(LoadError::refused(
            &file,
            &format!("field of view {}°", options.fov),
            srt_api::ApiError::InvalidValue,
        ));
    }
    sink.set_size(w, h)
        .map_err(|e| LoadError::refused(&file, &format!("image size {w}x{h}"), e))?;
    let aspect = w as Real / h as Real;
    let target = options.target.unwrap_or(centre);
    // Frame the vertices: the nearest distance along the default direction at which every
    // vertex is inside both fields of view, less a 5 % margin.
    let back = Vec3::new(0.0, 0.35, 1.0).normalize();
    let right = (-back).cross(Vec3::Y).normalize();
    let up = right.cross(-back);
    let tan_v = (options.fov.to_radians() * 0.5).tan() * 0.95;
    let tan_h = tan_v * aspect;
    let (mut distance, mut nearest) = (0.0 as Real, Real::INFINITY);
    for p in &positions {
        let q = *p - centre;
        let z = q.dot(back);
        let need = (q.dot(right).abs() / tan_h).max(q.dot(up).abs() / tan_v);
        distance = distance.max(z + need.max(radius * 1e-3));
    }
    if positions.is_empty() {
        distance = radius / tan_v.min(tan_h);
    }
    for p in &positions {
        nearest = nearest.min(distance - (*p - centre).dot(back));
    }
    let eye = options.eye.unwrap_or(centre + back * distance);
    let near = match options.eye {
        Some(_) => radius * 1e-3,
        None => (nearest * 0.5).max(radius * 1e-4),
    };
    sink.perspective(options.fov, aspect, near).map_err(api)?;
    sink.look_at(eye, target, Vec3::Y).map_err(|e| {
        LoadError::refused(
            &file,
            "camera (the eye equals the target, or looks straight along +y, the up direction)",
            e,
        )
    })?;
    sink.clear_color(Rgba::new(0.08, 0.08, 0.1, 1.0))
        .map_err(api)?;
    sink.light_model_ambient(Rgba::new(0.2, 0.2, 0.2, 1.0))
        .map_err(api)?;
    sink.begin_scene().map_err(api)?;
    sink.light_index(0).map_err(api)?;
    sink.enable_light(0, true).map_err(api)?;
    // A headlight: a point light a little above and left of the eye, so that whatever the
    // camera sees is lit (a directional light is shut out by a box's walls).
    let view = target - eye;
    let side = view.cross(Vec3::Y).normalize_or(Vec3::X);
    let lift = side.cross(view).normalize_or(Vec3::Y);
    let light = eye + (lift * 0.25 - side * 0.15) * view.length();
    sink.light_position(Vec4::from((light, 1.0))).map_err(api)?;
    report.lights = 1;

    let mut current = usize::MAX;
    let mut texture_ids: HashMap<usize, u32> = HashMap::new();
    let mut slots = textures.slots;
    let mut skipped = Skipped::default();
    // Triangles go into a mesh until the material or the attributes change (or a polygon
    // comes), so the shapes are made in the order of the faces.
    let mut mesh = PendingMesh::default();
    for (face, f) in faces.iter().enumerate() {
        let own = face_normal(f);
        let corner_normal = |k: &Corner| -> Option<Vec3> {
            k.n.map(|i| normals[i]).or_else(|| {
                let n = match cos_limit {
                    Some(_) => by_angle(own, k.v),
                    None if f.smoothing != 0 => smooth[&(f.smoothing, k.v)],
                    None => Vec3::ZERO,
                };
                (n != Vec3::ZERO).then_some(n)
            })
        };
        let has_normals = f.corners.iter().all(|k| corner_normal(k).is_some());
        let has_uvs = f.corners.iter().all(|k| k.t.is_some());
        let key = (f.material, has_normals, has_uvs);
        if mesh.key != Some(key) {
            mesh.flush(sink, &mut report.shapes, &mut skipped);
            mesh.key = Some(key);
        }
        if f.material != current {
            current = f.material;
            let mut m = materials[current].1;
            if let Some(slot) = materials[current].2 {
                if let Some(t) = slots[slot].take() {
                    texture_ids.insert(slot, sink.create_texture(t).map_err(api)?);
                }
                m.texture = texture_ids.get(&slot).copied();
            }
            sink.set_material(m).map_err(api)?;
        }
        let pts: Vec<Vec3> = f.corners.iter().map(|k| positions[k.v]).collect();
        if pts.len() > 3 && pts.len() <= LARGE_FACE && !has_normals && !has_uvs {
            mesh.flush(sink, &mut report.shapes, &mut skipped);
            if sink.create_polygon(&pts).is_ok() {
                report.shapes += 1;
                continue;
            }
        }
        let tris = if pts.len() == 3 {
            vec![[0, 1, 2]]
        } else {
            ear_clip(&pts)
        };
        if tris.is_empty() {
            skipped.add(face);
        }
        for t in tris {
            let corners = t.map(|i| {
                let k = &f.corners[i];
                let n = if has_normals { corner_normal(k) } else { None };
                let uv = if has_uvs { k.t } else { None };
                mesh.vertex(k.v, uv, n, &positions, &uvs)
            });
            mesh.data.triangles.push(corners);
            mesh.faces.push(face);
        }
    }
    mesh.flush(sink, &mut report.shapes, &mut skipped);
    if let Some(first) = skipped.first {
        let count = skipped.count;
        let others = match count - 1 {
            0 => String::new(),
            1 => " (and 1 more face)".to_owned(),
            n => format!(" (and {n} more faces)"),
        };
        report.warnings.push(Warning {
            loc: FileLoc {
                file: file.clone(),
                line: faces[first].line,
                column: 1,
            },
            message: format!(
                "degenerate face skipped{others}: zero area (repeated or collinear vertices)"
            ),
        });
    }
    Ok(report)
}

/// The mesh being filled: its vertices (one per distinct position, uv and normal), its
/// triangles and the face each came from.
#[derive(Default)]
struct PendingMesh {
    /// (material, normals, uvs) of the faces in it.
    key: Option<(usize, bool, bool)>,
    data: MeshData,
    faces: Vec<usize>,
    vertices: HashMap<VertexKey, u32>,
}

/// A mesh vertex: position index, uv index, normal bits.
type VertexKey = (usize, Option<usize>, Option<[u64; 3]>);

impl PendingMesh {
    /// The index of the vertex with this position, uv index and normal, added if new.
    fn vertex(
        &mut self,
        v: usize,
        t: Option<usize>,
        n: Option<Vec3>,
        positions: &[Vec3],
        uvs: &[Vec2],
    ) -> u32 {
        let bits = n.map(|n| [n.x, n.y, n.z].map(|c| c.to_bits() as u64));
        let d = &mut self.data;
        *self.vertices.entry((v, t, bits)).or_insert_with(|| {
            d.positions.push(positions[v]);
            if let Some(n) = n {
                d.normals.get_or_insert_with(Vec::new).push(n);
            }
            if let Some(t) = t {
                d.uvs.get_or_insert_with(Vec::new).push(uvs[t]);
            }
            (d.positions.len() - 1) as u32
        })
    }

    /// Makes the mesh (if it has triangles) and starts an empty one. Counts the triangles
    /// made and the faces of which none was.
    fn flush(&mut self, sink: &mut dyn SceneSink, made: &mut usize, skipped: &mut Skipped) {
        let pending = std::mem::take(self);
        if pending.data.triangles.is_empty() {
            return;
        }
        let n = pending.data.triangles.len();
        let dropped = sink
            .create_mesh(&pending.data)
            .unwrap_or_else(|_| (0..n).collect());
        *made += n - dropped.len();
        // A face is skipped when all its triangles were dropped.
        let mut left: HashMap<usize, usize> = HashMap::new();
        for &f in &pending.faces {
            *left.entry(f).or_default() += 1;
        }
        for k in dropped {
            let f = pending.faces[k];
            let c = left.entry(f).or_default();
            *c -= 1;
            if *c == 0 {
                skipped.add(f);
            }
        }
    }
}
