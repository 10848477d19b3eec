//! The rapier world of a configuration: bodies, colliders, the articulations and their
//! drives, and the exchange of state with the configuration.
//!
//! Each step follows robotic's physx engine: the joint coordinates the caller left in the
//! configuration become the drive targets ([`PhysicsWorld::drive`]), the world advances
//! ([`PhysicsWorld::step`]), and the simulated poses of the free bodies and the joint
//! coordinates are written back ([`PhysicsWorld::pull`]).
//!
//! Articulations are rapier multibodies (reduced coordinates, like PhysX articulations)
//! whose base is a fixed body. Each joint dof has a drive that makes the joint velocity
//! `ẋ = target_vel + kp/(kd + kp·dt)·(target − x)` with a force up to `motorLimit`: the
//! overdamped limit of robotic's PD drive `f = kp·(target − x) + kd·(target_vel − ẋ)` on
//! links as light as a robot's (its second pole, at −kd/inertia, is thousands of 1/s
//! away), measured on robotic's Panda: a 0.1 rad step reaches 63 % after 0.1 s = kd/kp.
//! (rapier's force-based multibody motors are not used: their soft constraint diverges at
//! 1 ms steps for joints that carry most of an arm.) The joint limits of the
//! configuration bound the coordinates. Joint coordinates are read from the links' poses relative
//! to their parents (hinge angles unwrapped to the branch nearest the previous value).

use super::assembly::{axis, integration_parameters, BodyLink, DriveJoint, WorldBuilder};
use super::params::PhysicsParams;
use super::scene::{JointDofs, Scene};
use crate::error::{Result, SimError};
use nalgebra::Vector3;
use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, FixedJointBuilder, ImpulseJointHandle, ImpulseJointSet,
    IntegrationParameters, IslandManager, MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodyHandle,
    RigidBodySet,
};
use ry_kin::transform::pose_to_7;
use ry_kin::{Config, FrameId, Pose};
use std::collections::BTreeMap;

/// The longest substep (s) of a step: a step of up to this length is integrated once,
/// longer ones are split (a 10 ms step into 4).
const MAX_SUBSTEP: f64 = 2.5e-3;

/// Two bodies glued by [`PhysicsWorld::attach`].
#[derive(Debug, Clone)]
struct Attachment {
    from: RigidBodyHandle,
    to: RigidBodyHandle,
    joint: ImpulseJointHandle,
}

/// The rapier world of a configuration (see the module doc).
pub struct PhysicsWorld {
    params: PhysicsParams,
    integration: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    ccd: CCDSolver,
    links: Vec<BodyLink>,
    joints: Vec<DriveJoint>,
    /// Indices into `links` of the dynamic links, in frame order.
    free: Vec<usize>,
    attachments: Vec<Attachment>,
}

impl std::fmt::Debug for PhysicsWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsWorld")
            .field("params", &self.params)
            .field("bodies", &self.bodies.len())
            .field("colliders", &self.colliders.len())
            .field("joints", &self.joints.len())
            .field("free", &self.free.len())
            .finish_non_exhaustive()
    }
}

fn unwrap_angle(angle: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    angle + tau * ((near - angle) / tau).round()
}

/// The physics coordinates of a joint from its link's pose relative to its parent link.
fn read_coords(body_to_parent: &Pose, frame1: &Pose, dofs: &JointDofs, previous: &[f64]) -> Vec<f64> {
    let m = frame1.inverse() * body_to_parent;
    dofs.axes
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let prev = previous.get(k).copied().unwrap_or(0.0);
            if a < 3 {
                m.translation.vector[a]
            } else {
                let q = m.rotation.quaternion();
                let angle = 2.0 * q.imag()[a - 3].atan2(q.w);
                unwrap_angle(angle, prev)
            }
        })
        .collect()
}

