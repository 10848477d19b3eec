//! The configuration: frames in an arena, the joint layout, and forward kinematics.
//!
//! Topology (frames with their parents, joints, shapes) is kept apart from [`State`] (the
//! relative poses, the joint coordinates and the cached world poses), so that an optimizer
//! can hold many states of one tree. The joint vector q of RAI is the concatenation of the
//! coordinates of the *active, non-mimic* joint frames in frame-ID order ([`Layout`]).
//!
//! Prerequisites: world poses are computed lazily; every method that reads them through
//! `&mut self` computes them first. Methods taking `&self` that read world poses
//! (`*_cached`) require [`Config::ensure_kinematics`] to have been called after the last
//! change.

use crate::joint::{write_axis_rotation, Joint, JointType};
use crate::shape::{Inertia, Shape};
use crate::transform::{canonical_sign, compose, pose_to_7, sin_cos, sin_cos_pair, Pose};
use crate::{KinError, Result};
use nalgebra::{DMatrix, Vector3};
use ry_graph::Graph;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A small multiply-rotate hasher for the name and uid lookups done on every Python call
/// (frame names come from the user's own files, so collision attacks are not a concern;
/// SipHash was a measurable share of `getPosition`).
#[derive(Debug, Default, Clone, Copy)]
pub struct FastHasher {
    hash: u64,
}

impl FastHasher {
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
}

impl Hasher for FastHasher {
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w));
        }
    }
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    fn finish(&self) -> u64 {
        self.hash
    }
}

/// A `HashMap` with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;
use std::sync::atomic::{AtomicU64, Ordering};

/// Source of [`Frame::uid`]: unique across all configurations of the process, so a handle
/// to a frame of one configuration never resolves to a frame of another.
static NEXT_UID: AtomicU64 = AtomicU64::new(0);

/// Most entries of the precomputed root-to-frame paths (4 MB); deeper or larger trees
/// walk the parent array instead.
pub(crate) const MAX_PATH_ENTRIES: usize = 1 << 20;

/// Index of a frame in its configuration (its RAI `ID`). Indices shift when a frame is
/// deleted; a [`Frame::uid`] never does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub usize);

/// One frame: name, parent, and what is attached to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The name (not necessarily unique; lookups return the first).
    pub name: String,
    /// A handle that stays valid across deletions of other frames.
    pub uid: u64,
    /// The parent, `None` for a root.
    pub parent: Option<FrameId>,
    /// The joint that makes the relative pose variable.
    pub joint: Option<Joint>,
    /// The shape.
    pub shape: Option<Shape>,
    /// Mass properties.
    pub inertia: Option<Inertia>,
    /// The attributes as read or set, verbatim (also the ones not interpreted).
    pub attributes: Graph,
}

/// The variable part of a configuration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct State {
    /// Relative pose of every frame in its parent (`parent_from_frame`); identity for roots
    /// is not required: a root's relative pose is its world pose.
    pub rel: Vec<Pose>,
    /// Coordinates of every frame's joint (empty without a joint; a mimic's copy of its
    /// source's coordinates).
    pub q: Vec<Vec<f64>>,
    /// Cached world poses (`world_from_frame`).
    pub(crate) world: Vec<Pose>,
    world_valid: bool,
    /// Per frame: its cached world pose is current (a subset of frames can be computed
    /// for a single pose query without a full FK pass).
    clean: Vec<u64>,
    /// The generation of `clean`: frame i is current iff `clean[i] == generation` (or
    /// `world_valid`), so invalidating is O(1).
    generation: u64,
    /// Scratch space of `Config::compute_chain` (not part of the state's value).
    chain_scratch: Scratch,
}

/// A reusable buffer that is not part of a value: it compares equal to any other.
#[derive(Debug, Clone, Default)]
struct Scratch(Vec<u32>);

impl PartialEq for Scratch {
    fn eq(&self, _: &Scratch) -> bool {
        true
    }
}

impl State {
    /// Marks the cached world poses stale.
    pub fn invalidate(&mut self) {
        self.generation += 1;
        self.world_valid = false;
    }
}

