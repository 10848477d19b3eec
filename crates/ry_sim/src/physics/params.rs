//! The engine's parameters, named and defaulted as robotic's `physx/*` parameters.

/// Physics parameters (robotic's `physx/...` names in the field docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsParams {
    /// Gravity along z (m/s²).
    pub gravity: f64,
    /// `physx/defaultFriction`: friction of shapes without a `friction` attribute.
    pub default_friction: f64,
    /// `physx/defaultRestitution`: restitution of shapes without a `restitution` attribute.
    pub default_restitution: f64,
    /// `physx/angularDamping`: angular damping of every body (1/s; a frame's
    /// `angularDamping` attribute overrides it).
    pub angular_damping: f64,
    /// `physx/motorKp`: joint drive stiffness (N/m or N·m/rad; a joint frame's `motorKp`
    /// attribute overrides it).
    pub motor_kp: f64,
    /// `physx/motorKd`: joint drive damping (N·s/m or N·m·s/rad; `motorKd` overrides it).
    pub motor_kd: f64,
    /// `physx/motorLimit`: the largest drive force or torque (`motorLimit` overrides it).
    pub motor_limit: f64,
    /// Natural frequency (Hz) of rapier's soft contacts (its default 30 Hz lets a finger
    /// squeezing with 10 N sink millimetres into what it holds).
    pub contact_frequency: f64,
    /// Solver iterations per step (rapier's default 4, as PhysX's default position
    /// iterations).
    pub solver_iterations: usize,
}

impl Default for PhysicsParams {
    fn default() -> PhysicsParams {
        PhysicsParams {
            gravity: -9.81,
            default_friction: 1.0,
            default_restitution: 0.1,
            angular_damping: 0.1,
            motor_kp: 1000.0,
            motor_kd: 100.0,
            motor_limit: 1e8,
            contact_frequency: 100.0,
            solver_iterations: 4,
        }
    }
}

impl PhysicsParams {
    /// Sets a parameter by robotic's name (`physx/defaultFriction`, with or without the
    /// `physx/` prefix); returns whether the name is one of these parameters.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        let key = name.strip_prefix("physx/").unwrap_or(name);
        let slot = match key {
            "defaultFriction" => &mut self.default_friction,
            "defaultRestitution" => &mut self.default_restitution,
            "angularDamping" => &mut self.angular_damping,
            "motorKp" => &mut self.motor_kp,
            "motorKd" => &mut self.motor_kd,
            "motorLimit" => &mut self.motor_limit,
            "gravity" => &mut self.gravity,
            "contactFrequency" => &mut self.contact_frequency,
            "solverIterations" => {
                if value >= 1.0 && value.is_finite() {
                    self.solver_iterations = value as usize;
                }
                return true;
            }
            _ => return false,
        };
        if value.is_finite() {
            *slot = value;
        }
        true
    }
}
