//! Candidate generation and evaluation for [`super::score`] (the model is in the module docs).

use super::{Grasp, GraspReport, Rejections, ScoreTerms, FRICTION_COEFFICIENT};
use crate::profile::{Approach, CapabilityProfile};
use crate::shape::ObjectShape;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use parry3d::query::{Ray, RayCast};
use parry3d::shape::{Ball, Cuboid, Cylinder};
use std::f32::consts::{FRAC_PI_2, PI, TAU};

/// Horizontal approach directions on the regular grid (sideways).
const SIDEWAYS_DIRECTIONS: usize = 16;
/// Closing directions on the regular grid over a half turn (top-down).
const TOP_DOWN_CLOSINGS: usize = 8;
/// Contact-line heights, at `k / (LEVELS + 1)` of the object's height.
const LEVELS: usize = 5;
/// Width margin (fraction of the opening) at which the width term is full.
const WIDTH_MARGIN: f32 = 0.2;
/// Outer fraction of the fingers over which the depth term falls to 0.
const FINGERTIP_FRACTION: f32 = 0.4;
/// Outer fraction of the reach shell over which the reach term falls to 0.
const REACH_FRACTION: f32 = 0.15;
/// A sideways approach within this angle of the shoulder direction scores full.
const COMFORTABLE_APPROACH: f32 = PI / 6.0;
/// Weight of the centring term's fall-off (below 1 so the term stays positive).
const CENTRING_WEIGHT: f32 = 0.95;
/// The least value of a score term for a feasible grasp, so that its score stays positive.
const TERM_FLOOR: f32 = 1e-3;
/// An extra direction closer than this (radians) to one already listed is not added.
const SAME_DIRECTION: f32 = 1e-3;
/// A shallow (end-pinch) line is added only if it is this much shallower than the central one.
const SHALLOW_MIN_STEP: f32 = 0.005;

/// The object as parry3d sees it, with the quantities every candidate needs.
struct Object<'a> {
    shape: &'a dyn RayCast,
    pose: Isometry3<f32>,
    centre: Point3<f32>,
    /// Bounding radius about the centre.
    radius: f32,
    table: f32,
    top: f32,
    /// Distance of ray origins from the contact line's centre: always outside the object.
    ray_offset: f32,
}

#[derive(Clone, Copy)]
struct Hit {
    point: Point3<f32>,
    normal: Vector3<f32>,
}

impl Object<'_> {
    /// The first surface point on the ray from `from` along the unit `dir`.
    fn cast(&self, from: Point3<f32>, dir: Vector3<f32>) -> Option<Hit> {
        let ray = Ray::new(from, dir);
        let max = 2.0 * self.ray_offset + 2.0 * self.radius;
        self.shape
            .cast_ray_and_get_normal(&self.pose, &ray, max, true)
            .map(|hit| Hit {
                point: ray.point_at(hit.time_of_impact),
                normal: hit.normal,
            })
    }

    /// How far `p` lies behind the surface met when coming in along `dir`, 0 if the line misses.
    fn depth_along(&self, p: Point3<f32>, dir: Vector3<f32>) -> Option<f32> {
        let from = p - dir * self.ray_offset;
        self.cast(from, dir)
            .map(|hit| (self.ray_offset - (hit.point - from).dot(&dir)).max(0.0))
    }
}

/// The robot's side of a candidate.
struct Robot<'a> {
    profile: &'a CapabilityProfile,
    shoulder: Point3<f32>,
}

/// Where candidates end up.
struct Tally {
    report: GraspReport,
}

impl Tally {
    fn reject(&mut self, which: fn(&mut Rejections) -> &mut usize) {
        self.reject_many(1, which);
    }

    fn reject_many(&mut self, n: usize, which: fn(&mut Rejections) -> &mut usize) {
        self.report.candidates += n;
        *which(&mut self.report.rejected) += n;
    }

    fn accept(&mut self, grasp: Grasp) {
        self.report.candidates += 1;
        self.report.feasible += 1;
        if grasp.score > self.report.score || self.report.best.is_none() {
            self.report.score = grasp.score;
            self.report.best = Some(grasp);
        }
    }
}

/// What the ray casts found for one contact line.
#[derive(Clone, Copy)]
struct Contact {
    /// The contact on the `+c` side.
    plus: Hit,
    /// The contact on the `−c` side.
    minus: Hit,
    /// Their midpoint.
    centre: Point3<f32>,
    /// How far the midpoint lies behind the near surface along the approach; `None` until
    /// cast (it is cast only for candidates that pass the width and friction filters).
    depth: Option<f32>,
}

