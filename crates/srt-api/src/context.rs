use crate::{ApiError, MatrixMode, Primitive, SuperSamplingMode};
use srt_core::camera::{Camera, Lens};
use srt_core::light::Light;
use srt_core::material::{Material, SpecularModel};
use srt_core::math::{Mat4, Real, Rgba, Transform, Vec2, Vec3, Vec4};
use srt_core::render::{self, Aov, RenderOutput, RenderSettings, Sampling};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::{Cone, OrientedBox, Polygon, Shape, Sphere, Triangle, TriangleAttributes};
use srt_core::texture::{Texture, Wrap};
use std::sync::Arc;

/// Numbered lights a context has (GL's minimum is 8). Scenes may have any number more through
/// [`Context::add_light`], which is what scene-file loaders use.
pub const MAX_LIGHTS: usize = 32;
/// Depth of each matrix stack (Mesa's value for both).
pub const MAX_STACK_DEPTH: usize = 32;

/// A shorthand for API results.
pub type ApiResult<T = ()> = Result<T, ApiError>;

/// One vertex between `begin` and `end`, already in world space.
#[derive(Clone, Copy, Debug)]
struct PendingVertex {
    object: Vec3,
    transform: Transform,
    normal: Option<Vec3>,
    uv: Option<Vec2>,
}

/// The immediate-mode state machine: matrix stacks, lens, lights, the current material and the
/// scene being built. It mirrors OpenGL 1.x (Mesa's state machine): one stack per matrix mode,
/// typed modes, post-multiplication `C = C · M`, and a sticky first error.
///
/// Every call returns `Result`; a call that fails changes nothing, and its error is also kept
/// until [`Context::get_error`] takes it, which is what the C API's `srtGetError` returns.
///
/// **The camera rule (differs from GL):** the PROJECTION stack holds the camera's pose, camera
/// to world, built with the same translate/rotate/scale calls as MODELVIEW. The lens
/// (`perspective`, `frustum`, `ortho`) is separate state and never multiplies into a stack.
///
/// ```
/// use srt_api::{Context, MatrixMode};
/// use srt_core::math::{Rgba, Vec3};
/// let mut ctx = Context::with_size(80, 60).unwrap();
/// ctx.begin_scene().unwrap();
/// ctx.matrix_mode(MatrixMode::Projection).unwrap();
/// ctx.translate(0.0, 0.0, 4.5).unwrap(); // camera 4.5 units back
/// ctx.matrix_mode(MatrixMode::ModelView).unwrap();
/// ctx.mat_diffuse(Rgba::new(0.8, 0.2, 0.2, 1.0)).unwrap();
/// ctx.create_sphere(Vec3::new(0.0, 0.0, -4.5), 1.0).unwrap();
/// ctx.end_scene().unwrap();
/// let out = ctx.render().unwrap();
/// assert!(out.image.pixel(40, 30)[0] > 0.1);
/// ```
#[derive(Clone, Debug)]
pub struct Context {
    width: u32,
    height: u32,
    mode: MatrixMode,
    modelview: Vec<Mat4>,
    projection: Vec<Mat4>,
    lens: Lens,
    lights: [Light; MAX_LIGHTS],
    light_enabled: [bool; MAX_LIGHTS],
    light_index: usize,
    scene_ambient: Rgba,
    material: Material,
    clear_color: Rgba,
    lighting: bool,
    super_sampling: bool,
    super_sampling_n: u32,
    super_sampling_mode: SuperSamplingMode,
    max_depth: u32,
    threads: usize,
    building: Option<SceneParts>,
    primitive: Option<(Primitive, Vec<PendingVertex>)>,
    current_normal: Vec3,
    current_uv: Vec2,
    normal_given: bool,
    uv_given: bool,
    scene: Option<Arc<Scene>>,
    error: Option<ApiError>,
    textures: Vec<Arc<Texture>>,
    aov: Option<Aov>,
    transparent_background: bool,
}

impl Default for Context {
    fn default() -> Self {
        Self::with_size(800, 600).expect("800x600 is a valid size")
    }
}

/// Fails with `InvalidValue` unless every value is finite.
fn finite(values: &[Real]) -> ApiResult {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ApiError::InvalidValue)
    }
}

impl Context {
    /// A context for images of `width`×`height` pixels, in OpenGL's initial state except that
    /// lighting is on and the scene ambient is 0 (as in the original SRT).
    pub fn with_size(width: u32, height: u32) -> ApiResult<Self> {
        if width == 0 || height == 0 || width as u64 * height as u64 > 1 << 28 {
            return Err(ApiError::InvalidValue);
        }
        Ok(Self {
            width,
            height,
            mode: MatrixMode::ModelView,
            modelview: vec![Mat4::IDENTITY],
            projection: vec![Mat4::IDENTITY],
            lens: Lens::default(),
            lights: std::array::from_fn(Light::gl_default),
            light_enabled: std::array::from_fn(|i| i == 0),
            light_index: 0,
            scene_ambient: Rgba::new(0.0, 0.0, 0.0, 1.0),
            material: Material::default(),
            clear_color: Rgba::new(0.0, 0.0, 0.0, 0.0),
            lighting: true,
            super_sampling: false,
            super_sampling_n: 2,
            super_sampling_mode: SuperSamplingMode::Grid,
            max_depth: 6,
            threads: 0,
            building: None,
            primitive: None,
            current_normal: Vec3::Z,
            current_uv: Vec2::ZERO,
            normal_given: false,
            uv_given: false,
            scene: None,
            error: None,
            textures: Vec::new(),
            aov: None,
            transparent_background: false,
        })
    }

