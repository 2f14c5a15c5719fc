//! The `terrain` section of the training configuration: which ground the simulator builds.
//!
//! The paper's released task configs train on a flat plane (`terrain_type = "plane"`); they also carry, inactive,
//! IsaacLab's rough-terrain generator as the authors forked it (pyramid stairs and inverted stairs with 0.05–0.08 m
//! steps, random boxes 0.02–0.05 m, random rough ground 0.02–0.07 m, pyramid slopes 0–0.4, in the proportions
//! 0.2 / 0.2 / 0.2 / 0.2 / 0.1 / 0.1) and a "cobblestone road" (flat tiles and random rough tiles of 0.02–0.05 m,
//! half and half). This section selects one of them; the parameters keep the generator's names.
//!
//! Differences from the released generator, by design (the simulator has one ground shared by all robots, each
//! robot alone in its world and spawned at `(0, 0)`):
//! - instead of a grid of 8 m tiles with one robot per tile origin, one square field of side `size` centred on the
//!   spawn point; the mixed and cobblestone kinds cut it into `num_sectors` angular sectors about the spawn point
//!   (a robot meets the sub-terrain of the direction it walks), each with its own random draws — neighbouring
//!   sectors need not meet at the same height;
//! - a range is drawn from once per sector (IsaacLab: once per tile, set by the tile's random difficulty), except
//!   the stairs' rise, drawn per step; stairs and slopes continue to the edge of the field (IsaacLab: to the tile's
//!   border);
//! - random rough heights take the levels `low + k·step ≤ high` (IsaacLab's `arange(low, high + step, step)` can
//!   exceed `high` by up to one step) and are interpolated bilinearly between samples (IsaacLab: a spline on a
//!   downsampled grid, the same grid at the default scale); box edges are ramps one sample wide.

use humanoid_sim::{Heightfield, Pattern, Terrain};
use serde::{Deserialize, Serialize};

/// Which ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", try_from = "String")]
pub enum TerrainKind {
    /// The flat plane `z = 0` (the released configs' choice, the default).
    Plane,
    /// Random rough ground (`random_rough`).
    Rough,
    /// Pyramid stairs around the spawn platform (`stairs`).
    Stairs,
    /// Random boxes (`boxes`).
    Boxes,
    /// Pyramid slope (`slopes`).
    Slopes,
    /// The released "cobblestone road": flat and random rough sectors (`cobblestone`).
    Cobblestone,
    /// The released rough-terrain mix: stairs, inverted stairs, boxes, rough, slopes, inverted slopes (`mixed`).
    Mixed,
}

impl TryFrom<String> for TerrainKind {
    type Error = String;
    fn try_from(name: String) -> Result<Self, String> {
        Ok(match name.as_str() {
            "plane" => TerrainKind::Plane,
            "rough" => TerrainKind::Rough,
            "stairs" => TerrainKind::Stairs,
            "boxes" => TerrainKind::Boxes,
            "slopes" => TerrainKind::Slopes,
            "cobblestone" => TerrainKind::Cobblestone,
            "mixed" => TerrainKind::Mixed,
            _ => {
                return Err(format!(
                    "terrain.kind: unknown kind \"{name}\" (plane, rough, stairs, boxes, slopes, cobblestone, mixed)"
                ))
            }
        })
    }
}

/// The section's parse error with the name of the part that failed (serde's messages name the field or value,
/// not where it sits): `terrain.<section>: …` when one sub-section does not parse on its own.
pub fn locate_parse_error(section: &serde_json::Value, error: String) -> String {
    fn fails<T: serde::de::DeserializeOwned>(v: Option<&serde_json::Value>) -> Option<String> {
        v.and_then(|v| serde_json::from_value::<T>(v.clone()).err()).map(|e| e.to_string())
    }
    let sub = |k: &str| section.get(k);
    let failed = [
        ("random_rough", fails::<RandomRoughConfig>(sub("random_rough"))),
        ("stairs", fails::<StairsConfig>(sub("stairs"))),
        ("boxes", fails::<BoxesConfig>(sub("boxes"))),
        ("slopes", fails::<SlopesConfig>(sub("slopes"))),
        ("cobblestone", fails::<CobblestoneConfig>(sub("cobblestone"))),
        ("mixed", fails::<MixedConfig>(sub("mixed"))),
    ];
    match failed.into_iter().find_map(|(k, e)| e.map(|e| (k, e))) {
        Some((k, e)) => format!("terrain.{k}: {e}"),
        None if error.starts_with("terrain.") => error,
        None => format!("terrain: {error}"),
    }
}

