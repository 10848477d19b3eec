//! The configuration: frames in an arena, the joint layout, and forward kinematics.
//!
//! Topology (frames with their parents, joints, shapes) is kept apart from [`State`] (the
//! relative poses, the joint coordinates and the cached world poses), so that an optimizer
//! can hold many states of one tree: the frame records and the [`Layout`] sit behind
//! `Arc`s, so a clone (KOMO's time slices) shares them and copies only the state; the
//! first edit of a shared tree copies it (`Arc::make_mut`). The joint vector q of RAI is the concatenation of the
//! coordinates of the *active, non-mimic* joint frames in frame-ID order ([`Layout`]).
//!
//! Prerequisites: world poses are computed lazily; every method that reads them through
//! `&mut self` computes them first. Methods taking `&self` that read world poses
//! (`*_cached`) require [`Config::ensure_kinematics`] to have been called after the last
//! change.
//!
//! Files: this one holds the types and lookups; `topology` edits the tree and rebuilds
//! the [`Layout`], `joints` reads and writes q, `shapes` sets names, shapes, colors,
//! contacts and masses (checked), `data_shapes` the shapes made from caller data (lines,
//! convex hulls, grids), `kinematics` computes world poses, `jacobian` the
//! Jacobians, `restructure` re-roots trees and moves inertias between frames, and `process` cleans
//! up whole configurations (`processInertias`, `processStructure`).

mod data_shapes;
mod jacobian;
mod joints;
mod kinematics;
mod process;
mod restructure;
mod shapes;
mod topology;

pub use process::{StructureOptions, SURFACE_DENSITY};
pub(crate) use restructure::add_inertia;

use crate::fast_map::FastMap;
use crate::joint::Joint;
use crate::shape::{Inertia, Shape};
use crate::transform::Pose;
use crate::{KinError, Result};
use ry_graph::Graph;

use std::sync::atomic::AtomicU64;
use std::sync::Arc;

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

/// A frame index in 4 bytes, or no frame: the entries of the dense per-frame arrays that
/// forward kinematics and the Jacobians read in their inner loops ([`Layout::parent`],
/// [`Layout::joint_above`], [`FkStep::parent`]), kept at half the size of an
/// `Option<usize>` so that more of them stay in cache.
///
/// The niche: `u32::MAX` means "none". A frame index never reaches it (2^32 frame records
/// do not fit in memory), so every index is representable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FrameLink(u32);

impl FrameLink {
    /// No frame (a root's parent; no joint above).
    pub const NONE: FrameLink = FrameLink(u32::MAX);

    /// The link to frame index `i`.
    #[inline]
    #[must_use]
    pub fn to(i: usize) -> FrameLink {
        FrameLink(u32::try_from(i).unwrap_or(u32::MAX))
    }

    /// The frame index, `None` for [`FrameLink::NONE`].
    #[inline]
    #[must_use]
    pub fn get(self) -> Option<usize> {
        (self.0 != u32::MAX).then_some(self.0 as usize)
    }

    /// Whether this links no frame.
    #[inline]
    #[must_use]
    pub fn is_none(self) -> bool {
        self.0 == u32::MAX
    }
}

impl From<Option<FrameId>> for FrameLink {
    fn from(f: Option<FrameId>) -> FrameLink {
        f.map_or(FrameLink::NONE, |f| FrameLink::to(f.0))
    }
}

/// One step of the forward-kinematics pass: a frame and its parent, all the FK loop
/// reads (8 bytes, not the large frame records).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FkStep {
    frame: u32,
    parent: FrameLink,
}

impl FkStep {
    /// The frame this step computes.
    #[inline]
    #[must_use]
    pub fn frame(self) -> usize {
        self.frame as usize
    }

    /// Its parent (`None` for a root, whose world pose is its relative pose).
    #[inline]
    #[must_use]
    pub fn parent(self) -> Option<usize> {
        self.parent.get()
    }
}

