//! Collision queries on a configuration: which shape pairs may collide (the `contact`
//! flags), the proxies of the current state (pairs in contact), and single pair queries.
//!
//! Geometry is `ry_geo`'s: each shape is a convex core ⊕ radius; a frame without a shape
//! (or a marker) is a point. Colliders are built once per shape and cached by the shape's
//! content. Proxies are recomputed whenever the state changed since the last computation,
//! so a query never returns stale contacts (RAI does, after `setPosition`).

use crate::config::{Config, FrameId};
use crate::shape::Shape;
use crate::transform::Pose;
use crate::{KinError, Result};
use nalgebra::{Point3, Vector3};
use ry_geo::{Broadphase, Collider, PairDistance, ShapeKind};
use std::sync::Arc;

/// A pair of shapes in contact (or near) at the current state, RAI's `Proxy`.
#[derive(Debug, Clone, PartialEq)]
pub struct Proxy {
    /// The first frame (lower ID).
    pub a: FrameId,
    /// The second frame.
    pub b: FrameId,
    /// Signed distance, negative in penetration.
    pub distance: f64,
    /// Witness point on A (world).
    pub p1: Point3<f64>,
    /// Witness point on B (world).
    pub p2: Point3<f64>,
    /// Unit normal from B towards A.
    pub normal: Vector3<f64>,
}

/// The result of a pair query (same fields as `ry_geo::PairDistance`).
pub type PairQuery = PairDistance;

#[derive(Debug, Clone, PartialEq)]
struct ColliderKey {
    kind: ShapeKind,
    size: Vec<f64>,
    mesh: usize,
    core_len: usize,
}

/// Whether a cached collider was built from this shape (compared without allocating).
fn key_matches(k: &ColliderKey, s: &Shape) -> bool {
    k.kind == s.kind
        && k.size == s.size
        && k.mesh == s.mesh.as_ref().map_or(0, |m| Arc::as_ptr(m) as usize)
        && k.core_len == s.core.as_ref().map_or(0, Vec::len)
}

fn key_of(s: &Shape) -> ColliderKey {
    ColliderKey {
        kind: s.kind,
        size: s.size.clone(),
        mesh: s.mesh.as_ref().map_or(0, |m| Arc::as_ptr(m) as usize),
        core_len: s.core.as_ref().map_or(0, Vec::len),
    }
}

/// A collidable frame and its collider.
type ColliderEntry = (usize, Arc<Collider>);

/// Collision caches of a configuration.
#[derive(Debug, Clone, Default)]
pub struct CollisionCache {
    colliders: Vec<Option<(ColliderKey, Arc<Collider>)>>,
    pub(crate) proxies: Vec<Proxy>,
    /// The kinematics version the proxies belong to (`None`: never computed).
    pub(crate) proxies_version: Option<u64>,
    point: Option<Arc<Collider>>,
    /// Results of the last narrow-phase queries, with the poses they were computed at.
    pair_cache: std::collections::HashMap<(usize, usize), (Pose, Pose, PairQuery)>,
    /// The broadphase of the last proxy computation: its margin, entries and state.
    broadphase: Option<(f64, Vec<ColliderEntry>, Broadphase)>,
    /// The topology version the broadphase's entries were collected at.
    entries_version: Option<u64>,
    /// The topology version and margin (bits) the proxies were computed with.
    proxies_key: Option<(u64, u64)>,
}

