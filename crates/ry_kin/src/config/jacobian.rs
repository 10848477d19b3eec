//! Position and angular Jacobians of points on frames (and their time derivatives),
//! walked along the joints that move a frame.

use super::{Config, FrameId, FrameLink, Layout};
use crate::joint::JointType;
use nalgebra::{DMatrix, Vector3};

impl Config {
    /// The joint frames whose motion moves frame `id`, with their first q column: the
    /// frame itself and its ancestors that carry an active joint (or a mimic of one).
    pub(crate) fn chain(&self, id: usize) -> ChainJoints<'_> {
        match self.path(id) {
            // The precomputed path: independent loads instead of a walk up the parents.
            Some(path) => ChainJoints::Path {
                path: path.iter(),
                q_index: &self.layout.q_index,
            },
            None => ChainJoints::Walk {
                cur: self
                    .layout
                    .joint_above
                    .get(id)
                    .copied()
                    .unwrap_or(FrameLink::NONE),
                layout: &self.layout,
            },
        }
    }

    /// Adds `∂p/∂q` (3 × n, into `jp`) and optionally the angular Jacobian (into `jw`) of
    /// a world point `p` rigidly attached to frame `id`. Requires
    /// [`Config::ensure_kinematics`]. The matrices must be 3 × n and are *added to*.
    pub fn jacobian_into(
        &self,
        id: FrameId,
        p: &Vector3<f64>,
        mut jp: Option<&mut DMatrix<f64>>,
        mut jw: Option<&mut DMatrix<f64>>,
    ) {
        self.for_each_column(id, p, |c, linear, angular| {
            if let Some(jp) = jp.as_deref_mut() {
                add_column(jp, c, &linear);
            }
            if let Some(jw) = jw.as_deref_mut() {
                add_column(jw, c, &angular);
            }
        });
    }

    /// Adds `factor · dirᵀ ∂p/∂q` to `row` (length n): the Jacobian of the point's
    /// displacement along a direction, without forming the 3 × n matrix (collision
    /// features sum many of these). Requires [`Config::ensure_kinematics`].
    pub fn jacobian_dot_into(
        &self,
        id: FrameId,
        p: &Vector3<f64>,
        dir: &Vector3<f64>,
        factor: f64,
        row: &mut [f64],
    ) {
        self.for_each_column(id, p, |c, linear, _| {
            if let Some(x) = row.get_mut(c) {
                *x += factor * dir.dot(&linear);
            }
        });
    }

    /// Calls `f(column, ∂p/∂q_c, ∂ω/∂q_c)` for every joint coordinate that moves the world
    /// point `p` attached to frame `id`: the one walk over the chain behind both Jacobian
    /// forms. Axis joints (nearly every robot joint) take their world axis from a column
    /// of the parent's rotation matrix; other joints go through their local twists.
    #[inline]
    fn for_each_column(
        &self,
        id: FrameId,
        p: &Vector3<f64>,
        mut f: impl FnMut(usize, Vector3<f64>, Vector3<f64>),
    ) {
        let mut twists = Vec::new();
        for (i, col) in self.chain(id.0) {
            let fr = &self.frames[i];
            let (Some(j), Some(parent)) = (&fr.joint, fr.parent) else {
                continue;
            };
            let parent_rot = &self.state.world[parent.0].rotation;
            let r = p - self.state.world[i].translation.vector;
            // A mimic moves with its source's coordinates: T_mimic(q) = T(s_m·s_src·q).
            let scale = match j.mimic {
                Some(src) => {
                    j.scale
                        * self
                            .frames
                            .get(src.0)
                            .and_then(|s| s.joint.as_ref())
                            .map_or(1.0, |s| s.scale)
                }
                None => j.scale,
            };
            let column = |k: usize| rotation_column(parent_rot, k) * scale;
            let mut rotation = |w: Vector3<f64>| f(col, w.cross(&r), w);
            match j.kind {
                JointType::HingeX => rotation(column(0)),
                JointType::HingeY => rotation(column(1)),
                JointType::HingeZ => rotation(column(2)),
                JointType::Hinge => rotation(parent_rot * j.axis * scale),
                JointType::TransX => f(col, column(0), Vector3::zeros()),
                JointType::TransY => f(col, column(1), Vector3::zeros()),
                JointType::TransZ => f(col, column(2), Vector3::zeros()),
                _ => {
                    if j.mimic.is_some() {
                        let mut jc = j.clone();
                        jc.scale = scale;
                        jc.local_twists(&self.state.q[i], &mut twists);
                    } else {
                        j.local_twists(&self.state.q[i], &mut twists);
                    }
                    for (k, (v, w)) in twists.iter().enumerate() {
                        let (v, w) = (parent_rot * v, parent_rot * w);
                        f(col + k, v + w.cross(&r), w);
                    }
                }
            }
        }
    }

    /// Position Jacobian (3 × n) of a world point attached to a frame.
    pub fn jacobian_pos(&mut self, id: FrameId, p: &Vector3<f64>) -> DMatrix<f64> {
        self.ensure_kinematics();
        let mut jp = DMatrix::zeros(3, self.layout.n);
        self.jacobian_into(id, p, Some(&mut jp), None);
        jp
    }

    /// Angular Jacobian (3 × n) of a frame.
    pub fn jacobian_ang(&mut self, id: FrameId) -> DMatrix<f64> {
        self.ensure_kinematics();
        let mut jw = DMatrix::zeros(3, self.layout.n);
        self.jacobian_into(id, &Vector3::zeros(), None, Some(&mut jw));
        jw
    }
}

