//! The ground: a flat plane `z = 0` (default) or a heightfield (rough ground, stairs).

use crate::error::SimError;
use deterministic_rng::Rng;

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
        let mut rng = Rng::direct_stream(seed, u64::MAX);
        let heights = (0..n * n).map(|_| rng.uniform_range_f64(0.0, amplitude)).collect();
        Ok(Heightfield { origin: [-size / 2.0, -size / 2.0], cell_size, num_x: n, num_y: n, heights })
    }

    /// Stairs going up along +x: flat (height 0) for `x < start_x`, then a step of `step_height` \[m\] every
    /// `step_depth` \[m\]. A square of side `size` centred on the origin, samples every `cell_size` \[m\] (the edges of
    /// the steps are ramps one cell wide, from the bilinear interpolation).
    pub fn stairs(
        size: f64,
        cell_size: f64,
        start_x: f64,
        step_depth: f64,
        step_height: f64,
    ) -> Result<Self, SimError> {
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

/// Half-width \[m\] of the square around the spawn point whose highest ground sets the spawn height (see
/// [`Terrain::spawn_height`]): the robot's feet stand within ±0.15 m of the base in the default pose; 0.3 m leaves
/// margin for the random yaw.
pub const SPAWN_FOOTPRINT_HALF_WIDTH: f64 = 0.3;

/// A procedural ground pattern on a square centred on the spawn point `(0, 0)`, after the sub-terrains of
/// IsaacLab's terrain generator that the paper's released code configures (docs/paper.md §4.2). Distances from the spawn
/// point are Chebyshev distances `d = max(|x|, |y|)` (square rings, as the generator's pyramids). Where a pattern
/// takes a range, one value is drawn from it per pattern instance (IsaacLab: per tile, by its difficulty).
#[derive(Debug, Clone, PartialEq)]
pub enum Pattern {
    /// Height 0.
    Flat,
    /// Random rough ground (`HfRandomUniformTerrainCfg`): every sample's height drawn uniformly from the levels
    /// `noise_range[0] + k·noise_step ≤ noise_range[1]`, bilinear in between.
    RandomUniform {
        /// Lowest and highest height \[m\].
        noise_range: [f64; 2],
        /// Height quantum \[m\] (> 0).
        noise_step: f64,
    },
    /// Pyramid stairs (`MeshPyramidStairsTerrainCfg`): a flat platform of side `platform_width` around the spawn
    /// point, then rings of depth `step_width`, each a step down (up when `inverted`: a pit) of a rise drawn from
    /// `step_height_range` per ring, to the edge of the field.
    PyramidStairs {
        /// Rise range per step \[m\].
        step_height_range: [f64; 2],
        /// Depth of a step \[m\] (> 0).
        step_width: f64,
        /// Side of the central platform \[m\].
        platform_width: f64,
        /// Steps up away from the platform (a pit) instead of down.
        inverted: bool,
    },
    /// Random boxes (`MeshRandomGridTerrainCfg`): square cells of side `grid_width`, each at a height uniform in
    /// `±h`, `h` drawn from `grid_height_range`; a flat platform of side `platform_width` around the spawn point.
    RandomGrid {
        /// Side of a box \[m\] (> 0).
        grid_width: f64,
        /// Range of the height bound `h` \[m\].
        grid_height_range: [f64; 2],
        /// Side of the central platform \[m\].
        platform_width: f64,
    },
    /// Pyramid slope (`HfPyramidSlopedTerrainCfg`): a flat platform of side `platform_width`, then the ground falls
    /// (rises when `inverted`) with gradient `s` drawn from `slope_range`.
    PyramidSlope {
        /// Gradient range (height per horizontal metre).
        slope_range: [f64; 2],
        /// Side of the central platform \[m\].
        platform_width: f64,
        /// Rises away from the platform instead of falling.
        inverted: bool,
    },
}

/// A pattern with its random values drawn.
enum Drawn {
    Flat,
    Levels { levels: Vec<f64>, rng: Rng },
    Stairs { rises: Vec<f64>, step_width: f64, half_platform: f64, sign: f64 },
    Boxes { heights: Vec<f64>, cells: usize, grid_width: f64, half_size: f64, half_platform: f64 },
    Slope { slope: f64, half_platform: f64 },
}

fn check_range(what: &str, r: [f64; 2], nonneg: bool) -> Result<(), SimError> {
    if r[0].is_finite() && r[1].is_finite() && r[0] <= r[1] && (!nonneg || r[0] >= 0.0) {
        Ok(())
    } else {
        Err(SimError::InvalidConfig(format!(
            "{what} = {r:?} (finite, low ≤ high{})",
            if nonneg { ", low ≥ 0" } else { "" }
        )))
    }
}

fn check_positive(what: &str, x: f64) -> Result<(), SimError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidConfig(format!("{what} = {x} (must be > 0)")))
    }
}

