//! RAI's stepped `Simulation`, on the kinematic engine or on physics.
//!
//! The simulation does not own a configuration: every call that changes the simulated
//! state takes the configuration it acts on (robotic's `Simulation(C, …)` works on `C` in
//! place). Time advances only by [`Simulation::step`], so runs are deterministic.
//!
//! Engines ([`Engine`]): the kinematic engine ([`KinematicEngine`]: the joints are set to
//! the references exactly, grasped objects are attached) or physics ([`PhysicsBackend`]:
//! the references become drive targets of a rapier world, objects fall, tip, slide and
//! are pushed, a closing gripper squeezes what it closes on). A physics step follows
//! robotic's physx engine: the control mode turns `u` into joint references in the
//! configuration (`position`: u; `velocity`: q + τ·u; `acceleration`: q + τ/2·(q̇ + q̇⁺)
//! with q̇⁺ = q̇ + τ·u; `spline`: the reference at the new time; `none`: the joints as the
//! configuration has them), the grippers add their finger references, the drives pull the
//! joints there (target velocity 0), the world advances by τ and the simulated joints and
//! free bodies are written back into the configuration.
//!
//! State ([`SimulationState`], robotic 0.4.2's `getState`/`setState`): the time, the joint
//! vector q and its velocity, and the world poses (`[x y z qw qx qy qz]`) and velocities
//! (`[vx vy vz; wx wy wz]`, finite differences over the last step) of the free frames
//! ([`crate::engine`]). `setState` restores all of it and resets the spline reference to
//! rest at the restored q, as robotic does (measured with its physx engine: after
//! `setState` the time to the spline end is 0 and the robot stays; its kinematic engine
//! aborts the process on `getState`).

use crate::engine::{KinematicEngine, Release};
use crate::error::{Result, SimError};
use crate::physics::{PhysicsBackend, PhysicsParams};
use crate::reference::{waypoint_times, Reference};
use ry_kin::transform::pose_from_7;
use ry_kin::{Config, FrameId, Pose};

/// How `step` uses its control signal (RAI's `ControlMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlMode {
    /// q stays, velocity 0.
    None,
    /// q = u.
    Position,
    /// q += u·tau.
    Velocity,
    /// qDot += u·tau, q += qDot·tau.
    Acceleration,
    /// q follows the spline reference.
    Spline,
}

impl ControlMode {
    /// Every mode, in value order.
    pub const ALL: [ControlMode; 5] = [
        ControlMode::None,
        ControlMode::Position,
        ControlMode::Velocity,
        ControlMode::Acceleration,
        ControlMode::Spline,
    ];

    /// RAI's name (`ry.ControlMode`): `"none"`, `"position"`, `"velocity"`,
    /// `"acceleration"`, `"spline"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ControlMode::None => "none",
            ControlMode::Position => "position",
            ControlMode::Velocity => "velocity",
            ControlMode::Acceleration => "acceleration",
            ControlMode::Spline => "spline",
        }
    }

    /// RAI's integer value (`none` 0, `position` 1, `velocity` 2, `acceleration` 3,
    /// `spline` 5).
    #[must_use]
    pub fn value(self) -> i32 {
        match self {
            ControlMode::None => 0,
            ControlMode::Position => 1,
            ControlMode::Velocity => 2,
            ControlMode::Acceleration => 3,
            ControlMode::Spline => 5,
        }
    }
}

/// The mode of RAI's integer value; the value itself when it names none.
impl TryFrom<i32> for ControlMode {
    type Error = i32;

    fn try_from(v: i32) -> Result<ControlMode, i32> {
        Ok(match v {
            0 => ControlMode::None,
            1 => ControlMode::Position,
            2 => ControlMode::Velocity,
            3 => ControlMode::Acceleration,
            5 => ControlMode::Spline,
            _ => return Err(v),
        })
    }
}

/// A simulation state (robotic's `SimulationState`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimulationState {
    /// Simulation time (s).
    pub time: f64,
    /// Joint vector.
    pub q: Vec<f64>,
    /// Joint velocity.
    pub q_dot: Vec<f64>,
    /// World poses of the free frames, `[x y z qw qx qy qz]`.
    pub free_pos: Vec<[f64; 7]>,
    /// Velocities of the free frames, `[vx vy vz wx wy wz]` (world frame).
    pub free_vel: Vec<[f64; 6]>,
}

