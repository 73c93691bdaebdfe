//! The app's colours: one per robot, and the collision red.

use ratatui::style::Color;

/// Colour of robot `i`.
#[must_use]
pub fn robot_color(i: usize) -> Color {
    const PALETTE: [Color; 6] = [
        Color::Cyan,
        Color::Yellow,
        Color::Magenta,
        Color::Green,
        Color::LightBlue,
        Color::LightRed,
    ];
    PALETTE[i % PALETTE.len()]
}

/// The warning colour for collisions.
pub const COLLISION_COLOR: Color = Color::Red;
