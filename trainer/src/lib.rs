//! The humanoid task of the paper (observations, rewards, terminations, commands) and its multi-agent training.
