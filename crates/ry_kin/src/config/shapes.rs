//! What a frame carries besides its pose and joint: its name, shape (type, size, mesh),
//! color, collision flag and mass. Each setter checks what it is given before it changes
//! anything, so a refused call leaves the frame as it was.

use super::{Config, FrameId};
use crate::shape::{Inertia, MeshData, Shape, ShapeKind};
use crate::{check_frame_name, check_vector, KinError, Result};
use std::path::Path;
use std::sync::Arc;

impl Config {
    /// Renames a frame.
    ///
    /// # Errors
    /// [`KinError::InvalidArgument`] for a name `write()` could not write back (see
    /// [`check_frame_name`]).
    pub fn set_frame_name(&mut self, id: FrameId, name: &str) -> Result<()> {
        self.frame(id)?;
        check_frame_name(name)?;
        self.frame_mut(id)?.name = name.to_owned();
        self.structure_changed();
        Ok(())
    }

    /// Gives the frame a shape of this type and size, keeping the color, collision flag
    /// and mesh of a shape it already has.
    ///
    /// # Errors
    /// [`KinError::InvalidArgument`] for a size the type cannot take (wrong count, negative,
    /// not finite, radii larger than the sides; see [`ry_geo::check_size`]).
    pub fn set_shape(&mut self, id: FrameId, kind: ShapeKind, size: Vec<f64>) -> Result<()> {
        let f = self.frame(id)?;
        ry_geo::check_size(kind, &size).map_err(|e| invalid_argument(&f.name, e))?;
        let f = self.frame_mut(id)?;
        match &mut f.shape {
            Some(s) => {
                s.kind = kind;
                s.size = size;
            }
            None => f.shape = Some(Shape::new(kind, size)),
        }
        Ok(())
    }

    /// Sets the color: 1 to 4 values (gray, gray + alpha, RGB, RGBA). A frame without a
    /// shape gets a marker to carry it.
    ///
    /// # Errors
    /// [`KinError::Shape`] for another count, [`KinError::NotFinite`] for NaN or infinity.
    pub fn set_color(&mut self, id: FrameId, color: Vec<f64>) -> Result<()> {
        let f = self.frame(id)?;
        let what = || format!("frame '{}': color", f.name);
        if !(1..=4).contains(&color.len()) {
            return Err(KinError::Shape {
                what: what(),
                expected: "1 to 4 values".into(),
                given: color.len(),
            });
        }
        check_vector(&what(), &color, color.len())?;
        self.frame_mut(id)?
            .shape
            .get_or_insert_with(|| Shape::new(ShapeKind::Marker, Vec::new()))
            .color = Some(color);
        Ok(())
    }

    /// Sets the collision flag: 0 off, > 0 on, −k on but not against the k nearest
    /// ancestor links.
    ///
    /// # Errors
    /// [`KinError::Invalid`] on a frame without a shape, or a non-zero flag on a marker
    /// (which has no geometry to collide with).
    pub fn set_contact(&mut self, id: FrameId, contact: i32) -> Result<()> {
        let f = self.frame_mut(id)?;
        let invalid = |message: String| KinError::Invalid {
            frame: f.name.clone(),
            message,
        };
        match &f.shape {
            Some(s) if s.kind == ShapeKind::Marker && contact != 0 => Err(invalid(format!(
                "a marker cannot be collidable (setContact({contact}))"
            ))),
            None => Err(invalid("setContact needs a shape (call setShape first)".into())),
            Some(_) => {
                if let Some(s) = &mut f.shape {
                    s.contact = contact;
                }
                Ok(())
            }
        }
    }

    /// Sets the mass, with the inertia tensor about the frame origin if given, else the one
    /// RAI derives from the shape ([`Inertia::default_for`]).
    ///
    /// # Errors
    /// [`KinError::NotFinite`] for a NaN or infinite mass or tensor entry.
    pub fn set_mass(&mut self, id: FrameId, mass: f64, tensor: Option<[[f64; 3]; 3]>) -> Result<()> {
        let f = self.frame(id)?;
        check_vector(&format!("frame '{}': mass", f.name), &[mass], 1)?;
        if let Some(t) = &tensor {
            check_vector(
                &format!("frame '{}': inertia tensor", f.name),
                t.as_flattened(),
                9,
            )?;
        }
        let f = self.frame_mut(id)?;
        let mut inertia = Inertia::default_for(mass, f.shape.as_ref());
        if let Some(t) = tensor {
            inertia.tensor = t;
        }
        f.inertia = Some(inertia);
        Ok(())
    }

