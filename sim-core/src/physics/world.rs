//! The physics world of one creature: an articulated body, zero gravity, water drag.
//!
//! The phenotype becomes one articulated body in reduced coordinates (like the ODE
//! articulated bodies of the paper's section 5; [`crate::physics`]): the root part is
//! free, every other part hangs on its parent by its joint. A joint of k DOF is a
//! chain of k hinges about the child's x, then y, then z axis, through k - 1 virtual
//! links at the joint centre (as a MuJoCo body with several hinges, or ODE's
//! universal joint). Each virtual link has `VIRTUAL_LINK_MASS` of the child's mass,
//! is not drawn and feels no drag or contact; it does count in the centre of mass.
//! Parts that are not parent and child are solid to each other
//! ([`crate::physics::contact`]).
//!
//! A step of `dt` (the paper's 0.05 s) is the unit of everything outside the
//! physics: the controllers' cycle, the brain's sampling, equation 10's samples,
//! the poses and files. Under it the body is integrated as `WorldSettings::integrator`
//! says ([`crate::physics::integrator`]): by default error-controlled
//! Bogacki-Shampine steps. The controllers' targets (equation 1) are followed under
//! the step, evaluated at each stage's own time, not held over the step: equation 1
//! is a function of continuous time, and a target held for 0.05 s would make every
//! step a jerk. Each evaluation: the PD motors' torques (`crate::physics::mass`, bounded by
//! the muscle), the joint limits' and contacts' springs, and the drag (equations 2
//! to 9, [`crate::physics::drag`]) on every capsule, all explicit; then the ABA's
//! accelerations. After each physics step the world enforces the momentum laws (see
//! `conserve_momentum`). A part faster than 1000 m/s, or any non-finite value, ends
//! the run as blown up.
use crate::creature::controller::{control_signal, control_signal_at, target_angle};
use crate::creature::development::{develop_with, Phenotype};
use crate::physics::drag::{limited_drag, DragCoefficients, DragForm};
use crate::error::{check_range, InputError};
use crate::tasks::fitness::{Heading, StraightFitness};
use crate::creature::genotype::Genotype;
use crate::physics::mass::Muscle;
use crate::physics::contact::{self, Capsule, Pair};
use crate::physics::featherstone::{BodyRate, BodyState};
use crate::physics::exact;
use crate::physics::featherstone::HingeResponse;
use crate::physics::integrator::{self, Integrator, RosenbrockU, Stages, BOGACKI_SHAMPINE, ROS34PW2};
use crate::physics::{Engine, EngineKind, Skeleton};
use crate::creature::table1::{BLOW_UP_SPEED, WATER_DENSITY};
use glam::{Quat, Vec3};

/// Mass of a virtual link between two hinges of one joint, as a fraction of the child's.
pub const VIRTUAL_LINK_MASS: f32 = 0.01;

/// The paper's time step (s): the step of controllers, brain, fitness and files.
pub const DT: f32 = 0.05;

/// The reference the converged default is checked against: this many equal
/// physics steps under each step (`--substeps 50`).
pub const REFERENCE_SUBSTEPS: u32 = 50;

/// Settings of the physics: fixed for a whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldSettings {
    /// The step (s); the paper's is 0.05. Physics steps go under it (`integrator`).
    pub dt: f32,
    /// How the body is integrated over a step.
    pub integrator: Integrator,
    /// Physics steps per step for `Integrator::Fixed` and `Integrator::Paper`.
    pub substeps: u32,
    /// The adaptive steps' tolerance (`integrator::TOLERANCE`).
    pub tolerance: f32,
    /// The muscles behind the PD motors (`crate::physics::mass`).
    pub muscle: Muscle,
    /// Which engine steps the articulated body (see `crate::physics`).
    pub engine: EngineKind,
    /// rapier's solver iterations (the rapier engine only). In rapier each one is a substep of `dt`, so the
    /// motion depends on it and it is fixed for a run. The default, 1, is one
    /// first-order semi-implicit step per `dt`, as ODE takes in the paper; the motors
    /// and drag are implicit or step-limited, so it stays stable at dt 0.05.
    pub solver_iterations: usize,
    pub drag_form: DragForm,
    /// Equation 10's heading u(t - 1) (see `crate::tasks::fitness`).
    pub heading: Heading,
    /// Water on or off (off: a creature in vacuum, for tests of momentum).
    pub water: bool,
    /// Motors on or off (off: limp joints).
    pub motors: bool,
    /// Joint limits (the motors keep targets within them anyway).
    pub joint_limits: bool,
    /// Parts that are not parent and child push each other apart.
    pub contacts: bool,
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
            dt: DT,
            integrator: Integrator::Adaptive,
            substeps: 1,
            tolerance: integrator::TOLERANCE,
            muscle: Muscle::default(),
            engine: EngineKind::Featherstone,
            solver_iterations: 1,
            drag_form: DragForm::Consistent,
            heading: Heading::default(),
            water: true,
            motors: true,
            joint_limits: true,
            contacts: true,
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

    /// Physics steps a step: the fixed count, or `None` where adaptive.
    pub fn fixed_substeps(&self) -> Option<u32> {
        match self.integrator {
            Integrator::Adaptive | Integrator::Rosenbrock
                if self.engine == EngineKind::Featherstone =>
            {
                None
            }
            _ => Some(self.substeps.max(1)),
        }
    }
}