fn check_nonneg(what: &str, x: f64) -> Result<(), SimError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidConfig(format!("{what} = {x} (must be ≥ 0)")))
    }
}

impl Pattern {
    /// Checks the parameters; the error names the bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        match self {
            Pattern::Flat => Ok(()),
            Pattern::RandomUniform { noise_range, noise_step } => {
                check_range("noise_range", *noise_range, false)?;
                check_positive("noise_step", *noise_step)
            }
            Pattern::PyramidStairs { step_height_range, step_width, platform_width, .. } => {
                check_range("step_height_range", *step_height_range, true)?;
                check_positive("step_width", *step_width)?;
                check_nonneg("platform_width", *platform_width)
            }
            Pattern::RandomGrid { grid_width, grid_height_range, platform_width } => {
                check_positive("grid_width", *grid_width)?;
                check_range("grid_height_range", *grid_height_range, true)?;
                check_nonneg("platform_width", *platform_width)
            }
            Pattern::PyramidSlope { slope_range, platform_width, .. } => {
                check_range("slope_range", *slope_range, true)?;
                check_nonneg("platform_width", *platform_width)
            }
        }
    }

    fn draw(&self, size: f64, rng: &mut Rng) -> Drawn {
        let half_size = 0.5 * size;
        match *self {
            Pattern::Flat => Drawn::Flat,
            Pattern::RandomUniform { noise_range: [lo, hi], noise_step } => {
                let count = ((hi - lo) / noise_step + 1e-9).floor() as usize + 1;
                let levels = (0..count.min(1_000_000)).map(|k| lo + k as f64 * noise_step).collect();
                Drawn::Levels { levels, rng: Rng::direct_stream(rng.next_u64(), 0) }
            }
            Pattern::PyramidStairs { step_height_range: [lo, hi], step_width, platform_width, inverted } => {
                let rings = ((half_size / step_width).ceil() as usize + 2).min(1_000_000);
                let rises = (0..rings).map(|_| rng.uniform_range_f64(lo, hi)).collect();
                Drawn::Stairs {
                    rises,
                    step_width,
                    half_platform: 0.5 * platform_width,
                    sign: if inverted { 1.0 } else { -1.0 },
                }
            }
            Pattern::RandomGrid { grid_width, grid_height_range: [lo, hi], platform_width } => {
                let h = rng.uniform_range_f64(lo, hi);
                let cells = ((size / grid_width).ceil() as usize + 2).min(20_000);
                let heights = (0..cells * cells).map(|_| rng.uniform_range_f64(-h, h)).collect();
                Drawn::Boxes { heights, cells, grid_width, half_size, half_platform: 0.5 * platform_width }
            }
            Pattern::PyramidSlope { slope_range: [lo, hi], platform_width, inverted } => {
                let s = rng.uniform_range_f64(lo, hi);
                Drawn::Slope { slope: if inverted { s } else { -s }, half_platform: 0.5 * platform_width }
            }
        }
    }
}

impl Drawn {
    fn height(&mut self, x: f64, y: f64) -> f64 {
        let d = x.abs().max(y.abs());
        match self {
            Drawn::Flat => 0.0,
            Drawn::Levels { levels, rng } => {
                levels[((rng.uniform_f64() * levels.len() as f64) as usize).min(levels.len() - 1)]
            }
            Drawn::Stairs { rises, step_width, half_platform, sign } => {
                if d < *half_platform {
                    return 0.0;
                }
                let ring = (((d - *half_platform) / *step_width).floor() as usize + 1).min(rises.len());
                *sign * rises[..ring].iter().sum::<f64>()
            }
            Drawn::Boxes { heights, cells, grid_width, half_size, half_platform } => {
                if d < *half_platform {
                    return 0.0;
                }
                let index = |c: f64| (((c + *half_size) / *grid_width).floor().max(0.0) as usize).min(*cells - 1);
                heights[index(y) * *cells + index(x)]
            }
            Drawn::Slope { slope, half_platform } => *slope * (d - *half_platform).max(0.0),
        }
    }
}

