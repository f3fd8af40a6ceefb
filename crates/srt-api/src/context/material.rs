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
}
