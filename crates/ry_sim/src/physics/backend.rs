//! What `Simulation` and the simulated `BotOp` share on physics: the world, the grippers'
//! finger drives, one step (fingers, drives, rapier, state back into the configuration)
//! and copying the simulated state into another configuration.

use super::finger::FingerDrive;
use super::params::PhysicsParams;
use super::world::PhysicsWorld;
use crate::engine::FrameRef;
use crate::error::Result;
use ry_kin::{Config, FrameId};

/// The physics of a simulation (see the module doc).
#[derive(Debug)]
pub struct PhysicsBackend {
    /// The rapier world.
    pub world: PhysicsWorld,
    params: PhysicsParams,
    /// Finger drives by the name of their gripper's centre frame, with their force.
    fingers: Vec<(String, FingerDrive, Option<f64>)>,
    /// What [`PhysicsBackend::attach`] glued, to glue it again after a reset.
    attachments: Vec<(FrameRef, FrameRef)>,
    /// Names of the joints and free frames, for copying into other configurations.
    joint_names: Vec<String>,
    free_names: Vec<String>,
}

impl PhysicsBackend {
    /// The physics of a configuration at its current state.
    ///
    /// # Errors
    /// As [`PhysicsWorld::new`].
    pub fn new(config: &mut Config, params: &PhysicsParams) -> Result<PhysicsBackend> {
        let world = PhysicsWorld::new(config, params)?;
        let free_names = world
            .free_frames(config)?
            .iter()
            .map(|id| config.frames()[id.0].name.clone())
            .collect();
        let joint_names = config
            .frames()
            .iter()
            .filter(|f| f.joint.as_ref().is_some_and(|j| j.dim() > 0 && j.mimic.is_none()))
            .map(|f| f.name.clone())
            .collect();
        Ok(PhysicsBackend {
            world,
            params: params.clone(),
            fingers: Vec::new(),
            attachments: Vec::new(),
            joint_names,
            free_names,
        })
    }

    fn finger_index(&mut self, config: &Config, gripper: &str) -> Result<usize> {
        if let Some(k) = self.fingers.iter().position(|(n, _, _)| n == gripper) {
            return Ok(k);
        }
        let drive = FingerDrive::find(config, gripper)?;
        self.fingers.push((gripper.to_string(), drive, None));
        Ok(self.fingers.len() - 1)
    }

    /// Commands the finger of gripper `gripper` (its centre frame's name) to the finger
    /// coordinate `goal`, squeezing with at most `force` (N) what it closes on; with
    /// `speed`, the goal ramps there at that speed (m/s of the finger coordinate).
    ///
    /// # Errors
    /// An unknown gripper; a force or speed that is not positive.
    pub fn command_finger(
        &mut self,
        config: &Config,
        gripper: &str,
        goal: f64,
        force: f64,
        speed: Option<f64>,
    ) -> Result<()> {
        let k = self.finger_index(config, gripper)?;
        let frame = self.fingers[k].1.frame;
        let (kp, _) = self.world.gains(config, frame).unwrap_or((1.0, 1.0));
        let lead = if kp > 0.0 { force / kp } else { 0.0 };
        self.fingers[k].1.command(config, goal, lead, speed)?;
        self.fingers[k].2 = Some(force);
        self.world.set_force_limit(config, frame, Some(force))
    }

    /// Glues the bodies of `from` and `to` where they are ([`PhysicsWorld::attach`]).
    ///
    /// # Errors
    /// As [`PhysicsWorld::attach`].
    pub fn attach(&mut self, config: &mut Config, from: FrameId, to: FrameId) -> Result<()> {
        self.world.attach(config, from, to)?;
        self.attachments
            .push((FrameRef::new(config, from)?, FrameRef::new(config, to)?));
        Ok(())
    }

