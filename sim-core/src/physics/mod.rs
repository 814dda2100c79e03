//! The physics and the water: the world of one creature ([`world`]: an
//! articulated body, zero gravity, [`drag`] on every capsule, muscles), each
//! capsule's mass and each muscle's strength ([`mass`]), square roots identical
//! on every target ([`exact`]); and, in this module, the articulated body's
//! mechanics behind one interface, with two engines:
//!
//! - [`EngineKind::Featherstone`] (the default): our own articulated-body algorithm
//!   in reduced coordinates ([`featherstone`]), O(links) a step.
//! - `EngineKind::Rapier` (cargo feature `rapier`, on by default, off in the wasm
//!   build): rapier3d's reduced-coordinate multibody (`rapier`), which builds and
//!   factorises a dense mass matrix every step. It is kept as an independent check
//!   of the first (`tests/engines.rs` steps the same creatures in both) and for
//!   comparison in the benchmarks.
//!
//! Both get the same [`Skeleton`]: the phenotype's parts, then the virtual links
//! between the hinges of one joint, and one hinge per joint DOF. Bodies are indexed
//! parts first, then virtual links; hinges in joint order, then DOF order.
pub mod contact;
pub mod drag;
pub mod exact;
pub mod featherstone;
pub mod integrator;
pub mod mass;
#[cfg(feature = "rapier")]
pub mod rapier;
pub mod spatial;
pub mod world;

use crate::creature::development::Phenotype;
use featherstone::{Articulation, LinkSpec, LinkState};
use glam::{Quat, Vec3};

/// Which engine steps the body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EngineKind {
    #[default]
    Featherstone,
    #[cfg(feature = "rapier")]
    Rapier,
}

impl EngineKind {
    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Featherstone => "featherstone",
            #[cfg(feature = "rapier")]
            EngineKind::Rapier => "rapier",
        }
    }

    pub fn from_name(name: &str) -> Option<EngineKind> {
        match name {
            "featherstone" => Some(EngineKind::Featherstone),
            #[cfg(feature = "rapier")]
            "rapier" => Some(EngineKind::Rapier),
            _ => None,
        }
    }
}

/// One rigid body of the skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    pub mass: f32,
    /// Principal moments of inertia about the centre (local axes).
    pub inertia: Vec3,
    pub position: Vec3,
    pub rotation: Quat,
}

/// One hinge: `child`'s frame turns about its local `axis` relative to the joint
/// frame `frame1` fixed in `parent`.
#[derive(Clone, Debug, PartialEq)]
pub struct HingeSpec {
    pub parent: usize,
    pub child: usize,
    /// The joint frame in the parent's frame: centre and orientation.
    pub anchor: Vec3,
    pub frame: Quat,
    /// The joint centre in the child's frame.
    pub child_anchor: Vec3,
    /// 0 x, 1 y, 2 z.
    pub axis: usize,
    pub limits: Option<(f32, f32)>,
    /// The motor's damping (0 when the motors are off).
    pub damping: f32,
}

/// The bodies and hinges of a developed creature.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    pub bodies: Vec<BodySpec>,
    pub hinges: Vec<HingeSpec>,
}

