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
    /// rapier's solver iterations. In rapier each one is a substep of `dt`, so the
    /// motion depends on it and it is fixed for a run. The default, 1, is one
    /// first-order semi-implicit step per `dt`, as ODE takes in the paper; the motors
    /// and drag are implicit or step-limited, so it stays stable at dt 0.05.
    pub solver_iterations: usize,
    pub drag_form: DragForm,
    /// Water on or off (off: a creature in vacuum, for tests of momentum).
    pub water: bool,
    /// Motors on or off (off: limp joints).
    pub motors: bool,
    /// Joint limits as rapier constraints (the motors keep targets within them anyway).
    pub joint_limits: bool,
    /// Enforce the momentum laws after each step (see `conserve_momentum`). Off only
    /// to measure what rapier does on its own.
    pub conserve_momentum: bool,
    /// Mass of a virtual link between two hinges of one joint, as a fraction of the
    /// child's.
    pub virtual_link_mass: f32,
}

impl Default for WorldSettings {
    fn default() -> Self {
        WorldSettings {
            dt: 0.05,
            solver_iterations: 1,
            drag_form: DragForm::Consistent,
            water: true,
            motors: true,
            joint_limits: true,
            conserve_momentum: true,
            virtual_link_mass: VIRTUAL_LINK_MASS,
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

/// The brain's hold on the controllers for one cycle (see `crate::brain`): per DOF
/// (in body-part order, then DOF order) a scale and a shift in cycles, and the
/// cycle duration D.
#[derive(Clone, Debug, PartialEq)]
pub struct Modulation {
    pub scale: Vec<f32>,
    pub shift: Vec<f32>,
    pub duration: f32,
}

/// Why a run was stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowUp {
    pub step: u32,
    pub reason: String,
}

#[derive(Clone, Copy)]
struct Momentum {
    com: Vec3,
    velocity: Vec3,
    angular: Vec3,
}

pub(crate) struct Part {
    pub(crate) body: RigidBodyHandle,
    drag: DragCoefficients,
    mass: f32,
    inertia: Vec3,
}

pub(crate) struct Motor {
    /// The multibody link whose joint this DOF is.
    pub(crate) link: usize,
    /// Index of the DOF's angle in rapier's 6-slot joint layout (3 + axis).
    pub(crate) slot: usize,
    min: f32,
    max: f32,
    points: Vec<f32>,
    phase: f32,
    stiffness: f32,
    /// Largest spring extension: `max_torque / stiffness`.
    reach: f32,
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
    pub(crate) bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    pub(crate) multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    pub(crate) parts: Vec<Part>,
    /// Virtual links: body, mass and principal inertia.
    links: Vec<(RigidBodyHandle, f32, Vec3)>,
    pub(crate) motors: Vec<Motor>,
    /// Per motor, the target angle (equation 1 mapped onto its limits) it aimed
    /// for in the last step; read by `crate::inspect`.
    pub(crate) targets: Vec<f32>,
    /// A joint of the creature's multibody (to reach it), if it has any joint.
    pub(crate) multibody: Option<MultibodyJointHandle>,
    total_mass: f32,
    steps: u32,
    fitness: StraightFitness,
    com: Vec3,
    com_velocity: Vec3,
    blew_up: Option<BlowUp>,
    /// With a brain: the modulation of the current cycle, the phase within it
    /// (0 to 1), and whether a new cycle starts at the next step.
    pub(crate) modulation: Option<Modulation>,
    cycle_phase: f32,
    cycle_start: bool,
}

fn pose(position: Vec3, rotation: Quat) -> Pose {
    Pose::from_parts(position, rotation)
}

fn hinge(axis: usize) -> (JointAxesMask, JointAxis) {
    let lin = JointAxesMask::LIN_X | JointAxesMask::LIN_Y | JointAxesMask::LIN_Z;
    match axis {
        0 => (
            lin | JointAxesMask::ANG_Y | JointAxesMask::ANG_Z,
            JointAxis::AngX,
        ),
        1 => (
            lin | JointAxesMask::ANG_X | JointAxesMask::ANG_Z,
            JointAxis::AngY,
        ),
        _ => (
            lin | JointAxesMask::ANG_X | JointAxesMask::ANG_Y,
            JointAxis::AngZ,
        ),
    }
}

impl Swimmer {
    /// Develops `genotype` and builds its world. The genotype must be validated.
    pub fn new(genotype: &Genotype, settings: &WorldSettings) -> Swimmer {
        Swimmer::from_phenotype(develop(genotype), settings)
    }

    pub fn from_phenotype(phenotype: Phenotype, settings: &WorldSettings) -> Swimmer {
        let params = IntegrationParameters {
            dt: settings.dt,
            num_solver_iterations: settings.solver_iterations.max(1),
            // Our own blow-up test needs to see the real speed: no clamp at 400 m/s.
            normalized_max_linear_velocity: Real::MAX,
            ..Default::default()
        };

        let mut bodies = RigidBodySet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let mut parts = Vec::with_capacity(phenotype.parts.len());
        let mut links = Vec::new();
        let mut motors = Vec::new();
        let mut targets = Vec::new();
        let mut joints = Vec::new();
        let mut any_joint = None;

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
                    let m = p.mass * settings.virtual_link_mass;
                    let inertia = Vec3::splat(0.4 * m * p.radius * p.radius);
                    let rb = RigidBodyBuilder::dynamic()
                        .pose(pose(joint_pos, p.rotation))
                        .additional_mass_properties(MassProperties::new(Vec3::ZERO, m, inertia))
                        .can_sleep(false)
                        .build();
                    let h = bodies.insert(rb);
                    links.push((h, m, inertia));
                    (h, Pose::IDENTITY)
                };
                let (locked, axis) = hinge(dof.axis);
                let mut builder = GenericJointBuilder::new(locked)
                    .local_frame1(prev_frame)
                    .local_frame2(next_frame);
                if settings.joint_limits {
                    builder = builder.limits(axis, [dof.min, dof.max]);
                }
                let handle = multibody_joints
                    .insert(prev_body, next_body, builder.build(), true)
                    .expect("a tree of new bodies always forms a valid multibody");
                any_joint.get_or_insert(handle);
                if settings.motors {
                    joints.push((handle, dof.clone()));
                }
                prev_body = next_body;
                prev_frame = Pose::IDENTITY;
            }
        }

