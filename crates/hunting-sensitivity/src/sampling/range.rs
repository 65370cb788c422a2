//! `Range`: a factor's interval, and the map from a unit-cube coordinate onto it (linear or
//! geometric).

use crate::SensitivityError;

/// A validated interval `[min, max]` of one factor, in the factor's own unit, and how a
/// unit-cube coordinate u ∈ [0, 1) is mapped onto it.
///
/// Linear: x = (1 − u)·min + u·max, so x is uniform on the interval. Logarithmic (`log`):
/// x = min^(1−u) · max^u, the geometric interpolation, so ln x is uniform on
/// [ln min, ln max]: a log-uniform factor, equal weight per decade, for a quantity known only
/// to within a factor (a stiffness, a damping rate). Both forms give `min` at u = 0 and `max`
/// at u = 1 exactly (1·x + 0·y = x; pow(x, 1) = x and pow(y, 0) = 1 in IEEE 754 arithmetic),
/// and neither forms `max − min` or `max / min`, which can overflow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    min: f64,
    max: f64,
    log: bool,
}

impl Range {
    /// The interval `[min, max]`: both finite, `min < max`, and both above zero when `log`.
    pub fn new(min: f64, max: f64, log: bool) -> Result<Self, SensitivityError> {
        if !min.is_finite() || !max.is_finite() {
            return Err(SensitivityError::RangeNotFinite { min, max });
        }
        if min >= max {
            return Err(SensitivityError::RangeEmpty { min, max });
        }
        if log && min <= 0.0 {
            return Err(SensitivityError::LogRangeNotPositive { min, max });
        }
        Ok(Range { min, max, log })
    }

    /// The lower bound.
    pub fn min(&self) -> f64 {
        self.min
    }

    /// The upper bound.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Whether the map is geometric (log-uniform) rather than linear.
    pub fn is_log(&self) -> bool {
        self.log
    }

    /// The factor's value at unit-cube coordinate `u` (meant for u ∈ [0, 1]; outside it the
    /// same formula extrapolates).
    pub fn map(&self, u: f64) -> f64 {
        if self.log {
            self.min.powf(1.0 - u) * self.max.powf(u)
        } else {
            (1.0 - u) * self.min + u * self.max
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_bounds_with_their_numbers() {
        assert!(matches!(
            Range::new(f64::NAN, 1.0, false),
            Err(SensitivityError::RangeNotFinite { min, max: 1.0 }) if min.is_nan()
        ));
        assert!(matches!(
            Range::new(0.0, f64::INFINITY, false),
            Err(SensitivityError::RangeNotFinite { .. })
        ));
        assert_eq!(
            Range::new(2.0, 2.0, false),
            Err(SensitivityError::RangeEmpty { min: 2.0, max: 2.0 })
        );
        assert_eq!(
            Range::new(3.0, 1.0, true),
            Err(SensitivityError::RangeEmpty { min: 3.0, max: 1.0 })
        );
        assert_eq!(
            Range::new(0.0, 1.0, true),
            Err(SensitivityError::LogRangeNotPositive { min: 0.0, max: 1.0 })
        );
        assert_eq!(
            Range::new(-1.0, 1.0, true),
            Err(SensitivityError::LogRangeNotPositive {
                min: -1.0,
                max: 1.0
            })
        );
        assert!(Range::new(-1.0, 1.0, false).is_ok());
    }
}