/// The joints moving a frame (see [`Config::chain`]): `(frame, first q column)`.
pub(crate) enum ChainJoints<'a> {
    /// Along a precomputed root-to-frame path.
    Path {
        path: std::slice::Iter<'a, u32>,
        q_index: &'a [Option<usize>],
    },
    /// Up the nearest-joint-above links.
    Walk { cur: FrameLink, layout: &'a Layout },
}

impl Iterator for ChainJoints<'_> {
    type Item = (usize, usize);

    #[inline]
    fn next(&mut self) -> Option<(usize, usize)> {
        match self {
            ChainJoints::Path { path, q_index } => path.by_ref().find_map(|&f| {
                let f = f as usize;
                q_index.get(f).copied().flatten().map(|col| (f, col))
            }),
            ChainJoints::Walk { cur, layout } => {
                let i = cur.get()?;
                let col = layout.q_index.get(i).copied().flatten()?;
                *cur = match layout.parent.get(i).and_then(|p| p.get()) {
                    Some(p) => layout.joint_above.get(p).copied().unwrap_or(FrameLink::NONE),
                    None => FrameLink::NONE,
                };
                Some((i, col))
            }
        }
    }
}

/// Column `k` of the rotation matrix of a unit quaternion (the image of the k-th
/// coordinate axis), in closed form: a third of the work of rotating the axis vector.
#[inline(always)]
fn rotation_column(q: &nalgebra::UnitQuaternion<f64>, k: usize) -> Vector3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    match k {
        0 => Vector3::new(
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y + w * z),
            2.0 * (x * z - w * y),
        ),
        1 => Vector3::new(
            2.0 * (x * y - w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z + w * x),
        ),
        _ => Vector3::new(
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            1.0 - 2.0 * (x * x + y * y),
        ),
    }
}

/// Adds `v` to the first three rows of column `c` (ignored past the last column).
#[inline(always)]
fn add_column(m: &mut DMatrix<f64>, c: usize, v: &Vector3<f64>) {
    if c < m.ncols() && m.nrows() >= 3 {
        let mut col = m.column_mut(c);
        col[0] += v.x;
        col[1] += v.y;
        col[2] += v.z;
    }
}
