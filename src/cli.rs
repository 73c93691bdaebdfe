//! The command-line front end: argument parsing and the headless commands.
//!
//! - [`args`]: the clap definitions.
//! - [`report`]: text and JSON for `plan`, `distances`, `sweep`, `check` and `programme`.
//! - [`render`]: `workcell render`, one frame as text.
//! - [`map`]: `workcell map`, the collision map of two robots as CSV, JSON or PGM.
//!
//! Exit status: 0 on success, 2 for bad input (file, key or flag), 1 when output fails;
//! `plan` and `check` also say their verdict: 0 collision-free as programmed, 3 it collides
//! and a delay (or the prioritized schedule) fixes it, 4 it collides and nothing works, 5 it
//! collides, no start delay works, but holds at via points do.

pub mod args;
pub mod export_cmd;
pub mod holds_report;
pub mod map;
pub mod model_cmd;
pub mod render;
pub mod report;

use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

use clap::Parser as _;

use crate::input::error::InputError;
use crate::input::scenario::Scenario;
use crate::input::scenario::builtin::default_scenario;
use crate::plan::analysis::Analysis;

pub use args::{Cli, Command, Overrides};

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A bad file.
    #[error("{0}")]
    Input(#[from] InputError),
    /// A bad flag value.
    #[error("{0}")]
    Flag(String),
    /// Writing the output failed.
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
    /// The terminal UI failed.
    #[error("terminal: {0}")]
    Terminal(String),
    /// The analysis refuses the scenario (the file is valid, but too much work to check).
    #[error("{0}")]
    Refused(String),
}

impl CliError {
    /// The process exit code for this error.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) | Self::Flag(_) | Self::Refused(_) => 2,
            Self::Output(_) | Self::Terminal(_) => 1,
        }
    }
}

/// Loads the scenario at `file`, or the built-in default when there is none.
///
/// # Errors
/// The file's [`InputError`].
pub fn load_scenario(file: Option<&Path>) -> Result<Scenario, InputError> {
    match file {
        Some(path) => Scenario::load(path),
        None => default_scenario(),
    }
}

/// Applies the flags to the scenario.
///
/// # Errors
/// Bad flag values.
pub fn prepare(scenario: Scenario, overrides: &Overrides) -> Result<Scenario, CliError> {
    overrides.apply(scenario)
}

/// The delayed robot (0-based): the scenario's, or the analysis's choice where it leaves it
/// open.
///
/// # Errors
/// The analysis refuses the scenario.
pub fn delayed_robot(scenario: &Scenario) -> Result<usize, CliError> {
    match scenario.delayed_robot.fixed() {
        Some(r) => Ok(r),
        None => analyse(scenario).map(|a| a.delayed_robot()),
    }
}

/// The scenario's analysis, or why it is refused (the file, then the reason).
///
/// # Errors
/// [`CliError::Refused`].
pub fn analyse(scenario: &Scenario) -> Result<Analysis, CliError> {
    let analysis = Analysis::new(scenario);
    match analysis.refusal {
        Some(r) => Err(refused(
            scenario,
            &crate::report::text::refusal(scenario, &r),
        )),
        None => Ok(analysis),
    }
}

/// A refusal naming the scenario's file.
fn refused(scenario: &Scenario, reason: &str) -> CliError {
    let file = scenario.source.as_ref().map_or_else(
        || "the built-in scenario".to_string(),
        |p| p.display().to_string(),
    );
    CliError::Refused(format!("{file}: {reason}"))
}

