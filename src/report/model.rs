//! `model`: a robot model's chain, and at one pose every link's frame and every volume, as text
//! or JSON.

use std::fmt::Write as _;

use nalgebra::Isometry3;
use serde_json::{Value, json};

use crate::input::model::containment::LinkFit;
use crate::input::model::{JointKind, RobotModel};
use crate::kernel::format::format_number;
use crate::kernel::geometry::Volume;

fn matrix(m: &Isometry3<f64>) -> Vec<Vec<f64>> {
    let h = m.to_homogeneous();
    (0..4)
        .map(|r| (0..4).map(|c| h[(r, c)]).collect())
        .collect()
}

fn point(p: &nalgebra::Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// The report of `model` at `q_deg` (in the base frame), with its volumes' fit per link, as
/// JSON.
#[must_use]
pub fn model_json(model: &RobotModel, q_deg: &[f64], per_link: &[LinkFit]) -> Value {
    let links: Vec<Value> = model
        .link_frames
        .iter()
        .zip(model.link_frames_deg(q_deg))
        .map(|(l, f)| json!({"name": l.name, "world_from_link": matrix(&f)}))
        .collect();
    let world = model.world_volumes(&Isometry3::identity(), q_deg);
    let volumes: Vec<Value> = model
        .volumes
        .iter()
        .zip(&world)
        .map(|(v, w)| match w {
            Volume::Capsule(c) => json!({
                "name": v.name, "link": v.link, "kind": "capsule", "radius_mm": c.radius,
                "from_mm": point(&c.axis.start), "to_mm": point(&c.axis.end)
            }),
            Volume::Sphere(s) => json!({
                "name": v.name, "link": v.link, "kind": "sphere", "radius_mm": s.radius,
                "centre_mm": point(&s.centre)
            }),
        })
        .collect();
    json!({
        "name": model.name,
        "joints": model.joints.iter().map(|j| json!({
            "name": j.name, "kind": j.kind.name(), "range_deg": j.range_deg
        })).collect::<Vec<_>>(),
        "links": links,
        "volumes": volumes,
        "fits": model.fits.iter().map(|f| json!({
            "link": f.link, "source": f.source, "added_volume_fraction": f.added_volume_fraction
        })).collect::<Vec<_>>(),
        "fit": model.fit.name(),
        "link_fits": per_link.iter().map(|f| json!({
            "link": f.link, "volumes": f.volumes,
            "added_volume_fraction": f.added_volume_fraction,
            "stick_out_mm": f.stick_out_mm
        })).collect::<Vec<_>>(),
    })
}

/// A joint value for the text report: two decimals, trailing zeros trimmed (the JSON keeps
/// every digit).
fn two_decimals(x: f64) -> String {
    if x.is_finite() && x.abs() < 1e12 {
        format_number((x * 100.0).round() / 100.0)
    } else {
        format_number(x)
    }
}

/// The report of `model` at `q_deg`, with its volumes' fit per link, as text.
#[must_use]
pub fn model_text(model: &RobotModel, q_deg: &[f64], per_link: &[LinkFit]) -> String {
    let mut out = String::new();
    let n = model.joints.len();
    let _ = writeln!(out, "model {}: {n} joints", model.name);
    for (j, q) in model.joints.iter().zip(q_deg) {
        let unit = if j.kind == JointKind::Prismatic {
            "mm"
        } else {
            "deg"
        };
        let _ = writeln!(
            out,
            "  joint {:<24} {:<10} range [{}, {}] {unit}, at {}",
            j.name,
            j.kind.name(),
            two_decimals(j.range_deg[0]),
            two_decimals(j.range_deg[1]),
            two_decimals(*q)
        );
    }
    let _ = writeln!(out, "links (origin in the base frame, mm):");
    for (l, f) in model.link_frames.iter().zip(model.link_frames_deg(q_deg)) {
        let t = f.translation.vector;
        let _ = writeln!(
            out,
            "  {:<28} frame {:>2}  ({:.2}, {:.2}, {:.2})",
            l.name, l.frame, t.x, t.y, t.z
        );
    }
    let _ = writeln!(out, "volumes (base frame, mm):");
    let world = model.world_volumes(&Isometry3::identity(), q_deg);
    for (v, w) in model.volumes.iter().zip(&world) {
        let _ = match w {
            Volume::Capsule(c) => writeln!(
                out,
                "  {:<28} capsule r {:.2} from ({:.2}, {:.2}, {:.2}) to ({:.2}, {:.2}, {:.2})",
                v.link,
                c.radius,
                c.axis.start.x,
                c.axis.start.y,
                c.axis.start.z,
                c.axis.end.x,
                c.axis.end.y,
                c.axis.end.z
            ),
            Volume::Sphere(s) => writeln!(
                out,
                "  {:<28} sphere  r {:.2} at ({:.2}, {:.2}, {:.2})",
                v.link, s.radius, s.centre.x, s.centre.y, s.centre.z
            ),
        };
    }
    if !per_link.is_empty() {
        let _ = writeln!(
            out,
            "volumes per link (fit {}; volume added over the URDF shapes', and the farthest \
             the volumes stick out beyond them):",
            model.fit.name()
        );
        for f in per_link {
            let added = f.added_volume_fraction.map_or_else(
                || "n/a (open mesh)".to_owned(),
                |a| format!("{:+.1} %", a * 100.0),
            );
            let _ = writeln!(
                out,
                "  {:<28} {:>2} volume{}  added {added:>9}  sticks out {:.1} mm",
                f.link,
                f.volumes,
                if f.volumes == 1 { " " } else { "s" },
                f.stick_out_mm
            );
        }
    }
    if !model.fits.is_empty() {
        let _ = writeln!(
            out,
            "single fits (one capsule per shape; volume added over the shape's own):"
        );
        for f in &model.fits {
            let added = f.added_volume_fraction.map_or_else(
                || "n/a (open mesh)".to_owned(),
                |a| format!("{:.1} %", a * 100.0),
            );
            let _ = writeln!(out, "  {:<28} {:<28} +{added}", f.link, f.source);
        }
    }
    out
}
