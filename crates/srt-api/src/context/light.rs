//! The numbered lights, lights added to a scene and the light model (Mesa's `light.c`).

use super::*;

impl Context {
    /// Chooses which light the light calls edit (0 by default, which the seed relies on).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `index` is not below [`MAX_LIGHTS`].
    ///
    /// The selection is not changed on error.
    pub fn light_index(&mut self, index: usize) -> ApiResult {
        self.set_state(index < MAX_LIGHTS, |c| c.light_index = index)
    }

    /// Turns light `index` on or off (light 0 is on at first, the others off, as GL's
    /// `GL_LIGHT0` is the one a lit GL program usually enables).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `index` is not below [`MAX_LIGHTS`].
    ///
    /// No light is changed on error.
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
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// The light is not changed on error.
    pub fn light_ambient(&mut self, c: Rgba) -> ApiResult {
        self.edit_light(&c.to_array(), true, |l, _| l.ambient = c)
    }

    /// The selected light's diffuse intensity.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// The light is not changed on error.
    pub fn light_diffuse(&mut self, c: Rgba) -> ApiResult {
        self.edit_light(&c.to_array(), true, |l, _| l.diffuse = c)
    }

    /// The selected light's specular intensity.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// The light is not changed on error.
    pub fn light_specular(&mut self, c: Rgba) -> ApiResult {
        self.edit_light(&c.to_array(), true, |l, _| l.specular = c)
    }

    /// The selected light's homogeneous position, transformed by the modelview current now;
    /// `w = 0` makes it directional (shining along `-xyz`).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `p` is not finite (a finite `p` with
    ///   `w = 0` is valid).
    ///
    /// The light is not changed on error.
    pub fn light_position(&mut self, p: Vec4) -> ApiResult {
        self.edit_light(&p.to_array(), true, |l, mv| l.position = *mv * p)
    }

    /// The selected light's spot direction, transformed by the modelview's upper 3×3 now.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `d` is not finite.
    ///
    /// The light is not changed on error.
    pub fn spot_direction(&mut self, d: Vec3) -> ApiResult {
        self.edit_light(&d.to_array(), true, |l, mv| {
            l.spot_direction = mv.transform_vector3(d)
        })
    }

    /// The selected light's spot exponent, 0 to 128.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `e` is outside [0, 128] or NaN (GL's `glLightf`).
    ///
    /// The light is not changed on error.
    pub fn spot_exponent(&mut self, e: Real) -> ApiResult {
        self.edit_light(&[e], (0.0..=128.0).contains(&e), |l, _| l.spot_exponent = e)
    }

    /// The selected light's spot cutoff in degrees: 0 to 90, or 180 (no cone).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `c` is neither in [0, 90] nor exactly 180, or is NaN (GL's
    ///   `glLightf`).
    ///
    /// The light is not changed on error.
    pub fn spot_cutoff(&mut self, c: Real) -> ApiResult {
        self.edit_light(&[c], (0.0..=90.0).contains(&c) || c == 180.0, |l, _| {
            l.spot_cutoff = c
        })
    }

    /// The selected light's constant, linear and quadratic attenuation: none negative, and not
    /// all zero (that would be an infinitely bright light).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a factor is negative or not finite, or all three are 0.
    ///
    /// The light is not changed on error.
    pub fn attenuation(&mut self, constant: Real, linear: Real, quadratic: Real) -> ApiResult {
        let k = [constant, linear, quadratic];
        let ok = k.iter().all(|&v| v >= 0.0) && k.iter().any(|&v| v > 0.0);
        self.edit_light(&k, ok, |l, _| l.attenuation = k)
    }

    /// Adds `light` to the scene being built, besides the [`MAX_LIGHTS`] numbered lights and
    /// with no limit on their number (scene files may have hundreds of lights; the numbered,
    /// GL-style lights keep GL's fixed set). Its position and spot direction are transformed by
    /// the modelview current now, as [`Context::light_position`] and
    /// [`Context::spot_direction`] do; it is on for this scene only.
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is added on error:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a value of `light` is one the single setters refuse: a
    ///   colour, position or spot direction component not finite, a spot exponent outside
    ///   [0, 128], a spot cutoff neither in [0, 90] nor 180, an attenuation factor negative or not
    ///   finite, or all three attenuation factors 0.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::OutOfMemory`] when the scene's light list cannot grow.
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
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// The ambient is not changed on error.
    pub fn light_model_ambient(&mut self, c: Rgba) -> ApiResult {
        self.set_state(c.is_finite(), |ctx| ctx.scene_ambient = c)
    }

    /// Lighting on (the default, as in the original SRT) or off (hits show the material's
    /// diffuse colour).
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] between `begin` and `end`; the switch is not changed.
    pub fn lighting_enabled(&mut self, on: bool) -> ApiResult {
        self.set_state(true, |c| c.lighting = on)
    }
}
