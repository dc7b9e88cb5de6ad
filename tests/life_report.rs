//! The report of a wheel-life ensemble, on a hand-built ensemble of five members on two
//! wheelsets (wear depth growing linearly with distance at a different rate per member; three end
//! at a limit, one at the distance cap, one failed): `life.csv` holds a row per member with its
//! life and draws, the returned numbers are the type-7 quantiles of the lives, every figure
//! exists as PNG and SVG and every image of the page exists, the fan band is the type-7 spread of
//! the members present, an empty ensemble still writes a report that says so, and the page
//! renders in headless Chromium with no missing image (skipped, saying so, without Chromium).

mod cli_common;

use serde_json::json;
use std::path::Path;
use wheelwear::life::results::{
    CaseInfo, LifeResults, MemberDraws, MemberEnd, MemberResult, quantile,
};
use wheelwear::longterm::{EvolutionRow, WheelRow};
use wheelwear::report::life::{fan_grid, fan_stats, write_life_report};
use wheelwear::report::life_figures::{Pick, QUANTITIES, curve};

/// Lives of the members a limit ends (km).
const LIVES: [f64; 3] = [80_000.0, 120_000.0, 100_000.0];
/// Distance cap (km).
const CAP_KM: f64 = 150_000.0;

/// A wheel at wear depth `d` (mm): Sh grows, Sd and qR fall with it.
fn wheel(d: f64) -> WheelRow {
    WheelRow {
        step_max_depth_m: 0.0,
        max_depth_m: d * 1e-3,
        worn_area_m2: d * 2e-5,
        sh_mm: 28.0 + 1.6 * d,
        sd_mm: 32.5 - 1.2 * d,
        qr_mm: 10.8 - 0.6 * d,
    }
}

/// Rows every 10 000 km to `end_km` (and `end_km` itself), depth `rate` mm per km on 1L; 1R
/// wears 0.9 of that, wheelset 2 0.8 and 0.7; conicity unknown at the start.
fn evolution(end_km: f64, rate: f64) -> Vec<EvolutionRow> {
    let n = (end_km / 1e4).ceil() as usize;
    let d = (0..n).map(|k| k as f64 * 1e4).chain([end_km]);
    d.enumerate()
        .map(|(i, km)| {
            let x = rate * km;
            EvolutionRow {
                iteration: i as u64,
                distance_m: km * 1e3,
                multiplier: 1.0,
                wheels: vec![[wheel(x), wheel(0.9 * x)], [wheel(0.8 * x), wheel(0.7 * x)]],
                conicity_3mm: vec![(i > 0).then_some(0.05 + 0.02 * x), Some(0.05)],
                dynamics_fallback: None,
                // From the second update on: 0.1, 0.2, 0.3, … (the median is the middle one).
                wear_rate_change: (i > 1).then(|| 0.1 * (i - 1) as f64),
            }
        })
        .collect()
}

/// Member `k` ending `end`: wear depth 5.2 mm at a limit, 4 mm at the cap, 0.3 mm at failure.
fn member(k: usize, end: MemberEnd) -> MemberResult {
    let (end_km, depth) = match &end {
        MemberEnd::Limit { life_km, .. } => (*life_km, 5.2),
        MemberEnd::Cap { distance_km } => (*distance_km, 4.0),
        MemberEnd::Failed { distance_km, .. } | MemberEnd::Pending { distance_km } => {
            (*distance_km, 0.3)
        }
    };
    let mut parameters = vec![("primary_kx".to_string(), 1e6 + k as f64)];
    if k != 2 {
        parameters.push(("body_mass".to_string(), 2e4 + 100.0 * k as f64));
    }
    MemberResult {
        draws: MemberDraws {
            member: k,
            friction: Some(0.3 + 0.01 * k as f64),
            radius_offset_m: vec![[1e-4 * k as f64, -1e-4], [0.0, 2e-4]],
            parameters,
            irregularity_seeds: vec![Some(1000 + k as u64), None],
        },
        end,
        evolution: evolution(end_km, depth / end_km),
        case_mass_mg: vec![
            vec![[60.0, 60.0], [40.0, 40.0]],
            vec![[40.0, 40.0], [20.0, 20.0]],
        ],
        fallback_updates: k % 2,
        wall_s: 10.0 * k as f64,
    }
}

fn case(name: &str, share: f64) -> CaseInfo {
    CaseInfo {
        name: name.into(),
        share,
        track: format!("tracks/{name}.toml"),
        track_length_m: 1354.0,
        speed_mps: 25.0,
        vehicle: "vehicles/y25.toml".into(),
        irregularities: "psd:good".into(),
        friction: None,
    }
}

