//! `wheelwear geometry`: wheel–rail contact geometry table, equivalent parameters and EN 15302
//! equivalent conicity for one or more rail inclinations. `--contact rigid` (default): the rigid
//! table (SPEC §2, both wheels touching, no load). `--contact elastic`: the quasi-static elastic
//! multi-point contact of `geometry_elastic` (SPEC §6, every interpenetrating gap minimum a Hertz
//! patch, the wheelset's height and roll solved for `--wheel-load-n` per wheel) on the same Y grid.

use super::geometry_elastic::{ElasticCase, elastic_figure};
use anyhow::Context;
use clap::Args;
use serde_json::json;
use std::path::{Path, PathBuf};
use wheelwear::geometry::{
    ContactSolution, EquivalentParams, GeometryTable, RailPair, Side, TableOptions,
    WheelsetProfiles,
};
use wheelwear::output::{write_csv, write_json};
use wheelwear::profile::{Profile, ProfileKind, parse_inclination};
use wheelwear::report::{Figure, Panel, Series, Style, save};

/// Arguments of `wheelwear geometry`.
#[derive(Debug, Args)]
pub struct GeometryArgs {
    /// Wheel profile: `s1002` or a file (`.csv` `y_mm,z_mm`, `.prw`, two-column text), e.g. a
    /// worn profile written by a later stage. Used for both wheels unless --wheel-right is given.
    #[arg(long, default_value = "s1002")]
    pub wheel: String,
    /// Right wheel profile file (same frame convention as the left; mirrored when placed).
    #[arg(long)]
    pub wheel_right: Option<String>,
    /// Rail profile: `uic60` or a file (right-hand-side rail, gauge face at negative y).
    #[arg(long, default_value = "uic60")]
    pub rail: String,
    /// Rail inclination(s), e.g. `1:40`, or `1:20,1:40` for an overlay (the first one also
    /// writes the unsuffixed files).
    #[arg(long, default_value = "1:40")]
    pub inclination: String,
    /// Track gauge (mm) between the gauge faces 14 mm below the rail tops.
    #[arg(long, default_value_t = 1435.0)]
    pub gauge_mm: f64,
    /// Flange-back distance (mm).
    #[arg(long, default_value_t = 1360.0)]
    pub flange_back_mm: f64,
    /// Nominal wheel radius at the measuring circle (m).
    #[arg(long, default_value_t = 0.46)]
    pub wheel_radius_m: f64,
    /// Half-range of the lateral displacement table (mm).
    #[arg(long, default_value_t = 15.0)]
    pub y_max_mm: f64,
    /// Table step (mm).
    #[arg(long, default_value_t = 0.1)]
    pub step_mm: f64,
    /// Contact model: `rigid` (the rigid geometry table) or `elastic` (every interpenetrating gap
    /// minimum a Hertz patch; height and roll solved for --wheel-load-n per wheel).
    #[arg(long, value_enum, default_value_t = ContactKind::Rigid)]
    pub contact: ContactKind,
    /// Vertical load per wheel (N) of the elastic contact (`--contact elastic` only): 50 kN, a
    /// 10 t wheel of a 20 t axle. The Manchester benchmark uses 10000.
    #[arg(long, default_value_t = 50e3)]
    pub wheel_load_n: f64,
    /// Wheelset yaw per mm of Y (mrad/mm), e.g. 2.4 for the Manchester benchmark. Accepted and
    /// neglected (a warning says so): neither table has a yaw dimension.
    #[arg(long, default_value_t = 0.0)]
    pub yaw_mrad_per_mm: f64,
    /// Output directory.
    #[arg(long, default_value = "reports/out/geometry")]
    pub out: PathBuf,
}

/// Contact model of `wheelwear geometry`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ContactKind {
    /// Rigid contact geometry table (SPEC §2).
    Rigid,
    /// Quasi-static elastic multi-point contact (SPEC §6).
    Elastic,
}

