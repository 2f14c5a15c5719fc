//! The ground: a flat plane `z = 0` (default) or a heightfield (rough ground, stairs).

use crate::error::SimError;
use crate::rng::Rng;

/// The ground the robots stand on. World frame, z up, metres.
#[derive(Debug, Clone, PartialEq)]
pub enum Terrain {
    /// The plane `z = 0`, normal `(0, 0, 1)`.
    Plane,
    /// A heightfield; height and normal come from its bilinear interpolation.
    Heightfield(Heightfield),
}

/// A regular grid of heights with bilinear interpolation. Sample `(i, j)` sits at world
/// `(origin[0] + i·cell_size, origin[1] + j·cell_size)`; outside the grid the edge values continue.
#[derive(Debug, Clone, PartialEq)]
pub struct Heightfield {
    /// World `(x, y)` of sample `(0, 0)` \[m\].
    pub origin: [f64; 2],
    /// Grid spacing \[m\] (> 0).
    pub cell_size: f64,
    /// Samples along x (≥ 2).
    pub num_x: usize,
    /// Samples along y (≥ 2).
    pub num_y: usize,
    /// Heights \[m\], `heights[j * num_x + i]`, length `num_x · num_y`.
    pub heights: Vec<f64>,
}

impl Heightfield {
    /// Random rough ground: a square of side `size` \[m\] centred on the origin, samples every `cell_size` \[m\], each
    /// height uniform in `[0, amplitude]` \[m\] (IsaacLab's `random_uniform` rough terrain uses 0.02–0.07 m).
    pub fn rough(size: f64, cell_size: f64, amplitude: f64, seed: u64) -> Result<Self, SimError> {
        let n = Self::samples(size, cell_size)?;
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(SimError::InvalidConfig(format!("rough terrain amplitude = {amplitude}")));
        }
        let mut rng = Rng::new(seed, u64::MAX);
        let heights = (0..n * n).map(|_| rng.uniform(0.0, amplitude)).collect();
        Ok(Heightfield { origin: [-size / 2.0, -size / 2.0], cell_size, num_x: n, num_y: n, heights })
    }

    /// Stairs going up along +x: flat (height 0) for `x < start_x`, then a step of `step_height` \[m\] every
    /// `step_depth` \[m\]. A square of side `size` centred on the origin, samples every `cell_size` \[m\] (the edges of
    /// the steps are ramps one cell wide, from the bilinear interpolation).
    pub fn stairs(size: f64, cell_size: f64, start_x: f64, step_depth: f64, step_height: f64) -> Result<Self, SimError> {
        let n = Self::samples(size, cell_size)?;
        if !(step_depth.is_finite() && step_depth > 0.0 && step_height.is_finite() && start_x.is_finite()) {
            return Err(SimError::InvalidConfig(format!(
                "stairs: step_depth = {step_depth}, step_height = {step_height}, start_x = {start_x}"
            )));
        }
        let origin = [-size / 2.0, -size / 2.0];
        let mut heights = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let x = origin[0] + i as f64 * cell_size;
                let steps = if x < start_x { 0.0 } else { ((x - start_x) / step_depth).floor() + 1.0 };
                heights[j * n + i] = steps * step_height;
            }
        }
        Ok(Heightfield { origin, cell_size, num_x: n, num_y: n, heights })
    }

    fn samples(size: f64, cell_size: f64) -> Result<usize, SimError> {
        if !(size.is_finite() && cell_size.is_finite() && cell_size > 0.0 && size >= cell_size) {
            return Err(SimError::InvalidConfig(format!("heightfield size = {size}, cell_size = {cell_size}")));
        }
        let n = (size / cell_size).round() as usize + 1;
        if n > 20_000 {
            return Err(SimError::InvalidConfig(format!("heightfield of {n}×{n} samples is too large")));
        }
        Ok(n)
    }

    /// Height \[m\] and unit upward normal at world `(x, y)`.
    pub fn height_and_normal(&self, x: f64, y: f64) -> (f64, [f64; 3]) {
        let max_u = (self.num_x - 1) as f64;
        let max_v = (self.num_y - 1) as f64;
        let u = ((x - self.origin[0]) / self.cell_size).clamp(0.0, max_u);
        let v = ((y - self.origin[1]) / self.cell_size).clamp(0.0, max_v);
        let i = (u.floor() as usize).min(self.num_x - 2);
        let j = (v.floor() as usize).min(self.num_y - 2);
        let fu = u - i as f64;
        let fv = v - j as f64;
        let h00 = self.heights[j * self.num_x + i];
        let h10 = self.heights[j * self.num_x + i + 1];
        let h01 = self.heights[(j + 1) * self.num_x + i];
        let h11 = self.heights[(j + 1) * self.num_x + i + 1];
        let h = h00 * (1.0 - fu) * (1.0 - fv) + h10 * fu * (1.0 - fv) + h01 * (1.0 - fu) * fv + h11 * fu * fv;
        let dh_du = (h10 - h00) * (1.0 - fv) + (h11 - h01) * fv;
        let dh_dv = (h01 - h00) * (1.0 - fu) + (h11 - h10) * fu;
        let (gx, gy) = (dh_du / self.cell_size, dh_dv / self.cell_size);
        let norm = (gx * gx + gy * gy + 1.0).sqrt();
        (h, [-gx / norm, -gy / norm, 1.0 / norm])
    }
}

