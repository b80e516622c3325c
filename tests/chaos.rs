//! The chaos property test: random trees, teams of 1–6 robots, message delays, losses and
//! duplicates, node actors that panic, one or two agents killed at random times and a late
//! joiner — every run judged by the independent checker: no violation, and the task finished
//! whenever a capable agent survived. `CHAOS_CASES` sets the number of cases (300 by default).

use grove_agents::chaos::ChaosCase;

#[test]
fn chaos_breaks_no_constraint_and_every_survivable_run_finishes() {
    let cases: u64 = std::env::var("CHAOS_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let mut failures = Vec::new();
    let (mut kills, mut lates, mut lossy, mut panicky, mut completed) = (0, 0, 0, 0, 0);
    for seed in 0..cases {
        let case = ChaosCase::from_seed(seed);
        kills += usize::from(!case.kills.is_empty());
        lates += usize::from(case.late.is_some());
        lossy += usize::from(case.drop > 0.0 || case.duplicate > 0.0);
        panicky += usize::from(case.node_panics > 0.0);
        let outcome = case.run();
        completed += usize::from(outcome.completed);
        if !outcome.ok() {
            failures.push(format!(
                "{}\n  {}\n  stall: {:?}",
                case.describe(),
                outcome.violations.join("\n  "),
                outcome.stall
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The cases really exercise every fault.
    let n = cases as usize;
    assert!(kills > n / 3 && lates > n / 4 && lossy > n / 3 && panicky > n / 5);
    assert!(completed > n / 2, "{completed} of {n} completed");
}