impl Heightfield {
    /// `pattern` on a square of side `size` \[m\] centred on the spawn point, samples every `cell_size` \[m\]; the
    /// random values from `seed`.
    pub fn from_pattern(size: f64, cell_size: f64, pattern: &Pattern, seed: u64) -> Result<Self, SimError> {
        Self::sectors(size, cell_size, std::slice::from_ref(pattern), seed)
    }

    /// Several patterns side by side: the field is cut into `patterns.len()` equal angular sectors about the spawn
    /// point (sector `s` spans the angles `[−π + 2πs/S, −π + 2π(s+1)/S)`), each filled with its pattern and its own
    /// random draws — a robot leaving the spawn point meets the pattern of the direction it walks, as a robot of
    /// IsaacLab's generator meets its tile's. Neighbouring sectors need not meet at the same height.
    pub fn sectors(size: f64, cell_size: f64, patterns: &[Pattern], seed: u64) -> Result<Self, SimError> {
        let n = Self::samples(size, cell_size)?;
        if patterns.is_empty() {
            return Err(SimError::InvalidConfig("terrain: no patterns".into()));
        }
        for p in patterns {
            p.validate()?;
        }
        let mut drawn: Vec<Drawn> =
            patterns.iter().enumerate().map(|(s, p)| p.draw(size, &mut Rng::direct_stream(seed, s as u64))).collect();
        let origin = [-size / 2.0, -size / 2.0];
        let sectors = patterns.len();
        let mut heights = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let (x, y) = (origin[0] + i as f64 * cell_size, origin[1] + j as f64 * cell_size);
                let s = if sectors == 1 {
                    0
                } else {
                    let a = (y.atan2(x) + std::f64::consts::PI) / (2.0 * std::f64::consts::PI);
                    ((a * sectors as f64) as usize).min(sectors - 1)
                };
                heights[j * n + i] = drawn[s].height(x, y);
            }
        }
        Ok(Heightfield { origin, cell_size, num_x: n, num_y: n, heights })
    }

    /// Height \[m\] at world `(x, y)`.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.height_and_normal(x, y).0
    }

    /// The highest ground \[m\] over the square of half-width `half_width` around `(x, y)`: the samples inside and
    /// the interpolated heights at its centre and corners.
    pub fn max_height_within(&self, x: f64, y: f64, half_width: f64) -> f64 {
        let mut h = self.height_and_normal(x, y).0;
        for (dx, dy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            h = h.max(self.height_and_normal(x + dx * half_width, y + dy * half_width).0);
        }
        let index = |c: f64, o: f64, n: usize| ((c - o) / self.cell_size).clamp(0.0, (n - 1) as f64);
        let (i0, i1) = (
            index(x - half_width, self.origin[0], self.num_x).ceil() as usize,
            index(x + half_width, self.origin[0], self.num_x).floor() as usize,
        );
        let (j0, j1) = (
            index(y - half_width, self.origin[1], self.num_y).ceil() as usize,
            index(y + half_width, self.origin[1], self.num_y).floor() as usize,
        );
        for j in j0..=j1.max(j0).min(self.num_y - 1) {
            for i in i0..=i1.max(i0).min(self.num_x - 1) {
                h = h.max(self.heights[j * self.num_x + i]);
            }
        }
        h
    }
}

impl Terrain {
    /// The ground height \[m\] a robot spawned at `(x, y)` stands on: the highest ground within
    /// [`SPAWN_FOOTPRINT_HALF_WIDTH`] of it (0 on the plane), so no foot starts below the surface. IsaacLab's
    /// generator likewise spawns at the highest ground of a square about the tile's origin.
    pub fn spawn_height(&self, x: f64, y: f64) -> f64 {
        match self {
            Terrain::Plane => 0.0,
            Terrain::Heightfield(field) => field.max_height_within(x, y, SPAWN_FOOTPRINT_HALF_WIDTH),
        }
    }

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