/// Which engine a [`Simulation`] runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Engine {
    /// The kinematic engine, releasing objects as given.
    Kinematic(Release),
    /// Rigid-body physics with these parameters.
    Physics(PhysicsParams),
}

#[derive(Debug)]
enum Backend {
    Kinematic(KinematicEngine),
    Physics(Box<PhysicsBackend>),
}

/// How far (m) robotic's `Simulation.moveGripper` lets the finger reference lead the
/// finger, per m/s of speed: its reference moves at most `0.01·speed` per step.
const MOVE_GRIPPER_LEAD_PER_SPEED: f64 = 0.01;

/// The stepped simulation (see the module doc).
#[derive(Debug)]
pub struct Simulation {
    backend: Backend,
    t: f64,
    q: Vec<f64>,
    q_dot: Vec<f64>,
    reference: Reference,
    free_vel: Vec<[f64; 6]>,
}

/// The prefixes of the Panda grippers a `Simulation` looks for.
pub const SIMULATION_GRIPPER_PREFIXES: [&str; 3] = ["l_", "r_", ""];

fn check_u(u: &[f64], n: usize) -> Result<()> {
    if !(u.is_empty() || u.len() == n) {
        return Err(SimError::invalid(
            "Simulation.step",
            format!("u_control must have 0 or {n} values, given {}", u.len()),
        ));
    }
    ry_kin::check_vector("Simulation.step: u_control", u, u.len())?;
    Ok(())
}

fn velocity(from: &Pose, to: &Pose, tau: f64) -> [f64; 6] {
    if tau <= 0.0 {
        return [0.0; 6];
    }
    let v = (to.translation.vector - from.translation.vector) / tau;
    let w = (to.rotation * from.rotation.inverse()).scaled_axis() / tau;
    [v.x, v.y, v.z, w.x, w.y, w.z]
}

/// The joint references of one physics step (see the module doc); `None` leaves the
/// configuration's joints as they are.
fn physics_reference(
    reference: &mut Reference,
    t: f64,
    q: &[f64],
    q_dot: &[f64],
    u: &[f64],
    tau: f64,
    mode: ControlMode,
) -> Result<Option<Vec<f64>>> {
    let n = q.len();
    Ok(match mode {
        ControlMode::Position if !u.is_empty() => Some(u.to_vec()),
        ControlMode::Velocity if !u.is_empty() => Some(q.iter().zip(u).map(|(q, v)| q + tau * v).collect()),
        ControlMode::Acceleration if !u.is_empty() => Some(
            q.iter()
                .zip(q_dot)
                .zip(u)
                .map(|((q, v), a)| q + 0.5 * tau * v + 0.5 * tau * (v + tau * a))
                .collect(),
        ),
        ControlMode::Spline if n > 0 => {
            let (mut qr, mut vr) = (vec![0.0; n], vec![0.0; n]);
            reference.eval_into(t, &mut qr, &mut vr)?;
            Some(qr)
        }
        _ => None,
    })
}

impl Simulation {
    /// A simulation of `config` at time 0, at rest at its joint state; released objects
    /// stay where they are (robotic's kinematic engine has no gravity).
    ///
    /// # Errors
    /// As [`KinematicEngine::new`].
    pub fn new(config: &mut Config) -> Result<Simulation> {
        Simulation::with_release(config, Release::InPlace)
    }

    /// As [`Simulation::new`] with the given release behaviour.
    ///
    /// # Errors
    /// As [`KinematicEngine::new`].
    pub fn with_release(config: &mut Config, release: Release) -> Result<Simulation> {
        Simulation::with_engine(config, Engine::Kinematic(release))
    }

