//! Speed and separation monitoring of a robot arm near people's hands, in the spirit of
//! ISO/TS 15066: the arm slows when a hand comes within the slow distance and stops before it
//! would come within the stop distance, and the smallest separation reached while it moved is
//! kept for the run's report.
//!
//! The arm moves in short ticks ([`SsmConfig::tick`]). Before each, the monitor looks at the
//! nearest hand: the *protective separation* is the stop distance plus how far the hand and the
//! arm can close in one tick (`stop + (v_hand + v_arm)·tick`, the ISO formula's
//! `S = S_h + S_r + C` with the tick as reaction time); nearer than that the arm waits out the
//! tick, and within `slow − stop` beyond it the arm's speed falls linearly (to at least
//! [`SsmConfig::min_scale`]). A step that takes the arm away from the hand is made at full
//! speed, inside the protective separation too, as long as the hand, however it moves, stays
//! beyond the stop distance. So while it moves, as long as hands are no faster than
//! [`SsmConfig::hand_speed`], the arm never comes within the stop distance of a hand.

use crate::body::SimBody;
use crate::world::{lock, SharedWorld};
use grove_framework::runtime::{Body, BodyError, BoxFuture, Capability};
use grove_framework::task::Leaf;
use nalgebra::Point3;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How far (metres) an arm stopped after a collision backs away from where it was working.
pub const WITHDRAWAL: f32 = 0.15;

/// The monitor's distances and speeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SsmConfig {
    /// Within this distance (metres) of a hand, the arm slows down.
    pub slow: f64,
    /// The arm never moves within this distance of a hand.
    pub stop: f64,
    /// The fastest a hand is taken to move (m/s); ISO 13855 takes 1.6 for hands and arms.
    pub hand_speed: f64,
    /// How often the monitor looks (seconds).
    pub tick: f64,
    /// The slowest the arm goes in the slow zone, as a fraction of its speed.
    pub min_scale: f64,
}

impl Default for SsmConfig {
    /// Slow within 0.30 m, stop at 0.10 m, hands up to 2 m/s, 50 ms ticks, at least 25 % speed.
    fn default() -> SsmConfig {
        SsmConfig {
            slow: 0.30,
            stop: 0.10,
            hand_speed: 2.0,
            tick: 0.05,
            min_scale: 0.25,
        }
    }
}

impl SsmConfig {
    /// Checks the distances: finite, `0 ≤ stop < slow`.
    pub fn validate(&self) -> Result<(), String> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if !(ok(self.stop) && ok(self.slow) && self.stop < self.slow) {
            return Err(format!(
                "the stop distance ({}) must be at least 0 and below the slow distance ({})",
                self.stop, self.slow
            ));
        }
        if !(self.hand_speed.is_finite() && self.hand_speed >= 0.0 && self.tick > 0.0) {
            return Err("hand speed and tick must be positive".into());
        }
        Ok(())
    }
}

/// Where every person's hand is now (metres, table frame), shared by the people (who move
/// them) and the robots' monitors (which read them).
#[derive(Debug, Default)]
pub struct Hands {
    at: Mutex<Vec<Option<Point3<f64>>>>,
}

impl Hands {
    /// Room for `people` hands, none placed yet.
    pub fn new(people: usize) -> Hands {
        Hands {
            at: Mutex::new(vec![None; people]),
        }
    }

    /// Person `i`'s hand is at `p`.
    pub fn set(&self, i: usize, p: Point3<f64>) {
        let mut at = self.at.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(slot) = at.get_mut(i) {
            *slot = Some(p);
        }
    }

    /// Person `i`'s hand, if placed.
    pub fn get(&self, i: usize) -> Option<Point3<f64>> {
        let at = self.at.lock().unwrap_or_else(|e| e.into_inner());
        at.get(i).copied().flatten()
    }

    /// The distance from `p` to the nearest hand (infinite with none).
    pub fn nearest(&self, p: &Point3<f64>) -> f64 {
        let at = self.at.lock().unwrap_or_else(|e| e.into_inner());
        at.iter()
            .flatten()
            .map(|h| (h - p).norm())
            .fold(f64::INFINITY, f64::min)
    }
}

