//! Properties of grasp scoring, distance scores and outcomes over random objects and poses.

use grove_agents::grasp::{self, GraspReport};
use grove_agents::profile::{Approach, CapabilityProfile};
use grove_agents::shape::ObjectShape;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn shape() -> impl Strategy<Value = ObjectShape> {
    prop_oneof![
        (0.005_f32..0.3, 0.005_f32..0.3, 0.005_f32..0.3)
            .prop_map(|(x, y, z)| ObjectShape::Box { size: [x, y, z] }),
        (0.005_f32..0.1, 0.01_f32..0.3)
            .prop_map(|(radius, height)| ObjectShape::Cylinder { radius, height }),
        (0.005_f32..0.1).prop_map(|radius| ObjectShape::Ball { radius }),
    ]
}

fn profile() -> impl Strategy<Value = CapabilityProfile> {
    prop_oneof![
        Just(CapabilityProfile::pr2()),
        Just(CapabilityProfile::baxter())
    ]
}

/// An object somewhere around the robot, standing or (sometimes) tipped over, resting on the
/// table at z = 0.
fn placed(shape: ObjectShape, x: f32, y: f32, yaw: f32, tilt: f32) -> Isometry3<f32> {
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt);
    let mut pose = Isometry3::from_parts(Translation3::new(x, y, 0.0), rotation);
    // Lift it so that its lowest point is on the table.
    let parry = shape.to_parry();
    let world = Isometry3::from_parts(pose.translation, pose.rotation * shape.upright());
    let aabb = parry.compute_aabb(&world);
    pose.translation.vector.z -= aabb.mins.z;
    pose
}

fn tilt() -> impl Strategy<Value = f32> {
    prop_oneof![3 => Just(0.0_f32), 1 => Just(std::f32::consts::FRAC_PI_2), 1 => 0.0_f32..1.5]
}

