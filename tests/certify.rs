//! Safety between samples: the clearance bound against dense sampling of continuous motion.
//!
//! The true clearance at a real time is computed here from `Motion::pose_at_time` and
//! `RobotModel::world_volumes` (forward kinematics), independently of `src/certify.rs`, at 50
//! instants inside every sampling interval; it must never fall below the bound.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use workcell::collision::{PairDistance, Tracks};
use workcell::input::motion::Motion;
use workcell::input::scenario::{Scenario, parse_scenario};
use workcell::kernel::geometry::Volume;
use workcell::plan::certify::{
    IntervalBound, certify, check_substeps, interval_bounds, interval_min_bound, lever_arms,
    pairs_at_time, step_bounds,
};
use workcell::plan::search::{DelayProblem, exact_search};

/// Instants checked strictly inside each sampling interval.
const DENSE: usize = 50;
/// Rounding allowance, mm: distances are exact to ~1e-12 relative.
const TOL: f64 = 1e-6;

fn paper_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6);
    files
}

fn to_f64(n: usize) -> f64 {
    f64::from(u32::try_from(n).unwrap())
}

/// Every robot's world volumes at real global time `t` (the test's own continuous FK).
fn volumes_at_time(s: &Scenario, delays: &[usize], t: f64) -> Vec<Vec<Volume>> {
    s.robots
        .iter()
        .enumerate()
        .map(|(r, robot)| {
            let pose = robot.motion.pose_at_time(t - to_f64(delays[r]));
            robot.model.world_volumes(&robot.world_from_base(), &pose)
        })
        .collect()
}

/// What dense sampling saw.
#[derive(Debug, Default)]
struct Dense {
    /// Whether any instant collided.
    collided: bool,
    /// The smallest true clearance between samples, mm.
    min_clearance: f64,
}

/// Checks every interval bound against the true clearance at `DENSE` inner instants, and the
/// per-volume step bounds against the movement of the core's end points.
fn check_dense(s: &Scenario, tracks: &Tracks, delays: &[usize]) -> Dense {
    let bounds = interval_bounds(s, tracks, delays);
    let steps = step_bounds(s, delays);
    let horizon = (0..tracks.robots())
        .map(|r| tracks.duration(r) + delays[r])
        .max()
        .unwrap();
    let mut by_k: Vec<Vec<IntervalBound>> = vec![Vec::new(); horizon];
    for b in &bounds {
        by_k[b.k].push(*b);
    }
    let pairs_per_interval: usize = (0..tracks.robots())
        .flat_map(|a| (a + 1..tracks.robots()).map(move |b| (a, b)))
        .map(|(a, b)| s.robots[a].model.volumes.len() * s.robots[b].model.volumes.len())
        .sum();
    assert_eq!(bounds.len(), horizon * pairs_per_interval);
    let mut out = Dense {
        collided: false,
        min_clearance: f64::INFINITY,
    };
    for (k, group) in by_k.iter().enumerate() {
        let start = volumes_at_time(s, delays, to_f64(k));
        for i in 1..=DENSE {
            let tau = to_f64(i) / to_f64(DENSE + 1);
            let vols = volumes_at_time(s, delays, to_f64(k) + tau);
            for b in group {
                let (va, vb) = (&vols[b.a.robot][b.a.volume], &vols[b.b.robot][b.b.volume]);
                let p = PairDistance::measure(b.a, va, b.b, vb, s.margin_mm);
                let c = p.clearance_mm();
                assert!(
                    c >= b.at(tau) - TOL,
                    "k = {k}, τ = {tau}: clearance {c} below the pointwise bound {} ({b:?})",
                    b.at(tau)
                );
                assert!(c >= b.bound_mm - TOL, "k = {k}: {c} < {}", b.bound_mm);
                out.collided |= p.collided();
                out.min_clearance = out.min_clearance.min(c);
            }
            // The core's end points move no farther than the step bound allows.
            for (r, robot_vols) in vols.iter().enumerate() {
                for (v, vol) in robot_vols.iter().enumerate() {
                    let moved = core_points(vol)
                        .iter()
                        .zip(core_points(&start[r][v]))
                        .map(|(p, q)| (p - q).norm())
                        .fold(0.0, f64::max);
                    assert!(
                        moved <= steps[r][k][v] * tau + TOL,
                        "robot {r} volume {v} k {k}"
                    );
                }
            }
        }
    }
    out
}

fn core_points(v: &Volume) -> Vec<nalgebra::Point3<f64>> {
    match v {
        Volume::Capsule(c) => vec![c.axis.start, c.axis.end],
        Volume::Sphere(s) => vec![s.centre],
    }
}