    /// The highest point of the ground \[m\] (0 for the plane).
    pub fn highest(&self) -> f64 {
        match self {
            Terrain::Plane => 0.0,
            Terrain::Heightfield(f) => f.heights.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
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
                    return Err(SimError::InvalidConfig(format!(
                        "heightfield cell_size = {}, origin = {:?}",
                        f.cell_size, f.origin
                    )));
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
    fn random_uniform_heights_lie_on_the_levels() {
        let p = Pattern::RandomUniform { noise_range: [0.02, 0.07], noise_step: 0.02 };
        let field = Heightfield::from_pattern(4.0, 0.1, &p, 7).unwrap();
        let mut seen = [false; 3];
        for &h in &field.heights {
            let k = ((h - 0.02) / 0.02).round();
            assert!((h - (0.02 + 0.02 * k)).abs() < 1e-12 && (0.0..=2.0).contains(&k), "{h}");
            seen[k as usize] = true;
        }
        assert!(seen.iter().all(|&s| s), "every level drawn");
        assert_eq!(field, Heightfield::from_pattern(4.0, 0.1, &p, 7).unwrap(), "deterministic for a seed");
        assert!(field.max_height_within(0.0, 0.0, 0.3) >= field.height(0.0, 0.0));
        assert!(
            (Terrain::Heightfield(field).spawn_height(0.0, 0.0) - 0.06).abs() < 1e-12,
            "highest level under the feet"
        );
    }

    #[test]
    fn pyramid_stairs_step_down_from_the_platform() {
        let p = Pattern::PyramidStairs {
            step_height_range: [0.05, 0.05],
            step_width: 0.3,
            platform_width: 3.0,
            inverted: false,
        };
        let field = Heightfield::from_pattern(10.0, 0.05, &p, 1).unwrap();
        assert_eq!(field.height(0.0, 0.0), 0.0);
        assert_eq!(field.height(1.4, -1.4), 0.0);
        assert!((field.height(1.6, 0.3) + 0.05).abs() < 1e-12);
        assert!((field.height(-0.2, -2.2) + 0.15).abs() < 1e-12);
        let pit = Pattern::PyramidStairs {
            step_height_range: [0.05, 0.08],
            step_width: 0.3,
            platform_width: 3.0,
            inverted: true,
        };
        let field = Heightfield::from_pattern(10.0, 0.05, &pit, 1).unwrap();
        let h = field.height(2.2, 0.0);
        assert!((0.15..=0.24).contains(&h), "{h}");
        assert_eq!(Terrain::Heightfield(field).spawn_height(0.0, 0.0), 0.0);
    }

    #[test]
    fn boxes_slopes_and_sectors() {
        let boxes = Pattern::RandomGrid { grid_width: 0.45, grid_height_range: [0.02, 0.05], platform_width: 2.0 };
        let field = Heightfield::from_pattern(8.0, 0.05, &boxes, 3).unwrap();
        assert_eq!(field.height(0.5, 0.5), 0.0);
        assert!(field.heights.iter().all(|h| h.abs() <= 0.05));
        assert!(field.heights.iter().any(|h| h.abs() > 1e-3));
        let slope = Pattern::PyramidSlope { slope_range: [0.2, 0.2], platform_width: 2.0, inverted: false };
        let field = Heightfield::from_pattern(8.0, 0.1, &slope, 3).unwrap();
        assert!((field.height(3.0, 0.0) + 0.4).abs() < 1e-12);
        // two sectors: y < 0 flat (angles −π…0), y > 0 a slope
        let field = Heightfield::sectors(8.0, 0.1, &[Pattern::Flat, slope], 3).unwrap();
        assert_eq!(field.height(0.05, -3.0), 0.0);
        assert!((field.height(0.05, 3.0) + 0.4).abs() < 1e-12);
        assert!(Pattern::RandomUniform { noise_range: [0.05, 0.02], noise_step: 0.02 }
            .validate()
            .unwrap_err()
            .to_string()
            .contains("noise_range"));
        assert!(Pattern::PyramidStairs {
            step_height_range: [0.05, 0.08],
            step_width: 0.0,
            platform_width: 3.0,
            inverted: false
        }
        .validate()
        .unwrap_err()
        .to_string()
        .contains("step_width"));
    }

    #[test]
    fn bad_heightfield_is_an_error() {
        let mut field = Heightfield::rough(1.0, 0.1, 0.05, 3).unwrap();
        field.heights.pop();
        assert!(Terrain::Heightfield(field).validate().is_err());
        assert!(Heightfield::rough(1.0, 0.0, 0.05, 3).is_err());
    }
}
