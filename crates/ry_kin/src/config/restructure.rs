//! Edits of the tree that keep every world pose: re-rooting a subtree at one of its frames
//! (`makeRoot`), and moving mass between the frames of a link (`computeCompoundInertia`,
//! `transformToDiagInertia`, `processInertias`).
//!
//! A *link* here is RAI's: a frame with a joint (or a root) and the frames hanging below it
//! without joints, which move rigidly with it.

use super::{Config, FrameId};
use crate::joint::{Joint, JointType};
use crate::shape::{Inertia, Shape, ShapeKind};
use crate::transform::Pose;
use crate::{KinError, Result};
use nalgebra::{Matrix3, Vector3};

/// Joints that stop `makeRoot(untilPartBreak=true)`: those RAI does not count as moving a
/// part of one articulated body (free, rigid, transXY, ... anything but the 1-dof hinges
/// and prismatic joints, trans3 and quatBall).
fn is_part_break(j: &Joint) -> bool {
    !matches!(
        j.kind,
        JointType::Hinge
            | JointType::HingeX
            | JointType::HingeY
            | JointType::HingeZ
            | JointType::TransX
            | JointType::TransY
            | JointType::TransZ
            | JointType::CircleZ
            | JointType::TransXY
            | JointType::Trans3
            | JointType::QuatBall
    )
}

impl Config {
    /// Makes `id` the root of its tree, keeping every world pose (RAI's `makeRoot`). The
    /// frames on the path up to the old root are re-linked in reverse, each edge keeping
    /// its joint, which moves to the edge's new child with the inverse coordinates (a hinge
    /// at q becomes one at −q; its limits are mirrored so the same motions stay allowed).
    ///
    /// With `until_part_break` the path ends at the first frame (from `id` up) whose joint
    /// is a part break (any joint but hinges, prismatic joints, circleZ, trans3 and
    /// quatBall): that frame is unlinked from its parent (its joint removed), so the part
    /// becomes a tree of its own.
    ///
    /// # Errors
    /// [`KinError::Invalid`] when a joint on the path is a mimic or is mimicked (moving it
    /// would change what it copies).
    pub fn make_root(&mut self, id: FrameId, until_part_break: bool) -> Result<()> {
        self.frame(id)?;
        // path[0] = id, path[k+1] = parent of path[k]
        let mut path = vec![id];
        while let Some(&last) = path.last() {
            let f = &self.frames[last.0];
            if until_part_break && f.joint.as_ref().is_some_and(is_part_break) {
                break;
            }
            match f.parent {
                Some(p) => path.push(p),
                None => break,
            }
        }
        let moved: Vec<usize> = path[..path.len() - 1].iter().map(|f| f.0).collect();
        for &i in &moved {
            let mimicked = self
                .frames
                .iter()
                .any(|f| f.joint.as_ref().is_some_and(|j| j.mimic == Some(FrameId(i))));
            if self.frames[i].joint.as_ref().is_some_and(|j| j.mimic.is_some()) || mimicked {
                return Err(KinError::Invalid {
                    frame: self.frames[id.0].name.clone(),
                    message: format!(
                        "makeRoot: the joint of '{}' on the path to the root is a mimic or mimicked",
                        self.frames[i].name
                    ),
                });
            }
        }
        self.ensure_kinematics();
        let world: Vec<Pose> = path.iter().map(|f| self.state.world[f.0]).collect();
        let rel: Vec<Pose> = path.iter().map(|f| self.state.rel[f.0]).collect();
        let joints: Vec<Option<Joint>> = path.iter().map(|f| self.frames[f.0].joint.clone()).collect();
        let top = path[path.len() - 1];
        let frames = self.frames_mut();
        // The top of the path loses its parent and its joint (when it had a parent: a
        // part break); every other frame on the path becomes the child of the one below.
        frames[top.0].parent = None;
        frames[top.0].joint = None;
        frames[id.0].parent = None;
        frames[id.0].joint = None;
        for k in 0..moved.len() {
            let (child, parent) = (path[k + 1], path[k]);
            frames[child.0].parent = Some(parent);
            frames[child.0].joint = joints[k].clone().map(flipped);
        }
        self.state.q[top.0].clear();
        self.state.q[id.0].clear();
        self.state.rel[id.0] = world[0];
        for k in 0..moved.len() {
            let child = path[k + 1].0;
            self.state.rel[child] = rel[k].inverse();
            self.state.q[child] = match &self.frames[child].joint {
                Some(j) if j.dim() > 0 => j.coordinates_from_pose(&self.state.rel[child], &j.q0),
                _ => Vec::new(),
            };
        }
        if path.len() == 1 {
            self.state.rel[id.0] = world[0];
        }
        self.structure_changed();
        self.state_changed();
        Ok(())
    }

