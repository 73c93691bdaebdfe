//! The command-line front end: argument parsing and the headless commands.
//!
//! - [`args`]: the clap definitions.
//! - [`report`]: text and JSON for `plan`, `distances`, `sweep`, `check` and `programme`.
//! - [`render`]: `workcell render`, one frame as text.
//! - [`map`]: `workcell map`, the collision map of two robots as CSV, JSON or PGM.
//!
//! Exit status: 0 on success, 2 for bad input (file, key or flag), 1 when output fails.

pub mod args;
pub mod map;
pub mod render;
pub mod report;

use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

use clap::Parser as _;

use crate::error::InputError;
use crate::scenario::Scenario;
use crate::scenario::builtin::default_scenario;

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
}

impl CliError {
    /// The process exit code for this error.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) | Self::Flag(_) => 2,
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

/// Applies the flags, then lets the planner pick the waiting robot where the file leaves it open.
///
/// # Errors
/// Bad flag values.
pub fn prepare(scenario: Scenario, overrides: &Overrides) -> Result<Scenario, CliError> {
    let mut scenario = overrides.apply(scenario)?;
    if scenario.choose_waiting_robot {
        let tracks = crate::collision::Tracks::new(&scenario);
        crate::wait::choose_waiting_robot(&mut scenario, &tracks);
    }
    Ok(scenario)
}

/// Parses the process arguments and runs the command.
#[must_use]
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Output(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            // One line, whatever the message quotes (a flag value, a path).
            let message = crate::error::escape_text(&e.to_string());
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Runs one parsed command line.
///
/// # Errors
/// Bad input, bad flags, or failed output.
pub fn run(cli: Cli) -> Result<(), CliError> {
    if let Some(command) = &cli.command {
        args::check_flag_limits(command)?;
    }
    // Standard output is locked only to write a command's output: the app's signal handler
    // (`crate::tui::run`) writes to it to restore the terminal.
    let text = match cli.command {
        None => {
            if let Some(file) = &cli.file {
                not_a_command(file)?;
            }
            return open_terminal(cli.file.as_deref(), cli.marker);
        }
        Some(Command::Run { file, marker }) => return open_terminal(file.as_deref(), marker),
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
            };
            render::render(scenario, &options)
        }
        Some(Command::Plan {
            file,
            overrides,
            json,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            report::plan(&scenario, json)
        }
        Some(Command::Distances {
            file,
            delay,
            overrides,
            json,
            csv,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            report::distances(&scenario, delay, report::Format::pick(json, csv))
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
            match (margin_from, margin_to, margin_step) {
                (Some(m0), Some(m1), Some(dm)) => report::sweep_with_margin(
                    &scenario,
                    (from, to, step),
                    (m0, m1, dm),
                    report::Format::pick(json, true),
                )?,
                _ => report::sweep(&scenario, from, to, step, report::Format::pick(json, csv))?,
            }
        }
        Some(Command::New { file }) => new_scenario(&file)?,
        Some(Command::Check { file, json }) => {
            report::check(&load_scenario(file.as_deref())?, json)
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
            let bytes = map::map(
                &scenario,
                robots.as_deref(),
                map::MapFormat::pick(json, pgm),
            )?;
            let mut out = std::io::stdout().lock();
            out.write_all(&bytes)?;
            out.flush()?;
            return Ok(());
        }
        Some(Command::Programme {
            file,
            delay,
            overrides,
            json,
        }) => {
            let scenario = prepare(load_scenario(file.as_deref())?, &overrides)?;
            report::programme(&scenario, delay, json)
        }
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// `workcell new FILE`: the template, written atomically, never over an existing file.
fn new_scenario(file: &Path) -> Result<String, CliError> {
    let shown = crate::error::show_path(file);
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
    let command = <Cli as clap::CommandFactory>::command();
    let names: Vec<&str> = command
        .get_subcommands()
        .map(clap::Command::get_name)
        .filter(|n| *n != "help")
        .collect();
    Err(CliError::Flag(format!(
        "'{}': no such command or file; the commands are {} (see `workcell --help`), or give a scenario file",
        crate::error::escape_text(&text),
        names.join(", ")
    )))
}

/// Opens the terminal simulator. The file is loaded first, so a bad file never touches the terminal.
fn open_terminal(file: Option<&Path>, marker: crate::tui::MarkerKind) -> Result<(), CliError> {
    let editor = match file {
        Some(path) => crate::edit::Editor::open(path)?,
        None => crate::edit::Editor::builtin()?,
    };
    crate::tui::run(editor, marker).map_err(|e| CliError::Terminal(e.to_string()))
}