/// Derived structure: evaluation order, the joint vector layout, name lookup.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layout {
    /// Parents before children.
    pub fk_order: Vec<usize>,
    /// `(frame, parent or u32::MAX)` in FK order: the FK loop reads only this, not the
    /// (large) frame records.
    pub fk_pairs: Vec<(u32, u32)>,
    /// Parent of each frame (`u32::MAX` for roots): the chain walks of lazy FK and of the
    /// Jacobians read this dense array instead of the large frame records.
    pub parent: Vec<u32>,
    /// For each frame: the nearest of itself and its ancestors that has a column in q
    /// (`u32::MAX` if none), so a Jacobian visits only the joints of its chain.
    pub joint_above: Vec<u32>,
    /// Root-to-frame paths of all frames, flattened (`paths[path_start[i]..path_start[i+1]]`
    /// for frame i): lazy FK reads a frame's ancestors as one contiguous slice instead of
    /// chasing parent links. Empty when they would exceed 2^20 entries.
    pub paths: Vec<u32>,
    /// Start of each frame's path in `paths` (n + 1 entries).
    pub path_start: Vec<u32>,
    /// Mimic joint frames (their poses follow their sources').
    pub mimics: Vec<usize>,
    /// Children of each frame, in ID order.
    pub children: Vec<Vec<usize>>,
    /// For each frame: the first column of its joint in q (mimics: their source's column).
    pub q_index: Vec<Option<usize>>,
    /// Active non-mimic joint frames, in ID order.
    pub active: Vec<usize>,
    /// Active joint frames including mimics, in ID order (RAI's `getJoints`).
    pub active_with_mimics: Vec<usize>,
    /// Joint frames that are not active (and not mimics of active ones).
    pub inactive: Vec<usize>,
    /// Index into the inactive vector for inactive joints.
    pub inactive_index: Vec<Option<usize>>,
    /// The joint dimension n.
    pub n: usize,
    /// First frame of each name.
    pub by_name: FastMap<String, usize>,
    /// Frame index of each uid.
    pub by_uid: FastMap<u64, usize>,
}

/// A kinematic configuration (RAI's `Configuration`).
#[derive(Debug, Clone, Default)]
pub struct Config {
    pub(crate) frames: Vec<Frame>,
    pub(crate) state: State,
    pub(crate) layout: Layout,
    /// Incremented each time world poses are recomputed (keys the collision proxies).
    kin_version: u64,
    /// Incremented on every structural change and every mutable access to a frame record
    /// (shapes may have changed): keys the collision broadphase's list of shapes.
    pub(crate) topology_version: u64,
    pub(crate) coll: crate::collision::CollisionCache,
    /// Diagnostics of loading (unknown parents, ignored edits), oldest first.
    pub warnings: Vec<String>,
}

impl Config {
    /// An empty configuration.
    #[must_use]
    pub fn new() -> Config {
        Config::default()
    }

    // ------------------------------------------------------------------ structure

    /// Number of frames.
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The frame at an index.
    ///
    /// # Errors
    /// An index past the end.
    pub fn frame(&self, id: FrameId) -> Result<&Frame> {
        self.frames.get(id.0).ok_or_else(|| {
            KinError::Unsupported(format!(
                "frame index {} out of range (have {})",
                id.0,
                self.frames.len()
            ))
        })
    }

    /// Mutable access to topology fields. Call [`Config::structure_changed`] after changing
    /// `parent` or `joint`.
    ///
    /// # Errors
    /// An index past the end.
    pub fn frame_mut(&mut self, id: FrameId) -> Result<&mut Frame> {
        self.topology_version += 1;
        let n = self.frames.len();
        self.frames
            .get_mut(id.0)
            .ok_or_else(|| KinError::Unsupported(format!("frame index {} out of range (have {n})", id.0)))
    }

    /// All frames in ID order.
    #[must_use]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The derived layout.
    #[must_use]
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The first frame with this name.
    #[must_use]
    pub fn find(&self, name: &str) -> Option<FrameId> {
        self.layout.by_name.get(name).copied().map(FrameId)
    }

    /// The first frame with this name, or an error naming it.
    ///
    /// # Errors
    /// [`KinError::FrameNotFound`].
    pub fn get(&self, name: &str) -> Result<FrameId> {
        self.find(name).ok_or_else(|| KinError::FrameNotFound {
            name: name.to_string(),
        })
    }

    /// The frame with this uid.
    ///
    /// # Errors
    /// [`KinError::FrameDeleted`] when the frame is gone.
    pub fn by_uid(&self, uid: u64) -> Result<FrameId> {
        self.layout
            .by_uid
            .get(&uid)
            .copied()
            .map(FrameId)
            .ok_or(KinError::FrameDeleted { id: uid })
    }

    /// Frame names in ID order.
    #[must_use]
    pub fn frame_names(&self) -> Vec<String> {
        self.frames.iter().map(|f| f.name.clone()).collect()
    }

    /// Appends a frame with identity relative pose (so it sits at its parent).
    pub fn add_frame(&mut self, name: &str, parent: Option<FrameId>) -> FrameId {
        let id = self.push_frame_raw(name, parent);
        self.structure_changed();
        id
    }

