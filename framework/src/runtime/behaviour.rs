//! What a behaviour leaf does and how fit an agent is for it: the interface between grove's
//! runtime and a robot (simulated or real).
//!
//! A [`Behaviour`] is written once against the [`Body`] trait; a simulated robot and a real one
//! implement [`Body`], so the same behaviour drives both. The runtime asks a behaviour for the
//! agent's [`Behaviour::potential`] whenever the agent is choosing its next leaf, so the
//! potential always reflects the world as it is now.

use crate::task::Leaf;
use nalgebra::Point3;
use std::collections::HashMap;
use std::future::Future;
use std::pin::Pin;
use std::sync::Arc;
use thiserror::Error;
use tokio::sync::watch;

/// A boxed, sendable future: what the object-safe traits here return.
pub type BoxFuture<'a, T> = Pin<Box<dyn Future<Output = T> + Send + 'a>>;

/// How able an agent's body is to act on one object, as the body perceives it now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capability {
    /// A bounded distance score in `[0, 1]`: 1 with the gripper at the object, falling with
    /// distance, never singular.
    pub distance_score: f64,
    /// Grasp quality in `[0, 1]`: 0 when no grasp passes the gripper's filters.
    pub grasp_score: f64,
    /// Whether the object is inside the agent's reach at all.
    pub reachable: bool,
}

/// Why a body could not do what it was asked.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum BodyError {
    /// The grasp failed: the object slipped or was knocked over.
    #[error("the grasp of {object} failed")]
    GraspFailed {
        /// The object.
        object: String,
    },
    /// The body does not know the object.
    #[error("unknown object `{0}`")]
    UnknownObject(String),
    /// The point is outside the arm's reach.
    #[error("{0} is out of reach")]
    Unreachable(String),
    /// Anything else.
    #[error("{0}")]
    Other(String),
}

/// The physical side of an agent: perception and an arm with a gripper. Implemented by the
/// simulated robots in `grove-agents`, and by real robots behind the same interface.
pub trait Body: Send + Sync + 'static {
    /// How able this body is to act on `object` now; `None` when it does not know the object.
    fn capability(&self, object: &str) -> Option<Capability>;
    /// Where `object` is now (the point to grasp it), if the body knows it.
    fn locate(&self, object: &str) -> Option<Point3<f32>>;
    /// Where `leaf`'s object should be put down: next to its target in its relation, or the
    /// object's goal spot; `None` when the body cannot tell.
    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>>;
    /// Where `leaf`'s object belongs whether or not this body can reach it: what tells a
    /// leaf carried out by a teammate that died before saying so. By default the
    /// [`destination`](Body::destination).
    fn belongs(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        self.destination(leaf)
    }
    /// Where the body holds an object while a team works on it (a HOLD behaviour).
    fn hold_pose(&self, object: &str) -> Option<Point3<f32>>;
    /// Moves the gripper (and whatever it holds) to `to`, taking the time the motion takes.
    fn move_to(&self, to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>>;
    /// Closes the gripper on `object`, which must be at the gripper.
    fn close_gripper(&self, object: &str) -> BoxFuture<'_, Result<(), BodyError>>;
    /// Opens the gripper, letting go of what it holds where it is.
    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>>;
    /// The agent died or was stopped mid-motion: the arm stops where it is and lets go of what
    /// it holds (it rests where the world puts it). Called once; the default does nothing.
    fn halt(&self) {}
    /// The arm was stopped (after a collision, the leaf left to someone else): it backs away
    /// from where it was working, taking the time that takes. The default does nothing.
    fn withdraw(&self) -> BoxFuture<'_, ()> {
        Box::pin(async {})
    }
    /// While `still` is true the arm stays where it is (the robot is asking a person something
    /// about what it is doing); motions under way resume when it turns false. The default does
    /// nothing.
    fn hold_still(&self, _still: bool) {}
    /// The best [`Body::capability`] this body could have for `object` wherever its arm is,
    /// while the object stays where it is: the grasp score and reach as now, the distance
    /// score as high as moving the arm could make it. `None` (the default) when the body
    /// cannot tell; goal nodes then evaluate every leaf on `object` in every decision round.
    fn best_capability(&self, _object: &str) -> Option<Capability> {
        None
    }
    /// The chance, in `[0, 1]`, that a grasp of `object` by this body holds, by the body's
    /// outcome model (the simulator's: the grasp score's success curve). `None` (the default)
    /// when the body cannot tell; behaviours then take a grasp as sure.
    fn grasp_chance(&self, _object: &str) -> Option<f64> {
        None
    }
}

/// How a behaviour ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The behaviour achieved its goal.
    Done,
    /// It did not; the leaf is free again for any agent.
    Failed(Failure),
}

impl Outcome {
    /// A failed outcome, for anything that converts into a [`Failure`] (a [`BodyError`]).
    pub fn failed(why: impl Into<Failure>) -> Outcome {
        Outcome::Failed(why.into())
    }
}

/// Why a behaviour failed: a typed reason a caller can match on.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum Failure {
    /// The body could not do what it was asked; a grasp that did not hold is
    /// [`BodyError::GraspFailed`] (a `grasp_failed` event).
    #[error(transparent)]
    Body(#[from] BodyError),
    /// The behaviour could not even start: nothing to act on, nowhere to put it.
    #[error("{0}")]
    Unable(String),
    /// The behaviour's code panicked.
    #[error("the behaviour panicked: {0}")]
    Panicked(String),
}

