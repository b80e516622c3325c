//! The dissertation's genetic algorithm (section 9.2, algorithms 19 and 20), faithfully.
//!
//! An individual is a three-gene chromosome `(number_left, constraint, number_right)` whose
//! numbers name entries of a growing [compression dictionary](dictionary): first the objects,
//! then every rule whose fitness passed the threshold. One run:
//!
//! 1. `k` new individuals over the objects; each is scored ([`Fitness`], equations 9.1–9.3)
//!    and stored in the dictionary when its fitness is above `THRESH` (the number of good
//!    demonstrations), in the bad dictionary otherwise.
//! 2. `MAX_ITERS` times: 70% of the next population by roulette selection from the current
//!    one, 15% new individuals over any dictionary numbers, 15% over object numbers only;
//!    one-point crossover of consecutive pairs with probability `p_c`; the mutation of
//!    algorithm 20 with probability `p_m`; then scoring and storing as in step 1.
//! 3. The stored rule with the highest fitness is decoded into the tree.
//!
//! Where the text is open, the choices are written where they are made: the base multiplier
//! of an object is 1 ([`dictionary`]); the assist functions' reading of "occur before" and
//! "appear" for sub-rules ([`fitness`]); DEAP's roulette on fitness that may be negative, the 2:1:1
//! constraint draw of the mutation, uniform constraints for new individuals ([`operators`]);
//! and, below, that crossover and mutation apply to all of the next population (DEAP's
//! `varAnd`), that a population keeps exactly `k` individuals (700 + 150 + 150), that a rule
//! already stored is not stored again, and that when no rule ever passes the threshold the
//! best individual ever scored is decoded instead.
//!
//! Every random draw comes from one [`ChaCha8Rng`] seeded by [`GaConfig::seed`], so a run is
//! the same on every machine.

pub(crate) mod dictionary;
pub(crate) mod fitness;
pub(crate) mod operators;

pub use fitness::Fitness;

use super::demos::Demonstrations;
use super::LearnError;
use crate::task::Tree;
use dictionary::{Dictionary, Rule};
use fitness::Prepared;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The parameters of one GA run; the defaults are the dissertation's (section 9.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaConfig {
    /// Population size `k` (1000).
    pub population: usize,
    /// Generations after the first, `MAX_ITERS` (20).
    pub max_iters: usize,
    /// Crossover probability `p_c` (0.8).
    pub crossover: f64,
    /// Mutation probability `p_m` (0.4).
    pub mutation: f64,
    /// The fitness to score with (as written by default).
    pub fitness: Fitness,
    /// The seed of the run.
    pub seed: u64,
}

impl Default for GaConfig {
    fn default() -> Self {
        GaConfig {
            population: 1000,
            max_iters: 20,
            crossover: 0.8,
            mutation: 0.4,
            fitness: Fitness::AsWritten,
            seed: 0,
        }
    }
}

/// Where a run stands after one generation, for progress displays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GaProgress {
    /// The generation just scored: 0 for the initial population, up to `max_iters`.
    pub generation: usize,
    /// Generations in the run, the initial one included.
    pub generations: usize,
    /// Highest fitness stored in the dictionary so far.
    pub best_fitness: Option<i128>,
    /// Numbers the dictionary gives out (objects and stored rules).
    pub dictionary: usize,
}

/// The result of a GA run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GaOutcome {
    /// The decoded best rule, in canonical form (it may leave objects out).
    pub tree: Tree,
    /// Its fitness.
    pub fitness: i128,
    /// Whether the rule came from the dictionary (false: no rule passed the threshold).
    pub from_dictionary: bool,
    /// Size of the dictionary at the end (objects and stored rules).
    pub dictionary: usize,
}

