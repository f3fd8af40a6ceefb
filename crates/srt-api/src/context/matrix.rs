//! The matrix stacks (Mesa's `matrix.c`): the matrix calls, the lens and the camera pose.

use super::*;

/// Depth of each matrix stack (Mesa's value for both).
pub const MAX_STACK_DEPTH: usize = 32;

/// One of GL's matrix stacks, each matrix kept with its inverse: the inverse is computed once,
/// when a matrix is set, so shapes and vertices placed under it take it as it is.
///
/// A singular matrix is allowed on the stack, as in GL (a scale by 0); it has no inverse, and
/// shapes placed under it are refused.
///
/// ```
/// use srt_api::{ApiError, MatrixStack};
/// use srt_core::math::{Mat4, Vec3};
/// let mut s = MatrixStack::new();
/// s.push().unwrap();
/// s.set_top(Mat4::from_scale(Vec3::splat(2.0)));
/// assert_eq!(s.transform().unwrap().inv, Mat4::from_scale(Vec3::splat(0.5)));
/// s.pop().unwrap();
/// assert_eq!(s.pop(), Err(ApiError::StackUnderflow));
/// ```
#[derive(Clone, Debug)]
pub struct MatrixStack {
    /// Bottom first; never empty. Each matrix with its inverse, `None` when it is singular.
    entries: Vec<(Mat4, Option<Transform>)>,
}

impl Default for MatrixStack {
    fn default() -> Self {
        Self::new()
    }
}

impl MatrixStack {
    /// A stack holding the identity.
    pub fn new() -> Self {
        Self {
            entries: vec![(Mat4::IDENTITY, Some(Transform::IDENTITY))],
        }
    }

    fn last(&self) -> &(Mat4, Option<Transform>) {
        self.entries.last().expect("a matrix stack is never empty")
    }

    fn last_mut(&mut self) -> &mut (Mat4, Option<Transform>) {
        // `pop` refuses to take the last matrix, so the stack is never empty.
        self.entries
            .last_mut()
            .expect("a matrix stack is never empty")
    }

    /// The top matrix.
    pub fn top(&self) -> Mat4 {
        self.last().0
    }

    /// The top matrix with its inverse, or `None` when it is singular or not finite.
    pub fn transform(&self) -> Option<Transform> {
        self.last().1
    }

    /// Replaces the top matrix (and computes its inverse).
    pub fn set_top(&mut self, m: Mat4) {
        *self.last_mut() = (m, Transform::new(m));
    }

    /// How many matrices the stack holds (1 when nothing is pushed).
    pub fn depth(&self) -> usize {
        self.entries.len()
    }

    /// Pushes a copy of the top.
    ///
    /// # Errors
    ///
    /// [`ApiError::StackOverflow`] when the stack already holds [`MAX_STACK_DEPTH`] matrices;
    /// the stack is not changed.
    pub fn push(&mut self) -> ApiResult {
        if self.entries.len() >= MAX_STACK_DEPTH {
            return Err(ApiError::StackOverflow);
        }
        let top = *self.last();
        self.entries.push(top);
        Ok(())
    }

    /// Pops the top.
    ///
    /// # Errors
    ///
    /// [`ApiError::StackUnderflow`] when only one matrix is left; the stack is not changed.
    pub fn pop(&mut self) -> ApiResult {
        if self.entries.len() <= 1 {
            return Err(ApiError::StackUnderflow);
        }
        self.entries.pop();
        Ok(())
    }
}

/// `v` scaled to length 1, for any nonzero finite `v` (as GL normalises any nonzero axis):
/// one whose squared length underflows or overflows is first divided by its largest
/// component. `None` for the zero vector.
fn unit_axis(v: Vec3) -> Option<Vec3> {
    let len2 = v.length_squared();
    if len2.is_finite() && len2 >= Real::MIN_POSITIVE {
        return Some(v.normalize());
    }
    let largest = v.abs().max_element();
    (largest > 0.0 && largest.is_finite()).then(|| (v / largest).normalize())
}

impl Context {
    fn stack(&mut self) -> &mut MatrixStack {
        match self.mode {
            MatrixMode::ModelView => &mut self.modelview,
            MatrixMode::Projection => &mut self.projection,
        }
    }

