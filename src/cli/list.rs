//! `wheelwear list`: the built-in vehicles, tracks, irregularity records and studies, by kind,
//! with one line each (the names `--vehicle`, `--track`, `--irregularities` and `study` take).

use clap::Args;
use wheelwear::builtin::{Kind, of_kind};

/// Arguments of `wheelwear list` (none).
#[derive(Debug, Args)]
pub struct ListArgs {}

pub fn run(_: ListArgs) -> anyhow::Result<()> {
    for kind in Kind::ALL {
        let heading = match kind {
            Kind::Vehicle => "vehicles (--vehicle NAME)",
            Kind::Track => "tracks (--track NAME, wheelwear track NAME)",
            Kind::Irregularity => "irregularity records (--irregularities NAME)",
            Kind::Study => "studies (wheelwear study NAME)",
            Kind::Table => "reference tables (a study's [report] seed_table)",
            Kind::Service => "service profiles (wheelwear life)",
        };
        println!("{heading}:");
        for b in of_kind(kind) {
            println!("  {:<26} {} [{}]", b.name, b.description, b.file);
        }
    }
    println!("A file of the same name in the working directory is read instead of the built-in.");
    Ok(())
}
