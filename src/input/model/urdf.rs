//! Reading a robot model from a URDF file (through the `urdf-rs` crate).
//!
//! - The serial chain runs from the root link (the one link that is no joint's child) to the
//!   tip link: `tip_link` when given, else the end of the longest chain (most movable joints,
//!   then most joints, then first in the file). Links off that chain (a gripper's fingers)
//!   become fixed attachments, placed with their own joints at 0.
//! - Fixed joints on the chain are folded into the origin of the next movable joint; every
//!   link keeps its own frame ([`crate::input::model::LinkFrame`]).
//! - Lengths are converted from metres to mm and angles from radians to degrees; joint ranges
//!   come from `<limit>` (a continuous joint gets the widest range workcell accepts).
//! - `package://NAME/rest` is looked up as `DIR/NAME/rest` in each package path, in order, as
//!   ROS does; `file://` paths are absolute; other paths are relative to the URDF file.
//! - Collision volumes are fitted to every `<collision>` shape ([`crate::input::model::fit`]); the
//!   drawing is the feature edges of the visual meshes, or of the collision meshes when a link
//!   has no visual mesh ([`crate::input::model::feature_edges`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::RwLock;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::input::error::{InputError, quoted};
use crate::input::file_read::read_bytes;
use crate::input::limits::{
    ANGLE_DEG, COORDINATE_MM, LENGTH_MM, MAX_XML_DEPTH, RADIUS_MM, RealRange,
};
use crate::input::model::chain::{AxisJoint, Chain, JointKind};
use crate::input::model::collision_shape::{CollisionShape, ShapeKind};
use crate::input::model::feature_edges::{EDGE_BUDGET, feature_edge_indices};
use crate::input::model::fit::{Fitted, fit_box, fit_cylinder, fit_points, fit_sphere};
use crate::input::model::mesh::{Mesh, parse_mesh};
use crate::input::model::occluder::{OCCLUDER_BUDGET, edge_faces, simplify_to_budget};
use crate::input::model::piece_fit::{PIECES_PER_SHAPE, fit_pieces};
use crate::input::model::robot_model::{Fit, Joint, LinkFrame, LinkMesh, LinkVolume, RobotModel};
use crate::input::toml_span::Location;
use crate::kernel::pose::MAX_JOINTS;

/// Metres to mm.
const MM_PER_M: f64 = 1000.0;

/// Where a URDF's meshes are read from.
#[derive(Debug, Clone, Copy)]
pub enum Files {
    /// The file system.
    Disk,
    /// Files embedded in the binary, by path.
    Embedded(&'static [(&'static str, &'static [u8])]),
}

impl Files {
    /// Whether anything is at `path`: on disk a file, a folder, a device, a symbolic link
    /// (even a broken or looping one), so that reading it says what it is rather than that
    /// it does not exist.
    fn exists(self, path: &Path) -> bool {
        match self {
            Self::Disk => std::fs::symlink_metadata(path).is_ok(),
            Self::Embedded(files) => files.iter().any(|(p, _)| Path::new(p) == path),
        }
    }

    fn find(self, path: &Path) -> Option<Result<Vec<u8>, InputError>> {
        match self {
            Self::Disk => self.exists(path).then(|| read_bytes(path)),
            Self::Embedded(files) => files
                .iter()
                .find(|(p, _)| Path::new(p) == path)
                .map(|(_, bytes)| Ok(bytes.to_vec())),
        }
    }
}

/// How to find a URDF's files.
#[derive(Debug, Clone)]
pub struct Resolver {
    /// Package paths, searched in order for `package://` names.
    pub package_paths: Vec<PathBuf>,
    /// Where files are read from.
    pub files: Files,
}

impl Resolver {
    /// The file system, with these package paths and those given on the command line.
    #[must_use]
    pub fn disk(package_paths: Vec<PathBuf>) -> Self {
        let mut package_paths = package_paths;
        package_paths.extend(cli_package_paths());
        Self {
            package_paths,
            files: Files::Disk,
        }
    }
}

static CLI_PACKAGE_PATHS: RwLock<Vec<PathBuf>> = RwLock::new(Vec::new());

/// Sets the package paths given on the command line (`--package-path`), searched after a
/// file's own `package_paths` by every command.
pub fn set_cli_package_paths(paths: Vec<PathBuf>) {
    if let Ok(mut slot) = CLI_PACKAGE_PATHS.write() {
        *slot = paths;
    }
}

/// The package paths given on the command line.
#[must_use]
pub fn cli_package_paths() -> Vec<PathBuf> {
    CLI_PACKAGE_PATHS
        .read()
        .map(|p| p.clone())
        .unwrap_or_default()
}

/// Where `name="…"` first appears in the source, for messages.
fn locate_name(source: &str, name: &str) -> Option<Location> {
    let needle = format!("name=\"{name}\"");
    let at = source
        .find(&needle)
        .or_else(|| source.find(&format!("name='{name}'")))?;
    Some(Location::of_offset(source, at))
}

struct Ctx<'a> {
    file: &'a Path,
    source: &'a str,
    resolver: &'a Resolver,
}