    /// A simulation of `config` on this engine, at time 0, at rest at its joint state.
    ///
    /// # Errors
    /// As [`KinematicEngine::new`] and [`PhysicsBackend::new`] (joints physics cannot
    /// carry).
    pub fn with_engine(config: &mut Config, engine: Engine) -> Result<Simulation> {
        let backend = match engine {
            Engine::Kinematic(release) => Backend::Kinematic(KinematicEngine::new(
                config,
                &SIMULATION_GRIPPER_PREFIXES,
                release,
            )?),
            Engine::Physics(params) => Backend::Physics(Box::new(PhysicsBackend::new(config, &params)?)),
        };
        let q = config.joint_state();
        let n = q.len();
        let reference = if n > 0 {
            Reference::new(&q, 0.0)?
        } else {
            Reference::new(&[0.0], 0.0)?
        };
        let mut sim = Simulation {
            backend,
            t: 0.0,
            q,
            q_dot: vec![0.0; n],
            reference,
            free_vel: Vec::new(),
        };
        sim.free_vel = vec![[0.0; 6]; sim.free_frames(config)?.len()];
        Ok(sim)
    }

    /// The kinematic engine (grippers, free frames), if this simulation runs it.
    #[must_use]
    pub fn engine(&self) -> Option<&KinematicEngine> {
        match &self.backend {
            Backend::Kinematic(e) => Some(e),
            Backend::Physics(_) => None,
        }
    }

    /// The physics, if this simulation runs on it.
    #[must_use]
    pub fn physics(&self) -> Option<&PhysicsBackend> {
        match &self.backend {
            Backend::Physics(p) => Some(p),
            Backend::Kinematic(_) => None,
        }
    }

    /// Whether this simulation runs on physics.
    #[must_use]
    pub fn is_physics(&self) -> bool {
        matches!(self.backend, Backend::Physics(_))
    }

    /// The simulation time.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Sets the simulation time (the reference keeps its absolute times).
    pub fn reset_time(&mut self, t: f64) {
        self.t = t;
    }

    /// The joint vector.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The joint velocity of the last step.
    #[must_use]
    pub fn q_dot(&self) -> &[f64] {
        &self.q_dot
    }

    /// The reference.
    #[must_use]
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// Advances time by `tau` (see [`ControlMode`]), sets the joints of `config`, moves
    /// the grippers and attaches what they have grasped.
    ///
    /// # Errors
    /// A control signal of the wrong length or not finite, a negative `tau`, a
    /// configuration whose joint dimension changed.
    pub fn step(&mut self, config: &mut Config, u: &[f64], tau: f64, mode: ControlMode) -> Result<()> {
        let n = self.q.len();
        check_u(u, n)?;
        if !(tau >= 0.0 && tau.is_finite()) {
            return Err(SimError::invalid(
                "Simulation.step",
                format!("tau must be ≥ 0, given {tau}"),
            ));
        }
        if let Backend::Physics(p) = &mut self.backend {
            self.t += tau;
            let q_ref = physics_reference(&mut self.reference, self.t, &self.q, &self.q_dot, u, tau, mode)?;
            if let Some(q_ref) = q_ref {
                config.set_joint_state(&q_ref)?;
            }
            self.q_dot = p.step(config, tau, None)?;
            self.q = config.joint_state();
            self.free_vel = p.world.free_state().1;
            return Ok(());
        }
        let free = self.free_frames(config)?;
        config.ensure_kinematics();
        let before: Vec<Pose> = free.iter().map(|&i| config.world_cached(i)).collect();
        self.t += tau;
        match mode {
            ControlMode::Spline if n > 0 => self.reference.eval_into(self.t, &mut self.q, &mut self.q_dot)?,
            ControlMode::Position if !u.is_empty() => {
                for ((v, q), uk) in self.q_dot.iter_mut().zip(&self.q).zip(u) {
                    *v = if tau > 0.0 { (uk - q) / tau } else { 0.0 };
                }
                self.q.copy_from_slice(u);
            }
            ControlMode::Velocity => {
                for k in 0..n {
                    self.q_dot[k] = u.get(k).copied().unwrap_or(0.0);
                    self.q[k] += self.q_dot[k] * tau;
                }
            }
            ControlMode::Acceleration if !u.is_empty() => {
                for ((v, q), uk) in self.q_dot.iter_mut().zip(self.q.iter_mut()).zip(u) {
                    *v += uk * tau;
                    *q += *v * tau;
                }
            }
            _ => self.q_dot.iter_mut().for_each(|v| *v = 0.0),
        }
        config.set_joint_state(&self.q)?;
        if let Backend::Kinematic(e) = &mut self.backend {
            e.update_grippers(config, self.t)?;
        }
        config.ensure_kinematics();
        self.free_vel = free
            .iter()
            .zip(&before)
            .map(|(&i, b)| velocity(b, &config.world_cached(i), tau))
            .collect();
        Ok(())
    }