/// The physics a run's settings file or flags choose (the part of
/// [`WorldSettings`] a person sets). Fields missing from JSON take the defaults.
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhysicsSettings {
    pub integrator: Integrator,
    /// Physics steps a step, for the fixed and the paper's integrators.
    pub substeps: u32,
    /// The adaptive integrator's tolerance.
    pub tolerance: f32,
    pub muscle: Muscle,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            integrator: Integrator::Adaptive,
            substeps: 1,
            tolerance: integrator::TOLERANCE,
            muscle: Muscle::default(),
        }
    }
}

impl PhysicsSettings {
    /// `--substeps K`: K equal Bogacki-Shampine steps (or paper steps, with the paper's).
    pub fn with_substeps(mut self, k: u32) -> Self {
        self.substeps = k;
        if self.integrator == Integrator::Adaptive {
            self.integrator = Integrator::Fixed;
        }
        self
    }

    pub fn validate(&self) -> Result<(), InputError> {
        check_substeps(self.substeps)?;
        check_range("tolerance", self.tolerance, (1e-6, 0.1))?;
        self.muscle.validate()
    }

    /// The world these settings make, with the step `dt` and the hemisphere torque `drag_form`.
    pub fn world(&self, dt: f32, drag_form: DragForm) -> WorldSettings {
        WorldSettings {
            dt,
            integrator: self.integrator,
            substeps: self.substeps,
            tolerance: self.tolerance,
            muscle: self.muscle,
            drag_form,
            ..Default::default()
        }
    }
}

/// The time steps we accept: positive, finite, at most 0.2 s.
pub fn check_dt(dt: f32) -> Result<(), InputError> {
    check_range("dt", dt, (1e-4, 0.2))
}

/// The substep counts we accept.
pub fn check_substeps(k: u32) -> Result<(), InputError> {
    if !(1..=1000).contains(&k) {
        return Err(InputError::new(
            "substeps",
            format!("{k} is out of range [1, 1000]"),
        ));
    }
    Ok(())
}

/// The brain's hold on the controllers for one cycle (see `crate::creature::brain`): per DOF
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
    damping: f32,
    /// Largest spring extension: `max_torque / stiffness`.
    reach: f32,
}

/// A hinge's joint limit as a spring (the explicit integrators): stiffness and
/// damping from the joint's effective inertia (`crate::physics::mass::Muscle::limit_gains`).
#[derive(Clone, Copy)]
struct Stop {
    min: f32,
    max: f32,
    stiffness: f32,
    damping: f32,
}

/// Over how much (rad) past a limit the stop's damper grows to full, so that its
/// torque is continuous as the limit is reached.
const STOP_RAMP: f32 = 0.01;

/// Where a physics step starts: the time, the brain's cycle phase, its size and
/// the error control's tolerance (0: none).
#[derive(Clone, Copy)]
struct StepAt {
    t: f32,
    phase: f32,
    h: f32,
    tol: f32,
}

/// The drag as a Runge-Kutta step's stages weigh it, for the momentum laws: the
/// centre of mass velocity, force and torque, each summed with the solution's
/// weights.
#[derive(Default)]
struct DragSums {
    com_v: Vec3,
    force: Vec3,
    torque: Vec3,
}

impl DragSums {
    /// Stage `i` of weight `b`, its row `a` of the stage table: the centre of mass
    /// velocity there as the momentum laws have it (from `v0`, the drags of the
    /// stages before it, `forces`, and the body's `mass`), and its drag.
    #[allow(clippy::too_many_arguments)]
    fn add(&mut self, forces: &[(Vec3, Vec3)], i: usize, a: &[f32], b: f32, h: f32, v0: Vec3, mass: f32) {
        let mut v = v0;
        for (j, &a) in a.iter().enumerate() {
            v += forces[j].0 * (h * a / mass);
        }
        self.com_v += v * b;
        self.force += forces[i].0 * b;
        self.torque += forces[i].1 * b;
    }
}

/// What the explicit integrators need, allocated once.
struct Work {
    stages: Stages,
    /// Per physics step: the stages' drag force and torque about the centre of mass.
    forces: Vec<(Vec3, Vec3)>,
    /// Per part: external force and torque of the evaluation under way.
    external: Vec<(Vec3, Vec3)>,
    capsules: Vec<Capsule>,
    /// The linearly implicit steps' (`Integrator::Rosenbrock` only).
    ros: Option<Box<RosWork>>,
    /// The state a physics step starts from.
    y0: BodyState,
    /// Each pair's overlap at the start of the physics step (`contact_step`).
    depths: Vec<f32>,
    /// The deepest overlap the stages of the physics step under way saw: counted
    /// in `max_penetration` once the step is accepted (a rejected step never
    /// happened).
    stage_depth: f32,
}

/// What the linearly implicit steps need besides `Work`, allocated once.
struct RosWork {
    /// The method, its stages' `u`, the derivative at the start and at a stage,
    /// their sum.
    ros: RosenbrockU,
    u: Vec<BodyRate>,
    f0: BodyRate,
    f: BodyRate,
    r: BodyRate,
    /// Per link: the stiffness and damping of its hinge's springs (motor, stop)
    /// at the step's start, d tau / d q and -d tau / d q'; the armature they make.
    jac: Vec<(f32, f32)>,
    armature: Vec<f32>,
    tau: Vec<f32>,
    qdd: Vec<f32>,
    response: HingeResponse,
    /// The derivative at the start (`f0`, with `jac` and the pose in `response`)
    /// is that of the step about to be tried.
    f0_valid: bool,
}

