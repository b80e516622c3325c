//! What crosses between an agent's body and the world process: actions, their outcomes, and
//! the world's state (JSON: small, and readable when watched with zenoh's tools).

use grove_agents::World;
use grove_framework::runtime::BodyError;
use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};

/// One thing a robot's arm does in the world.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Act {
    /// Moves the gripper (and what it holds) to this point, taking the motion's time.
    Move {
        /// The point, in metres.
        to: [f32; 3],
    },
    /// Closes the gripper on this object.
    Close {
        /// The object's name.
        object: String,
    },
    /// Opens the gripper.
    Open,
}

/// Why an act failed, on the wire (a [`BodyError`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ActError {
    /// The grasp slipped.
    GraspFailed(String),
    /// No such object.
    UnknownObject(String),
    /// Out of reach.
    Unreachable(String),
    /// Anything else.
    Other(String),
}

impl From<BodyError> for ActError {
    fn from(e: BodyError) -> ActError {
        match e {
            BodyError::GraspFailed { object } => ActError::GraspFailed(object),
            BodyError::UnknownObject(o) => ActError::UnknownObject(o),
            BodyError::Unreachable(p) => ActError::Unreachable(p),
            BodyError::Other(s) => ActError::Other(s),
        }
    }
}

impl From<ActError> for BodyError {
    fn from(e: ActError) -> BodyError {
        match e {
            ActError::GraspFailed(object) => BodyError::GraspFailed { object },
            ActError::UnknownObject(o) => BodyError::UnknownObject(o),
            ActError::Unreachable(p) => BodyError::Unreachable(p),
            ActError::Other(s) => BodyError::Other(s),
        }
    }
}

/// The world's answer to an act: how it went, and the world right after.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActReply {
    /// The outcome.
    pub result: Result<(), ActError>,
    /// The world after it.
    pub state: WorldState,
}

/// The part of the world that changes: every object's pose and holder, every gripper.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldState {
    /// Bumped by the world process on every change; a copy applies only newer states.
    pub seq: u64,
    /// The objects, in the world's order.
    pub objects: Vec<ObjectState>,
    /// The robots, in the world's order.
    pub robots: Vec<RobotState>,
}

/// One object's changing part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectState {
    /// Its name (a copy checks it has the same objects).
    pub name: String,
    /// Its pose.
    pub pose: Isometry3<f32>,
    /// Who holds it.
    pub held_by: Option<usize>,
    /// Failed grasps of it.
    pub knocks: u32,
    /// Its version (cached grasp scores key on it).
    pub version: u64,
}

/// One robot's changing part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Its name.
    pub name: String,
    /// Where its gripper is.
    pub gripper: Point3<f32>,
    /// What it holds.
    pub holding: Option<usize>,
}

impl WorldState {
    /// The changing part of `world`, numbered `seq`.
    pub fn capture(world: &World, seq: u64) -> WorldState {
        WorldState {
            seq,
            objects: world
                .objects
                .iter()
                .map(|o| ObjectState {
                    name: o.name.clone(),
                    pose: o.pose,
                    held_by: o.held_by,
                    knocks: o.knocks,
                    version: o.version,
                })
                .collect(),
            robots: world
                .robots
                .iter()
                .map(|r| RobotState {
                    name: r.name.clone(),
                    gripper: r.gripper,
                    holding: r.holding,
                })
                .collect(),
        }
    }

    /// Makes `world` (a copy built from the same task and team) look like this state; an
    /// error when it has other objects or robots.
    pub fn apply(&self, world: &mut World) -> Result<(), String> {
        let same_objects = world.objects.len() == self.objects.len()
            && world
                .objects
                .iter()
                .zip(&self.objects)
                .all(|(o, s)| o.name == s.name);
        let same_robots = world.robots.len() == self.robots.len()
            && world
                .robots
                .iter()
                .zip(&self.robots)
                .all(|(r, s)| r.name == s.name);
        if !same_objects || !same_robots {
            return Err(
                "the world process serves another table (other objects or robots): start every \
                 process of the team with the same task, team and seed"
                    .into(),
            );
        }
        for (o, s) in world.objects.iter_mut().zip(&self.objects) {
            o.pose = s.pose;
            o.held_by = s.held_by.filter(|&r| r < self.robots.len());
            o.knocks = s.knocks;
            o.version = s.version;
        }
        let n = self.objects.len();
        for (r, s) in world.robots.iter_mut().zip(&self.robots) {
            r.gripper = s.gripper;
            r.holding = s.holding.filter(|&o| o < n);
        }
        Ok(())
    }
}
