//! Solid bodies: capsules of one creature that are not parent and child push each
//! other apart instead of passing through.
//!
//! Two capsules overlap by `r_a + r_b - d`, d the distance between their axis
//! segments (the closest points of two segments, Ericson, "Real-Time Collision
//! Detection", 2005, section 5.1.9). Where they overlap, a spring and damper along
//! the line between the closest points pushes the two parts apart at the middle of
//! the overlap: `f = k depth + c ramp depth'` (never pulling), equal and opposite
//! on the two, so it is an internal force like a joint's and keeps the body's
//! momentum. Its stiffness is that of a spring that moves the pair's reduced mass
//! with the time constant `CONTACT_TIME`: `k = m / T^2`, critically damped
//! (`c = 2 m / T`), so every contact is as quick for light parts as for heavy ones,
//! and the error-controlled steps resolve it (`crate::physics::integrator`). The
//! damper grows in over the first `RAMP_DEPTH` of overlap, so the force is
//! continuous as a contact starts.
//!
//! We chose our own segment test over parry3d (rapier's geometry crate, in the tree
//! for the rapier engine): the world needs only capsule against capsule, a few
//! dozen flops a pair, and the wasm build leaves rapier and parry out.
use crate::physics::exact::length;
use glam::{Quat, Vec3};

/// Time constant of a contact's spring (s).
pub const CONTACT_TIME: f32 = 0.0025;
/// How much deeper, as a share of the thinner part's radius, one adaptive physics
/// step may carry two parts into each other: a step that goes deeper is tried
/// again shorter (`crate::physics::world`), so a contact begins within a step its
/// spring can act in.
pub const STEP_SHARE: f32 = 0.05;
/// How far, as a share of the thinner part's radius beyond their gap, two parts may
/// close in one adaptive physics step at most, so that no step carries one through
/// the other before the check above can see it.
pub const STEP_REACH: f32 = 1.0;
/// Overlap (m) over which the contact's damper grows from nothing to full.
pub const RAMP_DEPTH: f32 = 0.005;

/// One pair of parts that may touch (neither is the other's parent).
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    pub a: usize,
    pub b: usize,
    pub stiffness: f32,
    pub damping: f32,
}

/// A capsule: its axis from `p` to `q` and its radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    pub p: Vec3,
    pub q: Vec3,
    pub radius: f32,
}

impl Capsule {
    /// The capsule of cylinder length `length` about `centre`, along `rotation`'s z.
    pub fn new(centre: Vec3, rotation: Quat, length: f32, radius: f32) -> Capsule {
        let half = rotation * Vec3::new(0.0, 0.0, 0.5 * length);
        Capsule {
            p: centre - half,
            q: centre + half,
            radius,
        }
    }
}

