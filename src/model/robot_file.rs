//! Reading a robot model from TOML: raw serde structs first, then a validated [`RobotModel`].
//!
//! The format is documented in the README ("Robot model files"): six `[[joint]]` tables with standard
//! DH parameters, `[[link]]` wireframe solids with 1-based face vertex numbers (the paper's Fig. 2.1),
//! and `[[volume]]` capsules and spheres.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use serde::Deserialize;

use crate::error::{InputError, KeySeg, invalid};
use crate::geometry::{Capsule, Segment, Sphere, Volume};
use crate::model::dh::{DhJoint, JOINTS};
use crate::model::robot_model::{LinkSolid, LinkVolume, RobotModel};
use crate::model::solid::{Solid, SolidDefect};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobotFile {
    name: String,
    joint: Vec<RawJoint>,
    #[serde(default)]
    link: Vec<RawLink>,
    #[serde(default)]
    volume: Vec<RawVolume>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    alpha_deg: f64,
    a_mm: f64,
    d_mm: f64,
    range_deg: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: String,
    frame: i64,
    vertices_mm: Vec<[f64; 3]>,
    faces: Vec<Vec<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVolume {
    name: String,
    kind: String,
    frame: i64,
    from_mm: Option<[f64; 3]>,
    to_mm: Option<[f64; 3]>,
    centre_mm: Option<[f64; 3]>,
    radius_mm: f64,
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
/// # Errors
/// TOML syntax and type errors with line and column; semantic errors naming the key and value.
pub fn parse_robot_model(file: &Path, source: &str) -> Result<RobotModel, InputError> {
    let raw: RawRobotFile =
        toml::from_str(source).map_err(|e| InputError::from_toml(file, source, &e))?;
    let bad = |path: &[KeySeg<'_>], value: String, message: String| {
        invalid(file, source, path, value, message)
    };

    if raw.name.trim().is_empty() {
        return Err(bad(
            &[KeySeg::Key("name")],
            "''".into(),
            "a model needs a name".into(),
        ));
    }
    if raw.joint.len() != JOINTS {
        return Err(bad(
            &[KeySeg::Key("joint")],
            format!("{} tables", raw.joint.len()),
            format!("a model needs exactly {JOINTS} [[joint]] tables"),
        ));
    }
    let mut joints = Vec::with_capacity(JOINTS);
    for (i, j) in raw.joint.iter().enumerate() {
        for (key, v) in [
            ("alpha_deg", j.alpha_deg),
            ("a_mm", j.a_mm),
            ("d_mm", j.d_mm),
        ] {
            if !v.is_finite() {
                return Err(bad(
                    &[KeySeg::Key("joint"), KeySeg::Index(i), KeySeg::Key(key)],
                    format!("{v}"),
                    "must be a finite number".into(),
                ));
            }
        }
        let [lo, hi] = j.range_deg;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(bad(
                &[
                    KeySeg::Key("joint"),
                    KeySeg::Index(i),
                    KeySeg::Key("range_deg"),
                ],
                format!("[{lo}, {hi}]"),
                "must be two finite numbers, min <= max".into(),
            ));
        }
        joints.push(DhJoint {
            alpha_rad: j.alpha_deg.to_radians(),
            a_mm: j.a_mm,
            d_mm: j.d_mm,
            range_deg: j.range_deg,
        });
    }
    let joints: [DhJoint; JOINTS] = joints.try_into().map_err(|_| {
        bad(
            &[KeySeg::Key("joint")],
            "?".into(),
            "expected six joints".into(),
        )
    })?;

    let frame_ok = |f: i64| usize::try_from(f).ok().filter(|&f| f <= JOINTS);
    let mut links = Vec::with_capacity(raw.link.len());
    for (i, l) in raw.link.into_iter().enumerate() {
        let at = |key: &'static str| [KeySeg::Key("link"), KeySeg::Index(i), KeySeg::Key(key)];
        let frame = frame_ok(l.frame).ok_or_else(|| {
            bad(
                &at("frame"),
                l.frame.to_string(),
                format!("must be a DH frame from 0 to {JOINTS}"),
            )
        })?;
        if let Some(v) = l.vertices_mm.iter().flatten().find(|v| !v.is_finite()) {
            return Err(bad(
                &at("vertices_mm"),
                format!("{v}"),
                "coordinates must be finite".into(),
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
                                "face {} of link '{}' names vertex {n}, but vertices are numbered 1 to {}",
                                f + 1,
                                l.name,
                                l.vertices_mm.len()
                            ),
                        )
                    })?;
                out.push(idx - 1);
            }
            faces.push(out);
        }
        let solid = Solid {
            vertices: l
                .vertices_mm
                .iter()
                .map(|v| Point3::new(v[0], v[1], v[2]))
                .collect(),
            faces,
        };
        solid.validate().map_err(|defect| {
            // Point at the face the defect names, when it names one.
            let face =
                defect_face(&defect).and_then(|f| Some((f, l.faces.get(f.checked_sub(1)?)?)));
            match face {
                Some((f, vertices)) => bad(
                    &[
                        KeySeg::Key("link"),
                        KeySeg::Index(i),
                        KeySeg::Key("faces"),
                        KeySeg::Index(f - 1),
                    ],
                    format!("{vertices:?}"),
                    format!("link '{}': {defect}", l.name),
                ),
                None => bad(
                    &at("faces"),
                    format!("link '{}'", l.name),
                    defect.to_string(),
                ),
            }
        })?;
        links.push(LinkSolid {
            name: l.name,
            frame,
            solid,
        });
    }

    let mut volumes = Vec::with_capacity(raw.volume.len());
    for (i, v) in raw.volume.into_iter().enumerate() {
        let at = |key: &'static str| [KeySeg::Key("volume"), KeySeg::Index(i), KeySeg::Key(key)];
        let frame = frame_ok(v.frame).ok_or_else(|| {
            bad(
                &at("frame"),
                v.frame.to_string(),
                format!("must be a DH frame from 0 to {JOINTS}"),
            )
        })?;
        if !(v.radius_mm.is_finite() && v.radius_mm >= 0.0) {
            return Err(bad(
                &at("radius_mm"),
                format!("{}", v.radius_mm),
                "must be a finite number >= 0".into(),
            ));
        }
        let point = |key: &'static str, p: Option<[f64; 3]>| -> Result<Point3<f64>, InputError> {
            let p = p.ok_or_else(|| {
                bad(
                    &at("kind"),
                    v.kind.clone(),
                    format!("a {} volume needs '{key}'", v.kind),
                )
            })?;
            if p.iter().any(|c| !c.is_finite()) {
                return Err(bad(
                    &at(key),
                    format!("{p:?}"),
                    "coordinates must be finite".into(),
                ));
            }
            Ok(Point3::from(Vector3::from(p)))
        };
        let shape = match v.kind.as_str() {
            "capsule" => Volume::Capsule(Capsule {
                axis: Segment::new(point("from_mm", v.from_mm)?, point("to_mm", v.to_mm)?),
                radius: v.radius_mm,
            }),
            "sphere" => Volume::Sphere(Sphere {
                centre: point("centre_mm", v.centre_mm)?,
                radius: v.radius_mm,
            }),
            other => {
                return Err(bad(
                    &at("kind"),
                    format!("'{other}'"),
                    "unknown volume kind; use 'capsule' or 'sphere'".into(),
                ));
            }
        };
        volumes.push(LinkVolume {
            name: v.name,
            frame,
            shape,
        });
    }
    if volumes.is_empty() {
        return Err(bad(
            &[KeySeg::Key("name")],
            format!("'{}'", raw.name),
            "a model needs at least one [[volume]] to check collisions".into(),
        ));
    }
    Ok(RobotModel {
        name: raw.name,
        joints,
        links,
        volumes,
    })
}
