//! COLLADA (`.dae`): the triangle geometry of the visual scene, flattened into one mesh.
//!
//! Read: `<triangles>`, `<polylist>` and `<polygons>` (fan-triangulated) of every
//! `<geometry><mesh>` that the scene instances, placed by the accumulated `<node>`
//! transforms (`matrix`, `translate`, `rotate`, `scale`, nested nodes and
//! `<instance_node>`), scaled by `<asset><unit meter>` and turned to Z up when
//! `<up_axis>` says `X_UP` or `Y_UP`. Each primitive's material (`material` symbol →
//! `<bind_material>` → `<material>` → `<effect>`) gives its diffuse color, stored per
//! vertex; vertices of uncolored primitives then get RAI's default gray 0.8. A file
//! without a scene contributes every geometry untransformed.
//!
//! Ignored: lines and line strips, triangle strips and fans, textures, normals and
//! texture coordinates, skinning and morphing controllers, and `<ph>` holes (their outer
//! `<p>` is kept).
//!
//! The XML is parsed by `roxmltree` (DTDs refused). Instancing can multiply work
//! exponentially (40 nodes, each instancing the next twice, make 2^40 copies), so the
//! reader keeps a budget: at most [`MAX_NODE_VISITS`] node instances, [`MAX_VERTICES`]
//! vertices and [`MAX_TRIANGLES`] triangles in the result, and nodes nested at most
//! [`MAX_NODE_DEPTH`] deep. Each geometry's arrays are parsed once, however often it is
//! instanced; index arithmetic from attributes (`offset`, `stride`) is checked.

use super::{push_fan, ParseError, DEFAULT_GRAY};
use crate::mesh::Mesh;
use nalgebra::{Matrix4, Point3, Vector3, Vector4};
use roxmltree::{Document, Node, NodeId};
use std::collections::HashMap;
use std::rc::Rc;

/// Nodes nested deeper than this (through `<node>` or `<instance_node>`) are taken as a cycle.
const MAX_NODE_DEPTH: usize = 64;
/// The most node instances one file may expand to (scenes of robot parts have hundreds).
const MAX_NODE_VISITS: usize = 1 << 16;
/// The most vertices of the flattened mesh (2^24: 400 MB of vertices and colors).
const MAX_VERTICES: usize = 1 << 24;
/// The most triangles of the flattened mesh.
const MAX_TRIANGLES: usize = 1 << 25;

pub(super) fn parse(bytes: &[u8]) -> Result<Mesh, ParseError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ParseError::byte(e.valid_up_to(), "a COLLADA file must be UTF-8 text"))?;
    let doc = Document::parse(text).map_err(|e| {
        let pos = e.pos();
        ParseError::at(pos.row as usize, pos.col as usize, format!("XML: {e}"))
    })?;
    Reader::new(&doc)?.read()
}

/// An error at an element's start tag.
fn error(node: Node<'_, '_>, message: impl Into<String>) -> ParseError {
    let pos = node.document().text_pos_at(node.range().start);
    ParseError::at(pos.row as usize, pos.col as usize, message)
}

fn name<'a>(node: Node<'a, '_>) -> &'a str {
    node.tag_name().name()
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.is_element() && name(*c) == tag)
}

fn children_named<'a, 'i: 'a>(node: Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children().filter(move |c| c.is_element() && name(*c) == tag)
}

/// The whitespace-separated tokens of an element's text (all its text children:
/// comments may split a number list).
fn tokens<'a>(node: Node<'a, '_>) -> impl Iterator<Item = &'a str> {
    node.children()
        .filter(|c| c.is_text())
        .filter_map(|c| c.text())
        .flat_map(str::split_ascii_whitespace)
}

/// The numbers of an element's text, all finite.
fn numbers(node: Node<'_, '_>) -> Result<Vec<f64>, ParseError> {
    tokens(node)
        .map(|token| match token.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(error(
                node,
                format!("<{}>: '{token}' is not a finite number", name(node)),
            )),
        })
        .collect()
}

