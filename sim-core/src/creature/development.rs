//! Development: genotype to phenotype by the joining sequence of Figure 3.
//!
//! Starting at the root node, edges are followed breadth first (so the part cap cuts
//! the deepest parts, not one whole branch); a node may appear on one path from the
//! root at most `recursion_limit` times, which unrolls recursive edges as in Sims.
//! Growth stops at `MAX_PARTS` (10) parts. Each child gets the edge's scale factors
//! multiplied along its path, then clamped to Table 1's ranges.
//!
//! Joining sequence, for a parent capsule from its point 0 (z = 0) to its end point
//! (z = L): (a) the child's point 0 goes to (0, 0, Lpercent L) on the parent's axis;
//! (b) it turns about the parent's z axis by theta; (c) about its own y axis by phi;
//! (d) about its own z axis by delta. So the child's neutral orientation relative to
//! its parent is Rz(theta) Ry(phi) Rz(delta). With phi = 0 the child continues
//! straight on; with phi = pi/2 it sticks out sideways.
use crate::creature::genotype::Genotype;
use crate::physics::mass::{capsule_mass, MotorGains, Muscle};
use crate::creature::table1::{BODY_DENSITY, LENGTH, MAX_PARTS, RADIUS};
use glam::{Quat, Vec3};
use std::collections::VecDeque;

/// The developed body: capsules in their initial pose, joined into a tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Phenotype {
    pub parts: Vec<BodyPart>,
    /// Index of the part nearest the initial centre of mass (section 7.1).
    pub central: usize,
    /// Longest extent of the body (m): the largest distance between two surface points
    /// along the capsules' axes, caps included.
    pub body_length: f32,
    /// D of equation 1.
    pub cycle_duration: f32,
    /// True when growth stopped at `MAX_PARTS` with parts still to grow: the genome
    /// asks for a larger body than is built.
    pub cut_at_cap: bool,
}

/// One capsule of the developed body. Its frame has the origin at the capsule's
/// centre and z along its axis; point 0 is at z = -length/2.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPart {
    /// The genotype node it grew from.
    pub node: usize,
    pub length: f32,
    pub radius: f32,
    pub mass: f32,
    /// Principal moments of inertia about the centre, local axes.
    pub inertia: Vec3,
    /// Initial centre, with the body's initial centre of mass at the origin.
    pub position: Vec3,
    pub rotation: Quat,
    pub parent: Option<usize>,
    /// The joint to the parent (none for the root part).
    pub joint: Option<JointSpec>,
}

/// A joint between a part and its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// Attachment point in the parent's frame: Lpercent along its axis.
    pub parent_anchor: Vec3,
    /// Attachment point in the child's frame: its point 0.
    pub child_anchor: Vec3,
    /// The child's neutral orientation in the parent's frame (the joint's zero).
    pub neutral: Quat,
    pub dofs: Vec<Dof>,
}

/// One DOF: a rotation about the child's local axis `axis` (0 x, 1 y, 2 z), driven by
/// equation 1 through a PD motor.
#[derive(Clone, Debug, PartialEq)]
pub struct Dof {
    pub axis: usize,
    pub min: f32,
    pub max: f32,
    pub points: Vec<f32>,
    pub phase: f32,
    pub gains: MotorGains,
}

impl Phenotype {
    /// Each part's capsule in the first pose.
    pub fn capsules(&self) -> Vec<crate::physics::contact::Capsule> {
        self.parts
            .iter()
            .map(|p| {
                crate::physics::contact::Capsule::new(p.position, p.rotation, p.length, p.radius)
            })
            .collect()
    }

    /// The deepest overlap (m) in the first pose of two parts that are not parent
    /// and child; 0 if none. A body born overlapping is drawn or bred again (Sims
    /// discarded such creatures).
    pub fn overlap(&self) -> f32 {
        let parents: Vec<Option<usize>> = self.parts.iter().map(|p| p.parent).collect();
        crate::physics::contact::deepest(&parents, &self.capsules())
    }

    /// The deepest overlap in the first pose of two parts that push each other
    /// apart (the pairs of `crate::physics::contact::pairs`: not parent and child,
    /// and not near kin that share a joint region), as `(a, b, depth)`; none if
    /// no such pair overlaps.
    pub fn rest_overlap(&self) -> Option<(usize, usize, f32)> {
        let parents: Vec<Option<usize>> = self.parts.iter().map(|p| p.parent).collect();
        let masses: Vec<f32> = self.parts.iter().map(|p| p.mass).collect();
        let capsules = self.capsules();
        let mut worst: Option<(usize, usize, f32)> = None;
        for pair in crate::physics::contact::pairs(&parents, &masses, &capsules) {
            if let Some((d, _, _)) = crate::physics::contact::overlap(&capsules[pair.a], &capsules[pair.b]) {
                if worst.is_none_or(|w| d > w.2) {
                    worst = Some((pair.a, pair.b, d));
                }
            }
        }
        worst
    }

