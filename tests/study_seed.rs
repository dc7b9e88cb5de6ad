//! The study report's seed comparison and class figures, on a reduced study (methods I and IV
//! on short R500 laps): `tables/seed_table4.csv` sets a published table beside the runs with the
//! ratio computed from the runs' own summaries, marks unknown published values as such, and the
//! page carries the generated paragraph; the class figure is drawn from the runs' `lateral.csv`.

mod cli_common;

const SEED: &str = "# test table\n\
method,inclination,distance_km,max_depth_right_mm,max_depth_left_mm\n\
I,1:40,1.24,,\n\
IV,1:40,1.24,0.001,0.002\n";

#[test]
fn report_sets_the_seed_table_beside_the_runs() {
    let dir = tempfile::tempdir().unwrap();
    let seed = dir.path().join("seed.csv");
    std::fs::write(&seed, SEED).unwrap();
    let study = format!(
        "name = \"seedmini\"\n\
         [base]\nvehicle = \"vehicles/wheelset.toml\"\ntrack = \"tracks/curve-r500.toml\"\n\
         irregularities = \"none\"\ndistance_km = 1.24\nmultiplier = 1\ninclination = \"1:40\"\n\
         [[group]]\nname = \"methods\"\ntitle = \"Methods\"\n\
         [[group.case]]\nname = \"I\"\nmethod = \"constant\"\n\
         [[group.case]]\nname = \"IV\"\nmethod = \"lateral-classes\"\n\
         [report]\nseed_table = {:?}\n",
        seed.to_str().unwrap()
    );
    let file = dir.path().join("study.toml");
    std::fs::write(&file, study).unwrap();
    let out = dir.path().join("out");
    let o = cli_common::command()
        .args(["study", file.to_str().unwrap(), "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("tables/seed_table4.csv")).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    // Method I: no published value, said so, no ratio.
    assert_eq!(&rows[0][col("seed_max_depth_mm")], "");
    assert!(rows[0][col("note")].contains("not found"));
    assert_eq!(&rows[0][col("ratio_vertical_to_seed")], "");
    // Method IV right: the ratio is the run's vertical depth over the published 0.001 mm, to
    // the table's 2 decimals (0.005, hence 0.006).
    let run = rows[2][col("wheelwear_run")].to_string();
    assert_eq!(run, "IV");
    let dir_iv = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            std::fs::read_to_string(p.join("summary.json"))
                .is_ok_and(|s| s.contains("\"lateral-classes\""))
        })
        .unwrap();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir_iv.join("summary.json")).unwrap())
            .unwrap();
    let v = s["max_depth_mm_vertical"]["right"].as_f64().unwrap();
    let ratio: f64 = rows[2][col("ratio_vertical_to_seed")].parse().unwrap();
    assert!(
        (ratio - v / 0.001).abs() < 0.006,
        "{ratio} vs {}",
        v / 0.001
    );
    let md = std::fs::read_to_string(out.join("index.md")).unwrap();
    assert!(md.contains("The seed's Table 4 beside wheelwear"));
    assert!(md.contains("Depth convention"));
    assert!(out.join("figures/classes.png").is_file());
    assert!(out.join("figures/classes.svg").is_file());
}