impl Ctx<'_> {
    fn err(&self, near: Option<&str>, message: String) -> InputError {
        InputError::Syntax {
            file: self.file.to_path_buf(),
            location: near.and_then(|n| locate_name(self.source, n)),
            message,
        }
    }

    fn finite(&self, near: &str, what: &str, values: &[f64]) -> Result<(), InputError> {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(self.err(
                Some(near),
                format!(
                    "{what} of {} must be finite numbers, found {values:?}",
                    quoted(near)
                ),
            ))
        }
    }

    /// The URDF's `values` (in its own unit), finite and, times `scale` (to mm or degrees),
    /// within `range`: the same bounds as a scenario's or a model file's own numbers
    /// ([`crate::input::limits`]). The message names the element, the attribute and the value.
    fn within(
        &self,
        near: &str,
        what: &str,
        values: &[f64],
        (scale, range): (f64, RealRange),
    ) -> Result<Vec<f64>, InputError> {
        self.finite(near, what, values)?;
        let scaled: Vec<f64> = values.iter().map(|v| v * scale).collect();
        match scaled
            .iter()
            .zip(values)
            .find(|(v, _)| !range.contains(**v))
        {
            None => Ok(scaled),
            Some((v, raw)) => Err(self.err(
                Some(near),
                format!(
                    "{what} of {} must each be {}; {} is {} {}",
                    quoted(near),
                    range.describe(),
                    crate::kernel::format::format_number(*raw),
                    crate::kernel::format::format_number(*v),
                    range.unit
                ),
            )),
        }
    }

    fn pose(
        &self,
        near: &str,
        what: &str,
        p: &urdf_rs::Pose,
    ) -> Result<Isometry3<f64>, InputError> {
        let xyz = self.within(
            near,
            &format!("{what} xyz"),
            &p.xyz.0,
            (MM_PER_M, COORDINATE_MM),
        )?;
        self.within(
            near,
            &format!("{what} rpy"),
            &p.rpy.0,
            (1.0_f64.to_degrees(), ANGLE_DEG),
        )?;
        let [r, pi, ya] = p.rpy.0;
        Ok(Isometry3::from_parts(
            Translation3::new(
                xyz.first().copied().unwrap_or(0.0),
                xyz.get(1).copied().unwrap_or(0.0),
                xyz.get(2).copied().unwrap_or(0.0),
            ),
            UnitQuaternion::from_euler_angles(r, pi, ya),
        ))
    }

    /// The path of a mesh named in the URDF.
    fn mesh_path(&self, link: &str, filename: &str) -> Result<PathBuf, InputError> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
            if !stays_inside(package, inner) {
                return Err(self.err(
                    Some(link),
                    format!(
                        "link {}: mesh {} leaves its package; a package:// path names a file \
                         inside the package {}",
                        quoted(link),
                        quoted(filename),
                        quoted(package)
                    ),
                ));
            }
            for dir in &self.resolver.package_paths {
                let candidate = dir.join(package).join(inner);
                if self.resolver.files.exists(&candidate) {
                    return Ok(candidate);
                }
            }
            let searched: Vec<String> = self
                .resolver
                .package_paths
                .iter()
                .map(|p| crate::input::error::show_path(p))
                .collect();
            return Err(self.err(
                Some(link),
                if searched.is_empty() {
                    format!(
                        "link {}: mesh {} needs a package path (--package-path DIR or \
                         package_paths) to find package {}",
                        quoted(link),
                        quoted(filename),
                        quoted(package)
                    )
                } else {
                    format!(
                        "link {}: mesh {} does not exist in any package path (searched {})",
                        quoted(link),
                        quoted(filename),
                        searched.join(", ")
                    )
                },
            ));
        }
        let p = filename.strip_prefix("file://").unwrap_or(filename);
        let p = Path::new(p);
        let path = if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.file
                .parent()
                .map_or_else(|| p.to_path_buf(), |dir| dir.join(p))
        };
        if !self.resolver.files.exists(&path) {
            return Err(self.err(
                Some(link),
                format!(
                    "link {}: mesh {} does not exist ({})",
                    quoted(link),
                    quoted(filename),
                    crate::input::error::show_path(&path)
                ),
            ));
        }
        Ok(path)
    }

    fn mesh(
        &self,
        link: &str,
        filename: &str,
        scale: Option<&urdf_rs::Vec3>,
    ) -> Result<(String, Mesh), InputError> {
        let scale = scale.map_or([1.0; 3], |s| s.0);
        self.finite(link, "mesh scale", &scale)?;
        let path = self.mesh_path(link, filename)?;
        let bytes = self
            .resolver
            .files
            .find(&path)
            .unwrap_or_else(|| Ok(Vec::new()))?;
        let mesh = parse_mesh(&path, &bytes, scale.map(|s| s * MM_PER_M))?;
        let name = path
            .file_name()
            .map_or_else(|| filename.to_owned(), |n| n.to_string_lossy().into_owned());
        Ok((name, mesh))
    }
    /// Link `link`'s collision shapes, at its placement: each one's single fit, fit-table
    /// entry and shape added to `out`; its meshes kept in `meshes` (to be drawn when the link
    /// has no visual mesh).
    fn link_collisions(
        &self,
        link: &urdf_rs::Link,
        (frame, frame_from_link): Placement,
        meshes: &mut Vec<(Isometry3<f64>, Mesh)>,
        out: &mut Collisions,
    ) -> Result<(), InputError> {
        for (k, c) in link.collision.iter().enumerate() {
            let link_from_shape = self.pose(&link.name, "collision origin", &c.origin)?;
            let frame_from_shape = frame_from_link * link_from_shape;
            let (source, fitted, kind) =
                self.shape_fit(&link.name, &c.geometry, frame_from_shape, meshes)?;
            let Some(fitted) = fitted else { continue };
            let bad_size = match fitted.shape {
                crate::kernel::geometry::Volume::Capsule(c) => {
                    c.radius.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
                }
                crate::kernel::geometry::Volume::Sphere(s) => {
                    s.radius.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
                }
            };
            if bad_size {
                return Err(self.err(
                    Some(&link.name),
                    format!(
                        "link {}: collision shape {} has no size",
                        quoted(&link.name),
                        k + 1
                    ),
                ));
            }
            let shape = CollisionShape {
                link: link.name.clone(),
                frame,
                source: source.clone(),
                frame_from_shape,
                kind,
            };
            let single = LinkVolume {
                name: format!("{} {}", link.name, k + 1),
                link: link.name.clone(),
                frame,
                shape: fitted.shape.transformed(&frame_from_shape),
            };
            out.volumes.push(single);
            out.fits.push(Fit {
                link: link.name.clone(),
                source,
                added_volume_fraction: fitted.added_volume_fraction,
            });
            out.shapes.push(shape);
        }
        Ok(())
    }

    /// A collision shape's single fit (None for a mesh no capsule fits), its name for the fit
    /// table and its kind; a mesh is also kept in `meshes` (at `frame_from_shape`), to be drawn
    /// when the link has no visual mesh.
    fn shape_fit(
        &self,
        link: &str,
        geometry: &urdf_rs::Geometry,
        frame_from_shape: Isometry3<f64>,
        meshes: &mut Vec<(Isometry3<f64>, Mesh)>,
    ) -> Result<(String, Option<Fitted>, ShapeKind), InputError> {
        Ok(match geometry {
            urdf_rs::Geometry::Sphere { radius } => {
                self.within(link, "sphere radius", &[*radius], (MM_PER_M, RADIUS_MM))?;
                let radius_mm = radius * MM_PER_M;
                (
                    "sphere".to_owned(),
                    Some(fit_sphere(radius_mm)),
                    ShapeKind::Sphere { radius_mm },
                )
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                self.within(link, "cylinder radius", &[*radius], (MM_PER_M, RADIUS_MM))?;
                self.within(link, "cylinder length", &[*length], (MM_PER_M, LENGTH_MM))?;
                let (radius_mm, length_mm) = (radius * MM_PER_M, length * MM_PER_M);
                (
                    "cylinder".to_owned(),
                    Some(fit_cylinder(radius_mm, length_mm)),
                    ShapeKind::Cylinder {
                        radius_mm,
                        length_mm,
                    },
                )
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                self.within(link, "capsule radius", &[*radius], (MM_PER_M, RADIUS_MM))?;
                self.within(link, "capsule length", &[*length], (MM_PER_M, LENGTH_MM))?;
                let (radius_mm, length_mm) = (radius * MM_PER_M, length * MM_PER_M);
                // Exact: a capsule is one.
                let mut f = fit_cylinder(radius_mm, length_mm);
                f.shape = capsule_z(radius_mm, length_mm);
                f.added_volume_fraction = Some(0.0);
                (
                    "capsule".to_owned(),
                    Some(f),
                    ShapeKind::Capsule {
                        radius_mm,
                        length_mm,
                    },
                )
            }
            urdf_rs::Geometry::Box { size } => {
                self.within(link, "box size", &size.0, (MM_PER_M, LENGTH_MM))?;
                let size_mm = size.0.map(|s| s * MM_PER_M);
                (
                    "box".to_owned(),
                    Some(fit_box(size_mm)),
                    ShapeKind::Box { size_mm },
                )
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let (name, mesh) = self.mesh(link, filename, scale.as_ref())?;
                let fitted = fit_points(&mesh.vertices, mesh.signed_volume());
                let welded = mesh.welded();
                meshes.push((frame_from_shape, mesh));
                (
                    format!("mesh {name}"),
                    fitted,
                    ShapeKind::Mesh {
                        vertices: welded.vertices,
                        triangles: welded.triangles,
                    },
                )
            }
        })
    }
}

