//! Capability profiles: what one kind of robot can reach and grasp.
//!
//! A [`CapabilityProfile`] is the data behind a robot's *degree of ability* in chapter 7 of the
//! dissertation: how far its arm reaches, how fast it moves, and what its gripper can hold and
//! from which directions it may approach. Profiles are plain data (serde), so scenario files can
//! define new ones; the two built-ins mirror the dissertation's team — a PR2 whose gripper may only
//! approach sideways and a Baxter whose gripper may only approach from the top (section 7.1.1).
//!
//! In YAML a profile reads:
//!
//! ```yaml
//! name: pr2
//! reach: { shoulder: [0.0, -0.19, 0.25], min_distance: 0.15, max_distance: 0.82 }
//! arm_speed: 0.3
//! gripper:
//!   max_opening: 0.09
//!   finger_depth: 0.05
//!   finger_width: 0.10
//!   approaches: [sideways]
//! ```
//!
//! Geometry is in metres in the robot's *base frame*: its origin is on the robot's vertical axis
//! at the height of the table top, +x points forward (towards the table), +y to the robot's left,
//! +z up. The grasp scorer ([`crate::grasp`]) takes the base frame's pose in the world.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The names of the built-in profiles, in the order [`CapabilityProfile::builtin`] knows them.
pub const BUILTIN_PROFILES: &[&str] = &["pr2", "baxter"];

/// What one kind of robot can reach and grasp: the input to grasp scoring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapabilityProfile {
    /// The profile's name (`pr2`, `baxter`, or a scenario's own); agents are named after it.
    pub name: String,
    /// The volume the gripper's palm can be brought to.
    pub reach: Reach,
    /// The typical speed of the gripper along a planned path, in m/s (the world uses it to time
    /// arm motions).
    pub arm_speed: f32,
    /// The gripper's geometry and the directions it may approach from.
    pub gripper: GripperProfile,
}

/// The arm's workspace: a spherical shell around the shoulder.
///
/// The gripper's palm (the base of the fingers, where the grasp pose sits) must be at least
/// `min_distance` (closer, the arm folds into the body) and less than `max_distance` (the
/// stretched arm) from the shoulder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reach {
    /// The shoulder's position in the base frame, in metres.
    pub shoulder: [f32; 3],
    /// The least distance from the shoulder to the palm, in metres.
    pub min_distance: f32,
    /// The greatest distance from the shoulder to the palm, in metres.
    pub max_distance: f32,
}

impl Reach {
    /// The shoulder as a point in the base frame.
    pub fn shoulder_point(&self) -> Point3<f32> {
        Point3::new(self.shoulder[0], self.shoulder[1], self.shoulder[2])
    }
}

/// A parallel-jaw gripper: two fingers that close towards each other.
///
/// ```text
///        approach (palm moves this way)
///              |
///              v
///        +-----------+  <- palm
///        |  |     |  |
///        |  |     |  |  finger_depth: palm to fingertip
///        |__|     |__|
///           <----->
///         max_opening: the widest gap between the finger pads
/// ```
///
/// `finger_width` is the size of a finger across both the approach and the closing directions
/// (for a sideways grasp: how tall the finger is, so how far above the table its centre must be).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperProfile {
    /// The widest gap between the finger pads, in metres.
    pub max_opening: f32,
    /// The length of the fingers from the palm to the fingertips, in metres.
    pub finger_depth: f32,
    /// The size of a finger across the approach and closing directions, in metres.
    pub finger_width: f32,
    /// The directions the gripper may approach an object from (the orientation filter of
    /// section 7.1.2).
    pub approaches: Vec<Approach>,
}

impl GripperProfile {
    /// Whether the gripper may approach this way.
    pub fn allows(&self, approach: Approach) -> bool {
        self.approaches.contains(&approach)
    }
}

/// A direction from which a gripper approaches an object. The fingers always close
/// horizontally.
///
/// ```text
///   Sideways                 TopDown
///                               |
///   palm ===>  [obj]            v
///                              [obj]
///   (horizontal approach)    (vertical approach from above)
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Approach {
    /// A horizontal approach, fingers either side of the object (the PR2's only way in the
    /// dissertation).
    Sideways,
    /// A vertical approach from above, fingers either side of the object (the Baxter's only way).
    TopDown,
}

