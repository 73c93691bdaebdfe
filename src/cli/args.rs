//! The command line's top level (clap): the global options and the commands, each command's
//! arguments being its own file's (`crate::cli::commands`).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::cli::commands::{
    bag, check, distances, export, map, model, new, plan, programme, render, run, sweep,
};
use crate::cli::shared::{Color, Marker};

/// Terminal simulator for robot arms sharing a work cell: collision checks and start-delay planning.
///
/// With no command, opens the simulator on FILE, or on the built-in default scenario
/// (the paper's simulation 1, literal reading).
#[derive(Debug, Parser)]
#[command(name = "workcell", version, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// Scenario file to open in the simulator (default: the built-in scenario).
    pub file: Option<PathBuf>,
    /// Canvas marker, for fonts without braille.
    #[arg(long, value_enum, default_value_t = Marker::Braille)]
    pub marker: Marker,
    /// Colour: auto (none when NO_COLOR is set; the depth from COLORTERM and TERM), always, never.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    pub color: Color,
    /// A folder searched for URDF `package://NAME/...` files as DIR/NAME/... (repeatable; after
    /// a file's own `package_paths`).
    #[arg(long = "package-path", value_name = "DIR", global = true)]
    pub package_paths: Vec<PathBuf>,
    /// The command; none opens the simulator.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands; each one's arguments and work are in its file under [`crate::cli::commands`].
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the terminal simulator on a scenario.
    Run(run::Args),
    /// Write a new scenario from the built-in template (refuses to overwrite a file).
    New(new::Args),
    /// Print a robot model's chain and, at one pose, every link's frame and every volume.
    Model(model::Args),
    /// List a ROS 2 bag's topics, types, message counts, time span and joint names (a rosbag2
    /// folder, a .mcap or a .db3 file).
    Bag(bag::Args),
    /// Print one frame of the simulator as text (screenshots for docs, checks in scripts).
    Render(render::Args),
    /// Check for collisions and search for the smallest start delay (blind, heuristic, exact).
    ///
    /// Exit status: 0 collision-free as programmed, 3 it collides and a delay (or schedule)
    /// fixes it, 4 it collides and nothing up to max_delay works (nor do holds at via points),
    /// 5 it collides, no start delay works, but holds at via points past the start do (never
    /// with --certified), 2 bad input, 1 the output failed.
    Plan(plan::Args),
    /// Per global sample: the clearance, and every pair's distance and threshold.
    Distances(distances::Args),
    /// Delay against the distance between the two bases (the paper's Fig. 4.3).
    Sweep(sweep::Args),
    /// Validate a scenario, print its warnings and whether it collides.
    ///
    /// Exit status as `plan`: 0 collision-free, 3 a delay (or schedule) fixes it, 4 nothing
    /// works, 5 only holds at via points past the start fix it (never with --certified), 2 bad
    /// input, 1 the output failed.
    Check(check::Args),
    /// The collision map of two robots: the clearance of every (sample of A, sample of B) cell.
    Map(map::Args),
    /// Write what a controller needs: one CSV per robot (every global sample of the retimed
    /// plan), one ROS 2 JointTrajectory YAML per robot, one MCAP of every robot's joint
    /// states and, with --toml, the retimed scenario as programmes (refuses to overwrite
    /// files).
    ///
    /// The retiming is one of two modes: --delay D or --holds. At least one of --csv,
    /// --joint-trajectory and --mcap says what to write.
    Export(export::Args),
    /// Print the rewritten schedule with the start delay applied (the paper's Table 4).
    Programme(programme::Args),
}
