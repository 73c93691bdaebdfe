//! The app's colours: one per robot, the collision red, the heat map's ramp, and the colour
//! depth the terminal gets.
//!
//! Everything is drawn in full colour first; [`adapt`] then brings the finished buffer down to
//! what the terminal can show: 24-bit, the xterm 256-colour palette, the 16 ANSI colours, or
//! no colour at all ([`ColorMode::Mono`], for `NO_COLOR`). Where colour carries meaning the
//! drawing code also asks [`ColorMode::glyphs`] and says it with glyphs and words instead.

use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};

/// How many colours the terminal shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColorMode {
    /// 24-bit colour (`COLORTERM=truecolor`).
    #[default]
    TrueColor,
    /// The xterm 256-colour palette.
    Ansi256,
    /// The 16 ANSI colours.
    Ansi16,
    /// No colour (`NO_COLOR`, `--color never`): meaning in glyphs and words.
    Mono,
}

impl ColorMode {
    /// Every mode, richest first.
    pub const ALL: [Self; 4] = [Self::TrueColor, Self::Ansi256, Self::Ansi16, Self::Mono];

    /// Whether meaning must be carried by glyphs (no colour at all).
    #[must_use]
    pub fn glyphs(self) -> bool {
        self == Self::Mono
    }

    /// Whether the heat map has few colours and is drawn as quantised levels.
    #[must_use]
    pub fn few_colors(self) -> bool {
        matches!(self, Self::Ansi16 | Self::Mono)
    }

    /// Name for display.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::TrueColor => "24-bit colour",
            Self::Ansi256 => "256 colours",
            Self::Ansi16 => "16 colours",
            Self::Mono => "no colour",
        }
    }
}

/// `--color`: whether to use colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColorChoice {
    /// Colour unless `NO_COLOR` is set or `TERM=dumb`; the depth from `COLORTERM` and `TERM`.
    #[default]
    Auto,
    /// Colour even when `NO_COLOR` is set; the depth from `COLORTERM` and `TERM`.
    Always,
    /// No colour.
    Never,
}

/// The colour mode for a choice and an environment (`var` reads a variable).
#[must_use]
pub fn detect(choice: ColorChoice, var: impl Fn(&str) -> Option<String>) -> ColorMode {
    let term = var("TERM").unwrap_or_default();
    match choice {
        ColorChoice::Never => return ColorMode::Mono,
        ColorChoice::Auto => {
            if var("NO_COLOR").is_some_and(|v| !v.is_empty()) || term == "dumb" {
                return ColorMode::Mono;
            }
        }
        ColorChoice::Always => {}
    }
    let colorterm = var("COLORTERM").unwrap_or_default().to_ascii_lowercase();
    if colorterm == "truecolor" || colorterm == "24bit" || term.ends_with("-direct") {
        ColorMode::TrueColor
    } else if term.contains("256color") {
        ColorMode::Ansi256
    } else {
        ColorMode::Ansi16
    }
}

/// The colour mode from the process environment.
#[must_use]
pub fn detect_from_env(choice: ColorChoice) -> ColorMode {
    detect(choice, |name| std::env::var(name).ok())
}

/// The robots' colours, in order; every one is one of the 16 ANSI colours, so it survives any
/// depth, and none is the collision red.
pub const ROBOT_COLORS: [Color; 6] = [
    Color::Cyan,
    Color::Yellow,
    Color::Magenta,
    Color::Green,
    Color::LightBlue,
    Color::White,
];

/// Colour of robot `i`.
#[must_use]
pub fn robot_color(i: usize) -> Color {
    ROBOT_COLORS[i % ROBOT_COLORS.len()]
}

/// The warning colour for collisions.
pub const COLLISION_COLOR: Color = Color::Red;

/// The heat map's collision colour (24-bit).
pub const HEAT_COLLISION: Color = Color::Rgb(200, 30, 30);

/// How many levels the few-colour heat map has (collision not counted).
pub const HEAT_LEVELS: usize = 4;