impl PhysicsWorld {
    /// The world of a configuration at its current state (see [`Scene`] for what becomes
    /// what). Joint velocities start at 0.
    ///
    /// # Errors
    /// A joint type articulations cannot carry.
    pub fn new(config: &mut Config, params: &PhysicsParams) -> Result<PhysicsWorld> {
        let scene = Scene::new(config)?;
        let mut builder = WorldBuilder::with_ground(params, scene.links.len());
        for (li, link) in scene.links.iter().enumerate() {
            builder.add_link(config, li, link, params)?;
        }
        let WorldBuilder {
            bodies,
            colliders,
            multibody_joints,
            links,
            joints,
            free,
        } = builder;
        let mut world = PhysicsWorld {
            params: params.clone(),
            integration: integration_parameters(params),
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            ccd: CCDSolver::new(),
            links,
            joints,
            free,
            attachments: Vec::new(),
        };
        world.index_velocities();
        for j in &world.joints {
            if let Some((mb, _)) = world.multibody_joints.get_mut(j.handle) {
                mb.set_self_contacts_enabled(false);
            }
        }
        world.set_joints(config, None)?;
        Ok(world)
    }

    /// Finds where each joint's velocities sit in its multibody's generalized velocity
    /// (the links' dofs in link order).
    fn index_velocities(&mut self) {
        let mut offsets: BTreeMap<(u32, u32), usize> = BTreeMap::new();
        for mb in self.multibody_joints.multibodies() {
            let mut offset = 0;
            for link in mb.links() {
                offsets.insert(link.rigid_body_handle().0.into_raw_parts(), offset);
                offset += link.joint().ndofs();
            }
        }
        for j in &mut self.joints {
            // a multibody joint's handle is its child body's
            let key = RigidBodyHandle(j.handle.0).0.into_raw_parts();
            j.vel_offset = offsets.get(&key).copied().unwrap_or(0);
        }
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &PhysicsParams {
        &self.params
    }

    /// The dynamic links (RAI's free frames), in frame order.
    ///
    /// # Errors
    /// A free frame that was deleted from the configuration.
    pub fn free_frames(&self, config: &Config) -> Result<Vec<FrameId>> {
        self.free
            .iter()
            .map(|&l| self.links[l].frame.resolve(config))
            .collect()
    }

    fn joint_target(config: &Config, j: &DriveJoint, id: FrameId) -> Vec<f64> {
        config
            .frame_joint_state(id)
            .iter()
            .map(|q| j.dofs.scale * q)
            .collect()
    }

    /// The velocity of joint `id` in `q_dot` (active joints, q order; a mimic takes its
    /// source's), physics coordinates.
    fn joint_velocity(config: &Config, j: &DriveJoint, id: FrameId, q_dot: Option<&[f64]>) -> Vec<f64> {
        let n = j.dofs.axes.len();
        let Some(q_dot) = q_dot else {
            return vec![0.0; n];
        };
        let src = config.frames()[id.0]
            .joint
            .as_ref()
            .and_then(|jt| jt.mimic)
            .unwrap_or(id);
        match config.layout().q_index.get(src.0).copied().flatten() {
            Some(start) => (0..n)
                .map(|k| j.dofs.scale * q_dot.get(start + k).copied().unwrap_or(0.0))
                .collect(),
            None => vec![0.0; n],
        }
    }

    /// Sets the drive targets to the configuration's joint coordinates, with target
    /// velocities from `q_dot` (active joints in q order; `None`: 0, as robotic's physx
    /// engine drives its joints in `Simulation.step`).
    ///
    /// # Errors
    /// A joint frame that was deleted.
    pub fn drive(&mut self, config: &Config, q_dot: Option<&[f64]>) -> Result<()> {
        for j in &self.joints {
            let id = j.frame.resolve(config)?;
            let target = Self::joint_target(config, j, id);
            let vel = Self::joint_velocity(config, j, id, q_dot);
            let Some((mb, link_id)) = self.multibody_joints.get_mut(j.handle) else {
                continue;
            };
            let Some(link) = mb.link_mut(link_id) else {
                continue;
            };
            for (k, &a) in j.dofs.axes.iter().enumerate() {
                let t = target.get(k).copied().unwrap_or(0.0);
                let v = vel.get(k).copied().unwrap_or(0.0);
                link.joint.data.set_motor(axis(a), t, v, j.kp, j.kd);
                link.joint.data.set_motor_max_force(axis(a), j.limit);
            }
        }
        Ok(())
    }

    /// Puts every joint at the configuration's coordinates at once, with velocities from
    /// `q_dot` (as [`PhysicsWorld::drive`]), and drives it there.
    ///
    /// # Errors
    /// A joint frame that was deleted.
    pub fn set_joints(&mut self, config: &Config, q_dot: Option<&[f64]>) -> Result<()> {
        for j in &mut self.joints {
            let id = j.frame.resolve(config)?;
            let target = Self::joint_target(config, j, id);
            let vel = Self::joint_velocity(config, j, id, q_dot);
            let Some((mb, link_id)) = self.multibody_joints.get_mut(j.handle) else {
                continue;
            };
            let Some(link) = mb.link_mut(link_id) else {
                continue;
            };
            let current = read_coords(&link.joint.body_to_parent(), &j.frame1, &j.dofs, &j.coords);
            let delta: Vec<f64> = target.iter().zip(&current).map(|(t, c)| t - c).collect();
            link.joint.apply_displacement(&delta);
            let mut gv = mb.generalized_velocity_mut();
            for (k, v) in vel.iter().enumerate() {
                if let Some(slot) = gv.get_mut(j.vel_offset + k) {
                    *slot = *v;
                }
            }
            j.coords = target;
        }
        let roots: Vec<RigidBodyHandle> = self
            .multibody_joints
            .multibodies()
            .map(|mb| mb.root().rigid_body_handle())
            .collect();
        for root in roots {
            if let Some(id) = self.multibody_joints.rigid_body_link(root).map(|l| l.multibody) {
                if let Some(mb) = self.multibody_joints.get_multibody_mut(id) {
                    mb.forward_kinematics(&self.bodies, true);
                    mb.update_rigid_bodies(&mut self.bodies, true);
                }
            }
        }
        self.drive(config, q_dot)
    }

    /// Sets the largest force (or torque) of joint `frame`'s drive (`None`: its
    /// `motorLimit` again) — how hard a finger squeezes what it closes on.
    ///
    /// # Errors
    /// A frame that is not a driven joint.
    pub fn set_force_limit(&mut self, config: &Config, frame: FrameId, force: Option<f64>) -> Result<()> {
        config.frame(frame)?;
        let default = self.params.motor_limit;
        let mut found = false;
        for j in &mut self.joints {
            // the joint itself and the joints that mimic it
            let id = j.frame.resolve(config)?;
            let source = config.frames()[id.0].joint.as_ref().and_then(|jt| jt.mimic);
            if id != frame && source != Some(frame) {
                continue;
            }
            found = true;
            j.limit = match force {
                Some(f) if f >= 0.0 && f.is_finite() => f,
                _ => j.default_limit.unwrap_or(default),
            };
        }
        if !found {
            return Err(SimError::invalid(
                "physics",
                format!(
                    "frame '{}' is not a simulated joint",
                    config.frames()[frame.0].name
                ),
            ));
        }
        Ok(())
    }

    /// The drive gains `(kp, kd)` of joint `frame`, if it is a driven joint.
    #[must_use]
    pub fn gains(&self, config: &Config, frame: FrameId) -> Option<(f64, f64)> {
        let uid = config.frames().get(frame.0)?.uid;
        self.joints
            .iter()
            .find(|j| j.frame.uid() == uid)
            .map(|j| (j.kp, j.kd))
    }

    /// Moves the body of a free frame to the configuration's pose of that frame, at rest.
    ///
    /// # Errors
    /// A frame that is not a free frame.
    pub fn set_free_pose(&mut self, config: &mut Config, frame: FrameId) -> Result<()> {
        let uid = config.frame(frame)?.uid;
        let pose = config.world(frame)?;
        let body = self
            .free
            .iter()
            .map(|&l| &self.links[l])
            .find(|l| l.frame.uid() == uid)
            .and_then(|l| l.body)
            .ok_or_else(|| {
                SimError::invalid(
                    "physics",
                    format!("frame '{}' is not a free frame", config.frames()[frame.0].name),
                )
            })?;
        if let Some(b) = self.bodies.get_mut(body) {
            b.set_position(pose, true);
            b.set_linvel(Vector3::zeros(), true);
            b.set_angvel(Vector3::zeros(), true);
        }
        Ok(())
    }

    /// Advances the world by `dt` seconds.
    pub fn step(&mut self, dt: f64) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        self.integration.dt = dt;
        // rapier integrates every solver iteration as a substep, and each substep refactors
        // the articulations' mass matrices (most of a step's cost). Short steps need no
        // substeps: one integration with all iterations in it is PhysX's scheme; longer
        // steps are cut into substeps of at most MAX_SUBSTEP for stability.
        let iterations = self.params.solver_iterations.max(1);
        let substeps = ((dt / MAX_SUBSTEP).ceil() as usize).clamp(1, iterations);
        self.integration.num_solver_iterations = substeps;
        self.integration.num_internal_pgs_iterations = iterations.div_ceil(substeps);
        let gravity = Vector3::new(0.0, 0.0, self.params.gravity);
        self.pipeline.step(
            &gravity,
            &self.integration,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.ccd,
            &(),
            &(),
        );
    }