    /// Appends without rebuilding the layout (callers batch and call `structure_changed`).
    pub(crate) fn push_frame_raw(&mut self, name: &str, parent: Option<FrameId>) -> FrameId {
        let uid = NEXT_UID.fetch_add(1, Ordering::Relaxed);
        self.frames.push(Frame {
            name: name.to_string(),
            uid,
            parent,
            joint: None,
            shape: None,
            inertia: None,
            attributes: Graph::default(),
        });
        self.state.rel.push(Pose::identity());
        self.state.q.push(Vec::new());
        self.state.world.push(Pose::identity());
        self.state.clean.push(0);
        self.state.invalidate();
        FrameId(self.frames.len() - 1)
    }

    /// Rebuilds the derived layout; call after changing parents, joints or activity.
    pub fn structure_changed(&mut self) {
        self.topology_version += 1;
        let n_frames = self.frames.len();
        let mut layout = Layout {
            children: vec![Vec::new(); n_frames],
            ..Layout::default()
        };
        for (i, f) in self.frames.iter().enumerate() {
            if let Some(p) = f.parent {
                if let Some(c) = layout.children.get_mut(p.0) {
                    c.push(i);
                }
            }
            layout.by_name.entry(f.name.clone()).or_insert(i);
            layout.by_uid.insert(f.uid, i);
        }
        // Depth-first from the roots; a frame whose parent chain loops is never reached and
        // is then treated as a root, so a corrupt tree cannot hang FK.
        let mut visited = vec![false; n_frames];
        let mut stack: Vec<usize> = Vec::new();
        for root in (0..n_frames).rev() {
            if self.frames[root].parent.is_none() {
                stack.push(root);
            }
        }
        let mut order = Vec::with_capacity(n_frames);
        while let Some(i) = stack.pop() {
            if std::mem::replace(&mut visited[i], true) {
                continue;
            }
            order.push(i);
            for &c in layout.children[i].iter().rev() {
                stack.push(c);
            }
        }
        for (i, v) in visited.iter_mut().enumerate() {
            if !*v {
                self.frames[i].parent = None;
                order.push(i);
                *v = true;
            }
        }
        layout.fk_pairs = order
            .iter()
            .map(|&i| {
                let p = self.frames[i]
                    .parent
                    .map_or(u32::MAX, |p| u32::try_from(p.0).unwrap_or(u32::MAX));
                (u32::try_from(i).unwrap_or(u32::MAX), p)
            })
            .collect();
        layout.mimics = (0..n_frames)
            .filter(|&i| self.frames[i].joint.as_ref().is_some_and(|j| j.mimic.is_some()))
            .collect();
        layout.fk_order = order;
        // Joint vector layout.
        layout.q_index = vec![None; n_frames];
        layout.inactive_index = vec![None; n_frames];
        let mut n = 0;
        let mut n_inactive = 0;
        for (i, f) in self.frames.iter().enumerate() {
            let Some(j) = &f.joint else { continue };
            if j.dim() == 0 || j.mimic.is_some() || f.parent.is_none() {
                continue;
            }
            if j.active {
                layout.q_index[i] = Some(n);
                layout.active.push(i);
                n += j.dim();
            } else {
                layout.inactive_index[i] = Some(n_inactive);
                layout.inactive.push(i);
                n_inactive += j.dim();
            }
        }
        for (i, f) in self.frames.iter().enumerate() {
            let Some(j) = &f.joint else { continue };
            if j.dim() == 0 || f.parent.is_none() {
                continue;
            }
            match j.mimic {
                Some(src) => {
                    layout.q_index[i] = layout.q_index.get(src.0).copied().flatten();
                    layout.inactive_index[i] = layout.inactive_index.get(src.0).copied().flatten();
                    if layout.q_index[i].is_some() {
                        layout.active_with_mimics.push(i);
                    }
                }
                None if j.active => layout.active_with_mimics.push(i),
                None => {}
            }
        }
        layout.n = n;
        layout.parent = self
            .frames
            .iter()
            .map(|f| {
                f.parent
                    .map_or(u32::MAX, |p| u32::try_from(p.0).unwrap_or(u32::MAX))
            })
            .collect();
        // Parents come before children in `fk_order`, so one pass fills `joint_above`.
        layout.joint_above = vec![u32::MAX; n_frames];
        for &i in &layout.fk_order {
            layout.joint_above[i] = if layout.q_index[i].is_some() {
                u32::try_from(i).unwrap_or(u32::MAX)
            } else {
                match layout.parent[i] {
                    u32::MAX => u32::MAX,
                    p => layout.joint_above[p as usize],
                }
            };
        }
        // Every frame's root-to-frame path, flattened (bounded: very deep, large trees
        // fall back to walking the parent array).
        let total: usize = {
            let mut depth = vec![0_usize; n_frames];
            for &i in &layout.fk_order {
                depth[i] = match layout.parent[i] {
                    u32::MAX => 1,
                    p => depth[p as usize] + 1,
                };
            }
            depth.iter().sum()
        };
        if total <= MAX_PATH_ENTRIES {
            layout.path_start = Vec::with_capacity(n_frames + 1);
            layout.paths = Vec::with_capacity(total);
            let mut buf = Vec::new();
            for i in 0..n_frames {
                layout
                    .path_start
                    .push(u32::try_from(layout.paths.len()).unwrap_or(u32::MAX));
                buf.clear();
                let mut cur = u32::try_from(i).unwrap_or(u32::MAX);
                while (cur as usize) < n_frames && buf.len() <= n_frames {
                    buf.push(cur);
                    cur = layout.parent[cur as usize];
                }
                layout.paths.extend(buf.iter().rev());
            }
            layout
                .path_start
                .push(u32::try_from(layout.paths.len()).unwrap_or(u32::MAX));
        }
        self.layout = layout;
        self.state.invalidate();
    }

