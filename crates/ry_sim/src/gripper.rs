//! The gripper model: a parallel gripper whose opening width moves linearly, at the
//! commanded speed, from where it is to the commanded width.
//!
//! A Panda gripper in a configuration is the pair of frames `<prefix>panda_finger_joint1`
//! (a one-dof finger joint whose coordinate is half the opening width) and
//! `<prefix>gripper` (the point between the finger tips).

use crate::error::{Result, SimError};
use ry_kin::{Config, FrameId};

/// The opening width of a Panda gripper when its finger joint has no limits (m).
pub const PANDA_MAX_WIDTH: f64 = 0.08;

/// One gripper and its current command.
#[derive(Debug, Clone, PartialEq)]
pub struct Gripper {
    /// The name of its centre frame (`l_gripper`), by which `Simulation` addresses it.
    pub name: String,
    /// The finger joint frame (coordinate = width / 2).
    pub finger: FrameId,
    /// The frame between the finger tips.
    pub center: FrameId,
    /// The largest opening width (twice the finger joint's upper limit).
    pub max_width: f64,
    w0: f64,
    target: f64,
    t0: f64,
    speed: f64,
    /// An object to attach once the gripper has closed.
    pub(crate) grasp: Option<FrameId>,
    /// The attached object.
    pub(crate) held: Option<FrameId>,
}

impl Gripper {
    /// The Panda gripper with this frame-name prefix (`"l_"`, `"r_"`, `""`), if the
    /// configuration has one; its width is the finger joint's state.
    #[must_use]
    pub fn find(config: &Config, prefix: &str) -> Option<Gripper> {
        let finger = config.find(&format!("{prefix}panda_finger_joint1"))?;
        let center_name = format!("{prefix}gripper");
        let center = config.find(&center_name)?;
        let joint = config.frame(finger).ok()?.joint.as_ref()?;
        if joint.dim() != 1 {
            return None;
        }
        let max_width = joint
            .limit(0)
            .filter(|(lo, hi)| hi > lo)
            .map_or(PANDA_MAX_WIDTH, |(_, hi)| 2.0 * hi);
        let width = 2.0 * config.frame_joint_state(finger).first().copied().unwrap_or(0.0);
        Some(Gripper {
            name: center_name,
            finger,
            center,
            max_width,
            w0: width,
            target: width,
            t0: 0.0,
            speed: 1.0,
            grasp: None,
            held: None,
        })
    }

    /// The opening width at time `t`.
    #[must_use]
    pub fn width(&self, t: f64) -> f64 {
        let dist = (self.target - self.w0).abs();
        let moved = self.speed * (t - self.t0).max(0.0);
        if moved >= dist {
            return self.target;
        }
        self.w0 + moved.copysign(self.target - self.w0)
    }

    /// The commanded width.
    #[must_use]
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The time the current command completes.
    #[must_use]
    pub fn t_done(&self) -> f64 {
        self.t0 + (self.target - self.w0).abs() / self.speed
    }

    /// Whether the current command has completed at `t`.
    #[must_use]
    pub fn is_done(&self, t: f64) -> bool {
        t >= self.t_done()
    }

    /// The object the gripper holds.
    #[must_use]
    pub fn held(&self) -> Option<FrameId> {
        self.held
    }

    /// Starts moving from the width at `t` to `width` (clamped to `[0, max_width]`).
    ///
    /// # Errors
    /// A speed that is not positive, a width that is not finite.
    pub(crate) fn command(&mut self, width: f64, speed: f64, t: f64) -> Result<()> {
        if !(speed > 0.0 && speed.is_finite()) {
            return Err(SimError::invalid(
                "gripper",
                format!("speed must be positive, given {speed}"),
            ));
        }
        if !width.is_finite() {
            return Err(SimError::invalid(
                "gripper",
                format!("width must be finite, given {width}"),
            ));
        }
        self.w0 = self.width(t);
        self.t0 = t;
        self.target = width.clamp(0.0, self.max_width);
        self.speed = speed;
        Ok(())
    }

    /// Sets the finger joint to the width at `t`.
    pub(crate) fn apply(&self, config: &mut Config, t: f64) -> Result<()> {
        let q = self.width(t).clamp(0.0, self.max_width) / 2.0;
        config.set_joint_state_of(&[q], &[self.finger])?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn width_moves_linearly_and_stops_at_the_target() {
        let mut c = Config::new();
        c.add_str(
            "base: {}\nl_panda_finger_joint1 (base): { joint: transY, limits: [0, .04], q: .04 }\nl_gripper (base): {}",
            None,
            "",
        )
        .unwrap();
        let mut g = Gripper::find(&c, "l_").unwrap();
        assert!((g.max_width - 0.08).abs() < 1e-15 && (g.width(0.0) - 0.08).abs() < 1e-15);
        g.command(0.02, 0.2, 1.0).unwrap();
        assert!((g.width(1.15) - 0.05).abs() < 1e-12);
        assert!((g.t_done() - 1.3).abs() < 1e-12 && !g.is_done(1.29) && g.is_done(1.3));
        assert_eq!(g.width(2.0), 0.02);
        g.command(1.0, 0.1, 2.0).unwrap();
        assert_eq!(g.target(), 0.08);
        assert!(g.command(0.0, 0.0, 2.0).is_err());
        assert!(Gripper::find(&c, "r_").is_none());
    }
}
