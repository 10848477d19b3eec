//! Rendered depth against closed-form geometry, RAI's camera conventions, segmentation
//! and back-projection.

#![allow(
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "tests fail loudly on a broken fixture"
)]

use nalgebra::{Point3, Vector3};
use ry_kin::Config;
use ry_render::{Camera, RenderOptions, Renderer, SEG_BACKGROUND};

fn config(text: &str) -> Config {
    let mut c = Config::new();
    c.add_str(text, None, "").expect("test scene parses");
    c.ensure_kinematics();
    c
}

fn camera_of(c: &Config, name: &str) -> Camera {
    Camera::from_frame(c, c.get(name).expect("camera frame")).expect("camera attributes")
}

/// An unrotated camera at z = 2 (so it looks up, along world +z) and a 200 × 100 image.
const UP_CAMERA: &str = "cam: { Q: [0 0 2 1 0 0 0], shape: marker, size: [.1], focalLength: 1, width: 200, height: 100, zRange: [.1 10] }\n";

#[test]
fn fronto_parallel_plane_has_constant_depth() {
    // A 4 × 4 m slab whose lower face is 1.5 m above the camera.
    let c = config(&format!(
        "{UP_CAMERA} slab: {{ Q: [0 0 3.55 1 0 0 0], shape: box, size: [4 4 .1], color: [1 0 0] }}"
    ));
    let img = Renderer::new().render(&c, &camera_of(&c, "cam"), &RenderOptions::camera(true));
    // The slab spans x/z ∈ [−2/1.5, 2/1.5]: wider than the image, so every pixel sees it.
    for d in &img.depth {
        assert!((d - 1.5).abs() < 1e-5, "depth {d}");
    }
    assert!(img.segmentation.iter().all(|&s| s == 1));
}

#[test]
fn box_edges_and_side_face_match_the_pinhole_model() {
    // robotic 0.4.2 renders this box (front face at z = 0.95 in camera coordinates,
    // x ∈ [0.25, 0.35], y ∈ [−0.05, 0.05]) into rows 45..=54, front face in columns
    // 126..=136 at depth 0.95, and its side face x = 0.25 in columns 124 and 125 at depths
    // 1.0204 and 0.9804. Closed form: pixel (v, u) is the ray through (u + 0.5, v + 0.5).
    let c = config(&format!(
        "{UP_CAMERA} b: {{ Q: [.3 0 3 1 0 0 0], shape: box, size: [.1 .1 .1], color: [0 0 1] }}"
    ));
    let img = Renderer::new().render(&c, &camera_of(&c, "cam"), &RenderOptions::camera(true));
    let at = |v: usize, u: usize| img.depth[v * 200 + u];
    let hit: Vec<(usize, usize)> = (0..100)
        .flat_map(|v| (0..200).map(move |u| (v, u)))
        .filter(|&(v, u)| at(v, u) > 0.0)
        .collect();
    let rows: Vec<usize> = hit.iter().map(|p| p.0).collect();
    let cols: Vec<usize> = hit.iter().map(|p| p.1).collect();
    assert_eq!((rows.iter().min(), rows.iter().max()), (Some(&45), Some(&54)));
    assert_eq!((cols.iter().min(), cols.iter().max()), (Some(&124), Some(&136)));
    for u in 126..=136 {
        assert!(
            (at(50, u) - 0.95).abs() < 1e-5,
            "front face at column {u}: {}",
            at(50, u)
        );
    }
    for (u, expected) in [(124usize, 0.25 * 100.0 / 24.5), (125, 0.25 * 100.0 / 25.5)] {
        assert!(
            (f64::from(at(50, u)) - expected).abs() < 1e-5,
            "side face at column {u}: {} vs {expected}",
            at(50, u)
        );
    }
}

