//! Fault recovery in the simulator (chapter 5): the framework's two recovery hooks for a team of
//! simulated robots, and a run with a disturbance file.
//!
//! - [`SimWatch`] (the framework's `FaultWatch`) gives each attempt at a leaf a [`Watch`] over
//!   the [`MonitorBook`] and the robot's [`SimSensors`]. Before each step starts, the simulated
//!   person first does what the disturbance file says (takes the object at the start of its
//!   step, on the first attempt at it): the person acts on the world, the monitors only look.
//! - [`SimResolver`] (the framework's `Resolver`) moves the arm to a neutral pose for a missed
//!   or dropped object, talks figure 5.3 over with the [`Person`], and has the simulated person
//!   do in the world what the resolution says: put the object back where the attempt found it
//!   (`robot_retry`), place it at its goal (`human_finish`), hand it over (`robot_finish`: the
//!   robot then puts it down itself, [`PutDown`]), or help align it (`collab_finish`: the arm
//!   carrying it moves at half speed).
//! - [`run_disturbed`] runs a [`Setup`] with both hooks, after moving the `out_of_reach`
//!   objects beyond every robot's reach. A robot still takes such a leaf on (its potential is
//!   a token [`ASK_POTENTIAL`] when no robot of the team reaches the object), so the team
//!   never stalls on it: the robot raises `unreachable` and asks for help.

use crate::disturb::Disturbances;
use crate::faults::{MonitorBook, SensorView, SimSensors, Watch};
use crate::scenario::Setup;
use crate::world::{lock, SharedWorld, World};
use crate::SimBody;
use grove_dialogue::person::{talk_with, Answer, LineKind, Person, PersonError};
use grove_dialogue::{IssueKind, Recovery as Dialogue, Resolution};
use grove_framework::runtime::{
    Act, AttemptWatch, Behaviour, BehaviourBook, Body, BodyError, BoxFuture, FaultWatch, Outcome,
    Recovery, Resolver, RunError, RunReport, Settlement, Speaker, Talk, Team, Then,
};
use grove_framework::task::{Leaf, HOLD_VERB};
use grove_nodes::{behaviours, standard_rules, Weights};
use nalgebra::{Point3, Vector3};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex};

/// The potential of a robot for a leaf whose object no robot of the team can reach: enough to
/// take the leaf on and ask the person for help, less than any leaf it can do itself.
pub const ASK_POTENTIAL: f64 = 1e-3;

/// What the simulated person does and remembers during a run.
#[derive(Debug, Default)]
pub struct SimPerson {
    disturbances: Disturbances,
    /// Objects whose first attempt began (a take applies to it alone).
    attempted: Mutex<BTreeSet<String>>,
    /// Where each object was when the attempt under way at it began.
    found_at: Mutex<BTreeMap<String, Point3<f32>>>,
    /// What the person did, in order.
    acted: Mutex<Vec<Acted>>,
}

/// One thing the simulated person did to the world (or was needed for), for counting what the
/// monitors should have noticed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Acted {
    /// Took `object` at the start of step `step` of its first attempt.
    Take {
        /// The object.
        object: String,
        /// The step's number (1–8).
        step: u8,
    },
    /// Moved `object` beyond every robot's reach before the start.
    OutOfReach {
        /// The object.
        object: String,
    },
    /// A robot came to place `object`, which needs the person's hand (the start of step 5).
    NeedsHelp {
        /// The object.
        object: String,
    },
}

impl SimPerson {
    /// A person who does what `disturbances` say.
    pub fn new(disturbances: Disturbances) -> SimPerson {
        SimPerson {
            disturbances,
            ..SimPerson::default()
        }
    }

    /// The disturbances.
    pub fn disturbances(&self) -> &Disturbances {
        &self.disturbances
    }

    /// What the person did so far, in order.
    pub fn acted(&self) -> Vec<Acted> {
        held(&self.acted).clone()
    }

    fn log(&self, a: Acted) {
        held(&self.acted).push(a);
    }
}

fn held<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The fault monitors of a simulated team.
pub struct SimWatch {
    world: SharedWorld,
    book: Arc<MonitorBook>,
    person: Arc<SimPerson>,
}

impl SimWatch {
    /// Monitors from `book` over `world`, with `person` disturbing it.
    pub fn new(world: SharedWorld, book: MonitorBook, person: Arc<SimPerson>) -> SimWatch {
        SimWatch {
            world,
            book: Arc::new(book),
            person,
        }
    }
}

