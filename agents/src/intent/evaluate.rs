//! Both methods side by side on synthetic reaches: a row of objects at a given spacing, a
//! simulated person reaching for one of them (minimum-jerk, with noise in the path and the
//! timing, seen by a noisy 30 Hz tracker), and each method's first decision — whether it is
//! right, and how early it comes as a fraction of the reach's time (0 = the hand starts
//! moving, 1 = it arrives; before the onset counts as negative).
//!
//! Every method sees the very same samples; a trial's world comes from its seed alone.

use super::reach::{PersonConfig, SimulatedPerson, Tracker};
use super::{HandSample, Method, Target};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write;

/// What to evaluate on.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalConfig {
    /// Distances between neighbouring objects of the row (metres).
    pub spacings: Vec<f64>,
    /// How many objects stand in the row.
    pub objects: usize,
    /// Trials per spacing.
    pub trials: u32,
    /// The seed of the whole set.
    pub seed: u64,
    /// How far (metres) the row stands from the hand's mean start.
    pub distance: f64,
    /// How the person moves.
    pub person: PersonConfig,
    /// How the hand is seen.
    pub tracker: Tracker,
}

impl Default for EvalConfig {
    /// Five objects 5, 10, 15 and 20 cm apart, 0.4 m from the hand, 200 trials each, seed 1.
    fn default() -> EvalConfig {
        EvalConfig {
            spacings: vec![0.05, 0.10, 0.15, 0.20],
            objects: 5,
            trials: 200,
            seed: 1,
            distance: 0.4,
            person: PersonConfig::default(),
            tracker: Tracker::default(),
        }
    }
}

/// One synthetic reach: the objects, which one the person goes for, the samples, and when the
/// motion starts and how long it lasts.
#[derive(Clone, Debug)]
pub struct Trial {
    /// The row of objects.
    pub targets: Vec<Target>,
    /// The object reached for.
    pub goal: usize,
    /// The tracked hand, from before the onset to a little after the arrival.
    pub samples: Vec<HandSample>,
    /// When the hand starts moving.
    pub onset: f64,
    /// How long the reach takes.
    pub duration: f64,
}

/// The trial of `config` with this spacing and number (deterministic).
pub fn trial(config: &EvalConfig, spacing: f64, number: u32) -> Trial {
    let seed = config
        .seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add((spacing * 1e4).round() as u64 * 1_000_003)
        .wrapping_add(u64::from(number));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = config.objects.max(1);
    let centre = Vector3::new(
        rng.random_range(-0.1..0.1),
        rng.random_range(-0.05..0.05),
        0.05,
    );
    let targets: Vec<Target> = (0..n)
        .map(|k| {
            let x = (k as f64 - (n - 1) as f64 / 2.0) * spacing;
            Target::new(
                format!("object{}", k + 1),
                centre + Vector3::new(x, 0.0, 0.0),
            )
        })
        .collect();
    let start = Vector3::new(
        rng.random_range(-0.1..0.1),
        -config.distance + rng.random_range(-0.03..0.03),
        0.10 + rng.random_range(-0.02..0.02),
    );
    let goal = rng.random_range(0..n);
    let mut person = SimulatedPerson::new(start, config.person, rng.random());
    let reach = person.reach(targets[goal].position, 0.0);
    let samples = config
        .tracker
        .sample(&reach, 0.0, reach.end() + 0.2, &mut rng);
    Trial {
        targets,
        goal,
        samples,
        onset: reach.onset,
        duration: reach.duration,
    }
}

/// A method's first decision on a trial: the object and the fraction of the reach's time at
/// which it came; `None` if it never decided.
pub fn first_decision(method: Method, trial: &Trial) -> Option<(usize, f64)> {
    first_decision_of(method.recognizer(trial.targets.clone()), trial)
}

/// The first decision of a given recogniser (made for `trial.targets`), for trying settings.
pub fn first_decision_of(
    mut r: Box<dyn super::IntentRecognizer>,
    trial: &Trial,
) -> Option<(usize, f64)> {
    trial.samples.iter().find_map(|s| {
        r.observe(s)
            .map(|i| (i, (s.t - trial.onset) / trial.duration))
    })
}

/// How one method did at one spacing.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The method.
    pub method: Method,
    /// The spacing (metres).
    pub spacing: f64,
    /// Trials run.
    pub trials: u32,
    /// First decisions that named the right object.
    pub correct: u32,
    /// … of them, made within the first third of the reach.
    pub correct_by_third: u32,
    /// … of them, made before half of the reach.
    pub correct_by_half: u32,
    /// Trials without any decision.
    pub undecided: u32,
    /// When the right first decisions came, sorted (fractions of the reach).
    pub times: Vec<f64>,
}

impl Cell {
    fn percent(&self, n: u32) -> f64 {
        100.0 * f64::from(n) / f64::from(self.trials.max(1))
    }

    /// The share of trials whose first decision was right (%).
    pub fn accuracy(&self) -> f64 {
        self.percent(self.correct)
    }

