//! A body without physics, for tests, benchmarks and trying rules out: it knows every object,
//! its motions take no time, and its fitness for each object comes from a function you give.

use super::behaviour::{Body, BodyError, BoxFuture, Capability};
use crate::task::Leaf;
use nalgebra::Point3;

/// A body that is everywhere at once: every object is reachable, every grasp perfect, every
/// motion instant; `fitness(object)` is its distance score.
pub struct IdealBody<F> {
    fitness: F,
}

impl<F: Fn(&str) -> f64 + Send + Sync + 'static> IdealBody<F> {
    /// A body whose distance score for `object` is `fitness(object)`.
    pub fn new(fitness: F) -> IdealBody<F> {
        IdealBody { fitness }
    }
}

impl<F: Fn(&str) -> f64 + Send + Sync + 'static> Body for IdealBody<F> {
    fn capability(&self, object: &str) -> Option<Capability> {
        Some(Capability {
            distance_score: (self.fitness)(object),
            grasp_score: 1.0,
            reachable: true,
        })
    }
    /// It is everywhere at once: its capability is the same wherever its arm is.
    fn best_capability(&self, object: &str) -> Option<Capability> {
        self.capability(object)
    }
    fn locate(&self, _: &str) -> Option<Point3<f32>> {
        Some(Point3::origin())
    }
    fn destination(&self, _: &Leaf) -> Option<Point3<f32>> {
        Some(Point3::origin())
    }
    fn hold_pose(&self, _: &str) -> Option<Point3<f32>> {
        Some(Point3::origin())
    }
    fn move_to(&self, _: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async { Ok(()) })
    }
    fn close_gripper(&self, _: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async { Ok(()) })
    }
    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async { Ok(()) })
    }
}
