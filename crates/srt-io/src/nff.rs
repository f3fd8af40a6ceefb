//! NFF, the Neutral File Format of Eric Haines' Standard Procedural Databases (SPD.md §4.6).
//!
//! Every entity is read: `v` (from, at, up, angle, hither, resolution), `b`, `l` with its
//! optional colour, `f`, `c`, `s`, `p` (any size, concave too), `pp` (with vertex normals),
//! and `#` comments. Statements may span lines; tokens are read in order.
//!
//! Choices where the format leaves one (each is what the SPD readme intends or suggests):
//! - Light intensity is `sqrt(n) / (2 n)` for `n` lights (times the light's colour if given);
//!   every object gets the same amount as ambient (`Ka = intensity · colour`, with the scene
//!   ambient 1), so there is always an ambient term.
//! - `f r g b Kd Ks Shine T ior`: diffuse `Kd·rgb`, specular `Ks` (white), reflectivity `Ks`
//!   (Ks is both highlight and reflection weight), transmission `T`, index `ior`, shininess
//!   `min(Shine, 128)` (GL's limit; SPD's 100000 means "no highlight").
//! - The view angle is measured between the centres of the top and bottom pixel rows (the SPD
//!   readme), so the lens's edge-to-edge angle is a little wider; screen right is view × up.
//! - The recursion depth is 5 (the SPD's), `hither` is the near plane.
//! - Surfaces are shaded from both sides (SRT always faces the normal to the viewer).
//! - A `p` polygon of more than 16 vertices (the gears' 144-vertex faces), or one that is not
//!   planar within SRT's tolerance, is triangulated by ear clipping (faster to trace);
//!   `pp` polygons of more than three vertices become a fan of smooth triangles.
//! - Degenerate entities (zero radius, zero-area polygons) are skipped with a warning.
//! - The other format called NFF (Sense8's WorldToolKit format, which starts with `nff`) is
//!   recognised and refused by name.

use crate::error::{LoadError, Warning};
use crate::tokens::{Token, Tokens};
use crate::triangulate::ear_clip;
use srt_api::{ApiError, SceneSink, MAX_LIGHTS};
use srt_core::material::Material;
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::shape::TriangleAttributes;
use std::collections::BTreeSet;

/// Options a caller may impose on a scene file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NffOptions {
    /// Image size instead of the file's `resolution`.
    pub size: Option<(u32, u32)>,
}

/// What a successful load made.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadReport {
    /// Things skipped or chosen, one per kind for unknown statements.
    pub warnings: Vec<Warning>,
    /// Shapes created.
    pub shapes: usize,
    /// Lights created.
    pub lights: usize,
    /// The image size the file asks for (or the override).
    pub size: (u32, u32),
}

/// The largest vertex count a `p` or `pp` may claim (a guard against absurd counts; the
/// vertices must still be there).
const MAX_VERTICES: usize = 1 << 24;

/// Polygons with more vertices than this are ear clipped into triangles when loaded.
const LARGE_POLYGON: usize = 16;

struct View {
    from: Vec3,
    at: Vec3,
    up: Vec3,
    angle: Real,
    hither: Real,
    resolution: (u32, u32),
}

