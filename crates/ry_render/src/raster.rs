//! The rasterizer: triangles in camera coordinates to RGB, depth and segmentation.
//!
//! Stages: [`Scene`] collects camera-space triangles (back faces culled, clipped at the
//! near plane, projected, vertices lit), [`rasterize`] splits the image into bands of
//! rows that threads take from a shared queue; each band bins the triangles overlapping
//! it, fills an inverse-depth buffer with the screen-space barycentrics of the nearest
//! triangle, resolves it (depth, perspective-correct color interpolation, one per pixel),
//! then blends transparent triangles back to front over it.
//!
//! Depth is the camera-frame z of the nearest surface (not the ray length), `-1` where
//! nothing within `zRange` is hit, as RAI's `computeImageAndDepth` reports it.

use crate::camera::Camera;
use nalgebra::{Matrix3, Vector3};
use std::sync::Mutex;

/// Segmentation value of pixels that show no shape (RAI's white, `0xFFFFFF`).
pub const SEG_BACKGROUND: u32 = 0x00FF_FFFF;

/// Rows per band of work.
const BAND_ROWS: usize = 8;

/// A triangle ready to rasterize.
#[derive(Debug, Clone)]
pub(crate) struct Tri {
    /// Continuous pixel coordinates of the vertices.
    pub(crate) sx: [f32; 3],
    pub(crate) sy: [f32; 3],
    /// 1 / depth of the vertices.
    pub(crate) iz: [f32; 3],
    /// Lit vertex colors (Gouraud shading: the lights are directional and diffuse, so
    /// lighting the vertices and interpolating differs from lighting every pixel only
    /// where the normal turns within a triangle).
    pub(crate) c: [[f32; 3]; 3],
    /// Segmentation id.
    pub(crate) seg: u32,
    /// Opacity (1 for the opaque list).
    pub(crate) alpha: f32,
}

/// A vertex in camera coordinates with its attributes (input of clipping).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CamVertex {
    pub(crate) p: Vector3<f32>,
    pub(crate) n: Vector3<f32>,
    pub(crate) c: Vector3<f32>,
}

impl CamVertex {
    fn lerp(&self, o: &CamVertex, t: f32) -> CamVertex {
        CamVertex {
            p: self.p + (o.p - self.p) * t,
            n: self.n + (o.n - self.n) * t,
            c: self.c + (o.c - self.c) * t,
        }
    }
}

/// Lights in camera coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lighting {
    /// Unit vector towards the key light.
    pub(crate) key: Vector3<f32>,
    pub(crate) key_intensity: f32,
    /// Unit vector towards a weak fill light from the opposite side.
    pub(crate) fill: Vector3<f32>,
    pub(crate) fill_intensity: f32,
    pub(crate) ambient: f32,
}

impl Lighting {
    /// A key light from above (slightly from −x, −y), a weak fill, and ambient light,
    /// tuned so that lit colors come out near `robotic`'s (an upward face of gray 0.3
    /// renders as about 81/255 there).
    pub(crate) fn standard(camera_from_world: &Matrix3<f64>) -> Lighting {
        let to_cam = |v: Vector3<f64>| {
            let c = camera_from_world * v.normalize();
            Vector3::new(c.x as f32, c.y as f32, c.z as f32)
        };
        Lighting {
            key: to_cam(Vector3::new(-0.45, -0.3, 0.84)),
            key_intensity: 0.78,
            fill: to_cam(Vector3::new(0.5, 0.6, 0.2)),
            fill_intensity: 0.12,
            ambient: 0.3,
        }
    }

    /// The lit color of a camera-space vertex; the normal is turned towards the camera
    /// (the ray to the vertex) so that open surfaces are lit from the side seen.
    fn shade_vertex(&self, v: &CamVertex) -> [f32; 3] {
        let mut n = match v.n.try_normalize(1e-12) {
            Some(n) => n,
            None => -v.p.try_normalize(1e-12).unwrap_or_else(Vector3::z),
        };
        if n.dot(&v.p) > 0.0 {
            n = -n;
        }
        self.shade(n, v.c)
    }

    fn shade(&self, n: Vector3<f32>, albedo: Vector3<f32>) -> [f32; 3] {
        let l = self.ambient
            + self.key_intensity * n.dot(&self.key).max(0.0)
            + self.fill_intensity * n.dot(&self.fill).max(0.0);
        [albedo.x * l, albedo.y * l, albedo.z * l]
    }
}