/// Amplitudes of the conicity table (mm): 1 … 10 in 0.5 mm steps.
fn amplitudes_mm(y_max_mm: f64) -> Vec<f64> {
    (2..=20)
        .map(|k| k as f64 * 0.5)
        .filter(|&a| a < y_max_mm)
        .collect()
}

/// File suffix of an inclination angle: `1-40`, or `none` for a vertical rail.
fn suffix(angle_rad: f64) -> String {
    if angle_rad == 0.0 {
        "none".into()
    } else {
        format!("1-{}", (1.0 / angle_rad.tan()).round())
    }
}

pub(super) struct Case {
    pub(super) label: String,
    suffix: String,
    pub(super) table: GeometryTable,
    amplitudes_mm: Vec<f64>,
    conicity: Vec<f64>,
    /// The elastic solution on the table's Y grid (`--contact elastic`).
    pub(super) elastic: Option<ElasticCase>,
}

/// Checks the elastic flags: a finite load > 0 and a finite yaw rate (one line naming the flag).
fn check_flags(a: &GeometryArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.wheel_load_n.is_finite() && a.wheel_load_n > 0.0,
        "--wheel-load-n must be a finite load > 0 N (got {:?})",
        a.wheel_load_n
    );
    anyhow::ensure!(
        a.yaw_mrad_per_mm.is_finite(),
        "--yaw-mrad-per-mm must be finite (got {:?})",
        a.yaw_mrad_per_mm
    );
    if a.yaw_mrad_per_mm != 0.0 {
        eprintln!(
            "warning: --yaw-mrad-per-mm {:?} is neglected: the contact tables are over Y and roll \
             only (no yaw dimension), so positions and loads are those of the unyawed wheelset",
            a.yaw_mrad_per_mm
        );
    }
    Ok(())
}

