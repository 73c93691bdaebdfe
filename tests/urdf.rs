//! URDF arms: forward kinematics against independent references, the fitted volumes against
//! every mesh vertex, modified DH against a URDF of the same arm, the upper-arm crossing that
//! only whole-arm volumes catch, and bad URDFs refused with their reason.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use workcell::input::model::RobotModel;
use workcell::input::model::builtin::builtin_model;
use workcell::input::model::robot_file::parse_robot_model;
use workcell::input::scenario::parse_scenario;
use workcell::kernel::geometry::Volume;
use workcell::plan::analysis::Analysis;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn vendor() -> PathBuf {
    root().join("configs/robots/vendor")
}

fn urdf_file(robot: &str) -> PathBuf {
    vendor().join(match robot {
        "ur5" => "example-robot-data/robots/ur_description/urdf/ur5_robot.urdf",
        _ => "example-robot-data/robots/panda_description/urdf/panda.urdf",
    })
}

fn builtin(name: &str) -> RobotModel {
    builtin_model(name).unwrap().unwrap()
}

/// `Rz(yaw)·Ry(pitch)·Rx(roll)` written out as three rotation matrices (URDF's fixed-axis rpy).
fn rpy(r: [f64; 3]) -> UnitQuaternion<f64> {
    let m = Rotation3::from_axis_angle(&Vector3::z_axis(), r[2])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), r[1])
        * Rotation3::from_axis_angle(&Vector3::x_axis(), r[0]);
    UnitQuaternion::from_rotation_matrix(&m)
}

fn origin(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    Isometry3::from_parts(
        Translation3::new(x * 1000.0, y * 1000.0, z * 1000.0),
        rpy(p.rpy.0),
    )
}

/// Every link's `base_from_link` from the URDF's own numbers: the product of origin and joint
/// transforms from the root, joints named in `q_rad` moved, all others at 0.
fn reference_frames(
    robot: &urdf_rs::Robot,
    q_rad: &HashMap<String, f64>,
) -> HashMap<String, Isometry3<f64>> {
    let mut out: HashMap<String, Isometry3<f64>> = HashMap::new();
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = robot
        .links
        .iter()
        .find(|l| !children.contains(&l.name.as_str()))
        .unwrap();
    out.insert(root.name.clone(), Isometry3::identity());
    // Relax until every link is placed (joints may come in any order).
    for _ in 0..robot.joints.len() {
        for j in &robot.joints {
            let Some(parent) = out.get(&j.parent.link).copied() else {
                continue;
            };
            let value = q_rad.get(&j.name).copied().unwrap_or(0.0);
            let axis = Vector3::from(j.axis.xyz.0).normalize();
            let motion = match j.joint_type {
                urdf_rs::JointType::Prismatic => Isometry3::from_parts(
                    Translation3::from(axis * value * 1000.0),
                    UnitQuaternion::identity(),
                ),
                urdf_rs::JointType::Fixed => Isometry3::identity(),
                _ => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_rotation_matrix(&Rotation3::new(axis * value)),
                ),
            };
            out.insert(j.child.link.clone(), parent * origin(&j.origin) * motion);
        }
    }
    out
}

/// A small deterministic generator (xorshift64*), so the poses are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn assert_same_frame(got: &Isometry3<f64>, want: &Isometry3<f64>, what: &str) {
    let dt = (got.translation.vector - want.translation.vector).norm();
    let dr = got.rotation.angle_to(&want.rotation);
    assert!(dt < 1e-6, "{what}: translation off by {dt} mm");
    assert!(dr < 1e-9, "{what}: rotation off by {dr} rad");
}

