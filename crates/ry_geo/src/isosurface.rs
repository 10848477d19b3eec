//! Value grids over a box: the zero level set as a triangle mesh, box smoothing and
//! trilinear resampling (what `Frame.setImplicitSurface` does with its grid).
//!
//! A [`Grid`] holds `d0 × d1 × d2` values on the corners of a regular lattice spanning the
//! box `[-size/2, size/2]` centred at the origin (index 0 at `-size/2`, index `d-1` at
//! `+size/2`, as RAI places them). The surface is extracted by marching tetrahedra: every
//! lattice cell is cut into the six tetrahedra that share its main diagonal (a
//! triangulation of space, so neighbouring cells agree on their shared faces and the
//! surface has no cracks), and each tetrahedron contributes the triangles separating its
//! negative corners from the others, their vertices interpolated linearly along the edges.
//! Triangles face the side of larger values (outwards for a signed distance).

use crate::{GeoError, Mesh};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// Values on a regular 3-D lattice, `data[(i * d1 + j) * d2 + k]` at index (i, j, k).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Points per axis (each ≥ 2 for a surface).
    pub dims: [usize; 3],
    /// The values, last index fastest (numpy's C order).
    pub data: Vec<f32>,
}

impl Grid {
    /// A grid of these dimensions and values.
    ///
    /// # Errors
    /// [`GeoError::InvalidMesh`] when the value count is not `d0·d1·d2` or a value is NaN.
    pub fn new(dims: [usize; 3], data: Vec<f32>) -> Result<Grid, GeoError> {
        let n = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
        if n != Some(data.len()) {
            return Err(GeoError::InvalidMesh {
                reason: format!(
                    "a {}×{}×{} grid needs {} values, given {}",
                    dims[0],
                    dims[1],
                    dims[2],
                    n.map_or_else(|| "too many".to_owned(), |n| n.to_string()),
                    data.len()
                ),
            });
        }
        if let Some(i) = data.iter().position(|v| v.is_nan()) {
            return Err(GeoError::InvalidMesh {
                reason: format!("grid value {i} is NaN"),
            });
        }
        Ok(Grid { dims, data })
    }

    fn at(&self, i: usize, j: usize, k: usize) -> f32 {
        self.data[(i * self.dims[1] + j) * self.dims[2] + k]
    }

    /// Replaces every value by the mean over the 3 × 3 × 3 block around it (clipped at the
    /// borders, so border values average fewer neighbours), `iterations` times.
    pub fn smooth(&mut self, iterations: usize) {
        for _ in 0..iterations {
            for axis in 0..3 {
                self.mean_along(axis);
            }
        }
    }

    /// One pass of the clipped 3-point mean along one axis (the 3-D box mean is separable).
    fn mean_along(&mut self, axis: usize) {
        let [_, d1, d2] = self.dims;
        let stride = [d1 * d2, d2, 1][axis];
        let len = self.dims[axis];
        if len < 2 {
            return;
        }
        let src = self.data.clone();
        for start in 0..src.len() {
            // visit every line along `axis` once, from its first point
            let pos = (start / stride) % len;
            if pos != 0 {
                continue;
            }
            for p in 0..len {
                let lo = p.saturating_sub(1);
                let hi = (p + 1).min(len - 1);
                let sum: f32 = (lo..=hi).map(|q| src[start + q * stride]).sum();
                self.data[start + p * stride] = sum / (hi - lo + 1) as f32;
            }
        }
    }

    /// The value at a point of the box (trilinear interpolation; points outside are
    /// clamped to the box).
    #[must_use]
    pub fn value_at(&self, size: &[f64; 3], x: &Point3<f64>) -> f64 {
        let mut idx = [0usize; 3];
        let mut frac = [0.0f64; 3];
        for a in 0..3 {
            let d = self.dims[a];
            if d < 2 || size[a] <= 0.0 {
                continue;
            }
            let f = ((x[a] / size[a] + 0.5) * (d - 1) as f64).clamp(0.0, (d - 1) as f64);
            let i = (f.floor() as usize).min(d - 2);
            idx[a] = i;
            frac[a] = f - i as f64;
        }
        let step = |a: usize, b: usize| if self.dims[a] < 2 { idx[a] } else { idx[a] + b };
        let mut v = 0.0;
        for c in 0..8usize {
            let (bi, bj, bk) = (c >> 2 & 1, c >> 1 & 1, c & 1);
            let w = [bi, bj, bk]
                .iter()
                .enumerate()
                .map(|(a, &b)| if b == 1 { frac[a] } else { 1.0 - frac[a] })
                .product::<f64>();
            if w != 0.0 {
                v += w * f64::from(self.at(step(0, bi), step(1, bj), step(2, bk)));
            }
        }
        v
    }

