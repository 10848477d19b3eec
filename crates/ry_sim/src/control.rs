//! BotOp's robot in simulation: a control loop in its own thread that tracks a reference.
//!
//! [`ControlLoop::spawn_with`] moves a configuration into a [`SimRobot`] (on physics or
//! the kinematic engine, see [`crate::robot`]) behind a mutex, and starts a thread that
//! steps it.
//!
//! # Time and determinism
//! Control time advances in fixed steps of [`CONTROL_STEP_SECS`] (1 ms): step k is at
//! time `k · CONTROL_STEP_SECS`. A clock ([`ClockMode`]) says how far the simulation
//! should be: real time since the start multiplied by a time scale (`RealTime`), or a
//! virtual time that advances only when someone calls [`ControlLoop::sleep`]
//! (`Virtual`, for tests that must not depend on the machine's speed). The thread wakes
//! every `max(1 ms, CONTROL_STEP_SECS / scale)` of wall time and advances the simulation
//! by whole steps up to the clock; every call of the API first does the same, under the
//! lock, so what a call sees and where a command starts is the state at the current step.
//!
//! The robot state at step k is a function of the commands and the steps they were
//! given at only: physics simulates every step in order (deterministically); the
//! kinematic robot follows the reference exactly, its only other events being grasps at
//! the first step at or after the gripper has closed, so it evaluates a batch of steps
//! once, at its end (and at the events). So the state at a given control time never
//! depends on when the thread ran, how often it woke, or how many steps one wake-up
//! advanced (with the virtual clock, the steps of the commands are fixed by the calls
//! alone). A physics robot slower than its time scale holds the real-time clock back: it
//! then runs as fast as it can, never more than 50 ms of control time behind, and one
//! catch-up simulates at most 100 steps, so API calls stay responsive.
//!
//! # Shutdown and errors
//! Dropping the loop (or [`ControlLoop::stop`]) stops the thread and joins it. Nothing in
//! the loop panics; a failing step stops the thread and its error is reported by every
//! later call. A poisoned lock is reported as [`SimError::Poisoned`].

use crate::error::{Result, SimError};
use crate::physics::PhysicsParams;
use crate::robot::{Command, SimRobot};
use ry_kin::Config;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The control period (s of control time per step).
pub const CONTROL_STEP_SECS: f64 = 1e-3;

/// The most steps one catch-up of a physics robot simulates (so API calls wait for at
/// most this many steps).
const MAX_BACKLOG: u64 = 100;

/// How far (s of control time) the real-time clock may run ahead of the simulation before
/// it is held back.
const MAX_LAG_SECS: f64 = 0.05;

/// The shortest wall-clock time between two wake-ups of the control thread.
const MIN_WAKE: Duration = Duration::from_millis(1);

/// How control time relates to wall time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClockMode {
    /// Control time = wall time since the start × `scale` (1: real time).
    RealTime {
        /// The time scale (> 0).
        scale: f64,
    },
    /// Control time advances only by [`ControlLoop::sleep`].
    Virtual,
}

#[derive(Debug, Clone, Copy)]
enum Clock {
    RealTime { start: Instant, scale: f64 },
    Virtual { t: f64 },
}

impl Clock {
    fn now(&self) -> f64 {
        match self {
            Clock::RealTime { start, scale } => start.elapsed().as_secs_f64() * scale,
            Clock::Virtual { t } => *t,
        }
    }
}

/// The time of step k.
pub(crate) fn step_time(k: u64) -> f64 {
    k as f64 * CONTROL_STEP_SECS
}

/// The last step at or before control time t.
fn step_at(t: f64) -> u64 {
    if t.is_nan() || t <= 0.0 {
        return 0;
    }
    let mut k = (t / CONTROL_STEP_SECS).floor() as u64;
    while k > 0 && step_time(k) > t {
        k -= 1;
    }
    while step_time(k + 1) <= t {
        k += 1;
    }
    k
}

/// The first step at or after control time t.
pub(crate) fn first_step_from(t: f64) -> u64 {
    let k = step_at(t);
    if step_time(k) >= t {
        k
    } else {
        k + 1
    }
}

#[derive(Debug)]
struct Inner {
    robot: SimRobot,
    clock: Clock,
    running: bool,
    failure: Option<String>,
}

impl Inner {
    fn catch_up(&mut self) -> Result<()> {
        if let Some(f) = &self.failure {
            return Err(SimError::Thread(f.clone()));
        }
        let mut target = step_at(self.clock.now());
        if self.robot.is_physics() {
            target = target.min(self.robot.step_index() + MAX_BACKLOG);
        }
        if let Err(e) = self.robot.advance_to_step(target) {
            self.failure = Some(e.to_string());
            return Err(e);
        }
        // a simulation slower than its time scale runs as fast as it can: the clock waits
        // for it instead of running away (each catch-up would take longer than the last)
        if let Clock::RealTime { start, scale } = &mut self.clock {
            let lag = start.elapsed().as_secs_f64() * *scale - self.robot.time();
            if lag > MAX_LAG_SECS {
                *start += Duration::from_secs_f64(lag / *scale);
            }
        }
        Ok(())
    }

