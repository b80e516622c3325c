//! Property tests of the exact learner on random ground truths (4 to 12 objects).
//!
//! - Good demonstrations sampled from the truth's language, bad ones that the truth rejects:
//!   the learned tree accepts every good and rejects every bad demonstration (the truth shows a
//!   consistent tree exists, so the learner must find one).
//! - Every complete execution of the truth given as good: the learned tree is the truth.

use grove_framework::learn::{self, demos::as_words, sample, Demonstrations, Language};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn assert_consistent(demos: &Demonstrations, truth: &grove_framework::Tree) {
    let learned = match learn::learn_exact(demos) {
        Ok(l) => l,
        Err(e) => panic!("truth {truth} is consistent, learner said: {e}\n{demos:?}"),
    };
    let language = Language::of(&learned.tree).unwrap();
    for g in &demos.good {
        assert!(
            language.accepts(&as_words(g)),
            "{} rejects good {g:?} (truth {truth})",
            learned.tree
        );
    }
    for b in &demos.bad {
        assert!(
            !language.fits_partial(&as_words(b)),
            "{} accepts bad {b:?} (truth {truth})",
            learned.tree
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn consistent_with_sampled_demonstrations(seed in any::<u64>(), n in 4u32..=12, goods in 1usize..25, bads in 0usize..12) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let truth = sample::random_tree(&mut rng, n);
        let demos = sample::demonstrations(&mut rng, &truth, goods, bads);
        assert_consistent(&demos, &truth);
    }

    #[test]
    fn all_orderings_give_back_the_truth(seed in any::<u64>(), n in 4u32..=12, bads in 0usize..8) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let truth = sample::random_tree(&mut rng, n);
        let all = sample::all_executions(&truth, 3000);
        prop_assume!(all.is_some());
        let mut demos = Demonstrations::new(all.unwrap_or_default(), sample::violations(&mut rng, &truth, bads));
        demos.good.reverse();
        let learned = learn::learn_exact(&demos).unwrap();
        prop_assert!(learn::equivalent(&learned.tree, &truth), "learned {}, truth {}", learned.tree, truth);
    }
}
