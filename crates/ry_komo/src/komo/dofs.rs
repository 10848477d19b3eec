//! The decision-vector layout: where each slice's joint coordinates live.

use ry_kin::Config;

/// A frame that carries a switch joint in a slice, and the slice index (into all k + T
/// slices) of the mode's first slice, whose coordinates it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SwitchJoint {
    pub(crate) frame: usize,
    pub(crate) owner: usize,
}

/// Where each slice's joint coordinates live in the decision vector.
#[derive(Debug, Clone, Default)]
pub(crate) struct DofMap {
    /// Start of each optimized slice's block; T + 1 entries. Before block 0 come the
    /// switch joints owned by a prefix slice (a switch at phase time 0), as in RAI.
    pub(crate) offsets: Vec<usize>,
    /// Per slice (all k + T): the global column of each local joint column; `None` for
    /// coordinates that are not optimized (the original joints of prefix slices).
    pub(crate) cols: Vec<Vec<Option<usize>>>,
    /// The switch joints whose coordinates are variables, as `(frame, owner slice, first
    /// global column, dim)`: those owned by prefix slices, then per optimized slice in
    /// local column order.
    pub(crate) own: Vec<OwnedDofs>,
}

/// Switch-joint coordinates owned by one slice: `(frame, owner slice, first global column, dim)`.
pub(crate) type OwnedDofs = (usize, usize, usize, usize);
impl DofMap {
    /// The map of the current slice structure.
    pub(crate) fn build(
        k: usize,
        steps: usize,
        original: &Config,
        slices: &[Config],
        switch_joints: &[Vec<SwitchJoint>],
    ) -> DofMap {
        let n = original.joint_dim();
        // The switch joints of slice s owned by slices in `owners`, in local column order.
        let owned_in = |s: usize, owners: &dyn Fn(usize) -> bool| -> Vec<(usize, usize, usize)> {
            let Some(c) = slices.get(s) else { return Vec::new() };
            let mut v: Vec<(usize, usize, usize, usize)> = switch_joints[s]
                .iter()
                .filter(|sj| owners(sj.owner))
                .filter_map(|sj| {
                    let col = c.layout().q_index.get(sj.frame).copied().flatten()?;
                    let d = c.frames().get(sj.frame)?.joint.as_ref()?.dim();
                    Some((sj.owner, col, sj.frame, d))
                })
                .collect();
            v.sort_unstable();
            v.into_iter().map(|(o, _, f, d)| (f, o, d)).collect()
        };
        let mut own = Vec::new();
        let mut g = 0;
        // Prefix-owned switch joints that reach the optimized slices are variables too.
        if steps > 0 {
            for (f, o, d) in owned_in(k, &|o| o < k) {
                own.push((f, o, g, d));
                g += d;
            }
        }
        let mut offsets = Vec::with_capacity(steps + 1);
        for t in 0..steps {
            offsets.push(g);
            g += n;
            for (f, o, d) in owned_in(k + t, &|o| o == k + t) {
                own.push((f, o, g, d));
                g += d;
            }
        }
        offsets.push(g);
        let own_start = |owner: usize, frame: usize| -> Option<usize> {
            own.iter().find(|e| e.0 == frame && e.1 == owner).map(|e| e.2)
        };
        let mut cols = Vec::with_capacity(slices.len());
        for (s, c) in slices.iter().enumerate() {
            let mut map = vec![None; c.joint_dim()];
            for &i in &c.layout().active {
                let (Some(col), Some(j)) = (c.layout().q_index[i], c.frames()[i].joint.as_ref()) else {
                    continue;
                };
                let start = match switch_joints[s].iter().find(|sj| sj.frame == i) {
                    Some(sj) => own_start(sj.owner, i),
                    None => s.checked_sub(k).and_then(|t| {
                        Some(offsets[t] + original.layout().q_index.get(i).copied().flatten()?)
                    }),
                };
                if let Some(start) = start {
                    for d in 0..j.dim() {
                        if let Some(m) = map.get_mut(col + d) {
                            *m = Some(start + d);
                        }
                    }
                }
            }
            cols.push(map);
        }
        DofMap { offsets, cols, own }
    }

    /// The owned switch joints whose columns lie in `[lo, hi)`.
    pub(crate) fn own_between(&self, lo: usize, hi: usize) -> impl Iterator<Item = &OwnedDofs> {
        self.own.iter().filter(move |e| e.2 >= lo && e.2 < hi)
    }
}
