//! The sea update: a 1024 × 1024 height map displaced by 16 Gerstner waves (positions and
//! analytic normals, in place), and the Gerstner height query under a point.
//!
//! `cargo bench -p deforma --bench sea -- --warm-up-time 1 --measurement-time 5`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use deforma::waves::{find_rest_point, HeightMap, Wave};

/// 16 Gerstner waves like the rough preset's: A ≈ 50, L ≈ 500–1000, spread over ±40°, with
/// Σ Q A W = 0.7.
fn waves() -> Vec<Wave> {
    (0..16)
        .map(|i| {
            let f = i as f64 / 15.0;
            let a = 50.0 + 2.0 * f;
            let l = a * (10.0 + 10.0 * ((i * 7) % 16) as f64 / 16.0);
            let ang = (-40.0 + 80.0 * f).to_radians();
            let q = (0.7 / (16.0 * a * std::f64::consts::TAU / l)).min(1.0);
            Wave::gerstner(a, l, l / 2.0, [ang.cos(), ang.sin()], q)
        })
        .collect()
}

fn sea_update(c: &mut Criterion) {
    let waves = waves();
    let mut map = HeightMap::new(1024, 1024, [3000.0, 3000.0]);
    let mut t = 0.0;
    let mut g = c.benchmark_group("sea");
    g.sample_size(20);
    g.throughput(Throughput::Elements((1024 * 1024) as u64));
    g.bench_function("update 1024x1024, 16 gerstner", |b| {
        b.iter(|| {
            t += 0.005;
            std::hint::black_box(map.update(&waves, t))
        })
    });
    g.finish();
}

fn height_query(c: &mut Criterion) {
    let waves = waves();
    let mut k = 0u64;
    c.bench_function("sea/height query, 16 gerstner", |b| {
        b.iter(|| {
            k += 1;
            let x = (k % 1000) as f64 * 3.1 - 1500.0;
            std::hint::black_box(find_rest_point(&waves, x, 0.5 * x, 0.01 * k as f64))
        })
    });
}

criterion_group!(benches, sea_update, height_query);
criterion_main!(benches);
