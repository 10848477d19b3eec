//! BotOp's simulated robot ([`SimRobot`]) and the commands it executes ([`Command`]).
//!
//! The robot runs on physics ([`PhysicsBackend`], the default) or on the kinematic engine
//! ([`KinematicEngine`]). Both track the reference spline in steps of
//! [`CONTROL_STEP_SECS`]:
//! - **Physics**: every step, the reference position and velocity at the step's time
//!   become the drive targets (target velocities too, like a real robot's controller
//!   feeding forward the reference velocity), the grippers' fingers update their
//!   references, the world advances one step, and q, q̇ are the simulated joints. Opening
//!   and closing a gripper moves its fingers at the commanded speed; a finger that closes
//!   on an object squeezes it with the grasp force ([`GRIP_FORCE`] for `gripperMove`, the
//!   given force for `gripperClose`), and friction alone holds it. Released objects fall.
//! - **Kinematic**: q and q̇ are the reference at the step time exactly; a closing
//!   gripper attaches the object between its fingers, opening drops it onto the shape
//!   below it. Steps without events need not be evaluated one by one.

use crate::control::{first_step_from, step_time, CONTROL_STEP_SECS};
use crate::engine::{KinematicEngine, Release};
use crate::error::{Result, SimError};
use crate::physics::{PhysicsBackend, PhysicsParams};
use crate::reference::{auto_timed_times, waypoint_times, Reference};
use ry_kin::transform::pose_from_7;
use ry_kin::Config;

/// The gripper prefixes of BotOp's gripper ids: 0 = `l_`, 1 = `r_` (`ry._left`, `ry._right`).
pub const BOTOP_GRIPPER_PREFIXES: [&str; 2] = ["l_", "r_"];

/// The force (N) with which a gripper that `gripperMove` closes on an object squeezes it.
pub const GRIP_FORCE: f64 = 10.0;

/// A command to the robot (what BotOp's motion and gripper calls send).
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Waypoints (row-major `K × n`) at `times` (one per waypoint, or one total time):
    /// appended to the reference, or, with `overwrite`, replacing it from `cut_time`
    /// (default: now) on, continuing its position and velocity there.
    Move {
        /// The waypoints.
        path: Vec<f64>,
        /// Their times relative to the start of the new piece.
        times: Vec<f64>,
        /// Replace instead of append.
        overwrite: bool,
        /// Where to cut when overwriting (absolute control time).
        cut_time: Option<f64>,
    },
    /// A rest-to-rest motion to `q` of duration `sqrt(6·|Δq| / time_cost)` (robotic
    /// 0.4.2's timing: `time_cost` is the peak acceleration), appended or overwriting.
    MoveTo {
        /// The target joint vector.
        q: Vec<f64>,
        /// The time cost (> 0).
        time_cost: f64,
        /// Replace instead of append.
        overwrite: bool,
    },
    /// A fine path appended, its waypoints equally spaced in time so that its velocity
    /// and acceleration stay within the bounds ([`auto_timed_times`]).
    MoveAutoTimed {
        /// The waypoints (row-major `K × n`).
        path: Vec<f64>,
        /// Velocity bound (> 0).
        max_vel: f64,
        /// Acceleration bound (> 0).
        max_acc: f64,
    },
    /// Stop where the robot is now.
    Hold,
    /// Move gripper `gripper` to `width` at `speed`; opening releases what it holds.
    GripperMove {
        /// The gripper id (0 left, 1 right).
        gripper: usize,
        /// Opening width (m).
        width: f64,
        /// Speed (m/s).
        speed: f64,
    },
    /// Close gripper `gripper` on `object` (by name; `None`: the object between the
    /// fingers): on physics squeezing it with `force`, kinematically attaching it.
    GripperClose {
        /// The gripper id.
        gripper: usize,
        /// The object to grasp.
        object: Option<String>,
        /// Speed (m/s).
        speed: f64,
        /// Grasp force (N, physics).
        force: f64,
    },
    /// Attach frame `object` rigidly to `parent` where it is.
    Attach {
        /// The new parent.
        parent: String,
        /// The attached frame.
        object: String,
    },
    /// Release frame `object` to the world where it is.
    Detach {
        /// The frame.
        object: String,
    },
    /// Set a frame's world pose `[x y z qw qx qy qz]`.
    SetFramePose {
        /// The frame.
        frame: String,
        /// The pose.
        pose: [f64; 7],
    },
}

/// A hook called after the robot advanced: control time and the simulated configuration
/// (for displays that follow the robot).
pub type Observer = Box<dyn FnMut(f64, &Config) + Send>;

