//! PLY: an ASCII header (`format`, `element`, `property`, `end_header`) followed by an
//! ASCII or binary (little or big endian) body. Reads `vertex` (`x y z`, optional
//! `red green blue`) and `face` (a list property `vertex_indices` or `vertex_index`);
//! other elements and properties are skipped.
//!
//! Untrusted counts: before anything is allocated, every element count of the header is
//! checked against the bytes that follow it (a binary record takes at least the sizes of
//! its scalars and list counts, an ASCII one at least a character and a separator per
//! property), so a small file that claims 10^12 vertices is an error, not an allocation.

use super::{line_spans, numbered_lines, push_fan, ParseError};
use crate::mesh::Mesh;
use nalgebra::Point3;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Encoding {
    Ascii,
    LittleEndian,
    BigEndian,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    /// The factor that maps a color channel of this type to [0, 1].
    fn color_scale(self) -> f64 {
        match self {
            Self::U8 | Self::I8 => 1.0 / 255.0,
            Self::U16 | Self::I16 => 1.0 / 65535.0,
            Self::I32 | Self::U32 | Self::F32 | Self::F64 => 1.0,
        }
    }
}

#[derive(Debug, Clone)]
enum PropertyKind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug, Clone)]
struct Property {
    name: String,
    kind: PropertyKind,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
    /// The header line that declared it.
    line: usize,
}

impl Element {
    /// The fewest bytes one record can take.
    fn min_record_bytes(&self, encoding: Encoding) -> usize {
        match encoding {
            Encoding::Ascii => 2 * self.properties.len(),
            Encoding::LittleEndian | Encoding::BigEndian => self
                .properties
                .iter()
                .map(|p| match p.kind {
                    PropertyKind::Scalar(ty) => ty.size(),
                    PropertyKind::List { count, .. } => count.size(),
                })
                .sum(),
        }
    }
}

/// What a vertex property is used for.
#[derive(Debug, Clone, Copy)]
enum VertexSlot {
    Coord(usize),
    Color(usize, f64),
    Ignored,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the body (just after the `end_header` line).
    body_start: usize,
    /// Line number of the first body line (for ASCII errors).
    body_line: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header, ParseError> {
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (index, (raw, next_line)) in line_spans(bytes).enumerate() {
        let line_no = index + 1;
        let line = String::from_utf8_lossy(raw);
        let mut tokens = line.split_whitespace();
        let keyword = tokens.next();
        if line_no == 1 {
            if keyword != Some("ply") {
                return Err(ParseError::line(1, "a PLY file starts with the line 'ply'"));
            }
            continue;
        }
        match keyword {
            Some("format") => {
                encoding = Some(match tokens.next() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::LittleEndian,
                    Some("binary_big_endian") => Encoding::BigEndian,
                    other => {
                        return Err(ParseError::line(
                            line_no,
                            format!("unknown PLY format '{}'", other.unwrap_or_default()),
                        ))
                    }
                });
            }
            Some("element") => {
                let name = tokens
                    .next()
                    .ok_or_else(|| ParseError::line(line_no, "'element' needs a name"))?;
                let count = tokens
                    .next()
                    .and_then(|c| c.parse::<usize>().ok())
                    .ok_or_else(|| ParseError::line(line_no, "'element' needs a non-negative count"))?;
                elements.push(Element {
                    name: name.to_owned(),
                    count,
                    properties: Vec::new(),
                    line: line_no,
                });
            }
            Some("property") => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| ParseError::line(line_no, "'property' before any 'element'"))?;
                let words: Vec<&str> = tokens.collect();
                let scalar = |name: &str| {
                    Scalar::from_name(name)
                        .ok_or_else(|| ParseError::line(line_no, format!("unknown property type '{name}'")))
                };
                let property = match words.as_slice() {
                    ["list", count, item, name] => Property {
                        name: (*name).to_owned(),
                        kind: PropertyKind::List {
                            count: scalar(count)?,
                            item: scalar(item)?,
                        },
                    },
                    [ty, name] => Property {
                        name: (*name).to_owned(),
                        kind: PropertyKind::Scalar(scalar(ty)?),
                    },
                    _ => return Err(ParseError::line(line_no, "malformed 'property' line")),
                };
                element.properties.push(property);
            }
            Some("end_header") => {
                let encoding = encoding
                    .ok_or_else(|| ParseError::line(line_no, "no 'format' line before 'end_header'"))?;
                let header = Header {
                    encoding,
                    elements,
                    body_start: next_line.min(bytes.len()),
                    body_line: line_no + 1,
                };
                check_counts(&header, bytes.len())?;
                return Ok(header);
            }
            Some("comment" | "obj_info") | None => {}
            Some(other) => {
                return Err(ParseError::line(
                    line_no,
                    format!("unknown header keyword '{other}'"),
                ))
            }
        }
    }
    Err(ParseError::line(1, "the header has no 'end_header' line"))
}

