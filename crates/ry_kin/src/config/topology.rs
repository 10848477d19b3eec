//! Editing the frame tree: adding, deleting, re-parenting and attaching frames, and
//! rebuilding the derived [`Layout`] after a change ([`Config::structure_changed`]).

use super::{Config, FkStep, Frame, FrameId, FrameLink, Layout, State, MAX_PATH_ENTRIES, NEXT_UID};
use crate::joint::{Joint, JointType};
use crate::transform::Pose;
use crate::{KinError, Result};
use ry_graph::Graph;
use std::sync::atomic::Ordering;
use std::sync::Arc;

impl Config {
    /// Appends a frame with identity relative pose (so it sits at its parent).
    ///
    /// # Errors
    /// [`KinError::InvalidArgument`] for a name `write()` could not write back (see
    /// [`crate::check_frame_name`]); a parent index past the end.
    pub fn add_frame(&mut self, name: &str, parent: Option<FrameId>) -> Result<FrameId> {
        crate::check_frame_name(name)?;
        if let Some(p) = parent {
            self.frame(p)?;
        }
        let id = self.push_frame_raw(name, parent);
        self.structure_changed();
        Ok(id)
    }

    /// Appends without rebuilding the layout (callers batch and call `structure_changed`).
    pub(crate) fn push_frame_raw(&mut self, name: &str, parent: Option<FrameId>) -> FrameId {
        let uid = NEXT_UID.fetch_add(1, Ordering::Relaxed);
        self.frames_mut().push(Frame {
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
        let mut layout = Layout {
            children: vec![Vec::new(); self.frames.len()],
            ..Layout::default()
        };
        for (i, f) in self.frames.iter().enumerate() {
            if let Some(c) = f.parent.and_then(|p| layout.children.get_mut(p.0)) {
                c.push(i);
            }
            layout.by_name.entry(f.name.clone()).or_insert(i);
            layout.by_uid.insert(f.uid, i);
        }
        layout.fk_order = fk_order(self.frames_mut(), &layout.children);
        layout.fk_steps = layout
            .fk_order
            .iter()
            .map(|&i| FkStep {
                frame: u32::try_from(i).unwrap_or(u32::MAX),
                parent: self.frames[i].parent.into(),
            })
            .collect();
        layout.parent = self.frames.iter().map(|f| f.parent.into()).collect();
        layout.mimics = (0..self.frames.len())
            .filter(|&i| self.frames[i].joint.as_ref().is_some_and(|j| j.mimic.is_some()))
            .collect();
        joint_columns(&self.frames, &mut layout);
        layout.joint_above = joint_above(&layout);
        if let Some((paths, path_start)) = root_paths(&layout) {
            layout.paths = paths;
            layout.path_start = path_start;
        }
        self.layout = Arc::new(layout);
        self.state.invalidate();
    }

    /// The root-to-frame path of frame `i` (root first), if precomputed.
    pub(super) fn path(&self, i: usize) -> Option<&[u32]> {
        let a = *self.layout.path_start.get(i)? as usize;
        let b = *self.layout.path_start.get(i + 1)? as usize;
        self.layout.paths.get(a..b)
    }

    /// Removes every frame.
    pub fn clear(&mut self) {
        self.frames_mut().clear();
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
                self.frames_mut()[i].parent = parent;
                self.state.rel[i] = match parent {
                    Some(p) => world[p.0].inv_mul(&world[i]),
                    None => world[i],
                };
                self.sync_joint_from_rel(i);
            }
        }
        self.frames_mut().remove(id.0);
        self.state.rel.remove(id.0);
        self.state.q.remove(id.0);
        self.state.world.remove(id.0);
        self.state.clean.remove(id.0);
        let fix = |f: Option<FrameId>| match f {
            Some(FrameId(k)) if k > id.0 => Some(FrameId(k - 1)),
            Some(FrameId(k)) if k == id.0 => None,
            other => other,
        };
        for f in self.frames_mut().iter_mut() {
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
        self.frames_mut()[id.0].parent = parent;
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
                self.frames_mut()[b.0].joint = Some(Joint::new(JointType::Rigid));
                self.state.q[b.0].clear();
                self.structure_changed();
            }
        }
        Ok(())
    }
}

/// Parents before children: depth first from the roots, children in ID order. A frame
/// whose parent chain loops is never reached and becomes a root, so a corrupt tree cannot
/// hang FK.
fn fk_order(frames: &mut [Frame], children: &[Vec<usize>]) -> Vec<usize> {
    let n_frames = frames.len();
    let mut visited = vec![false; n_frames];
    let mut stack: Vec<usize> = (0..n_frames)
        .rev()
        .filter(|&i| frames[i].parent.is_none())
        .collect();
    let mut order = Vec::with_capacity(n_frames);
    while let Some(i) = stack.pop() {
        if std::mem::replace(&mut visited[i], true) {
            continue;
        }
        order.push(i);
        stack.extend(children[i].iter().rev());
    }
    for (i, v) in visited.iter().enumerate() {
        if !*v {
            frames[i].parent = None;
            order.push(i);
        }
    }
    order
}

/// The joint vector layout: columns of the active non-mimic joints in ID order, slots of
/// the inactive ones, and the mimics' columns (their sources').
fn joint_columns(frames: &[Frame], layout: &mut Layout) {
    layout.q_index = vec![None; frames.len()];
    layout.inactive_index = vec![None; frames.len()];
    let (mut n, mut n_inactive) = (0, 0);
    for (i, f) in frames.iter().enumerate() {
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
    for (i, f) in frames.iter().enumerate() {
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
}

/// For each frame the nearest of itself and its ancestors with a column in q (one pass:
/// parents come before children in `fk_order`).
fn joint_above(layout: &Layout) -> Vec<FrameLink> {
    let mut above = vec![FrameLink::NONE; layout.parent.len()];
    for &i in &layout.fk_order {
        above[i] = if layout.q_index[i].is_some() {
            FrameLink::to(i)
        } else {
            layout.parent[i].get().map_or(FrameLink::NONE, |p| above[p])
        };
    }
    above
}

/// Every frame's root-to-frame path, flattened, with the start of each (n + 1 entries);
/// `None` past [`MAX_PATH_ENTRIES`] (very deep, large trees walk the parent array).
fn root_paths(layout: &Layout) -> Option<(Vec<u32>, Vec<u32>)> {
    let n_frames = layout.parent.len();
    let mut depth = vec![0_usize; n_frames];
    for &i in &layout.fk_order {
        depth[i] = layout.parent[i].get().map_or(1, |p| depth[p] + 1);
    }
    let total: usize = depth.iter().sum();
    if total > MAX_PATH_ENTRIES {
        return None;
    }
    let offset = |paths: &Vec<u32>| u32::try_from(paths.len()).unwrap_or(u32::MAX);
    let mut path_start = Vec::with_capacity(n_frames + 1);
    let mut paths = Vec::with_capacity(total);
    let mut buf = Vec::new();
    for i in 0..n_frames {
        path_start.push(offset(&paths));
        buf.clear();
        let mut cur = Some(i);
        while let Some(c) = cur.filter(|_| buf.len() <= n_frames) {
            buf.push(u32::try_from(c).unwrap_or(u32::MAX));
            cur = layout.parent.get(c).and_then(|p| p.get());
        }
        paths.extend(buf.iter().rev());
    }
    path_start.push(offset(&paths));
    Some((paths, path_start))
}