#[derive(Debug)]
enum Backend {
    Kinematic(KinematicEngine),
    Physics(Box<PhysicsBackend>),
}

/// The simulated robot a control loop steps (see the module doc).
pub struct SimRobot {
    config: Config,
    backend: Backend,
    reference: Reference,
    q_home: Vec<f64>,
    step: u64,
    q: Vec<f64>,
    q_dot: Vec<f64>,
    /// Per BotOp gripper id: the kinematic gripper index, the physics gripper name.
    grippers: [Option<(usize, String)>; 2],
    observer: Option<Observer>,
}

impl std::fmt::Debug for SimRobot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimRobot")
            .field("backend", &self.backend)
            .field("step", &self.step)
            .field("q", &self.q)
            .field("grippers", &self.grippers)
            .field("observer", &self.observer.is_some())
            .finish_non_exhaustive()
    }
}

fn norm_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

impl SimRobot {
    /// The robot of a configuration on physics with these parameters (`None`: the
    /// kinematic engine), at time 0, resting at its joint state (its home).
    ///
    /// # Errors
    /// A configuration without joints; joints physics cannot carry.
    pub fn with_physics(mut config: Config, physics: Option<&PhysicsParams>) -> Result<SimRobot> {
        let q = config.joint_state();
        if q.is_empty() {
            return Err(SimError::invalid(
                "BotOp",
                "the configuration has no active joints",
            ));
        }
        let (backend, grippers) = match physics {
            None => {
                let engine = KinematicEngine::new(&mut config, &BOTOP_GRIPPER_PREFIXES, Release::Drop)?;
                let grippers = BOTOP_GRIPPER_PREFIXES.map(|p| {
                    let name = format!("{p}gripper");
                    engine.gripper_index(&name).ok().map(|i| (i, name))
                });
                (Backend::Kinematic(engine), grippers)
            }
            Some(params) => {
                let mut backend = PhysicsBackend::new(&mut config, params)?;
                let grippers = BOTOP_GRIPPER_PREFIXES.map(|p| {
                    let name = format!("{p}gripper");
                    backend.finger_frame(&config, &name).ok().map(|_| (0, name))
                });
                (Backend::Physics(Box::new(backend)), grippers)
            }
        };
        let n = q.len();
        let mut robot = SimRobot {
            reference: Reference::new(&q, 0.0)?,
            config,
            backend,
            q_home: q.clone(),
            step: 0,
            q,
            q_dot: vec![0.0; n],
            grippers,
            observer: None,
        };
        robot.apply_state()?;
        Ok(robot)
    }

    /// The robot on the kinematic engine (see [`SimRobot::with_physics`]).
    ///
    /// # Errors
    /// A configuration without joints.
    pub fn new(config: Config) -> Result<SimRobot> {
        SimRobot::with_physics(config, None)
    }

    /// Whether the robot runs on physics.
    #[must_use]
    pub fn is_physics(&self) -> bool {
        matches!(self.backend, Backend::Physics(_))
    }

    /// Sets (or removes) the hook called after each advance of the robot.
    pub fn set_observer(&mut self, observer: Option<Observer>) {
        self.observer = observer;
    }

    /// The control time (of the current step).
    #[must_use]
    pub fn time(&self) -> f64 {
        step_time(self.step)
    }

    /// The current step index.
    #[must_use]
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// The joint vector now.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The joint velocity now.
    #[must_use]
    pub fn q_dot(&self) -> &[f64] {
        &self.q_dot
    }

    /// The joint vector at construction.
    #[must_use]
    pub fn q_home(&self) -> &[f64] {
        &self.q_home
    }

    /// The reference.
    #[must_use]
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The simulated configuration.
    #[must_use]
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The kinematic engine, if the robot runs on it.
    #[must_use]
    pub fn engine(&self) -> Option<&KinematicEngine> {
        match &self.backend {
            Backend::Kinematic(e) => Some(e),
            Backend::Physics(_) => None,
        }
    }

    /// Remaining time of the reference (≤ 0: it has ended).
    #[must_use]
    pub fn time_to_end(&self) -> f64 {
        self.reference.end_time() - self.time()
    }

