//! Writes a generated hard five-axis finishing program (the tests' generator,
//! `tests/library/hard_programs.rs`): `GOTOS MOVES CROSSINGS CORNERS OUT`, and prints the
//! placement options to plan it with.
//!
//! `cargo run --release -p trimule --example hard_program -- 20000 450 3 4 hard.cls`

#[path = "../tests/library/hard_programs.rs"]
mod hard_programs;

use hard_programs::{HardProgram, PLACEMENT_OFFSET, PLACEMENT_ROTATION, hard_program};

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number =
        |k: usize, default: usize| args.get(k).and_then(|a| a.parse().ok()).unwrap_or(default);
    let shape = HardProgram {
        gotos: number(0, 20_000),
        moves: number(1, 450),
        crossings: number(2, 3),
        corners_per_move: number(3, 4),
    };
    let out = args.get(4).cloned().unwrap_or_else(|| "hard.cls".into());
    std::fs::write(&out, hard_program(&shape))?;
    let rotation: Vec<String> = PLACEMENT_ROTATION.iter().flatten().map(f64::to_string).collect();
    let offset: Vec<String> = PLACEMENT_OFFSET.iter().map(f64::to_string).collect();
    println!(
        "{out}: {shape:?}\nplan with --workpiece-rotation={} --workpiece-offset={}",
        rotation.join(","),
        offset.join(",")
    );
    Ok(())
}