/// Whether `package://PACKAGE/INNER` names a file inside the package: the package a plain
/// name, and `INNER` never climbing above the package's folder (`a/../b` stays inside,
/// `../../etc/passwd` and an absolute `INNER` do not).
fn stays_inside(package: &str, inner: &str) -> bool {
    use std::path::Component;
    let mut plain = Path::new(package).components();
    if !matches!(
        (plain.next(), plain.next()),
        (Some(Component::Normal(_)), None)
    ) {
        return false;
    }
    let mut depth = 0usize;
    for c in Path::new(inner).components() {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => match depth.checked_sub(1) {
                Some(d) => depth = d,
                None => return false,
            },
            Component::RootDir | Component::Prefix(_) => return false,
        }
    }
    true
}

/// The links by name, the joint whose child each link is, and each link's child joints.
type JointTables<'r> = (HashMap<&'r str, usize>, Vec<Option<usize>>, Vec<Vec<usize>>);

/// The root, the links in depth-first order, and each link's depth (movable, all joints).
type DepthFirst = (usize, Vec<usize>, Vec<(usize, usize)>);

/// The links by name, and the joint whose child each link is, checked to make a tree: every
/// name once, every joint between links the file defines, no link the child of two joints,
/// only joint types workcell moves.
fn joint_tables<'r>(
    cx: &Ctx<'_>,
    robot: &'r urdf_rs::Robot,
) -> Result<JointTables<'r>, InputError> {
    let link_index: HashMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    if link_index.len() != robot.links.len() {
        let dup = robot
            .links
            .iter()
            .enumerate()
            .find(|(i, l)| link_index.get(l.name.as_str()) != Some(i))
            .map(|(_, l)| l.name.clone())
            .unwrap_or_default();
        return Err(cx.err(
            Some(&dup),
            format!(
                "two links are named {}; every link of a robot needs its own name",
                quoted(&dup)
            ),
        ));
    }
    // Joint names are how logs, programmes and exports name a joint's column: one name, one
    // joint.
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    for joint in &robot.joints {
        let count = joint_names.entry(joint.name.as_str()).or_insert(0);
        *count += 1;
        if *count == 2 {
            return Err(cx.err(
                Some(&joint.name),
                format!(
                    "two joints are named {}; every joint of a robot needs its own name",
                    quoted(&joint.name)
                ),
            ));
        }
    }
    // The joint whose child each link is.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        let find = |name: &str| {
            link_index.get(name).copied().ok_or_else(|| {
                cx.err(
                    Some(&joint.name),
                    format!(
                        "joint {} names link {}, which the file does not define",
                        quoted(&joint.name),
                        quoted(name)
                    ),
                )
            })
        };
        let parent = find(&joint.parent.link)?;
        let child = find(&joint.child.link)?;
        if let Some(slot) = parent_joint.get_mut(child) {
            if let Some(other) = slot {
                let other = robot.joints.get(*other).map_or("", |o| o.name.as_str());
                return Err(cx.err(
                    Some(&joint.name),
                    format!(
                        "not a serial chain: link {} is the child of joints {} and {}",
                        quoted(&joint.child.link),
                        quoted(other),
                        quoted(&joint.name)
                    ),
                ));
            }
            *slot = Some(j);
        }
        if let Some(list) = children.get_mut(parent) {
            list.push(j);
        }
        match joint.joint_type {
            urdf_rs::JointType::Revolute
            | urdf_rs::JointType::Continuous
            | urdf_rs::JointType::Prismatic
            | urdf_rs::JointType::Fixed => {}
            ref other => {
                return Err(cx.err(
                    Some(&joint.name),
                    format!(
                        "joint {} has type {}; workcell moves revolute, continuous and \
                         prismatic joints (and fixed ones)",
                        quoted(&joint.name),
                        format!("{other:?}").to_lowercase()
                    ),
                ));
            }
        }
    }
    Ok((link_index, parent_joint, children))
}

