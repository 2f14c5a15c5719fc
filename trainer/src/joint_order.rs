//! Joint orders: the generated code's (Pinocchio's) and the orders the paper's policies see.
//!
//! The simulator and the generated dynamics number the 18 joints in Pinocchio order
//! ([`humanoid_dynamics::JOINT_NAMES`]: right leg a01–a05, left leg a06–a10, right arm a11–a14,
//! left arm a15–a18). The paper's policies were trained in IsaacLab, whose articulation orders joints
//! breadth-first by depth (docs/paper.md §1.2); observations and actions follow that order:
//! - all 18 joints ("Lab order"): a01, a06, a11, a15, a02, a07, a12, a16, a03, a08, a13, a17, a04, a09,
//!   a14, a18, a05, a10;
//! - leg agent (10): a01, a06, a02, a07, a03, a08, a04, a09, a05, a10;
//! - arm agent (8): a11, a15, a12, a16, a13, a17, a14, a18.
//!
//! Each table maps a position in the policy's order to the Pinocchio joint index (0-based, joint `k` is
//! `q[7 + k]`, `v[6 + k]`).

// The tables themselves live in the control step's crate (the firmware builds the same observations).
pub use humanoid_control::{ARM_ORDER, LAB_ORDER, LEG_ORDER, NUM_ARM_JOINTS, NUM_JOINTS, NUM_LEG_JOINTS};

/// Pinocchio indices of the right and left knee.
pub const KNEES: [usize; 2] = [humanoid_sim::config::RIGHT_KNEE, humanoid_sim::config::LEFT_KNEE];
/// Pinocchio indices of the right and left ankle.
pub const ANKLES: [usize; 2] = [humanoid_sim::config::RIGHT_ANKLE, humanoid_sim::config::LEFT_ANKLE];
/// Pinocchio indices of the hip yaw and hip ab/ad joints (a01, a06, a02, a07), the leg agent's
/// `joint_regularization` term (docs/paper.md §3.2).
pub const HIP_YAW_AND_ABAD: [usize; 4] = [0, 5, 1, 6];

/// `out[i] = pinocchio[order[i]]`: a Pinocchio-ordered joint vector in a policy order.
pub fn gather<const N: usize>(pinocchio: &[f64; NUM_JOINTS], order: &[usize; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, &k) in out.iter_mut().zip(order) {
        *o = pinocchio[k];
    }
    out
}

/// `pinocchio[order[i]] = values[i]`: a vector in a policy order written into Pinocchio order.
pub fn scatter<const N: usize>(values: &[f64], order: &[usize; N], pinocchio: &mut [f64; NUM_JOINTS]) {
    for (&x, &k) in values.iter().zip(order) {
        pinocchio[k] = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(k: usize) -> &'static str {
        humanoid_dynamics::JOINT_NAMES[k]
    }

    #[test]
    fn orders_match_the_paper_tables() {
        let lab: Vec<&str> = LAB_ORDER.iter().map(|&k| &name(k)[..3]).collect();
        assert_eq!(
            lab,
            [
                "a01", "a06", "a11", "a15", "a02", "a07", "a12", "a16", "a03", "a08", "a13", "a17", "a04", "a09",
                "a14", "a18", "a05", "a10"
            ]
        );
        let leg: Vec<&str> = LEG_ORDER.iter().map(|&k| &name(k)[..3]).collect();
        assert_eq!(leg, ["a01", "a06", "a02", "a07", "a03", "a08", "a04", "a09", "a05", "a10"]);
        let arm: Vec<&str> = ARM_ORDER.iter().map(|&k| &name(k)[..3]).collect();
        assert_eq!(arm, ["a11", "a15", "a12", "a16", "a13", "a17", "a14", "a18"]);
        assert!(name(KNEES[0]).ends_with("right_knee") && name(KNEES[1]).ends_with("left_knee"));
        assert!(name(ANKLES[0]).ends_with("right_ankle") && name(ANKLES[1]).ends_with("left_ankle"));
    }

    #[test]
    fn lab_order_is_a_permutation_and_legs_plus_arms_cover_every_joint() {
        let mut seen = [false; NUM_JOINTS];
        for &k in &LAB_ORDER {
            assert!(!seen[k]);
            seen[k] = true;
        }
        let mut seen = [false; NUM_JOINTS];
        for &k in LEG_ORDER.iter().chain(&ARM_ORDER) {
            assert!(!seen[k]);
            seen[k] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn gather_then_scatter_is_identity() {
        let x: [f64; NUM_JOINTS] = core::array::from_fn(|k| k as f64 * 1.5 - 3.0);
        let mut back = [0.0; NUM_JOINTS];
        scatter(&gather(&x, &LAB_ORDER), &LAB_ORDER, &mut back);
        assert_eq!(back, x);
    }
}