/// The certification's own consistency, against the tracks and the dense check.
fn check_certification(s: &Scenario, tracks: &Tracks, delays: &[usize]) -> (bool, Dense) {
    let cert = certify(s, tracks, delays);
    let dense = check_dense(s, tracks, delays);
    assert_eq!(cert.clear_at_samples, !tracks.collides(delays));
    let worst = interval_bounds(s, tracks, delays)
        .iter()
        .map(|b| b.bound_mm)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(cert.worst_bound_mm, worst);
    assert_eq!(cert.max_step_mm.len(), s.robots.len());
    if cert.certified_clear {
        assert!(cert.clear_at_samples);
        assert!(
            !dense.collided,
            "certified clear but a dense instant collides"
        );
        assert!(dense.min_clearance > 0.0);
        assert_eq!(check_substeps(s, delays, 7), None);
    }
    // The bound over an interval is never above the true minimum seen inside it.
    assert!(dense.min_clearance >= cert.worst_bound_mm - TOL);
    (cert.certified_clear, dense)
}

#[test]
fn paper_scenarios_bound_holds_at_zero_and_at_the_minimal_delay() {
    for file in paper_files() {
        let s = Scenario::load(&file).unwrap();
        let tracks = Tracks::new(&s);
        let problem = DelayProblem {
            tracks: &tracks,
            delayed_robot: s.delayed_robot.fixed().unwrap(),
        };
        check_certification(&s, &tracks, &problem.delays(0));
        if let Some(d) = exact_search(&problem, s.max_delay).delay {
            let delays = problem.delays(d);
            let (_, dense) = check_certification(&s, &tracks, &delays);
            let cert = certify(&s, &tracks, &delays);
            assert!(cert.clear_at_samples, "{}", file.display());
            // Sanity: the dense minimum is real clearance, not a placeholder.
            assert!(dense.min_clearance.is_finite());
        }
    }
}

#[test]
fn shipped_multi_robot_examples_bound_holds_at_their_best_schedule() {
    for (file, delays) in [
        ("configs/three-arms.toml", vec![5, 0, 11]),
        ("configs/four-arm-cell.toml", vec![5, 7, 0, 10]),
    ] {
        let s = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
        let tracks = Tracks::new(&s);
        let (_, dense) = check_certification(&s, &tracks, &delays);
        assert!(certify(&s, &tracks, &delays).clear_at_samples);
        // These schedules are also clear at every dense instant, though not certified.
        assert!(!dense.collided, "{file}");
        assert_eq!(check_substeps(&s, &delays, 10), None, "{file}");
    }
}

#[test]
fn far_apart_robots_are_certified_clear() {
    let text = two_robot_text(3000.0, "[180.0, 0.0, 90.0, 0.0, 0.0, 0.0]", 20);
    let s = parse_scenario(Path::new("far.toml"), &text).unwrap();
    let tracks = Tracks::new(&s);
    let (certified, dense) = check_certification(&s, &tracks, &[0, 0]);
    assert!(certified);
    assert!(!dense.collided);
    let cert = certify(&s, &tracks, &[0, 0]);
    assert!(workcell::report::text::certification(&s, &cert).starts_with("certified clear"));
    assert!(cert.max_step_mm.iter().all(|&m| m > 0.0));
}

/// Robot 1 at the origin turns θ1 by 360° every sample (θ1 = 180 + 360t): at every sample its
/// forearm points away from robot 2, 1300 mm away, but in between it sweeps through it.
#[test]
fn huge_joint_speeds_are_clear_at_samples_but_not_certified() {
    let text = "name = \"spinner\"\nsamples = 4\nmargin_mm = 100.0\n\n\
         [[robot]]\nname = \"spinner\"\nmodel = \"puma560\"\nbase_mm = [0.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"polynomial\"\ncoefficients = [[180.0, 360.0, 0.0, 0.0], \
         [0.0, 0.0, 0.0, 0.0], [90.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], \
         [0.0, 0.0, 0.0, 0.0]]\n\n\
         [[robot]]\nname = \"bystander\"\nmodel = \"puma560\"\nbase_mm = [1300.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [180.0, 0.0, 90.0, 0.0, 0.0, 0.0]\n\
         to_deg = [180.0, 0.0, 90.0, 0.0, 0.0, 0.0]\n";
    let s = parse_scenario(Path::new("spinner.toml"), text).unwrap();
    let tracks = Tracks::new(&s);
    let (certified, dense) = check_certification(&s, &tracks, &[0, 0]);
    let cert = certify(&s, &tracks, &[0, 0]);
    assert!(cert.clear_at_samples);
    assert!(!certified);
    assert!(dense.collided, "the sweep really does hit the bystander");
    assert!(workcell::report::text::certification(&s, &cert).starts_with("clear at samples only"));
    // 2π rad per sample at ≥ 900 mm from joint 1's axis.
    assert!(cert.max_step_mm[0] > 2.0 * std::f64::consts::PI * 900.0);
    assert_eq!(cert.max_step_mm[1], 0.0);
    let (t, pair) = check_substeps(&s, &[0, 0], 8).unwrap();
    assert!(t > 0.0 && t < 1.0 && t.fract() != 0.0);
    assert!(pair.collided());
    let again = pairs_at_time(&s, &[0, 0], t);
    assert!(
        again
            .iter()
            .any(|p| p.a == pair.a && p.b == pair.b && p.collided())
    );
    assert_eq!(check_substeps(&s, &[0, 0], 0), None);
}