/// The tree's root, its links in depth-first order from the root (a parent before its
/// children), and each link's depth (movable joints, all joints) on the way from the root.
fn depth_first(
    cx: &Ctx<'_>,
    robot: &urdf_rs::Robot,
    link_index: &HashMap<&str, usize>,
    parent_joint: &[Option<usize>],
    children: &[Vec<usize>],
) -> Result<DepthFirst, InputError> {
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint.get(l).is_some_and(Option::is_none))
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => {
            return Err(cx.err(
                None,
                "not a serial chain: every link is some joint's child (a loop)".into(),
            ));
        }
        [a, b, ..] => {
            let name = |i: &usize| robot.links.get(*i).map_or("", |l| l.name.as_str());
            return Err(cx.err(
                Some(name(b)),
                format!(
                    "not a serial chain: links {} and {} are both roots (no joint connects them)",
                    quoted(name(a)),
                    quoted(name(b))
                ),
            ));
        }
    };
    // Depth-first from the root: every link's path length (movable, all joints).
    let movable = |j: usize| movable_joint(robot, j);
    let mut order = Vec::with_capacity(robot.links.len());
    let mut depth = vec![(0usize, 0usize); robot.links.len()];
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        order.push(l);
        let (m, a) = depth.get(l).copied().unwrap_or_default();
        for &j in children.get(l).map_or(&[][..], Vec::as_slice).iter().rev() {
            if let Some(c) = robot
                .joints
                .get(j)
                .and_then(|jt| link_index.get(jt.child.link.as_str()))
            {
                if let Some(slot) = depth.get_mut(*c) {
                    *slot = (m + usize::from(movable(j)), a + 1);
                }
                stack.push(*c);
            }
        }
    }
    if order.len() != robot.links.len() {
        return Err(cx.err(
            None,
            "not a serial chain: some links are not connected to the root".into(),
        ));
    }
    Ok((root, order, depth))
}

