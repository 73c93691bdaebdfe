//! Command-line arguments (clap).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::cli::CliError;
use crate::draw::projection::ViewPreset;
use crate::input::error::fmt_number;
use crate::input::limits::{COORDINATE_MM, MARGIN_MM, MAX_DELAY, SAMPLES};
use crate::input::scenario::Scenario;
use crate::input::scenario::validate::same_name;
use crate::tui::{ColorChoice, MarkerKind};

/// Parses `120x40`.
///
/// # Errors
/// Anything but two whole numbers from 1 to 1000 joined by `x`.
pub fn parse_size(text: &str) -> Result<(u16, u16), String> {
    let bad = || format!("'{text}': expected COLUMNSxROWS, e.g. 120x40, each from 1 to 1000");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u16 = w.trim().parse().map_err(|_| bad())?;
    let h: u16 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=1000).contains(&w) || !(1..=1000).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

/// Parses a view preset name.
///
/// # Errors
/// An unknown name; the message lists the known ones.
pub fn parse_view(text: &str) -> Result<ViewPreset, String> {
    ViewPreset::from_name(text).ok_or_else(|| {
        let names: Vec<&str> = ViewPreset::ALL.iter().map(|v| v.name()).collect();
        format!("'{text}': unknown view; use one of {}", names.join(", "))
    })
}

