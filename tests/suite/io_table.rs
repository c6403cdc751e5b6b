//! Numeric CSV tables: exact round trip of every number and the header.

use cimt::io::table::{format_number, write_table_csv};

#[test]
fn numbers_round_trip_bit_for_bit() {
    let values = [
        0.0,
        -0.0,
        1.0,
        -3.0,
        1e14,
        1e15,
        123456789.0,
        0.125,
        1e-3,
        0.1 + 0.2,
        1.0 / 3.0,
        2.5e-6,
        -7.3e-9,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
        9999999.5,
        1e7 + 0.5,
    ];
    for &v in &values {
        let s = format_number(v);
        let back: f64 = s.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{v:e} -> {s} -> {back:e}");
    }
    assert_eq!(format_number(3.0), "3");
    assert_eq!(format_number(0.125), "0.125");
    assert_eq!(format_number(2.5e-6), "2.5e-6");
    assert_eq!(format_number(-0.0), "-0e0");
    assert_eq!(format_number(f64::NAN), "NaN");
}

#[test]
fn table_file_layout_and_validation() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("t.csv");
    write_table_csv(
        &p,
        &["time", "F_T"],
        &[vec![0.0, 1.5e3], vec![1e-5, 1499.75]],
    )
    .unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        "time,F_T\n0,1500\n1e-5,1499.75\n"
    );
    let e = write_table_csv(&p, &["a", "b"], &[vec![1.0]]).unwrap_err();
    assert!(e.to_string().contains("table row 0"), "{e}");
    // The failed call left the earlier file intact.
    assert!(std::fs::read_to_string(&p).unwrap().starts_with("time,F_T"));
}