    /// Steps with the spline reference for `tau_step` in steps of `tau_sim`
    /// (robotic's `multi_step`).
    ///
    /// # Errors
    /// Steps that are not positive; as [`Simulation::step`].
    pub fn multi_step(&mut self, config: &mut Config, tau_step: f64, tau_sim: f64) -> Result<()> {
        if !(tau_sim > 0.0 && tau_step >= 0.0 && tau_step.is_finite()) {
            return Err(SimError::invalid(
                "Simulation.multi_step",
                "tau_sim must be positive, tau_step ≥ 0",
            ));
        }
        let steps = (tau_step / tau_sim).round() as u64;
        for _ in 0..steps {
            self.step(config, &[], tau_sim, ControlMode::Spline)?;
        }
        Ok(())
    }

    /// Sets the spline reference: waypoints (row-major `K × n`) at `times` (one per
    /// waypoint, or one total duration) after the end of the current reference
    /// (`append`, passing its end at rest), or from now on continuing the reference's
    /// position and velocity (`append = false`). A reference that has ended starts anew
    /// at the current joint state.
    ///
    /// # Errors
    /// Shapes that do not fit, times that are not positive and increasing.
    pub fn set_spline_ref(&mut self, path: &[f64], times: &[f64], append: bool) -> Result<()> {
        let n = self.q.len();
        if n == 0 || path.is_empty() || !path.len().is_multiple_of(n) {
            return Err(SimError::invalid(
                "Simulation.setSplineRef",
                format!("path must be K × {n}, given {} values", path.len()),
            ));
        }
        let times = waypoint_times(path.len() / n, times, "Simulation.setSplineRef")?;
        if append || self.t >= self.reference.end_time() {
            self.reference.append(path, &times, self.t, &self.q)
        } else {
            self.reference.overwrite(path, &times, self.t)
        }
    }

    /// Ends the reference: it rests at the current joint state from `ctrl_time` on
    /// (negative: now).
    ///
    /// # Errors
    /// None for a simulation with joints.
    pub fn reset_spline_ref(&mut self, ctrl_time: f64) -> Result<()> {
        let t = if ctrl_time < 0.0 { self.t } else { ctrl_time };
        if self.q.is_empty() {
            return Ok(());
        }
        self.reference.hold(&self.q, t)
    }

    /// Remaining time of the reference (≤ 0: it has ended).
    #[must_use]
    pub fn time_to_spline_end(&self) -> f64 {
        self.reference.end_time() - self.t
    }

    /// Opens or closes the gripper with this centre-frame name to `width` at `speed`
    /// (closing grasps the object between the fingers, opening releases it).
    ///
    /// # Errors
    /// An unknown gripper, a speed that is not positive.
    pub fn move_gripper(&mut self, config: &mut Config, gripper: &str, width: f64, speed: f64) -> Result<()> {
        match &mut self.backend {
            Backend::Kinematic(e) => {
                let gi = e.gripper_index(gripper)?;
                e.move_gripper(config, gi, width, speed, self.t)
            }
            Backend::Physics(p) => {
                if !(speed > 0.0 && speed.is_finite() && width.is_finite()) {
                    return Err(SimError::invalid(
                        "Simulation.moveGripper",
                        format!("width must be finite and speed positive, given {width}, {speed}"),
                    ));
                }
                // robotic: the reference leads the finger by 0.01·speed, pulled by kp
                let frame = p.finger_frame(config, gripper)?;
                let (kp, _) = p.world.gains(config, frame).unwrap_or((1.0, 1.0));
                let force = kp * MOVE_GRIPPER_LEAD_PER_SPEED * speed;
                p.command_finger(config, gripper, width / 2.0, force, None)
            }
        }
    }

    /// Whether the gripper reached its commanded width.
    ///
    /// # Errors
    /// An unknown gripper.
    pub fn gripper_is_done(&mut self, config: &Config, gripper: &str) -> Result<bool> {
        match &mut self.backend {
            Backend::Kinematic(e) => {
                let gi = e.gripper_index(gripper)?;
                Ok(e.grippers()[gi].is_done(self.t))
            }
            Backend::Physics(p) => p.finger_done(config, gripper),
        }
    }

