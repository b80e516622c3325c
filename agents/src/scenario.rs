//! Scenarios: a task, a team and a table of objects — from a file, or generated from a seed.
//!
//! ```yaml
//! task: (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))
//! robots:
//!   - profile: pr2                 # a built-in profile, or a whole profile map
//!     base: [0.0, -0.6, 90]        # x, y (metres), heading (degrees); default: around the table
//!   - {name: helper, profile: baxter}
//! objects:                         # objects a leaf names but this list lacks are generated
//!   - {name: cup, shape: {cylinder: {radius: 0.04, height: 0.1}}, at: [0.1, 0.0], goal: [0.3, 0.2]}
//! weights: {distance: 1.0, grasp: 1.0}
//! seed: 7
//! ```

use crate::body::SimBody;
use crate::grasp::{self, standing_pose};
use crate::profile::{CapabilityProfile, BUILTIN_PROFILES};
use crate::relations::{check_relations, RelationError};
use crate::shape::ObjectShape;
use crate::world::{generic_profile, Metric, SharedWorld, SimObject, SimRobot, World};
use grove_framework::runtime::Team;
use grove_framework::task::{self, TaskFileError, Tree, TreeError, TreeSpec, ROBOT_TARGET};
use grove_nodes::{standard_behaviours, standard_rules, Weights};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::f32::consts::PI;
use std::sync::Arc;
use thiserror::Error;

/// Distance from the table's centre to each robot's base, in metres.
pub const BASE_RADIUS: f32 = 0.6;
/// Objects are generated within this half-width (x) of the table's centre.
pub const TABLE_HALF_X: f32 = 0.45;
/// Objects are generated within this half-depth (y) of the table's centre.
pub const TABLE_HALF_Y: f32 = 0.3;
/// The least distance between generated spots (object and goal centres).
pub const SPACING: f32 = 0.08;
/// A generated object is placed only where some robot of the team that can bring it to its
/// goal grasps it with at least this score (0–100): such a grasp holds 95 % of the time
/// ([`grasp::success_probability`]), so the team is all but sure to get it done within its
/// attempts. Other robots may score anything, 0 included (too wide for their gripper).
pub const GENERATED_MIN_SCORE: f32 = 40.0;

/// A scenario file.
#[derive(Clone, Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a scenario: a map with `task` and optionally `robots`, `objects`, `weights`, `seed`, `name`"
)]
pub struct Scenario {
    /// A name for reports.
    #[serde(default)]
    pub name: Option<String>,
    /// The task.
    pub task: TreeSpec,
    /// The team; empty means "as many generic robots as `--robots` says".
    #[serde(default)]
    pub robots: Vec<RobotSpec>,
    /// Objects placed by hand; the others are generated.
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    /// Equation 7.1's weights; default distance 1, grasp 1.
    #[serde(default)]
    pub weights: Option<WeightsSpec>,
    /// The seed for generated objects and grasp outcomes.
    #[serde(default)]
    pub seed: Option<u64>,
}

/// One robot of a scenario.
#[derive(Clone, Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a robot: a map such as {name: r1, profile: pr2, base: [0.0, -0.6, 90]}"
)]
pub struct RobotSpec {
    /// Its name; default: the profile's name and position (`pr2-1`) or `robotN`.
    #[serde(default)]
    pub name: Option<String>,
    /// Its capability profile; default: a generic robot.
    #[serde(default)]
    pub profile: Option<ProfileSpec>,
    /// `[x, y, heading in degrees]`; default: evenly around the table, facing its centre.
    #[serde(default)]
    pub base: Option<[f32; 3]>,
}

/// A profile by built-in name, or written out.
#[derive(Clone, Debug)]
pub enum ProfileSpec {
    /// `pr2`, `baxter`.
    Named(String),
    /// A whole profile.
    Inline(CapabilityProfile),
}