    /// The root-to-frame path of frame `i` (root first), if precomputed.
    fn path(&self, i: usize) -> Option<&[u32]> {
        let a = *self.layout.path_start.get(i)? as usize;
        let b = *self.layout.path_start.get(i + 1)? as usize;
        self.layout.paths.get(a..b)
    }

    /// Removes every frame.
    pub fn clear(&mut self) {
        self.frames.clear();
        self.state = State::default();
        self.structure_changed();
    }

    /// Deletes one frame; its children become children of its parent, keeping their world
    /// poses. Later frames shift down by one index.
    pub fn delete_frame(&mut self, id: FrameId) -> Result<()> {
        self.frame(id)?;
        self.ensure_kinematics();
        let parent = self.frames[id.0].parent;
        let world = self.state.world.clone();
        for i in 0..self.frames.len() {
            if self.frames[i].parent == Some(id) {
                self.frames[i].parent = parent;
                self.state.rel[i] = match parent {
                    Some(p) => world[p.0].inv_mul(&world[i]),
                    None => world[i],
                };
                self.sync_joint_from_rel(i);
            }
        }
        self.frames.remove(id.0);
        self.state.rel.remove(id.0);
        self.state.q.remove(id.0);
        self.state.world.remove(id.0);
        self.state.clean.remove(id.0);
        let fix = |f: Option<FrameId>| match f {
            Some(FrameId(k)) if k > id.0 => Some(FrameId(k - 1)),
            Some(FrameId(k)) if k == id.0 => None,
            other => other,
        };
        for f in &mut self.frames {
            f.parent = fix(f.parent);
            if let Some(j) = &mut f.joint {
                if j.mimic.is_some() {
                    j.mimic = fix(j.mimic);
                }
            }
        }
        self.structure_changed();
        Ok(())
    }

    /// Re-parents a frame. With `keep_world` the world pose is kept and the relative pose
    /// recomputed; without, the relative pose is kept (a former root jumps onto the parent).
    ///
    /// # Errors
    /// A parent that is the frame itself or one of its descendants.
    pub fn set_parent(&mut self, id: FrameId, parent: Option<FrameId>, keep_world: bool) -> Result<()> {
        self.frame(id)?;
        if let Some(p) = parent {
            self.frame(p)?;
            let mut a = Some(p);
            while let Some(x) = a {
                if x == id {
                    return Err(KinError::Invalid {
                        frame: self.frames[id.0].name.clone(),
                        message: format!(
                            "cannot make '{}' its parent: that would close a loop",
                            self.frames[p.0].name
                        ),
                    });
                }
                a = self.frames[x.0].parent;
            }
        }
        self.ensure_kinematics();
        let world = self.state.world[id.0];
        let parent_world = parent.map(|p| self.state.world[p.0]);
        let was_root = self.frames[id.0].parent.is_none();
        self.frames[id.0].parent = parent;
        if keep_world {
            self.state.rel[id.0] = match parent_world {
                Some(pw) => pw.inv_mul(&world),
                None => world,
            };
            self.sync_joint_from_rel(id.0);
        } else if parent.is_none() {
            self.state.rel[id.0] = world;
        } else if was_root {
            // A root stores its world pose as `rel`, but its Q (what is kept) is the identity.
            self.state.rel[id.0] = Pose::identity();
        }
        self.structure_changed();
        Ok(())
    }

    /// Makes `b`'s link (the topmost ancestor of `b` below any joint... in RAI: the frame
    /// `b` itself after `unLink`) a rigid child of `a`, keeping its world pose.
    ///
    /// # Errors
    /// Unknown frames or a loop.
    pub fn attach(&mut self, a: FrameId, b: FrameId) -> Result<()> {
        self.set_parent(b, Some(a), true)?;
        if let Some(j) = &self.frames[b.0].joint {
            if j.dim() > 0 {
                self.frames[b.0].joint = Some(Joint::new(JointType::Rigid));
                self.state.q[b.0].clear();
                self.structure_changed();
            }
        }
        Ok(())
    }

