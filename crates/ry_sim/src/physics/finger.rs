//! A gripper's finger joint under physics: a reference that leads the finger by at most a
//! set distance, so a finger that closes on an object squeezes it with the drive's
//! `kp · lead` and the object is held by contact and friction alone.
//!
//! The reference is `actual + clamp(goal − actual, ±lead)`, where the goal is the
//! commanded coordinate or, with a speed, a ramp from where the finger was towards it.
//! Without a ramp this is robotic's position reference of `Simulation.moveGripper`
//! (`lead = 0.01·speed`): the finger then moves at the drive's terminal speed
//! `kp·lead/kd` whatever the step size. The command is done when the finger is within
//! the lead of its goal and the ramp has ended, or when the finger has stopped
//! approaching it for [`STALL_TIME`] (it holds something).

use crate::engine::FrameRef;
use crate::error::{Result, SimError};
use ry_kin::{Config, FrameId};

/// How long (s) a finger may make no progress before its command counts as done.
pub(crate) const STALL_TIME: f64 = 0.03;
/// Progress (m/s) below which a finger counts as not moving.
const STALL_SPEED: f64 = 1e-4;

/// One finger joint's command (see the module doc).
#[derive(Debug, Clone)]
pub struct FingerDrive {
    finger: FrameRef,
    /// The finger joint frame.
    pub frame: FrameId,
    /// The joint's limits (coordinate).
    pub limits: (f64, f64),
    goal: f64,
    ramp: Option<(f64, f64, f64)>,
    lead: f64,
    last_err: f64,
    stalled: f64,
    elapsed: f64,
}

impl FingerDrive {
    /// The finger joint of the gripper whose centre frame is `gripper`: the one-dof,
    /// inactive, non-mimic joint below the link that carries the centre frame (robotic's
    /// rule), at rest where it is.
    ///
    /// # Errors
    /// An unknown frame, a link without such a joint.
    pub fn find(config: &Config, gripper: &str) -> Result<FingerDrive> {
        let g = config.get(gripper)?;
        let mut link = g;
        while config.frames()[link.0].joint.is_none() {
            match config.frames()[link.0].parent {
                Some(p) => link = p,
                None => break,
            }
        }
        let mut stack = vec![link.0];
        let mut seen = 0;
        while let Some(i) = stack.pop() {
            seen += 1;
            if seen > config.frame_count() {
                break;
            }
            if let Some(j) = &config.frames()[i].joint {
                if j.dim() == 1 && !j.active && j.mimic.is_none() {
                    let q = config
                        .frame_joint_state(FrameId(i))
                        .first()
                        .copied()
                        .unwrap_or(0.0);
                    let limits = j.limit(0).filter(|(lo, hi)| hi > lo).unwrap_or((0.0, 0.04));
                    return Ok(FingerDrive {
                        finger: FrameRef::new(config, FrameId(i))?,
                        frame: FrameId(i),
                        limits,
                        goal: q,
                        ramp: None,
                        lead: 0.0,
                        last_err: 0.0,
                        stalled: STALL_TIME,
                        elapsed: 0.0,
                    });
                }
            }
            if let Some(children) = config.layout().children.get(i) {
                stack.extend(children.iter().rev());
            }
        }
        Err(SimError::NoGripper {
            name: gripper.to_string(),
            known: "(the frame's link has no inactive one-dof finger joint)".into(),
        })
    }

    /// The finger coordinate now.
    ///
    /// # Errors
    /// A finger frame that was deleted.
    pub fn position(&self, config: &Config) -> Result<f64> {
        let id = self.finger.resolve(config)?;
        Ok(config.frame_joint_state(id).first().copied().unwrap_or(0.0))
    }

    /// Commands the finger to `goal` (clamped to the limits), the reference leading it by
    /// at most `lead`, and, with `speed`, ramping there from where it is at that speed.
    ///
    /// # Errors
    /// A goal, lead or speed that is not finite and positive where it must be.
    pub fn command(&mut self, config: &Config, goal: f64, lead: f64, speed: Option<f64>) -> Result<()> {
        if !(goal.is_finite() && lead > 0.0 && lead.is_finite())
            || speed.is_some_and(|s| !(s > 0.0 && s.is_finite()))
        {
            return Err(SimError::invalid(
                "gripper",
                format!("width, speed and force must be finite and positive (goal {goal}, lead {lead}, speed {speed:?})"),
            ));
        }
        let now = self.position(config)?;
        self.goal = goal.clamp(self.limits.0, self.limits.1);
        self.lead = lead;
        self.ramp = speed.map(|s| (now, s, 0.0));
        self.last_err = (self.goal - now).abs();
        self.stalled = 0.0;
        self.elapsed = 0.0;
        Ok(())
    }

    fn ramp_goal(&self) -> f64 {
        match self.ramp {
            Some((from, speed, t)) => {
                let d = self.goal - from;
                if speed * t >= d.abs() {
                    self.goal
                } else {
                    from + (speed * t).copysign(d)
                }
            }
            None => self.goal,
        }
    }

    /// Advances the command by `dt` from the finger's simulated position (in `config`)
    /// and writes the reference into the configuration's finger joint.
    ///
    /// # Errors
    /// A finger frame that was deleted.
    pub fn update(&mut self, config: &mut Config, dt: f64) -> Result<()> {
        let id = self.finger.resolve(config)?;
        let actual = config.frame_joint_state(id).first().copied().unwrap_or(0.0);
        if let Some((_, _, t)) = self.ramp.as_mut() {
            *t += dt;
        }
        self.elapsed += dt;
        let err = (self.goal - actual).abs();
        if self.last_err - err < STALL_SPEED * dt {
            self.stalled += dt;
        }
        self.last_err = err;
        let goal = self.ramp_goal();
        let reference = if self.lead > 0.0 {
            actual + (goal - actual).clamp(-self.lead, self.lead)
        } else {
            actual
        };
        config.set_joint_state_of(
            &[reference.clamp(self.limits.0 - self.lead, self.limits.1 + self.lead)],
            &[id],
        )?;
        Ok(())
    }

    /// Whether the command is done (see the module doc).
    ///
    /// # Errors
    /// A finger frame that was deleted.
    pub fn is_done(&self, config: &Config) -> Result<bool> {
        let ramp_done = self.ramp_goal() == self.goal;
        let close = (self.goal - self.position(config)?).abs() < self.lead.max(1e-4);
        Ok((ramp_done && close) || self.stalled >= STALL_TIME)
    }

    /// Whether the finger is driven at all (a command was given).
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.lead > 0.0
    }
}
