//! `srtMath.h`: the scalar helpers.

use super::PI;
use srt_core::math::Real;

/// `srtMin`: the smaller; the second argument when the comparison `a < b` is false (equal
/// values or a NaN).
pub fn min(a: Real, b: Real) -> Real {
    if a < b {
        a
    } else {
        b
    }
}

/// `srtMax`: the larger; the second argument when `a > b` is false (equal values or a NaN).
pub fn max(a: Real, b: Real) -> Real {
    if a > b {
        a
    } else {
        b
    }
}

/// `srtClamp`: `min` if `value <= min`, `max` if `value >= max`, else `value` (a NaN passes
/// through).
pub fn clamp(value: Real, min: Real, max: Real) -> Real {
    if value <= min {
        min
    } else if value >= max {
        max
    } else {
        value
    }
}

/// `degreesToRadians`, through the original's ten-decimal [`PI`].
pub fn degrees_to_radians(degrees: Real) -> Real {
    degrees * PI / 180.0
}

/// `radiansToDegrees`, through the original's ten-decimal [`PI`].
pub fn radians_to_degrees(radians: Real) -> Real {
    radians * 180.0 / PI
}

#[cfg(test)]
#[allow(clippy::approx_constant, clippy::excessive_precision)] // the original's values
mod tests {
    use super::*;

    #[test]
    fn min_and_max_return_the_second_argument_when_the_comparison_fails() {
        assert_eq!(min(1.0, 2.0), 1.0);
        assert_eq!(max(1.0, 2.0), 2.0);
        assert!(min(Real::NAN, 2.0) == 2.0 && max(Real::NAN, 2.0) == 2.0);
        assert!(min(2.0, Real::NAN).is_nan() && max(2.0, Real::NAN).is_nan());
        assert_eq!(min(-0.0, 0.0).to_bits(), (0.0 as Real).to_bits());
    }

    #[test]
    fn clamp_bounds_inclusively_and_passes_nan() {
        assert_eq!(clamp(-1.0, 0.0, 1.0), 0.0);
        assert_eq!(clamp(2.0, 0.0, 1.0), 1.0);
        assert_eq!(clamp(0.25, 0.0, 1.0), 0.25);
        assert!(clamp(Real::NAN, 0.0, 1.0).is_nan());
    }

    #[test]
    fn angles_convert_through_the_ten_decimal_pi() {
        // 3.1415926536, not π (3.14159265358979...).
        assert!((degrees_to_radians(180.0) - 3.1415926536).abs() < 1e-6);
        assert!((radians_to_degrees(3.1415926536) - 180.0).abs() < 1e-4);
        #[cfg(not(feature = "single"))]
        assert!((degrees_to_radians(180.0) - std::f64::consts::PI).abs() > 1e-11);
        assert!((degrees_to_radians(90.0) - 1.5707963268).abs() < 1e-6);
    }
}
