//! Broadphase: candidate pairs whose bounding boxes come within a margin of each other.
//!
//! Sort-and-sweep along one axis. Entries stay sorted by their box minimum between
//! updates, so after a small motion the adaptive sort does O(n) work, and the sweep costs
//! O(n + pairs overlapping along the sweep axis). When at most a quarter of the boxes
//! moved since the last query (a robot among resting objects), the pairs among resting
//! boxes are kept and only the moved boxes are swept, against each other and (a two-list
//! sweep) against the resting ones: O(n + pairs involving a moved box). The axis is the
//! one along which the box centres spread most, chosen when entries are added. Nothing is
//! allocated per query once the buffers have grown to their working size.

use crate::collider::Collider;
use crate::error::GeoError;
use nalgebra::{Isometry3, Point3, Vector3};

/// A box as the sweep reads it (`group` u32::MAX: none), 64 bytes.
#[derive(Debug, Clone, Copy)]
struct Packed {
    min: [f64; 3],
    max: [f64; 3],
    id: usize,
    group: u32,
    /// Its entry.
    slot: u32,
}

#[derive(Debug, Clone)]
struct Entry {
    id: usize,
    group: Option<u32>,
    /// The core's local box as centre and half extents, and the radius added after rotation.
    center: Point3<f64>,
    half: Vector3<f64>,
    radius: f64,
    min: [f64; 3],
    max: [f64; 3],
    /// The pose and inflation the box was last fitted to.
    fitted: Option<(Isometry3<f64>, f64)>,
    /// Refitted to a new pose since the last sweep.
    moved: bool,
}

impl Entry {
    fn fit(&mut self, pose: &Isometry3<f64>, inflate: f64) {
        // Static objects keep their box: refitting is the sweep's largest cost otherwise.
        if self.fitted.as_ref() == Some(&(*pose, inflate)) {
            return;
        }
        self.fitted = Some((*pose, inflate));
        self.moved = true;
        let rot = pose.rotation.to_rotation_matrix();
        let abs = rot.matrix().abs();
        let c = pose * self.center;
        // Rotated box extents plus the radius: exact for spheres and capsules.
        let h = abs * self.half + Vector3::repeat(self.radius + inflate);
        for k in 0..3 {
            self.min[k] = c[k] - h[k];
            self.max[k] = c[k] + h[k];
        }
    }
}

/// Candidate collision pairs from world-space bounding boxes.
///
/// # Behavior
/// Each entry's box is the exact box of the rotated core box plus the radius, grown by
/// `margin / 2` on every side; two entries are a candidate pair when their grown boxes
/// overlap (touching counts). So every pair whose [`crate::pair_distance`] is below
/// `margin` is reported. Entries pushed with the same `group` are never paired (e.g. shapes
/// on one rigid link). Pairs are `(id_a, id_b)` with `id_a < id_b` (ids as given at push;
/// two entries with the same id are never paired), in an order that depends only on the
/// sequence of calls (deterministic).
///
/// # Example
/// ```
/// use nalgebra::Isometry3;
/// use ry_geo::{Broadphase, Collider, ShapeKind};
/// let ball = Collider::new(ShapeKind::Sphere, &[0.1], None)?;
/// let mut bp = Broadphase::new(0.0);
/// bp.push(7, &ball, &Isometry3::translation(0.0, 0.0, 0.0), None);
/// bp.push(3, &ball, &Isometry3::translation(0.15, 0.0, 0.0), None);
/// bp.push(5, &ball, &Isometry3::translation(1.0, 0.0, 0.0), None);
/// assert_eq!(bp.candidate_pairs(), &[(3, 7)]);
/// bp.set_pose(2, &Isometry3::translation(0.3, 0.0, 0.0))?;
/// let mut pairs = bp.candidate_pairs().to_vec();
/// pairs.sort();
/// assert_eq!(pairs, vec![(3, 5), (3, 7)]);
/// # Ok::<(), ry_geo::GeoError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Broadphase {
    margin: f64,
    axis: usize,
    axis_stale: bool,
    entries: Vec<Entry>,
    /// Entry indices sorted by `min[axis]`.
    order: Vec<u32>,
    pairs: Vec<(usize, usize)>,
    /// The slots of `pairs` (same order).
    pair_slots: Vec<(u32, u32)>,
    /// Whether `pairs` belong to the current entries, axis and margin (the incremental
    /// sweep may then keep the pairs of entries that did not move).
    pairs_valid: bool,
    /// The boxes in sweep order (reused buffers: all, resting, moved).
    packed: Vec<Packed>,
    resting: Vec<Packed>,
    moving: Vec<Packed>,
}

impl Broadphase {
    /// An empty broadphase. `margin` (metres, clamped to ≥ 0) is the distance below which
    /// pairs are reported.
    #[must_use]
    pub fn new(margin: f64) -> Self {
        Self {
            margin: if margin.is_finite() { margin.max(0.0) } else { 0.0 },
            axis: 0,
            axis_stale: false,
            entries: Vec::new(),
            order: Vec::new(),
            pairs: Vec::new(),
            pair_slots: Vec::new(),
            pairs_valid: false,
            packed: Vec::new(),
            resting: Vec::new(),
            moving: Vec::new(),
        }
    }