    /// Writes the simulated state into the configuration: the world poses of the dynamic
    /// links and every joint's coordinates (mimics follow their sources). Returns the
    /// velocities of the active joints in q order.
    ///
    /// # Errors
    /// Frames that were deleted.
    pub fn pull(&mut self, config: &mut Config) -> Result<Vec<f64>> {
        for &l in &self.free {
            let link = &self.links[l];
            if let Some(b) = link.body.and_then(|h| self.bodies.get(h)) {
                let id = link.frame.resolve(config)?;
                config.set_world(id, *b.position())?;
            }
        }
        let mut ids = Vec::with_capacity(self.joints.len());
        let mut values = Vec::with_capacity(self.joints.len());
        let mut q_dot = vec![0.0; config.joint_dim()];
        for j in &mut self.joints {
            let Some((mb, link_id)) = self.multibody_joints.get(j.handle) else {
                continue;
            };
            let Some(link) = mb.link(link_id) else {
                continue;
            };
            j.coords = read_coords(&link.joint.body_to_parent(), &j.frame1, &j.dofs, &j.coords);
            if j.mimic {
                continue;
            }
            let id = j.frame.resolve(config)?;
            let scale = if j.dofs.scale == 0.0 { 1.0 } else { j.dofs.scale };
            ids.push(id);
            values.extend(j.coords.iter().map(|c| c / scale));
            if let Some(start) = config.layout().q_index.get(id.0).copied().flatten() {
                let v = mb.joint_velocity(link);
                for k in 0..j.dofs.axes.len() {
                    if let (Some(slot), Some(vk)) = (q_dot.get_mut(start + k), v.get(k)) {
                        *slot = vk / scale;
                    }
                }
            }
        }
        if !ids.is_empty() {
            config.set_joint_state_of(&values, &ids)?;
        }
        Ok(q_dot)
    }

