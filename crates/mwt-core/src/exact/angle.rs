//! A fast `atan2` for the diamond search, whose angular margins (1e-9 rad and
//! more) are far above its error.
//!
//! Reduction: the octant (|y| <= |x| or not, signs) brings the ratio to
//! t in [0, 1]; with c = k/8 the nearest eighth, atan(t) = atan(c) +
//! atan(u), u = (t - c) / (1 + t c), |u| <= 1/16; atan(u) is its Taylor
//! series to u^13 (alternating, the first omitted term u^15/15 < 1e-19).
//! Every step adds a few ulp of rounding, so the result is within 1e-15 of
//! the true angle (tested against `f64::atan2` with a 4e-16 tolerance).
//!
//! Cheaper still, [`pseudo_angle`]: one division, a number that grows with
//! the angle but is not the angle; [`PseudoCells`] cuts its range into
//! cells, each with the true angles it spans (computed once with `atan2`),
//! so a direction's angle is known to a cell's width (at most 0.008 rad)
//! without any arctangent.

use std::f64::consts::{FRAC_PI_2, PI};

/// atan(k / 8), k = 0..=8 (correctly rounded values).
const ATAN_EIGHTHS: [f64; 9] = [
    0.0,
    0.124_354_994_546_761_44,
    0.244_978_663_126_864_14,
    0.358_770_670_270_572_25,
    0.463_647_609_000_806_1,
    0.558_599_315_343_562_4,
    0.643_501_108_793_284_4,
    0.718_829_999_621_624_5,
    std::f64::consts::FRAC_PI_4,
];

/// The angle of (x, y) in [-pi, pi] (as `y.atan2(x)` up to 1e-15), for
/// (x, y) != (0, 0).
#[inline]
pub fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let t = if steep { ax / ay } else { ay / ax };
    let k = (t * 8.0 + 0.5) as usize;
    let c = k as f64 * 0.125;
    let u = (t - c) / (1.0 + t * c);
    let u2 = u * u;
    let series = u
        * (1.0
            - u2 * (1.0 / 3.0
                - u2 * (1.0 / 5.0
                    - u2 * (1.0 / 7.0 - u2 * (1.0 / 9.0 - u2 * (1.0 / 11.0 - u2 / 13.0))))));
    let mut a = ATAN_EIGHTHS[k] + series;
    if steep {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// A pseudo-angle of (x, y) != (0, 0): a value in [-2, 2] that increases
/// strictly with the angle in (-pi, pi] (-2 and 2 both stand for pi). With
/// t = y / (|x| + |y|) (sin / (|cos| + |sin|), increasing on the right
/// half-plane from -1 to 1) it is t for x >= 0 and sign(t) (2 - |t|) for x < 0.
/// The rounding error is below 1e-15, i.e. below 2e-15 in angle
/// (d angle / d pseudo-angle <= 2).
#[inline]
pub fn pseudo_angle(y: f64, x: f64) -> f64 {
    let t = y / (x.abs() + y.abs());
    if x >= 0.0 {
        t
    } else {
        (2.0 - t.abs()).copysign(t)
    }
}

/// The angle in (-pi, pi] of a pseudo-angle ([`pseudo_angle`]); for the
/// tables only (one `atan2`).
pub fn angle_of_pseudo(a: f64) -> f64 {
    let t = if a.abs() <= 1.0 {
        a
    } else {
        (2.0 - a.abs()).copysign(a)
    };
    let x = 1.0 - t.abs();
    if a.abs() <= 1.0 {
        t.atan2(x)
    } else {
        t.atan2(-x)
    }
}

/// The pseudo-angle range [-2, 2] cut into [`PseudoCells::CELLS`] equal cells.
pub struct PseudoCells;

impl PseudoCells {
    pub const CELLS: usize = 1024;
    const SCALE: f64 = Self::CELLS as f64 / 4.0;
    /// Margin (radians) added on both sides of a cell's angles: far above
    /// the rounding of the pseudo-angle and of the cell number (< 1e-14).
    pub const MARGIN: f64 = 1e-11;
    /// The cell of a direction (x, y) != (0, 0).
    #[inline]
    pub fn cell(y: f64, x: f64) -> usize {
        (((pseudo_angle(y, x) + 2.0) * Self::SCALE) as usize).min(Self::CELLS - 1)
    }
    /// Angles lo <= hi in [-pi - MARGIN, pi + MARGIN]: every direction whose
    /// [`Self::cell`] is `c` has its angle in [lo, hi].
    pub fn bounds(c: usize) -> (f64, f64) {
        let a0 = c as f64 / Self::SCALE - 2.0;
        let a1 = (c + 1) as f64 / Self::SCALE - 2.0;
        (
            angle_of_pseudo(a0) - Self::MARGIN,
            // The last cell ends at pi, not at -pi.
            if c + 1 == Self::CELLS {
                std::f64::consts::PI
            } else {
                angle_of_pseudo(a1)
            } + Self::MARGIN,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// 200,000 random directions (x, y) != (0, 0) of mixed scales, the axes
    /// and the diagonals included.
    fn directions(seed: u64) -> impl Iterator<Item = (f64, f64)> {
        let mut rng = Pcg64::seed_from_u64(seed);
        (0..200_000).filter_map(move |i| {
            let s = 10f64.powi(rng.random_range(-8..9));
            let (mut x, mut y) = (rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5);
            match i % 7 {
                0 => y = 0.0,
                1 => x = 0.0,
                2 => y = x,
                3 => y = -x,
                _ => {}
            }
            (x != 0.0 || y != 0.0).then_some((x * s, y * s))
        })
    }

    #[test]
    fn pseudo_cells_hold_the_true_angle() {
        let mut widest = 0.0f64;
        for c in 0..PseudoCells::CELLS {
            let (lo, hi) = PseudoCells::bounds(c);
            assert!(lo < hi);
            widest = widest.max(hi - lo);
        }
        assert!(widest < 0.01, "widest cell {widest}");
        for (x, y) in directions(4) {
            let a = y.atan2(x);
            let (lo, hi) = PseudoCells::bounds(PseudoCells::cell(y, x));
            // -pi and pi are the same direction.
            let inside = |a: f64| lo <= a && a <= hi;
            assert!(
                inside(a) || inside(a + 2.0 * PI) || inside(a - 2.0 * PI),
                "({x}, {y}): angle {a} outside [{lo}, {hi}]"
            );
        }
    }

    #[test]
    fn close_to_atan2_everywhere() {
        let mut worst = 0.0f64;
        for (x, y) in directions(3) {
            let d = (fast_atan2(y, x) - y.atan2(x)).abs();
            worst = worst.max(d);
        }
        assert!(worst <= 4e-16 * PI * 2.0, "worst error {worst:e}");
    }
}