/// Random rough ground (IsaacLab `HfRandomUniformTerrainCfg`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomRoughConfig {
    /// Height range [m] (0.02, 0.07).
    pub noise_range: [f64; 2],
    /// Height quantum [m] (0.02).
    pub noise_step: f64,
}

impl Default for RandomRoughConfig {
    fn default() -> Self {
        RandomRoughConfig { noise_range: [0.02, 0.07], noise_step: 0.02 }
    }
}

/// Pyramid stairs (IsaacLab `MeshPyramidStairsTerrainCfg`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StairsConfig {
    /// Rise of a step [m] (0.05, 0.08), drawn per step.
    pub step_height_range: [f64; 2],
    /// Depth of a step [m] (0.3).
    pub step_width: f64,
    /// Side of the flat platform around the spawn point [m] (3.0).
    pub platform_width: f64,
    /// Steps go up away from the platform (a pit, `pyramid_stairs_inv`) instead of down (false).
    pub inverted: bool,
}

impl Default for StairsConfig {
    fn default() -> Self {
        StairsConfig { step_height_range: [0.05, 0.08], step_width: 0.3, platform_width: 3.0, inverted: false }
    }
}

/// Random boxes (IsaacLab `MeshRandomGridTerrainCfg`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BoxesConfig {
    /// Side of a box [m] (0.45).
    pub grid_width: f64,
    /// Range of the boxes' height bound h [m] (0.02, 0.05); each box at U(−h, h).
    pub grid_height_range: [f64; 2],
    /// Side of the flat platform around the spawn point [m] (2.0).
    pub platform_width: f64,
}

impl Default for BoxesConfig {
    fn default() -> Self {
        BoxesConfig { grid_width: 0.45, grid_height_range: [0.02, 0.05], platform_width: 2.0 }
    }
}

/// Pyramid slope (IsaacLab `HfPyramidSlopedTerrainCfg`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlopesConfig {
    /// Gradient range (0.0, 0.4).
    pub slope_range: [f64; 2],
    /// Side of the flat platform around the spawn point [m] (2.0).
    pub platform_width: f64,
    /// The ground rises away from the platform (`hf_pyramid_slope_inv`) instead of falling (false).
    pub inverted: bool,
}

impl Default for SlopesConfig {
    fn default() -> Self {
        SlopesConfig { slope_range: [0.0, 0.4], platform_width: 2.0, inverted: false }
    }
}

/// The released "cobblestone road" (`COBBLESTONE_ROAD_CFG`): flat and random rough sectors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CobblestoneConfig {
    /// Height range of the rough sectors [m] (0.02, 0.05).
    pub noise_range: [f64; 2],
    /// Height quantum [m] (0.02).
    pub noise_step: f64,
    /// Share of flat sectors (0.5: the released proportions 0.2 flat, 0.2 rough).
    pub flat_proportion: f64,
}

impl Default for CobblestoneConfig {
    fn default() -> Self {
        CobblestoneConfig { noise_range: [0.02, 0.05], noise_step: 0.02, flat_proportion: 0.5 }
    }
}

/// Proportions of the mixed kind's sub-terrains (the released `ROUGH_TERRAINS_CFG`); normalised by their sum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MixedConfig {
    /// Pyramid stairs, down from the platform (0.2).
    pub pyramid_stairs: f64,
    /// Inverted pyramid stairs, up from the platform (0.2).
    pub pyramid_stairs_inv: f64,
    /// Random boxes (0.2).
    pub boxes: f64,
    /// Random rough ground (0.2).
    pub random_rough: f64,
    /// Pyramid slope, down from the platform (0.1).
    pub hf_pyramid_slope: f64,
    /// Inverted pyramid slope, up from the platform (0.1).
    pub hf_pyramid_slope_inv: f64,
}

impl Default for MixedConfig {
    fn default() -> Self {
        MixedConfig {
            pyramid_stairs: 0.2,
            pyramid_stairs_inv: 0.2,
            boxes: 0.2,
            random_rough: 0.2,
            hf_pyramid_slope: 0.1,
            hf_pyramid_slope_inv: 0.1,
        }
    }
}