    /// Makes the shape this mesh: a `mesh`, or a `pointCloud` when it has no triangles; an
    /// `ssCvx` stays one, with the mesh as its core.
    ///
    /// # Errors
    /// [`KinError::InvalidArgument`] for a triangle index past the vertices, a non-finite
    /// vertex or a color count other than the vertex count ([`MeshData::validate`]).
    pub fn set_mesh(&mut self, id: FrameId, mesh: MeshData) -> Result<()> {
        let f = self.frame(id)?;
        mesh.validate().map_err(|e| invalid_argument(&f.name, e))?;
        let s = self
            .frame_mut(id)?
            .shape
            .get_or_insert_with(|| Shape::new(ShapeKind::Mesh, Vec::new()));
        if s.kind != ShapeKind::SsCvx {
            s.kind = if mesh.triangles.is_empty() {
                ShapeKind::PointCloud
            } else {
                ShapeKind::Mesh
            };
        }
        s.mesh = Some(Arc::new(mesh));
        s.mesh_file = None;
        Ok(())
    }

    /// Makes the shape the mesh read from a file, scaled.
    ///
    /// # Errors
    /// [`KinError::Invalid`] when the file cannot be read as a mesh or the scale is zero or
    /// not finite.
    pub fn set_mesh_file(&mut self, id: FrameId, path: &Path, scale: f64) -> Result<()> {
        let f = self.frame(id)?;
        let mesh = crate::mesh::load_mesh(path, [scale; 3]).map_err(|message| KinError::Invalid {
            frame: f.name.clone(),
            message,
        })?;
        let s = self
            .frame_mut(id)?
            .shape
            .get_or_insert_with(|| Shape::new(ShapeKind::Mesh, Vec::new()));
        s.kind = ShapeKind::Mesh;
        s.mesh = Some(mesh);
        s.mesh_file = Some((path.to_path_buf(), [scale; 3]));
        Ok(())
    }
}