#[test]
fn fk_of_shipped_urdf_arms_equals_isometry_products_at_1000_poses() {
    for name in ["ur5", "panda"] {
        let model = builtin(name);
        let robot = urdf_rs::read_file(urdf_file(name)).unwrap();
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for pose in 0..1000 {
            let q_deg: Vec<f64> = model
                .joints
                .iter()
                .map(|j| j.range_deg[0] + (j.range_deg[1] - j.range_deg[0]) * rng.next())
                .collect();
            let q_rad: HashMap<String, f64> = model
                .joints
                .iter()
                .zip(&q_deg)
                .map(|(j, q)| (j.name.clone(), q.to_radians()))
                .collect();
            let want = reference_frames(&robot, &q_rad);
            let got = model.link_frames_deg(&q_deg);
            assert_eq!(got.len(), robot.links.len(), "{name}: every link listed");
            for (link, frame) in model.link_frames.iter().zip(&got) {
                assert_same_frame(
                    frame,
                    &want[&link.name],
                    &format!("{name} pose {pose} {}", link.name),
                );
            }
        }
    }
}

#[test]
fn fk_of_shipped_urdf_arms_equals_pinocchio() {
    // Recorded by tests/fixtures/make_fk_fixture.py (Pinocchio, outside the tests).
    let text = std::fs::read_to_string(root().join("tests/fixtures/fk_pinocchio.json")).unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    for name in ["ur5", "panda"] {
        let model = builtin(name);
        let poses = fixture["robots"][name].as_array().unwrap();
        assert_eq!(poses.len(), 5);
        for (p, pose) in poses.iter().enumerate() {
            let q_deg: Vec<f64> = pose["q_rad"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap().to_degrees())
                .collect();
            let got = model.link_frames_deg(&q_deg);
            let mut compared = 0;
            for (link, frame) in model.link_frames.iter().zip(&got) {
                let Some(m) = pose["links"].get(&link.name) else {
                    continue;
                };
                let m: Vec<Vec<f64>> = serde_json::from_value(m.clone()).unwrap();
                let h = frame.to_homogeneous();
                for r in 0..4 {
                    for c in 0..4 {
                        let tol = if c == 3 { 1e-6 } else { 1e-9 };
                        assert!(
                            (h[(r, c)] - m[r][c]).abs() < tol,
                            "{name} pose {p} {} [{r}][{c}]: {} vs pinocchio {}",
                            link.name,
                            h[(r, c)],
                            m[r][c]
                        );
                    }
                }
                compared += 1;
            }
            assert!(compared >= 10, "{name}: only {compared} links compared");
        }
    }
}