/// The vertex indices of an element's text.
fn indices(node: Node<'_, '_>) -> Result<Vec<u32>, ParseError> {
    tokens(node)
        .map(|token| {
            token
                .parse::<u32>()
                .map_err(|_| error(node, format!("<{}>: '{token}' is not a vertex index", name(node))))
        })
        .collect()
}

/// A non-negative integer attribute (`None` when absent).
fn usize_attribute(node: Node<'_, '_>, key: &str) -> Result<Option<usize>, ParseError> {
    node.attribute(key)
        .map(|v| {
            v.trim().parse::<usize>().map_err(|_| {
                error(
                    node,
                    format!("<{} {key}=\"{v}\">: not a non-negative integer", name(node)),
                )
            })
        })
        .transpose()
}

/// One primitive of a geometry, parsed once however often the geometry is instanced.
#[derive(Debug)]
struct Primitive<'a, 'i> {
    node: Node<'a, 'i>,
    /// The positions of its VERTEX source, in file units.
    points: Rc<Vec<[f64; 3]>>,
    /// Polygon corners as position indices (each checked against `points`), polygon by polygon.
    corners: Vec<u32>,
    /// The corner count of each polygon.
    sizes: Vec<u32>,
    /// How many distinct positions the corners use (the vertices one instance adds).
    distinct: usize,
    /// How many triangles one instance adds.
    triangle_count: usize,
    material: Option<&'a str>,
}

