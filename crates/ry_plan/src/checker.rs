//! Collision queries of path finding: is a joint vector feasible, is the straight edge
//! between two joint vectors feasible.
//!
//! A configuration is feasible when the summed penetration of the pairs in contact is
//! below the tolerance (RAI's `ConfigurationProblem::query`: Σ max(0, −d) <
//! `collisionTolerance`). The pairs are either every pair the contact flags allow or an
//! explicit list (`setExplicitCollisionPairs`).
//!
//! These queries are the hot loop of the planners, so the checker is built once per
//! problem and keeps everything that does not change between queries:
//! - the colliders of the collidable frames and which of them move with the joints;
//!   pairs of two static shapes contribute a constant computed once;
//! - the forward kinematics of exactly the frames the moving shapes hang on, in tree
//!   order, over the configuration's relative poses (visual frames and static objects
//!   are never recomputed);
//! - the pairs that can change: when they are few (a robot and its surroundings), a list
//!   of the allowed pairs with a moving shape, each tested by bounding boxes before the
//!   narrow phase; otherwise (many objects) one broadphase over all collidable shapes,
//!   refitted per query for the moving shapes only;
//! - the pair that blocked the last query, tested first: a run of queries along an edge
//!   or towards one target tends to hit the same obstacle.
//!
//! Every query stops at the first contact that exhausts the tolerance, and the narrow
//! phase computes a depth only as far as that decision needs ([`penetration_depth`]): the
//! returned penetration is then a lower bound (≥ the budget). Edge checks test interior
//! points at most `resolution` apart in van der Corput (bit-reversal) order, so a blocked
//! edge is usually found after a few points.

use crate::{PlanError, Result};
use ry_geo::{pair_distance, penetration_depth, Broadphase, Collider};
use ry_kin::{Config, FkStep, FrameId, Pose};
use std::sync::Arc;

/// A collidable frame as the checker sees it.
#[derive(Debug, Clone)]
struct Slot {
    frame: usize,
    collider: Arc<Collider>,
    moving: bool,
}

/// Which pairs are checked.
#[derive(Debug, Clone)]
enum Pairs {
    /// The contact flags' pairs among all collidable shapes, found by the broadphase.
    Broad {
        broadphase: Broadphase,
        /// Row-major `slots × slots` flags.
        allowed: Vec<bool>,
    },
    /// These slot pairs (each with a moving shape), pre-tested by bounding boxes: the
    /// contact flags' pairs of a small scene, or an explicit list.
    Listed(Vec<(usize, usize)>),
}

/// Above this many allowed pairs with a moving shape, the broadphase is cheaper than
/// testing each pair's boxes.
const LISTED_PAIRS_MAX: usize = 1500;

/// A world-space bounding box.
#[derive(Debug, Clone, Copy, Default)]
struct Aabb {
    min: [f64; 3],
    max: [f64; 3],
}

impl Aabb {
    /// The box of a collider at a pose: the rotated core box plus the radius.
    fn of(collider: &Collider, pose: &Pose) -> Aabb {
        let (lo, hi) = collider.core_aabb();
        let rot = pose.rotation.to_rotation_matrix();
        let c = pose * nalgebra::center(&lo, &hi);
        let h = rot.matrix().abs() * ((hi - lo) / 2.0) + nalgebra::Vector3::repeat(collider.radius());
        Aabb {
            min: [c.x - h.x, c.y - h.y, c.z - h.z],
            max: [c.x + h.x, c.y + h.y, c.z + h.z],
        }
    }
    fn overlaps(&self, o: &Aabb) -> bool {
        (0..3).all(|k| self.min[k] <= o.max[k] && o.min[k] <= self.max[k])
    }
}

/// Feasibility queries on one configuration (see the module doc).
#[derive(Debug, Clone)]
pub struct CollisionChecker {
    tolerance: f64,
    slots: Vec<Slot>,
    pairs: Pairs,
    /// The checked pairs in which neither shape moves that penetrate (with distances).
    static_contacts: Vec<(usize, usize, f64)>,
    static_penetration: f64,
    /// World pose of every frame: fixed for static frames, recomputed per query for the
    /// frames in `fk_order`.
    world: Vec<Pose>,
    /// Frames with their parents, parents first: the moving frames the collidable moving
    /// frames hang on.
    fk_order: Vec<FkStep>,
    /// Per slot: its box at the current query (moving) or its fixed box.
    boxes: Vec<Aabb>,
    /// The slot pair that exhausted the budget in the last blocked query.
    hint: Option<(usize, usize)>,
    queries: usize,
}