    // ------------------------------------------------------------------ joints

    /// Sets (or removes, with `None`) the joint of a frame. The coordinates start at the
    /// joint's `q0` unless `keep_pose` asks to derive them from the current relative pose.
    ///
    /// # Errors
    /// A joint on a root frame.
    pub fn set_joint(&mut self, id: FrameId, joint: Option<Joint>, keep_pose: bool) -> Result<()> {
        self.frame(id)?;
        if let Some(j) = &joint {
            if self.frames[id.0].parent.is_none() && j.dim() > 0 {
                return Err(KinError::Invalid {
                    frame: self.frames[id.0].name.clone(),
                    message: "a joint needs a parent frame".into(),
                });
            }
        }
        let rel = self.state.rel[id.0];
        self.state.q[id.0] = match &joint {
            Some(j) if keep_pose => j.coordinates_from_pose(&rel, &j.q0),
            Some(j) => j.q0.clone(),
            None => Vec::new(),
        };
        self.frames[id.0].joint = joint;
        self.update_joint_rel(id.0);
        self.structure_changed();
        Ok(())
    }

    /// Recomputes the relative pose of a joint frame from its coordinates (mimics copy).
    pub(crate) fn update_joint_rel(&mut self, i: usize) {
        let Some(j) = &self.frames[i].joint else { return };
        if j.dim() == 0 {
            return;
        }
        if let Some(src) = j.mimic {
            if src.0 != i && src.0 < self.state.q.len() {
                let src_scale = self
                    .frames
                    .get(src.0)
                    .and_then(|f| f.joint.as_ref())
                    .map_or(1.0, |s| s.scale);
                let (qs, qi) = if src.0 < i {
                    let (a, b) = self.state.q.split_at_mut(i);
                    (&a[src.0], &mut b[0])
                } else {
                    let (a, b) = self.state.q.split_at_mut(src.0);
                    (&b[0], &mut a[i])
                };
                self.state.rel[i] = j.transform_scaled(qs, j.scale * src_scale);
                qi.clone_from(qs);
            }
        } else {
            self.state.rel[i] = j.transform(&self.state.q[i]);
        }
        self.state.invalidate();
    }

    /// After the relative pose of a frame was set directly: re-derive its joint
    /// coordinates (RAI keeps the pose as set until the next joint-state change).
    pub(crate) fn sync_joint_from_rel(&mut self, i: usize) {
        if let Some(j) = &self.frames[i].joint {
            if j.dim() > 0 && j.mimic.is_none() {
                self.state.q[i] = j.coordinates_from_pose(&self.state.rel[i], &self.state.q[i]);
            }
        }
    }

    fn update_mimics(&mut self) {
        for k in 0..self.layout.mimics.len() {
            let i = self.layout.mimics[k];
            self.update_joint_rel(i);
        }
    }

    /// The joint dimension n.
    #[must_use]
    pub fn joint_dim(&self) -> usize {
        self.layout.n
    }

    /// The joint vector q.
    #[must_use]
    pub fn joint_state(&self) -> Vec<f64> {
        let mut q = Vec::with_capacity(self.layout.n);
        for &i in &self.layout.active {
            q.extend_from_slice(&self.state.q[i]);
        }
        q
    }

    /// Sets the joint vector q.
    ///
    /// # Errors
    /// Wrong length, or a non-finite entry.
    pub fn set_joint_state(&mut self, q: &[f64]) -> Result<()> {
        check_vector("joint state", q, self.layout.n)?;
        let mut k = 0;
        // `active` holds no mimics, so each relative pose is the joint's own transform
        // (the general `update_joint_rel` also handles mimics; those follow below). Axis
        // hinges go through `sin_cos_pair` two at a time: their sin/cos dominate here.
        let mut pending: Option<(usize, usize, f64)> = None;
        for &i in &self.layout.active {
            let qi = &mut self.state.q[i];
            let d = qi.len();
            // 1-dof joints by plain assignment (copy_from_slice calls memcpy).
            match (qi.as_mut_slice(), q.get(k..k + d)) {
                ([x], Some([v])) => *x = *v,
                (qi, Some(src)) => qi.copy_from_slice(src),
                (_, None) => {}
            }
            k += d;
            let Some(j) = &self.frames[i].joint else { continue };
            match j.coordinate_hinge_axis() {
                Some(axis) => {
                    let half = 0.5 * self.state.q[i].first().copied().unwrap_or(0.0) * j.scale;
                    match pending.take() {
                        None => pending = Some((i, axis, half)),
                        Some((i0, axis0, half0)) => {
                            let [(s0, c0), (s1, c1)] = sin_cos_pair(half0, half);
                            write_axis_rotation(&mut self.state.rel[i0], axis0, s0, c0);
                            write_axis_rotation(&mut self.state.rel[i], axis, s1, c1);
                        }
                    }
                }
                None => self.state.rel[i] = j.transform(&self.state.q[i]),
            }
        }
        if let Some((i0, axis0, half0)) = pending {
            let (s0, c0) = sin_cos(half0);
            write_axis_rotation(&mut self.state.rel[i0], axis0, s0, c0);
        }
        // Only mimics of active joints can have changed.
        for k in 0..self.layout.mimics.len() {
            let i = self.layout.mimics[k];
            if self.layout.q_index.get(i).is_some_and(Option::is_some) {
                self.update_joint_rel(i);
            }
        }
        self.state.invalidate();
        Ok(())
    }