/// Whether joint `j` moves (is not fixed).
fn movable_joint(robot: &urdf_rs::Robot, j: usize) -> bool {
    robot
        .joints
        .get(j)
        .is_some_and(|jt| jt.joint_type != urdf_rs::JointType::Fixed)
}

/// The collision shapes of the links, in link order: each one's single fit, its entry in the
/// fit table, and the shape itself.
#[derive(Debug, Default)]
struct Collisions {
    volumes: Vec<LinkVolume>,
    fits: Vec<Fit>,
    shapes: Vec<CollisionShape>,
}

/// Where each link sits: its chain frame and `frame_from_link`.
type Placement = (usize, Isometry3<f64>);

/// Parses a URDF file's text into a model; meshes are found through `resolver`.
///
/// # Errors
/// Not a URDF, not a serial chain, `tip_link` not a link, a joint type workcell does not move
/// (floating, planar), a revolute or prismatic joint without `<limit>`, a non-finite number,
/// a mesh that does not exist or cannot be read.
#[allow(clippy::too_many_lines)]
pub fn parse_urdf(
    file: &Path,
    source: &str,
    resolver: &Resolver,
    tip_link: Option<&str>,
) -> Result<RobotModel, InputError> {
    let cx = Ctx {
        file,
        source,
        resolver,
    };
    if let Some(at) = crate::input::xml_depth::too_deep(source.as_bytes(), MAX_XML_DEPTH) {
        return Err(InputError::Syntax {
            file: file.to_path_buf(),
            location: Some(Location::of_offset(source, at)),
            message: format!(
                "the elements nest more than {MAX_XML_DEPTH} deep; a URDF nests a dozen deep"
            ),
        });
    }
    let robot = urdf_rs::read_from_string(source)
        .map_err(|e| cx.err(None, format!("not a valid URDF file: {e}")))?;
    if robot.links.is_empty() {
        return Err(cx.err(None, "the URDF has no <link>".into()));
    }
    let (link_index, parent_joint, children) = joint_tables(&cx, &robot)?;
    let (root, order, depth) = depth_first(&cx, &robot, &link_index, &parent_joint, &children)?;
    let movable = |j: usize| movable_joint(&robot, j);
    let tip = match tip_link {
        Some(name) => *link_index.get(name).ok_or_else(|| {
            cx.err(
                None,
                format!("tip_link {} is not a link of the URDF", quoted(name)),
            )
        })?,
        None => {
            // The deepest link; ties go to the first in the file.
            let mut best = root;
            for l in 0..robot.links.len() {
                if depth.get(l) > depth.get(best) {
                    best = l;
                }
            }
            best
        }
    };
    // The chain's joints, root to tip.
    let mut path = Vec::new();
    let mut at = tip;
    while let Some(Some(j)) = parent_joint.get(at) {
        path.push(*j);
        at = robot
            .joints
            .get(*j)
            .and_then(|jt| link_index.get(jt.parent.link.as_str()))
            .copied()
            .unwrap_or(root);
    }
    path.reverse();
    let on_path: std::collections::HashSet<usize> = path.iter().copied().collect();
    let n_movable = path.iter().filter(|&&j| movable(j)).count();
    let tip_name = robot.links.get(tip).map_or("", |l| l.name.as_str());
    if !(1..=MAX_JOINTS).contains(&n_movable) {
        return Err(cx.err(
            Some(tip_name),
            format!(
                "the chain from {} to {} has {n_movable} movable joints; workcell needs 1 to {MAX_JOINTS}",
                quoted(robot.links.get(root).map_or("", |l| l.name.as_str())),
                quoted(tip_name)
            ),
        ));
    }

    // Place every link, building the chain's joints on the way (depth-first order: a parent
    // is placed before its children).
    let mut placement: Vec<Option<Placement>> = vec![None; robot.links.len()];
    if let Some(slot) = placement.get_mut(root) {
        *slot = Some((0, Isometry3::identity()));
    }
    let mut axis_joints = Vec::new();
    let mut joints = Vec::new();
    // Movable chain joints get frames 1..=n in chain order.
    let frame_of: HashMap<usize, usize> = path
        .iter()
        .filter(|&&j| movable(j))
        .enumerate()
        .map(|(k, &j)| (j, k + 1))
        .collect();
    let mut chain_steps: Vec<Option<(AxisJoint, Joint)>> = vec![None; n_movable];
    for &l in &order {
        let Some((frame, offset)) = placement.get(l).copied().flatten() else {
            continue;
        };
        for &j in children.get(l).map_or(&[][..], Vec::as_slice) {
            let Some(joint) = robot.joints.get(j) else {
                continue;
            };
            let origin = cx.pose(&joint.name, "origin", &joint.origin)?;
            let Some(&child) = link_index.get(joint.child.link.as_str()) else {
                continue;
            };
            let placed = if let (true, Some(&f)) = (on_path.contains(&j), frame_of.get(&j)) {
                let (model_joint, step) = axis_joint(&cx, joint, offset * origin)?;
                if let Some(slot) = chain_steps.get_mut(f - 1) {
                    *slot = Some((step, model_joint));
                }
                (f, Isometry3::identity())
            } else {
                // Fixed, or off the chain: rigid at joint value 0 (checked all the same).
                if joint.joint_type != urdf_rs::JointType::Fixed {
                    axis_joint(&cx, joint, origin)?;
                }
                (frame, offset * origin)
            };
            if let Some(slot) = placement.get_mut(child) {
                *slot = Some(placed);
            }
        }
    }
    for (axis, joint) in chain_steps.into_iter().flatten() {
        axis_joints.push(axis);
        joints.push(joint);
    }
    let chain = Chain::from_axes(&axis_joints);

    let mut link_frames = Vec::new();
    let mut collisions = Collisions::default();
    let mut meshes = Vec::new();
    for &l in &order {
        let (Some(link), Some((frame, frame_from_link))) =
            (robot.links.get(l), placement.get(l).copied().flatten())
        else {
            continue;
        };
        link_frames.push(LinkFrame {
            name: link.name.clone(),
            frame,
            frame_from_link,
        });
        let mut collision_meshes = Vec::new();
        cx.link_collisions(
            link,
            (frame, frame_from_link),
            &mut collision_meshes,
            &mut collisions,
        )?;
        let mut visual_meshes = Vec::new();
        for v in &link.visual {
            if let urdf_rs::Geometry::Mesh { filename, scale } = &v.geometry {
                let link_from_shape = cx.pose(&link.name, "visual origin", &v.origin)?;
                let (_, mesh) = cx.mesh(&link.name, filename, scale.as_ref())?;
                visual_meshes.push((frame_from_link * link_from_shape, mesh));
            }
        }
        let drawn = if visual_meshes.is_empty() {
            collision_meshes
        } else {
            visual_meshes
        };
        let drawing = link_drawing(&link.name, frame, &drawn);
        if !drawing.edges.is_empty() {
            meshes.push(drawing);
        }
    }
    let Collisions {
        volumes,
        fits,
        shapes,
    } = collisions;
    let tight = tight_volumes(&shapes, &volumes);
    trim_to_budget(&mut meshes, EDGE_BUDGET);
    simplify_to_budget(&mut meshes, OCCLUDER_BUDGET);
    for m in &mut meshes {
        m.edge_faces = edge_faces(&m.faces, &m.edge_vertices);
    }
    if volumes.is_empty() {
        return Err(cx.err(
            None,
            "no link has a <collision> shape: workcell needs at least one collision volume \
             (or give them in a model file with urdf = ...)"
                .into(),
        ));
    }
    let name = if robot.name.trim().is_empty() {
        file.file_stem()
            .map_or_else(|| "urdf".to_owned(), |s| s.to_string_lossy().into_owned())
    } else {
        robot.name.clone()
    };
    Ok(RobotModel::from_chain(
        name,
        joints,
        chain,
        link_frames,
        meshes,
        (volumes, tight),
        fits,
        shapes,
    ))
}