#[test]
fn tilted_table_top_matches_ray_plane_intersection() {
    // pandaSingle's table top (z = 0.65) seen from cameraTop; robotic 0.4.2 gives depth
    // 1.3267171 at pixel (180, 320).
    let c = config(
        "cameraTop: { Q: [-0.01 -0.2 1.8 0.2588190451 -0.9659258263 0 0], shape: marker, size: [.1], focalLength: .895, width: 640, height: 360, zRange: [.5 100] }\n\
         table: { Q: [0 0 .6 1 0 0 0], shape: ssBox, size: [2.5 2.5 .1 .02], color: [.3 .3 .3] }",
    );
    let cam = camera_of(&c, "cameraTop");
    let img = Renderer::new().render(&c, &cam, &RenderOptions::camera(true));
    let [fx, fy, cx, cy] = cam.fxycxy();
    let origin = cam.world_from_camera.translation.vector;
    for (v, u) in [
        (180usize, 320usize),
        (300, 100),
        (100, 500),
        (200, 600),
        (60, 320),
    ] {
        let ray_cam = Vector3::new((u as f64 + 0.5 - cx) / fx, (v as f64 + 0.5 - cy) / fy, 1.0);
        let ray = cam.world_from_camera.rotation * ray_cam;
        // Depth is the camera z of the hit: the ray scaled so its camera z is 1.
        let depth = (0.65 - origin.z) / ray.z;
        let got = f64::from(img.depth[v * 640 + u]);
        assert!((got - depth).abs() < 1e-4, "pixel ({v}, {u}): {got} vs {depth}");
    }
    assert!((f64::from(img.depth[180 * 640 + 320]) - 1.326_717_1).abs() < 1e-4);
    assert_eq!(img.segmentation[180 * 640 + 320], 1);
}

#[test]
fn back_projection_lands_on_the_surface() {
    let c = config(
        "cam: { Q: [0 -1 1.5 1 0 0 0], shape: marker, size: [.1], focalLength: 1, width: 160, height: 120, zRange: [.1 10] }\n\
         wall: { Q: \"t(0 1 0) d(30 1 0 0)\", shape: box, size: [6 6 .02], color: [1 1 1] }",
    );
    let mut c = c;
    // Point the camera at the wall.
    let cam = Camera::new(nalgebra::Isometry3::identity(), 160, 120, 1.0, [0.1, 10.0])
        .unwrap()
        .looking_at(Point3::new(0.0, -1.0, 1.5), Point3::new(0.0, 1.0, 0.0));
    c.ensure_kinematics();
    let img = Renderer::new().render(
        &c,
        &cam,
        &RenderOptions {
            floor: false,
            ..RenderOptions::camera(true)
        },
    );
    let wall = c.world(c.get("wall").unwrap()).unwrap();
    let normal = wall.rotation * Vector3::z();
    let mut seen = 0;
    for v in 0..120 {
        for u in 0..160 {
            let d = f64::from(img.depth[v * 160 + u]);
            if d <= 0.0 {
                continue;
            }
            seen += 1;
            let p = cam.unproject(u as f64 + 0.5, v as f64 + 0.5, d);
            let off = (p - wall.translation.vector).coords.dot(&normal).abs();
            // Either face of the 2 cm slab.
            assert!(
                (off - 0.01).abs() < 1e-4,
                "pixel ({v}, {u}) lies {off} m from the wall's mid-plane"
            );
        }
    }
    assert!(seen > 160 * 120 / 2);
}

#[test]
fn sphere_depth_at_its_centre() {
    let c = config(&format!(
        "{UP_CAMERA} s: {{ Q: [0 0 3 1 0 0 0], shape: sphere, size: [.2], color: [1 1 0] }}"
    ));
    let img = Renderer::new().render(&c, &camera_of(&c, "cam"), &RenderOptions::camera(true));
    // Ray through pixel (50, 100) is 0.005 rad off the axis: depth ≈ 1 − 0.2.
    let d = f64::from(img.depth[50 * 200 + 100]);
    assert!((d - 0.8).abs() < 0.2 * 0.01, "sphere front at {d}");
    // Silhouette radius: r / sqrt(D² − r²) · f pixels.
    let expected = 0.2 / (1.0f64 - 0.04).sqrt() * 100.0;
    let width = (0..200).filter(|&u| img.depth[50 * 200 + u] > 0.0).count() as f64;
    assert!(
        (width - 2.0 * expected).abs() <= 3.0,
        "silhouette {width} px vs {}",
        2.0 * expected
    );
}

