//! `workcell run [FILE]` (and `workcell [FILE]`): the terminal simulator.

use std::path::{Path, PathBuf};

use crate::cli::error::CliError;
use crate::cli::shared::{Color, Marker};

/// `workcell run`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (default: the built-in scenario).
    pub file: Option<PathBuf>,
    /// Canvas marker, for fonts without braille.
    #[arg(long, value_enum, default_value_t = Marker::Braille)]
    pub marker: Marker,
    /// Colour: auto (none when NO_COLOR is set; the depth from COLORTERM and TERM), always, never.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    pub color: Color,
}

/// `workcell run`.
///
/// # Errors
/// A bad file, or the terminal failed.
pub fn run(args: &Args) -> Result<(), CliError> {
    open(args.file.as_deref(), args.marker, args.color)
}

/// Opens the terminal simulator. The file is loaded first, so a bad file never touches the terminal.
///
/// # Errors
/// A bad file, or the terminal failed.
pub fn open(file: Option<&Path>, marker: Marker, color: Color) -> Result<(), CliError> {
    let editor = match file {
        Some(path) => crate::edit::Editor::open(path)?,
        None => crate::edit::Editor::builtin()?,
    };
    let colors = crate::tui::palette::detect_from_env(color.into());
    crate::tui::run(editor, marker.into(), colors).map_err(|e| CliError::Terminal(e.to_string()))
}