fn inside(v: &Volume, p: &Point3<f64>) -> bool {
    match v {
        Volume::Capsule(c) => {
            let ab = c.axis.end - c.axis.start;
            let t = if ab.norm_squared() > 0.0 {
                ((p - c.axis.start).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p - (c.axis.start + ab * t)).norm() <= c.radius
        }
        Volume::Sphere(s) => (p - s.centre).norm() <= s.radius,
    }
}

#[test]
fn every_mesh_vertex_lies_inside_its_links_fitted_volumes() {
    for name in ["ur5", "panda"] {
        let model = builtin(name);
        let robot = urdf_rs::read_file(urdf_file(name)).unwrap();
        let mut meshes = 0;
        for link in &robot.links {
            let place = model
                .link_frames
                .iter()
                .find(|l| l.name == link.name)
                .unwrap();
            let volumes: Vec<&Volume> = model
                .volumes
                .iter()
                .filter(|v| v.link == link.name)
                .map(|v| &v.shape)
                .collect();
            for c in &link.collision {
                let urdf_rs::Geometry::Mesh { filename, .. } = &c.geometry else {
                    continue;
                };
                let path = vendor().join(filename.strip_prefix("package://").unwrap());
                let scene = mesh_loader::Loader::default().load(&path).unwrap();
                let frame_from_shape = place.frame_from_link * origin(&c.origin);
                for m in &scene.meshes {
                    for v in &m.vertices {
                        let p = frame_from_shape
                            * Point3::new(
                                f64::from(v[0]) * 1000.0,
                                f64::from(v[1]) * 1000.0,
                                f64::from(v[2]) * 1000.0,
                            );
                        assert!(
                            volumes.iter().any(|vol| inside(vol, &p)),
                            "{name} {}: vertex {p} outside its volumes",
                            link.name
                        );
                    }
                }
                meshes += 1;
            }
        }
        assert!(meshes >= 7, "{name}: {meshes} meshes checked");
    }
}

#[test]
fn fits_report_the_volume_they_add() {
    for name in ["ur5", "panda"] {
        let model = builtin(name);
        assert!(!model.fits.is_empty());
        for f in &model.fits {
            let added = f.added_volume_fraction.unwrap();
            // Conservative: a containing volume never adds less than nothing.
            assert!(added >= -1e-6, "{name} {}: {added}", f.link);
        }
    }
}

#[test]
fn modified_dh_gives_the_frames_of_a_urdf_of_the_same_arm() {
    let dir = root().join("tests/urdf-fixtures/valid");
    let toml_path = dir.join("craig-puma.robot.toml");
    let dh = parse_robot_model(&toml_path, &std::fs::read_to_string(&toml_path).unwrap()).unwrap();
    let urdf_path = dir.join("craig-puma.urdf");
    let text = std::fs::read_to_string(&urdf_path).unwrap();
    let resolver = workcell::input::model::urdf::Resolver::disk(Vec::new());
    let urdf =
        workcell::input::model::urdf::parse_urdf(&urdf_path, &text, &resolver, None).unwrap();
    assert_eq!(dh.joints.len(), 6);
    assert_eq!(urdf.joints.len(), 6);
    // Hand-derived (Craig's table at q = 0): frame 3's origin is Rx(−90°)·(a2, 0, d3).
    let f = dh.frames_deg(&[0.0; 6]);
    assert!((f[3].translation.vector - Vector3::new(431.8, 149.09, 0.0)).norm() < 1e-9);
    let mut rng = Rng(7);
    for _ in 0..200 {
        let q: Vec<f64> = (0..6).map(|_| -170.0 + 340.0 * rng.next()).collect();
        let a = dh.link_frames_deg(&q);
        let b = urdf.link_frames_deg(&q);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_same_frame(x, y, &format!("link{i} at {q:?}"));
        }
    }
}