/// The few-colour heat ramp, tight to roomy.
pub const HEAT_RAMP_16: [Color; HEAT_LEVELS] =
    [Color::DarkGray, Color::Blue, Color::Cyan, Color::LightCyan];

/// The glyph ramp for no colour, tight to roomy.
pub const HEAT_GLYPHS: [&str; 5] = [" ", "░", "▒", "▓", "█"];

/// The few-colour heat level of a clearance `c` out of `top` (0 = tight).
#[must_use]
pub fn heat_level(c: f64, top: f64) -> usize {
    let u = (c / top.max(1.0)).clamp(0.0, 1.0);
    // u in [0, 1] times a small count fits a usize.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let level = (u * crate::input::motion::to_f64(HEAT_LEVELS)).floor() as usize;
    level.min(HEAT_LEVELS - 1)
}

/// Heat colour in 24-bit: red for collision, then dark to bright teal with clearance.
#[must_use]
pub fn heat(c: f64, top: f64) -> Color {
    if c < 0.0 {
        return HEAT_COLLISION;
    }
    let u = (c / top.max(1.0)).clamp(0.0, 1.0);
    // Rounded to whole colour steps so the picture is stable to the last bit.
    let level = |lo: f64, hi: f64| -> u8 {
        let v = (lo + (hi - lo) * u).round().clamp(0.0, 255.0);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let v = v as u8;
        v
    };
    Color::Rgb(level(20.0, 120.0), level(40.0, 230.0), level(60.0, 200.0))
}

/// The 16 ANSI colours with xterm's default values, in index order.
const ANSI16: [(Color, (u8, u8, u8)); 16] = [
    (Color::Black, (0, 0, 0)),
    (Color::Red, (205, 0, 0)),
    (Color::Green, (0, 205, 0)),
    (Color::Yellow, (205, 205, 0)),
    (Color::Blue, (0, 0, 238)),
    (Color::Magenta, (205, 0, 205)),
    (Color::Cyan, (0, 205, 205)),
    (Color::Gray, (229, 229, 229)),
    (Color::DarkGray, (127, 127, 127)),
    (Color::LightRed, (255, 0, 0)),
    (Color::LightGreen, (0, 255, 0)),
    (Color::LightYellow, (255, 255, 0)),
    (Color::LightBlue, (92, 92, 255)),
    (Color::LightMagenta, (255, 0, 255)),
    (Color::LightCyan, (0, 255, 255)),
    (Color::White, (255, 255, 255)),
];

const CUBE: [u8; 6] = [0, 95, 135, 175, 215, 255];

fn distance2(a: (u8, u8, u8), b: (u8, u8, u8)) -> u32 {
    let d = |x: u8, y: u8| {
        let v = i32::from(x) - i32::from(y);
        v.unsigned_abs() * v.unsigned_abs()
    };
    d(a.0, b.0) + d(a.1, b.1) + d(a.2, b.2)
}

/// The RGB value of an xterm palette index.
fn indexed_rgb(i: u8) -> (u8, u8, u8) {
    match i {
        0..=15 => ANSI16[usize::from(i)].1,
        16..=231 => {
            let k = i - 16;
            (
                CUBE[usize::from(k / 36)],
                CUBE[usize::from((k / 6) % 6)],
                CUBE[usize::from(k % 6)],
            )
        }
        _ => {
            let v = 8 + 10 * (i - 232);
            (v, v, v)
        }
    }
}

/// The nearest xterm 256-colour index of an RGB colour (cube or grey ramp).
#[must_use]
pub fn to_256(r: u8, g: u8, b: u8) -> u8 {
    let nearest_level = |v: u8| -> u8 {
        (0..6_u8)
            .min_by_key(|&k| (i32::from(CUBE[usize::from(k)]) - i32::from(v)).unsigned_abs())
            .unwrap_or(0)
    };
    let (ri, gi, bi) = (nearest_level(r), nearest_level(g), nearest_level(b));
    let cube = 16 + 36 * ri + 6 * gi + bi;
    let grey_step = ((u16::from(r) + u16::from(g) + u16::from(b)) / 3).saturating_sub(3) / 10;
    let grey = 232 + u8::try_from(grey_step.min(23)).unwrap_or(23);
    if distance2((r, g, b), indexed_rgb(grey)) < distance2((r, g, b), indexed_rgb(cube)) {
        grey
    } else {
        cube
    }
}