/// Why a profile (typically read from a scenario file) cannot be used.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ProfileError {
    /// A length or speed that must be positive and finite is not.
    #[error("profile `{profile}`: {field} must be a positive finite number, got {value}")]
    NotPositive {
        /// The profile's name.
        profile: String,
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f32,
    },
    /// The shoulder position is not finite.
    #[error("profile `{profile}`: reach.shoulder must be finite, got {shoulder:?}")]
    BadShoulder {
        /// The profile's name.
        profile: String,
        /// Its value.
        shoulder: [f32; 3],
    },
    /// The reach shell is empty.
    #[error("profile `{profile}`: reach.min_distance ({min}) must be less than reach.max_distance ({max})")]
    EmptyReach {
        /// The profile's name.
        profile: String,
        /// `reach.min_distance`.
        min: f32,
        /// `reach.max_distance`.
        max: f32,
    },
    /// The gripper may not approach from anywhere.
    #[error("profile `{profile}`: gripper.approaches is empty")]
    NoApproach {
        /// The profile's name.
        profile: String,
    },
}

impl CapabilityProfile {
    /// A PR2-like robot (Willow Garage PR2, right arm), whose gripper may only approach
    /// sideways, as in section 7.1.1.
    ///
    /// Numbers: the PR2 gripper opens to about 90 mm (its gripper joint limit is 0.088 m);
    /// fingers about 5 cm from palm to tip. `finger_width` is 10 cm: turned sideways, the
    /// gripper's palm and wrist (not only the fingers) must clear the table, so the fingers
    /// close at least 5 cm above it; that is what makes the low, round apple and orange and the
    /// flat sandwich ungraspable for it, as in table 7.1 (the dissertation: too wide for the
    /// gripper constrained this way). Shoulder: the right shoulder pan joint
    /// is 0.188 m to the right of the base axis and, with the torso half raised, about 0.25 m
    /// above a 0.75 m table. Reach: upper arm 0.400 m + forearm 0.321 m + wrist to palm about
    /// 0.1 m gives about 0.82 m from shoulder to palm. Arm speed 0.3 m/s is a typical planned
    /// pick-and-place speed, not the arm's limit.
    pub fn pr2() -> Self {
        Self {
            name: "pr2".into(),
            reach: Reach {
                shoulder: [0.0, -0.19, 0.25],
                min_distance: 0.15,
                max_distance: 0.82,
            },
            arm_speed: 0.3,
            gripper: GripperProfile {
                max_opening: 0.09,
                finger_depth: 0.05,
                finger_width: 0.10,
                approaches: vec![Approach::Sideways],
            },
        }
    }

    /// A Baxter-like robot (Rethink Robotics Baxter, right arm, electric parallel gripper),
    /// whose gripper may only approach from the top, as in section 7.1.1.
    ///
    /// Numbers: the electric gripper has a 44 mm stroke whose range is set by where the fingers
    /// are mounted; the common wide setting opens to about 70 mm, narrower than the PR2's.
    /// Its long fingers reach about 6 cm from the palm and are 2 cm wide. Shoulder: the right
    /// shoulder (`right_s0`) is about 0.26 m to the right of the torso axis and, for a table top
    /// about 0.25 m below the base frame, about 0.38 m above the table. Reach: about 1.0 m from
    /// shoulder to palm (Rethink quotes 1.04 m per arm). Arm speed 0.4 m/s, a typical planned
    /// speed.
    pub fn baxter() -> Self {
        Self {
            name: "baxter".into(),
            reach: Reach {
                shoulder: [0.06, -0.26, 0.38],
                min_distance: 0.2,
                max_distance: 1.0,
            },
            arm_speed: 0.4,
            gripper: GripperProfile {
                max_opening: 0.07,
                finger_depth: 0.06,
                finger_width: 0.02,
                approaches: vec![Approach::TopDown],
            },
        }
    }