struct Reader<'a, 'i> {
    by_id: HashMap<&'a str, Node<'a, 'i>>,
    root: Node<'a, 'i>,
    /// Unit scale and up-axis rotation, applied to every instance.
    root_transform: Matrix4<f64>,
    geometries: HashMap<NodeId, Rc<Vec<Primitive<'a, 'i>>>>,
    sources: HashMap<NodeId, Rc<Vec<[f64; 3]>>>,
    visits: usize,
    vertices: Vec<Point3<f64>>,
    colors: Vec<[f32; 3]>,
    any_color: bool,
    triangles: Vec<[u32; 3]>,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn new(doc: &'a Document<'i>) -> Result<Self, ParseError> {
        let root = doc.root_element();
        if name(root) != "COLLADA" {
            return Err(error(
                root,
                format!("the root element is <{}>, not <COLLADA>", name(root)),
            ));
        }
        let mut by_id = HashMap::new();
        for node in doc.descendants().filter(Node::is_element) {
            if let Some(id) = node.attribute("id") {
                by_id.entry(id).or_insert(node);
            }
        }
        let mut meter = 1.0;
        let mut up = Matrix4::identity();
        if let Some(asset) = child(root, "asset") {
            if let Some(unit) = child(asset, "unit") {
                if let Some(m) = unit.attribute("meter") {
                    meter = m
                        .trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|m| m.is_finite() && *m > 0.0)
                        .ok_or_else(|| error(unit, format!("<unit meter=\"{m}\">: not a positive number")))?;
                }
            }
            if let Some(axis) = child(asset, "up_axis") {
                let text: String = tokens(axis).collect();
                // Maps the file's (right, up, in) axes onto Z_UP's (+x, +z, -y).
                up = match text.as_str() {
                    "Z_UP" | "" => Matrix4::identity(),
                    "Y_UP" => Matrix4::new(
                        1.0, 0.0, 0.0, 0.0, //
                        0.0, 0.0, -1.0, 0.0, //
                        0.0, 1.0, 0.0, 0.0, //
                        0.0, 0.0, 0.0, 1.0,
                    ),
                    "X_UP" => Matrix4::new(
                        0.0, -1.0, 0.0, 0.0, //
                        0.0, 0.0, -1.0, 0.0, //
                        1.0, 0.0, 0.0, 0.0, //
                        0.0, 0.0, 0.0, 1.0,
                    ),
                    other => return Err(error(axis, format!("unknown <up_axis> '{other}'"))),
                };
            }
        }
        Ok(Self {
            by_id,
            root,
            root_transform: up * Matrix4::new_scaling(meter),
            geometries: HashMap::new(),
            sources: HashMap::new(),
            visits: 0,
            vertices: Vec::new(),
            colors: Vec::new(),
            any_color: false,
            triangles: Vec::new(),
        })
    }

    fn lookup(&self, url: &str) -> Option<Node<'a, 'i>> {
        self.by_id.get(url.strip_prefix('#').unwrap_or(url)).copied()
    }

    fn read(mut self) -> Result<Mesh, ParseError> {
        let root = self.root;
        let scene = child(root, "scene")
            .and_then(|s| child(s, "instance_visual_scene"))
            .and_then(|i| i.attribute("url"))
            .and_then(|url| self.lookup(url))
            .or_else(|| child(root, "library_visual_scenes").and_then(|l| child(l, "visual_scene")));
        let t = self.root_transform;
        match scene {
            Some(scene) => {
                for node in children_named(scene, "node") {
                    self.node(node, &t, 0)?;
                }
            }
            None => {
                for library in children_named(root, "library_geometries") {
                    for g in children_named(library, "geometry") {
                        self.instance(g, &t, &HashMap::new())?;
                    }
                }
            }
        }
        let colors = self.any_color.then_some(self.colors);
        Ok(Mesh {
            vertices: self.vertices,
            triangles: self.triangles,
            colors,
        })
    }

    fn node(&mut self, node: Node<'a, 'i>, parent: &Matrix4<f64>, depth: usize) -> Result<(), ParseError> {
        if depth > MAX_NODE_DEPTH {
            return Err(error(
                node,
                format!("nodes nested deeper than {MAX_NODE_DEPTH} levels (an <instance_node> cycle?)"),
            ));
        }
        self.visits += 1;
        if self.visits > MAX_NODE_VISITS {
            return Err(error(
                node,
                format!("the scene expands to more than {MAX_NODE_VISITS} node instances (nodes instancing nodes many times over)"),
            ));
        }
        let mut t = *parent;
        for c in node.children().filter(Node::is_element) {
            if let Some(local) = local_transform(c)? {
                t *= local;
            }
        }
        for c in node.children().filter(Node::is_element) {
            match name(c) {
                "instance_geometry" => {
                    let url = c.attribute("url").unwrap_or_default();
                    let geometry = self.lookup(url).ok_or_else(|| {
                        error(
                            c,
                            format!("<instance_geometry url=\"{url}\">: no element with that id"),
                        )
                    })?;
                    let bindings = self.material_bindings(c);
                    self.instance(geometry, &t, &bindings)
                        .map_err(|e| annotate(e, c))?;
                }
                "node" => self.node(c, &t, depth + 1)?,
                "instance_node" => {
                    let url = c.attribute("url").unwrap_or_default();
                    let target = self.lookup(url).ok_or_else(|| {
                        error(
                            c,
                            format!("<instance_node url=\"{url}\">: no element with that id"),
                        )
                    })?;
                    self.node(target, &t, depth + 1)?;
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// `symbol → material` of an instance's `<bind_material>`.
    fn material_bindings(&self, instance: Node<'a, 'i>) -> HashMap<&'a str, Node<'a, 'i>> {
        let mut out = HashMap::new();
        let Some(bind) = child(instance, "bind_material") else {
            return out;
        };
        for tc in children_named(bind, "technique_common") {
            for im in children_named(tc, "instance_material") {
                if let (Some(symbol), Some(target)) = (im.attribute("symbol"), im.attribute("target")) {
                    if let Some(m) = self.lookup(target) {
                        out.insert(symbol, m);
                    }
                }
            }
        }
        out
    }

    /// The diffuse color of a material (through its effect), if it has a plain color.
    fn material_color(&self, material: Node<'a, 'i>) -> Option<[f32; 3]> {
        let effect = child(material, "instance_effect")
            .and_then(|ie| ie.attribute("url"))
            .and_then(|url| self.lookup(url))?;
        let technique = child(child(effect, "profile_COMMON")?, "technique")?;
        let shading = technique
            .children()
            .find(|c| c.is_element() && matches!(name(*c), "phong" | "lambert" | "blinn" | "constant"))?;
        let slot = child(shading, "diffuse").or_else(|| child(shading, "emission"))?;
        match numbers(child(slot, "color")?).ok()?.as_slice() {
            [r, g, b, ..] => Some([*r as f32, *g as f32, *b as f32]),
            _ => None,
        }
    }

    /// Adds one instance of a geometry under transform `t`.
    fn instance(
        &mut self,
        geometry: Node<'a, 'i>,
        t: &Matrix4<f64>,
        bindings: &HashMap<&'a str, Node<'a, 'i>>,
    ) -> Result<(), ParseError> {
        let primitives = match self.geometries.get(&geometry.id()) {
            Some(p) => Rc::clone(p),
            None => {
                let parsed = Rc::new(self.primitives(geometry)?);
                self.geometries.insert(geometry.id(), Rc::clone(&parsed));
                parsed
            }
        };
        let flip = t.fixed_view::<3, 3>(0, 0).determinant() < 0.0;
        for prim in primitives.iter() {
            let vertices_after = self.vertices.len().saturating_add(prim.distinct);
            let triangles_after = self.triangles.len().saturating_add(prim.triangle_count);
            if vertices_after > MAX_VERTICES || triangles_after > MAX_TRIANGLES {
                return Err(error(
                    prim.node,
                    format!(
                        "the scene instances more than {MAX_VERTICES} vertices or {MAX_TRIANGLES} triangles (this instance would make {vertices_after} and {triangles_after})"
                    ),
                ));
            }
            let color = prim
                .material
                .and_then(|symbol| bindings.get(symbol).copied().or_else(|| self.lookup(symbol)))
                .and_then(|m| self.material_color(m));
            // Vertices are shared within a primitive instance: position index → output index.
            let mut remap: HashMap<u32, u32> = HashMap::with_capacity(prim.distinct);
            let mut local: Vec<u32> = Vec::new();
            let mut corners = prim.corners.as_slice();
            for &size in &prim.sizes {
                let (polygon, rest) = corners.split_at(corners.len().min(size as usize));
                corners = rest;
                local.clear();
                for &pi in polygon {
                    let out = match remap.get(&pi) {
                        Some(&o) => o,
                        None => {
                            let [x, y, z] = prim.points.get(pi as usize).copied().unwrap_or_default();
                            let w = t * Vector4::new(x, y, z, 1.0);
                            if !(w.x.is_finite() && w.y.is_finite() && w.z.is_finite()) {
                                return Err(error(
                                    prim.node,
                                    format!(
                                        "<{}>: point {pi} is not finite after the node transforms",
                                        name(prim.node)
                                    ),
                                ));
                            }
                            // In range: the budget above keeps the count below 2^32.
                            let o = self.vertices.len() as u32;
                            self.vertices.push(Point3::new(w.x, w.y, w.z));
                            self.colors.push(color.unwrap_or(DEFAULT_GRAY));
                            remap.insert(pi, o);
                            o
                        }
                    };
                    local.push(out);
                }
                if local.len() >= 3 {
                    let first = self.triangles.len();
                    push_fan(&mut self.triangles, &local);
                    if flip {
                        for tri in self.triangles.get_mut(first..).unwrap_or_default() {
                            tri.swap(1, 2);
                        }
                    }
                }
            }
            self.any_color |= color.is_some();
        }
        Ok(())
    }

    /// The polygon primitives of a `<geometry>` (none for `convex_mesh`, `spline`, `brep`).
    fn primitives(&mut self, geometry: Node<'a, 'i>) -> Result<Vec<Primitive<'a, 'i>>, ParseError> {
        let Some(mesh) = child(geometry, "mesh") else {
            return Ok(Vec::new());
        };
        let mut out = Vec::new();
        for prim in mesh.children().filter(Node::is_element) {
            let kind = name(prim);
            if matches!(kind, "triangles" | "polylist" | "polygons") {
                out.push(self.primitive(prim, kind)?);
            }
        }
        Ok(out)
    }

    /// One `<triangles>`, `<polylist>` or `<polygons>` element: its VERTEX source's points
    /// and its polygons, every corner checked against those points.
    fn primitive(&mut self, prim: Node<'a, 'i>, kind: &str) -> Result<Primitive<'a, 'i>, ParseError> {
        let inputs: Vec<Node<'a, 'i>> = children_named(prim, "input").collect();
        let mut max_offset = 0usize;
        for &input in &inputs {
            max_offset = max_offset.max(usize_attribute(input, "offset")?.unwrap_or(0));
        }
        let stride = max_offset
            .checked_add(1)
            .ok_or_else(|| error(prim, format!("<{kind}>: input offset {max_offset} is too large")))?;
        let vertex_input = inputs
            .iter()
            .copied()
            .find(|i| i.attribute("semantic") == Some("VERTEX"))
            .ok_or_else(|| error(prim, format!("<{kind}> without a VERTEX input")))?;
        let offset = usize_attribute(vertex_input, "offset")?.unwrap_or(0);
        let url = vertex_input.attribute("source").unwrap_or_default();
        let vertices = self
            .lookup(url)
            .ok_or_else(|| error(vertex_input, format!("VERTEX source '{url}' not found")))?;
        let points = self.positions_of(vertices)?;
        let (corners, sizes) = polygons(prim, kind, stride, offset)?;
        if let Some(&bad) = corners.iter().find(|&&pi| pi as usize >= points.len()) {
            return Err(error(
                prim,
                format!(
                    "<{kind}>: vertex index {bad} but the source has {} points",
                    points.len()
                ),
            ));
        }
        let mut used = corners.clone();
        used.sort_unstable();
        used.dedup();
        let triangle_count = sizes.iter().map(|&n| (n as usize).saturating_sub(2)).sum();
        Ok(Primitive {
            node: prim,
            points,
            corners,
            sizes,
            distinct: used.len(),
            triangle_count,
            material: prim.attribute("material"),
        })
    }

    /// The points of the POSITION source of a `<vertices>` element.
    fn positions_of(&mut self, vertices: Node<'a, 'i>) -> Result<Rc<Vec<[f64; 3]>>, ParseError> {
        let input = children_named(vertices, "input")
            .find(|i| i.attribute("semantic") == Some("POSITION"))
            .ok_or_else(|| error(vertices, "<vertices> without a POSITION input"))?;
        let url = input.attribute("source").unwrap_or_default();
        let source = self
            .lookup(url)
            .ok_or_else(|| error(input, format!("POSITION source '{url}' not found")))?;
        if let Some(points) = self.sources.get(&source.id()) {
            return Ok(Rc::clone(points));
        }
        let points = Rc::new(source_points(source)?);
        self.sources.insert(source.id(), Rc::clone(&points));
        Ok(points)
    }
}

/// The points of a `<source>`: its `<float_array>` read through its accessor's offset and stride.
fn source_points(source: Node<'_, '_>) -> Result<Vec<[f64; 3]>, ParseError> {
    let array = child(source, "float_array")
        .ok_or_else(|| error(source, "a POSITION <source> without <float_array>"))?;
    let values = numbers(array)?;
    let accessor = child(source, "technique_common").and_then(|tc| child(tc, "accessor"));
    let (stride, offset) = match accessor {
        Some(a) => (
            usize_attribute(a, "stride")?.unwrap_or(3),
            usize_attribute(a, "offset")?.unwrap_or(0),
        ),
        None => (3, 0),
    };
    if stride < 3 {
        return Err(error(
            source,
            format!("POSITION accessor stride {stride}: needs at least 3 (x y z)"),
        ));
    }
    let values = values.get(offset..).unwrap_or_default();
    Ok(values
        .chunks(stride)
        .filter_map(|c| match c {
            [x, y, z, ..] => Some([*x, *y, *z]),
            _ => None,
        })
        .collect())
}

/// The transform of a `<matrix>`, `<translate>`, `<scale>` or `<rotate>` child of a node.
fn local_transform(c: Node<'_, '_>) -> Result<Option<Matrix4<f64>>, ParseError> {
    let count_error = |needed: usize, found: usize| {
        error(c, format!("<{}> needs {needed} numbers, found {found}", name(c)))
    };
    Ok(match name(c) {
        "matrix" => {
            let m = numbers(c)?;
            let m: [f64; 16] = m.try_into().map_err(|m: Vec<f64>| count_error(16, m.len()))?;
            Some(Matrix4::from_row_slice(&m))
        }
        "translate" => match numbers(c)?.as_slice() {
            [x, y, z] => Some(Matrix4::new_translation(&Vector3::new(*x, *y, *z))),
            other => return Err(count_error(3, other.len())),
        },
        "scale" => match numbers(c)?.as_slice() {
            [x, y, z] => Some(Matrix4::new_nonuniform_scaling(&Vector3::new(*x, *y, *z))),
            other => return Err(count_error(3, other.len())),
        },
        "rotate" => match numbers(c)?.as_slice() {
            [x, y, z, degrees] => nalgebra::Unit::try_new(Vector3::new(*x, *y, *z), 1e-12).map(|axis| {
                nalgebra::Rotation3::from_axis_angle(&axis, degrees.to_radians()).to_homogeneous()
            }),
            other => return Err(count_error(4, other.len())),
        },
        _ => None,
    })
}

/// Names the instance that led to an error inside a shared geometry.
fn annotate(mut e: ParseError, instance: Node<'_, '_>) -> ParseError {
    let pos = instance.document().text_pos_at(instance.range().start);
    e.message = format!("{} (instanced at line {})", e.message, pos.row);
    e
}

/// The polygons of a primitive as point indices (`corners`, all polygons in a row) and
/// corner counts (`sizes`): `<p>` holds index tuples of `stride` entries whose VERTEX
/// entry is at `offset` (corner k is at k·stride + offset).
fn polygons(
    prim: Node<'_, '_>,
    kind: &str,
    stride: usize,
    offset: usize,
) -> Result<(Vec<u32>, Vec<u32>), ParseError> {
    let corner = |p: &[u32], k: usize| {
        k.checked_mul(stride)
            .and_then(|i| i.checked_add(offset))
            .and_then(|i| p.get(i))
            .copied()
    };
    let mut corners: Vec<u32> = Vec::new();
    let mut sizes: Vec<u32> = Vec::new();
    let mut push = |corners_of: &mut dyn Iterator<Item = u32>| {
        let before = corners.len();
        corners.extend(corners_of);
        sizes.push((corners.len() - before) as u32);
    };
    match kind {
        "triangles" => {
            if let Some(p) = child(prim, "p") {
                let idx = indices(p)?;
                for tri in 0..idx.len() / stride / 3 {
                    push(&mut (0..3).filter_map(|k| corner(&idx, 3 * tri + k)));
                }
            }
        }
        "polylist" => {
            let counts = match child(prim, "vcount") {
                Some(v) => indices(v)?,
                None => Vec::new(),
            };
            let idx = match child(prim, "p") {
                Some(p) => indices(p)?,
                None => Vec::new(),
            };
            let tuples = idx.len() / stride;
            let mut next = 0usize;
            for &n in &counts {
                let end = next.saturating_add(n as usize);
                if end > tuples {
                    return Err(error(
                        prim,
                        format!("<polylist>: <vcount> asks for {end} corners but <p> holds {tuples}"),
                    ));
                }
                push(&mut (next..end).filter_map(|k| corner(&idx, k)));
                next = end;
            }
        }
        _ => {
            for c in prim.children().filter(Node::is_element) {
                let p = match name(c) {
                    "p" => Some(c),
                    "ph" => child(c, "p"),
                    _ => None,
                };
                if let Some(p) = p {
                    let idx = indices(p)?;
                    push(&mut (0..idx.len() / stride).filter_map(|k| corner(&idx, k)));
                }
            }
        }
    }
    Ok((corners, sizes))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_NODES: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_effects>
    <effect id="red-fx"><profile_COMMON><technique sid="common"><phong>
      <diffuse><color sid="diffuse">1 0 0 1</color></diffuse>
    </phong></technique></profile_COMMON></effect>
  </library_effects>
  <library_materials><material id="red"><instance_effect url="#red-fx"/></material></library_materials>
  <library_geometries>
    <geometry id="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-arr" count="12">0 0 0 100 0 0 0 100 0 <!-- split --> 0 0 100</float_array>
        <technique_common><accessor source="#tri-arr" count="4" stride="3"/></technique_common></source>
      <vertices id="tri-v"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles material="m" count="1"><input semantic="VERTEX" source="#tri-v" offset="0"/>
        <input semantic="NORMAL" source="#n" offset="1"/><p>0 9 1 9 2 9</p></triangles>
      <polylist count="1"><input semantic="VERTEX" source="#tri-v" offset="0"/>
        <vcount>4</vcount><p>0 1 3 2</p></polylist>
      <lines count="1"><input semantic="VERTEX" source="#tri-v" offset="0"/><p>0 1</p></lines>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="a"><translate>1 0 0</translate>
      <instance_geometry url="#tri"><bind_material><technique_common>
        <instance_material symbol="m" target="#red"/></technique_common></bind_material></instance_geometry>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##;

    #[test]
    fn units_transforms_materials() {
        let m = parse(TWO_NODES.as_bytes()).unwrap_or_default();
        // 1 triangle + a quad fanned into 2; lines ignored.
        assert_eq!(m.triangles.len(), 3);
        // The translation is in file units (1 cm), scaled to meters with everything else.
        assert_eq!(m.vertices[0], Point3::new(0.01, 0.0, 0.0));
        assert_eq!(m.vertices[1], Point3::new(1.01, 0.0, 0.0));
        let colors = m.colors.unwrap_or_default();
        assert_eq!(colors[0], [1.0, 0.0, 0.0]);
        assert_eq!(colors[m.vertices.len() - 1], DEFAULT_GRAY);
    }

    #[test]
    fn y_up_turns_to_z_up() {
        let text = TWO_NODES.replace("Z_UP", "Y_UP");
        let m = parse(text.as_bytes()).unwrap_or_default();
        // File point (0, 100, 0) cm + (1, 0, 0) cm: its y (up) becomes z.
        assert!((m.vertices[2] - Point3::new(0.01, 0.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn errors_carry_lines() {
        let bad = TWO_NODES.replace("0 9 1 9 2 9", "0 9 1 9 7 9");
        let e = parse(bad.as_bytes()).err().map(|e| (e.location, e.message));
        let (location, message) = e.unwrap_or((crate::MeshLocation::Byte(0), String::new()));
        assert_eq!(
            location,
            crate::MeshLocation::LineColumn(15, 7),
            "the <triangles> tag"
        );
        assert!(message.contains("vertex index 7"), "{message}");
        let unclosed = parse(b"<COLLADA><asset></COLLADA>")
            .err()
            .map(|e| e.message)
            .unwrap_or_default();
        assert!(
            unclosed.contains("expected 'asset' tag, not 'COLLADA'"),
            "{unclosed}"
        );
    }
}