/// Derived structure: evaluation order, the joint vector layout, name lookup.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layout {
    /// Parents before children.
    pub fk_order: Vec<usize>,
    /// The frames of `fk_order` with their parents: the FK loop reads only this.
    pub fk_steps: Vec<FkStep>,
    /// Parent of each frame: the chain walks of lazy FK and of the Jacobians read this
    /// dense array instead of the large frame records.
    pub parent: Vec<FrameLink>,
    /// For each frame: the nearest of itself and its ancestors that has a column in q, so
    /// a Jacobian visits only the joints of its chain.
    pub joint_above: Vec<FrameLink>,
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
    /// Shared between clones until one of them edits the tree.
    pub(crate) frames: Arc<Vec<Frame>>,
    pub(crate) state: State,
    /// Shared between clones until one of them edits the tree.
    pub(crate) layout: Arc<Layout>,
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
        self.frames_mut()
            .get_mut(id.0)
            .ok_or_else(|| KinError::Unsupported(format!("frame index {} out of range (have {n})", id.0)))
    }

    /// The frame records for editing: copies them first if another clone shares them.
    pub(crate) fn frames_mut(&mut self) -> &mut Vec<Frame> {
        Arc::make_mut(&mut self.frames)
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

    /// An estimate of the memory one clone of this configuration takes (its own data:
    /// the frame records, the layout and meshes are shared between clones), for checks
    /// before many copies are made (KOMO holds one per time slice). It counts the state;
    /// caches (collision proxies) are not counted, so a clone takes at least this much.
    #[must_use]
    pub fn approx_clone_bytes(&self) -> usize {
        use std::mem::size_of;
        let n = self.frames.len();
        let q: usize = self.state.q.iter().map(Vec::len).sum();
        let state = n * (2 * size_of::<Pose>() + size_of::<Vec<f64>>() + 8) + 8 * q;
        size_of::<Config>() + state
    }

    /// An estimate of the memory the frame records and the layout take (shared between
    /// clones).
    #[must_use]
    pub fn approx_tree_bytes(&self) -> usize {
        use std::mem::size_of;
        let frames: usize = self
            .frames
            .iter()
            .map(|f| {
                size_of::<Frame>()
                    + f.name.len()
                    + graph_bytes(&f.attributes)
                    + f.joint.as_ref().map_or(0, |j| 8 * (j.limits.len() + j.q0.len()))
                    + f.shape.as_ref().map_or(0, |s| {
                        8 * (s.size.len() + s.color.as_ref().map_or(0, Vec::len))
                            + 24 * s.core.as_ref().map_or(0, Vec::len)
                    })
            })
            .sum();
        let n = self.frames.len();
        // Per frame: the index vectors, the children lists and both hash maps.
        let layout = n * (12 * size_of::<u32>() + 6 * size_of::<usize>() + size_of::<Vec<usize>>() + 64)
            + self.frames.iter().map(|f| f.name.len()).sum::<usize>()
            + self.layout.paths.len() * size_of::<u32>();
        frames + layout
    }

    /// Frame names in ID order.
    #[must_use]
    pub fn frame_names(&self) -> Vec<String> {
        self.frames.iter().map(|f| f.name.clone()).collect()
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

    /// A short summary line as RAI's `report`; `#proxies` counts the collision proxies of
    /// the last computation (`computeCollisions`, `getCollisions`, collision features).
    #[must_use]
    pub fn report(&self) -> String {
        let shapes = self.frames.iter().filter(|f| f.shape.is_some()).count();
        let inactive: usize = self.layout.inactive.iter().map(|&i| self.state.q[i].len()).sum();
        format!(
            "Configuration: q.N={} #frames={} #dofs={} #qInactive.N={} #shapes={} #proxies={} #forces=0 #evals=0",
            self.layout.n,
            self.frames.len(),
            self.layout.active.len(),
            inactive,
            shapes,
            self.coll.proxies.len()
        )
    }

    /// The state (relative poses and coordinates).
    #[must_use]
    pub fn state(&self) -> &State {
        &self.state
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

/// Checks the name of a new frame: `write()` must be able to write it and `addFile` to
/// read it back (see [`ry_graph::check_frame_name`]).
///
/// # Errors
/// [`KinError::InvalidArgument`] saying why.
pub fn check_frame_name(name: &str) -> Result<()> {
    ry_graph::check_frame_name(name).map_err(|message| KinError::InvalidArgument {
        frame: name.to_owned(),
        message,
    })
}

/// The approximate memory of an attribute graph (for [`Config::approx_clone_bytes`]).
fn graph_bytes(g: &Graph) -> usize {
    g.nodes
        .iter()
        .map(|n| {
            std::mem::size_of::<ry_graph::Node>()
                + n.key.len()
                + match &n.value {
                    ry_graph::Value::String(s) => s.len(),
                    ry_graph::Value::Numbers(x) => 8 * x.len(),
                    ry_graph::Value::Graph(inner) => graph_bytes(inner),
                    _ => 0,
                }
        })
        .sum()
}