    /// The grid resampled with `d + 1` points per axis, `d = floor(size / spacing)` (at
    /// least 1), values interpolated trilinearly.
    #[must_use]
    pub fn resampled(&self, size: &[f64; 3], spacing: f64) -> Grid {
        let dims: [usize; 3] = std::array::from_fn(|a| ((size[a] / spacing).floor().max(1.0) as usize) + 1);
        let mut data = Vec::with_capacity(dims.iter().product());
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let x = Point3::from(Vector3::from_fn(|a, _| {
                        let n = [i, j, k][a];
                        (n as f64 / (dims[a] - 1) as f64 - 0.5) * size[a]
                    }));
                    data.push(self.value_at(size, &x) as f32);
                }
            }
        }
        Grid { dims, data }
    }

    /// The position of lattice point (i, j, k) in the box.
    fn point(&self, size: &[f64; 3], n: [usize; 3]) -> Point3<f64> {
        Point3::from(Vector3::from_fn(|a, _| {
            let d = self.dims[a];
            if d < 2 {
                0.0
            } else {
                (n[a] as f64 / (d - 1) as f64 - 0.5) * size[a]
            }
        }))
    }

    /// The zero level set as a triangle mesh (values < 0 are inside). Empty when the
    /// values do not change sign or an axis has fewer than 2 points.
    #[must_use]
    pub fn zero_surface(&self, size: &[f64; 3]) -> Mesh {
        let mut out = Surface {
            grid: self,
            size,
            vertices: Vec::new(),
            triangles: Vec::new(),
            edges: HashMap::new(),
        };
        let [d0, d1, d2] = self.dims;
        if d0 < 2 || d1 < 2 || d2 < 2 {
            return Mesh::default();
        }
        // The six tetrahedra of a cell: paths from corner 000 to 111 stepping one axis at
        // a time, one per order of the axes.
        const ORDERS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
        for i in 0..d0 - 1 {
            for j in 0..d1 - 1 {
                for k in 0..d2 - 1 {
                    for order in ORDERS {
                        let mut corner = [i, j, k];
                        let mut tet = [corner; 4];
                        for (s, &axis) in order.iter().enumerate() {
                            corner[axis] += 1;
                            tet[s + 1] = corner;
                        }
                        out.tetrahedron(tet);
                    }
                }
            }
        }
        Mesh {
            vertices: out.vertices,
            triangles: out.triangles,
            colors: None,
        }
    }
}

/// The mesh under construction: edge crossings are shared between the tetrahedra that
/// meet at an edge (keyed by its two lattice points).
struct Surface<'a> {
    grid: &'a Grid,
    size: &'a [f64; 3],
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    edges: HashMap<(usize, usize), u32>,
}

