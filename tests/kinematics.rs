//! Forward kinematics and the embedded PUMA560 model, against PAPER.md §5 and §3.1.
//!
//! The FK sanity values and the DH table are PAPER.md §5's (an independent reference checked
//! against roboticstoolbox-python); the link volumes are the paper's §3.1. The DH transform is
//! also recomputed here from the textbook matrix, independently of `DhJoint::transform`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;

use approx::assert_abs_diff_eq;
use nalgebra::{Isometry3, Matrix4, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

use workcell::input::model::RobotModel;
use workcell::input::model::builtin::{PUMA560_TOML, builtin_model};
use workcell::input::model::robot_file::parse_robot_model;
use workcell::kernel::geometry::{Volume, distance_point_point, distance_point_segment};

const JOINTS: usize = 6;
use workcell::input::scenario::parse_scenario;

fn puma() -> RobotModel {
    builtin_model("puma560")
        .expect("puma560 is built in")
        .expect("the embedded model is valid")
}

fn volume<'a>(model: &'a RobotModel, name: &str) -> &'a workcell::input::model::LinkVolume {
    model
        .volumes
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no volume '{name}'"))
}

fn sphere_centre_world(model: &RobotModel, q: &[f64; JOINTS]) -> Point3<f64> {
    let index = model
        .volumes
        .iter()
        .position(|v| v.name == "links 5-6")
        .unwrap();
    match model.world_volumes(&Isometry3::identity(), q)[index] {
        Volume::Sphere(s) => s.centre,
        Volume::Capsule(_) => panic!("links 5-6 must be a sphere"),
    }
}

// ---------------------------------------------------------------------------------------------
// PAPER.md §5: the DH table and the FK sanity values
// ---------------------------------------------------------------------------------------------

#[test]
fn embedded_dh_table_is_papers_table() {
    // (α, a, d, range) from PAPER.md §5, mm and degrees.
    let table: [(f64, f64, f64, [f64; 2]); JOINTS] = [
        (-90.0, 0.0, 0.0, [-160.0, 160.0]),
        (0.0, 431.8, 149.09, [-225.0, 45.0]),
        (90.0, -20.32, 0.0, [-45.0, 225.0]),
        (-90.0, 0.0, 433.07, [-110.0, 170.0]),
        (90.0, 0.0, 0.0, [-100.0, 100.0]),
        (0.0, 0.0, 56.25, [-266.0, 266.0]),
    ];
    let model = puma();
    assert_eq!(model.dh.len(), JOINTS);
    for (i, (joint, (alpha, a, d, range))) in model.dh.iter().zip(table).enumerate() {
        assert_abs_diff_eq!(joint.alpha_rad, alpha.to_radians(), epsilon = 1e-12);
        assert_eq!(joint.a_mm, a, "joint {}", i + 1);
        assert_eq!(joint.d_mm, d, "joint {}", i + 1);
        assert_eq!(joint.range_deg, range, "joint {}", i + 1);
    }
}

#[test]
fn embedded_volumes_are_papers_link_approximation() {
    // §3.1: links 3-4 a cylinder in the link-3 frame from (0,0,-123) to (0,0,473), r 134.87;
    // links 5-6 a sphere in the link-5 frame, centre (0,0,58), r 58.
    let model = puma();
    assert_eq!(model.volumes.len(), 2);
    let capsule = volume(&model, "links 3-4");
    assert_eq!(capsule.frame, 3);
    match capsule.shape {
        Volume::Capsule(c) => {
            assert_eq!(c.axis.start, Point3::new(0.0, 0.0, -123.0));
            assert_eq!(c.axis.end, Point3::new(0.0, 0.0, 473.0));
            assert_abs_diff_eq!(c.axis.length(), 596.0, epsilon = 1e-12);
            assert_eq!(c.radius, 134.87);
        }
        Volume::Sphere(_) => panic!("links 3-4 must be a capsule"),
    }
    let sphere = volume(&model, "links 5-6");
    assert_eq!(sphere.frame, 5);
    match sphere.shape {
        Volume::Sphere(s) => {
            assert_eq!(s.centre, Point3::new(0.0, 0.0, 58.0));
            assert_eq!(s.radius, 58.0);
        }
        Volume::Capsule(_) => panic!("links 5-6 must be a sphere"),
    }
}