/// Five members: lives 80 000 (1L, depth), 120 000 (1R, Sh), 100 000 km (1L, depth), one at
/// the 150 000 km cap, one failed at 30 000 km; depth 5.2 mm at each limit member's life.
fn ensemble() -> LifeResults {
    let limit = |k: usize, wheel: &str, what: &str| {
        let (life_km, wheel, limit) = (LIVES[k], wheel.into(), what.into());
        member(
            k,
            MemberEnd::Limit {
                life_km,
                wheel,
                limit,
            },
        )
    };
    let error = "flange climb".to_string();
    LifeResults {
        name: "freight network".into(),
        cases: vec![case("mainline", 0.7), case("curves", 0.3)],
        wheels: ["1L", "1R", "2L", "2R"].map(String::from).to_vec(),
        members: vec![
            limit(0, "1L", "wear depth 5.20 mm > 5 mm"),
            limit(1, "1R", "Sh = 36.32 mm > 36 mm"),
            limit(2, "1L", "wear depth 5.20 mm > 5 mm"),
            member(
                3,
                MemberEnd::Cap {
                    distance_km: CAP_KM,
                },
            ),
            member(
                4,
                MemberEnd::Failed {
                    distance_km: 30_000.0,
                    error,
                },
            ),
        ],
        max_distance_km: CAP_KM,
    }
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (h, rows)
}

/// `life.csv`: one row per member with the columns in order, the lives of the three limit
/// members (empty for the censored), the draws (an undrawn parameter and an unsynthesized case's
/// seed left empty) and each wheel's depth and gauge at the member's last update.
#[test]
fn life_csv_has_a_row_per_member_with_its_life_and_draws() {
    let dir = tempfile::tempdir().unwrap();
    write_life_report(dir.path(), &ensemble()).unwrap();
    let (h, rows) = read_csv(&dir.path().join("life.csv"));
    let mut want: Vec<String> =
        "member,status,life_km,limit_wheel,limit,distance_km,friction,radius_offset_1L_mm,radius_offset_1R_mm,radius_offset_2L_mm,radius_offset_2R_mm,param_primary_kx,param_body_mass,seed_case1,seed_case2,updates,fallback_updates,wall_s"
            .split(',')
            .map(String::from)
            .collect();
    for w in ["1L", "1R", "2L", "2R"] {
        want.extend(["max_depth", "sd", "sh", "qr"].map(|q| format!("{q}_{w}_mm")));
    }
    want.push("wear_rate_change_median".into());
    assert_eq!(h, want);
    assert_eq!(rows.len(), 5);
    let col = |name: &str| h.iter().position(|x| x == name).unwrap();
    // Member 0 has 8 updates: changes 0.1 … 0.7 from the second, median (index 3 of 7) 0.4;
    // the member failed at 30 000 km has 3 updates: 0.1, 0.2 → the upper middle, 0.2.
    let median = |r: usize| {
        rows[r][col("wear_rate_change_median")]
            .parse::<f64>()
            .unwrap()
    };
    assert!((median(0) - 0.4).abs() < 1e-12, "{}", median(0));
    assert!((median(4) - 0.2).abs() < 1e-12, "{}", median(4));
    let status: Vec<&str> = rows.iter().map(|r| r[col("status")].as_str()).collect();
    assert_eq!(status, ["limit", "limit", "limit", "cap", "failed"]);
    for (k, life) in LIVES.iter().enumerate() {
        assert_eq!(rows[k][col("life_km")].parse::<f64>().unwrap(), *life);
    }
    assert!(rows[1][col("limit")].starts_with("Sh = 36.32"));
    // Rows every 10 000 km: 8 updates to 80 000 km, 3 to the failure at 30 000 km; member 2
    // drew no body mass, case 2's record is not synthesized.
    let cells = [
        (1, "limit_wheel", "1R"),
        (3, "life_km", ""),
        (4, "limit", ""),
        (3, "distance_km", "150000"),
        (2, "param_body_mass", ""),
        (2, "param_primary_kx", "1000002"),
        (4, "seed_case1", "1004"),
        (4, "seed_case2", ""),
        (0, "updates", "8"),
        (4, "updates", "3"),
    ];
    for (r, c, want) in cells {
        assert_eq!(rows[r][col(c)], want, "member {r}, {c}");
    }
    let num = |r: usize, c: &str| rows[r][col(c)].parse::<f64>().unwrap();
    assert!((num(3, "radius_offset_1L_mm") - 0.3).abs() < 1e-12);
    // Member 0 ends at depth 5.2 mm on 1L (Sh 28 + 1.6·5.2 = 36.32), 0.8·5.2 = 4.16 mm on 2L.
    assert!((num(0, "max_depth_1L_mm") - 5.2).abs() < 1e-9);
    assert!((num(0, "sh_1L_mm") - 36.32).abs() < 1e-9);
    assert!((num(0, "max_depth_2L_mm") - 4.16).abs() < 1e-9);
}