pub fn run(a: GeometryArgs) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    check_flags(&a)?;
    let left = Profile::builtin_or_file(&a.wheel, ProfileKind::Wheel)?;
    let right = match &a.wheel_right {
        Some(f) => Profile::builtin_or_file(f, ProfileKind::Wheel)?,
        None => left.clone(),
    };
    let wheels = WheelsetProfiles::new(left, right, a.flange_back_mm * 1e-3, a.wheel_radius_m)?;
    let rail = Profile::builtin_or_file(&a.rail, ProfileKind::Rail)?;
    let opts = TableOptions {
        y_max_m: a.y_max_mm * 1e-3,
        step_m: a.step_mm * 1e-3,
        ..TableOptions::default()
    };
    let mut cases = Vec::new();
    for inc in a.inclination.split(',') {
        let angle = parse_inclination(inc)?;
        let rails = RailPair::new(rail.clone(), rail.clone(), angle, a.gauge_mm * 1e-3)?;
        let table = GeometryTable::build(&wheels, &rails, &opts)
            .with_context(|| format!("building the geometry table for inclination {inc}"))?;
        let elastic = match a.contact {
            ContactKind::Rigid => None,
            ContactKind::Elastic => Some(
                ElasticCase::solve(&table, &wheels, &rails, &opts, a.wheel_load_n)
                    .with_context(|| format!("elastic contact for inclination {inc}"))?,
            ),
        };
        let amps = amplitudes_mm(a.y_max_mm);
        let am: Vec<f64> = amps.iter().map(|v| v * 1e-3).collect();
        let conicity = match &elastic {
            None => table.try_conicity(&am, Default::default()),
            Some(e) => e.conicity(&am, opts.y_max_m),
        }
        .with_context(|| format!("equivalent conicity for inclination {inc}"))?;
        cases.push(Case {
            label: inc.trim().to_string(),
            suffix: suffix(angle),
            table,
            amplitudes_mm: amps,
            conicity,
            elastic,
        });
    }
    let multi = cases.len() > 1;
    for (i, c) in cases.iter().enumerate() {
        if i == 0 {
            write_case(&a.out, "", c)?;
        }
        if multi {
            write_case(&a.out, &format!("_{}", c.suffix), c)?;
        }
    }
    figures(&a.out, &cases)?;
    if a.contact == ContactKind::Elastic {
        elastic_figure(&a.out, &cases)?;
    }
    let summaries: Vec<_> = cases.iter().map(case_summary).collect();
    let mut summary = summaries[0].clone();
    summary["wheel_left"] = json!(wheels.left.name());
    summary["wheel_right"] = json!(wheels.right.name());
    summary["rail"] = json!(rail.name());
    summary["gauge_mm"] = json!(a.gauge_mm);
    summary["flange_back_mm"] = json!(a.flange_back_mm);
    summary["wheel_radius_m"] = json!(a.wheel_radius_m);
    if a.contact == ContactKind::Elastic {
        summary["contact"] = json!("elastic");
        summary["wheel_load_n"] = json!(a.wheel_load_n);
    }
    if a.contact == ContactKind::Elastic || a.yaw_mrad_per_mm != 0.0 {
        summary["yaw_mrad_per_mm"] = json!(a.yaw_mrad_per_mm);
        summary["yaw_neglected"] = json!(true);
    }
    if multi {
        summary["cases"] = json!(summaries);
    }
    summary["wall_s"] = json!(start.elapsed().as_secs_f64());
    write_json(&a.out.join("summary.json"), &summary)?;
    for c in &cases {
        let (l, r) = match &c.elastic {
            None => c.table.flange_contact_y_m(),
            Some(e) => e.flange_contact_y_m(),
        };
        println!(
            "{}{}: conicity(3 mm) = {:.4}, flange contact at Y = {} / {} mm",
            c.label,
            c.elastic.as_ref().map_or(String::new(), |e| format!(
                " (elastic, {} kN per wheel)",
                e.wheel_load_n * 1e-3
            )),
            conicity_at(c, 3.0).unwrap_or(f64::NAN),
            l.map_or("none".into(), |v| format!("{:.2}", v * 1e3)),
            r.map_or("none".into(), |v| format!("{:.2}", v * 1e3)),
        );
    }
    println!("wrote {}", a.out.display());
    Ok(())
}

fn conicity_at(c: &Case, a_mm: f64) -> Option<f64> {
    c.amplitudes_mm
        .iter()
        .position(|&v| (v - a_mm).abs() < 1e-9)
        .map(|i| c.conicity[i])
}

fn case_summary(c: &Case) -> serde_json::Value {
    if let Some(e) = &c.elastic {
        let mut s = e.summary();
        s["inclination"] = json!(c.label);
        s["conicity_3mm"] = json!(conicity_at(c, 3.0));
        s["rigid"] = rigid_summary(c);
        return s;
    }
    rigid_summary(c)
}

fn rigid_summary(c: &Case) -> serde_json::Value {
    let (l, r) = c.table.flange_contact_y_m();
    let eq = c.table.equivalent();
    json!({
        "inclination": c.label,
        "conicity_3mm": match c.elastic {
            None => conicity_at(c, 3.0),
            Some(_) => c.table.try_conicity(&[3e-3], Default::default()).ok().map(|v| v[0]),
        },
        "flange_contact_y_mm": { "left": l.map(|v| v * 1e3), "right": r.map(|v| v * 1e3) },
        "b0_mm": eq.first().map(|e| e.b0_m * 1e3),
        "rows": c.table.solved_rows().len(),
        "max_iterations": c.table.solved_rows().iter().map(|r| r.iterations).max(),
        "jumps": c.table.jumps().iter().map(|j| json!({
            "side": j.side, "y_from_mm": j.y_from_m * 1e3, "y_to_mm": j.y_to_m * 1e3,
            "y_wheel_from_mm": j.y_wheel_m.0 * 1e3, "y_wheel_to_mm": j.y_wheel_m.1 * 1e3,
        })).collect::<Vec<_>>(),
        "two_point_intervals": c.table.two_point_intervals().iter().map(|t| json!({
            "side": t.side, "y_start_mm": t.y_start_m * 1e3, "y_end_mm": t.y_end_m * 1e3,
        })).collect::<Vec<_>>(),
    })
}

