//! A rendered frame as text: plain symbols, or with ANSI colours.

use std::fmt::Write as _;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier};
use ratatui::widgets::Widget;

use crate::tui::state::App;

/// A frame as the event loop makes it: the terminal's size given to the app, the frame's
/// results made ([`App::prepare`]), then the frame drawn into a fresh buffer.
#[must_use]
pub fn render_frame(app: &mut App, width: u16, height: u16) -> Buffer {
    app.update(crate::tui::action::Action::Resize(width, height));
    app.prepare();
    render_buffer(app, width, height)
}

/// Draws the app as it is into a fresh buffer of `width` × `height` cells (the results it
/// shows are those made for its own size: see [`render_frame`]).
#[must_use]
pub fn render_buffer(app: &App, width: u16, height: u16) -> Buffer {
    let area = Rect::new(0, 0, width, height);
    let mut buf = Buffer::empty(area);
    app.render(area, &mut buf);
    buf
}

/// The buffer's symbols, one line per row, trailing spaces trimmed.
#[must_use]
pub fn buffer_to_text(buf: &Buffer) -> String {
    let mut out = String::new();
    let area = buf.area;
    for y in area.top()..area.bottom() {
        let mut line = String::new();
        for x in area.left()..area.right() {
            if let Some(cell) = buf.cell((x, y)) {
                line.push_str(cell.symbol());
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

fn sgr_color(c: Color, foreground: bool) -> Option<String> {
    let base = if foreground { 30 } else { 40 };
    let code = match c {
        Color::Reset => return None,
        Color::Black => base,
        Color::Red => base + 1,
        Color::Green => base + 2,
        Color::Yellow => base + 3,
        Color::Blue => base + 4,
        Color::Magenta => base + 5,
        Color::Cyan => base + 6,
        Color::Gray => base + 7,
        Color::DarkGray => base + 60,
        Color::LightRed => base + 61,
        Color::LightGreen => base + 62,
        Color::LightYellow => base + 63,
        Color::LightBlue => base + 64,
        Color::LightMagenta => base + 65,
        Color::LightCyan => base + 66,
        Color::White => base + 67,
        Color::Indexed(i) => return Some(format!("{};5;{i}", base + 8)),
        Color::Rgb(r, g, b) => return Some(format!("{};2;{r};{g};{b}", base + 8)),
    };
    Some(code.to_string())
}

/// The buffer with ANSI SGR colour codes, reset at the end of every line.
#[must_use]
pub fn buffer_to_ansi(buf: &Buffer) -> String {
    let mut out = String::new();
    let area = buf.area;
    for y in area.top()..area.bottom() {
        let mut current = String::new();
        for x in area.left()..area.right() {
            let Some(cell) = buf.cell((x, y)) else {
                continue;
            };
            let mut codes = Vec::new();
            codes.extend(sgr_color(cell.fg, true));
            codes.extend(sgr_color(cell.bg, false));
            for (modifier, code) in [
                (Modifier::BOLD, "1"),
                (Modifier::DIM, "2"),
                (Modifier::UNDERLINED, "4"),
                (Modifier::REVERSED, "7"),
            ] {
                if cell.modifier.contains(modifier) {
                    codes.push(code.to_string());
                }
            }
            let sgr = codes.join(";");
            if sgr != current {
                let _ = write!(out, "\x1b[0m");
                if !sgr.is_empty() {
                    let _ = write!(out, "\x1b[{sgr}m");
                }
                current = sgr;
            }
            out.push_str(cell.symbol());
        }
        out.push_str("\x1b[0m\n");
    }
    out
}

/// The buffer's symbols with its styles, for snapshots that must see a change of colour or
/// emphasis: each row of symbols is followed by a row of one letter per cell naming its style
/// (`.` the default style), and a legend at the end says what each letter is, in the order
/// the letters first appear. Deterministic: the same buffer gives the same text.
#[must_use]
pub fn buffer_to_styled(buf: &Buffer) -> String {
    const LETTERS: &str = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    let mut legend: Vec<String> = Vec::new();
    let mut out = String::new();
    let area = buf.area;
    for y in area.top()..area.bottom() {
        let mut symbols = String::new();
        let mut styles = String::new();
        for x in area.left()..area.right() {
            let Some(cell) = buf.cell((x, y)) else {
                continue;
            };
            symbols.push_str(cell.symbol());
            let style = style_name(cell.fg, cell.bg, cell.modifier);
            let letter = if style.is_empty() {
                '.'
            } else {
                let k = legend.iter().position(|s| *s == style).unwrap_or_else(|| {
                    legend.push(style);
                    legend.len() - 1
                });
                LETTERS.chars().nth(k).unwrap_or('?')
            };
            // One letter per column a symbol takes (a wide symbol's second cell is blank).
            styles.push(letter);
        }
        out.push_str(symbols.trim_end());
        out.push('\n');
        out.push_str(styles.trim_end_matches('.'));
        out.push('\n');
    }
    out.push_str("styles:\n");
    for (k, s) in legend.iter().enumerate() {
        let _ = writeln!(out, "  {}: {s}", LETTERS.chars().nth(k).unwrap_or('?'));
    }
    out
}

/// A cell's style in words: `fg Red bg Rgb(1, 2, 3) bold reversed`; empty for the default.
fn style_name(fg: Color, bg: Color, modifier: Modifier) -> String {
    let mut parts = Vec::new();
    if fg != Color::Reset {
        parts.push(format!("fg {fg:?}"));
    }
    if bg != Color::Reset {
        parts.push(format!("bg {bg:?}"));
    }
    for (m, name) in [
        (Modifier::BOLD, "bold"),
        (Modifier::DIM, "dim"),
        (Modifier::ITALIC, "italic"),
        (Modifier::UNDERLINED, "underlined"),
        (Modifier::REVERSED, "reversed"),
    ] {
        if modifier.contains(m) {
            parts.push(name.to_string());
        }
    }
    parts.join(" ")
}