#[test]
fn upper_arms_crossing_is_caught_by_puma560_full_and_missed_by_the_papers_volumes() {
    let path = root().join("configs/puma-upper-arms-cross.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let paper = parse_scenario(&path, &text).unwrap();
    let analysis = Analysis::new(&paper);
    assert!(
        analysis.clear_with(&analysis.delaying(0)),
        "the paper's volumes see no collision"
    );
    let full_text = text.replace("model = \"puma560\"", "model = \"puma560-full\"");
    let full = parse_scenario(&path, &full_text).unwrap();
    assert_eq!(full.robots[0].model.volumes.len(), 7);
    let analysis = Analysis::new(&full);
    assert!(
        !analysis.clear_with(&analysis.delaying(0)),
        "puma560-full catches it"
    );
    // The upper arms themselves overlap at the end pose, measured here by brute force: the
    // closest points of the two upper-arm segments, sampled finely.
    let ends: Vec<(Point3<f64>, Point3<f64>, f64)> = full
        .robots
        .iter()
        .map(|r| {
            let q = r.motion.pose_deg(r.motion.duration());
            let i = r
                .model
                .volumes
                .iter()
                .position(|v| v.name == "upper arm")
                .unwrap();
            match r.model.world_volumes(&r.world_from_base(), &q)[i] {
                Volume::Capsule(c) => (c.axis.start, c.axis.end, c.radius),
                Volume::Sphere(_) => unreachable!(),
            }
        })
        .collect();
    let mut closest = f64::INFINITY;
    for i in 0..=400 {
        for k in 0..=400 {
            let a = ends[0].0 + (ends[0].1 - ends[0].0) * (f64::from(i) / 400.0);
            let b = ends[1].0 + (ends[1].1 - ends[1].0) * (f64::from(k) / 400.0);
            closest = closest.min((a - b).norm());
        }
    }
    assert!(
        closest < ends[0].2 + ends[1].2 + full.margin_mm - 50.0,
        "{closest}"
    );
}

#[test]
fn puma560_full_volumes_contain_every_solid_vertex_at_any_pose() {
    let model = builtin("puma560-full");
    let paper = builtin("puma560");
    assert_eq!(
        paper.volumes.len(),
        2,
        "the paper's model keeps its two volumes"
    );
    assert_eq!(model.volumes[..2], paper.volumes[..]);
    assert_eq!(model.frames_deg(&[10.0; 6]), paper.frames_deg(&[10.0; 6]));
    let mut rng = Rng(11);
    for _ in 0..200 {
        let q: Vec<f64> = model
            .joints
            .iter()
            .map(|j| j.range_deg[0] + (j.range_deg[1] - j.range_deg[0]) * rng.next())
            .collect();
        let frames = model.frames_deg(&q);
        let volumes = model.world_volumes(&Isometry3::identity(), &q);
        for solid in &model.links {
            for p in &solid.solid.vertices {
                let world = frames[solid.frame] * p;
                assert!(
                    volumes.iter().any(|v| inside(v, &world)),
                    "{} vertex {p} outside every volume at {q:?}",
                    solid.name
                );
            }
        }
    }
}

#[test]
fn shipped_pair_scenarios_collide_and_a_delay_fixes_them() {
    for file in ["ur5-pair.toml", "panda-pair.toml"] {
        let path = root().join("configs").join(file);
        let scenario = parse_scenario(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
        let analysis = Analysis::new(&scenario);
        assert!(
            !analysis.clear_with(&analysis.delaying(0)),
            "{file} collides as programmed"
        );
        let (delay, _) = analysis.found(workcell::plan::search::SearchKind::Exact);
        let delay = delay.unwrap_or_else(|| panic!("{file}: a delay fixes it"));
        assert!(analysis.clear_with(&analysis.delaying(delay)));
        assert!(!analysis.clear_with(&analysis.delaying(delay - 1)));
    }
}

/// The Panda pair's scene at sample 25 (the arms meet in the middle), close up, as text.
fn panda_pair_scene(wireframe: bool) -> String {
    use workcell::tui::still::{RenderOptions, app_for};
    use workcell::tui::view::text_render::{buffer_to_text, render_frame};
    use workcell::tui::{ColorMode, MarkerKind};
    let path = root().join("configs/panda-pair.toml");
    let scenario = parse_scenario(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut app = app_for(
        scenario,
        &RenderOptions {
            sample: 25,
            delay: None,
            size: (120, 40),
            view: None,
            marker: MarkerKind::Braille,
            wireframe,
            volumes: false,
            help_overlay: false,
            show: workcell::tui::state::MainView::Scene,
            ansi: false,
            color: ColorMode::TrueColor,
        },
    );
    // Closer than the default view of the whole cell: the arms fill the scene pane.
    let camera = workcell::draw::projection::Camera {
        target: Point3::new(550.0, 0.0, 450.0),
        zoom: app.camera().zoom * 2.5,
        ..*app.camera()
    };
    app.update(workcell::tui::Action::SetCamera(camera));
    buffer_to_text(&render_frame(&mut app, 120, 40))
}

#[test]
fn panda_pair_frames_with_hidden_lines_and_as_plain_wireframes() {
    // With hidden lines the arms' meshes hide their own far sides, each other and the floor
    // grid; the plain wireframe draws every feature edge. Both are deterministic.
    let hidden = panda_pair_scene(false);
    let plain = panda_pair_scene(true);
    assert_eq!(hidden, panda_pair_scene(false));
    assert_ne!(hidden, plain);
    // Hiding lines only takes dots away from the arms' wireframes: count lit braille dots.
    let dots = |t: &str| -> u32 {
        t.chars()
            .filter_map(|c| {
                let c = u32::from(c);
                (0x2800..=0x28FF)
                    .contains(&c)
                    .then(|| (c - 0x2800).count_ones())
            })
            .sum()
    };
    assert!(
        dots(&hidden) < dots(&plain),
        "{} against {}",
        dots(&hidden),
        dots(&plain)
    );
    insta::assert_snapshot!("panda_pair_hidden_lines_at_sample_25", hidden);
    insta::assert_snapshot!("panda_pair_plain_wireframe_at_sample_25", plain);
}

fn workcell(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_workcell"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

#[test]
fn bad_urdfs_exit_2_with_the_file_and_the_reason() {
    let cases: &[(&str, &[&str])] = &[
        (
            "two-roots.urdf",
            &["two-roots.urdf", "not a serial chain", "'a'", "'b'"],
        ),
        (
            "missing-mesh.urdf",
            &[
                "missing-mesh.urdf",
                "mesh 'meshes/nowhere.stl' does not exist",
            ],
        ),
        (
            "missing-package.urdf",
            &["missing-package.urdf", "package 'no_such_pkg'"],
        ),
        (
            "no-limit.urdf",
            &["no-limit.urdf", "'j1' is revolute but has no <limit"],
        ),
        (
            "nan-origin.urdf",
            &["nan-origin.urdf", "origin xyz of 'j1' must be finite"],
        ),
        (
            "unknown-joint-type.urdf",
            &["unknown-joint-type.urdf", "banana"],
        ),
        (
            "floating-joint.urdf",
            &["floating-joint.urdf", "'j1' has type floating"],
        ),
        (
            "tip-not-found.robot.toml",
            &["tip_link 'no_such_link' is not a link"],
        ),
        // Every number of a URDF goes through the limits a scenario's own numbers do.
        (
            "huge-cylinder.urdf",
            &[
                "huge-cylinder.urdf:4:",
                "cylinder length of 'base'",
                ">= 0 and <= 100000 (mm)",
                "1000000000000000 is 1e18 mm",
            ],
        ),
        (
            "huge-sphere.urdf",
            &[
                "sphere radius of 'base'",
                ">= 0 and <= 10000 (mm)",
                "1000000000 is 1000000000000 mm",
            ],
        ),
        ("huge-box.urdf", &["box size of 'base'", "200 is 200000 mm"]),
        (
            "huge-origin.urdf",
            &[
                "origin xyz of 'j1'",
                "from -100000 to 100000 (mm)",
                "1000000000000000 is 1e18 mm",
            ],
        ),
        (
            "huge-mesh-scale.urdf",
            &[
                "meshes/triangle.stl",
                "vertex 2 (1, 0, 0) is at (1000000000, 0, 0) mm after scaling by [1000000000, 1000000000, \
                 1000000000] to mm",
                "from -100000 to 100000 (mm)",
            ],
        ),
        // One name, one joint (or link): a log column could not tell them apart.
        (
            "duplicate-joint.urdf",
            &["duplicate-joint.urdf:7:", "two joints are named 'j1'"],
        ),
        // A mesh path that is there but is no file says what it is.
        (
            "mesh-is-a-folder.urdf",
            &["meshes", "is a directory, not a file"],
        ),
        (
            "stl-count-mismatch.urdf",
            &[
                "meshes/short.stl",
                "header says 3 triangles (234 bytes), but the file has 134 bytes (1 whole \
                 triangles)",
            ],
        ),
        (
            "package-escape.urdf",
            &[
                "package-escape.urdf:4:",
                "mesh 'package://pkg/../../secret.stl' leaves its package",
            ],
        ),
        (
            "duplicate-link.urdf",
            &["duplicate-link.urdf", "two links are named 'tip'"],
        ),
    ];
    for (file, says) in cases {
        let path = format!("tests/urdf-fixtures/invalid/{file}");
        let out = workcell(&["model", &path]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{file}: one line: {stderr}");
        for s in *says {
            assert!(stderr.contains(s), "{file}: {stderr:?} should say {s:?}");
        }
    }
}

#[test]
fn urdf_in_a_scenario_needs_its_package_path() {
    // The scenario names the UR5 URDF directly; its meshes are package:// names.
    let dir = std::env::temp_dir().join(format!("workcell-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = std::fs::read_to_string(root().join("configs/ur5-pair.toml"))
        .unwrap()
        .replace(
            "model = \"ur5\"",
            &format!("model = {:?}", urdf_file("ur5").display().to_string()),
        );
    let file = dir.join("pair.toml");
    std::fs::write(&file, &scenario).unwrap();
    let file_arg = file.display().to_string();
    let out = workcell(&["check", &file_arg]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("needs a package path"));
    let vendor_arg = vendor().display().to_string();
    let out = workcell(&["check", &file_arg, "--package-path", &vendor_arg]);
    assert_ne!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The same in the file: package_paths.
    let with_paths = format!("package_paths = [{vendor_arg:?}]\n{scenario}");
    std::fs::write(&file, with_paths).unwrap();
    let out = workcell(&["check", &file_arg]);
    assert_ne!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn model_command_json_has_the_issues_keys() {
    let out = workcell(&["model", "ur5", "--json", "--joints-deg", "10,-20,30,0,45,0"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["name"], "ur5");
    assert_eq!(v["joints"].as_array().unwrap().len(), 6);
    assert_eq!(v["joints"][0]["name"], "shoulder_pan_joint");
    assert_eq!(v["joints"][0]["kind"], "revolute");
    let links = v["links"].as_array().unwrap();
    assert_eq!(links[0]["name"], "world");
    let m: Vec<Vec<f64>> = serde_json::from_value(links[2]["world_from_link"].clone()).unwrap();
    assert_eq!(m.len(), 4);
    // shoulder_link: the URDF's origin z = 0.089159 m, turned by 10° about z.
    assert!((m[2][3] - 89.159).abs() < 1e-9);
    assert!((m[0][0] - 10f64.to_radians().cos()).abs() < 1e-12);
    assert_eq!(m[3], vec![0.0, 0.0, 0.0, 1.0]);
    let vol = &v["volumes"][0];
    assert!(vol["link"].is_string() && vol["kind"] == "capsule" && vol["from_mm"].is_array());
    assert!(v["fits"][0]["added_volume_fraction"].is_number());
    // DH models name links link0..linkN and joints joint1..jointN.
    let out = workcell(&["model", "configs/robots/puma560.toml", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["joints"][5]["name"], "joint6");
    assert_eq!(v["links"].as_array().unwrap().len(), 7);
    assert_eq!(v["links"][6]["name"], "link6");
    assert_eq!(v["volumes"][1]["kind"], "sphere");
    // A wrong number of joint values is a flag error.
    let out = workcell(&["model", "ur5", "--joints-deg", "1,2"]);
    assert_eq!(out.status.code(), Some(2));
    // An unknown built-in name lists the built-in names.
    let out = workcell(&["model", "ur6"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: ur6: is neither a file nor a built-in model; the built-in models are \
         'puma560', 'puma560-full', 'ur5', 'panda'\n"
    );
}

#[test]
fn a_model_file_may_replace_fitted_volumes() {
    let panda = builtin("panda");
    let fingers: Vec<_> = panda
        .volumes
        .iter()
        .filter(|v| v.link.ends_with("finger"))
        .collect();
    // The file's one capsule per finger replaced the URDF's four boxes per finger.
    assert_eq!(fingers.len(), 2);
    assert!(fingers.iter().all(|v| v.name.ends_with("finger")));
    assert!(!panda.fits.iter().any(|f| f.link.ends_with("finger")));
    assert_eq!(panda.joints.len(), 7);
    assert!(Path::new(&vendor()).join("README.md").exists());
}

#[test]
fn ignored_pairs_are_never_checked_by_the_kernel_the_reference_or_the_certification() {
    let path = root().join("configs/ur5-pair.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let plain = parse_scenario(&path, &text).unwrap();
    let ignoring = format!(
        "ignore_pairs = [[\"left UR5/forearm_link\", \"right UR5/forearm_link\"], \
         [\"right UR5/base_link\", \"left UR5/base_link\"]]\n{text}"
    );
    let scenario = parse_scenario(&path, &ignoring).unwrap();
    let index = |r: usize, link: &str| {
        scenario.robots[r]
            .model
            .volumes
            .iter()
            .position(|v| v.link == link)
            .unwrap()
    };
    let (fa, fb) = (index(0, "forearm_link"), index(1, "forearm_link"));
    assert!(scenario.ignored(0, fa, 1, fb) && scenario.ignored(1, fb, 0, fa));
    assert!(!scenario.ignored(0, fa, 1, index(1, "upper_arm_link")));
    assert_eq!(plain.ignore_pairs.len(), 0);
    let analysis = Analysis::new(&scenario);
    let delays = analysis.delaying(0);
    let timeline = analysis.timeline(&delays);
    // Brute force over every pair that is not ignored, from the posed volumes.
    let margin = scenario.margin_mm;
    let link = |r: usize, v: usize| scenario.robots[r].model.volumes[v].link.as_str();
    for (k, &kernel) in timeline.iter().enumerate() {
        let s = |r: usize| k.min(scenario.robots[r].motion.duration());
        let va = scenario.robots[0].model.world_volumes(
            &scenario.robots[0].world_from_base(),
            &scenario.robots[0].motion.pose_deg(s(0)),
        );
        let vb = scenario.robots[1].model.world_volumes(
            &scenario.robots[1].world_from_base(),
            &scenario.robots[1].motion.pose_deg(s(1)),
        );
        let mut want = f64::INFINITY;
        for (i, a) in va.iter().enumerate() {
            for (j, b) in vb.iter().enumerate() {
                // An entry naming links ignores every volume of those links (their pieces).
                let pair = (link(0, i), link(1, j));
                if pair == ("forearm_link", "forearm_link") || pair == ("base_link", "base_link") {
                    continue;
                }
                let d = workcell::kernel::geometry::axis_distance(a, b).distance;
                want = want.min(d - a.radius() - b.radius() - margin);
            }
        }
        assert!(
            (kernel - want).abs() < 1e-6,
            "sample {k}: kernel {kernel} vs {want}"
        );
    }
    // Nothing reported names the ignored pair, and the certification agrees on the delay.
    let reference = analysis.tracks().pairs_at(delays.as_slice(), 25);
    assert!(!reference.iter().any(|p| {
        link(p.a.robot, p.a.volume) == "forearm_link"
            && link(p.b.robot, p.b.volume) == "forearm_link"
    }));
    // A bad entry is refused with its reason.
    let bad =
        format!("ignore_pairs = [[\"left UR5/no_such_link\", \"right UR5/base_link\"]]\n{text}");
    let err = parse_scenario(&path, &bad).unwrap_err().to_string();
    assert!(
        err.contains("ignore_pairs") && err.contains("no_such_link"),
        "{err}"
    );
}

#[test]
fn a_mesh_path_that_is_a_device_or_a_symlink_loop_says_so() {
    let dir = std::env::temp_dir().join(format!("workcell-mesh-kinds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let looped = dir.join("loop.stl");
    let _ = std::fs::remove_file(&looped);
    std::os::unix::fs::symlink(&looped, &looped).unwrap();
    for (mesh, says) in [
        ("/dev/null", "is a character device, not a regular file"),
        (looped.to_str().unwrap(), "symbolic links"),
    ] {
        let urdf = dir.join("arm.urdf");
        std::fs::write(
            &urdf,
            format!(
                "<robot name=\"r\"><link name=\"base\"><collision><geometry><mesh \
                 filename=\"{mesh}\"/></geometry></collision></link><link name=\"tip\"/>\
                 <joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child \
                 link=\"tip\"/><axis xyz=\"0 0 1\"/></joint></robot>"
            ),
        )
        .unwrap();
        let out = workcell(&["model", urdf.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{mesh}: {stderr}");
        assert!(
            stderr.contains(mesh) && stderr.contains(says) && !stderr.contains("does not exist"),
            "{mesh}: {stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
