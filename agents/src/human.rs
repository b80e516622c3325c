//! A simulated person at the table (chapter 6): a hand that reaches for objects along
//! minimum-jerk paths, picks them up and puts them where the task says — physics, never a
//! coordinator — and the observer that watches it for the person's agent: an intent recogniser
//! fed with the tracked hand, telling the agent which object the person is going for
//! (section 6.1.2), when they have it in hand and when it is placed.
//!
//! The person goes for the eligible object nearest its hand, or the next of its given order
//! (`--person FILE`; with none of the order eligible or all of it done, the nearest object
//! nobody else is on),
//! among the leaves its agent's copy of the tree shows active and not done
//! (a person knows the task and sees what is done; it does not know what a robot intends, which
//! is how collisions happen). When its agent's claim is refused — a robot said it goes on, or
//! someone else was first — the person leaves that object until something changes and goes for
//! another. A person never takes a HOLD leaf.

use crate::body::placement;
use crate::intent::{HandSample, Method, PersonConfig, Reach, SimulatedPerson, Target, Tracker};
use crate::safety::Hands;
use crate::world::{lock, SharedWorld, World};
use grove_framework::runtime::human::{Eyes, LeafView, News, Observer, Sighting};
use grove_framework::runtime::{Body, BodyError, BoxFuture, Capability};
use grove_framework::task::{Leaf, NodeId, ROBOT_TARGET};
use nalgebra::{Point3, Translation3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

/// How a simulated person moves and is watched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HumanConfig {
    /// The reaches' timing and noise.
    pub person: PersonConfig,
    /// The hand tracker the recogniser sees through (rate and noise).
    pub tracker: Tracker,
    /// The intent recognition method.
    pub method: Method,
    /// The fastest the hand moves (m/s); longer reaches take longer.
    pub max_speed: f64,
    /// How long grasping an object takes (seconds).
    pub grasp_seconds: f64,
    /// With nothing to do, the person looks again this often (seconds).
    pub look_every: f64,
    /// How long the person waits at an object for the team's answer before leaving it.
    pub patience: f64,
}

impl Default for HumanConfig {
    /// The default reaches, a 30 Hz tracker with 3 mm noise, the Bayesian method, hands up to
    /// 1.5 m/s, 0.4 s grasps, a look every 0.5 s, 30 s of patience.
    fn default() -> HumanConfig {
        HumanConfig {
            person: PersonConfig::default(),
            tracker: Tracker::default(),
            method: Method::BayesPath,
            max_speed: 1.5,
            grasp_seconds: 0.4,
            look_every: 0.5,
            patience: 30.0,
        }
    }
}

/// Where a person stands at the table, and where their hand rests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// Where they stand (on the floor, table frame).
    pub stand: Point3<f32>,
    /// Where their hand rests when idle.
    pub rest: Point3<f64>,
}

impl Spot {
    /// A person standing at `angle` (radians, around the table's centre) at `radius` metres.
    pub fn around(angle: f32, radius: f32) -> Spot {
        let (c, s) = (angle.cos(), angle.sin());
        let rest = 0.8 * f64::from(radius.max(0.5)) + 0.25;
        Spot {
            stand: Point3::new(radius * c, radius * s, 0.0),
            rest: Point3::new(rest * f64::from(c), rest * f64::from(s), 0.3),
        }
    }
}

/// Where a person puts `leaf`'s object, standing at `viewer`: its goal spot, or next to its
/// target in its relation (as a robot would), or in front of the person for "me".
pub fn person_destination(w: &World, leaf: &Leaf, viewer: Point3<f32>) -> Option<Point3<f32>> {
    let o = w.object(&leaf.object)?;
    let half = w.objects[o].shape.height() / 2.0;
    match &leaf.target {
        None => w.objects[o].goal,
        Some(place) if place.target == ROBOT_TARGET => {
            let toward = Point3::origin() - viewer;
            let p = viewer + toward * (0.3 / toward.norm().max(0.3));
            Some(Point3::new(p.x, p.y, half))
        }
        Some(place) => {
            let t = w.object(&place.target)?;
            let target = &w.objects[t];
            placement(
                &place.relation,
                Point3::from(target.pose.translation.vector),
                &target.shape,
                half,
                viewer,
            )
        }
    }
}

