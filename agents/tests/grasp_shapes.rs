//! Grasp scores of obvious shapes for the two built-in profiles.

use grove_agents::grasp::{self, standing_pose, GraspReport};
use grove_agents::profile::{Approach, CapabilityProfile};
use grove_agents::shape::ObjectShape;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// In front of the robot, straight ahead of the PR2's right shoulder, within both arms' reach.
const AHEAD: (f32, f32) = (0.55, -0.19);

fn score_at(shape: ObjectShape, yaw: f32, profile: &CapabilityProfile) -> GraspReport {
    let pose = standing_pose(&shape, AHEAD.0, AHEAD.1, yaw);
    grasp::score(&shape, &pose, &Isometry3::identity(), profile)
}

fn pr2() -> CapabilityProfile {
    CapabilityProfile::pr2()
}

/// The PR2 with slim fingers that may close low over the table (the built-in PR2's wrist must
/// clear it, which keeps it from low, round objects, as in table 7.1): for the geometry of
/// sideways grasps of small objects.
fn slim_pr2() -> CapabilityProfile {
    let mut p = pr2();
    p.gripper.finger_width = 0.02;
    p
}

fn baxter() -> CapabilityProfile {
    CapabilityProfile::baxter()
}

fn assert_consistent(report: &GraspReport) {
    assert_eq!(report.candidates, report.feasible + report.rejected.total());
    assert_eq!(report.score > 0.0, report.best.is_some(), "{report:?}");
    assert_eq!(report.feasible > 0, report.best.is_some(), "{report:?}");
    assert!((0.0..=100.0).contains(&report.score));
}

#[test]
fn a_ball_wider_than_both_openings_scores_zero() {
    let ball = ObjectShape::Ball { radius: 0.06 };
    for profile in [pr2(), baxter()] {
        let report = score_at(ball, 0.0, &profile);
        assert_consistent(&report);
        assert_eq!(report.score, 0.0, "{}", profile.name);
        assert!(report.best.is_none());
        assert!(report.rejected.too_wide > 0);
        assert_eq!(report.rejected.out_of_reach, 0, "it is within reach");
    }
    // At its equator it is too wide; the narrower sections below and above slope out of the
    // friction cone.
    assert!(score_at(ball, 0.0, &pr2()).rejected.slips > 0);
}

#[test]
fn a_ball_that_fits_is_graspable_and_a_wider_gripper_takes_the_big_one() {
    let small = ObjectShape::Ball { radius: 0.025 };
    assert!(score_at(small, 0.0, &slim_pr2()).score > 80.0);
    // The built-in PR2 cannot close its fingers that low sideways (table 7.1's orange).
    assert_eq!(score_at(small, 0.0, &pr2()).score, 0.0);
    assert!(score_at(small, 0.0, &baxter()).score > 60.0);
    let mut wide = pr2();
    wide.gripper.max_opening = 0.16;
    wide.gripper.finger_depth = 0.1;
    assert!(score_at(ObjectShape::Ball { radius: 0.06 }, 0.0, &wide).score > 50.0);
}

#[test]
fn a_thin_upright_bar_is_a_sideways_object() {
    let bar = ObjectShape::Cylinder {
        radius: 0.01,
        height: 0.2,
    };
    let sideways = score_at(bar, 0.0, &pr2());
    let top_down = score_at(bar, 0.0, &baxter());
    assert_consistent(&sideways);
    assert_consistent(&top_down);
    assert!(sideways.score > 90.0, "{sideways:?}");
    let best = sideways.best.expect("graspable sideways");
    assert_eq!(best.approach, Approach::Sideways);
    assert!(best.direction.z.abs() < 1e-6 && best.closing.z.abs() < 1e-6);
    // From the top only the upper end is within a finger's depth: far from the centre of mass.
    assert!(
        top_down.score > 0.0 && top_down.score < 50.0,
        "{top_down:?}"
    );
    let best = top_down.best.expect("graspable from the top, badly");
    assert_eq!(best.approach, Approach::TopDown);
    assert!(best.terms.centring < 0.5);
    assert!(top_down.rejected.too_deep > 0);
}