/// The `terrain` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TerrainConfig {
    /// Which ground (plane).
    pub kind: TerrainKind,
    /// Side of the square heightfield centred on the spawn point [m] (20: a robot at 2 m/s stays on it for a 5 s
    /// episode); beyond its edge the edge heights continue.
    pub size: f64,
    /// Sample spacing [m] (0.1, IsaacLab's `horizontal_scale`).
    pub horizontal_scale: f64,
    /// Seed of the terrain's random draws (0; the same ground for every run seed).
    pub seed: u64,
    /// Angular sectors of the mixed and cobblestone kinds (20, the released generator's tile columns).
    pub num_sectors: usize,
    /// Random rough ground (`kind = rough`, and the mixed kind's rough sectors).
    pub random_rough: RandomRoughConfig,
    /// Stairs (`kind = stairs`; the mixed kind uses them both ways).
    pub stairs: StairsConfig,
    /// Boxes (`kind = boxes`, and the mixed kind's).
    pub boxes: BoxesConfig,
    /// Slopes (`kind = slopes`; the mixed kind uses them both ways).
    pub slopes: SlopesConfig,
    /// Cobblestone road (`kind = cobblestone`).
    pub cobblestone: CobblestoneConfig,
    /// Proportions of the mixed kind.
    pub mixed: MixedConfig,
}

impl Default for TerrainConfig {
    fn default() -> Self {
        TerrainConfig {
            kind: TerrainKind::Plane,
            size: 20.0,
            horizontal_scale: 0.1,
            seed: 0,
            num_sectors: 20,
            random_rough: RandomRoughConfig::default(),
            stairs: StairsConfig::default(),
            boxes: BoxesConfig::default(),
            slopes: SlopesConfig::default(),
            cobblestone: CobblestoneConfig::default(),
            mixed: MixedConfig::default(),
        }
    }
}

/// `counts[i]` sectors of kind `i` spread evenly around the circle (kind order within ties).
fn interleave(counts: &[usize]) -> Vec<usize> {
    let mut slots: Vec<(f64, usize)> = counts
        .iter()
        .enumerate()
        .flat_map(|(kind, &c)| (0..c).map(move |k| ((k as f64 + 0.5) / c as f64, kind)))
        .collect();
    slots.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    slots.into_iter().map(|(_, kind)| kind).collect()
}

/// Sector counts proportional to `weights` summing to `total` (largest remainders).
fn apportion(weights: &[f64], total: usize) -> Vec<usize> {
    let sum: f64 = weights.iter().sum();
    let exact: Vec<f64> = weights.iter().map(|w| w / sum * total as f64).collect();
    let mut counts: Vec<usize> = exact.iter().map(|x| x.floor() as usize).collect();
    let mut order: Vec<usize> = (0..weights.len()).collect();
    order.sort_by(|&a, &b| (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor())).then(a.cmp(&b)));
    let mut left = total - counts.iter().sum::<usize>();
    for &i in order.iter().cycle().take(weights.len() * 2) {
        if left == 0 {
            break;
        }
        if weights[i] > 0.0 {
            counts[i] += 1;
            left -= 1;
        }
    }
    counts
}

impl TerrainConfig {
    fn rough(&self) -> Pattern {
        Pattern::RandomUniform { noise_range: self.random_rough.noise_range, noise_step: self.random_rough.noise_step }
    }
    fn stairs(&self, inverted: bool) -> Pattern {
        let s = &self.stairs;
        Pattern::PyramidStairs {
            step_height_range: s.step_height_range,
            step_width: s.step_width,
            platform_width: s.platform_width,
            inverted,
        }
    }
    fn boxes(&self) -> Pattern {
        let b = &self.boxes;
        Pattern::RandomGrid {
            grid_width: b.grid_width,
            grid_height_range: b.grid_height_range,
            platform_width: b.platform_width,
        }
    }
    fn slopes(&self, inverted: bool) -> Pattern {
        let s = &self.slopes;
        Pattern::PyramidSlope { slope_range: s.slope_range, platform_width: s.platform_width, inverted }
    }
    fn cobblestone_rough(&self) -> Pattern {
        Pattern::RandomUniform { noise_range: self.cobblestone.noise_range, noise_step: self.cobblestone.noise_step }
    }

