//! Instructions parsed per second: `cargo bench -p grove-dialogue --bench parse`.
//! The throughput line reports elements (sentences) per second; the goal is ≥100,000/s on one
//! core.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use grove_dialogue::{parse, parse_instruction};
use grove_framework::task;
use std::collections::BTreeMap;
use std::hint::black_box;

/// The dissertation's instructions (chapters 4 and 8), short and long.
const SENTENCES: &[&str] = &[
    "Place the left bread.",
    "Place the meat or the lettuce.",
    "Place the cup, then the sugar and the tea",
    "Place the green leg in front of you.",
    "Place the pink bar and the yellow bar on the green leg.",
    "Place the blue leg onto the base.",
    "Place the orange top or the purple top on the base.",
    "Place the blue small plate then the small red apple or the big yellow cup on the table.",
    "Put the books then the pencil or the pen or the eraser on the shelf.",
    "Put the book and the pad then the pencil or the pen on the table.",
    "Push the large tall chair around the small pretty table",
    "Move the big purple ball from the tiny red table",
    "place the yellow bar then hold the magenta bar",
    "place the pink bar on the green leg while holding the yellow bar",
    "place the pink bar on the green leg or hold the blue leg",
];

/// Everyday phrasings (issue 17): pronouns, order words, fillers, sentences, alternatives.
const EVERYDAY: &[&str] = &[
    "pick up the red cup and put it on the tray",
    "place the cup then the sugar, and finally the tea",
    "first place the cup, then the sugar",
    "place the cup after you place the sugar",
    "Place the cup. Then place the sugar.",
    "could you please put the cup in the sink or the dishwasher",
    "while holding the yellow bar, place the pink bar on the green leg",
    "before placing the lid, put the pot on the stove",
    "pick up the cup and the plate and put them on the tray",
    "quickly the cup",
];

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("parse");
    group.throughput(Throughput::Elements(SENTENCES.len() as u64));
    group.bench_function("dissertation_sentences", |b| {
        b.iter(|| {
            for s in SENTENCES {
                let _ = black_box(parse(black_box(s)));
            }
        })
    });
    group.throughput(Throughput::Elements(EVERYDAY.len() as u64));
    group.bench_function("everyday_sentences", |b| {
        b.iter(|| {
            for s in EVERYDAY {
                let _ = black_box(parse(black_box(s)));
            }
        })
    });
    let mut known = BTreeMap::new();
    for (name, tree) in [
        (
            "sandwich",
            "(THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread))",
        ),
        ("tea", "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))"),
    ] {
        if let Ok(tree) = task::parse(tree) {
            known.insert(name.to_string(), tree);
        }
    }
    group.throughput(Throughput::Elements(1));
    group.bench_function("sandwich_and_tea", |b| {
        b.iter(|| black_box(parse_instruction(black_box("Sandwich and tea"), &known)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