/// A person's agent's body, for the framework: the person knows every object on the table and
/// can reach all of them (their potential is never used to decide; it only tells the team's
/// check that a person could do a leaf). It has no arm the runtime could move.
pub struct PersonBody {
    world: SharedWorld,
    spot: Spot,
}

impl PersonBody {
    /// The body of a person standing at `spot` at the table of `world`.
    pub fn new(world: SharedWorld, spot: Spot) -> PersonBody {
        PersonBody { world, spot }
    }
}

fn armless<T>() -> BoxFuture<'static, Result<T, BodyError>> {
    Box::pin(async {
        Err(BodyError::Other(
            "a person's agent has no arm the runtime moves".into(),
        ))
    })
}

impl Body for PersonBody {
    fn capability(&self, object: &str) -> Option<Capability> {
        let w = lock(&self.world);
        w.object(object).map(|_| Capability {
            distance_score: 1.0,
            grasp_score: 1.0,
            reachable: true,
        })
    }

    fn locate(&self, object: &str) -> Option<Point3<f32>> {
        let w = lock(&self.world);
        let o = w.object(object)?;
        Some(Point3::from(w.objects[o].pose.translation.vector))
    }

    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        person_destination(&lock(&self.world), leaf, self.spot.stand)
    }

    fn hold_pose(&self, _object: &str) -> Option<Point3<f32>> {
        None
    }

    fn move_to(&self, _to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        armless()
    }

    fn close_gripper(&self, _object: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        armless()
    }

    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        armless()
    }
}

/// A simulated person and the observer watching them, for one person's agent.
#[derive(Clone)]
pub struct SimHuman {
    world: SharedWorld,
    hands: Arc<Hands>,
    index: usize,
    spot: Spot,
    order: Vec<String>,
    seed: u64,
    config: HumanConfig,
}

impl SimHuman {
    /// Person number `index` (their hand in `hands`) at `spot`, going for objects in `order`
    /// (nearest first when empty), noise drawn from `seed`.
    pub fn new(
        world: SharedWorld,
        hands: Arc<Hands>,
        index: usize,
        spot: Spot,
        order: Vec<String>,
        seed: u64,
        config: HumanConfig,
    ) -> SimHuman {
        SimHuman {
            world,
            hands,
            index,
            spot,
            order,
            seed,
            config,
        }
    }
}

impl Observer for SimHuman {
    fn watch(&self, eyes: Eyes) -> BoxFuture<'static, ()> {
        let me = self.clone();
        Box::pin(async move { Life::new(me, eyes).live().await })
    }
}

/// One candidate: a leaf the person may go for, and its object where it is now.
#[derive(Clone)]
struct Option_ {
    id: NodeId,
    leaf: Leaf,
    target: Target,
}

/// How one go at an object ended.
enum Went {
    /// Placed: the object's name.
    Placed(String),
    /// The team gave it to someone else (or it is gone): leave it for now.
    Refused(NodeId),
}

/// A running person: body, recogniser and what they remember.
struct Life {
    me: SimHuman,
    eyes: Eyes,
    person: SimulatedPerson,
    hand: Point3<f64>,
    noise: ChaCha8Rng,
    leaves: Vec<(NodeId, Leaf)>,
}

impl Life {
    fn new(me: SimHuman, eyes: Eyes) -> Life {
        let rest = me.spot.rest;
        let person = SimulatedPerson::new(rest.coords, me.config.person, me.seed)
            .with_order(me.order.clone());
        let leaves = eyes
            .leaves()
            .into_iter()
            .map(|(id, _, leaf)| (id, leaf))
            .collect();
        me.hands.set(me.index, rest);
        Life {
            noise: ChaCha8Rng::seed_from_u64(me.seed ^ 0x007a_c4e2),
            me,
            eyes,
            person,
            hand: rest,
            leaves,
        }
    }

    fn now(&self) -> f64 {
        self.eyes.scribe().now()
    }

    fn dt(&self) -> Duration {
        Duration::from_secs_f64(1.0 / self.me.config.tracker.rate_hz.max(1.0))
    }

    fn put_hand(&mut self, p: Vector3<f64>) {
        self.hand = Point3::from(p);
        self.me.hands.set(self.me.index, self.hand);
    }