    /// Checks every value (of every section, whichever kind is selected); the error names the key (e.g.
    /// `terrain.stairs.step_width`).
    pub fn validate(&self) -> Result<(), String> {
        let bad = |key: &str, why: String| Err(format!("terrain.{key}: {why}"));
        if !(self.size.is_finite() && self.size > 0.0 && self.size <= 1000.0) {
            return bad("size", format!("{} (must be in (0, 1000] m)", self.size));
        }
        if !(self.horizontal_scale.is_finite() && self.horizontal_scale > 0.0 && self.horizontal_scale <= self.size) {
            return bad("horizontal_scale", format!("{} (must be in (0, size] m)", self.horizontal_scale));
        }
        if (self.size / self.horizontal_scale).round() > 10_000.0 {
            return bad(
                "horizontal_scale",
                format!("{} gives more than 10 000 samples along the side of {} m", self.horizontal_scale, self.size),
            );
        }
        if !(1..=360).contains(&self.num_sectors) {
            return bad("num_sectors", format!("{} (must be in 1..=360)", self.num_sectors));
        }
        let check = |section: &str, p: Pattern| {
            p.validate().map_err(|e| {
                let text = e.to_string();
                let detail = text.strip_prefix("invalid simulator configuration: ").unwrap_or(&text).to_string();
                format!("terrain.{section}.{detail}")
            })
        };
        check("random_rough", self.rough())?;
        check("stairs", self.stairs(self.stairs.inverted))?;
        check("boxes", self.boxes())?;
        check("slopes", self.slopes(self.slopes.inverted))?;
        check("cobblestone", self.cobblestone_rough())?;
        let f = self.cobblestone.flat_proportion;
        if !(0.0..=1.0).contains(&f) {
            return bad("cobblestone.flat_proportion", format!("{f} (must be in [0, 1])"));
        }
        let m = &self.mixed;
        let named = [
            ("pyramid_stairs", m.pyramid_stairs),
            ("pyramid_stairs_inv", m.pyramid_stairs_inv),
            ("boxes", m.boxes),
            ("random_rough", m.random_rough),
            ("hf_pyramid_slope", m.hf_pyramid_slope),
            ("hf_pyramid_slope_inv", m.hf_pyramid_slope_inv),
        ];
        if let Some((name, w)) = named.iter().find(|(_, w)| !(w.is_finite() && *w >= 0.0)) {
            return bad(&format!("mixed.{name}"), format!("{w} (must be ≥ 0)"));
        }
        if named.iter().map(|(_, w)| w).sum::<f64>() <= 0.0 {
            return bad("mixed", "the proportions sum to 0".into());
        }
        Ok(())
    }

    /// The patterns of the sectors (one for the single kinds).
    fn patterns(&self) -> Vec<Pattern> {
        match self.kind {
            TerrainKind::Plane => vec![Pattern::Flat],
            TerrainKind::Rough => vec![self.rough()],
            TerrainKind::Stairs => vec![self.stairs(self.stairs.inverted)],
            TerrainKind::Boxes => vec![self.boxes()],
            TerrainKind::Slopes => vec![self.slopes(self.slopes.inverted)],
            TerrainKind::Cobblestone => {
                let f = self.cobblestone.flat_proportion;
                let kinds = [Pattern::Flat, self.cobblestone_rough()];
                interleave(&apportion(&[f, 1.0 - f], self.num_sectors)).into_iter().map(|k| kinds[k].clone()).collect()
            }
            TerrainKind::Mixed => {
                let m = &self.mixed;
                let kinds = [
                    self.stairs(false),
                    self.stairs(true),
                    self.boxes(),
                    self.rough(),
                    self.slopes(false),
                    self.slopes(true),
                ];
                let weights = [
                    m.pyramid_stairs,
                    m.pyramid_stairs_inv,
                    m.boxes,
                    m.random_rough,
                    m.hf_pyramid_slope,
                    m.hf_pyramid_slope_inv,
                ];
                interleave(&apportion(&weights, self.num_sectors)).into_iter().map(|k| kinds[k].clone()).collect()
            }
        }
    }

