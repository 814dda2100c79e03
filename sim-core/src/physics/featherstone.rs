//! The creature's body as a tree of hinges in reduced coordinates, stepped with
//! Featherstone's articulated-body algorithm (ABA): three passes over the links, so
//! a step costs O(links), where a dense multibody mass matrix costs O(links²) to
//! build and O(links³) to factorise (see BENCHMARKS.md, "Where a step's time goes").
//!
//! The root link is free (6 DOF); every other link turns on one hinge about an axis
//! fixed in its parent's joint frame. A joint of k DOF is k hinge links, the first
//! k - 1 of them small virtual links at the joint centre (see `crate::physics::world`).
//!
//! One step of `dt` is semi-implicit (symplectic) Euler, as ODE's and rapier's:
//! the accelerations from the ABA, then `q' += q'' dt`, then `q += q' dt`. Each
//! hinge's PD spring and damper (the motor) is implicit in the hinge's own
//! coordinate: the torque is `k (rest - q(t+dt)) - c q'(t+dt)`, which adds
//! `c dt + k dt²` to the hinge's articulated inertia D (Featherstone's `D_i`; as
//! MuJoCo's implicit joint damping). So a motor is stable at any stiffness, as the
//! paper's ODE motors are. External forces (the drag) are explicit.
//!
//! Joint limits: a hinge that would pass a limit in this step at its present rate
//! gets, for this step, an implicit spring to the limit far stiffer than the body
//! (see `LIMIT_STIFFNESS`), so it ends the step on the limit and the stop's torque
//! acts on parent and child alike (momentum is kept, as by any joint torque).
use super::spatial::{Inertia, Spatial};
use crate::physics::exact::{from_scaled_axis, normalize};
use glam::{Mat3, Quat, Vec3};

/// Stiffness of a joint limit's implicit spring, in units of the joint's
/// articulated inertia over dt² (so the stop is as stiff for every link and step).
pub const LIMIT_STIFFNESS: f32 = 1000.0;

/// One link of the tree as built: its hinge to the parent and its mass.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSpec {
    /// Parent link (an earlier index); `None` only for the root, link 0.
    pub parent: Option<usize>,
    /// The hinge's centre in the parent's frame.
    pub anchor: Vec3,
    /// The joint frame's orientation in the parent's frame (at angle 0).
    pub frame: Quat,
    /// The hinge axis in the joint frame (unit).
    pub axis: Vec3,
    /// This link's centre in the joint frame after the hinge's rotation (the link's
    /// own frame is the joint frame turned by the hinge).
    pub offset: Vec3,
    pub mass: f32,
    /// Principal moments of inertia about the centre, in the link's frame.
    pub inertia: Vec3,
    /// `[min, max]` of the hinge angle, if limited.
    pub limits: Option<(f32, f32)>,
    /// The hinge's damper `c` (its motor's; fixed for the run).
    pub damping: f32,
}

/// The state of one link in world axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkState {
    /// Centre of mass.
    pub position: Vec3,
    pub rotation: Quat,
    /// Velocity of the centre.
    pub linvel: Vec3,
    pub angvel: Vec3,
}

/// What an integrator advances: the root's state and the hinges' angles and rates.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyState {
    pub root: LinkState,
    pub q: Vec<f32>,
    pub qd: Vec<f32>,
}

/// The time derivative of a [`BodyState`].
#[derive(Clone, Debug, PartialEq)]
pub struct BodyRate {
    /// The root rotation's derivative `w q / 2` (as a 4-vector).
    pub qrot: glam::Vec4,
    pub velocity: Vec3,
    pub angvel: Vec3,
    /// The root centre's acceleration, and its angular acceleration.
    pub accel: Vec3,
    pub alpha: Vec3,
    pub qd: Vec<f32>,
    pub qdd: Vec<f32>,
}

impl BodyRate {
    pub fn zero(links: usize) -> BodyRate {
        BodyRate {
            qrot: glam::Vec4::ZERO,
            velocity: Vec3::ZERO,
            angvel: Vec3::ZERO,
            accel: Vec3::ZERO,
            alpha: Vec3::ZERO,
            qd: vec![0.0; links],
            qdd: vec![0.0; links],
        }
    }
}

impl BodyRate {
    /// `self = base + sum(w_j rates_j)`, every field.
    pub fn set_sum(&mut self, base: &BodyRate, rates: &[BodyRate], weights: &[f32]) {
        self.qrot = base.qrot;
        self.velocity = base.velocity;
        self.angvel = base.angvel;
        self.accel = base.accel;
        self.alpha = base.alpha;
        self.qd.copy_from_slice(&base.qd);
        self.qdd.copy_from_slice(&base.qdd);
        for (k, &w) in rates.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            self.qrot += k.qrot * w;
            self.velocity += k.velocity * w;
            self.angvel += k.angvel * w;
            self.accel += k.accel * w;
            self.alpha += k.alpha * w;
            for i in 0..self.qd.len() {
                self.qd[i] += k.qd[i] * w;
                self.qdd[i] += k.qdd[i] * w;
            }
        }
    }
}