/// Everything a frame of rendering needs, independent of threads.
#[derive(Debug)]
pub(crate) struct Scene {
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) fxycxy: [f32; 4],
    pub(crate) near: f32,
    pub(crate) far: f32,
    pub(crate) opaque: Vec<Tri>,
    pub(crate) transparent: Vec<Tri>,
    pub(crate) lighting: Lighting,
    pub(crate) background: [u8; 3],
}

impl Scene {
    pub(crate) fn new(camera: &Camera, lighting: Lighting, background: [u8; 3]) -> Scene {
        let f = camera.fxycxy();
        Scene {
            width: camera.width,
            height: camera.height,
            fxycxy: f.map(|x| x as f32),
            near: camera.z_range[0] as f32,
            far: camera.z_range[1] as f32,
            opaque: Vec::new(),
            transparent: Vec::new(),
            lighting,
            background,
        }
    }

    /// Culls a back-facing camera-space triangle, clips it at the near plane, projects
    /// it and keeps it unless it lies entirely outside the image or beyond the far plane.
    ///
    /// Back faces (clockwise seen from the camera) are dropped as `robotic` drops them:
    /// where the near plane cuts a closed shape, it shows what lies behind the shape,
    /// not the shape's inside; a camera inside a box sees nothing of it.
    pub(crate) fn push(&mut self, v: [CamVertex; 3], seg: u32, alpha: f32) {
        // The camera sits at the origin: a front face's normal points against the ray
        // to any of its points.
        let face = (v[1].p - v[0].p).cross(&(v[2].p - v[0].p));
        if face.dot(&v[0].p) >= 0.0 {
            return;
        }
        let near = self.near;
        if v.iter().all(|x| x.p.z > self.far) || v.iter().all(|x| x.p.z < near) {
            return;
        }
        if v.iter().all(|x| x.p.z >= near) {
            self.project(v, seg, alpha);
            return;
        }
        // Sutherland–Hodgman against z = near: a triangle becomes 1 or 2 triangles.
        let mut poly: Vec<CamVertex> = Vec::with_capacity(4);
        for i in 0..3 {
            let a = v[i];
            let b = v[(i + 1) % 3];
            let (ina, inb) = (a.p.z >= near, b.p.z >= near);
            if ina {
                poly.push(a);
            }
            if ina != inb {
                let t = (near - a.p.z) / (b.p.z - a.p.z);
                let mut m = a.lerp(&b, t);
                m.p.z = near;
                poly.push(m);
            }
        }
        for k in 1..poly.len().saturating_sub(1) {
            self.project([poly[0], poly[k], poly[k + 1]], seg, alpha);
        }
    }

    fn project(&mut self, v: [CamVertex; 3], seg: u32, alpha: f32) {
        let [fx, fy, cx, cy] = self.fxycxy;
        let mut t = Tri {
            sx: [0.0; 3],
            sy: [0.0; 3],
            iz: [0.0; 3],
            c: [[0.0; 3]; 3],
            seg,
            alpha,
        };
        for (k, vk) in v.iter().enumerate() {
            let p = vk.p;
            let iz = 1.0 / p.z;
            t.sx[k] = fx * p.x * iz + cx;
            t.sy[k] = fy * p.y * iz + cy;
            t.iz[k] = iz;
            t.c[k] = self.lighting.shade_vertex(vk);
        }
        let (w, h) = (self.width as f32, self.height as f32);
        let outside = t.sx.iter().all(|&x| x < 0.0)
            || t.sx.iter().all(|&x| x > w)
            || t.sy.iter().all(|&y| y < 0.0)
            || t.sy.iter().all(|&y| y > h)
            || !t.sx.iter().chain(t.sy.iter()).all(|x| x.is_finite());
        if outside {
            return;
        }
        if alpha >= 1.0 {
            self.opaque.push(t);
        } else {
            self.transparent.push(t);
        }
    }
}

/// The three output images, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Images {
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// `height × width × 3` RGB bytes.
    pub rgb: Vec<u8>,
    /// `height × width` depths in metres (camera-frame z), `-1` where nothing is hit.
    pub depth: Vec<f32>,
    /// `height × width` frame IDs of the visible shapes, [`SEG_BACKGROUND`] elsewhere.
    pub segmentation: Vec<u32>,
}

