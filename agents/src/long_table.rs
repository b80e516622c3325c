//! The long table: the default world grown for tasks with more objects than the round table
//! holds.
//!
//! The round table of [`crate::scenario`] (0.9 × 0.6 m, robots around it) holds about two dozen
//! generated objects. For more, the table grows into a long one, 1.2 m deep, with the robots
//! spread along both long sides (alternating sides, staggered so their reaches interlock) and
//! the table as long as the team: each robot brings about 1.6 m of table within its reach. Spots
//! lie on a hexagonal grid of [`SPACING`] pitch, taken in a seeded random order; every object
//! is placed where some robot grasps it with at least [`GENERATED_MIN_SCORE`] and can reach its
//! goal spot, as on the round table. The frame is the same: the table's centre at the origin.
//!
//! What fits is bounded by the team's reach, so a task with more objects than its robots can
//! reach gets a clear error saying how many robots it needs, never an endless search.

use crate::grasp::{self, standing_pose};
use crate::scenario::{ScenarioError, GENERATED_MIN_SCORE, SPACING};
use crate::shape::ObjectShape;
use crate::world::{SimObject, SimRobot, World};
use grove_framework::task::{Tree, ROBOT_TARGET};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f32::consts::PI;

/// Half the long table's depth (y), metres.
pub const LONG_HALF_Y: f32 = 0.6;
/// Distance from a long side to the bases of the robots along it, metres.
pub const SIDE_GAP: f32 = 0.25;
/// Table length per robot on one side, metres (robots on the two sides are staggered by half).
pub const ROBOT_PITCH: f32 = 1.6;
/// How far the table runs past the outermost robots, metres.
pub const END_MARGIN: f32 = 0.7;
/// More generated objects than this go on the long table at once: the round table never holds
/// them (about 60 spots fit on it at random, two per object). Fewer are tried on the round
/// table first, so every task it holds keeps the world it always had.
pub const ROUND_TABLE_OBJECTS: usize = 40;
/// Objects the long table holds per robot, about (for the error when a team is too small).
pub const OBJECTS_PER_ROBOT: usize = 40;

/// Shapes tried for one object before the next spot is tried.
const SHAPE_TRIES: usize = 6;

/// Spreads `robots` along the long table: robot `i` on the near side (−y, facing +y) when `i`
/// is even, on the far side otherwise, each side's robots [`ROBOT_PITCH`] apart, the far side
/// offset by half a pitch; the whole centred on the origin.
pub fn spread(robots: &mut [SimRobot]) {
    let n = robots.len();
    let xs: Vec<f32> = (0..n)
        .map(|i| (i / 2) as f32 * ROBOT_PITCH + if i % 2 == 1 { ROBOT_PITCH / 2.0 } else { 0.0 })
        .collect();
    let mid = xs.iter().copied().fold(f32::NEG_INFINITY, f32::max) / 2.0;
    for (i, r) in robots.iter_mut().enumerate() {
        let (y, heading) = if i % 2 == 0 {
            (-(LONG_HALF_Y + SIDE_GAP), PI / 2.0)
        } else {
            (LONG_HALF_Y + SIDE_GAP, -PI / 2.0)
        };
        r.base = Isometry3::from_parts(
            Translation3::new(xs[i] - mid.max(0.0), y, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading),
        );
        r.gripper = r.base * Point3::new(0.25, 0.0, 0.3);
    }
}

/// The long table's half-length (x) for these robots (already [`spread`]).
pub fn half_length(robots: &[SimRobot]) -> f32 {
    robots
        .iter()
        .map(|r| r.base.translation.x.abs())
        .fold(0.0, f32::max)
        + END_MARGIN
}

/// The grid of spots on a table of these half sizes: hexagonal, [`SPACING`] apart.
fn grid(half_x: f32, half_y: f32) -> Vec<Point3<f32>> {
    let row = SPACING * 3f32.sqrt() / 2.0;
    let mut spots = Vec::new();
    let mut y = -half_y + SPACING / 2.0;
    let mut odd = false;
    while y <= half_y - SPACING / 2.0 {
        let mut x = -half_x + SPACING / 2.0 + if odd { SPACING / 2.0 } else { 0.0 };
        while x <= half_x - SPACING / 2.0 {
            spots.push(Point3::new(x, y, 0.0));
            x += SPACING;
        }
        y += row;
        odd = !odd;
    }
    spots
}