impl BodyState {
    /// A state of no hinges, to hold a place without allocating.
    pub fn placeholder() -> BodyState {
        BodyState {
            root: LinkState {
                position: Vec3::ZERO,
                rotation: Quat::IDENTITY,
                linvel: Vec3::ZERO,
                angvel: Vec3::ZERO,
            },
            q: Vec::new(),
            qd: Vec::new(),
        }
    }

    /// `self + h * sum(w_j rate_j)` into `out` (the rotation as a 4-vector, to be
    /// normalised when restored).
    pub fn combined(&self, rates: &[BodyRate], weights: &[f32], h: f32, out: &mut BodyState) {
        let r = &self.root;
        let mut pos = r.position;
        let mut rot = glam::Vec4::from(r.rotation);
        let mut lin = r.linvel;
        let mut ang = r.angvel;
        for (k, &w) in rates.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            let hw = h * w;
            pos += k.velocity * hw;
            rot += k.qrot * hw;
            lin += k.accel * hw;
            ang += k.alpha * hw;
        }
        out.root = LinkState {
            position: pos,
            rotation: Quat::from_vec4(rot),
            linvel: lin,
            angvel: ang,
        };
        for i in 0..self.q.len() {
            let (mut q, mut qd) = (self.q[i], self.qd[i]);
            for (k, &w) in rates.iter().zip(weights) {
                if w == 0.0 {
                    continue;
                }
                q += k.qd[i] * (h * w);
                qd += k.qdd[i] * (h * w);
            }
            out.q[i] = q;
            out.qd[i] = qd;
        }
    }

    /// `self + h * rate` into `out` (the rotation by its derivative `w q / 2`,
    /// normalised when the state is restored).
    pub fn advanced(&self, rate: &BodyRate, h: f32, out: &mut BodyState) {
        let r = &self.root;
        let w = rate.angvel;
        let dq = Quat::from_xyzw(w.x, w.y, w.z, 0.0) * r.rotation;
        out.root = LinkState {
            position: r.position + rate.velocity * h,
            rotation: Quat::from_vec4(
                glam::Vec4::from(r.rotation) + glam::Vec4::from(dq) * (0.5 * h),
            ),
            linvel: r.linvel + rate.accel * h,
            angvel: r.angvel + rate.alpha * h,
        };
        for i in 0..self.q.len() {
            out.q[i] = self.q[i] + rate.qd[i] * h;
            out.qd[i] = self.qd[i] + rate.qdd[i] * h;
        }
    }
}

/// A hinge's spring for the next step: `k (rest - q)` (its damper is the link's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Spring {
    stiffness: f32,
    rest: f32,
}

/// Per-link work space of one step (kept to avoid allocation in the step loop).
#[derive(Clone, Copy)]
struct Scratch {
    /// Motion subspace of the hinge about O.
    s: Spatial,
    /// Velocity-product acceleration `v x s q'`.
    c: Spatial,
    /// The link's own spatial inertia and bias force (pass 1).
    rigid: Inertia,
    bias: Spatial,
    /// Articulated inertia and bias force (pass 2).
    ia: Inertia,
    pa: Spatial,
    /// The limit this hinge is held at in this step, if any.
    stop: Option<f32>,
    qdd: f32,
    /// `U = IA s`, `D = s^T U + c dt + k dt²`, `u = tau - s^T pA`.
    u_vec: Spatial,
    d: f32,
    u: f32,
    /// Spatial acceleration.
    a: Spatial,
}

/// What `update_kinematics` may skip for a link: terms that are exactly zero or
/// one, so skipping them gives the same bits (a virtual link's second and third
/// hinge sit at the joint centre with an identity frame and no offset).
#[derive(Clone, Copy, Debug)]
struct Shape {
    /// The hinge axis as 0 x, 1 y, 2 z when it is exactly that unit vector.
    basis: Option<usize>,
    identity_frame: bool,
    zero_anchor: bool,
    zero_offset: bool,
}

impl Shape {
    fn of(l: &LinkSpec) -> Shape {
        Shape {
            basis: Vec3::AXES.iter().position(|a| *a == l.axis),
            identity_frame: l.frame == Quat::IDENTITY,
            zero_anchor: l.anchor == Vec3::ZERO,
            zero_offset: l.offset == Vec3::ZERO,
        }
    }
}

/// `r * Quat::from_axis_angle(axis, angle)` for a unit basis axis (0 x, 1 y, 2 z),
/// written without the products by zero: the very bits of glam's `mul_quat`
/// (every dropped term is an exact zero added to a nonzero sum).
#[inline]
fn turned_about_basis(r: Quat, basis: usize, angle: f32) -> Quat {
    let (s, c) = libm::sincosf(angle * 0.5);
    let (x0, y0, z0, w0) = (r.x, r.y, r.z, r.w);
    match basis {
        0 => Quat::from_xyzw(w0 * s + x0 * c, y0 * c + z0 * s, -(y0 * s) + z0 * c, w0 * c - x0 * s),
        1 => Quat::from_xyzw(x0 * c - z0 * s, w0 * s + y0 * c, x0 * s + z0 * c, w0 * c - y0 * s),
        _ => Quat::from_xyzw(x0 * c + y0 * s, -(x0 * s) + y0 * c, w0 * s + z0 * c, w0 * c - z0 * s),
    }
}