    /// A broadphase over `(id, collider, world pose)` items, without groups.
    #[must_use]
    pub fn from_colliders<'a>(
        items: impl IntoIterator<Item = (usize, &'a Collider, Isometry3<f64>)>,
        margin: f64,
    ) -> Self {
        let mut bp = Self::new(margin);
        for (id, collider, pose) in items {
            bp.push(id, collider, &pose, None);
        }
        bp
    }

    /// Adds an entry and returns its slot (0, 1, … in push order) for [`Broadphase::set_pose`].
    pub fn push(
        &mut self,
        id: usize,
        collider: &Collider,
        pose: &Isometry3<f64>,
        group: Option<u32>,
    ) -> usize {
        let (lo, hi) = collider.core_aabb();
        let mut entry = Entry {
            id,
            group,
            center: nalgebra::center(&lo, &hi),
            half: (hi - lo) / 2.0,
            radius: collider.radius(),
            min: [0.0; 3],
            max: [0.0; 3],
            fitted: None,
            moved: true,
        };
        entry.fit(pose, self.margin / 2.0);
        let slot = self.entries.len();
        self.entries.push(entry);
        self.order.push(u32::try_from(slot).unwrap_or(u32::MAX));
        self.axis_stale = true;
        slot
    }

    /// Moves the entry in `slot` to a new world pose (its box is re-fitted, not rebuilt).
    ///
    /// # Errors
    /// [`GeoError::UnknownSlot`] if `slot` was never returned by [`Broadphase::push`].
    pub fn set_pose(&mut self, slot: usize, pose: &Isometry3<f64>) -> Result<(), GeoError> {
        let len = self.entries.len();
        let inflate = self.margin / 2.0;
        let entry = self
            .entries
            .get_mut(slot)
            .ok_or(GeoError::UnknownSlot { slot, len })?;
        entry.fit(pose, inflate);
        Ok(())
    }

    /// Re-fits every entry to the pose returned by `pose_of(slot, id)`.
    pub fn update_poses(&mut self, mut pose_of: impl FnMut(usize, usize) -> Isometry3<f64>) {
        let inflate = self.margin / 2.0;
        for (slot, entry) in self.entries.iter_mut().enumerate() {
            entry.fit(&pose_of(slot, entry.id), inflate);
        }
    }

    /// The number of entries.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether there are no entries.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The margin given at construction.
    #[must_use]
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The grown world box `(min, max)` of the entry in `slot` (including `margin / 2`).
    #[must_use]
    pub fn world_aabb(&self, slot: usize) -> Option<(Point3<f64>, Point3<f64>)> {
        self.entries
            .get(slot)
            .map(|e| (Point3::from(e.min), Point3::from(e.max)))
    }

    /// The candidate pairs at the current poses; see the type docs for the contract.
    pub fn candidate_pairs(&mut self) -> &[(usize, usize)] {
        if self.axis_stale {
            self.choose_axis();
            self.pairs_valid = false;
        }
        let axis = self.axis;
        let moved = self.entries.iter().filter(|e| e.moved).count();
        // Few moved boxes (a robot among resting objects): keep the pairs among the resting
        // ones and sweep only the moved boxes against everything. Otherwise a full sweep.
        if self.pairs_valid && 4 * moved <= self.entries.len() {
            self.sweep_moved(axis);
        } else {
            self.sweep_all(axis);
        }
        for e in &mut self.entries {
            e.moved = false;
        }
        self.pairs_valid = true;
        &self.pairs
    }

    fn pack(e: &Entry, slot: u32) -> Packed {
        Packed {
            min: e.min,
            max: e.max,
            id: e.id,
            group: e.group.unwrap_or(u32::MAX),
            slot,
        }
    }

    /// Sorts all boxes and sweeps them against each other.
    fn sweep_all(&mut self, axis: usize) {
        let entries = &self.entries;
        // Pack the boxes in the last sweep order (nearly sorted after small motions), then
        // sort the packed copies themselves: the adaptive stable sort is linear on sorted
        // runs, and moving 64-byte records beats chasing entry indices when a box jumps
        // across many others. The sweep then streams through contiguous memory.
        self.packed.clear();
        self.packed.extend(
            self.order
                .iter()
                .filter_map(|&i| entries.get(i as usize).map(|e| Self::pack(e, i))),
        );
        self.packed.sort_by(|a, b| a.min[axis].total_cmp(&b.min[axis]));
        for (o, p) in self.order.iter_mut().zip(&self.packed) {
            *o = p.slot;
        }
        self.pairs.clear();
        self.pair_slots.clear();
        let packed = &self.packed;
        for (k, a) in packed.iter().enumerate() {
            let amax = a.max[axis];
            for b in packed.get(k + 1..).unwrap_or_default() {
                if b.min[axis] > amax {
                    break;
                }
                push_if_overlapping(a, b, &mut self.pairs, &mut self.pair_slots);
            }
        }
    }