/// The nearest of the 16 ANSI colours.
#[must_use]
pub fn to_16(rgb: (u8, u8, u8)) -> Color {
    ANSI16
        .iter()
        .min_by_key(|(_, v)| distance2(rgb, *v))
        .map_or(Color::White, |(c, _)| *c)
}

/// A colour as `mode` can show it (`None`: no colour).
#[must_use]
pub fn convert(c: Color, mode: ColorMode) -> Option<Color> {
    match (mode, c) {
        (ColorMode::Mono, Color::Reset) => Some(Color::Reset),
        (ColorMode::Mono, _) => None,
        (ColorMode::TrueColor, _) => Some(c),
        (ColorMode::Ansi256, Color::Rgb(r, g, b)) => Some(Color::Indexed(to_256(r, g, b))),
        (ColorMode::Ansi256, _) => Some(c),
        (ColorMode::Ansi16, Color::Rgb(r, g, b)) => Some(to_16((r, g, b))),
        (ColorMode::Ansi16, Color::Indexed(i)) => Some(to_16(indexed_rgb(i))),
        (ColorMode::Ansi16, _) => Some(c),
    }
}

/// Brings a drawn buffer down to what `mode` can show. Without colour, dim grey text becomes
/// the dim attribute and coloured backgrounds (badges) become reverse video.
pub fn adapt(buf: &mut Buffer, mode: ColorMode) {
    if mode == ColorMode::TrueColor {
        return;
    }
    for cell in &mut buf.content {
        if mode == ColorMode::Mono {
            if cell.fg == Color::DarkGray {
                cell.modifier.insert(Modifier::DIM);
            }
            if !matches!(cell.bg, Color::Reset | Color::Black) {
                cell.modifier.insert(Modifier::REVERSED);
            }
            cell.fg = Color::Reset;
            cell.bg = Color::Reset;
        } else {
            cell.fg = convert(cell.fg, mode).unwrap_or(Color::Reset);
            cell.bg = convert(cell.bg, mode).unwrap_or(Color::Reset);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detection_follows_no_color_colorterm_and_term() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| (*v).to_string())
            }
        };
        assert_eq!(
            detect(ColorChoice::Auto, env(&[("COLORTERM", "truecolor")])),
            ColorMode::TrueColor
        );
        assert_eq!(
            detect(ColorChoice::Auto, env(&[("TERM", "xterm-256color")])),
            ColorMode::Ansi256
        );
        assert_eq!(
            detect(ColorChoice::Auto, env(&[("TERM", "screen")])),
            ColorMode::Ansi16
        );
        let no_color = env(&[("NO_COLOR", "1"), ("COLORTERM", "truecolor")]);
        assert_eq!(detect(ColorChoice::Auto, no_color), ColorMode::Mono);
        assert_eq!(detect(ColorChoice::Always, no_color), ColorMode::TrueColor);
        assert_eq!(
            detect(ColorChoice::Never, env(&[("COLORTERM", "truecolor")])),
            ColorMode::Mono
        );
        assert_eq!(
            detect(ColorChoice::Auto, env(&[("TERM", "dumb")])),
            ColorMode::Mono
        );
    }

    #[test]
    fn the_256_palette_is_the_nearest_entry() {
        assert_eq!(to_256(0, 0, 0), 16);
        assert_eq!(to_256(255, 255, 255), 231);
        assert_eq!(to_256(200, 30, 30), 160);
        assert_eq!(to_16((200, 30, 30)), Color::Red);
    }
}