impl Surface<'_> {
    fn flat(&self, n: [usize; 3]) -> usize {
        (n[0] * self.grid.dims[1] + n[1]) * self.grid.dims[2] + n[2]
    }

    fn value(&self, n: [usize; 3]) -> f64 {
        f64::from(self.grid.at(n[0], n[1], n[2]))
    }

    /// The vertex where the surface crosses the edge from inside point `a` to outside `b`.
    fn crossing(&mut self, a: [usize; 3], b: [usize; 3]) -> u32 {
        let key = (self.flat(a), self.flat(b));
        if let Some(&v) = self.edges.get(&key) {
            return v;
        }
        let (va, vb) = (self.value(a), self.value(b));
        let t = if va == vb {
            0.5
        } else {
            (va / (va - vb)).clamp(0.0, 1.0)
        };
        let (pa, pb) = (self.grid.point(self.size, a), self.grid.point(self.size, b));
        let id = u32::try_from(self.vertices.len()).unwrap_or(u32::MAX);
        self.vertices.push(pa + (pb - pa) * t);
        self.edges.insert(key, id);
        id
    }

    /// Adds triangle (a, b, c) facing along `out` (from the inside corners to the others);
    /// degenerate ones (two crossings at the same lattice point) are dropped.
    fn triangle(&mut self, mut t: [u32; 3], out: &Vector3<f64>) {
        let [a, b, c] = t.map(|v| self.vertices[v as usize]);
        let n = (b - a).cross(&(c - a));
        if n.norm_squared() <= 1e-30 {
            return;
        }
        if n.dot(out) < 0.0 {
            t.swap(1, 2);
        }
        self.triangles.push(t);
    }

    fn tetrahedron(&mut self, tet: [[usize; 3]; 4]) {
        let inside: Vec<[usize; 3]> = tet.iter().copied().filter(|&n| self.value(n) < 0.0).collect();
        let outside: Vec<[usize; 3]> = tet.iter().copied().filter(|&n| self.value(n) >= 0.0).collect();
        if inside.is_empty() || outside.is_empty() {
            return;
        }
        let centre = |pts: &[[usize; 3]]| {
            pts.iter()
                .map(|&n| self.grid.point(self.size, n).coords)
                .sum::<Vector3<f64>>()
                / pts.len() as f64
        };
        let out = centre(&outside) - centre(&inside);
        match (inside.len(), outside.len()) {
            (1, _) => {
                let v = outside
                    .iter()
                    .map(|&o| self.crossing(inside[0], o))
                    .collect::<Vec<_>>();
                self.triangle([v[0], v[1], v[2]], &out);
            }
            (3, 1) => {
                let v = inside
                    .iter()
                    .map(|&i| self.crossing(i, outside[0]))
                    .collect::<Vec<_>>();
                self.triangle([v[0], v[1], v[2]], &out);
            }
            _ => {
                // two inside (i0, i1), two outside (o0, o1): the quad i0o0, i0o1, i1o1, i1o0
                let (i0, i1, o0, o1) = (inside[0], inside[1], outside[0], outside[1]);
                let a = self.crossing(i0, o0);
                let b = self.crossing(i0, o1);
                let c = self.crossing(i1, o1);
                let d = self.crossing(i1, o0);
                self.triangle([a, b, c], &out);
                self.triangle([a, c, d], &out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere_grid(n: usize, r: f64) -> Grid {
        let size = 1.0;
        let mut data = Vec::new();
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let p = [i, j, k].map(|x| (x as f64 / (n - 1) as f64 - 0.5) * size);
                    data.push(((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - r) as f32);
                }
            }
        }
        Grid { dims: [n; 3], data }
    }

    #[test]
    fn a_sphere_distance_gives_a_closed_outward_sphere() {
        let g = sphere_grid(25, 0.3);
        let m = g.zero_surface(&[1.0; 3]);
        assert!(m.triangles.len() > 500);
        // every vertex on the sphere to within the lattice's interpolation error
        let h = 1.0 / 24.0;
        for v in &m.vertices {
            assert!((v.coords.norm() - 0.3).abs() < 0.2 * h, "{}", v.coords.norm());
        }
        // closed: every edge used by exactly two triangles, in opposite directions
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &m.triangles {
            for e in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry(e).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1);
            assert_eq!(edges.get(&(b, a)), Some(&1), "open edge {a}-{b}");
        }
        // outward: the enclosed volume (divergence theorem) is positive and near 4/3 π r³
        let vol: f64 = m
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| m.vertices[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.3f64.powi(3);
        assert!((vol - exact).abs() < 0.02 * exact, "{vol} vs {exact}");
    }

    #[test]
    fn smoothing_is_the_clipped_box_mean() {
        let mut g = Grid::new([3, 1, 1], vec![0.0, 3.0, 6.0]).unwrap();
        g.smooth(1);
        assert_eq!(g.data, vec![1.5, 3.0, 4.5]);
        let mut c = Grid::new([2, 2, 2], vec![5.0; 8]).unwrap();
        c.smooth(3);
        assert!(c.data.iter().all(|&v| (v - 5.0).abs() < 1e-6));
    }

    #[test]
    fn resampling_interpolates_linearly() {
        // values x + 2y - z are reproduced exactly by trilinear interpolation
        let n = 3;
        let mut data = Vec::new();
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let p = [i, j, k].map(|x| x as f64 / 2.0 - 0.5);
                    data.push((p[0] + 2.0 * p[1] - p[2]) as f32);
                }
            }
        }
        let g = Grid::new([n; 3], data).unwrap();
        let r = g.resampled(&[1.0; 3], 0.25);
        assert_eq!(r.dims, [5, 5, 5]);
        let x = Point3::new(0.25, -0.5, 0.0);
        assert!((r.value_at(&[1.0; 3], &x) - (0.25 - 1.0)).abs() < 1e-6);
    }

    #[test]
    fn wrong_counts_and_nan_are_refused() {
        assert!(Grid::new([2, 2, 2], vec![0.0; 7]).is_err());
        assert!(Grid::new([1, 1, 1], vec![f32::NAN]).is_err());
    }
}