    /// Keeps the last pairs whose boxes both rested, and sweeps the moved boxes against
    /// the resting ones (a two-list sweep) and against each other.
    fn sweep_moved(&mut self, axis: usize) {
        let entries = &self.entries;
        let is_moved = |slot: u32| entries.get(slot as usize).is_none_or(|e| e.moved);
        let mut keep = 0;
        for k in 0..self.pairs.len() {
            let (sa, sb) = self.pair_slots[k];
            if !is_moved(sa) && !is_moved(sb) {
                self.pairs[keep] = self.pairs[k];
                self.pair_slots[keep] = self.pair_slots[k];
                keep += 1;
            }
        }
        self.pairs.truncate(keep);
        self.pair_slots.truncate(keep);
        // The resting boxes keep their relative order (their boxes did not change), so the
        // last order restricted to them is sorted; only the moved ones need sorting.
        self.resting.clear();
        self.moving.clear();
        for &i in &self.order {
            if let Some(e) = entries.get(i as usize) {
                if e.moved {
                    self.moving.push(Self::pack(e, i));
                } else {
                    self.resting.push(Self::pack(e, i));
                }
            }
        }
        self.moving.sort_by(|a, b| a.min[axis].total_cmp(&b.min[axis]));
        let (rest, mov) = (&self.resting, &self.moving);
        // Moved × moved.
        for (k, a) in mov.iter().enumerate() {
            for b in mov.get(k + 1..).unwrap_or_default() {
                if b.min[axis] > a.max[axis] {
                    break;
                }
                push_if_overlapping(a, b, &mut self.pairs, &mut self.pair_slots);
            }
        }
        // Moved × resting: walk both sorted lists; the box that starts first is swept
        // against the boxes of the other list that start within it, so each overlapping
        // pair is met exactly once.
        let (mut i, mut j) = (0, 0);
        while i < mov.len() && j < rest.len() {
            if mov[i].min[axis] <= rest[j].min[axis] {
                let a = &mov[i];
                for b in &rest[j..] {
                    if b.min[axis] > a.max[axis] {
                        break;
                    }
                    push_if_overlapping(a, b, &mut self.pairs, &mut self.pair_slots);
                }
                i += 1;
            } else {
                let b = &rest[j];
                for a in &mov[i..] {
                    if a.min[axis] > b.max[axis] {
                        break;
                    }
                    push_if_overlapping(a, b, &mut self.pairs, &mut self.pair_slots);
                }
                j += 1;
            }
        }
        // The new order: the two sorted lists merged (stable: resting first on ties).
        self.order.clear();
        let (mut i, mut j) = (0, 0);
        while i < mov.len() || j < rest.len() {
            let take_rest = j < rest.len() && (i >= mov.len() || rest[j].min[axis] <= mov[i].min[axis]);
            if take_rest {
                self.order.push(rest[j].slot);
                j += 1;
            } else {
                self.order.push(mov[i].slot);
                i += 1;
            }
        }
    }

    fn choose_axis(&mut self) {
        let n = self.entries.len().max(1) as f64;
        let mut mean = [0.0; 3];
        let mut square = [0.0; 3];
        for e in &self.entries {
            for k in 0..3 {
                let c = 0.5 * (e.min[k] + e.max[k]);
                if c.is_finite() {
                    mean[k] += c / n;
                    square[k] += c * c / n;
                }
            }
        }
        let spread = |k: usize| square[k] - mean[k] * mean[k];
        let axis = (0..3).fold(0, |best, k| if spread(k) > spread(best) { k } else { best });
        self.axis = axis;
        // A full (adaptive, stable) sort: new entries may be far from their sorted place.
        let entries = &self.entries;
        let key = |i: u32| entries.get(i as usize).map_or(f64::NEG_INFINITY, |e| e.min[axis]);
        self.order.sort_by(|&i, &j| key(i).total_cmp(&key(j)));
        self.axis_stale = false;
    }
}

/// Records `(a, b)` if their boxes overlap and they may pair (not the same id or group).
#[inline]
fn push_if_overlapping(a: &Packed, b: &Packed, pairs: &mut Vec<(usize, usize)>, slots: &mut Vec<(u32, u32)>) {
    if a.id == b.id || (a.group != u32::MAX && a.group == b.group) {
        return;
    }
    let overlap = a.min[0] <= b.max[0]
        && b.min[0] <= a.max[0]
        && a.min[1] <= b.max[1]
        && b.min[1] <= a.max[1]
        && a.min[2] <= b.max[2]
        && b.min[2] <= a.max[2];
    if overlap {
        pairs.push(if a.id < b.id { (a.id, b.id) } else { (b.id, a.id) });
        slots.push((a.slot, b.slot));
    }
}