    /// Collects the mass of the rigid sub-frames of `id` (the frames below it without a
    /// joint, recursively) into `id`'s inertia: total mass, common centre of mass and the
    /// tensor about it (parallel-axis terms), removing theirs (RAI's
    /// `computeCompoundInertia`). A frame without mass and without massive sub-frames gets
    /// a zero mass, as in RAI.
    ///
    /// # Errors
    /// An unknown frame.
    pub fn compute_compound_inertia(&mut self, id: FrameId) -> Result<()> {
        self.frame(id)?;
        self.ensure_kinematics();
        let own = self.state.world[id.0];
        let subs = self.rigid_sub_frames(id);
        let mut total = self.frames[id.0].inertia.clone().unwrap_or_else(zero_inertia);
        for &s in &subs {
            if let Some(m) = &self.frames[s.0].inertia {
                let rel = own.inv_mul(&self.state.world[s.0]);
                total = add_inertia(&total, m, &rel);
            }
        }
        clean_inertia(&mut total);
        let frames = self.frames_mut();
        for &s in &subs {
            frames[s.0].inertia = None;
        }
        frames[id.0].inertia = Some(total);
        Ok(())
    }

    /// Moves `id` to its centre of mass and turns it onto the principal axes of its
    /// inertia (largest moment first, as RAI's SVD orders them), so that its com is zero and
    /// its tensor diagonal; children keep their world poses. Returns the applied transform
    /// (old frame → new frame), the identity when nothing had to move. With `transform_mesh`
    /// a mesh shape is moved back so that it stays where it was.
    ///
    /// # Errors
    /// [`KinError::Invalid`] without an inertia, with a shape (other than a marker) unless
    /// `transform_mesh` and it is a mesh, or with a joint other than rigid or free.
    pub fn transform_to_diag_inertia(&mut self, id: FrameId, transform_mesh: bool) -> Result<Pose> {
        let f = self.frame(id)?;
        let invalid = |message: &str| KinError::Invalid {
            frame: f.name.clone(),
            message: format!("transformToDiagInertia: {message}"),
        };
        let Some(inertia) = f.inertia.clone() else {
            return Err(invalid("the frame has no inertia (setMass first)"));
        };
        if let Some(s) = &f.shape {
            if s.kind != ShapeKind::Marker && !(transform_mesh && s.kind == ShapeKind::Mesh) {
                return Err(invalid(
                    "the frame carries a shape that would move with it (pass True to move a mesh back)",
                ));
            }
        }
        if f.joint
            .as_ref()
            .is_some_and(|j| !matches!(j.kind, JointType::Rigid | JointType::Free))
        {
            return Err(invalid(
                "the frame has a joint (only rigid or free joints may move)",
            ));
        }
        let (t, diag) = diag_transform(&inertia);
        if t == Pose::identity() {
            return Ok(t);
        }
        self.ensure_kinematics();
        let children: Vec<usize> = (0..self.frames.len())
            .filter(|&c| self.frames[c].parent == Some(id))
            .collect();
        let child_world: Vec<Pose> = children.iter().map(|&c| self.state.world[c]).collect();
        let new_world = self.state.world[id.0] * t;
        self.set_world(id, new_world)?;
        let frames = self.frames_mut();
        if let Some(m) = frames[id.0].inertia.as_mut() {
            m.com = [0.0; 3];
            m.tensor = [[diag[0], 0.0, 0.0], [0.0, diag[1], 0.0], [0.0, 0.0, diag[2]]];
        }
        if transform_mesh {
            if let Some(Shape { mesh: Some(mesh), .. }) = frames[id.0].shape.as_mut() {
                std::sync::Arc::make_mut(mesh).transform(&t.inverse());
            }
        }
        for (&c, w) in children.iter().zip(&child_world) {
            self.state.rel[c] = new_world.inv_mul(w);
            self.sync_joint_from_rel(c);
        }
        self.state_changed();
        Ok(t)
    }

