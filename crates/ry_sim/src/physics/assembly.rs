//! Building the rapier world of a [`Scene`]: the records of the simulated links and their
//! drives, the ground, one rigid body per link with its colliders and mass, and an
//! articulation joint with a drive on every dof (the drive model is in the `world` module
//! doc).

use super::params::PhysicsParams;
use super::scene::{attr_f64, JointDofs, Link, LinkKind};
use super::shapes::{collider, ALLOWED_PENETRATION, CONTACT_SKIN};
use crate::engine::FrameRef;
use crate::error::{Result, SimError};
use nalgebra::Vector3;
use rapier3d_f64::prelude::{
    CoefficientCombineRule, ColliderBuilder, ColliderSet, GenericJointBuilder, IntegrationParameters,
    JointAxesMask, JointAxis, MassProperties, MotorModel, MultibodyJointHandle, MultibodyJointSet,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet,
};
use ry_kin::{Config, Pose};

/// A simulated link.
#[derive(Debug, Clone)]
pub(super) struct BodyLink {
    pub(super) frame: FrameRef,
    pub(super) body: Option<RigidBodyHandle>,
}

/// A driven articulation joint.
#[derive(Debug, Clone)]
pub(super) struct DriveJoint {
    pub(super) frame: FrameRef,
    pub(super) handle: MultibodyJointHandle,
    pub(super) dofs: JointDofs,
    /// The joint's parent frame in its parent link (rapier's `local_frame1`).
    pub(super) frame1: Pose,
    /// The last coordinates read (physics coordinates: scale × joint coordinates).
    pub(super) coords: Vec<f64>,
    /// Where its velocities start in its multibody's generalized velocity.
    pub(super) vel_offset: usize,
    /// Whether the joint copies another (its state is its source's).
    pub(super) mimic: bool,
    pub(super) kp: f64,
    pub(super) kd: f64,
    pub(super) limit: f64,
    /// The joint's own `motorLimit`, if it has one.
    pub(super) default_limit: Option<f64>,
}

/// rapier's axis of dof axis `k` (0–2 linear x y z, 3–5 angular).
pub(super) fn axis(k: usize) -> JointAxis {
    match k {
        0 => JointAxis::LinX,
        1 => JointAxis::LinY,
        2 => JointAxis::LinZ,
        3 => JointAxis::AngX,
        4 => JointAxis::AngY,
        _ => JointAxis::AngZ,
    }
}

/// The ground: a half-space below z = 0 with the default material.
fn ground_plane(params: &PhysicsParams) -> rapier3d_f64::prelude::Collider {
    ColliderBuilder::halfspace(Vector3::z_axis())
        .friction(params.default_friction)
        .restitution(params.default_restitution)
        .friction_combine_rule(CoefficientCombineRule::Average)
        .restitution_combine_rule(CoefficientCombineRule::Average)
        .contact_skin(CONTACT_SKIN)
        .build()
}

/// The rapier sets and the world's records while the links of a [`Scene`] are added.
pub(super) struct WorldBuilder {
    pub(super) bodies: RigidBodySet,
    pub(super) colliders: ColliderSet,
    pub(super) multibody_joints: MultibodyJointSet,
    pub(super) links: Vec<BodyLink>,
    pub(super) joints: Vec<DriveJoint>,
    pub(super) free: Vec<usize>,
}