/// A free-floating tree of hinged rigid links.
#[derive(Clone)]
pub struct Articulation {
    links: Vec<LinkSpec>,
    shapes: Vec<Shape>,
    /// Hinge angles and rates (index 0, the root, unused).
    q: Vec<f32>,
    qd: Vec<f32>,
    /// The root's pose and velocity (world).
    root: LinkState,
    /// Every link's state, kept up to date with `q`, `qd` and the root.
    states: Vec<LinkState>,
    /// World hinge point and axis per link, as of the last kinematics update.
    hinge_point: Vec<Vec3>,
    hinge_axis: Vec<Vec3>,
    springs: Vec<Spring>,
    /// External force and torque (at the centre, world) per link for the next step.
    external: Vec<(Vec3, Vec3)>,
    scratch: Vec<Scratch>,
}

impl Articulation {
    /// A tree of `links` (link 0 the root, each parent before its children) with the
    /// root at `position`, `rotation`, every hinge at 0 and everything at rest.
    pub fn new(links: Vec<LinkSpec>, position: Vec3, rotation: Quat) -> Articulation {
        let n = links.len();
        assert!(n > 0 && links[0].parent.is_none(), "link 0 is the root");
        for (i, l) in links.iter().enumerate().skip(1) {
            assert!(matches!(l.parent, Some(p) if p < i), "parents come first");
        }
        let rest = LinkState {
            position,
            rotation,
            linvel: Vec3::ZERO,
            angvel: Vec3::ZERO,
        };
        let blank = Scratch {
            s: Spatial::ZERO,
            c: Spatial::ZERO,
            rigid: Inertia::rigid(0.0, Vec3::ZERO, Mat3::ZERO),
            bias: Spatial::ZERO,
            ia: Inertia::rigid(0.0, Vec3::ZERO, Mat3::ZERO),
            pa: Spatial::ZERO,
            stop: None,
            qdd: 0.0,
            u_vec: Spatial::ZERO,
            d: 0.0,
            u: 0.0,
            a: Spatial::ZERO,
        };
        let mut a = Articulation {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            root: rest,
            states: vec![rest; n],
            hinge_point: vec![Vec3::ZERO; n],
            hinge_axis: vec![Vec3::ZERO; n],
            springs: vec![Spring::default(); n],
            external: vec![(Vec3::ZERO, Vec3::ZERO); n],
            scratch: vec![blank; n],
            shapes: links.iter().map(Shape::of).collect(),
            links,
        };
        a.update_kinematics();
        a
    }

    pub fn len(&self) -> usize {
        self.links.len()
    }

    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    pub fn state(&self, i: usize) -> &LinkState {
        &self.states[i]
    }

    /// Hinge angle of link `i` (0 for the root).
    pub fn angle(&self, i: usize) -> f32 {
        self.q[i]
    }

    pub fn rate(&self, i: usize) -> f32 {
        self.qd[i]
    }

    /// The hinge of link `i` now: its centre and axis (world).
    pub fn hinge(&self, i: usize) -> (Vec3, Vec3) {
        (self.hinge_point[i], self.hinge_axis[i])
    }

    /// Hinge `i`'s spring for the next step: `stiffness (rest - q)`, with the
    /// link's damper.
    pub fn set_spring(&mut self, i: usize, stiffness: f32, rest: f32) {
        self.springs[i] = Spring { stiffness, rest };
    }

    /// Force and torque (world, at the centre) on link `i` during the next step.
    pub fn set_external(&mut self, i: usize, force: Vec3, torque: Vec3) {
        self.external[i] = (force, torque);
    }

    /// Moves the whole body rigidly: by `dx`, then adds the velocity field
    /// `dv + dw × (x - about)` to every link. Hinge rates are unchanged.
    pub fn add_rigid_motion(&mut self, dx: Vec3, dv: Vec3, dw: Vec3, about: Vec3) {
        // A rigid motion leaves the hinges alone: move every link's state directly
        // instead of redoing the kinematics.
        for (st, point) in self.states.iter_mut().zip(&mut self.hinge_point) {
            st.position += dx;
            st.linvel += dv + dw.cross(st.position - about);
            st.angvel += dw;
            *point += dx;
        }
        self.root = self.states[0];
    }

    /// Sets the whole body moving rigidly: the root's centre with `linvel`, every
    /// link turning with `angvel`; hinges at rest.
    pub fn set_rigid_velocity(&mut self, linvel: Vec3, angvel: Vec3) {
        self.root.linvel = linvel;
        self.root.angvel = angvel;
        self.qd.fill(0.0);
        self.update_kinematics();
    }

    /// The limit hinge `i` would pass in this step at the rate `qd`, if any.
    fn limit_hit(&self, i: usize, qd: f32, dt: f32) -> Option<f32> {
        let (lo, hi) = self.links[i].limits?;
        let next = self.q[i] + qd * dt;
        if next > hi {
            Some(hi)
        } else if next < lo {
            Some(lo)
        } else {
            None
        }
    }