#[test]
fn fk_matches_papers_sanity_values() {
    // PAPER.md §5: base at the origin; wrist centre = origin of frame 5; sphere centre = the
    // links 5-6 volume's centre in the world. mm, to 0.01 mm.
    let cases: [([f64; JOINTS], [f64; 3], [f64; 3]); 3] = [
        (
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [411.48, 149.09, 433.07],
            [411.48, 149.09, 491.07],
        ),
        (
            [0.0, 0.0, 90.0, 0.0, 0.0, 0.0],
            [864.87, 149.09, 20.32],
            [922.87, 149.09, 20.32],
        ),
        (
            [0.0, -45.0, 45.0, 30.0, 60.0, 60.0],
            [285.01, 149.09, 738.4],
            [328.51, 174.2, 767.4],
        ),
    ];
    let model = puma();
    for (q, wrist, sphere) in cases {
        let frames = model.frames_deg(&q);
        let w = frames[5].translation.vector;
        let c = sphere_centre_world(&model, &q);
        for axis in 0..3 {
            assert_abs_diff_eq!(w[axis], wrist[axis], epsilon = 0.01);
            assert_abs_diff_eq!(c[axis], sphere[axis], epsilon = 0.01);
        }
        // Frames 4 and 5 share the wrist centre.
        assert_abs_diff_eq!(
            (frames[4].translation.vector - w).norm(),
            0.0,
            epsilon = 1e-9
        );
    }
}

