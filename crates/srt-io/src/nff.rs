//! NFF, the Neutral File Format of Eric Haines' Standard Procedural Databases (SPEC.md §4.6).
//!
//! Every entity is read: `v` (from, at, up, angle, hither, resolution), `b`, `l` with its
//! optional colour, `f`, `c`, `s`, `p` (any size, concave too), `pp` (with vertex normals),
//! and `#` comments. Statements may span lines; tokens are read in order.
//!
//! **SRT renders an SPD scene as the SPD's reference images show it.** NFF.TXT says what the
//! numbers are but leaves the lighting to the renderer; the reference images were made by
//! POV-Ray from the POV-Ray files the SPD generators write for the same scenes, so what the
//! generators' POV writer makes of each NFF value is the rule here (the SPD's POV output shows
//! it). Rule by rule, with where it comes from:
//!
//! - **Lights** (`l x y z [r g b]`): each has intensity `1/sqrt(n)` for `n` lights, times its
//!   colour when one is given, and no ambient part. The POV writer gives every light that
//!   colour (0.57735 for three lights). The SPD readme's suggestion of `sqrt(n)/(2n)` is not
//!   what the reference images show, and NFF itself has no intensity.
//! - **No ambient:** the scene ambient is 0. NFF has no ambient value, and the POV output
//!   says `ambient 0` for every material of the five SPD scenes but one (the balls floor's
//!   0.2, which NFF cannot carry).
//! - **`f r g b Kd Ks Shine T ior`**, as the POV writer maps it:
//!   - diffuse `Kd · rgb · (N·L)` (POV's `diffuse Kd` on the pigment `rgb`), scaled by
//!     `1 − T` as every transmitting SRT surface is;
//!   - highlight `Ks · (R·L)^Shine` in white: Phong's, with the light mirrored about the
//!     normal against the view direction, not GL's half vector (POV's `phong Ks phong_size
//!     Shine`; the gears floor and mount's glass have another highlight weight in the POV
//!     output, 0.3 and 0.4 against Ks 0.6 and 0.1, which NFF cannot carry). It is not scaled
//!     by `1 − T`. Shine is used as given, without GL's limit of 128: the SPD's generators
//!     derive it from a highlight half-angle and write 100000 for "no highlight";
//!   - reflection weight `Ks`, with no Fresnel term (POV's `reflection Ks`; NFF.TXT's Ks is
//!     also Whitted's reflection coefficient);
//!   - transmission `T` through the filter colour `rgb`: the refracted ray is weighted
//!     `T · rgb`, and a shadow ray is multiplied by `T · rgb` at each crossing (POV's
//!     `filter T` on the pigment with `refraction 1`), with index `ior` (the SPD writes ior 0
//!     on opaque surfaces, where it does not matter).
//! - **Background** `b`: the colour as written, with linear output (no gamma), as the
//!   reference images have it. **Depth 5**: POV-Ray's default trace level, which the
//!   references were made with.
//! - **The view angle spans the image from edge to edge** (of the rows; the columns follow the
//!   aspect of the resolution): the POV writer's camera is built that way and the reference
//!   images agree. NFF.TXT's words measure it between the centres of the top and bottom pixel
//!   rows instead; that is only a 0.2 % zoom at 512 rows, but it shifts every pixel of a fine
//!   scene such as balls against its reference. Screen right is view × up (as POV-Ray, and the
//!   references, have it).
//! - **`hither`** is the near clipping distance. `hither 0` or a negative one, which SPD
//!   generators and exporters write, means no near clipping: SRT then starts camera rays a
//!   negligible distance from the eye (6e-6 of the eye–target distance; 5e-3 with the
//!   `single` feature), which is also the least hither it uses.
//! - **Any number of lights:** they are added with [`SceneSink::add_light`], not as GL's
//!   numbered lights, so [`MAX_LIGHTS`] does not limit a file.
//! - Surfaces are shaded from both sides (SRT always faces the normal to the viewer).
//! - A `p` polygon of three vertices is made a triangle ([`SceneSink::create_triangle`]: the
//!   watertight test the meshes use, cheaper than the polygon's; mount and tetra are all
//!   triangles), or a polygon when the triangle test refuses it, so that a degenerate one
//!   is told as a polygon (the triangle's refusal stays the sink's first sticky error, as a
//!   skipped entity's does: callers read the report's warnings, then clear it). A `p` polygon of more than 16 vertices (the gears' 144-vertex
//!   faces), or one that is not planar within SRT's tolerance, is triangulated by ear
//!   clipping (faster to trace); `pp` polygons of more than three vertices become a fan of
//!   smooth triangles.
//! - Degenerate entities (zero radius, zero-area polygons) are skipped with a warning.
//! - A view SRT cannot make camera rays for is an error at the value to blame, never a
//!   refusal by the renderer after a successful load: `angle 1e-320`, `hither 1e308`, an
//!   `up` along the view, `from` and `at` too close or too far apart for the precision. The
//!   loader makes the camera the renderer will make and checks its rays. (`from 1e30`
//!   renders, since the near plane is kept where the precision resolves it.) A number that
//!   does not fit SRT's `Real` (with the `single` feature, `1e39`) is an error at the number.
//! - The other format called NFF (Sense8's WorldToolKit format, which starts with `nff`) is
//!   recognised and refused by name.

