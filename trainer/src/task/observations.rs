//! Observation layouts (docs/paper.md §2): which terms, in which order, with which noise.
//!
//! The terms, their sizes, names and noise levels, and the arithmetic that turns a robot's state into them are
//! the control step's ([`humanoid_control`]: the firmware computes the same observations, bit for bit); this
//! module adds the layouts of every variant (critics, centralised and single-agent actors) and the training
//! noise. Terms are concatenated in order, unscaled and unclipped (normalisation happens in the networks).
//! Actor groups add zero-mean Gaussian noise per element and step with the listed σ; critics are clean.

use super::view::{ActionHistory, RobotView};
use humanoid_control::{phase_features, write_observation, ObservationInputs, ARM_ACTOR_TERMS, LEG_ACTOR_TERMS};
pub use humanoid_control::{Joints, ObsTerm};
use multi_agent_ppo::Rng;
use serde::Serialize;

/// A term with its noise σ (0 = none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LayoutTerm {
    /// The term.
    pub term: ObsTerm,
    /// Standard deviation of the additive Gaussian noise (actor groups only).
    pub noise: f64,
}

/// An observation group: its terms in order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObservationLayout {
    /// Group name (e.g. "leg_actor").
    pub name: String,
    /// Terms in order.
    pub terms: Vec<LayoutTerm>,
}

/// Where each term lies in the observation vector: `(name, start, length)`.
pub type TermRanges = Vec<(String, usize, usize)>;

impl ObservationLayout {
    /// An actor group: `terms` in order, each with its [`ObsTerm::actor_noise`].
    pub fn actor(name: &str, terms: &[ObsTerm]) -> Self {
        ObservationLayout {
            name: name.into(),
            terms: terms.iter().map(|&term| LayoutTerm { term, noise: term.actor_noise() }).collect(),
        }
    }

    /// The leg actor, 49 values (§2.1): [`humanoid_control::LEG_ACTOR_TERMS`].
    pub fn leg_actor() -> Self {
        Self::actor("leg_actor", &LEG_ACTOR_TERMS)
    }
    /// The arm actor, 41 values (§2.2): [`humanoid_control::ARM_ACTOR_TERMS`] (no command, no phase, no leg
    /// joints).
    pub fn arm_actor() -> Self {
        Self::actor("arm_actor", &ARM_ACTOR_TERMS)
    }
    /// The centralised critic of both agents, 76 values (§2.3), clean.
    pub fn critic() -> Self {
        Self::centralised_actor("critic").clean("critic")
    }
    /// The critic's 76 terms with actor noise: the CTCE actors (both see the centralised observation).
    pub fn centralised_actor(name: &str) -> Self {
        use ObsTerm::*;
        Self::actor(
            name,
            &[
                BaseHeight,
                BaseLinVel,
                BaseHeading,
                BaseAngVel,
                ProjectedGravity,
                VelocityCommands,
                Phase,
                JointPos(Joints::All),
                JointVel(Joints::All),
                LastAction(Joints::Legs),
                LastAction(Joints::Arms),
                Cam,
                CamReference,
            ],
        )
    }
    /// The single-agent actor, 76 values (§2.4): terms 0–15, all joints, last action (18, no noise: the released
    /// single-agent config declares none on it), CAM, CAM_des.
    pub fn single_agent_actor() -> Self {
        use ObsTerm::*;
        let mut layout = Self::actor(
            "actor",
            &[
                BaseHeight,
                BaseLinVel,
                BaseHeading,
                BaseAngVel,
                ProjectedGravity,
                VelocityCommands,
                Phase,
                JointPos(Joints::All),
                JointVel(Joints::All),
                LastAction(Joints::All),
                Cam,
                CamReference,
            ],
        );
        for t in &mut layout.terms {
            if t.term == LastAction(Joints::All) {
                t.noise = 0.0;
            }
        }
        layout
    }
    /// The fixed-arm actor, 49 values (§2.4): as the leg actor (no CAM_des).
    pub fn fixed_arms_actor() -> Self {
        let mut l = Self::leg_actor();
        l.name = "actor".into();
        l
    }
    /// The same terms without noise, named `name` (critics, DTDE critics).
    pub fn clean(&self, name: &str) -> Self {
        ObservationLayout {
            name: name.into(),
            terms: self.terms.iter().map(|t| LayoutTerm { term: t.term, noise: 0.0 }).collect(),
        }
    }

    /// Number of values.
    pub fn dim(&self) -> usize {
        self.terms.iter().map(|t| t.term.dim()).sum()
    }
    /// `(name, start, length)` of every term.
    pub fn ranges(&self) -> TermRanges {
        let mut start = 0;
        self.terms
            .iter()
            .map(|t| {
                let r = (t.term.name().to_string(), start, t.term.dim());
                start += t.term.dim();
                r
            })
            .collect()
    }