#[test]
fn papers_stated_arm_configurations() {
    // PAPER.md §5: θ1 = 0 points along +x; θ2 = −90 puts the upper arm straight up; θ3 = 90
    // puts the forearm in line with the upper arm; z5 is the tool axis.
    let model = puma();
    let up = model.frames_deg(&[0.0, -90.0, 90.0, 0.0, 0.0, 0.0]);
    let shoulder = up[1].translation.vector;
    let elbow = up[2].translation.vector;
    let wrist = up[5].translation.vector;
    let upper = elbow - shoulder;
    let forearm = wrist - elbow;
    // The upper arm points straight up, offset sideways only by d2 along the shoulder axis.
    let upper_along_z = upper.z / upper.norm();
    assert!(upper_along_z > 0.9, "upper arm points up: {upper:?}");
    let up_without_offset = up[2].translation.vector - up[1].translation.vector - {
        let z1 = up[1].rotation * Vector3::z();
        z1 * 149.09
    };
    assert_abs_diff_eq!(up_without_offset.x, 0.0, epsilon = 1e-9);
    assert_abs_diff_eq!(up_without_offset.y, 0.0, epsilon = 1e-9);
    assert_abs_diff_eq!(up_without_offset.z, 431.8, epsilon = 1e-9);
    // Forearm in line with the upper arm (up to the 20.32 mm elbow offset a3).
    assert!(
        forearm.z / forearm.norm() > 0.99,
        "forearm points up: {forearm:?}"
    );
    // z3 runs along the forearm.
    let z3 = up[3].rotation * Vector3::z();
    assert_abs_diff_eq!(z3.z, 1.0, epsilon = 1e-12);
    // θ1 = 0 reaches along +x at the zero pose.
    let zero = model.frames_deg(&[0.0; JOINTS]);
    assert!(zero[5].translation.vector.x > 400.0);
    // θ1 = 90 turns the zero-pose wrist centre by +90° about z: (x, y) → (−y, x).
    let turned = model.frames_deg(&[90.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let a = zero[5].translation.vector;
    let b = turned[5].translation.vector;
    assert_abs_diff_eq!(b.x, -a.y, epsilon = 1e-9);
    assert_abs_diff_eq!(b.y, a.x, epsilon = 1e-9);
    assert_abs_diff_eq!(b.z, a.z, epsilon = 1e-9);
    // z5 is the tool axis: frame 6 sits 56.25 mm along it.
    let z5 = zero[5].rotation * Vector3::z();
    let flange = zero[6].translation.vector - zero[5].translation.vector;
    assert_abs_diff_eq!((flange - z5 * 56.25).norm(), 0.0, epsilon = 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Properties of the chain
// ---------------------------------------------------------------------------------------------

/// The textbook standard-DH matrix A = Rz(θ)·Tz(d)·Tx(a)·Rx(α), written out.
fn dh_matrix(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

fn joint_angles() -> impl Strategy<Value = [f64; JOINTS]> {
    [
        -160.0..160.0_f64,
        -225.0..45.0_f64,
        -45.0..225.0_f64,
        -110.0..170.0_f64,
        -100.0..100.0_f64,
        -266.0..266.0_f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn fk_equals_the_product_of_textbook_dh_matrices(q in joint_angles()) {
        let model = puma();
        let frames = model.frames_deg(&q);
        let mut product = Matrix4::identity();
        prop_assert_eq!(model.dh.len(), 6);
        for (i, joint) in model.dh.iter().enumerate() {
            product *= dh_matrix(q[i].to_radians(), joint.d_mm, joint.a_mm, joint.alpha_rad);
            let got = frames[i + 1].to_homogeneous();
            prop_assert!((got - product).abs().max() < 1e-9, "frame {}: {got} vs {product}", i + 1);
        }
    }

    #[test]
    fn fk_preserves_link_lengths(q in joint_angles()) {
        // The origin of frame i is sqrt(a_i² + d_i²) from the origin of frame i−1, whatever q.
        let model = puma();
        let frames = model.frames_deg(&q);
        prop_assert_eq!(frames[0], Isometry3::identity());
        prop_assert_eq!(model.dh.len(), 6);
        for (i, joint) in model.dh.iter().enumerate() {
            let gap = (frames[i + 1].translation.vector - frames[i].translation.vector).norm();
            let expected = joint.a_mm.hypot(joint.d_mm);
            prop_assert!((gap - expected).abs() < 1e-9, "link {}: {} vs {}", i + 1, gap, expected);
        }
        // And the capsule keeps its 596 mm length in the world.
        let capsule = model.volumes.iter().position(|v| v.name == "links 3-4").unwrap();
        if let Volume::Capsule(c) = model.world_volumes(&Isometry3::identity(), &q)[capsule] {
            prop_assert!((c.axis.length() - 596.0).abs() < 1e-9);
        } else {
            prop_assert!(false, "links 3-4 must be a capsule");
        }
    }

    #[test]
    fn base_yaw_and_translation_move_volumes_rigidly(
        q in joint_angles(),
        base in [-3000.0..3000.0_f64, -3000.0..3000.0_f64, -500.0..500.0_f64],
        yaw in -360.0..360.0_f64,
    ) {
        // A robot placed by a scenario file, with base_mm and base_yaw_deg.
        let text = format!(
            "name = \"rigid\"\nsamples = 1\nmargin_mm = 0.0\n\
             [[robot]]\nname = \"a\"\nmodel = \"puma560\"\nbase_mm = [{:?}, {:?}, {:?}]\n\
             base_yaw_deg = {:?}\n[robot.motion]\nkind = \"cubic\"\n\
             from_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nto_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n\
             [[robot]]\nname = \"b\"\nmodel = \"puma560\"\nbase_mm = [0.0, 0.0, 0.0]\n\
             [robot.motion]\nkind = \"cubic\"\n\
             from_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nto_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
            base[0], base[1], base[2], yaw
        );
        let scenario = parse_scenario(std::path::Path::new("rigid.toml"), &text).unwrap();
        let robot = &scenario.robots[0];
        let placed = robot.model.world_volumes(&robot.world_from_base(), &q);
        let at_origin = robot.model.world_volumes(&Isometry3::identity(), &q);
        // p_world = Rz(yaw)·p + base, computed by hand.
        let (s, c) = yaw.to_radians().sin_cos();
        let by_hand = |p: Point3<f64>| {
            Point3::new(c * p.x - s * p.y + base[0], s * p.x + c * p.y + base[1], p.z + base[2])
        };
        let close = |a: Point3<f64>, b: Point3<f64>| (a - b).norm() < 1e-6;
        for (moved, local) in placed.iter().zip(&at_origin) {
            prop_assert_eq!(moved.radius(), local.radius());
            match (moved, local) {
                (Volume::Capsule(m), Volume::Capsule(l)) => {
                    prop_assert!(close(m.axis.start, by_hand(l.axis.start)));
                    prop_assert!(close(m.axis.end, by_hand(l.axis.end)));
                }
                (Volume::Sphere(m), Volume::Sphere(l)) => {
                    prop_assert!(close(m.centre, by_hand(l.centre)));
                }
                _ => prop_assert!(false, "volume kinds changed"),
            }
        }
        // Distances between the robot's own volumes do not change.
        let core = |v: &Volume| match v {
            Volume::Capsule(c) => c.axis.start,
            Volume::Sphere(s) => s.centre,
        };
        let d_placed = distance_point_point(&core(&placed[0]), &core(&placed[1])).distance;
        let d_origin = distance_point_point(&core(&at_origin[0]), &core(&at_origin[1])).distance;
        prop_assert!((d_placed - d_origin).abs() < 1e-6);
        // world_from_base itself: a rotation about z only, and the base point.
        let w = robot.world_from_base();
        let expected = Isometry3::from_parts(
            Translation3::new(base[0], base[1], base[2]),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()),
        );
        prop_assert!((w.to_homogeneous() - expected.to_homogeneous()).abs().max() < 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------
// The embedded model's solids
// ---------------------------------------------------------------------------------------------

#[test]
fn embedded_model_validates_and_matches_the_file_in_configs() {
    let model = puma();
    assert_eq!(model.name, "puma560");
    assert!(!model.links.is_empty());
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/robots/puma560.toml");
    let on_disk = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        on_disk, PUMA560_TOML,
        "the embedded text is the shipped file"
    );
    assert_eq!(parse_robot_model(&path, &on_disk).unwrap(), model);
}

#[test]
fn every_solid_is_closed_and_outward() {
    let model = puma();
    for link in &model.links {
        let solid = &link.solid;
        assert_eq!(solid.validate(), Ok(()), "link '{}'", link.name);
        // Closed and consistently oriented, counted here independently: every directed edge
        // occurs once, and its reverse occurs once.
        let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
        for face in &solid.faces {
            for k in 0..face.len() {
                *directed
                    .entry((face[k], face[(k + 1) % face.len()]))
                    .or_default() += 1;
            }
        }
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "link '{}': edge {a}-{b} used {n} times", link.name);
            assert_eq!(
                directed.get(&(b, a)),
                Some(&1),
                "link '{}': edge {a}-{b} has no reverse",
                link.name
            );
        }
        // Euler's formula for a sphere-like polyhedron: V − E + F = 2.
        let v = solid.vertices.len();
        let e = directed.len() / 2;
        let f = solid.faces.len();
        assert_eq!(v + f, e + 2, "link '{}': V − E + F ≠ 2", link.name);
        // Outward: positive volume, and (the solids are convex prisms) every face normal
        // points away from the centroid.
        assert!(solid.signed_volume() > 0.0, "link '{}'", link.name);
        let centroid = solid
            .vertices
            .iter()
            .fold(Vector3::zeros(), |acc, p| acc + p.coords)
            / f64::from(u32::try_from(v).unwrap());
        for (i, face) in solid.faces.iter().enumerate() {
            let mut normal = Vector3::zeros();
            for k in 0..face.len() {
                let a = solid.vertices[face[k]].coords;
                let b = solid.vertices[face[(k + 1) % face.len()]].coords;
                normal += a.cross(&b);
            }
            let on_face = solid.vertices[face[0]].coords;
            assert!(
                normal.dot(&(on_face - centroid)) > 0.0,
                "link '{}': face {} points inwards",
                link.name,
                i + 1
            );
        }
    }
}

#[test]
fn solids_on_frames_3_to_6_lie_inside_the_collision_volumes() {
    // §3.1: "Their shape stays inside the sphere for any θ5". Every vertex of every solid moving
    // with frames 3..6 must lie inside the links 3-4 capsule or the links 5-6 sphere, for θ4, θ5
    // and θ6 across their ranges. θ1..θ3 move frame 3 and everything with it, so they are fixed.
    let model = puma();
    let capsule = match volume(&model, "links 3-4").shape {
        Volume::Capsule(c) => c,
        Volume::Sphere(_) => panic!(),
    };
    let sphere = match volume(&model, "links 5-6").shape {
        Volume::Sphere(s) => s,
        Volume::Capsule(_) => panic!(),
    };
    let steps = |lo: f64, hi: f64, n: u32| {
        (0..=n).map(move |i| lo + (hi - lo) * f64::from(i) / f64::from(n))
    };
    let solids: Vec<_> = model
        .links
        .iter()
        .filter(|l| (3..=6).contains(&l.frame))
        .collect();
    assert!(
        solids.len() >= 4,
        "expected forearm, wrist and flange solids"
    );
    let mut checked = 0_usize;
    let mut worst = f64::NEG_INFINITY;
    for t4 in steps(-110.0, 170.0, 14) {
        for t5 in steps(-100.0, 100.0, 20) {
            for t6 in steps(-266.0, 266.0, 12) {
                let frames = model.frames_deg(&[0.0, 0.0, 0.0, t4, t5, t6]);
                let frame3_inv = frames[3].inverse();
                let sphere_centre = frame3_inv * (frames[5] * sphere.centre);
                for link in &solids {
                    let to_frame3 = frame3_inv * frames[link.frame];
                    for v in &link.solid.vertices {
                        let p = to_frame3 * v;
                        let in_capsule =
                            distance_point_segment(&p, &capsule.axis).distance - capsule.radius;
                        let in_sphere =
                            distance_point_point(&p, &sphere_centre).distance - sphere.radius;
                        let outside = in_capsule.min(in_sphere);
                        worst = worst.max(outside);
                        assert!(
                            outside <= 1e-6,
                            "link '{}' vertex {v:?} at θ4..θ6 = ({t4}, {t5}, {t6}) lies \
                             {outside} mm outside both volumes",
                            link.name
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 10_000);
    assert!(worst <= 0.0);
}