/// Sub-pixel precision of the rasterizer: vertex coordinates are snapped to 1/256 pixel
/// and the edge functions evaluated exactly in integers, so two triangles sharing an
/// edge cover every pixel centre along it (no cracks from rounding).
const SUBPIXEL: f32 = 256.0;
/// Vertices are clamped to ±2²² pixels, which keeps every edge product inside i64.
const MAX_COORD: f32 = 4_194_304.0;

/// Edge functions `E_k(P) = a_k·Px + b_k·Py + c_k` in sub-pixel units, oriented so the
/// inside is `E_k ≥ 0`, and the pixel box to visit.
struct Setup {
    a: [i64; 3],
    b: [i64; 3],
    c: [i64; 3],
    /// Barycentrics `w_k = fa_k·px + fb_k·py + fc_k` from the unsnapped vertices: the
    /// integer functions decide coverage, these interpolate (snapping would cost depth
    /// accuracy on grazing faces).
    fa: [f64; 3],
    fb: [f64; 3],
    fc: [f64; 3],
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
}

fn setup(t: &Tri, width: usize, rows: (usize, usize)) -> Option<Setup> {
    let fix = |v: f32| (v.clamp(-MAX_COORD, MAX_COORD) * SUBPIXEL).round() as i64;
    let x = t.sx.map(fix);
    let y = t.sy.map(fix);
    let area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if area2 == 0 {
        return None;
    }
    let sign = area2.signum();
    let mut s = Setup {
        a: [0; 3],
        b: [0; 3],
        c: [0; 3],
        fa: [0.0; 3],
        fb: [0.0; 3],
        fc: [0.0; 3],
        x0: 0,
        x1: 0,
        y0: 0,
        y1: 0,
    };
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        // E_k ∝ signed area of (v_i, v_j, P): zero on the edge opposite vertex k.
        s.a[k] = -(y[j] - y[i]) * sign;
        s.b[k] = (x[j] - x[i]) * sign;
        s.c[k] = ((y[j] - y[i]) * x[i] - (x[j] - x[i]) * y[i]) * sign;
    }
    let (fx, fy) = (t.sx.map(f64::from), t.sy.map(f64::from));
    let farea = (fx[1] - fx[0]) * (fy[2] - fy[0]) - (fx[2] - fx[0]) * (fy[1] - fy[0]);
    if farea == 0.0 || !farea.is_finite() {
        return None;
    }
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        s.fa[k] = -(fy[j] - fy[i]) / farea;
        s.fb[k] = (fx[j] - fx[i]) / farea;
        s.fc[k] = ((fy[j] - fy[i]) * fx[i] - (fx[j] - fx[i]) * fy[i]) / farea;
    }
    let lo = |v: [i64; 3]| v[0].min(v[1]).min(v[2]) as f32 / SUBPIXEL;
    let hi = |v: [i64; 3]| v[0].max(v[1]).max(v[2]) as f32 / SUBPIXEL;
    // Pixel u is sampled at u + 0.5: it can be inside iff u + 0.5 ∈ [min, max].
    let px0 = (lo(x) - 0.5).ceil().max(0.0);
    let px1 = (hi(x) - 0.5).floor().min(width as f32 - 1.0);
    let py0 = (lo(y) - 0.5).ceil().max(rows.0 as f32);
    let py1 = (hi(y) - 0.5).floor().min(rows.1 as f32 - 1.0);
    if px1 < px0 || py1 < py0 {
        return None;
    }
    s.x0 = px0 as usize;
    s.x1 = px1 as usize;
    s.y0 = py0 as usize;
    s.y1 = py1 as usize;
    Some(s)
}

impl Setup {
    /// Calls `f(x, w0, w1, w2)` for every pixel of row `y` inside the triangle, with the
    /// (screen-space) barycentrics.
    #[inline]
    fn row(&self, y: usize, mut f: impl FnMut(usize, f32, f32, f32)) {
        let half = (SUBPIXEL / 2.0) as i64;
        let sub = SUBPIXEL as i64;
        let py = y as i64 * sub + half;
        let px = self.x0 as i64 * sub + half;
        let mut e: [i64; 3] = std::array::from_fn(|k| self.a[k] * px + self.b[k] * py + self.c[k]);
        let step = self.a.map(|a| a * sub);
        let fy = y as f64 + 0.5;
        for x in self.x0..=self.x1 {
            if e[0] >= 0 && e[1] >= 0 && e[2] >= 0 {
                let fx = x as f64 + 0.5;
                let w0 = self.fa[0] * fx + self.fb[0] * fy + self.fc[0];
                let w1 = self.fa[1] * fx + self.fb[1] * fy + self.fc[1];
                f(x, w0 as f32, w1 as f32, (1.0 - w0 - w1) as f32);
            }
            for k in 0..3 {
                e[k] += step[k];
            }
        }
    }
}

