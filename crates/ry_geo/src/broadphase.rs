//! Broadphase: candidate pairs whose bounding boxes come within a margin of each other.
//!
//! Sort-and-sweep along one axis. Entries stay sorted by their box minimum between
//! updates, so after a small motion the insertion sort does O(n) work, and the sweep costs
//! O(n + pairs overlapping along the sweep axis). The axis is the one along which the box
//! centres spread most, chosen when entries are added. Nothing is allocated per query once
//! the pair buffer has grown to its working size.

use crate::collider::Collider;
use crate::error::GeoError;
use nalgebra::{Isometry3, Point3, Vector3};

/// A box as the sweep reads it (`group` u64::MAX: none).
#[derive(Debug, Clone, Copy)]
struct Packed {
    min: [f64; 3],
    max: [f64; 3],
    id: usize,
    group: u64,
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
}

impl Entry {
    fn fit(&mut self, pose: &Isometry3<f64>, inflate: f64) {
        // Static objects keep their box: refitting is the sweep's largest cost otherwise.
        if self.fitted.as_ref() == Some(&(*pose, inflate)) {
            return;
        }
        self.fitted = Some((*pose, inflate));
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
/// two entries with the same id are never paired), in a deterministic order.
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
    /// The boxes in sweep order (reused buffer).
    packed: Vec<Packed>,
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
            packed: Vec::new(),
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
        }
        let axis = self.axis;
        let entries = &self.entries;
        let key = |i: u32| entries.get(i as usize).map_or(f64::NEG_INFINITY, |e| e.min[axis]);
        insertion_sort_by_key(&mut self.order, key);

        self.pairs.clear();
        // The sweep reads the boxes in sorted order: pack them contiguously first so the
        // inner loop streams through memory instead of jumping through `entries`.
        self.packed.clear();
        self.packed.extend(self.order.iter().filter_map(|&i| entries.get(i as usize)).map(|e| Packed {
            min: e.min,
            max: e.max,
            id: e.id,
            group: e.group.map_or(u64::MAX, u64::from),
        }));
        let packed = &self.packed;
        for (k, a) in packed.iter().enumerate() {
            let amax = a.max[axis];
            for b in packed.get(k + 1..).unwrap_or_default() {
                if b.min[axis] > amax {
                    break;
                }
                if a.id == b.id || (a.group != u64::MAX && a.group == b.group) {
                    continue;
                }
                let overlap = a.min[0] <= b.max[0]
                    && b.min[0] <= a.max[0]
                    && a.min[1] <= b.max[1]
                    && b.min[1] <= a.max[1]
                    && a.min[2] <= b.max[2]
                    && b.min[2] <= a.max[2];
                if overlap {
                    self.pairs.push(if a.id < b.id { (a.id, b.id) } else { (b.id, a.id) });
                }
            }
        }
        &self.pairs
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

/// Stable insertion sort: linear on nearly sorted input, which is the steady state here.
fn insertion_sort_by_key(order: &mut [u32], key: impl Fn(u32) -> f64) {
    for k in 1..order.len() {
        let mut j = k;
        while j > 0 && key(order[j - 1]).total_cmp(&key(order[j])).is_gt() {
            order.swap(j - 1, j);
            j -= 1;
        }
    }
}