    /// A reach from the hand to `to`, no faster than the person moves.
    fn reach(&mut self, to: Vector3<f64>) -> Reach {
        self.person.set_hand(self.hand.coords);
        let now = self.now();
        let mut r = self.person.reach(to, now);
        let length = (r.to - r.from).norm();
        // A minimum-jerk reach peaks at 1.875 L / T, up to 30 % more with uneven timing.
        r.duration = r
            .duration
            .max(2.6 * length / self.me.config.max_speed.max(0.1));
        r
    }

    async fn live(mut self) {
        let mut skip: HashMap<NodeId, LeafView> = HashMap::new();
        let board = self.eyes.board();
        let mut changes = board.changed();
        loop {
            if self.leaves.iter().all(|(id, _)| self.eyes.view(*id).done) {
                self.go_rest().await;
                return;
            }
            skip.retain(|id, seen| self.eyes.view(*id) == *seen);
            let options = self.options(&skip);
            let targets: Vec<Target> = options.iter().map(|o| o.target.clone()).collect();
            let Some(k) = self.choose(&options, &targets) else {
                self.go_rest().await;
                changes.borrow_and_update();
                let wait = Duration::from_secs_f64(self.me.config.look_every);
                let _ = tokio::time::timeout(wait, changes.changed()).await;
                continue;
            };
            match self.go_for(&options, k).await {
                Went::Placed(name) => self.person.finished(&name),
                Went::Refused(id) => {
                    skip.insert(id, self.eyes.view(id));
                }
            }
        }
    }

    /// Which option the person goes for: the next of their order that is eligible, or without
    /// an order the nearest; with an order but none of it eligible (or all of it done), the
    /// nearest object nobody else is on (the person helps with what nobody is doing).
    fn choose(&self, options: &[Option_], targets: &[Target]) -> Option<usize> {
        let ordered = !self.me.order.is_empty();
        if !ordered || !self.person.order().is_empty() {
            if let Some(k) = self.person.choose(targets) {
                return Some(k);
            }
        }
        let order = self.person.order();
        (0..options.len())
            .filter(|&k| {
                !order.contains(&options[k].leaf.object)
                    && !self.eyes.view(options[k].id).peer_claimed
            })
            .min_by(|&a, &b| {
                let d = |k: usize| (targets[k].position - self.hand.coords).norm();
                d(a).total_cmp(&d(b))
            })
    }

    /// The leaves the person may go for now, with their objects where they are.
    fn options(&self, skip: &HashMap<NodeId, LeafView>) -> Vec<Option_> {
        let w = lock(&self.me.world);
        self.leaves
            .iter()
            .filter(|(id, leaf)| {
                self.eyes.view(*id).eligible()
                    && !skip.contains_key(id)
                    && leaf.verb.as_deref() != Some("HOLD")
            })
            .filter_map(|(id, leaf)| {
                let o = w.object(&leaf.object)?;
                let obj = &w.objects[o];
                // A person does not take an object out of a robot's gripper.
                if obj.held_by.is_some() {
                    return None;
                }
                person_destination(&w, leaf, self.me.spot.stand)?;
                let at = obj.pose.translation.vector.cast::<f64>();
                Some(Option_ {
                    id: *id,
                    leaf: leaf.clone(),
                    target: Target::new(leaf.object.clone(), at),
                })
            })
            .collect()
    }

    async fn go_rest(&mut self) {
        let rest = self.me.spot.rest;
        if (self.hand - rest).norm() < 0.01 {
            return;
        }
        let r = self.reach(rest.coords);
        while self.now() < r.end() {
            let p = r.position(self.now());
            self.put_hand(p);
            tokio::time::sleep(self.dt()).await;
        }
        self.put_hand(rest.coords);
    }

