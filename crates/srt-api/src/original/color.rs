//! `srtColor.h`: the original's colour, stored alpha first.

use srt_core::math::{Real, Rgba};

/// The original's `srtColor`: `a, r, g, b` in that order (brace initialisers are
/// {a, r, g, b}); nothing clamps on store.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Color {
    /// Alpha.
    pub a: Real,
    /// Red.
    pub r: Real,
    /// Green.
    pub g: Real,
    /// Blue.
    pub b: Real,
}

impl Color {
    /// A colour from its components in the original's order, a, r, g, b.
    pub const fn argb(a: Real, r: Real, g: Real, b: Real) -> Self {
        Self { a, r, g, b }
    }

    /// The colour as SRT's RGBA vector.
    pub fn to_rgba(self) -> Rgba {
        Rgba::new(self.r, self.g, self.b, self.a)
    }

    /// A colour from SRT's RGBA vector.
    pub fn from_rgba(c: Rgba) -> Self {
        Self::argb(c.w, c.x, c.y, c.z)
    }
}

/// `SRT_RED`.
pub const RED: Color = Color::argb(1.0, 1.0, 0.0, 0.0);
/// `SRT_GREEN`.
pub const GREEN: Color = Color::argb(1.0, 0.0, 1.0, 0.0);
/// `SRT_BLUE`.
pub const BLUE: Color = Color::argb(1.0, 0.0, 0.0, 1.0);
/// `SRT_WHITE`.
pub const WHITE: Color = Color::argb(1.0, 1.0, 1.0, 1.0);
/// `SRT_BLACK` (opaque).
pub const BLACK: Color = Color::argb(1.0, 0.0, 0.0, 0.0);
/// `SRT_ZERO` (all four components 0).
pub const ZERO: Color = Color::argb(0.0, 0.0, 0.0, 0.0);
/// `SRT_YELLOW`.
pub const YELLOW: Color = Color::argb(1.0, 1.0, 1.0, 0.0);
/// `SRT_PURPLE`.
pub const PURPLE: Color = Color::argb(1.0, 1.0, 0.0, 1.0);

/// `srtColor_Mult`: the component-wise product, alpha included.
pub fn mult(x: &Color, y: &Color) -> Color {
    Color::argb(x.a * y.a, x.r * y.r, x.g * y.g, x.b * y.b)
}

/// `srtColor_Mult_Scalar`: all four components × s.
pub fn mult_scalar(x: &Color, s: Real) -> Color {
    Color::argb(x.a * s, x.r * s, x.g * s, x.b * s)
}

/// `srtColor_Add`: all four summed (alpha too).
pub fn add(x: &Color, y: &Color) -> Color {
    Color::argb(x.a + y.a, x.r + y.r, x.g + y.g, x.b + y.b)
}

/// `srtColor_Saturate`: clamps each of the four components to [0, 1] in place (a NaN is left).
pub fn saturate(c: &mut Color) {
    *c = Color::argb(
        c.a.clamp(0.0, 1.0),
        c.r.clamp(0.0, 1.0),
        c.g.clamp(0.0, 1.0),
        c.b.clamp(0.0, 1.0),
    );
}

/// `srtColor_Equals`: exact, on all four components.
pub fn equals(x: &Color, y: &Color) -> bool {
    x.a == y.a && x.r == y.r && x.g == y.g && x.b == y.b
}

/// `srtColor_MapRGBA`: packs into 0xAARRGGBB (ARGB despite the name), each channel × 255
/// truncated (1.0 → 255, 0.999 → 254). A channel outside [0, 1] is clamped and a NaN is 0
/// (the original left them undefined).
pub fn map_rgba(c: &Color) -> u32 {
    let byte = |v: Real| (v * 255.0).clamp(0.0, 255.0) as u32;
    byte(c.a) << 24 | byte(c.r) << 16 | byte(c.g) << 8 | byte(c.b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_are_alpha_first() {
        assert_eq!(RED.to_rgba(), Rgba::new(1.0, 0.0, 0.0, 1.0));
        assert_eq!(Color::from_rgba(Rgba::new(0.1, 0.2, 0.3, 0.4)).a, 0.4);
        assert_eq!((PURPLE.r, PURPLE.g, PURPLE.b), (1.0, 0.0, 1.0));
        assert_eq!(ZERO.a, 0.0);
        assert_eq!(BLACK.a, 1.0);
    }

    #[test]
    fn arithmetic_includes_alpha() {
        let x = Color::argb(0.5, 1.0, 0.5, 0.25);
        assert_eq!(mult(&x, &x), Color::argb(0.25, 1.0, 0.25, 0.0625));
        assert_eq!(mult_scalar(&x, 2.0), Color::argb(1.0, 2.0, 1.0, 0.5));
        assert_eq!(add(&x, &x), Color::argb(1.0, 2.0, 1.0, 0.5));
        assert!(equals(&x, &x) && !equals(&x, &WHITE));
    }

    #[test]
    fn saturate_clamps_and_leaves_nan() {
        let mut c = Color::argb(-1.0, 2.0, 0.5, Real::NAN);
        saturate(&mut c);
        assert_eq!((c.a, c.r, c.g), (0.0, 1.0, 0.5));
        assert!(c.b.is_nan());
    }

    #[test]
    fn map_rgba_truncates_into_argb() {
        assert_eq!(map_rgba(&Color::argb(0.5, 1.0, 0.25, 0.0)), 0x7FFF3F00);
        assert_eq!(
            map_rgba(&Color::argb(0.999, 0.999, 0.999, 0.999)),
            0xFEFEFEFE
        );
        assert_eq!(
            map_rgba(&Color::argb(2.0, -1.0, Real::NAN, 1.0)),
            0xFF0000FF
        );
    }
}
