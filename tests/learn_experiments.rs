//! The dissertation's published learning experiments (figures 9.2 and 9.3): the exact learner
//! must return a tree language-equivalent to the ground truth, consistent with every
//! demonstration.

use grove_framework::learn::{self, demos::as_words, sample, Language};

fn check(exp: &sample::Experiment) {
    let learned = learn::learn_exact(&exp.demos).expect("a consistent tree exists");
    assert!(
        learn::equivalent(&learned.tree, &exp.truth),
        "{}: learned {}, truth {}",
        exp.name,
        learned.tree,
        exp.truth
    );
    let language = Language::of(&learned.tree).expect("learned trees have a language");
    for g in &exp.demos.good {
        assert!(language.accepts(&as_words(g)), "{}: good {g:?}", exp.name);
    }
    for b in &exp.demos.bad {
        assert!(
            !language.fits_partial(&as_words(b)),
            "{}: bad {b:?}",
            exp.name
        );
    }
}

#[test]
fn figure_9_2_and_root() {
    check(&sample::figure_9_2());
}

#[test]
fn figure_9_3_or_root() {
    check(&sample::figure_9_3());
}

#[test]
fn learned_trees_are_deterministic() {
    let exp = sample::figure_9_2();
    let a = learn::learn_exact(&exp.demos).unwrap();
    let mut shuffled = exp.demos.clone();
    shuffled.good.reverse();
    shuffled.bad.reverse();
    let b = learn::learn_exact(&shuffled).unwrap();
    assert_eq!(a.tree, b.tree);
    assert_eq!(
        a.tree.to_string(),
        "(AND (THEN 0 1 (OR 2 3)) (THEN 4 (AND 5 6)))"
    );
}

#[test]
fn the_ga_runs_both_fitness_variants_reproducibly() {
    let exp = sample::figure_9_3();
    for fitness in [learn::Fitness::AsWritten, learn::Fitness::Corrected] {
        let config = learn::GaConfig {
            fitness,
            seed: 3,
            population: 300,
            ..learn::GaConfig::default()
        };
        let a = learn::learn_ga(&exp.demos, &config, &mut |_| {}).unwrap();
        let b = learn::learn_ga(&exp.demos, &config, &mut |_| {}).unwrap();
        assert_eq!(a, b);
    }
}