    /// The simulator's [`Terrain`] for this section (validated first).
    pub fn build(&self) -> Result<Terrain, String> {
        self.validate()?;
        if self.kind == TerrainKind::Plane {
            return Ok(Terrain::Plane);
        }
        let field = Heightfield::sectors(self.size, self.horizontal_scale, &self.patterns(), self.seed)
            .map_err(|e| format!("terrain: {e}"))?;
        Ok(Terrain::Heightfield(field))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apportion_and_interleave() {
        assert_eq!(apportion(&[0.2, 0.2, 0.2, 0.2, 0.1, 0.1], 20), [4, 4, 4, 4, 2, 2]);
        assert_eq!(apportion(&[0.5, 0.5], 5).iter().sum::<usize>(), 5);
        assert_eq!(apportion(&[1.0, 0.0], 3), [3, 0]);
        assert_eq!(interleave(&[2, 2]), [0, 1, 0, 1]);
    }

    #[test]
    fn plane_is_the_default_and_each_kind_builds() {
        let c = TerrainConfig::default();
        assert_eq!(c.build().unwrap(), Terrain::Plane);
        for kind in [
            TerrainKind::Rough,
            TerrainKind::Stairs,
            TerrainKind::Boxes,
            TerrainKind::Slopes,
            TerrainKind::Cobblestone,
            TerrainKind::Mixed,
        ] {
            let c = TerrainConfig { kind, size: 6.0, ..TerrainConfig::default() };
            let Terrain::Heightfield(f) = c.build().unwrap() else { panic!("{kind:?}: not a heightfield") };
            assert_eq!(f.num_x, 61);
            assert!(f.heights.iter().any(|&h| h != 0.0), "{kind:?} is flat");
        }
    }

    #[test]
    fn mixed_has_every_sub_terrain() {
        let c = TerrainConfig { kind: TerrainKind::Mixed, ..TerrainConfig::default() };
        let p = c.patterns();
        assert_eq!(p.len(), 20);
        let count = |f: &dyn Fn(&Pattern) -> bool| p.iter().filter(|x| f(x)).count();
        assert_eq!(count(&|x| matches!(x, Pattern::PyramidStairs { inverted: false, .. })), 4);
        assert_eq!(count(&|x| matches!(x, Pattern::PyramidStairs { inverted: true, .. })), 4);
        assert_eq!(count(&|x| matches!(x, Pattern::RandomGrid { .. })), 4);
        assert_eq!(count(&|x| matches!(x, Pattern::RandomUniform { .. })), 4);
        assert_eq!(count(&|x| matches!(x, Pattern::PyramidSlope { inverted: false, .. })), 2);
        assert_eq!(count(&|x| matches!(x, Pattern::PyramidSlope { inverted: true, .. })), 2);
        let c = TerrainConfig { kind: TerrainKind::Cobblestone, ..TerrainConfig::default() };
        let p = c.patterns();
        assert_eq!(p.iter().filter(|x| **x == Pattern::Flat).count(), 10);
        assert_ne!(p[0], p[1], "flat and rough alternate");
    }

    #[test]
    fn bad_values_name_their_key() {
        let mut c = TerrainConfig { kind: TerrainKind::Stairs, ..TerrainConfig::default() };
        c.stairs.step_width = -1.0;
        let e = c.build().unwrap_err();
        assert!(e.contains("terrain.stairs.step_width"), "{e}");
        let mut c = TerrainConfig { kind: TerrainKind::Rough, ..TerrainConfig::default() };
        c.random_rough.noise_range = [0.07, 0.02];
        assert!(c.validate().unwrap_err().contains("terrain.random_rough.noise_range"));
        let c = TerrainConfig { kind: TerrainKind::Rough, horizontal_scale: 0.0, ..TerrainConfig::default() };
        assert!(c.validate().unwrap_err().contains("terrain.horizontal_scale"));
        let mut c = TerrainConfig { kind: TerrainKind::Mixed, ..TerrainConfig::default() };
        c.mixed.boxes = -0.1;
        assert!(c.validate().unwrap_err().contains("terrain.mixed.boxes"));
        let mut c = TerrainConfig { kind: TerrainKind::Cobblestone, ..TerrainConfig::default() };
        c.cobblestone.flat_proportion = 1.5;
        assert!(c.validate().unwrap_err().contains("terrain.cobblestone.flat_proportion"));
        // checked whichever kind is selected
        let mut c = TerrainConfig::default();
        c.boxes.grid_width = 0.0;
        assert!(c.validate().unwrap_err().contains("terrain.boxes.grid_width"));
    }
}