impl WorldBuilder {
    /// Empty sets but for the ground plane at z = 0 (robotic's physx scene always has one).
    pub(super) fn with_ground(params: &PhysicsParams, link_count: usize) -> Self {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed().build());
        colliders.insert_with_parent(ground_plane(params), ground, &mut bodies);
        WorldBuilder {
            bodies,
            colliders,
            multibody_joints: MultibodyJointSet::new(),
            links: Vec::with_capacity(link_count),
            joints: Vec::new(),
            free: Vec::new(),
        }
    }

    /// Adds link `li` of the scene: its body with its colliders (if it needs one) and, for
    /// an articulated link, its joint and drive.
    pub(super) fn add_link(
        &mut self,
        config: &mut Config,
        li: usize,
        link: &Link,
        params: &PhysicsParams,
    ) -> Result<()> {
        let body = self.add_body(config, link, params)?;
        if link.kind == LinkKind::Dynamic {
            self.free.push(li);
        }
        if let (LinkKind::Articulated, Some((parent, rel)), Some(dofs), Some(child)) =
            (link.kind, &link.parent, &link.dofs, body)
        {
            self.add_drive(config, link, (*parent, rel), dofs, child, params)?;
        }
        self.links.push(BodyLink {
            frame: FrameRef::new(config, link.frame)?,
            body,
        });
        Ok(())
    }

    /// The link's rigid body at its current pose with its mass and colliders; `None` for a
    /// static link without simulated shapes.
    fn add_body(
        &mut self,
        config: &mut Config,
        link: &Link,
        params: &PhysicsParams,
    ) -> Result<Option<RigidBodyHandle>> {
        let pose = config.world(link.frame)?;
        let damping = attr_f64(config, link.frame, "angularDamping").unwrap_or(params.angular_damping);
        let builder = match link.kind {
            LinkKind::Static | LinkKind::Base => RigidBodyBuilder::fixed(),
            LinkKind::Dynamic => RigidBodyBuilder::dynamic().angular_damping(damping),
            LinkKind::Articulated => RigidBodyBuilder::dynamic()
                .angular_damping(damping)
                .gravity_scale(0.0)
                // drives must act on every step, also when the robot stands still
                .can_sleep(false),
        };
        let needs_body = link.kind != LinkKind::Static || !link.shapes.is_empty();
        let body = needs_body.then(|| {
            let mut b = builder.pose(pose);
            if let Some(m) = &link.mass {
                b = b
                    .additional_mass_properties(MassProperties::with_inertia_matrix(m.com, m.mass, m.tensor));
            }
            self.bodies.insert(b.build())
        });
        if let Some(handle) = body {
            for s in &link.shapes {
                if let Some(c) = collider(config, s.frame, &s.rel, params) {
                    self.colliders.insert_with_parent(c, handle, &mut self.bodies);
                }
            }
        }
        Ok(body)
    }

    /// The articulation joint of `link` (body `child`) to its parent link (`parent`: its
    /// index and the joint's parent frame in it) with a drive on every dof.
    fn add_drive(
        &mut self,
        config: &Config,
        link: &Link,
        (parent, rel): (usize, &Pose),
        dofs: &JointDofs,
        child: RigidBodyHandle,
        params: &PhysicsParams,
    ) -> Result<()> {
        let Some(parent_body) = self.links.get(parent).and_then(|l: &BodyLink| l.body) else {
            return Err(SimError::invalid(
                "physics",
                format!("link '{}' has no parent body", link.name),
            ));
        };
        let frame = FrameRef::new(config, link.frame)?;
        let joint_frame = config.frame(link.frame)?;
        let mimic = joint_frame.joint.as_ref().is_some_and(|j| j.mimic.is_some());
        // a mimic joint takes its drive parameters from its source
        let ats_frame = joint_frame
            .joint
            .as_ref()
            .and_then(|j| j.mimic)
            .unwrap_or(link.frame);
        let kp = attr_f64(config, ats_frame, "motorKp").unwrap_or(params.motor_kp);
        let kd = attr_f64(config, ats_frame, "motorKd").unwrap_or(params.motor_kd);
        let default_limit = attr_f64(config, ats_frame, "motorLimit");
        let limit = default_limit.unwrap_or(params.motor_limit);
        let mut unlocked = 0u8;
        for &a in &dofs.axes {
            unlocked |= 1 << a;
        }
        let mut jb = GenericJointBuilder::new(JointAxesMask::from_bits_truncate(!unlocked & 0b11_1111))
            .local_frame1(*rel)
            .local_frame2(Pose::identity())
            .contacts_enabled(false);
        for (k, &a) in dofs.axes.iter().enumerate() {
            if let Some((lo, hi)) = dofs.limits[k] {
                jb = jb.limits(axis(a), [lo, hi]);
            }
            jb = jb
                .motor_model(axis(a), MotorModel::AccelerationBased)
                .set_motor(axis(a), 0.0, 0.0, kp, kd)
                .motor_max_force(axis(a), limit);
        }
        let handle = self
            .multibody_joints
            .insert(parent_body, child, jb.build(), true)
            .ok_or_else(|| SimError::invalid("physics", format!("joint '{}' closes a loop", link.name)))?;
        self.joints.push(DriveJoint {
            frame,
            handle,
            dofs: dofs.clone(),
            frame1: *rel,
            coords: vec![0.0; dofs.axes.len()],
            vel_offset: 0,
            mimic,
            kp,
            kd,
            limit,
            default_limit,
        });
        Ok(())
    }
}

/// The integration parameters of `params` (solver iterations, allowed penetration,
/// contact stiffness).
pub(super) fn integration_parameters(params: &PhysicsParams) -> IntegrationParameters {
    let mut integration = IntegrationParameters {
        num_solver_iterations: params.solver_iterations.max(1),
        normalized_allowed_linear_error: ALLOWED_PENETRATION,
        ..IntegrationParameters::default()
    };
    if params.contact_frequency > 0.0 && params.contact_frequency.is_finite() {
        integration.contact_softness.natural_frequency = params.contact_frequency;
    }
    integration
}