    /// Reaches for `options[k]`, telling the agent what the recogniser makes of it, then
    /// picks it up and places it, unless the team gives it to someone else.
    async fn go_for(&mut self, options: &[Option_], k: usize) -> Went {
        let goal = options[k].clone();
        let r = self.reach(goal.target.position);
        let targets: Vec<Target> = options.iter().map(|o| o.target.clone()).collect();
        let mut recognizer = self.me.config.method.recognizer(targets);
        let mut told: Option<NodeId> = None;
        let mut won: Option<NodeId> = None;
        loop {
            let t = self.now();
            let p = r.position(t);
            self.put_hand(p);
            if told.is_none() && recognizer.started().is_none() {
                let noise = self.me.config.tracker.noise;
                let jitter = Vector3::new(
                    crate::intent::reach::gaussian(&mut self.noise),
                    crate::intent::reach::gaussian(&mut self.noise),
                    crate::intent::reach::gaussian(&mut self.noise),
                ) * noise;
                let sample = HandSample {
                    t,
                    hand: p + jitter,
                };
                if let Some(i) = recognizer.observe(&sample) {
                    told = Some(options[i].id);
                    self.eyes.tell(Sighting::Intent(options[i].id));
                }
            }
            while let Some(news) = self.eyes.try_news() {
                match news {
                    News::Won(x) if Some(x) == told => won = Some(x),
                    // A claim the person no longer wants.
                    News::Won(x) => self.eyes.tell(Sighting::Left(x)),
                    News::Lost(x) if Some(x) == told => {
                        told = None;
                        won = None;
                        if x == goal.id {
                            return Went::Refused(x);
                        }
                        // A wrong guess refused: that object is no candidate any more.
                        if let Some(i) = options.iter().position(|o| o.id == x) {
                            recognizer.mark_done(i);
                        }
                    }
                    News::Lost(_) => {}
                }
            }
            if t >= r.end() {
                // At the object: what the hand touches is no guess.
                match (told, won) {
                    (None, _) => {
                        told = Some(goal.id);
                        self.eyes.tell(Sighting::Intent(goal.id));
                    }
                    (Some(x), Some(_)) if x != goal.id => {
                        self.eyes.tell(Sighting::Left(x));
                        told = None;
                        won = None;
                        continue;
                    }
                    (Some(x), Some(_)) if x == goal.id && self.object_free(&goal.leaf) => break,
                    _ => {}
                }
                if t - r.end() > self.me.config.patience {
                    if let Some(x) = won {
                        self.eyes.tell(Sighting::Left(x));
                    }
                    return Went::Refused(goal.id);
                }
            }
            tokio::time::sleep(self.dt()).await;
        }
        self.eyes.tell(Sighting::Handling(goal.id));
        tokio::time::sleep(Duration::from_secs_f64(self.me.config.grasp_seconds)).await;
        self.carry(&goal).await
    }

    fn object_free(&self, leaf: &Leaf) -> bool {
        let w = lock(&self.me.world);
        w.object(&leaf.object)
            .is_some_and(|o| w.objects[o].held_by.is_none())
    }

    /// Carries the object in hand to where the leaf puts it.
    async fn carry(&mut self, goal: &Option_) -> Went {
        let dest = {
            let w = lock(&self.me.world);
            person_destination(&w, &goal.leaf, self.me.spot.stand)
        };
        let Some(dest) = dest else {
            self.eyes.tell(Sighting::Left(goal.id));
            return Went::Refused(goal.id);
        };
        let r = self.reach(dest.cast::<f64>().coords);
        loop {
            let t = self.now();
            let p = r.position(t);
            self.put_hand(p);
            self.move_object(&goal.leaf.object, p);
            if t >= r.end() {
                break;
            }
            tokio::time::sleep(self.dt()).await;
        }
        self.move_object(&goal.leaf.object, dest.cast::<f64>().coords);
        self.eyes.tell(Sighting::Finished(goal.id));
        Went::Placed(goal.leaf.object.clone())
    }

    fn move_object(&self, name: &str, p: Vector3<f64>) {
        let mut w = lock(&self.me.world);
        if let Some(o) = w.object(name) {
            let obj = &mut w.objects[o];
            obj.pose.translation = Translation3::from(p.cast::<f32>());
            obj.version += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn people_stand_around_the_table_with_their_hand_off_it() {
        let s = Spot::around(-std::f32::consts::FRAC_PI_2, 0.6);
        assert!(s.stand.y < -0.59 && s.stand.x.abs() < 1e-6);
        assert!(s.rest.y < -0.7, "{:?}", s.rest);
    }
}
