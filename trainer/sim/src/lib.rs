//! Batched simulation of N humanoids on the generated dynamics (`humanoid-dynamics`).
