//! The L49(7^8) array against the seed's Table 2 design columns (Zeng et al. 2015, Appendix).

use hunting_design::orthogonal_array;

const TABLE2: &str = include_str!("../data/seed_table2_design.txt");

#[test]
fn l49_reproduces_the_seed_table_2_exactly() {
    let rows: Vec<Vec<usize>> = TABLE2
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 49);
    let l49 = orthogonal_array::standard("L49(7^8)").unwrap();
    assert_eq!(l49.runs(), 49);
    for (i, (table, built)) in rows.iter().zip(l49.rows()).enumerate() {
        assert_eq!(table[0], i + 1, "case order");
        let built: Vec<usize> = built.iter().map(|l| l + 1).collect();
        assert_eq!(&table[1..], built.as_slice(), "case {}", i + 1);
    }
}

#[test]
fn the_seed_table_2_is_itself_strength_two() {
    // Independent of our construction: the published table must be orthogonal.
    let rows: Vec<Vec<usize>> = TABLE2
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|t| t.parse::<usize>().unwrap() - 1)
                .collect()
        })
        .collect();
    orthogonal_array::OrthogonalArray::new("Table 2", vec![7; 8], rows).unwrap();
}