    /// The stack of a mode.
    pub fn matrix_stack(&self, mode: MatrixMode) -> &MatrixStack {
        match mode {
            MatrixMode::ModelView => &self.modelview,
            MatrixMode::Projection => &self.projection,
        }
    }

    /// The top of a stack.
    pub fn matrix(&self, mode: MatrixMode) -> Mat4 {
        self.matrix_stack(mode).top()
    }

    /// The current matrix mode.
    pub fn current_matrix_mode(&self) -> MatrixMode {
        self.mode
    }

    /// Depth of a stack (1 when nothing is pushed).
    pub fn stack_depth(&self, mode: MatrixMode) -> usize {
        self.matrix_stack(mode).depth()
    }

    /// Chooses the stack that the matrix calls edit.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] between `begin` and `end`; the mode is not changed.
    pub fn matrix_mode(&mut self, mode: MatrixMode) -> ApiResult {
        let r = self.outside_primitive().map(|_| self.mode = mode);
        self.check(r)
    }

    /// [`Context::matrix_mode`] from the C API's code (`GL_MODELVIEW` 0x1700,
    /// `GL_PROJECTION` 0x1701).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidEnum`] when `code` is neither 0x1700 nor 0x1701.
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    ///
    /// The mode is not changed on error.
    pub fn matrix_mode_code(&mut self, code: u32) -> ApiResult {
        let r = MatrixMode::try_from(code);
        let mode = self.check(r)?;
        self.matrix_mode(mode)
    }

    fn edit_top(&mut self, values: &[Real], f: impl FnOnce(&mut Mat4)) -> ApiResult {
        let r = self
            .outside_primitive()
            .and_then(|_| finite(values))
            .map(|_| {
                let stack = self.stack();
                let mut m = stack.top();
                f(&mut m);
                stack.set_top(m);
            });
        self.check(r)
    }

    /// Replaces the current matrix with the identity.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] between `begin` and `end`; the matrix is not changed.
    pub fn load_identity(&mut self) -> ApiResult {
        self.edit_top(&[], |m| *m = Mat4::IDENTITY)
    }

    /// Replaces the current matrix with a column-major one (`m[12..15]` is the translation).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when an element of `m` is not finite (a singular `m` is
    ///   allowed, as in GL; shapes placed under it are refused).
    ///
    /// The matrix is not changed on error.
    pub fn load_matrix(&mut self, m: &[Real; 16]) -> ApiResult {
        self.edit_top(m, |top| *top = Mat4::from_cols_array(m))
    }

    /// Multiplies the current matrix by a column-major one: `C = C · M`.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when an element of `m` is not finite (a singular `m` is
    ///   allowed, as in GL).
    ///
    /// The matrix is not changed on error.
    pub fn mult_matrix(&mut self, m: &[Real; 16]) -> ApiResult {
        self.edit_top(m, |top| *top *= Mat4::from_cols_array(m))
    }

    /// `C = C · T(x, y, z)`.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `x`, `y` or `z` is not finite.
    ///
    /// The matrix is not changed on error.
    pub fn translate(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        self.edit_top(&[x, y, z], |top| {
            *top *= Mat4::from_translation(Vec3::new(x, y, z))
        })
    }

    /// `C = C · R(angle, axis)`, angle in degrees, counter-clockwise looking down the axis
    /// toward the origin; any nonzero axis is normalised, however short or long (as in GL), and a
    /// zero axis leaves the matrix as it is.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the angle or an axis component is not finite (a zero
    ///   axis is not an error).
    ///
    /// The matrix is not changed on error.
    pub fn rotate(&mut self, angle_degrees: Real, x: Real, y: Real, z: Real) -> ApiResult {
        self.edit_top(&[angle_degrees, x, y, z], |top| {
            if let Some(axis) = unit_axis(Vec3::new(x, y, z)) {
                *top *= Mat4::from_axis_angle(axis, angle_degrees.to_radians());
            }
        })
    }

    /// `C = C · S(x, y, z)`.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `x`, `y` or `z` is not finite (a zero factor is allowed,
    ///   as in GL).
    ///
    /// The matrix is not changed on error.
    pub fn scale(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        self.edit_top(&[x, y, z], |top| {
            *top *= Mat4::from_scale(Vec3::new(x, y, z))
        })
    }

