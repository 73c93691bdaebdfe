//! Reading a robot model from TOML: raw serde structs first, then a validated [`RobotModel`].
//!
//! The format is documented in the README ("Robot model files"): six `[[joint]]` tables with standard
//! DH parameters, `[[link]]` wireframe solids with 1-based face vertex numbers (the paper's Fig. 2.1),
//! and `[[volume]]` capsules and spheres.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use serde::Deserialize;

use crate::input::error::{InputError, invalid, quoted};
use crate::input::limits::{
    ANGLE_DEG, COORDINATE_MM, RADIUS_MM, RealRange, fmt_values, name_problem, to_numbers,
};
use crate::input::model::dh::DhJoint;
use crate::input::model::robot_model::{LinkSolid, LinkVolume, RobotModel};
use crate::input::model::solid::{Solid, SolidDefect};
use crate::input::model::urdf::{Files, Resolver, parse_urdf};
use crate::input::toml_span::KeySeg;
use crate::kernel::format::format_number;
use crate::kernel::geometry::{Capsule, Segment, Sphere, Volume};
use crate::kernel::pose::MAX_JOINTS;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobotFile {
    name: String,
    /// `standard` (default) or `modified` DH.
    convention: Option<String>,
    /// A URDF file (relative to this file) that gives the chain, solids and volumes instead of
    /// `[[joint]]` tables; `[[volume]]` tables then replace the volumes fitted to the links
    /// they name.
    urdf: Option<String>,
    /// The URDF chain's last link (default: the end of the longest chain).
    tip_link: Option<String>,
    /// Folders searched for the URDF's `package://` meshes, relative to this file.
    #[serde(default)]
    package_paths: Vec<String>,
    /// `tight` (the default) or `single`: the volumes fitted to the URDF's collision shapes.
    fit: Option<String>,
    #[serde(default)]
    joint: Vec<RawJoint>,
    #[serde(default)]
    link: Vec<RawLink>,
    #[serde(default)]
    volume: Vec<RawVolume>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: Option<String>,
    alpha_deg: f64,
    a_mm: f64,
    d_mm: f64,
    range_deg: Vec<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: String,
    frame: i64,
    vertices_mm: Vec<Vec<toml::Value>>,
    faces: Vec<Vec<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVolume {
    name: String,
    kind: String,
    frame: Option<i64>,
    /// For URDF models: the link the volume belongs to, coordinates in that link's frame.
    link: Option<String>,
    from_mm: Option<Vec<toml::Value>>,
    to_mm: Option<Vec<toml::Value>>,
    centre_mm: Option<Vec<toml::Value>>,
    radius_mm: f64,
}

/// Exactly `N` finite numbers within `range` (length first, then types, then values), or the
/// message saying what is wrong.
fn fixed<const N: usize>(
    values: &[toml::Value],
    what: &str,
    range: RealRange,
) -> Result<[f64; N], String> {
    if values.len() != N {
        return Err(format!(
            "needs exactly {N} values ({what}), found {}",
            values.len()
        ));
    }
    let numbers = to_numbers(values)?;
    if let Some(&v) = numbers.iter().find(|&&v| !range.contains(v)) {
        return Err(if v.is_finite() {
            format!(
                "each value must be {}; {} is not",
                range.describe(),
                format_number(v)
            )
        } else {
            format!("values must be finite numbers; {v} is not")
        });
    }
    let mut out = [0.0; N];
    out.copy_from_slice(&numbers);
    Ok(out)
}

/// The 1-based face a solid defect is about, if it is about one face.
fn defect_face(defect: &SolidDefect) -> Option<usize> {
    match defect {
        SolidDefect::TooFewVertices { face, .. }
        | SolidDefect::IndexOutOfRange { face, .. }
        | SolidDefect::RepeatedVertex { face, .. }
        | SolidDefect::NotPlanar { face, .. }
        | SolidDefect::Degenerate { face }
        | SolidDefect::OpenOrInconsistentEdge { face, .. } => Some(*face),
        SolidDefect::InsideOut => None,
    }
}

/// Parses and validates a robot model file's text.
///
/// Every bound comes from [`crate::input::limits`]: lengths and coordinates within ±100 m, radii up to
/// 10 m, angles within ten turns, names of plain text.
///
/// # Errors
/// TOML syntax and type errors with line and column; semantic errors naming the key and value.
pub fn parse_robot_model(file: &Path, source: &str) -> Result<RobotModel, InputError> {
    parse_robot_model_in(file, source, Files::Disk)
}

/// As [`parse_robot_model`], reading a URDF and its meshes from `files`.
///
/// # Errors
/// As [`parse_robot_model`], and the URDF's errors ([`crate::input::model::urdf::parse_urdf`]).
pub fn parse_robot_model_in(
    file: &Path,
    source: &str,
    files: Files,
) -> Result<RobotModel, InputError> {
    let raw: RawRobotFile =
        toml::from_str(source).map_err(|e| InputError::from_toml(file, source, &e))?;
    let bad = |path: &[KeySeg<'_>], value: String, message: String| {
        invalid(file, source, path, value, message)
    };
    let check_name =
        |path: &[KeySeg<'_>], name: &str, what: &str| check_name(file, source, path, name, what);

    check_name(&[KeySeg::Key("name")], &raw.name, "model")?;
    if let Some(urdf) = &raw.urdf {
        return with_urdf(file, source, files, &raw, urdf);
    }
    for key in ["tip_link", "package_paths", "fit"] {
        let given = match key {
            "tip_link" => raw.tip_link.is_some(),
            "fit" => raw.fit.is_some(),
            _ => !raw.package_paths.is_empty(),
        };
        if given {
            return Err(bad(
                &[KeySeg::Key(key)],
                "(given)".into(),
                "is only used with 'urdf = ...'; remove it".into(),
            ));
        }
    }
    let modified = match raw.convention.as_deref() {
        None | Some("standard") => false,
        Some("modified") => true,
        Some(other) => {
            return Err(bad(
                &[KeySeg::Key("convention")],
                quoted(other),
                "unknown DH convention; use 'standard' or 'modified'".into(),
            ));
        }
    };
    if !(1..=MAX_JOINTS).contains(&raw.joint.len()) {
        return Err(bad(
            &[KeySeg::Key("joint")],
            format!("{} tables", raw.joint.len()),
            format!("a model needs from 1 to {MAX_JOINTS} [[joint]] tables"),
        ));
    }
    let n = raw.joint.len();
    let joints = dh_joints(file, source, &raw.joint)?;
    let frame_ok = |f: i64| usize::try_from(f).ok().filter(|&f| f <= n);
    let links = raw
        .link
        .into_iter()
        .enumerate()
        .map(|(i, l)| link_solid(file, source, i, l, n))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, l) in links.iter().enumerate() {
        if links[..i].iter().any(|other| other.name == l.name) {
            return Err(bad(
                &[KeySeg::Key("link"), KeySeg::Index(i), KeySeg::Key("name")],
                quoted(&l.name),
                "another link has this name; every link needs its own".into(),
            ));
        }
    }

    let volumes = parse_volumes(file, source, &raw.volume, &|v, at| {
        let Some(f) = v.frame else {
            return Err(invalid(
                file,
                source,
                &at("kind"),
                quoted(&v.name),
                "a volume needs 'frame' (a DH frame number)".to_owned(),
            ));
        };
        frame_ok(f)
            .map(|f| (f, format!("link{f}"), nalgebra::Isometry3::identity()))
            .ok_or_else(|| {
                invalid(
                    file,
                    source,
                    &at("frame"),
                    f.to_string(),
                    format!("must be a DH frame from 0 to {n}"),
                )
            })
    })?;
    if volumes.is_empty() {
        return Err(bad(
            &[KeySeg::Key("name")],
            quoted(&raw.name),
            "a model needs at least one [[volume]] to check collisions".into(),
        ));
    }
    Ok(if modified {
        RobotModel::new_modified_dh(raw.name, joints, links, volumes)
    } else {
        RobotModel::new(raw.name, joints, links, volumes)
    })
}

/// The `[[joint]]` tables of a DH model, checked: ranges, names unique.
fn dh_joints(
    file: &Path,
    source: &str,
    raw_joints: &[RawJoint],
) -> Result<Vec<DhJoint>, InputError> {
    let bad = |path: &[KeySeg<'_>], value: String, message: String| {
        invalid(file, source, path, value, message)
    };
    let check_name =
        |path: &[KeySeg<'_>], name: &str, what: &str| check_name(file, source, path, name, what);
    let mut joints = Vec::with_capacity(raw_joints.len());
    for (i, j) in raw_joints.iter().enumerate() {
        for (key, v, range) in [
            ("alpha_deg", j.alpha_deg, ANGLE_DEG),
            ("a_mm", j.a_mm, COORDINATE_MM),
            ("d_mm", j.d_mm, COORDINATE_MM),
        ] {
            if !range.contains(v) {
                return Err(bad(
                    &[KeySeg::Key("joint"), KeySeg::Index(i), KeySeg::Key(key)],
                    format_number(v),
                    format!("must be {}", range.describe()),
                ));
            }
        }
        let at_range = [
            KeySeg::Key("joint"),
            KeySeg::Index(i),
            KeySeg::Key("range_deg"),
        ];
        let [lo, hi] = fixed::<2>(&j.range_deg, "min, max", ANGLE_DEG)
            .map_err(|m| bad(&at_range, fmt_values(&j.range_deg), m))?;
        if lo > hi {
            return Err(bad(
                &at_range,
                fmt_values(&j.range_deg),
                "must be two finite numbers, min <= max".into(),
            ));
        }
        let name = j.name.clone().unwrap_or_else(|| format!("joint{}", i + 1));
        check_name(
            &[KeySeg::Key("joint"), KeySeg::Index(i), KeySeg::Key("name")],
            &name,
            "joint",
        )?;
        if joints.iter().any(|other: &DhJoint| other.name == name) {
            return Err(bad(
                &[KeySeg::Key("joint"), KeySeg::Index(i), KeySeg::Key("name")],
                quoted(&name),
                "another joint has this name; every joint needs its own".into(),
            ));
        }
        joints.push(DhJoint {
            name,
            alpha_rad: j.alpha_deg.to_radians(),
            a_mm: j.a_mm,
            d_mm: j.d_mm,
            range_deg: [lo, hi],
        });
    }
    Ok(joints)
}

/// Link `i`'s `[[link]]` table as a checked wireframe solid on DH frame 0..=n.
fn link_solid(
    file: &Path,
    source: &str,
    i: usize,
    l: RawLink,
    n: usize,
) -> Result<LinkSolid, InputError> {
    let bad = |path: &[KeySeg<'_>], value: String, message: String| {
        invalid(file, source, path, value, message)
    };
    let check_name =
        |path: &[KeySeg<'_>], name: &str, what: &str| check_name(file, source, path, name, what);
    let at = |key: &'static str| [KeySeg::Key("link"), KeySeg::Index(i), KeySeg::Key(key)];
    check_name(&at("name"), &l.name, "link")?;
    let frame = usize::try_from(l.frame)
        .ok()
        .filter(|&f| f <= n)
        .ok_or_else(|| {
            bad(
                &at("frame"),
                l.frame.to_string(),
                format!("must be a DH frame from 0 to {n}"),
            )
        })?;
    let mut vertices = Vec::with_capacity(l.vertices_mm.len());
    for (k, v) in l.vertices_mm.iter().enumerate() {
        let p = fixed::<3>(v, "x, y, z", COORDINATE_MM).map_err(|m| {
            bad(
                &[
                    KeySeg::Key("link"),
                    KeySeg::Index(i),
                    KeySeg::Key("vertices_mm"),
                    KeySeg::Index(k),
                ],
                fmt_values(v),
                format!("vertex {} of link {}: {m}", k + 1, quoted(&l.name)),
            )
        })?;
        vertices.push(Point3::new(p[0], p[1], p[2]));
    }
    if l.faces.is_empty() {
        return Err(bad(
            &at("faces"),
            "[]".into(),
            format!(
                "link {} has no faces; a solid needs faces that close it",
                quoted(&l.name)
            ),
        ));
    }
    let mut faces = Vec::with_capacity(l.faces.len());
    for (f, face) in l.faces.iter().enumerate() {
        let mut out = Vec::with_capacity(face.len());
        for &n in face {
            let idx = usize::try_from(n)
                .ok()
                .filter(|&n| (1..=l.vertices_mm.len()).contains(&n))
                .ok_or_else(|| {
                    bad(
                        &[KeySeg::Key("link"), KeySeg::Index(i), KeySeg::Key("faces"), KeySeg::Index(f)],
                        format!("{face:?}"),
                        format!(
                            "face {} of link {} names vertex {n}, but vertices are numbered 1 to {}",
                            f + 1,
                            quoted(&l.name),
                            l.vertices_mm.len()
                        ),
                    )
                })?;
            out.push(idx - 1);
        }
        faces.push(out);
    }
    let solid = Solid { vertices, faces };
    solid.validate().map_err(|defect| {
        // Point at the face the defect names, when it names one.
        let face = defect_face(&defect).and_then(|f| Some((f, l.faces.get(f.checked_sub(1)?)?)));
        match face {
            Some((f, vertices)) => bad(
                &[
                    KeySeg::Key("link"),
                    KeySeg::Index(i),
                    KeySeg::Key("faces"),
                    KeySeg::Index(f - 1),
                ],
                format!("{vertices:?}"),
                format!("link {}: {defect}", quoted(&l.name)),
            ),
            None if defect == SolidDefect::InsideOut && encloses_no_volume(&solid) => bad(
                &at("faces"),
                format!("link {}", quoted(&l.name)),
                "the faces are closed but enclose no volume (a flat solid); \
                 a link solid needs a volume"
                    .into(),
            ),
            None => bad(
                &at("faces"),
                format!("link {}", quoted(&l.name)),
                defect.to_string(),
            ),
        }
    })?;
    Ok(LinkSolid {
        name: l.name,
        frame,
        solid,
    })
}

/// Where a `[[volume]]` goes: chain frame, link name and `frame_from_link`.
type VolumePlace = (usize, String, nalgebra::Isometry3<f64>);

/// The key path of one of a volume's keys.
type VolumeKey<'k> = &'k dyn Fn(&'static str) -> [KeySeg<'static>; 3];

/// Places a volume.
type Placer<'p> = &'p dyn Fn(&RawVolume, VolumeKey<'_>) -> Result<VolumePlace, InputError>;

/// A model file with `urdf = ...`: the URDF's model, its volumes replaced link by link.
fn with_urdf(
    file: &Path,
    source: &str,
    files: Files,
    raw: &RawRobotFile,
    urdf: &str,
) -> Result<RobotModel, InputError> {
    let bad = |key: &'static str, value: String, message: String| {
        invalid(file, source, &[KeySeg::Key(key)], value, message)
    };
    if !raw.joint.is_empty() || !raw.link.is_empty() || raw.convention.is_some() {
        return Err(bad(
            "urdf",
            quoted(urdf),
            "a model with 'urdf' takes its joints and solids from the URDF; remove [[joint]], \
             [[link]] and 'convention'"
                .into(),
        ));
    }
    let dir = file.parent().unwrap_or_else(|| Path::new(""));
    let urdf_path = dir.join(urdf);
    let text = match files {
        Files::Disk => crate::input::file_read::read_text(&urdf_path)?,
        Files::Embedded(_) => {
            let bytes = files_read(files, &urdf_path)
                .ok_or_else(|| bad("urdf", quoted(urdf), "no such embedded file".into()))?;
            String::from_utf8(bytes).map_err(|_| {
                bad(
                    "urdf",
                    quoted(urdf),
                    "the embedded URDF is not UTF-8".into(),
                )
            })?
        }
    };
    let mut package_paths: Vec<std::path::PathBuf> =
        raw.package_paths.iter().map(|p| dir.join(p)).collect();
    let resolver = match files {
        Files::Disk => Resolver::disk(std::mem::take(&mut package_paths)),
        Files::Embedded(_) => Resolver {
            package_paths,
            files,
        },
    };
    let mut model = parse_urdf(&urdf_path, &text, &resolver, raw.tip_link.as_deref())?;
    model.name.clone_from(&raw.name);
    let frames: Vec<(String, usize, nalgebra::Isometry3<f64>)> = model
        .link_frames
        .iter()
        .map(|l| (l.name.clone(), l.frame, l.frame_from_link))
        .collect();
    let own = parse_volumes(file, source, &raw.volume, &|v, at| {
        let Some(link) = &v.link else {
            return Err(invalid(
                file,
                source,
                &at("kind"),
                quoted(&v.name),
                "a volume of a URDF model needs 'link' (the URDF link it belongs to)".to_owned(),
            ));
        };
        frames
            .iter()
            .find(|(name, _, _)| name == link)
            .map(|(name, f, off)| (*f, name.clone(), *off))
            .ok_or_else(|| {
                invalid(
                    file,
                    source,
                    &at("link"),
                    quoted(link),
                    "is not a link of the URDF chain".to_owned(),
                )
            })
    })?;
    check_contains(file, source, &raw.volume, &own, &model)?;
    model.replace_volumes(&own);
    if let Some(fit) = &raw.fit {
        let mode = crate::input::model::FitMode::from_name(fit).ok_or_else(|| {
            bad(
                "fit",
                quoted(fit),
                "use 'tight' (several volumes per collision shape, the default) or 'single' \
                 (one capsule per shape)"
                    .into(),
            )
        })?;
        model = model.with_fit(mode);
    }
    if model.volumes.is_empty() {
        return Err(bad(
            "name",
            quoted(&raw.name),
            "a model needs at least one collision volume".into(),
        ));
    }
    Ok(model)
}

/// Every link whose volumes the file writes by hand must still contain that link's URDF
/// collision shapes ([`crate::input::model::containment::worst_escape`]): otherwise a collision of the
/// real geometry could be reported clear.
fn check_contains(
    file: &Path,
    source: &str,
    raw: &[RawVolume],
    own: &[LinkVolume],
    model: &RobotModel,
) -> Result<(), InputError> {
    let mut links: Vec<&str> = own.iter().map(|v| v.link.as_str()).collect();
    links.dedup();
    for link in links {
        let shapes: Vec<_> = model
            .collision_shapes
            .iter()
            .filter(|s| s.link == link)
            .collect();
        let volumes: Vec<Volume> = own
            .iter()
            .filter(|v| v.link == link)
            .map(|v| v.shape)
            .collect();
        let Some(escape) = crate::input::model::containment::worst_escape(&shapes, &volumes) else {
            continue;
        };
        let i = own.iter().position(|v| v.link == link).unwrap_or(0);
        let name = raw.get(i).map_or("", |v| v.name.as_str());
        // In the link's own frame, as the volumes are written.
        let p = model
            .link_frames
            .iter()
            .find(|l| l.name == link)
            .map_or(escape.point, |l| {
                l.frame_from_link.inverse_transform_point(&escape.point)
            });
        let mm = |x: f64| format!("{x:.2}");
        return Err(invalid(
            file,
            source,
            &[KeySeg::Key("volume"), KeySeg::Index(i), KeySeg::Key("link")],
            quoted(link),
            format!(
                "volume {} and the link's other volumes do not contain its URDF collision \
                 geometry: the point ({}, {}, {}) mm (link frame) of its {} lies {} mm outside \
                 them; make the volumes cover the URDF's shapes, or remove them to use the \
                 fitted ones",
                quoted(name),
                mm(p.x),
                mm(p.y),
                mm(p.z),
                escape.shape,
                mm(escape.outside_mm),
            ),
        ));
    }
    Ok(())
}

/// An embedded file's bytes.
fn files_read(files: Files, path: &Path) -> Option<Vec<u8>> {
    match files {
        Files::Disk => std::fs::read(path).ok(),
        Files::Embedded(list) => list
            .iter()
            .find(|(p, _)| Path::new(p) == path)
            .map(|(_, b)| b.to_vec()),
    }
}

/// A name that must be present and printable, else the error naming it at `path`.
fn check_name(
    file: &Path,
    source: &str,
    path: &[KeySeg<'_>],
    name: &str,
    what: &str,
) -> Result<(), InputError> {
    match name_problem(name) {
        None => Ok(()),
        Some(_) if name.trim().is_empty() => Err(invalid(
            file,
            source,
            path,
            "''",
            format!("a {what} needs a name"),
        )),
        Some(problem) => Err(invalid(
            file,
            source,
            path,
            quoted(name),
            format!("a {what} name {problem}"),
        )),
    }
}

/// The `[[volume]]` tables, each placed by `place` (its frame, link and `frame_from_link`).
fn parse_volumes(
    file: &Path,
    source: &str,
    raw: &[RawVolume],
    place: Placer<'_>,
) -> Result<Vec<LinkVolume>, InputError> {
    let bad = |path: &[KeySeg<'_>], value: String, message: String| {
        invalid(file, source, path, value, message)
    };
    let check_name =
        |path: &[KeySeg<'_>], name: &str, what: &str| check_name(file, source, path, name, what);
    let mut volumes = Vec::with_capacity(raw.len());
    for (i, v) in raw.iter().enumerate() {
        let at = |key: &'static str| [KeySeg::Key("volume"), KeySeg::Index(i), KeySeg::Key(key)];
        check_name(&at("name"), &v.name, "volume")?;
        if raw.iter().take(i).any(|other| other.name == v.name) {
            return Err(bad(
                &at("name"),
                quoted(&v.name),
                "another volume has this name; every volume needs its own".into(),
            ));
        }
        let (frame, link, frame_from_link) = place(v, &at)?;
        let uses: &[&str] = match v.kind.as_str() {
            "capsule" => &["from_mm", "to_mm"],
            "sphere" => &["centre_mm"],
            other => {
                return Err(bad(
                    &at("kind"),
                    quoted(other),
                    "unknown volume kind; use 'capsule' or 'sphere'".into(),
                ));
            }
        };
        // Keys that belong to the other kind are refused, as motions refuse theirs.
        for (key, given) in [
            ("from_mm", &v.from_mm),
            ("to_mm", &v.to_mm),
            ("centre_mm", &v.centre_mm),
        ] {
            if let Some(values) = given
                && !uses.contains(&key)
            {
                return Err(bad(
                    &at(key),
                    fmt_values(values),
                    format!(
                        "is not used by a {} volume; remove it or change 'kind'",
                        quoted(&v.kind)
                    ),
                ));
            }
        }
        if !RADIUS_MM.contains(v.radius_mm) {
            return Err(bad(
                &at("radius_mm"),
                format_number(v.radius_mm),
                format!("must be {}", RADIUS_MM.describe()),
            ));
        }
        let point =
            |key: &'static str, p: Option<&Vec<toml::Value>>| -> Result<Point3<f64>, InputError> {
                let p = p.ok_or_else(|| {
                    bad(
                        &at("kind"),
                        quoted(&v.kind),
                        format!("a {} volume needs '{key}'", quoted(&v.kind)),
                    )
                })?;
                let c = fixed::<3>(p, "x, y, z", COORDINATE_MM)
                    .map_err(|m| bad(&at(key), fmt_values(p), m))?;
                Ok(Point3::from(Vector3::from(c)))
            };
        let shape = if v.kind == "capsule" {
            Volume::Capsule(Capsule {
                axis: Segment::new(
                    point("from_mm", v.from_mm.as_ref())?,
                    point("to_mm", v.to_mm.as_ref())?,
                ),
                radius: v.radius_mm,
            })
        } else {
            Volume::Sphere(Sphere {
                centre: point("centre_mm", v.centre_mm.as_ref())?,
                radius: v.radius_mm,
            })
        };
        volumes.push(LinkVolume {
            name: v.name.clone(),
            link,
            frame,
            shape: shape.transformed(&frame_from_link),
        });
    }
    Ok(volumes)
}

/// A closed solid whose signed volume is zero to rounding: flat, not inside out.
fn encloses_no_volume(solid: &Solid) -> bool {
    let scale = solid
        .vertices
        .iter()
        .map(|p| p.coords.norm())
        .fold(1.0_f64, f64::max);
    solid.signed_volume().abs() <= 1e-9 * scale * scale * scale
}