/// What one robot's monitor measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separation {
    /// The smallest hand distance while the arm moved (metres; infinite if no hand was ever
    /// there).
    pub min_moving: f64,
    /// The smallest hand distance seen at all, the arm moving or still.
    pub min_seen: f64,
    /// Ticks the arm waited because a hand was too near.
    pub stops: u64,
    /// Ticks it moved slowed down.
    pub slowed: u64,
}

impl Default for Separation {
    fn default() -> Separation {
        Separation {
            min_moving: f64::INFINITY,
            min_seen: f64::INFINITY,
            stops: 0,
            slowed: 0,
        }
    }
}

/// A robot's body with speed and separation monitoring on its arm's motions; everything else
/// is the simulated body's.
pub struct SafeBody {
    inner: SimBody,
    world: SharedWorld,
    robot: usize,
    hands: Arc<Hands>,
    config: SsmConfig,
    log: Arc<Mutex<Separation>>,
    still: std::sync::atomic::AtomicBool,
}

impl SafeBody {
    /// Robot `robot` of `world`, kept clear of `hands` as `config` says.
    pub fn new(world: SharedWorld, robot: usize, hands: Arc<Hands>, config: SsmConfig) -> SafeBody {
        SafeBody {
            inner: SimBody::new(world.clone(), robot),
            world,
            robot,
            hands,
            config,
            log: Arc::new(Mutex::new(Separation::default())),
            still: std::sync::atomic::AtomicBool::new(false),
        }
    }

    /// What the monitor measured so far (shared: it keeps counting).
    pub fn log(&self) -> Arc<Mutex<Separation>> {
        self.log.clone()
    }

    fn note(&self, f: impl FnOnce(&mut Separation)) {
        f(&mut self.log.lock().unwrap_or_else(|e| e.into_inner()));
    }

    fn gripper(&self) -> (Point3<f64>, f64) {
        let w = lock(&self.world);
        let r = &w.robots[self.robot];
        (r.gripper.cast::<f64>(), f64::from(r.profile.arm_speed))
    }

    /// Moves in monitored ticks to `to`.
    async fn monitored_move(&self, to: Point3<f64>) {
        let c = self.config;
        loop {
            let (at, speed) = self.gripper();
            let left = to - at;
            let distance = left.norm();
            if distance < 1e-6 || speed <= 0.0 {
                break;
            }
            let sep = self.hands.nearest(&at);
            self.note(|l| l.min_seen = l.min_seen.min(sep));
            if self.still.load(std::sync::atomic::Ordering::Relaxed) {
                tokio::time::sleep(Duration::from_secs_f64(c.tick)).await;
                continue;
            }
            let guard = c.stop + (c.hand_speed + speed) * c.tick;
            let mut scale = ((sep - guard) / (c.slow - c.stop)).clamp(c.min_scale, 1.0);
            // A step away from the hand is made at full speed, even within the protective
            // separation, as long as the hand, however it moves, stays beyond the stop
            // distance; a step toward it, only outside the protective separation.
            let full = distance.min(speed * c.tick);
            let away = self.hands.nearest(&(at + left * (full / distance)));
            if away > sep && away >= c.stop + c.hand_speed * c.tick {
                scale = 1.0;
            } else if sep < guard {
                self.note(|l| l.stops += 1);
                tokio::time::sleep(Duration::from_secs_f64(c.tick)).await;
                continue;
            }
            if scale < 1.0 {
                self.note(|l| l.slowed += 1);
            }
            let step = distance.min(speed * scale * c.tick);
            tokio::time::sleep(Duration::from_secs_f64(step / (speed * scale))).await;
            let next = at + left * (step / distance);
            lock(&self.world).move_gripper(self.robot, next.cast::<f32>());
            let after = self.hands.nearest(&next);
            self.note(|l| {
                l.min_moving = l.min_moving.min(sep).min(after);
                l.min_seen = l.min_seen.min(after);
            });
        }
        self.wait_while_still().await;
    }

    /// While the robot holds still (asking a person), waits; a motion or grip that ends
    /// meanwhile is not over until it may go on.
    async fn wait_while_still(&self) {
        while self.still.load(std::sync::atomic::Ordering::Relaxed) {
            tokio::time::sleep(Duration::from_secs_f64(self.config.tick)).await;
        }
    }
}

impl Body for SafeBody {
    fn capability(&self, object: &str) -> Option<Capability> {
        self.inner.capability(object)
    }