impl RosWork {
    fn new(links: usize) -> RosWork {
        RosWork {
            ros: ROS34PW2.transformed(),
            u: (0..4).map(|_| BodyRate::zero(links)).collect(),
            f0: BodyRate::zero(links),
            f: BodyRate::zero(links),
            r: BodyRate::zero(links),
            jac: vec![(0.0, 0.0); links],
            armature: vec![0.0; links],
            tau: vec![0.0; links],
            qdd: vec![0.0; links],
            response: HingeResponse::new(links),
            f0_valid: false,
        }
    }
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
    /// Per hinge, its limit (if any); per link, its hinge, and its articulated
    /// inertia in the first pose.
    hinge_of_link: Vec<Option<usize>>,
    first_inertia: Vec<f32>,
    stops: Vec<Option<Stop>>,
    /// The pairs of parts that may touch (none when contacts are off).
    pairs: Vec<Pair>,
    /// Per motor, the target angle (equation 1 mapped onto its limits) it aimed
    /// for in the last step; read by `crate::outputs::inspect`.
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
    /// The adaptive integrator's next step size (s).
    h_next: f32,
    /// Physics steps taken so far (accepted ones).
    physics_steps: u64,
    /// The deepest overlap of two parts that may touch, over the run so far (m).
    max_penetration: f32,
    work: Option<Work>,
}

impl Swimmer {
    /// Develops `genotype` (with the settings' muscles) and builds its world. The
    /// genotype must be validated.
    pub fn new(genotype: &Genotype, settings: &WorldSettings) -> Swimmer {
        Swimmer::from_phenotype(develop_with(genotype, &settings.muscle), settings)
    }

