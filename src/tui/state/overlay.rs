//! What lies over the screen: at most one overlay at a time, with its own state. Typing a
//! value and answering a question are modes of the form ([`crate::tui::state::Mode`]); the
//! help and the message log are overlays: any key they do not take closes them.

/// The overlay open over the screen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Overlay {
    /// The key help, with its scroll and search.
    Help(HelpOverlay),
    /// The message log.
    Log {
        /// The first row shown; None follows the newest message.
        scroll: Option<usize>,
    },
}

/// The help overlay's state.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct HelpOverlay {
    /// The first row shown.
    pub scroll: usize,
    /// The search text.
    pub query: String,
    /// Typing the search.
    pub typing: bool,
}