impl Config {
    /// The collider of a frame's shape (a point without shape).
    ///
    /// # Errors
    /// A shape whose geometry is invalid (e.g. a mesh shape without vertices).
    pub fn collider(&mut self, id: FrameId) -> Result<Arc<Collider>> {
        let frame = self.frame(id)?;
        let Some(shape) = frame
            .shape
            .as_ref()
            .filter(|s| !matches!(s.kind, ShapeKind::Marker | ShapeKind::Camera))
        else {
            let p = self.coll.point.get_or_insert_with(|| Arc::new(Collider::point()));
            return Ok(p.clone());
        };
        if let Some(Some((k, c))) = self.coll.colliders.get(id.0) {
            if key_matches(k, shape) {
                return Ok(c.clone());
            }
        }
        let key = key_of(shape);
        let c = Arc::new(build_collider(shape).map_err(|message| KinError::Invalid {
            frame: frame.name.clone(),
            message,
        })?);
        if self.coll.colliders.len() < self.frame_count() {
            self.coll.colliders.resize(self.frame_count(), None);
        }
        if let Some(slot) = self.coll.colliders.get_mut(id.0) {
            *slot = Some((key, c.clone()));
        }
        Ok(c)
    }

    /// The link of a frame: the nearest frame on the path to the root (itself included)
    /// that has a joint, or the root.
    fn link_of(&self, mut i: usize) -> usize {
        loop {
            let f = &self.frames[i];
            if f.joint.is_some() {
                return i;
            }
            match f.parent {
                Some(p) => i = p.0,
                None => return i,
            }
        }
    }

    /// RAI's exclusion by a negative contact flag −k on A: B's link lies within k joints
    /// above A's link.
    fn excluded_by(&self, a: usize, k: i32, link_b: usize) -> bool {
        if k >= 0 {
            return false;
        }
        let k = -k;
        let mut counter = 0;
        let mut cur = self.frames[self.link_of(a)].parent.map(|p| p.0);
        while let Some(f) = cur {
            if self.frames[f].joint.is_some() {
                counter += 1;
            }
            if counter > k {
                return false;
            }
            if f == link_b {
                return true;
            }
            cur = self.frames[f].parent.map(|p| p.0);
        }
        false
    }

    /// Whether the contact flags let frames `a` and `b` collide.
    #[must_use]
    pub fn can_collide(&self, a: usize, b: usize) -> bool {
        let (Some(fa), Some(fb)) = (self.frames.get(a), self.frames.get(b)) else {
            return false;
        };
        let (Some(sa), Some(sb)) = (&fa.shape, &fb.shape) else {
            return false;
        };
        if a == b || sa.contact == 0 || sb.contact == 0 {
            return false;
        }
        let (la, lb) = (self.link_of(a), self.link_of(b));
        if la == lb {
            return false;
        }
        !(self.excluded_by(a, sa.contact, lb) || self.excluded_by(b, sb.contact, la))
    }

    /// All pairs (lower ID first) the contact flags allow, independent of distance.
    #[must_use]
    pub fn collidable_pairs(&self) -> Vec<(FrameId, FrameId)> {
        let shapes: Vec<usize> = (0..self.frames.len())
            .filter(|&i| self.frames[i].shape.as_ref().is_some_and(|s| s.contact != 0))
            .collect();
        let mut out = Vec::new();
        for (k, &a) in shapes.iter().enumerate() {
            for &b in &shapes[k + 1..] {
                if self.can_collide(a, b) {
                    out.push((FrameId(a), FrameId(b)));
                }
            }
        }
        out
    }

    /// Signed distance, witness points and normal of two frames' shapes at the current
    /// state. Requires [`Config::ensure_kinematics`].
    ///
    /// # Errors
    /// Invalid shape geometry.
    pub fn pair_distance(&mut self, a: FrameId, b: FrameId) -> Result<PairQuery> {
        let ca = self.collider(a)?;
        let cb = self.collider(b)?;
        self.ensure_kinematics();
        let q = ry_geo::pair_distance(&ca, &self.world_cached(a), &cb, &self.world_cached(b));
        Ok(q)
    }