/// The closest points of segments `p1 q1` and `p2 q2` (Ericson 5.1.9).
pub fn closest_points(p1: Vec3, q1: Vec3, p2: Vec3, q2: Vec3) -> (Vec3, Vec3) {
    const EPS: f32 = 1e-12;
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.dot(d1);
    let e = d2.dot(d2);
    let f = d2.dot(r);
    let (s, t);
    if a <= EPS && e <= EPS {
        return (p1, p2);
    }
    if a <= EPS {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= EPS {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > EPS {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// How deep two capsules overlap (m; 0 if apart), the unit normal from `b` to `a`
/// and the middle of the overlap.
pub fn overlap(a: &Capsule, b: &Capsule) -> Option<(f32, Vec3, Vec3)> {
    // Bounding spheres first: most pairs are far apart.
    let (ca, cb) = ((a.p + a.q) * 0.5, (b.p + b.q) * 0.5);
    let reach = 0.5 * length(a.q - a.p) + a.radius + 0.5 * length(b.q - b.p) + b.radius;
    if (ca - cb).length_squared() >= reach * reach {
        return None;
    }
    let (x, y) = closest_points(a.p, a.q, b.p, b.q);
    let gap = x - y;
    let d = length(gap);
    let depth = a.radius + b.radius - d;
    if depth <= 0.0 {
        return None;
    }
    // Coincident axes: push along any direction normal to a's axis.
    let n = if d > 1e-9 {
        gap / d
    } else {
        (a.q - a.p).any_orthonormal_vector()
    };
    let middle = (x - n * a.radius + y + n * b.radius) * 0.5;
    Some((depth, n, middle))
}

/// How many joints lie between parts `a` and `b` in the tree (1 for parent and
/// child, 2 for siblings or a part and its grandparent).
pub fn joints_between(parents: &[Option<usize>], a: usize, b: usize) -> usize {
    let chain = |mut x: usize| {
        let mut c = vec![x];
        while let Some(p) = parents[x] {
            c.push(p);
            x = p;
        }
        c
    };
    let (ca, cb) = (chain(a), chain(b));
    for (i, x) in ca.iter().enumerate() {
        if let Some(j) = cb.iter().position(|y| y == x) {
            return i + j;
        }
    }
    usize::MAX
}

/// Near kin: parts at most `NEAR_KIN` joints apart (siblings, a grandparent, an
/// aunt, a cousin).
pub const NEAR_KIN: usize = 4;

/// The pairs of parts that may touch, given each part's parent and its capsule in
/// the first pose: all but parent and child, and but near kin (at most `NEAR_KIN`
/// joints apart: siblings, a grandparent, an aunt, a cousin) that overlap in the first pose.
/// Such a pair shares a joint region it can never leave (two parts hung at one
/// point of their parent overlap there whatever their angles, and so does a child
/// hung near that point with its aunt), so pushing them apart would only fight the
/// joints; they are treated as joined;
/// bodies are no longer born so (`crate::creature::development::Phenotype::overlap`), but
/// older files load and swim. Stiffness and damping from the pair's reduced mass
/// (see the module doc).
pub fn pairs(parents: &[Option<usize>], masses: &[f32], first: &[Capsule]) -> Vec<Pair> {
    let n = parents.len();
    let mut out = Vec::new();
    for a in 0..n {
        for b in (a + 1)..n {
            if parents[b] == Some(a) || parents[a] == Some(b) {
                continue;
            }
            if joints_between(parents, a, b) <= NEAR_KIN && overlap(&first[a], &first[b]).is_some()
            {
                continue;
            }
            let m = masses[a] * masses[b] / (masses[a] + masses[b]);
            out.push(Pair {
                a,
                b,
                stiffness: m / (CONTACT_TIME * CONTACT_TIME),
                damping: 2.0 * m / CONTACT_TIME,
            });
        }
    }
    out
}

/// The contact force on part `a` of `pair` (the opposite acts on `b`) and the point
/// it acts at, given both capsules and their velocities at that point; and the depth.
pub fn force(
    pair: &Pair,
    a: &Capsule,
    b: &Capsule,
    velocity_at: impl Fn(usize, Vec3) -> Vec3,
) -> Option<(Vec3, Vec3, f32)> {
    let (depth, n, at) = overlap(a, b)?;
    // How fast the overlap grows: the parts' velocities at the contact, towards each other.
    let closing = (velocity_at(pair.b, at) - velocity_at(pair.a, at)).dot(n);
    let ramp = (depth / RAMP_DEPTH).min(1.0);
    let push = (pair.stiffness * depth + pair.damping * ramp * closing).max(0.0);
    Some((n * push, at, depth))
}

/// The deepest overlap (m) of two parts that are not parent and child, in the pose
/// given by each part's centre, rotation, length and radius.
pub fn deepest(parents: &[Option<usize>], capsules: &[Capsule]) -> f32 {
    let mut worst = 0.0f32;
    for a in 0..capsules.len() {
        for b in (a + 1)..capsules.len() {
            if parents[b] == Some(a) || parents[a] == Some(b) {
                continue;
            }
            if let Some((d, _, _)) = overlap(&capsules[a], &capsules[b]) {
                worst = worst.max(d);
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_of_crossing_and_parallel_segments() {
        // Crossing at right angles, 1 apart in z.
        let (x, y) = closest_points(
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, -1.0, 1.0),
            Vec3::new(0.0, 1.0, 1.0),
        );
        assert!((x - Vec3::ZERO).length() < 1e-6 && (y - Vec3::new(0.0, 0.0, 1.0)).length() < 1e-6);
        // Parallel, overlapping in x: any pair of closest points is 0.5 apart.
        let (x, y) = closest_points(
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(1.5, 0.5, 0.0),
        );
        assert!(((x - y).length() - 0.5).abs() < 1e-6);
        // Beyond the ends: end to end.
        let (x, y) = closest_points(
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(3.0, 0.0, 0.0),
            Vec3::new(4.0, 0.0, 0.0),
        );
        assert!((x - Vec3::X).length() < 1e-6 && (y - Vec3::new(3.0, 0.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn overlapping_capsules_are_pushed_apart_along_the_line_between_them() {
        let a = Capsule::new(
            Vec3::new(0.0, 0.15, 0.0),
            Quat::from_rotation_y(1.5707964),
            1.0,
            0.1,
        );
        let b = Capsule::new(Vec3::ZERO, Quat::IDENTITY, 1.0, 0.1);
        let (depth, n, at) = overlap(&a, &b).expect("they overlap");
        assert!((depth - 0.05).abs() < 1e-5, "{depth}");
        assert!((n - Vec3::Y).length() < 1e-5, "{n}");
        assert!((at - Vec3::new(0.0, 0.075, 0.0)).length() < 1e-5, "{at}");
        let far = Capsule::new(Vec3::new(0.0, 0.3, 0.0), Quat::IDENTITY, 1.0, 0.1);
        assert!(overlap(&far, &b).is_none());
        let pair = Pair {
            a: 0,
            b: 1,
            stiffness: 1000.0,
            damping: 10.0,
        };
        // At rest: the spring alone; separating fast: never a pull.
        let (f, _, _) = force(&pair, &a, &b, |_, _| Vec3::ZERO).unwrap();
        assert!((f - Vec3::Y * 50.0).length() < 1e-2, "{f}");
        let (f, _, _) = force(&pair, &a, &b, |i, _| {
            if i == 0 {
                Vec3::Y * 100.0
            } else {
                Vec3::ZERO
            }
        })
        .unwrap();
        assert_eq!(f, Vec3::ZERO);
    }

    #[test]
    fn parent_and_child_are_never_a_pair() {
        let apart: Vec<Capsule> = (0..4)
            .map(|i| {
                Capsule::new(
                    Vec3::new(3.0 * i as f32, 0.0, 0.0),
                    Quat::IDENTITY,
                    1.0,
                    0.1,
                )
            })
            .collect();
        let p = pairs(
            &[None, Some(0), Some(1), Some(0)],
            &[1.0, 1.0, 2.0, 2.0],
            &apart,
        );
        let ab: Vec<(usize, usize)> = p.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(ab, vec![(0, 2), (1, 3), (2, 3)]);
        // Reduced mass 1 * 2 / 3.
        assert!((p[0].stiffness - (2.0 / 3.0) / (CONTACT_TIME * CONTACT_TIME)).abs() < 1e-2);
        // Siblings 1 and 3 hung at one point overlap there for good: not a pair. Part
        // 2 and its grandparent 0, apart, still are.
        let mut first = apart.clone();
        first[3] = first[1];
        let p = pairs(
            &[None, Some(0), Some(1), Some(0)],
            &[1.0, 1.0, 2.0, 2.0],
            &first,
        );
        let ab: Vec<(usize, usize)> = p.iter().map(|p| (p.a, p.b)).collect();
        assert_eq!(ab, vec![(0, 2), (2, 3)]);
        assert_eq!(joints_between(&[None, Some(0), Some(1), Some(0)], 2, 3), 3);
        assert_eq!(joints_between(&[None, Some(0), Some(1), Some(0)], 1, 3), 2);
    }
}
