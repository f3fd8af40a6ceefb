//! The camera: a pose (camera to world) and a lens, turned into primary rays by the GL
//! unprojection recipe (SPEC.md §3.1).
//!
//! **Differs from OpenGL:** SRT's PROJECTION stack is the camera's *pose*, camera to world, as
//! MODELVIEW places shapes; the lens is separate state. `translate(0, 0, 4.5)` in PROJECTION
//! mode puts the camera at z = +4.5 looking down -z, which in GL would be `glTranslate(0, 0,
//! -4.5)` on the view matrix.
//!
//! ```
//! use srt_core::camera::{Camera, Lens};
//! use srt_core::math::{Mat4, Vec3};
//! let cam = Camera { pose: Mat4::from_translation(Vec3::new(0.0, 0.0, 4.5)), lens: Lens::default() };
//! let rays = cam.ray_generator(800, 600).unwrap();
//! let centre = rays.ray(400.0, 300.0);
//! assert!((centre.dir - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
//! ```

use crate::math::{Mat4, Ray, Real, Vec3, Vec4};

/// The lens: how eye space maps to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lens {
    /// `gluPerspective` with an infinite far plane. `aspect: None` means width / height of the
    /// image. `near` clips: nothing nearer than it to the eye is seen.
    Perspective {
        /// Vertical field of view, degrees.
        fovy_degrees: Real,
        /// Width over height, or the image's.
        aspect: Option<Real>,
        /// Near clipping distance.
        near: Real,
    },
    /// `glFrustum`.
    Frustum {
        /// Left, right, bottom, top at the near plane.
        left: Real,
        /// Right edge at the near plane.
        right: Real,
        /// Bottom edge at the near plane.
        bottom: Real,
        /// Top edge at the near plane.
        top: Real,
        /// Near plane distance (positive).
        near: Real,
        /// Far plane distance (positive).
        far: Real,
    },
    /// `glOrtho`: parallel rays.
    Ortho {
        /// Left edge.
        left: Real,
        /// Right edge.
        right: Real,
        /// Bottom edge.
        bottom: Real,
        /// Top edge.
        top: Real,
        /// Near plane (may be negative).
        near: Real,
        /// Far plane.
        far: Real,
    },
}

impl Default for Lens {
    /// fovy 45°, the image's aspect, near 1 (the original SRT's `srtCreateWindow` defaults).
    fn default() -> Self {
        Lens::Perspective {
            fovy_degrees: 45.0,
            aspect: None,
            near: 1.0,
        }
    }
}

impl Lens {
    /// The eye-to-clip matrix for an image of this size.
    pub fn matrix(&self, width: u32, height: u32) -> Mat4 {
        match *self {
            Lens::Perspective {
                fovy_degrees,
                aspect,
                near,
            } => {
                let aspect = aspect.unwrap_or(width as Real / height.max(1) as Real);
                let f = 1.0 / (fovy_degrees.to_radians() * 0.5).tan();
                Mat4::from_cols(
                    Vec4::new(f / aspect, 0.0, 0.0, 0.0),
                    Vec4::new(0.0, f, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, -1.0, -1.0),
                    Vec4::new(0.0, 0.0, -2.0 * near, 0.0),
                )
            }
            Lens::Frustum {
                left: l,
                right: r,
                bottom: b,
                top: t,
                near: n,
                far: f,
            } => Mat4::from_cols(
                Vec4::new(2.0 * n / (r - l), 0.0, 0.0, 0.0),
                Vec4::new(0.0, 2.0 * n / (t - b), 0.0, 0.0),
                Vec4::new(
                    (r + l) / (r - l),
                    (t + b) / (t - b),
                    -(f + n) / (f - n),
                    -1.0,
                ),
                Vec4::new(0.0, 0.0, -2.0 * f * n / (f - n), 0.0),
            ),
            Lens::Ortho {
                left: l,
                right: r,
                bottom: b,
                top: t,
                near: n,
                far: f,
            } => Mat4::from_cols(
                Vec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
                Vec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
                Vec4::new(0.0, 0.0, -2.0 / (f - n), 0.0),
                Vec4::new(
                    -(r + l) / (r - l),
                    -(t + b) / (t - b),
                    -(f + n) / (f - n),
                    1.0,
                ),
            ),
        }
    }
}

/// Where the camera is and what it sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Camera to world: the top of SRT's PROJECTION stack.
    pub pose: Mat4,
    /// The lens.
    pub lens: Lens,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            pose: Mat4::IDENTITY,
            lens: Lens::default(),
        }
    }
}