impl FaultWatch for SimWatch {
    fn attempt(&self, agent: &str, leaf: &Leaf) -> Option<Box<dyn AttemptWatch>> {
        let (robot, at) = {
            let w = lock(&self.world);
            let robot = w.robots.iter().position(|r| r.name == agent)?;
            let o = w.object(&leaf.object)?;
            (robot, Point3::from(w.objects[o].pose.translation.vector))
        };
        let first = held(&self.person.attempted).insert(leaf.object.clone());
        held(&self.person.found_at).insert(leaf.object.clone(), at);
        let take = if first {
            self.person.disturbances.take_step(&leaf.object)
        } else {
            None
        };
        Some(Box::new(SimAttempt {
            person: self.person.clone(),
            watch: Watch::new(self.book.clone(), &leaf.object),
            sensors: SimSensors::new(self.world.clone(), robot, &leaf.object),
            world: self.world.clone(),
            object: leaf.object.clone(),
            take,
            needed: false,
        }))
    }
}

/// One watched attempt in the simulator.
struct SimAttempt {
    person: Arc<SimPerson>,
    watch: Watch,
    sensors: SimSensors,
    world: SharedWorld,
    object: String,
    /// The step at whose start the person takes the object, in this attempt.
    take: Option<crate::faults::PickStep>,
    /// The attempt came to place an object that needs the person's hand.
    needed: bool,
}

impl AttemptWatch for SimAttempt {
    fn finished(&mut self, name: &str) -> Option<String> {
        match self.watch.finished(name, &self.sensors) {
            Ok(raised) => raised.map(|r| r.issue.as_str().to_string()),
            Err(e) => {
                tracing::warn!(object = %self.object, %e, "a step the monitors cannot place");
                None
            }
        }
    }

    fn starting(&mut self) -> Option<String> {
        let next = self.watch.next_step()?;
        if self.take == Some(next) {
            self.take = None;
            let mut w = lock(&self.world);
            if let Some(o) = w.object(&self.object) {
                w.person_take(o);
                self.person.log(Acted::Take {
                    object: self.object.clone(),
                    step: next.number(),
                });
            }
        }
        if next == crate::faults::PickStep::AbovePlace
            && !self.needed
            && self
                .person
                .disturbances
                .needs_help()
                .any(|o| o == self.object)
            && self.sensors.sees(&self.object)
        {
            self.needed = true;
            self.person.log(Acted::NeedsHelp {
                object: self.object.clone(),
            });
        }
        self.watch
            .starting(&self.sensors)
            .map(|r| r.issue.as_str().to_string())
    }

    fn resolved(&mut self, resolution: &str) {
        if resolution == Resolution::RobotFinish.as_str() {
            self.watch.handed_over();
        }
    }
}

/// The recovery dialogue of a simulated team, with `person` answering.
pub struct SimResolver {
    world: SharedWorld,
    person: Arc<dyn Person>,
    sim: Arc<SimPerson>,
}

impl SimResolver {
    /// A resolver talking to `person`, the simulated `sim` acting out the resolutions in
    /// `world`.
    pub fn new(world: SharedWorld, person: Arc<dyn Person>, sim: Arc<SimPerson>) -> SimResolver {
        SimResolver { world, person, sim }
    }
}

/// A person who first repeats the answers of a dialogue already partly spoken (its dialogue
/// actor was restarted), then asks the real one; a person who cannot answer (the terminal
/// closed) counts as `yes`, as an exhausted answers file does.
struct Replay {
    real: Arc<dyn Person>,
    heard: Mutex<Vec<Answer>>,
}

impl Person for Replay {
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>> {
        Box::pin(async move {
            if let Err(e) = self.real.say(agent, text).await {
                tracing::warn!(agent, %e, "the person did not hear");
            }
            Ok(())
        })
    }

    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        Box::pin(async move {
            let replayed = {
                let mut h = held(&self.heard);
                (!h.is_empty()).then(|| h.remove(0))
            };
            if let Some(a) = replayed {
                return Ok(a);
            }
            match self.real.ask_yes_no(agent, question).await {
                Ok(a) => Ok(a),
                Err(e) => {
                    tracing::warn!(agent, %e, "no answer from the person; taking it as yes");
                    Ok(Answer::Yes)
                }
            }
        })
    }
}

/// A neutral pose for `robot`: in front of its shoulder, clear of the table.
fn neutral(w: &World, robot: usize) -> Point3<f32> {
    let r = &w.robots[robot];
    r.base * (r.profile.reach.shoulder_point() + Vector3::new(0.25, 0.0, 0.05))
}