impl Skeleton {
    /// Parts, then a virtual link of `virtual_link_mass` of the child's mass between
    /// each two hinges of one joint (see `crate::physics::world`).
    pub fn new(
        phenotype: &Phenotype,
        virtual_link_mass: f32,
        joint_limits: bool,
        motors: bool,
    ) -> Skeleton {
        let mut bodies: Vec<BodySpec> = phenotype
            .parts
            .iter()
            .map(|p| BodySpec {
                mass: p.mass,
                inertia: p.inertia,
                position: p.position,
                rotation: p.rotation,
            })
            .collect();
        let mut hinges = Vec::new();
        for (i, p) in phenotype.parts.iter().enumerate() {
            let (Some(parent), Some(joint)) = (p.parent, p.joint.as_ref()) else {
                continue;
            };
            let joint_pos = p.position + p.rotation * joint.child_anchor;
            let mut prev = parent;
            let (mut anchor, mut frame) = (joint.parent_anchor, joint.neutral);
            let n = joint.dofs.len();
            for (k, dof) in joint.dofs.iter().enumerate() {
                let (child, child_anchor) = if k + 1 == n {
                    (i, joint.child_anchor)
                } else {
                    let m = p.mass * virtual_link_mass;
                    bodies.push(BodySpec {
                        mass: m,
                        inertia: Vec3::splat(0.4 * m * p.radius * p.radius),
                        position: joint_pos,
                        rotation: p.rotation,
                    });
                    (bodies.len() - 1, Vec3::ZERO)
                };
                hinges.push(HingeSpec {
                    parent: prev,
                    child,
                    anchor,
                    frame,
                    child_anchor,
                    axis: dof.axis,
                    limits: joint_limits.then_some((dof.min, dof.max)),
                    damping: if motors { dof.gains.damping } else { 0.0 },
                });
                prev = child;
                anchor = Vec3::ZERO;
                frame = Quat::IDENTITY;
            }
        }
        Skeleton { bodies, hinges }
    }
}

/// Our articulated-body engine with the map from skeleton bodies to its links.
pub struct FeatherstoneBody {
    articulation: Articulation,
    /// Link of each skeleton body, and link of each hinge's child.
    link_of_body: Vec<usize>,
    link_of_hinge: Vec<usize>,
}

impl FeatherstoneBody {
    pub fn new(skeleton: &Skeleton) -> FeatherstoneBody {
        let root = &skeleton.bodies[0];
        let mut links = vec![LinkSpec {
            parent: None,
            anchor: Vec3::ZERO,
            frame: Quat::IDENTITY,
            axis: Vec3::X,
            offset: Vec3::ZERO,
            mass: root.mass,
            inertia: root.inertia,
            limits: None,
            damping: 0.0,
        }];
        let mut link_of_body = vec![usize::MAX; skeleton.bodies.len()];
        link_of_body[0] = 0;
        let mut link_of_hinge = Vec::with_capacity(skeleton.hinges.len());
        for h in &skeleton.hinges {
            let parent = link_of_body[h.parent];
            assert!(parent != usize::MAX, "a hinge's parent is built before it");
            let b = &skeleton.bodies[h.child];
            links.push(LinkSpec {
                parent: Some(parent),
                anchor: h.anchor,
                frame: h.frame,
                axis: Vec3::AXES[h.axis],
                offset: -h.child_anchor,
                mass: b.mass,
                inertia: b.inertia,
                limits: h.limits,
                damping: h.damping,
            });
            link_of_body[h.child] = links.len() - 1;
            link_of_hinge.push(links.len() - 1);
        }
        FeatherstoneBody {
            articulation: Articulation::new(links, root.position, root.rotation),
            link_of_body,
            link_of_hinge,
        }
    }
}

impl FeatherstoneBody {
    pub fn articulation(&self) -> &Articulation {
        &self.articulation
    }
    pub fn articulation_mut(&mut self) -> &mut Articulation {
        &mut self.articulation
    }
    /// The link of hinge `h`.
    pub fn hinge_link(&self, h: usize) -> usize {
        self.link_of_hinge[h]
    }
}

/// Each hinge's inverse effective inertia `(M^-1)_ii` in the free-floating body at
/// rest in its initial pose, every other joint free: how fast a unit torque on that
/// hinge alone turns it.
pub fn hinge_inverse_inertias(skeleton: &Skeleton) -> Vec<f32> {
    let mut body = FeatherstoneBody::new(skeleton);
    let n = body.articulation.len();
    let mut rate = featherstone::BodyRate::zero(n);
    let mut torque = vec![0.0; n];
    (0..skeleton.hinges.len())
        .map(|h| {
            let l = body.link_of_hinge[h];
            torque[l] = 1.0;
            let ok = body.articulation.derivative(&torque, &mut rate);
            torque[l] = 0.0;
            if ok {
                rate.qdd[l]
            } else {
                0.0
            }
        })
        .collect()
}

/// The body in one of the two engines. The featherstone body, stepped every
/// step, stays inline (one per world); only rapier's, the check, is boxed.
#[allow(clippy::large_enum_variant)]
pub enum Engine {
    Featherstone(FeatherstoneBody),
    #[cfg(feature = "rapier")]
    Rapier(Box<rapier::RapierBody>),
}