/// A link's drawing: the feature edges and faces of its meshes (`drawn`, each at its pose in
/// the link's chain frame `frame`).
fn link_drawing(link: &str, frame: usize, drawn: &[(Isometry3<f64>, Mesh)]) -> LinkMesh {
    let mut drawing = LinkMesh {
        link: link.to_owned(),
        frame,
        edges: Vec::new(),
        vertices: Vec::new(),
        faces: Vec::new(),
        edge_vertices: Vec::new(),
        edge_faces: Vec::new(),
    };
    for (frame_from_shape, mesh) in drawn {
        let (welded, edges) = feature_edge_indices(mesh);
        let offset = drawing.vertices.len();
        drawing
            .vertices
            .extend(welded.vertices.iter().map(|p| frame_from_shape * p));
        drawing.faces.extend(
            welded
                .triangles
                .iter()
                .map(|t| t.iter().map(|&i| offset + i).collect()),
        );
        for [a, b] in edges {
            if let (Some(&pa), Some(&pb)) = (
                drawing.vertices.get(offset + a),
                drawing.vertices.get(offset + b),
            ) {
                drawing.edges.push([pa, pb]);
                drawing.edge_vertices.push([offset + a, offset + b]);
            }
        }
    }
    drawing
}

/// The tight volumes of every collision shape ([`fit_pieces`], the shapes fitted on every
/// core): `single[k]` is shape `k`'s single fit, kept where the shape is a sphere or a capsule
/// (exact already) or no piece could be fitted. Pieces are named `LINK K.P`.
fn tight_volumes(shapes: &[CollisionShape], single: &[LinkVolume]) -> Vec<LinkVolume> {
    use rayon::prelude::*;
    let pieces: Vec<Vec<crate::kernel::geometry::Volume>> = shapes
        .par_iter()
        .map(|s| {
            s.hull_triangles()
                .map(|t| fit_pieces(&t, PIECES_PER_SHAPE))
                .unwrap_or_default()
        })
        .collect();
    let mut out = Vec::new();
    for (one, p) in single.iter().zip(&pieces) {
        match p.as_slice() {
            [] => out.push(one.clone()),
            [v] => out.push(LinkVolume {
                shape: *v,
                ..one.clone()
            }),
            many => out.extend(many.iter().enumerate().map(|(i, v)| LinkVolume {
                name: format!("{}.{}", one.name, i + 1),
                link: one.link.clone(),
                frame: one.frame,
                shape: *v,
            })),
        }
    }
    out
}