    /// The finger joint position: half the opening width (as robotic 0.4.2 reports it).
    ///
    /// # Errors
    /// An unknown gripper.
    pub fn gripper_width(&mut self, config: &Config, gripper: &str) -> Result<f64> {
        match &mut self.backend {
            Backend::Kinematic(e) => {
                let gi = e.gripper_index(gripper)?;
                Ok(e.grippers()[gi].width(self.t) / 2.0)
            }
            Backend::Physics(p) => p.finger_position(config, gripper),
        }
    }

    /// Attaches `obj` to `parent` where it is.
    ///
    /// # Errors
    /// Unknown frames, a loop.
    pub fn attach(&mut self, config: &mut Config, parent: FrameId, obj: FrameId) -> Result<()> {
        match &mut self.backend {
            Backend::Kinematic(e) => e.attach(config, parent, obj),
            Backend::Physics(p) => p.attach(config, parent, obj),
        }
    }

    /// Releases `obj` where it is: from `parent` (physics: the attachment between their
    /// bodies), or from everything it is attached to (`None`).
    ///
    /// # Errors
    /// An unknown frame.
    pub fn detach(&mut self, config: &mut Config, parent: Option<FrameId>, obj: FrameId) -> Result<()> {
        match &mut self.backend {
            Backend::Kinematic(e) => e.detach(config, obj),
            Backend::Physics(p) => p.detach(config, parent, obj),
        }
    }

    /// The free frames.
    ///
    /// # Errors
    /// A free frame that was deleted.
    pub fn free_frames(&self, config: &Config) -> Result<Vec<FrameId>> {
        match &self.backend {
            Backend::Kinematic(e) => e.free_frames(config),
            Backend::Physics(p) => p.world.free_frames(config),
        }
    }

    /// The free frames' velocities over the last step.
    #[must_use]
    pub fn frame_velocities(&self) -> &[[f64; 6]] {
        &self.free_vel
    }

    /// The state (see the module doc).
    ///
    /// # Errors
    /// A free frame that was deleted.
    pub fn state(&self, config: &mut Config) -> Result<SimulationState> {
        Ok(SimulationState {
            time: self.t,
            q: self.q.clone(),
            q_dot: self.q_dot.clone(),
            free_pos: match &self.backend {
                Backend::Kinematic(e) => e.free_poses(config)?,
                Backend::Physics(p) => p.world.free_state().0,
            },
            free_vel: self.free_vel.clone(),
        })
    }

    /// Restores a state: time, joints (also in `config`), free frame poses and
    /// velocities; the reference rests at the restored q. Empty `free_pos`/`free_vel`
    /// keep the frames as they are (and zero velocities).
    ///
    /// # Errors
    /// Arrays whose sizes do not fit this simulation, non-finite values.
    pub fn set_state(&mut self, config: &mut Config, state: &SimulationState) -> Result<()> {
        let n = self.q.len();
        ry_kin::check_vector("setState: q", &state.q, n)?;
        let q_dot = if state.q_dot.is_empty() {
            vec![0.0; n]
        } else {
            state.q_dot.clone()
        };
        ry_kin::check_vector("setState: qDot", &q_dot, n)?;
        if !state.time.is_finite() {
            return Err(SimError::invalid("setState", "time must be finite"));
        }
        let free = self.free_frames(config)?.len();
        for (what, rows, k) in [
            ("freePos", state.free_pos.len(), 7),
            ("freeVel", state.free_vel.len(), 6),
        ] {
            if rows != 0 && rows != free {
                return Err(SimError::invalid(
                    "setState",
                    format!("{what} must be {free} × {k}, given {rows} rows"),
                ));
            }
        }
        let flat: Vec<f64> = state
            .free_pos
            .iter()
            .flatten()
            .chain(state.free_vel.iter().flatten())
            .copied()
            .collect();
        ry_kin::check_vector("setState: free frames", &flat, flat.len())?;
        config.set_joint_state(&state.q)?;
        if !state.free_pos.is_empty() {
            let poses: Vec<Pose> = state.free_pos.iter().map(pose_from_7).collect();
            match &mut self.backend {
                Backend::Kinematic(e) => e.set_free_poses(config, &poses)?,
                Backend::Physics(p) => {
                    let ids = p.world.free_frames(config)?;
                    config.set_frame_state(&poses, &ids)?;
                }
            }
        }
        if let Backend::Physics(p) = &mut self.backend {
            p.reset(config)?;
            p.world.push_free(config, &state.free_vel)?;
            p.world.set_joints(config, Some(&q_dot))?;
        }
        self.t = state.time;
        self.q.clone_from(&state.q);
        self.q_dot = q_dot;
        self.free_vel = if state.free_vel.is_empty() {
            vec![[0.0; 6]; free]
        } else {
            state.free_vel.clone()
        };
        if n > 0 {
            self.reference.hold(&self.q, self.t)?;
        }
        match &mut self.backend {
            Backend::Kinematic(e) => e.update_grippers(config, self.t),
            Backend::Physics(_) => Ok(()),
        }
    }

