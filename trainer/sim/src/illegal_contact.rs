//! Illegal contact (the released task's termination): a contact force above a threshold (1 N) on any of the listed
//! bodies — the torso, the upper and lower legs, the upper and lower arms and the hands.
//!
//! The net contact force on each listed body is the sum of the forces of all its contacts in the last physics step:
//! with the ground and with the robot's own other bodies ([`crate::collision`]), as PhysX's contact sensor reports
//! `net_forces_w`. So an arm that hits the torso or a knee that hits the other leg ends the episode, as a knee on
//! the ground does.

use crate::collision::CollisionModel;
use crate::error::SimError;
use humanoid_dynamics::NUM_COLLISION_SHAPES;

/// Number of bodies checked for illegal contact.
pub const NUM_ILLEGAL_CONTACT_BODIES: usize = 11;
/// The URDF links checked, in the order of [`crate::EnvState::illegal_contact`] and
/// [`crate::EnvState::body_contact_forces`]. Each must carry a collision shape.
pub const ILLEGAL_CONTACT_BODY_NAMES: [&str; NUM_ILLEGAL_CONTACT_BODIES] = [
    "base",
    "right_upper_leg",
    "right_lower_leg",
    "left_upper_leg",
    "left_lower_leg",
    "right_upper_arm",
    "right_lower_arm",
    "right_hand",
    "left_upper_arm",
    "left_lower_arm",
    "left_hand",
];

/// Per collision shape of `collision`, its index in [`ILLEGAL_CONTACT_BODY_NAMES`] if its link is listed. Errors
/// when a listed link has no collision shape.
pub fn report_index_of_shapes(collision: &CollisionModel) -> Result<[Option<usize>; NUM_COLLISION_SHAPES], SimError> {
    let mut out = [None; NUM_COLLISION_SHAPES];
    for (i, name) in ILLEGAL_CONTACT_BODY_NAMES.iter().enumerate() {
        let mut found = false;
        for (k, shape) in collision.shapes.iter().enumerate() {
            if shape.link == *name {
                out[k] = Some(i);
                found = true;
            }
        }
        if !found {
            return Err(SimError::InvalidConfig(format!(
                "the illegal-contact body {name:?} has no collision shape in the generated model"
            )));
        }
    }
    Ok(out)
}