    /// Pushes a copy of the current matrix.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::StackOverflow`] when the current stack already holds [`MAX_STACK_DEPTH`]
    ///   matrices.
    ///
    /// The stack is not changed on error.
    pub fn push_matrix(&mut self) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| self.stack().push());
        self.check(r)
    }

    /// Pops the current matrix.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::StackUnderflow`] when the current stack holds only one matrix.
    ///
    /// The stack is not changed on error.
    pub fn pop_matrix(&mut self) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| self.stack().pop());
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
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a value is not finite, `fovy_degrees` is outside the open
    ///   interval (0, 180), or `aspect` or `near` is not positive.
    ///
    /// The lens is not changed on error.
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

    /// A `glFrustum` lens.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a value is not finite, `near` or `far` is not positive,
    ///   `left == right`, `bottom == top` or `near == far` (GL's `glFrustum`).
    ///
    /// The lens is not changed on error.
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

    /// A `glOrtho` lens (parallel rays).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a value is not finite, `left == right`, `bottom == top`
    ///   or `near == far` (GL's `glOrtho`; `near` and `far` may be negative).
    ///
    /// The lens is not changed on error.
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
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `eye`, `center` or `up` is not finite,
    ///   `center - eye` is zero (or overflows), `up` is zero, or `up` is parallel to the view
    ///   direction up to rounding (the sine of the angle between them at most `8 · Real::EPSILON`).
    ///
    /// The pose is not changed on error.
    pub fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            finite(&[
                eye.x, eye.y, eye.z, center.x, center.y, center.z, up.x, up.y, up.z,
            ])?;
            let f = (center - eye).normalize_or_zero();
            let s = f.cross(up.normalize_or_zero());
            // Parallel up to rounding: `|s|` is the sine of the angle between two unit vectors.
            if f == Vec3::ZERO || s.length() <= 8.0 * Real::EPSILON {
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
            self.projection.set_top(pose);
            Ok(())
        });
        self.check(r)
    }

    /// The lens.
    pub fn lens(&self) -> Lens {
        self.lens
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_matrix_keeps_its_inverse_and_a_singular_one_has_none() {
        let mut s = MatrixStack::new();
        let m =
            Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0)) * Mat4::from_scale(Vec3::splat(4.0));
        s.set_top(m);
        let t = s.transform().expect("regular");
        assert_eq!((t.m, t.inv), (m, m.inverse()));
        s.push().unwrap();
        s.set_top(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)));
        assert!(s.transform().is_none());
        s.pop().unwrap();
        assert_eq!(
            s.transform(),
            Some(t),
            "the pop brings back the matrix with its inverse"
        );
    }

    #[test]
    fn rotate_normalises_any_nonzero_finite_axis() {
        let rotated = |x: Real, y: Real, z: Real| {
            let mut ctx = Context::default();
            ctx.rotate(90.0, x, y, z).unwrap();
            ctx.matrix(MatrixMode::ModelView)
        };
        let about_z = rotated(0.0, 0.0, 1.0);
        assert!(about_z.abs_diff_eq(Mat4::from_rotation_z((90.0 as Real).to_radians()), 1e-6));
        for tiny_or_huge in [1.0e-5, 1.0e-30, Real::MIN_POSITIVE, 1.0e30, Real::MAX] {
            let m = rotated(0.0, 0.0, tiny_or_huge);
            assert!(
                m.abs_diff_eq(about_z, 4.0 * Real::EPSILON),
                "axis length {tiny_or_huge}: {m}"
            );
        }
        assert_eq!(rotated(0.0, 0.0, 0.0), Mat4::IDENTITY);
    }

    #[test]
    fn the_stack_holds_max_stack_depth_matrices() {
        let mut s = MatrixStack::new();
        for _ in 1..MAX_STACK_DEPTH {
            s.push().unwrap();
        }
        assert_eq!(s.depth(), MAX_STACK_DEPTH);
        assert_eq!(s.push(), Err(ApiError::StackOverflow));
        assert_eq!(s.depth(), MAX_STACK_DEPTH);
    }
}
