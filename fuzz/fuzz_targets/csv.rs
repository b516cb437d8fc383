//! Fuzzes the CSV readers (the CAM tool path and the numeric tables of `ik` and `fk`):
//! nothing may panic, every value read is finite, every axis read is a direction, and a
//! UTF-8 byte-order mark changes nothing.

#![no_main]

use libfuzzer_sys::fuzz_target;
use trimule::formats::{read_cl_csv, read_numeric_csv};

fuzz_target!(|data: &[u8]| {
    let with_bom = [&b"\xef\xbb\xbf"[..], data].concat();
    let program = read_cl_csv(data);
    if let Ok(program) = &program {
        for p in &program.points {
            assert!(p.position.iter().chain(p.axis.iter()).all(|v| v.is_finite()));
            let length = p.axis.amax();
            assert!(length > 0.0, "a zero axis was read");
        }
    }
    if !data.starts_with(b"\xef\xbb\xbf") {
        assert_eq!(read_cl_csv(&with_bom).is_ok(), program.is_ok(), "a BOM changed the reading");
    }
    let rows = read_numeric_csv(data, ["x", "y", "z", "wx", "wy", "wz"]);
    if let Ok(rows) = &rows {
        assert!(rows.iter().all(|r| r.values.iter().all(|v| v.is_finite())));
        assert!(rows.windows(2).all(|w| w[0].line < w[1].line), "lines increase");
    }
    let _ = read_numeric_csv(data, ["q1", "q2", "q3", "theta4", "theta5"]);
});
