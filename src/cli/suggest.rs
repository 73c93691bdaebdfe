//! `workcell WORD` where WORD is neither a file nor a command: the nearest command, by edit
//! distance, instead of "cannot read file" or clap's "subcommand cannot be used with [FILE]".

use std::path::Path;

use crate::cli::args::Cli;
use crate::cli::error::CliError;
use crate::kernel::format::escape_text;

/// `workcell WORD` where WORD is no file and looks like a mistyped command, not a path: say so,
/// and list the commands, instead of "cannot read file".
///
/// # Errors
/// [`CliError::Flag`] naming the nearest command, when WORD is one's misspelling.
pub fn not_a_command(file: &Path) -> Result<(), CliError> {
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
        escape_text(&text),
        names.join(", ")
    )))
}

/// The commands' names, as `--help` lists them.
#[must_use]
pub fn command_names() -> Vec<String> {
    let command = <Cli as clap::CommandFactory>::command();
    command
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .filter(|n| n != "help")
        .collect()
}

/// The first argument that is neither an option nor an option's value: where a command or a
/// file goes.
#[must_use]
pub fn first_word(args: &[std::ffi::OsString]) -> Option<String> {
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
