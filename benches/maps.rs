//! The design maps: one map's grid at the `paper` resolution (40 x 40 over
//! (f, eta), the stable synchronous state at each point from the closed
//! forms and the engine's linearisation, with its boundaries), the same
//! rendered (SVG + PNG), and all the `paper` maps (eight maps, two line plots).

use criterion::{criterion_group, criterion_main, Criterion};
use nanoswim::analysis::{design_map, MapAxis, MapSettings};
use nanoswim::branches::Quantity;
use nanoswim::model::{ModelVariant, PhysicalParams};
use nanoswim::report::maps::{build_maps, map_heatmap, PAPER_MAP_N};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let pp = PhysicalParams::paper_nominal();
    let v = ModelVariant::PaperPrinted;
    let s = MapSettings::paper(MapAxis::Eta, PAPER_MAP_N, v);
    let mut g = c.benchmark_group("maps");
    g.sample_size(10);
    g.bench_function("design map (f, eta), 40 x 40, grid + boundaries", |b| b.iter(|| black_box(design_map(&pp, black_box(&s)).unwrap().cells.len())));
    let m = design_map(&pp, &s).unwrap();
    let dir = std::env::temp_dir().join("nanoswim_bench_maps");
    g.bench_function("render one map (SVG + PNG)", |b| b.iter(|| black_box(map_heatmap(&m, Quantity::Speed, v.name()).save(&dir, "map").unwrap().len())));
    g.bench_function("all paper maps (8 maps + 2 line plots, data only)", |b| b.iter(|| black_box(build_maps(v, PAPER_MAP_N).unwrap().len())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
