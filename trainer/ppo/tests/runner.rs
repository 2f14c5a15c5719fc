//! Runner tests on the toy environments: exact resume, information structures, logs and checkpoints,
//! error paths, and that PPO actually solves the toys.

use std::path::PathBuf;

use multi_agent_ppo::backend::ActorCriticBackend;
use multi_agent_ppo::env::{AgentSpec, MultiAgentVecEnv, ObservationKind, StepOutput};
use multi_agent_ppo::runner::{IterationStats, Runner, RunnerConfig};
use multi_agent_ppo::toy::{CoupledMasses, Information, PointMass};
use multi_agent_ppo::{Error, PpoConfig};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mappo-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn small(config: PpoConfig) -> PpoConfig {
    PpoConfig { actor_hidden_dims: vec![16, 16], critic_hidden_dims: vec![16, 16], num_learning_epochs: 2, ..config }
}

fn quiet(steps: usize) -> RunnerConfig {
    RunnerConfig { steps_per_env: steps, progress: false, save_interval: 0, ..RunnerConfig::default() }
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Everything that defines a learner, as bit patterns.
fn fingerprint(r: &Runner<CoupledMasses>) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    for l in &r.learners {
        let s = l.model.state();
        out.push(bits(&s.actor_params));
        out.push(bits(&s.critic_params));
        out.push(bits(&s.action_std));
        for m in s.adam.exp_avg.iter().chain(&s.adam.exp_avg_sq) {
            out.push(bits(m));
        }
        for n in [&s.actor_normalizer, &s.critic_normalizer] {
            out.push(bits(&n.mean));
            out.push(bits(&n.var));
            out.push(vec![n.count as u32]);
        }
        let lr = l.learning_rate.to_bits();
        out.push(vec![lr as u32, (lr >> 32) as u32, s.adam.step as u32]);
    }
    out
}

fn without_times(s: &[IterationStats]) -> Vec<IterationStats> {
    s.iter()
        .cloned()
        .map(|mut s| {
            s.collection_time = 0.0;
            s.learning_time = 0.0;
            s.env_steps_per_second = 0.0;
            s
        })
        .collect()
}

#[test]
fn two_plus_two_iterations_after_resume_equal_four_bitwise() {
    let configs =
        || vec![small(PpoConfig::paper_leg()), small(PpoConfig { learning_rate: 1e-3, ..PpoConfig::paper_arm() })];
    let env = || CoupledMasses::new(16, 20).unwrap();
    let mut straight = Runner::new(env(), quiet(8), configs()).unwrap();
    let all = straight.learn(4).unwrap();

    let dir = temp_dir("resume");
    let ck = dir.join("ck.json");
    let mut first = Runner::new(env(), quiet(8), configs()).unwrap();
    let head = first.learn(2).unwrap();
    first.save_checkpoint(&ck).unwrap();
    assert!(!dir.join("ck.json.tmp").exists());
    let mut resumed = Runner::resume(env(), quiet(8), &ck).unwrap();
    assert_eq!(resumed.iteration, 2);
    let tail = resumed.learn(2).unwrap();

    assert_eq!(fingerprint(&resumed), fingerprint(&straight), "weights, moments, normalisers, lr differ");
    assert_eq!(resumed.env.save_state().unwrap(), straight.env.save_state().unwrap(), "environment state differs");
    let joined: Vec<_> = head.into_iter().chain(tail).collect();
    assert_eq!(without_times(&joined), without_times(&all));
    // The training changed the weights (the comparison is not between two untouched models).
    let fresh = Runner::new(env(), quiet(8), configs()).unwrap();
    assert_ne!(fingerprint(&fresh)[0], fingerprint(&straight)[0]);

    // A model rebuilt from the checkpoint alone acts like the live one.
    let saved = multi_agent_ppo::checkpoint::Checkpoint::read(&ck).unwrap();
    let mut rebuilt = multi_agent_ppo::ActorCritic::<f32>::from_state(&(&saved.agents[1].model).into()).unwrap();
    let obs: Vec<f32> = (0..5 * 6).map(|i| (i as f32 * 0.37).sin()).collect();
    let (mut m1, mut m2) = (vec![0f32; 10], vec![0f32; 10]);
    rebuilt.actor_mean(&obs, 5, false, &mut m1).unwrap();
    first.learners[1].model.actor_mean(&obs, 5, false, &mut m2).unwrap();
    assert_eq!(bits(&m1), bits(&m2));

    // Settings that change the learning must match the checkpoint.
    let other = RunnerConfig { steps_per_env: 9, ..quiet(8) };
    assert!(matches!(Runner::resume(env(), other, &ck), Err(Error::InvalidConfig(_))));
    assert!(Runner::resume(CoupledMasses::new(8, 20).unwrap(), quiet(8), &ck).is_err());
    std::fs::write(dir.join("bad.json"), b"{not json").unwrap();
    assert!(matches!(Runner::resume(env(), quiet(8), &dir.join("bad.json")), Err(Error::Format(_))));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn information_structures_choose_the_observations() {
    for (info, actor, critic) in [(Information::Ctde, 6, 10), (Information::Dtde, 6, 6), (Information::Ctce, 10, 10)] {
        let env = CoupledMasses::new(8, 20).unwrap().with_information(info);
        let mut r = Runner::new(env, quiet(4), vec![small(PpoConfig::default()); 2]).unwrap();
        for l in &r.learners {
            assert_eq!(
                (l.model.actor_obs_dim(), l.model.critic_obs_dim(), l.model.action_dim()),
                (actor, critic, 2),
                "{info:?}"
            );
        }
        r.learn(1).unwrap();
    }
}

#[test]
fn logs_and_periodic_checkpoints() {
    let dir = temp_dir("logs");
    let cfg = RunnerConfig { log_dir: Some(dir.clone()), save_interval: 2, ..quiet(8) };
    let mut r =
        Runner::new(CoupledMasses::new(16, 12).unwrap(), cfg.clone(), vec![small(PpoConfig::default()); 2]).unwrap();
    r.learn(4).unwrap();
    for f in ["model_2.json", "model_4.json", "progress.csv"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| !e.unwrap().file_name().to_string_lossy().ends_with(".tmp")));
    let csv = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5);
    let header: Vec<&str> = lines[0].split(',').collect();
    for col in ["iteration", "a/mean_return", "b/kl", "a/term/tracking", "b/term/spring", "mean_episode_length"] {
        assert!(header.contains(&col), "column {col} missing");
    }
    assert!(lines[1..].iter().all(|l| l.split(',').count() == header.len()));
    // Resume from iteration 2: the CSV drops rows 3–4 and continues to 4 again.
    let mut resumed = Runner::resume(CoupledMasses::new(16, 12).unwrap(), cfg, &dir.join("model_2.json")).unwrap();
    resumed.learn(2).unwrap();
    let csv2 = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    let its: Vec<&str> = csv2.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(its, ["1", "2", "3", "4"]);
    let untimed = |text: &str| -> Vec<Vec<String>> {
        text.lines()
            .map(|l| {
                l.split(',').enumerate().filter(|(i, _)| !(1..=3).contains(i)).map(|(_, c)| c.to_string()).collect()
            })
            .collect()
    };
    assert_eq!(untimed(&csv2), untimed(&csv), "the resumed log must equal the uninterrupted one apart from timings");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// PointMass whose reward turns NaN at a given step.
