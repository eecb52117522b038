//! Exact geometric predicates. Every orientation test goes through
//! Shewchuk's adaptive-precision `orient2d` (the `robust` crate), so the
//! answers are exact for any f64 input.

use crate::geometry::points::{Edge, Point};
use std::cmp::Ordering;

/// Sign of the orientation of (a, b, c): `Greater` = counter-clockwise (left
/// turn), `Less` = clockwise, `Equal` = collinear. Exact.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> Ordering {
    let d = robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    );
    if d > 0.0 {
        Ordering::Greater
    } else if d < 0.0 {
        Ordering::Less
    } else {
        Ordering::Equal
    }
}

/// Twice the signed area of (a, b, c) as the adaptive-precision value (sign exact).
#[inline]
pub fn orient_value(a: Point, b: Point, c: Point) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

/// Is `p` (collinear with a, b by assumption) strictly between `a` and `b`?
#[inline]
fn strictly_between(a: Point, b: Point, p: Point) -> bool {
    // Exact: comparisons of f64 coordinates.
    if a.x != b.x {
        (a.x < p.x && p.x < b.x) || (b.x < p.x && p.x < a.x)
    } else {
        (a.y < p.y && p.y < b.y) || (b.y < p.y && p.y < a.y)
    }
}

/// Does the closed segment a-b contain point p in its relative interior? Exact.
#[inline]
pub fn point_in_segment_interior(a: Point, b: Point, p: Point) -> bool {
    orient(a, b, p) == Ordering::Equal && strictly_between(a, b, p)
}

/// How two segments between input points relate. Segments are given by their
/// endpoints' indices so that a shared endpoint is recognised by index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentRelation {
    /// No common point.
    Disjoint,
    /// They share exactly one endpoint and nothing else.
    SharedEndpoint,
    /// The interiors cross in a single point.
    ProperCrossing,
    /// An endpoint of one lies in the interior of the other (an edge passing
    /// through an input point, or collinear overlap). Not allowed in a
    /// triangulation.
    Touching,
    /// The same segment.
    Identical,
}

/// Classify segments (a,b) and (c,d), with points `pa, pb, pc, pd`. Exact.
pub fn segment_relation(
    (a, pa): (usize, Point),
    (b, pb): (usize, Point),
    (c, pc): (usize, Point),
    (d, pd): (usize, Point),
) -> SegmentRelation {
    let same_ends = (a == c && b == d) || (a == d && b == c);
    if same_ends {
        return SegmentRelation::Identical;
    }
    let shared = a == c || a == d || b == c || b == d;
    if shared {
        // Shared endpoint: the only other contact possible is collinear overlap,
        // i.e. the far endpoint of one lies inside the other.
        let (o, p, q) = if a == c {
            (pa, pb, pd)
        } else if a == d {
            (pa, pb, pc)
        } else if b == c {
            (pb, pa, pd)
        } else {
            (pb, pa, pc)
        };
        if orient(o, p, q) == Ordering::Equal {
            // Same direction from o means overlap.
            // Collinear with o: same direction iff the coordinate differences
            // have the same signs (subtraction keeps the sign exactly).
            let sx = (p.x - o.x).partial_cmp(&0.0) == (q.x - o.x).partial_cmp(&0.0);
            let sy = (p.y - o.y).partial_cmp(&0.0) == (q.y - o.y).partial_cmp(&0.0);
            let same_dir = sx && sy;
            if same_dir {
                return SegmentRelation::Touching;
            }
        }
        return SegmentRelation::SharedEndpoint;
    }
    let o1 = orient(pa, pb, pc);
    let o2 = orient(pa, pb, pd);
    if o1 == o2 && o1 != Ordering::Equal {
        // c and d strictly on one side of the line ab (the common case).
        return SegmentRelation::Disjoint;
    }
    let o3 = orient(pc, pd, pa);
    let o4 = orient(pc, pd, pb);
    if o1 != Ordering::Equal
        && o2 != Ordering::Equal
        && o3 != Ordering::Equal
        && o4 != Ordering::Equal
    {
        if o1 != o2 && o3 != o4 {
            return SegmentRelation::ProperCrossing;
        }
        return SegmentRelation::Disjoint;
    }
    if (o1 == Ordering::Equal && strictly_between(pa, pb, pc))
        || (o2 == Ordering::Equal && strictly_between(pa, pb, pd))
        || (o3 == Ordering::Equal && strictly_between(pc, pd, pa))
        || (o4 == Ordering::Equal && strictly_between(pc, pd, pb))
    {
        return SegmentRelation::Touching;
    }
    SegmentRelation::Disjoint
}

