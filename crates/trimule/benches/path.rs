//! Spline fitting against n (it must grow linearly), evaluation, sampling with the singular
//! axis, and the whole correction of the paper's case.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use trimule::motion::{ArcLength, ScheduleSettings, schedule_feed};
use trimule::path::{CorrectionSettings, correct_path};
use trimule::spline::Interpolation;
use trimule::{PaperCase, TriMule};

/// `count` tool tips along a wavy line, about 0.5 mm apart.
fn tips(count: usize) -> Vec<Vector3<f64>> {
    (0..count)
        .map(|k| {
            let t = k as f64 * 0.5;
            Vector3::new(t, 20.0 * (t / 30.0).sin(), 1400.0 + 5.0 * (t / 7.0).cos())
        })
        .collect()
}

fn fit(c: &mut Criterion) {
    let mut group = c.benchmark_group("spline_fit");
    group.sample_size(10);
    for count in [1_000, 10_000, 100_000, 1_000_000] {
        let points = tips(count);
        group.throughput(Throughput::Elements(count as u64));
        group.bench_with_input(BenchmarkId::from_parameter(count), &points, |b, points| {
            b.iter(|| {
                let interpolation = Interpolation::centripetal(points, 3).unwrap();
                black_box(interpolation.fit(points).unwrap())
            });
        });
    }
    group.finish();
}

fn evaluate_and_sample(c: &mut Criterion) {
    let robot = TriMule::default();
    let path = PaperCase::default().tool_path().unwrap();
    let mut group = c.benchmark_group("path");
    group.throughput(Throughput::Elements(10_001));
    group.bench_function("evaluate_tip_per_sample", |b| {
        b.iter(|| {
            for k in 0..=10_000 {
                black_box(path.tip_at(black_box(k as f64 * 1e-4)));
            }
        });
    });
    group.bench_function("sample_with_singular_axis_per_sample", |b| {
        b.iter(|| black_box(path.sample(&robot, 10_000).unwrap()));
    });
    group.throughput(Throughput::Elements(1));
    group.bench_function("correct_paper_case", |b| {
        b.iter(|| black_box(correct_path(&robot, &path, &CorrectionSettings::default()).unwrap()));
    });
    let corrected = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap().path;
    let arc = ArcLength::new(corrected.tip_spline()).unwrap();
    group.bench_function("schedule_paper_case", |b| {
        b.iter(|| {
            black_box(
                schedule_feed(&robot, &corrected, &arc, &ScheduleSettings::default()).unwrap(),
            )
        });
    });
    group.finish();
}

criterion_group!(benches, fit, evaluate_and_sample);
criterion_main!(benches);
