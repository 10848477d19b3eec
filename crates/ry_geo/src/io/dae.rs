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
//! The XML is read by a small scanner (elements, attributes, text, comments, CDATA,
//! processing instructions), enough for the subset above; the bulk of a file is number
//! lists, which are parsed straight from the text.

use super::{push_fan, ParseError};
use crate::mesh::Mesh;
use nalgebra::{Matrix4, Point3, Vector3, Vector4};
use std::borrow::Cow;
use std::collections::HashMap;

/// Default vertex color of primitives without a material color (RAI's default gray).
const DEFAULT_GRAY: [f32; 3] = [0.8; 3];
/// `<instance_node>` chains deeper than this are taken as cycles.
const MAX_NODE_DEPTH: usize = 64;

pub(super) fn parse(bytes: &[u8]) -> Result<Mesh, ParseError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ParseError::byte(e.valid_up_to(), "a COLLADA file must be UTF-8 text"))?;
    let doc = Document::parse(text)?;
    Reader::new(&doc)?.read()
}

// ---------------------------------------------------------------------------------------
// XML scanning

#[derive(Debug)]
struct Element<'a> {
    /// Local name (namespace prefix removed).
    name: &'a str,
    attributes: Vec<(&'a str, &'a str)>,
    children: Vec<usize>,
    /// Byte ranges of the text directly inside the element (several around comments).
    text: Vec<(usize, usize)>,
    /// Byte offset of the start tag, for error lines.
    start: usize,
}

#[derive(Debug)]
struct Document<'a> {
    source: &'a str,
    elements: Vec<Element<'a>>,
    root: usize,
}

impl<'a> Document<'a> {
    fn parse(source: &'a str) -> Result<Self, ParseError> {
        let bytes = source.as_bytes();
        let mut elements: Vec<Element<'a>> = Vec::new();
        let mut stack: Vec<usize> = Vec::new();
        let mut root = None;
        let mut pos = 0;
        let line_at = |offset: usize| line_of(source, offset);
        while pos < bytes.len() {
            let Some(rest) = source.get(pos..) else { break };
            if !rest.starts_with('<') {
                let end = rest.find('<').map_or(bytes.len(), |k| pos + k);
                if let Some(&top) = stack.last() {
                    if let Some(e) = elements.get_mut(top) {
                        e.text.push((pos, end));
                    }
                }
                pos = end;
                continue;
            }
            let skip_to = |marker: &str, what: &str| -> Result<usize, ParseError> {
                rest.find(marker)
                    .map(|k| pos + k + marker.len())
                    .ok_or_else(|| ParseError::line(line_at(pos), format!("unterminated {what}")))
            };
            if rest.starts_with("<!--") {
                pos = skip_to("-->", "comment")?;
            } else if rest.starts_with("<![CDATA[") {
                let end = skip_to("]]>", "CDATA section")?;
                if let Some(e) = stack.last().and_then(|&t| elements.get_mut(t)) {
                    e.text.push((pos + 9, end - 3));
                }
                pos = end;
            } else if rest.starts_with("<?") {
                pos = skip_to("?>", "processing instruction")?;
            } else if rest.starts_with("<!") {
                pos = skip_to(">", "declaration")?;
            } else if rest.starts_with("</") {
                let end = skip_to(">", "end tag")?;
                let name = local_name(source.get(pos + 2..end - 1).unwrap_or_default().trim());
                let open = stack.pop().ok_or_else(|| {
                    ParseError::line(line_at(pos), format!("end tag </{name}> without a start tag"))
                })?;
                let open_name = elements.get(open).map_or("", |e| e.name);
                if open_name != name {
                    return Err(ParseError::line(
                        line_at(pos),
                        format!("end tag </{name}> does not close <{open_name}>"),
                    ));
                }
                pos = end;
            } else {
                let (element, end, self_closing) = scan_start_tag(source, pos)?;
                let id = elements.len();
                elements.push(element);
                match stack.last() {
                    Some(&parent) => {
                        if let Some(p) = elements.get_mut(parent) {
                            p.children.push(id);
                        }
                    }
                    None if root.is_none() => root = Some(id),
                    None => {
                        return Err(ParseError::line(line_at(pos), "a second root element"));
                    }
                }
                if !self_closing {
                    stack.push(id);
                }
                pos = end;
            }
        }
        if let Some(&open) = stack.last() {
            let e = elements.get(open);
            return Err(ParseError::line(
                line_at(e.map_or(0, |e| e.start)),
                format!("element <{}> is never closed", e.map_or("", |e| e.name)),
            ));
        }
        let root = root.ok_or_else(|| ParseError::line(1, "no XML element in the file"))?;
        Ok(Self {
            source,
            elements,
            root,
        })
    }