/// Runs the GA on the demonstrations; `progress` is called after every generation.
pub fn learn_ga(
    demos: &Demonstrations,
    config: &GaConfig,
    progress: &mut dyn FnMut(&GaProgress),
) -> Result<GaOutcome, LearnError> {
    demos.check()?;
    let ids = demos.good_objects();
    if ids.len() > 64 {
        return Err(LearnError::TooManyObjects { count: ids.len() });
    }
    if ids.len() < 2 {
        return Err(LearnError::NoTreeForGoods {
            reason: "the GA combines two or more objects; the good demonstrations have one".into(),
        });
    }
    let index = |id: &u32| ids.binary_search(id).ok().map(|i| i as u8);
    let good: Vec<Prepared> = demos
        .good
        .iter()
        .map(|g| Prepared::new(&g.iter().filter_map(index).collect::<Vec<u8>>()))
        .collect();
    // Objects that no good demonstration has are no dictionary entry; such a bad demonstration
    // keeps its other objects (no rule can cover the missing one).
    let bad: Vec<Prepared> = demos
        .bad
        .iter()
        .map(|b| Prepared::new(&b.iter().filter_map(index).collect::<Vec<u8>>()))
        .collect();
    let thresh = good.len() as i128;
    let k = config.population.max(2);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut dict = Dictionary::new(ids.len());
    let mut best_seen: Option<(Rule, i128)> = None;

    let mut evaluate = |dict: &mut Dictionary, population: &[Rule]| -> Vec<(Rule, i128)> {
        population
            .iter()
            .map(|rule| {
                let f = match dict.cached(rule) {
                    Some(f) => f,
                    None => {
                        let f = fitness::score(dict, rule, &good, &bad, config.fitness);
                        dict.store(*rule, f, f > thresh);
                        f
                    }
                };
                if best_seen.is_none_or(|(_, b)| f > b) {
                    best_seen = Some((*rule, f));
                }
                (*rule, f)
            })
            .collect()
    };

    let generations = config.max_iters + 1;
    let initial: Vec<Rule> = (0..k)
        .map(|_| operators::new_individual(&mut rng, ids.len()))
        .collect();
    let mut scored = evaluate(&mut dict, &initial);
    progress(&GaProgress {
        generation: 0,
        generations,
        best_fitness: dict.best().map(|b| b.1),
        dictionary: dict.len(),
    });

    let selected = (k * 7).div_ceil(10);
    let from_dictionary = (k - selected) / 2;
    let from_objects = k - selected - from_dictionary;
    for generation in 1..=config.max_iters {
        let mut next: Vec<Rule> = operators::roulette(&mut rng, &scored, selected)
            .into_iter()
            .map(|(rule, _)| rule)
            .collect();
        for _ in 0..from_dictionary {
            next.push(operators::new_individual(&mut rng, dict.len()));
        }
        for _ in 0..from_objects {
            next.push(operators::new_individual(&mut rng, ids.len()));
        }
        let mut i = 1;
        while i < next.len() {
            if rand::Rng::random::<f64>(&mut rng) < config.crossover {
                let (head, tail) = next.split_at_mut(i);
                operators::one_point_crossover(&mut rng, &mut head[i - 1], &mut tail[0]);
            }
            i += 2;
        }
        let numbers = dict.len();
        for rule in &mut next {
            if rand::Rng::random::<f64>(&mut rng) < config.mutation {
                operators::mutate(&mut rng, rule, numbers);
            }
        }
        scored = evaluate(&mut dict, &next);
        progress(&GaProgress {
            generation,
            generations,
            best_fitness: dict.best().map(|b| b.1),
            dictionary: dict.len(),
        });
    }

    let (rule, fitness, from_dictionary) = match dict.best() {
        Some((rule, f)) => (rule, f, true),
        None => {
            let (rule, f) = best_seen.ok_or(LearnError::NoGoodDemonstrations)?;
            (rule, f, false)
        }
    };
    let tree = Tree::new(super::canonical(&dict.decode(&rule, &ids)));
    Ok(GaOutcome {
        tree,
        fitness,
        from_dictionary,
        dictionary: dict.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure_9_3() -> Demonstrations {
        Demonstrations::new(
            vec![vec![0, 1], vec![2, 3], vec![1, 0]],
            vec![vec![2, 1, 0, 3]],
        )
    }

    #[test]
    fn a_run_is_reproducible() {
        let config = GaConfig {
            population: 200,
            max_iters: 5,
            seed: 7,
            ..GaConfig::default()
        };
        let a = learn_ga(&figure_9_3(), &config, &mut |_| {}).unwrap();
        let b = learn_ga(&figure_9_3(), &config, &mut |_| {}).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn progress_reports_every_generation() {
        let config = GaConfig {
            population: 50,
            max_iters: 3,
            ..GaConfig::default()
        };
        let mut seen = Vec::new();
        learn_ga(&figure_9_3(), &config, &mut |p| seen.push(p.generation)).unwrap();
        assert_eq!(seen, vec![0, 1, 2, 3]);
    }

    #[test]
    fn fitness_follows_equations_9_1_to_9_3() {
        let demos = figure_9_3();
        let good: Vec<Prepared> = demos
            .good
            .iter()
            .map(|g| Prepared::new(&as_u8(g)))
            .collect();
        let bad: Vec<Prepared> = demos.bad.iter().map(|b| Prepared::new(&as_u8(b))).collect();
        let mut dict = Dictionary::new(4);
        use crate::learn::language::Op;
        let then01 = Rule {
            left: 0,
            op: Op::Then,
            right: 1,
        };
        // Fits (0, 1) only; multiplier (1 + 1) * 4.
        assert_eq!(
            fitness::score(&dict, &then01, &good, &bad, Fitness::AsWritten),
            8
        );
        // Corrected: (1, 0) has its objects and does not fit, so it counts as bad; (2, 3)
        // has none of them and counts as nothing: (1 - 1) * 8.
        assert_eq!(
            fitness::score(&dict, &then01, &good, &bad, Fitness::Corrected),
            0
        );
        let and01 = Rule {
            left: 0,
            op: Op::And,
            right: 1,
        };
        let then23 = Rule {
            left: 2,
            op: Op::Then,
            right: 3,
        };
        dict.store(and01, 4, true);
        dict.store(then23, 8, true);
        let or = Rule {
            left: 4,
            op: Op::Or,
            right: 5,
        };
        // Fits all three goods; the bad (2, 1, 0, 3) has both sides. Multiplier (2 + 8) * 1.
        assert_eq!(
            fitness::score(&dict, &or, &good, &bad, Fitness::AsWritten),
            30
        );
        let dup = Rule {
            left: 4,
            op: Op::And,
            right: 0,
        };
        assert_eq!(
            fitness::score(&dict, &dup, &good, &bad, Fitness::AsWritten),
            0
        );
        assert_eq!(
            dict.decode(&or, &[0, 1, 2, 3]).to_string(),
            "(OR (AND 0 1) (THEN 2 3))"
        );
    }

    fn as_u8(v: &[u32]) -> Vec<u8> {
        v.iter().map(|&x| x as u8).collect()
    }
}