/// The capsule of a URDF `<capsule>`: radius `r`, cylinder length `l` along z.
fn capsule_z(r: f64, l: f64) -> crate::kernel::geometry::Volume {
    crate::kernel::geometry::Volume::Capsule(crate::kernel::geometry::Capsule {
        axis: crate::kernel::geometry::Segment {
            start: Point3::new(0.0, 0.0, -l / 2.0),
            end: Point3::new(0.0, 0.0, l / 2.0),
        },
        radius: r,
    })
}

/// Keeps the longest edges of the whole robot within `budget` (the drawing's cost per frame).
fn trim_to_budget(meshes: &mut [LinkMesh], budget: usize) {
    let total: usize = meshes.iter().map(|m| m.edges.len()).sum();
    if total <= budget {
        return;
    }
    let mut lengths: Vec<f64> = meshes
        .iter()
        .flat_map(|m| m.edges.iter().map(|[a, b]| (b - a).norm()))
        .collect();
    lengths.sort_by(|a, b| b.total_cmp(a));
    let cut = lengths
        .get(budget.saturating_sub(1))
        .copied()
        .unwrap_or(0.0);
    let mut kept = 0;
    for m in meshes.iter_mut() {
        let (edges, ends): (Vec<_>, Vec<_>) = m
            .edges
            .iter()
            .zip(&m.edge_vertices)
            .filter(|([a, b], _)| {
                let keep = (b - a).norm() >= cut && kept < budget;
                kept += usize::from(keep);
                keep
            })
            .map(|(e, v)| (*e, *v))
            .unzip();
        m.edges = edges;
        m.edge_vertices = ends;
    }
}

