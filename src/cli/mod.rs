//! Command-line definitions (clap derive), one file per subcommand.

mod contact;
mod errors;
mod geometry;
mod geometry_elastic;
mod irregularity;
mod life;
mod list;
mod number;
mod profile;
mod scenario_args;
mod simulate;
mod simulate_curving;
mod stability;
mod stability_bifurcation;
mod study;
mod track;
mod wear;
mod wear_flags;
mod wear_law;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// wheelwear — railway wheel profile wear prediction (dynamics + contact + T-gamma wear).
///
/// Units: files use mm for profile coordinates and irregularities, m for distances, m/s for
/// speeds; every flag says its unit in its name or help.
#[derive(Debug, Parser)]
#[command(name = "wheelwear", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Export a wheel or rail profile (built-in s1002 / uic60, or a file) as CSV, figure and summary.
    Profile(profile::ProfileArgs),
    /// Solve one wheel–rail contact patch: Hertz ellipse, creep forces (FASTSIM, linear, Polach),
    /// element map of pressure, traction and slip, with figures.
    Contact(contact::ContactArgs),
    /// Tabulate a track layout (TOML): curvature, cant and plan position with figures and summary.
    Track(track::TrackArgs),
    /// Synthesize track irregularities from a PSD, or show a measured-format file with its spectra.
    Irregularity(irregularity::IrregularityArgs),
    /// Run the vehicle dynamics over a track (suspended wheelset or Y25 wagon): time history of
    /// wheelset motion, creepages, wheel loads and contact positions, with figures.
    Simulate(Box<simulate::SimulateArgs>),
    /// Critical (hunting) speed on straight track: linear eigenvalue analysis and nonlinear
    /// limit-cycle search.
    Stability(Box<stability::StabilityArgs>),
    /// Rigid wheel–rail contact geometry: table over Y, equivalent parameters, EN 15302 conicity.
    Geometry(geometry::GeometryArgs),
    /// Tabulate and plot a wear law (T-gamma, USFD, Archard): rate versus Tγ/A.
    WearLaw(wear_law::WearLawArgs),
    /// Long-distance wheel wear (SPEC §7): closed loop or statistical methods, checkpoints,
    /// --resume; wear depth, worn profiles, evolution of conicity and gauge with distance.
    Wear(Box<wear::WearArgs>),
    /// Run a what-if study (a TOML plan of wear runs) in parallel, sharded and resumable, and
    /// write its report (index.html, index.md, figures, tables). Without FILE: the built-in
    /// default study (reports/quick.toml). `study merge DIR...` joins the shards of a study.
    Study(Box<study::StudyArgs>),
    /// Wheel life on a network: a service profile's mix of cases run as one closed loop to the
    /// first reprofiling limit, as an ensemble of members (irregularity realisations, friction,
    /// wheel radii, parameters), sharded and resumable; median and P10–P90 life, fan charts.
    /// Without FILE: the built-in profile `network`. `life merge DIR...` joins shards.
    Life(Box<life::LifeArgs>),
    /// Regenerate a study's report from its stored results (no recomputation).
    Report(study::ReportArgs),
    /// List the built-in vehicles, tracks, irregularity records and studies (usable by name).
    List(list::ListArgs),
}

/// Parses the command line, runs the command, reports errors on stderr with a non-zero exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return errors::usage(&e),
    };
    // FASTSIM's creep table is kept between runs (dynamics::creep_table_cache; results are
    // bitwise those of a cold table). WHEELWEAR_CACHE_DIR=off disables it.
    use wheelwear::wheel_rail::creep_table_cache as cache;
    cache::set_cache_dir(cache::default_cache_dir());
    let result = run_command(cli.command);
    if let Err(e) = cache::persist_shared() {
        eprintln!("warning: the creep-table cache was not saved: {e}");
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", errors::one_line(&e));
            ExitCode::FAILURE
        }
    }
}

/// Runs one parsed command.
fn run_command(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Profile(a) => profile::run(a),
        Command::Contact(a) => contact::run(a),
        Command::Track(a) => track::run(a),
        Command::Irregularity(a) => irregularity::run(a),
        Command::Simulate(a) => simulate::run(*a),
        Command::Stability(a) => stability::run(*a),
        Command::Geometry(a) => geometry::run(a),
        Command::WearLaw(a) => wear_law::run(a),
        Command::Wear(a) => wear::run(*a),
        Command::Study(a) => study::run(*a),
        Command::Life(a) => life::run(*a),
        Command::Report(a) => study::report(a),
        Command::List(a) => list::run(a),
    }
}

/// Runs a command given as words (`["geometry", "--out", …]`), as the study's setup stage does.
pub(crate) fn run_words(words: &[&str]) -> anyhow::Result<()> {
    let cli = Cli::try_parse_from(std::iter::once("wheelwear").chain(words.iter().copied()))?;
    run_command(cli.command)
}
