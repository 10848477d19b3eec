//! Bidirectional RRT-connect (Kuffner & LaValle 2000) on a [`PathProblem`], with RAI's
//! options and conventions (`RRT_PathFinder`).
//!
//! One iteration grows tree A (rooted at the start or the goal, alternating) one step of
//! at most `stepsize` towards a target — with probability `p_connect` a random node of
//! the other tree, otherwise a uniform sample within the joint limits — and, when that
//! step is feasible, greedily extends tree B towards the new node in steps of at most
//! `stepsize` until it reaches it (a path) or is blocked. Every new edge is checked at
//! points at most `stepsize / max(10, subsamples)` apart.
//!
//! As in RAI, a node that is itself in collision (an infeasible start or goal) lets its
//! children collide by no more than it does plus 1e-6, so a tree can grow out of a start
//! state that touches something.
//!
//! The path found is shortcut (random pairs of rows joined by checked straight edges) and
//! then densified so that consecutive rows are at most `stepsize` apart, which is what
//! RAI's paths look like and what a spline through the rows (`BotOp.moveAutoTimed`)
//! needs to stay near the checked segments.

use crate::checker::CollisionChecker;
use crate::path::{densify, distance, shortcut};
use crate::rng::Rng;
use crate::{PlanError, Result};
use ry_kin::{Config, FrameId, JointType};

/// RAI's `RRT_PathFinder` options (`rrt/...` parameters), with its defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtOptions {
    /// Output level (the planner itself prints nothing; callers report by it).
    pub verbose: i32,
    /// The longest step a tree grows by.
    pub stepsize: f64,
    /// RAI checks this many points per edge; here edges are checked at
    /// `stepsize / max(10, subsamples)`, so values above 10 refine the check.
    pub subsamples: usize,
    /// Iterations before giving up.
    pub max_iters: usize,
    /// Probability of growing towards the other tree rather than a uniform sample.
    pub p_connect: f64,
    /// Summed penetration below which a configuration is feasible.
    pub collision_tolerance: f64,
    /// Check every pair the contact flags allow (else only explicit pairs).
    pub use_broad_collisions: bool,
    /// Shortcut attempts on the path found (0: RAI's raw tree path).
    pub shortcut_attempts: usize,
}

impl Default for RrtOptions {
    fn default() -> Self {
        RrtOptions {
            verbose: 0,
            stepsize: 0.1,
            subsamples: 4,
            max_iters: 5000,
            p_connect: 0.5,
            collision_tolerance: 1e-4,
            use_broad_collisions: true,
            shortcut_attempts: 100,
        }
    }
}

impl RrtOptions {
    /// The spacing of the points an edge check visits.
    #[must_use]
    pub fn resolution(&self) -> f64 {
        self.stepsize / self.subsamples.max(10) as f64
    }

    fn check(&self) -> Result<()> {
        let bad = |m: String| Err(PlanError::invalid("RRT_PathFinder options", m));
        if !(self.stepsize.is_finite() && self.stepsize > 0.0) {
            return bad(format!("stepsize must be > 0, given {}", self.stepsize));
        }
        if !(0.0..=1.0).contains(&self.p_connect) {
            return bad(format!("p_connect must be in [0, 1], given {}", self.p_connect));
        }
        if !(self.collision_tolerance.is_finite() && self.collision_tolerance > 0.0) {
            return bad(format!(
                "collisionTolerance must be > 0, given {}",
                self.collision_tolerance
            ));
        }
        Ok(())
    }
}

/// A path-finding problem: a copy of the configuration, its joint limits and the
/// collision checker (RAI's `ConfigurationProblem`).
#[derive(Debug, Clone)]
pub struct PathProblem {
    config: Config,
    checker: CollisionChecker,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Joint names per coordinate, for messages.
    names: Vec<String>,
    /// `(first coordinate, length)` of the joints sampled on a sphere (circleZ, quatBall).
    spherical: Vec<(usize, usize)>,
}

impl PathProblem {
    /// The problem on a copy of `config`, checking every pair its contact flags allow.
    ///
    /// # Errors
    /// A collidable marker or invalid shape geometry.
    pub fn new(config: &Config, collision_tolerance: f64) -> Result<PathProblem> {
        let mut config = config.clone();
        config.ensure_kinematics();
        let checker = CollisionChecker::broad(&mut config, collision_tolerance)?;
        let (lo, hi) = config.joint_limits();
        let mut spherical = Vec::new();
        let mut col = 0;
        for &i in &config.layout().active {
            let Some(j) = config.frames()[i].joint.as_ref() else {
                continue;
            };
            if matches!(j.kind, JointType::CircleZ | JointType::QuatBall) {
                spherical.push((col, j.dim()));
            }
            col += j.dim();
        }
        Ok(PathProblem {
            names: config.joint_names(),
            config,
            checker,
            lo,
            hi,
            spherical,
        })
    }

