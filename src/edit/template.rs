//! The template for new scenarios (`workcell new FILE`, and New in the app).

/// The text of `configs/template.toml`, embedded.
pub const TEMPLATE_TOML: &str = include_str!("../../configs/template.toml");
