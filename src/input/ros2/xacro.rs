//! `.urdf.xacro` models expanded in process, by the `xacro-rs` crate: properties, macros with
//! default and block parameters, `xacro:include`, `xacro:if`/`unless`, `${}` expressions with
//! math, `$(arg)`, `load_yaml` (with ROS's `!degrees`/`!radians` tags) and `$(find pkg)`.
//!
//! `$(find NAME)` is resolved here, not through ROS: as `DIR/NAME` for the first `DIR` of the
//! model's `package_paths` that holds it, exactly as `package://NAME/...` meshes are found.
//! Errors name the xacro file, the line (the first line that names the macro or property the
//! crate's message quotes: the crate itself tracks no lines) and the crate's words.

use std::collections::BTreeMap;
use std::error::Error as StdError;
use std::path::{Path, PathBuf};

use xacro_rs::XacroProcessor;
use xacro_rs::extensions::ExtensionHandler;

use super::Ros2Error;

/// `$(find NAME)` as `DIR/NAME` in the first package path holding it.
struct FindInPackagePaths {
    package_paths: Vec<PathBuf>,
}

impl ExtensionHandler for FindInPackagePaths {
    fn resolve(&self, command: &str, args_raw: &str) -> Result<Option<String>, Box<dyn StdError>> {
        if command != "find" {
            return Ok(None);
        }
        let name = args_raw.trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(format!("$(find {args_raw}): one package name expected").into());
        }
        for dir in &self.package_paths {
            let candidate = dir.join(name);
            if candidate.is_dir() {
                return Ok(Some(candidate.to_string_lossy().into_owned()));
            }
        }
        let searched: Vec<String> = self
            .package_paths
            .iter()
            .map(|p| format!("'{}'", p.display()))
            .collect();
        Err(format!(
            "$(find {name}): no folder '{name}' in the package_paths [{}]",
            searched.join(", ")
        )
        .into())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// Expands a xacro file to URDF text.
///
/// # Errors
/// Anything the expander refuses: the error names the file (the included one, where the
/// crate says which), a line where the name it quotes appears, and the crate's message.
pub fn expand_xacro(
    file: &Path,
    args: &BTreeMap<String, String>,
    package_paths: &[PathBuf],
) -> Result<String, Ros2Error> {
    // The top file's `<xacro:arg>` defaults count from the start, as in ROS's xacro, so that
    // `<robot name="$(arg name)">` may come before the argument's declaration (as in the UR
    // description); given arguments win.
    let mut all: std::collections::HashMap<String, String> = std::fs::read_to_string(file)
        .map(|text| declared_defaults(&text))
        .unwrap_or_default()
        .into_iter()
        .collect();
    all.extend(args.iter().map(|(k, v)| (k.clone(), v.clone())));
    let processor = XacroProcessor::builder()
        .with_args(all)
        .clear_extensions()
        .with_extension(Box::new(FindInPackagePaths {
            package_paths: package_paths.to_vec(),
        }))
        .with_ros_yaml_units()
        .build();
    processor.run(file).map_err(|e| located(file, &e))
}

/// `<xacro:arg name="N" default="V"/>` declarations whose default is plain text (no
/// substitution in it).
fn declared_defaults(text: &str) -> Vec<(String, String)> {
    let attr = |element: &str, key: &str| -> Option<String> {
        let at = element.find(&format!(" {key}="))? + key.len() + 2;
        let rest = element.get(at..)?;
        let quote = rest.chars().next()?;
        let rest = rest.get(1..)?;
        let end = rest.find(quote)?;
        Some(rest.get(..end)?.to_owned())
    };
    text.match_indices("<xacro:arg ")
        .filter_map(|(i, _)| {
            let element = text.get(i..)?;
            let element = element.get(..element.find('>')?)?;
            let name = attr(element, "name")?;
            let default = attr(element, "default")?;
            (!default.contains("$(") && !default.contains("${")).then_some((name, default))
        })
        .collect()
}

/// The error with the innermost file it names and the line of the first name it quotes.
fn located(top: &Path, e: &xacro_rs::XacroError) -> Ros2Error {
    let (inner, file) = match e {
        xacro_rs::XacroError::WithContext { source, context } => (
            source.to_string(),
            context
                .include_stack
                .last()
                .cloned()
                .or_else(|| context.file.clone())
                .unwrap_or_else(|| top.to_path_buf()),
        ),
        other => (other.to_string(), top.to_path_buf()),
    };
    // The crate's message may run over several lines (a reason after a blank line): one line.
    let mut message = inner
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    if let xacro_rs::XacroError::WithContext { context, .. } = e
        && let Some(m) = context.macro_stack.last()
    {
        message = format!("in macro '{m}': {message}");
    }
    let line = quoted_names(&inner)
        .iter()
        .find_map(|name| line_naming(&file, name));
    let message = match line {
        Some(l) => format!("line {l}: {message}"),
        None => message,
    };
    Ros2Error::file(&file, message)
}

/// The names in single quotes in a message.
fn quoted_names(message: &str) -> Vec<String> {
    message
        .split('\'')
        .skip(1)
        .step_by(2)
        .filter(|s| !s.is_empty() && s.len() < 200)
        .map(str::to_owned)
        .collect()
}

/// The first line of `file` that names `name` as a whole word.
fn line_naming(file: &Path, name: &str) -> Option<usize> {
    let text = std::fs::read_to_string(file).ok()?;
    let word = |c: char| c.is_alphanumeric() || c == '_';
    text.lines()
        .position(|l| {
            l.match_indices(name).any(|(i, _)| {
                let before = l.get(..i).and_then(|s| s.chars().next_back());
                let after = l.get(i + name.len()..).and_then(|s| s.chars().next());
                !before.is_some_and(word) && !after.is_some_and(word)
            })
        })
        .map(|i| i + 1)
}