    /// From now on check exactly these frame pairs (RAI's `setExplicitCollisionPairs`: a
    /// flat list of names, two per pair).
    ///
    /// # Errors
    /// An odd number of names or an unknown frame.
    pub fn set_explicit_pairs(&mut self, names: &[String]) -> Result<()> {
        if !names.len().is_multiple_of(2) {
            return Err(PlanError::invalid(
                "setExplicitCollisionPairs",
                format!("needs frame names in pairs, given {} names", names.len()),
            ));
        }
        let mut pairs: Vec<(FrameId, FrameId)> = Vec::with_capacity(names.len() / 2);
        for p in names.chunks(2) {
            pairs.push((self.config.get(&p[0])?, self.config.get(&p[1])?));
        }
        let tol = self.checker.tolerance();
        self.checker = CollisionChecker::explicit(&mut self.config, &pairs, tol)?;
        Ok(())
    }

    /// Switches back to every pair the contact flags allow.
    ///
    /// # Errors
    /// As [`PathProblem::new`].
    pub fn use_broad_collisions(&mut self) -> Result<()> {
        let tol = self.checker.tolerance();
        self.checker = CollisionChecker::broad(&mut self.config, tol)?;
        Ok(())
    }

    /// Sets the collision tolerance.
    pub fn set_tolerance(&mut self, tolerance: f64) {
        self.checker.set_tolerance(tolerance);
    }

    /// The joint dimension.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// The configuration (its state is the last one queried).
    #[must_use]
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The summed penetration at q (all pairs, no early stop).
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn penetration(&mut self, q: &[f64]) -> Result<f64> {
        self.checker.penetration(&mut self.config, q, f64::INFINITY)
    }

    /// The summed penetration at q, or a value ≥ `budget` once the pairs seen reach it.
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn penetration_up_to(&mut self, q: &[f64], budget: f64) -> Result<f64> {
        self.checker.penetration(&mut self.config, q, budget)
    }

    /// Whether q is feasible.
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn is_feasible(&mut self, q: &[f64]) -> Result<bool> {
        self.checker.is_feasible(&mut self.config, q, None)
    }

    /// Whether the straight edge a → b is feasible at points at most `resolution` apart
    /// (end points included).
    ///
    /// # Errors
    /// Vectors of the wrong length, a non-positive resolution.
    pub fn edge_is_feasible(&mut self, a: &[f64], b: &[f64], resolution: f64) -> Result<bool> {
        let tol = self.checker.tolerance();
        Ok(self.checker.is_feasible(&mut self.config, a, None)?
            && self.checker.is_feasible(&mut self.config, b, None)?
            && self
                .checker
                .edge_is_feasible(&mut self.config, a, b, resolution, tol)?)
    }

    /// The pairs in contact at q with their (negative) distances, as frame names.
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn contacts(&mut self, q: &[f64]) -> Result<Vec<(String, String, f64)>> {
        let list = self.checker.contacts(&mut self.config, q)?;
        let name = |f: FrameId| {
            self.config
                .frames()
                .get(f.0)
                .map_or_else(String::new, |fr| fr.name.clone())
        };
        Ok(list.into_iter().map(|(a, b, d)| (name(a), name(b), d)).collect())
    }

    /// Number of configurations checked so far.
    #[must_use]
    pub fn queries(&self) -> usize {
        self.checker.queries()
    }

    fn check_limits(&self) -> Result<()> {
        for i in 0..self.dim() {
            if self.spherical.iter().any(|&(s, l)| (s..s + l).contains(&i)) {
                continue;
            }
            let (l, h) = (self.lo[i], self.hi[i]);
            if !(l.is_finite() && h.is_finite() && h - l >= 1e-3) {
                return Err(PlanError::invalid(
                    "RRT_PathFinder",
                    format!(
                        "joint coordinate {i} ('{}') has limits [{l}, {h}]: sampling needs finite limits at least 1e-3 apart (set them with setJoint(type, limits))",
                        self.names.get(i).map_or("?", String::as_str)
                    ),
                ));
            }
        }
        Ok(())
    }