    pub fn from_phenotype(phenotype: Phenotype, settings: &WorldSettings) -> Swimmer {
        let skeleton = Skeleton::new(
            &phenotype,
            settings.virtual_link_mass,
            settings.joint_limits,
            settings.motors,
        );
        let h = settings.dt / settings.fixed_substeps().unwrap_or(1) as f32;
        let mut engine = Engine::new(settings.engine, &skeleton, h, settings.solver_iterations);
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
        let dofs: Vec<_> = phenotype
            .parts
            .iter()
            .enumerate()
            .filter(|(_, p)| p.parent.is_some())
            .flat_map(|(i, p)| {
                p.joint
                    .iter()
                    .flat_map(move |j| j.dofs.iter().map(move |d| (i, d)))
            })
            .collect();
        let mut motors = Vec::new();
        let mut targets = Vec::new();
        if settings.motors {
            // The PD motors: explicit torques in the explicit integrators, an implicit
            // spring and damper in the hinge's own coordinate in the paper's (see
            // `crate::physics`). See `set_springs` for the torque bound.
            for (k, &(part, dof)) in dofs.iter().enumerate() {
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
                    damping: dof.gains.damping,
                    reach: dof.gains.max_torque / dof.gains.stiffness,
                });
            }
        }
        let stops = dofs
            .iter()
            .map(|&(_, dof)| {
                settings.joint_limits.then(|| {
                    let (stiffness, damping) = settings.muscle.limit_gains(dof.gains.inertia);
                    Stop {
                        min: dof.min,
                        max: dof.max,
                        stiffness,
                        damping,
                    }
                })
            })
            .collect();
        let hinge_links: Vec<usize> = match &engine {
            Engine::Featherstone(f) => (0..dofs.len()).map(|h| f.hinge_link(h)).collect(),
            #[cfg(feature = "rapier")]
            Engine::Rapier(_) => Vec::new(),
        };
        let (hinge_of_link, first_inertia) = match &mut engine {
            Engine::Featherstone(f) => {
                let a = f.articulation_mut();
                let mut of = vec![None; a.len()];
                for (h, &l) in hinge_links.iter().enumerate() {
                    of[l] = Some(h);
                }
                let mut rate = BodyRate::zero(a.len());
                a.derivative(&vec![0.0; a.len()], &mut rate);
                (of, a.hinge_inertias())
            }
            #[cfg(feature = "rapier")]
            Engine::Rapier(_) => (Vec::new(), Vec::new()),
        };
        let parents: Vec<Option<usize>> = phenotype.parts.iter().map(|p| p.parent).collect();
        let part_masses: Vec<f32> = phenotype.parts.iter().map(|p| p.mass).collect();
        let pairs = if settings.contacts {
            contact::pairs(&parents, &part_masses, &phenotype.capsules())
        } else {
            Vec::new()
        };
        let n = phenotype.parts.len();
        // Parts, then virtual links, summed apart, as the code that made the shipped
        // creatures did (one sum would round differently and move their figures).
        let total_mass = masses[..n].iter().map(|m| m.0).sum::<f32>()
            + masses[n..].iter().map(|m| m.0).sum::<f32>();
        let work = match &engine {
            Engine::Featherstone(f) if settings.integrator != Integrator::Paper => {
                let like = f.articulation().snapshot();
                let implicit = settings.integrator == Integrator::Rosenbrock;
                Some(Work {
                    stages: Stages::new(&like, BOGACKI_SHAMPINE.c.len()),
                    forces: vec![(Vec3::ZERO, Vec3::ZERO); BOGACKI_SHAMPINE.c.len()],
                    external: vec![(Vec3::ZERO, Vec3::ZERO); n],
                    capsules: Vec::with_capacity(n),
                    ros: implicit.then(|| Box::new(RosWork::new(like.q.len()))),
                    y0: like.clone(),
                    depths: Vec::new(),
                    stage_depth: 0.0,
                })
            }
            _ => None,
        };
        let mut s = Swimmer {
            settings: settings.clone(),
            phenotype,
            engine,
            drag,
            masses,
            motors,
            hinge_of_link,
            first_inertia,
            stops,
            pairs,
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
            h_next: settings.dt * 0.25,
            physics_steps: 0,
            max_penetration: 0.0,
            work,
        };
        s.com = s.measure_com().0;
        s.max_penetration = s.penetration();
        s.fitness = StraightFitness::with_heading(
            s.com,
            s.settings.heading,
            s.settings.dt,
            s.phenotype.cycle_duration,
        );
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

    /// Physics steps taken so far.
    pub fn physics_steps(&self) -> u64 {
        self.physics_steps
    }

    /// The deepest overlap (m) of two parts that are not parent and child so far.
    pub fn max_penetration(&self) -> f32 {
        self.max_penetration
    }

    /// Each part's capsule now.
    pub fn capsules(&self) -> Vec<Capsule> {
        let mut out = Vec::with_capacity(self.phenotype.parts.len());
        self.fill_capsules(&mut out);
        out
    }

    /// The deepest overlap now of two parts that may touch (not parent and child,
    /// and not near kin born overlapping: `contact::pairs`).
    pub fn penetration(&self) -> f32 {
        let c = self.capsules();
        self.pairs
            .iter()
            .filter_map(|p| contact::overlap(&c[p.a], &c[p.b]).map(|o| o.0))
            .fold(0.0, f32::max)
    }

    /// Sets every motor's target from equation 1 at time `t` (stage 1) or at the
    /// cycle's phase `phase` (stage 2, with a brain).
    fn drive_motors(&mut self, t: f32, phase: f32) {
        let d = self.phenotype.cycle_duration;
        // Stage 1: the DOFs without a phase shift share one remainder (`t + 0 D`
        // is t, so the bits are `control_signal`'s).
        let unshifted = if self.modulation.is_none() {
            (t + 0.0 * d).rem_euclid(d)
        } else {
            0.0
        };
        for (k, m) in self.motors.iter().enumerate() {
            let u = match &self.modulation {
                // Stage 2: the cycle's phase, warped and scaled by the brain.
                Some(b) => control_signal(&m.points, 1.0, m.phase + b.shift[k], phase) * b.scale[k],
                // Stage 1: equation 1 at time t.
                None if m.phase == 0.0 => control_signal_at(&m.points, d, unshifted),
                None => control_signal(&m.points, d, m.phase, t),
            };
            self.targets[k] = target_angle(u, m.min, m.max);
        }
    }

    /// The paper's integrator: points every motor's implicit spring at its target,
    /// within the torque bound, from the hinge angles now. A PD motor's torque is
    /// `k (target - q) - c q'`, at most `max_torque`: the spring's rest position is the
    /// target, moved towards the current angle q until `k |rest - q| <= max_torque`.
    fn set_springs(&mut self) {
        for (k, m) in self.motors.iter().enumerate() {
            let target = self.targets[k];
            let q = self.engine.hinge_angle(k);
            let rest = q + (target - q).clamp(-m.reach, m.reach);
            self.engine.set_spring(k, m.stiffness, rest);
        }
    }

    /// The paper's integrator: applies equations 2 to 9 to every capsule, never
    /// reversing a velocity (`limited_drag`). Returns the sum of the forces and the
    /// sum of the torques about the centre of mass (world axes).
    fn apply_limited_drag(&mut self, dt: f32) -> (Vec3, Vec3) {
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

    /// Newton's and Euler's laws for the whole body, enforced after a physics step
    /// of `dt`: the centre of mass reaches `want_x` with the velocity
    /// `v + F dt / M`, and the angular momentum about it becomes `L + T dt` (F and T
    /// the drag's total force and torque over the step, as the integrator weighed
    /// them).
    ///
    /// Both engines integrate the body in reduced coordinates, which keeps momentum
    /// only to the integrator's order: measured with rapier's first-order step in
    /// vacuum, a flapping 5-part chain drifted 10 m in 25 s and several random
    /// creatures spun up until they blew up, so a GA would evolve creatures that swim
    /// on numerical error. After each step the whole body gets the uniform velocity
    /// and displacement that make the centre of mass move exactly as the external
    /// forces say, and the rigid spin about the centre of mass that restores the
    /// angular momentum. Joint motion is untouched.
    fn conserve_momentum(
        &mut self,
        before: Momentum,
        force: Vec3,
        torque: Vec3,
        dt: f32,
        want_x: Vec3,
    ) {
        let want = Momentum {
            com: want_x,
            velocity: before.velocity + force * (dt / self.total_mass),
            angular: before.angular + torque * dt,
        };
        self.enforce(want);
    }

    /// Gives the body the centre of mass, its velocity and the angular momentum
    /// `want` by a uniform displacement and velocity and a rigid spin about the
    /// centre of mass (see `conserve_momentum`).
    fn enforce(&mut self, want: Momentum) {
        if !self.settings.conserve_momentum || self.masses.len() < 2 {
            return;
        }
        let (want_x, want_v, want_l) = (want.com, want.velocity, want.angular);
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
        self.laws = Some(want);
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

    /// One step of the paper's integrator: `substeps` semi-implicit Euler steps,
    /// the motors' targets taken at the start of each.
    fn paper_step(&mut self, t: f32) -> Result<(), String> {
        let k = self.settings.fixed_substeps().unwrap_or(1);
        let h = self.settings.dt / k as f32;
        for j in 0..k {
            self.drive_motors(
                t + j as f32 * h,
                self.cycle_phase + j as f32 * h / self.cycle_duration(),
            );
            self.set_springs();
            let before = self.momentum();
            let (force, torque) = self.apply_limited_drag(h);
            if !self.engine.step(h) {
                return Err("the body's mass matrix cannot be inverted".into());
            }
            let want_x = before.com + (before.velocity + force * (h / self.total_mass)) * h;
            self.conserve_momentum(before, force, torque, h, want_x);
            self.physics_steps += 1;
        }
        let p = self.penetration();
        self.max_penetration = self.max_penetration.max(p);
        Ok(())
    }

    /// The cycle duration the phase advances by: the brain's, or the genome's.
    fn cycle_duration(&self) -> f32 {
        self.modulation
            .as_ref()
            .map_or(self.phenotype.cycle_duration, |m| m.duration)
    }

    /// The forces at the engine's present state, for an explicit integrator's stage
    /// at time `t` (phase `phase` of the brain's cycle): sets the drag and contacts
    /// on the engine (the hinge torques come in `stage`). Returns the drag's total
    /// force and its torque about the centre of mass, and the deepest contact.
    fn stage_forces(&mut self, work: &mut Work, t: f32, phase: f32) -> (Vec3, Vec3, f32) {
        self.drive_motors(t, phase);
        let com = self.measure_com().0;
        let (mut total, mut moment) = (Vec3::ZERO, Vec3::ZERO);
        for (b, coef) in self.drag.iter().enumerate() {
            let (f, tq) = if self.settings.water {
                let st = self.engine.state(b);
                let q = st.rotation;
                let inv = q.inverse();
                let (f, tq) = coef.raw(inv * st.linvel, inv * st.angvel);
                let (f, tq) = (q * f, q * tq);
                total += f;
                moment += tq + (st.position - com).cross(f);
                (f, tq)
            } else {
                (Vec3::ZERO, Vec3::ZERO)
            };
            work.external[b] = (f, tq);
            self.drags[b] = (f, tq);
        }
        let mut deepest = 0.0f32;
        if !self.pairs.is_empty() {
            self.fill_capsules(&mut work.capsules);
            let engine = &self.engine;
            let velocity_at = |i: usize, x: Vec3| {
                let st = engine.state(i);
                st.linvel + st.angvel.cross(x - st.position)
            };
            for pair in &self.pairs {
                let (a, b) = (&work.capsules[pair.a], &work.capsules[pair.b]);
                if let Some((f, at, depth)) = contact::force(pair, a, b, velocity_at) {
                    deepest = deepest.max(depth);
                    let (pa, pb) = (engine.state(pair.a).position, engine.state(pair.b).position);
                    let ea = &mut work.external[pair.a];
                    ea.0 += f;
                    ea.1 += (at - pa).cross(f);
                    let eb = &mut work.external[pair.b];
                    eb.0 -= f;
                    eb.1 -= (at - pb).cross(f);
                }
            }
        }
        for (b, &(f, tq)) in work.external.iter().enumerate() {
            self.engine.set_external(b, f, tq);
        }
        (total, moment, deepest)
    }

    /// The state's derivative at `y` and time `t`, into `out`; the stage's drag.
    fn stage(
        &mut self,
        work: &mut Work,
        y: &BodyState,
        t: f32,
        phase: f32,
        out: &mut BodyRate,
    ) -> Option<(Vec3, Vec3, f32)> {
        self.stage_with(work, y, t, phase, out, None)
    }

    /// As `stage`; with `jac`, also each hinge's spring stiffness and damping here
    /// into it, by link (what the linearly implicit steps take implicitly).
    fn stage_with(
        &mut self,
        work: &mut Work,
        y: &BodyState,
        t: f32,
        phase: f32,
        out: &mut BodyRate,
        mut jac: Option<&mut [(f32, f32)]>,
    ) -> Option<(Vec3, Vec3, f32)> {
        let fb = self.engine.featherstone_mut();
        fb.articulation_mut().restore(y);
        let forces = self.stage_forces(work, t, phase);
        let record = jac.is_some();
        let Swimmer {
            engine,
            motors,
            stops,
            targets,
            hinge_of_link,
            first_inertia,
            ..
        } = self;
        let fb = engine.featherstone_mut();
        // The motors' and stops' torques, their quickness kept as the inertia they
        // move changes with the pose (`crate::physics::mass::Muscle`): gains times D / D0.
        let mut torque = |link: usize, q: f32, qd: f32, d: f32| -> f32 {
            let Some(h) = hinge_of_link[link] else {
                return 0.0;
            };
            let scale = d / first_inertia[link];
            let mut tau = 0.0;
            let (mut kq, mut kqd) = (0.0, 0.0);
            if let Some(m) = motors.get(h) {
                let bound = m.stiffness * m.reach;
                let spring = m.stiffness * scale * (targets[h] - q);
                tau += spring.clamp(-bound, bound) - m.damping * scale * qd;
                if record {
                    if spring.abs() < bound {
                        kq += m.stiffness * scale;
                    }
                    kqd += m.damping * scale;
                }
            }
            if let Some(s) = &stops[h] {
                let over = if q > s.max {
                    q - s.max
                } else if q < s.min {
                    q - s.min
                } else {
                    0.0
                };
                if over != 0.0 {
                    let ramp = (over.abs() / STOP_RAMP).min(1.0);
                    let into = if over > 0.0 { qd.max(0.0) } else { qd.min(0.0) };
                    tau -= (s.stiffness * over + s.damping * ramp * into) * scale;
                    if record {
                        kq += s.stiffness * scale;
                        if into != 0.0 {
                            kqd += s.damping * ramp * scale;
                        }
                    }
                }
            }
            if let Some(jac) = jac.as_deref_mut() {
                jac[link] = (kq, kqd);
            }
            tau
        };
        fb.articulation_mut()
            .derivative_with(&mut torque, out)
            .then_some(forces)
    }

    /// One Bogacki-Shampine step of `h` from the engine's state at time `t` (phase
    /// `phase`): leaves the engine in the new state and returns the error norm (0
    /// when `tol` is 0), the drag weighed as the step weighed it (force, torque),
    /// and the step's centre of mass at its end as the momentum laws want it.
    fn rk_step(
        &mut self,
        work: &mut Work,
        y0: &BodyState,
        at: StepAt,
        before: &Momentum,
        first_known: bool,
    ) -> Option<(f32, Vec3, Vec3, Vec3)> {
        let StepAt { t, phase, h, tol } = at;
        let tab = &BOGACKI_SHAMPINE;
        let dur = self.cycle_duration();
        let mut k = std::mem::take(&mut work.stages.k);
        let mut stage = std::mem::replace(&mut work.stages.stage, BodyState::placeholder());
        let mut sums = DragSums::default();
        let mut ok = true;
        for i in 0..tab.c.len() {
            if i == 0 {
                stage.clone_from(y0);
            } else {
                y0.combined(&k[..i], tab.a[i], h, &mut stage);
            }
            if !(i == 0 && first_known) {
                let ki = &mut k[i];
                match self.stage(
                    work,
                    &stage,
                    t + tab.c[i] * h,
                    phase + tab.c[i] * h / dur,
                    ki,
                ) {
                    Some((f, tq, depth)) => {
                        work.forces[i] = (f, tq);
                        work.stage_depth = work.stage_depth.max(depth);
                    }
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            sums.add(&work.forces, i, tab.a[i], tab.b[i], h, before.velocity, self.total_mass);
        }
        let result = if ok {
            let err = self.finish_step(work, y0, &k, tab.b, tab.b_hat, h, tol);
            Some((err, sums.force, sums.torque, before.com + sums.com_v * h))
        } else {
            None
        };
        work.stages.k = k;
        work.stages.stage = stage;
        result
    }

    /// The end of a Runge-Kutta step of `h` from `y0`: the solution `y0 + h sum
    /// b_i rates_i` put in the engine, and the error norm against the embedded
    /// solution's weights `b_hat` (0 when `tol` is 0).
    #[allow(clippy::too_many_arguments)]
    fn finish_step(
        &mut self,
        work: &mut Work,
        y0: &BodyState,
        rates: &[BodyRate],
        b: &[f32],
        b_hat: &[f32],
        h: f32,
        tol: f32,
    ) -> f32 {
        let mut next = std::mem::replace(&mut work.stages.next, BodyState::placeholder());
        y0.combined(rates, b, h, &mut next);
        let err = if tol > 0.0 {
            let mut emb = std::mem::replace(&mut work.stages.embedded, BodyState::placeholder());
            y0.combined(rates, b_hat, h, &mut emb);
            let e = integrator::error_norm(&next, &emb, tol);
            work.stages.embedded = emb;
            e
        } else {
            0.0
        };
        let fb = self.engine.featherstone_mut();
        fb.articulation_mut().restore(&next);
        work.stages.next = next;
        err
    }

    /// One linearly implicit ROS34PW2 step of `h` from the engine's state at time `t`
    /// (`integrator::ROS34PW2`, in the `u` variables): the motors' and the joint
    /// stops' springs and dampers are taken implicitly, their stiffness and damping
    /// at the step's start folded into the ABA as each hinge's armature
    /// (`featherstone::HingeResponse`), so that the step is no longer bound to the
    /// muscle's time constant; drag and contacts stay explicit. As a W-method it is
    /// third order whatever stands in for the Jacobian; here J is those hinge terms
    /// through the mass matrix at the step's start:
    /// `(1/(h g) - J) u = r` is `u_q = h g (r_q + u_v)` on a hinge and
    /// `u_v = h g (r_v - (M + A)^-1 (A r_v + h g K r_q))`, A = h g D + (h g)^2 K.
    /// Returns as `rk_step` does.
    fn ros_step(
        &mut self,
        work: &mut Work,
        y0: &BodyState,
        at: StepAt,
        before: &Momentum,
        first_known: bool,
    ) -> Option<(f32, Vec3, Vec3, Vec3)> {
        let mut rw = work.ros.take().expect("the implicit steps have their work space");
        let result = self.ros_stages(work, &mut rw, y0, at, before, first_known);
        work.ros = Some(rw);
        result
    }

    /// `ros_step` with its work space out of `work`.
    fn ros_stages(
        &mut self,
        work: &mut Work,
        rw: &mut RosWork,
        y0: &BodyState,
        at: StepAt,
        before: &Momentum,
        first_known: bool,
    ) -> Option<(f32, Vec3, Vec3, Vec3)> {
        let StepAt { t, phase, h, tol } = at;
        let dur = self.cycle_duration();
        let links = y0.q.len();
        if !(first_known && rw.f0_valid) {
            let got = self.stage_with(work, y0, t, phase, &mut rw.f0, Some(&mut rw.jac));
            let (f, tq, depth) = got?;
            work.forces[0] = (f, tq);
            work.stage_depth = work.stage_depth.max(depth);
            self.engine
                .featherstone()
                .articulation()
                .capture_pose(&mut rw.response);
            rw.f0_valid = true;
        }
        let (gamma, beta) = (rw.ros.gamma, h * rw.ros.gamma);
        for l in 1..links {
            let (kq, kqd) = rw.jac[l];
            rw.armature[l] = beta * kqd + beta * beta * kq;
        }
        if !self
            .engine
            .featherstone()
            .articulation()
            .factor(&mut rw.response, &rw.armature)
        {
            return None;
        }
        let RosWork {
            ros,
            u,
            f0,
            f,
            r,
            jac,
            armature,
            tau,
            qdd,
            response,
            ..
        } = rw;
        let mut stage = std::mem::replace(&mut work.stages.stage, BodyState::placeholder());
        let mut sums = DragSums::default();
        let mut ok = true;
        for i in 0..4 {
            let (c, a_u, cc) = (ros.c[i], ros.a[i], ros.cc[i]);
            if i > 0 {
                y0.combined(&u[..i], &a_u[..i], h, &mut stage);
                match self.stage(work, &stage, t + c * h, phase + c * h / dur, f) {
                    Some((fr, tq, depth)) => {
                        work.forces[i] = (fr, tq);
                        work.stage_depth = work.stage_depth.max(depth);
                    }
                    None => {
                        ok = false;
                        break;
                    }
                }
                r.set_sum(f, &u[..i], &cc[..i]);
            } else {
                r.set_sum(f0, &[], &[]);
            }
            for l in 1..links {
                tau[l] = armature[l] * r.qdd[l] + beta * jac[l].0 * r.qd[l];
            }
            let fb = self.engine.featherstone();
            let Some(x0) = fb
                .articulation()
                .respond(response, tau, qdd)
            else {
                ok = false;
                break;
            };
            let ui = &mut u[i];
            ui.qrot = r.qrot * gamma;
            ui.velocity = r.velocity * gamma;
            ui.angvel = Vec3::ZERO;
            ui.alpha = (r.alpha - x0.ang) * gamma;
            ui.accel = (r.accel - x0.lin) * gamma;
            for l in 1..links {
                let v = (r.qdd[l] - qdd[l]) * gamma;
                ui.qdd[l] = v;
                ui.qd[l] = (r.qd[l] + h * v) * gamma;
            }
            // The drag is explicit, so the k form's weights carry it.
            let a_k = &ros.a_k[i][..i];
            sums.add(&work.forces, i, a_k, ros.b_k[i], h, before.velocity, self.total_mass);
        }
        let result = if ok {
            let err = self.finish_step(work, y0, u, &ros.m, &ros.m_hat, h, tol);
            Some((err, sums.force, sums.torque, before.com + sums.com_v * h))
        } else {
            None
        };
        work.stages.stage = stage;
        result
    }

    /// Equations 2 to 9 at the present state into `drags` (what the overlays show).
    fn record_drags_now(&mut self) {
        for (b, coef) in self.drag.iter().enumerate() {
            self.drags[b] = if self.settings.water {
                let st = self.engine.state(b);
                let q = st.rotation;
                let inv = q.inverse();
                let (f, tq) = coef.raw(inv * st.linvel, inv * st.angvel);
                (q * f, q * tq)
            } else {
                (Vec3::ZERO, Vec3::ZERO)
            };
        }
    }

    /// Each part's capsule now, into `out`.
    fn fill_capsules(&self, out: &mut Vec<Capsule>) {
        out.clear();
        for (i, p) in self.phenotype.parts.iter().enumerate() {
            let st = self.engine.state(i);
            out.push(Capsule::new(st.position, st.rotation, p.length, p.radius));
        }
    }

    /// The longest physics step in which no two parts that may touch can close more
    /// than their gap plus `contact::STEP_REACH` of the thinner's radius, with each
    /// pair's overlap now into `work.depths` (for `contact_held`). An error estimate
    /// cannot see a contact that has not begun, so without a bound a long step
    /// could carry one part through another before their spring acts (measured: a
    /// fresh champion went 0.38 m into itself). The parts' closing speed is bounded
    /// by their relative motion: `|v_a - v_b| + |w_a| e_a + |w_b| e_b`, e a part's
    /// reach from its centre, so parts that swim along together do not shorten the
    /// step. How deep a step may carry a contact is `contact_held`'s check.
    fn contact_step(&self, work: &mut Work) -> f32 {
        let mut h = f32::INFINITY;
        work.depths.clear();
        if self.pairs.is_empty() {
            return h;
        }
        let mut c = std::mem::take(&mut work.capsules);
        self.fill_capsules(&mut c);
        let reach = |i: usize| {
            let p = &self.phenotype.parts[i];
            0.5 * p.length + p.radius
        };
        for pair in &self.pairs {
            let (a, b) = (&c[pair.a], &c[pair.b]);
            let (x, y) = contact::closest_points(a.p, a.q, b.p, b.q);
            let gap = exact::length(x - y) - a.radius - b.radius;
            work.depths.push((-gap).max(0.0));
            let (sa, sb) = (self.engine.state(pair.a), self.engine.state(pair.b));
            let closing = exact::length(sa.linvel - sb.linvel)
                + exact::length(sa.angvel) * reach(pair.a)
                + exact::length(sb.angvel) * reach(pair.b);
            if closing > 0.0 {
                let room = gap.max(0.0) + contact::STEP_REACH * a.radius.min(b.radius);
                h = h.min(room / closing);
            }
        }
        work.capsules = c;
        h
    }

    /// True when the physics step just taken carried no pair of parts that may touch
    /// more than `contact::STEP_SHARE` of the thinner's radius deeper into each
    /// other than `contact_step` found them: otherwise the step is tried again
    /// shorter, so a contact begins within a small step, where its spring acts.
    fn contact_held(&self, work: &mut Work) -> bool {
        if self.pairs.is_empty() {
            return true;
        }
        let mut c = std::mem::take(&mut work.capsules);
        self.fill_capsules(&mut c);
        let held = self.pairs.iter().zip(&work.depths).all(|(pair, &before)| {
            let (a, b) = (&c[pair.a], &c[pair.b]);
            let depth = contact::overlap(a, b).map_or(0.0, |o| o.0);
            depth <= before + contact::STEP_SHARE * a.radius.min(b.radius)
        });
        work.capsules = c;
        held
    }

    /// One step of `dt` by Bogacki-Shampine steps: `substeps` equal ones
    /// (`Integrator::Fixed`), or as many as the error control asks (`Adaptive`).
    fn explicit_step(&mut self, t0: f32) -> Result<(), String> {
        let mut work = self
            .work
            .take()
            .expect("an explicit integrator has its work space");
        let result = self.explicit_steps(&mut work, t0);
        self.work = Some(work);
        result
    }

    fn explicit_steps(&mut self, work: &mut Work, t0: f32) -> Result<(), String> {
        let dt = self.settings.dt;
        let fixed = self.settings.fixed_substeps();
        let tol = if fixed.is_some() {
            0.0
        } else {
            self.settings.tolerance
        };
        let phase0 = self.cycle_phase;
        let dur = self.cycle_duration();
        let (mut done, mut tries, mut taken) = (0.0f32, 0u32, 0u32);
        // The momentum laws run over the whole step, applied at its end: the
        // physics steps under it leave the state alone, so each one's last stage,
        // the derivative at its end, is the next one's first (first same as last).
        let mut laws = self.momentum();
        let mut first_known = false;
        let last = BOGACKI_SHAMPINE.c.len() - 1;
        let order = BOGACKI_SHAMPINE.order;
        loop {
            let h = match fixed {
                Some(k) => {
                    if taken == k {
                        break;
                    }
                    dt / k as f32
                }
                None => {
                    let remaining = dt - done;
                    if remaining <= 1e-6 * dt {
                        break;
                    }
                    let bound = self.contact_step(work);
                    integrator::clip_to(remaining, self.h_next.min(bound))
                }
            };
            tries += 1;
            if tries > integrator::MAX_TRIES {
                return Err(format!(
                    "the physics needed over {} tries for one step",
                    integrator::MAX_TRIES
                ));
            }
            let mut y0 = std::mem::replace(&mut work.y0, BodyState::placeholder());
            self.engine
                .featherstone()
                .articulation()
                .snapshot_into(&mut y0);
            work.stage_depth = 0.0;
            let (t, phase) = (t0 + done, phase0 + done / dur);
            let at = StepAt { t, phase, h, tol };
            let implicit = self.settings.integrator == Integrator::Rosenbrock;
            let step = if implicit {
                self.ros_step(work, &y0, at, &laws, first_known)
            } else {
                self.rk_step(work, &y0, at, &laws, first_known)
            };
            let held = fixed.is_some() || step.is_none() || self.contact_held(work);
            let accepted = match step {
                Some(_) if !held => {
                    self.h_next = 0.5 * h;
                    false
                }
                Some((err, force, torque, want_x)) if err <= 1.0 => {
                    laws = Momentum {
                        com: want_x,
                        velocity: laws.velocity + force * (h / self.total_mass),
                        angular: laws.angular + torque * h,
                    };
                    if fixed.is_none() {
                        self.h_next = integrator::next_size(h, err, order).min(dt);
                    }
                    true
                }
                Some((err, ..)) => {
                    self.h_next = integrator::next_size(h, err, order);
                    false
                }
                None => {
                    self.h_next = 0.25 * h;
                    false
                }
            };
            if accepted {
                self.max_penetration = self.max_penetration.max(work.stage_depth);
                done += h;
                taken += 1;
                self.physics_steps += 1;
                if let Some(rw) = work.ros.as_deref_mut() {
                    rw.f0_valid = false;
                    first_known = false;
                } else {
                    let (k, rest) = work.stages.k.split_at_mut(last);
                    k[0].clone_from(&rest[0]);
                    work.forces[0] = work.forces[last];
                    first_known = true;
                }
            } else {
                if fixed.is_some() {
                    return Err("the body's mass matrix cannot be inverted".into());
                }
                // The first stage, at y0, still holds if it was evaluated.
                first_known = match work.ros.as_deref() {
                    Some(rw) => rw.f0_valid,
                    None => step.is_some(),
                };
                let fb = self.engine.featherstone_mut();
                fb.articulation_mut().restore(&y0);
            }
            work.y0 = y0;
        }
        self.enforce(laws);
        self.record_drags_now();
        // The targets shown: equation 1 at the time the step ends (`time()` after it).
        self.drive_motors((self.steps + 1) as f32 * dt, phase0 + dt / dur);
        let p = self.penetration();
        self.max_penetration = self.max_penetration.max(p);
        Ok(())
    }

    /// One fixed step. Returns the blow-up once the run has blown up.
    pub fn step(&mut self) -> Result<(), BlowUp> {
        if let Some(b) = &self.blew_up {
            return Err(b.clone());
        }
        let t = self.time();
        let stepped = if self.work.is_some() {
            self.explicit_step(t)
        } else {
            self.paper_step(t)
        };
        if let Err(reason) = stepped {
            let b = BlowUp {
                step: self.steps + 1,
                reason,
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
        self.fitness.record(vel, com, self.settings.dt);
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
            let speed = crate::physics::exact::length(v);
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