    /// Computes the proxies (pairs with distance below `margin`) of the current state.
    ///
    /// # Errors
    /// A collidable marker, or invalid shape geometry.
    pub fn compute_proxies(&mut self, margin: f64) -> Result<()> {
        self.ensure_kinematics();
        let margin = margin.max(0.0);
        let key = (self.topology_version, margin.to_bits());
        if self.coll.proxies_version == Some(self.kin_version()) && self.coll.proxies_key == Some(key) {
            // Same poses, shapes and margin as the last computation.
            return Ok(());
        }
        let reuse = self.coll.entries_version == Some(self.topology_version)
            && self
                .coll
                .broadphase
                .as_ref()
                .is_some_and(|(m, _, _)| *m == margin);
        if reuse {
            let world = &self.state.world;
            if let Some((_, _, bp)) = self.coll.broadphase.as_mut() {
                bp.update_poses(|_, id| world.get(id).copied().unwrap_or_else(Pose::identity));
            }
        } else {
            self.collect_broadphase(margin)?;
        }
        self.narrow_phase(margin)?;
        self.coll.proxies_key = Some(key);
        Ok(())
    }

    /// Collects the collidable shapes and their colliders; the broadphase of the last
    /// call is refitted (kept sorted) when they are the same, rebuilt otherwise.
    fn collect_broadphase(&mut self, margin: f64) -> Result<()> {
        let mut entries: Vec<(usize, Arc<Collider>)> = Vec::new();
        for i in 0..self.frames.len() {
            let Some(s) = &self.frames[i].shape else { continue };
            if s.contact == 0 {
                continue;
            }
            if s.kind == ShapeKind::Marker {
                return Err(KinError::Invalid {
                    frame: self.frames[i].name.clone(),
                    message: "collision object can't be a marker (contact ≠ 0)".into(),
                });
            }
            entries.push((i, self.collider(FrameId(i))?));
        }
        let same = self.coll.broadphase.as_ref().is_some_and(|(m, ids, _)| {
            *m == margin
                && ids.len() == entries.len()
                && ids
                    .iter()
                    .zip(&entries)
                    .all(|((a, ca), (b, cb))| a == b && Arc::ptr_eq(ca, cb))
        });
        if same {
            let world = &self.state.world;
            if let Some((_, _, bp)) = self.coll.broadphase.as_mut() {
                bp.update_poses(|_, id| world.get(id).copied().unwrap_or_else(Pose::identity));
            }
        } else {
            let mut bp = Broadphase::new(margin);
            for (i, c) in &entries {
                // Shapes on the same link never collide: the group drops those pairs early.
                let link = u32::try_from(self.link_of(*i)).unwrap_or(u32::MAX);
                bp.push(*i, c, &self.world_cached(FrameId(*i)), Some(link));
            }
            self.coll.broadphase = Some((margin, entries, bp));
            self.coll.pair_cache.clear();
        }
        self.coll.entries_version = Some(self.topology_version);
        Ok(())
    }

    /// The proxies from the broadphase's candidate pairs.
    fn narrow_phase(&mut self, margin: f64) -> Result<()> {
        let Some((_, _, bp)) = self.coll.broadphase.as_mut() else {
            return Ok(());
        };
        let candidates = bp.candidate_pairs().to_vec();
        // Bounded: entries of pairs that stopped being candidates are dropped now and then.
        if self.coll.pair_cache.len() > 4 * candidates.len() + 1024 {
            self.coll.pair_cache.clear();
        }
        let mut proxies = Vec::new();
        for (x, y) in candidates {
            let (a, b) = if x < y { (x, y) } else { (y, x) };
            if !self.can_collide(a, b) {
                continue;
            }
            // Pairs whose poses did not change since the last call (static objects) reuse
            // their result; the colliders are the broadphase's, so the shapes are the same.
            let (xa, xb) = (self.state.world[a], self.state.world[b]);
            let q = match self.coll.pair_cache.get(&(a, b)) {
                Some((pa, pb, q)) if *pa == xa && *pb == xb => *q,
                _ => {
                    let q = self.pair_distance(FrameId(a), FrameId(b))?;
                    self.coll.pair_cache.insert((a, b), (xa, xb, q));
                    q
                }
            };
            if q.distance < margin || (margin == 0.0 && q.distance < 0.0) {
                proxies.push(Proxy {
                    a: FrameId(a),
                    b: FrameId(b),
                    distance: q.distance,
                    p1: q.p1,
                    p2: q.p2,
                    normal: q.normal,
                });
            }
        }
        proxies.sort_by_key(|p| (p.a, p.b));
        self.coll.proxies = proxies;
        self.coll.proxies_version = Some(self.kin_version());
        Ok(())
    }

