//! The physics world of one creature: rapier3d, zero gravity, water drag.
//!
//! The phenotype becomes one rapier multibody (reduced coordinates, like the ODE
//! articulated bodies of the paper's section 5): the root part is free, every other
//! part hangs on its parent by its joint. Rapier's multibody joints cannot have two
//! free angular axes, so a joint of k DOF is a chain of k hinges about the child's
//! x, then y, then z axis, through k - 1 virtual links at the joint centre (as a
//! MuJoCo body with several hinges, or ODE's universal joint). Each virtual link has
//! `VIRTUAL_LINK_MASS` of the child's mass, is not drawn and feels no drag; it does
//! count in the centre of mass. There are no colliders: parts of one creature do not
//! collide (the paper's creatures are alone in open water), and mass properties are
//! set directly.
//!
//! Each step: the controllers (equation 1) set the PD motor targets; drag
//! (equations 2 to 9, [`crate::drag`]) is computed per capsule in its local frame,
//! turned to world axes, and applied as a force and a torque; rapier steps with a
//! fixed `dt`; the centre of mass velocity feeds equation 10; a part faster than
//! 1000 m/s, or any non-finite value, ends the run as blown up.
use crate::controller::{control_signal, target_angle};
use crate::development::{develop, Phenotype};
use crate::drag::{limited_drag, DragCoefficients, DragForm};
use crate::error::{check_range, InputError};
use crate::fitness::StraightFitness;
use crate::genotype::Genotype;
use crate::ranges::{BLOW_UP_SPEED, WATER_DENSITY};
use glam::{Quat, Vec3};
use rapier3d::prelude::*;

/// Mass of a virtual link between two hinges of one joint, as a fraction of the child's.
pub const VIRTUAL_LINK_MASS: f32 = 0.01;

/// Settings of the physics: fixed for a whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldSettings {
    /// Fixed time step (s); the paper's is 0.05.
    pub dt: f32,
    /// rapier's solver iterations; the motion depends on it, so it is fixed per run.
    pub solver_iterations: usize,
    pub drag_form: DragForm,
    /// Water on or off (off: a creature in vacuum, for tests of momentum).
    pub water: bool,
    /// Motors on or off (off: limp joints).
    pub motors: bool,
}

impl Default for WorldSettings {
    fn default() -> Self {
        WorldSettings {
            dt: 0.05,
            solver_iterations: 2,
            drag_form: DragForm::Consistent,
            water: true,
            motors: true,
        }
    }
}

impl WorldSettings {
    /// Default settings with a checked time step.
    pub fn with_dt(dt: f32) -> Result<Self, InputError> {
        check_dt(dt)?;
        Ok(WorldSettings {
            dt,
            ..Default::default()
        })
    }
}

/// The time steps we accept: positive, finite, at most 0.2 s.
pub fn check_dt(dt: f32) -> Result<(), InputError> {
    check_range("dt", dt, (1e-4, 0.2))
}

/// Why a run was stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowUp {
    pub step: u32,
    pub reason: String,
}

struct Part {
    body: RigidBodyHandle,
    drag: DragCoefficients,
    mass: f32,
    inertia: Vec3,
}

struct Motor {
    joint: MultibodyJointHandle,
    axis: JointAxis,
    min: f32,
    max: f32,
    points: Vec<f32>,
    phase: f32,
    stiffness: f32,
    damping: f32,
}

/// One creature swimming in its own world, stepped with a fixed time step.
pub struct Swimmer {
    settings: WorldSettings,
    phenotype: Phenotype,
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    parts: Vec<Part>,
    /// Virtual links: body and mass.
    links: Vec<(RigidBodyHandle, f32)>,
    motors: Vec<Motor>,
    total_mass: f32,
    steps: u32,
    fitness: StraightFitness,
    com: Vec3,
    com_velocity: Vec3,
    blew_up: Option<BlowUp>,
}

fn pose(position: Vec3, rotation: Quat) -> Pose {
    Pose::from_parts(position, rotation)
}

