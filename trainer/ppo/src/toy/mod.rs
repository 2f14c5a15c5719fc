//! Small vectorised environments for tests and examples: a point mass reaching a goal (one agent) and two
//! spring-coupled point masses, one agent each, with a shared reward term (two agents).

pub mod coupled_masses;
pub mod point_mass;

pub use coupled_masses::{CoupledMasses, Information};
pub use point_mass::PointMass;

use crate::error::Error;
use deterministic_rng::Rng;

/// A planar point mass: position and velocity in metres and m/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Body {
    pub p: [f32; 2],
    pub v: [f32; 2],
}

/// Simulation step of the toys, s.
pub const DT: f32 = 0.05;
/// Action scale: the force per unit action, N (mass 1 kg). Actions are clipped to [−1, 1] before scaling.
pub const FORCE_PER_ACTION: f32 = 4.0;
/// Linear damping, 1/s.
pub const DAMPING: f32 = 1.0;

impl Body {
    /// Semi-implicit Euler with force `f` (N) on a 1 kg mass with linear damping.
    pub fn integrate(&mut self, f: [f32; 2]) {
        for k in 0..2 {
            self.v[k] += (f[k] - DAMPING * self.v[k]) * DT;
            self.p[k] += self.v[k] * DT;
        }
    }
}

/// Clipped, scaled force from a raw policy action pair.
pub fn action_force(a: &[f32]) -> [f32; 2] {
    [a[0].clamp(-1.0, 1.0) * FORCE_PER_ACTION, a[1].clamp(-1.0, 1.0) * FORCE_PER_ACTION]
}

pub(crate) fn sq_dist(a: [f32; 2], b: [f32; 2]) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

pub(crate) fn check_actions(actions: &[&[f32]], dims: &[usize], n: usize) -> Result<(), crate::error::Error> {
    if actions.len() != dims.len() || actions.iter().zip(dims).any(|(a, &d)| a.len() != n * d) {
        return Err(crate::error::Error::Shape(format!("expected {} action arrays of {n}×{dims:?}", dims.len())));
    }
    if actions.iter().any(|a| a.iter().any(|x| !x.is_finite())) {
        return Err(crate::error::Error::NonFinite("action contains NaN or infinity".into()));
    }
    Ok(())
}

/// Exact little-endian encoding of a toy's state (floats by bit pattern) for `save_state`.
#[derive(Default)]
pub(crate) struct StateWriter(pub Vec<u8>);

impl StateWriter {
    pub(crate) fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn f32s(&mut self, v: &[f32]) {
        for x in v {
            self.0.extend_from_slice(&x.to_bits().to_le_bytes());
        }
    }
    pub(crate) fn body(&mut self, b: &Body) {
        self.f32s(&b.p);
        self.f32s(&b.v);
    }
    pub(crate) fn rng(&mut self, r: &Rng) {
        for w in r.state() {
            self.u64(w);
        }
    }
}

/// Reader for [`StateWriter`]'s encoding; every read checks the length.
pub(crate) struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> StateReader<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], Error> {
        let s = self
            .bytes
            .get(self.at..self.at + n)
            .ok_or_else(|| Error::Format("toy environment state is truncated".into()))?;
        self.at += n;
        Ok(s)
    }
    pub(crate) fn u64(&mut self) -> Result<u64, Error> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    pub(crate) fn f32s(&mut self, out: &mut [f32]) -> Result<(), Error> {
        for x in out.iter_mut() {
            *x = f32::from_bits(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")));
        }
        Ok(())
    }
    pub(crate) fn body(&mut self) -> Result<Body, Error> {
        let mut b = Body::default();
        self.f32s(&mut b.p)?;
        self.f32s(&mut b.v)?;
        Ok(b)
    }
    pub(crate) fn rng(&mut self) -> Result<Rng, Error> {
        let s = [self.u64()?, self.u64()?, self.u64()?, self.u64()?];
        Rng::from_state(s).map_err(Error::Format)
    }
    pub(crate) fn finish(&self) -> Result<(), Error> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(Error::Format("toy environment state has trailing bytes".into()))
        }
    }
}
