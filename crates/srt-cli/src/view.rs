//! The command line's view options applied to any scene file: a [`SceneSink`] between the
//! loader and the context that replaces the file's size, eye, target and field of view with
//! `--size`, `--eye`, `--target` and `--fov`, keeps the aspect ratio equal to the final size,
//! and picks another up vector when the view looks straight along the file's up (as
//! gluLookAt users expect), so a command-line value never fails as a line of the scene.

use srt_api::{ApiError, ApiResult, Context, SceneSink};
use srt_core::material::Material;
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::shape::TriangleAttributes;
use srt_core::texture::Texture;

/// What the command line says about the view (each `None` keeps the file's value).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewOverrides {
    /// `--size`.
    pub size: Option<(u32, u32)>,
    /// `--eye`.
    pub eye: Option<Vec3>,
    /// `--target`.
    pub target: Option<Vec3>,
    /// `--fov` (vertical, degrees).
    pub fov: Option<Real>,
    /// The turntable angle of this frame (`--frames`, `--orbit`), in degrees: the eye turned
    /// about the axis through the target along the up vector.
    pub orbit: Option<Real>,
}

/// `eye` turned by `degrees` about the axis through `center` along `up` (Rodrigues'
/// rotation; counter-clockwise seen from the tip of `up`).
pub fn orbit(eye: Vec3, center: Vec3, up: Vec3, degrees: Real) -> Vec3 {
    let k = up.normalize_or_zero();
    let v = eye - center;
    let (sin, cos) = degrees.to_radians().sin_cos();
    center + v * cos + k.cross(v) * sin + k * k.dot(v) * (1.0 - cos)
}

/// The sink: forwards to the context, with the overrides applied.
pub struct Overriding<'a> {
    ctx: &'a mut Context,
    view: ViewOverrides,
    /// A refusal caused by the command line rather than by the file (reported as a usage
    /// error instead of at a line of the scene).
    pub problem: Option<String>,
}

impl<'a> Overriding<'a> {
    /// Wraps the context.
    pub fn new(ctx: &'a mut Context, view: ViewOverrides) -> Self {
        Self {
            ctx,
            view,
            problem: None,
        }
    }
}

/// The sine of the smallest angle between the view direction and a usable up vector: closer to
/// parallel, the camera's side axis (their cross product) is too ill-conditioned to trust, so a
/// substitute up is chosen. A geometric choice (about 0.2 arc seconds), far above the rounding
/// that `srt_api`'s `look_at` refuses, so every up kept here is one it accepts.
const MIN_UP_SINE: Real = 1e-6;

/// An up vector that is not parallel to the view direction: `up` itself when it works, else
/// the one a camera tilted from the horizontal to straight down (or up) would have: -z when
/// looking down +y's opposite, +z when looking up, any perpendicular otherwise.
pub fn usable_up(dir: Vec3, up: Vec3) -> Vec3 {
    let (d, u) = (dir.normalize_or_zero(), up.normalize_or_zero());
    if d.cross(u).length() >= MIN_UP_SINE {
        return up;
    }
    if d.y.abs() > 0.999 {
        Vec3::new(0.0, 0.0, d.y.signum())
    } else {
        d.any_orthonormal_vector()
    }
}

