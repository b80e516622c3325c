//! The GA's operators: new individuals, roulette selection, one-point crossover and the
//! mutation of algorithm 20.

use super::dictionary::Rule;
use crate::learn::language::Op;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A constraint for a new individual: THEN, AND and OR equally likely (the text does not say
/// how the initial population draws constraints; uniform is our choice).
pub(crate) fn any_constraint(rng: &mut ChaCha8Rng) -> Op {
    match rng.random_range(0..3) {
        0 => Op::Then,
        1 => Op::And,
        _ => Op::Or,
    }
}

/// The constraint of a mutation: "THEN 66%, AND 33%, OR 33%" (algorithm 20) sums to 132%; we
/// keep its proportions, 2 : 1 : 1, so THEN half the time.
pub(crate) fn mutated_constraint(rng: &mut ChaCha8Rng) -> Op {
    match rng.random_range(0..4) {
        0 | 1 => Op::Then,
        2 => Op::And,
        _ => Op::Or,
    }
}

/// A new individual whose numbers are two different numbers below `numbers` (lines 1, 13
/// and 14 of algorithm 19). Needs `numbers >= 2`.
pub(crate) fn new_individual(rng: &mut ChaCha8Rng, numbers: usize) -> Rule {
    let left = rng.random_range(0..numbers);
    let mut right = rng.random_range(0..numbers - 1);
    if right >= left {
        right += 1;
    }
    Rule {
        left,
        op: any_constraint(rng),
        right,
    }
}

/// Roulette selection of `k` individuals (line 11), as DEAP's `selRoulette` does it: the
/// individuals sorted by fitness, best first; for each draw `u` uniform in `[0, sum of
/// fitness)`, the first individual at which the running sum of fitness exceeds `u`. DEAP
/// assumes fitness above zero; equation 9.1 goes negative, and then DEAP's loop can fall
/// through without choosing anyone: we take the best individual there (DEAP would return a
/// smaller population). With negative fitness in the population this favours the top of the
/// ranking strongly, which is also how "select top 70%" reads.
pub(crate) fn roulette(
    rng: &mut ChaCha8Rng,
    population: &[(Rule, i128)],
    k: usize,
) -> Vec<(Rule, i128)> {
    let mut sorted: Vec<(Rule, i128)> = population.to_vec();
    sorted.sort_by_key(|p| std::cmp::Reverse(p.1));
    let Some(&best) = sorted.first() else {
        return Vec::new();
    };
    let sum: f64 = sorted.iter().map(|p| p.1 as f64).sum();
    let mut chosen = Vec::with_capacity(k);
    for _ in 0..k {
        let u = rng.random::<f64>() * sum;
        let mut acc = 0.0;
        let mut pick = best;
        for ind in &sorted {
            acc += ind.1 as f64;
            if acc > u {
                pick = *ind;
                break;
            }
        }
        chosen.push(pick);
    }
    chosen
}

/// DEAP's `cxOnePoint` on the three genes (left, constraint, right): a cut after the first or
/// the second gene, tails swapped.
pub(crate) fn one_point_crossover(rng: &mut ChaCha8Rng, a: &mut Rule, b: &mut Rule) {
    if rng.random_range(1..3) == 1 {
        std::mem::swap(&mut a.op, &mut b.op);
    }
    std::mem::swap(&mut a.right, &mut b.right);
}

/// Algorithm 20. `pos` is drawn from 0..4: 0 mutates the left number, 2 the right number,
/// 1 and 3 the constraint (so 25% / 25% / 50%, as the text says). A new number is drawn from
/// the whole dictionary until it differs from both numbers of the individual; when the
/// dictionary has no third number, the individual is left as it is.
pub(crate) fn mutate(rng: &mut ChaCha8Rng, rule: &mut Rule, numbers: usize) {
    let pos = rng.random_range(0..4);
    let distinct = if rule.left == rule.right { 1 } else { 2 };
    let draw = |rng: &mut ChaCha8Rng, rule: &Rule| -> Option<usize> {
        if numbers <= distinct {
            return None;
        }
        loop {
            let m = rng.random_range(0..numbers);
            if m != rule.left && m != rule.right {
                return Some(m);
            }
        }
    };
    match pos {
        0 => {
            if let Some(m) = draw(rng, rule) {
                rule.left = m;
            }
        }
        2 => {
            if let Some(m) = draw(rng, rule) {
                rule.right = m;
            }
        }
        _ => rule.op = mutated_constraint(rng),
    }
}
