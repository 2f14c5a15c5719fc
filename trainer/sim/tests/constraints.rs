//! Self-collision, illegal contact by force, and joint position limits, on the standing robot.

use humanoid_sim::scenarios::{pressed_arm, stiff_standing_config, ARM_ON_TORSO_TARGETS, ELBOW_PAST_LIMIT_TARGETS};
use humanoid_sim::{SimConfig, Simulator};

#[test]
fn the_elbow_stops_at_its_limit_and_the_limit_carries_the_pd_torque() {
    let pressed = pressed_arm(stiff_standing_config(), ELBOW_PAST_LIMIT_TARGETS, 1.0).unwrap();
    eprintln!("{pressed:?}");
    let lower = humanoid_dynamics::JOINT_LOWER_LIMITS[13];
    assert!((pressed.arm_positions[3] - lower).abs() < 1e-3, "elbow at {}", pressed.arm_positions[3]);
    // At rest the limit balances the PD torque 60·(q − target) = 60·0.5 N·m (plus the forearm's small gravity
    // torque about the nearly vertical elbow axis).
    assert!((pressed.arm_limit_torques[3] - 30.0).abs() < 1.5, "limit torque {}", pressed.arm_limit_torques[3]);
    assert!(!pressed.illegal_contact);
    // Without the limit the elbow follows its target.
    let mut free = stiff_standing_config();
    free.joint_limits.enabled = false;
    let unlimited = pressed_arm(free, ELBOW_PAST_LIMIT_TARGETS, 1.0).unwrap();
    assert!((unlimited.arm_positions[3] + 2.8).abs() < 0.02, "elbow at {}", unlimited.arm_positions[3]);
    assert_eq!(unlimited.arm_limit_torques[3], 0.0);
}

#[test]
fn a_forearm_folded_onto_the_torso_is_stopped_by_it_and_is_an_illegal_contact() {
    let pressed = pressed_arm(stiff_standing_config(), ARM_ON_TORSO_TARGETS, 1.0).unwrap();
    eprintln!("{pressed:?}");
    assert!(pressed.self_contacts > 0);
    // Action and reaction: the torso and the forearm feel the same force.
    assert!(pressed.torso_contact_force > 10.0);
    assert!((pressed.torso_contact_force - pressed.forearm_contact_force).abs() < 1e-9 * pressed.torso_contact_force);
    assert!(pressed.illegal_contact);
    // The torso keeps the arm from its targets (shoulder yaw short of 1.57, abad pushed out).
    assert!(pressed.arm_positions[1] < 0.0, "{:?}", pressed.arm_positions);
    // Without self-collision the arm passes through the torso to its targets and nothing is illegal.
    let mut through = stiff_standing_config();
    through.collision.self_collision = false;
    let passed = pressed_arm(through, ARM_ON_TORSO_TARGETS, 1.0).unwrap();
    assert_eq!((passed.self_contacts, passed.illegal_contact), (0, false));
    assert!((passed.arm_positions[2] - 1.57).abs() < 0.05, "{:?}", passed.arm_positions);
}

#[test]
fn a_fallen_robot_touches_the_ground_with_its_body_and_terminates() {
    // Zero leg stiffness: the robot collapses; a knee, the torso or an arm then carries ground contact force.
    let mut config = SimConfig::evaluation();
    for k in 0..10 {
        config.actuators.stiffness[k] = 0.0;
    }
    let mut sim = Simulator::new(config, 1, 0).unwrap();
    sim.set_base_mass_offset(0, 0.0).unwrap();
    humanoid_sim::scenarios::place_on_ground(&mut sim, 0, 0.0).unwrap();
    let mut illegal_at = None;
    let mut lowest_base: f64 = f64::INFINITY;
    for step in 0..150 {
        sim.step(&[0.0; 18]).unwrap();
        let s = sim.state(0).unwrap();
        lowest_base = lowest_base.min(s.q[2]);
        if illegal_at.is_none() && s.any_illegal_contact() {
            illegal_at = Some(step);
        }
    }
    let s = sim.state(0).unwrap();
    eprintln!("illegal at step {illegal_at:?}, lowest base {lowest_base}, forces {:?}", s.body_contact_forces);
    assert!(illegal_at.is_some());
    // The bodies rest on the ground instead of sinking through it: the base origin stays above the ground.
    assert!(lowest_base > 0.0, "{lowest_base}");
    assert!(s.body_contact_forces.iter().any(|f| f[2] > 1.0), "an upward ground force on a body");
}

#[test]
fn resets_never_start_in_contact() {
    // The reset distribution (default pose + U(±0.1) rad per joint, random yaw, mass and friction) must not place a
    // robot in self-contact or with a body on the ground: its first half second at zero action has no illegal contact.
    let mut sim = Simulator::new(SimConfig::default(), 256, 11).unwrap();
    for _ in 0..25 {
        sim.step(&vec![0.0; 256 * 18]).unwrap();
        for (e, s) in sim.states().iter().enumerate() {
            assert!(!s.any_illegal_contact() && s.self_contacts == 0, "env {e}: {:?}", s.body_contact_forces);
        }
    }
}
