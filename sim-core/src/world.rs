//! The physics world of one creature: an articulated body, zero gravity, water drag.
//!
//! The phenotype becomes one articulated body in reduced coordinates (like the ODE
//! articulated bodies of the paper's section 5; [`crate::physics`]): the root part is
//! free, every other part hangs on its parent by its joint. A joint of k DOF is a
//! chain of k hinges about the child's x, then y, then z axis, through k - 1 virtual
//! links at the joint centre (as a MuJoCo body with several hinges, or ODE's
//! universal joint). Each virtual link has `VIRTUAL_LINK_MASS` of the child's mass,
//! is not drawn and feels no drag; it does count in the centre of mass. Parts of one
//! creature do not collide (the paper's creatures are alone in open water).
//!
//! Each step: the controllers (equation 1) set the PD motor targets; drag
//! (equations 2 to 9, [`crate::drag`]) is computed per capsule in its local frame,
//! turned to world axes, and applied as a force and a torque; the engine steps with
//! a fixed `dt`; the centre of mass velocity feeds equation 10; a part faster than
//! 1000 m/s, or any non-finite value, ends the run as blown up.
use crate::controller::{control_signal, target_angle};
use crate::development::{develop, Phenotype};
use crate::drag::{limited_drag, DragCoefficients, DragForm};
use crate::error::{check_range, InputError};
use crate::fitness::StraightFitness;
use crate::genotype::Genotype;
use crate::physics::{Engine, EngineKind, Skeleton};
use crate::ranges::{BLOW_UP_SPEED, WATER_DENSITY};
use glam::{Quat, Vec3};

/// Mass of a virtual link between two hinges of one joint, as a fraction of the child's.
pub const VIRTUAL_LINK_MASS: f32 = 0.01;

/// Settings of the physics: fixed for a whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldSettings {
    /// Fixed time step (s); the paper's is 0.05.
    pub dt: f32,
    /// Which engine steps the articulated body (see `crate::physics`).
    pub engine: EngineKind,
    /// rapier's solver iterations (the rapier engine only). In rapier each one is a substep of `dt`, so the
    /// motion depends on it and it is fixed for a run. The default, 1, is one
    /// first-order semi-implicit step per `dt`, as ODE takes in the paper; the motors
    /// and drag are implicit or step-limited, so it stays stable at dt 0.05.
    pub solver_iterations: usize,
    pub drag_form: DragForm,
    /// Water on or off (off: a creature in vacuum, for tests of momentum).
    pub water: bool,
    /// Motors on or off (off: limp joints).
    pub motors: bool,
    /// Joint limits (the motors keep targets within them anyway).
    pub joint_limits: bool,
    /// Enforce the momentum laws after each step (see `conserve_momentum`). Off only
    /// to measure what an engine does on its own.
    pub conserve_momentum: bool,
    /// Mass of a virtual link between two hinges of one joint, as a fraction of the
    /// child's.
    pub virtual_link_mass: f32,
}