impl<'de> Deserialize<'de> for ProfileSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<ProfileSpec, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = ProfileSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(
                    f,
                    "a built-in profile name ({}) or a whole profile map",
                    BUILTIN_PROFILES.join(", ")
                )
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<ProfileSpec, E> {
                Ok(ProfileSpec::Named(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<ProfileSpec, A::Error> {
                let d = serde::de::value::MapAccessDeserializer::new(map);
                CapabilityProfile::deserialize(d).map(ProfileSpec::Inline)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// One object of a scenario.
#[derive(Clone, Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "an object: a map such as {name: cup, shape: {ball: {radius: 0.03}}, at: [0.1, 0.0]}"
)]
pub struct ObjectSpec {
    /// Its name, as the leaves name it.
    pub name: String,
    /// Its shape.
    pub shape: ObjectShape,
    /// `[x, y]` or `[x, y, heading in degrees]` on the table.
    pub at: Vec<f32>,
    /// `[x, y]`: where a leaf without a target puts it; default: generated.
    #[serde(default)]
    pub goal: Option<[f32; 2]>,
}

/// Equation 7.1's weights in a scenario file.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "weights: a map {distance: 1.0, grasp: 1.0}"
)]
pub struct WeightsSpec {
    /// w_d.
    pub distance: f64,
    /// w_g.
    pub grasp: f64,
}

/// A scenario that cannot be set up, saying what is wrong.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read {file}")]
    Io {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a scenario.
    #[error("{file}: {message}")]
    Format {
        /// The file.
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// The task inside is malformed.
    #[error(transparent)]
    Task(#[from] TaskFileError),
    /// `--robots` is neither a count nor a list of profiles.
    #[error("--robots {given}: give a count (2) or built-in profiles ({known}), comma-separated")]
    Robots {
        /// What was given.
        given: String,
        /// The built-in profile names.
        known: String,
    },
    /// A profile that cannot be used.
    #[error("robot {robot}: {message}")]
    Profile {
        /// Which robot.
        robot: String,
        /// What is wrong.
        message: String,
    },
    /// A number that cannot be used (not finite, or out of its range).
    #[error("{field}: {problem}")]
    Number {
        /// Which field of what (`robot 1 (pr2-1), base`).
        field: String,
        /// What is wrong, with the value.
        problem: String,
    },
    /// Something wrong in a scenario file, naming the file (said in this message, so not a
    /// `source`).
    #[error("{file}: {error}")]
    InFile {
        /// The file.
        file: String,
        /// What is wrong in it.
        error: Box<ScenarioError>,
    },
    /// The task tree cannot be run (said in this message, so not a `source`).
    #[error("in the task, {0}")]
    Tree(TreeError),
    /// A leaf of the task names a relation the world does not know.
    #[error("in the task, {0}")]
    Relation(RelationError),
    /// An object that cannot be used.
    #[error("object `{object}`: {message}")]
    Object {
        /// Which object.
        object: String,
        /// What is wrong.
        message: String,
    },
}

impl Scenario {
    /// Reads a scenario file (YAML, or JSON).
    pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: file.clone(),
            source,
        })?;
        Scenario::from_text(&text, &file)
    }

    /// Reads a scenario's text; `origin` names it in errors.
    pub fn from_text(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario =
            grove_framework::task::from_json_or_yaml(text).map_err(|message| {
                ScenarioError::Format {
                    file: origin.to_string(),
                    message,
                }
            })?;
        scenario.check_numbers().map_err(|e| e.in_file(origin))?;
        Ok(scenario)
    }

    /// Checks every number the file gives: poses and goals finite, weights finite and not
    /// negative. Each refusal names the field.
    pub fn check_numbers(&self) -> Result<(), ScenarioError> {
        let finite = |field: String, values: &[f32]| {
            if values.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(ScenarioError::Number {
                    field,
                    problem: format!("must be finite numbers, got {values:?}"),
                })
            }
        };
        for (i, robot) in self.robots.iter().enumerate() {
            if let Some(base) = &robot.base {
                let who = robot.name.as_deref().map_or(String::new(), |n| {
                    format!(" ({})", grove_framework::task::limits::shorten(n))
                });
                finite(format!("robot {}{who}, `base`", i + 1), base)?;
            }
        }
        for object in &self.objects {
            let name = grove_framework::task::limits::quote(&object.name);
            finite(format!("object {name}, `at`"), &object.at)?;
            if let Some(goal) = &object.goal {
                finite(format!("object {name}, `goal`"), goal)?;
            }
        }
        if let Some(w) = &self.weights {
            for (field, value) in [("distance", w.distance), ("grasp", w.grasp)] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(ScenarioError::Number {
                        field: format!("weights, `{field}`"),
                        problem: format!("must be a finite number, 0 or more, got {value:?}"),
                    });
                }
            }
        }
        Ok(())
    }

    /// The scenario's task, checked.
    pub fn tree(&self, origin: &str) -> Result<Tree, ScenarioError> {
        let file = grove_framework::task::TaskFile {
            name: self.name.clone(),
            tree: self.task.clone(),
        };
        Ok(file.tree(origin)?)
    }

    /// The weights (default distance 1, grasp 1), with `metric` overriding: distance alone
    /// sets the grasp weight to 0.
    pub fn weights(&self, metric: Metric) -> Weights {
        let w = self.weights.map_or(Weights::default(), |w| Weights {
            distance: w.distance,
            grasp: w.grasp,
        });
        match metric {
            Metric::Grasp => w,
            Metric::Distance => Weights { grasp: 0.0, ..w },
        }
    }
}

