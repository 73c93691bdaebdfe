//! `workcell export FILE (--delay D | --holds) [--csv DIR] [--joint-trajectory DIR]
//! [--mcap FILE] [--toml FILE]`.
//!
//! Nothing is overwritten: when any file it would write exists, it writes none and exits 2
//! naming it (as `workcell new` does). The folder is made when missing.

use std::path::{Path, PathBuf};

use crate::cli::error::CliError;
use crate::cli::scenario::{analyse, load_scenario, prepare};
use crate::cli::shared::{Overrides, delay_samples};
use crate::edit::SaveError;
use crate::edit::save::write_new;
use crate::input::error::show_path;
use crate::input::file_read::read_text;
use crate::input::ros2::mcap_out::{Compression, write_mcap};
use crate::input::ros2::trajectory_file::to_yaml;
use crate::plan::analysis::Analysis;
use crate::plan::export::{
    Retimed, by_delays, csv_name, csv_text, file_stem, joint_trajectory, mcap_topics, retimed_toml,
    ros_topic,
};

/// `workcell export`'s arguments.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("mode").required(true).args(["delay", "holds"])))]
#[command(group(
    clap::ArgGroup::new("output")
        .required(true)
        .multiple(true)
        .args(["csv", "joint_trajectory", "mcap"])
))]
pub struct Args {
    /// Scenario file.
    pub file: PathBuf,
    /// Mode: retime by this start delay of the delayed robot.
    #[arg(long, value_name = "D", value_parser = delay_samples)]
    pub delay: Option<usize>,
    /// Mode: retime by the holds at via points (two robots: the holds plan; three or more:
    /// the prioritized schedule with holds).
    #[arg(long)]
    pub holds: bool,
    /// Folder for the CSVs (made if missing), one per robot named after it.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Folder for the ROS 2 JointTrajectory YAML files (made if missing), one per robot
    /// named after it (needs period_s).
    #[arg(long, value_name = "DIR")]
    pub joint_trajectory: Option<PathBuf>,
    /// One MCAP file with every robot's joint states, one topic per robot (needs period_s).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Also write the retimed scenario here.
    #[arg(long)]
    pub toml: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// `workcell export`: writes the files; returns what it wrote, in words.
///
/// # Errors
/// A bad file or flag, a scenario the analysis refuses, or a failed export (see [`export`]).
pub fn run(args: &Args) -> Result<String, CliError> {
    let scenario = prepare(load_scenario(Some(&args.file))?, &args.overrides)?;
    let analysis = analyse(&scenario)?;
    let how = if args.holds {
        How::Holds
    } else {
        How::Delay(args.delay.unwrap_or(0))
    };
    let outputs = Outputs {
        csv: args.csv.as_deref(),
        joint_trajectory: args.joint_trajectory.as_deref(),
        mcap: args.mcap.as_deref(),
        toml: args.toml.as_deref(),
    };
    export(&analysis, &args.file, how, &outputs)
}

/// What to write, and where.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Outputs<'a> {
    /// Folder of CSVs.
    pub csv: Option<&'a Path>,
    /// Folder of ROS 2 `JointTrajectory` YAML files.
    pub joint_trajectory: Option<&'a Path>,
    /// One MCAP file.
    pub mcap: Option<&'a Path>,
    /// The retimed scenario.
    pub toml: Option<&'a Path>,
}

/// How to retime.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    /// A start delay of the analysis's delayed robot.
    Delay(usize),
    /// The holds at via points.
    Holds,
}

