//! Fixtures shared by the integration tests on worn wheels.

use std::path::Path;
use wheelwear::dynamics::scenario::Scenario;
use wheelwear::geometry::TableOptions;
use wheelwear::track::{Irregularity, IrregularityOptions, Track};
use wheelwear::vehicle::load_vehicle;

/// The crate root (for `vehicles/`, `tracks/`, `tests/data/`).
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The reference line at 1:20 (with its ERRI irregularities when asked) and the suspended
/// wheelset on the worn profiles `tests/data/{stem}_left.csv` / `_right.csv`.
pub fn worn_120_scenario(stem: &str, irregularities: bool) -> Scenario {
    let data = |side: &str| {
        root()
            .join(format!("tests/data/{stem}_{side}.csv"))
            .to_string_lossy()
            .into_owned()
    };
    let sets = vec![
        format!("wheelset.wheel_profile_left={}", data("left")),
        format!("wheelset.wheel_profile_right={}", data("right")),
    ];
    let model = load_vehicle(&root().join("vehicles/wheelset.toml"), &sets).unwrap();
    let text = std::fs::read_to_string(root().join("tracks/reference-line.toml"))
        .unwrap()
        .replace("rail_inclination = \"1:40\"", "rail_inclination = \"1:20\"");
    let track = Track::from_toml_str(&text, &root().join("tracks")).unwrap();
    let irr = irregularities.then(|| {
        Irregularity::from_csv(
            track.irregularity_path().unwrap(),
            &IrregularityOptions::default(),
        )
        .unwrap()
    });
    Scenario::new(model, track, irr, TableOptions::default()).unwrap()
}