/// Reads `--robots`: a count (`3`: generic robots `robot1`…) or built-in profiles
/// (`pr2,baxter`: robots `pr2-1`, `baxter-2`).
pub fn robots_from_arg(arg: &str) -> Result<Vec<RobotSpec>, ScenarioError> {
    let bad = || ScenarioError::Robots {
        given: arg.to_string(),
        known: BUILTIN_PROFILES.join(", "),
    };
    if let Ok(n) = arg.trim().parse::<usize>() {
        if n == 0 || n > 64 {
            return Err(bad());
        }
        return Ok((1..=n)
            .map(|i| RobotSpec {
                name: Some(format!("robot{i}")),
                profile: None,
                base: None,
            })
            .collect());
    }
    arg.split(',')
        .enumerate()
        .map(|(i, name)| {
            let name = name.trim();
            if CapabilityProfile::builtin(name).is_none() {
                return Err(bad());
            }
            Ok(RobotSpec {
                name: Some(format!("{name}-{}", i + 1)),
                profile: Some(ProfileSpec::Named(name.to_string())),
                base: None,
            })
        })
        .collect()
}

/// The robots of `specs`, named, profiled and placed around the table.
pub fn place_robots(specs: &[RobotSpec]) -> Result<Vec<SimRobot>, ScenarioError> {
    let n = specs.len();
    let mut robots = Vec::with_capacity(n);
    for (i, spec) in specs.iter().enumerate() {
        let profile = match &spec.profile {
            None => generic_profile(),
            Some(ProfileSpec::Inline(p)) => p.clone(),
            Some(ProfileSpec::Named(name)) => {
                CapabilityProfile::builtin(name).ok_or_else(|| ScenarioError::Profile {
                    robot: format!("{}", i + 1),
                    message: format!(
                        "no built-in profile `{name}` (built in: {})",
                        BUILTIN_PROFILES.join(", ")
                    ),
                })?
            }
        };
        let name = spec.name.clone().unwrap_or_else(|| match &spec.profile {
            Some(_) => format!("{}-{}", profile.name, i + 1),
            None => format!("robot{}", i + 1),
        });
        profile.validate().map_err(|e| ScenarioError::Profile {
            robot: name.clone(),
            message: e.to_string(),
        })?;
        let base = match spec.base {
            Some([x, y, heading]) => Isometry3::from_parts(
                Translation3::new(x, y, 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading.to_radians()),
            ),
            None => {
                // Evenly around the table, the first at -y, each facing the centre.
                let angle = -PI / 2.0 + 2.0 * PI * i as f32 / n as f32;
                let (x, y) = (BASE_RADIUS * angle.cos(), BASE_RADIUS * angle.sin());
                Isometry3::from_parts(
                    Translation3::new(x, y, 0.0),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle + PI),
                )
            }
        };
        let gripper = base * Point3::new(0.25, 0.0, 0.3);
        robots.push(SimRobot {
            name,
            base,
            profile,
            gripper,
            holding: None,
        });
    }
    Ok(robots)
}