/// Whether frame `f` moves when q changes (an active joint on its path to the root).
fn moves(c: &Config, f: usize) -> bool {
    c.layout().joint_above.get(f).is_some_and(|j| j.get().is_some())
}

fn slot(c: &mut Config, frame: usize) -> Result<Slot> {
    Ok(Slot {
        frame,
        collider: c.collider(FrameId(frame))?,
        moving: moves(c, frame),
    })
}

impl CollisionChecker {
    /// A checker of every pair the contact flags of `c` allow (RAI's broad collisions).
    ///
    /// # Errors
    /// A collidable marker or invalid shape geometry.
    pub fn broad(c: &mut Config, tolerance: f64) -> Result<CollisionChecker> {
        let mut slots = Vec::new();
        for i in 0..c.frame_count() {
            let Some(shape) = c.frames()[i].shape.as_ref() else {
                continue;
            };
            if shape.contact == 0 {
                continue;
            }
            if shape.kind == ry_kin::ShapeKind::Marker {
                return Err(PlanError::invalid(
                    "collision check",
                    format!(
                        "frame '{}' is a marker with contact ≠ 0 (a marker cannot collide)",
                        c.frames()[i].name
                    ),
                ));
            }
            slots.push(slot(c, i)?);
        }
        let n = slots.len();
        let mut allowed = vec![false; n * n];
        for a in 0..n {
            for b in a + 1..n {
                let ok = c.can_collide(slots[a].frame, slots[b].frame);
                allowed[a * n + b] = ok;
                allowed[b * n + a] = ok;
            }
        }
        let all_pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .filter(|&(a, b)| allowed[a * n + b])
            .collect();
        let changing: Vec<(usize, usize)> = all_pairs
            .iter()
            .copied()
            .filter(|&(a, b)| slots[a].moving || slots[b].moving)
            .collect();
        if changing.len() <= LISTED_PAIRS_MAX {
            return CollisionChecker::build(c, tolerance, slots, &all_pairs, Pairs::Listed(changing));
        }
        c.ensure_kinematics();
        let mut broadphase = Broadphase::new(0.0);
        for (k, s) in slots.iter().enumerate() {
            // Shapes on one link never collide (`can_collide`); the group drops them early.
            let group = c
                .layout()
                .joint_above
                .get(s.frame)
                .and_then(|link| link.get())
                .and_then(|link| u32::try_from(link).ok());
            broadphase.push(k, &s.collider, &c.world_cached(FrameId(s.frame)), group);
        }
        CollisionChecker::build(
            c,
            tolerance,
            slots,
            &all_pairs,
            Pairs::Broad { broadphase, allowed },
        )
    }

    /// A checker of exactly the given frame pairs (RAI's `setExplicitCollisionPairs`):
    /// contact flags are ignored, a frame without shape is a point.
    ///
    /// # Errors
    /// Unknown frames or invalid shape geometry.
    pub fn explicit(
        c: &mut Config,
        pairs: &[(FrameId, FrameId)],
        tolerance: f64,
    ) -> Result<CollisionChecker> {
        let mut slots: Vec<Slot> = Vec::new();
        let mut list: Vec<(usize, usize)> = Vec::new();
        for &(a, b) in pairs {
            let mut ends = [0; 2];
            for (e, f) in ends.iter_mut().zip([a, b]) {
                c.frame(f)?;
                *e = match slots.iter().position(|s| s.frame == f.0) {
                    Some(k) => k,
                    None => {
                        slots.push(slot(c, f.0)?);
                        slots.len() - 1
                    }
                };
            }
            list.push((ends[0], ends[1]));
        }
        let changing = list
            .iter()
            .copied()
            .filter(|&(a, b)| slots[a].moving || slots[b].moving)
            .collect();
        CollisionChecker::build(c, tolerance, slots, &list, Pairs::Listed(changing))
    }

