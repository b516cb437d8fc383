//! Memory of the CLSF layer on a generated 1,000,000-GOTO file (Linux only; ignored by
//! default because it is a measurement, not a check). Run it with
//!
//! ```sh
//! cargo test --release -p trimule --test clsf_memory -- --ignored --nocapture
//! ```

use std::fmt::Write as _;
use std::time::Instant;

use trimule::formats::{ClPoint, ProgramOptions, Record, parse_clsf};

/// A field of /proc/self/status, in kB.
fn status_kb(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn reset_peak() {
    // Writing 5 to clear_refs resets the peak resident set size (VmHWM) to the current one.
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn mb(kb: u64) -> f64 {
    kb as f64 / 1024.0
}

#[test]
#[ignore = "a measurement: run with --ignored --nocapture"]
fn one_million_gotos() {
    const N: usize = 1_000_000;
    let mut text = String::with_capacity(N * 64 + 1024);
    text.push_str("TOOL PATH/BIG,TOOL,BALL10\nTLDATA/MILL,10.0000,5.0000,75.0000,0.0000,0.0000\n");
    text.push_str(
        "MSYS/0.0000,0.0000,0.0000,0.0000000,1.0000000,0.0000000,1.0000000,0.0000000,0.0000000\n",
    );
    text.push_str("FEDRAT/MMPM,1000.0000\n");
    for n in 0..N {
        let t = n as f64 * 1e-4;
        if n % 1000 == 0 {
            text.push_str("RAPID\n");
        }
        let (a, b) = (0.3 * t.sin(), 0.3 * t.cos());
        let k = (1.0 - a * a - b * b).sqrt();
        let _ = writeln!(
            text,
            "GOTO/{:.4},{:.4},{:.4},{a:.7},{b:.7},{k:.7}",
            100.0 * t.cos(),
            100.0 * t.sin(),
            20.0 + t
        );
    }
    text.push_str("END-OF-PATH\n");
    let text_mb = text.len() as f64 / 1e6;

    reset_peak();
    let base = status_kb("VmRSS:").unwrap_or(0);
    let started = Instant::now();
    let file = parse_clsf(text.as_bytes()).unwrap();
    let parse_time = started.elapsed();
    let after_parse = status_kb("VmHWM:").unwrap_or(0);
    let started = Instant::now();
    let program = file.program(&ProgramOptions::default()).unwrap();
    let program_time = started.elapsed();
    let after_program = status_kb("VmHWM:").unwrap_or(0);
    let started = Instant::now();
    file.write(&[], std::io::sink()).unwrap();
    let write_time = started.elapsed();
    let after_write = status_kb("VmHWM:").unwrap_or(0);

    assert_eq!(program.points.len(), N);
    let records = file.records().len();
    println!(
        "text: {text_mb:.1} MB, {records} records, {} moves",
        program.operations[0].moves.len()
    );
    println!("size_of: Record {} B, ClPoint {} B", size_of::<Record<'_>>(), size_of::<ClPoint>());
    println!(
        "records: {:.1} MB peak above the text ({:.0} B per GOTO), parse {parse_time:?}",
        mb(after_parse - base),
        (after_parse - base) as f64 * 1024.0 / N as f64
    );
    println!(
        "program: {:.1} MB more ({:.0} B per GOTO), {program_time:?}",
        mb(after_program - after_parse),
        (after_program - after_parse) as f64 * 1024.0 / N as f64
    );
    println!("write: {:.1} MB more, {write_time:?}", mb(after_write - after_program));
    println!(
        "peak for text + records + program: {:.1} MB ({:.0} B per GOTO)",
        mb(after_write - base) + text_mb / 1.048_576,
        (after_write - base) as f64 * 1024.0 / N as f64 + text.len() as f64 / N as f64
    );
}