    fn wake_period(&self) -> Option<Duration> {
        match self.clock {
            Clock::RealTime { scale, .. } => {
                Some(Duration::from_secs_f64(CONTROL_STEP_SECS / scale).max(MIN_WAKE))
            }
            Clock::Virtual { .. } => None,
        }
    }
}

#[derive(Debug)]
struct Shared {
    inner: Mutex<Inner>,
    wake: Condvar,
}

/// The control thread: steps the robot up to the clock at a fixed wall period.
fn run(shared: &Shared) {
    let Ok(mut guard) = shared.inner.lock() else {
        return;
    };
    while guard.running {
        if guard.catch_up().is_err() {
            // the error stays in `failure` for the API calls to report
            guard.running = false;
            break;
        }
        guard = match guard.wake_period() {
            Some(p) => match shared.wake.wait_timeout(guard, p) {
                Ok((g, _)) => g,
                Err(_) => return,
            },
            None => match shared.wake.wait(guard) {
                Ok(g) => g,
                Err(_) => return,
            },
        };
    }
}

/// A simulated robot and the thread that steps it (see the module doc).
#[derive(Debug)]
pub struct ControlLoop {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl ControlLoop {
    /// Starts the loop on a copy of a configuration (the robot = its active joints, at
    /// rest at its joint state, at control time 0) on the kinematic engine.
    ///
    /// # Errors
    /// A configuration without joints, a time scale that is not positive, a thread that
    /// cannot be started.
    pub fn spawn(config: Config, clock: ClockMode) -> Result<ControlLoop> {
        ControlLoop::spawn_with(config, clock, None)
    }

    /// As [`ControlLoop::spawn`], the robot on physics with these parameters (`None`: the
    /// kinematic engine).
    ///
    /// # Errors
    /// As [`ControlLoop::spawn`]; joints physics cannot carry.
    pub fn spawn_with(
        config: Config,
        clock: ClockMode,
        physics: Option<PhysicsParams>,
    ) -> Result<ControlLoop> {
        let clock = match clock {
            ClockMode::RealTime { scale } if scale > 0.0 && scale.is_finite() => Clock::RealTime {
                start: Instant::now(),
                scale,
            },
            ClockMode::RealTime { scale } => {
                return Err(SimError::invalid(
                    "BotOp",
                    format!("the time scale must be positive, given {scale}"),
                ))
            }
            ClockMode::Virtual => Clock::Virtual { t: 0.0 },
        };
        let shared = Arc::new(Shared {
            inner: Mutex::new(Inner {
                robot: SimRobot::with_physics(config, physics.as_ref())?,
                clock,
                running: true,
                failure: None,
            }),
            wake: Condvar::new(),
        });
        let for_thread = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("ry_sim control loop".into())
            .spawn(move || run(&for_thread))
            .map_err(|e| SimError::Thread(format!("cannot start the control thread: {e}")))?;
        Ok(ControlLoop {
            shared,
            thread: Some(thread),
        })
    }

    fn lock(&self) -> Result<MutexGuard<'_, Inner>> {
        self.shared.inner.lock().map_err(|_| SimError::Poisoned)
    }

    /// Runs `f` on the robot at the current step (after catching up with the clock).
    ///
    /// # Errors
    /// The loop failed or is poisoned; what `f` returns.
    pub fn with_robot<R>(&self, f: impl FnOnce(&mut SimRobot) -> Result<R>) -> Result<R> {
        let mut g = self.lock()?;
        g.catch_up()?;
        f(&mut g.robot)
    }

    /// Executes a command at the current step.
    ///
    /// # Errors
    /// As [`SimRobot::execute`].
    pub fn send(&self, command: Command) -> Result<()> {
        self.with_robot(|r| r.execute(command))
    }

    /// The control time now.
    ///
    /// # Errors
    /// The loop failed or is poisoned.
    pub fn time(&self) -> Result<f64> {
        self.with_robot(|r| Ok(r.time()))
    }