    /// The share right within the first third of the reach (%).
    pub fn by_third(&self) -> f64 {
        self.percent(self.correct_by_third)
    }

    /// The share right before half of the reach (%).
    pub fn by_half(&self) -> f64 {
        self.percent(self.correct_by_half)
    }

    /// The median time of the right first decisions (fraction of the reach), if any.
    pub fn median_time(&self) -> Option<f64> {
        if self.times.is_empty() {
            None
        } else {
            Some(self.times[self.times.len() / 2])
        }
    }
}

/// All cells of an evaluation, spacing by spacing, methods in the order asked.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The configuration it ran.
    pub config: EvalConfig,
    /// One cell per spacing and method.
    pub cells: Vec<Cell>,
}

/// Runs every method on the same trials.
pub fn evaluate(config: &EvalConfig, methods: &[Method]) -> Evaluation {
    let mut cells = Vec::new();
    for &spacing in &config.spacings {
        let mut row: Vec<Cell> = methods
            .iter()
            .map(|&method| Cell {
                method,
                spacing,
                trials: 0,
                correct: 0,
                correct_by_third: 0,
                correct_by_half: 0,
                undecided: 0,
                times: Vec::new(),
            })
            .collect();
        for number in 0..config.trials {
            let t = trial(config, spacing, number);
            for cell in &mut row {
                cell.trials += 1;
                match first_decision(cell.method, &t) {
                    None => cell.undecided += 1,
                    Some((object, when)) if object == t.goal => {
                        cell.correct += 1;
                        if when <= 1.0 / 3.0 {
                            cell.correct_by_third += 1;
                        }
                        if when < 0.5 {
                            cell.correct_by_half += 1;
                        }
                        cell.times.push(when);
                    }
                    Some(_) => {}
                }
            }
        }
        for cell in &mut row {
            cell.times.sort_by(f64::total_cmp);
        }
        cells.extend(row);
    }
    Evaluation {
        config: config.clone(),
        cells,
    }
}

impl Evaluation {
    /// The cell of `method` at `spacing`.
    pub fn cell(&self, method: Method, spacing: f64) -> Option<&Cell> {
        self.cells
            .iter()
            .find(|c| c.method == method && (c.spacing - spacing).abs() < 1e-9)
    }

    /// The results as a Markdown table.
    pub fn table(&self) -> String {
        let c = &self.config;
        let mut out = format!(
            "{} objects in a row, {:.2} m from the hand, paths bowing by {:.1} % of their length, {} Hz tracker with {:.1} mm of noise, {} trials per spacing, seed {}\n\n",
            c.objects,
            c.distance,
            c.person.curvature * 100.0,
            c.tracker.rate_hz,
            c.tracker.noise * 1000.0,
            c.trials,
            c.seed
        );
        out.push_str(
            "| spacing | method | first decision right | right ≤ 1/3 of the reach | right < 1/2 of the reach | median time (right) | undecided |\n",
        );
        out.push_str("|---|---|---|---|---|---|---|\n");
        for cell in &self.cells {
            let median = cell
                .median_time()
                .map_or_else(|| "–".to_string(), |m| format!("{m:.2}"));
            let _ = writeln!(
                out,
                "| {:.0} cm | {} | {:.1} % | {:.1} % | {:.1} % | {} | {:.1} % |",
                cell.spacing * 100.0,
                cell.method,
                cell.accuracy(),
                cell.by_third(),
                cell.by_half(),
                median,
                cell.percent(cell.undecided)
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trials_are_deterministic_and_differ() {
        let c = EvalConfig::default();
        let (a, b) = (trial(&c, 0.1, 3), trial(&c, 0.1, 3));
        assert_eq!(a.samples, b.samples);
        assert_eq!(a.goal, b.goal);
        assert_ne!(trial(&c, 0.1, 4).samples, a.samples);
        assert_eq!(a.targets.len(), 5);
        assert!(((a.targets[1].position - a.targets[0].position).norm() - 0.1).abs() < 1e-12);
        // The track covers the whole reach and ends at the goal.
        let last = a.samples.last().map(|s| s.hand).unwrap_or_default();
        assert!((last - a.targets[a.goal].position).norm() < 0.02);
        assert!(a.samples.first().is_some_and(|s| s.t < a.onset));
    }

    #[test]
    fn table_has_one_row_per_cell() {
        let c = EvalConfig {
            spacings: vec![0.1, 0.2],
            trials: 4,
            ..EvalConfig::default()
        };
        let e = evaluate(&c, &[Method::Dissertation, Method::Bayes]);
        assert_eq!(e.cells.len(), 4);
        assert!(e.cells.iter().all(|c| c.trials == 4));
        assert_eq!(e.table().lines().filter(|l| l.starts_with("| ")).count(), 5);
        assert!(e.cell(Method::Bayes, 0.2).is_some());
        assert!(e.cell(Method::DissertationMotion, 0.2).is_none());
    }
}