/// Per-band scratch buffers (reused across bands by one worker).
struct Band {
    /// 1 / depth of the nearest surface so far (0: none); comparing inverse depths
    /// keeps the division out of the per-pixel depth test.
    iz: Vec<f32>,
    tri: Vec<u32>,
    /// Screen-space barycentrics of vertices 1 and 2 of the nearest triangle.
    w1: Vec<f32>,
    w2: Vec<f32>,
}

/// One band's slices of the output images.
struct Chunk<'a> {
    row0: usize,
    rgb: &'a mut [u8],
    depth: &'a mut [f32],
    seg: &'a mut [u32],
}

/// Rasterizes a scene with `threads` workers (0: as many as the machine has cores).
pub(crate) fn rasterize(scene: &Scene, threads: usize) -> Images {
    let (w, h) = (scene.width, scene.height);
    let mut images = Images {
        width: w,
        height: h,
        rgb: vec![0; w * h * 3],
        depth: vec![-1.0; w * h],
        segmentation: vec![SEG_BACKGROUND; w * h],
    };
    let n_bands = h.div_ceil(BAND_ROWS);
    // Bin triangles to bands once: each band then visits only its own triangles.
    let bin = |tris: &[Tri]| {
        let mut bins: Vec<Vec<u32>> = vec![Vec::new(); n_bands];
        for (i, t) in tris.iter().enumerate() {
            let y0 = (t.sy[0].min(t.sy[1]).min(t.sy[2]) - 0.5).ceil().max(0.0) as usize;
            let y1 = (t.sy[0].max(t.sy[1]).max(t.sy[2]) - 0.5)
                .floor()
                .min(h as f32 - 1.0);
            if y1 < 0.0 {
                continue;
            }
            let y1 = y1 as usize;
            for band in bins.iter_mut().take(y1 / BAND_ROWS + 1).skip(y0 / BAND_ROWS) {
                band.push(i as u32);
            }
        }
        bins
    };
    let opaque_bins = bin(&scene.opaque);
    let transparent_bins = bin(&scene.transparent);

    let chunks: Vec<Chunk<'_>> = images
        .rgb
        .chunks_mut(BAND_ROWS * w * 3)
        .zip(images.depth.chunks_mut(BAND_ROWS * w))
        .zip(images.segmentation.chunks_mut(BAND_ROWS * w))
        .enumerate()
        .map(|(k, ((rgb, depth), seg))| Chunk {
            row0: k * BAND_ROWS,
            rgb,
            depth,
            seg,
        })
        .collect();
    let queue = Mutex::new(chunks);
    let workers = if threads == 0 {
        std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
    } else {
        threads
    };
    let workers = workers.clamp(1, n_bands.max(1));
    let work = || {
        let mut band = Band {
            iz: vec![0.0; BAND_ROWS * w],
            tri: vec![0; BAND_ROWS * w],
            w1: vec![0.0; BAND_ROWS * w],
            w2: vec![0.0; BAND_ROWS * w],
        };
        loop {
            let chunk = match queue.lock() {
                Ok(mut q) => q.pop(),
                Err(_) => None,
            };
            let Some(chunk) = chunk else { break };
            let k = chunk.row0 / BAND_ROWS;
            render_band(
                scene,
                &mut band,
                chunk,
                opaque_bins.get(k).map_or(&[], Vec::as_slice),
                transparent_bins.get(k).map_or(&[], Vec::as_slice),
            );
        }
    };
    if workers == 1 {
        work();
    } else {
        std::thread::scope(|s| {
            for _ in 0..workers {
                s.spawn(work);
            }
        });
    }
    images
}