    /// Poses and velocities of every link from the root's and the hinges'.
    fn update_kinematics(&mut self) {
        self.states[0] = self.root;
        for i in 1..self.links.len() {
            let (l, shape) = (&self.links[i], self.shapes[i]);
            let p = self.states[l.parent.unwrap_or(0)];
            let joint_rot = if shape.identity_frame {
                p.rotation
            } else {
                p.rotation * l.frame
            };
            let point = if shape.zero_anchor {
                p.position
            } else {
                p.position + p.rotation * l.anchor
            };
            let axis = joint_rot * l.axis;
            let turned = match shape.basis {
                Some(b) => turned_about_basis(joint_rot, b, self.q[i]),
                None => joint_rot * Quat::from_axis_angle(l.axis, self.q[i]),
            };
            let rotation = normalize(turned);
            let position = if shape.zero_offset {
                point
            } else {
                point + rotation * l.offset
            };
            let angvel = p.angvel + axis * self.qd[i];
            let linvel = p.linvel
                + p.angvel.cross(position - p.position)
                + (axis * self.qd[i]).cross(position - point);
            self.hinge_point[i] = point;
            self.hinge_axis[i] = axis;
            self.states[i] = LinkState {
                position,
                rotation,
                linvel,
                angvel,
            };
        }
    }

    /// One step of `dt`. Returns false (and leaves the state alone) when the root's
    /// articulated inertia cannot be inverted.
    pub fn step(&mut self, dt: f32) -> bool {
        let n = self.links.len();
        self.bias_pass();
        for i in 1..n {
            self.scratch[i].stop = self.limit_hit(i, self.qd[i], dt);
        }
        // Passes 2 and 3; once more if a hinge not held at a limit would now pass it.
        let Some(mut a0) = self.accelerations(dt) else {
            return false;
        };
        if self.hold_new_stops(dt) {
            let Some(a) = self.accelerations(dt) else {
                return false;
            };
            a0 = a;
        }
        for i in 1..n {
            // Semi-implicit Euler.
            let qd = self.qd[i] + self.scratch[i].qdd * dt;
            self.qd[i] = qd;
            self.q[i] += qd * dt;
        }
        // The root: a0 is the spatial acceleration about O, which is the root's centre
        // now, so the centre's acceleration is a0.lin + w × v.
        let root = &mut self.root;
        let accel = a0.lin + root.angvel.cross(root.linvel);
        root.angvel += a0.ang * dt;
        root.linvel += accel * dt;
        root.position += root.linvel * dt;
        root.rotation = normalize(from_scaled_axis(root.angvel * dt) * root.rotation);
        self.update_kinematics();
        true
    }

    /// `snapshot` into `out`, which has this body's length (no allocation).
    pub fn snapshot_into(&self, out: &mut BodyState) {
        out.root = self.root;
        out.q.copy_from_slice(&self.q);
        out.qd.copy_from_slice(&self.qd);
    }

    /// The state the integrator advances.
    pub fn snapshot(&self) -> BodyState {
        BodyState {
            root: self.root,
            q: self.q.clone(),
            qd: self.qd.clone(),
        }
    }

    /// Puts the body in `state` (and its links' poses and velocities with it).
    pub fn restore(&mut self, state: &BodyState) {
        self.root = state.root;
        self.root.rotation = normalize(self.root.rotation);
        self.q.copy_from_slice(&state.q);
        self.qd.copy_from_slice(&state.qd);
        self.update_kinematics();
    }

    /// Each hinge's articulated inertia D as the last `derivative` found it (index =
    /// link; the root's 0).
    pub fn hinge_inertias(&self) -> Vec<f32> {
        self.scratch
            .iter()
            .enumerate()
            .map(|(i, s)| if i == 0 { 0.0 } else { s.d })
            .collect()
    }

    /// The time derivative of the state now, under the external forces set and
    /// the hinge torques `torque` (index = link; the root's ignored): forward
    /// dynamics by the ABA with every force explicit. Writes into `rate`.
    pub fn derivative(&mut self, torque: &[f32], rate: &mut BodyRate) -> bool {
        self.derivative_with(&mut |i, _, _, _| torque[i], rate)
    }

    /// As `derivative`, each hinge's torque asked of `torque(link, q, q', D)` as
    /// the ABA reaches it, D the hinge's articulated inertia about its axis now
    /// (the subtree beyond it, its own hinges free, the parent held): what a motor
    /// whose quickness follows the inertia it moves needs.
    pub fn derivative_with(
        &mut self,
        torque: &mut dyn FnMut(usize, f32, f32, f32) -> f32,
        rate: &mut BodyRate,
    ) -> bool {
        self.bias_pass();
        let links = std::mem::take(&mut self.links);
        let a0 = self.solve(&mut |i, q, qd, d| (torque(i, q, qd, d), 0.0), &links);
        self.links = links;
        let Some(a0) = a0 else {
            return false;
        };
        for i in 1..self.links.len() {
            rate.qdd[i] = self.scratch[i].qdd;
        }
        let root = &self.root;
        rate.velocity = root.linvel;
        rate.angvel = root.angvel;
        rate.accel = a0.lin + root.angvel.cross(root.linvel);
        rate.alpha = a0.ang;
        rate.qd.copy_from_slice(&self.qd);
        let w = root.angvel;
        rate.qrot = glam::Vec4::from(Quat::from_xyzw(w.x, w.y, w.z, 0.0) * root.rotation) * 0.5;
        true
    }