fn hinge(axis: usize) -> (JointAxesMask, JointAxis) {
    let lin = JointAxesMask::LIN_X | JointAxesMask::LIN_Y | JointAxesMask::LIN_Z;
    match axis {
        0 => (lin | JointAxesMask::ANG_Y | JointAxesMask::ANG_Z, JointAxis::AngX),
        1 => (lin | JointAxesMask::ANG_X | JointAxesMask::ANG_Z, JointAxis::AngY),
        _ => (lin | JointAxesMask::ANG_X | JointAxesMask::ANG_Y, JointAxis::AngZ),
    }
}

impl Swimmer {
    /// Develops `genotype` and builds its world. The genotype must be validated.
    pub fn new(genotype: &Genotype, settings: &WorldSettings) -> Swimmer {
        Swimmer::from_phenotype(develop(genotype), settings)
    }

    pub fn from_phenotype(phenotype: Phenotype, settings: &WorldSettings) -> Swimmer {
        let mut params = IntegrationParameters::default();
        params.dt = settings.dt;
        params.num_solver_iterations = settings.solver_iterations.max(1);
        // Our own blow-up test needs to see the real speed: no clamp at 400 m/s.
        params.normalized_max_linear_velocity = Real::MAX;

        let mut bodies = RigidBodySet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let mut parts = Vec::with_capacity(phenotype.parts.len());
        let mut links = Vec::new();
        let mut motors = Vec::new();

        for p in &phenotype.parts {
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(p.position, p.rotation))
                .additional_mass_properties(MassProperties::new(Vec3::ZERO, p.mass, p.inertia))
                .can_sleep(false)
                .build();
            let body = bodies.insert(rb);
            parts.push(Part {
                body,
                drag: DragCoefficients::new(p.radius, p.length, WATER_DENSITY, settings.drag_form),
                mass: p.mass,
                inertia: p.inertia,
            });
        }

        for (i, p) in phenotype.parts.iter().enumerate() {
            let (Some(parent), Some(joint)) = (p.parent, p.joint.as_ref()) else {
                continue;
            };
            let parent_part = &phenotype.parts[parent];
            // World pose of the joint frame: at the child's point 0, child's axes.
            let joint_pos = p.position + p.rotation * joint.child_anchor;
            let mut prev_body = parts[parent].body;
            let mut prev_frame = pose(joint.parent_anchor, joint.neutral);
            let n = joint.dofs.len();
            for (k, dof) in joint.dofs.iter().enumerate() {
                let last = k + 1 == n;
                let (next_body, next_frame) = if last {
                    (parts[i].body, pose(joint.child_anchor, Quat::IDENTITY))
                } else {
                    let m = p.mass * VIRTUAL_LINK_MASS;
                    let inertia = Vec3::splat(0.4 * m * p.radius * p.radius);
                    let rb = RigidBodyBuilder::dynamic()
                        .pose(pose(joint_pos, p.rotation))
                        .additional_mass_properties(MassProperties::new(Vec3::ZERO, m, inertia))
                        .can_sleep(false)
                        .build();
                    let h = bodies.insert(rb);
                    links.push((h, m));
                    (h, Pose::IDENTITY)
                };
                let (locked, axis) = hinge(dof.axis);
                let mut data = GenericJointBuilder::new(locked)
                    .local_frame1(prev_frame)
                    .local_frame2(next_frame)
                    .limits(axis, [dof.min, dof.max])
                    .build();
                if settings.motors {
                    data.set_motor_model(axis, MotorModel::ForceBased);
                    let u = control_signal(&dof.points, phenotype.cycle_duration, dof.phase, 0.0);
                    data.set_motor_position(
                        axis,
                        target_angle(u, dof.min, dof.max),
                        dof.gains.stiffness,
                        dof.gains.damping,
                    );
                    data.set_motor_max_force(axis, dof.gains.max_torque);
                }
                let handle = multibody_joints
                    .insert(prev_body, next_body, data, true)
                    .expect("a tree of new bodies always forms a valid multibody");
                if settings.motors {
                    motors.push(Motor {
                        joint: handle,
                        axis,
                        min: dof.min,
                        max: dof.max,
                        points: dof.points.clone(),
                        phase: dof.phase,
                        stiffness: dof.gains.stiffness,
                        damping: dof.gains.damping,
                    });
                }
                prev_body = next_body;
                prev_frame = Pose::IDENTITY;
            }
            let _ = parent_part;
        }

