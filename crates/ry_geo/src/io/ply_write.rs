//! PLY output: a mesh as binary little-endian PLY, the compact form the reader (`ply`)
//! reads fastest. Vertices as `float` x, y, z (with `uchar` red, green, blue when the mesh
//! has vertex colors), faces as `uchar` counts and `uint` indices.

use crate::mesh::Mesh;

/// The mesh as binary little-endian PLY bytes (see the module doc).
#[must_use]
pub fn ply_bytes(mesh: &Mesh) -> Vec<u8> {
    let colors = mesh.colors.as_ref().filter(|c| c.len() == mesh.vertices.len());
    let mut header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by robotic-rs\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
        mesh.vertices.len()
    );
    if colors.is_some() {
        header.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    header.push_str(&format!(
        "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        mesh.triangles.len()
    ));
    let mut out = header.into_bytes();
    out.reserve(mesh.vertices.len() * 15 + mesh.triangles.len() * 13);
    for (i, v) in mesh.vertices.iter().enumerate() {
        for c in [v.x, v.y, v.z] {
            out.extend_from_slice(&(c as f32).to_le_bytes());
        }
        if let Some(cs) = colors {
            for c in cs[i] {
                out.push((c.clamp(0.0, 1.0) * 255.0).round() as u8);
            }
        }
    }
    for t in &mesh.triangles {
        out.push(3);
        for i in t {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse_mesh, MeshFormat};
    use nalgebra::Point3;

    #[test]
    fn the_reader_reads_back_what_is_written() {
        let mut m = Mesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.5, 0.0, 0.0),
                Point3::new(0.0, -2.25, 0.5),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let back = parse_mesh(&ply_bytes(&m), MeshFormat::Ply).unwrap();
        assert_eq!(back.vertices, m.vertices);
        assert_eq!(back.triangles, m.triangles);
        m.colors = Some(vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        let back = parse_mesh(&ply_bytes(&m), MeshFormat::Ply).unwrap();
        assert_eq!(back.colors, m.colors);
    }
}