    /// Holds at its limit, for this step, every hinge not held yet that the
    /// accelerations just found would take past one. True if there was any.
    fn hold_new_stops(&mut self, dt: f32) -> bool {
        let mut any = false;
        for i in 1..self.links.len() {
            let sc = self.scratch[i];
            if sc.stop.is_none() {
                let stop = self.limit_hit(i, self.qd[i] + sc.qdd * dt, dt);
                any |= stop.is_some();
                self.scratch[i].stop = stop;
            }
        }
        any
    }

    /// ABA passes 2 (inwards: articulated inertias and bias forces) and 3 (outwards:
    /// accelerations, into `scratch[i].qdd`). Returns the root's acceleration, or
    /// `None` if its articulated inertia cannot be inverted.
    fn accelerations(&mut self, dt: f32) -> Option<Spatial> {
        let springs = std::mem::take(&mut self.springs);
        let stops: Vec<Option<f32>> = self.scratch.iter().map(|sc| sc.stop).collect();
        let links = std::mem::take(&mut self.links);
        let result = self.solve(
            &mut |i, q, qd, d0| {
                let spring = springs[i];
                let damping = links[i].damping;
                let mut implicit = damping * dt + spring.stiffness * dt * dt;
                let mut tau = spring.stiffness * (spring.rest - q - qd * dt) - damping * qd;
                if let Some(stop) = stops[i] {
                    // A stiff implicit spring to the limit, LIMIT_STIFFNESS times the joint's
                    // articulated inertia: the hinge ends the step (nearly) on the limit,
                    // and the stop's torque reaches the whole tree like any joint torque.
                    let kappa = LIMIT_STIFFNESS * d0;
                    implicit += kappa;
                    tau += kappa / (dt * dt) * (stop - q - qd * dt);
                }
                (tau, implicit)
            },
            &links,
        );
        self.springs = springs;
        self.links = links;
        result
    }

    /// Pass 1, outwards: each link's motion subspace, velocity-product term, own
    /// spatial inertia and bias force (with the external forces), into `scratch`.
    fn bias_pass(&mut self) {
        let n = self.links.len();
        let o = self.root.position;
        for i in 0..n {
            let st = self.states[i];
            let l = &self.links[i];
            let r = st.position - o;
            let v = Spatial::new(st.angvel, st.linvel - st.angvel.cross(r));
            let rot = Mat3::from_quat(st.rotation);
            // rot * diag(I) column by column: the bits of the full product.
            let scaled = Mat3::from_cols(
                rot.x_axis * l.inertia.x,
                rot.y_axis * l.inertia.y,
                rot.z_axis * l.inertia.z,
            );
            let ic = scaled * rot.transpose();
            let inertia = Inertia::rigid(l.mass, r, ic);
            let (f, t) = self.external[i];
            let f_ext = Spatial::new(t + r.cross(f), f);
            let pa = v.cross_force(inertia.apply(v)) - f_ext;
            let (s, c) = if i == 0 {
                (Spatial::ZERO, Spatial::ZERO)
            } else {
                let axis = self.hinge_axis[i];
                let s = Spatial::new(axis, (self.hinge_point[i] - o).cross(axis));
                (s, v.cross_motion(s.scale(self.qd[i])))
            };
            let sc = &mut self.scratch[i];
            sc.s = s;
            sc.c = c;
            sc.rigid = inertia;
            sc.bias = pa;
        }
    }

    /// ABA passes 2 (inwards: articulated inertias and bias forces) and 3 (outwards:
    /// accelerations, into `scratch[i].qdd`), from pass 1's results. Each hinge's
    /// torque and the inertia its implicit terms add come from `hinge(link, q, q',
    /// D)`, D its articulated inertia about its axis. Returns the root's spatial
    /// acceleration, or `None` if its articulated inertia cannot be inverted.
    fn solve(
        &mut self,
        hinge: &mut dyn FnMut(usize, f32, f32, f32) -> (f32, f32),
        links: &[LinkSpec],
    ) -> Option<Spatial> {
        let n = links.len();
        for sc in &mut self.scratch {
            sc.ia = sc.rigid;
            sc.pa = sc.bias;
        }
        for i in (1..n).rev() {
            let parent = links[i].parent.unwrap_or(0);
            let sc = self.scratch[i];
            let u_vec = sc.ia.apply(sc.s);
            let d0 = sc.s.dot(u_vec);
            let (tau, implicit) = hinge(i, self.q[i], self.qd[i], d0);
            let d = d0 + implicit;
            let u = tau - sc.s.dot(sc.pa);
            let ia = sc.ia.minus_outer(u_vec, d);
            let pa = sc.pa + ia.apply(sc.c) + u_vec.scale(u / d);
            let sc = &mut self.scratch[i];
            sc.u_vec = u_vec;
            sc.d = d;
            sc.u = u;
            let p = &mut self.scratch[parent];
            p.ia.add(&ia);
            p.pa += pa;
        }
        let a0 = self.scratch[0]
            .ia
            .solve(Spatial::ZERO - self.scratch[0].pa)?;
        self.scratch[0].a = a0;
        for (i, link) in links.iter().enumerate().skip(1) {
            let parent = link.parent.unwrap_or(0);
            let sc = self.scratch[i];
            let a = self.scratch[parent].a + sc.c;
            let qdd = (sc.u - sc.u_vec.dot(a)) / sc.d;
            self.scratch[i].a = a + sc.s.scale(qdd);
            self.scratch[i].qdd = qdd;
        }
        Some(a0)
    }
}

