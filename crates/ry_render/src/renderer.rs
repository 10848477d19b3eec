//! [`Renderer`]: draws a configuration's shapes into [`Images`] for a [`Camera`], with the
//! [`RenderOptions`] of a camera view or of the viewer; keeps each shape's tessellation
//! while its [`geometry_key`] stays the same. Rasterization itself is in `raster`.

use crate::raster::{self, CamVertex, Lighting, Scene};
use crate::tessellate::{self, TriMesh};
use crate::{Camera, Images, SEG_BACKGROUND};
use nalgebra::{Isometry3, Vector3};
use ry_kin::{Config, Shape, ShapeKind};
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// What happens to shapes whose color has alpha < 1 (in RAI's models: collision shapes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transparent {
    /// Not drawn (`CameraView` with `visualsOnly=True`, as `robotic` does).
    Skip,
    /// Drawn as if opaque, into RGB, depth and segmentation (`visualsOnly=False`).
    Opaque,
    /// Blended over the opaque image, no depth or segmentation (the viewer's look).
    Blend,
}

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOptions {
    /// Shapes with alpha < 1.
    pub transparent: Transparent,
    /// Draw `marker` shapes as colored axes.
    pub markers: bool,
    /// Draw RAI's floor: a 10 × 10 m square at z = 0, seen only from above.
    pub floor: bool,
    /// Color where nothing is hit.
    pub background: [u8; 3],
    /// Worker threads (0: one per core).
    pub threads: usize,
}

impl RenderOptions {
    /// `CameraView`'s image: opaque shapes only (`visuals_only`) or every surface shape
    /// drawn opaque; no markers; floor; white background.
    #[must_use]
    pub fn camera(visuals_only: bool) -> RenderOptions {
        RenderOptions {
            transparent: if visuals_only {
                Transparent::Skip
            } else {
                Transparent::Opaque
            },
            markers: false,
            floor: true,
            background: [255; 3],
            threads: 0,
        }
    }

    /// The viewer's image: transparent shapes blended, markers as axes, floor.
    #[must_use]
    pub fn viewer() -> RenderOptions {
        RenderOptions {
            transparent: Transparent::Blend,
            markers: true,
            floor: true,
            background: [255; 3],
            threads: 0,
        }
    }
}

/// The albedo of RAI's floor.
const FLOOR_COLOR: [f32; 3] = [0.4, 0.45, 0.5];
const FLOOR_HALF_SIZE: f32 = 5.0;

/// A hash of what a shape's mesh depends on (type, sizes, mesh and core identity), so a
/// cached tessellation is rebuilt exactly when the shape changes. Mesh data is keyed by
/// its allocation and size, not hashed vertex by vertex.
#[must_use]
pub fn geometry_key(shape: &Shape) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    shape.kind.value().hash(&mut h);
    for s in &shape.size {
        s.to_bits().hash(&mut h);
    }
    if let Some(m) = &shape.mesh {
        (Arc::as_ptr(m) as usize).hash(&mut h);
        m.vertices.len().hash(&mut h);
        m.triangles.len().hash(&mut h);
    }
    if let Some(core) = &shape.core {
        core.len().hash(&mut h);
        for p in core {
            for x in p {
                x.to_bits().hash(&mut h);
            }
        }
    }
    h.finish()
}

/// Renders configurations; keeps each shape's tessellation (by frame uid) while its
/// [`geometry_key`] stays the same.
#[derive(Debug, Default)]
pub struct Renderer {
    cache: HashMap<u64, (u64, Option<Arc<TriMesh>>)>,
    marker_cache: HashMap<u64, Arc<TriMesh>>,
}

impl Renderer {
    /// A renderer with an empty cache.
    #[must_use]
    pub fn new() -> Renderer {
        Renderer::default()
    }

    fn mesh_of(&mut self, uid: u64, shape: &Shape) -> Option<Arc<TriMesh>> {
        let key = geometry_key(shape);
        if let Some((k, m)) = self.cache.get(&uid) {
            if *k == key {
                return m.clone();
            }
        }
        let m = tessellate::tessellate(shape, tessellate::SEGMENTS).map(Arc::new);
        self.cache.insert(uid, (key, m.clone()));
        m
    }