    /// Lets `secs` of control time pass (wall time `secs / scale`; the virtual clock jumps)
    /// and catches up to it.
    ///
    /// # Errors
    /// The loop failed or is poisoned.
    pub fn sleep(&self, secs: f64) -> Result<()> {
        let secs = if secs.is_finite() { secs.max(0.0) } else { 0.0 };
        let (target, scale) = {
            let mut g = self.lock()?;
            g.catch_up()?;
            match &mut g.clock {
                Clock::Virtual { t } => {
                    *t += secs;
                    return g.catch_up();
                }
                Clock::RealTime { scale, .. } => {
                    let s = *scale;
                    (g.clock.now() + secs, s)
                }
            }
        };
        loop {
            let now = self.lock()?.clock.now();
            if now >= target {
                break;
            }
            std::thread::sleep(Duration::from_secs_f64((target - now) / scale));
        }
        self.lock()?.catch_up()
    }

    /// Whether the control thread is still running.
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.thread.as_ref().is_some_and(|t| !t.is_finished())
    }

    /// Stops the thread and waits for it (also done on drop).
    ///
    /// # Errors
    /// The thread panicked, or the lock is poisoned.
    pub fn stop(&mut self) -> Result<()> {
        let Some(thread) = self.thread.take() else {
            return Ok(());
        };
        let poisoned = match self.shared.inner.lock() {
            Ok(mut g) => {
                g.running = false;
                false
            }
            Err(_) => true,
        };
        self.shared.wake.notify_all();
        thread
            .join()
            .map_err(|_| SimError::Thread("the control thread panicked".into()))?;
        if poisoned {
            Err(SimError::Poisoned)
        } else {
            Ok(())
        }
    }
}