#[test]
fn a_flat_wide_box_is_graspable_only_from_the_top_across_its_narrow_side() {
    let tray = ObjectShape::Box {
        size: [0.25, 0.05, 0.01],
    };
    for yaw in [0.0_f32, 0.3, 1.2] {
        let sideways = score_at(tray, yaw, &pr2());
        assert_consistent(&sideways);
        assert_eq!(sideways.score, 0.0, "yaw {yaw}: {sideways:?}");
        assert!(
            sideways.rejected.table > 0,
            "the fingers would hit the table"
        );

        let top_down = score_at(tray, yaw, &baxter());
        assert_consistent(&top_down);
        assert!(top_down.score > 10.0, "yaw {yaw}: {top_down:?}");
        let best = top_down.best.expect("graspable from the top");
        let narrow_axis = Vector3::new(-yaw.sin(), yaw.cos(), 0.0);
        assert!(
            best.closing.dot(&narrow_axis).abs() > 0.999,
            "yaw {yaw}: {best:?}"
        );
        assert!((best.width - 0.05).abs() < 1e-3);
        // A flat object is held by the fingertips only.
        assert!(best.terms.depth < 0.5);
    }
}

#[test]
fn a_box_turned_off_the_direction_grid_is_still_grasped_square_on() {
    let cube = ObjectShape::Box {
        size: [0.05, 0.05, 0.08],
    };
    for profile in [pr2(), baxter()] {
        let best = score_at(cube, 0.2, &profile).best.expect("graspable");
        assert!(best.terms.friction > 0.999, "{}: {best:?}", profile.name);
        assert!((best.width - 0.05).abs() < 1e-4);
    }
}

#[test]
fn an_object_out_of_reach_scores_zero() {
    let cup = ObjectShape::Cylinder {
        radius: 0.03,
        height: 0.08,
    };
    for profile in [pr2(), baxter()] {
        let near = score_at(cup, 0.0, &profile);
        assert!(near.score > 0.0, "{}", profile.name);
        let pose = standing_pose(&cup, 2.0, 0.0, 0.0);
        let far = grasp::score(&cup, &pose, &Isometry3::identity(), &profile);
        assert_consistent(&far);
        assert_eq!(far.score, 0.0);
        assert!(far.rejected.out_of_reach > 0);
        // Moving the robot to the object brings it back within reach.
        let base = Isometry3::translation(2.0 - AHEAD.0, -AHEAD.1, 0.0);
        assert!(grasp::score(&cup, &pose, &base, &profile).score > 0.0);
    }
}

#[test]
fn a_sideways_grasp_never_comes_from_behind_the_object() {
    let cup = ObjectShape::Cylinder {
        radius: 0.03,
        height: 0.08,
    };
    let report = score_at(cup, 0.0, &pr2());
    assert!(report.rejected.facing_away > 0);
    let best = report.best.expect("graspable");
    let shoulder = CapabilityProfile::pr2().reach.shoulder_point();
    assert!(best.direction.dot(&(best.centre - shoulder)) > 0.0);
}

#[test]
fn a_knocked_over_cylinder_is_grasped_across_its_axis() {
    let can = ObjectShape::Cylinder {
        radius: 0.03,
        height: 0.2,
    };
    // Lying on its side, its axis horizontal and 0.4 rad off the world's y axis.
    let lying = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f32::consts::FRAC_PI_2);
    let pose = Isometry3::from_parts(Translation3::new(AHEAD.0, AHEAD.1, 0.03), lying);
    let report = grasp::score(&can, &pose, &Isometry3::identity(), &baxter());
    assert_consistent(&report);
    let best = report.best.as_ref().expect("graspable from the top");
    let axis = lying * Vector3::z();
    assert!(best.closing.dot(&axis).abs() < 1e-3, "{best:?}");
    assert!((best.width - 0.06).abs() < 2e-3);
    assert!(report.score > 50.0, "{report:?}");
}