/// Writes the CSVs, the ROS 2 files (and the TOML); returns what it wrote, in words.
///
/// # Errors
/// A file that exists, holds that do not exist, a motion `--toml` cannot write, or a write that
/// fails.
pub fn export(
    a: &Analysis,
    file: &Path,
    how: How,
    outputs: &Outputs<'_>,
) -> Result<String, CliError> {
    let toml = outputs.toml;
    let s = a.scenario();
    let retimed: Vec<Retimed> = match how {
        How::Delay(d) => {
            let mut delays = vec![0; s.robots.len()];
            if let Some(slot) = delays.get_mut(a.delayed_robot()) {
                *slot = d;
            }
            by_delays(s, &delays)
        }
        How::Holds if a.holds_schedule.is_some() => {
            let h = a.holds_schedule.as_ref();
            let own: Option<Vec<Vec<usize>>> = (0..s.robots.len())
                .map(|r| h.and_then(|h| h.own_samples(r)))
                .collect();
            let Some(own) = own else {
                let why = h
                    .and_then(|h| h.first_blocked.as_ref())
                    .and_then(|o| o.blocked.as_ref())
                    .map_or_else(
                        || "no holds make it collision-free".to_string(),
                        |b| crate::report::text::holds_schedule_blocked(s, b),
                    );
                let why = if h.is_some_and(|h| h.too_large) {
                    "the holds were not computed (the search is too large)".to_string()
                } else {
                    why
                };
                return Err(CliError::Flag(format!(
                    "--holds: {}: nothing works: {why}",
                    show_path(file)
                )));
            };
            own.into_iter().map(|own| Retimed { own }).collect()
        }
        How::Holds => {
            let Some(h) = a.holds.as_ref() else {
                return Err(CliError::Flag(format!(
                    "--holds: holds are computed for two robots; {} has {}",
                    show_path(file),
                    s.robots.len()
                )));
            };
            let (Some(own_a), Some(own_b)) = (h.own_samples(h.robots.0), h.own_samples(h.robots.1))
            else {
                let why = h.blocked.as_ref().map_or_else(
                    || "no holds make it collision-free".to_string(),
                    |b| crate::report::text::holds_blocked(s, b),
                );
                return Err(CliError::Flag(format!(
                    "--holds: {}: nothing works: {why}",
                    show_path(file)
                )));
            };
            let mut out = vec![Retimed { own: own_a }, Retimed { own: own_b }];
            if h.robots.0 > h.robots.1 {
                out.swap(0, 1);
            }
            out
        }
    };
    let mut names: Vec<std::path::PathBuf> = Vec::new();
    if let Some(dir) = outputs.csv {
        names.extend(s.robots.iter().map(|r| dir.join(csv_name(&r.name))));
    }
    let yaml_names: Vec<std::path::PathBuf> = outputs
        .joint_trajectory
        .map(|dir| {
            s.robots
                .iter()
                .map(|r| dir.join(format!("{}.yaml", file_stem(&r.name))))
                .collect()
        })
        .unwrap_or_default();
    for (i, n) in names.iter().chain(&yaml_names).enumerate() {
        if names.iter().chain(&yaml_names).take(i).any(|m| m == n) {
            return Err(CliError::Flag(format!(
                "{}: two robots' names make the same file name; rename one",
                show_path(n)
            )));
        }
    }
    let topics: Vec<String> = s.robots.iter().map(|r| ros_topic(&r.name)).collect();
    if outputs.mcap.is_some() {
        for (i, t) in topics.iter().enumerate() {
            if topics.iter().take(i).any(|u| u == t) {
                return Err(CliError::Flag(format!(
                    "--mcap: two robots' names make the same topic {t}; rename one"
                )));
            }
        }
    }
    let ros_period = if outputs.joint_trajectory.is_some() || outputs.mcap.is_some() {
        let Some(p) = s.period_s else {
            let flag = if outputs.joint_trajectory.is_some() {
                "--joint-trajectory"
            } else {
                "--mcap"
            };
            return Err(CliError::Flag(format!(
                "{flag}: {} has no period_s; ROS 2 trajectories are timed in seconds (add \
                 period_s = seconds per sample)",
                show_path(file)
            )));
        };
        Some(p)
    } else {
        None
    };
    let toml_text = match toml {
        Some(path) => {
            let source = read_text(file)?;
            Some((
                path,
                retimed_toml(s, &source, &retimed)
                    .map_err(|e| CliError::Flag(format!("{}: {e}", show_path(file))))?,
            ))
        }
        None => None,
    };
    let targets = names
        .iter()
        .chain(&yaml_names)
        .map(std::path::PathBuf::as_path)
        .chain(toml_text.as_ref().map(|(p, _)| *p))
        .chain(outputs.mcap);
    for t in targets {
        if std::fs::symlink_metadata(t).is_ok() {
            return Err(CliError::Flag(format!(
                "{}: already exists; export writes only new files (nothing was written)",
                show_path(t)
            )));
        }
    }
    for dir in [outputs.csv, outputs.joint_trajectory]
        .into_iter()
        .flatten()
    {
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::Flag(format!("{}: cannot make the folder: {e}", show_path(dir)))
        })?;
    }
    let mut out = String::new();
    let makespan = retimed.first().map_or(0, |r| r.own.len().saturating_sub(1));
    for (r, path) in names.iter().enumerate() {
        let Some(rt) = retimed.get(r) else { continue };
        write(path, &csv_text(s, r, rt))?;
        out.push_str(&format!("wrote {}\n", show_path(path)));
    }
    if let Some(period) = ros_period {
        for (r, path) in yaml_names.iter().enumerate() {
            let Some(rt) = retimed.get(r) else { continue };
            write(path, &to_yaml(&joint_trajectory(s, r, rt, period)))?;
            out.push_str(&format!("wrote {} (JointTrajectory)\n", show_path(path)));
        }
        if let Some(path) = outputs.mcap {
            let mut bytes = std::io::Cursor::new(Vec::new());
            write_mcap(
                &mut bytes,
                &mcap_topics(s, &retimed, period),
                Compression::Zstd,
            )
            .map_err(|e| CliError::Flag(format!("{}: {e}", show_path(path))))?;
            write_bytes(path, bytes.get_ref())?;
            out.push_str(&format!(
                "wrote {} (topics {})\n",
                show_path(path),
                topics.join(", ")
            ));
        }
    }
    if let Some((path, text)) = &toml_text {
        write(path, text)?;
        out.push_str(&format!(
            "wrote {} (the retimed scenario)\n",
            show_path(path)
        ));
    }
    out.push_str(&format!(
        "makespan {}\n",
        crate::report::text::samples_with_seconds(s, makespan)
    ));
    Ok(out)
}

/// A new file holding `bytes` (never one that exists).
fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    use std::io::Write as _;
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| CliError::Flag(format!("{}: could not write: {e}", show_path(path))))?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .map_err(|e| CliError::Flag(format!("{}: could not write: {e}", show_path(path))))
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    write_new(path, text).map_err(|e| match e {
        SaveError::Exists { .. } => CliError::Flag(format!(
            "{}: already exists; export writes only new files",
            show_path(path)
        )),
        other => CliError::Flag(format!(
            "{}: could not write: {}",
            show_path(path),
            other.reason()
        )),
    })
}
