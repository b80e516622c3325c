//! Teams of people and robots at one table (chapter 6, and future work 10.2.2): who is in the
//! team (`--robots human,baxter`), where everyone stands, the world they share, the collision
//! dialogue robots hold with people, and a run that reports the smallest hand separation.
//!
//! Everyone stands evenly around the table in the order given (the first at −y), people as
//! well as robots. People are named `human-N` and robots after their profile, N being the
//! position in the team (`human-1`, `baxter-2`).

use crate::human::{HumanConfig, PersonBody, SimHuman, Spot};
use crate::profile::{CapabilityProfile, BUILTIN_PROFILES};
use crate::safety::{Hands, SafeBody, Separation, SsmConfig};
use crate::scenario::{
    build_world, check_task, place_robots, ObjectSpec, ProfileSpec, RobotSpec, Scenario,
    ScenarioError, BASE_RADIUS,
};
use crate::world::{lock, Metric, World};
use grove_dialogue::person::{talk_with, Person, PersonError};
use grove_dialogue::{Answer, Collision, CollisionOutcome};
use grove_framework::runtime::human::{CollisionCall, CollisionJudge};
use grove_framework::runtime::{BoxFuture, RunError, RunReport, Team};
use grove_framework::task::{Path, Tree};
use grove_framework::trace::{Event, EventKind};
use grove_nodes::{standard_behaviours, standard_rules, Weights};
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::f32::consts::PI;
use std::sync::Arc;
use std::time::Duration;

/// The word `--robots` and scenario files use for a person.
pub const HUMAN: &str = "human";

/// One member of a mixed team, before the world is built.
#[derive(Clone, Debug)]
pub enum MemberSpec {
    /// A person (their name).
    Person(String),
    /// A robot.
    Robot(RobotSpec),
}

impl MemberSpec {
    /// The member's name.
    pub fn name(&self) -> String {
        match self {
            MemberSpec::Person(n) => n.clone(),
            MemberSpec::Robot(r) => r.name.clone().unwrap_or_default(),
        }
    }
}

/// Whether a `--robots` value names a person (`human,baxter`).
pub fn has_people(arg: &str) -> bool {
    arg.split(',').any(|w| w.trim() == HUMAN)
}

/// Reads `--robots` with people in it: `human,baxter` → `human-1`, `baxter-2`.
pub fn team_from_arg(arg: &str) -> Result<Vec<MemberSpec>, ScenarioError> {
    let known = format!("{HUMAN}, {}", BUILTIN_PROFILES.join(", "));
    arg.split(',')
        .enumerate()
        .map(|(i, word)| {
            let word = word.trim();
            let name = format!("{word}-{}", i + 1);
            if word == HUMAN {
                Ok(MemberSpec::Person(name))
            } else if CapabilityProfile::builtin(word).is_some() {
                Ok(MemberSpec::Robot(RobotSpec {
                    name: Some(name),
                    profile: Some(ProfileSpec::Named(word.to_string())),
                    base: None,
                }))
            } else {
                Err(ScenarioError::Robots {
                    given: arg.to_string(),
                    known: known.clone(),
                })
            }
        })
        .collect()
}

/// A scenario file's team with people in it: a robot whose profile is `human` is a person
/// (its `base` is where they stand).
pub fn team_from_scenario(scenario: &Scenario) -> Vec<(MemberSpec, Option<[f32; 3]>)> {
    scenario
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| match &r.profile {
            Some(ProfileSpec::Named(p)) if p == HUMAN => (
                MemberSpec::Person(
                    r.name
                        .clone()
                        .unwrap_or_else(|| format!("{HUMAN}-{}", i + 1)),
                ),
                r.base,
            ),
            _ => (MemberSpec::Robot(r.clone()), r.base),
        })
        .collect()
}

/// Whether a scenario's team has a person in it.
pub fn scenario_has_people(scenario: &Scenario) -> bool {
    scenario
        .robots
        .iter()
        .any(|r| matches!(&r.profile, Some(ProfileSpec::Named(p)) if p == HUMAN))
}

/// What a person goes for, in order: `--person FILE`, a list of object names (for the first
/// person) or a map from person names to lists.
pub fn read_orders(text: &str, origin: &str) -> Result<BTreeMap<String, Vec<String>>, String> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Orders {
        One(Vec<String>),
        Each(BTreeMap<String, Vec<String>>),
    }
    let parsed: Orders = serde_saphyr::from_str(text).map_err(|e| {
        format!("{origin}: not a list of object names, nor a map from people to such lists: {e}")
    })?;
    Ok(match parsed {
        Orders::One(list) => BTreeMap::from([(String::new(), list)]),
        Orders::Each(map) => map,
    })
}