    /// Sets the coordinates of the listed joint frames (active or not), in list order.
    ///
    /// # Errors
    /// A listed frame without a joint, or a wrong total length.
    pub fn set_joint_state_of(&mut self, q: &[f64], joints: &[FrameId]) -> Result<()> {
        let mut total = 0;
        for &id in joints {
            let f = self.frame(id)?;
            match &f.joint {
                Some(j) if j.dim() > 0 => total += j.dim(),
                _ => {
                    return Err(KinError::Invalid {
                        frame: f.name.clone(),
                        message: "is not a joint".into(),
                    });
                }
            }
        }
        check_vector("joint state", q, total)?;
        let mut k = 0;
        for &id in joints {
            let i = match self.frames[id.0].joint.as_ref().and_then(|j| j.mimic) {
                Some(src) => src.0,
                None => id.0,
            };
            let d = self.state.q[i].len();
            self.state.q[i].copy_from_slice(&q[k..k + d]);
            k += d;
            self.update_joint_rel(i);
        }
        self.update_mimics();
        Ok(())
    }

    /// Joint names as RAI's `getJointNames`: active joints including mimics, multi-dof
    /// joints expanded to `name:0`, `name:1`, ...
    #[must_use]
    pub fn joint_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for &i in &self.layout.active_with_mimics {
            let f = &self.frames[i];
            let d = f.joint.as_ref().map_or(0, Joint::dim);
            if d == 1 {
                names.push(f.name.clone());
            } else {
                names.extend((0..d).map(|k| format!("{}:{k}", f.name)));
            }
        }
        names
    }

    /// Lower and upper limits of q (`lo = 0, hi = −1` where a joint has none).
    #[must_use]
    pub fn joint_limits(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = Vec::with_capacity(self.layout.n);
        let mut hi = Vec::with_capacity(self.layout.n);
        for &i in &self.layout.active {
            if let Some(j) = &self.frames[i].joint {
                for k in 0..j.dim() {
                    let (l, h) = j.limit(k).unwrap_or((0.0, -1.0));
                    lo.push(l);
                    hi.push(h);
                }
            }
        }
        (lo, hi)
    }

    /// Redefines the active joints: exactly the listed ones, or with `not_those` all but
    /// the listed ones.
    ///
    /// # Errors
    /// A listed name that is not a frame.
    pub fn select_joints(&mut self, names: &[String], not_those: bool) -> Result<()> {
        let mut listed = vec![false; self.frames.len()];
        for n in names {
            listed[self.get(n)?.0] = true;
        }
        for (i, f) in self.frames.iter_mut().enumerate() {
            if let Some(j) = &mut f.joint {
                j.active = listed[i] != not_those;
            }
        }
        self.structure_changed();
        Ok(())
    }

    // ------------------------------------------------------------------ poses

    /// Computes the world poses if anything changed since the last computation.
    pub fn ensure_kinematics(&mut self) {
        if self.state.world_valid {
            return;
        }
        self.kin_version += 1;
        let world = &mut self.state.world;
        let rel = &self.state.rel;
        // In depth-first order a frame's parent is usually the frame just computed: take
        // it from the local instead of re-reading the store just issued (a 16-byte load
        // over two 8-byte stores cannot be forwarded and stalls each step).
        let mut prev = (usize::MAX, Pose::identity());
        for &(i, p) in &self.layout.fk_pairs {
            let (i, p) = (i as usize, p as usize);
            let w = if p == u32::MAX as usize {
                rel[i]
            } else if p == prev.0 {
                compose(&prev.1, &rel[i])
            } else {
                compose(&world[p], &rel[i])
            };
            world[i] = w;
            prev = (i, w);
        }
        self.state.world_valid = true;
    }

    /// World pose of a frame.
    ///
    /// # Errors
    /// An index out of range.
    pub fn world(&mut self, id: FrameId) -> Result<Pose> {
        self.frame(id)?;
        if !self.state.world_valid {
            self.compute_chain(id.0);
        }
        Ok(self.state.world[id.0])
    }

    /// Makes the world poses of these frames and their ancestors current (all of them when
    /// the list is empty). Cheaper than [`Config::ensure_kinematics`] for a few frames.
    pub fn ensure_frames(&mut self, frames: &[FrameId]) {
        if self.state.world_valid {
            return;
        }
        if frames.is_empty() {
            self.ensure_kinematics();
            return;
        }
        for f in frames {
            if f.0 < self.frames.len() {
                self.compute_chain(f.0);
            }
        }
    }

    /// Computes the world poses of a frame and its stale ancestors only (a pose query
    /// after a state change needs one chain, not the whole tree).
    fn compute_chain(&mut self, i: usize) {
        let (Some(&a), Some(&b)) = (self.layout.path_start.get(i), self.layout.path_start.get(i + 1)) else {
            return self.compute_chain_by_walking(i);
        };
        // Along the precomputed root-to-frame path: the first stale frame is found with
        // independent loads (clean frames have clean ancestors), then composed down.
        let Some(path) = self.layout.paths.get(a as usize..b as usize) else {
            return;
        };
        let generation = self.state.generation;
        let clean = &self.state.clean;
        let Some(first) = path
            .iter()
            .position(|&f| clean.get(f as usize).is_some_and(|g| *g != generation))
        else {
            return;
        };
        compose_down(&self.layout.parent, &path[first..], &mut self.state);
    }

    /// [`Config::compute_chain`] without a precomputed path (very large, deep trees): the
    /// stale frames are collected walking up the parents into a scratch buffer kept in
    /// the state (no allocation per query).
    fn compute_chain_by_walking(&mut self, i: usize) {
        let mut chain = std::mem::take(&mut self.state.chain_scratch.0);
        chain.clear();
        let parents = &self.layout.parent;
        let clean = &self.state.clean;
        let generation = self.state.generation;
        let mut cur = u32::try_from(i).unwrap_or(u32::MAX);
        while (cur as usize) < parents.len() && clean.get(cur as usize).is_some_and(|g| *g != generation) {
            chain.push(cur);
            if chain.len() > parents.len() {
                break;
            }
            cur = parents[cur as usize];
        }
        chain.reverse();
        compose_down(parents, &chain, &mut self.state);
        self.state.chain_scratch.0 = chain;
    }

    /// World pose from the cache. Requires [`Config::ensure_kinematics`] after the last
    /// change; an index out of range gives the identity.
    #[must_use]
    pub fn world_cached(&self, id: FrameId) -> Pose {
        debug_assert!(
            self.state.world_valid
                || self
                    .state
                    .clean
                    .get(id.0)
                    .is_none_or(|g| *g == self.state.generation),
            "world pose read before ensure_kinematics / ensure_frames"
        );
        self.state.world.get(id.0).copied().unwrap_or_else(Pose::identity)
    }

    /// All cached world poses (see [`Config::world_cached`]).
    #[must_use]
    pub fn world_poses_cached(&self) -> &[Pose] {
        &self.state.world
    }

    /// Relative pose (identity for roots, as RAI reports it).
    ///
    /// # Errors
    /// An index out of range.
    pub fn rel(&self, id: FrameId) -> Result<Pose> {
        let f = self.frame(id)?;
        Ok(if f.parent.is_some() {
            self.state.rel[id.0]
        } else {
            Pose::identity()
        })
    }

    /// Sets the world pose; the relative pose is recomputed, descendants move along.
    ///
    /// # Errors
    /// An index out of range.
    pub fn set_world(&mut self, id: FrameId, pose: Pose) -> Result<()> {
        self.frame(id)?;
        let rel = match self.frames[id.0].parent {
            Some(p) => {
                self.ensure_kinematics();
                self.state.world[p.0].inv_mul(&pose)
            }
            None => pose,
        };
        self.state.rel[id.0] = rel;
        self.sync_joint_from_rel(id.0);
        self.state.invalidate();
        Ok(())
    }

    /// Sets the relative pose.
    ///
    /// # Errors
    /// A root frame (RAI: "you cannot set relative position for a frame without parent").
    pub fn set_rel(&mut self, id: FrameId, pose: Pose) -> Result<()> {
        let f = self.frame(id)?;
        if f.parent.is_none() {
            return Err(KinError::Invalid {
                frame: f.name.clone(),
                message: "you cannot set a relative pose for a frame without parent".into(),
            });
        }
        self.state.rel[id.0] = pose;
        self.sync_joint_from_rel(id.0);
        self.state.invalidate();
        Ok(())
    }

    /// World poses of all frames as `N × 7` rows, quaternion sign canonical.
    #[must_use]
    pub fn frame_state(&mut self) -> Vec<[f64; 7]> {
        self.ensure_kinematics();
        self.state
            .world
            .iter()
            .map(|p| {
                let mut v = pose_to_7(p);
                let q = canonical_sign([v[3], v[4], v[5], v[6]]);
                v[3..].copy_from_slice(&q);
                v
            })
            .collect()
    }

    /// Sets world poses (all frames, or the listed ones in that order); relative poses and
    /// joint coordinates are re-derived.
    ///
    /// # Errors
    /// Wrong number of rows or non-finite values.
    pub fn set_frame_state(&mut self, poses: &[Pose], frames: &[FrameId]) -> Result<()> {
        let targets: Vec<usize> = if frames.is_empty() {
            (0..self.frames.len()).collect()
        } else {
            frames.iter().map(|f| f.0).collect()
        };
        if poses.len() != targets.len() {
            return Err(KinError::Shape {
                what: "frame state".into(),
                expected: format!("{} rows of 7", targets.len()),
                given: poses.len(),
            });
        }
        self.ensure_kinematics();
        let mut world = self.state.world.clone();
        for (k, &i) in targets.iter().enumerate() {
            self.frame(FrameId(i))?;
            world[i] = poses[k];
        }
        for i in 0..self.frames.len() {
            self.state.rel[i] = match self.frames[i].parent {
                Some(p) => world[p.0].inv_mul(&world[i]),
                None => world[i],
            };
            self.sync_joint_from_rel(i);
        }
        self.state.world = world;
        // New world poses without an FK pass: proxies keyed by the version are stale.
        self.kin_version += 1;
        Ok(())
    }

    // ------------------------------------------------------------------ Jacobians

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
                cur: self.layout.joint_above.get(id).copied().unwrap_or(u32::MAX),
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

    /// Joint coordinates of one frame's joint.
    #[must_use]
    pub fn frame_joint_state(&self, id: FrameId) -> Vec<f64> {
        self.state.q.get(id.0).cloned().unwrap_or_default()
    }

    /// The version of the current world poses; changes whenever they are recomputed.
    #[must_use]
    pub fn kin_version(&self) -> u64 {
        self.kin_version
    }

    /// A short summary line as RAI's `report`.
    #[must_use]
    pub fn report(&self) -> String {
        let shapes = self.frames.iter().filter(|f| f.shape.is_some()).count();
        let inactive: usize = self.layout.inactive.iter().map(|&i| self.state.q[i].len()).sum();
        format!(
            "Configuration: q.N={} #frames={} #dofs={} #qInactive.N={} #shapes={} #proxies=0 #forces=0 #evals=0",
            self.layout.n,
            self.frames.len(),
            self.layout.active.len(),
            inactive,
            shapes
        )
    }

    /// The state (relative poses and coordinates).
    #[must_use]
    pub fn state(&self) -> &State {
        &self.state
    }
}

