//! Editing a scenario from the keyboard without ever losing the user's work.
//!
//! - [`field`]: every editable field of a scenario, its unit and its steps.
//! - [`editor`]: the [`Editor`]: a `toml_edit` document that keeps the user's comments and
//!   layout, validated after every change, with undo and redo.
//! - [`save`]: atomic writes (temporary file, then rename) and detection of changes on disk.
//! - [`template`]: the built-in template for new scenarios.
//!
//! Every change is made to the document and then validated by parsing it exactly as a file
//! would be; a change that does not validate is refused and the document is left as it was.

pub mod editor;
pub mod field;
pub mod save;
pub mod template;

pub use editor::{EditError, Editor};
pub use field::{Field, FieldId, FieldKind};
pub use save::{SaveError, write_atomically};
