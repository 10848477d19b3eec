//! Renders the Panda scene from its top camera on the CPU and writes the RGB image as a
//! binary PPM (viewable with most image tools).
//!
//! `cargo run -p ry_render --example render [out.ppm]`

use ry_kin::Config;
use ry_render::{Camera, RenderOptions, Renderer};
use std::error::Error;
use std::path::Path;

fn main() -> Result<(), Box<dyn Error>> {
    let mut config = Config::new();
    config.add_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/scenarios/pandaSingle.g"),
        "",
    )?;
    config.ensure_kinematics();
    // The camera frame's focalLength, width, height and zRange attributes define it.
    let camera = Camera::from_frame(&config, config.get("cameraTop")?)?;
    let mut renderer = Renderer::new();
    let images = renderer.render(&config, &camera, &RenderOptions::camera(true));

    let hit = images.depth.iter().filter(|d| **d > 0.0).count();
    println!(
        "{} x {} image, {hit} pixels hit a shape",
        images.width, images.height
    );
    let out = std::env::args().nth(1).unwrap_or_else(|| "render.ppm".into());
    let mut ppm = format!("P6\n{} {}\n255\n", images.width, images.height).into_bytes();
    ppm.extend_from_slice(&images.rgb);
    std::fs::write(&out, ppm)?;
    println!("wrote {out}");
    Ok(())
}