    fn sample(&self, rng: &mut Rng, out: &mut [f64]) {
        for (i, x) in out.iter_mut().enumerate() {
            *x = self.lo[i] + rng.uniform() * (self.hi[i] - self.lo[i]);
        }
        for &(s, l) in &self.spherical {
            let block = &mut out[s..s + l];
            for x in block.iter_mut() {
                *x = rng.normal();
            }
            let n = block.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
            for x in block.iter_mut() {
                *x /= n;
            }
        }
    }
}

/// One tree: nodes (row-major), parents, and each node's penetration.
#[derive(Debug, Clone)]
struct Tree {
    dim: usize,
    nodes: Vec<f64>,
    parent: Vec<usize>,
    penetration: Vec<f64>,
}

impl Tree {
    fn new(root: &[f64], penetration: f64) -> Tree {
        Tree {
            dim: root.len(),
            nodes: root.to_vec(),
            parent: vec![0],
            penetration: vec![penetration],
        }
    }
    fn len(&self) -> usize {
        self.parent.len()
    }
    fn node(&self, i: usize) -> &[f64] {
        &self.nodes[i * self.dim..(i + 1) * self.dim]
    }
    fn add(&mut self, q: &[f64], parent: usize, penetration: f64) -> usize {
        self.nodes.extend_from_slice(q);
        self.parent.push(parent);
        self.penetration.push(penetration);
        self.len() - 1
    }
    /// The node nearest to q (linear scan: trees stay small, and the scan is a tight loop
    /// over contiguous memory).
    fn nearest(&self, q: &[f64]) -> (usize, f64) {
        let mut best = (0, f64::INFINITY);
        for (i, row) in self.nodes.chunks_exact(self.dim).enumerate() {
            let mut d = 0.0;
            for (a, b) in row.iter().zip(q) {
                d += (a - b) * (a - b);
                if d >= best.1 {
                    break;
                }
            }
            if d < best.1 {
                best = (i, d);
            }
        }
        (best.0, best.1.sqrt())
    }
    /// Root → node i.
    fn path_to(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.node(i).to_vec()];
        while i != 0 {
            i = self.parent[i];
            out.push(self.node(i).to_vec());
        }
        out.reverse();
        out
    }
}

/// What a solve returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtSolution {
    /// Start → goal, consecutive rows at most `stepsize` apart; empty when no path was
    /// found within `max_iters`.
    pub path: Vec<Vec<f64>>,
    /// Iterations run (RAI's `evals`).
    pub iterations: usize,
    /// Configurations checked.
    pub queries: usize,
    /// Nodes of the start and goal trees.
    pub tree_sizes: (usize, usize),
    /// Rows of the tree path before shortcutting.
    pub tree_path_rows: usize,
}

/// Where a step from a tree node lands.
fn step_towards(from: &[f64], to: &[f64], stepsize: f64, out: &mut Vec<f64>) -> f64 {
    let d = distance(from, to);
    out.clear();
    if d <= stepsize {
        out.extend_from_slice(to);
    } else {
        let s = stepsize / d;
        out.extend(from.iter().zip(to).map(|(a, b)| a + s * (b - a)));
    }
    d
}

/// The planner's working state for one solve.
struct Search<'a> {
    problem: &'a mut PathProblem,
    opt: &'a RrtOptions,
    resolution: f64,
    scratch: Vec<f64>,
}

impl Search<'_> {
    /// The tolerance for children of a node with this penetration (RAI's rule for
    /// growing out of a colliding start).
    fn tolerance_below(&self, parent_penetration: f64) -> f64 {
        let tol = self.opt.collision_tolerance;
        if parent_penetration >= tol {
            parent_penetration + 1e-6
        } else {
            tol
        }
    }

    /// Checks q and the edge from tree node `parent` to it; adds q on success.
    fn try_add(
        &mut self,
        tree: &mut Tree,
        parent: usize,
        q: &[f64],
        check_point: bool,
    ) -> Result<Option<usize>> {
        let tol = self.tolerance_below(tree.penetration[parent]);
        let p = &mut self.problem;
        let pen = if check_point {
            let pen = p.checker.penetration(&mut p.config, q, tol)?;
            if pen >= tol {
                return Ok(None);
            }
            pen
        } else {
            0.0
        };
        if !p
            .checker
            .edge_is_feasible(&mut p.config, tree.node(parent), q, self.resolution, tol)?
        {
            return Ok(None);
        }
        Ok(Some(tree.add(q, parent, pen)))
    }

    /// One step of `tree` towards `target`.
    fn extend(&mut self, tree: &mut Tree, target: &[f64]) -> Result<Option<usize>> {
        let (near, d) = tree.nearest(target);
        if d < 1e-12 {
            return Ok(None);
        }
        let mut q = std::mem::take(&mut self.scratch);
        step_towards(tree.node(near), target, self.opt.stepsize, &mut q);
        let added = self.try_add(tree, near, &q, true);
        self.scratch = q;
        added
    }

    /// Greedy steps of `tree` towards `target` (a node of the other tree); the node that
    /// equals `target` when reached.
    fn connect(&mut self, tree: &mut Tree, target: &[f64]) -> Result<Option<usize>> {
        let (mut cur, _) = tree.nearest(target);
        let mut q = std::mem::take(&mut self.scratch);
        let result = loop {
            let d = step_towards(tree.node(cur), target, self.opt.stepsize, &mut q);
            if d < 1e-12 {
                break Ok(Some(cur));
            }
            let last = d <= self.opt.stepsize;
            // The target is a node of the other tree: feasible already.
            match self.try_add(tree, cur, &q, !last) {
                Ok(Some(i)) if last => break Ok(Some(i)),
                Ok(Some(i)) => cur = i,
                Ok(None) => break Ok(None),
                Err(e) => break Err(e),
            }
        };
        self.scratch = q;
        result
    }
}