use crate::error::{LoadError, Warning};
use crate::tokens::{Token, Tokens};
use crate::triangulate::ear_clip;
#[cfg(doc)]
use srt_api::MAX_LIGHTS;
use srt_api::{ApiError, Context, MatrixMode, SceneSink};
use srt_core::camera::{Camera, Lens};
use srt_core::light::Light;
use srt_core::material::{Material, SpecularModel};
use srt_core::math::{Real, Rgba, Vec3};
use srt_core::render::{MAX_PIXELS, MAX_SIDE};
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

/// The near distance, as a fraction of the eye–target distance, for `hither` ≤ 0 (no near
/// clipping): the cube root of the precision's epsilon, 6e-6 in `f64` and 5e-3 in `f32`. It
/// is small enough to clip nothing a scene puts in front of its camera, and large enough that
/// the camera rays, which start on the near plane, keep their direction to far under a pixel.
fn no_hither() -> Real {
    Real::EPSILON.cbrt()
}

/// The view as read, with the tokens to blame for each part.
struct View<'a> {
    v: Token<'a>,
    from: (Token<'a>, Vec3),
    at: (Token<'a>, Vec3),
    up: (Token<'a>, Vec3),
    angle: (Token<'a>, Real),
    hither: (Token<'a>, Real),
    resolution: (u32, u32),
}

enum Entity<'a> {
    Fill(Material),
    Sphere(Token<'a>, Vec3, Real),
    Cone(Token<'a>, Vec3, Real, Vec3, Real),
    Polygon(Token<'a>, Vec<Vec3>),
    Patch(Token<'a>, Vec<Vec3>, Vec<Vec3>),
}

/// A number that is finite in SRT's `Real` (with the `single` feature, `1e39` is not).
/// A number in SRT's precision; `what` names it in errors (formatted only for an error).
fn real(t: &mut Tokens, what: impl std::fmt::Display) -> Result<Real, LoadError> {
    let tok = t.peek();
    let v = t.number(&what)?;
    let r = v as Real;
    match tok {
        Some(tok) if !r.is_finite() => Err(t.error_at(
            &tok,
            format!("{what} {} is too large for SRT's precision", shown(v)),
        )),
        _ => Ok(r),
    }
}

fn v3(t: &mut Tokens, what: &str) -> Result<Vec3, LoadError> {
    Ok(Vec3::new(
        real(t, format_args!("{what} x"))?,
        real(t, format_args!("{what} y"))?,
        real(t, format_args!("{what} z"))?,
    ))
}

/// A number as a message shows it: in exponent form when it is very large or small.
fn shown(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Whether SRT can make finite camera rays for `camera` at `size`: the test the renderer
/// makes, and the rays through the corners and the centre.
fn camera_works(camera: &Camera, (w, h): (u32, u32)) -> bool {
    let Some(rays) = camera.ray_generator(w, h) else {
        return false;
    };
    let (w, h) = (w as Real, h as Real);
    [
        (0.5, 0.5),
        (w - 0.5, 0.5),
        (0.5, h - 0.5),
        (w - 0.5, h - 0.5),
        (w / 2.0, h / 2.0),
    ]
    .iter()
    .all(|&(x, y)| {
        let r = rays.ray(x, y);
        r.origin.is_finite() && r.dir.is_finite() && (r.dir.length() - 1.0).abs() < 1e-3
    })
}

/// The lens and camera pose for the view at `size`, checked as the renderer will use them;
/// an error at the value to blame when SRT cannot make camera rays for it.
fn lens_and_pose(
    file: &str,
    t: &Tokens,
    view: &View,
    size: (u32, u32),
) -> Result<(Real, Real), LoadError> {
    let (angle_tok, angle) = view.angle;
    let (hither_tok, hither) = view.hither;
    let distance = (view.at.1 - view.from.1).length();
    // A hither nearer than "none" is none (and keeps the lens computable).
    let near = hither.max(distance * no_hither());
    // The pose, made by the API's own look_at.
    let mut probe =
        Context::with_size(size.0, size.1).map_err(|e| LoadError::refused(file, "size", e))?;
    if probe.look_at(view.from.1, view.at.1, view.up.1).is_err() {
        let (tok, what) = if !(distance > 0.0) || !distance.is_finite() {
            (
                &view.at.0,
                "'at' equals 'from', or their distance is too large or too small for SRT's precision",
            )
        } else {
            (
                &view.up.0,
                "'up' is zero, out of SRT's range, or parallel to the view direction",
            )
        };
        return Err(t.error_at(tok, format!("the view is degenerate: {what}")));
    }
    let pose = probe.matrix(MatrixMode::Projection);
    let camera = |fovy: Real, near: Real| Camera {
        pose,
        lens: Lens::Perspective {
            fovy_degrees: fovy,
            aspect: Some(size.0 as Real / size.1 as Real),
            near,
        },
    };
    if camera_works(&camera(angle, near), size) {
        return Ok((angle, near));
    }
    // Find the part to blame: the pose with a plain lens, then the angle with a plain near.
    let plain_near = (distance * 0.5).min(1.0).max(distance * no_hither());
    let (tok, message) = if !camera_works(&camera(45.0, plain_near), size) {
        (
            &view.from.0,
            "'from' and 'at' are too large, or too close together, for SRT's precision".to_string(),
        )
    } else if !camera_works(&camera(angle, plain_near), size) {
        (
            &angle_tok,
            format!(
                "the view angle {} is too small or too close to 180 degrees",
                shown(angle as f64)
            ),
        )
    } else if hither > 0.0 {
        (
            &hither_tok,
            format!(
                "hither {} is too large for SRT's precision here",
                shown(hither as f64)
            ),
        )
    } else {
        (&view.v, "the view is out of SRT's range".to_string())
    };
    Err(t.error_at(
        tok,
        format!("SRT cannot make camera rays for this view: {message}"),
    ))
}

/// Loads NFF `text` (named `file` in messages) into `sink`: sets the size, lens, camera,
/// background and depth, begins the scene and makes the lights and shapes. The scene is left
/// open: the caller ends it (and so decides when the BVH is built).
///
/// # Errors
///
/// A [`LoadError`] at the token to blame (or at the end of the file) when:
/// - the file starts with `nff` (Sense8's format of the same name);
/// - a statement is cut short, a keyword of `v` is missing or misspelt, or a number does not
///   parse or is not finite in SRT's `Real`;
/// - the view angle is not strictly between 0 and 180 degrees, a resolution is over
///   2^15 or the pixel count is 0 or over [`MAX_PIXELS`];
/// - an `f` has a transmittance above 0 with an index of refraction of 0 or less;
/// - a `p` or `pp` vertex count is over 2^24;
/// - there is no `v`;
/// - SRT cannot make camera rays for the view (at `options.size` if given): `at` equals
///   `from`, `up` is zero or along the view, or the angle, `hither` or the distance is out of
///   the precision's range (see the module's rules);
/// - `sink` refuses a setup call, a light or a material (e.g. it is already building a scene,
///   or an `f`'s products overflow); the scene may then be left begun.
///
/// Degenerate spheres, cones, polygons and patches are not errors: they are skipped with a
/// [`Warning`] saying why. Unknown statements are skipped with one warning each.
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
    let mut lights: Vec<(Vec3, Option<Vec3>)> = Vec::new();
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
                let f = t.keyword("from", "in the view ('v')")?;
                let from = v3(&mut t, "the eye (from)")?;
                let a = t.keyword("at", "in the view ('v')")?;
                let at = v3(&mut t, "the target (at)")?;
                let u = t.keyword("up", "in the view ('v')")?;
                let up = v3(&mut t, "the up vector")?;
                let a_tok = t.keyword("angle", "in the view ('v')")?;
                let angle = real(&mut t, "the view angle in degrees")?;
                if !(angle > 0.0 && angle < 180.0) {
                    return Err(t.error_at(
                        &a_tok,
                        format!(
                            "the view angle must be between 0 and 180 degrees, not {}",
                            shown(angle as f64)
                        ),
                    ));
                }
                // hither ≤ 0 means no near clipping (see the module's rules).
                let h = t.keyword("hither", "in the view ('v')")?;
                let hither = real(&mut t, "the hither (near) distance")?;
                t.keyword("resolution", "in the view ('v')")?;
                let w = t.count("the horizontal resolution", MAX_SIDE as usize)?;
                let hres = t.count("the vertical resolution", MAX_SIDE as usize)?;
                if w == 0 || hres == 0 || w as u64 * hres as u64 > MAX_PIXELS {
                    return Err(t.error_at(&tok, format!("the resolution {w}x{hres} is out of range (not zero, at most {MAX_PIXELS} pixels)")));
                }
                view = Some(View {
                    v: tok,
                    from: (f, from),
                    at: (a, at),
                    up: (u, up),
                    angle: (a_tok, angle),
                    hither: (h, hither),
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
                lights.push((p, colour));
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
                let ks = ks.max(0.0);
                let m = Material {
                    ambient: Rgba::new(0.0, 0.0, 0.0, 1.0),
                    diffuse: (rgb * kd).extend(1.0),
                    specular: Vec3::splat(ks).extend(1.0),
                    shininess: shine.max(0.0),
                    specular_model: SpecularModel::Phong,
                    reflectivity: ks,
                    transmission: tr.max(0.0),
                    filter: rgb.max(Vec3::ZERO),
                    refraction_index: ior,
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

    // Drive the sink: size, lens, camera, then the scene.
    let size = options.size.unwrap_or(view.resolution);
    report.size = size;
    let (fovy, near) = lens_and_pose(file, &t, &view, size)?;
    let api = |e: ApiError| LoadError::refused(file, "setup", e);
    sink.set_size(size.0, size.1).map_err(api)?;
    sink.perspective(fovy, size.0 as Real / size.1 as Real, near)
        .map_err(api)?;
    sink.look_at(view.from.1, view.at.1, view.up.1)
        .map_err(api)?;
    sink.clear_color(background).map_err(api)?;
    sink.light_model_ambient(Rgba::new(0.0, 0.0, 0.0, 1.0))
        .map_err(api)?;
    sink.max_depth(5).map_err(api)?;
    sink.begin_scene().map_err(api)?;
    // The file's lights are the scene's only ones, as many as it has.
    sink.enable_light(0, false).map_err(api)?;
    let intensity = 1.0 / (lights.len().max(1) as Real).sqrt();
    for (p, colour) in &lights {
        let c = (colour.unwrap_or(Vec3::ONE) * intensity).extend(1.0);
        sink.add_light(Light {
            ambient: Rgba::new(0.0, 0.0, 0.0, 1.0),
            diffuse: c,
            specular: c,
            position: p.extend(1.0),
            ..Light::gl_default(0)
        })
        .map_err(api)?;
    }
    report.lights = lights.len();
    let skipped =
        |t: &Tokens, tok: &Token, what: &str, why: Option<ApiError>, report: &mut LoadReport| {
            let why = why.map_or("no triangle could be made of it".to_owned(), |e| {
                e.to_string()
            });
            report.warnings.push(Warning {
                loc: t.loc(tok),
                message: format!("degenerate {what} skipped: {why}"),
            });
        };
    for e in &entities {
        match e {
            Entity::Fill(m) => sink.set_material(*m).map_err(api)?,
            Entity::Sphere(tok, c, r) => match sink.create_sphere(*c, *r) {
                Ok(()) => report.shapes += 1,
                Err(e) => skipped(&t, tok, "sphere", Some(e), &mut report),
            },
            Entity::Cone(tok, b, br, a, ar) => match sink.create_cone(*b, *br, *a, *ar) {
                Ok(()) => report.shapes += 1,
                Err(e) => skipped(&t, tok, "cone", Some(e), &mut report),
            },
            Entity::Polygon(tok, vs) => {
                // Triangles and large polygons become triangles: a ray then tests a few
                // triangles found by the BVH instead of every vertex of the face.
                let whole = (vs.len() <= LARGE_POLYGON).then(|| {
                    if let [a, b, c] = vs[..] {
                        sink.create_triangle([a, b, c], TriangleAttributes::default())
                            .or_else(|_| sink.create_polygon(vs))
                    } else {
                        sink.create_polygon(vs)
                    }
                });
                if let Some(Ok(())) = whole {
                    report.shapes += 1;
                } else {
                    // Not planar enough (or degenerate): triangles from ear clipping. The
                    // polygon's own reason is the one told when no triangle can be made.
                    let mut why = whole.and_then(Result::err);
                    let tris = ear_clip(vs);
                    let made = tris
                        .iter()
                        .filter(|tri| {
                            let r = sink
                                .create_triangle(tri.map(|i| vs[i]), TriangleAttributes::default());
                            if let Err(e) = r {
                                why.get_or_insert(e);
                            }
                            r.is_ok()
                        })
                        .count();
                    if made == 0 {
                        skipped(&t, tok, "polygon", why, &mut report);
                    }
                    report.shapes += made;
                }
            }
            Entity::Patch(tok, vs, ns) => {
                let mut made = 0;
                let mut why = None;
                for k in 1..vs.len().saturating_sub(1) {
                    let idx = [0, k, k + 1];
                    let attributes = TriangleAttributes {
                        normals: Some(idx.map(|i| ns[i])),
                        uvs: None,
                    };
                    // Unusable normals fall back to a flat triangle.
                    let r = sink
                        .create_triangle(idx.map(|i| vs[i]), attributes.clone())
                        .or_else(|_| {
                            sink.create_triangle(idx.map(|i| vs[i]), TriangleAttributes::default())
                        });
                    if let Err(e) = r {
                        why.get_or_insert(e);
                    }
                    made += usize::from(r.is_ok());
                }
                if made == 0 {
                    skipped(&t, tok, "patch", why, &mut report);
                }
                report.shapes += made;
            }
        }
    }
    Ok(report)
}