/// The returned numbers: lives 80 000, 100 000, 120 000 km sorted; type 7 over n = 3 puts
/// P10 at h = 0.1·(3−1) = 0.2 → 80 000 + 0.2·20 000 = 84 000, the median at h = 1 → 100 000,
/// P90 at h = 1.8 → 100 000 + 0.8·20 000 = 116 000. Two lives ended by wear depth (both 1L),
/// one by Sh (1R). Every member wore 200 mg in case 1 and 120 mg in case 2: shares 0.625, 0.375.
#[test]
fn life_spread_in_the_summary_is_the_type_7_quantiles_of_the_lives() {
    let dir = tempfile::tempdir().unwrap();
    let v = write_life_report(dir.path(), &ensemble()).unwrap();
    let l = &v["life_km"];
    let f = |x: &serde_json::Value| x.as_f64().unwrap();
    assert!((f(&l["p10"]) - 84_000.0).abs() < 1e-6, "{l}");
    assert!((f(&l["median"]) - 100_000.0).abs() < 1e-6);
    assert!((f(&l["p90"]) - 116_000.0).abs() < 1e-6);
    assert_eq!(l["n"], 3);
    let mut sorted = LIVES.to_vec();
    sorted.sort_by(f64::total_cmp);
    assert_eq!(f(&l["p10"]), quantile(&sorted, 0.1));
    assert_eq!(v["members"], 5);
    assert_eq!(v["limits"], json!({"wear depth": 2, "Sh": 1}));
    assert_eq!(v["wheels_ending_life"], json!({"1L": 2, "1R": 1}));
    assert_eq!(v["censored"], json!({"cap": 1, "pending": 0, "failed": 1}));
    assert!((f(&v["case_share_of_wear"]["mainline"]) - 0.625).abs() < 1e-12);
    assert!((f(&v["case_share_of_wear"]["curves"]) - 0.375).abs() < 1e-12);
    assert_eq!(f(&v["case_share_of_distance"]["curves"]), 0.3);
}