    /// Refuses, in one line naming the two parts and the overlap, a body whose
    /// parts overlap at rest deeper than their contact can push apart: two parts
    /// that push each other apart (see [`Phenotype::rest_overlap`]) whose axes lie
    /// closer than the thicker one's radius, so that one sits inside the other and
    /// the push has no side to push to, or is fought by the joints between them.
    /// Shallower overlaps load and are pushed apart in the first steps.
    pub fn check_solid(&self) -> Result<(), crate::error::InputError> {
        let Some((a, b, depth)) = self.rest_overlap() else {
            return Ok(());
        };
        let (ra, rb) = (self.parts[a].radius, self.parts[b].radius);
        if depth > ra.min(rb) {
            return Err(crate::error::InputError::new(
                "nodes",
                format!(
                    "body parts {a} and {b} (nodes {} and {}) overlap by {depth:.2} m at rest, more than the contact can push apart (at most {:.2} m, the thinner part's radius)",
                    self.parts[a].node,
                    self.parts[b].node,
                    ra.min(rb)
                ),
            ));
        }
        Ok(())
    }

    pub fn dofs(&self) -> usize {
        self.parts
            .iter()
            .filter_map(|p| p.joint.as_ref())
            .map(|j| j.dofs.len())
            .sum()
    }

    pub fn total_mass(&self) -> f32 {
        self.parts.iter().map(|p| p.mass).sum()
    }

    /// The same body turned by `rotation` about its centre of mass (the origin),
    /// then moved so that its centre of mass is at `com`.
    pub fn placed(mut self, rotation: Quat, com: Vec3) -> Phenotype {
        for p in self.parts.iter_mut() {
            p.position = rotation * p.position + com;
            p.rotation = (rotation * p.rotation).normalize();
        }
        self
    }

    /// The two end points (hemisphere centres) of a part, in the body frame.
    pub fn end_points(&self, i: usize) -> (Vec3, Vec3) {
        let p = &self.parts[i];
        let half = p.rotation * Vec3::new(0.0, 0.0, p.length / 2.0);
        (p.position - half, p.position + half)
    }
}

struct Pending {
    node: usize,
    parent: usize,
    edge: usize,
    length_scale: f32,
    radius_scale: f32,
    /// How often each node occurs on the path from the root to the parent, inclusive.
    counts: Vec<u8>,
}

/// Develops a validated genotype into its body. Never panics on a validated genotype.
pub fn develop(g: &Genotype) -> Phenotype {
    develop_with(g, &Muscle::default())
}