/// Builds the world of a task: the given objects where they are given, every other object a
/// leaf names generated from `seed` — a random shape and size (boxes, cylinders, balls) at a
/// random free spot on the table, with a free goal spot, such that at least one robot can
/// grasp it there with a score of at least [`GENERATED_MIN_SCORE`] and reach its goal.
pub fn build_world(
    tree: &Tree,
    robots: Vec<SimRobot>,
    given: &[ObjectSpec],
    seed: u64,
) -> Result<World, ScenarioError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut objects: Vec<SimObject> = Vec::new();
    let mut taken: Vec<Point3<f32>> = Vec::new();
    for spec in given {
        let (x, y, heading) = match spec.at.as_slice() {
            [x, y] => (*x, *y, 0.0),
            [x, y, h] => (*x, *y, *h),
            _ => {
                return Err(ScenarioError::Object {
                    object: spec.name.clone(),
                    message: "`at` is [x, y] or [x, y, heading]".into(),
                })
            }
        };
        if objects.iter().any(|o| o.name == spec.name) {
            return Err(ScenarioError::Object {
                object: spec.name.clone(),
                message: "listed twice".into(),
            });
        }
        check_shape(&spec.name, &spec.shape)?;
        let pose = standing_pose(&spec.shape, x, y, heading.to_radians());
        taken.push(Point3::new(x, y, 0.0));
        let goal = spec
            .goal
            .map(|[gx, gy]| Point3::new(gx, gy, spec.shape.height() / 2.0));
        if let Some(g) = goal {
            taken.push(Point3::new(g.x, g.y, 0.0));
        }
        objects.push(SimObject {
            name: spec.name.clone(),
            shape: spec.shape,
            pose,
            goal,
            held_by: None,
            knocks: 0,
            version: 0,
        });
    }
    let probe = World::new(Vec::new(), robots.clone(), seed);
    for name in tree.objects() {
        if name == ROBOT_TARGET || objects.iter().any(|o| o.name == name) {
            continue;
        }
        let object = generate(&name, &probe, &robots, &mut rng, &taken)?;
        taken.push(Point3::new(
            object.pose.translation.x,
            object.pose.translation.y,
            0.0,
        ));
        if let Some(g) = object.goal {
            taken.push(Point3::new(g.x, g.y, 0.0));
        }
        objects.push(object);
    }
    // Objects placed by hand get a goal spot too, if they lack one.
    for object in objects.iter_mut().filter(|o| o.goal.is_none()) {
        let half = object.shape.height() / 2.0;
        if let Some(g) = free_spot(&mut rng, &taken, |p| {
            (0..robots.len()).any(|r| probe.reaches(r, &Point3::new(p.x, p.y, half)))
        }) {
            taken.push(g);
            object.goal = Some(Point3::new(g.x, g.y, half));
        }
    }
    Ok(World::new(objects, robots, seed))
}

fn check_shape(name: &str, shape: &ObjectShape) -> Result<(), ScenarioError> {
    let sizes: Vec<f32> = match *shape {
        ObjectShape::Box { size } => size.to_vec(),
        ObjectShape::Cylinder { radius, height } => vec![radius, height],
        ObjectShape::Ball { radius } => vec![radius],
    };
    if sizes.iter().all(|s| s.is_finite() && *s > 0.0 && *s < 2.0) {
        Ok(())
    } else {
        Err(ScenarioError::Object {
            object: name.to_string(),
            message: format!("sizes must be positive and under 2 m, got {sizes:?}"),
        })
    }
}

