//! The command-line front end: argument parsing and the headless commands.
//!
//! - [`args`]: the top-level clap definitions: the global options and the commands.
//! - [`commands`]: one file per command, each with its clap `Args` and its `run`.
//! - [`shared`]: the argument groups the commands share, and the command line's own names for
//!   the app's choices (marker, colour, view).
//! - [`error`]: why a command failed, and its exit status.
//! - [`scenario`]: the scenario a command reads: loaded, overridden by flags, analysed.
//! - [`suggest`]: `workcell exprot FILE` answered with "did you mean 'export'?".
//!
//! The words every command prints are [`crate::report`]'s; the commands run the work.
//!
//! Exit status: 0 on success, 2 for bad input (file, key or flag), 1 when output fails;
//! `plan` and `check` also say their verdict: 0 collision-free as programmed, 3 it collides
//! and a delay (or the prioritized schedule) fixes it, 4 it collides and nothing works, 5 it
//! collides, no start delay works, but holds at via points do.

pub mod args;
pub mod commands;
pub mod error;
pub mod scenario;
pub mod shared;
pub mod suggest;

use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

use clap::Parser as _;

use crate::cli::args::{Cli, Command};
use crate::cli::error::CliError;
use crate::kernel::format::escape_text;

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
            ) && let Some(word) = suggest::first_word(&args)
                && let Err(mistyped) = suggest::not_a_command(Path::new(&word))
            {
                let message = escape_text(&mistyped.to_string());
                let _ = writeln!(std::io::stderr(), "error: {message}");
                return ExitCode::from(mistyped.exit_code());
            }
            if let Some(line) = flag_value_error(&e) {
                let _ = writeln!(std::io::stderr(), "error: {}", escape_text(&line));
                return ExitCode::from(2);
            }
            e.exit();
        }
    };
    match run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(CliError::Output(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            // One line, whatever the message quotes (a flag value, a path).
            let message = escape_text(&e.to_string());
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// A flag's value that its parser refused (`--delay 4294967296`), as one line in the form every
/// other flag error takes: `--delay '4294967296': must be ...`.
fn flag_value_error(e: &clap::Error) -> Option<String> {
    use clap::error::{ContextKind, ContextValue};
    if e.kind() != clap::error::ErrorKind::ValueValidation {
        return None;
    }
    let (Some(ContextValue::String(arg)), Some(ContextValue::String(value))) = (
        e.get(ContextKind::InvalidArg),
        e.get(ContextKind::InvalidValue),
    ) else {
        return None;
    };
    let flag = arg.split_once(' ').map_or(arg.as_str(), |(flag, _)| flag);
    let reason = std::error::Error::source(e).map(ToString::to_string)?;
    Some(format!("{flag} '{value}': {reason}"))
}

/// Runs one parsed command line; returns the exit status (0, or the verdict's for `plan` and
/// `check`: see [`crate::report::verdict::Verdict`]).
///
/// # Errors
/// Bad input, bad flags, or failed output.
pub fn run(cli: Cli) -> Result<u8, CliError> {
    use commands::{check, distances, export, map, model, new, plan, programme, render, sweep};
    crate::input::model::urdf::set_cli_package_paths(cli.package_paths.clone());
    // Standard output is locked only to write a command's output: the app's signal handler
    // (`crate::tui::run`) writes to it to restore the terminal.
    let text = match cli.command {
        None => {
            if let Some(file) = &cli.file {
                suggest::not_a_command(file)?;
            }
            return commands::run::open(cli.file.as_deref(), cli.marker, cli.color).map(|()| 0);
        }
        Some(Command::Run(args)) => return commands::run::run(&args).map(|()| 0),
        Some(Command::Distances(args)) => {
            return distances::run(&args, &mut std::io::stdout().lock()).map(|()| 0);
        }
        Some(Command::Map(args)) => {
            return map::run(&args, &mut std::io::stdout().lock()).map(|()| 0);
        }
        Some(Command::Plan(args)) => return print(plan::run(&args)?),
        Some(Command::Check(args)) => return print(check::run(&args)?),
        Some(Command::Render(args)) => render::run(&args)?,
        Some(Command::Model(args)) => model::run(&args)?,
        Some(Command::Bag(args)) => commands::bag::run(&args)?,
        Some(Command::Sweep(args)) => sweep::run(&args)?,
        Some(Command::New(args)) => new::run(&args)?,
        Some(Command::Export(args)) => export::run(&args)?,
        Some(Command::Programme(args)) => programme::run(&args)?,
    };
    print((text, 0))
}

/// Writes a command's text to standard output; returns its exit status.
fn print((text, code): (String, u8)) -> Result<u8, CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(code)
}
