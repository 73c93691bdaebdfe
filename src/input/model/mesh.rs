//! Triangle meshes read from STL, OBJ and COLLADA (DAE) files through the `mesh-loader` crate.

use std::path::Path;

use nalgebra::Point3;

use crate::input::error::InputError;
use crate::input::limits::{COORDINATE_MM, MAX_XML_DEPTH};
use crate::kernel::format::format_number;

/// The scale from the file's units to mm, for messages: `[1000, 1000, 1000]`.
fn scale_text(scale: [f64; 3]) -> String {
    format!(
        "[{}, {}, {}]",
        format_number(scale[0]),
        format_number(scale[1]),
        format_number(scale[2])
    )
}

/// A triangle mesh, coordinates in mm.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles, indices into `vertices`.
    pub triangles: Vec<[usize; 3]>,
}

impl Mesh {
    /// The signed volume enclosed (divergence theorem); meaningful for a closed mesh.
    #[must_use]
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .filter_map(|t| {
                let a = self.vertices.get(t[0])?.coords;
                let b = self.vertices.get(t[1])?.coords;
                let c = self.vertices.get(t[2])?.coords;
                Some(a.dot(&b.cross(&c)) / 6.0)
            })
            .sum()
    }

    /// The mesh with equal vertices merged (STL files repeat every vertex per triangle), so that
    /// triangles share edges.
    #[must_use]
    pub fn welded(&self) -> Self {
        let mut index = std::collections::HashMap::new();
        let mut vertices = Vec::new();
        let mut remap = Vec::with_capacity(self.vertices.len());
        for p in &self.vertices {
            let key = (p.x.to_bits(), p.y.to_bits(), p.z.to_bits());
            let i = *index.entry(key).or_insert_with(|| {
                vertices.push(*p);
                vertices.len() - 1
            });
            remap.push(i);
        }
        let triangles = self
            .triangles
            .iter()
            .filter_map(|t| {
                let m = [*remap.get(t[0])?, *remap.get(t[1])?, *remap.get(t[2])?];
                (m[0] != m[1] && m[1] != m[2] && m[0] != m[2]).then_some(m)
            })
            .collect();
        Self {
            vertices,
            triangles,
        }
    }
}

/// What is wrong with a binary STL's triangle count, if anything: its header (bytes 80..84)
/// says how many 50-byte triangles follow, and a file holding fewer (cut short) or more (at
/// least one whole triangle past the count) is refused rather than read as far as the count
/// goes. An ASCII STL (`solid` ... `facet`) has no count.
fn binary_stl_count_problem(bytes: &[u8]) -> Option<String> {
    let head = bytes.get(..bytes.len().min(1024)).unwrap_or(bytes);
    let ascii =
        head.trim_ascii_start().starts_with(b"solid") && head.windows(5).any(|w| w == b"facet");
    let count: [u8; 4] = bytes.get(80..84)?.try_into().ok()?;
    let claimed = u64::from(u32::from_le_bytes(count));
    let expected = 84 + 50 * claimed;
    let len = u64::try_from(bytes.len()).unwrap_or(u64::MAX);
    if ascii && len != expected {
        return None;
    }
    let holds = len.saturating_sub(84) / 50;
    (len < expected || holds > claimed).then(|| {
        format!(
            "the binary STL header says {claimed} triangles ({expected} bytes), but the file \
             has {len} bytes ({holds} whole triangles); it is cut short or its count is wrong"
        )
    })
}

/// Parses a mesh file's bytes (the format from `file`'s extension), scaling coordinates by
/// `scale` (metres to mm and the URDF's own `scale`).
///
/// # Errors
/// An unknown extension, a file the parser refuses, no triangles, or a non-finite coordinate.
pub fn parse_mesh(file: &Path, bytes: &[u8], scale: [f64; 3]) -> Result<Mesh, InputError> {
    let fail = |reason: String| InputError::Unreadable {
        file: file.to_path_buf(),
        reason,
    };
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(ext.as_str(), "stl" | "obj" | "dae") {
        return Err(fail(
            "unknown mesh format; workcell reads .stl, .obj and .dae meshes".into(),
        ));
    }
    if ext == "dae" && crate::input::xml_depth::too_deep(bytes, MAX_XML_DEPTH).is_some() {
        return Err(fail(format!(
            "the COLLADA elements nest more than {MAX_XML_DEPTH} deep"
        )));
    }
    if ext == "stl"
        && let Some(problem) = binary_stl_count_problem(bytes)
    {
        return Err(fail(problem));
    }
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    let scene = loader
        .load_from_slice(bytes, file)
        .map_err(|e| fail(format!("not a readable {ext} mesh: {e}")))?;
    let mut mesh = Mesh::default();
    for m in &scene.meshes {
        let offset = mesh.vertices.len();
        for v in &m.vertices {
            let p = Point3::new(
                f64::from(v[0]) * scale[0],
                f64::from(v[1]) * scale[1],
                f64::from(v[2]) * scale[2],
            );
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return Err(fail(format!(
                    "vertex {} is not finite ({}, {}, {})",
                    mesh.vertices.len() + 1,
                    v[0],
                    v[1],
                    v[2]
                )));
            }
            // The same bound as every coordinate of a scenario or model file, after the
            // URDF's scale: a huge vertex or a huge scale is refused, not fitted.
            if !(COORDINATE_MM.contains(p.x)
                && COORDINATE_MM.contains(p.y)
                && COORDINATE_MM.contains(p.z))
            {
                return Err(fail(format!(
                    "vertex {} ({}, {}, {}) is at ({}, {}, {}) mm after scaling by {} to mm; every \
                     coordinate must be {}",
                    mesh.vertices.len() + 1,
                    v[0],
                    v[1],
                    v[2],
                    format_number(p.x),
                    format_number(p.y),
                    format_number(p.z),
                    scale_text(scale),
                    COORDINATE_MM.describe()
                )));
            }
            mesh.vertices.push(p);
        }
        for f in &m.faces {
            let t = f.map(|i| offset + i as usize);
            if t.iter().any(|&i| i >= mesh.vertices.len()) {
                return Err(fail("a face names a vertex the mesh does not have".into()));
            }
            mesh.triangles.push(t);
        }
    }
    if mesh.triangles.is_empty() {
        return Err(fail("the mesh has no triangles".into()));
    }
    Ok(mesh)
}
