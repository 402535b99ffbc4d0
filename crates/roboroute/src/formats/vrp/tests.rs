//! Unit tests of the CVRPLIB/TSPLIB `.vrp` reader.

use super::*;

const SMALL: &str = "NAME : t\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 10\nNODE_COORD_SECTION\n1 0 0\n2 3 4\n3 0 1\nDEMAND_SECTION\n1 0\n2 4\n3 5\nDEPOT_SECTION\n1\n-1\nEOF\n";

#[test]
fn parses_a_small_instance() {
    let v = parse(SMALL, "t.vrp").unwrap();
    assert_eq!(v.ids, vec![Id::Num(1), Id::Num(2), Id::Num(3)]);
    assert_eq!(v.demand, vec![0.0, 4.0, 5.0]);
    assert_eq!(v.capacity, Some(10.0));
}

#[test]
fn tabs_and_odd_spacing_in_headers() {
    let t = SMALL
        .replace("DIMENSION : 3", "DIMENSION:\t 3")
        .replace("CAPACITY : 10", "CAPACITY :\t10\t");
    assert_eq!(parse(&t, "t.vrp").unwrap().capacity, Some(10.0));
}

#[test]
fn depot_moves_first() {
    let t = SMALL.replace("DEPOT_SECTION\n1\n", "DEPOT_SECTION\n3\n");
    let v = parse(&t, "t.vrp").unwrap();
    assert_eq!(v.ids[0], Id::Num(3));
    assert_eq!(v.demand, vec![5.0, 0.0, 4.0]);
}

#[test]
fn lower_row_expands_symmetric() {
    let m = expand(&[1.0, 2.0, 3.0], 3, "LOWER_ROW").unwrap();
    assert_eq!(m, vec![0., 1., 2., 1., 0., 3., 2., 3., 0.]);
    let u = expand(&[1.0, 2.0, 3.0], 3, "UPPER_ROW").unwrap();
    assert_eq!(u, vec![0., 1., 2., 1., 0., 3., 2., 3., 0.]);
    let ld = expand(&[0.0, 1.0, 0.0, 2.0, 3.0, 0.0], 3, "LOWER_DIAG_ROW").unwrap();
    assert_eq!(ld, m);
}

#[test]
fn errors_name_the_line() {
    let bad = SMALL.replace("2 3 4", "2 3 x");
    let e = parse(&bad, "t.vrp").unwrap_err().to_string();
    assert!(e.starts_with("t.vrp:8:"), "{e}");
    let nan = SMALL.replace("2 3 4", "2 NaN 4");
    assert!(
        parse(&nan, "t.vrp")
            .unwrap_err()
            .to_string()
            .contains("not finite")
    );
    let neg = SMALL.replace("2 4\n", "2 -4\n");
    assert!(
        parse(&neg, "t.vrp")
            .unwrap_err()
            .to_string()
            .contains("negative")
    );
    let weights = "NAME : w\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\n\
        EDGE_WEIGHT_FORMAT : LOWER_ROW\nCAPACITY : 10\nEDGE_WEIGHT_SECTION\n4\n-1 3\n\
        DEMAND_SECTION\n1 0\n2 1\n3 1\nDEPOT_SECTION\n1\n-1\nEOF\n";
    let e = parse(weights, "w.vrp").unwrap_err().to_string();
    assert!(
        e.starts_with("w.vrp:9:") && e.contains("edge weight -1 is negative"),
        "{e}"
    );
    assert!(parse(&weights.replace("-1 3", "1 3"), "w.vrp").is_ok());
    let dup = SMALL.replace("3 5\n", "2 5\n");
    assert!(
        parse(&dup, "t.vrp")
            .unwrap_err()
            .to_string()
            .contains("twice")
    );
    let dim = SMALL.replace("DIMENSION : 3", "DIMENSION : 4");
    assert!(
        parse(&dim, "t.vrp")
            .unwrap_err()
            .to_string()
            .contains("DIMENSION")
    );
    let nodepot = SMALL.split("DEPOT_SECTION").next().unwrap().to_string();
    assert!(
        parse(&nodepot, "t.vrp")
            .unwrap_err()
            .to_string()
            .contains("DEPOT_SECTION")
    );
    assert!(parse("", "t.vrp").is_err());
    assert!(
        parse(&SMALL.replace("EUC_2D", "GEO"), "t.vrp")
            .unwrap_err()
            .to_string()
            .contains("GEO")
    );
}