/// As [`develop`], the motors given by `muscle`.
pub fn develop_with(g: &Genotype, muscle: &Muscle) -> Phenotype {
    let mut parts: Vec<BodyPart> = Vec::with_capacity(MAX_PARTS);
    // Frames of parts with the origin at point 0, for the joining sequence.
    let mut starts: Vec<(Vec3, Quat)> = Vec::with_capacity(MAX_PARTS);
    let mut counts_of: Vec<Vec<u8>> = Vec::with_capacity(MAX_PARTS);

    let root = &g.nodes[g.root];
    let (m, i) = capsule_mass(root.radius, root.length, BODY_DENSITY);
    parts.push(BodyPart {
        node: g.root,
        length: root.length,
        radius: root.radius,
        mass: m,
        inertia: i,
        position: Vec3::new(0.0, 0.0, root.length / 2.0),
        rotation: Quat::IDENTITY,
        parent: None,
        joint: None,
    });
    starts.push((Vec3::ZERO, Quat::IDENTITY));
    let mut root_counts = vec![0u8; g.nodes.len()];
    root_counts[g.root] = 1;
    counts_of.push(root_counts);

    let mut queue: VecDeque<Pending> = VecDeque::new();
    let enqueue_children = |queue: &mut VecDeque<Pending>,
                            part: usize,
                            node: usize,
                            counts: &[u8],
                            scale: (f32, f32)| {
        for (ei, e) in g.edges.iter().enumerate() {
            if e.from != node {
                continue;
            }
            if (counts[e.to] as u32) < g.nodes[e.to].recursion_limit {
                queue.push_back(Pending {
                    node: e.to,
                    parent: part,
                    edge: ei,
                    length_scale: scale.0 * e.length_scale,
                    radius_scale: scale.1 * e.radius_scale,
                    counts: counts.to_vec(),
                });
            }
        }
    };
    enqueue_children(&mut queue, 0, g.root, &counts_of[0], (1.0, 1.0));

    let mut cut_at_cap = false;
    while let Some(p) = queue.pop_front() {
        if parts.len() >= MAX_PARTS {
            cut_at_cap = true;
            break;
        }
        let node = &g.nodes[p.node];
        let edge = &g.edges[p.edge];
        let parent = &parts[p.parent];
        let length = (node.length * p.length_scale).clamp(LENGTH.0, LENGTH.1);
        let radius = (node.radius * p.radius_scale).clamp(RADIUS.0, RADIUS.1);
        let (mass, inertia) = capsule_mass(radius, length, BODY_DENSITY);

        // Figure 3 (a)-(d).
        let neutral = Quat::from_rotation_z(edge.theta)
            * Quat::from_rotation_y(edge.phi)
            * Quat::from_rotation_z(edge.delta);
        let (pstart, prot) = starts[p.parent];
        let attach = pstart + prot * Vec3::new(0.0, 0.0, edge.l_percent * parent.length);
        let rotation = (prot * neutral).normalize();
        let position = attach + rotation * Vec3::new(0.0, 0.0, length / 2.0);

        let parent_anchor = Vec3::new(0.0, 0.0, (edge.l_percent - 0.5) * parent.length);
        let child_anchor = Vec3::new(0.0, 0.0, -length / 2.0);
        let parent_radius = parent.radius;
        let dofs = node
            .dofs
            .iter()
            .enumerate()
            .map(|(axis, d)| {
                // Child's inertia about this axis through its point 0.
                let lever = if axis == 2 { 0.0 } else { length / 2.0 };
                let about_joint = inertia[axis] + mass * lever * lever;
                Dof {
                    axis,
                    min: d.min,
                    max: d.max,
                    points: d.controller.points.clone(),
                    phase: d.controller.phase,
                    // Set from the joint's effective inertia once the body is grown.
                    gains: MotorGains::for_joint(
                        &Muscle::default(),
                        parent_radius,
                        radius,
                        about_joint,
                    ),
                }
            })
            .collect();

        let index = parts.len();
        let mut counts = p.counts;
        counts[p.node] = counts[p.node].saturating_add(1);
        parts.push(BodyPart {
            node: p.node,
            length,
            radius,
            mass,
            inertia,
            position,
            rotation,
            parent: Some(p.parent),
            joint: Some(JointSpec {
                parent_anchor,
                child_anchor,
                neutral,
                dofs,
            }),
        });
        starts.push((attach, rotation));
        let scale = (p.length_scale, p.radius_scale);
        enqueue_children(&mut queue, index, p.node, &counts, scale);
        counts_of.push(counts);
    }

    // Put the initial centre of mass at the origin.
    let total: f32 = parts.iter().map(|p| p.mass).sum();
    let com = parts.iter().map(|p| p.position * p.mass).sum::<Vec3>() / total;
    for p in parts.iter_mut() {
        p.position -= com;
    }
    let central = parts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.position.length().total_cmp(&b.1.position.length()))
        .map(|(i, _)| i)
        .unwrap_or(0);

    let mut ph = Phenotype {
        parts,
        central,
        body_length: 0.0,
        cycle_duration: g.cycle_duration,
        cut_at_cap,
    };
    ph.body_length = longest_extent(&ph);
    set_motor_gains(&mut ph, muscle);
    ph
}

/// Every DOF's motor from the muscle and the joint's effective inertia: how the
/// free-floating body, at rest in this pose, answers a torque on that joint alone
/// (`1 / (M^-1)_ii`; see `crate::physics::mass::Muscle`).
fn set_motor_gains(ph: &mut Phenotype, muscle: &Muscle) {
    let skeleton = crate::physics::Skeleton::new(ph, crate::physics::world::VIRTUAL_LINK_MASS, true, true);
    let inverse = crate::physics::hinge_inverse_inertias(&skeleton);
    let mut h = 0;
    for i in 0..ph.parts.len() {
        let Some(parent) = ph.parts[i].parent else {
            continue;
        };
        let (pr, r) = (ph.parts[parent].radius, ph.parts[i].radius);
        let Some(joint) = ph.parts[i].joint.as_mut() else {
            continue;
        };
        for d in &mut joint.dofs {
            let m = inverse[h];
            let inertia = if m > 0.0 && m.is_finite() {
                1.0 / m
            } else {
                d.gains.inertia
            };
            d.gains = MotorGains::for_joint(muscle, pr, r, inertia);
            h += 1;
        }
    }
}

/// Largest distance between two capsule end points plus both radii.
fn longest_extent(ph: &Phenotype) -> f32 {
    let n = ph.parts.len();
    let mut best = 0.0f32;
    for i in 0..n {
        let (a0, a1) = ph.end_points(i);
        for j in i..n {
            let (b0, b1) = ph.end_points(j);
            let r = ph.parts[i].radius + ph.parts[j].radius;
            for a in [a0, a1] {
                for b in [b0, b1] {
                    best = best.max(a.distance(b) + r);
                }
            }
        }
    }
    best
}