fn invalid_argument(frame: &str, e: impl std::fmt::Display) -> KinError {
    KinError::InvalidArgument {
        frame: frame.to_owned(),
        message: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn one_frame() -> (Config, FrameId) {
        let mut c = Config::new();
        let id = c.add_frame("f", None).unwrap();
        (c, id)
    }

    #[test]
    fn a_refused_shape_leaves_the_frame_as_it_was() {
        let (mut c, f) = one_frame();
        c.set_shape(f, ShapeKind::Box, vec![1.0, 2.0, 3.0]).unwrap();
        let e = c.set_shape(f, ShapeKind::Box, vec![1.0, 2.0]).unwrap_err();
        assert!(matches!(e, KinError::InvalidArgument { .. }), "{e}");
        assert!(e.to_string().starts_with("frame 'f': "), "{e}");
        assert!(c.set_shape(f, ShapeKind::Sphere, vec![f64::NAN]).is_err());
        assert!(c
            .set_shape(f, ShapeKind::SsBox, vec![1.0, 1.0, 1.0, 0.6])
            .is_err());
        let s = c.frame(f).unwrap().shape.clone().unwrap();
        assert_eq!((s.kind, s.size), (ShapeKind::Box, vec![1.0, 2.0, 3.0]));
    }

    #[test]
    fn a_new_shape_keeps_color_and_contact() {
        let (mut c, f) = one_frame();
        c.set_shape(f, ShapeKind::Sphere, vec![0.1]).unwrap();
        c.set_color(f, vec![1.0, 0.0, 0.0]).unwrap();
        c.set_contact(f, -2).unwrap();
        c.set_shape(f, ShapeKind::Box, vec![0.1, 0.2, 0.3]).unwrap();
        let s = c.frame(f).unwrap().shape.clone().unwrap();
        assert_eq!((s.color, s.contact), (Some(vec![1.0, 0.0, 0.0]), -2));
    }

    #[test]
    fn colors_take_one_to_four_finite_values() {
        let (mut c, f) = one_frame();
        for col in [
            vec![0.5],
            vec![0.5, 0.2],
            vec![1.0, 0.0, 0.0],
            vec![1.0, 0.0, 0.0, 0.3],
        ] {
            c.set_color(f, col.clone()).unwrap();
            assert_eq!(c.frame(f).unwrap().shape.as_ref().unwrap().color, Some(col));
        }
        // Without a shape the color rides on a marker.
        assert_eq!(
            c.frame(f).unwrap().shape.as_ref().unwrap().kind,
            ShapeKind::Marker
        );
        let e = c.set_color(f, vec![0.0; 5]).unwrap_err().to_string();
        assert_eq!(e, "frame 'f': color: expected 1 to 4 values, given 5");
        assert!(c.set_color(f, vec![]).is_err());
        let e = c.set_color(f, vec![0.0, f64::INFINITY]).unwrap_err();
        assert!(matches!(e, KinError::NotFinite { index: 1, .. }), "{e}");
        assert_eq!(
            c.frame(f).unwrap().shape.as_ref().unwrap().color,
            Some(vec![1.0, 0.0, 0.0, 0.3])
        );
    }

    #[test]
    fn contact_needs_a_shape_with_geometry() {
        let (mut c, f) = one_frame();
        let e = c.set_contact(f, 1).unwrap_err();
        assert!(matches!(e, KinError::Invalid { .. }) && e.to_string().contains("needs a shape"));
        c.set_shape(f, ShapeKind::Marker, vec![0.1]).unwrap();
        assert!(c.set_contact(f, 1).unwrap_err().to_string().contains("marker"));
        c.set_contact(f, 0).unwrap();
        c.set_shape(f, ShapeKind::Sphere, vec![0.1]).unwrap();
        c.set_contact(f, 1).unwrap();
        assert_eq!(c.frame(f).unwrap().shape.as_ref().unwrap().contact, 1);
    }

    #[test]
    fn mass_and_tensor_are_finite() {
        let (mut c, f) = one_frame();
        c.set_mass(f, 2.0, None).unwrap();
        let m = c.frame(f).unwrap().inertia.clone().unwrap();
        // Without a shape: 1e-4 · m · I.
        assert_eq!(m.mass, 2.0);
        assert_eq!(m.tensor[0][0], 2e-4);
        assert_eq!(m.tensor[0][1], 0.0);
        let t = [[1.0, 0.1, 0.0], [0.1, 2.0, 0.0], [0.0, 0.0, 3.0]];
        c.set_mass(f, 0.5, Some(t)).unwrap();
        assert_eq!(c.frame(f).unwrap().inertia.as_ref().unwrap().tensor, t);
        assert!(matches!(
            c.set_mass(f, f64::NAN, None),
            Err(KinError::NotFinite { .. })
        ));
        let mut bad = t;
        bad[2][1] = f64::INFINITY;
        let e = c.set_mass(f, 1.0, Some(bad)).unwrap_err();
        assert!(matches!(e, KinError::NotFinite { index: 7, .. }), "{e}");
        assert_eq!(c.frame(f).unwrap().inertia.as_ref().unwrap().mass, 0.5);
    }

    #[test]
    fn meshes_and_point_clouds() {
        let (mut c, f) = one_frame();
        let v = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        c.set_mesh(f, MeshData::new(v.clone(), vec![[0, 1, 2]]).unwrap())
            .unwrap();
        assert_eq!(c.frame(f).unwrap().shape.as_ref().unwrap().kind, ShapeKind::Mesh);
        c.set_mesh(f, MeshData::new(v.clone(), Vec::new()).unwrap())
            .unwrap();
        assert_eq!(
            c.frame(f).unwrap().shape.as_ref().unwrap().kind,
            ShapeKind::PointCloud
        );
        let bad = MeshData {
            vertices: v,
            triangles: vec![[0, 1, 3]],
            colors: None,
        };
        let e = c.set_mesh(f, bad).unwrap_err();
        assert!(
            matches!(e, KinError::InvalidArgument { .. })
                && e.to_string().contains("triangles refer to vertex 3")
        );
        assert_eq!(
            c.frame(f).unwrap().shape.as_ref().unwrap().kind,
            ShapeKind::PointCloud
        );
    }

    #[test]
    fn names_must_be_writable() {
        let (mut c, f) = one_frame();
        c.set_frame_name(f, "g").unwrap();
        assert_eq!(c.get("g").unwrap(), f);
        assert!(c.set_frame_name(f, "Include").is_err());
        assert!(c.set_frame_name(f, "both ' and \" quotes").is_err());
        assert_eq!(c.frame(f).unwrap().name, "g");
    }
}