#[test]
fn the_best_grasp_is_geometrically_consistent() {
    let shapes = [
        ObjectShape::Box {
            size: [0.06, 0.04, 0.1],
        },
        ObjectShape::Cylinder {
            radius: 0.025,
            height: 0.12,
        },
        ObjectShape::Ball { radius: 0.03 },
    ];
    for shape in shapes {
        for profile in [slim_pr2(), baxter()] {
            let pose = standing_pose(&shape, AHEAD.0, AHEAD.1, 0.7);
            let report = grasp::score(&shape, &pose, &Isometry3::identity(), &profile);
            let best = report.best.expect("graspable");
            assert_eq!(best.score, report.score);
            assert!((best.score - best.terms.score()).abs() < 1e-3);
            // Contacts on the surface, the width between them, the centre between them.
            let parry = shape.to_parry();
            let world = Isometry3::from_parts(pose.translation, pose.rotation * shape.upright());
            for contact in best.contacts {
                let projected = parry.project_point(&world, &contact, false);
                assert!((projected.point - contact).norm() < 1e-3, "{shape:?}");
            }
            let [plus, minus] = best.contacts;
            assert!(((plus - minus).norm() - best.width).abs() < 1e-4);
            assert!((best.centre - nalgebra::center(&plus, &minus)).norm() < 1e-5);
            assert!(best.width < profile.gripper.max_opening);
            // The pose: palm behind the contacts, x along the approach, y along the closing.
            let rotation = best.pose.rotation;
            assert!((rotation * Vector3::x() - best.direction).norm() < 1e-5);
            assert!((rotation * Vector3::y() - best.closing).norm() < 1e-5);
            let palm = best.pose.translation.vector;
            assert!((palm - (best.centre.coords - best.direction * best.depth)).norm() < 1e-5);
            assert!(best.depth >= 0.0 && best.depth < profile.gripper.finger_depth);
            let shoulder = profile.reach.shoulder_point();
            let reach = (palm - shoulder.coords).norm();
            assert!(reach < profile.reach.max_distance && reach >= profile.reach.min_distance);
            // The approach is one the gripper allows.
            assert!(profile.gripper.allows(best.approach));
        }
    }
}

#[test]
fn approaches_the_gripper_may_not_take_are_counted_as_rejected() {
    let cup = ObjectShape::Cylinder {
        radius: 0.03,
        height: 0.08,
    };
    let pr2_report = score_at(cup, 0.0, &pr2());
    let baxter_report = score_at(cup, 0.0, &baxter());
    assert!(pr2_report.rejected.approach > 0 && baxter_report.rejected.approach > 0);
    let mut both = pr2();
    both.gripper.approaches = vec![Approach::Sideways, Approach::TopDown];
    let report = score_at(cup, 0.0, &both);
    assert_eq!(report.rejected.approach, 0);
    assert!(report.score >= pr2_report.score);
}

#[test]
fn an_invalid_shape_gets_an_empty_report() {
    let report = score_at(ObjectShape::Ball { radius: -0.1 }, 0.0, &pr2());
    assert_eq!((report.score, report.candidates), (0.0, 0));
    let report = score_at(
        ObjectShape::Box {
            size: [0.05, f32::NAN, 0.05],
        },
        0.0,
        &pr2(),
    );
    assert_eq!((report.score, report.candidates), (0.0, 0));
}

#[test]
fn an_upright_cylinder_scores_as_one_tilted_by_a_hair() {
    // An upright cylinder's rays are cast once per height and turned; a cylinder tilted by
    // 2 mrad is not symmetric about the vertical, so every ray is cast. They must agree.
    let cans = [
        ObjectShape::Cylinder {
            radius: 0.034,
            height: 0.1,
        },
        ObjectShape::Cylinder {
            radius: 0.044,
            height: 0.05,
        },
        ObjectShape::Cylinder {
            radius: 0.01,
            height: 0.2,
        },
    ];
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 2e-3);
    for can in cans {
        for profile in [pr2(), baxter()] {
            for (x, y) in [AHEAD, (0.3, 0.4), (0.8, -0.5)] {
                let upright = standing_pose(&can, x, y, 0.0);
                let tilted = Isometry3::from_parts(upright.translation, tilt);
                let base = Isometry3::identity();
                let a = grasp::score(&can, &upright, &base, &profile);
                let b = grasp::score(&can, &tilted, &base, &profile);
                assert_eq!(a.candidates, b.candidates);
                assert!((a.score - b.score).abs() < 1.0, "{a:?}\n{b:?}");
                assert_eq!(
                    a.feasible, b.feasible,
                    "{can:?} {} at {x},{y}",
                    profile.name
                );
            }
        }
    }
}