struct NanAfter {
    inner: PointMass,
    countdown: usize,
}

impl MultiAgentVecEnv for NanAfter {
    fn num_envs(&self) -> usize {
        self.inner.num_envs()
    }
    fn agents(&self) -> Vec<AgentSpec> {
        self.inner.agents()
    }
    fn reset(&mut self, seed: u64) -> Result<(), Error> {
        self.inner.reset(seed)
    }
    fn observe(&mut self, agent: usize, kind: ObservationKind, out: &mut [f32]) -> Result<(), Error> {
        self.inner.observe(agent, kind, out)
    }
    fn step(&mut self, actions: &[&[f32]], out: &mut StepOutput) -> Result<(), Error> {
        self.inner.step(actions, out)?;
        if self.countdown == 0 {
            out.rewards[0][3] = f32::NAN;
        }
        self.countdown = self.countdown.saturating_sub(1);
        Ok(())
    }
}

#[test]
fn bad_inputs_are_errors() {
    let env = || PointMass::new(8, 16).unwrap();
    assert!(matches!(Runner::new(env(), quiet(4), vec![]), Err(Error::InvalidConfig(_))));
    assert!(matches!(Runner::new(env(), quiet(0), vec![PpoConfig::default()]), Err(Error::InvalidConfig(_))));
    let bad = PpoConfig { gamma: 0.0, ..PpoConfig::default() };
    assert!(matches!(Runner::new(env(), quiet(4), vec![bad]), Err(Error::InvalidConfig(_))));
    let mut r =
        Runner::new(NanAfter { inner: env(), countdown: 5 }, quiet(4), vec![small(PpoConfig::default())]).unwrap();
    r.learn(1).unwrap();
    assert!(matches!(r.learn(1), Err(Error::NonFinite(_))));
}

fn toy_config() -> PpoConfig {
    PpoConfig {
        learning_rate: 1e-3,
        gamma: 0.95,
        actor_hidden_dims: vec![64, 64],
        critic_hidden_dims: vec![64, 64],
        ..PpoConfig::paper_leg()
    }
}

#[test]
fn ppo_solves_point_mass_reaching() {
    // 256 envs × 32 steps, 64-step episodes. The best return is about 55 (≈ 50 steps at the goal); a
    // random policy collects about 3.
    let mut r = Runner::new(PointMass::new(256, 64).unwrap(), quiet(32), vec![toy_config()]).unwrap();
    let stats = r.learn(25).unwrap();
    let first = stats[1].agents[0].mean_return.unwrap();
    let last = stats.last().unwrap().agents[0].mean_return.unwrap();
    let tracking = stats.last().unwrap().agents[0].terms[0].1.unwrap();
    eprintln!("point mass: mean return {first:.2} → {last:.2}, tracking term {tracking:.2}");
    assert!(first < 10.0, "untrained policy already good? {first}");
    assert!(last > 30.0, "PPO did not learn the point-mass task: mean return {last:.2}");
}

#[test]
fn two_agents_learn_coupled_masses() {
    let mut r = Runner::new(CoupledMasses::new(256, 64).unwrap(), quiet(32), vec![toy_config(), toy_config()]).unwrap();
    let stats = r.learn(25).unwrap();
    let ret = |s: &IterationStats, i: usize| s.agents[i].mean_return.unwrap();
    let (first, last) = (&stats[1], stats.last().unwrap());
    eprintln!("coupled: a {:.2} → {:.2}, b {:.2} → {:.2}", ret(first, 0), ret(last, 0), ret(first, 1), ret(last, 1));
    for i in 0..2 {
        assert!(
            ret(last, i) > ret(first, i) + 15.0,
            "agent {i} did not improve: {:.2} → {:.2}",
            ret(first, i),
            ret(last, i)
        );
    }
}