pub(super) const HEADER: [&str; 37] = [
    "y_mm",
    "z_mm",
    "roll_rad",
    "r_left_mm",
    "r_right_mm",
    "dr_mm",
    "delta_left_rad",
    "delta_right_rad",
    "y_wheel_left_mm",
    "y_wheel_right_mm",
    "y_rail_left_mm",
    "y_rail_right_mm",
    "points_left",
    "points_right",
    "y_track_left_mm",
    "y_track_right_mm",
    "rho_wheel_left_mm",
    "rho_rail_left_mm",
    "rho_wheel_right_mm",
    "rho_rail_right_mm",
    "dr_over_2y",
    "delta0_rad",
    "epsilon",
    "sigma",
    "iterations",
    "y_wheel2_left_mm",
    "y_rail2_left_mm",
    "r2_left_mm",
    "delta2_left_rad",
    "gap2_left_mm",
    "y_wheel2_right_mm",
    "y_rail2_right_mm",
    "r2_right_mm",
    "delta2_right_rad",
    "gap2_right_mm",
    "rho_wheel2_left_mm",
    "rho_wheel2_right_mm",
];

/// The `HEADER` cells of one row: the main point (`points[0]`), the second point and the
/// equivalent parameters.
pub(super) fn base_row(r: &ContactSolution, e: &EquivalentParams) -> Vec<f64> {
    let (l, rr) = (r.left.main(), r.right.main());
    let mut v = vec![
        r.y_m * 1e3,
        r.z_m * 1e3,
        r.roll_rad,
        l.rolling_radius_m * 1e3,
        rr.rolling_radius_m * 1e3,
        e.dr_m * 1e3,
        l.contact_angle_rad,
        rr.contact_angle_rad,
        l.y_wheel_m * 1e3,
        rr.y_wheel_m * 1e3,
        l.y_rail_m * 1e3,
        rr.y_rail_m * 1e3,
        r.left.n_points as f64,
        r.right.n_points as f64,
        l.y_track_m * 1e3,
        rr.y_track_m * 1e3,
        l.wheel_transverse_radius_m * 1e3,
        l.rail_transverse_radius_m * 1e3,
        rr.wheel_transverse_radius_m * 1e3,
        rr.rail_transverse_radius_m * 1e3,
        e.dr_over_2y,
        e.delta0_rad,
        e.epsilon,
        e.sigma,
        r.iterations as f64,
    ];
    for side in [Side::Left, Side::Right] {
        match r.wheel(side).second() {
            Some(p) => v.extend([
                p.y_wheel_m * 1e3,
                p.y_rail_m * 1e3,
                p.rolling_radius_m * 1e3,
                p.contact_angle_rad,
                p.gap_m * 1e3,
            ]),
            None => v.extend([f64::NAN; 5]),
        }
    }
    for side in [Side::Left, Side::Right] {
        v.push(
            r.wheel(side)
                .second()
                .map_or(f64::NAN, |p| p.wheel_transverse_radius_m * 1e3),
        );
    }
    v
}

fn write_case(dir: &Path, sfx: &str, c: &Case) -> anyhow::Result<()> {
    let path = dir.join(format!("geometry{sfx}.csv"));
    match &c.elastic {
        None => {
            let eq = c.table.equivalent();
            let rows = c
                .table
                .solved_rows()
                .iter()
                .zip(&eq)
                .map(|(r, e)| base_row(r, e));
            write_csv(&path, &HEADER, rows)?;
        }
        Some(e) => e.write_csv(&path)?,
    }
    write_csv(
        &dir.join(format!("conicity{sfx}.csv")),
        &["amplitude_mm", "conicity"],
        c.amplitudes_mm
            .iter()
            .zip(&c.conicity)
            .map(|(a, k)| vec![*a, *k]),
    )?;
    Ok(())
}