    /// Takes the joint state of `config` as the simulated one (robotic's
    /// `pushConfigToSim`), with these velocities (empty: zero); the reference rests there.
    ///
    /// # Errors
    /// Velocities of the wrong size.
    pub fn push_config(
        &mut self,
        config: &mut Config,
        joint_velocities: &[f64],
        frame_velocities: &[[f64; 6]],
    ) -> Result<()> {
        let q = config.joint_state();
        let n = q.len();
        if n != self.q.len() {
            return Err(SimError::invalid(
                "pushConfigToSim",
                format!(
                    "the configuration has {n} joints, the simulation {}",
                    self.q.len()
                ),
            ));
        }
        let q_dot = if joint_velocities.is_empty() {
            vec![0.0; n]
        } else {
            joint_velocities.to_vec()
        };
        ry_kin::check_vector("pushConfigToSim: jointVelocities", &q_dot, n)?;
        let free = self.free_frames(config)?.len();
        if !frame_velocities.is_empty() && frame_velocities.len() != free {
            return Err(SimError::invalid(
                "pushConfigToSim",
                format!("frameVelocities must be {free} × 2 × 3"),
            ));
        }
        if let Backend::Physics(p) = &mut self.backend {
            p.reset(config)?;
            p.world.push_free(config, frame_velocities)?;
            p.world.set_joints(config, Some(&q_dot))?;
        }
        self.q = q;
        self.q_dot = q_dot;
        self.free_vel = if frame_velocities.is_empty() {
            vec![[0.0; 6]; free]
        } else {
            frame_velocities.to_vec()
        };
        if n > 0 {
            self.reference.hold(&self.q, self.t)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "
world: {}
table (world): { Q: \"t(0 0 .6)\", shape: ssBox, size: [2 2 .1 .01], contact: 1 }
base (table): { Q: \"t(0 0 .05)\" }
j1 (base): { joint: hingeZ, q: 0 }
arm (j1): { Q: \"t(.3 0 .5)\" }
l_panda_finger_joint1 (arm): { joint: transY, limits: [0, .04], q: .04, joint_active: false }
l_gripper (arm): { shape: marker, size: [.02] }
box (world): { Q: \"t(.3 0 1.15)\", shape: ssBox, size: [.04 .04 .04 .005] }
";

    fn scene() -> Config {
        let mut c = Config::new();
        c.add_str(SCENE, None, "").unwrap();
        c
    }

    #[test]
    fn spline_mode_follows_the_reference_and_modes_integrate() {
        let mut c = scene();
        let mut s = Simulation::new(&mut c).unwrap();
        s.set_spline_ref(&[1.0], &[1.0], true).unwrap();
        for _ in 0..50 {
            s.step(&mut c, &[], 0.01, ControlMode::Spline).unwrap();
        }
        assert!((s.q()[0] - 0.5).abs() < 1e-9 && (c.joint_state()[0] - 0.5).abs() < 1e-9);
        for _ in 0..60 {
            s.step(&mut c, &[], 0.01, ControlMode::Spline).unwrap();
        }
        assert_eq!(s.q(), &[1.0]);
        assert_eq!(s.q_dot(), &[0.0]);
        s.step(&mut c, &[0.5], 0.1, ControlMode::Velocity).unwrap();
        assert!((s.q()[0] - 1.05).abs() < 1e-12);
        s.step(&mut c, &[0.0], 0.1, ControlMode::Position).unwrap();
        assert_eq!(s.q(), &[0.0]);
        s.step(&mut c, &[], 0.1, ControlMode::None).unwrap();
        s.step(&mut c, &[2.0], 0.1, ControlMode::Acceleration).unwrap();
        assert!((s.q_dot()[0] - 0.2).abs() < 1e-12 && (s.q()[0] - 0.02).abs() < 1e-12);
        assert!(s.step(&mut c, &[1.0, 2.0], 0.1, ControlMode::Velocity).is_err());
        assert!(s.step(&mut c, &[], -0.1, ControlMode::None).is_err());
    }

    #[test]
    fn state_round_trip_restores_everything_and_stops_the_reference() {
        let mut c = scene();
        let mut s = Simulation::new(&mut c).unwrap();
        s.move_gripper(&mut c, "l_gripper", 0.0, 0.5).unwrap();
        s.set_spline_ref(&[1.0], &[1.0], true).unwrap();
        for _ in 0..30 {
            s.step(&mut c, &[], 0.01, ControlMode::Spline).unwrap();
        }
        let st = s.state(&mut c).unwrap();
        assert_eq!(st.free_pos.len(), 1);
        // the held box moves with the arm: a velocity about z
        assert!(st.free_vel[0][5].abs() > 0.1, "{:?}", st.free_vel);
        for _ in 0..30 {
            s.step(&mut c, &[], 0.01, ControlMode::Spline).unwrap();
        }
        assert_ne!(s.state(&mut c).unwrap(), st);
        s.set_state(&mut c, &st).unwrap();
        let back = s.state(&mut c).unwrap();
        assert_eq!(back.time, st.time);
        assert_eq!(back.q, st.q);
        assert_eq!(back.q_dot, st.q_dot);
        assert_eq!(back.free_vel, st.free_vel);
        for (a, b) in back.free_pos.iter().zip(&st.free_pos) {
            for k in 0..7 {
                assert!((a[k] - b[k]).abs() < 1e-12);
            }
        }
        assert_eq!(s.time_to_spline_end(), 0.0);
        s.step(&mut c, &[], 0.1, ControlMode::Spline).unwrap();
        assert_eq!(s.q(), st.q.as_slice());
        let mut bad = st.clone();
        bad.q.push(0.0);
        assert!(s.set_state(&mut c, &bad).is_err());
    }

    #[test]
    fn grasp_in_simulation_moves_the_object_and_release_leaves_it() {
        let mut c = scene();
        let mut s = Simulation::new(&mut c).unwrap();
        assert!((s.gripper_width(&c, "l_gripper").unwrap() - 0.04).abs() < 1e-15);
        s.move_gripper(&mut c, "l_gripper", 0.0, 0.2).unwrap();
        for _ in 0..30 {
            s.step(&mut c, &[], 0.01, ControlMode::None).unwrap();
        }
        assert!(s.gripper_is_done(&c, "l_gripper").unwrap());
        assert!((s.gripper_width(&c, "l_gripper").unwrap() - 0.02).abs() < 1e-12);
        s.set_spline_ref(&[1.0], &[1.0], true).unwrap();
        for _ in 0..110 {
            s.step(&mut c, &[], 0.01, ControlMode::Spline).unwrap();
        }
        let b = c.get("box").unwrap();
        let moved = c.world(b).unwrap().translation.vector;
        assert!((moved.x - 0.3 * 1f64.cos()).abs() < 1e-9 && (moved.y - 0.3 * 1f64.sin()).abs() < 1e-9);
        s.move_gripper(&mut c, "l_gripper", 0.08, 0.2).unwrap();
        s.set_spline_ref(&[0.0], &[1.0], true).unwrap();
        for _ in 0..110 {
            s.step(&mut c, &[], 0.01, ControlMode::Spline).unwrap();
        }
        assert!((c.world(b).unwrap().translation.vector - moved).norm() < 1e-12);
        assert!(s.move_gripper(&mut c, "r_gripper", 0.0, 0.2).is_err());
    }
}