    fn marker_of(&mut self, size: f64) -> Arc<TriMesh> {
        self.marker_cache
            .entry(size.to_bits())
            .or_insert_with(|| Arc::new(tessellate::marker_axes(size)))
            .clone()
    }

    /// Renders `config` as seen by `camera`. Requires [`Config::ensure_kinematics`] after
    /// the last change of the configuration (world poses are read from its cache).
    pub fn render(&mut self, config: &Config, camera: &Camera, options: &RenderOptions) -> Images {
        self.prepare(config, camera, options).rasterize()
    }

    /// The first, cheap half of [`render`](Self::render): takes from `config` what the
    /// image needs (each shape's tessellation, shared, and its pose). The returned
    /// [`PreparedRender`] owns all of it, so the configuration may change (or be used by
    /// another thread) while [`PreparedRender::rasterize`] does the expensive half.
    /// Requires [`Config::ensure_kinematics`] as `render` does.
    pub fn prepare(&mut self, config: &Config, camera: &Camera, options: &RenderOptions) -> PreparedRender {
        let camera_from_world = camera.world_from_camera.inverse();
        let poses = config.world_poses_cached();
        let mut live = Vec::with_capacity(config.frame_count());
        let mut jobs = Vec::new();
        for (i, frame) in config.frames().iter().enumerate() {
            let Some(shape) = &frame.shape else { continue };
            let Some(world) = poses.get(i) else { continue };
            if camera.frame == Some(ry_kin::FrameId(i)) {
                continue;
            }
            live.push(frame.uid);
            let rgba = shape.rgba();
            let alpha = rgba[3] as f32;
            let (mesh, alpha) = match shape.kind {
                ShapeKind::Marker if options.markers => (
                    Some(self.marker_of(shape.size.first().copied().unwrap_or(0.1))),
                    1.0,
                ),
                ShapeKind::Marker | ShapeKind::Camera => continue,
                _ if alpha < 1.0 => match options.transparent {
                    Transparent::Skip => continue,
                    Transparent::Opaque => (self.mesh_of(frame.uid, shape), 1.0),
                    Transparent::Blend => (self.mesh_of(frame.uid, shape), alpha.max(0.0)),
                },
                _ => (self.mesh_of(frame.uid, shape), 1.0),
            };
            let Some(mesh) = mesh else { continue };
            jobs.push(Job {
                mesh,
                camera_from_shape: camera_from_world * world,
                base: [rgba[0] as f32, rgba[1] as f32, rgba[2] as f32],
                // An explicit color wins over the mesh's own vertex colors.
                own_colors: shape.kind == ShapeKind::Marker || shape.color.is_none(),
                seg: i as u32,
                alpha,
            });
        }
        // Forget shapes of frames that are gone.
        if self.cache.len() > live.len() {
            let live: std::collections::HashSet<u64> = live.into_iter().collect();
            self.cache.retain(|uid, _| live.contains(uid));
        }
        PreparedRender {
            camera: camera.clone(),
            options: options.clone(),
            jobs,
        }
    }
}

/// A render with everything taken from the configuration ([`Renderer::prepare`]).
#[derive(Debug)]
pub struct PreparedRender {
    camera: Camera,
    options: RenderOptions,
    jobs: Vec<Job>,
}

impl PreparedRender {
    /// Draws the image: the expensive half of [`Renderer::render`].
    #[must_use]
    pub fn rasterize(self) -> Images {
        let camera = &self.camera;
        let options = &self.options;
        let camera_from_world = camera.world_from_camera.inverse();
        let rot = camera_from_world.rotation.to_rotation_matrix().into_inner();
        let mut scene = Scene::new(camera, Lighting::standard(&rot), options.background);
        build_scene(&mut scene, camera, &self.jobs, options.threads);
        if options.floor && camera.world_from_camera.translation.vector.z > 0.0 {
            push_floor(&mut scene, &camera_from_world);
        }
        if !scene.transparent.is_empty() {
            // Back to front by the farthest vertex, so nearer layers blend last.
            scene.transparent.sort_by(|a, b| {
                let za = 1.0 / a.iz[0].min(a.iz[1]).min(a.iz[2]);
                let zb = 1.0 / b.iz[0].min(b.iz[1]).min(b.iz[2]);
                zb.total_cmp(&za)
            });
        }
        raster::rasterize(&scene, options.threads)
    }
}

