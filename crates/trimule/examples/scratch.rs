//! scratch
use std::hint::black_box;
fn main() {
    let n = 1 << 20;
    let ys: Vec<f64> = (0..n).map(|k| ((k as f64) * 0.7).sin()).collect();
    let xs: Vec<f64> = (0..n).map(|k| ((k as f64) * 1.3).cos()).collect();
    for round in 0..3 {
        let t = std::time::Instant::now();
        let mut acc = 0.0;
        for i in 0..n {
            acc += black_box(ys[i]).atan2(black_box(xs[i]));
        }
        let libm = t.elapsed().as_nanos() as f64 / n as f64;
        let t = std::time::Instant::now();
        let mut acc2 = 0.0;
        for i in 0..n {
            acc2 += trimule::fast_atan2(black_box(ys[i]), black_box(xs[i]));
        }
        let fast = t.elapsed().as_nanos() as f64 / n as f64;
        let t = std::time::Instant::now();
        let mut out = vec![0.0; n];
        for i in 0..n {
            out[i] = trimule::fast_atan2(ys[i], xs[i]);
        }
        let vec = t.elapsed().as_nanos() as f64 / n as f64;
        println!(
            "{round}: libm {libm:.2} ns, fast {fast:.2} ns, fast-loop {vec:.2} ns {acc} {acc2} {}",
            out[5]
        );
    }
}
