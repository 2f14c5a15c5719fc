//! The golden cases' inputs as `f32` arrays, decoded at compile time (no work at run time).

use crate::golden::{GoldenCase, CASES};
use cam_estimator::VelocityCommand;

/// Inputs of one case.
pub struct State {
    /// Configuration `q` (25).
    pub q: [f32; 25],
    /// Velocity `v` (24).
    pub v: [f32; 24],
    /// Acceleration `a` (24).
    pub a: [f32; 24],
    /// Velocity command.
    pub command: VelocityCommand<f32>,
}

const fn decode<const N: usize>(bits: &[u32; N]) -> [f32; N] {
    let mut x = [0.0f32; N];
    let mut i = 0;
    while i < N {
        x[i] = f32::from_bits(bits[i]);
        i += 1;
    }
    x
}

const fn state(c: &GoldenCase) -> State {
    State {
        q: decode(&c.q),
        v: decode(&c.v),
        a: decode(&c.a),
        command: VelocityCommand {
            vx: f32::from_bits(c.command[0]),
            vy: f32::from_bits(c.command[1]),
            wz: f32::from_bits(c.command[2]),
        },
    }
}

const fn all_states() -> [State; CASES.len()] {
    let mut states = [const {
        State {
            q: [0.0; 25],
            v: [0.0; 24],
            a: [0.0; 24],
            command: VelocityCommand {
                vx: 0.0,
                vy: 0.0,
                wz: 0.0,
            },
        }
    }; CASES.len()];
    let mut i = 0;
    while i < CASES.len() {
        states[i] = state(&CASES[i]);
        i += 1;
    }
    states
}

/// Every case's inputs, in the order of `CASES`.
pub static STATES: [State; CASES.len()] = all_states();