/// The equivalent parameters the figures show: the elastic ones when solved, else the rigid.
fn case_equivalent(c: &Case) -> Vec<EquivalentParams> {
    match &c.elastic {
        Some(e) => e.equivalent.clone(),
        None => c.table.equivalent(),
    }
}

/// Rigid contact-point map (in elastic mode too: `patches` shows the elastic patches).
fn figures(dir: &Path, cases: &[Case]) -> anyhow::Result<()> {
    let y_axis = "wheelset lateral displacement Y (mm, positive left)";
    let series =
        |f: &dyn Fn(&wheelwear::geometry::EquivalentParams) -> f64, c: &Case, label: &str| {
            Series::line(
                label,
                case_equivalent(c)
                    .iter()
                    .map(|e| (e.y_m * 1e3, f(e)))
                    .collect(),
            )
        };
    let mut dr = Panel::new(y_axis, "rolling-radius difference Δr = r_L − r_R (mm)");
    let mut dd = Panel::new(y_axis, "contact-angle difference δ_L − δ_R (rad)");
    let mut d0 = Panel::new(y_axis, "mean contact angle δ0 (rad)");
    let mut con = Panel::new("amplitude ŷ (mm)", "equivalent conicity tan γe (EN 15302)");
    for (i, c) in cases.iter().enumerate() {
        let lab = format!("inclination {}", c.label);
        dr = dr.with(series(&|e| e.dr_m * 1e3, c, &lab).colored(i));
        dd = dd.with(series(&|e| e.delta_diff_rad, c, &lab).colored(i));
        d0 = d0.with(series(&|e| e.delta0_rad, c, &lab).colored(i));
        con = con.with(
            Series::line(
                &lab,
                c.amplitudes_mm
                    .iter()
                    .zip(&c.conicity)
                    .filter(|(_, k)| k.is_finite())
                    .map(|(a, k)| (*a, *k))
                    .collect(),
            )
            .colored(i),
        );
    }
    save(&Figure::new("Rolling-radius difference", dr), dir, "dr")?;
    save(
        &Figure::new("Contact angles", dd).stacked(d0),
        dir,
        "contact_angle",
    )?;
    save(&Figure::new("Equivalent conicity", con), dir, "conicity")?;
    // Contact-point map: the main and second points, as points (the positions jump).
    let mut wheel = Panel::new(
        y_axis,
        "contact position on the wheel y_w (mm, profile frame)",
    );
    let mut rail = Panel::new(
        y_axis,
        "contact position on the rail y_r (mm, profile frame)",
    );
    for (i, c) in cases.iter().enumerate() {
        for (j, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let pts = |f: &dyn Fn(&wheelwear::geometry::ContactPoint) -> f64| {
                c.table
                    .solved_rows()
                    .iter()
                    .flat_map(|r| {
                        let w = r.wheel(side);
                        w.points[..w.n_points as usize]
                            .iter()
                            .map(|p| (r.y_m * 1e3, f(p) * 1e3))
                            .collect::<Vec<_>>()
                    })
                    .collect::<Vec<_>>()
            };
            let lab = format!("{side} wheel, {}", c.label);
            let color = 2 * i + j;
            wheel = wheel.with(
                Series::points(&lab, pts(&|p| p.y_wheel_m))
                    .styled(Style::Points)
                    .colored(color),
            );
            rail = rail.with(
                Series::points(&lab, pts(&|p| p.y_rail_m))
                    .styled(Style::Points)
                    .colored(color),
            );
        }
    }
    save(
        &Figure::new("Contact-point map", wheel).stacked(rail),
        dir,
        "contact_map",
    )?;
    Ok(())
}