    /// The world poses `[x y z qw qx qy qz]` and velocities `[vx vy vz wx wy wz]` (of the
    /// centre of mass, world frame) of the dynamic links.
    #[must_use]
    pub fn free_state(&self) -> (Vec<[f64; 7]>, Vec<[f64; 6]>) {
        let mut poses = Vec::with_capacity(self.free.len());
        let mut vels = Vec::with_capacity(self.free.len());
        for &l in &self.free {
            match self.links[l].body.and_then(|h| self.bodies.get(h)) {
                Some(b) => {
                    poses.push(pose_to_7(b.position()));
                    let (v, w) = (b.linvel(), b.angvel());
                    vels.push([v.x, v.y, v.z, w.x, w.y, w.z]);
                }
                None => {
                    poses.push([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
                    vels.push([0.0; 6]);
                }
            }
        }
        (poses, vels)
    }

    /// Moves the dynamic links to the configuration's poses of their frames, with these
    /// velocities (empty: at rest) — robotic's `pushFreeStates`.
    ///
    /// # Errors
    /// Frames that were deleted; velocities of the wrong count.
    pub fn push_free(&mut self, config: &mut Config, velocities: &[[f64; 6]]) -> Result<()> {
        if !velocities.is_empty() && velocities.len() != self.free.len() {
            return Err(SimError::invalid(
                "physics",
                format!(
                    "{} frame velocities given for {} free frames",
                    velocities.len(),
                    self.free.len()
                ),
            ));
        }
        for (k, &l) in self.free.iter().enumerate() {
            let link = &self.links[l];
            let id = link.frame.resolve(config)?;
            let pose = config.world(id)?;
            if let Some(b) = link.body.and_then(|h| self.bodies.get_mut(h)) {
                b.set_position(pose, true);
                let v = velocities.get(k).copied().unwrap_or([0.0; 6]);
                b.set_linvel(Vector3::new(v[0], v[1], v[2]), true);
                b.set_angvel(Vector3::new(v[3], v[4], v[5]), true);
            }
        }
        Ok(())
    }

    fn body_of(&self, config: &Config, frame: FrameId) -> Result<RigidBodyHandle> {
        // the frame's link: itself or the nearest ancestor that is one
        let mut cur = Some(frame);
        while let Some(id) = cur {
            let uid = config.frame(id)?.uid;
            if let Some(l) = self.links.iter().find(|l| l.frame.uid() == uid) {
                return l.body.ok_or_else(|| {
                    SimError::invalid(
                        "physics",
                        format!("frame '{}' has no simulated body", config.frames()[id.0].name),
                    )
                });
            }
            cur = config.frames()[id.0].parent;
        }
        Err(SimError::invalid(
            "physics",
            "frame is not part of the simulation",
        ))
    }

    /// Glues the body of `to` to the body of `from` where they are (a fixed joint, as
    /// robotic's `Simulation.attach`).
    ///
    /// # Errors
    /// Frames without simulated bodies; both in the same body.
    pub fn attach(&mut self, config: &mut Config, from: FrameId, to: FrameId) -> Result<()> {
        let (a, b) = (self.body_of(config, from)?, self.body_of(config, to)?);
        if a == b {
            return Err(SimError::invalid(
                "Simulation.attach",
                "both frames are in the same body",
            ));
        }
        let (pa, pb) = match (self.bodies.get(a), self.bodies.get(b)) {
            (Some(x), Some(y)) => (*x.position(), *y.position()),
            _ => return Err(SimError::invalid("Simulation.attach", "unknown body")),
        };
        let joint = FixedJointBuilder::new()
            .local_frame1(pa.inverse() * pb)
            .local_frame2(Pose::identity())
            .contacts_enabled(false);
        let handle = self.impulse_joints.insert(a, b, joint, true);
        self.attachments.push(Attachment {
            from: a,
            to: b,
            joint: handle,
        });
        Ok(())
    }

    /// Removes what [`PhysicsWorld::attach`] glued between the bodies of these frames;
    /// returns whether there was anything.
    ///
    /// # Errors
    /// Frames without simulated bodies.
    pub fn detach(&mut self, config: &mut Config, from: FrameId, to: FrameId) -> Result<bool> {
        let (a, b) = (self.body_of(config, from)?, self.body_of(config, to)?);
        let mut found = false;
        let joints = &mut self.impulse_joints;
        self.attachments.retain(|at| {
            let hit = (at.from == a && at.to == b) || (at.from == b && at.to == a);
            if hit {
                joints.remove(at.joint, true);
                found = true;
            }
            !hit
        });
        Ok(found)
    }

    /// Removes every attachment of the body of `to`; returns whether there was any.
    ///
    /// # Errors
    /// A frame without a simulated body.
    pub fn detach_all(&mut self, config: &mut Config, to: FrameId) -> Result<bool> {
        let b = self.body_of(config, to)?;
        let mut found = false;
        let joints = &mut self.impulse_joints;
        self.attachments.retain(|at| {
            let hit = at.from == b || at.to == b;
            if hit {
                joints.remove(at.joint, true);
                found = true;
            }
            !hit
        });
        Ok(found)
    }

    /// The world pose of a frame's simulated body, if it has one.
    #[must_use]
    pub fn body_pose(&self, config: &Config, frame: FrameId) -> Option<Pose> {
        let h = self.body_of(config, frame).ok()?;
        self.bodies.get(h).map(|b| *b.position())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_unwrap_to_the_nearest_branch() {
        let pi = std::f64::consts::PI;
        assert!((unwrap_angle(-pi + 0.1, pi - 0.05) - (pi + 0.1)).abs() < 1e-12);
        assert!((unwrap_angle(0.3, 0.0) - 0.3).abs() < 1e-15);
        assert!((unwrap_angle(0.3, 4.0 * pi) - (0.3 + 4.0 * pi)).abs() < 1e-12);
    }
}
