//! The skeleton as one rapier3d multibody (reduced coordinates, like the ODE
//! articulated bodies of the paper's section 5): the root body is free, every hinge
//! a multibody joint with one free angular axis (rapier's multibody joints cannot
//! have two). No colliders: mass properties are set directly.
//!
//! The motors are an implicit joint spring (stiffness) and joint damping, both in
//! the multibody's generalised dynamics, so they need no solver iterations. In rapier
//! each solver iteration is a substep of `dt`, so the motion depends on it.
use super::featherstone::LinkState;
use super::Skeleton;
use glam::{Quat, Vec3};
use rapier3d::prelude::*;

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

/// A rapier world holding the creature's multibody.
pub struct RapierBody {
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
    handles: Vec<RigidBodyHandle>,
    /// Per hinge: its multibody link, and the slot of its angle (3 + axis).
    links: Vec<(usize, usize)>,
    multibody: Option<MultibodyJointHandle>,
}

impl RapierBody {
    pub fn new(skeleton: &Skeleton, dt: f32, solver_iterations: usize) -> RapierBody {
        let params = IntegrationParameters {
            dt,
            num_solver_iterations: solver_iterations.max(1),
            // Our own blow-up test needs to see the real speed: no clamp at 400 m/s.
            normalized_max_linear_velocity: Real::MAX,
            ..Default::default()
        };
        let mut bodies = RigidBodySet::new();
        let handles: Vec<_> = skeleton
            .bodies
            .iter()
            .map(|b| {
                let rb = RigidBodyBuilder::dynamic()
                    .pose(pose(b.position, b.rotation))
                    .additional_mass_properties(MassProperties::new(Vec3::ZERO, b.mass, b.inertia))
                    .can_sleep(false)
                    .build();
                bodies.insert(rb)
            })
            .collect();
        let mut multibody_joints = MultibodyJointSet::new();
        let mut joints = Vec::with_capacity(skeleton.hinges.len());
        for h in &skeleton.hinges {
            let (locked, axis) = hinge(h.axis);
            let mut builder = GenericJointBuilder::new(locked)
                .local_frame1(pose(h.anchor, h.frame))
                .local_frame2(pose(h.child_anchor, Quat::IDENTITY));
            if let Some((lo, hi)) = h.limits {
                builder = builder.limits(axis, [lo, hi]);
            }
            let handle = multibody_joints
                .insert(handles[h.parent], handles[h.child], builder.build(), true)
                .expect("a tree of new bodies always forms a valid multibody");
            joints.push(handle);
        }
        let multibody = joints.first().copied();
        let mut links = Vec::with_capacity(joints.len());
        if let Some((mb, _)) = multibody.and_then(|h| multibody_joints.get_mut(h)) {
            // rapier damps every angular DOF by 0.1 by default, the free root's too,
            // which would be a torque from nowhere: only our motors damp.
            mb.damping_mut().fill(0.0);
        }
        for (handle, h) in joints.iter().zip(&skeleton.hinges) {
            let (mb, link) = multibody_joints
                .get_mut(*handle)
                .expect("joint just inserted");
            let index = mb.link(link).expect("link just inserted").assembly_id();
            mb.damping_mut()[index] = h.damping;
            links.push((link, 3 + h.axis));
        }
        RapierBody {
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
            handles,
            links,
            multibody,
        }
    }

    fn multibody_mut(&mut self) -> Option<&mut Multibody> {
        let h = self.multibody?;
        self.multibody_joints.get_mut(h).map(|(mb, _)| mb)
    }

    fn multibody(&self) -> Option<&Multibody> {
        let h = self.multibody?;
        self.multibody_joints.get(h).map(|(mb, _)| mb)
    }

    pub fn state(&self, b: usize) -> LinkState {
        let rb = &self.bodies[self.handles[b]];
        LinkState {
            position: rb.translation(),
            rotation: *rb.rotation(),
            linvel: rb.linvel(),
            angvel: rb.angvel(),
        }
    }

    pub fn set_external(&mut self, b: usize, force: Vec3, torque: Vec3) {
        let rb = &mut self.bodies[self.handles[b]];
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(force, false);
        rb.add_torque(torque, false);
    }

    pub fn hinge_angle(&self, h: usize) -> f32 {
        let (link, slot) = self.links[h];
        self.multibody()
            .and_then(|mb| mb.link(link))
            .map_or(0.0, |l| l.joint.coords()[slot])
    }

    pub fn set_spring(&mut self, h: usize, stiffness: f32, rest: f32) {
        let (link, slot) = self.links[h];
        if let Some(l) = self.multibody_mut().and_then(|mb| mb.link_mut(link)) {
            l.joint.set_spring(slot, stiffness, rest);
        }
    }

    pub fn hinge_frame(&self, h: usize) -> (Vec3, Vec3) {
        let (link, slot) = self.links[h];
        let Some(l) = self.multibody().and_then(|mb| mb.link(link)) else {
            return (Vec3::ZERO, Vec3::X);
        };
        // The hinge turns the child side's frame 2 about its own axis, so that axis
        // is the same in world axes on both sides of the joint.
        let frame = *self.bodies[l.rigid_body_handle()].position() * l.joint.data.local_frame2;
        (
            frame.translation,
            (frame.rotation * Vec3::AXES[slot - 3]).normalize(),
        )
    }

    pub fn step(&mut self) {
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
    }

    pub fn add_rigid_motion(&mut self, dx: Vec3, dv: Vec3, dw: Vec3, about: Vec3) {
        let root_offset = self.bodies[self.handles[0]].translation() + dx - about;
        let Some(handle) = self.multibody else { return };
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
        for &h in &self.handles {
            let rb = &mut self.bodies[h];
            let r = rb.translation() - about;
            let (lv, av) = (rb.linvel(), rb.angvel());
            rb.set_linvel(lv + dv + dw.cross(r), false);
            rb.set_angvel(av + dw, false);
        }
    }

    pub fn set_rigid_velocity(&mut self, linvel: Vec3, angvel: Vec3) {
        let origin = self.bodies[self.handles[0]].translation();
        if let Some(mb) = self.multibody_mut() {
            let mut gv = mb.generalized_velocity_mut();
            gv.fill(0.0);
            for k in 0..3 {
                gv[k] = linvel[k];
                gv[3 + k] = angvel[k];
            }
        }
        for &h in &self.handles {
            let rb = &mut self.bodies[h];
            let r = rb.translation() - origin;
            rb.set_linvel(linvel + angvel.cross(r), true);
            rb.set_angvel(angvel, true);
        }
    }
}
