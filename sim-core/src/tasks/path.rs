//! The path a creature follows in stage 2: a piecewise linear curve in 3D (section
//! 7.1), read from the contract's path file, and the target point of Figure 7.
use crate::error::{parse_json, InputError};
use crate::creature::genotype::check_header;
use glam::Vec3;
use serde::{Deserialize, Serialize};

pub const PATH_FORMAT: &str = "evoswim-path";
pub const PATH_VERSION: u32 = 1;
/// Ours: bounds that keep a path file from eating memory or time.
pub const MAX_POINTS: usize = 10_000;
pub const MAX_COORDINATE: f32 = 10_000.0;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathFile {
    pub format: String,
    pub version: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub points: Vec<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
}

/// A validated path with its arc lengths.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub points: Vec<Vec3>,
    /// Arc length from the first point to each point.
    pub arc: Vec<f32>,
}

/// Where a point is nearest the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Segment index (from point `segment` to `segment + 1`).
    pub segment: usize,
    /// The nearest point of the path.
    pub point: Vec3,
    pub distance: f32,
    /// Arc length of the nearest point from the start.
    pub arc: f32,
}

impl Path {
    /// Parses and validates untrusted path JSON.
    pub fn from_json(text: &str) -> Result<Path, InputError> {
        let value: serde_json::Value = parse_json(text)?;
        check_header(&value, PATH_FORMAT, PATH_VERSION)?;
        if let Some(n) = value
            .get("points")
            .and_then(|p| p.as_array())
            .map(|a| a.len())
        {
            if n > MAX_POINTS {
                return Err(InputError::new(
                    "points",
                    format!("has {n} points; at most {MAX_POINTS}"),
                ));
            }
        }
        let file: PathFile = parse_json(text)?;
        Path::new(file.points.iter().map(|p| Vec3::from(*p)).collect())
    }