/// Where the person named `name` is in the team, as a member.
#[derive(Clone, Debug)]
enum Seat {
    Person { hand: usize, spot: Spot },
    Robot { index: usize },
}

/// A task ready to run with people and robots.
#[derive(Clone, Debug)]
pub struct HumanSetup {
    /// The task.
    pub tree: Tree,
    /// The world at the start (robots only; people are not in it but for their hands).
    pub world: World,
    /// Equation 7.1's weights.
    pub weights: Weights,
    /// The members in order: names and seats.
    seats: Vec<(String, Seat)>,
    /// Each person's order of objects, by name (empty: nearest first).
    pub orders: BTreeMap<String, Vec<String>>,
    /// How people move and are watched.
    pub config: HumanConfig,
    /// The robots' speed and separation monitoring.
    pub ssm: SsmConfig,
    /// The seed of the people's noise.
    pub seed: u64,
}

/// What a run with people gives back.
#[derive(Debug)]
pub struct HumanRun {
    /// The run's report (its trace has the `separation` lines at its end).
    pub report: RunReport,
    /// The world as the run left it.
    pub world: World,
    /// Each robot's measured separation from people's hands.
    pub separation: Vec<(String, Separation)>,
    /// The monitor's settings.
    pub ssm: SsmConfig,
}

impl HumanRun {
    /// One `separation` line per robot, at the run's end:
    /// `{"t":..,"agent":"baxter-2","path":[],"event":"separation","min":0.31,"stop":0.1,"slow":0.3}`
    /// (`min` is `null` when no hand ever came near a moving arm).
    pub fn separation_events(&self) -> Vec<Event> {
        self.separation
            .iter()
            .map(|(name, s)| {
                let mut fields = Map::new();
                let round = |x: f64| (x * 1e4).round() / 1e4;
                let num = |x: f64| {
                    if x.is_finite() {
                        json!(round(x))
                    } else {
                        Value::Null
                    }
                };
                fields.insert("min".into(), num(s.min_moving));
                fields.insert("min_seen".into(), num(s.min_seen));
                fields.insert("stop".into(), json!(self.ssm.stop));
                fields.insert("slow".into(), json!(self.ssm.slow));
                fields.insert("stops".into(), json!(s.stops));
                fields.insert("slowed".into(), json!(s.slowed));
                Event {
                    t: self.report.makespan,
                    agent: name.clone(),
                    path: Path::root(),
                    kind: EventKind::Note {
                        event: "separation".into(),
                        fields,
                    },
                }
            })
            .collect()
    }

    /// The smallest separation of any robot while its arm moved (infinite with no hand near).
    pub fn min_separation(&self) -> f64 {
        self.separation
            .iter()
            .map(|(_, s)| s.min_moving)
            .fold(f64::INFINITY, f64::min)
    }
}

impl HumanSetup {
    /// A task in the default world generated from `seed`, with `team` standing around it.
    pub fn generated(
        tree: Tree,
        team: &[MemberSpec],
        seed: u64,
        metric: Metric,
    ) -> Result<HumanSetup, ScenarioError> {
        let seated: Vec<(MemberSpec, Option<[f32; 3]>)> =
            team.iter().map(|m| (m.clone(), None)).collect();
        HumanSetup::build(tree, &seated, &[], seed, weights_for(None, metric))
    }

    /// A scenario file's task and world, with `team` (from `--robots`) or the file's own.
    pub fn from_scenario(
        scenario: &Scenario,
        origin: &str,
        team: Option<&[MemberSpec]>,
        seed: Option<u64>,
        metric: Metric,
    ) -> Result<HumanSetup, ScenarioError> {
        scenario.check_numbers().map_err(|e| e.in_file(origin))?;
        let tree = scenario.tree(origin)?;
        let seated = match team {
            Some(t) => t.iter().map(|m| (m.clone(), None)).collect(),
            None => team_from_scenario(scenario),
        };
        let seed = seed.or(scenario.seed).unwrap_or(1);
        HumanSetup::build(
            tree,
            &seated,
            &scenario.objects,
            seed,
            scenario.weights(metric),
        )
        .map_err(|e| e.in_file(origin))
    }

