//! Writes a synthetic five-axis NX CLSF program for benchmarks: a raster of passes over a
//! 400 x 400 mm wavy surface, `N` GOTOs in all, 0.05 mm apart along each pass, the tool axis
//! leaning with the surface, RAPIDs between passes. Every twentieth pass turns its axis, in
//! its middle, toward the point (0, 0, 1350) mm of the part: placed as in the paper's Eq. 34
//! (`--workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1350`) that is B4, so
//! the pass crosses the TriMule's singular axis there (C, Q and B4 collinear).
//!
//! `cargo run --release -p trimule --example generate_clsf -- 1000000 big.cls`

use std::io::{BufWriter, Write};

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let count: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let path = args.next().unwrap_or_else(|| "generated.cls".into());
    let rows = (count / 8000).max(1);
    let per_row = count / rows;
    let mut out = BufWriter::new(std::fs::File::create(&path)?);
    writeln!(out, "TOOL PATH/GENERATED_RASTER,TOOL,BALL10")?;
    writeln!(out, "TLDATA/MILL,10.0000,5.0000,75.0000,0.0000,0.0000")?;
    writeln!(
        out,
        "MSYS/0.0000,0.0000,0.0000,1.0000000,0.0000000,0.0000000,0.0000000,1.0000000,0.0000000"
    )?;
    writeln!(out, "$$ {count} GOTOs in {rows} passes, generated for benchmarks")?;
    writeln!(out, "FEDRAT/MMPM,1200.0000")?;
    let surface = |x: f64, y: f64| 20.0 * (x / 80.0).sin() * (y / 110.0).cos();
    for r in 0..rows {
        let y = -200.0 + 400.0 * r as f64 / rows.max(2) as f64;
        writeln!(out, "RAPID")?;
        for k in 0..per_row {
            let t = k as f64 / per_row as f64;
            // Passes alternate in direction, 0.05 mm per point.
            let x = if r % 2 == 0 { -200.0 + 0.05 * k as f64 } else { 200.0 - 0.05 * k as f64 };
            let z = surface(x, y);
            // The axis follows the surface normal, exaggerated to lean up to ~12 degrees.
            let (dzdx, dzdy) = (
                20.0 / 80.0 * (x / 80.0).cos() * (y / 110.0).cos(),
                -20.0 / 110.0 * (x / 80.0).sin() * (y / 110.0).sin(),
            );
            let (i, j) = (-0.8 * dzdx * (1.0 + 0.2 * (6.0 * t).sin()), -0.8 * dzdy);
            let n = (i * i + j * j + 1.0).sqrt();
            let mut axis = [i / n, j / n, 1.0 / n];
            if r % 20 == 10 {
                // Blend toward B4 over the middle fifth of the pass, reaching it at t = 1/2.
                let weight = (1.0 - (10.0 * (t - 0.5)).powi(2)).max(0.0);
                let to_b4 = [-x, -y, 1350.0 - z];
                let l = (to_b4[0] * to_b4[0] + to_b4[1] * to_b4[1] + to_b4[2] * to_b4[2]).sqrt();
                let blended: Vec<f64> =
                    (0..3).map(|c| (1.0 - weight) * axis[c] + weight * to_b4[c] / l).collect();
                let m =
                    (blended[0] * blended[0] + blended[1] * blended[1] + blended[2] * blended[2])
                        .sqrt();
                axis = [blended[0] / m, blended[1] / m, blended[2] / m];
            }
            writeln!(
                out,
                "GOTO/{x:.4},{y:.4},{z:.4},{:.7},{:.7},{:.7}",
                axis[0], axis[1], axis[2]
            )?;
        }
    }
    writeln!(out, "END-OF-PATH")?;
    out.flush()
}
