//! # grove-agents
//!
//! Simulated robots in an embedded tabletop world: the [`world`] (objects and robots, physics
//! only), each robot's [`body`] (the framework's `Body` interface), capability [`profile`]s,
//! geometric [`grasp`] scoring, [`scenario`]s that put a task, a team and a table together, and
//! [`trials`] that run one task many times and count the order objects were grabbed in, and
//! the [`compare`]ison of allocation metrics of the dissertation's section 7.2, and [`intent`]
//! recognition of which object a person's hand is going for (section 6.1.2). For fault
//! recovery (chapter 5): the [`faults`] monitors over PickAndPlace's steps, and the
//! [`disturb`]ance file saying what a simulated person does to the world, and the [`recovery`]
//! hooks that run them with a person in a team's run.
#![warn(missing_docs)]

pub mod body;
pub mod chaos;
pub mod compare;
pub mod disturb;
pub mod faults;
pub mod grasp;
pub mod human;
pub mod human_team;
pub mod intent;
pub mod long_table;
pub mod profile;
pub mod recovery;
pub mod recovery_trials;
pub mod relations;
pub mod runner;
pub mod safety;
pub mod scenario;
pub mod shape;
pub mod sim_optimal;
pub mod trials;
pub mod world;

pub use body::SimBody;
pub use runner::SimRunner;
pub use scenario::{
    build_world, check_task, place_robots, robots_from_arg, sim_team, Scenario, Setup,
};
pub use world::{Metric, SharedWorld, World};