/// Parses the process arguments and runs the command.
#[must_use]
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // `workcell exprot FILE` reads `exprot` as the file and FILE as a command; say
            // what was meant instead of clap's "subcommand cannot be used with [FILE]".
            let args: Vec<std::ffi::OsString> = std::env::args_os().skip(1).collect();
            if !matches!(
                e.kind(),
                clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion
            ) && let Some(word) = first_word(&args)
                && let Err(mistyped) = not_a_command(Path::new(&word))
            {
                let message = crate::input::error::escape_text(&mistyped.to_string());
                let _ = writeln!(std::io::stderr(), "error: {message}");
                return ExitCode::from(mistyped.exit_code());
            }
            e.exit();
        }
    };
    match run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(CliError::Output(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            // One line, whatever the message quotes (a flag value, a path).
            let message = crate::input::error::escape_text(&e.to_string());
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Runs one parsed command line; returns the exit status (0, or the verdict's for `plan` and
/// `check`: see [`report::Verdict`]).
///
/// # Errors
/// Bad input, bad flags, or failed output.
pub fn run(cli: Cli) -> Result<u8, CliError> {
    if let Some(command) = &cli.command {
        args::check_flag_limits(command)?;
    }
    crate::input::model::urdf::set_cli_package_paths(cli.package_paths.clone());
    // Standard output is locked only to write a command's output: the app's signal handler
    // (`crate::tui::run`) writes to it to restore the terminal.
    let mut code = 0;
    let text = match cli.command {
        None => {
            if let Some(file) = &cli.file {
                not_a_command(file)?;
            }
            return open_terminal(cli.file.as_deref(), cli.marker, cli.color).map(|()| 0);
        }
        Some(Command::Run {
            file,
            marker,
            color,
        }) => {
            return open_terminal(file.as_deref(), marker, color).map(|()| 0);
        }
        Some(Command::Render {
            file,
            sample,
            delay,
            size,
            view,
            marker,
            wireframe,
            volumes,
            help_overlay,
            show,
            ansi,
            color,
            overrides,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            let options = render::RenderOptions {
                sample,
                delay,
                size,
                view,
                marker,
                wireframe,
                volumes,
                help_overlay,
                show,
                ansi,
                color: crate::tui::palette::detect_from_env(color),
            };
            render::render(scenario, &options)?
        }
        Some(Command::Model {
            file,
            joints_deg,
            fit,
            json,
        }) => model_cmd::model(&file, joints_deg.as_deref(), fit.as_deref(), json)?,
        Some(Command::Plan {
            print_schema: true, ..
        }) => report::plan_schema(),
        Some(Command::Plan {
            file,
            overrides,
            verdict,
            json,
            print_schema: false,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            let analysis = analyse(&scenario)?;
            code = verdict_code(&analysis, verdict);
            report::plan(&analysis, json, verdict.certified)
        }
        Some(Command::Distances {
            file,
            delay,
            overrides,
            json,
            csv,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            if delay > scenario.max_delay {
                let _ = writeln!(
                    std::io::stderr(),
                    "note: --delay {delay} is beyond the scenario's max_delay {}, where the searches do not look",
                    scenario.max_delay
                );
            }
            let robot = delayed_robot(&scenario)?;
            let mut out = std::io::stdout().lock();
            report::distances(
                &scenario,
                robot,
                delay,
                report::Format::pick(json, csv),
                &mut out,
            )?;
            return Ok(0);
        }
        Some(Command::Sweep {
            file,
            from,
            to,
            step,
            margin_from,
            margin_to,
            margin_step,
            overrides,
            json,
            csv,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            let robot = delayed_robot(&scenario)?;
            match (margin_from, margin_to, margin_step) {
                (Some(m0), Some(m1), Some(dm)) => report::sweep_with_margin(
                    &scenario,
                    robot,
                    (from, to, step),
                    (m0, m1, dm),
                    report::Format::pick(json, true),
                )?,
                _ => report::sweep(
                    &scenario,
                    robot,
                    (from, to, step),
                    report::Format::pick(json, csv),
                )?,
            }
        }
        Some(Command::New { file }) => new_scenario(&file)?,
        Some(Command::Export {
            file,
            delay,
            holds,
            csv,
            toml,
            overrides,
        }) => {
            let scenario = prepare(load_scenario(Some(&file))?, &overrides)?;
            let analysis = analyse(&scenario)?;
            let how = if holds {
                export_cmd::How::Holds
            } else {
                export_cmd::How::Delay(delay.unwrap_or(0))
            };
            export_cmd::export(&analysis, &file, how, &csv, toml.as_deref())?
        }
        Some(Command::Check {
            file,
            verdict,
            json,
        }) => {
            let analysis = analyse(&load_scenario(file.as_deref())?)?;
            code = verdict_code(&analysis, verdict);
            report::check(&analysis, json, verdict.certified)
        }
        Some(Command::Map {
            file,
            robots,
            overrides,
            csv: _,
            json,
            pgm,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            let robot = delayed_robot(&scenario)?;
            let mut out = std::io::stdout().lock();
            map::map(
                &scenario,
                robot,
                robots.as_deref(),
                map::MapFormat::pick(json, pgm),
                &mut out,
            )?;
            return Ok(0);
        }
        Some(Command::Programme {
            file,
            delay,
            overrides,
            json,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            report::programme(&analyse(&scenario)?, delay, json)
        }
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(code)
}

/// The exit status of a verdict, unless `--exit-zero`.
fn verdict_code(analysis: &Analysis, flags: args::VerdictFlags) -> u8 {
    if flags.exit_zero {
        0
    } else {
        report::Verdict::of(analysis, flags.certified).exit_code()
    }
}

/// `workcell new FILE`: the template, written atomically, never over an existing file.
fn new_scenario(file: &Path) -> Result<String, CliError> {
    let shown = crate::input::error::show_path(file);
    let exists = || {
        CliError::Flag(format!(
            "{shown}: already exists; choose another name or edit it with `workcell {shown}`"
        ))
    };
    if std::fs::symlink_metadata(file).is_ok() {
        return Err(exists());
    }
    match crate::edit::save::write_new(file, crate::edit::template::TEMPLATE_TOML) {
        Ok(()) => {}
        Err(crate::edit::SaveError::Exists { .. }) => return Err(exists()),
        Err(e) => {
            return Err(CliError::Flag(format!(
                "{shown}: could not write the new scenario: {}; nothing was written",
                e.reason()
            )));
        }
    }
    Ok(format!(
        "wrote {shown} (a new scenario from the template); open it with `workcell {shown}`\n"
    ))
}

/// `workcell WORD` where WORD is no file and looks like a mistyped command, not a path: say so,
/// and list the commands, instead of "cannot read file".
fn not_a_command(file: &Path) -> Result<(), CliError> {
    let text = file.to_string_lossy();
    let word = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_alphanumeric() || c == '-' || c == '_');
    if !word || std::fs::symlink_metadata(file).is_ok() {
        return Ok(());
    }
    let names = command_names();
    if names.iter().any(|n| *n == text) || text == "help" {
        return Ok(());
    }
    let suggestion = suggest_command(&text, &names)
        .map(|c| format!("did you mean '{c}'? "))
        .unwrap_or_default();
    Err(CliError::Flag(format!(
        "'{}': no such command or file; {suggestion}the commands are {} (see `workcell --help`), or give a scenario file",
        crate::input::error::escape_text(&text),
        names.join(", ")
    )))
}

/// The commands' names, as `--help` lists them.
fn command_names() -> Vec<String> {
    let command = <Cli as clap::CommandFactory>::command();
    command
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .filter(|n| n != "help")
        .collect()
}

/// The first argument that is neither an option nor an option's value: where a command or a
/// file goes.
fn first_word(args: &[std::ffi::OsString]) -> Option<String> {
    // The options before a command that take a value as the next argument.
    const WITH_VALUE: [&str; 3] = ["--marker", "--color", "--package-path"];
    let mut skip = false;
    for a in args {
        let a = a.to_string_lossy();
        if skip {
            skip = false;
            continue;
        }
        if a == "--" {
            continue;
        }
        if a.starts_with('-') {
            skip = WITH_VALUE.contains(&a.as_ref());
            continue;
        }
        return Some(a.into_owned());
    }
    None
}

/// The command `word` most likely mistypes: the nearest by edit distance (a swap of two
/// neighbouring letters counts one edit, case is ignored), when at most 2 edits away and
/// nearer than the word is long.
#[must_use]
pub fn suggest_command<'a>(word: &str, commands: &'a [String]) -> Option<&'a str> {
    let word = word.to_lowercase();
    commands
        .iter()
        .map(|c| (edit_distance(&word, &c.to_lowercase()), c))
        .filter(|(d, _)| *d <= 2 && *d < word.chars().count())
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.as_str())
}

/// The optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
/// two neighbouring characters, one edit each.
#[must_use]
pub fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0_usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    if let Some(first) = d.first_mut() {
        for (j, cell) in first.iter_mut().enumerate() {
            *cell = j;
        }
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

/// Opens the terminal simulator. The file is loaded first, so a bad file never touches the terminal.
fn open_terminal(
    file: Option<&Path>,
    marker: crate::tui::MarkerKind,
    color: crate::tui::ColorChoice,
) -> Result<(), CliError> {
    let editor = match file {
        Some(path) => crate::edit::Editor::open(path)?,
        None => crate::edit::Editor::builtin()?,
    };
    let colors = crate::tui::palette::detect_from_env(color);
    crate::tui::run(editor, marker, colors).map_err(|e| CliError::Terminal(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mistyped_command_is_suggested_within_two_edits() {
        let names = command_names();
        assert_eq!(edit_distance("exprot", "export"), 1, "one swap");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "plan"), 4);
        assert_eq!(suggest_command("exprot", &names), Some("export"));
        assert_eq!(suggest_command("PLAM", &names), Some("plan"));
        assert_eq!(suggest_command("chek", &names), Some("check"));
        assert_eq!(suggest_command("rendr", &names), Some("render"));
        assert_eq!(suggest_command("frobnicate", &names), None);
        // Two letters are not "a mistyped map".
        assert_eq!(suggest_command("xy", &names), None);
    }

    #[test]
    fn the_first_word_skips_options_and_their_values() {
        let args = |v: &[&str]| -> Vec<std::ffi::OsString> { v.iter().map(Into::into).collect() };
        assert_eq!(
            first_word(&args(&["--color", "never", "exprot", "x.toml"])),
            Some("exprot".to_string())
        );
        assert_eq!(
            first_word(&args(&["--marker=dot", "plna"])),
            Some("plna".to_string())
        );
        assert_eq!(first_word(&args(&["--help"])), None);
    }
}