impl Contact {
    /// This contact turned by `rotation` about the vertical through `pivot`.
    fn turned(&self, rotation: &UnitQuaternion<f32>, pivot: &Point3<f32>) -> Self {
        let point = |p: Point3<f32>| pivot + rotation * (p - pivot);
        let hit = |h: Hit| Hit {
            point: point(h.point),
            normal: rotation * h.normal,
        };
        Self {
            plus: hit(self.plus),
            minus: hit(self.minus),
            centre: point(self.centre),
            depth: self.depth,
        }
    }
}

/// The contact lines of one sideways direction and height.
#[derive(Clone, Copy)]
enum SidewaysLines {
    /// The approach ray through the object's vertical axis misses it.
    Missed,
    /// The line through the vertical axis and, if that is deeper than half a finger, the one at
    /// half a finger's depth behind the near surface (`None` inside: the line misses).
    Lines {
        central: Option<Contact>,
        shallow: Option<Option<Contact>>,
    },
}

impl SidewaysLines {
    fn turned(&self, rotation: &UnitQuaternion<f32>, pivot: &Point3<f32>) -> Self {
        match self {
            Self::Missed => Self::Missed,
            Self::Lines { central, shallow } => Self::Lines {
                central: central.map(|c| c.turned(rotation, pivot)),
                shallow: shallow.map(|s| s.map(|c| c.turned(rotation, pivot))),
            },
        }
    }
}

fn positive(x: f32) -> bool {
    x.is_finite() && x > 0.0
}

pub(super) fn evaluate(
    shape: &ObjectShape,
    object_pose: &Isometry3<f32>,
    base: &Isometry3<f32>,
    profile: &CapabilityProfile,
) -> GraspReport {
    // Concrete parry3d shapes on the stack: no allocation per call.
    let (cuboid, cylinder, ball);
    let parry: &dyn RayCast = match *shape {
        ObjectShape::Box { size } if size.iter().all(|&s| positive(s)) => {
            cuboid = Cuboid::new(Vector3::new(size[0], size[1], size[2]) / 2.0);
            &cuboid
        }
        ObjectShape::Cylinder { radius, height } if positive(radius) && positive(height) => {
            cylinder = Cylinder::new(height / 2.0, radius);
            &cylinder
        }
        ObjectShape::Ball { radius } if positive(radius) => {
            ball = Ball::new(radius);
            &ball
        }
        _ => return GraspReport::empty(),
    };
    let pose = Isometry3::from_parts(
        object_pose.translation,
        object_pose.rotation * shape.upright(),
    );
    let (radius, half_height) = extents(shape, &pose.rotation);
    let centre = Point3::from(pose.translation.vector);
    let object = Object {
        shape: parry,
        pose,
        centre,
        radius,
        table: centre.z - half_height,
        top: centre.z + half_height,
        ray_offset: 2.0 * radius + 0.01,
    };
    let robot = Robot {
        profile,
        shoulder: base * profile.reach.shoulder_point(),
    };
    let mut tally = Tally {
        report: GraspReport::empty(),
    };
    let (axes, symmetric) = shape_axes(shape, &pose.rotation);
    let levels: [f32; LEVELS] = std::array::from_fn(|k| {
        object.table + (object.top - object.table) * (k + 1) as f32 / (LEVELS + 1) as f32
    });

    let sideways = directions(
        SIDEWAYS_DIRECTIONS,
        TAU,
        &axes,
        &[0.0, FRAC_PI_2, PI, 3.0 * FRAC_PI_2],
    );
    if profile.gripper.allows(Approach::Sideways) {
        let half_finger = profile.gripper.finger_depth / 2.0;
        // A rotationally symmetric object looks the same from every direction: cast its rays
        // once per height and turn the contacts.
        let canonical: Option<[SidewaysLines; LEVELS]> = symmetric.then(|| {
            levels
                .map(|z| sideways_lines(&object, half_finger, Vector3::x(), Vector3::y(), z, true))
        });
        let towards = object.centre - robot.shoulder;
        let horizontal = Vector3::new(towards.x, towards.y, 0.0);
        for &theta in &sideways {
            let a = Vector3::new(theta.cos(), theta.sin(), 0.0);
            let c = Vector3::new(-theta.sin(), theta.cos(), 0.0);
            let Some(approach_term) = sideways_approach(a, &horizontal) else {
                tally.reject_many(LEVELS, |r| &mut r.facing_away);
                continue;
            };
            let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
            for (k, &z) in levels.iter().enumerate() {
                let lines = match &canonical {
                    Some(lines) => lines[k].turned(&turn, &object.centre),
                    None => sideways_lines(&object, half_finger, a, c, z, false),
                };
                let SidewaysLines::Lines { central, shallow } = lines else {
                    tally.reject(|r| &mut r.no_contact);
                    continue;
                };
                for contact in std::iter::once(central).chain(shallow) {
                    let side = Side {
                        approach: Approach::Sideways,
                        a,
                        c,
                        approach_term,
                    };
                    judge(&object, &robot, &side, contact, &mut tally);
                }
            }
        }
    } else {
        tally.reject_many(sideways.len() * LEVELS, |r| &mut r.approach);
    }

    let top_down = directions(TOP_DOWN_CLOSINGS, PI, &axes, &[0.0, FRAC_PI_2]);
    if profile.gripper.allows(Approach::TopDown) {
        let a = -Vector3::z();
        let canonical: Option<[Option<Contact>; LEVELS]> = symmetric.then(|| {
            levels.map(|z| {
                let p = Point3::new(centre.x, centre.y, z);
                contact_with_depth(&object, a, Vector3::x(), p)
            })
        });
        for &theta in &top_down {
            let c = Vector3::new(theta.cos(), theta.sin(), 0.0);
            let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
            for (k, &z) in levels.iter().enumerate() {
                let found = match &canonical {
                    Some(contacts) => contacts[k].map(|found| found.turned(&turn, &centre)),
                    None => contact(&object, c, Point3::new(centre.x, centre.y, z)),
                };
                let side = Side {
                    approach: Approach::TopDown,
                    a,
                    c,
                    approach_term: 1.0,
                };
                judge(&object, &robot, &side, found, &mut tally);
            }
        }
    } else {
        tally.reject_many(top_down.len() * LEVELS, |r| &mut r.approach);
    }
    tally.report
}