        // The PD motors: an implicit joint spring (stiffness) and joint damping, both in
        // the multibody's generalised dynamics, so they are exact for any stiffness and
        // need no solver iterations. See `drive_motors` for the torque bound.
        let multibody = any_joint;
        if let Some((mb, _)) = any_joint.and_then(|h| multibody_joints.get_mut(h)) {
            // rapier damps every angular DOF by 0.1 by default, the free root's too,
            // which would be a torque from nowhere: only our motors damp.
            mb.damping_mut().fill(0.0);
        }
        for (handle, dof) in joints {
            let Some((mb, link)) = multibody_joints.get_mut(handle) else {
                continue;
            };
            let slot = 3 + dof.axis;
            let u = control_signal(&dof.points, phenotype.cycle_duration, dof.phase, 0.0);
            let l = mb.link_mut(link).expect("link of a joint just inserted");
            let target = target_angle(u, dof.min, dof.max);
            l.joint.set_spring(slot, dof.gains.stiffness, target);
            targets.push(target);
            let index = l.assembly_id();
            mb.damping_mut()[index] = dof.gains.damping;
            motors.push(Motor {
                link,
                slot,
                min: dof.min,
                max: dof.max,
                points: dof.points,
                phase: dof.phase,
                stiffness: dof.gains.stiffness,
                reach: dof.gains.max_torque / dof.gains.stiffness,
            });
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
            targets,
            multibody,
            total_mass,
            steps: 0,
            fitness: StraightFitness::new(Vec3::ZERO),
            com: Vec3::ZERO,
            com_velocity: Vec3::ZERO,
            blew_up: None,
            modulation: None,
            cycle_phase: 0.0,
            cycle_start: true,
        };
        s.com = s.measure_com().0;
        s.fitness = StraightFitness::new(s.com);
        s
    }

    fn measure_com(&self) -> (Vec3, Vec3) {
        let mut x = Vec3::ZERO;
        let mut v = Vec3::ZERO;
        for (h, m) in self.all_bodies() {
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
    ///
    /// A PD motor's torque is `k (target - q) - c q'`, at most `max_torque`: the spring's
    /// rest position is the target, moved towards the current angle q until
    /// `k |rest - q| <= max_torque`.
    fn drive_motors(&mut self, t: f32) {
        let d = self.phenotype.cycle_duration;
        let Some(handle) = self.multibody else { return };
        let Some((mb, _)) = self.multibody_joints.get_mut(handle) else {
            return;
        };
        let phase = self.cycle_phase;
        for (k, m) in self.motors.iter().enumerate() {
            let u = match &self.modulation {
                // Stage 2: the cycle's phase, warped and scaled by the brain.
                Some(b) => control_signal(&m.points, 1.0, m.phase + b.shift[k], phase) * b.scale[k],
                // Stage 1: equation 1 at time t.
                None => control_signal(&m.points, d, m.phase, t),
            };
            let target = target_angle(u, m.min, m.max);
            self.targets[k] = target;
            if let Some(l) = mb.link_mut(m.link) {
                let q = l.joint.coords()[m.slot];
                let rest = q + (target - q).clamp(-m.reach, m.reach);
                l.joint.set_spring(m.slot, m.stiffness, rest);
            }
        }
    }

    /// Applies equations 2 to 9 to every capsule, never reversing a velocity.
    /// Returns the sum of the forces and the sum of the torques about the centre of
    /// mass (world axes).
    fn apply_drag(&mut self) -> (Vec3, Vec3) {
        let dt = self.settings.dt;
        let com = self.com;
        let mut total = Vec3::ZERO;
        let mut moment = Vec3::ZERO;
        let parts = self.parts.len();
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
            let (f, t) = limited_drag(&p.drag, v, w, p.mass, p.inertia, dt, parts);
            let f = q * f;
            let t = q * t;
            total += f;
            moment += t + (rb.translation() - com).cross(f);
            rb.add_force(f, false);
            rb.add_torque(t, false);
        }
        (total, moment)
    }

    /// Angular momentum about the centre of mass `c`, and the composite inertia tensor
    /// about it.
    fn angular_momentum(&self, c: Vec3) -> (Vec3, glam::Mat3) {
        let mut l = Vec3::ZERO;
        let mut inertia = glam::Mat3::ZERO;
        let mut add = |rb: &RigidBody, m: f32, local: Vec3| {
            let r = rb.translation() - c;
            let rot = glam::Mat3::from_quat(*rb.rotation());
            let i_world = rot * glam::Mat3::from_diagonal(local) * rot.transpose();
            l += i_world * rb.angvel() + m * r.cross(rb.linvel());
            inertia += i_world
                + m * (glam::Mat3::from_diagonal(Vec3::splat(r.length_squared()))
                    - glam::Mat3::from_cols(r * r.x, r * r.y, r * r.z));
        };
        for p in &self.parts {
            add(&self.bodies[p.body], p.mass, p.inertia);
        }
        for &(h, m, i) in &self.links {
            add(&self.bodies[h], m, i);
        }
        (l, inertia)
    }

    /// Every body of the creature with its mass: parts, then virtual links.
    fn all_bodies(&self) -> impl Iterator<Item = (RigidBodyHandle, f32)> + '_ {
        self.parts
            .iter()
            .map(|p| (p.body, p.mass))
            .chain(self.links.iter().map(|l| (l.0, l.1)))
    }

    /// Newton's and Euler's laws for the whole body, enforced:
    /// `M dv_com = F dt` and `dL = T dt` (L the angular momentum about the centre of
    /// mass, F and T the drag's total force and torque).
    ///
    /// Rapier integrates the multibody in reduced coordinates with a semi-implicit
    /// Coriolis term, which conserves neither momentum: measured in vacuum, a flapping
    /// 5-part chain drifted 10 m in 25 s and several random creatures spun up until
    /// they blew up, so a GA would evolve creatures that swim on numerical error.
    /// After each step the whole body gets the uniform velocity and displacement that
    /// make the centre of mass move exactly as the external forces say (semi-implicit
    /// Euler: `v+ = v + F dt / M`, `x+ = x + v+ dt`), and the rigid spin about the
    /// centre of mass that restores the angular momentum. Joint motion is untouched.
    fn conserve_momentum(&mut self, before: Momentum, force: Vec3, torque: Vec3) {
        let Some(handle) = self.multibody else { return };
        if !self.settings.conserve_momentum {
            return;
        }
        let dt = self.settings.dt;
        let want_v = before.velocity + force * (dt / self.total_mass);
        let want_x = before.com + want_v * dt;
        let want_l = before.angular + torque * dt;
        let (x, v) = self.measure_com();
        let dv = want_v - v;
        let dx = want_x - x;
        let (l, inertia) = self.angular_momentum(want_x);
        let dw = inertia.inverse() * (want_l - l);
        if !(dv.is_finite() && dx.is_finite() && dw.is_finite()) {
            return;
        }
        let root_offset = self.bodies[self.parts[0].body].translation() + dx - want_x;
        let Some((mb, _)) = self.multibody_joints.get_mut(handle) else {
            return;
        };
        {
            let root_dv = dv + dw.cross(root_offset);
            let mut gv = mb.generalized_velocity_mut();
            for k in 0..3 {
                gv[k] += root_dv[k];
                gv[3 + k] += dw[k];
            }
        }
        let mut disp = vec![0.0; mb.ndofs()];
        disp[..3].copy_from_slice(&dx.to_array());
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&self.bodies, false);
        mb.update_rigid_bodies(&mut self.bodies, false);
        let handles: Vec<_> = self.all_bodies().map(|b| b.0).collect();
        for h in handles {
            let rb = &mut self.bodies[h];
            let r = rb.translation() - want_x;
            let (lv, av) = (rb.linvel(), rb.angvel());
            rb.set_linvel(lv + dv + dw.cross(r), false);
            rb.set_angvel(av + dw, false);
        }
    }

    /// The centre of mass, its velocity and the angular momentum about it.
    fn momentum(&self) -> Momentum {
        let (com, velocity) = self.measure_com();
        let angular = self.angular_momentum(com).0;
        Momentum {
            com,
            velocity,
            angular,
        }
    }

    /// One fixed step. Returns the blow-up once the run has blown up.
    pub fn step(&mut self) -> Result<(), BlowUp> {
        if let Some(b) = &self.blew_up {
            return Err(b.clone());
        }
        let t = self.time();
        self.drive_motors(t);
        let before = self.momentum();
        let (force, torque) = self.apply_drag();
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
        if let Some(b) = &self.modulation {
            self.cycle_phase += self.settings.dt / b.duration;
            if self.cycle_phase >= 1.0 {
                self.cycle_phase = (self.cycle_phase - 1.0).min(0.999_999);
                self.cycle_start = true;
            }
        }
        self.conserve_momentum(before, force, torque);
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
        let all = self.all_bodies().map(|b| b.0);
        for (i, h) in all.enumerate() {
            let rb = &self.bodies[h];
            let (x, v, w) = (rb.translation(), rb.linvel(), rb.angvel());
            let q = rb.rotation();
            if !(x.is_finite() && v.is_finite() && w.is_finite() && q.is_finite()) {
                return Some(format!(
                    "body part {i} has a non-finite position or velocity"
                ));
            }
            let speed = v.length();
            if speed > BLOW_UP_SPEED {
                return Some(format!(
                    "body part {i} moves at {speed:.0} m/s, over {BLOW_UP_SPEED} m/s"
                ));
            }
        }
        None
    }

    /// Number of motorised DOFs (the length a `Modulation` needs).
    pub fn motor_count(&self) -> usize {
        self.motors.len()
    }

    /// True when a new controller cycle starts at the next step: the moment the
    /// brain's outputs are sampled (section 7.1).
    pub fn at_cycle_start(&self) -> bool {
        self.cycle_start
    }

    /// The brain's modulation for the cycle that starts now. Its vectors must have
    /// `motor_count()` entries.
    pub fn set_modulation(&mut self, m: Modulation) {
        debug_assert_eq!(m.scale.len(), self.motors.len());
        debug_assert_eq!(m.shift.len(), self.motors.len());
        self.modulation = Some(m);
        self.cycle_start = false;
    }

    /// The current cycle's phase in [0, 1) (stage 2).
    pub fn cycle_phase(&self) -> f32 {
        self.cycle_phase
    }

    /// Orientation of part `i`.
    pub fn part_rotation(&self, i: usize) -> Quat {
        *self.bodies[self.parts[i].body].rotation()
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

    /// Sets the whole body moving rigidly: the root part with `linvel` and every part
    /// turning with `angvel` about the root's centre. For tests and pushes.
    pub fn push(&mut self, linvel: Vec3, angvel: Vec3) {
        let root = self.parts[0].body;
        let origin = self.bodies[root].translation();
        if let Some(handle) = self.multibody {
            if let Some((mb, _)) = self.multibody_joints.get_mut(handle) {
                let mut gv = mb.generalized_velocity_mut();
                gv.fill(0.0);
                for k in 0..3 {
                    gv[k] = linvel[k];
                    gv[3 + k] = angvel[k];
                }
            }
        }
        let handles: Vec<_> = self.all_bodies().map(|b| b.0).collect();
        for h in handles {
            let rb = &mut self.bodies[h];
            let r = rb.translation() - origin;
            rb.set_linvel(linvel + angvel.cross(r), true);
            rb.set_angvel(angvel, true);
        }
        let (x, v) = self.measure_com();
        self.com = x;
        self.com_velocity = v;
    }

    /// Kinetic energy of all bodies (J), for tests of energy.
    pub fn kinetic_energy(&self) -> f32 {
        let mut e = 0.0;
        for p in &self.parts {
            let rb = &self.bodies[p.body];
            let q = *rb.rotation();
            let w = q.inverse() * rb.angvel();
            e += 0.5 * p.mass * rb.linvel().length_squared()
                + 0.5 * (p.inertia * w * w).element_sum();
        }
        for (h, m, i) in &self.links {
            let rb = &self.bodies[*h];
            let w = rb.rotation().inverse() * rb.angvel();
            e += 0.5 * m * rb.linvel().length_squared() + 0.5 * (*i * w * w).element_sum();
        }
        e
    }

    /// Largest gap between the two sides of any joint (m): a check of the solver.
    pub fn max_joint_gap(&self) -> f32 {
        let mut worst = 0.0f32;
        for (i, p) in self.phenotype.parts.iter().enumerate() {
            let (Some(parent), Some(j)) = (p.parent, p.joint.as_ref()) else {
                continue;
            };
            let a = self.bodies[self.parts[parent].body].position() * j.parent_anchor;
            let b = self.bodies[self.parts[i].body].position() * j.child_anchor;
            worst = worst.max(a.distance(b));
        }
        worst
    }
}