#[test]
fn z_range_clips_near_and_far() {
    let scene = |z: f64| {
        config(&format!(
            "{UP_CAMERA} b: {{ Q: [0 0 {z} 1 0 0 0], shape: box, size: [.5 .5 .01], color: [1 1 1] }}"
        ))
    };
    let centre = |c: &Config| {
        Renderer::new()
            .render(c, &camera_of(c, "cam"), &RenderOptions::camera(true))
            .depth[50 * 200 + 100]
    };
    assert_eq!(centre(&scene(2.05)), -1.0, "nearer than zRange[0] = 0.1");
    assert!((centre(&scene(3.0)) - 0.995).abs() < 1e-5);
    assert_eq!(centre(&scene(12.5)), -1.0, "beyond zRange[1] = 10");
}

#[test]
fn floor_and_transparency_rules() {
    // Looking straight down from 3 m: the floor at depth 3, background in segmentation;
    // an alpha 0.5 box is not drawn by CameraView, drawn with visualsOnly=False.
    let text = "cam: { Q: [0 0 3 0 1 0 0], shape: marker, size: [.1], focalLength: 1, width: 100, height: 100, zRange: [.1 10] }\n\
                ghost: { Q: [0 0 1 1 0 0 0], shape: box, size: [.4 .4 .4], color: [1 0 0 .5] }\n\
                mark: { Q: [.5 .5 1 1 0 0 0], shape: marker, size: [.3] }";
    let c = config(text);
    let cam = camera_of(&c, "cam");
    let mut r = Renderer::new();
    let visual = r.render(&c, &cam, &RenderOptions::camera(true));
    assert!((visual.depth[50 * 100 + 50] - 3.0).abs() < 1e-5);
    assert_eq!(visual.segmentation[50 * 100 + 50], SEG_BACKGROUND);
    // The floor's lit color comes out near robotic's (107, 121, 134).
    let px = &visual.rgb[(50 * 100 + 50) * 3..(50 * 100 + 50) * 3 + 3];
    for (got, want) in px.iter().zip([107u8, 121, 134]) {
        assert!(
            (i32::from(*got) - i32::from(want)).abs() <= 8,
            "floor color {px:?}"
        );
    }
    let all = r.render(&c, &cam, &RenderOptions::camera(false));
    assert!((all.depth[50 * 100 + 50] - 1.8).abs() < 1e-5);
    assert_eq!(all.segmentation[50 * 100 + 50], 1);
    let viewer = r.render(&c, &cam, &RenderOptions::viewer());
    // Blended: depth and segmentation see through it, the color is reddened.
    assert!((viewer.depth[50 * 100 + 50] - 3.0).abs() < 1e-5);
    let p = &viewer.rgb[(50 * 100 + 50) * 3..(50 * 100 + 50) * 3 + 3];
    assert!(p[0] > p[1] + 40 && p[0] > p[2] + 40, "blended color {p:?}");
    // The marker's axes are drawn in the viewer image only.
    let marker_pixels = |img: &ry_render::Images| {
        (0..100 * 100)
            .filter(|&i| img.depth[i] > 0.0 && img.depth[i] < 2.5)
            .count()
    };
    assert!(marker_pixels(&viewer) > 0);
}

