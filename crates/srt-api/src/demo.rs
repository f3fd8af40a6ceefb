//! The scenes of the original SRT, built with the API exactly as its C programs built them.
//!
//! - [`seed`]: the seed program (one red reflective sphere), which must render as written.
//! - [`original_demo`]: the original SRT demo: a reflective floor, red, blue and glass spheres
//!   and a green box turned -20° about y, with super sampling on. `srt` with no arguments
//!   renders it.
//!
//! ```
//! let mut ctx = srt_api::Context::with_size(80, 60).unwrap();
//! srt_api::demo::original_demo(&mut ctx).unwrap();
//! assert_eq!(ctx.scene().unwrap().shapes().len(), 5);
//! ```

#[cfg(doc)]
use crate::ApiError;
use crate::{ApiResult, Context, MatrixMode};
use srt_core::math::{Real, Rgba, Vec3, Vec4};

fn rgba(r: Real, g: Real, b: Real, a: Real) -> Rgba {
    Rgba::new(r, g, b, a)
}

/// The common start of both programs: lens, clear colour, scene, camera, light.
fn setup(ctx: &mut Context) -> ApiResult {
    let (w, h) = ctx.size();
    ctx.perspective(45.0, w as Real / h as Real, 1.0)?;
    // The C programs pass these as float literals (0.05f): use the same values.
    let f = |v: f32| v as Real;
    ctx.clear_color(rgba(f(0.05), f(0.05), f(0.05), 1.0))?;
    ctx.begin_scene()?;
    ctx.matrix_mode(MatrixMode::Projection)?;
    ctx.translate(0.0, 0.0, 4.5)?; // move camera 4.5 units back
    ctx.matrix_mode(MatrixMode::ModelView)?;
    ctx.load_identity()?;
    ctx.light_ambient(rgba(f(0.065), f(0.065), f(0.065), f(0.15)))?;
    ctx.light_diffuse(rgba(0.35, 0.35, 0.35, 0.35))?;
    ctx.light_specular(rgba(0.25, 0.25, 0.25, 0.85))?;
    ctx.light_position(Vec4::new(-1.0, 1.1, -0.75, 1.0))
}

fn red_sphere(ctx: &mut Context) -> ApiResult {
    ctx.mat_ambient(rgba(1.0, 0.0, 0.0, 1.0))?;
    ctx.mat_diffuse(rgba(0.45, 0.45, 0.45, 0.75))?;
    ctx.mat_specular(rgba(0.3, 0.3, 0.3, 0.35))?;
    ctx.mat_shininess(2.8)?;
    ctx.mat_reflectivity(0.45)?;
    ctx.create_sphere(Vec3::new(1.1, -0.85, -4.5), 0.65)
}

/// The seed program: one red reflective sphere. Leaves the scene ended in `ctx`.
///
/// # Errors
///
/// All its values are valid, so only the state of `ctx` can make it fail:
/// - [`ApiError::InvalidOperation`] between `begin` and `end`, or when a scene is already
///   being built ([`Context::begin_scene`]).
/// - [`ApiError::OutOfMemory`] when the scene's shape or material lists cannot grow.
///
/// The calls before the failing one keep their effect (lens, clear colour, light 0, the
/// PROJECTION matrix), as the C program's calls would.
pub fn seed(ctx: &mut Context) -> ApiResult {
    setup(ctx)?;
    red_sphere(ctx)?;
    ctx.end_scene().map(|_| ())
}

/// The original SRT demo (floor, three spheres, box), super sampled. Leaves the scene ended.
///
/// # Errors
///
/// As [`seed`]: [`ApiError::InvalidOperation`] between `begin` and `end` or when a scene is
/// already being built, [`ApiError::OutOfMemory`] when a list of the scene cannot grow; the
/// calls before the failing one keep their effect.
pub fn original_demo(ctx: &mut Context) -> ApiResult {
    ctx.super_sampling_enabled(true)?;
    setup(ctx)?;
    ctx.mat_ambient(rgba(0.85, 0.85, 0.85, 0.85))?;
    ctx.mat_diffuse(rgba(0.65, 0.575, 0.525, 0.65))?;
    ctx.mat_specular(rgba(0.1, 0.1, 0.1, 0.3))?;
    ctx.mat_shininess(0.25)?;
    ctx.mat_reflectivity(0.3)?;
    ctx.create_polygon(&[
        Vec3::new(-4.0, -1.5, 1.0),
        Vec3::new(4.0, -1.5, 1.0),
        Vec3::new(4.0, -1.5, -18.0),
        Vec3::new(-4.0, -1.5, -18.0),
    ])?;
    red_sphere(ctx)?;
    ctx.mat_ambient(rgba(0.05, 0.025, 0.9, 1.0))?;
    ctx.mat_diffuse(rgba(0.2, 0.15, 0.6, 0.7))?;
    ctx.mat_specular(rgba(0.2, 0.125, 0.085, 0.35))?;
    ctx.mat_shininess(2.0)?;
    ctx.create_sphere(Vec3::new(-1.65, -0.75, -5.25), 0.75)?;
    ctx.mat_ambient(rgba(0.23, 0.21, 0.25, 0.4))?;
    ctx.mat_diffuse(rgba(0.195, 0.183, 0.22, 0.35))?;
    ctx.mat_specular(rgba(0.2, 0.2, 0.2, 0.15))?;
    ctx.mat_reflectivity(0.02)?;
    ctx.mat_transmission(0.895)?;
    ctx.mat_shininess(5.46)?;
    ctx.mat_refraction(1.15)?;
    ctx.create_sphere(Vec3::new(-0.05, -0.55, -2.5), 0.95)?;
    ctx.mat_ambient(rgba(0.2, 0.35, 0.15, 0.2))?;
    ctx.mat_diffuse(rgba(0.1, 0.35, 0.1, 0.325))?;
    ctx.mat_specular(rgba(0.15, 0.15, 0.15, 0.35))?;
    ctx.mat_shininess(2.3)?;
    ctx.mat_transmission(0.0)?;
    ctx.mat_reflectivity(0.0)?;
    let turn = srt_core::math::Mat4::from_rotation_y((-20.0 as Real).to_radians());
    ctx.create_box(
        Vec3::new(0.65, -1.15, -1.05),
        Vec3::splat(0.35),
        Some(&turn.to_cols_array()),
    )?;
    ctx.end_scene().map(|_| ())
}
