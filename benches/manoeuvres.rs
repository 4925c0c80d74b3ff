//! Criterion benchmarks of the core: the right-hand side, a 200 s turn, a zig-zag and the
//! whole IMO suite on the KVLCC2 L7 model (issue 2 targets: turn ≤ 100 µs, suite ≤ 2 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use steerage::manoeuvre::{Manoeuvre, RunOptions, simulate};
use steerage::model::Controls;
use steerage::model::build::build;

fn benches(c: &mut Criterion) {
    let s = steerage::ship::load("kvlcc2-l7", None, &[]).unwrap();
    let (model, app) = build(&s.file).unwrap();
    let mut y = model.straight(1.0, 11.0);
    use steerage::model::dynamics::{IDELTA, IR, IV};
    (y[IV], y[IR], y[IDELTA]) = (-0.1, 0.05, 0.3);
    c.bench_function("rhs", |b| {
        let mut dy = [0.0; steerage::model::dynamics::N_STATE];
        b.iter(|| {
            model.rhs(black_box(&y), &Controls::default(), &mut dy);
            black_box(dy[IR])
        });
    });
    let quiet = RunOptions { record: false, ..RunOptions::default() };
    let turn200 = RunOptions { duration: Some(200.0), ..quiet.clone() };
    c.bench_function("turn:35 200 s", |b| {
        b.iter(|| simulate(&model, &app, Manoeuvre::Turn { delta_deg: 35.0 }, &turn200).unwrap());
    });
    c.bench_function("zigzag:10/10", |b| {
        b.iter(|| simulate(&model, &app, Manoeuvre::ZigZag { delta_deg: 10.0, psi_deg: 10.0 }, &quiet).unwrap());
    });
    let rec = RunOptions { duration: Some(200.0), ..RunOptions::default() };
    c.bench_function("turn:35 200 s with series", |b| {
        b.iter(|| simulate(&model, &app, Manoeuvre::Turn { delta_deg: 35.0 }, &rec).unwrap());
    });
    c.bench_function("imo-suite", |b| {
        b.iter(|| steerage::imo::evaluate(&model, &app, &RunOptions::default()).unwrap());
    });
}

criterion_group! {
    name = core;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(core);