impl Resolver for SimResolver {
    fn resolve(&self, talk: Talk) -> BoxFuture<'static, Settlement> {
        let (world, person, sim) = (self.world.clone(), self.person.clone(), self.sim.clone());
        Box::pin(async move {
            let issue: IssueKind = match talk.issue.parse() {
                Ok(k) => k,
                Err(why) => {
                    tracing::error!(%why, "an issue the dialogue does not know; retrying");
                    return Settlement {
                        resolution: Resolution::RobotRetry.as_str().into(),
                        then: Then::Retry,
                    };
                }
            };
            let object = talk.leaf.object.clone();
            let robot = lock(&world)
                .robots
                .iter()
                .position(|r| r.name == talk.agent);
            let replaying = !talk.spoken().is_empty();
            if issue.arm_to_neutral() && !replaying {
                if let Some(r) = robot {
                    let pose = neutral(&lock(&world), r);
                    if let Err(e) = talk.body.move_to(pose).await {
                        tracing::warn!(agent = %talk.agent, %e, "the arm cannot reach its neutral pose");
                    }
                }
            }
            let heard: Vec<Answer> = talk
                .spoken()
                .iter()
                .filter(|(who, _)| *who == Speaker::Person)
                .filter_map(|(_, text)| Answer::from_word(text))
                .collect();
            let replay = Replay {
                real: person,
                heard: Mutex::new(heard),
            };
            let flow = Dialogue::new(issue, &object);
            let spoken = talk_with(&replay, &talk.agent, flow, |line| {
                let who = match line.kind {
                    LineKind::Say => Speaker::Robot,
                    LineKind::Hear => Speaker::Person,
                };
                talk.line(who, &line.text);
            })
            .await;
            let resolution = match spoken {
                Ok((r, _)) => r,
                // The replaying person never fails; kept for completeness.
                Err(_) => Resolution::RobotRetry,
            };
            let then = act_out(&world, &sim, &talk, robot, resolution);
            Settlement {
                resolution: resolution.as_str().into(),
                then,
            }
        })
    }
}

/// The simulated person does in the world what `resolution` says; what becomes of the leaf.
fn act_out(
    world: &SharedWorld,
    sim: &SimPerson,
    talk: &Talk,
    robot: Option<usize>,
    resolution: Resolution,
) -> Then {
    let object = &talk.leaf.object;
    let destination = talk.body.destination(&talk.leaf);
    let mut w = lock(world);
    let Some(o) = w.object(object) else {
        return Then::Retry;
    };
    match resolution {
        Resolution::RobotRetry => {
            // Back where the attempt found it (an object out of reach stays out of reach).
            if w.person_holds(o) || w.objects[o].held_by.is_some() {
                let at = held(&sim.found_at).get(object).copied();
                let at = at.unwrap_or_else(|| Point3::from(w.objects[o].pose.translation.vector));
                w.person_put(o, at);
            }
            Then::Retry
        }
        Resolution::HumanFinish => {
            let goal = destination.or(w.objects[o].goal);
            let at = goal.unwrap_or_else(|| Point3::from(w.objects[o].pose.translation.vector));
            w.person_put(o, at);
            Then::Done
        }
        Resolution::RobotFinish => match robot {
            Some(r) => {
                w.hand_over(o, r);
                Then::Replace(Arc::new(PutDown))
            }
            None => Then::Retry,
        },
        Resolution::CollabFinish => {
            w.set_aligning(o, true);
            Then::Resume
        }
    }
}

/// Steps 5–8 of PickAndPlace alone, for a robot that was handed its object: above the place,
/// down, open, back up. Never chosen by potential (0): a resolution starts it.
#[derive(Clone, Copy, Debug, Default)]
pub struct PutDown;

impl Behaviour for PutDown {
    fn potential(&self, _leaf: &Leaf, _body: &dyn Body) -> f64 {
        0.0
    }

    fn perform(&self, act: Act) -> BoxFuture<'static, Outcome> {
        Box::pin(async move {
            let Some(to) = act.body.destination(&act.leaf) else {
                return Outcome::failed(BodyError::Other(format!(
                    "nowhere to put {}",
                    act.leaf.object
                )));
            };
            let above = to + Vector3::new(0.0, 0.0, behaviours::HOVER);
            let steps: [(Option<Point3<f32>>, &str); 4] = [
                (Some(above), "above_place"),
                (Some(to), "place"),
                (None, "open"),
                (Some(above), "above_place"),
            ];
            for (at, name) in steps {
                let r = match at {
                    Some(p) => act.body.move_to(p).await,
                    None => act.body.open_gripper().await,
                };
                if let Err(e) = r {
                    return Outcome::failed(e);
                }
                act.step(name);
            }
            Outcome::Done
        })
    }
}