    /// Computes proxies (margin 0) unless they belong to the current state already.
    ///
    /// # Errors
    /// As [`Config::compute_proxies`].
    pub fn ensure_proxies(&mut self) -> Result<()> {
        self.ensure_kinematics();
        if self.coll.proxies_version != Some(self.kin_version()) {
            self.compute_proxies(0.0)?;
        }
        Ok(())
    }

    /// Sets an empty proxy list for the current state (collisions disabled).
    pub fn clear_proxies(&mut self) {
        self.ensure_kinematics();
        self.coll.proxies.clear();
        self.coll.proxies_version = Some(self.kin_version());
        // Not the result of a computation: the next `compute_proxies` must not reuse it.
        self.coll.proxies_key = None;
    }

    /// The proxies of the last computation.
    #[must_use]
    pub fn proxies(&self) -> &[Proxy] {
        &self.coll.proxies
    }

    /// Σ max(0, −d) over the collidable pairs in contact (or the maximum with `max`).
    ///
    /// # Errors
    /// As [`Config::compute_proxies`].
    pub fn total_violation(&mut self, max: bool) -> Result<f64> {
        self.compute_proxies(0.0)?;
        let pen = self.coll.proxies.iter().map(|p| (-p.distance).max(0.0));
        Ok(if max { pen.fold(0.0, f64::max) } else { pen.sum() })
    }
}

/// A pair query through the cached colliders (used by features; kinematics must be fresh).
///
/// # Errors
/// Invalid shape geometry.
pub(crate) fn pair_query(c: &Config, a: FrameId, b: FrameId) -> Result<PairQuery> {
    let ca = collider_readonly(c, a)?;
    let cb = collider_readonly(c, b)?;
    Ok(ry_geo::pair_distance(
        &ca,
        &c.world_cached(a),
        &cb,
        &c.world_cached(b),
    ))
}

fn collider_readonly(c: &Config, id: FrameId) -> Result<Arc<Collider>> {
    if let Some(Some((k, col))) = c.coll.colliders.get(id.0) {
        if let Some(s) = &c.frames[id.0].shape {
            if key_matches(k, s) {
                return Ok(col.clone());
            }
        }
    }
    // Not cached (features evaluated through `&Config`): build it on the fly.
    match c
        .frames
        .get(id.0)
        .and_then(|f| f.shape.as_ref())
        .filter(|s| !matches!(s.kind, ShapeKind::Marker | ShapeKind::Camera))
    {
        None => Ok(Arc::new(Collider::point())),
        Some(s) => build_collider(s)
            .map(Arc::new)
            .map_err(|message| KinError::Invalid {
                frame: c.frames[id.0].name.clone(),
                message,
            }),
    }
}

/// The collision geometry of a shape: its `core` points, else its mesh, else the primitive.
fn build_collider(s: &Shape) -> std::result::Result<Collider, String> {
    let core_mesh;
    let mesh = match (&s.core, &s.mesh) {
        (Some(core), _) => {
            core_mesh = ry_geo::Mesh {
                vertices: core.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect(),
                triangles: Vec::new(),
                colors: None,
            };
            Some(&core_mesh)
        }
        (None, Some(m)) => Some(m.as_ref()),
        (None, None) => None,
    };
    Collider::new(s.kind, &s.size, mesh).map_err(|e| e.to_string())
}