/// Rejects element counts that the bytes after the header cannot hold.
fn check_counts(header: &Header, file_len: usize) -> Result<(), ParseError> {
    let available = file_len.saturating_sub(header.body_start);
    // ASCII: the last token of the file needs no separator.
    let slack = usize::from(header.encoding == Encoding::Ascii);
    let mut needed = 0usize;
    for element in &header.elements {
        let record = element.min_record_bytes(header.encoding);
        let total = element
            .count
            .checked_mul(record)
            .and_then(|t| t.checked_add(needed));
        match total {
            Some(t) if t <= available + slack => needed = t,
            _ => {
                return Err(ParseError::line(
                    element.line,
                    format!(
                        "element '{}' announces {} records of at least {record} bytes each, but only {available} bytes follow the header{}",
                        element.name,
                        element.count,
                        if needed > 0 { format!(" ({needed} of them taken by the elements before)") } else { String::new() }
                    ),
                ))
            }
        }
    }
    Ok(())
}

/// A source of property values: ASCII tokens or binary scalars.
trait ValueReader {
    fn scalar(&mut self, ty: Scalar) -> Result<f64, ParseError>;
    /// An error at the current position.
    fn error(&self, message: String) -> ParseError;
}

struct AsciiReader<'a> {
    lines: Box<dyn Iterator<Item = (usize, std::borrow::Cow<'a, str>)> + 'a>,
    tokens: Vec<String>,
    next_token: usize,
    line: usize,
}

impl ValueReader for AsciiReader<'_> {
    fn scalar(&mut self, _ty: Scalar) -> Result<f64, ParseError> {
        while self.next_token >= self.tokens.len() {
            let (line_no, line) = self
                .lines
                .next()
                .ok_or_else(|| self.error("unexpected end of file".to_owned()))?;
            self.line = line_no;
            self.tokens = line.split_whitespace().map(str::to_owned).collect();
            self.next_token = 0;
        }
        let token = self
            .tokens
            .get(self.next_token)
            .map(String::as_str)
            .unwrap_or_default();
        self.next_token += 1;
        match token.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.error(format!("'{token}' is not a finite number"))),
        }
    }

    fn error(&self, message: String) -> ParseError {
        ParseError::line(self.line, message)
    }
}

struct BinaryReader<'a> {
    bytes: &'a [u8],
    offset: usize,
    big_endian: bool,
}

impl BinaryReader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], ParseError> {
        let raw = self
            .bytes
            .get(self.offset..self.offset + N)
            .and_then(|b| <[u8; N]>::try_from(b).ok())
            .ok_or_else(|| self.error("unexpected end of file".to_owned()))?;
        self.offset += N;
        Ok(if self.big_endian {
            let mut r = raw;
            r.reverse();
            r
        } else {
            raw
        })
    }
}

impl ValueReader for BinaryReader<'_> {
    fn scalar(&mut self, ty: Scalar) -> Result<f64, ParseError> {
        let start = self.offset;
        let value = match ty {
            Scalar::I8 => f64::from(i8::from_le_bytes(self.take::<1>()?)),
            Scalar::U8 => f64::from(u8::from_le_bytes(self.take::<1>()?)),
            Scalar::I16 => f64::from(i16::from_le_bytes(self.take::<2>()?)),
            Scalar::U16 => f64::from(u16::from_le_bytes(self.take::<2>()?)),
            Scalar::I32 => f64::from(i32::from_le_bytes(self.take::<4>()?)),
            Scalar::U32 => f64::from(u32::from_le_bytes(self.take::<4>()?)),
            Scalar::F32 => f64::from(f32::from_le_bytes(self.take::<4>()?)),
            Scalar::F64 => f64::from_le_bytes(self.take::<8>()?),
        };
        if value.is_finite() {
            Ok(value)
        } else {
            Err(ParseError::byte(start, format!("value {value} is not finite")))
        }
    }

    fn error(&self, message: String) -> ParseError {
        ParseError::byte(self.offset, message)
    }
}