/// Builds the long-table world of `tree` for `robots` (already [`spread`]): every object a
/// leaf names generated from `seed`, with a goal spot.
pub fn build(tree: &Tree, robots: Vec<SimRobot>, seed: u64) -> Result<World, ScenarioError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x0001_06e7_ab1e);
    let half_x = half_length(&robots);
    let mut spots = grid(half_x, LONG_HALF_Y);
    spots.shuffle(&mut rng);
    let mut free = vec![true; spots.len()];
    let probe = World::new(Vec::new(), robots.clone(), seed);
    let names: Vec<String> = tree
        .objects()
        .into_iter()
        .filter(|n| n != ROBOT_TARGET)
        .collect();
    let mut objects = Vec::with_capacity(names.len());
    for name in &names {
        let object =
            place(name, &probe, &robots, &spots, &mut free, &mut rng).ok_or_else(|| {
                ScenarioError::Object {
                    object: name.clone(),
                    message: format!(
                    "the default world holds about {} objects within reach of {} robots and this \
                     task has {}: give more robots (--robots) or a scenario file",
                    OBJECTS_PER_ROBOT * robots.len(),
                    robots.len(),
                    names.len()
                ),
                }
            })?;
        objects.push(object);
    }
    Ok(World::new(objects, robots, seed))
}

/// Places one object: the first free spot (in the shuffled order) where some robot grasps one
/// of a few random shapes well and reaches a free goal spot; the goal is the next free spot in
/// the shuffled order that such a robot reaches (the grid keeps spots [`SPACING`] apart).
fn place(
    name: &str,
    probe: &World,
    robots: &[SimRobot],
    spots: &[Point3<f32>],
    free: &mut [bool],
    rng: &mut ChaCha8Rng,
) -> Option<SimObject> {
    let shapes: Vec<ObjectShape> = (0..SHAPE_TRIES)
        .map(|_| crate::scenario::random_shape(rng))
        .collect();
    for (at, spot) in spots.iter().enumerate() {
        if !free[at] {
            continue;
        }
        let yaw = rng.random_range(0.0..PI);
        for shape in &shapes {
            let pose = standing_pose(shape, spot.x, spot.y, yaw);
            let half = shape.height() / 2.0;
            let centre = Point3::new(spot.x, spot.y, half);
            let able: Vec<usize> = (0..robots.len())
                .filter(|&r| probe.reaches(r, &centre))
                .filter(|&r| {
                    let rb = &robots[r];
                    grasp::score(shape, &pose, &rb.base, &rb.profile).score >= GENERATED_MIN_SCORE
                })
                .collect();
            if able.is_empty() {
                continue;
            }
            let goal = (0..spots.len())
                .filter(|&g| g != at && free[g])
                .find(|&g| {
                    let p = Point3::new(spots[g].x, spots[g].y, half);
                    able.iter().any(|&r| probe.reaches(r, &p))
                })?;
            free[at] = false;
            free[goal] = false;
            return Some(SimObject {
                name: name.to_string(),
                shape: *shape,
                pose,
                goal: Some(Point3::new(spots[goal].x, spots[goal].y, half)),
                held_by: None,
                knocks: 0,
                version: 0,
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{place_robots, robots_from_arg};

    #[test]
    fn spots_keep_their_spacing() {
        let spots = grid(1.0, 0.6);
        for (i, a) in spots.iter().enumerate() {
            for b in &spots[i + 1..] {
                assert!((a - b).norm() >= SPACING * 0.999);
            }
            assert!(a.x.abs() <= 1.0 && a.y.abs() <= 0.6);
        }
    }

    #[test]
    fn spread_robots_face_the_table_and_are_centred() {
        let mut robots = place_robots(&robots_from_arg("4").unwrap()).unwrap();
        spread(&mut robots);
        let xs: Vec<f32> = robots.iter().map(|r| r.base.translation.x).collect();
        let (lo, hi) = xs
            .iter()
            .fold((f32::MAX, f32::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        assert!((lo + hi).abs() < 1e-4, "{xs:?}");
        for r in &robots {
            // Forward (+x of the base) points at the table's long axis.
            let forward = r.base.rotation * Vector3::x();
            assert!(forward.y * -r.base.translation.y.signum() > 0.99);
        }
    }
}