/// The body's answer to hinge torques alone at one pose, with an extra inertia
/// `A_i` on every hinge: `x = (M + diag(A))^-1 tau`, M the joint-space mass matrix
/// of that pose (root included, free). It is the linear solve of a linearly
/// implicit step (`crate::physics::world`, the Rosenbrock-W steps): the hinges'
/// stiff springs and dampers folded into the ABA as an armature `h g c + (h g)^2 k`,
/// as PhysX's reduced-coordinate articulations fold an implicit drive into the
/// joint response. Factorised once per step (passes 2's inertias), then each
/// solve is one inward pass of forces and one outward pass of accelerations,
/// with no kinematics.
#[derive(Clone, Debug, Default)]
pub struct HingeResponse {
    /// The pose's motion subspaces and rigid inertias (from the last `derivative`).
    s: Vec<Spatial>,
    rigid: Vec<Inertia>,
    /// The factorisation: `U = IA s`, `D = s^T U + A`, and the root's IA.
    u: Vec<Spatial>,
    d: Vec<f32>,
    root: Option<Inertia>,
    /// Work space of a solve.
    pa: Vec<Spatial>,
    a: Vec<Spatial>,
    uu: Vec<f32>,
}

impl HingeResponse {
    pub fn new(links: usize) -> HingeResponse {
        HingeResponse {
            s: vec![Spatial::ZERO; links],
            rigid: vec![Inertia::rigid(0.0, Vec3::ZERO, Mat3::ZERO); links],
            u: vec![Spatial::ZERO; links],
            d: vec![0.0; links],
            root: None,
            pa: vec![Spatial::ZERO; links],
            a: vec![Spatial::ZERO; links],
            uu: vec![0.0; links],
        }
    }
}

impl Articulation {
    /// Keeps the pose of the last `derivative` (its subspaces and rigid inertias)
    /// in `r`, to factorise with `factor`.
    pub fn capture_pose(&self, r: &mut HingeResponse) {
        for (i, sc) in self.scratch.iter().enumerate() {
            r.s[i] = sc.s;
            r.rigid[i] = sc.rigid;
        }
    }

    /// Factorises `M + diag(armature)` at the pose captured in `r` (index = link;
    /// the root's ignored). False if the root's inertia cannot be inverted.
    pub fn factor(&self, r: &mut HingeResponse, armature: &[f32]) -> bool {
        let n = self.links.len();
        let mut ia = std::mem::take(&mut r.rigid);
        let rigid = ia.clone();
        for i in (1..n).rev() {
            let parent = self.links[i].parent.unwrap_or(0);
            let u = ia[i].apply(r.s[i]);
            let d = r.s[i].dot(u) + armature[i];
            r.u[i] = u;
            r.d[i] = d;
            let child = ia[i].minus_outer(u, d);
            ia[parent].add(&child);
        }
        let ok = ia[0].solve(Spatial::ZERO).is_some() && r.d[1..].iter().all(|d| *d > 0.0);
        r.root = ok.then_some(ia[0]);
        r.rigid = rigid;
        ok
    }