pub(super) fn parse(bytes: &[u8]) -> Result<Mesh, ParseError> {
    let header = parse_header(bytes)?;
    let body = bytes.get(header.body_start..).unwrap_or_default();
    match header.encoding {
        Encoding::Ascii => {
            let mut reader = AsciiReader {
                lines: Box::new(numbered_lines(body).map(move |(i, l)| (i + header.body_line - 1, l))),
                tokens: Vec::new(),
                next_token: 0,
                line: header.body_line,
            };
            read_body(&header.elements, &mut reader)
        }
        Encoding::LittleEndian if fast_layout(&header.elements) => read_fast(&header, bytes),
        Encoding::LittleEndian | Encoding::BigEndian => {
            let mut reader = BinaryReader {
                bytes,
                offset: header.body_start,
                big_endian: header.encoding == Encoding::BigEndian,
            };
            read_body(&header.elements, &mut reader)
        }
    }
}

/// Whether the body is the common compact layout (what `scripts/convert_panda_meshes.py`
/// writes): `vertex` = float x y z [uchar red green blue], then `face` = one
/// `list uchar int|uint vertex_indices`, nothing else.
fn fast_layout(elements: &[Element]) -> bool {
    let scalar = |p: &Property, name: &str, ty: Scalar| {
        p.name == name && matches!(p.kind, PropertyKind::Scalar(t) if t == ty)
    };
    match elements {
        [v, f] if v.name == "vertex" && f.name == "face" => {
            let coords = matches!(v.properties.as_slice(),
                [x, y, z] | [x, y, z, _, _, _]
                    if scalar(x, "x", Scalar::F32) && scalar(y, "y", Scalar::F32) && scalar(z, "z", Scalar::F32));
            let colors = match v.properties.as_slice() {
                [_, _, _] => true,
                [_, _, _, r, g, b] => {
                    scalar(r, "red", Scalar::U8)
                        && scalar(g, "green", Scalar::U8)
                        && scalar(b, "blue", Scalar::U8)
                }
                _ => false,
            };
            let faces = matches!(f.properties.as_slice(),
                [Property { name, kind: PropertyKind::List { count: Scalar::U8, item: Scalar::I32 | Scalar::U32 } }]
                    if name == "vertex_indices" || name == "vertex_index");
            coords && colors && faces
        }
        _ => false,
    }
}