    fn build(
        c: &mut Config,
        tolerance: f64,
        slots: Vec<Slot>,
        all_pairs: &[(usize, usize)],
        pairs: Pairs,
    ) -> Result<CollisionChecker> {
        c.ensure_kinematics();
        let world = c.world_poses_cached().to_vec();
        // The moving ancestors (and selves) of the moving slots, in the tree's FK order.
        let layout = c.layout();
        let mut needed = vec![false; c.frame_count()];
        for s in slots.iter().filter(|s| s.moving) {
            let mut f = Some(s.frame);
            while let Some(i) = f.filter(|&i| i < needed.len() && !needed[i] && moves(c, i)) {
                needed[i] = true;
                f = layout.parent.get(i).and_then(|p| p.get());
            }
        }
        let fk_order = layout
            .fk_steps
            .iter()
            .copied()
            .filter(|step| needed[step.frame()])
            .collect();
        let distance = |a: &Slot, b: &Slot| {
            pair_distance(&a.collider, &world[a.frame], &b.collider, &world[b.frame]).distance
        };
        let static_contacts: Vec<(usize, usize, f64)> = all_pairs
            .iter()
            .filter(|&&(a, b)| !(slots[a].moving || slots[b].moving))
            .map(|&(a, b)| (a, b, distance(&slots[a], &slots[b])))
            .filter(|&(_, _, d)| d < 0.0)
            .collect();
        let boxes = slots
            .iter()
            .map(|s| Aabb::of(&s.collider, &world[s.frame]))
            .collect();
        Ok(CollisionChecker {
            tolerance,
            static_penetration: static_contacts.iter().map(|&(_, _, d)| -d).sum(),
            static_contacts,
            slots,
            pairs,
            world,
            fk_order,
            boxes,
            hint: None,
            queries: 0,
        })
    }

    /// The tolerance on the summed penetration.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Sets the tolerance on the summed penetration.
    pub fn set_tolerance(&mut self, tolerance: f64) {
        self.tolerance = tolerance;
    }

    /// Number of configurations queried so far.
    #[must_use]
    pub fn queries(&self) -> usize {
        self.queries
    }

    /// Sets `c` to q and recomputes the world poses of the moving frames.
    fn forward_kinematics(&mut self, c: &mut Config, q: &[f64]) -> Result<()> {
        c.set_joint_state(q)?;
        let rel = &c.state().rel;
        for step in &self.fk_order {
            let f = step.frame();
            self.world[f] = match step.parent().and_then(|p| self.world.get(p)) {
                Some(parent) => parent * rel[f],
                None => rel[f],
            };
        }
        Ok(())
    }

    fn depth(&self, a: usize, b: usize, cap: f64) -> f64 {
        let (sa, sb) = (&self.slots[a], &self.slots[b]);
        penetration_depth(
            &sa.collider,
            &self.world[sa.frame],
            &sb.collider,
            &self.world[sb.frame],
            cap,
        )
    }

    /// The summed penetration at `q`, or a value ≥ `budget` as soon as the pairs seen so
    /// far reach it. Sets the state of `c` to `q`.
    ///
    /// # Errors
    /// q of the wrong length or with non-finite entries.
    pub fn penetration(&mut self, c: &mut Config, q: &[f64], budget: f64) -> Result<f64> {
        self.forward_kinematics(c, q)?;
        self.queries += 1;
        let mut total = self.static_penetration;
        if total >= budget {
            return Ok(total);
        }
        let hint = self.hint;
        if let Some((a, b)) = hint {
            total += self.depth(a, b, budget - total);
            if total >= budget {
                return Ok(total);
            }
        }
        let mut blocked = None;
        match &mut self.pairs {
            Pairs::Broad { broadphase, allowed } => {
                let n = self.slots.len();
                for (k, s) in self.slots.iter().enumerate() {
                    if s.moving {
                        // `k` is a slot that push returned, so this cannot fail.
                        let _ = broadphase.set_pose(k, &self.world[s.frame]);
                    }
                }
                for &(a, b) in broadphase.candidate_pairs() {
                    let (sa, sb) = (&self.slots[a], &self.slots[b]);
                    if !(sa.moving || sb.moving) || Some((a, b)) == hint || !allowed[a * n + b] {
                        continue;
                    }
                    total += penetration_depth(
                        &sa.collider,
                        &self.world[sa.frame],
                        &sb.collider,
                        &self.world[sb.frame],
                        budget - total,
                    );
                    if total >= budget {
                        blocked = Some((a, b));
                        break;
                    }
                }
            }
            Pairs::Listed(list) => {
                for (k, s) in self.slots.iter().enumerate() {
                    if s.moving {
                        self.boxes[k] = Aabb::of(&s.collider, &self.world[s.frame]);
                    }
                }
                for &(a, b) in list.iter() {
                    if Some((a, b)) == hint || !self.boxes[a].overlaps(&self.boxes[b]) {
                        continue;
                    }
                    let (sa, sb) = (&self.slots[a], &self.slots[b]);
                    total += penetration_depth(
                        &sa.collider,
                        &self.world[sa.frame],
                        &sb.collider,
                        &self.world[sb.frame],
                        budget - total,
                    );
                    if total >= budget {
                        blocked = Some((a, b));
                        break;
                    }
                }
            }
        }
        if blocked.is_some() {
            self.hint = blocked;
        }
        Ok(total)
    }