/// The `<img src>` targets of a page.
fn images(html: &str) -> Vec<String> {
    html.split("<img src=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .map(String::from)
        .collect()
}

/// Every figure is written as PNG (decoding, not blank) and SVG, the page shows each, every
/// `<img src>` of index.html and every image link of index.md points at an existing file.
#[test]
fn every_figure_exists_as_png_and_svg_and_every_image_of_the_page_exists() {
    let dir = tempfile::tempdir().unwrap();
    let v = write_life_report(dir.path(), &ensemble()).unwrap();
    let stems: Vec<&str> = "fan_max_depth fan_sd fan_sh fan_qr fan_conicity life case_shares"
        .split(' ')
        .collect();
    assert_eq!(v["figures"], json!(stems));
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    let md = std::fs::read_to_string(dir.path().join("index.md")).unwrap();
    for &stem in &stems {
        let png = dir.path().join(format!("figures/{stem}.png"));
        let svg = std::fs::read_to_string(dir.path().join(format!("figures/{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{stem}.svg");
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        let ink = buf[..info.buffer_size()]
            .chunks(3)
            .filter(|c| c != &[255, 255, 255])
            .count();
        assert!(ink > 2000, "{stem}.png: only {ink} non-white pixels");
        assert!(
            html.contains(&format!("<img src=\"figures/{stem}.png\"")),
            "{stem}"
        );
        assert!(md.contains(&format!("](figures/{stem}.png)")), "{stem}");
    }
    let imgs = images(&html);
    assert_eq!(imgs.len(), stems.len());
    for src in imgs {
        assert!(dir.path().join(&src).is_file(), "{src} missing");
    }
    assert!(!html.contains("://"), "an external resource");
    for text in ["freight network", "mainline", "flange climb"] {
        assert!(html.contains(text), "{text}");
    }
    let spread = "median 100000 km, P10–P90 84000–116000 km";
    assert!(md.contains(spread), "{md}");
}

/// At x = 5 the five curves y = a·x (a = 1…5, known at x = 0 and 10) are 5, 10, 15, 20, 25
/// (a sixth curve ends at x = 4 and is not present): type 7 over n = 5 puts P10 at h = 0.4 →
/// 5 + 0.4·5 = 7, the median at h = 2 → 15, P90 at h = 3.6 → 20 + 0.6·5 = 23. The grid runs from
/// 0 to the longest curve's end; past every curve's end there is no spread. On the ensemble, the
/// worst wheel's depth is 1L's (the most worn) and its fan starts at 0 with all five members.
#[test]
fn fan_band_holds_the_members_between_p10_and_p90() {
    let mut curves: Vec<Vec<(f64, f64)>> = (1..=5)
        .map(|a| vec![(0.0, 0.0), (10.0, 10.0 * a as f64)])
        .collect();
    curves.push(vec![(0.0, 0.0), (4.0, 100.0)]);
    let s = fan_stats(&curves, &[5.0, 11.0]);
    let at5 = s[0].unwrap();
    assert_eq!(at5.n, 5);
    assert!((at5.p10 - 7.0).abs() < 1e-12 && (at5.median - 15.0).abs() < 1e-12);
    assert!((at5.p90 - 23.0).abs() < 1e-12);
    assert!(at5.p10 >= 5.0 && at5.p90 <= 25.0, "within the members");
    assert_eq!(s[1], None);
    let grid = fan_grid(&curves, 201);
    assert_eq!((grid.len(), grid[0], grid[200]), (201, 0.0, 10.0));
    assert!(fan_grid(&[vec![(0.0, 1.0)]], 201).is_empty(), "no grid");

    let r = ensemble();
    let depth = &QUANTITIES[0];
    let (sd, m) = (&QUANTITIES[1], &r.members[0]);
    assert_eq!(
        curve(m, depth, Pick::Worst),
        curve(m, depth, Pick::Wheel(0, 0))
    );
    assert_eq!(curve(m, sd, Pick::Worst), curve(m, sd, Pick::Wheel(0, 0)));
    let curves: Vec<_> = r
        .members
        .iter()
        .map(|m| curve(m, depth, Pick::Worst))
        .collect();
    let grid = fan_grid(&curves, 201);
    assert_eq!(grid[200], CAP_KM);
    let s = fan_stats(&curves, &grid);
    assert_eq!(s[0].unwrap().n, 5);
    assert_eq!(s[200].unwrap().n, 1, "only the capped member");
}

/// No members, or members with only their initial state: the report still writes its files
/// and says there is nothing to show.
#[test]
fn an_empty_ensemble_still_writes_a_report_saying_so() {
    let dir = tempfile::tempdir().unwrap();
    let mut r = ensemble();
    r.members.clear();
    let v = write_life_report(dir.path(), &r).unwrap();
    assert!(v["life_km"].is_null() && v["members"] == 0);
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    assert!(html.contains("nothing to show"), "{html}");
    assert_eq!(read_csv(&dir.path().join("life.csv")).1.len(), 0);

    let mut r = ensemble();
    for m in &mut r.members {
        m.evolution.truncate(1);
        m.end = MemberEnd::Pending { distance_km: 0.0 };
    }
    r.cases.clear();
    let dir = tempfile::tempdir().unwrap();
    let v = write_life_report(dir.path(), &r).unwrap();
    assert_eq!(v["figures"], json!(["life"]));
    let md = std::fs::read_to_string(dir.path().join("index.md")).unwrap();
    assert!(md.contains("there are no fan charts to show"), "{md}");
    assert!(md.contains("no life to show"));
}

/// The page renders in headless Chromium and every image loads (the page's own load handler
/// counts images whose natural width is 0 into `data-broken-images`).
#[test]
fn html_report_renders_in_headless_chromium_without_missing_images() {
    let Some(chromium) = cli_common::chromium() else {
        eprintln!("SKIPPED: no Chromium on this machine (.ci/run installs Debian's chromium)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    write_life_report(dir.path(), &ensemble()).unwrap();
    let profile = tempfile::tempdir().unwrap();
    let (n, broken, dom) =
        cli_common::render_images(chromium, &dir.path().join("index.html"), profile.path());
    assert_eq!(broken, 0, "rendered DOM: {dom}");
    assert_eq!(n, 7, "images rendered");
}