impl SceneSink for Overriding<'_> {
    fn set_size(&mut self, width: u32, height: u32) -> ApiResult {
        let (w, h) = self.view.size.unwrap_or((width, height));
        self.ctx.set_size(w, h)
    }
    fn perspective(&mut self, fovy_degrees: Real, _aspect: Real, near: Real) -> ApiResult {
        // The aspect ratio follows the final image size, whatever the file computed.
        let (w, h) = self.ctx.size();
        let fov = self.view.fov.unwrap_or(fovy_degrees);
        self.ctx.perspective(fov, w as Real / h as Real, near)
    }
    fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult {
        let eye = self.view.eye.unwrap_or(eye);
        let center = self.view.target.unwrap_or(center);
        if self.view.eye.is_some() || self.view.target.is_some() {
            if eye == center {
                self.problem = Some(format!(
                    "--eye/--target: the eye {eye} and the target {center} are the same point"
                ));
                return Err(ApiError::InvalidValue);
            }
            if !(eye.is_finite() && center.is_finite()) {
                self.problem = Some("--eye/--target: not finite".into());
                return Err(ApiError::InvalidValue);
            }
        }
        let up = usable_up(center - eye, up);
        let eye = match self.view.orbit {
            Some(degrees) => orbit(eye, center, up, degrees),
            None => eye,
        };
        self.ctx.look_at(eye, center, up)
    }
    fn clear_color(&mut self, c: Rgba) -> ApiResult {
        self.ctx.clear_color(c)
    }
    fn light_model_ambient(&mut self, c: Rgba) -> ApiResult {
        self.ctx.light_model_ambient(c)
    }
    fn max_depth(&mut self, depth: u32) -> ApiResult {
        self.ctx.max_depth(depth)
    }
    fn begin_scene(&mut self) -> ApiResult {
        self.ctx.begin_scene()
    }
    fn light_index(&mut self, index: usize) -> ApiResult {
        self.ctx.light_index(index)
    }
    fn enable_light(&mut self, index: usize, on: bool) -> ApiResult {
        self.ctx.enable_light(index, on)
    }
    fn light_ambient(&mut self, c: Rgba) -> ApiResult {
        self.ctx.light_ambient(c)
    }
    fn light_diffuse(&mut self, c: Rgba) -> ApiResult {
        self.ctx.light_diffuse(c)
    }
    fn light_specular(&mut self, c: Rgba) -> ApiResult {
        self.ctx.light_specular(c)
    }
    fn light_position(&mut self, p: Vec4) -> ApiResult {
        self.ctx.light_position(p)
    }
    fn add_light(&mut self, light: srt_core::light::Light) -> ApiResult {
        self.ctx.add_light(light)
    }
    fn set_material(&mut self, m: Material) -> ApiResult {
        self.ctx.set_material(m)
    }
    fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult {
        self.ctx.create_sphere(center, radius)
    }
    fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult {
        self.ctx.create_polygon(vertices)
    }
    fn create_cone(&mut self, base: Vec3, base_r: Real, apex: Vec3, apex_r: Real) -> ApiResult {
        self.ctx.create_cone(base, base_r, apex, apex_r)
    }
    fn create_triangle(&mut self, v: [Vec3; 3], attributes: TriangleAttributes) -> ApiResult {
        self.ctx.create_triangle(v, attributes)
    }
    fn create_mesh(&mut self, mesh: &srt_core::shape::MeshData) -> ApiResult<Vec<usize>> {
        self.ctx.create_mesh(mesh)
    }
    fn create_texture(&mut self, texture: Texture) -> ApiResult<u32> {
        self.ctx.create_texture(texture)
    }
    fn end_scene(&mut self) -> ApiResult {
        self.ctx.end_scene().map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_down_view_gets_another_up() {
        let down = usable_up(Vec3::new(0.0, -3.0, 0.0), Vec3::Y);
        assert_eq!(down, Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(usable_up(Vec3::Y, Vec3::Y), Vec3::Z);
        let side = Vec3::new(1.0, 0.0, 0.0);
        assert_eq!(usable_up(side, Vec3::Y), Vec3::Y);
        assert!(usable_up(side, side).dot(side).abs() < 1e-9);
    }

    #[test]
    fn the_command_line_view_replaces_the_files() {
        let mut ctx = Context::default();
        let view = ViewOverrides {
            size: Some((300, 100)),
            eye: Some(Vec3::new(0.0, 10.0, 0.0)),
            target: None,
            fov: Some(30.0),
            orbit: None,
        };
        let mut sink = Overriding::new(&mut ctx, view);
        sink.set_size(64, 64).unwrap();
        sink.perspective(60.0, 1.0, 0.5).unwrap();
        // Straight down from the command line, with the file's up +y: no refusal.
        sink.look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y)
            .unwrap();
        assert!(sink.problem.is_none());
        assert_eq!(ctx.size(), (300, 100));
        match ctx.lens() {
            srt_core::camera::Lens::Perspective {
                fovy_degrees,
                aspect,
                near,
            } => assert_eq!((fovy_degrees, aspect, near), (30.0, Some(3.0), 0.5)),
            other => panic!("{other:?}"),
        }
        // The eye on the file's target is the command line's fault, and says so.
        let mut sink = Overriding::new(
            &mut ctx,
            ViewOverrides {
                eye: Some(Vec3::ZERO),
                ..ViewOverrides::default()
            },
        );
        assert!(sink.look_at(Vec3::Z, Vec3::ZERO, Vec3::Y).is_err());
        assert!(sink.problem.unwrap().contains("same point"));
    }

    #[test]
    fn the_orbit_turns_the_eye_about_the_up_axis_through_the_target() {
        let (eye, center) = (Vec3::new(3.0, 2.0, 5.0), Vec3::new(1.0, 2.0, 1.0));
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
        // A quarter turn about +y, counter-clockwise from above: +z goes to +x.
        let q = orbit(eye, center, Vec3::Y, 90.0);
        assert!(close(q, center + Vec3::new(4.0, 0.0, -2.0)), "{q}");
        assert!(close(orbit(eye, center, Vec3::Y, 360.0), eye));
        // The height along up and the distance to the target stay.
        let t = orbit(eye, center, Vec3::new(0.0, 2.0, 0.0), 37.0);
        assert!((t.y - eye.y).abs() < 1e-5);
        assert!(((t - center).length() - (eye - center).length()).abs() < 1e-4);
    }
}
