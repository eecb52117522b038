//! Bins along the bounding box: how far a sector reaches before it leaves
//! the box, and the bisection of a bin into intervals killed by exact angles.

use super::{ANG_EPS, REL_EPS};
use crate::exact::angle::fast_atan2;
use crate::geometry::points::{BBox, Point};
use std::f64::consts::PI;

/// Is every direction of [lo, lo + w] settled beyond distance `searched`:
/// the sector leaves the bounding box before, or the witnesses kill it on
/// both sides? Bisects up to `depth` times (used for bins along the
/// boundary, where a whole bin cannot be covered by one witness).
#[allow(clippy::too_many_arguments)]
pub(super) fn interval_done(
    g: &BBox,
    p: Point,
    lo: f64,
    w: f64,
    searched: f64,
    wit: &[(f64, f64)],
    kt: &KillTable,
    depth: u32,
) -> bool {
    if sector_reach(g, p, lo, lo + w) < searched {
        return true;
    }
    let (lt, rt) = interval_thresholds(lo, lo + w, wit, kt);
    if lt.max(rt) < searched {
        return true;
    }
    depth > 0
        && interval_done(g, p, lo, 0.5 * w, searched, wit, kt, depth - 1)
        && interval_done(g, p, lo + 0.5 * w, 0.5 * w, searched, wit, kt, depth - 1)
}

/// Left and right kill distances of the direction interval [lo, hi]: beyond
/// them every pq with direction in the interval has a witness strictly inside
/// its left (right) triangle. Same bound as [`add_witness`], for the
/// interval, with the factor from [`KillTable`] (an upper bound: conservative).
pub(super) fn interval_thresholds(
    lo: f64,
    hi: f64,
    wit: &[(f64, f64)],
    kt: &KillTable,
) -> (f64, f64) {
    let w = hi - lo;
    let theta = kt.theta;
    let (mut lt, mut rt) = (f64::INFINITY, f64::INFINITY);
    for &(phi, d) in wit {
        let d = d * (1.0 + REL_EPS);
        let dl = wrap(phi - lo); // beta_max on the left
        if dl >= w + ANG_EPS && dl <= theta - ANG_EPS {
            lt = lt.min(d * kt.factor(dl));
        }
        let dr = wrap(hi - phi); // beta_max on the right
        if dr >= w + ANG_EPS && dr <= theta - ANG_EPS {
            rt = rt.min(d * kt.factor(dr));
        }
    }
    (lt, rt)
}

/// sin(min(beta + ANG_EPS + theta, pi/2)) / sin(theta) (1 + REL_EPS), the
/// kill factor of a witness at angle beta in [0, theta], tabulated: entry k
/// is the value at (k + 1) theta / STEPS, an upper bound for beta below it
/// (sin is increasing up to pi/2), so no sine per witness.
pub(super) struct KillTable {
    pub(super) theta: f64,
    pub(super) inv_step: f64,
    pub(super) f: Vec<f64>,
}

impl KillTable {
    const STEPS: usize = 1024;
    pub(super) fn new(theta: f64) -> Self {
        let step = theta / Self::STEPS as f64;
        let f = (0..=Self::STEPS + 1)
            .map(|k| {
                let a = ((k + 1) as f64 * step + ANG_EPS + theta).min(PI / 2.0);
                a.sin() / theta.sin() * (1.0 + REL_EPS) * (1.0 + REL_EPS)
            })
            .collect();
        KillTable {
            theta,
            inv_step: 1.0 / step,
            f,
        }
    }
    #[inline]
    pub(super) fn factor(&self, beta: f64) -> f64 {
        let k = ((beta * self.inv_step) as usize).min(self.f.len() - 1);
        self.f[k]
    }
}

/// Angle difference wrapped into (-pi, pi].
#[inline]
pub(super) fn wrap(a: f64) -> f64 {
    let mut a = if a.abs() > 4.0 * PI {
        a % (2.0 * PI)
    } else {
        a
    };
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// An upper bound on the distance from p to the farthest point of the grid's
/// bounding box inside the angular sector [a0, a1] (p inside the box).
pub(super) fn sector_reach(g: &BBox, p: Point, a0: f64, a1: f64) -> f64 {
    let e0 = exit_distance(g, p, a0.cos(), a0.sin());
    let e1 = exit_distance(g, p, a1.cos(), a1.sin());
    reach_from(g, e0, e1, &box_corners(g, p), a0, a1)
}

/// [`sector_reach`] from the exit distances `e0`, `e1` along a0 and a1 and
/// the box's corners seen from p ([`box_corners`]): the farthest of the two
/// exits and the corners whose angles lie in the sector.
#[inline]
pub(super) fn reach_from(
    g: &BBox,
    e0: f64,
    e1: f64,
    corners: &[(f64, f64); 4],
    a0: f64,
    a1: f64,
) -> f64 {
    let mut r = e0.max(e1);
    for &(a, d) in corners {
        // A corner at p has a NaN angle and is in no sector.
        if a >= a0 - 1e-6 && a <= a1 + 1e-6 {
            r = r.max(d);
        }
    }
    // Generous margin: exit distances are computed in floating point.
    r * (1.0 + 1e-6) + (g.x1 - g.x0 + g.y1 - g.y0) * 1e-12
}

/// Distance from p (inside the box) to the box's boundary along (c, s).
#[inline]
pub(super) fn exit_distance(g: &BBox, p: Point, c: f64, s: f64) -> f64 {
    let mut t = f64::INFINITY;
    if c > 0.0 {
        t = t.min((g.x1 - p.x) / c);
    } else if c < 0.0 {
        t = t.min((g.x0 - p.x) / c);
    }
    if s > 0.0 {
        t = t.min((g.y1 - p.y) / s);
    } else if s < 0.0 {
        t = t.min((g.y0 - p.y) / s);
    }
    t.max(0.0)
}

/// The corners of the box seen from p: (angle in [0, 2 pi), distance); a
/// corner at p gets a NaN angle.
pub(super) fn box_corners(g: &BBox, p: Point) -> [(f64, f64); 4] {
    [(g.x0, g.y0), (g.x1, g.y0), (g.x1, g.y1), (g.x0, g.y1)].map(|(cx, cy)| {
        let (dx, dy) = (cx - p.x, cy - p.y);
        if dx == 0.0 && dy == 0.0 {
            return (f64::NAN, 0.0);
        }
        let mut a = fast_atan2(dy, dx);
        if a < 0.0 {
            a += 2.0 * PI;
        }
        (a, dx.hypot(dy))
    })
}