impl Camera {
    /// The primary-ray generator for an image of this size, or `None` when the pose or lens
    /// is singular.
    pub fn ray_generator(&self, width: u32, height: u32) -> Option<RayGenerator> {
        let view = self.pose.inverse();
        let inv = (self.lens.matrix(width, height) * view).inverse();
        (inv.is_finite() && width > 0 && height > 0).then_some(RayGenerator {
            inv_view_proj: inv,
            width: width as Real,
            height: height as Real,
        })
    }

    /// Window coordinates (origin bottom-left, pixels) of a world point, for tests and tools.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(Real, Real)> {
        let clip = self.lens.matrix(width, height) * self.pose.inverse() * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some((
            (ndc.x + 1.0) * 0.5 * width as Real,
            (ndc.y + 1.0) * 0.5 * height as Real,
        ))
    }
}

/// Makes primary rays for one image size.
#[derive(Clone, Copy, Debug)]
pub struct RayGenerator {
    inv_view_proj: Mat4,
    width: Real,
    height: Real,
}

impl RayGenerator {
    /// The ray through image position `(x, y)` in pixels, with `y` counted down from the top
    /// edge (row 0 is the top row): `(i + 0.5, j + 0.5)` is the centre of pixel `(i, j)`.
    /// The ray starts on the near plane and its direction is unit length.
    #[inline]
    pub fn ray(&self, x: Real, y: Real) -> Ray {
        let xn = 2.0 * x / self.width - 1.0;
        let yn = 1.0 - 2.0 * y / self.height;
        let q0 = self.inv_view_proj * Vec4::new(xn, yn, -1.0, 1.0);
        let q1 = self.inv_view_proj * Vec4::new(xn, yn, 0.0, 1.0);
        let p0 = q0.truncate() / q0.w;
        let p1 = q1.truncate() / q1.w;
        Ray::new(p0, (p1 - p0).normalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn seed_camera_frames_the_red_sphere() {
        // SPEC.md §8.5: with the camera at z = 4.5 the red sphere's centre lands at ≈ (489, 232).
        let cam = Camera {
            pose: Mat4::from_translation(Vec3::new(0.0, 0.0, 4.5)),
            lens: Lens::default(),
        };
        let (x, y) = cam.project(Vec3::new(1.1, -0.85, -4.5), 800, 600).unwrap();
        assert!(
            (x - 489.0).abs() < 1.0 && (y - 232.0).abs() < 1.0,
            "({x}, {y})"
        );
        // And the ray through that pixel passes through the centre.
        let r = cam.ray_generator(800, 600).unwrap().ray(x, 600.0 - y);
        let to_c = Vec3::new(1.1, -0.85, -4.5) - r.origin;
        assert_relative_eq!(to_c.normalize().dot(r.dir), 1.0, epsilon = 1e-9);
    }

    #[test]
    fn ortho_rays_are_parallel() {
        let cam = Camera {
            pose: Mat4::IDENTITY,
            lens: Lens::Ortho {
                left: -1.0,
                right: 1.0,
                bottom: -1.0,
                top: 1.0,
                near: -1.0,
                far: 1.0,
            },
        };
        let g = cam.ray_generator(10, 10).unwrap();
        let (a, b) = (g.ray(0.5, 0.5), g.ray(9.5, 9.5));
        assert_relative_eq!(a.dir.dot(b.dir), 1.0, epsilon = 1e-9);
        assert_relative_eq!(a.origin.x, -0.9, epsilon = 1e-9);
        assert_relative_eq!(a.origin.y, 0.9, epsilon = 1e-9);
    }

    #[test]
    fn frustum_matches_perspective() {
        let n = 1.0;
        let t = n * (22.5 as Real).to_radians().tan();
        let persp = Camera {
            pose: Mat4::IDENTITY,
            lens: Lens::default(),
        };
        let frus = Camera {
            pose: Mat4::IDENTITY,
            lens: Lens::Frustum {
                left: -t,
                right: t,
                bottom: -t,
                top: t,
                near: n,
                far: 100.0,
            },
        };
        let (a, b) = (
            persp.ray_generator(64, 64).unwrap(),
            frus.ray_generator(64, 64).unwrap(),
        );
        for (x, y) in [(0.5, 0.5), (33.0, 12.0), (63.5, 63.5)] {
            assert_relative_eq!(a.ray(x, y).dir.dot(b.ray(x, y).dir), 1.0, epsilon = 1e-9);
        }
    }
}