/// Reads the [`fast_layout`] body with fixed-size records (binary little endian).
fn read_fast(header: &Header, bytes: &[u8]) -> Result<Mesh, ParseError> {
    let (Some(v), Some(f)) = (header.elements.first(), header.elements.get(1)) else {
        return Err(ParseError::byte(
            header.body_start,
            "missing vertex or face element",
        ));
    };
    let colored = v.properties.len() == 6;
    let record = if colored { 15 } else { 12 };
    let start = header.body_start;
    let end = v
        .count
        .checked_mul(record)
        .and_then(|n| n.checked_add(start))
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| {
            ParseError::byte(
                bytes.len(),
                format!("unexpected end of file in {} vertices", v.count),
            )
        })?;
    let body = bytes.get(start..end).unwrap_or_default();
    let mut vertices = Vec::with_capacity(v.count);
    let mut colors = Vec::with_capacity(if colored { v.count } else { 0 });
    let f32_at = |r: &[u8], k: usize| {
        r.get(k..k + 4)
            .and_then(|b| <[u8; 4]>::try_from(b).ok())
            .map_or(f32::NAN, f32::from_le_bytes)
    };
    for (i, r) in body.chunks_exact(record).enumerate() {
        let p = [f32_at(r, 0), f32_at(r, 4), f32_at(r, 8)];
        if !p.iter().all(|c| c.is_finite()) {
            return Err(ParseError::byte(
                start + i * record,
                format!("vertex {i} has a non-finite coordinate"),
            ));
        }
        vertices.push(Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])));
        if let [.., red, green, blue] = *r {
            if colored {
                colors.push([red, green, blue].map(|c| f32::from(c) / 255.0));
            }
        }
    }
    let n = vertices.len();
    // A face that yields a triangle takes at least 13 bytes (a count and 3 indices).
    let mut triangles = Vec::with_capacity(f.count.min(bytes.len().saturating_sub(end) / 13));
    let mut polygon: Vec<u32> = Vec::new();
    let mut at = end;
    for _ in 0..f.count {
        let corners = usize::from(
            *bytes
                .get(at)
                .ok_or_else(|| ParseError::byte(at, "unexpected end of file in faces"))?,
        );
        let list = bytes
            .get(at + 1..at + 1 + 4 * corners)
            .ok_or_else(|| ParseError::byte(at, "unexpected end of file in faces"))?;
        polygon.clear();
        for (k, b) in list.chunks_exact(4).enumerate() {
            let raw = <[u8; 4]>::try_from(b).map_or(u32::MAX, u32::from_le_bytes);
            // An `int` index is negative exactly when its u32 reading is >= 2^31 > any valid index.
            if raw as usize >= n {
                return Err(ParseError::byte(
                    at + 1 + 4 * k,
                    format!("face index {raw} out of range for {n} vertices"),
                ));
            }
            polygon.push(raw);
        }
        if polygon.len() >= 3 {
            push_fan(&mut triangles, &polygon);
        }
        at += 1 + 4 * corners;
    }
    Ok(Mesh {
        vertices,
        triangles,
        colors: colored.then_some(colors).filter(|c| !c.is_empty()),
    })
}

fn read_body(elements: &[Element], reader: &mut dyn ValueReader) -> Result<Mesh, ParseError> {
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut colors: Vec<[f32; 3]> = Vec::new();
    let mut has_colors = false;
    let mut triangles = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    for element in elements {
        if element.properties.is_empty() {
            // Records without properties occupy no bytes and carry nothing; their count
            // (unbounded by the file size) is not looped over.
            continue;
        }
        match element.name.as_str() {
            "vertex" => {
                let slots = vertex_slots(element);
                has_colors = (0..3).all(|c| {
                    slots
                        .iter()
                        .any(|s| matches!(s, VertexSlot::Color(k, _) if *k == c))
                });
                vertices.reserve(element.count);
                for _ in 0..element.count {
                    let mut p = [0.0f64; 3];
                    let mut rgb = [0.0f32; 3];
                    for (property, slot) in element.properties.iter().zip(&slots) {
                        match (&property.kind, slot) {
                            (PropertyKind::Scalar(ty), VertexSlot::Coord(k)) => {
                                if let Some(c) = p.get_mut(*k) {
                                    *c = reader.scalar(*ty)?;
                                }
                            }
                            (PropertyKind::Scalar(ty), VertexSlot::Color(k, scale)) => {
                                let v = reader.scalar(*ty)? * scale;
                                if let Some(c) = rgb.get_mut(*k) {
                                    *c = v as f32;
                                }
                            }
                            _ => skip_property(&property.kind, reader)?,
                        }
                    }
                    vertices.push(Point3::new(p[0], p[1], p[2]));
                    if has_colors {
                        colors.push(rgb);
                    }
                }
            }
            "face" => {
                let index_property = element.properties.iter().position(|p| {
                    matches!(p.kind, PropertyKind::List { .. })
                        && (p.name == "vertex_indices" || p.name == "vertex_index")
                });
                for _ in 0..element.count {
                    for (i, property) in element.properties.iter().enumerate() {
                        match (&property.kind, Some(i) == index_property) {
                            (PropertyKind::List { count, item }, true) => {
                                let n = list_len(*count, reader)?;
                                polygon.clear();
                                for _ in 0..n {
                                    let v = reader.scalar(*item)?;
                                    let id = index_of(v, vertices.len()).ok_or_else(|| {
                                        reader.error(format!(
                                            "face index {v} out of range for {} vertices",
                                            vertices.len()
                                        ))
                                    })?;
                                    polygon.push(id);
                                }
                                // Faces with fewer than 3 corners (points, edges) carry no surface.
                                if polygon.len() >= 3 {
                                    push_fan(&mut triangles, &polygon);
                                }
                            }
                            (kind, _) => skip_property(kind, reader)?,
                        }
                    }
                }
            }
            _ => {
                for _ in 0..element.count {
                    for property in &element.properties {
                        skip_property(&property.kind, reader)?;
                    }
                }
            }
        }
    }
    let colors = (has_colors && !vertices.is_empty() && colors.len() == vertices.len()).then_some(colors);
    Ok(Mesh {
        vertices,
        triangles,
        colors,
    })
}

