use super::*;

/// At every tabulated (a/b, ν) the interpolation returns the table entry: linear weights are
/// 0/1 and the Lagrange basis is cardinal, so only rounding (1e-12) remains. The CSV in
/// `shared/reference` is re-read when present, so a typo in the copied constants fails here.
#[test]
fn table_nodes_are_reproduced_and_match_the_reference_csv() {
    for (i, &g) in RATIO.iter().enumerate() {
        for (j, nu) in [0.0, 0.25, 0.5].into_iter().enumerate() {
            let k = super::kalker_coefficients(g, nu);
            assert!((k.c11 - C11[i][j]).abs() < 1e-12, "C11 at {g}, {nu}");
            assert!((k.c22 - C22[i][j]).abs() < 1e-12);
            assert!((k.c23 - C23[i][j]).abs() < 1e-12);
            assert!((k.c33 - C33[i][j]).abs() < 1e-12);
        }
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/reference/kalker_coefficients.csv"
    );
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("reference CSV absent at {path}: skipping the cross-check");
        return;
    };
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("a_over_b") && !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 19);
    for (i, r) in rows.iter().enumerate() {
        assert!((r[0] - RATIO[i]).abs() < 1e-6, "ratio row {i}");
        for j in 0..3 {
            assert_eq!(r[1 + j], C11[i][j], "C11 row {i}");
            assert_eq!(r[4 + j], C22[i][j], "C22 row {i}");
            assert_eq!(r[7 + j], C23[i][j], "C23 row {i}");
        }
    }
}

/// Between rows the value lies between the neighbours (monotone rows stay monotone), and the
/// ν interpolation of 1/C at ν = 0.28 lies between the 0.25 and 0.5 columns.
#[test]
fn interpolation_stays_between_neighbours() {
    let k = kalker_coefficients(0.55, 0.25);
    assert!(k.c11 > 3.62 && k.c11 < 3.72);
    assert!(k.c23 > 0.929 && k.c23 < 1.03);
    let s = kalker_coefficients(1.0, 0.28);
    assert!(s.c11 > 4.12 && s.c11 < 5.20 && s.c22 > 3.67 && s.c22 < 3.98);
    // Geometric midpoint of 0.5 and 0.6 in ln(a/b) gives the arithmetic mean of the rows.
    let m = kalker_coefficients((0.5f64 * 0.6).sqrt(), 0.0);
    assert!((m.c11 - 0.5 * (2.88 + 2.98)).abs() < 1e-12);
}

/// Beyond the table: continuous at the edge, and the power-law extension follows the known
/// thin-strip trends — C11, C22 stay near Kalker's a/b → 0 limits π²/(4(1−ν)), π²/4 (within
/// 10 %, the size of the log corrections at a/b = 0.02), C33 grows roughly like b/a, and values
/// are clamped past a/b = 0.01 and 100.
#[test]
fn extrapolation_follows_thin_strip_asymptotics_and_clamps() {
    let pi2 = std::f64::consts::PI.powi(2);
    let edge = kalker_coefficients(0.1, 0.25);
    let just = kalker_coefficients(0.1 * (1.0 - 1e-9), 0.25);
    assert!((edge.c11 - just.c11).abs() < 1e-6 && (edge.c33 - just.c33).abs() < 1e-6);
    let thin = kalker_coefficients(0.02, 0.25);
    assert!((thin.c11 / (pi2 / 3.0) - 1.0).abs() < 0.1, "{thin:?}");
    assert!((thin.c22 / (pi2 / 4.0) - 1.0).abs() < 0.1, "{thin:?}");
    assert!(thin.c33 / edge.c33 > 3.5 && thin.c33 / edge.c33 < 5.5);
    assert!(thin.c23 < edge.c23);
    assert_eq!(
        kalker_coefficients(1e-6, 0.25),
        kalker_coefficients(0.01, 0.25)
    );
    assert_eq!(
        kalker_coefficients(1e6, 0.25),
        kalker_coefficients(100.0, 0.25)
    );
    let long = kalker_coefficients(20.0, 0.25);
    assert!(long.c11 > 11.7 && long.c22 > 12.8 && long.c23 > 14.6);
    // Issue 20: a NaN ratio (or ν) read as 1 (0.25), a plausible number from garbage; now NaN
    // out (no panic) and an error from the checked variant.
    for (g, nu) in [(f64::NAN, 0.25), (1.0, f64::NAN), (f64::NAN, f64::NAN)] {
        let nan = kalker_coefficients(g, nu);
        assert!(
            nan.c11.is_nan() && nan.c22.is_nan() && nan.c33.is_nan(),
            "{g} {nu}"
        );
        let e = super::try_kalker_coefficients(g, nu)
            .unwrap_err()
            .to_string();
        assert!(e.contains("NaN"), "{e}");
    }
    assert_eq!(
        super::try_kalker_coefficients(2.0, 0.28).unwrap(),
        kalker_coefficients(2.0, 0.28)
    );
}

/// The creep-only coefficients are the full set's c11, c22, c23 bit for bit, inside the table,
/// at its ends, clamped and extrapolated (they share `locate` and `coefficient`).
#[test]
fn creep_coefficients_are_the_full_sets() {
    for g in [0.005, 0.01, 0.1, 0.37, 1.0, 2.2, 9.9, 100.0, 250.0] {
        for nu in [0.0, 0.25, 0.28, 0.5] {
            let k = super::kalker_coefficients(g, nu);
            let [c11, c22, c23] = super::kalker_creep_coefficients(g, nu);
            assert_eq!(
                [c11, c22, c23].map(f64::to_bits),
                [k.c11, k.c22, k.c23].map(f64::to_bits),
                "g = {g}, ν = {nu}"
            );
        }
    }
}

/// The variant that also returns ln(a/b) gives the same coefficients bit for bit, and the
/// logarithm of the ratio as clamped ([0.01, 100]; NaN stays NaN).
#[test]
fn creep_coefficients_with_ln_are_the_same_and_the_ln_is_of_the_clamped_ratio() {
    for g in [
        0.005,
        0.01,
        0.1,
        0.37,
        1.0,
        2.2,
        9.9,
        100.0,
        250.0,
        f64::NAN,
    ] {
        for nu in [0.0, 0.28, 0.5] {
            let (c, ln_g) = super::kalker_creep_coefficients_ln(g, nu);
            let direct = super::kalker_creep_coefficients(g, nu);
            assert_eq!(c.map(f64::to_bits), direct.map(f64::to_bits), "g = {g}");
            let expect = g.clamp(0.01, 100.0).ln();
            assert_eq!(ln_g.to_bits(), expect.to_bits(), "g = {g}");
        }
    }
}