fn to_f32(m: &nalgebra::Matrix3<f64>) -> nalgebra::Matrix3<f32> {
    m.map(|x| x as f32)
}

/// One shape to draw: its mesh, pose and colors.
#[derive(Debug)]
struct Job {
    mesh: Arc<TriMesh>,
    camera_from_shape: Isometry3<f64>,
    base: [f32; 3],
    own_colors: bool,
    seg: u32,
    alpha: f32,
}

fn push_mesh(scene: &mut Scene, job: &Job, scratch: &mut Vec<CamVertex>) {
    let mesh = &job.mesh;
    let r = to_f32(&job.camera_from_shape.rotation.to_rotation_matrix().into_inner());
    let t = job.camera_from_shape.translation.vector.map(|x| x as f32);
    let base = Vector3::from(job.base);
    let colors = if job.own_colors {
        mesh.colors.as_deref()
    } else {
        None
    };
    // Each vertex is transformed once, then shared by its triangles.
    scratch.clear();
    scratch.extend(
        mesh.positions
            .iter()
            .zip(&mesh.normals)
            .enumerate()
            .map(|(i, (p, n))| CamVertex {
                p: r * Vector3::from(*p) + t,
                n: r * Vector3::from(*n),
                c: colors
                    .and_then(|cs| cs.get(i))
                    .map_or(base, |c| Vector3::from(*c)),
            }),
    );
    for tri in &mesh.triangles {
        if let (Some(a), Some(b), Some(c)) = (
            scratch.get(tri[0] as usize),
            scratch.get(tri[1] as usize),
            scratch.get(tri[2] as usize),
        ) {
            scene.push([*a, *b, *c], job.seg, job.alpha);
        }
    }
}

/// Builds the scene's triangles from the jobs on `threads` workers (jobs split into
/// groups of about equal triangle counts).
fn build_scene(scene: &mut Scene, camera: &Camera, jobs: &[Job], threads: usize) {
    let workers = if threads == 0 {
        std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
    } else {
        threads
    };
    let total: usize = jobs.iter().map(|j| j.mesh.triangles.len()).sum();
    if workers <= 1 || total < 20_000 {
        let mut scratch = Vec::new();
        for job in jobs {
            push_mesh(scene, job, &mut scratch);
        }
        return;
    }
    let mut groups: Vec<Vec<&Job>> = vec![Vec::new(); workers];
    let mut load = vec![0usize; workers];
    let mut order: Vec<&Job> = jobs.iter().collect();
    order.sort_by_key(|j| std::cmp::Reverse(j.mesh.triangles.len()));
    for job in order {
        let k = (0..workers).min_by_key(|&k| load[k]).unwrap_or(0);
        load[k] += job.mesh.triangles.len();
        groups[k].push(job);
    }
    let lighting = scene.lighting;
    let background = scene.background;
    let parts: Vec<Scene> = std::thread::scope(|s| {
        let handles: Vec<_> = groups
            .iter()
            .map(|group| {
                s.spawn(move || {
                    let mut part = Scene::new(camera, lighting, background);
                    let mut scratch = Vec::new();
                    for job in group {
                        push_mesh(&mut part, job, &mut scratch);
                    }
                    part
                })
            })
            .collect();
        handles.into_iter().filter_map(|h| h.join().ok()).collect()
    });
    for part in parts {
        scene.opaque.extend(part.opaque);
        scene.transparent.extend(part.transparent);
    }
}

fn push_floor(scene: &mut Scene, camera_from_world: &Isometry3<f64>) {
    let r = to_f32(&camera_from_world.rotation.to_rotation_matrix().into_inner());
    let t = camera_from_world.translation.vector.map(|x| x as f32);
    let s = FLOOR_HALF_SIZE;
    let n = r * Vector3::z();
    let c = Vector3::from(FLOOR_COLOR);
    let v = |x: f32, y: f32| CamVertex {
        p: r * Vector3::new(x, y, 0.0) + t,
        n,
        c,
    };
    let (a, b, cc, d) = (v(-s, -s), v(s, -s), v(s, s), v(-s, s));
    scene.push([a, b, cc], SEG_BACKGROUND, 1.0);
    scene.push([a, cc, d], SEG_BACKGROUND, 1.0);
}