/// A movable joint of the URDF as the chain takes it, with its range.
fn axis_joint(
    cx: &Ctx<'_>,
    joint: &urdf_rs::Joint,
    origin: Isometry3<f64>,
) -> Result<(Joint, AxisJoint), InputError> {
    let near = joint.name.as_str();
    cx.finite(near, "axis", &joint.axis.xyz.0)?;
    // Only the direction counts: scaled by its largest component first, so that no size
    // (1e308) overflows the norm.
    let v = Vector3::from(joint.axis.xyz.0);
    let largest = v.amax();
    let v = if largest > 0.0 { v / largest } else { v };
    let axis = Unit::try_new(v, 1e-12).ok_or_else(|| {
        cx.err(
            Some(near),
            format!("joint {}: the axis has no direction (0 0 0)", quoted(near)),
        )
    })?;
    let kind = match joint.joint_type {
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        _ => JointKind::Revolute,
    };
    let limit = &joint.limit;
    let range_deg = if kind == JointKind::Continuous {
        [ANGLE_DEG.min, ANGLE_DEG.max]
    } else {
        if *limit == urdf_rs::JointLimit::default() {
            return Err(cx.err(
                Some(near),
                format!(
                    "joint {} is {} but has no <limit lower=.. upper=..>",
                    quoted(near),
                    kind.name()
                ),
            ));
        }
        cx.finite(near, "limit", &[limit.lower, limit.upper])?;
        let scale = if kind == JointKind::Prismatic {
            MM_PER_M
        } else {
            1.0_f64.to_degrees()
        };
        let range = [limit.lower * scale, limit.upper * scale];
        if range[0] > range[1] || !range.iter().all(|&v| ANGLE_DEG.contains(v)) {
            return Err(cx.err(
                Some(near),
                format!(
                    "joint {}: limit lower {} upper {} must be lower <= upper, within {}",
                    quoted(near),
                    limit.lower,
                    limit.upper,
                    ANGLE_DEG.describe()
                ),
            ));
        }
        range
    };
    Ok((
        Joint {
            name: joint.name.clone(),
            kind,
            range_deg,
        },
        AxisJoint { origin, axis, kind },
    ))
}
