//! Forward kinematics: world poses computed lazily from relative poses, their caches,
//! and setting world or relative poses.

use super::{Config, FrameId, FrameLink, State};
use crate::transform::{canonical_sign, compose, pose_to_7, Pose};
use crate::{KinError, Result};

impl Config {
    /// Marks world poses stale (after a direct state change).
    pub fn state_changed(&mut self) {
        self.state.invalidate();
    }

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
        for step in &self.layout.fk_steps {
            let i = step.frame();
            let w = match step.parent() {
                None => rel[i],
                Some(p) if p == prev.0 => compose(&prev.1, &rel[i]),
                Some(p) => compose(&world[p], &rel[i]),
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
        let mut cur = Some(i);
        while let Some(c) = cur.filter(|&c| clean.get(c).is_some_and(|g| *g != generation)) {
            chain.push(u32::try_from(c).unwrap_or(u32::MAX));
            if chain.len() > parents.len() {
                break;
            }
            cur = parents.get(c).and_then(|p| p.get());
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
            // Only the parent's chain: a full forward kinematics per call made loading a
            // file with many `X:` poses quadratic.
            Some(p) => self.world(p)?.inv_mul(&pose),
            None => pose,
        };
        self.state.rel[id.0] = rel;
        self.sync_joint_from_rel(id.0);
        self.state.invalidate();
        Ok(())
    }

    /// [`Config::set_world`] with the parent's world pose given by a caller that knows it
    /// (the loader); `None` for a root.
    pub(crate) fn set_world_given_parent(
        &mut self,
        id: FrameId,
        pose: Pose,
        parent_world: Option<Pose>,
    ) -> Result<()> {
        self.frame(id)?;
        self.state.rel[id.0] = match parent_world {
            Some(w) => w.inv_mul(&pose),
            None => pose,
        };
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

    /// Puts back relative poses and joint coordinates exactly as [`Config::state`] gave
    /// them (one pose per frame, each frame's coordinates of the length its joint has): the
    /// bit-exact counterpart of reading a written configuration, whose text goes through
    /// a parse and a quaternion normalization.
    ///
    /// # Errors
    /// A number of poses or coordinates that does not fit the frames, or non-finite values.
    pub fn restore_state(&mut self, rel: &[Pose], q: &[Vec<f64>]) -> Result<()> {
        let n = self.frames.len();
        if rel.len() != n || q.len() != n {
            return Err(KinError::Shape {
                what: "restored state".into(),
                expected: format!("{n} poses and {n} coordinate vectors"),
                given: rel.len().min(q.len()),
            });
        }
        for (i, (qi, now)) in q.iter().zip(&self.state.q).enumerate() {
            let finite = qi.iter().all(|v| v.is_finite()) && pose_to_7(&rel[i]).iter().all(|v| v.is_finite());
            if qi.len() != now.len() || !finite {
                return Err(KinError::Invalid {
                    frame: self.frames[i].name.clone(),
                    message: format!(
                        "restored state: {} finite joint coordinates and a finite pose expected, given {} coordinates",
                        now.len(),
                        qi.len()
                    ),
                });
            }
        }
        self.state.rel = rel.to_vec();
        self.state.q = q.to_vec();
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
}

/// World poses of `frames` (top-down: each one's parent is the previous one or already
/// current) from their relative poses, marked current. The running pose stays in
/// registers: re-reading the parent's pose just stored (a 16-byte load over 8-byte
/// stores) cannot be store-forwarded and stalled every step.
fn compose_down(parents: &[FrameLink], frames: &[u32], state: &mut State) {
    let Some(&top) = frames.first() else { return };
    let (world, rel, clean) = (&mut state.world, &state.rel, &mut state.clean);
    let mut w = match parents.get(top as usize).and_then(|p| p.get()) {
        Some(p) => world[p],
        None => Pose::identity(),
    };
    for &f in frames {
        let f = f as usize;
        w = if parents[f].is_none() {
            rel[f]
        } else {
            compose(&w, &rel[f])
        };
        world[f] = w;
        clean[f] = state.generation;
    }
}
