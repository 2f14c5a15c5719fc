//! PPO as in rsl_rl: Gaussian MLP actors, critics, running observation normalisation, GAE, adaptive KL.
