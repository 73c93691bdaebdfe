//! `workcell new FILE`: a new scenario from the built-in template.

use std::path::PathBuf;

use crate::cli::error::CliError;
use crate::input::error::show_path;

/// `workcell new`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Where to write it.
    pub file: PathBuf,
}

/// `workcell new FILE`: the template, written atomically, never over an existing file.
///
/// # Errors
/// The file exists, or cannot be written.
pub fn run(args: &Args) -> Result<String, CliError> {
    let file = args.file.as_path();
    let shown = show_path(file);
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