impl Engine {
    /// Our own engine's body (the explicit integrators step only it).
    pub fn featherstone(&self) -> &FeatherstoneBody {
        match self {
            Engine::Featherstone(f) => f,
            #[cfg(feature = "rapier")]
            Engine::Rapier(_) => unreachable!("the explicit integrators step our own engine"),
        }
    }

    pub fn featherstone_mut(&mut self) -> &mut FeatherstoneBody {
        match self {
            Engine::Featherstone(f) => f,
            #[cfg(feature = "rapier")]
            Engine::Rapier(_) => unreachable!("the explicit integrators step our own engine"),
        }
    }

    pub fn new(kind: EngineKind, skeleton: &Skeleton, dt: f32, solver_iterations: usize) -> Engine {
        #[cfg(not(feature = "rapier"))]
        let _ = (dt, solver_iterations);
        match kind {
            EngineKind::Featherstone => Engine::Featherstone(FeatherstoneBody::new(skeleton)),
            #[cfg(feature = "rapier")]
            EngineKind::Rapier => Engine::Rapier(Box::new(rapier::RapierBody::new(
                skeleton,
                dt,
                solver_iterations,
            ))),
        }
    }

    /// Pose and velocity of body `b` (world).
    pub fn state(&self, b: usize) -> LinkState {
        match self {
            Engine::Featherstone(f) => *f.articulation.state(f.link_of_body[b]),
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.state(b),
        }
    }

    /// The drag on body `b` for the next step (world, at its centre).
    pub fn set_external(&mut self, b: usize, force: Vec3, torque: Vec3) {
        match self {
            Engine::Featherstone(f) => {
                f.articulation
                    .set_external(f.link_of_body[b], force, torque)
            }
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.set_external(b, force, torque),
        }
    }

    /// Angle of hinge `h` (rad).
    pub fn hinge_angle(&self, h: usize) -> f32 {
        match self {
            Engine::Featherstone(f) => f.articulation.angle(f.link_of_hinge[h]),
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.hinge_angle(h),
        }
    }

    /// The motor of hinge `h` for the next step: a spring of `stiffness` towards
    /// `rest`, with the hinge's damping.
    pub fn set_spring(&mut self, h: usize, stiffness: f32, rest: f32) {
        match self {
            Engine::Featherstone(f) => {
                f.articulation
                    .set_spring(f.link_of_hinge[h], stiffness, rest)
            }
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.set_spring(h, stiffness, rest),
        }
    }

    /// Hinge `h`'s centre and axis (world).
    pub fn hinge_frame(&self, h: usize) -> (Vec3, Vec3) {
        match self {
            Engine::Featherstone(f) => f.articulation.hinge(f.link_of_hinge[h]),
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.hinge_frame(h),
        }
    }

    /// One semi-implicit Euler step of `h` (the paper's integrator). False if the
    /// engine could not take it.
    pub fn step(&mut self, h: f32) -> bool {
        match self {
            Engine::Featherstone(f) => f.articulation.step(h),
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => {
                r.step();
                true
            }
        }
    }

    /// Moves the whole body by `dx` and adds the rigid velocity field
    /// `dv + dw × (x - about)`; joint motion is untouched.
    pub fn add_rigid_motion(&mut self, dx: Vec3, dv: Vec3, dw: Vec3, about: Vec3) {
        match self {
            Engine::Featherstone(f) => f.articulation.add_rigid_motion(dx, dv, dw, about),
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.add_rigid_motion(dx, dv, dw, about),
        }
    }

    /// Sets the whole body moving rigidly: body 0's centre at `linvel`, all turning
    /// at `angvel`; hinges at rest.
    pub fn set_rigid_velocity(&mut self, linvel: Vec3, angvel: Vec3) {
        match self {
            Engine::Featherstone(f) => f.articulation.set_rigid_velocity(linvel, angvel),
            #[cfg(feature = "rapier")]
            Engine::Rapier(r) => r.set_rigid_velocity(linvel, angvel),
        }
    }
}
