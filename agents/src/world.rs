//! The embedded tabletop world: objects with shapes and poses, robots with bases and grippers.
//!
//! The world is physics, never a coordinator: it moves grippers and the objects they hold,
//! decides whether a grasp holds (from its geometric score and a seeded draw), and answers what
//! a robot perceives. Who does what is decided by the agents alone.
//!
//! Frame: metres, +z up, the table top at `z = 0`, its centre at the origin. An object's pose
//! is the pose of its centre.

use crate::grasp;
use crate::profile::CapabilityProfile;
use crate::shape::ObjectShape;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::{Arc, Mutex, MutexGuard};

/// Seconds the gripper takes to close or open.
pub const GRIP_SECONDS: f32 = 0.5;

/// How close (metres) the gripper must be to an object's centre to close on it.
pub const GRIP_TOLERANCE: f32 = 0.02;

/// An object on the table.
#[derive(Clone, Debug, PartialEq)]
pub struct SimObject {
    /// Its name, as leaves name it (`cup`, `pink_bar`, `3`).
    pub name: String,
    /// Its shape.
    pub shape: ObjectShape,
    /// The pose of its centre.
    pub pose: Isometry3<f32>,
    /// Where its centre should end up when a leaf places it without a target.
    pub goal: Option<Point3<f32>>,
    /// The robot holding it, if any.
    pub held_by: Option<usize>,
    /// How many grasps of it failed (each knocked it about).
    pub knocks: u32,
    /// Bumped whenever the object moves, so cached grasp scores know they are stale.
    pub version: u64,
}

/// A robot at the table.
#[derive(Clone, Debug, PartialEq)]
pub struct SimRobot {
    /// Its name (`robot1`, `pr2-1`).
    pub name: String,
    /// The pose of its base frame (see [`crate::profile`]).
    pub base: Isometry3<f32>,
    /// What it can reach and grasp.
    pub profile: CapabilityProfile,
    /// Where its gripper is.
    pub gripper: Point3<f32>,
    /// The object it holds, if any.
    pub holding: Option<usize>,
}

/// Whether allocation counts grasp quality or distance alone.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Metric {
    /// Distance alone, as in the dissertation's baseline trials.
    Distance,
    /// Distance and grasp score (equation 7.1), the default.
    #[default]
    Grasp,
}

/// The whole world. Shared by the robots' bodies as a [`SharedWorld`].
#[derive(Clone, Debug)]
pub struct World {
    /// The objects.
    pub objects: Vec<SimObject>,
    /// The robots.
    pub robots: Vec<SimRobot>,
    /// Grasp scores per robot per object, with the object version they were computed for.
    cache: Vec<Vec<Option<(u64, f32)>>>,
    rng: ChaCha8Rng,
    /// Objects in the simulated person's hands (chapter 5's disturbances).
    person: std::collections::BTreeSet<usize>,
    /// Objects the person is helping to align as they are placed: arms carrying them move
    /// slower.
    aligning: std::collections::BTreeSet<usize>,
    /// Every grasp of a positive score holds (for comparisons with an optimal schedule).
    sure: bool,
}

/// The world, shared between the robots' bodies. Locked only for instants, never across a
/// motion.
pub type SharedWorld = Arc<Mutex<World>>;

/// Locks a shared world (a poisoned lock still holds a usable world).
pub fn lock(world: &SharedWorld) -> MutexGuard<'_, World> {
    world.lock().unwrap_or_else(|p| p.into_inner())
}