impl Terrain {
    /// Height \[m\] and unit upward normal of the ground at world `(x, y)`.
    #[inline]
    pub fn height_and_normal(&self, x: f64, y: f64) -> (f64, [f64; 3]) {
        match self {
            Terrain::Plane => (0.0, [0.0, 0.0, 1.0]),
            Terrain::Heightfield(field) => field.height_and_normal(x, y),
        }
    }

    /// Height \[m\] of the ground at world `(x, y)`.
    #[inline]
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.height_and_normal(x, y).0
    }

    /// Checks a heightfield's dimensions and values.
    pub fn validate(&self) -> Result<(), SimError> {
        match self {
            Terrain::Plane => Ok(()),
            Terrain::Heightfield(f) => {
                if f.num_x < 2 || f.num_y < 2 || f.heights.len() != f.num_x * f.num_y {
                    return Err(SimError::InvalidConfig(format!(
                        "heightfield: {}×{} samples need {} heights, got {}",
                        f.num_x,
                        f.num_y,
                        f.num_x * f.num_y,
                        f.heights.len()
                    )));
                }
                if !(f.cell_size.is_finite() && f.cell_size > 0.0 && f.origin.iter().all(|x| x.is_finite())) {
                    return Err(SimError::InvalidConfig(format!("heightfield cell_size = {}, origin = {:?}", f.cell_size, f.origin)));
                }
                if let Some(k) = f.heights.iter().position(|h| !h.is_finite()) {
                    return Err(SimError::InvalidConfig(format!("heightfield height {k} = {}", f.heights[k])));
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_height_and_normal_of_a_ramp() {
        // h = 0.1·x on a 2 m square: normal ∝ (−0.1, 0, 1).
        let mut field = Heightfield::stairs(2.0, 0.1, -10.0, 1.0, 0.0).unwrap();
        for j in 0..field.num_y {
            for i in 0..field.num_x {
                field.heights[j * field.num_x + i] = 0.1 * (field.origin[0] + i as f64 * field.cell_size);
            }
        }
        let (h, n) = field.height_and_normal(0.33, -0.2);
        assert!((h - 0.033).abs() < 1e-12);
        let expected = [-0.1 / 1.01f64.sqrt(), 0.0, 1.0 / 1.01f64.sqrt()];
        for k in 0..3 {
            assert!((n[k] - expected[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn stairs_heights() {
        let field = Heightfield::stairs(4.0, 0.02, 0.5, 0.3, 0.05).unwrap();
        assert_eq!(field.height_and_normal(0.0, 0.0).0, 0.0);
        assert!((field.height_and_normal(0.65, 0.0).0 - 0.05).abs() < 1e-12);
        assert!((field.height_and_normal(0.95, 1.0).0 - 0.10).abs() < 1e-12);
    }

    #[test]
    fn bad_heightfield_is_an_error() {
        let mut field = Heightfield::rough(1.0, 0.1, 0.05, 3).unwrap();
        field.heights.pop();
        assert!(Terrain::Heightfield(field).validate().is_err());
        assert!(Heightfield::rough(1.0, 0.0, 0.05, 3).is_err());
    }
}