    /// Writes the observation into `out` (length [`Self::dim`]) with the control step's
    /// [`humanoid_control::write_observation`] from the view's [`humanoid_control::Observed`]; the phase is that of
    /// `episode_step` policy steps; adds noise from `rng` when `noisy` (term by term, element by element).
    #[allow(clippy::too_many_arguments)]
    pub fn fill(
        &self,
        view: &RobotView,
        command: &[f64; 3],
        episode_step: u32,
        step_period: u32,
        actions: &ActionHistory,
        noisy: bool,
        rng: &mut Rng,
        out: &mut [f32],
    ) {
        let last_action = actions.current.map(|a| a as f32); // exact: the actions are f32 widened to f64
        let inputs = ObservationInputs {
            observed: &view.observed,
            command: command.map(|c| c as f32),
            phase: phase_features(episode_step, step_period),
            last_action: &last_action,
        };
        // No allocation: this runs for every robot, agent and step.
        if let Err(e) = write_observation(self.terms.iter().map(|t| t.term), &inputs, out) {
            panic!("observation layout {}: {e}", self.name);
        }
        if noisy {
            let mut start = 0;
            for t in &self.terms {
                let end = start + t.term.dim();
                if t.noise > 0.0 {
                    for o in &mut out[start..end] {
                        *o += (t.noise * rng.standard_normal()) as f32;
                    }
                }
                start = end;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::DEFAULT_JOINT_POSITIONS;

    #[test]
    fn noise_levels_match_the_paper_tables() {
        let sigma = |l: &ObservationLayout| l.terms.iter().map(|t| t.noise).collect::<Vec<f64>>();
        // §2.1: base height, lin vel, heading, ang vel, gravity, command, phase, joint pos, joint vel, action, CAM
        assert_eq!(
            sigma(&ObservationLayout::leg_actor()),
            [0.05, 0.05, 0.01, 0.05, 0.05, 0.0, 0.0, 0.05, 1.0, 0.1, 0.1]
        );
        // §2.2: …, joint pos, joint vel, action, CAM, CAM_des
        assert_eq!(sigma(&ObservationLayout::arm_actor()), [0.05, 0.05, 0.01, 0.05, 0.05, 0.05, 1.0, 0.1, 0.1, 0.0]);
        assert!(sigma(&ObservationLayout::critic()).iter().all(|&s| s == 0.0));
        let single = ObservationLayout::single_agent_actor();
        assert_eq!(sigma(&single)[9], 0.0); // last action: no noise in the single-agent baseline
        assert_eq!(sigma(&single)[10], 0.1);
        let c = ObservationLayout::centralised_actor("x");
        assert_eq!(
            c.terms.iter().map(|t| t.term).collect::<Vec<_>>(),
            ObservationLayout::critic().terms.iter().map(|t| t.term).collect::<Vec<_>>()
        );
    }

    #[test]
    fn sizes_match_the_paper() {
        assert_eq!(ObservationLayout::leg_actor().dim(), 49);
        assert_eq!(ObservationLayout::arm_actor().dim(), 41);
        assert_eq!(ObservationLayout::critic().dim(), 76);
        assert_eq!(ObservationLayout::single_agent_actor().dim(), 76);
        assert_eq!(ObservationLayout::fixed_arms_actor().dim(), 49);
    }

    #[test]
    fn index_ranges_match_the_paper_tables() {
        let r = ObservationLayout::leg_actor().ranges();
        let find = |r: &TermRanges, n: &str| r.iter().find(|x| x.0 == n).map(|x| (x.1, x.2)).unwrap();
        assert_eq!(find(&r, "phase_sin_cos"), (14, 2));
        assert_eq!(find(&r, "leg_joint_pos"), (16, 10));
        assert_eq!(find(&r, "last_leg_action"), (36, 10));
        assert_eq!(find(&r, "CAM"), (46, 3));
        let r = ObservationLayout::arm_actor().ranges();
        assert_eq!(find(&r, "arm_joint_pos"), (11, 8));
        assert_eq!(find(&r, "CAM_des"), (38, 3));
        let r = ObservationLayout::critic().ranges();
        assert_eq!(find(&r, "joint_pos"), (16, 18));
        assert_eq!(find(&r, "joint_vel"), (34, 18));
        assert_eq!(find(&r, "last_leg_action"), (52, 10));
        assert_eq!(find(&r, "last_arm_action"), (62, 8));
        assert_eq!(find(&r, "CAM_des"), (73, 3));
    }

    #[test]
    fn values_land_where_the_layout_says_and_noise_only_in_actors() {
        let mut view = RobotView::default();
        view.observed.sensors.base_height = 0.6;
        view.observed.sensors.joint_pos = DEFAULT_JOINT_POSITIONS.map(|x| x as f32);
        view.observed.sensors.joint_vel[3] = 2.5; // right knee: leg order index 6, Lab index 12
        view.observed.cam = [1.0, 2.0, 3.0];
        let mut actions = ActionHistory::default();
        let mut a = [0.0; 18];
        a[14] = 0.7; // left shoulder pitch: arm order index 1
        actions.push(&a);
        let mut rng = Rng::seed_stream(0, 0);
        let critic = ObservationLayout::critic();
        let mut out = vec![0.0f32; critic.dim()];
        critic.fill(&view, &[0.5, 0.0, 0.1], 9, 18, &actions, true, &mut rng, &mut out);
        assert_eq!(out[0], 0.6);
        assert_eq!(out[11..14], [0.5, 0.0, 0.1]);
        assert!((out[14] - 1.0).abs() < 1e-7 && out[15].abs() < 1e-7);
        assert_eq!(out[34 + 12], 2.5);
        assert_eq!(out[62 + 1], 0.7);
        assert_eq!(out[70..73], [1.0, 2.0, 3.0]);
        let leg = ObservationLayout::leg_actor();
        let mut clean = vec![0.0f32; 49];
        let mut noisy = vec![0.0f32; 49];
        leg.fill(&view, &[0.5, 0.0, 0.1], 9, 18, &actions, false, &mut rng, &mut clean);
        leg.fill(&view, &[0.5, 0.0, 0.1], 9, 18, &actions, true, &mut rng, &mut noisy);
        assert_eq!(clean[26 + 6], 2.5);
        assert_ne!(clean[0], noisy[0]);
        assert_eq!(clean[11..16], noisy[11..16]); // command and phase carry no noise
    }
}