/// The approach term of a sideways direction `a`, given the horizontal direction from the
/// shoulder to the object; `None` if `a` points away from the shoulder.
fn sideways_approach(a: Vector3<f32>, horizontal: &Vector3<f32>) -> Option<f32> {
    let norm = horizontal.norm();
    if norm < 1e-6 {
        return Some(1.0);
    }
    let cos = a.dot(horizontal) / norm;
    if cos.is_nan() || cos <= 0.0 {
        return None;
    }
    Some((cos / COMFORTABLE_APPROACH.cos()).min(1.0))
}

/// The bounding radius of the shape and the half-height of its world AABB (exact for the
/// three shapes, from their support in ±z).
fn extents(shape: &ObjectShape, rotation: &UnitQuaternion<f32>) -> (f32, f32) {
    match *shape {
        ObjectShape::Box { size } => {
            let half = Vector3::new(size[0], size[1], size[2]) / 2.0;
            let m = rotation.to_rotation_matrix();
            let half_height = (0..3).map(|i| (m[(2, i)] * half[i]).abs()).sum();
            (half.norm(), half_height)
        }
        ObjectShape::Cylinder { radius, height } => {
            // The parry cylinder's axis is its local y.
            let axis = rotation * Vector3::y();
            let cos = axis.z.abs().min(1.0);
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let half_height = height / 2.0 * cos + radius * sin;
            (
                (radius * radius + height * height / 4.0).sqrt(),
                half_height,
            )
        }
        ObjectShape::Ball { radius } => (radius, radius),
    }
}

/// The azimuths of the shape's own axes that matter for grasping (a box's three, a
/// cylinder's axis), projected on the horizontal plane, leaving out those nearly vertical; and
/// whether the shape is rotationally symmetric about the vertical (a ball, an upright
/// cylinder).
fn shape_axes(shape: &ObjectShape, rotation: &UnitQuaternion<f32>) -> (Vec<f32>, bool) {
    let m: Matrix3<f32> = *Rotation3::from(*rotation).matrix();
    let columns: &[usize] = match shape {
        ObjectShape::Box { .. } => &[0, 1, 2],
        ObjectShape::Cylinder { .. } => &[1],
        ObjectShape::Ball { .. } => &[],
    };
    let axes: Vec<f32> = columns
        .iter()
        .filter_map(|&i| {
            let axis = m.column(i);
            let (x, y) = (axis[0], axis[1]);
            (x * x + y * y > 0.01).then(|| y.atan2(x))
        })
        .collect();
    let symmetric = match shape {
        ObjectShape::Ball { .. } => true,
        ObjectShape::Cylinder { .. } => m[(2, 1)].abs() > 1.0 - 1e-6,
        ObjectShape::Box { .. } => false,
    };
    (axes, symmetric)
}

