//! `workcell render`: one frame of the simulator as text.

use crate::cli::error::CliError;
use crate::cli::scenario::load;
use crate::cli::shared::{Color, Marker, Overrides, ScenarioFile, Show, delay_samples};
use crate::draw::projection::ViewPreset;
use crate::input::limits::{MAX_DELAY, SAMPLES};
use crate::input::scenario::Scenario;
use crate::tui::still::{RenderOptions, app_for};
use crate::tui::view::text_render::{buffer_to_ansi, buffer_to_text, render_frame};

/// `workcell render`'s arguments.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioFile,
    /// Global sample to show.
    #[arg(long, default_value_t = 0)]
    pub sample: usize,
    /// Apply this start delay to the delayed robot (default: none, the plan as programmed).
    #[arg(long, value_parser = delay_samples)]
    pub delay: Option<usize>,
    /// Frame size, COLUMNSxROWS.
    #[arg(long, default_value = "120x40", value_parser = parse_size)]
    pub size: (u16, u16),
    /// Camera preset: front, side, top, phi30, phi60 (default: the 3/4 view).
    #[arg(long, value_parser = parse_view)]
    pub view: Option<ViewPreset>,
    /// Canvas marker.
    #[arg(long, value_enum, default_value_t = Marker::Braille)]
    pub marker: Marker,
    /// Plain wireframe instead of hidden-line removal.
    #[arg(long)]
    pub wireframe: bool,
    /// Outline every collision volume.
    #[arg(long)]
    pub volumes: bool,
    /// Show the help overlay.
    #[arg(long)]
    pub help_overlay: bool,
    /// What the main area shows: the 3-D scene, or the sweep chart.
    #[arg(long, value_enum, default_value_t = Show::Scene)]
    pub show: Show,
    /// Keep colours, as ANSI escape codes.
    #[arg(long)]
    pub ansi: bool,
    /// Colour for --ansi and the glyphs: auto (none when NO_COLOR is set; the depth from
    /// COLORTERM and TERM), always, never.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    pub color: Color,
    #[command(flatten)]
    pub overrides: Overrides,
}

impl Args {
    /// The frame the flags ask for, in the app's terms.
    #[must_use]
    pub fn options(&self) -> RenderOptions {
        RenderOptions {
            sample: self.sample,
            delay: self.delay,
            size: self.size,
            view: self.view,
            marker: self.marker.into(),
            wireframe: self.wireframe,
            volumes: self.volumes,
            help_overlay: self.help_overlay,
            show: self.show.into(),
            ansi: self.ansi,
            color: crate::tui::palette::detect_from_env(self.color.into()),
        }
    }
}

/// Parses `120x40`.
///
/// # Errors
/// Anything but two whole numbers from 1 to 1000 joined by `x`.
pub fn parse_size(text: &str) -> Result<(u16, u16), String> {
    let bad = || format!("'{text}': expected COLUMNSxROWS, e.g. 120x40, each from 1 to 1000");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u16 = w.trim().parse().map_err(|_| bad())?;
    let h: u16 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=1000).contains(&w) || !(1..=1000).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

/// Parses a view preset name.
///
/// # Errors
/// An unknown name; the message lists the known ones.
pub fn parse_view(text: &str) -> Result<ViewPreset, String> {
    ViewPreset::from_name(text).ok_or_else(|| {
        let names: Vec<&str> = ViewPreset::ALL.iter().map(|v| v.name()).collect();
        format!("'{text}': unknown view; use one of {}", names.join(", "))
    })
}

/// `workcell render`: the frame as text.
///
/// # Errors
/// A flag out of range, a bad file, a size below the app's smallest, a sample past the plan's
/// last, or a scenario the analysis refuses.
pub fn run(args: &Args) -> Result<String, CliError> {
    let horizon = SAMPLES.max_usize() + MAX_DELAY.max_usize();
    if args.sample > horizon {
        return Err(CliError::Flag(format!(
            "--sample '{}': must be a global sample from 0 to {horizon}",
            args.sample
        )));
    }
    let scenario = load(&args.scenario, &args.overrides)?;
    render(scenario, &args.options())
}

/// The frame as text.
///
/// # Errors
/// A size below the app's smallest, a sample past the plan's last, or a scenario the
/// analysis refuses.
pub fn render(scenario: Scenario, o: &RenderOptions) -> Result<String, CliError> {
    let (min_w, min_h) = crate::tui::layout::screen::MIN_SIZE;
    if o.size.0 < min_w || o.size.1 < min_h {
        return Err(CliError::Flag(format!(
            "--size {}x{}: the app needs at least {min_w}x{min_h}",
            o.size.0, o.size.1
        )));
    }
    let name = scenario.name.clone();
    let mut app = app_for(scenario, o);
    if let Some(a) = app.analysis()
        && let Some(r) = &a.refusal
    {
        return Err(CliError::Refused(format!(
            "{name}: {}",
            crate::report::text::refusal(a.scenario(), r)
        )));
    }
    let last = app.horizon();
    if o.sample > last {
        return Err(CliError::Flag(format!(
            "--sample {}: the plan's last global sample is {last}",
            o.sample
        )));
    }
    let buf = render_frame(&mut app, o.size.0, o.size.1);
    Ok(if o.ansi {
        buffer_to_ansi(&buf)
    } else {
        buffer_to_text(&buf)
    })
}