    fn locate(&self, object: &str) -> Option<Point3<f32>> {
        self.inner.locate(object)
    }

    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        self.inner.destination(leaf)
    }

    fn hold_pose(&self, object: &str) -> Option<Point3<f32>> {
        self.inner.hold_pose(object)
    }

    fn move_to(&self, to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async move {
            if !lock(&self.world).reaches(self.robot, &to) {
                return Err(BodyError::Unreachable(format!(
                    "({:.2}, {:.2}, {:.2})",
                    to.x, to.y, to.z
                )));
            }
            self.monitored_move(to.cast::<f64>()).await;
            // The last tick lands on the point exactly.
            lock(&self.world).move_gripper(self.robot, to);
            Ok(())
        })
    }

    fn close_gripper(&self, object: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        let object = object.to_string();
        Box::pin(async move {
            let r = self.inner.close_gripper(&object).await;
            self.wait_while_still().await;
            r
        })
    }

    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async move {
            let r = self.inner.open_gripper().await;
            self.wait_while_still().await;
            r
        })
    }

    fn halt(&self) {
        self.inner.halt();
    }

    fn hold_still(&self, still: bool) {
        self.still
            .store(still, std::sync::atomic::Ordering::Relaxed);
    }

    /// Lets go of what it holds and backs the arm off toward its home (above its side of the
    /// table) by up to [`WITHDRAWAL`], monitored like any motion.
    fn withdraw(&self) -> BoxFuture<'_, ()> {
        Box::pin(async move {
            let (at, home) = {
                let mut w = lock(&self.world);
                w.release(self.robot);
                let r = &w.robots[self.robot];
                (r.gripper, r.base * Point3::new(0.25, 0.0, 0.3))
            };
            let back = home - at;
            let to = if back.norm() <= WITHDRAWAL {
                home
            } else {
                at + back * (WITHDRAWAL / back.norm())
            };
            self.monitored_move(to.cast::<f64>()).await;
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::place_robots;
    use crate::scenario::robots_from_arg;
    use crate::world::World;

    fn one_robot() -> SharedWorld {
        let robots = robots_from_arg("1").and_then(|r| place_robots(&r));
        World::new(Vec::new(), robots.unwrap_or_default(), 1).shared()
    }

    #[tokio::test(start_paused = true)]
    async fn with_no_hand_the_arm_moves_at_full_speed() {
        let world = one_robot();
        let body = SafeBody::new(
            world.clone(),
            0,
            Arc::new(Hands::new(1)),
            SsmConfig::default(),
        );
        let from = lock(&world).robots[0].gripper;
        let to = from + nalgebra::Vector3::new(0.0, 0.3, 0.0);
        let start = tokio::time::Instant::now();
        assert!(body.move_to(to).await.is_ok());
        let took = start.elapsed().as_secs_f64();
        assert!((took - 1.0).abs() < 0.02, "0.3 m at 0.3 m/s took {took}");
        assert_eq!(lock(&world).robots[0].gripper, to);
        assert_eq!(body.log().lock().map(|l| l.stops).unwrap_or(1), 0);
    }

    #[tokio::test(start_paused = true)]
    async fn a_hand_in_the_way_stops_the_arm_until_it_leaves() {
        let world = one_robot();
        let hands = Arc::new(Hands::new(1));
        let body = SafeBody::new(world.clone(), 0, hands.clone(), SsmConfig::default());
        let from = lock(&world).robots[0].gripper;
        let to = from + nalgebra::Vector3::new(0.0, 0.4, 0.0);
        // The hand waits on the path, 20 cm past the start, for 3 s.
        hands.set(
            0,
            (from + nalgebra::Vector3::new(0.0, 0.2, 0.0)).cast::<f64>(),
        );
        let h = hands.clone();
        tokio::spawn(async move {
            tokio::time::sleep(Duration::from_secs(3)).await;
            h.set(0, Point3::new(5.0, 5.0, 5.0));
        });
        let start = tokio::time::Instant::now();
        assert!(body.move_to(to).await.is_ok());
        let took = start.elapsed().as_secs_f64();
        assert!(took > 3.0, "the arm went through the hand ({took} s)");
        let log = *body.log().lock().unwrap_or_else(|e| e.into_inner());
        assert!(log.stops > 0, "{log:?}");
        assert!(log.min_moving >= 0.10, "{log:?}");
    }
}