        let total_mass = phenotype.parts.iter().map(|p| p.mass).sum::<f32>()
            + links.iter().map(|l| l.1).sum::<f32>();
        let mut s = Swimmer {
            settings: settings.clone(),
            phenotype,
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            parts,
            links,
            motors,
            total_mass,
            steps: 0,
            fitness: StraightFitness::new(Vec3::ZERO),
            com: Vec3::ZERO,
            com_velocity: Vec3::ZERO,
            blew_up: None,
        };
        s.com = s.measure_com().0;
        s.fitness = StraightFitness::new(s.com);
        s
    }

    fn measure_com(&self) -> (Vec3, Vec3) {
        let mut x = Vec3::ZERO;
        let mut v = Vec3::ZERO;
        let bodies = self.parts.iter().map(|p| (p.body, p.mass)).chain(self.links.iter().copied());
        for (h, m) in bodies {
            let rb = &self.bodies[h];
            x += rb.translation() * m;
            v += rb.linvel() * m;
        }
        (x / self.total_mass, v / self.total_mass)
    }

    /// Simulated time (s).
    pub fn time(&self) -> f32 {
        self.steps as f32 * self.settings.dt
    }

    pub fn steps_done(&self) -> u32 {
        self.steps
    }

    pub fn settings(&self) -> &WorldSettings {
        &self.settings
    }

    pub fn phenotype(&self) -> &Phenotype {
        &self.phenotype
    }

    /// Sets every motor's target from equation 1 at time `t`.
    fn drive_motors(&mut self, t: f32) {
        let d = self.phenotype.cycle_duration;
        for m in &self.motors {
            let u = control_signal(&m.points, d, m.phase, t);
            let target = target_angle(u, m.min, m.max);
            if let Some((mb, link)) = self.multibody_joints.get_mut(m.joint) {
                if let Some(l) = mb.link_mut(link) {
                    l.joint.data.set_motor_position(m.axis, target, m.stiffness, m.damping);
                }
            }
        }
    }

    /// Applies equations 2 to 9 to every capsule, never reversing a velocity.
    fn apply_drag(&mut self) {
        let dt = self.settings.dt;
        for p in &self.parts {
            let rb = &mut self.bodies[p.body];
            rb.reset_forces(false);
            rb.reset_torques(false);
            if !self.settings.water {
                continue;
            }
            let q = *rb.rotation();
            let inv = q.inverse();
            let v = inv * rb.linvel();
            let w = inv * rb.angvel();
            let (f, t) = limited_drag(&p.drag, v, w, p.mass, p.inertia, dt);
            rb.add_force(q * f, false);
            rb.add_torque(q * t, false);
        }
    }

    /// One fixed step. Returns the blow-up once the run has blown up.
    pub fn step(&mut self) -> Result<(), BlowUp> {
        if let Some(b) = &self.blew_up {
            return Err(b.clone());
        }
        let t = self.time();
        self.drive_motors(t);
        self.apply_drag();
        self.pipeline.step(
            Vec3::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.steps += 1;
        if let Some(reason) = self.check_blow_up() {
            let b = BlowUp {
                step: self.steps,
                reason,
            };
            self.blew_up = Some(b.clone());
            return Err(b);
        }
        let (com, vel) = self.measure_com();
        self.com = com;
        self.com_velocity = vel;
        self.fitness.record(vel, self.settings.dt);
        Ok(())
    }

    fn check_blow_up(&self) -> Option<String> {
        let all = self.parts.iter().map(|p| p.body).chain(self.links.iter().map(|l| l.0));
        for (i, h) in all.enumerate() {
            let rb = &self.bodies[h];
            let (x, v, w) = (rb.translation(), rb.linvel(), rb.angvel());
            let q = rb.rotation();
            if !(x.is_finite() && v.is_finite() && w.is_finite() && q.is_finite()) {
                return Some(format!("body part {i} has a non-finite position or velocity"));
            }
            let speed = v.length();
            if speed > BLOW_UP_SPEED {
                return Some(format!("body part {i} moves at {speed:.0} m/s, over {BLOW_UP_SPEED} m/s"));
            }
        }
        None
    }

    pub fn blew_up(&self) -> bool {
        self.blew_up.is_some()
    }

    pub fn blow_up(&self) -> Option<&BlowUp> {
        self.blew_up.as_ref()
    }

    /// Centre of mass after the last good step.
    pub fn com(&self) -> Vec3 {
        self.com
    }

    pub fn com_velocity(&self) -> Vec3 {
        self.com_velocity
    }

    pub fn straight_fitness(&self) -> &StraightFitness {
        &self.fitness
    }

    /// Equation 10 so far.
    pub fn fitness(&self) -> f32 {
        self.fitness.value(self.com) as f32
    }

    pub fn body_parts(&self) -> usize {
        self.parts.len()
    }

    pub fn central_body(&self) -> usize {
        self.phenotype.central
    }

    /// `[radius, length]` per body part.
    pub fn shapes(&self) -> Vec<f32> {
        self.phenotype
            .parts
            .iter()
            .flat_map(|p| [p.radius, p.length])
            .collect()
    }

    /// 7 floats per body part: centre, then rotation quaternion x, y, z, w.
    pub fn poses(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(self.parts.len() * 7);
        self.write_poses(&mut out);
        out
    }

    /// Appends the poses to `out` (no allocation when it has the capacity).
    pub fn write_poses(&self, out: &mut Vec<f32>) {
        for p in &self.parts {
            let rb = &self.bodies[p.body];
            let x = rb.translation();
            let q = rb.rotation();
            out.extend_from_slice(&[x.x, x.y, x.z, q.x, q.y, q.z, q.w]);
        }
    }

    /// Linear and angular velocity of part `i` (world axes).
    pub fn part_velocity(&self, i: usize) -> (Vec3, Vec3) {
        let rb = &self.bodies[self.parts[i].body];
        (rb.linvel(), rb.angvel())
    }

    /// Sets the velocity of every part (and virtual link), for tests and pushes.
    pub fn push(&mut self, linvel: Vec3, angvel: Vec3) {
        let all: Vec<_> = self.parts.iter().map(|p| p.body).chain(self.links.iter().map(|l| l.0)).collect();
        for h in all {
            let rb = &mut self.bodies[h];
            rb.set_linvel(linvel, true);
            rb.set_angvel(angvel, true);
        }
    }

    /// Kinetic energy of all bodies (J), for tests of energy.
    pub fn kinetic_energy(&self) -> f32 {
        let mut e = 0.0;
        for p in &self.parts {
            let rb = &self.bodies[p.body];
            let q = *rb.rotation();
            let w = q.inverse() * rb.angvel();
            e += 0.5 * p.mass * rb.linvel().length_squared() + 0.5 * (p.inertia * w * w).element_sum();
        }
        for (h, m) in &self.links {
            let rb = &self.bodies[*h];
            e += 0.5 * m * rb.linvel().length_squared();
        }
        e
    }

    /// Largest gap between the two sides of any joint (m): a check of the solver.
    pub fn max_joint_gap(&self) -> f32 {
        let mut worst = 0.0f32;
        for (i, p) in self.phenotype.parts.iter().enumerate() {
            let (Some(parent), Some(j)) = (p.parent, p.joint.as_ref()) else { continue };
            let a = self.bodies[self.parts[parent].body].position() * j.parent_anchor;
            let b = self.bodies[self.parts[i].body].position() * j.child_anchor;
            worst = worst.max(a.distance(b));
        }
        worst
    }
}
