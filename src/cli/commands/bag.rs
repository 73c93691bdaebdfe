//! `workcell bag FILE [--json]`: what a ROS 2 bag holds, so that a scenario can name it.

use std::path::PathBuf;

use crate::cli::error::CliError;
use crate::input::error::InputError;
use crate::input::ros2::info::{summarize, to_text};

/// `workcell bag`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The bag: a rosbag2 folder, a .mcap or a .db3 file.
    pub file: PathBuf,
    /// JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The listing, as text or JSON.
///
/// # Errors
/// The bag cannot be read (exit 2, naming the file and what is wrong).
pub fn run(args: &Args) -> Result<String, CliError> {
    let summary = summarize(&args.file).map_err(|e| {
        CliError::Input(InputError::Syntax {
            file: e.file.clone(),
            location: None,
            message: e.detail(),
        })
    })?;
    if args.json {
        let mut text = serde_json::to_string_pretty(&summary)
            .map_err(|e| CliError::Flag(format!("cannot write JSON: {e}")))?;
        text.push('\n');
        Ok(text)
    } else {
        Ok(to_text(&summary))
    }
}
