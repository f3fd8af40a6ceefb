//! Surface materials: OpenGL's material colours plus the Whitted coefficients, a choice of
//! highlight (GL's Blinn–Phong or Phong's own) and a filter colour for transmitted light.
//!
//! ```
//! use srt_core::material::{Material, SpecularModel};
//! use srt_core::math::Vec3;
//! let glass = Material { transmission: 0.9, refraction_index: 1.5, ..Material::default() };
//! assert_eq!(glass.shininess, 0.0);
//! assert_eq!(glass.specular_model, SpecularModel::BlinnPhong);
//! // Green glass: refracted and shadow rays keep only the green.
//! let green = Material { filter: Vec3::new(0.0, 1.0, 0.0), ..glass };
//! assert_eq!(green.transmission_weight(), Vec3::new(0.0, 0.9, 0.0));
//! ```

use crate::math::{Real, Rgba, Vec3};

/// Which highlight a material has, for a light direction `L`, a viewer direction `V` and the
/// normal `N` (unit vectors from the surface).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SpecularModel {
    /// OpenGL's fixed-function highlight, `(N·H)^s` with the half vector `H = norm(L + V)`
    /// (the default, and what the GL-style API gives).
    #[default]
    BlinnPhong,
    /// Phong's original highlight, `(R·V)^s` with `R = 2(N·L)N − L`, the light direction
    /// mirrored about the normal (POV-Ray's `phong`, the SPD's NFF Shine). For one exponent
    /// its highlight is tighter than Blinn–Phong's, which needs about four times the exponent
    /// to match it.
    Phong,
}

/// How a surface shades. The defaults are OpenGL's (ambient 0.2, diffuse 0.8, specular and
/// emission black, shininess 0, Blinn–Phong), with no reflection, no transmission, a white
/// filter and index 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance `a_cm`.
    pub ambient: Rgba,
    /// Diffuse reflectance `d_cm`; its alpha is the alpha of the lit colour (GL's rule).
    pub diffuse: Rgba,
    /// Specular reflectance `s_cm`.
    pub specular: Rgba,
    /// Emission `e_cm`.
    pub emission: Rgba,
    /// Specular exponent `s_rm`, at least 0. The GL-style setters keep GL's limit of 128; the
    /// material itself has none (the SPD writes 100000 to mean "no highlight").
    pub shininess: Real,
    /// Which highlight the specular term is.
    pub specular_model: SpecularModel,
    /// Weight `r` of the mirror-reflected ray.
    pub reflectivity: Real,
    /// Weight `t` of the refracted ray; it also scales the local ambient and diffuse by `1 - t`
    /// and lets shadow rays through.
    pub transmission: Real,
    /// The colour transmitted light is filtered by (RGB, white by default): the refracted ray
    /// is weighted `transmission · filter`, and a shadow ray is multiplied by it at each
    /// crossing of the surface (POV-Ray's `filter`, MTL's `Tf`).
    pub filter: Vec3,
    /// Index of refraction of the inside (the outside is air, 1.0).
    pub refraction_index: Real,
    /// Split the transmitted share by exact dielectric Fresnel (off by default, as in NFF and
    /// MTL illum 6).
    pub fresnel: bool,
    /// The texture that modulates the ambient and diffuse colours: an index into the scene's
    /// textures.
    pub texture: Option<u32>,
}

impl Material {
    /// The weight of transmitted light per colour channel at one crossing: `transmission ·
    /// filter`.
    #[inline]
    pub fn transmission_weight(&self) -> Vec3 {
        self.filter * self.transmission
    }
}

impl Default for Material {
    fn default() -> Self {
        Self {
            ambient: Rgba::new(0.2, 0.2, 0.2, 1.0),
            diffuse: Rgba::new(0.8, 0.8, 0.8, 1.0),
            specular: Rgba::new(0.0, 0.0, 0.0, 1.0),
            emission: Rgba::new(0.0, 0.0, 0.0, 1.0),
            shininess: 0.0,
            specular_model: SpecularModel::BlinnPhong,
            reflectivity: 0.0,
            transmission: 0.0,
            filter: Vec3::ONE,
            refraction_index: 1.0,
            fresnel: false,
            texture: None,
        }
    }
}
