//! trimule's side of the baseline comparison in `bench/baseline/`: reads poses and tool tips
//! written by `baseline.py` (little-endian f64), times inverse kinematics (pose by pose, in a
//! batch on one thread, on all threads, and as `inverse_table` of the machine, stroke checked,
//! which the CLI calls and the Python package calls on rows as `inverse_rows`) and the B-spline fit (Eqs. 19-21) of the tips, and
//! prints the figures and a few results to check against the baseline, as JSON.
//!
//! `cargo run --release -p trimule --example baseline_timings -- POSES.f64 TIPS.f64 [CONTROL.f64]`
//! (the fitted control points written to CONTROL.f64, x, y, z of each in turn)

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Vector3;
use trimule::robot::{PoseSlices, inverse_table};
use trimule::spline::Interpolation;
use trimule::{Machine, Pose, Robot, TriMule};

fn read(path: &str) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes"))).collect()
}

/// The best of `runs` timings of `f`, seconds.
fn best<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let poses = read(&args.next().expect("POSES.f64"));
    let tips = read(&args.next().expect("TIPS.f64"));
    let robot = TriMule::default();
    let n = poses.len() / 6;
    // Structure of arrays, as the baseline keeps them.
    let column = |c: usize| poses[c * n..(c + 1) * n].to_vec();
    let cols: Vec<Vec<f64>> = (0..6).map(column).collect();
    let slices = PoseSlices::from_columns(std::array::from_fn(|c| cols[c].as_slice()));
    let pose_list: Vec<Pose> = (0..n)
        .map(|k| {
            Pose::new(
                Vector3::new(cols[0][k], cols[1][k], cols[2][k]),
                Vector3::new(cols[3][k], cols[4][k], cols[5][k]),
            )
        })
        .collect();
    let scalar =
        best(5, || pose_list.iter().map(|p| robot.inverse(p).unwrap().joints[0]).sum::<f64>());
    let one_thread = best(5, || robot.inverse_batch(slices).unwrap());
    let all_threads = best(5, || robot.inverse_batch_parallel(slices).unwrap());
    // What the CLI calls (the Python package, `inverse_rows` on rows): the machine's batch with
    // its stroke check.
    let machine = Machine::default();
    let table = best(5, || {
        let mut out = Vec::new();
        inverse_table(&machine, slices, &mut out).unwrap();
        out
    });
    let batch = robot.inverse_batch(slices).unwrap();

    let m = tips.len() / 3;
    let points: Vec<Vector3<f64>> =
        (0..m).map(|k| Vector3::new(tips[k], tips[m + k], tips[2 * m + k])).collect();
    let fit =
        best(3, || Interpolation::centripetal(&points, 3).unwrap().into_fit(&points).unwrap());
    let curve = Interpolation::centripetal(&points, 3).unwrap().into_fit(&points).unwrap();
    let q = curve.control_points();
    // Every control point, for the baseline to compare with SciPy's one by one.
    if let Some(path) = args.next() {
        let bytes: Vec<u8> =
            q.iter().flat_map(|p| p.iter().flat_map(|c| c.to_le_bytes())).collect();
        std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("{path}: {e}"));
    }
    println!(
        "{{\"poses\": {n}, \"ik_scalar_s\": {scalar}, \"ik_batch_one_thread_s\": {one_thread}, \"ik_batch_all_threads_s\": {all_threads}, \"ik_table_s\": {table}, \
         \"threads\": {}, \"q1\": [{}, {}, {}], \"theta4\": [{}, {}, {}], \"points\": {m}, \"fit_s\": {fit}, \
         \"control_point_mid\": [{}, {}, {}]}}",
        rayon_threads(),
        batch.q1[0],
        batch.q1[n / 2],
        batch.q1[n - 1],
        batch.theta4[0],
        batch.theta4[n / 2],
        batch.theta4[n - 1],
        q[m / 2].x,
        q[m / 2].y,
        q[m / 2].z,
    );
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}
