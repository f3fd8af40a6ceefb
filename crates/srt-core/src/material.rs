//! Surface materials: OpenGL's material colours plus the Whitted coefficients.
//!
//! ```
//! use srt_core::material::Material;
//! let glass = Material { transmission: 0.9, refraction_index: 1.5, ..Material::default() };
//! assert_eq!(glass.shininess, 0.0);
//! ```

use crate::math::{Real, Rgba};

/// How a surface shades. The defaults are OpenGL's (ambient 0.2, diffuse 0.8, specular and
/// emission black, shininess 0), with no reflection, no transmission and index 1.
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
    /// Specular exponent `s_rm`, 0 to 128.
    pub shininess: Real,
    /// Weight `r` of the mirror-reflected ray.
    pub reflectivity: Real,
    /// Weight `t` of the refracted ray; it also scales the local ambient and diffuse by `1 - t`
    /// and lets shadow rays through.
    pub transmission: Real,
    /// Index of refraction of the inside (the outside is air, 1.0).
    pub refraction_index: Real,
    /// Split the transmitted share by exact dielectric Fresnel (off by default, as in NFF and
    /// MTL illum 6).
    pub fresnel: bool,
    /// The texture that modulates the ambient and diffuse colours: an index into the scene's
    /// textures.
    pub texture: Option<u32>,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            ambient: Rgba::new(0.2, 0.2, 0.2, 1.0),
            diffuse: Rgba::new(0.8, 0.8, 0.8, 1.0),
            specular: Rgba::new(0.0, 0.0, 0.0, 1.0),
            emission: Rgba::new(0.0, 0.0, 0.0, 1.0),
            shininess: 0.0,
            reflectivity: 0.0,
            transmission: 0.0,
            refraction_index: 1.0,
            fresnel: false,
            texture: None,
        }
    }
}