    /// A path through `points`; repeated consecutive points are dropped.
    pub fn new(points: Vec<Vec3>) -> Result<Path, InputError> {
        if points.len() > MAX_POINTS {
            return Err(InputError::new(
                "points",
                format!("has {} points; at most {MAX_POINTS}", points.len()),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            for k in 0..3 {
                crate::error::check_range(
                    &format!("points[{i}][{k}]"),
                    p[k],
                    (-MAX_COORDINATE, MAX_COORDINATE),
                )?;
            }
        }
        let mut kept: Vec<Vec3> = Vec::with_capacity(points.len());
        for p in points {
            if kept.last().is_none_or(|q| q.distance(p) > 1e-6) {
                kept.push(p);
            }
        }
        if kept.len() < 2 {
            return Err(InputError::new(
                "points",
                "needs at least two distinct points",
            ));
        }
        let mut arc = vec![0.0];
        for w in kept.windows(2) {
            arc.push(arc.last().unwrap() + w[0].distance(w[1]));
        }
        Ok(Path { points: kept, arc })
    }

    pub fn to_file(&self, name: Option<String>) -> PathFile {
        PathFile {
            format: PATH_FORMAT.into(),
            version: PATH_VERSION,
            name,
            points: self.points.iter().map(|p| p.to_array()).collect(),
            provenance: None,
        }
    }

    pub fn length(&self) -> f32 {
        *self.arc.last().unwrap()
    }

    pub fn segments(&self) -> usize {
        self.points.len() - 1
    }

    /// Unit direction of segment `i`.
    pub fn direction(&self, i: usize) -> Vec3 {
        (self.points[i + 1] - self.points[i]).normalize()
    }

    /// The nearest point of the path to `x` (the first segment on a tie).
    pub fn nearest(&self, x: Vec3) -> Nearest {
        let mut best = Nearest {
            segment: 0,
            point: self.points[0],
            distance: f32::INFINITY,
            arc: 0.0,
        };
        for i in 0..self.segments() {
            let (a, b) = (self.points[i], self.points[i + 1]);
            let ab = b - a;
            let t = ((x - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            let p = a + ab * t;
            let d = p.distance(x);
            if d < best.distance {
                best = Nearest {
                    segment: i,
                    point: p,
                    distance: d,
                    arc: self.arc[i] + t * ab.length(),
                };
            }
        }
        best
    }

    /// The nearest point to `x` of the stretch of the path between arc lengths
    /// `from` and `to` (clamped to the path; the first such point on a tie). This
    /// is the "branch" of a path that crosses or passes near itself: a point on
    /// another stretch, however near, is not seen.
    pub fn nearest_between(&self, x: Vec3, from: f32, to: f32) -> Nearest {
        let (from, to) = (from.clamp(0.0, self.length()), to.clamp(0.0, self.length()));
        let to = to.max(from);
        // The first segment that ends at or after `from`.
        let first = self
            .arc
            .partition_point(|a| *a < from)
            .clamp(1, self.points.len() - 1)
            - 1;
        let mut best = Nearest {
            segment: first,
            point: self.point_at(from),
            distance: f32::INFINITY,
            arc: from,
        };
        for i in first..self.segments() {
            let (a0, a1) = (self.arc[i], self.arc[i + 1]);
            if a0 > to {
                break;
            }
            let (a, b) = (self.points[i], self.points[i + 1]);
            let ab = b - a;
            let len = a1 - a0;
            if len <= 0.0 {
                continue;
            }
            // This segment's share of [from, to], as fractions of it.
            let lo = ((from - a0) / len).clamp(0.0, 1.0);
            let hi = ((to - a0) / len).clamp(0.0, 1.0);
            let t = ((x - a).dot(ab) / ab.length_squared()).clamp(lo, hi);
            let p = a + ab * t;
            let d = p.distance(x);
            if d < best.distance {
                best = Nearest {
                    segment: i,
                    point: p,
                    distance: d,
                    arc: (a0 + t * len).clamp(from, to),
                };
            }
        }
        best
    }

    /// Moves `reached` (an arc length) forward along the path: to the point of the
    /// path nearest `x` among those at most `step` ahead of `reached`, if that point
    /// is within `reach` of `x`; else it stays. So the reached arc moves only along
    /// the path, only through points the creature came within `reach` of, and by at
    /// most `step` a call (the distance the creature swam in that step): a creature
    /// near a later turn of a spiral, a crossing of a figure eight or the far side of
    /// a zigzag has not swum the path between. Returns the new arc.
    pub fn advance(&self, reached: f32, x: Vec3, reach: f32, step: f32) -> f32 {
        // A step of 0 (or not a number) moves nothing.
        if step.is_nan() || step <= 0.0 {
            return reached;
        }
        let near = self.nearest_between(x, reached, reached + step);
        if near.distance <= reach && near.arc > reached {
            near.arc
        } else {
            reached
        }
    }

    /// The point at arc length `s` from the start (clamped to the path).
    pub fn point_at(&self, s: f32) -> Vec3 {
        let s = s.clamp(0.0, self.length());
        let i = self
            .arc
            .partition_point(|a| *a <= s)
            .clamp(1, self.points.len() - 1)
            - 1;
        let len = self.arc[i + 1] - self.arc[i];
        let t = if len > 0.0 {
            (s - self.arc[i]) / len
        } else {
            0.0
        };
        self.points[i] + (self.points[i + 1] - self.points[i]) * t
    }

    /// The target point of Figure 7 for a centre of mass at `com` moving with
    /// `velocity`, the nearest segment taken over the whole path (see
    /// [`Path::target_from`]; a follower takes it on the branch it is on).
    pub fn target(&self, com: Vec3, velocity: Vec3) -> (Vec3, Nearest) {
        let near = self.nearest(com);
        (self.target_from(com, velocity, near).0, near)
    }

    /// The target point of Figure 7 from `near`, the point of the path taken as
    /// nearest the centre of mass at `com` moving with `velocity`, and its arc
    /// length: the target is where the path, followed forward from `near`, meets
    /// the plane normal to `near`'s segment through the tip of the velocity vector
    /// drawn from the centre of mass (`com + velocity * 1 s`). A faster creature
    /// looks further ahead. If the tip lies behind `near` (at rest, or swimming
    /// backwards) the target is `near`'s point. The path is followed for at most
    /// twice the plane's distance ahead of `near`: where it turns away before
    /// meeting the plane (a corner sharper than the look-ahead; the paper does not
    /// say), the target is the point that distance along the path, round the
    /// corner, and never a far stretch that happens to cross the plane, nor the
    /// path's end (on a loop, its start). Past the path's end: its last point.
    pub fn target_from(&self, com: Vec3, velocity: Vec3, near: Nearest) -> (Vec3, f32) {
        let n = self.direction(near.segment);
        let tip = com + velocity;
        let side = |p: Vec3| (p - tip).dot(n);
        let (mut prev, mut prev_arc) = (near.point, near.arc);
        let mut prev_side = side(prev);
        if prev_side >= 0.0 {
            return (near.point, near.arc);
        }
        let look = -prev_side;
        let budget = near.arc + 2.0 * look;
        for j in (near.segment + 1)..self.points.len() {
            if prev_arc > budget {
                break;
            }
            let p = self.points[j];
            let s = side(p);
            if s >= 0.0 {
                let t = prev_side / (prev_side - s);
                let arc = prev_arc + (self.arc[j] - prev_arc) * t;
                if arc <= budget {
                    return (prev + (p - prev) * t, arc);
                }
                break;
            }
            prev = p;
            prev_arc = self.arc[j];
            prev_side = s;
        }
        let arc = (near.arc + look).min(self.length());
        (self.point_at(arc), arc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(points: &[[f32; 3]]) -> Path {
        Path::new(points.iter().map(|p| Vec3::from(*p)).collect()).unwrap()
    }

    #[test]
    fn target_on_a_straight_segment_looks_ahead_by_the_velocity() {
        let p = path(&[[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]]);
        let (t, near) = p.target(Vec3::new(2.0, 1.0, 0.0), Vec3::new(1.5, 0.0, 0.0));
        assert!(t.distance(Vec3::new(3.5, 0.0, 0.0)) < 1e-5, "{t}");
        assert!((near.distance - 1.0).abs() < 1e-6);
        assert!((near.arc - 2.0).abs() < 1e-6);
        // Sideways velocity does not look ahead.
        let (t, _) = p.target(Vec3::new(2.0, 1.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
        assert!(t.distance(Vec3::new(2.0, 0.0, 0.0)) < 1e-5);
    }

    #[test]
    fn target_turns_the_corner() {
        // An L: along x to (4,0,0), then along y.
        let p = path(&[[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [4.0, 10.0, 0.0]]);
        // At x = 3 moving at 3 m/s along x: the plane x = 6 is never reached by the
        // second leg (x stays 4): the tip is beyond the corner, so the target is the
        // point 3 m along the path, round the corner (not the path's end).
        let (t, _) = p.target(Vec3::new(3.0, 0.0, 0.0), Vec3::new(3.0, 0.0, 0.0));
        assert!(t.distance(Vec3::new(4.0, 2.0, 0.0)) < 1e-5, "{t}");
        // A loop: a square that ends at its start. Round its first corner the target
        // is on the second side, not the loop's end (its start).
        let sq = path(&[[0.0, 0.0, 0.0], [8.0, 0.0, 0.0], [8.0, 8.0, 0.0], [0.0, 8.0, 0.0], [0.0, 0.0, 0.0]]);
        let near = sq.nearest_between(Vec3::new(7.5, 0.2, 0.0), 7.0, 10.0);
        let (t, arc) = sq.target_from(Vec3::new(7.5, 0.2, 0.0), Vec3::new(1.0, 0.0, 0.0), near);
        assert!(t.distance(Vec3::new(8.0, 0.5, 0.0)) < 1e-5 && (arc - 8.5).abs() < 1e-5, "{t} {arc}");
        // Moving at 0.5 m/s the plane x = 3.5 cuts the first leg.
        let (t, _) = p.target(Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.5, 0.0, 0.0));
        assert!(t.distance(Vec3::new(3.5, 0.0, 0.0)) < 1e-5);
        // Past the corner, nearest the second leg: it looks up the y leg.
        let (t, near) = p.target(Vec3::new(4.5, 2.0, 0.0), Vec3::new(0.0, 2.0, 0.0));
        assert_eq!(near.segment, 1);
        assert!(t.distance(Vec3::new(4.0, 4.0, 0.0)) < 1e-5, "{t}");
    }

    #[test]
    fn target_at_rest_and_at_the_end() {
        let p = path(&[[0.0, 0.0, 0.0], [0.0, 0.0, 5.0]]);
        let (t, _) = p.target(Vec3::new(1.0, 0.0, 2.0), Vec3::ZERO);
        assert!(t.distance(Vec3::new(0.0, 0.0, 2.0)) < 1e-6);
        let (t, _) = p.target(Vec3::new(0.0, 0.0, 4.5), Vec3::new(0.0, 0.0, 3.0));
        assert_eq!(t, Vec3::new(0.0, 0.0, 5.0));
        // Beyond the end, nearest point is the end.
        let (t, near) = p.target(Vec3::new(0.0, 0.0, 9.0), Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(t, Vec3::new(0.0, 0.0, 5.0));
        assert!((near.arc - 5.0).abs() < 1e-6);
    }

    #[test]
    fn progress_follows_the_path_and_does_not_jump_turns() {
        // A hairpin: out along x 10 m, back 1 m away. Being near the return leg early
        // does not count as having swum the first leg.
        let p = path(&[
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [10.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ]);
        let mut reached = 0.0;
        reached = p.advance(reached, Vec3::new(0.5, 0.9, 0.0), 1.0, 3.0);
        assert!(reached <= 0.5 + 1e-6, "{reached}");
        let mut prev = Vec3::new(0.5, 0.9, 0.0);
        for k in 0..=22 {
            let x = Vec3::new(k as f32 * 0.5, 0.2, 0.0);
            reached = p.advance(reached, x, 1.0, x.distance(prev));
            prev = x;
        }
        assert!((reached - 10.2).abs() < 0.3, "{reached}");
        // Far from the path nothing is reached.
        assert_eq!(p.advance(0.0, Vec3::new(5.0, 20.0, 0.0), 1.0, 3.0), 0.0);
        assert_eq!(p.point_at(10.5), Vec3::new(10.0, 0.5, 0.0));
    }

    #[test]
    fn the_reached_arc_moves_no_further_than_the_step_and_only_to_points_approached() {
        let p = path(&[[0.0, 0.0, 0.0], [20.0, 0.0, 0.0]]);
        // Half a metre ahead, on the path: the arc moves by the step only.
        assert!((p.advance(0.0, Vec3::new(0.5, 0.0, 0.0), 1.0, 0.1) - 0.1).abs() < 1e-6);
        // Five metres ahead, beyond reach of every point within a step: nothing.
        assert_eq!(p.advance(0.0, Vec3::new(5.0, 0.0, 0.0), 1.0, 0.1), 0.0);
        // Standing still moves nothing, however near the path.
        assert_eq!(p.advance(2.0, Vec3::new(2.5, 0.0, 0.0), 1.0, 0.0), 2.0);
        // Beside the path: the foot, not the furthest point within reach.
        assert!((p.advance(0.0, Vec3::new(0.3, 0.5, 0.0), 1.0, 1.0) - 0.3).abs() < 1e-6);
        // Behind the reached arc: it stays.
        assert_eq!(p.advance(4.0, Vec3::new(1.0, 0.0, 0.0), 1.0, 1.0), 4.0);
    }

    #[test]
    fn the_branch_is_the_stretch_between_two_arcs() {
        // Out along x and back along the same line.
        let p = path(&[[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
        let x = Vec3::new(3.0, 0.5, 0.0);
        assert!((p.nearest_between(x, 0.0, 5.0).arc - 3.0).abs() < 1e-5);
        assert!((p.nearest_between(x, 12.0, 20.0).arc - 17.0).abs() < 1e-5);
        // Outside the stretch: its nearer end.
        let n = p.nearest_between(x, 5.0, 6.0);
        assert!((n.arc - 5.0).abs() < 1e-5 && n.point.distance(Vec3::new(5.0, 0.0, 0.0)) < 1e-5);
        assert_eq!(p.nearest_between(x, 25.0, 30.0).arc, 20.0);
        // The target looks ahead along the branch it is given: on the way back it
        // runs towards the start.
        let back = p.nearest_between(x, 12.0, 20.0);
        let (t, arc) = p.target_from(x, Vec3::new(-1.0, 0.0, 0.0), back);
        assert!(t.distance(Vec3::new(2.0, 0.0, 0.0)) < 1e-5 && (arc - 18.0).abs() < 1e-5, "{t} {arc}");
    }

    #[test]
    fn bad_paths_are_refused() {
        assert!(
            Path::from_json(r#"{"format":"evoswim-path","version":1,"points":[[0,0,0]]}"#).is_err()
        );
        assert!(Path::from_json(
            r#"{"format":"evoswim-path","version":1,"points":[[0,0,0],[0,0,0]]}"#
        )
        .is_err());
        assert!(Path::from_json(
            r#"{"format":"evoswim-path","version":2,"points":[[0,0,0],[1,0,0]]}"#
        )
        .is_err());
        assert!(Path::from_json(
            r#"{"format":"evoswim-genome","version":1,"points":[[0,0,0],[1,0,0]]}"#
        )
        .is_err());
        assert!(Path::from_json(
            r#"{"format":"evoswim-path","version":1,"points":[[0,0],[1,0,0]]}"#
        )
        .is_err());
        assert!(Path::from_json(
            r#"{"format":"evoswim-path","version":1,"points":[[0,0,1e39],[1,0,0]]}"#
        )
        .is_err());
        let ok =
            Path::from_json(r#"{"format":"evoswim-path","version":1,"points":[[0,0,0],[3,4,0]]}"#)
                .unwrap();
        assert_eq!(ok.length(), 5.0);
    }
}