fn render_band(scene: &Scene, band: &mut Band, chunk: Chunk<'_>, opaque: &[u32], transparent: &[u32]) {
    let w = scene.width;
    let rows = chunk.depth.len() / w.max(1);
    let (r0, r1) = (chunk.row0, chunk.row0 + rows);
    let n = rows * w;
    band.iz[..n].fill(0.0);
    band.tri[..n].fill(u32::MAX);
    // Beyond the far plane is 1/z below this; `max` keeps it positive so that empty
    // pixels (0) never pass.
    let inv_far = (1.0 / scene.far).max(f32::MIN_POSITIVE);
    for &ti in opaque {
        let Some(t) = scene.opaque.get(ti as usize) else {
            continue;
        };
        let Some(s) = setup(t, w, (r0, r1)) else { continue };
        for y in s.y0..=s.y1 {
            let row = (y - r0) * w;
            s.row(y, |x, w0, w1, w2| {
                let iz = w0 * t.iz[0] + w1 * t.iz[1] + w2 * t.iz[2];
                let i = row + x;
                if iz > band.iz[i] && iz >= inv_far {
                    band.iz[i] = iz;
                    band.tri[i] = ti;
                    band.w1[i] = w1;
                    band.w2[i] = w2;
                }
            });
        }
    }
    let bg = scene.background;
    for row in 0..rows {
        for x in 0..w {
            let i = row * w + x;
            let out = &mut chunk.rgb[i * 3..i * 3 + 3];
            let Some(t) = scene.opaque.get(band.tri[i] as usize) else {
                out.copy_from_slice(&bg);
                continue;
            };
            let z = 1.0 / band.iz[i];
            // Perspective-correct barycentrics from the screen-space ones.
            let (b1, b2) = (band.w1[i] * t.iz[1] * z, band.w2[i] * t.iz[2] * z);
            let rgb = color_at(t, b1, b2);
            out.copy_from_slice(&rgb.map(to_byte));
            chunk.depth[i] = z;
            chunk.seg[i] = t.seg;
        }
    }
    // Transparent triangles, back to front, over the shaded opaque image; they write no
    // depth or segmentation. Back faces were culled, so a closed shape blends once.
    for &ti in transparent {
        let Some(t) = scene.transparent.get(ti as usize) else {
            continue;
        };
        let Some(s) = setup(t, w, (r0, r1)) else { continue };
        for y in s.y0..=s.y1 {
            let row = (y - r0) * w;
            let (izbuf, rgb) = (&band.iz, &mut *chunk.rgb);
            s.row(y, |x, w0, w1, w2| {
                let iz = w0 * t.iz[0] + w1 * t.iz[1] + w2 * t.iz[2];
                let i = row + x;
                if iz <= izbuf[i] || iz < inv_far {
                    return;
                }
                let z = 1.0 / iz;
                let c = color_at(t, w1 * t.iz[1] * z, w2 * t.iz[2] * z);
                let out = &mut rgb[i * 3..i * 3 + 3];
                for k in 0..3 {
                    let under = f32::from(out[k]) / 255.0;
                    out[k] = to_byte(under * (1.0 - t.alpha) + c[k] * t.alpha);
                }
            });
        }
    }
}

/// The color of a triangle at perspective-correct barycentrics (b1, b2).
#[inline]
fn color_at(t: &Tri, b1: f32, b2: f32) -> [f32; 3] {
    let b0 = 1.0 - b1 - b2;
    let c = &t.c;
    std::array::from_fn(|k| b0 * c[0][k] + b1 * c[1][k] + b2 * c[2][k])
}

fn to_byte(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// The segmentation color of a frame ID: the PASCAL VOC palette (ID bits spread over
/// the high bits of R, G, B), as `robotic`'s `computeSegmentationImage` colors IDs 1, 2,
/// 3, 8 as (128,0,0), (0,128,0), (128,128,0), (64,0,0); white for [`SEG_BACKGROUND`].
#[must_use]
pub fn segmentation_color(id: u32) -> [u8; 3] {
    if id == SEG_BACKGROUND {
        return [255; 3];
    }
    let mut c = id;
    let mut rgb = [0u8; 3];
    for j in 0..8 {
        for (k, ch) in rgb.iter_mut().enumerate() {
            *ch |= (((c >> k) & 1) as u8) << (7 - j);
        }
        c >>= 3;
    }
    rgb
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voc_palette_matches_robotic() {
        assert_eq!(segmentation_color(1), [128, 0, 0]);
        assert_eq!(segmentation_color(2), [0, 128, 0]);
        assert_eq!(segmentation_color(3), [128, 128, 0]);
        assert_eq!(segmentation_color(4), [0, 0, 128]);
        assert_eq!(segmentation_color(8), [64, 0, 0]);
        assert_eq!(segmentation_color(24), [64, 64, 0]);
        assert_eq!(segmentation_color(SEG_BACKGROUND), [255, 255, 255]);
    }
}