    /// `x = (M + diag(A))^-1 tau` from the factorisation in `r`: the hinges'
    /// accelerations into `qdd` (index = link) and the root's spatial acceleration
    /// (about the root's centre, world axes) returned. `None` without a factorisation.
    pub fn respond(&self, r: &mut HingeResponse, tau: &[f32], qdd: &mut [f32]) -> Option<Spatial> {
        let n = self.links.len();
        let root = r.root?;
        r.pa.fill(Spatial::ZERO);
        for i in (1..n).rev() {
            let parent = self.links[i].parent.unwrap_or(0);
            let u = tau[i] - r.s[i].dot(r.pa[i]);
            r.uu[i] = u;
            let pa = r.pa[i] + r.u[i].scale(u / r.d[i]);
            r.pa[parent] += pa;
        }
        let a0 = root.solve(Spatial::ZERO - r.pa[0])?;
        r.a[0] = a0;
        for i in 1..n {
            let parent = self.links[i].parent.unwrap_or(0);
            let a = r.a[parent];
            let x = (r.uu[i] - r.u[i].dot(a)) / r.d[i];
            qdd[i] = x;
            r.a[i] = a + r.s[i].scale(x);
        }
        Some(a0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    /// A chain of `n` unit rods along z on x hinges (alternating with y).
    fn chain(n: usize) -> Vec<LinkSpec> {
        (0..n)
            .map(|i| LinkSpec {
                parent: i.checked_sub(1),
                anchor: Vec3::new(0.0, 0.0, 0.5),
                frame: Quat::IDENTITY,
                axis: if i % 2 == 0 { Vec3::X } else { Vec3::Y },
                offset: Vec3::new(0.0, 0.0, 0.5),
                mass: 1.0 + i as f32 * 0.3,
                inertia: Vec3::new(0.09, 0.09, 0.01),
                limits: None,
                damping: 0.0,
            })
            .collect()
    }

    fn energy(a: &Articulation) -> f32 {
        (0..a.len())
            .map(|i| {
                let s = a.state(i);
                let l = &a.links[i];
                let w = s.rotation.inverse() * s.angvel;
                0.5 * l.mass * s.linvel.length_squared() + 0.5 * (l.inertia * w * w).element_sum()
            })
            .sum()
    }

    fn momentum(a: &Articulation) -> (Vec3, Vec3) {
        let mut p = Vec3::ZERO;
        let mut l = Vec3::ZERO;
        for i in 0..a.len() {
            let s = a.state(i);
            let spec = &a.links[i];
            let rot = Mat3::from_quat(s.rotation);
            let ic = rot * Mat3::from_diagonal(spec.inertia) * rot.transpose();
            p += s.linvel * spec.mass;
            l += ic * s.angvel + s.position.cross(s.linvel * spec.mass);
        }
        (p, l)
    }

    /// Pseudo-random floats in [-1, 1) (an LCG: the test needs no seed source).
    fn floats(n: usize) -> Vec<f32> {
        let mut x = 0x2545_f491_u32;
        (0..n)
            .map(|_| {
                x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (x >> 8) as f32 / (1u32 << 23) as f32 - 1.0
            })
            .collect()
    }

    #[test]
    fn the_shortcuts_give_glams_very_bits() {
        let v = floats(8000);
        for c in v.chunks_exact(8) {
            let r = crate::physics::exact::normalize(Quat::from_xyzw(c[0], c[1], c[2], c[3]));
            let angle = 4.0 * c[4];
            for (b, axis) in Vec3::AXES.iter().enumerate() {
                let want = r * Quat::from_axis_angle(*axis, angle);
                let got = turned_about_basis(r, b, angle);
                assert_eq!(
                    Vec4::from(want).to_array().map(f32::to_bits),
                    Vec4::from(got).to_array().map(f32::to_bits),
                    "{r:?} about {b} by {angle}"
                );
            }
            let rot = Mat3::from_quat(r);
            let d = Vec3::new(c[5].abs(), c[6].abs(), c[7].abs());
            let want = rot * Mat3::from_diagonal(d);
            let got = Mat3::from_cols(rot.x_axis * d.x, rot.y_axis * d.y, rot.z_axis * d.z);
            assert_eq!(
                want.to_cols_array().map(f32::to_bits),
                got.to_cols_array().map(f32::to_bits)
            );
        }
    }

    #[test]
    fn the_hinge_response_is_the_abas_answer_to_torques_alone() {
        // At rest, with no external force, the ABA's accelerations under hinge
        // torques are M^-1 tau; the response with no armature must say the same,
        // and with an armature A on one hinge (M + A)^-1 tau.
        let mut a = Articulation::new(chain(4), Vec3::new(0.1, 0.2, 0.3), Quat::from_rotation_y(0.4));
        a.q[1] = 0.3;
        a.q[2] = -0.5;
        a.q[3] = 0.8;
        a.update_kinematics();
        let tau = [0.0, 1.5, -0.7, 0.4];
        let mut rate = BodyRate::zero(4);
        assert!(a.derivative(&tau, &mut rate));
        let mut r = HingeResponse::new(4);
        a.capture_pose(&mut r);
        assert!(a.factor(&mut r, &[0.0; 4]));
        let mut qdd = [0.0; 4];
        let a0 = a.respond(&mut r, &tau, &mut qdd).unwrap();
        for i in 1..4 {
            assert!((qdd[i] - rate.qdd[i]).abs() < 1e-4 * (1.0 + rate.qdd[i].abs()), "{i}");
        }
        assert!((a0.ang - rate.alpha).length() < 1e-4);
        // An armature on hinge 2 slows that hinge: (M + A) x = tau with x from the
        // response, checked through M's own answer: M x = tau - A x.
        let arm = [0.0, 0.0, 2.0, 0.0];
        assert!(a.factor(&mut r, &arm));
        let mut x = [0.0; 4];
        a.respond(&mut r, &tau, &mut x).unwrap();
        let rest: Vec<f32> = (0..4).map(|i| tau[i] - arm[i] * x[i]).collect();
        assert!(a.factor(&mut r, &[0.0; 4]));
        let mut y = [0.0; 4];
        a.respond(&mut r, &rest, &mut y).unwrap();
        for i in 1..4 {
            assert!((x[i] - y[i]).abs() < 1e-4 * (1.0 + x[i].abs()), "{i}: {} vs {}", x[i], y[i]);
        }
    }

    #[test]
    fn the_root_link_hangs_its_children_by_their_hinges() {
        let a = Articulation::new(chain(3), Vec3::ZERO, Quat::IDENTITY);
        assert!((a.state(1).position - Vec3::new(0.0, 0.0, 1.0)).length() < 1e-6);
        assert!((a.state(2).position - Vec3::new(0.0, 0.0, 2.0)).length() < 1e-6);
        assert_eq!(a.hinge(2).0, Vec3::new(0.0, 0.0, 1.5));
    }

    #[test]
    fn a_hinge_turns_its_child_by_the_right_hand_rule() {
        let mut a = Articulation::new(chain(2), Vec3::ZERO, Quat::IDENTITY);
        a.q[1] = std::f32::consts::FRAC_PI_2;
        a.update_kinematics();
        // Link 1 turns about +y, which turns +z to +x.
        let p = a.state(1).position;
        assert!((p - Vec3::new(0.5, 0.0, 0.5)).length() < 1e-6, "{p}");
    }

    #[test]
    fn a_free_chain_keeps_its_momentum_and_energy() {
        let mut a = Articulation::new(chain(5), Vec3::ZERO, Quat::IDENTITY);
        for i in 1..5 {
            a.qd[i] = if i % 2 == 0 { 1.5 } else { -1.0 };
        }
        a.root.angvel = Vec3::new(0.2, -0.1, 0.4);
        a.root.linvel = Vec3::new(0.3, 0.0, -0.2);
        a.update_kinematics();
        let (p0, _) = momentum(&a);
        let e0 = energy(&a);
        let c0 = {
            let m: f32 = a.links.iter().map(|l| l.mass).sum();
            (0..5)
                .map(|i| a.state(i).position * a.links[i].mass)
                .sum::<Vec3>()
                / m
        };
        let l0 = {
            let (_, l) = momentum(&a);
            l - c0.cross(p0)
        };
        for _ in 0..2000 {
            assert!(a.step(0.001));
        }
        let (p1, l1_o) = momentum(&a);
        let m: f32 = a.links.iter().map(|l| l.mass).sum();
        let c1 = (0..5)
            .map(|i| a.state(i).position * a.links[i].mass)
            .sum::<Vec3>()
            / m;
        let l1 = l1_o - c1.cross(p1);
        assert!((p1 - p0).length() < 2e-3 * p0.length(), "{p0} -> {p1}");
        assert!((l1 - l0).length() < 2e-2 * l0.length(), "{l0} -> {l1}");
        let e1 = energy(&a);
        assert!((e1 - e0).abs() < 0.02 * e0, "energy {e0} -> {e1}");
    }

    /// A chain of `n` whose hinges have the damper `damping`.
    fn damped(n: usize, damping: f32) -> Vec<LinkSpec> {
        let mut specs = chain(n);
        for l in &mut specs[1..] {
            l.damping = damping;
        }
        specs
    }

    fn hold(dt: f32, steps: usize) -> Articulation {
        let mut a = Articulation::new(damped(3, 1e3), Vec3::ZERO, Quat::IDENTITY);
        for i in 1..3 {
            a.set_spring(i, 1e6, 0.5);
        }
        for _ in 0..steps {
            assert!(a.step(dt));
        }
        a
    }

    #[test]
    fn a_stiff_motor_holds_its_rest_angle_at_a_large_step() {
        let a = hold(0.05, 200);
        for i in 1..3 {
            assert!((a.angle(i) - 0.5).abs() < 1e-3, "{}", a.angle(i));
            assert!(a.rate(i).abs() < 1e-3);
        }
    }

    #[test]
    fn a_motor_keeps_the_momentum_of_a_free_body_to_first_order() {
        // The motor's torque is internal. Semi-implicit Euler in reduced coordinates
        // keeps momentum only to first order in dt (the world restores it after each
        // step, see `crate::physics::world`), so the error shrinks with the step.
        let drift = |dt: f32| {
            let mut a = Articulation::new(damped(3, 1.0), Vec3::ZERO, Quat::IDENTITY);
            for i in 1..3 {
                a.set_spring(i, 100.0, 0.5);
            }
            let (mut worst, mut scale) = (0.0f32, 0.0f32);
            for _ in 0..(0.5 / dt) as usize {
                a.step(dt);
                let (p, _) = momentum(&a);
                let moving: f32 = (0..3)
                    .map(|i| a.state(i).linvel.length() * a.links[i].mass)
                    .sum();
                worst = worst.max(p.length());
                scale = scale.max(moving);
            }
            worst / scale
        };
        let (coarse, fine) = (drift(1e-3), drift(1e-4));
        assert!(fine < 0.01, "{fine}");
        assert!(fine < coarse * 0.3, "{coarse} -> {fine}");
    }

    #[test]
    fn a_limit_stops_the_hinge() {
        let mut specs = damped(2, 1.0);
        specs[1].limits = Some((-0.3, 0.3));
        let mut a = Articulation::new(specs, Vec3::ZERO, Quat::IDENTITY);
        a.set_spring(1, 100.0, 2.0);
        // The spring pulls far past the limit; the stop holds it there, passing it
        // at most by the one step it takes to see it coming.
        let mut worst = 0.0f32;
        for _ in 0..100 {
            a.step(0.05);
            worst = worst.max(a.angle(1));
        }
        assert!(worst < 0.3 + 0.02, "{worst}");
        assert!((a.angle(1) - 0.3).abs() < 2e-3, "{}", a.angle(1));
    }
}