fn report_is_consistent(report: &GraspReport) -> Result<(), TestCaseError> {
    prop_assert!(report.score.is_finite());
    prop_assert!((0.0..=100.0).contains(&report.score));
    prop_assert_eq!(report.candidates, report.feasible + report.rejected.total());
    // Score 0 exactly when no candidate passes the filters.
    prop_assert_eq!(report.score > 0.0, report.feasible > 0);
    prop_assert_eq!(report.best.is_some(), report.feasible > 0);
    if let Some(best) = &report.best {
        prop_assert_eq!(best.score, report.score);
        for term in [
            best.terms.width,
            best.terms.friction,
            best.terms.depth,
            best.terms.centring,
            best.terms.approach,
            best.terms.reach,
        ] {
            prop_assert!(term > 0.0 && term <= 1.0);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn every_report_is_consistent(
        shape in shape(), profile in profile(),
        x in -1.2_f32..1.2, y in -1.2_f32..1.2, yaw in 0.0_f32..6.3, tilt in tilt(),
    ) {
        let pose = placed(shape, x, y, yaw, tilt);
        let report = grasp::score(&shape, &pose, &Isometry3::identity(), &profile);
        report_is_consistent(&report)?;
    }

    #[test]
    fn an_object_beyond_the_arm_scores_zero(
        shape in shape(), profile in profile(),
        distance in 0.0_f32..3.0, bearing in 0.0_f32..6.3, yaw in 0.0_f32..6.3, tilt in tilt(),
    ) {
        // Farther from the shoulder than the arm, the object and the fingers can span.
        let shoulder = profile.reach.shoulder_point();
        let span = profile.reach.max_distance + 0.3 + profile.gripper.finger_depth + distance;
        let x = shoulder.x + span * bearing.cos();
        let y = shoulder.y + span * bearing.sin();
        let pose = placed(shape, x, y, yaw, tilt);
        let report = grasp::score(&shape, &pose, &Isometry3::identity(), &profile);
        report_is_consistent(&report)?;
        prop_assert_eq!(report.score, 0.0);
        prop_assert!(report.rejected.approach > 0);
    }

    #[test]
    fn a_ball_wider_than_the_opening_scores_zero_or_nearly(
        extra in 0.0_f32..0.1, profile in profile(),
        x in 0.3_f32..0.7, y in -0.4_f32..0.2,
    ) {
        let opening = profile.gripper.max_opening;
        let base = Isometry3::identity();
        // Just wider than the opening, it can at best be pinched off-centre near its cap, where
        // the width margin and the friction cone leave little.
        let shape = ObjectShape::Ball { radius: opening / 2.0 + extra };
        let pose = placed(shape, x, y, 0.0, 0.0);
        prop_assert!(grasp::score(&shape, &pose, &base, &profile).score < 15.0);
        // Wider than opening / cos(friction cone), every chord that fits slopes out of the cone.
        let cos_cone = 1.0 / (1.0 + grasp::FRICTION_COEFFICIENT.powi(2)).sqrt();
        let shape = ObjectShape::Ball { radius: opening / 2.0 / cos_cone + 1e-4 + extra };
        let pose = placed(shape, x, y, 0.0, 0.0);
        prop_assert_eq!(grasp::score(&shape, &pose, &base, &profile).score, 0.0);
    }

    #[test]
    fn a_better_gripper_or_a_longer_arm_never_scores_lower(
        shape in shape(), profile in profile(),
        x in -0.2_f32..1.0, y in -0.8_f32..0.6, yaw in 0.0_f32..6.3, tilt in tilt(),
        wider in 0.0_f32..0.05, longer in 0.0_f32..0.3,
    ) {
        let pose = placed(shape, x, y, yaw, tilt);
        let base = Isometry3::identity();
        let before = grasp::score(&shape, &pose, &base, &profile).score;

        let mut wide = profile.clone();
        wide.gripper.max_opening += wider;
        prop_assert!(grasp::score(&shape, &pose, &base, &wide).score >= before - 1e-3);

        let mut long = profile.clone();
        long.reach.max_distance += longer;
        prop_assert!(grasp::score(&shape, &pose, &base, &long).score >= before - 1e-3);

        let mut both = profile.clone();
        both.gripper.approaches = vec![Approach::Sideways, Approach::TopDown];
        let all = grasp::score(&shape, &pose, &base, &both);
        prop_assert!(all.score >= before);
        prop_assert_eq!(all.rejected.approach, 0);
    }

    #[test]
    fn scoring_is_deterministic(
        shape in shape(), profile in profile(), x in 0.2_f32..0.8, yaw in 0.0_f32..6.3,
    ) {
        let pose = placed(shape, x, -0.2, yaw, 0.0);
        let base = Isometry3::identity();
        prop_assert_eq!(
            grasp::score(&shape, &pose, &base, &profile),
            grasp::score(&shape, &pose, &base, &profile)
        );
    }

    #[test]
    fn distance_score_is_bounded_and_decreasing(d in 0.0_f32..10.0, step in 0.001_f32..10.0) {
        let near = grasp::distance_score(d);
        let far = grasp::distance_score(d + step);
        prop_assert!((0.0..=1.0).contains(&near) && (0.0..=1.0).contains(&far));
        prop_assert!(far < near);
    }

    #[test]
    fn potential_rises_with_grasp_score_and_falls_with_distance(
        d in 0.0_f32..3.0, g in 0.1_f32..100.0, more in 0.1_f32..50.0,
    ) {
        let ds = grasp::distance_score(d);
        let w = grasp::Weights::default();
        prop_assert!(w.potential(ds, (g + more).min(100.0)) >= w.potential(ds, g));
        prop_assert!(w.potential(grasp::distance_score(d + 0.1), g) < w.potential(ds, g));
        prop_assert!(w.potential(ds, g) <= 2.0);
    }

    #[test]
    fn success_is_monotone_in_the_score_and_a_pure_function_of_the_draw(
        s in 0.0_f32..100.0, more in 0.0_f32..100.0, draw in 0.0_f32..1.0,
    ) {
        let p = grasp::success_probability(s);
        prop_assert!((0.0..=1.0).contains(&p));
        prop_assert!(grasp::success_probability(s + more) >= p);
        prop_assert_eq!(grasp::succeeds(s, draw), draw < p);
        // A draw that succeeds at a score succeeds at every higher score.
        if grasp::succeeds(s, draw) {
            prop_assert!(grasp::succeeds(s + more, draw));
        }
        prop_assert!(!grasp::succeeds(0.0, draw));
    }
}