fn free_spot(
    rng: &mut ChaCha8Rng,
    taken: &[Point3<f32>],
    ok: impl Fn(&Point3<f32>) -> bool,
) -> Option<Point3<f32>> {
    for _ in 0..500 {
        let p = Point3::new(
            rng.random_range(-TABLE_HALF_X..TABLE_HALF_X),
            rng.random_range(-TABLE_HALF_Y..TABLE_HALF_Y),
            0.0,
        );
        if taken.iter().all(|t| (t - p).norm() >= SPACING) && ok(&p) {
            return Some(p);
        }
    }
    None
}

pub(crate) fn random_shape(rng: &mut ChaCha8Rng) -> ObjectShape {
    match rng.random_range(0..3) {
        0 => ObjectShape::Box {
            size: [
                rng.random_range(0.03..0.085),
                rng.random_range(0.03..0.085),
                rng.random_range(0.05..0.14),
            ],
        },
        1 => ObjectShape::Cylinder {
            radius: rng.random_range(0.018..0.042),
            height: rng.random_range(0.06..0.18),
        },
        _ => ObjectShape::Ball {
            radius: rng.random_range(0.02..0.04),
        },
    }
}

fn generate(
    name: &str,
    probe: &World,
    robots: &[SimRobot],
    rng: &mut ChaCha8Rng,
    taken: &[Point3<f32>],
) -> Result<SimObject, ScenarioError> {
    for _ in 0..400 {
        let shape = random_shape(rng);
        let Some(spot) = free_spot(rng, taken, |_| true) else {
            break;
        };
        let yaw = rng.random_range(0.0..PI);
        let pose = standing_pose(&shape, spot.x, spot.y, yaw);
        let half = shape.height() / 2.0;
        // Only robots that grasp it comfortably count: a robot that can barely hold it fails
        // most of its attempts, and may be the only one that can grasp it at all.
        let able: Vec<usize> = (0..robots.len())
            .filter(|&r| {
                let rb = &robots[r];
                grasp::score(&shape, &pose, &rb.base, &rb.profile).score >= GENERATED_MIN_SCORE
            })
            .collect();
        if able.is_empty() {
            continue;
        }
        let mut near = taken.to_vec();
        near.push(spot);
        let Some(goal) = free_spot(rng, &near, |p| {
            able.iter()
                .any(|&r| probe.reaches(r, &Point3::new(p.x, p.y, half)))
        }) else {
            continue;
        };
        return Ok(SimObject {
            name: name.to_string(),
            shape,
            pose,
            goal: Some(Point3::new(goal.x, goal.y, half)),
            held_by: None,
            knocks: 0,
            version: 0,
        });
    }
    Err(ScenarioError::Object {
        object: name.to_string(),
        message: "no spot on the table where a robot of this team can grasp it well".into(),
    })
}

/// `robots` spread along the long table.
fn spread(mut robots: Vec<SimRobot>) -> Vec<SimRobot> {
    crate::long_table::spread(&mut robots);
    robots
}

/// A team of simulated robots for `world`: one agent per robot, the standard rules and
/// behaviours with `weights`. Returns the team and the shared world it acts in.
pub fn sim_team(world: World, weights: Weights) -> (Team, SharedWorld) {
    let names: Vec<String> = world.robots.iter().map(|r| r.name.clone()).collect();
    let shared = world.shared();
    let mut team = Team::new(standard_rules(), standard_behaviours(weights));
    for (i, name) in names.into_iter().enumerate() {
        team = team.member(name, Arc::new(SimBody::new(shared.clone(), i)));
    }
    (team, shared)
}