/// Finds a collision-free path from `start` to `goal` (see the module doc); `seed` fixes
/// every random choice.
///
/// # Errors
/// Start or goal of the wrong length, invalid options, or limits that cannot be sampled.
pub fn solve(
    problem: &mut PathProblem,
    start: &[f64],
    goal: &[f64],
    opt: &RrtOptions,
    seed: u64,
) -> Result<RrtSolution> {
    opt.check()?;
    let n = problem.dim();
    for (what, q) in [("start", start), ("goal", goal)] {
        ry_kin::check_vector(what, q, n)?;
    }
    let queries0 = problem.queries();
    let mut rng = Rng::new(seed);
    let resolution = opt.resolution();
    let pen_start = problem.penetration(start)?;
    let pen_goal = problem.penetration(goal)?;
    let mut trees = [Tree::new(start, pen_start), Tree::new(goal, pen_goal)];
    let mut search = Search {
        problem,
        opt,
        resolution,
        scratch: Vec::with_capacity(n),
    };
    let mut iterations = 0;
    let mut found: Option<Vec<Vec<f64>>> = None;
    // The straight edge first: in open space it is the whole answer.
    {
        let [a, b] = &mut trees;
        let goal_node = b.node(0).to_vec();
        if let Some(i) = search.connect(a, &goal_node)? {
            found = Some(a.path_to(i));
        }
    }
    let mut target = vec![0.0; n];
    let mut a_is_start = true;
    if found.is_none() {
        search.problem.check_limits()?;
    }
    while found.is_none() && iterations < opt.max_iters {
        iterations += 1;
        let (ta, tb) = {
            let [s, g] = &mut trees;
            if a_is_start {
                (s, g)
            } else {
                (g, s)
            }
        };
        if rng.uniform() < opt.p_connect {
            target.copy_from_slice(tb.node(rng.below(tb.len())));
        } else {
            search.problem.sample(&mut rng, &mut target);
        }
        if let Some(ia) = search.extend(ta, &target)? {
            let q = ta.node(ia).to_vec();
            if let Some(ib) = search.connect(tb, &q)? {
                let (from_a, from_b) = (ta.path_to(ia), tb.path_to(ib));
                let (head, tail) = if a_is_start {
                    (from_a, from_b)
                } else {
                    (from_b, from_a)
                };
                let mut path = head;
                // The meeting node is in both halves.
                path.extend(tail.into_iter().rev().skip(1));
                found = Some(path);
            }
        }
        a_is_start = !a_is_start;
    }
    let tree_sizes = (trees[0].len(), trees[1].len());
    let Some(mut path) = found else {
        return Ok(RrtSolution {
            path: Vec::new(),
            iterations,
            queries: search.problem.queries() - queries0,
            tree_sizes,
            tree_path_rows: 0,
        });
    };
    let tree_path_rows = path.len();
    let tol = opt.collision_tolerance;
    let p = &mut *search.problem;
    shortcut(&mut path, &mut rng, opt.shortcut_attempts, |a, b| {
        p.checker.edge_is_feasible(&mut p.config, a, b, resolution, tol)
    })?;
    let path = densify(&path, opt.stepsize);
    Ok(RrtSolution {
        path,
        iterations,
        queries: p.queries() - queries0,
        tree_sizes,
        tree_path_rows,
    })
}