/// `grid` evenly spaced angles over `[0, period)`, plus each of `axes` turned by each of
/// `turns`, wrapped into the period and without near-duplicates.
fn directions(grid: usize, period: f32, axes: &[f32], turns: &[f32]) -> Vec<f32> {
    let mut out: Vec<f32> = (0..grid).map(|i| period * i as f32 / grid as f32).collect();
    for &axis in axes {
        for &turn in turns {
            let theta = (axis + turn).rem_euclid(period);
            let near = |t: &f32| {
                let d = (theta - t).rem_euclid(period);
                d.min(period - d) < SAME_DIRECTION
            };
            if !out.iter().any(near) {
                out.push(theta);
            }
        }
    }
    out
}

/// The sideways contact lines for approach `a` at height `z`: through the object's vertical
/// axis and, if that is deeper than half a finger, at half a finger's depth behind the near
/// surface. With `with_depth` their depths are cast now (for contacts cast once and turned).
fn sideways_lines(
    object: &Object<'_>,
    half_finger: f32,
    a: Vector3<f32>,
    c: Vector3<f32>,
    z: f32,
    with_depth: bool,
) -> SidewaysLines {
    let cast = |p: Point3<f32>| {
        if with_depth {
            contact_with_depth(object, a, c, p)
        } else {
            contact(object, c, p)
        }
    };
    let central = Point3::new(object.centre.x, object.centre.y, z);
    let Some(depth) = object.depth_along(central, a) else {
        return SidewaysLines::Missed;
    };
    let shallow =
        (depth - half_finger > SHALLOW_MIN_STEP).then(|| cast(central - a * (depth - half_finger)));
    // The ray that found the near surface already gives the central line's depth when its
    // contacts are centred on the axis (an upright object).
    let central = contact(object, c, central).map(|found| {
        if (found.centre - central).norm() < 1e-6 {
            Contact {
                depth: Some(depth),
                ..found
            }
        } else if with_depth {
            Contact {
                depth: Some(object.depth_along(found.centre, a).unwrap_or(0.0)),
                ..found
            }
        } else {
            found
        }
    });
    SidewaysLines::Lines { central, shallow }
}

/// Casts the rays of one contact line along `c` through `p`; `None` if the line misses the
/// object. The depth along the approach is left to [`judge`].
fn contact(object: &Object<'_>, c: Vector3<f32>, p: Point3<f32>) -> Option<Contact> {
    let plus = object.cast(p + c * object.ray_offset, -c)?;
    let minus = object.cast(p - c * object.ray_offset, c)?;
    let centre = Point3::from((plus.point.coords + minus.point.coords) / 2.0);
    Some(Contact {
        plus,
        minus,
        centre,
        depth: None,
    })
}

/// [`contact`] with the depth along `a` cast too (for contacts cast once and turned).
fn contact_with_depth(
    object: &Object<'_>,
    a: Vector3<f32>,
    c: Vector3<f32>,
    p: Point3<f32>,
) -> Option<Contact> {
    contact(object, c, p).map(|found| Contact {
        depth: Some(object.depth_along(found.centre, a).unwrap_or(0.0)),
        ..found
    })
}

/// The approach side of a candidate.
struct Side {
    approach: Approach,
    a: Vector3<f32>,
    c: Vector3<f32>,
    approach_term: f32,
}