impl Drop for ControlLoop {
    fn drop(&mut self) {
        let _ = self.stop();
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
j2 (j1): { joint: transX, q: 0.3 }
arm (j2): { Q: \"t(0 0 .5)\" }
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
    fn steps_and_events_are_exact() {
        assert_eq!(step_at(0.0), 0);
        assert_eq!(step_at(0.3), 300);
        assert_eq!(step_at(0.2999), 299);
        assert_eq!(first_step_from(0.2999), 300);
        assert_eq!(first_step_from(0.3), 300);
        assert!(step_time(step_at(1.2345)) <= 1.2345);
    }

    #[test]
    fn move_to_tracks_and_time_to_end_reaches_zero() {
        let lp = ControlLoop::spawn(scene(), ClockMode::Virtual).unwrap();
        let target = vec![0.5, 0.4];
        lp.send(Command::MoveTo {
            q: target.clone(),
            time_cost: 1.0,
            overwrite: false,
        })
        .unwrap();
        let duration = lp.with_robot(|r| Ok(r.time_to_end())).unwrap();
        let expected = (6.0 * (0.5f64.powi(2) + 0.1f64.powi(2)).sqrt()).sqrt();
        assert!((duration - expected).abs() < 1e-12);
        let mut last = duration;
        while lp.with_robot(|r| Ok(r.time_to_end())).unwrap() > 0.0 {
            lp.sleep(0.1).unwrap();
            let left = lp.with_robot(|r| Ok(r.time_to_end())).unwrap();
            assert!(left < last);
            last = left;
        }
        let (q, qd) = lp
            .with_robot(|r| Ok((r.q().to_vec(), r.q_dot().to_vec())))
            .unwrap();
        assert_eq!(q, target);
        assert_eq!(qd, vec![0.0, 0.0]);
    }

    #[test]
    fn state_depends_on_control_time_only() {
        // the same commands at the same control times give the same states, however the
        // steps are batched: one loop advances by many small sleeps, the other in one go
        let a = ControlLoop::spawn(scene(), ClockMode::Virtual).unwrap();
        let b = ControlLoop::spawn(scene(), ClockMode::Virtual).unwrap();
        for lp in [&a, &b] {
            lp.send(Command::Move {
                path: vec![0.5, 0.4, 1.0, 0.2],
                times: vec![0.5, 1.0],
                overwrite: false,
                cut_time: None,
            })
            .unwrap();
            lp.send(Command::GripperClose {
                gripper: 0,
                object: Some("box".into()),
                speed: 0.3,
                force: 10.0,
            })
            .unwrap();
        }
        for _ in 0..700 {
            a.sleep(0.001).unwrap();
        }
        b.sleep(a.time().unwrap()).unwrap();
        let sa = a
            .with_robot(|r| {
                Ok((
                    r.step_index(),
                    r.q().to_vec(),
                    r.q_dot().to_vec(),
                    r.config().clone().frame_state(),
                ))
            })
            .unwrap();
        let sb = b
            .with_robot(|r| {
                Ok((
                    r.step_index(),
                    r.q().to_vec(),
                    r.q_dot().to_vec(),
                    r.config().clone().frame_state(),
                ))
            })
            .unwrap();
        assert_eq!(sa, sb);
        // and the state is the reference at the step time
        let (q, t) = a
            .with_robot(|r| Ok((r.reference().q(r.time())?, r.time())))
            .unwrap();
        assert_eq!(q, sa.1);
        assert!((t - 0.7).abs() < 1.5e-3);
    }

    #[test]
    fn real_time_thread_advances_and_matches_the_reference() {
        let lp = ControlLoop::spawn(scene(), ClockMode::RealTime { scale: 50.0 }).unwrap();
        lp.send(Command::MoveTo {
            q: vec![0.3, 0.5],
            time_cost: 2.0,
            overwrite: false,
        })
        .unwrap();
        let t0 = lp.time().unwrap();
        // the thread steps without being asked: peek at the step without catching up
        let start = Instant::now();
        while lp.shared.inner.lock().unwrap().robot.time() <= t0 {
            assert!(
                start.elapsed() < Duration::from_secs(5),
                "the control thread does not step"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        lp.sleep(0.2).unwrap();
        let (t, q, reference) = lp
            .with_robot(|r| Ok((r.time(), r.q().to_vec(), r.reference().q(r.time())?)))
            .unwrap();
        assert!(t >= t0 + 0.2);
        assert_eq!(q, reference);
    }

    #[test]
    fn overwrite_keeps_velocity_continuous() {
        let lp = ControlLoop::spawn(scene(), ClockMode::Virtual).unwrap();
        lp.send(Command::MoveTo {
            q: vec![1.0, 0.3],
            time_cost: 1.0,
            overwrite: false,
        })
        .unwrap();
        let mut prev_v = 0.0;
        for k in 0..40 {
            lp.sleep(0.02).unwrap();
            let v_before = lp.with_robot(|r| Ok(r.q_dot()[0])).unwrap();
            let target = 1.0 + 0.3 * f64::from(k).sin();
            lp.send(Command::MoveTo {
                q: vec![target, 0.3],
                time_cost: 1.0,
                overwrite: true,
            })
            .unwrap();
            let v_after = lp.with_robot(|r| Ok(r.q_dot()[0])).unwrap();
            assert!(
                (v_after - v_before).abs() < 1e-12,
                "jump at {k}: {v_before} -> {v_after}"
            );
            // and no large change between control steps 20 ms apart
            assert!((v_before - prev_v).abs() < 0.5, "{k}: {prev_v} -> {v_before}");
            prev_v = v_after;
        }
    }

    #[test]
    fn grasp_carries_release_drops() {
        let lp = ControlLoop::spawn(scene(), ClockMode::Virtual).unwrap();
        lp.send(Command::GripperClose {
            gripper: 0,
            object: None,
            speed: 0.2,
            force: 10.0,
        })
        .unwrap();
        lp.sleep(0.3).unwrap();
        assert!(lp.with_robot(|r| r.gripper_done(0)).unwrap());
        lp.send(Command::MoveTo {
            q: vec![1.0, 0.3],
            time_cost: 1.0,
            overwrite: false,
        })
        .unwrap();
        lp.sleep(3.0).unwrap();
        let mut c = scene();
        lp.with_robot(|r| r.sync_into(&mut c)).unwrap();
        let b = c.get("box").unwrap();
        let p = c.world(b).unwrap().translation.vector;
        assert!(
            (p.x - 0.3 * 1f64.cos()).abs() < 1e-9
                && (p.y - 0.3 * 1f64.sin()).abs() < 1e-9
                && (p.z - 1.15).abs() < 1e-9
        );
        assert_eq!(c.joint_state(), vec![1.0, 0.3]);
        lp.send(Command::GripperMove {
            gripper: 0,
            width: 0.08,
            speed: 0.2,
        })
        .unwrap();
        lp.with_robot(|r| r.sync_into(&mut c)).unwrap();
        let p = c.world(b).unwrap().translation.vector;
        assert!((p.z - 0.67).abs() < 1e-5, "{p:?}");
        assert!(lp
            .send(Command::GripperMove {
                gripper: 1,
                width: 0.08,
                speed: 0.2
            })
            .is_err());
    }

    #[test]
    fn drop_stops_and_joins_the_thread() {
        let mut lp = ControlLoop::spawn(scene(), ClockMode::RealTime { scale: 1.0 }).unwrap();
        assert!(lp.is_running());
        let start = Instant::now();
        lp.stop().unwrap();
        assert!(!lp.is_running());
        assert!(start.elapsed() < Duration::from_millis(500));
        // calls after stopping still answer (the robot stays where it was)
        assert!(lp.time().is_ok());
        let lp = ControlLoop::spawn(scene(), ClockMode::Virtual).unwrap();
        let start = Instant::now();
        drop(lp);
        assert!(start.elapsed() < Duration::from_millis(500));
        assert!(ControlLoop::spawn(scene(), ClockMode::RealTime { scale: 0.0 }).is_err());
        assert!(ControlLoop::spawn(Config::new(), ClockMode::Virtual).is_err());
    }
}