/// PickAndPlace that still takes a leaf on when no robot of the team can reach its object
/// (potential [`ASK_POTENTIAL`]), so that a robot raises `unreachable` and asks for help
/// instead of the team stalling.
pub struct AskingPickAndPlace {
    inner: behaviours::PickAndPlace,
    world: SharedWorld,
}

impl Behaviour for AskingPickAndPlace {
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
        let p = self.inner.potential(leaf, body);
        if p > 0.0 || body.destination(leaf).is_none() {
            return p;
        }
        let w = lock(&self.world);
        let Some(o) = w.object(&leaf.object) else {
            return p;
        };
        if w.person_holds(o) || w.objects[o].held_by.is_some() {
            return p;
        }
        let at = Point3::from(w.objects[o].pose.translation.vector);
        if (0..w.robots.len()).any(|r| w.reaches(r, &at)) {
            p
        } else {
            ASK_POTENTIAL
        }
    }

    fn perform(&self, act: Act) -> BoxFuture<'static, Outcome> {
        self.inner.perform(act)
    }

    fn achieved(&self, leaf: &Leaf, body: &dyn Body) -> bool {
        self.inner.achieved(leaf, body)
    }
}

/// Moves `object` to a spot on the table beyond every robot's reach.
pub fn move_out_of_reach(world: &mut World, object: &str) -> bool {
    let Some(o) = world.object(object) else {
        return false;
    };
    let z = world.objects[o].shape.height() / 2.0;
    for step in 5..100 {
        let radius = step as f32 * 0.1;
        for k in 0..36 {
            let a = k as f32 * std::f32::consts::PI / 18.0;
            let p = Point3::new(radius * a.cos(), radius * a.sin(), z);
            if (0..world.robots.len()).all(|r| !world.reaches(r, &p)) {
                world.person_put(o, p);
                return true;
            }
        }
    }
    false
}

/// The team of a disturbed run: standard rules, PickAndPlace that asks for out-of-reach
/// objects, HOLD; one simulated body per robot of `world`; both recovery hooks.
pub fn disturbed_team(
    world: SharedWorld,
    weights: Weights,
    sim: Arc<SimPerson>,
    person: Arc<dyn Person>,
) -> Team {
    let book = BehaviourBook::new(Arc::new(AskingPickAndPlace {
        inner: behaviours::PickAndPlace::new(weights),
        world: world.clone(),
    }))
    .with(HOLD_VERB, Arc::new(behaviours::Hold::new(weights)));
    let names: Vec<String> = lock(&world).robots.iter().map(|r| r.name.clone()).collect();
    let mut team = Team::new(standard_rules(), book);
    for (i, name) in names.into_iter().enumerate() {
        team = team.member(name, Arc::new(SimBody::new(world.clone(), i)));
    }
    team.recovery(Recovery {
        watch: Arc::new(SimWatch::new(
            world.clone(),
            sim.disturbances().monitors(),
            sim.clone(),
        )),
        resolver: Arc::new(SimResolver::new(world, person, sim)),
    })
}

/// Runs `setup` with the disturbances and the person, after `configure` has had its say on the
/// team. Returns the report and the world as it ended.
pub async fn run_disturbed(
    setup: &Setup,
    disturbances: &Disturbances,
    person: Arc<dyn Person>,
    configure: impl FnOnce(Team) -> Team,
) -> Result<(RunReport, World), RunError> {
    let sim = Arc::new(SimPerson::new(disturbances.clone()));
    run_with(setup, sim, person, configure).await
}

/// As [`run_disturbed`], with the simulated person `sim` (keep a clone to read what it did).
pub async fn run_with(
    setup: &Setup,
    sim: Arc<SimPerson>,
    person: Arc<dyn Person>,
    configure: impl FnOnce(Team) -> Team,
) -> Result<(RunReport, World), RunError> {
    let mut world = setup.world.clone();
    for d in sim.disturbances().entries() {
        if let crate::disturb::Disturbance::OutOfReach { object } = d {
            if move_out_of_reach(&mut world, object) {
                sim.log(Acted::OutOfReach {
                    object: object.clone(),
                });
            }
        }
    }
    let shared = world.shared();
    let team = disturbed_team(shared.clone(), setup.weights, sim, person);
    let report = configure(team).run(&setup.tree).await?;
    let world = lock(&shared).clone();
    Ok((report, world))
}