    // ----- errors -------------------------------------------------------------------------

    /// Keeps the first error (GL's sticky flag) and passes the result on.
    fn check<T>(&mut self, r: ApiResult<T>) -> ApiResult<T> {
        if let Err(e) = &r {
            self.record_error(*e);
        }
        r
    }

    /// Records an error raised outside the context (by the C API's argument checks): the first
    /// one sticks until [`Context::get_error`].
    pub fn record_error(&mut self, e: ApiError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Returns the first error since the last call and clears it (`glGetError`).
    pub fn get_error(&mut self) -> Option<ApiError> {
        self.error.take()
    }

    /// The pending error, without clearing it.
    pub fn peek_error(&self) -> Option<ApiError> {
        self.error
    }

    /// `InvalidOperation` between `begin` and `end` (GL's rule for state calls there).
    fn outside_primitive(&self) -> ApiResult {
        if self.primitive.is_some() {
            Err(ApiError::InvalidOperation)
        } else {
            Ok(())
        }
    }

    /// Applies a state change that is not allowed between `begin` and `end`, if `valid`
    /// (else `InvalidValue`), recording any error.
    fn set_state(&mut self, valid: bool, apply: impl FnOnce(&mut Self)) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            if !valid {
                return Err(ApiError::InvalidValue);
            }
            apply(self);
            Ok(())
        });
        self.check(r)
    }

    // ----- image size ---------------------------------------------------------------------

    /// The image size.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Sets the image size (the window's, in the C API).
    pub fn set_size(&mut self, width: u32, height: u32) -> ApiResult {
        let r = (|| {
            self.outside_primitive()?;
            let fresh = Self::with_size(width, height)?;
            (self.width, self.height) = (fresh.width, fresh.height);
            Ok(())
        })();
        self.check(r)
    }

    // ----- matrices -----------------------------------------------------------------------

    fn stack(&mut self) -> &mut Vec<Mat4> {
        match self.mode {
            MatrixMode::ModelView => &mut self.modelview,
            MatrixMode::Projection => &mut self.projection,
        }
    }

    fn top(&mut self) -> &mut Mat4 {
        self.stack()
            .last_mut()
            .expect("a matrix stack is never empty")
    }

    /// The top of a stack.
    pub fn matrix(&self, mode: MatrixMode) -> Mat4 {
        let s = match mode {
            MatrixMode::ModelView => &self.modelview,
            MatrixMode::Projection => &self.projection,
        };
        *s.last().expect("a matrix stack is never empty")
    }

    /// The current matrix mode.
    pub fn current_matrix_mode(&self) -> MatrixMode {
        self.mode
    }

    /// Depth of a stack (1 when nothing is pushed).
    pub fn stack_depth(&self, mode: MatrixMode) -> usize {
        match mode {
            MatrixMode::ModelView => self.modelview.len(),
            MatrixMode::Projection => self.projection.len(),
        }
    }

    /// Chooses the stack that the matrix calls edit.
    pub fn matrix_mode(&mut self, mode: MatrixMode) -> ApiResult {
        let r = self.outside_primitive().map(|_| self.mode = mode);
        self.check(r)
    }

    /// `matrix_mode` from the C API's code; an unknown code is `InvalidEnum`.
    pub fn matrix_mode_code(&mut self, code: u32) -> ApiResult {
        let r = MatrixMode::try_from(code);
        let mode = self.check(r)?;
        self.matrix_mode(mode)
    }

    fn edit_top(&mut self, values: &[Real], f: impl FnOnce(&mut Mat4)) -> ApiResult {
        let r = self
            .outside_primitive()
            .and_then(|_| finite(values))
            .map(|_| f(self.top()));
        self.check(r)
    }

    /// Replaces the current matrix with the identity.
    pub fn load_identity(&mut self) -> ApiResult {
        self.edit_top(&[], |m| *m = Mat4::IDENTITY)
    }

    /// Replaces the current matrix with a column-major one (`m[12..15]` is the translation).
    pub fn load_matrix(&mut self, m: &[Real; 16]) -> ApiResult {
        self.edit_top(m, |top| *top = Mat4::from_cols_array(m))
    }

    /// Multiplies the current matrix by a column-major one: `C = C · M`.
    pub fn mult_matrix(&mut self, m: &[Real; 16]) -> ApiResult {
        self.edit_top(m, |top| *top *= Mat4::from_cols_array(m))
    }

    /// `C = C · T(x, y, z)`.
    pub fn translate(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        self.edit_top(&[x, y, z], |top| {
            *top *= Mat4::from_translation(Vec3::new(x, y, z))
        })
    }

    /// `C = C · R(angle, axis)`, angle in degrees, counter-clockwise looking down the axis
    /// toward the origin; the axis is normalised, and a zero axis leaves the matrix as it is.
    pub fn rotate(&mut self, angle_degrees: Real, x: Real, y: Real, z: Real) -> ApiResult {
        self.edit_top(&[angle_degrees, x, y, z], |top| {
            let axis = Vec3::new(x, y, z);
            if axis.length() > 1.0e-4 {
                *top *= Mat4::from_axis_angle(axis.normalize(), angle_degrees.to_radians());
            }
        })
    }

    /// `C = C · S(x, y, z)`.
    pub fn scale(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        self.edit_top(&[x, y, z], |top| {
            *top *= Mat4::from_scale(Vec3::new(x, y, z))
        })
    }

    /// Pushes a copy of the current matrix; `StackOverflow` past [`MAX_STACK_DEPTH`].
    pub fn push_matrix(&mut self) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            let s = self.stack();
            if s.len() >= MAX_STACK_DEPTH {
                return Err(ApiError::StackOverflow);
            }
            let top = *s.last().expect("never empty");
            s.push(top);
            Ok(())
        });
        self.check(r)
    }

    /// Pops the current matrix; `StackUnderflow` when only one is left.
    pub fn pop_matrix(&mut self) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            let s = self.stack();
            if s.len() <= 1 {
                return Err(ApiError::StackUnderflow);
            }
            s.pop();
            Ok(())
        });
        self.check(r)
    }

    // ----- lens and camera ----------------------------------------------------------------

    fn set_lens(&mut self, values: &[Real], valid: bool, lens: Lens) -> ApiResult {
        let r = self
            .outside_primitive()
            .and_then(|_| finite(values))
            .and_then(|_| {
                if valid {
                    self.lens = lens;
                    Ok(())
                } else {
                    Err(ApiError::InvalidValue)
                }
            });
        self.check(r)
    }

    /// A perspective lens with an infinite far plane: vertical field of view in degrees
    /// (0 < fovy < 180), aspect width/height (> 0), near clipping distance (> 0).
    pub fn perspective(&mut self, fovy_degrees: Real, aspect: Real, near: Real) -> ApiResult {
        let ok = fovy_degrees > 0.0 && fovy_degrees < 180.0 && aspect > 0.0 && near > 0.0;
        self.set_lens(
            &[fovy_degrees, aspect, near],
            ok,
            Lens::Perspective {
                fovy_degrees,
                aspect: Some(aspect),
                near,
            },
        )
    }

    /// A `glFrustum` lens; `InvalidValue` if near or far ≤ 0, left = right, bottom = top or
    /// near = far.
    pub fn frustum(
        &mut self,
        left: Real,
        right: Real,
        bottom: Real,
        top: Real,
        near: Real,
        far: Real,
    ) -> ApiResult {
        let ok = near > 0.0 && far > 0.0 && left != right && bottom != top && near != far;
        self.set_lens(
            &[left, right, bottom, top, near, far],
            ok,
            Lens::Frustum {
                left,
                right,
                bottom,
                top,
                near,
                far,
            },
        )
    }

    /// A `glOrtho` lens (parallel rays); `InvalidValue` if left = right, bottom = top or
    /// near = far.
    pub fn ortho(
        &mut self,
        left: Real,
        right: Real,
        bottom: Real,
        top: Real,
        near: Real,
        far: Real,
    ) -> ApiResult {
        let ok = left != right && bottom != top && near != far;
        self.set_lens(
            &[left, right, bottom, top, near, far],
            ok,
            Lens::Ortho {
                left,
                right,
                bottom,
                top,
                near,
                far,
            },
        )
    }

    /// Sets the camera's pose (the top of the PROJECTION stack, whatever the matrix mode) to
    /// look from `eye` at `center` with `up` upward: the inverse of `gluLookAt`'s view matrix.
    /// `InvalidValue` if eye = center or up is parallel to the view direction.
    pub fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            finite(&[
                eye.x, eye.y, eye.z, center.x, center.y, center.z, up.x, up.y, up.z,
            ])?;
            let f = (center - eye).normalize_or_zero();
            let s = f.cross(up.normalize_or_zero());
            if f == Vec3::ZERO || s.length() < 1.0e-6 {
                return Err(ApiError::InvalidValue);
            }
            let s = s.normalize();
            let u = s.cross(f);
            let pose = Mat4::from_cols(
                s.extend(0.0),
                u.extend(0.0),
                (-f).extend(0.0),
                eye.extend(1.0),
            );
            *self.projection.last_mut().expect("never empty") = pose;
            Ok(())
        });
        self.check(r)
    }

    /// The lens.
    pub fn lens(&self) -> Lens {
        self.lens
    }

    // ----- lights -------------------------------------------------------------------------

    /// Chooses which light the light calls edit (0 by default, which the seed relies on).
    pub fn light_index(&mut self, index: usize) -> ApiResult {
        self.set_state(index < MAX_LIGHTS, |c| c.light_index = index)
    }

    /// Turns light `index` on or off (light 0 is on at first, the others off, as GL's
    /// `GL_LIGHT0` is the one a lit GL program usually enables).
    pub fn enable_light(&mut self, index: usize, on: bool) -> ApiResult {
        self.set_state(index < MAX_LIGHTS, |c| c.light_enabled[index] = on)
    }

    /// The state of light `index`.
    pub fn light(&self, index: usize) -> Option<(&Light, bool)> {
        (index < MAX_LIGHTS).then(|| (&self.lights[index], self.light_enabled[index]))
    }

    fn edit_light(
        &mut self,
        values: &[Real],
        valid: bool,
        f: impl FnOnce(&mut Light, &Mat4),
    ) -> ApiResult {
        let r = self
            .outside_primitive()
            .and_then(|_| finite(values))
            .and_then(|_| {
                if !valid {
                    return Err(ApiError::InvalidValue);
                }
                let mv = self.matrix(MatrixMode::ModelView);
                f(&mut self.lights[self.light_index], &mv);
                Ok(())
            });
        self.check(r)
    }

    /// The selected light's ambient intensity.
    pub fn light_ambient(&mut self, c: Rgba) -> ApiResult {
        self.edit_light(&c.to_array(), true, |l, _| l.ambient = c)
    }

    /// The selected light's diffuse intensity.
    pub fn light_diffuse(&mut self, c: Rgba) -> ApiResult {
        self.edit_light(&c.to_array(), true, |l, _| l.diffuse = c)
    }

    /// The selected light's specular intensity.
    pub fn light_specular(&mut self, c: Rgba) -> ApiResult {
        self.edit_light(&c.to_array(), true, |l, _| l.specular = c)
    }

    /// The selected light's homogeneous position, transformed by the modelview current now;
    /// `w = 0` makes it directional (shining along `-xyz`).
    pub fn light_position(&mut self, p: Vec4) -> ApiResult {
        self.edit_light(&p.to_array(), true, |l, mv| l.position = *mv * p)
    }

    /// The selected light's spot direction, transformed by the modelview's upper 3×3 now.
    pub fn spot_direction(&mut self, d: Vec3) -> ApiResult {
        self.edit_light(&d.to_array(), true, |l, mv| {
            l.spot_direction = mv.transform_vector3(d)
        })
    }

    /// The selected light's spot exponent, 0 to 128.
    pub fn spot_exponent(&mut self, e: Real) -> ApiResult {
        self.edit_light(&[e], (0.0..=128.0).contains(&e), |l, _| l.spot_exponent = e)
    }

    /// The selected light's spot cutoff in degrees: 0 to 90, or 180 (no cone).
    pub fn spot_cutoff(&mut self, c: Real) -> ApiResult {
        self.edit_light(&[c], (0.0..=90.0).contains(&c) || c == 180.0, |l, _| {
            l.spot_cutoff = c
        })
    }

    /// The selected light's constant, linear and quadratic attenuation: none negative, and not
    /// all zero (that would be an infinitely bright light).
    pub fn attenuation(&mut self, constant: Real, linear: Real, quadratic: Real) -> ApiResult {
        let k = [constant, linear, quadratic];
        let ok = k.iter().all(|&v| v >= 0.0) && k.iter().any(|&v| v > 0.0);
        self.edit_light(&k, ok, |l, _| l.attenuation = k)
    }

    /// Adds `light` to the scene being built, besides the [`MAX_LIGHTS`] numbered lights and
    /// with no limit on their number (scene files may have hundreds of lights; the numbered,
    /// GL-style lights keep GL's fixed set). Its position and spot direction are transformed by
    /// the modelview current now, as [`Context::light_position`] and
    /// [`Context::spot_direction`] do; it is on for this scene only. `InvalidOperation` outside
    /// a scene, `InvalidValue` for a value the single light setters refuse.
    pub fn add_light(&mut self, light: Light) -> ApiResult {
        let r = (|| {
            self.outside_primitive()?;
            let colours = [light.ambient, light.diffuse, light.specular, light.position];
            let k = light.attenuation;
            let valid = colours.iter().all(|c| c.is_finite())
                && light.spot_direction.is_finite()
                && (0.0..=128.0).contains(&light.spot_exponent)
                && ((0.0..=90.0).contains(&light.spot_cutoff) || light.spot_cutoff == 180.0)
                && k.iter().all(|&v| v >= 0.0 && v.is_finite())
                && k.iter().any(|&v| v > 0.0);
            if !valid {
                return Err(ApiError::InvalidValue);
            }
            let mv = self.matrix(MatrixMode::ModelView);
            let parts = self.building.as_mut().ok_or(ApiError::InvalidOperation)?;
            parts.lights.try_reserve(1)?;
            parts.lights.push(Light {
                position: mv * light.position,
                spot_direction: mv.transform_vector3(light.spot_direction),
                ..light
            });
            Ok(())
        })();
        self.check(r)
    }

    /// The scene ambient `a_cs` (`glLightModel(GL_LIGHT_MODEL_AMBIENT)`); SRT's default is 0.
    pub fn light_model_ambient(&mut self, c: Rgba) -> ApiResult {
        self.set_state(c.is_finite(), |ctx| ctx.scene_ambient = c)
    }

    /// Lighting on (the default, as in the original SRT) or off (hits show the material's
    /// diffuse colour).
    pub fn lighting_enabled(&mut self, on: bool) -> ApiResult {
        self.set_state(true, |c| c.lighting = on)
    }

    // ----- material (allowed between begin and end, as glMaterial is) ------------------------

    fn edit_material(
        &mut self,
        values: &[Real],
        valid: bool,
        f: impl FnOnce(&mut Material),
    ) -> ApiResult {
        let r = finite(values).and_then(|_| {
            if !valid {
                return Err(ApiError::InvalidValue);
            }
            f(&mut self.material);
            Ok(())
        });
        self.check(r)
    }

    /// The current material, which new shapes take.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Replaces the whole current material (for loaders); its values are checked as the
    /// single setters check them, the shininess as [`Context::mat_specular_exponent`] does (no
    /// upper limit).
    pub fn set_material(&mut self, m: Material) -> ApiResult {
        let colours = [m.ambient, m.diffuse, m.specular, m.emission];
        let scalars = [
            m.shininess,
            m.reflectivity,
            m.transmission,
            m.refraction_index,
        ];
        let valid = colours.iter().all(|c| c.is_finite())
            && m.filter.is_finite()
            && m.filter.min_element() >= 0.0
            && m.shininess >= 0.0
            && m.reflectivity >= 0.0
            && m.transmission >= 0.0
            && m.refraction_index > 0.0
            && m.texture.is_none_or(|t| (t as usize) < self.textures.len());
        self.edit_material(&scalars, valid, |cur| *cur = m)
    }

    /// Material ambient reflectance.
    pub fn mat_ambient(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.ambient = c)
    }

    /// Material diffuse reflectance (its alpha is the pixel's alpha).
    pub fn mat_diffuse(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.diffuse = c)
    }

    /// Material specular reflectance.
    pub fn mat_specular(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.specular = c)
    }

    /// Material emission.
    pub fn mat_emission(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.emission = c)
    }

    /// Material shininess (specular exponent), 0 to 128 (GL's `GL_SHININESS` and its range).
    pub fn mat_shininess(&mut self, s: Real) -> ApiResult {
        self.edit_material(&[s], (0.0..=128.0).contains(&s), |m| m.shininess = s)
    }

    /// The specular exponent without GL's upper limit of 128 (≥ 0): for Phong highlights,
    /// whose exponents run higher, and for scene files that ask for more.
    pub fn mat_specular_exponent(&mut self, s: Real) -> ApiResult {
        self.edit_material(&[s], s >= 0.0, |m| m.shininess = s)
    }

    /// Which highlight the material has: GL's Blinn–Phong `(N·H)^s` (the default) or Phong's
    /// `(R·V)^s`.
    pub fn mat_specular_model(&mut self, model: SpecularModel) -> ApiResult {
        self.edit_material(&[], true, |m| m.specular_model = model)
    }

    /// The filter colour of transmitted light (RGB, each ≥ 0; white by default): the refracted
    /// ray is weighted by transmission · filter, and shadow rays through the surface are
    /// multiplied by it at each crossing.
    pub fn mat_filter(&mut self, c: Vec3) -> ApiResult {
        self.edit_material(&c.to_array(), c.min_element() >= 0.0, |m| m.filter = c)
    }

    /// Weight of the mirror-reflected ray (≥ 0).
    pub fn mat_reflectivity(&mut self, r: Real) -> ApiResult {
        self.edit_material(&[r], r >= 0.0, |m| m.reflectivity = r)
    }

    /// Weight of the refracted ray (≥ 0); also lets shadow rays through.
    pub fn mat_transmission(&mut self, t: Real) -> ApiResult {
        self.edit_material(&[t], t >= 0.0, |m| m.transmission = t)
    }

    /// Index of refraction (> 0).
    pub fn mat_refraction(&mut self, ior: Real) -> ApiResult {
        self.edit_material(&[ior], ior > 0.0, |m| m.refraction_index = ior)
    }

    /// Adds a texture; returns its id for [`Context::bind_texture`]. Textures outlive scenes.
    pub fn create_texture(&mut self, texture: Texture) -> ApiResult<u32> {
        let r = (|| {
            self.textures.try_reserve(1)?;
            let id = u32::try_from(self.textures.len()).map_err(|_| ApiError::OutOfMemory)?;
            self.textures.push(Arc::new(texture));
            Ok(id)
        })();
        self.check(r)
    }

    /// An image texture from RGBA texels, rows from `v = 0` (`glTexImage2D`); `InvalidValue` if
    /// the size does not match or a value is not finite, `OutOfMemory` if the copy cannot be
    /// had.
    pub fn tex_image_2d(
        &mut self,
        width: u32,
        height: u32,
        texels: &[[f32; 4]],
        wrap: Wrap,
    ) -> ApiResult<u32> {
        let r = (|| {
            let mut owned = Vec::new();
            owned.try_reserve_exact(texels.len())?;
            owned.extend_from_slice(texels);
            Texture::image(width, height, owned, wrap).ok_or(ApiError::InvalidValue)
        })();
        let t = self.check(r)?;
        self.create_texture(t)
    }

    /// Makes texture `id` (or none) modulate the current material's ambient and diffuse
    /// colours; `InvalidValue` for an id that was not made.
    pub fn bind_texture(&mut self, id: Option<u32>) -> ApiResult {
        let valid = id.is_none_or(|i| (i as usize) < self.textures.len());
        self.edit_material(&[], valid, |m| m.texture = id)
    }

    /// Exact dielectric Fresnel on this material's reflection and transmission (off by default).
    pub fn mat_fresnel(&mut self, on: bool) -> ApiResult {
        self.edit_material(&[], true, |m| m.fresnel = on)
    }

    // ----- render state -------------------------------------------------------------------

    /// The clear colour: what rays that hit nothing see; its alpha is the background alpha.
    pub fn clear_color(&mut self, c: Rgba) -> ApiResult {
        self.set_state(c.is_finite(), |ctx| ctx.clear_color = c)
    }

    /// The clear colour.
    pub fn clear_value(&self) -> Rgba {
        self.clear_color
    }

    /// Super sampling on or off (off by default, as in the seed).
    pub fn super_sampling_enabled(&mut self, on: bool) -> ApiResult {
        self.set_state(true, |c| c.super_sampling = on)
    }

    /// The super-sampling grid: `n`×`n` samples per pixel, 1 to 16 (2 by default).
    pub fn super_sampling(&mut self, n: u32) -> ApiResult {
        self.set_state((1..=16).contains(&n), |c| c.super_sampling_n = n)
    }

    /// How the super samples are placed (regular grid by default).
    pub fn super_sampling_mode(&mut self, mode: SuperSamplingMode) -> ApiResult {
        let valid = match mode {
            SuperSamplingMode::Adaptive { threshold } => threshold.is_finite() && threshold >= 0.0,
            _ => true,
        };
        self.set_state(valid, |c| c.super_sampling_mode = mode)
    }

    /// Depth limit of the recursion, at least 1 (6 by default; primary rays are depth 1).
    pub fn max_depth(&mut self, depth: u32) -> ApiResult {
        self.set_state((1..=64).contains(&depth), |c| c.max_depth = depth)
    }

    /// Worker threads for rendering; 0 means one per core (the default).
    pub fn threads(&mut self, n: usize) -> ApiResult {
        self.set_state(n <= 1024, |c| c.threads = n)
    }

    /// Renders a debug channel (depth, normal, shape id) of the centre rays instead of the
    /// colour, or the colour again with `None`.
    pub fn aov(&mut self, aov: Option<Aov>) -> ApiResult {
        self.set_state(true, |c| c.aov = aov)
    }

    /// Makes camera rays that hit nothing transparent (alpha 0) and edges coverage-weighted
    /// with straight alpha, for images composited later
    /// ([`RenderSettings::transparent_background`]); off by default.
    pub fn transparent_background(&mut self, on: bool) -> ApiResult {
        self.set_state(true, |c| c.transparent_background = on)
    }

    /// The render settings that the state describes.
    pub fn render_settings(&self) -> RenderSettings {
        let n = self.super_sampling_n;
        let sampling = match (self.super_sampling, self.super_sampling_mode) {
            (false, _) => Sampling::Single,
            (true, SuperSamplingMode::Grid) => Sampling::Grid { n },
            (true, SuperSamplingMode::Jittered { seed }) => Sampling::Jittered { n, seed },
            (true, SuperSamplingMode::Adaptive { threshold }) => {
                Sampling::Adaptive { n, threshold }
            }
        };
        RenderSettings {
            width: self.width,
            height: self.height,
            sampling,
            max_depth: self.max_depth,
            threads: self.threads,
            aov: self.aov,
            transparent_background: self.transparent_background,
            ..RenderSettings::default()
        }
    }

    // ----- scenes -------------------------------------------------------------------------

    /// Starts a scene; `InvalidOperation` if one is already begun.
    pub fn begin_scene(&mut self) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            if self.building.is_some() {
                return Err(ApiError::InvalidOperation);
            }
            // No lights yet: the numbered ones join at `end_scene`, `add_light` adds others.
            self.building = Some(SceneParts {
                lights: Vec::new(),
                ..SceneParts::default()
            });
            Ok(())
        });
        self.check(r)
    }

    /// Whether a scene is being built.
    pub fn in_scene(&self) -> bool {
        self.building.is_some()
    }

    /// Ends the scene: freezes the shapes with the lights, camera, clear colour and lighting
    /// state as they are now, and builds the BVH. `InvalidOperation` if no scene was begun.
    pub fn end_scene(&mut self) -> ApiResult<Arc<Scene>> {
        let r = self.outside_primitive().and_then(|_| {
            let mut parts = self.building.take().ok_or(ApiError::InvalidOperation)?;
            // The enabled numbered lights first, then those added to this scene.
            let added = std::mem::take(&mut parts.lights);
            parts.lights = (0..MAX_LIGHTS)
                .filter(|&i| self.light_enabled[i])
                .map(|i| self.lights[i])
                .chain(added)
                .collect();
            parts.camera = Camera {
                pose: self.matrix(MatrixMode::Projection),
                lens: self.lens,
            };
            parts.background = self.clear_color;
            parts.ambient = self.scene_ambient;
            parts.lighting = self.lighting;
            parts.textures = self.textures.clone();
            // The builder keeps the parts consistent; a refusal would be a bug here.
            let scene = Arc::new(Scene::new(parts).map_err(|_| ApiError::InvalidOperation)?);
            self.scene = Some(scene.clone());
            Ok(scene)
        });
        self.check(r)
    }

    /// The last scene ended.
    pub fn scene(&self) -> Option<&Arc<Scene>> {
        self.scene.as_ref()
    }

    /// Renders the last scene with the current settings. `InvalidOperation` while a scene is
    /// being built or when none was ended; `InvalidValue` when the camera is singular.
    pub fn render(&mut self) -> ApiResult<RenderOutput> {
        self.render_with(&|_, _, _| {})
    }

    /// [`Context::render`] with a callback for each finished tile (progress, windows).
    pub fn render_with(
        &mut self,
        on_tile: &(dyn Fn(&render::Tile, usize, usize) + Sync),
    ) -> ApiResult<RenderOutput> {
        let r = (|| {
            self.outside_primitive()?;
            if self.building.is_some() {
                return Err(ApiError::InvalidOperation);
            }
            let scene = self.scene.clone().ok_or(ApiError::InvalidOperation)?;
            render::render_with(&scene, &self.render_settings(), on_tile).map_err(ApiError::from)
        })();
        self.check(r)
    }

    /// Adds a shape with the current material; `InvalidOperation` outside a scene.
    fn add_shape(&mut self, make: impl FnOnce(&Transform) -> ApiResult<Shape>) -> ApiResult {
        let r = (|| {
            self.outside_primitive()?;
            let material = self.material;
            let mv =
                Transform::new(self.matrix(MatrixMode::ModelView)).ok_or(ApiError::InvalidValue)?;
            let parts = self.building.as_mut().ok_or(ApiError::InvalidOperation)?;
            let shape = make(&mv)?;
            parts.shapes.try_reserve(1)?;
            parts.shape_materials.try_reserve(1)?;
            parts.materials.try_reserve(1)?;
            let m = parts.add_material(material);
            parts.add_shape(shape, m);
            Ok(())
        })();
        self.check(r)
    }

    /// A sphere under the current modelview (an ellipsoid under a non-uniform one).
    pub fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult {
        self.add_shape(|mv| Ok(Shape::Sphere(Sphere::new(mv, center, radius)?)))
    }

    /// A planar polygon (3 or more vertices, convex or concave, counter-clockwise front).
    pub fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult {
        self.add_shape(|mv| Ok(Shape::Polygon(Box::new(Polygon::new(mv, vertices)?))))
    }

    /// A box with `center` and `half_size`, turned about its centre by `orientation`
    /// (column-major; `None` for none), placed by the modelview.
    pub fn create_box(
        &mut self,
        center: Vec3,
        half_size: Vec3,
        orientation: Option<&[Real; 16]>,
    ) -> ApiResult {
        let o = orientation.map_or(Mat4::IDENTITY, Mat4::from_cols_array);
        if let Some(m) = orientation {
            let r = finite(m);
            self.check(r)?;
        }
        self.add_shape(|mv| {
            Ok(Shape::Box(Box::new(OrientedBox::new(
                mv, center, half_size, o,
            )?)))
        })
    }

    /// An open cone or cylinder from `base` (radius `base_radius`) to `apex` (`apex_radius`).
    pub fn create_cone(
        &mut self,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> ApiResult {
        self.add_shape(|mv| {
            Ok(Shape::Cone(Box::new(Cone::new(
                mv,
                base,
                base_radius,
                apex,
                apex_radius,
            )?)))
        })
    }

    /// A triangle with optional per-vertex normals and texture coordinates.
    pub fn create_triangle(
        &mut self,
        vertices: [Vec3; 3],
        attributes: TriangleAttributes,
    ) -> ApiResult {
        self.add_shape(|mv| Ok(Shape::Triangle(Triangle::new(mv, vertices, attributes)?)))
    }

    // ----- begin / end --------------------------------------------------------------------

    /// Starts a primitive; `InvalidOperation` outside a scene or inside another primitive.
    pub fn begin(&mut self, primitive: Primitive) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            if self.building.is_none() {
                return Err(ApiError::InvalidOperation);
            }
            self.primitive = Some((primitive, Vec::new()));
            self.normal_given = false;
            self.uv_given = false;
            Ok(())
        });
        self.check(r)
    }

    /// `begin` from the C API's code; an unknown code is `InvalidEnum`.
    pub fn begin_code(&mut self, code: u32) -> ApiResult {
        let r = Primitive::try_from(code);
        let p = self.check(r)?;
        self.begin(p)
    }

    /// Sets the current normal. Vertices given after a normal inside `begin`/`end` carry it
    /// (smooth shading); a triangle without normals on all its vertices is shaded flat.
    pub fn normal3(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        let r = finite(&[x, y, z]).map(|_| {
            self.current_normal = Vec3::new(x, y, z);
            self.normal_given |= self.primitive.is_some();
        });
        self.check(r)
    }

    /// Sets the current texture coordinates; like normals, vertices after it carry them.
    pub fn tex_coord2(&mut self, s: Real, t: Real) -> ApiResult {
        let r = finite(&[s, t]).map(|_| {
            self.current_uv = Vec2::new(s, t);
            self.uv_given |= self.primitive.is_some();
        });
        self.check(r)
    }

    /// Adds a vertex, placed by the modelview current now; `InvalidOperation` outside
    /// `begin`/`end`.
    pub fn vertex3(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        let r = (|| {
            finite(&[x, y, z])?;
            let transform =
                Transform::new(self.matrix(MatrixMode::ModelView)).ok_or(ApiError::InvalidValue)?;
            let (normal, uv) = (
                self.normal_given.then_some(self.current_normal),
                self.uv_given.then_some(self.current_uv),
            );
            let (_, vertices) = self.primitive.as_mut().ok_or(ApiError::InvalidOperation)?;
            vertices.try_reserve(1)?;
            vertices.push(PendingVertex {
                object: Vec3::new(x, y, z),
                transform,
                normal,
                uv,
            });
            Ok(())
        })();
        self.check(r)
    }

    /// Ends the primitive and creates its shapes. Triangles and quads (two triangles each) keep
    /// per-vertex normals and texture coordinates; a polygon without them becomes one planar
    /// polygon, with them a fan of triangles (GL polygons are convex). `InvalidOperation` outside
    /// `begin`/`end`; `InvalidValue` if a shape is degenerate (the others are still made).
    pub fn end(&mut self) -> ApiResult {
        let Some((primitive, vertices)) = self.primitive.take() else {
            return self.check(Err(ApiError::InvalidOperation));
        };
        let mut result = Ok(());
        let mut triangle = |ctx: &mut Self, a: usize, b: usize, c: usize| {
            let r = ctx.triangle_from(&vertices, [a, b, c]);
            if result.is_ok() {
                result = r;
            }
        };
        match primitive {
            Primitive::Triangles => {
                for k in (0..vertices.len() / 3).map(|k| 3 * k) {
                    triangle(self, k, k + 1, k + 2);
                }
            }
            Primitive::Quads => {
                for k in (0..vertices.len() / 4).map(|k| 4 * k) {
                    triangle(self, k, k + 1, k + 2);
                    triangle(self, k, k + 2, k + 3);
                }
            }
            Primitive::Polygon => {
                let smooth = vertices
                    .iter()
                    .any(|v| v.normal.is_some() || v.uv.is_some());
                if smooth {
                    for k in 1..vertices.len().saturating_sub(1) {
                        triangle(self, 0, k, k + 1);
                    }
                } else {
                    let world: Vec<Vec3> = vertices
                        .iter()
                        .map(|v| v.transform.point(v.object))
                        .collect();
                    result = self.add_shape(|_| {
                        Ok(Shape::Polygon(Box::new(Polygon::new(
                            &Transform::IDENTITY,
                            &world,
                        )?)))
                    });
                }
                if vertices.len() < 3 {
                    result = result.and(Err(ApiError::InvalidValue));
                }
            }
        }
        if let Err(e) = result {
            self.record_error(e);
        }
        result
    }

    fn triangle_from(&mut self, v: &[PendingVertex], idx: [usize; 3]) -> ApiResult {
        let p = idx.map(|i| v[i].transform.point(v[i].object));
        let normals = idx
            .iter()
            .all(|&i| v[i].normal.is_some())
            .then(|| idx.map(|i| v[i].transform.normal(v[i].normal.expect("checked"))));
        let uvs = idx
            .iter()
            .all(|&i| v[i].uv.is_some())
            .then(|| idx.map(|i| v[i].uv.expect("checked")));
        self.add_shape(|_| {
            Ok(Shape::Triangle(Triangle::new(
                &Transform::IDENTITY,
                p,
                TriangleAttributes { normals, uvs },
            )?))
        })
    }
}