/// Terminal simulator for robot arms sharing a work cell: collision checks and start-delay planning.
///
/// With no command, opens the simulator on FILE, or on the built-in default scenario
/// (the paper's simulation 1, literal reading).
#[derive(Debug, Parser)]
#[command(name = "workcell", version, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// Scenario file to open in the simulator (default: the built-in scenario).
    pub file: Option<PathBuf>,
    /// Canvas marker, for fonts without braille.
    #[arg(long, value_enum, default_value_t = MarkerKind::Braille)]
    pub marker: MarkerKind,
    /// Colour: auto (none when NO_COLOR is set; the depth from COLORTERM and TERM), always, never.
    #[arg(long, value_enum, default_value_t = ColorChoice::Auto)]
    pub color: ColorChoice,
    /// A folder searched for URDF `package://NAME/...` files as DIR/NAME/... (repeatable; after
    /// a file's own `package_paths`).
    #[arg(long = "package-path", value_name = "DIR", global = true)]
    pub package_paths: Vec<PathBuf>,
    /// The command; none opens the simulator.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the terminal simulator on a scenario.
    Run {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        /// Canvas marker, for fonts without braille.
        #[arg(long, value_enum, default_value_t = MarkerKind::Braille)]
        marker: MarkerKind,
        /// Colour: auto (none when NO_COLOR is set; the depth from COLORTERM and TERM), always, never.
        #[arg(long, value_enum, default_value_t = ColorChoice::Auto)]
        color: ColorChoice,
    },
    /// Write a new scenario from the built-in template (refuses to overwrite a file).
    New {
        /// Where to write it.
        file: PathBuf,
    },
    /// Print a robot model's chain and, at one pose, every link's frame and every volume.
    Model {
        /// A model TOML, a URDF, or a built-in model's name.
        file: PathBuf,
        /// Joint values, degrees (mm for prismatic joints), comma-separated (default: all 0).
        #[arg(long, value_name = "A,B,...", allow_hyphen_values = true)]
        joints_deg: Option<String>,
        /// Which volumes to list: `tight` (several per shape, the default) or `single` (one
        /// capsule per shape). Default: the model file's `fit`.
        #[arg(long, value_name = "tight|single")]
        fit: Option<String>,
        /// JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Print one frame of the simulator as text (screenshots for docs, checks in scripts).
    Render {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        /// Global sample to show.
        #[arg(long, default_value_t = 0)]
        sample: usize,
        /// Apply this start delay to the delayed robot (default: none, the plan as programmed).
        #[arg(long)]
        delay: Option<usize>,
        /// Frame size, COLUMNSxROWS.
        #[arg(long, default_value = "120x40", value_parser = parse_size)]
        size: (u16, u16),
        /// Camera preset: front, side, top, phi30, phi60 (default: the 3/4 view).
        #[arg(long, value_parser = parse_view)]
        view: Option<ViewPreset>,
        /// Canvas marker.
        #[arg(long, value_enum, default_value_t = MarkerKind::Braille)]
        marker: MarkerKind,
        /// Plain wireframe instead of hidden-line removal.
        #[arg(long)]
        wireframe: bool,
        /// Outline every collision volume.
        #[arg(long)]
        volumes: bool,
        /// Show the help overlay.
        #[arg(long)]
        help_overlay: bool,
        /// What the main area shows: the 3-D scene, or the sweep chart.
        #[arg(long, value_enum, default_value_t = crate::tui::state::MainView::Scene)]
        show: crate::tui::state::MainView,
        /// Keep colours, as ANSI escape codes.
        #[arg(long)]
        ansi: bool,
        /// Colour for --ansi and the glyphs: auto (none when NO_COLOR is set; the depth from
        /// COLORTERM and TERM), always, never.
        #[arg(long, value_enum, default_value_t = ColorChoice::Auto)]
        color: ColorChoice,
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Check for collisions and search for the smallest start delay (blind, heuristic, exact).
    ///
    /// Exit status: 0 collision-free as programmed, 3 it collides and a delay (or schedule)
    /// fixes it, 4 it collides and nothing up to max_delay works (nor do holds at via points),
    /// 5 it collides, no start delay works, but holds at via points past the start do (never
    /// with --certified), 2 bad input, 1 the output failed.
    Plan {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        #[command(flatten)]
        overrides: Overrides,
        #[command(flatten)]
        verdict: VerdictFlags,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
        /// Print the JSON Schema of `plan --json` and exit.
        #[arg(long, conflicts_with_all = ["json", "file"])]
        print_schema: bool,
    },
    /// Per global sample: the clearance, and every pair's distance and threshold.
    Distances {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        /// Start delay of the delayed robot, samples.
        #[arg(long, default_value_t = 0)]
        delay: usize,
        #[command(flatten)]
        overrides: Overrides,
        /// Print one JSON document.
        #[arg(long, conflicts_with = "csv")]
        json: bool,
        /// Print CSV.
        #[arg(long)]
        csv: bool,
    },
    /// Delay against the distance between the two bases (the paper's Fig. 4.3).
    Sweep {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        /// Smallest base distance, mm.
        #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
        from: f64,
        /// Largest base distance, mm.
        #[arg(long, default_value_t = 2200.0, allow_negative_numbers = true)]
        to: f64,
        /// Step, mm.
        #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
        step: f64,
        /// Also sweep the margin: smallest margin, mm (with --margin-to and --margin-step; CSV).
        #[arg(long, requires_all = ["margin_to", "margin_step"], allow_negative_numbers = true)]
        margin_from: Option<f64>,
        /// Largest margin, mm.
        #[arg(long, requires_all = ["margin_from", "margin_step"], allow_negative_numbers = true)]
        margin_to: Option<f64>,
        /// Margin step, mm.
        #[arg(long, requires_all = ["margin_from", "margin_to"], allow_negative_numbers = true)]
        margin_step: Option<f64>,
        #[command(flatten)]
        overrides: Overrides,
        /// Print one JSON document.
        #[arg(long, conflicts_with = "csv")]
        json: bool,
        /// Print CSV.
        #[arg(long)]
        csv: bool,
    },
    /// Validate a scenario, print its warnings and whether it collides.
    ///
    /// Exit status as `plan`: 0 collision-free, 3 a delay (or schedule) fixes it, 4 nothing
    /// works, 5 only holds at via points past the start fix it (never with --certified), 2 bad
    /// input, 1 the output failed.
    Check {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        #[command(flatten)]
        verdict: VerdictFlags,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
    /// The collision map of two robots: the clearance of every (sample of A, sample of B) cell.
    Map {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        /// Robots A (rows, not delayed) and B (columns, delayed): 1-based numbers or names,
        /// comma-separated (default: the delayed robot's partner, then the delayed robot).
        #[arg(long, value_name = "A,B")]
        robots: Option<String>,
        #[command(flatten)]
        overrides: Overrides,
        /// CSV: a row per sample of A, a column per sample of B, clearance in mm (the default).
        #[arg(long, conflicts_with_all = ["json", "pgm"])]
        csv: bool,
        /// One JSON document: dims, robots, clearance matrix and B's free delays.
        #[arg(long, conflicts_with = "pgm")]
        json: bool,
        /// A binary greyscale PGM (P5) image: collisions black, clearance as grey.
        #[arg(long)]
        pgm: bool,
    },
    /// Write what a controller needs: one CSV per robot (every global sample of the retimed
    /// plan) and, with --toml, the retimed scenario as programmes (refuses to overwrite files).
    ///
    /// The retiming is one of two modes: --delay D or --holds.
    #[command(group(clap::ArgGroup::new("mode").required(true).args(["delay", "holds"])))]
    Export {
        /// Scenario file.
        file: PathBuf,
        /// Mode: retime by this start delay of the delayed robot.
        #[arg(long, value_name = "D")]
        delay: Option<usize>,
        /// Mode: retime by the holds at via points (two robots: the holds plan; three or more:
        /// the prioritized schedule with holds).
        #[arg(long)]
        holds: bool,
        /// Folder for the CSVs (made if missing), one per robot named after it.
        #[arg(long)]
        csv: PathBuf,
        /// Also write the retimed scenario here.
        #[arg(long)]
        toml: Option<PathBuf>,
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Print the rewritten schedule with the start delay applied (the paper's Table 4).
    Programme {
        /// Scenario file (default: the built-in scenario).
        file: Option<PathBuf>,
        /// Delay to apply (default: the minimal free delay found by the exact search).
        #[arg(long)]
        delay: Option<usize>,
        #[command(flatten)]
        overrides: Overrides,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
}

/// How `plan` and `check` turn their verdict into an exit status.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct VerdictFlags {
    /// Exit 0 whatever the verdict (bad input still exits 2).
    #[arg(long)]
    pub exit_zero: bool,
    /// Count a plan as collision-free (exit 0) only when it is also certified clear between
    /// samples, and as fixed (exit 3) only by a certified delay or schedule.
    #[arg(long)]
    pub certified: bool,
}

/// Flags that override the scenario's own planning settings.
#[derive(Debug, Clone, Default, Args)]
pub struct Overrides {
    /// Robot whose start is delayed: a 1-based number or a robot name (default: the scenario's
    /// choice, or the robot with the shorter wait when it leaves that open).
    #[arg(long, value_name = "N")]
    pub delayed_robot: Option<String>,
    /// Margin added to the radii, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub margin_mm: Option<f64>,
    /// Largest delay to try, samples.
    #[arg(long, value_name = "D")]
    pub max_delay: Option<usize>,
}

impl Overrides {
    /// Applies the flags to a scenario.
    ///
    /// # Errors
    /// A robot that does not exist, or a margin that is negative or not finite.
    pub fn apply(&self, mut scenario: Scenario) -> Result<Scenario, CliError> {
        if let Some(r) = &self.delayed_robot {
            let robot = resolve_robot(&scenario, r).ok_or_else(|| {
                let names: Vec<&str> = scenario.robots.iter().map(|x| x.name.as_str()).collect();
                CliError::Flag(format!(
                    "--delayed-robot '{r}': no such robot; give 1 to {} or one of {names:?}",
                    scenario.robots.len()
                ))
            })?;
            scenario.delayed_robot = crate::input::scenario::DelayedRobot::Fixed(robot);
        }
        if let Some(m) = self.margin_mm {
            if !MARGIN_MM.contains(m) {
                return Err(CliError::Flag(format!(
                    "--margin-mm '{}': must be {}",
                    fmt_number(m),
                    MARGIN_MM.describe()
                )));
            }
            scenario.margin_mm = m;
        }
        if let Some(d) = self.max_delay {
            if d > MAX_DELAY.max_usize() {
                return Err(CliError::Flag(format!(
                    "--max-delay '{d}': must be a whole number of samples from {} to {}",
                    MAX_DELAY.min, MAX_DELAY.max
                )));
            }
            scenario.max_delay = d;
        }
        Ok(scenario)
    }
}

/// A robot by 1-based number or by name (compared as the scenario compares names: NFC
/// normalised and case-folded, see [`crate::input::scenario::validate::name_key`]).
#[must_use]
pub fn resolve_robot(scenario: &Scenario, text: &str) -> Option<usize> {
    if let Ok(n) = text.trim().parse::<usize>() {
        return (1..=scenario.robots.len()).contains(&n).then(|| n - 1);
    }
    scenario
        .robots
        .iter()
        .position(|r| r.name == text)
        .or_else(|| {
            scenario
                .robots
                .iter()
                .position(|r| same_name(&r.name, text))
        })
}

/// Checks a command's number flags against [`crate::input::limits`], so that no flag takes a command
/// where no file can: a delay beyond `max_delay`'s limit, a sample past the longest horizon, a
/// base distance wider than the cell, a margin beyond the margin's limit.
///
/// # Errors
/// The first flag out of range, in one line.
pub fn check_flag_limits(command: &Command) -> Result<(), CliError> {
    let delay = |d: Option<usize>| match d {
        Some(d) if d > MAX_DELAY.max_usize() => Err(CliError::Flag(format!(
            "--delay '{d}': must be a whole number of samples from {} to {}",
            MAX_DELAY.min, MAX_DELAY.max
        ))),
        _ => Ok(()),
    };
    match command {
        Command::Render {
            sample, delay: d, ..
        } => {
            delay(*d)?;
            let horizon = SAMPLES.max_usize() + MAX_DELAY.max_usize();
            if *sample > horizon {
                return Err(CliError::Flag(format!(
                    "--sample '{sample}': must be a global sample from 0 to {horizon}"
                )));
            }
            Ok(())
        }
        Command::Distances { delay: d, .. } => delay(Some(*d)),
        Command::Programme { delay: d, .. } => delay(*d),
        Command::Sweep {
            from,
            to,
            margin_from,
            margin_to,
            ..
        } => {
            // Two bases at opposite edges of the cell are at most this far apart.
            let widest = 2.0 * COORDINATE_MM.max;
            for (flag, v) in [("--from", *from), ("--to", *to)] {
                if v.is_finite() && v.abs() > widest {
                    return Err(CliError::Flag(format!(
                        "{flag} '{}': base distances are at most {widest} mm",
                        fmt_number(v)
                    )));
                }
            }
            for (flag, v) in [("--margin-from", *margin_from), ("--margin-to", *margin_to)] {
                if let Some(v) = v
                    && v.is_finite()
                    && v > MARGIN_MM.max
                {
                    return Err(CliError::Flag(format!(
                        "{flag} '{}': must be {}",
                        fmt_number(v),
                        MARGIN_MM.describe()
                    )));
                }
            }
            Ok(())
        }
        _ => Ok(()),
    }
}