#[test]
fn threads_do_not_change_the_image() {
    let text = "cam: { Q: \"t(1 -2 2) d(-120 1 0 0)\", shape: marker, size: [.1], focalLength: 1, width: 97, height: 61, zRange: [.1 10] }\n\
                a: { Q: [0 0 .5 1 0 0 0], shape: capsule, size: [.4 .1], color: [1 0 1] }\n\
                b: { Q: [.3 .2 .4 1 0 0 0], shape: cylinder, size: [.3 .15], color: [0 1 1] }\n\
                c: { Q: [-.3 .1 .2 1 0 0 0], shape: ssBox, size: [.3 .2 .1 .02], color: [1 .5 0] }";
    let c = config(text);
    let cam = camera_of(&c, "cam");
    let one = Renderer::new().render(
        &c,
        &cam,
        &RenderOptions {
            threads: 1,
            ..RenderOptions::camera(true)
        },
    );
    let two = Renderer::new().render(
        &c,
        &cam,
        &RenderOptions {
            threads: 3,
            ..RenderOptions::camera(true)
        },
    );
    assert_eq!(one, two);
    assert!(one.segmentation.contains(&1) && one.segmentation.contains(&3));
}

#[test]
fn shared_edges_leave_no_cracks() {
    // A thin plate seen from below: its lower face's two triangles share a diagonal
    // through the image; every pixel of the face must see the lower face (0.29), none
    // the upper face (0.31) through a crack.
    let c = config(
        "cam: { Q: [0 0 .2 1 0 0 0], shape: marker, size: [.1], focalLength: 1, width: 200, height: 100, zRange: [.1 10] }\n\
         plate: { Q: [0 0 .5 1 0 0 0], shape: box, size: [.4 .4 .02], color: [1 1 1] }",
    );
    let img = Renderer::new().render(&c, &camera_of(&c, "cam"), &RenderOptions::camera(true));
    // The face spans columns 100 ± 0.2 / 0.29 · 100 ≈ 31..=169 and every row; the upper
    // face is culled, so a crack would show the background.
    let face: Vec<f32> = (0..100)
        .flat_map(|v| (35..166).map(move |u| (v, u)))
        .map(|(v, u)| img.depth[v * 200 + u])
        .collect();
    assert!(
        face.iter().all(|d| (d - 0.29).abs() < 1e-5),
        "cracks: {} pixels miss the lower face",
        face.iter().filter(|d| (**d - 0.29).abs() >= 1e-5).count()
    );
}

#[test]
fn back_faces_are_culled_as_in_robotic() {
    // robotic 0.4.2: a camera inside a box or a sphere sees none of it (depth -1 in every
    // pixel), and where the near plane cuts a closed shape it shows what lies behind.
    let inside = config(&format!("{UP_CAMERA} b: {{ Q: [0 0 2 1 0 0 0], shape: box, size: [1 1 1], color: [1 0 0] }} s: {{ Q: [0 0 2 1 0 0 0], shape: sphere, size: [.3], color: [0 1 0] }}"));
    let img = Renderer::new().render(&inside, &camera_of(&inside, "cam"), &RenderOptions::camera(true));
    assert!(img.depth.iter().all(|&d| d == -1.0));
    assert!(img.segmentation.iter().all(|&s| s == SEG_BACKGROUND));
    // A box whose lower face (z = 2.05) is nearer than zRange's .1 and whose upper face is
    // at 2.45; a slab behind it with its lower face at 3.5 (depth 1.5).
    let cut = config(&format!(
        "{UP_CAMERA} b: {{ Q: [0 0 2.25 1 0 0 0], shape: box, size: [4 4 .4], color: [1 0 0] }} slab: {{ Q: [0 0 3.55 1 0 0 0], shape: box, size: [8 8 .1], color: [0 0 1] }}"
    ));
    let img = Renderer::new().render(&cut, &camera_of(&cut, "cam"), &RenderOptions::camera(true));
    assert!(img.depth.iter().all(|&d| (d - 1.5).abs() < 1e-5));
    assert!(img.segmentation.iter().all(|&s| s == 2));
}