    /// The built-in profile of this name (one of [`BUILTIN_PROFILES`]), if there is one.
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "pr2" => Some(Self::pr2()),
            "baxter" => Some(Self::baxter()),
            _ => None,
        }
    }

    /// Checks that the profile describes a usable robot: positive finite lengths and speed, a
    /// non-empty reach shell and at least one approach direction. Grasp scoring of an invalid
    /// profile does not panic, but its scores mean nothing.
    pub fn validate(&self) -> Result<(), ProfileError> {
        let positive = |field: &'static str, value: f32| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ProfileError::NotPositive {
                    profile: self.name.clone(),
                    field,
                    value,
                })
            }
        };
        positive("arm_speed", self.arm_speed)?;
        positive("reach.max_distance", self.reach.max_distance)?;
        positive("gripper.max_opening", self.gripper.max_opening)?;
        positive("gripper.finger_depth", self.gripper.finger_depth)?;
        positive("gripper.finger_width", self.gripper.finger_width)?;
        if !self.reach.shoulder.iter().all(|c| c.is_finite()) {
            return Err(ProfileError::BadShoulder {
                profile: self.name.clone(),
                shoulder: self.reach.shoulder,
            });
        }
        let (min, max) = (self.reach.min_distance, self.reach.max_distance);
        if !(min.is_finite() && min >= 0.0 && min < max) {
            return Err(ProfileError::EmptyReach {
                profile: self.name.clone(),
                min,
                max,
            });
        }
        if self.gripper.approaches.is_empty() {
            return Err(ProfileError::NoApproach {
                profile: self.name.clone(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_name_has_a_valid_profile_of_that_name() {
        for name in BUILTIN_PROFILES {
            let profile = CapabilityProfile::builtin(name).expect("built-in profile");
            assert_eq!(profile.name, *name);
            profile.validate().expect("built-in profiles are valid");
        }
        assert!(CapabilityProfile::builtin("r2d2").is_none());
    }

    #[test]
    fn pr2_approaches_sideways_only_and_baxter_top_down_only() {
        let pr2 = CapabilityProfile::pr2();
        let baxter = CapabilityProfile::baxter();
        assert!(pr2.gripper.allows(Approach::Sideways) && !pr2.gripper.allows(Approach::TopDown));
        assert!(
            baxter.gripper.allows(Approach::TopDown) && !baxter.gripper.allows(Approach::Sideways)
        );
        assert!(baxter.gripper.max_opening < pr2.gripper.max_opening);
    }

    #[test]
    fn a_profile_reads_from_yaml_with_its_documented_field_names() {
        let yaml = "name: pr2\n\
            reach: { shoulder: [0.0, -0.19, 0.25], min_distance: 0.15, max_distance: 0.82 }\n\
            arm_speed: 0.3\n\
            gripper:\n  max_opening: 0.09\n  finger_depth: 0.05\n  finger_width: 0.10\n  approaches: [sideways]\n";
        let profile: CapabilityProfile = serde_saphyr::from_str(yaml).expect("valid YAML");
        assert_eq!(profile, CapabilityProfile::pr2());
        let top: Vec<Approach> = serde_saphyr::from_str("[top_down]").expect("valid YAML");
        assert_eq!(top, vec![Approach::TopDown]);
    }

    #[test]
    fn a_misspelt_field_is_an_error_not_a_silent_default() {
        let yaml = "name: x\nreach: { shoulder: [0, 0, 0], min_distance: 0.1, max_distance: 0.5 }\n\
            arm_speed: 0.3\ngripper: { max_opening: 0.09, finger_depth: 0.05, finger_width: 0.02, approach: [sideways] }\n";
        assert!(serde_saphyr::from_str::<CapabilityProfile>(yaml).is_err());
    }

    #[test]
    fn validate_names_the_faulty_field() {
        let mut profile = CapabilityProfile::pr2();
        profile.gripper.max_opening = -0.01;
        let err = profile.validate().expect_err("negative opening");
        assert!(err.to_string().contains("gripper.max_opening"), "{err}");

        let mut profile = CapabilityProfile::baxter();
        profile.reach.min_distance = 2.0;
        assert!(matches!(
            profile.validate(),
            Err(ProfileError::EmptyReach { .. })
        ));

        let mut profile = CapabilityProfile::baxter();
        profile.gripper.approaches.clear();
        assert!(matches!(
            profile.validate(),
            Err(ProfileError::NoApproach { .. })
        ));

        let mut profile = CapabilityProfile::baxter();
        profile.reach.shoulder[1] = f32::NAN;
        assert!(matches!(
            profile.validate(),
            Err(ProfileError::BadShoulder { .. })
        ));
    }
}
