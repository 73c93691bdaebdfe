//! The side panes by name, the message log's length, and what a drag moves.

/// The message log keeps this many messages.
pub const LOG_LIMIT: usize = 500;

/// One of the side panes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PaneId {
    /// The verdict at a glance: now, the answer, the worst pair.
    Summary,
    /// The searches and the schedule.
    Search,
    /// Joint angles.
    Joints,
    /// Volume-pair distances now, with the margin.
    Distances,
    /// Warnings about the heuristic and the joint ranges.
    Warnings,
}

impl PaneId {
    /// How many panes there are.
    pub const COUNT: usize = 5;
    /// Every pane, top to bottom.
    pub const ALL: [Self; Self::COUNT] = [
        Self::Summary,
        Self::Search,
        Self::Joints,
        Self::Distances,
        Self::Warnings,
    ];

    /// Index into per-pane arrays.
    #[must_use]
    pub fn index(self) -> usize {
        match self {
            Self::Summary => 0,
            Self::Search => 1,
            Self::Joints => 2,
            Self::Distances => 3,
            Self::Warnings => 4,
        }
    }

    /// Name for display.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Summary => "summary",
            Self::Search => "search",
            Self::Joints => "joint angles",
            Self::Distances => "distances",
            Self::Warnings => "warnings",
        }
    }
}

/// What a left-button drag moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drag {
    /// The camera, from this cell.
    Orbit(u16, u16),
    /// The time cursor along the timeline.
    Seek,
}
