//! The whole scene as one mesh file (`Config.writeMesh`): every shape with a surface,
//! tessellated as the renderer draws it, in world coordinates, with its color per vertex.

use crate::tessellate::{tessellate, SEGMENTS};
use crate::{RenderError, Result};
use nalgebra::Point3;
use ry_kin::{Config, FrameId};
use std::path::Path;

/// The surfaces of all shapes (markers, cameras and point clouds have none) as one mesh in
/// world coordinates, colored per vertex (a mesh's own colors, else the shape's color).
pub fn world_mesh(config: &mut Config) -> Result<ry_geo::Mesh> {
    config.ensure_kinematics();
    let mut out = ry_geo::Mesh::default();
    let mut colors = Vec::new();
    for (i, f) in config.frames().iter().enumerate() {
        let Some(s) = &f.shape else { continue };
        let Some(m) = tessellate(s, SEGMENTS) else {
            continue;
        };
        let pose = config.world_cached(FrameId(i));
        let base = u32::try_from(out.vertices.len()).map_err(|_| {
            RenderError::Kin(ry_kin::KinError::Unsupported(
                "writeMesh: more than 2^32 vertices".into(),
            ))
        })?;
        let [r, g, b, _] = s.rgba();
        for (k, p) in m.positions.iter().enumerate() {
            out.vertices
                .push(pose * Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])));
            let c = match (&m.colors, s.color.is_some()) {
                (Some(cs), false) => cs.get(k).copied().unwrap_or([r as f32, g as f32, b as f32]),
                _ => [r as f32, g as f32, b as f32],
            };
            colors.push(c);
        }
        out.triangles
            .extend(m.triangles.iter().map(|t| t.map(|v| v + base)));
    }
    out.colors = Some(colors);
    Ok(out)
}

/// Writes [`world_mesh`] as a binary PLY file.
///
/// # Errors
/// The file cannot be written.
pub fn write_world_ply(config: &mut Config, path: &Path) -> Result<()> {
    let m = world_mesh(config)?;
    std::fs::write(path, ry_geo::ply_bytes(&m)).map_err(|e| {
        RenderError::Kin(ry_kin::KinError::Unsupported(format!(
            "writeMesh: cannot write '{}': {e}",
            path.display()
        )))
    })
}
