//! The intent goal on seeded sets of synthetic reaches (deterministic, not timed): the
//! whole-path method (`bayes-path`) names the right object before half of the reach in at
//! least 95 % of the trials when objects stand 10 cm or more apart, with at least 98 % of its
//! first decisions right; it is ahead of the latest-point Bayesian method, which is ahead of
//! the dissertation's, and stays ahead of it on paths bowing twice as much as it expects.
//!
//! `cargo test -p grove-agents --test intent_evaluation -- --nocapture` prints the tables.

use grove_agents::intent::evaluate::{evaluate, first_decision, EvalConfig, Evaluation, Trial};
use grove_agents::intent::{Method, PersonConfig, SimulatedPerson, Target, Tracker};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

fn cell(e: &Evaluation, method: Method, spacing: f64) -> &grove_agents::intent::evaluate::Cell {
    match e.cell(method, spacing) {
        Some(c) => c,
        None => panic!("no cell for {method} at {spacing} m\n{}", e.table()),
    }
}

#[test]
fn bayes_path_meets_the_goal_from_ten_centimetres() {
    let config = EvalConfig {
        trials: 2000,
        seed: 11,
        ..EvalConfig::default()
    };
    let e = evaluate(&config, &Method::ALL);
    println!("{}", e.table());
    for spacing in [0.10, 0.15, 0.20] {
        let path = cell(&e, Method::BayesPath, spacing);
        assert!(
            path.by_half() >= 95.0,
            "bayes-path at {spacing} m: {:.1} % right before half of the reach\n{}",
            path.by_half(),
            e.table()
        );
        assert!(path.accuracy() >= 98.0, "{}", e.table());
        assert_eq!(path.undecided, 0, "{}", e.table());
        // The latest-point method: the goal from 15 cm, ahead of the dissertation's.
        let bayes = cell(&e, Method::Bayes, spacing);
        let theirs = cell(&e, Method::Dissertation, spacing);
        assert!(bayes.by_half() > theirs.by_half() + 20.0, "{}", e.table());
        assert!(bayes.accuracy() >= 95.0, "{}", e.table());
        let goal = if spacing < 0.15 { 85.0 } else { 95.0 };
        assert!(bayes.by_half() >= goal, "{}", e.table());
        assert!(path.by_half() >= bayes.by_half(), "{}", e.table());
    }
    // At 10 cm the whole path is clearly ahead of the latest point.
    let (path, bayes) = (
        cell(&e, Method::BayesPath, 0.10),
        cell(&e, Method::Bayes, 0.10),
    );
    assert!(path.by_half() > bayes.by_half() + 2.0, "{}", e.table());
    // Closer objects are harder for every method: never better at 5 cm than at 20 cm.
    for method in Method::ALL {
        let (near, far) = (cell(&e, method, 0.05), cell(&e, method, 0.20));
        assert!(near.by_half() <= far.by_half(), "{method}\n{}", e.table());
    }
}

#[test]
fn a_different_seed_gives_different_trials_but_the_same_goal() {
    let run = |seed| {
        evaluate(
            &EvalConfig {
                spacings: vec![0.10],
                trials: 1000,
                seed,
                ..EvalConfig::default()
            },
            &[Method::Bayes, Method::BayesPath],
        )
    };
    let (a, b) = (run(2), run(3));
    assert_ne!(a.cells[1].times, b.cells[1].times);
    for e in [a, b] {
        assert!(e.cells[0].by_half() >= 85.0, "{}", e.table());
        assert!(e.cells[1].by_half() >= 95.0, "{}", e.table());
        assert!(e.cells[1].accuracy() >= 98.0, "{}", e.table());
    }
}

/// Paths bowing twice as much as both Bayesian methods expect (κ = 0.04): worse for both,
/// but the whole path stays ahead of the latest point, and both ahead of the dissertation's.
#[test]
fn twice_the_bow_hurts_but_keeps_the_order() {
    let mut config = EvalConfig {
        spacings: vec![0.10, 0.20],
        trials: 1000,
        seed: 5,
        ..EvalConfig::default()
    };
    config.person.curvature = 0.04;
    let e = evaluate(&config, &Method::ALL);
    println!("{}", e.table());
    for spacing in [0.10, 0.20] {
        let path = cell(&e, Method::BayesPath, spacing);
        let bayes = cell(&e, Method::Bayes, spacing);
        let theirs = cell(&e, Method::Dissertation, spacing);
        assert!(path.by_half() > bayes.by_half(), "{}", e.table());
        assert!(path.accuracy() > theirs.accuracy(), "{}", e.table());
        assert!(bayes.by_half() > theirs.by_half(), "{}", e.table());
    }
}

/// Three objects one behind the other, 10 cm apart along the reach (the evaluation's row stands
/// across it): the hand going for a near one is on the line to the far ones all the way, and
/// only its stopping there tells them apart. Every reach gets decided, nearly always rightly.
#[test]
fn objects_one_behind_the_other_are_told_apart_by_where_the_hand_stops() {
    let trials = 500;
    let (mut right, mut undecided) = (0, 0);
    for k in 0..trials {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(k);
        let targets: Vec<Target> = (0..3)
            .map(|i| {
                let y = -0.1 + 0.1 * f64::from(i);
                Target::new(format!("o{i}"), Vector3::new(0.0, y, 0.05))
            })
            .collect();
        let goal = rng.random_range(0..3);
        let start = Vector3::new(rng.random_range(-0.1..0.1), -0.5, 0.1);
        let mut person = SimulatedPerson::new(start, PersonConfig::default(), rng.random());
        let reach = person.reach(targets[goal].position, 0.0);
        let samples = Tracker::default().sample(&reach, 0.0, reach.end() + 0.5, &mut rng);
        let trial = Trial {
            targets,
            goal,
            samples,
            onset: reach.onset,
            duration: reach.duration,
        };
        match first_decision(Method::BayesPath, &trial) {
            Some((object, _)) if object == goal => right += 1,
            Some(_) => {}
            None => undecided += 1,
        }
    }
    assert_eq!(undecided, 0);
    assert!(right * 100 >= trials * 95, "{right} of {trials} right");
}