impl Default for WorldSettings {
    fn default() -> Self {
        WorldSettings {
            dt: 0.05,
            engine: EngineKind::Featherstone,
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

pub(crate) struct Motor {
    /// The body part whose joint this DOF is, and the DOF's axis (0 x, 1 y, 2 z).
    pub(crate) part: usize,
    pub(crate) axis: usize,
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
    pub(crate) engine: Engine,
    /// Equations 2 to 9's coefficients per body part.
    drag: Vec<DragCoefficients>,
    /// Mass and principal inertia of every body: parts, then virtual links.
    masses: Vec<(f32, Vec3)>,
    /// Motor k drives hinge k of the skeleton (none when the motors are off).
    pub(crate) motors: Vec<Motor>,
    /// Per motor, the target angle (equation 1 mapped onto its limits) it aimed
    /// for in the last step; read by `crate::inspect`.
    pub(crate) targets: Vec<f32>,
    /// Per body part, the drag force and torque applied in the last step (world).
    pub(crate) drags: Vec<(Vec3, Vec3)>,
    /// The centre of mass, its velocity and angular momentum that the momentum laws
    /// gave the body in the last step (what the next step starts from), if they ran.
    laws: Option<Momentum>,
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

impl Swimmer {
    /// Develops `genotype` and builds its world. The genotype must be validated.
    pub fn new(genotype: &Genotype, settings: &WorldSettings) -> Swimmer {
        Swimmer::from_phenotype(develop(genotype), settings)
    }

    pub fn from_phenotype(phenotype: Phenotype, settings: &WorldSettings) -> Swimmer {
        let skeleton = Skeleton::new(
            &phenotype,
            settings.virtual_link_mass,
            settings.joint_limits,
            settings.motors,
        );
        let mut engine = Engine::new(
            settings.engine,
            &skeleton,
            settings.dt,
            settings.solver_iterations,
        );
        let drag = phenotype
            .parts
            .iter()
            .map(|p| DragCoefficients::new(p.radius, p.length, WATER_DENSITY, settings.drag_form))
            .collect();
        let masses: Vec<_> = skeleton
            .bodies
            .iter()
            .map(|b| (b.mass, b.inertia))
            .collect();
        // Every DOF with its part, in the skeleton's hinge order.
        let dofs = phenotype
            .parts
            .iter()
            .enumerate()
            .filter(|(_, p)| p.parent.is_some())
            .flat_map(|(i, p)| {
                p.joint
                    .iter()
                    .flat_map(move |j| j.dofs.iter().map(move |d| (i, d)))
            });
        let mut motors = Vec::new();
        let mut targets = Vec::new();
        if settings.motors {
            // The PD motors: an implicit spring and damper in the hinge's own
            // coordinate (see `crate::physics`). See `drive_motors` for the torque bound.
            for (k, (part, dof)) in dofs.enumerate() {
                let u = control_signal(&dof.points, phenotype.cycle_duration, dof.phase, 0.0);
                let target = target_angle(u, dof.min, dof.max);
                engine.set_spring(k, dof.gains.stiffness, target);
                targets.push(target);
                motors.push(Motor {
                    part,
                    axis: dof.axis,
                    min: dof.min,
                    max: dof.max,
                    points: dof.points.clone(),
                    phase: dof.phase,
                    stiffness: dof.gains.stiffness,
                    reach: dof.gains.max_torque / dof.gains.stiffness,
                });
            }
        }
        let n = phenotype.parts.len();
        // Parts, then virtual links, summed apart, as the code that made the shipped
        // creatures did (one sum would round differently and move their figures).
        let total_mass = masses[..n].iter().map(|m| m.0).sum::<f32>()
            + masses[n..].iter().map(|m| m.0).sum::<f32>();
        let mut s = Swimmer {
            settings: settings.clone(),
            phenotype,
            engine,
            drag,
            masses,
            motors,
            targets,
            drags: vec![(Vec3::ZERO, Vec3::ZERO); n],
            laws: None,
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
        for (b, &(m, _)) in self.masses.iter().enumerate() {
            let st = self.engine.state(b);
            x += st.position * m;
            v += st.linvel * m;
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
            let q = self.engine.hinge_angle(k);
            let rest = q + (target - q).clamp(-m.reach, m.reach);
            self.engine.set_spring(k, m.stiffness, rest);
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
        let parts = self.drag.len();
        for (b, coef) in self.drag.iter().enumerate() {
            let (f, t) = if self.settings.water {
                let st = self.engine.state(b);
                let q = st.rotation;
                let inv = q.inverse();
                let v = inv * st.linvel;
                let w = inv * st.angvel;
                let (mass, inertia) = self.masses[b];
                let (f, t) = limited_drag(coef, v, w, mass, inertia, dt, parts);
                let f = q * f;
                let t = q * t;
                total += f;
                moment += t + (st.position - com).cross(f);
                (f, t)
            } else {
                (Vec3::ZERO, Vec3::ZERO)
            };
            self.engine.set_external(b, f, t);
            self.drags[b] = (f, t);
        }
        (total, moment)
    }

    /// Angular momentum about the centre of mass `c`, and the composite inertia tensor
    /// about it.
    fn angular_momentum(&self, c: Vec3) -> (Vec3, glam::Mat3) {
        let mut l = Vec3::ZERO;
        let mut inertia = glam::Mat3::ZERO;
        for (b, &(m, local)) in self.masses.iter().enumerate() {
            let st = self.engine.state(b);
            let r = st.position - c;
            let rot = glam::Mat3::from_quat(st.rotation);
            let i_world = rot * glam::Mat3::from_diagonal(local) * rot.transpose();
            l += i_world * st.angvel + m * r.cross(st.linvel);
            inertia += i_world
                + m * (glam::Mat3::from_diagonal(Vec3::splat(r.length_squared()))
                    - glam::Mat3::from_cols(r * r.x, r * r.y, r * r.z));
        }
        (l, inertia)
    }

    /// Newton's and Euler's laws for the whole body, enforced:
    /// `M dv_com = F dt` and `dL = T dt` (L the angular momentum about the centre of
    /// mass, F and T the drag's total force and torque).
    ///
    /// Both engines integrate the body in reduced coordinates, which keeps neither
    /// momentum beyond first order in dt: measured with rapier in vacuum, a flapping
    /// 5-part chain drifted 10 m in 25 s and several random creatures spun up until
    /// they blew up, so a GA would evolve creatures that swim on numerical error.
    /// After each step the whole body gets the uniform velocity and displacement that
    /// make the centre of mass move exactly as the external forces say (semi-implicit
    /// Euler: `v+ = v + F dt / M`, `x+ = x + v+ dt`), and the rigid spin about the
    /// centre of mass that restores the angular momentum. Joint motion is untouched.
    fn conserve_momentum(&mut self, before: Momentum, force: Vec3, torque: Vec3) {
        if !self.settings.conserve_momentum || self.masses.len() < 2 {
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
            self.laws = None;
            return;
        }
        self.engine.add_rigid_motion(dx, dv, dw, want_x);
        self.laws = Some(Momentum {
            com: want_x,
            velocity: want_v,
            angular: want_l,
        });
    }

    /// The centre of mass, its velocity and the angular momentum about it: as the
    /// last step's momentum laws set them, or measured.
    fn momentum(&self) -> Momentum {
        if let Some(m) = self.laws {
            return m;
        }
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
        if !self.engine.step() {
            let b = BlowUp {
                step: self.steps + 1,
                reason: "the body's mass matrix cannot be inverted".into(),
            };
            self.blew_up = Some(b.clone());
            return Err(b);
        }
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
        for i in 0..self.masses.len() {
            let st = self.engine.state(i);
            let (x, v, w) = (st.position, st.linvel, st.angvel);
            let q = st.rotation;
            if !(x.is_finite() && v.is_finite() && w.is_finite() && q.is_finite()) {
                return Some(format!(
                    "body part {i} has a non-finite position or velocity"
                ));
            }
            let speed = crate::exact::length(v);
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
        self.engine.state(i).rotation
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
        self.drag.len()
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
        let mut out = Vec::with_capacity(self.drag.len() * 7);
        self.write_poses(&mut out);
        out
    }

    /// Appends the poses to `out` (no allocation when it has the capacity).
    pub fn write_poses(&self, out: &mut Vec<f32>) {
        for i in 0..self.drag.len() {
            let st = self.engine.state(i);
            let (x, q) = (st.position, st.rotation);
            out.extend_from_slice(&[x.x, x.y, x.z, q.x, q.y, q.z, q.w]);
        }
    }

    /// Linear and angular velocity of part `i` (world axes).
    pub fn part_velocity(&self, i: usize) -> (Vec3, Vec3) {
        let st = self.engine.state(i);
        (st.linvel, st.angvel)
    }

    /// Sets the whole body moving rigidly: the root part with `linvel` and every part
    /// turning with `angvel` about the root's centre. For tests and pushes.
    pub fn push(&mut self, linvel: Vec3, angvel: Vec3) {
        self.engine.set_rigid_velocity(linvel, angvel);
        self.laws = None;
        let (x, v) = self.measure_com();
        self.com = x;
        self.com_velocity = v;
    }

    /// Kinetic energy of all bodies (J), for tests of energy.
    pub fn kinetic_energy(&self) -> f32 {
        let mut e = 0.0;
        for (b, &(m, i)) in self.masses.iter().enumerate() {
            let st = self.engine.state(b);
            let w = st.rotation.inverse() * st.angvel;
            e += 0.5 * m * st.linvel.length_squared() + 0.5 * (i * w * w).element_sum();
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
            let (a, b) = (self.engine.state(parent), self.engine.state(i));
            let a = a.position + a.rotation * j.parent_anchor;
            let b = b.position + b.rotation * j.child_anchor;
            worst = worst.max(a.distance(b));
        }
        worst
    }

    /// Angle of hinge `k` (rad): motor k's DOF.
    pub fn hinge_angle(&self, k: usize) -> f32 {
        self.engine.hinge_angle(k)
    }
}
