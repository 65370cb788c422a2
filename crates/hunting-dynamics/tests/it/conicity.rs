//! EN 15302 Annex E reference cases E1–E4: equivalent conicity from the reference Δr functions.

use hunting_dynamics::contact::equivalent_conicity;

use crate::data;

fn column(path: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(data(path))
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

/// Every amplitude the Δr data supports (2ŷ inside the sampled range) must fall inside the
/// EN 15302 Annex F band ± min(0.05, 0.5 tan γe) given in `ben_E*.dat` (columns 3 and 4).
#[test]
fn annex_e_cases_fall_inside_the_band() {
    for (case, half_range) in [("E1", 6.8), ("E2", 6.8), ("E3", 6.8), ("E4", 7.1)] {
        let dr: Vec<f64> = column(&format!("en15302/dr_ce_{case}.dat"))
            .into_iter()
            .map(|r| r[0] * 1e-3)
            .collect();
        let n = dr.len();
        let y: Vec<f64> = (0..n)
            .map(|i| (-half_range + 0.1 * i as f64) * 1e-3)
            .collect();
        assert!(
            (y[n - 1] * 1e3 - half_range).abs() < 1e-9,
            "{case}: grid of {n} points"
        );
        let mut checked = 0;
        for row in column(&format!("en15302/ben_{case}.dat")) {
            let (amplitude, upper, lower) = (row[0], row[2], row[3]);
            if amplitude > half_range {
                continue;
            }
            let g = equivalent_conicity(&y, &dr, amplitude * 1e-3).unwrap();
            assert!(
                lower - 1e-9 <= g && g <= upper + 1e-9,
                "{case} ŷ = {amplitude} mm: tan γe = {g}, band [{lower}, {upper}]"
            );
            checked += 1;
        }
        assert!(checked >= 50, "{case}: only {checked} amplitudes checked");
    }
}

/// The reference values at ŷ = 3 mm (wheel-rail.md §6: E1 0.188, E2 0.058, E3 0.245, E4 0.489) to ±0.01.
#[test]
fn annex_e_three_millimetre_values() {
    for (case, half_range, reference) in [
        ("E1", 6.8, 0.188),
        ("E2", 6.8, 0.058),
        ("E3", 6.8, 0.245),
        ("E4", 7.1, 0.489),
    ] {
        let dr: Vec<f64> = column(&format!("en15302/dr_ce_{case}.dat"))
            .into_iter()
            .map(|r| r[0] * 1e-3)
            .collect();
        let y: Vec<f64> = (0..dr.len())
            .map(|i| (-half_range + 0.1 * i as f64) * 1e-3)
            .collect();
        let g = equivalent_conicity(&y, &dr, 3e-3).unwrap();
        // ±0.01: a tenth of the 0.05 band half-width, the scatter between integration schemes on a 0.1 mm Δr grid.
        assert!((g - reference).abs() < 0.01, "{case}: {g} vs {reference}");
    }
}