impl World {
    /// A world with these objects and robots; `seed` drives grasp outcomes.
    pub fn new(objects: Vec<SimObject>, robots: Vec<SimRobot>, seed: u64) -> World {
        let cache = vec![vec![None; objects.len()]; robots.len()];
        World {
            objects,
            robots,
            cache,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_0f3a),
            person: Default::default(),
            aligning: Default::default(),
            sure: false,
        }
    }

    /// This world with sure grasps: every grasp of a positive score holds (the seeded draws
    /// are still taken). For measuring schedules against an optimum that assumes no failure.
    pub fn with_sure_grasps(mut self) -> World {
        self.sure = true;
        self
    }

    /// Shares the world between bodies.
    pub fn shared(self) -> SharedWorld {
        Arc::new(Mutex::new(self))
    }

    /// The index of the object called `name`.
    pub fn object(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// The world position of `robot`'s shoulder.
    pub fn shoulder(&self, robot: usize) -> Point3<f32> {
        let r = &self.robots[robot];
        r.base * r.profile.reach.shoulder_point()
    }

    /// Whether `robot` can bring its gripper to `point`.
    pub fn reaches(&self, robot: usize, point: &Point3<f32>) -> bool {
        let d = (point - self.shoulder(robot)).norm();
        d <= self.robots[robot].profile.reach.max_distance
    }

    /// `robot`'s grasp score (0–100) for `object` where it is now; cached until it moves.
    pub fn grasp_score(&mut self, robot: usize, object: usize) -> f32 {
        let version = self.objects[object].version;
        if let Some((v, s)) = self.cache[robot][object] {
            if v == version {
                return s;
            }
        }
        let o = &self.objects[object];
        let r = &self.robots[robot];
        let s = grasp::score(&o.shape, &o.pose, &r.base, &r.profile).score;
        self.cache[robot][object] = Some((version, s));
        s
    }

    /// Moves `robot`'s gripper to `to`, carrying what it holds.
    pub fn move_gripper(&mut self, robot: usize, to: Point3<f32>) {
        self.robots[robot].gripper = to;
        if let Some(o) = self.robots[robot].holding {
            let obj = &mut self.objects[o];
            obj.pose.translation = Translation3::from(to.coords);
            obj.version += 1;
        }
    }

    /// Closes `robot`'s gripper on `object`: the grasp holds with the probability its score
    /// gives ([`grasp::succeeds`]), drawn from the world's seeded generator. A failed grasp
    /// knocks the object a little aside.
    pub fn grip(&mut self, robot: usize, object: usize) -> Result<(), GripFailure> {
        let at = self.objects[object].pose.translation.vector;
        let gap = (Point3::from(at) - self.robots[robot].gripper).norm();
        if gap > GRIP_TOLERANCE {
            return Err(GripFailure::NotThere);
        }
        if self.objects[object].held_by.is_some() {
            return Err(GripFailure::Taken);
        }
        let score = self.grasp_score(robot, object);
        let draw: f32 = self.rng.random();
        if grasp::succeeds(score, draw) || (self.sure && score > 0.0) {
            self.objects[object].held_by = Some(robot);
            self.robots[robot].holding = Some(object);
            Ok(())
        } else {
            let nudge = Vector3::new(
                self.rng.random_range(-0.03..0.03),
                self.rng.random_range(-0.03..0.03),
                0.0,
            );
            let obj = &mut self.objects[object];
            obj.pose.translation.vector += nudge;
            obj.knocks += 1;
            obj.version += 1;
            Err(GripFailure::Slipped)
        }
    }

    /// The simulated person takes `object`: out of a gripper, or off the table, into their
    /// hands, where no robot sees or reaches it.
    pub fn person_take(&mut self, object: usize) {
        if let Some(r) = self.objects[object].held_by.take() {
            self.robots[r].holding = None;
        }
        self.person.insert(object);
        self.objects[object].version += 1;
    }

    /// Whether `object` is in the person's hands.
    pub fn person_holds(&self, object: usize) -> bool {
        self.person.contains(&object)
    }

    /// The person puts `object` down at `at`, upright (out of their hands, or out of a robot's
    /// gripper).
    pub fn person_put(&mut self, object: usize, at: Point3<f32>) {
        self.person.remove(&object);
        if let Some(r) = self.objects[object].held_by.take() {
            self.robots[r].holding = None;
        }
        let obj = &mut self.objects[object];
        obj.pose = Isometry3::from_parts(Translation3::from(at.coords), UnitQuaternion::identity());
        obj.version += 1;
    }

    /// The person hands `object` to `robot`: it is in the robot's gripper, where the gripper
    /// is.
    pub fn hand_over(&mut self, object: usize, robot: usize) {
        self.person.remove(&object);
        if let Some(r) = self.objects[object].held_by.take() {
            self.robots[r].holding = None;
        }
        if let Some(o) = self.robots[robot].holding.take() {
            self.objects[o].held_by = None;
        }
        let at = self.robots[robot].gripper;
        let obj = &mut self.objects[object];
        obj.pose.translation = Translation3::from(at.coords);
        obj.held_by = Some(robot);
        obj.version += 1;
        self.robots[robot].holding = Some(object);
    }

    /// The person helps align `object` as it is placed (`on`), or stops (`!on`).
    pub fn set_aligning(&mut self, object: usize, on: bool) {
        if on {
            self.aligning.insert(object);
        } else {
            self.aligning.remove(&object);
        }
    }

    /// How much slower `robot`'s arm moves now: twice as slow while the person aligns what it
    /// carries, else 1.
    pub fn slowdown(&self, robot: usize) -> f32 {
        match self.robots[robot].holding {
            Some(o) if self.aligning.contains(&o) => 2.0,
            _ => 1.0,
        }
    }

    /// Opens `robot`'s gripper: what it held rests where it is, upright.
    pub fn release(&mut self, robot: usize) {
        if let Some(o) = self.robots[robot].holding.take() {
            self.aligning.remove(&o);
            let obj = &mut self.objects[o];
            obj.held_by = None;
            obj.pose.rotation = UnitQuaternion::identity();
            obj.version += 1;
        }
    }
}

/// Why a grip did not hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GripFailure {
    /// The gripper is not at the object.
    NotThere,
    /// Another robot holds it.
    Taken,
    /// The grasp slipped (its score was too poor, or bad luck).
    Slipped,
}

/// A general-purpose robot for teams given as a count (`--robots 2`): approaches from the
/// side and from the top, opens to 12 cm, reaches a metre.
pub fn generic_profile() -> CapabilityProfile {
    use crate::profile::{Approach, GripperProfile, Reach};
    CapabilityProfile {
        name: "robot".into(),
        reach: Reach {
            shoulder: [0.0, 0.0, 0.3],
            min_distance: 0.05,
            max_distance: 1.1,
        },
        arm_speed: 0.3,
        gripper: GripperProfile {
            max_opening: 0.12,
            finger_depth: 0.06,
            finger_width: 0.02,
            approaches: vec![Approach::Sideways, Approach::TopDown],
        },
    }
}
