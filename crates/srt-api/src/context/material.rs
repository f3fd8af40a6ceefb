//! The current material and the textures it binds (`glMaterial`, `glBindTexture`).

use super::*;

impl Context {
    // All allowed between `begin` and `end`, as `glMaterial` is.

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
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a colour (ambient, diffuse, specular, emission) or the filter
    /// has a component that is not finite, a filter component is negative, the shininess,
    /// reflectivity or transmission is negative or not finite, the refraction index is not
    /// positive or not finite, or `m.texture` names a texture that was not made. The material is
    /// not changed. Allowed between `begin` and `end`, as `glMaterial` is.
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
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a component of `c` is not finite; the material is not
    /// changed.
    pub fn mat_ambient(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.ambient = c)
    }

    /// Material diffuse reflectance (its alpha is the pixel's alpha).
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a component of `c` is not finite; the material is not
    /// changed.
    pub fn mat_diffuse(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.diffuse = c)
    }

    /// Material specular reflectance.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a component of `c` is not finite; the material is not
    /// changed.
    pub fn mat_specular(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.specular = c)
    }

    /// Material emission.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a component of `c` is not finite; the material is not
    /// changed.
    pub fn mat_emission(&mut self, c: Rgba) -> ApiResult {
        self.edit_material(&c.to_array(), true, |m| m.emission = c)
    }

    /// Material shininess (specular exponent), 0 to 128 (GL's `GL_SHININESS` and its range).
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `s` is outside [0, 128] or NaN (GL's `glMaterialf`); the
    /// value is not changed.
    pub fn mat_shininess(&mut self, s: Real) -> ApiResult {
        self.edit_material(&[s], (0.0..=128.0).contains(&s), |m| m.shininess = s)
    }

    /// The specular exponent without GL's upper limit of 128 (≥ 0): for Phong highlights,
    /// whose exponents run higher, and for scene files that ask for more.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `s` is negative or not finite; the value is not changed.
    pub fn mat_specular_exponent(&mut self, s: Real) -> ApiResult {
        self.edit_material(&[s], s >= 0.0, |m| m.shininess = s)
    }

    /// Which highlight the material has: GL's Blinn–Phong `(N·H)^s` (the default) or Phong's
    /// `(R·V)^s`.
    ///
    /// # Errors
    ///
    /// None: every model is valid, so this always returns `Ok(())`; the `Result` keeps the
    /// setters alike.
    pub fn mat_specular_model(&mut self, model: SpecularModel) -> ApiResult {
        self.edit_material(&[], true, |m| m.specular_model = model)
    }

    /// The filter colour of transmitted light (RGB, each ≥ 0; white by default): the refracted
    /// ray is weighted by transmission · filter, and shadow rays through the surface are
    /// multiplied by it at each crossing.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a component of `c` is negative or not finite; the filter is
    /// not changed.
    pub fn mat_filter(&mut self, c: Vec3) -> ApiResult {
        self.edit_material(&c.to_array(), c.min_element() >= 0.0, |m| m.filter = c)
    }

    /// Weight of the mirror-reflected ray (≥ 0).
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `r` is negative or not finite; the value is not changed.
    pub fn mat_reflectivity(&mut self, r: Real) -> ApiResult {
        self.edit_material(&[r], r >= 0.0, |m| m.reflectivity = r)
    }

    /// Weight of the refracted ray (≥ 0); also lets shadow rays through.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `t` is negative or not finite; the value is not changed.
    pub fn mat_transmission(&mut self, t: Real) -> ApiResult {
        self.edit_material(&[t], t >= 0.0, |m| m.transmission = t)
    }

    /// Index of refraction (> 0).
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `ior` is not positive or not finite; the value is not
    /// changed.
    pub fn mat_refraction(&mut self, ior: Real) -> ApiResult {
        self.edit_material(&[ior], ior > 0.0, |m| m.refraction_index = ior)
    }

    /// Adds a texture; returns its id for [`Context::bind_texture`]. Textures outlive scenes.
    ///
    /// # Errors
    ///
    /// [`ApiError::OutOfMemory`] when the texture list cannot grow, or when it already holds
    /// `u32::MAX + 1` textures so the new id would not fit a `u32`. No texture is added.
    pub fn create_texture(&mut self, texture: Texture) -> ApiResult<u32> {
        let r = (|| {
            self.textures.try_reserve(1)?;
            let id = u32::try_from(self.textures.len()).map_err(|_| ApiError::OutOfMemory)?;
            self.textures.push(Arc::new(texture));
            Ok(id)
        })();
        self.check(r)
    }

    /// An image texture from RGBA texels, rows from `v = 0` (`glTexImage2D`); returns its id for
    /// [`Context::bind_texture`].
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidValue`] when `width` or `height` is 0, `texels.len()` is not
    ///   `width * height`, or a texel component is not finite.
    /// - [`ApiError::OutOfMemory`] when the copy of `texels` cannot be allocated, or as
    ///   [`Context::create_texture`].
    ///
    /// No texture is added on error.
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
    /// colours.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when `id` is `Some` of an id that [`Context::create_texture`] or
    /// [`Context::tex_image_2d`] did not return; the binding is not changed. Allowed between
    /// `begin` and `end`.
    pub fn bind_texture(&mut self, id: Option<u32>) -> ApiResult {
        let valid = id.is_none_or(|i| (i as usize) < self.textures.len());
        self.edit_material(&[], valid, |m| m.texture = id)
    }

    /// Exact dielectric Fresnel on this material's reflection and transmission (off by default).
    ///
    /// # Errors
    ///
    /// None: this always returns `Ok(())`; the `Result` keeps the setters alike.
    pub fn mat_fresnel(&mut self, on: bool) -> ApiResult {
        self.edit_material(&[], true, |m| m.fresnel = on)
    }
}