/// True if segments (a,b) and (c,d) cannot both be edges of one
/// triangulation: a proper crossing, a touch, or an overlap.
#[inline]
pub fn segments_conflict(
    a: (usize, Point),
    b: (usize, Point),
    c: (usize, Point),
    d: (usize, Point),
) -> bool {
    matches!(
        segment_relation(a, b, c, d),
        SegmentRelation::ProperCrossing | SegmentRelation::Touching
    )
}

/// [`segments_conflict`] for two edges of the point set `pts`.
#[inline]
pub fn edges_conflict(pts: &[Point], e: Edge, f: Edge) -> bool {
    segments_conflict(
        (e.a(), pts[e.a()]),
        (e.b(), pts[e.b()]),
        (f.a(), pts[f.a()]),
        (f.b(), pts[f.b()]),
    )
}

/// 0 for directions in the upper half-plane [0, pi), 1 for [pi, 2 pi).
/// Exact: the sign of a rounded f64 difference is the sign of the exact one.
#[inline]
fn half_plane(o: Point, p: Point) -> u8 {
    let dy = p.y - o.y;
    if dy > 0.0 || (dy == 0.0 && p.x > o.x) {
        0
    } else {
        1
    }
}

/// Exact counter-clockwise angular order of directions o->a and o->b,
/// starting from the positive x axis. `Equal` iff the same direction.
#[inline]
pub fn cmp_angle(o: Point, a: Point, b: Point) -> Ordering {
    half_plane(o, a)
        .cmp(&half_plane(o, b))
        .then_with(|| orient(o, b, a))
}

#[cfg(test)]
mod tests {
    use super::*;
    fn p(x: f64, y: f64) -> Point {
        Point { x, y }
    }
    #[test]
    fn angular_order_starts_at_the_positive_x_axis() {
        let o = p(0.5, 0.5);
        let ccw = [
            p(1.5, 0.5),
            p(1.5, 1.5),
            p(0.5, 1.5),
            p(-0.5, 0.5),
            p(0.5, -0.5),
            p(1.5, -0.5),
        ];
        for (i, &a) in ccw.iter().enumerate() {
            for (j, &b) in ccw.iter().enumerate() {
                assert_eq!(cmp_angle(o, a, b), i.cmp(&j), "{i} vs {j}");
            }
        }
        // Same direction, another distance: equal.
        assert_eq!(cmp_angle(o, p(2.5, 2.5), p(1.5, 1.5)), Ordering::Equal);
    }
    #[test]
    fn relations() {
        let a = (0, p(0.0, 0.0));
        let b = (1, p(2.0, 2.0));
        let c = (2, p(0.0, 2.0));
        let d = (3, p(2.0, 0.0));
        let e = (4, p(1.0, 1.0));
        let f = (5, p(3.0, 3.0));
        assert_eq!(
            segment_relation(a, b, c, d),
            SegmentRelation::ProperCrossing
        );
        assert_eq!(
            segment_relation(a, c, c, b),
            SegmentRelation::SharedEndpoint
        );
        assert_eq!(segment_relation(a, b, c, e), SegmentRelation::Touching);
        assert_eq!(
            segment_relation(a, b, b, f),
            SegmentRelation::SharedEndpoint
        );
        assert_eq!(segment_relation(a, f, a, b), SegmentRelation::Touching);
        assert_eq!(segment_relation(a, c, b, d), SegmentRelation::Disjoint);
        assert_eq!(segment_relation(a, b, b, a), SegmentRelation::Identical);
        assert!(point_in_segment_interior(a.1, b.1, e.1));
        assert!(!point_in_segment_interior(a.1, b.1, f.1));
    }
    #[test]
    fn exact_near_collinear() {
        // Classic: floating-point naive orientation fails here.
        let a = p(0.5, 0.5);
        let b = p(12.0, 12.0);
        let c = p(24.0, 24.0);
        assert_eq!(orient(a, b, c), Ordering::Equal);
        let c2 = p(24.0, 24.000000000000004);
        assert_eq!(orient(a, b, c2), Ordering::Greater);
    }
}
