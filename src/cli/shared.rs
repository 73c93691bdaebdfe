//! The argument groups the commands share (`#[command(flatten)]`): the scenario file, the
//! output flags, the overrides of the scenario's settings, the verdict's flags; and the command
//! line's own names for the app's choices (marker, colour, view), which convert into the app's
//! types, so that clap stays in `cli/`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::cli::error::CliError;
use crate::input::limits::{MARGIN_MM, MAX_DELAY};
use crate::input::scenario::validate::same_name;
use crate::input::scenario::{DelayedRobot, Scenario};
use crate::kernel::format::format_number;
use crate::plan::analysis::Analysis;
use crate::report::output::Format;
use crate::report::verdict::Verdict;

/// The scenario file a command reads.
#[derive(Debug, Clone, Default, Args)]
pub struct ScenarioFile {
    /// Scenario file (default: the built-in scenario).
    pub file: Option<PathBuf>,
}

/// `--json`: one JSON document instead of text.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct JsonFlag {
    /// Print one JSON document.
    #[arg(long)]
    pub json: bool,
}

/// `--json` or `--csv`: one JSON document or CSV instead of text.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct TableFlags {
    /// Print one JSON document.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV.
    #[arg(long)]
    pub csv: bool,
}

impl TableFlags {
    /// The format the flags ask for.
    #[must_use]
    pub fn format(self) -> Format {
        Format::pick(self.json, self.csv)
    }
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
    #[arg(long, value_name = "D", value_parser = delay_samples)]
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
            scenario.delayed_robot = DelayedRobot::Fixed(robot);
        }
        if let Some(m) = self.margin_mm {
            if !MARGIN_MM.contains(m) {
                return Err(CliError::Flag(format!(
                    "--margin-mm '{}': must be {}",
                    format_number(m),
                    MARGIN_MM.describe()
                )));
            }
            scenario.margin_mm = m;
        }
        if let Some(d) = self.max_delay {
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

impl VerdictFlags {
    /// The exit status of the analysis's verdict, unless `--exit-zero`.
    #[must_use]
    pub fn exit_code(self, analysis: &Analysis) -> u8 {
        if self.exit_zero {
            0
        } else {
            Verdict::of(analysis, self.certified).exit_code()
        }
    }
}

/// `--delay` and `--max-delay` of every command, as clap parses them: a whole number of
/// samples within [`MAX_DELAY`]. This is their range's one definition, checked before any file
/// is read: no flag takes a command where no file can (a delay near 2^64 that wraps, or one of
/// 2^32 that allocates 34 GB).
///
/// # Errors
/// Not a whole number, or outside the range, in words (the command line names the flag).
pub fn delay_samples(text: &str) -> Result<usize, String> {
    text.trim()
        .parse::<i128>()
        .ok()
        .and_then(|d| MAX_DELAY.to_usize(d))
        .ok_or_else(|| {
            format!(
                "must be a whole number of samples from {} to {}",
                MAX_DELAY.min, MAX_DELAY.max
            )
        })
}

/// `--marker`: the canvas marker, for fonts with or without braille.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Marker {
    /// 2×4 braille dots per cell.
    Braille,
    /// 1×2 half blocks per cell.
    HalfBlock,
    /// One dot per cell.
    Dot,
}

impl From<Marker> for crate::tui::MarkerKind {
    fn from(m: Marker) -> Self {
        match m {
            Marker::Braille => Self::Braille,
            Marker::HalfBlock => Self::HalfBlock,
            Marker::Dot => Self::Dot,
        }
    }
}

/// `--color`: whether to use colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum Color {
    /// Colour unless `NO_COLOR` is set or `TERM=dumb`; the depth from `COLORTERM` and `TERM`.
    #[default]
    Auto,
    /// Colour even when `NO_COLOR` is set; the depth from `COLORTERM` and `TERM`.
    Always,
    /// No colour.
    Never,
}

impl From<Color> for crate::tui::ColorChoice {
    fn from(c: Color) -> Self {
        match c {
            Color::Auto => Self::Auto,
            Color::Always => Self::Always,
            Color::Never => Self::Never,
        }
    }
}

/// `render --show`: what the main area shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Show {
    /// The 3-D view of the cell.
    Scene,
    /// Delay against base distance.
    Sweep,
    /// The collision map of the delayed robot against its partner.
    Map,
}

impl From<Show> for crate::tui::state::MainView {
    fn from(s: Show) -> Self {
        match s {
            Show::Scene => Self::Scene,
            Show::Sweep => Self::Sweep,
            Show::Map => Self::Map,
        }
    }
}