    fn get(&self, id: usize) -> Option<&Element<'a>> {
        self.elements.get(id)
    }

    fn name(&self, id: usize) -> &'a str {
        self.get(id).map_or("", |e| e.name)
    }

    fn attr(&self, id: usize, key: &str) -> Option<&'a str> {
        self.get(id)?
            .attributes
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
    }

    fn children<'s>(&'s self, id: usize) -> impl Iterator<Item = usize> + 's {
        self.get(id)
            .map(|e| e.children.as_slice())
            .unwrap_or_default()
            .iter()
            .copied()
    }

    fn child(&self, id: usize, name: &str) -> Option<usize> {
        self.children(id).find(|&c| self.name(c) == name)
    }

    fn children_named<'s>(&'s self, id: usize, name: &'s str) -> impl Iterator<Item = usize> + 's {
        self.children(id).filter(move |&c| self.name(c) == name)
    }

    /// The element's direct text, joined when comments or CDATA split it.
    fn text(&self, id: usize) -> Cow<'a, str> {
        let ranges = self.get(id).map(|e| e.text.as_slice()).unwrap_or_default();
        match ranges {
            [] => Cow::Borrowed(""),
            [(a, b)] => Cow::Borrowed(self.source.get(*a..*b).unwrap_or_default()),
            many => {
                let mut s = String::new();
                for (a, b) in many {
                    s.push_str(self.source.get(*a..*b).unwrap_or_default());
                    s.push(' ');
                }
                Cow::Owned(s)
            }
        }
    }

    fn line(&self, id: usize) -> usize {
        line_of(self.source, self.get(id).map_or(0, |e| e.start))
    }

    fn error(&self, id: usize, message: impl Into<String>) -> ParseError {
        ParseError::line(self.line(id), message)
    }

    /// Numbers of an element's text.
    fn numbers(&self, id: usize) -> Result<Vec<f64>, ParseError> {
        let text = self.text(id);
        let mut out = Vec::with_capacity(text.len() / 8);
        for token in text.split_ascii_whitespace() {
            match token.parse::<f64>() {
                Ok(v) if v.is_finite() => out.push(v),
                _ => {
                    return Err(self.error(
                        id,
                        format!("<{}>: '{token}' is not a finite number", self.name(id)),
                    ))
                }
            }
        }
        Ok(out)
    }

    /// Non-negative integers of an element's text.
    fn indices(&self, id: usize) -> Result<Vec<u32>, ParseError> {
        let text = self.text(id);
        let mut out = Vec::with_capacity(text.len() / 3);
        for token in text.split_ascii_whitespace() {
            let v = token.parse::<u32>().map_err(|_| {
                self.error(
                    id,
                    format!("<{}>: '{token}' is not a vertex index", self.name(id)),
                )
            })?;
            out.push(v);
        }
        Ok(out)
    }
}