/// Filters and scores one candidate.
fn judge(
    object: &Object<'_>,
    robot: &Robot<'_>,
    side: &Side,
    found: Option<Contact>,
    tally: &mut Tally,
) {
    let gripper = &robot.profile.gripper;
    let reach = &robot.profile.reach;
    let (approach, a, c) = (side.approach, side.a, side.c);
    let Some(Contact {
        plus,
        minus,
        centre,
        depth,
    }) = found
    else {
        return tally.reject(|r| &mut r.no_contact);
    };
    let width = (plus.point - minus.point).dot(&c);
    if width.is_nan() || width <= 0.0 {
        return tally.reject(|r| &mut r.no_contact);
    }
    if width >= gripper.max_opening {
        return tally.reject(|r| &mut r.too_wide);
    }
    let cos_cone = 1.0 / (1.0 + FRICTION_COEFFICIENT * FRICTION_COEFFICIENT).sqrt();
    let cos_worst = plus.normal.dot(&c).min(-minus.normal.dot(&c));
    if cos_worst.is_nan() || cos_worst <= cos_cone {
        return tally.reject(|r| &mut r.slips);
    }
    let d = depth.unwrap_or_else(|| object.depth_along(centre, a).unwrap_or(0.0));
    let lift = centre.z - object.table;
    let t = match approach {
        Approach::Sideways => d,
        // The palm stays high enough for the fingertips to clear the table.
        Approach::TopDown => d.max(gripper.finger_depth - lift),
    };
    if t >= gripper.finger_depth {
        return tally.reject(|r| &mut r.too_deep);
    }
    if approach == Approach::Sideways && lift < gripper.finger_width / 2.0 {
        return tally.reject(|r| &mut r.table);
    }
    let palm = centre - a * t;
    let distance = (palm - robot.shoulder).norm();
    if !(distance >= reach.min_distance && distance < reach.max_distance) {
        return tally.reject(|r| &mut r.out_of_reach);
    }
    let cone = FRICTION_COEFFICIENT.atan();
    let alpha = cos_worst.clamp(-1.0, 1.0).acos();
    let term = |x: f32| x.clamp(TERM_FLOOR, 1.0);
    let offset = (centre - object.centre).norm() / object.radius;
    let terms = ScoreTerms {
        width: term((gripper.max_opening - width) / gripper.max_opening / WIDTH_MARGIN),
        friction: term(1.0 - (alpha / cone).powi(2)),
        depth: term((gripper.finger_depth - t) / (FINGERTIP_FRACTION * gripper.finger_depth)),
        centring: term(1.0 - CENTRING_WEIGHT * offset.min(1.0)),
        approach: term(side.approach_term),
        reach: term((reach.max_distance - distance) / (REACH_FRACTION * reach.max_distance)),
    };
    let rotation = Rotation3::from_basis_unchecked(&[a, c, a.cross(&c)]);
    tally.accept(Grasp {
        approach,
        direction: a,
        closing: c,
        contacts: [plus.point, minus.point],
        centre,
        width,
        depth: t,
        pose: Isometry3::from_parts(
            Translation3::from(palm.coords),
            UnitQuaternion::from_rotation_matrix(&rotation),
        ),
        score: terms.score(),
        terms,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extents_match_parry3d_aabbs_in_any_orientation() {
        let shapes = [
            ObjectShape::Box {
                size: [0.3, 0.1, 0.05],
            },
            ObjectShape::Cylinder {
                radius: 0.03,
                height: 0.2,
            },
            ObjectShape::Ball { radius: 0.04 },
        ];
        let rotations = [
            UnitQuaternion::identity(),
            UnitQuaternion::from_euler_angles(0.4, -1.1, 2.0),
            UnitQuaternion::from_euler_angles(FRAC_PI_2, 0.0, 0.3),
        ];
        for shape in shapes {
            let parry = shape.to_parry();
            for rotation in rotations {
                let rotation = rotation * shape.upright();
                let aabb =
                    parry.compute_aabb(&Isometry3::from_parts(Translation3::identity(), rotation));
                let (radius, half_height) = extents(&shape, &rotation);
                assert!((half_height - aabb.maxs.z).abs() < 1e-4, "{shape:?}");
                let sphere = parry.compute_local_bounding_sphere();
                assert!((radius - sphere.radius()).abs() < 1e-4, "{shape:?}");
            }
        }
    }

    #[test]
    fn directions_add_object_axes_without_duplicates() {
        assert_eq!(directions(8, PI, &[], &[0.0]).len(), 8);
        // An axis on the grid adds nothing; one off the grid adds itself and its turns.
        assert_eq!(directions(4, TAU, &[0.0], &[0.0, FRAC_PI_2, PI]).len(), 4);
        let extra = directions(4, TAU, &[0.3], &[0.0, PI]);
        assert_eq!(extra.len(), 6);
        assert!(extra.iter().all(|t| (0.0..TAU).contains(t)));
        // Over a half turn, an axis and its opposite are one closing direction.
        assert_eq!(directions(2, PI, &[0.3, 0.3 + PI], &[0.0]).len(), 3);
    }

    #[test]
    fn only_axes_that_matter_give_directions() {
        let upright = UnitQuaternion::identity();
        let tilted = UnitQuaternion::from_euler_angles(0.0, 0.5, 0.0);
        let cube = ObjectShape::Box { size: [0.1; 3] };
        assert_eq!(shape_axes(&cube, &upright), (vec![0.0, FRAC_PI_2], false));
        assert_eq!(shape_axes(&cube, &tilted).0.len(), 3);
        let can = ObjectShape::Cylinder {
            radius: 0.03,
            height: 0.1,
        };
        let standing = can.upright();
        assert_eq!(shape_axes(&can, &standing), (vec![], true));
        assert_eq!(shape_axes(&can, &(tilted * standing)).0.len(), 1);
        assert!(!shape_axes(&can, &(tilted * standing)).1);
        let ball = ObjectShape::Ball { radius: 0.03 };
        assert_eq!(shape_axes(&ball, &tilted), (vec![], true));
    }
}