fn vertex_slots(element: &Element) -> Vec<VertexSlot> {
    element
        .properties
        .iter()
        .map(|p| match (&p.kind, p.name.as_str()) {
            (PropertyKind::Scalar(_), "x") => VertexSlot::Coord(0),
            (PropertyKind::Scalar(_), "y") => VertexSlot::Coord(1),
            (PropertyKind::Scalar(_), "z") => VertexSlot::Coord(2),
            (PropertyKind::Scalar(ty), "red" | "diffuse_red" | "r") => VertexSlot::Color(0, ty.color_scale()),
            (PropertyKind::Scalar(ty), "green" | "diffuse_green" | "g") => {
                VertexSlot::Color(1, ty.color_scale())
            }
            (PropertyKind::Scalar(ty), "blue" | "diffuse_blue" | "b") => {
                VertexSlot::Color(2, ty.color_scale())
            }
            _ => VertexSlot::Ignored,
        })
        .collect()
}

fn list_len(count: Scalar, reader: &mut dyn ValueReader) -> Result<usize, ParseError> {
    let n = reader.scalar(count)?;
    if n < 0.0 || n.fract() != 0.0 || n > f64::from(u32::MAX) {
        return Err(reader.error(format!("list length {n} is not a valid count")));
    }
    Ok(n as usize)
}

fn skip_property(kind: &PropertyKind, reader: &mut dyn ValueReader) -> Result<(), ParseError> {
    match kind {
        PropertyKind::Scalar(ty) => reader.scalar(*ty).map(|_| ()),
        PropertyKind::List { count, item } => {
            let n = list_len(*count, reader)?;
            for _ in 0..n {
                reader.scalar(*item)?;
            }
            Ok(())
        }
    }
}

fn index_of(v: f64, n_vertices: usize) -> Option<u32> {
    if v < 0.0 || v.fract() != 0.0 || v >= n_vertices as f64 {
        return None;
    }
    Some(v as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn colored_quad(index_type: &str) -> Vec<u8> {
        let mut b = format!(
            "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
             property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\nproperty list uchar {index_type} vertex_indices\nend_header\n"
        )
        .into_bytes();
        for (k, p) in [
            [0.0f32, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.5],
            [0.0, 1.0, 0.0],
        ]
        .iter()
        .enumerate()
        {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
            b.extend_from_slice(&[255, 51 * k as u8, 0]);
        }
        b.push(4);
        for i in [0u32, 1, 2, 3] {
            b.extend_from_slice(&i.to_le_bytes());
        }
        b.push(3);
        for i in [0u32, 2, 1] {
            b.extend_from_slice(&i.to_le_bytes());
        }
        b
    }

    #[test]
    fn fast_path_equals_the_general_reader() {
        for ty in ["int", "uint"] {
            let bytes = colored_quad(ty);
            let header = parse_header(&bytes).unwrap();
            assert!(fast_layout(&header.elements));
            let fast = read_fast(&header, &bytes).unwrap();
            let mut reader = BinaryReader {
                bytes: &bytes,
                offset: header.body_start,
                big_endian: false,
            };
            let general = read_body(&header.elements, &mut reader).unwrap();
            assert_eq!(fast, general);
            assert_eq!(fast.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 2, 1]]);
            assert_eq!(fast.colors.as_ref().map(|c| c[1]), Some([1.0, 0.2, 0.0]));
        }
    }

    #[test]
    fn fast_path_rejects_bad_indices_and_short_files() {
        let mut bytes = colored_quad("int");
        let n = bytes.len();
        bytes[n - 4..].copy_from_slice(&(-1i32).to_le_bytes());
        assert!(parse(&bytes).unwrap_err().message.contains("out of range"));
        assert!(parse(&bytes[..n - 20]).is_err());
    }
}
