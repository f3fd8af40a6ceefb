//! Lights, with OpenGL's parameters and defaults.
//!
//! ```
//! use srt_core::light::Light;
//! let l0 = Light::gl_default(0);
//! assert_eq!(l0.diffuse.x, 1.0);
//! assert_eq!(Light::gl_default(1).diffuse.x, 0.0);
//! ```

use crate::math::{Real, Rgba, Vec3, Vec4};

/// One light, in world space. Positions and spot directions are stored already transformed by
/// the modelview that was current when they were set (GL's rule).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Ambient intensity `a_cli` (never shadowed).
    pub ambient: Rgba,
    /// Diffuse intensity `d_cli`.
    pub diffuse: Rgba,
    /// Specular intensity `s_cli`.
    pub specular: Rgba,
    /// Homogeneous position; `w = 0` is a directional light shining along `-xyz`.
    pub position: Vec4,
    /// Spot direction (world space).
    pub spot_direction: Vec3,
    /// Spot exponent, 0 to 128.
    pub spot_exponent: Real,
    /// Spot cutoff in degrees: 0 to 90, or 180 for no cone.
    pub spot_cutoff: Real,
    /// Constant, linear and quadratic attenuation (positional lights only).
    pub attenuation: [Real; 3],
}

impl Light {
    /// OpenGL's initial state of light `index`: light 0 is white, the others black; all are
    /// directional along -z with no spot and no attenuation.
    pub fn gl_default(index: usize) -> Self {
        let c = if index == 0 {
            Rgba::ONE
        } else {
            Rgba::new(0.0, 0.0, 0.0, 1.0)
        };
        Self {
            ambient: Rgba::new(0.0, 0.0, 0.0, 1.0),
            diffuse: c,
            specular: c,
            position: Vec4::new(0.0, 0.0, 1.0, 0.0),
            spot_direction: Vec3::new(0.0, 0.0, -1.0),
            spot_exponent: 0.0,
            spot_cutoff: 180.0,
            attenuation: [1.0, 0.0, 0.0],
        }
    }

    /// The direction to the light from `p` (unit), its distance (infinite for directional
    /// lights) and the product of attenuation and spot factor. A factor of 0 means the light's
    /// whole contribution, ambient included, vanishes at `p` (outside the spot cone).
    #[inline]
    pub fn toward(&self, p: Vec3) -> (Vec3, Real, Real) {
        let (dir, dist, attenuation) = if self.position.w == 0.0 {
            (
                self.position.truncate().normalize_or_zero(),
                Real::INFINITY,
                1.0,
            )
        } else {
            let v = self.position.truncate() / self.position.w - p;
            let d = v.length();
            let [k0, k1, k2] = self.attenuation;
            (v / d, d, 1.0 / (k0 + k1 * d + k2 * d * d))
        };
        let mut factor = attenuation;
        if self.spot_cutoff != 180.0 {
            let cos_cutoff = self.spot_cutoff.to_radians().cos().max(0.0);
            let c = (-dir).dot(self.spot_direction.normalize_or_zero());
            if c < cos_cutoff {
                return (dir, dist, 0.0);
            }
            factor *= c.max(0.0).powf(self.spot_exponent);
        }
        (dir, dist, factor)
    }
}