    fn build(
        tree: Tree,
        team: &[(MemberSpec, Option<[f32; 3]>)],
        objects: &[ObjectSpec],
        seed: u64,
        weights: Weights,
    ) -> Result<HumanSetup, ScenarioError> {
        check_task(&tree)?;
        let n = team.len();
        if n == 0 {
            return Err(ScenarioError::Robots {
                given: String::new(),
                known: HUMAN.into(),
            });
        }
        let mut specs = Vec::new();
        let mut seats = Vec::new();
        let mut people = 0;
        for (i, (member, base)) in team.iter().enumerate() {
            let angle = -PI / 2.0 + 2.0 * PI * i as f32 / n as f32;
            let base = base.unwrap_or([
                BASE_RADIUS * angle.cos(),
                BASE_RADIUS * angle.sin(),
                (angle + PI).to_degrees(),
            ]);
            match member {
                MemberSpec::Person(name) => {
                    let a = base[1].atan2(base[0]);
                    let r = (base[0] * base[0] + base[1] * base[1]).sqrt();
                    seats.push((
                        name.clone(),
                        Seat::Person {
                            hand: people,
                            spot: Spot::around(a, r),
                        },
                    ));
                    people += 1;
                }
                MemberSpec::Robot(spec) => {
                    let mut spec = spec.clone();
                    spec.base = Some(base);
                    if spec.name.is_none() {
                        spec.name = Some(format!("robot{}", i + 1));
                    }
                    seats.push((
                        spec.name.clone().unwrap_or_default(),
                        Seat::Robot { index: specs.len() },
                    ));
                    specs.push(spec);
                }
            }
        }
        for (i, (name, _)) in seats.iter().enumerate() {
            if seats[..i].iter().any(|(o, _)| o == name) {
                return Err(ScenarioError::Robots {
                    given: format!("two members named {name}"),
                    known: HUMAN.into(),
                });
            }
        }
        let robots = place_robots(&specs)?;
        // Objects are generated where a robot could work on them; a team of people alone gets
        // them where a generic robot standing at the first place could.
        let world = if robots.is_empty() {
            let probe = place_robots(&[RobotSpec {
                name: Some("probe".into()),
                profile: None,
                base: Some([0.0, -BASE_RADIUS, 90.0]),
            }])?;
            let w = build_world(&tree, probe, objects, seed)?;
            World::new(w.objects, Vec::new(), seed)
        } else {
            build_world(&tree, robots, objects, seed)?
        };
        Ok(HumanSetup {
            tree,
            world,
            weights,
            seats,
            orders: BTreeMap::new(),
            config: HumanConfig::default(),
            ssm: SsmConfig::default(),
            seed,
        })
    }

    /// The members' names, in order.
    pub fn names(&self) -> Vec<String> {
        self.seats.iter().map(|(n, _)| n.clone()).collect()
    }

    /// The people's names, in order.
    pub fn people(&self) -> Vec<String> {
        self.seats
            .iter()
            .filter(|(_, s)| matches!(s, Seat::Person { .. }))
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// Gives the people their orders: a map from names to lists, the empty name meaning the
    /// first person. Fails on a name that is no person of the team, or an object the task
    /// does not name.
    pub fn with_orders(
        mut self,
        orders: BTreeMap<String, Vec<String>>,
    ) -> Result<HumanSetup, String> {
        let people = self.people();
        let objects = self.tree.objects();
        for (who, list) in orders {
            let name = if who.is_empty() {
                people
                    .first()
                    .cloned()
                    .ok_or_else(|| "an order is given but the team has no person".to_string())?
            } else if people.contains(&who) {
                who
            } else {
                return Err(format!(
                    "`{who}` is not a person of the team ({})",
                    people.join(", ")
                ));
            };
            if let Some(bad) = list.iter().find(|o| !objects.contains(o)) {
                return Err(format!(
                    "{name}'s order names `{bad}`, which the task does not"
                ));
            }
            self.orders.insert(name, list);
        }
        Ok(self)
    }

    /// Runs the task: people as observed agents (simulated, watched by `config.method`), robots
    /// with speed and separation monitoring, collisions settled by asking `person`, after
    /// `configure` has had its say on the team.
    pub async fn run(
        &self,
        person: Arc<dyn Person>,
        configure: impl FnOnce(Team) -> Team,
    ) -> Result<HumanRun, RunError> {
        let shared = self.world.clone().shared();
        let hands = Arc::new(Hands::new(self.people().len()));
        let mut team = Team::new(standard_rules(), standard_behaviours(self.weights)).collisions(
            Arc::new(DialogueJudge {
                person,
                per_word: self.speech_per_word(),
            }),
        );
        let mut logs = Vec::new();
        for (i, (name, seat)) in self.seats.iter().enumerate() {
            match seat {
                Seat::Person { hand, spot } => {
                    let human = SimHuman::new(
                        shared.clone(),
                        hands.clone(),
                        *hand,
                        *spot,
                        self.orders.get(name).cloned().unwrap_or_default(),
                        self.seed ^ (0x9e37_79b9 * (i as u64 + 1)),
                        self.config,
                    );
                    team = team.observed_member(
                        name.clone(),
                        Arc::new(PersonBody::new(shared.clone(), *spot)),
                        Arc::new(human),
                    );
                }
                Seat::Robot { index } => {
                    let body = SafeBody::new(shared.clone(), *index, hands.clone(), self.ssm);
                    logs.push((name.clone(), body.log()));
                    team = team.member(name.clone(), Arc::new(body));
                }
            }
        }
        let report = configure(team).run(&self.tree).await?;
        let world = lock(&shared).clone();
        let separation = logs
            .into_iter()
            .map(|(n, l)| (n, *l.lock().unwrap_or_else(|e| e.into_inner())))
            .collect();
        let mut run = HumanRun {
            world,
            separation,
            ssm: self.ssm,
            report,
        };
        let lines = run.separation_events();
        run.report.trace.events.extend(lines);
        Ok(run)
    }

    fn speech_per_word(&self) -> f64 {
        SPEECH_SECONDS_PER_WORD
    }
}

impl std::fmt::Display for HumanRun {
    /// One line per robot: the smallest separation while its arm moved.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (name, s) in &self.separation {
            if s.min_moving.is_finite() {
                writeln!(
                    f,
                    "{name}: smallest separation from a hand while moving {:.3} m (stop {:.2} m, slow {:.2} m; {} ticks stopped, {} slowed)",
                    s.min_moving, self.ssm.stop, self.ssm.slow, s.stops, s.slowed
                )?;
            } else {
                writeln!(f, "{name}: no hand ever came near its moving arm")?;
            }
        }
        Ok(())
    }
}