    /// Advances to step `target` (no-op if already there): on physics step by step, on
    /// the kinematic engine stopping only at grasp events.
    ///
    /// # Errors
    /// A failing joint update, attachment or physics step.
    pub fn advance_to_step(&mut self, target: u64) -> Result<()> {
        if self.step >= target {
            return Ok(());
        }
        match &self.backend {
            Backend::Physics(_) => {
                let n = self.q.len();
                let (mut q_ref, mut v_ref) = (vec![0.0; n], vec![0.0; n]);
                while self.step < target {
                    self.step += 1;
                    let t = self.time();
                    self.reference.eval_into(t, &mut q_ref, &mut v_ref)?;
                    self.config.set_joint_state(&q_ref)?;
                    if let Backend::Physics(p) = &mut self.backend {
                        self.q_dot = p.step(&mut self.config, CONTROL_STEP_SECS, Some(&v_ref))?;
                    }
                    self.q = self.config.joint_state();
                }
            }
            Backend::Kinematic(_) => {
                while self.step < target {
                    let next = match self
                        .engine()
                        .and_then(KinematicEngine::next_event_time)
                        .map(first_step_from)
                    {
                        Some(e) if e > self.step && e < target => e,
                        _ => target,
                    };
                    self.step = next;
                    self.apply_state()?;
                }
            }
        }
        if let Some(obs) = self.observer.as_mut() {
            obs(step_time(self.step), &self.config);
        }
        Ok(())
    }

    /// Kinematic engine: sets q, qDot and the configuration to the reference at the
    /// current step (physics: the state is what the world simulated).
    fn apply_state(&mut self) -> Result<()> {
        let t = self.time();
        if let Backend::Kinematic(e) = &mut self.backend {
            self.reference.eval_into(t, &mut self.q, &mut self.q_dot)?;
            self.config.set_joint_state(&self.q)?;
            e.update_grippers(&mut self.config, t)?;
        }
        Ok(())
    }