enum Entity<'a> {
    Fill(Material),
    Sphere(Token<'a>, Vec3, Real),
    Cone(Token<'a>, Vec3, Real, Vec3, Real),
    Polygon(Token<'a>, Vec<Vec3>),
    Patch(Token<'a>, Vec<Vec3>, Vec<Vec3>),
}

fn v3(t: &mut Tokens, what: &str) -> Result<Vec3, LoadError> {
    Ok(Vec3::new(
        t.number(&format!("{what} x"))? as Real,
        t.number(&format!("{what} y"))? as Real,
        t.number(&format!("{what} z"))? as Real,
    ))
}

fn real(t: &mut Tokens, what: &str) -> Result<Real, LoadError> {
    Ok(t.number(what)? as Real)
}

/// Loads NFF `text` (named `file` in messages) into `sink`: sets the size, lens, camera,
/// background and depth, begins the scene and makes the lights and shapes. The scene is left
/// open: the caller ends it (and so decides when the BVH is built).
pub fn load_nff(
    file: &str,
    text: &str,
    options: NffOptions,
    sink: &mut dyn SceneSink,
) -> Result<LoadReport, LoadError> {
    let mut t = Tokens::new(file, text);
    let mut report = LoadReport::default();
    let mut view: Option<View> = None;
    let mut background = Rgba::new(0.0, 0.0, 0.0, 1.0);
    let mut lights: Vec<(Token, Vec4, Option<Vec3>)> = Vec::new();
    let mut entities: Vec<Entity> = Vec::new();
    let mut unknown = BTreeSet::new();
    if let Some(first) = t.peek() {
        if first.text.eq_ignore_ascii_case("nff") {
            return Err(t.error_at(
                &first,
                "this is Sense8's NFF (WorldToolKit), a different format of the same name; SRT reads Eric Haines' NFF (the SPD's)".into(),
            ));
        }
    }
    while let Some(tok) = t.next() {
        match tok.text {
            "v" => {
                t.keyword("from", "in the view ('v')")?;
                let from = v3(&mut t, "the eye (from)")?;
                t.keyword("at", "in the view ('v')")?;
                let at = v3(&mut t, "the target (at)")?;
                t.keyword("up", "in the view ('v')")?;
                let up = v3(&mut t, "the up vector")?;
                let a = t.keyword("angle", "in the view ('v')")?;
                let angle = real(&mut t, "the view angle in degrees")?;
                if !(angle > 0.0 && angle < 180.0) {
                    return Err(t.error_at(
                        &a,
                        format!("the view angle must be between 0 and 180 degrees, not {angle}"),
                    ));
                }
                let h = t.keyword("hither", "in the view ('v')")?;
                let hither = real(&mut t, "the hither (near) distance")?;
                if !(hither > 0.0) {
                    return Err(t.error_at(&h, format!("hither must be positive, not {hither}")));
                }
                t.keyword("resolution", "in the view ('v')")?;
                let w = t.count("the horizontal resolution", 1 << 15)?;
                let hres = t.count("the vertical resolution", 1 << 15)?;
                if w == 0 || hres == 0 || w * hres > 1 << 28 {
                    return Err(t.error_at(&tok, format!("the resolution {w}x{hres} is out of range (not zero, at most 2^28 pixels)")));
                }
                view = Some(View {
                    from,
                    at,
                    up,
                    angle,
                    hither,
                    resolution: (w as u32, hres as u32),
                });
            }
            "b" => {
                let c = v3(&mut t, "the background colour")?;
                background = c.extend(1.0);
            }
            "l" => {
                let p = v3(&mut t, "the light position")?;
                // An optional colour: three more numbers on the same line.
                let colour = match t.peek() {
                    Some(n) if n.line == tok.line && n.text.parse::<f64>().is_ok() => {
                        Some(v3(&mut t, "the light colour")?)
                    }
                    _ => None,
                };
                lights.push((tok, p.extend(1.0), colour));
            }
            "f" => {
                let rgb = v3(&mut t, "the fill colour (r g b)")?;
                let kd = real(&mut t, "Kd (diffuse weight)")?;
                let ks = real(&mut t, "Ks (specular and reflection weight)")?;
                let shine = real(&mut t, "the Phong exponent (Shine)")?;
                let tr = real(&mut t, "T (transmittance)")?;
                let ior = real(&mut t, "the index of refraction")?;
                // SPD writes ior 0 for opaque surfaces, where it does not matter.
                if ior <= 0.0 && tr > 0.0 {
                    return Err(t.error_at(&tok, format!("a transmitting surface needs a positive index of refraction, not {ior}")));
                }
                let ior = if ior > 0.0 { ior } else { 1.0 };
                let m = Material {
                    diffuse: (rgb * kd).extend(1.0),
                    specular: Vec3::splat(ks).extend(1.0),
                    shininess: shine.clamp(0.0, 128.0),
                    reflectivity: ks.max(0.0),
                    transmission: tr.max(0.0),
                    refraction_index: ior,
                    ambient: rgb.extend(1.0), // scaled by the light intensity below
                    ..Material::default()
                };
                entities.push(Entity::Fill(m));
            }
            "s" => {
                let c = v3(&mut t, "the sphere centre")?;
                let r = real(&mut t, "the sphere radius")?;
                entities.push(Entity::Sphere(tok, c, r));
            }
            "c" => {
                let base = v3(&mut t, "the cone base centre")?;
                let br = real(&mut t, "the cone base radius")?;
                let apex = v3(&mut t, "the cone apex centre")?;
                let ar = real(&mut t, "the cone apex radius")?;
                entities.push(Entity::Cone(tok, base, br, apex, ar));
            }
            "p" => {
                let n = t.count("the polygon's vertex count", MAX_VERTICES)?;
                let mut vs = Vec::new();
                for _ in 0..n {
                    vs.push(v3(&mut t, "a polygon vertex")?);
                }
                entities.push(Entity::Polygon(tok, vs));
            }
            "pp" => {
                let n = t.count("the patch's vertex count", MAX_VERTICES)?;
                let (mut vs, mut ns) = (Vec::new(), Vec::new());
                for _ in 0..n {
                    vs.push(v3(&mut t, "a patch vertex")?);
                    ns.push(v3(&mut t, "a patch vertex normal")?);
                }
                entities.push(Entity::Patch(tok, vs, ns));
            }
            other => {
                if unknown.insert(other.to_owned()) {
                    report.warnings.push(Warning {
                        loc: t.loc(&tok),
                        message: format!(
                            "unknown statement '{other}' skipped (and any more like it)"
                        ),
                    });
                }
                t.skip_line(tok.line);
            }
        }
    }
    let Some(view) = view else {
        return Err(
            t.error_at_end("no view ('v') in the file: NFF needs one before the objects".into())
        );
    };
    if lights.len() > MAX_LIGHTS {
        let extra = &lights[MAX_LIGHTS].0;
        return Err(t.error_at(extra, format!("too many lights: SRT has {MAX_LIGHTS}")));
    }

    // Drive the sink: size, lens, camera, then the scene.
    let size = options.size.unwrap_or(view.resolution);
    report.size = size;
    let api = |e: ApiError| LoadError::refused(file, "setup", e);
    sink.set_size(size.0, size.1).map_err(api)?;
    let rows = size.1 as Real;
    let half =
        (view.angle.to_radians() * 0.5).tan() * if rows > 1.0 { rows / (rows - 1.0) } else { 1.0 };
    let fovy = 2.0 * half.atan().to_degrees();
    sink.perspective(fovy, size.0 as Real / size.1 as Real, view.hither)
        .map_err(api)?;
    sink.look_at(view.from, view.at, view.up).map_err(|_| {
        LoadError { loc: crate::error::FileLoc { file: file.into(), line: 1, column: 1 }, message: "the view is degenerate: 'from' equals 'at' or 'up' is parallel to the view direction".into(), line_text: String::new() }
    })?;
    sink.clear_color(background).map_err(api)?;
    sink.light_model_ambient(Rgba::ONE).map_err(api)?;
    sink.max_depth(5).map_err(api)?;
    sink.begin_scene().map_err(api)?;
    let n = lights.len().max(1) as Real;
    let intensity = n.sqrt() / (2.0 * n);
    for i in 0..MAX_LIGHTS.min(lights.len().max(1)) {
        sink.enable_light(i, i < lights.len()).map_err(api)?;
    }
    for (i, (_, p, colour)) in lights.iter().enumerate() {
        let c = (colour.unwrap_or(Vec3::ONE) * intensity).extend(1.0);
        sink.light_index(i).map_err(api)?;
        sink.light_ambient(Rgba::new(0.0, 0.0, 0.0, 1.0))
            .map_err(api)?;
        sink.light_diffuse(c).map_err(api)?;
        sink.light_specular(c).map_err(api)?;
        sink.light_position(*p).map_err(api)?;
    }
    report.lights = lights.len();
    let skipped = |t: &Tokens, tok: &Token, what: &str, report: &mut LoadReport| {
        report.warnings.push(Warning {
            loc: t.loc(tok),
            message: format!("degenerate {what} skipped"),
        });
    };
    for e in &entities {
        match e {
            Entity::Fill(m) => {
                let mut m = *m;
                m.ambient = (m.ambient.truncate() * intensity).extend(1.0);
                sink.set_material(m).map_err(api)?;
            }
            Entity::Sphere(tok, c, r) => match sink.create_sphere(*c, *r) {
                Ok(()) => report.shapes += 1,
                Err(_) => skipped(&t, tok, "sphere", &mut report),
            },
            Entity::Cone(tok, b, br, a, ar) => match sink.create_cone(*b, *br, *a, *ar) {
                Ok(()) => report.shapes += 1,
                Err(_) => skipped(&t, tok, "cone", &mut report),
            },
            Entity::Polygon(tok, vs) => {
                // Large polygons become triangles: a ray then tests a few triangles found by
                // the BVH instead of every vertex of the face.
                if vs.len() <= LARGE_POLYGON && sink.create_polygon(vs).is_ok() {
                    report.shapes += 1;
                } else {
                    // Not planar enough (or degenerate): triangles from ear clipping.
                    let tris = ear_clip(vs);
                    let made = tris
                        .iter()
                        .filter(|tri| {
                            sink.create_triangle(tri.map(|i| vs[i]), TriangleAttributes::default())
                                .is_ok()
                        })
                        .count();
                    if made == 0 {
                        skipped(&t, tok, "polygon", &mut report);
                    }
                    report.shapes += made;
                }
            }
            Entity::Patch(tok, vs, ns) => {
                let mut made = 0;
                for k in 1..vs.len().saturating_sub(1) {
                    let idx = [0, k, k + 1];
                    let attributes = TriangleAttributes {
                        normals: Some(idx.map(|i| ns[i])),
                        uvs: None,
                    };
                    let ok = sink
                        .create_triangle(idx.map(|i| vs[i]), attributes.clone())
                        .is_ok()
                        || sink
                            .create_triangle(idx.map(|i| vs[i]), TriangleAttributes::default())
                            .is_ok();
                    made += usize::from(ok);
                }
                if made == 0 {
                    skipped(&t, tok, "patch", &mut report);
                }
                report.shapes += made;
            }
        }
    }
    Ok(report)
}
