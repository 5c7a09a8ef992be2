//! One shot per model per preset at rtol 1e-6 and 1e-9 (the paper's ball and release, board 11.5
//! at 1.8°, USBC lane). Prints steps and right-hand-side evaluations per shot before timing.

use bowlcore::*;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

mod common;

fn shots(c: &mut Criterion) {
    let lane = Lane::default();
    let ball = Ball::paper();
    let release = Release::paper(11.5, 1.8);
    let mut group = c.benchmark_group("shot");
    for name in ["flat", "short", "long"] {
        let pattern = common::preset(name, &lane);
        for (model, mname) in [(ModelKind::Rigid, "rigid"), (ModelKind::Paper, "paper")] {
            for rtol in [1e-6, 1e-9] {
                let opts = ShotOptions { model, rtol, ..Default::default() };
                let s = simulate(&ball, &pattern, &release, &lane, &opts).unwrap();
                println!(
                    "{mname}/{name}/rtol={rtol:e}: outcome {}, {} steps ({} rejected), {} evaluations, {} events, entry board {:.3}",
                    s.outcome.name(),
                    s.n_steps,
                    s.n_rejected,
                    s.n_eval,
                    s.n_events,
                    s.entry_board
                );
                group.bench_function(format!("{mname}/{name}/rtol={rtol:e}"), |b| {
                    b.iter(|| {
                        simulate(black_box(&ball), black_box(&pattern), black_box(&release), &lane, &opts).unwrap()
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, shots);
criterion_main!(benches);