impl ScenarioError {
    /// This error, said to be in `file`.
    pub fn in_file(self, file: &str) -> ScenarioError {
        ScenarioError::InFile {
            file: file.to_string(),
            error: Box::new(self),
        }
    }
}

impl From<TreeError> for ScenarioError {
    fn from(e: TreeError) -> ScenarioError {
        ScenarioError::Tree(e)
    }
}

impl From<RelationError> for ScenarioError {
    fn from(e: RelationError) -> ScenarioError {
        ScenarioError::Relation(e)
    }
}

/// Checks a task before the simulator runs it: the tree passes [`task::check`] (limits, goal
/// arity, no WHILE acting on what it holds) and every relation is one the world knows.
pub fn check_task(tree: &Tree) -> Result<(), ScenarioError> {
    task::check(tree)?;
    check_relations(tree)?;
    Ok(())
}

/// A task ready to run in the simulator: the tree, the world and the weights.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The task.
    pub tree: Tree,
    /// The world at the start.
    pub world: World,
    /// Equation 7.1's weights.
    pub weights: Weights,
}

impl Setup {
    /// A task in the default world: `robots` around the table, every object a leaf names
    /// generated from `seed`.
    pub fn generated(
        tree: Tree,
        robots: &[RobotSpec],
        seed: u64,
        metric: Metric,
    ) -> Result<Setup, ScenarioError> {
        check_task(&tree)?;
        let placed = place_robots(robots)?;
        // Tasks with more objects than the round table holds go on the long table, as do those
        // the round table cannot fit, when the team's bases are the world's to choose.
        let free_bases = robots.iter().all(|r| r.base.is_none());
        let generated = tree.objects().iter().filter(|o| *o != ROBOT_TARGET).count();
        let world = if free_bases && generated > crate::long_table::ROUND_TABLE_OBJECTS {
            crate::long_table::build(&tree, spread(placed), seed)?
        } else {
            match build_world(&tree, placed.clone(), &[], seed) {
                Ok(world) => world,
                Err(ScenarioError::Object { .. }) if free_bases => {
                    crate::long_table::build(&tree, spread(placed), seed)?
                }
                Err(e) => return Err(e),
            }
        };
        let weights = match metric {
            Metric::Grasp => Weights::default(),
            Metric::Distance => Weights {
                grasp: 0.0,
                ..Weights::default()
            },
        };
        Ok(Setup {
            tree,
            world,
            weights,
        })
    }

    /// A scenario file's task and world; `robots` (from `--robots`) replaces the file's team
    /// when given or when the file has none, `seed` its seed.
    pub fn from_scenario(
        scenario: &Scenario,
        origin: &str,
        robots: Option<Vec<RobotSpec>>,
        seed: Option<u64>,
        metric: Metric,
    ) -> Result<Setup, ScenarioError> {
        scenario.check_numbers().map_err(|e| e.in_file(origin))?;
        let tree = scenario.tree(origin)?;
        check_task(&tree).map_err(|e| e.in_file(origin))?;
        let specs = match robots {
            Some(r) => r,
            None if scenario.robots.is_empty() => robots_from_arg("2")?,
            None => scenario.robots.clone(),
        };
        let seed = seed.or(scenario.seed).unwrap_or(1);
        let world = build_world(&tree, place_robots(&specs)?, &scenario.objects, seed)?;
        Ok(Setup {
            tree,
            world,
            weights: scenario.weights(metric),
        })
    }

    /// Runs the task with a team of simulated robots, after `configure` has had its say on the
    /// team (delays, faults, listeners). Returns the report and the world as it ended.
    pub async fn run(
        &self,
        configure: impl FnOnce(Team) -> Team,
    ) -> Result<(grove_framework::runtime::RunReport, World), grove_framework::runtime::RunError>
    {
        let (team, shared) = sim_team(self.world.clone(), self.weights);
        let report = configure(team).run(&self.tree).await?;
        let world = crate::world::lock(&shared).clone();
        Ok((report, world))
    }
}