/// World poses of `frames` (top-down: each one's parent is the previous one or already
/// current) from their relative poses, marked current. The running pose stays in
/// registers: re-reading the parent's pose just stored (a 16-byte load over 8-byte
/// stores) cannot be store-forwarded and stalled every step.
fn compose_down(parents: &[u32], frames: &[u32], state: &mut State) {
    let Some(&top) = frames.first() else { return };
    let (world, rel, clean) = (&mut state.world, &state.rel, &mut state.clean);
    let mut w = match parents.get(top as usize) {
        Some(&p) if p != u32::MAX => world[p as usize],
        _ => Pose::identity(),
    };
    for &f in frames {
        let f = f as usize;
        w = if parents[f] == u32::MAX {
            rel[f]
        } else {
            compose(&w, &rel[f])
        };
        world[f] = w;
        clean[f] = state.generation;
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
    Walk { cur: u32, layout: &'a Layout },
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
                let i = *cur as usize;
                let col = layout.q_index.get(i).copied().flatten()?;
                *cur = match layout.parent.get(i) {
                    Some(&p) if p != u32::MAX => {
                        layout.joint_above.get(p as usize).copied().unwrap_or(u32::MAX)
                    }
                    _ => u32::MAX,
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

/// Checks a vector's length and finiteness.
///
/// # Errors
/// [`KinError::Shape`] or [`KinError::NotFinite`].
pub fn check_vector(what: &str, v: &[f64], expected: usize) -> Result<()> {
    if v.len() != expected {
        return Err(KinError::Shape {
            what: what.into(),
            expected: format!("{expected} values"),
            given: v.len(),
        });
    }
    if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(KinError::NotFinite {
            what: what.into(),
            index,
            value,
        });
    }
    Ok(())
}