fn local_name(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

fn line_of(source: &str, offset: usize) -> usize {
    let upto = source.as_bytes().get(..offset).unwrap_or(source.as_bytes());
    1 + upto.iter().filter(|&&b| b == b'\n').count()
}

/// Scans `<name a="v" ...>` or `<name .../>` at `pos`; returns the element, the offset
/// after the tag and whether it closes itself.
fn scan_start_tag(source: &str, pos: usize) -> Result<(Element<'_>, usize, bool), ParseError> {
    let bytes = source.as_bytes();
    let err = |at: usize, m: &str| ParseError::line(line_of(source, at), m.to_string());
    let mut i = pos + 1;
    let name_start = i;
    while i < bytes.len() && !bytes[i].is_ascii_whitespace() && bytes[i] != b'>' && bytes[i] != b'/' {
        i += 1;
    }
    let name = local_name(source.get(name_start..i).unwrap_or_default());
    if name.is_empty() {
        return Err(err(pos, "a tag without a name"));
    }
    let mut attributes = Vec::new();
    loop {
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        match bytes.get(i) {
            None => return Err(err(pos, "unterminated start tag")),
            Some(b'>') => {
                let element = Element {
                    name,
                    attributes,
                    children: Vec::new(),
                    text: Vec::new(),
                    start: pos,
                };
                return Ok((element, i + 1, false));
            }
            Some(b'/') => {
                if bytes.get(i + 1) != Some(&b'>') {
                    return Err(err(i, "'/' inside a start tag"));
                }
                let element = Element {
                    name,
                    attributes,
                    children: Vec::new(),
                    text: Vec::new(),
                    start: pos,
                };
                return Ok((element, i + 2, true));
            }
            Some(_) => {
                let key_start = i;
                while i < bytes.len()
                    && bytes[i] != b'='
                    && !bytes[i].is_ascii_whitespace()
                    && bytes[i] != b'>'
                {
                    i += 1;
                }
                let key = local_name(source.get(key_start..i).unwrap_or_default());
                while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                    i += 1;
                }
                if bytes.get(i) != Some(&b'=') {
                    return Err(err(i, "an attribute without '=value'"));
                }
                i += 1;
                while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                    i += 1;
                }
                let quote = match bytes.get(i) {
                    Some(&q @ (b'"' | b'\'')) => q,
                    _ => return Err(err(i, "an attribute value must be quoted")),
                };
                let value_start = i + 1;
                let value_end = bytes
                    .get(value_start..)
                    .and_then(|r| r.iter().position(|&b| b == quote))
                    .map(|k| value_start + k)
                    .ok_or_else(|| err(i, "unterminated attribute value"))?;
                attributes.push((key, source.get(value_start..value_end).unwrap_or_default()));
                i = value_end + 1;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// COLLADA interpretation

struct Reader<'d, 'a> {
    doc: &'d Document<'a>,
    by_id: HashMap<&'a str, usize>,
    /// Unit scale and up-axis rotation, applied to every instance.
    root_transform: Matrix4<f64>,
    vertices: Vec<Point3<f64>>,
    colors: Vec<[f32; 3]>,
    any_color: bool,
    triangles: Vec<[u32; 3]>,
}

impl<'d, 'a> Reader<'d, 'a> {
    fn new(doc: &'d Document<'a>) -> Result<Self, ParseError> {
        let root = doc.root;
        if doc.name(root) != "COLLADA" {
            return Err(doc.error(
                root,
                format!("the root element is <{}>, not <COLLADA>", doc.name(root)),
            ));
        }
        let mut by_id = HashMap::new();
        for (i, e) in doc.elements.iter().enumerate() {
            if let Some((_, v)) = e.attributes.iter().find(|(k, _)| *k == "id") {
                by_id.entry(*v).or_insert(i);
            }
        }
        let mut meter = 1.0;
        let mut up = Matrix4::identity();
        if let Some(asset) = doc.child(root, "asset") {
            if let Some(unit) = doc.child(asset, "unit") {
                if let Some(m) = doc.attr(unit, "meter") {
                    meter = m
                        .trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|m| m.is_finite() && *m > 0.0)
                        .ok_or_else(|| {
                            doc.error(unit, format!("<unit meter=\"{m}\">: not a positive number"))
                        })?;
                }
            }
            if let Some(axis) = doc.child(asset, "up_axis") {
                // Maps the file's (right, up, in) axes onto Z_UP's (+x, +z, -y).
                up = match doc.text(axis).trim() {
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
                    other => return Err(doc.error(axis, format!("unknown <up_axis> '{other}'"))),
                };
            }
        }
        Ok(Self {
            doc,
            by_id,
            root_transform: up * Matrix4::new_scaling(meter),
            vertices: Vec::new(),
            colors: Vec::new(),
            any_color: false,
            triangles: Vec::new(),
        })
    }

    fn lookup(&self, url: &str) -> Option<usize> {
        self.by_id.get(url.strip_prefix('#').unwrap_or(url)).copied()
    }

    fn read(mut self) -> Result<Mesh, ParseError> {
        let doc = self.doc;
        let root = doc.root;
        let scene = doc
            .child(root, "scene")
            .and_then(|s| doc.child(s, "instance_visual_scene"))
            .and_then(|i| doc.attr(i, "url"))
            .and_then(|url| self.lookup(url))
            .or_else(|| {
                doc.child(root, "library_visual_scenes")
                    .and_then(|l| doc.child(l, "visual_scene"))
            });
        match scene {
            Some(scene) => {
                for node in doc.children_named(scene, "node").collect::<Vec<_>>() {
                    self.node(node, &self.root_transform.clone(), 0)?;
                }
            }
            None => {
                let geometries: Vec<usize> = doc
                    .children_named(root, "library_geometries")
                    .flat_map(|l| doc.children_named(l, "geometry").collect::<Vec<_>>())
                    .collect();
                let t = self.root_transform;
                for g in geometries {
                    self.geometry(g, &t, &HashMap::new())?;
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

    fn node(&mut self, node: usize, parent: &Matrix4<f64>, depth: usize) -> Result<(), ParseError> {
        let doc = self.doc;
        if depth > MAX_NODE_DEPTH {
            return Err(doc.error(
                node,
                "nodes nested deeper than 64 levels (an <instance_node> cycle?)",
            ));
        }
        let mut t = *parent;
        for c in doc.children(node) {
            let local = match doc.name(c) {
                "matrix" => {
                    let m = doc.numbers(c)?;
                    let m: [f64; 16] = m.try_into().map_err(|m: Vec<f64>| {
                        doc.error(c, format!("<matrix> needs 16 numbers, found {}", m.len()))
                    })?;
                    Some(Matrix4::from_row_slice(&m))
                }
                "translate" => match doc.numbers(c)?.as_slice() {
                    [x, y, z] => Some(Matrix4::new_translation(&Vector3::new(*x, *y, *z))),
                    other => {
                        return Err(
                            doc.error(c, format!("<translate> needs 3 numbers, found {}", other.len()))
                        )
                    }
                },
                "scale" => match doc.numbers(c)?.as_slice() {
                    [x, y, z] => Some(Matrix4::new_nonuniform_scaling(&Vector3::new(*x, *y, *z))),
                    other => {
                        return Err(doc.error(c, format!("<scale> needs 3 numbers, found {}", other.len())))
                    }
                },
                "rotate" => match doc.numbers(c)?.as_slice() {
                    [x, y, z, degrees] => {
                        nalgebra::Unit::try_new(Vector3::new(*x, *y, *z), 1e-12).map(|axis| {
                            nalgebra::Rotation3::from_axis_angle(&axis, degrees.to_radians()).to_homogeneous()
                        })
                    }
                    other => {
                        return Err(doc.error(c, format!("<rotate> needs 4 numbers, found {}", other.len())))
                    }
                },
                _ => None,
            };
            if let Some(local) = local {
                t *= local;
            }
        }
        for c in doc.children(node).collect::<Vec<_>>() {
            match doc.name(c) {
                "instance_geometry" => {
                    let url = doc.attr(c, "url").unwrap_or_default();
                    let geometry = self.lookup(url).ok_or_else(|| {
                        doc.error(
                            c,
                            format!("<instance_geometry url=\"{url}\">: no element with that id"),
                        )
                    })?;
                    let bindings = self.material_bindings(c);
                    self.geometry(geometry, &t, &bindings)?;
                }
                "node" => self.node(c, &t, depth + 1)?,
                "instance_node" => {
                    let url = doc.attr(c, "url").unwrap_or_default();
                    let target = self.lookup(url).ok_or_else(|| {
                        doc.error(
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

    /// `symbol → material id` of an instance's `<bind_material>`.
    fn material_bindings(&self, instance: usize) -> HashMap<&'a str, usize> {
        let doc = self.doc;
        let mut out = HashMap::new();
        let Some(bind) = doc.child(instance, "bind_material") else {
            return out;
        };
        for tc in doc.children_named(bind, "technique_common") {
            for im in doc.children_named(tc, "instance_material") {
                if let (Some(symbol), Some(target)) = (doc.attr(im, "symbol"), doc.attr(im, "target")) {
                    if let Some(m) = self.lookup(target) {
                        out.insert(symbol, m);
                    }
                }
            }
        }
        out
    }

    /// The diffuse color of a material (through its effect), if it has a plain color.
    fn material_color(&self, material: usize) -> Option<[f32; 3]> {
        let doc = self.doc;
        let effect = doc
            .child(material, "instance_effect")
            .and_then(|ie| doc.attr(ie, "url"))
            .and_then(|url| self.lookup(url))?;
        let profile = doc.child(effect, "profile_COMMON")?;
        let technique = doc.child(profile, "technique")?;
        let shading = doc
            .children(technique)
            .find(|&c| matches!(doc.name(c), "phong" | "lambert" | "blinn" | "constant"))?;
        let slot = doc
            .child(shading, "diffuse")
            .or_else(|| doc.child(shading, "emission"))?;
        let color = doc.child(slot, "color")?;
        match doc.numbers(color).ok()?.as_slice() {
            [r, g, b, ..] => Some([*r as f32, *g as f32, *b as f32]),
            _ => None,
        }
    }

    fn geometry(
        &mut self,
        geometry: usize,
        t: &Matrix4<f64>,
        bindings: &HashMap<&'a str, usize>,
    ) -> Result<(), ParseError> {
        let doc = self.doc;
        let Some(mesh) = doc.child(geometry, "mesh") else {
            // convex_mesh, spline, brep: no triangles to take.
            return Ok(());
        };
        let flip = t.fixed_view::<3, 3>(0, 0).determinant() < 0.0;
        for prim in doc.children(mesh).collect::<Vec<_>>() {
            let kind = doc.name(prim);
            if !matches!(kind, "triangles" | "polylist" | "polygons") {
                continue;
            }
            let inputs: Vec<usize> = doc.children_named(prim, "input").collect();
            let stride = inputs
                .iter()
                .filter_map(|&i| doc.attr(i, "offset").and_then(|o| o.trim().parse::<usize>().ok()))
                .max()
                .map_or(1, |m| m + 1);
            let vertex_input = inputs
                .iter()
                .copied()
                .find(|&i| doc.attr(i, "semantic") == Some("VERTEX"))
                .ok_or_else(|| doc.error(prim, format!("<{kind}> without a VERTEX input")))?;
            let offset = doc
                .attr(vertex_input, "offset")
                .and_then(|o| o.trim().parse::<usize>().ok())
                .unwrap_or(0);
            let url = doc.attr(vertex_input, "source").unwrap_or_default();
            let vertices = self
                .lookup(url)
                .ok_or_else(|| doc.error(vertex_input, format!("VERTEX source '{url}' not found")))?;
            let (coords, point_stride) = self.positions_of(vertices)?;
            let point_count = coords.len() / point_stride.max(1);
            let color = doc
                .attr(prim, "material")
                .and_then(|symbol| bindings.get(symbol).copied().or_else(|| self.lookup(symbol)))
                .and_then(|m| self.material_color(m));
            // Polygons as lists of position indices.
            let mut polygons: Vec<Vec<u32>> = Vec::new();
            let corner = |p: &[u32], k: usize| p.get(k * stride + offset).copied();
            match kind {
                "triangles" => {
                    if let Some(p) = doc.child(prim, "p") {
                        let idx = doc.indices(p)?;
                        let corners = idx.len() / stride;
                        for tri in 0..corners / 3 {
                            polygons.push((0..3).filter_map(|k| corner(&idx, 3 * tri + k)).collect());
                        }
                    }
                }
                "polylist" => {
                    let counts = match doc.child(prim, "vcount") {
                        Some(v) => doc.indices(v)?,
                        None => Vec::new(),
                    };
                    let idx = match doc.child(prim, "p") {
                        Some(p) => doc.indices(p)?,
                        None => Vec::new(),
                    };
                    let mut next = 0usize;
                    for &n in &counts {
                        let n = n as usize;
                        if (next + n) * stride > idx.len() {
                            return Err(
                                doc.error(prim, "<polylist>: <vcount> asks for more corners than <p> holds")
                            );
                        }
                        polygons.push((next..next + n).filter_map(|k| corner(&idx, k)).collect());
                        next += n;
                    }
                }
                _ => {
                    for c in doc.children(prim).collect::<Vec<_>>() {
                        let p = match doc.name(c) {
                            "p" => Some(c),
                            "ph" => doc.child(c, "p"),
                            _ => None,
                        };
                        if let Some(p) = p {
                            let idx = doc.indices(p)?;
                            polygons.push((0..idx.len() / stride).filter_map(|k| corner(&idx, k)).collect());
                        }
                    }
                }
            }
            // Vertices are shared within a primitive: position index → output index.
            let mut remap: HashMap<u32, u32> = HashMap::new();
            let mut local: Vec<u32> = Vec::new();
            for poly in polygons {
                local.clear();
                for &pi in &poly {
                    if pi as usize >= point_count {
                        return Err(doc.error(
                            prim,
                            format!("<{kind}>: vertex index {pi} but the source has {point_count} points"),
                        ));
                    }
                    let out = match remap.get(&pi) {
                        Some(&o) => o,
                        None => {
                            let base = pi as usize * point_stride;
                            let p = Vector4::new(
                                coords.get(base).copied().unwrap_or_default(),
                                coords.get(base + 1).copied().unwrap_or_default(),
                                coords.get(base + 2).copied().unwrap_or_default(),
                                1.0,
                            );
                            let w = t * p;
                            let o = u32::try_from(self.vertices.len())
                                .map_err(|_| doc.error(prim, "more than 2^32 vertices"))?;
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

    /// The coordinates and point stride of the POSITION source of a `<vertices>` element.
    fn positions_of(&self, vertices: usize) -> Result<(Vec<f64>, usize), ParseError> {
        let doc = self.doc;
        let input = doc
            .children_named(vertices, "input")
            .find(|&i| doc.attr(i, "semantic") == Some("POSITION"))
            .ok_or_else(|| doc.error(vertices, "<vertices> without a POSITION input"))?;
        let url = doc.attr(input, "source").unwrap_or_default();
        let source = self
            .lookup(url)
            .ok_or_else(|| doc.error(input, format!("POSITION source '{url}' not found")))?;
        self.source_points(source)
    }

    /// The coordinates of a `<source>` and its point stride (from its accessor).
    fn source_points(&self, source: usize) -> Result<(Vec<f64>, usize), ParseError> {
        let doc = self.doc;
        let array = doc
            .child(source, "float_array")
            .ok_or_else(|| doc.error(source, "a POSITION <source> without <float_array>"))?;
        let values = doc.numbers(array)?;
        let accessor = doc
            .child(source, "technique_common")
            .and_then(|tc| doc.child(tc, "accessor"));
        let stride = accessor
            .and_then(|a| doc.attr(a, "stride"))
            .and_then(|s| s.trim().parse::<usize>().ok())
            .unwrap_or(3);
        if stride < 3 {
            return Err(doc.error(
                source,
                format!("POSITION accessor stride {stride}: needs at least 3 (x y z)"),
            ));
        }
        let offset = accessor
            .and_then(|a| doc.attr(a, "offset"))
            .and_then(|s| s.trim().parse::<usize>().ok())
            .unwrap_or(0);
        let values = values.get(offset..).map(<[f64]>::to_vec).unwrap_or_default();
        Ok((values, stride))
    }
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
        assert_eq!(location, crate::MeshLocation::Line(15), "the <triangles> line");
        assert!(message.contains("vertex index 7"), "{message}");
        let unclosed = parse(b"<COLLADA><asset></COLLADA>")
            .err()
            .map(|e| e.message)
            .unwrap_or_default();
        assert!(unclosed.contains("does not close <asset>"), "{unclosed}");
    }
}