/// Which vector of a pair query a feature reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PairVector {
    /// `p1 − p2` on the inflated surfaces.
    Vector,
    /// `p1 − p2` between the cores (radii neglected).
    CoreVector,
    /// The unit normal from B to A.
    Normal,
    /// The witness point on A.
    P1,
    /// The witness point on B.
    P2,
}

fn pick(q: &PairQuery, which: PairVector, ra: f64, rb: f64) -> Vector3<f64> {
    match which {
        PairVector::Vector => q.p1 - q.p2,
        PairVector::CoreVector => (q.p1 + q.normal * ra) - (q.p2 - q.normal * rb),
        PairVector::Normal => q.normal,
        PairVector::P1 => q.p1.coords,
        PairVector::P2 => q.p2.coords,
    }
}

/// A pair-query vector and its Jacobian (3 × n).
///
/// The witness points slide over the shapes as they move, and how depends on which
/// features (vertex, edge, face) are in contact; rather than case analysis, the
/// derivative with respect to a rigid motion of each frame (a 6-vector twist about its
/// origin) is taken by central differences of the geometric query, which is cheap (12
/// queries per frame) and exact to ~1e-9 where the geometry is smooth, then chained with
/// the frames' position and angular Jacobians.
pub(crate) fn pair_vector_jacobian(
    c: &Config,
    a: FrameId,
    b: FrameId,
    which: PairVector,
) -> Result<(Vector3<f64>, nalgebra::DMatrix<f64>)> {
    let ca = collider_readonly(c, a)?;
    let cb = collider_readonly(c, b)?;
    let (xa, xb) = (c.world_cached(a), c.world_cached(b));
    let (ra, rb) = (ca.radius(), cb.radius());
    let q0 = ry_geo::pair_distance(&ca, &xa, &cb, &xb);
    let value = pick(&q0, which, ra, rb);
    let h = 1e-6;
    let n = c.joint_dim();
    let mut jac = nalgebra::DMatrix::zeros(3, n);
    for (frame, is_a) in [(a, true), (b, false)] {
        let base = if is_a { xa } else { xb };
        // d value / d twist: 3 × 6, columns (v_x, v_y, v_z, w_x, w_y, w_z).
        let mut d = nalgebra::Matrix3x6::<f64>::zeros();
        for k in 0..6 {
            let mut plus = base;
            let mut minus = base;
            let mut e = Vector3::zeros();
            e[k % 3] = h;
            if k < 3 {
                plus.translation.vector += e;
                minus.translation.vector -= e;
            } else {
                plus.rotation = nalgebra::UnitQuaternion::from_scaled_axis(e) * base.rotation;
                minus.rotation = nalgebra::UnitQuaternion::from_scaled_axis(-e) * base.rotation;
            }
            let (qp, qm) = if is_a {
                (
                    ry_geo::pair_distance(&ca, &plus, &cb, &xb),
                    ry_geo::pair_distance(&ca, &minus, &cb, &xb),
                )
            } else {
                (
                    ry_geo::pair_distance(&ca, &xa, &cb, &plus),
                    ry_geo::pair_distance(&ca, &xa, &cb, &minus),
                )
            };
            let col = (pick(&qp, which, ra, rb) - pick(&qm, which, ra, rb)) / (2.0 * h);
            d.set_column(k, &col);
        }
        let mut jp = nalgebra::DMatrix::zeros(3, n);
        let mut jw = nalgebra::DMatrix::zeros(3, n);
        c.jacobian_into(frame, &base.translation.vector, Some(&mut jp), Some(&mut jw));
        let mut twist = nalgebra::DMatrix::zeros(6, n);
        twist.view_mut((0, 0), (3, n)).copy_from(&jp);
        twist.view_mut((3, 0), (3, n)).copy_from(&jw);
        let dd = nalgebra::DMatrix::from_fn(3, 6, |r, k| d[(r, k)]);
        jac += dd * twist;
    }
    Ok((value, jac))
}
