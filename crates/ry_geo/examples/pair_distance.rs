//! Signed distance, witness points and normal of two shapes (RAI's `pairCollision`).
//!
//! `cargo run -p ry_geo --example pair_distance`

use nalgebra::Isometry3;
use ry_geo::{pair_distance, Collider, GeoError, ShapeKind};

fn main() -> Result<(), GeoError> {
    // A sphere of radius 0.05 and a rounded box 0.4 x 0.2 x 0.1 (corner radius 0.02).
    let sphere = Collider::new(ShapeKind::Sphere, &[0.05], None)?;
    let ss_box = Collider::new(ShapeKind::SsBox, &[0.4, 0.2, 0.1, 0.02], None)?;
    let box_pose = Isometry3::identity();
    for x in [0.3, 0.2, 0.1] {
        let sphere_pose = Isometry3::translation(x, 0.0, 0.0);
        let d = pair_distance(&sphere, &sphere_pose, &ss_box, &box_pose);
        // Negative distance means penetration; the normal points from the box to the sphere.
        println!(
            "sphere at x = {x:.2}: distance {:+.3}, p1 {:?}, p2 {:?}, normal {:?}",
            d.distance,
            d.p1.coords.as_slice(),
            d.p2.coords.as_slice(),
            d.normal.as_slice()
        );
    }
    Ok(())
}