/// How long a robot takes to say one word (seconds): about 200 words a minute.
pub const SPEECH_SECONDS_PER_WORD: f64 = 0.3;

fn weights_for(w: Option<Weights>, metric: Metric) -> Weights {
    let w = w.unwrap_or_default();
    match metric {
        Metric::Grasp => w,
        Metric::Distance => Weights { grasp: 0.0, ..w },
    }
}

/// Robots settle collisions by asking: the dialogue of section 6.1.3, through a [`Person`],
/// each line written to the trace as the robot's `say` / `hear` at the leaf, spoken at a
/// talking pace.
pub struct DialogueJudge {
    /// Who answers.
    pub person: Arc<dyn Person>,
    /// Seconds per spoken word.
    pub per_word: f64,
}

impl CollisionJudge for DialogueJudge {
    fn settle(&self, call: CollisionCall) -> BoxFuture<'static, bool> {
        let person = Paced {
            inner: self.person.clone(),
            per_word: self.per_word,
        };
        Box::pin(async move {
            let scribe = call.scribe.clone();
            let said = talk_with(
                &person,
                &call.robot,
                Collision::new(&call.leaf.object),
                |line| {
                    let mut fields = Map::new();
                    fields.insert("text".into(), json!(line.text));
                    scribe.note(line.kind.event(), fields);
                },
            )
            .await;
            match said {
                Ok((CollisionOutcome::RobotGoesOn, _)) => true,
                Ok((CollisionOutcome::PersonFinishes, _)) => false,
                Err(e) => {
                    tracing::warn!(robot = %call.robot, error = %e, "no answer to the collision question; the robot goes on");
                    true
                }
            }
        })
    }
}

/// A person spoken to at a talking pace: each line takes its words' time to say.
struct Paced {
    inner: Arc<dyn Person>,
    per_word: f64,
}

impl Paced {
    async fn speak(&self, text: &str) {
        let words = text.split_whitespace().count() as f64;
        tokio::time::sleep(Duration::from_secs_f64(words * self.per_word)).await;
    }
}

impl Person for Paced {
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>> {
        Box::pin(async move {
            self.speak(text).await;
            self.inner.say(agent, text).await
        })
    }

    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        Box::pin(async move {
            self.speak(question).await;
            let answer = self.inner.ask_yes_no(agent, question).await?;
            // The answer itself takes a moment to say.
            tokio::time::sleep(Duration::from_secs_f64(2.0 * self.per_word)).await;
            Ok(answer)
        })
    }
}

/// A team's collision lines, counted: `(collisions, questions asked)` (for tests and reports).
pub fn count_dialogues(events: &[Event]) -> (usize, usize) {
    let note =
        |e: &Event, name: &str| matches!(&e.kind, EventKind::Note { event, .. } if event == name);
    let collisions = events.iter().filter(|e| note(e, "collision")).count();
    let asked = events
        .iter()
        .filter(|e| matches!(&e.kind, EventKind::Say { text } if text.contains("Should I grab")))
        .count();
    (collisions, asked)
}