#[test]
fn pose_at_time_equals_pose_deg_at_whole_times() {
    let mut motions: Vec<Motion> = Vec::new();
    for file in paper_files() {
        motions.extend(
            Scenario::load(&file)
                .unwrap()
                .robots
                .into_iter()
                .map(|r| r.motion),
        );
    }
    motions.push(samples_motion(vec![
        [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        [10.0, -1.0, 2.5, 3.0, 4.0, 5.0],
        [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
    ]));
    for m in &motions {
        for s in 0..=m.duration() + 3 {
            assert_eq!(m.pose_at_time(to_f64(s)), m.pose_deg(s), "{m:?} at {s}");
        }
        assert_eq!(m.pose_at_time(-2.5), m.start_deg());
        assert_eq!(m.pose_at_time(f64::NAN), m.start_deg());
        assert_eq!(m.pose_at_time(1e9), m.end_deg());
    }
    // Linear interpolation between rows.
    let m = samples_motion(vec![[0.0; 6], [10.0, -4.0, 0.0, 0.0, 0.0, 2.0]]);
    let mid = m.pose_at_time(0.25);
    assert!((mid[0] - 2.5).abs() < 1e-12 && (mid[1] + 1.0).abs() < 1e-12);
}

fn samples_motion(rows: Vec<[f64; 6]>) -> Motion {
    Motion::Samples {
        csv: PathBuf::from("test.csv"),
        rows: rows
            .into_iter()
            .map(workcell::kernel::pose::Pose::from)
            .collect(),
        rest_samples: Vec::new(),
    }
}

/// Checks `max_speed_deg` against finite differences inside every interval.
fn check_speeds(m: &Motion, tight: bool) {
    const STEPS: usize = 100;
    for joint in 0..6 {
        for s in 0..m.duration() {
            let bound = m.max_speed_deg(joint, s);
            let mut seen: f64 = 0.0;
            for i in 0..STEPS {
                let t1 = to_f64(s) + to_f64(i) / to_f64(STEPS);
                let t2 = to_f64(s) + to_f64(i + 1) / to_f64(STEPS);
                let fd = (m.pose_at_time(t2)[joint] - m.pose_at_time(t1)[joint]).abs() / (t2 - t1);
                assert!(
                    fd <= bound + 1e-7 * (1.0 + bound),
                    "joint {joint} s {s}: {fd} > {bound}"
                );
                seen = seen.max(fd);
            }
            if tight {
                assert!(
                    seen >= 0.95 * bound - 1e-9,
                    "joint {joint} s {s}: {seen} ≪ {bound}"
                );
            }
        }
        for s in m.duration()..m.duration() + 3 {
            assert_eq!(m.max_speed_deg(joint, s), 0.0);
        }
    }
    assert_eq!(m.max_speed_deg(6, 0), 0.0);
}

#[test]
fn max_speed_bounds_every_finite_difference() {
    for file in paper_files() {
        for r in Scenario::load(&file).unwrap().robots {
            check_speeds(&r.motion, matches!(r.motion, Motion::Cubic { .. }));
        }
    }
    check_speeds(
        &samples_motion(vec![[0.0; 6], [3.0, -2.0, 0.0, 0.0, 0.0, 1.0], [1.0; 6]]),
        true,
    );
    // A polynomial whose speed peaks inside an interval (vertex at t = 2.5).
    let m = Motion::Polynomial {
        coefficients: vec![
            [0.0, 0.0, 7.5, -1.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0; 4],
            [0.0; 4],
            [0.0; 4],
            [0.0; 4],
        ],
        samples: 5,
    };
    assert!((m.max_speed_deg(0, 2) - 18.75).abs() < 1e-12);
    check_speeds(&m, true);
}

#[test]
fn the_midpoint_bound_is_the_crossing_and_never_below_the_simple_one() {
    for (c0, c1, d) in [
        (10.0, 6.0, 8.0),
        (5.0, 5.0, 1.0),
        (-3.0, 2.0, 7.0),
        (1.0, 2.0, 0.0),
    ] {
        let b = interval_min_bound(c0, c1, d);
        assert!(b >= f64::min(c0, c1) - d / 2.0 - 1e-12);
        if d > 0.0 && (c0 - c1).abs() <= d {
            assert!((b - (c0 + c1 - d) / 2.0).abs() < 1e-12);
        }
    }
}

#[test]
fn lever_arms_bound_the_distance_to_each_joint_axis() {
    let s = Scenario::load(&paper_files()[0]).unwrap();
    let model = &s.robots[0].model;
    let levers = lever_arms(model);
    // Sample configurations: distance from each core point to joint j's axis ≤ L_{j,v}.
    for q in [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [30.0, -90.0, 90.0, 45.0, 60.0, 10.0],
        [-120.0, 20.0, 200.0, -100.0, -90.0, 0.0],
    ] {
        let frames = model.frames_deg(&q);
        for (v, volume) in model.volumes.iter().enumerate() {
            let world = volume.shape.transformed(&frames[volume.frame]);
            for p in core_points(&world) {
                for j in 0..volume.frame {
                    let axis = frames[j] * nalgebra::Vector3::z();
                    let rel = p - nalgebra::Point3::from(frames[j].translation.vector);
                    let dist = (rel - axis * rel.dot(&axis)).norm();
                    assert!(dist <= levers[v][j] + 1e-9, "v {v} j {j} q {q:?}");
                }
            }
        }
    }
}

fn two_robot_text(apart: f64, pose: &str, samples: usize) -> String {
    format!(
        "name = \"two\"\nsamples = {samples}\nmargin_mm = 100.0\n\n\
         [[robot]]\nname = \"robot 1\"\nmodel = \"puma560\"\nbase_mm = [0.0, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = [90.0, -45.0, 90.0, 0.0, 0.0, 0.0]\n\
         to_deg = [-90.0, 0.0, 120.0, 30.0, 40.0, 0.0]\n\n\
         [[robot]]\nname = \"robot 2\"\nmodel = \"puma560\"\nbase_mm = [{apart:?}, 0.0, 0.0]\n\n\
         [robot.motion]\nkind = \"cubic\"\nfrom_deg = {pose}\nto_deg = [0.0, -30.0, 100.0, 0.0, 0.0, 0.0]\n"
    )
}

/// One random robot: base, motion kind and poses.
#[derive(Debug, Clone)]
struct RandomArm {
    base: (f64, f64, f64),
    from: [f64; 6],
    to: [f64; 6],
    /// 0 cubic, 1 polynomial with a free linear term, 2 samples (cubic rows plus jitter).
    kind: u8,
    jitter: Vec<f64>,
    delay: usize,
}

fn pose() -> impl Strategy<Value = [f64; 6]> {
    prop::array::uniform6(-150.0..150.0f64)
}

fn random_arm() -> impl Strategy<Value = RandomArm> {
    (
        (-900.0..900.0f64, -900.0..900.0f64, -180.0..180.0f64),
        pose(),
        pose(),
        0u8..3,
        prop::collection::vec(-20.0..20.0f64, 16 * 6),
        0usize..8,
    )
        .prop_map(|(base, from, to, kind, jitter, delay)| RandomArm {
            base,
            from,
            to,
            kind,
            jitter,
            delay,
        })
}

fn random_scenario(arms: &[RandomArm], samples: usize) -> Scenario {
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let mut text = format!("name = \"random\"\nsamples = {samples}\nmargin_mm = 50.0\n");
    for (r, a) in arms.iter().enumerate() {
        // Spread the bases so that some cases collide and some do not.
        let x = a.base.0 + 1200.0 * to_f64(r);
        text.push_str(&format!(
            "\n[[robot]]\nname = \"robot {}\"\nmodel = \"puma560\"\nbase_mm = [{x:?}, {:?}, 0.0]\n\
             base_yaw_deg = {:?}\n\n[robot.motion]\n",
            r + 1,
            a.base.1,
            a.base.2
        ));
        if a.kind == 1 {
            // θ(t) = θ0 + c1·t + c2·t² + c3·t³ with a non-zero start speed.
            let rows: Vec<String> = (0..6)
                .map(|j| {
                    let t = to_f64(samples);
                    let delta = a.to[j] - a.from[j];
                    let c1 = a.jitter[j];
                    list(&[
                        a.from[j],
                        c1,
                        (3.0 * delta - 2.0 * c1 * t) / (t * t),
                        (c1 * t - 2.0 * delta) / (t * t * t),
                    ])
                })
                .collect();
            text.push_str(&format!(
                "kind = \"polynomial\"\ncoefficients = [{}]\n",
                rows.join(", ")
            ));
        } else {
            text.push_str(&format!(
                "kind = \"cubic\"\nfrom_deg = {}\nto_deg = {}\n",
                list(&a.from),
                list(&a.to)
            ));
        }
    }
    let mut s = parse_scenario(Path::new("random.toml"), &text).unwrap();
    for (r, a) in arms.iter().enumerate() {
        if a.kind == 2 {
            let rows = (0..=samples)
                .map(|i| {
                    let base = s.robots[r].motion.pose_deg(i);
                    std::array::from_fn(|j| base[j] + a.jitter[(i * 6 + j) % a.jitter.len()])
                })
                .collect();
            s.robots[r].motion = samples_motion(rows);
        }
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn random_plans_never_dip_below_the_bound(
        arms in prop::collection::vec(random_arm(), 2..=3),
        samples in 5usize..=15,
    ) {
        let s = random_scenario(&arms, samples);
        let tracks = Tracks::new(&s);
        let delays: Vec<usize> = arms.iter().map(|a| a.delay).collect();
        check_certification(&s, &tracks, &delays);
        for r in &s.robots {
            check_speeds(&r.motion, false);
        }
    }
}

/// A volume pair at a global sample: (k, robot a, robot b, volume a, volume b).
type Place = (usize, usize, usize, usize, usize);

/// The reference certification written out plainly from `interval_bounds` and every sample's
/// pairs: the first of equal minima in (sample, robot pair, volume pair) order wins.
fn reference_certification(
    s: &Scenario,
    tracks: &Tracks,
    delays: &[usize],
) -> (f64, Option<Place>, f64, bool) {
    let mut worst = f64::INFINITY;
    let mut at = None;
    for b in interval_bounds(s, tracks, delays) {
        if b.bound_mm < worst || at.is_none() {
            worst = b.bound_mm;
            at = Some((b.k, b.a.robot, b.b.robot, b.a.volume, b.b.volume));
        }
    }
    let horizon = tracks.horizon(delays);
    let mut min = f64::INFINITY;
    for k in 0..=horizon {
        for p in tracks.pairs_at(delays, k) {
            min = min.min(p.clearance_mm());
        }
    }
    (worst, at, min, !tracks.collides(delays))
}

/// The pruned certifier equals the plain reference bound for bound, place for place, on
/// three and four arms (robot pairs that finish at different times) and the paper scenarios,
/// at many delays.
#[test]
fn the_pruned_certifier_equals_the_plain_reference() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut files = paper_files();
    files.push(root.join("three-arms.toml"));
    files.push(root.join("four-arm-cell.toml"));
    for file in files {
        let s = Scenario::load(&file).unwrap();
        let tracks = Tracks::new(&s);
        let n = s.robots.len();
        for (r, d) in [
            (0, 0),
            (n - 1, 3),
            (0, 9),
            (n - 1, 17),
            (1, 30),
            (n - 1, 120),
        ] {
            let mut delays = vec![0; n];
            delays[r] = d;
            let cert = certify(&s, &tracks, &delays);
            let (worst, at, min, clear) = reference_certification(&s, &tracks, &delays);
            let name = format!("{} {delays:?}", file.display());
            assert_eq!(cert.worst_bound_mm, worst, "{name}");
            let got = cert
                .worst
                .map(|(k, a, b)| (k, a.robot, b.robot, a.volume, b.volume));
            if tracks.horizon(&delays) > 0 {
                assert_eq!(got, at, "{name}");
            }
            assert_eq!(cert.min_clearance_at_samples_mm, min, "{name}");
            assert_eq!(cert.clear_at_samples, clear, "{name}");
            assert_eq!(cert.certified_clear, clear && worst > 0.0, "{name}");
            // The early-stopping verdict the certified-delay search uses says the same.
            let quick = workcell::plan::certify::Certifier::new(&s, &tracks)
                .certified_clear(&workcell::collision::delays::Delays::from(delays.clone()));
            assert_eq!(quick, cert.certified_clear, "{name}");
        }
    }
}
