use crate::{ApiError, MatrixMode, Primitive, SuperSamplingMode};
use srt_core::camera::{Camera, Lens};
use srt_core::light::Light;
use srt_core::material::{Material, SpecularModel};
use srt_core::math::{Mat4, Real, Rgba, Transform, Vec2, Vec3, Vec4};
use srt_core::render::{self, Aov, RenderOutput, RenderSettings, Sampling};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::{
    Cone, InvalidShape, OrientedBox, Polygon, Shape, Sphere, Triangle, TriangleAttributes,
};
use srt_core::texture::{Texture, Wrap};
use std::sync::Arc;

mod begin_end;
mod light;
mod material;
mod matrix;
mod scene;
mod settings;

use begin_end::PendingVertex;
pub use matrix::{MatrixStack, MAX_STACK_DEPTH};

/// Numbered lights a context has (GL's minimum is 8). Scenes may have any number more through
/// [`Context::add_light`], which is what scene-file loaders use.
pub const MAX_LIGHTS: usize = 32;

/// A shorthand for API results.
pub type ApiResult<T = ()> = Result<T, ApiError>;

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
    modelview: MatrixStack,
    projection: MatrixStack,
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
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `width` or `height` is 0 or `width * height` exceeds
    /// [`render::MAX_PIXELS`].
    pub fn with_size(width: u32, height: u32) -> ApiResult<Self> {
        if width == 0 || height == 0 || width as u64 * height as u64 > render::MAX_PIXELS {
            return Err(ApiError::InvalidValue);
        }
        Ok(Self {
            width,
            height,
            mode: MatrixMode::ModelView,
            modelview: MatrixStack::new(),
            projection: MatrixStack::new(),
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
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `width` or `height` is 0 or `width * height` exceeds
    ///   [`render::MAX_PIXELS`].
    ///
    /// The size is not changed on error.
    pub fn set_size(&mut self, width: u32, height: u32) -> ApiResult {
        let r = (|| {
            self.outside_primitive()?;
            let fresh = Self::with_size(width, height)?;
            (self.width, self.height) = (fresh.width, fresh.height);
            Ok(())
        })();
        self.check(r)
    }
}