    /// Undoes [`PhysicsBackend::attach`] of `to` (from `from`, or from everything).
    ///
    /// # Errors
    /// Frames without simulated bodies.
    pub fn detach(&mut self, config: &mut Config, from: Option<FrameId>, to: FrameId) -> Result<()> {
        match from {
            Some(f) => self.world.detach(config, f, to)?,
            None => self.world.detach_all(config, to)?,
        };
        let (to_uid, from_uid) = (config.frame(to)?.uid, from.map(|f| config.frames()[f.0].uid));
        self.attachments.retain(|(a, b)| {
            let hit = |x: &FrameRef, y: &FrameRef| y.uid() == to_uid && from_uid.is_none_or(|u| x.uid() == u);
            !(hit(a, b) || hit(b, a))
        });
        Ok(())
    }

    /// Rebuilds the world from the configuration as it is now (poses, joints), joints
    /// and free bodies at rest, with the attachments and finger forces it had: what
    /// `setState` and `pushConfigToSim` start from, so that the same state always gives
    /// the same run (no contact or solver memory survives).
    ///
    /// # Errors
    /// As [`PhysicsWorld::new`]; attached frames that were deleted.
    pub fn reset(&mut self, config: &mut Config) -> Result<()> {
        self.world = PhysicsWorld::new(config, &self.params)?;
        for (a, b) in &self.attachments {
            let (a, b) = (a.resolve(config)?, b.resolve(config)?);
            self.world.attach(config, a, b)?;
        }
        for (_, f, force) in &self.fingers {
            if force.is_some() {
                self.world.set_force_limit(config, f.frame, *force)?;
            }
        }
        Ok(())
    }

    /// Whether the finger of `gripper` has done its command.
    ///
    /// # Errors
    /// An unknown gripper.
    pub fn finger_done(&mut self, config: &Config, gripper: &str) -> Result<bool> {
        let k = self.finger_index(config, gripper)?;
        self.fingers[k].1.is_done(config)
    }

    /// The finger coordinate (half the opening width) of `gripper`.
    ///
    /// # Errors
    /// An unknown gripper.
    pub fn finger_position(&mut self, config: &Config, gripper: &str) -> Result<f64> {
        let k = self.finger_index(config, gripper)?;
        self.fingers[k].1.position(config)
    }

    /// The finger joint frame of `gripper`.
    ///
    /// # Errors
    /// An unknown gripper.
    pub fn finger_frame(&mut self, config: &Config, gripper: &str) -> Result<FrameId> {
        let k = self.finger_index(config, gripper)?;
        Ok(self.fingers[k].1.frame)
    }

    /// One step of `dt`: the commanded fingers set their references, the configuration's
    /// joint coordinates become the drive targets (target velocities `q_dot_ref`, or 0),
    /// the world advances, and its state is written back. Returns the joint velocities.
    ///
    /// # Errors
    /// Frames that were deleted.
    pub fn step(&mut self, config: &mut Config, dt: f64, q_dot_ref: Option<&[f64]>) -> Result<Vec<f64>> {
        for (_, f, _) in &mut self.fingers {
            if f.is_active() {
                f.update(config, dt)?;
            }
        }
        self.world.drive(config, q_dot_ref)?;
        self.world.step(dt);
        self.world.pull(config)
    }

    /// Copies the simulated joints and free frames' poses into `dst`, by name (frames
    /// `dst` lacks are skipped).
    ///
    /// # Errors
    /// Frames of `src` that were deleted.
    pub fn sync_into(&self, src: &mut Config, dst: &mut Config) -> Result<()> {
        let mut ids = Vec::new();
        let mut values = Vec::new();
        for name in &self.joint_names {
            let (Some(a), Some(b)) = (src.find(name), dst.find(name)) else {
                continue;
            };
            let q = src.frame_joint_state(a);
            let fits = dst.frames()[b.0]
                .joint
                .as_ref()
                .is_some_and(|j| j.dim() == q.len() && j.dim() > 0 && j.mimic.is_none());
            if fits {
                ids.push(b);
                values.extend(q);
            }
        }
        if !ids.is_empty() {
            dst.set_joint_state_of(&values, &ids)?;
        }
        for name in &self.free_names {
            if let (Some(a), Some(b)) = (src.find(name), dst.find(name)) {
                let pose = src.world(a)?;
                dst.set_world(b, pose)?;
            }
        }
        Ok(())
    }
}