    /// The frames below `id` reached without passing a joint, not even a rigid one (RAI's
    /// rigid sub-frames).
    pub(crate) fn rigid_sub_frames(&self, id: FrameId) -> Vec<FrameId> {
        let mut out = Vec::new();
        let mut stack = vec![id];
        while let Some(p) = stack.pop() {
            for (c, f) in self.frames.iter().enumerate() {
                if f.parent == Some(p) && f.joint.as_ref().is_none_or(|j| j.kind == JointType::None) {
                    out.push(FrameId(c));
                    stack.push(FrameId(c));
                }
            }
        }
        out.sort();
        out
    }
}

/// The joint of an edge whose parent and child swap: the same type and axis, limits
/// mirrored for the coordinates that negate (hinges and prismatic joints).
fn flipped(mut j: Joint) -> Joint {
    let d = j.dim();
    let negates = matches!(
        j.kind,
        JointType::Hinge
            | JointType::HingeX
            | JointType::HingeY
            | JointType::HingeZ
            | JointType::TransX
            | JointType::TransY
            | JointType::TransZ
            | JointType::TransXY
            | JointType::Trans3
    );
    if negates && j.limits.len() >= 2 * d {
        for i in 0..d {
            let (lo, hi) = (j.limits[i], j.limits[d + i]);
            j.limits[i] = -hi;
            j.limits[d + i] = -lo;
        }
    }
    if negates {
        for v in &mut j.q0 {
            *v = -*v;
        }
    }
    j
}

fn zero_inertia() -> Inertia {
    Inertia {
        mass: 0.0,
        com: [0.0; 3],
        tensor: [[0.0; 3]; 3],
    }
}

fn mat(t: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| t[r][c])
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

/// `a` plus `b`, whose frame sits at `rel` in `a`'s: the masses add, the com is the
/// mass-weighted mean, each tensor is rotated into `a`'s axes and shifted to the new com.
pub(crate) fn add_inertia(a: &Inertia, b: &Inertia, rel: &Pose) -> Inertia {
    let mass = a.mass + b.mass;
    let com_a = Vector3::from(a.com);
    let com_b = rel * nalgebra::Point3::from(Vector3::from(b.com));
    let com_b = com_b.coords;
    let com = if mass > 0.0 {
        (a.mass * com_a + b.mass * com_b) / mass
    } else {
        com_a
    };
    let shift = |m: f64, d: Vector3<f64>| m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    let r = rel.rotation.to_rotation_matrix();
    let tb = r.matrix() * mat(&b.tensor) * r.matrix().transpose() + shift(b.mass, com_b - com);
    let ta = mat(&a.tensor) + shift(a.mass, com_a - com);
    Inertia {
        mass,
        com: com.into(),
        tensor: rows(&(ta + tb)),
    }
}

/// Rounds what RAI rounds: a com within 1e-12 of zero becomes zero, a tensor whose
/// off-diagonal entries are zero to 1e-12 becomes exactly diagonal.
fn clean_inertia(m: &mut Inertia) {
    if m.com.iter().all(|v| v.abs() < 1e-12) {
        m.com = [0.0; 3];
    }
    let off = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];
    if off.iter().all(|&(r, c)| m.tensor[r][c].abs() < 1e-12) {
        for (r, c) in off {
            m.tensor[r][c] = 0.0;
        }
    }
}

/// The transform to the com and principal axes, with the principal moments (descending,
/// the order RAI's SVD gives; the axes a proper rotation with the columns the eigenvectors).
fn diag_transform(m: &Inertia) -> (Pose, [f64; 3]) {
    let mut t = Pose::identity();
    if m.com.iter().any(|v| v.abs() > 1e-12) {
        t.translation.vector = Vector3::from(m.com);
    }
    let i = mat(&m.tensor);
    let off = [(0, 1), (0, 2), (1, 2)];
    if off
        .iter()
        .all(|&(r, c)| i[(r, c)].abs() < 1e-12 && i[(c, r)].abs() < 1e-12)
    {
        return (t, [i[(0, 0)], i[(1, 1)], i[(2, 2)]]);
    }
    let sym = 0.5 * (i + i.transpose());
    let eig = sym.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut v = Matrix3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
    // Each axis pointing along the old axis it is closest to (RAI flips to a positive
    // trace), and a right-handed frame.
    for c in 0..3 {
        let col = v.column(c).into_owned();
        let k = col.iamax();
        if col[k] < 0.0 {
            v.set_column(c, &(-col));
        }
    }
    if v.determinant() < 0.0 {
        let c2 = v.column(2).into_owned();
        v.set_column(2, &(-c2));
    }
    let rot = nalgebra::UnitQuaternion::from_matrix(&v);
    t.rotation = rot;
    (t, order.map(|k| eig.eigenvalues[k]))
}