impl Failure {
    /// Whether the cause was a grasp that did not hold.
    pub fn is_grasp(&self) -> bool {
        matches!(self, Failure::Body(BodyError::GraspFailed { .. }))
    }
}

/// What a running behaviour can use: its leaf, the agent's body, a way to report each step,
/// and (for HOLD) the signal that the team no longer needs the hold.
pub struct Act {
    /// The leaf being carried out.
    pub leaf: Leaf,
    /// The agent's body.
    pub body: Arc<dyn Body>,
    steps: Arc<dyn Fn(&str) + Send + Sync>,
    holding: Arc<dyn Fn() + Send + Sync>,
    release: watch::Receiver<bool>,
}

impl Act {
    /// A context for carrying out `leaf` with `body`. `steps` is told each finished step,
    /// `holding` is told when a hold has started, and `release` turns true when the hold may
    /// end.
    pub fn new(
        leaf: Leaf,
        body: Arc<dyn Body>,
        steps: Arc<dyn Fn(&str) + Send + Sync>,
        holding: Arc<dyn Fn() + Send + Sync>,
        release: watch::Receiver<bool>,
    ) -> Act {
        Act {
            leaf,
            body,
            steps,
            holding,
            release,
        }
    }

    /// Reports that one step of the behaviour (`above_pick`, `close`, ...) is finished: an event
    /// that fault monitors can watch.
    pub fn step(&self, name: &str) {
        (self.steps)(name);
    }

    /// Reports that the agent now holds the object in place, so the team may work on it.
    pub fn holding(&self) {
        (self.holding)();
    }

    /// Waits until the team releases the hold (its WHILE's action is done).
    pub async fn released(&mut self) {
        while !*self.release.borrow_and_update() {
            if self.release.changed().await.is_err() {
                return;
            }
        }
    }
}

/// A kind of behaviour leaf: what it does, and how fit an agent is for it.
pub trait Behaviour: Send + Sync + 'static {
    /// The agent's activation potential for `leaf`: higher is fitter; 0 or less means the agent
    /// cannot do it and will not try.
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64;
    /// Carries the leaf out with the agent's body.
    fn perform(&self, act: Act) -> BoxFuture<'static, Outcome>;
    /// An upper bound on [`Behaviour::potential`] for `leaf` that holds whatever the agent's
    /// arm does, for as long as the leaf's object is not moved (objects move only while a leaf
    /// on them is worked on, which the goal nodes hear of). Goal nodes list their leaves by
    /// these bounds and evaluate potentials from the highest bound down, stopping once no
    /// bound left could win, so a tight bound spares evaluations and the choice is the same as
    /// evaluating every leaf. `None` (the default): no bound, the potential is evaluated in
    /// every round.
    fn potential_bound(&self, _leaf: &Leaf, _body: &dyn Body) -> Option<f64> {
        None
    }
    /// The chance, in `[0, 1]`, that this agent carries `leaf` out if it tries, whatever its
    /// arm does meanwhile (0 when it cannot do it at all): what the agent tells its peers, so
    /// that an agent likely to fail leaves the leaf to an able teammate (see
    /// [`crate::runtime::ability`]). `None` (the default): the behaviour does not weigh
    /// outcomes, nothing is told and nobody defers.
    fn ability(&self, _leaf: &Leaf, _body: &dyn Body) -> Option<f64> {
        None
    }
    /// Whether this behaviour holds an object until its WHILE releases it (HOLD).
    fn holds(&self) -> bool {
        false
    }
    /// Whether the world already shows `leaf` carried out (its object where the leaf puts it).
    /// Asked only when the agent that was doing the leaf died before its teammates heard how
    /// it ended: `true` makes them take it as done instead of doing it again. The default,
    /// `false`, always redoes it.
    fn achieved(&self, _leaf: &Leaf, _body: &dyn Body) -> bool {
        false
    }
}

/// Which behaviour carries out which leaf: by verb, with a default for verbs it does not know
/// (so "stack", "attach", "set" all run as the default pick-and-place) and for bare leaves.
#[derive(Clone)]
pub struct BehaviourBook {
    by_verb: HashMap<String, Arc<dyn Behaviour>>,
    default: Arc<dyn Behaviour>,
}

impl BehaviourBook {
    /// A book whose every leaf runs `default`.
    pub fn new(default: Arc<dyn Behaviour>) -> BehaviourBook {
        BehaviourBook {
            by_verb: HashMap::new(),
            default,
        }
    }

    /// Runs leaves with this verb (as written, e.g. `HOLD`) with `behaviour`.
    pub fn with(mut self, verb: &str, behaviour: Arc<dyn Behaviour>) -> BehaviourBook {
        self.by_verb.insert(verb.to_string(), behaviour);
        self
    }

    /// The behaviour for `leaf`.
    pub fn for_leaf(&self, leaf: &Leaf) -> &Arc<dyn Behaviour> {
        leaf.verb
            .as_deref()
            .and_then(|v| self.by_verb.get(v))
            .unwrap_or(&self.default)
    }
}