    /// Whether `q` is feasible with the given tolerance (the checker's own when `None`).
    ///
    /// # Errors
    /// As [`CollisionChecker::penetration`].
    pub fn is_feasible(&mut self, c: &mut Config, q: &[f64], tolerance: Option<f64>) -> Result<bool> {
        let tol = tolerance.unwrap_or(self.tolerance);
        Ok(self.penetration(c, q, tol)? < tol)
    }

    /// Whether the interior points of the straight edge a → b, at most `resolution` apart,
    /// are all feasible with tolerance `tolerance` (the end points are not checked: the
    /// planners know them already). Points are visited in van der Corput order and the
    /// check stops at the first infeasible one.
    ///
    /// # Errors
    /// As [`CollisionChecker::penetration`], or a non-positive resolution.
    pub fn edge_is_feasible(
        &mut self,
        c: &mut Config,
        a: &[f64],
        b: &[f64],
        resolution: f64,
        tolerance: f64,
    ) -> Result<bool> {
        if resolution.is_nan() || resolution <= 0.0 {
            return Err(PlanError::invalid(
                "edge check",
                format!("resolution must be > 0, given {resolution}"),
            ));
        }
        let len = crate::path::distance(a, b);
        let intervals = (len / resolution).ceil();
        if intervals <= 1.0 {
            return Ok(true);
        }
        if !intervals.is_finite() || intervals > 1e8 {
            return Err(PlanError::invalid(
                "edge check",
                format!("an edge of length {len} at resolution {resolution} has too many points"),
            ));
        }
        let intervals = intervals as usize;
        let bits = usize::BITS - (intervals - 1).leading_zeros();
        let mut q = vec![0.0; a.len()];
        for j in 1..(1usize << bits) {
            let i = j.reverse_bits() >> (usize::BITS - bits);
            if i == 0 || i >= intervals {
                continue;
            }
            let s = i as f64 / intervals as f64;
            for ((x, &u), &v) in q.iter_mut().zip(a).zip(b) {
                *x = u + s * (v - u);
            }
            if self.penetration(c, &q, tolerance)? >= tolerance {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The pairs in contact at `q` with their distances (all of them, no early stop):
    /// for reports and tests.
    ///
    /// # Errors
    /// As [`CollisionChecker::penetration`].
    pub fn contacts(&mut self, c: &mut Config, q: &[f64]) -> Result<Vec<(FrameId, FrameId, f64)>> {
        self.forward_kinematics(c, q)?;
        let mut out: Vec<(FrameId, FrameId, f64)> = self
            .static_contacts
            .iter()
            .map(|&(a, b, d)| (FrameId(self.slots[a].frame), FrameId(self.slots[b].frame), d))
            .collect();
        let n = self.slots.len();
        let moving_pairs: Vec<(usize, usize)> = match &self.pairs {
            Pairs::Broad { allowed, .. } => (0..n)
                .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
                .filter(|&(a, b)| allowed[a * n + b] && (self.slots[a].moving || self.slots[b].moving))
                .collect(),
            Pairs::Listed(list) => list.clone(),
        };
        for (a, b) in moving_pairs {
            let (sa, sb) = (&self.slots[a], &self.slots[b]);
            let d = pair_distance(
                &sa.collider,
                &self.world[sa.frame],
                &sb.collider,
                &self.world[sb.frame],
            )
            .distance;
            if d < 0.0 {
                out.push((FrameId(sa.frame), FrameId(sb.frame), d));
            }
        }
        Ok(out)
    }
}