    fn gripper(&self, id: usize) -> Result<(usize, String)> {
        self.grippers
            .get(id)
            .cloned()
            .flatten()
            .ok_or_else(|| SimError::NoGripper {
                name: format!(
                    "{id} (was not launched: the scene has no {}gripper)",
                    BOTOP_GRIPPER_PREFIXES.get(id).unwrap_or(&"?")
                ),
                known: self
                    .grippers
                    .iter()
                    .enumerate()
                    .filter(|(_, g)| g.is_some())
                    .map(|(i, _)| i.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The opening width of gripper `id` now.
    ///
    /// # Errors
    /// A gripper the scene does not have.
    pub fn gripper_pos(&mut self, id: usize) -> Result<f64> {
        let (gi, name) = self.gripper(id)?;
        let t = self.time();
        match &mut self.backend {
            Backend::Kinematic(e) => Ok(e.grippers()[gi].width(t)),
            Backend::Physics(p) => Ok(2.0 * p.finger_position(&self.config, &name)?),
        }
    }

    /// Whether gripper `id` has completed its command.
    ///
    /// # Errors
    /// A gripper the scene does not have.
    pub fn gripper_done(&mut self, id: usize) -> Result<bool> {
        let (gi, name) = self.gripper(id)?;
        let t = self.time();
        match &mut self.backend {
            Backend::Kinematic(e) => Ok(e.grippers()[gi].is_done(t)),
            Backend::Physics(p) => p.finger_done(&self.config, &name),
        }
    }

    /// Whether every gripper has completed its command.
    #[must_use]
    pub fn grippers_done(&mut self) -> bool {
        let ids: Vec<usize> = (0..self.grippers.len())
            .filter(|&i| self.grippers[i].is_some())
            .collect();
        ids.into_iter().all(|i| self.gripper_done(i).unwrap_or(true))
    }

    fn dim(&self) -> usize {
        self.q.len()
    }

    fn move_path(
        &mut self,
        path: &[f64],
        times: &[f64],
        overwrite: bool,
        cut_time: Option<f64>,
    ) -> Result<()> {
        let n = self.dim();
        if path.is_empty() || !path.len().is_multiple_of(n) {
            return Err(SimError::invalid(
                "BotOp.move",
                format!("path must be K × {n}, given {} values", path.len()),
            ));
        }
        let times = waypoint_times(path.len() / n, times, "BotOp.move")?;
        let now = self.time();
        if overwrite {
            self.reference.overwrite(path, &times, cut_time.unwrap_or(now))?;
        } else {
            self.reference.append(path, &times, now, &self.q)?;
        }
        // a cut in the past changes the present
        self.apply_state()
    }

    /// `moveTo`: a single waypoint, timed by its distance from where the reference ends
    /// (or from the current state when overwriting or idle).
    fn move_to(&mut self, q: &[f64], time_cost: f64, overwrite: bool) -> Result<()> {
        ry_kin::check_vector("BotOp.moveTo: q_target", q, self.dim())?;
        if !(time_cost > 0.0 && time_cost.is_finite()) {
            return Err(SimError::invalid("BotOp.moveTo", "timeCost must be positive"));
        }
        let start = if overwrite || self.time() >= self.reference.end_time() {
            self.q.clone()
        } else {
            self.reference.last_point()
        };
        let duration = (6.0 * norm_diff(q, &start) / time_cost).sqrt();
        if duration < 1e-6 {
            return Ok(());
        }
        self.move_path(q, &[duration], overwrite, None)
    }

    /// `moveAutoTimed`: the fine path appended, its waypoints equally spaced in time so
    /// that its velocity and acceleration stay within the bounds ([`auto_timed_times`]).
    fn move_auto_timed(&mut self, path: &[f64], max_vel: f64, max_acc: f64) -> Result<()> {
        let times = auto_timed_times(path, self.dim(), max_vel, max_acc)?;
        self.move_path(path, &times, false, None)
    }

    /// Executes a command at the current step.
    ///
    /// # Errors
    /// Invalid arguments (shapes, non-finite values, non-positive times or speeds),
    /// unknown grippers or frames.
    pub fn execute(&mut self, command: Command) -> Result<()> {
        let t = self.time();
        match command {
            Command::Move {
                path,
                times,
                overwrite,
                cut_time,
            } => self.move_path(&path, &times, overwrite, cut_time),
            Command::MoveTo {
                q,
                time_cost,
                overwrite,
            } => self.move_to(&q, time_cost, overwrite),
            Command::MoveAutoTimed {
                path,
                max_vel,
                max_acc,
            } => self.move_auto_timed(&path, max_vel, max_acc),
            Command::Hold => {
                let q = self.q.clone();
                self.reference.hold(&q, t)?;
                self.apply_state()
            }
            Command::GripperMove {
                gripper,
                width,
                speed,
            } => {
                let (gi, name) = self.gripper(gripper)?;
                match &mut self.backend {
                    Backend::Kinematic(e) => e.gripper_move(&mut self.config, gi, width, speed, t),
                    Backend::Physics(p) => {
                        p.command_finger(&self.config, &name, width / 2.0, GRIP_FORCE, Some(speed / 2.0))
                    }
                }
            }
            Command::GripperClose {
                gripper,
                object,
                speed,
                force,
            } => {
                let (gi, name) = self.gripper(gripper)?;
                match &mut self.backend {
                    Backend::Kinematic(e) => {
                        let obj = match object {
                            Some(name) => Some(self.config.get(&name)?),
                            None => e.object_between(&mut self.config, gi)?,
                        };
                        e.gripper_close(&mut self.config, gi, obj, 0.0, speed, t)
                    }
                    Backend::Physics(p) => {
                        if let Some(o) = object {
                            self.config.get(&o)?;
                        }
                        p.command_finger(&self.config, &name, 0.0, force, Some(speed / 2.0))
                    }
                }
            }
            Command::Attach { parent, object } => {
                let (p, o) = (self.config.get(&parent)?, self.config.get(&object)?);
                match &mut self.backend {
                    Backend::Kinematic(e) => e.attach(&mut self.config, p, o),
                    Backend::Physics(b) => b.attach(&mut self.config, p, o),
                }
            }
            Command::Detach { object } => {
                let o = self.config.get(&object)?;
                match &mut self.backend {
                    Backend::Kinematic(e) => e.detach(&mut self.config, o),
                    Backend::Physics(b) => b.detach(&mut self.config, None, o),
                }
            }
            Command::SetFramePose { frame, pose } => {
                ry_kin::check_vector("BotOp.cheat_setFramePose: pose", &pose, 7)?;
                let f = self.config.get(&frame)?;
                self.config.set_world(f, pose_from_7(&pose))?;
                match &mut self.backend {
                    Backend::Kinematic(e) => e.mark_moved(&self.config, f),
                    Backend::Physics(b) => b.world.set_free_pose(&mut self.config, f),
                }
            }
        }
    }

    /// Copies the robot state (joints, fingers, moved or free objects) into `dst` by
    /// frame name.
    ///
    /// # Errors
    /// As [`KinematicEngine::sync_into`], [`PhysicsBackend::sync_into`].
    pub fn sync_into(&mut self, dst: &mut Config) -> Result<()> {
        match &self.backend {
            Backend::Kinematic(e) => e.sync_into(&mut self.config, dst),
            Backend::Physics(p) => p.sync_into(&mut self.config, dst),
        }
    }
}
