//! Checkpoint files: one JSON document holding everything a [`crate::runner::Runner`] needs to continue
//! exactly (configs, weights, Adam moments, normaliser statistics, learning rates, random streams, the
//! iteration, episode bookkeeping, the pending observations and the environment's own state). Every `f32`
//! is stored as the 8 hex digits of its bit pattern, so a reload is bitwise exact (decimal JSON floats go
//! through `f64` when parsed into `f32`, which is not guaranteed to round-trip). Files are written
//! atomically: a temporary file in the same folder, flushed and synced, then renamed over the target.
//! A path ending in `.gz` is written gzip-compressed (the same JSON document inside, checksum included; a
//! full checkpoint of 1024 humanoids shrinks about 3×), and every read recognises a gzip stream by its magic
//! bytes whatever the file is called.

use std::fs;
use std::io::{Read, Write};
use std::path::Path;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::adam::Adam;
use crate::backend::ActorCriticState;
use crate::config::PpoConfig;
use crate::error::Error;
use crate::normalizer::EmpiricalNormalizer;
use crate::ppo::PpoState;

/// Format identifier written into every checkpoint. Version 2 files start with a CRC-32 of the rest of
/// the file (see [`Checkpoint::write`]), verified on every read.
pub const FORMAT: &str = "multi-agent-ppo checkpoint v2";

/// Checkpoints written before the checksum (e.g. the committed `trainer/results/*/model_*.json`): read
/// as before, unverified.
pub const FORMAT_V1: &str = "multi-agent-ppo checkpoint v1";

/// How a version 2 file starts: this, 8 hex digits of the CRC-32 (IEEE) of every byte after the header,
/// then `",` (the header is the first member of the JSON object, so the file stays one JSON document).
const CHECKSUM_PREFIX: &[u8] = b"{\"checksum\":\"crc32:";
const CHECKSUM_HEADER_LEN: usize = CHECKSUM_PREFIX.len() + 8 + 2;

/// The first two bytes of every gzip stream (RFC 1952); a JSON checkpoint starts with `{`.
const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// A `Vec<f32>` serialised as a hex string of its little-endian bit patterns (8 digits per value).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ExactF32s(pub Vec<f32>);

impl Serialize for ExactF32s {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut out = String::with_capacity(self.0.len() * 8);
        for v in &self.0 {
            out.push_str(&format!("{:08x}", v.to_bits()));
        }
        s.serialize_str(&out)
    }
}

impl<'de> Deserialize<'de> for ExactF32s {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        decode_hex_words(&text)
            .map(|w| ExactF32s(w.into_iter().map(f32::from_bits).collect()))
            .map_err(serde::de::Error::custom)
    }
}

fn decode_hex_words(text: &str) -> Result<Vec<u32>, String> {
    if !text.len().is_multiple_of(8) || !text.is_ascii() {
        return Err("hex float string length is not a multiple of 8".into());
    }
    (0..text.len() / 8)
        .map(|i| u32::from_str_radix(&text[i * 8..i * 8 + 8], 16).map_err(|e| format!("bad hex float: {e}")))
        .collect()
}

/// Bytes serialised as a hex string.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct HexBytes(pub Vec<u8>);

impl Serialize for HexBytes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut out = String::with_capacity(self.0.len() * 2);
        for b in &self.0 {
            out.push_str(&format!("{b:02x}"));
        }
        s.serialize_str(&out)
    }
}

impl<'de> Deserialize<'de> for HexBytes {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        if !text.len().is_multiple_of(2) || !text.is_ascii() {
            return Err(serde::de::Error::custom("hex byte string of odd length"));
        }
        (0..text.len() / 2)
            .map(|i| u8::from_str_radix(&text[2 * i..2 * i + 2], 16).map_err(serde::de::Error::custom))
            .collect::<Result<Vec<u8>, _>>()
            .map(HexBytes)
    }
}

/// A normaliser with exact floats.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NormalizerRecord {
    pub mean: ExactF32s,
    pub var: ExactF32s,
    pub std: ExactF32s,
    pub count: u64,
    pub eps_bits: u32,
    pub until: Option<u64>,
    pub enabled: bool,
}

impl From<&EmpiricalNormalizer> for NormalizerRecord {
    fn from(n: &EmpiricalNormalizer) -> Self {
        Self {
            mean: ExactF32s(n.mean.clone()),
            var: ExactF32s(n.var.clone()),
            std: ExactF32s(n.std.clone()),
            count: n.count,
            eps_bits: n.eps.to_bits(),
            until: n.until,
            enabled: n.enabled,
        }
    }
}

impl From<&NormalizerRecord> for EmpiricalNormalizer {
    fn from(r: &NormalizerRecord) -> Self {
        Self {
            mean: r.mean.0.clone(),
            var: r.var.0.clone(),
            std: r.std.0.clone(),
            count: r.count,
            eps: f32::from_bits(r.eps_bits),
            until: r.until,
            enabled: r.enabled,
        }
    }
}

/// One agent's model with exact floats.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelRecord {
    pub actor_sizes: Vec<usize>,
    pub critic_sizes: Vec<usize>,
    pub actor_params: ExactF32s,
    pub critic_params: ExactF32s,
    pub action_std: ExactF32s,
    pub actor_normalizer: NormalizerRecord,
    pub critic_normalizer: NormalizerRecord,
    pub adam_step: u64,
    pub adam_exp_avg: Vec<ExactF32s>,
    pub adam_exp_avg_sq: Vec<ExactF32s>,
}

impl From<&ActorCriticState> for ModelRecord {
    fn from(s: &ActorCriticState) -> Self {
        Self {
            actor_sizes: s.actor_sizes.clone(),
            critic_sizes: s.critic_sizes.clone(),
            actor_params: ExactF32s(s.actor_params.clone()),
            critic_params: ExactF32s(s.critic_params.clone()),
            action_std: ExactF32s(s.action_std.clone()),
            actor_normalizer: (&s.actor_normalizer).into(),
            critic_normalizer: (&s.critic_normalizer).into(),
            adam_step: s.adam.step,
            adam_exp_avg: s.adam.exp_avg.iter().map(|v| ExactF32s(v.clone())).collect(),
            adam_exp_avg_sq: s.adam.exp_avg_sq.iter().map(|v| ExactF32s(v.clone())).collect(),
        }
    }
}

impl From<&ModelRecord> for ActorCriticState {
    fn from(r: &ModelRecord) -> Self {
        let mut adam = Adam::<f32>::new(&[]);
        adam.step = r.adam_step;
        adam.exp_avg = r.adam_exp_avg.iter().map(|v| v.0.clone()).collect();
        adam.exp_avg_sq = r.adam_exp_avg_sq.iter().map(|v| v.0.clone()).collect();
        Self {
            actor_sizes: r.actor_sizes.clone(),
            critic_sizes: r.critic_sizes.clone(),
            actor_params: r.actor_params.0.clone(),
            critic_params: r.critic_params.0.clone(),
            action_std: r.action_std.0.clone(),
            actor_normalizer: (&r.actor_normalizer).into(),
            critic_normalizer: (&r.critic_normalizer).into(),
            adam,
        }
    }
}

/// One agent in a checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentRecord {
    pub name: String,
    pub config: PpoConfig,
    pub learning_rate_bits: u64,
    pub rng: [u64; 4],
    pub model: ModelRecord,
    /// The observations the next `act` will use (`[num_envs, dim]`).
    pub pending_actor_obs: ExactF32s,
    pub pending_critic_obs: ExactF32s,
    /// Running episode return per env and the last completed episode returns (rsl_rl's `rewbuffer`).
    pub current_return: ExactF32s,
    pub recent_returns: ExactF32s,
}

impl AgentRecord {
    /// The learner's learning rate and random-stream state as saved.
    pub fn ppo_state(&self) -> PpoState {
        PpoState { learning_rate: f64::from_bits(self.learning_rate_bits), rng: self.rng }
    }
}

/// A whole runner checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format: String,
    /// Iterations completed.
    pub iteration: usize,
    pub total_env_steps: u64,
    pub num_envs: usize,
    /// The runner settings that affect the learning (steps per env, information structure, seed).
    pub runner: serde_json::Value,
    pub agents: Vec<AgentRecord>,
    pub current_episode_length: Vec<u32>,
    pub recent_episode_lengths: Vec<u32>,
    /// The environment's own state ([`crate::env::MultiAgentVecEnv::save_state`]), if it provides one.
    pub env_state: Option<HexBytes>,
}

impl Checkpoint {
    /// Writes the checkpoint to `path` atomically (temporary file + rename in the same folder), with the
    /// CRC-32 of its contents first: `{"checksum":"crc32:1a2b3c4d","format":…}`.
    pub fn write(&self, path: &Path) -> Result<(), Error> {
        let body = serde_json::to_vec(self).map_err(|e| Error::Format(format!("serialising checkpoint: {e}")))?;
        debug_assert_eq!(body.first(), Some(&b'{'));
        let rest = &body[1..];
        let mut text = Vec::with_capacity(CHECKSUM_HEADER_LEN + rest.len());
        text.extend_from_slice(CHECKSUM_PREFIX);
        text.extend_from_slice(format!("{:08x}\",", crc32fast::hash(rest)).as_bytes());
        text.extend_from_slice(rest);
        if path.extension().is_some_and(|e| e == "gz") {
            let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
            let io = |e: std::io::Error| Error::Io(format!("compressing {}: {e}", path.display()));
            gz.write_all(&text).map_err(io)?;
            text = gz.finish().map_err(io)?;
        }
        write_atomically(path, &text)
    }

    /// Reads and checks a checkpoint written by [`Checkpoint::write`]: a version 2 file must carry its
    /// checksum and match it (a changed bit is an error, never a silently changed weight); a version 1
    /// file (written before checksums) is read unverified.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let mut bytes = fs::read(path).map_err(|e| Error::Io(format!("reading {}: {e}", path.display())))?;
        if bytes.starts_with(&GZIP_MAGIC) {
            let mut text = Vec::with_capacity(bytes.len() * 4);
            flate2::read::GzDecoder::new(&bytes[..]).read_to_end(&mut text).map_err(|e| {
                Error::Format(format!("{}: the gzip-compressed checkpoint does not decompress: {e}", path.display()))
            })?;
            bytes = text;
        }
        let verified = verify_checksum(&bytes).map_err(|e| Error::Format(format!("{}: {e}", path.display())))?;
        let c: Self = serde_json::from_slice(&bytes).map_err(|e| Error::Format(format!("{}: {e}", path.display())))?;
        match c.format.as_str() {
            FORMAT if !verified => Err(Error::Format(format!(
                "{}: a {FORMAT:?} file must start with its checksum header {{\"checksum\":\"crc32:…\", and this one does not: \
                 the file was changed or is corrupt",
                path.display()
            ))),
            FORMAT | FORMAT_V1 => Ok(c),
            other => Err(Error::Format(format!("{}: format {other:?}, expected {FORMAT:?} (or {FORMAT_V1:?})", path.display()))),
        }
    }
}

/// `Ok(true)` when `bytes` start with a checksum header that matches the rest, `Ok(false)` when they have
/// no such header, an error when the header is damaged or does not match.
pub fn verify_checksum(bytes: &[u8]) -> Result<bool, String> {
    if !bytes.starts_with(CHECKSUM_PREFIX) {
        return Ok(false);
    }
    let damaged = || "the checksum header is damaged: the file is corrupt".to_string();
    let header = bytes.get(..CHECKSUM_HEADER_LEN).ok_or_else(damaged)?;
    let digits =
        std::str::from_utf8(&header[CHECKSUM_PREFIX.len()..CHECKSUM_PREFIX.len() + 8]).map_err(|_| damaged())?;
    // Lower case only, as written: `A` and `a` differ by one bit but read as the same digit.
    if !digits.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        || &header[CHECKSUM_PREFIX.len() + 8..] != b"\","
    {
        return Err(damaged());
    }
    let expected = u32::from_str_radix(digits, 16).map_err(|_| damaged())?;
    let actual = crc32fast::hash(&bytes[CHECKSUM_HEADER_LEN..]);
    if expected != actual {
        return Err(format!(
            "checksum mismatch (the file says crc32 {expected:08x}, its contents give {actual:08x}): the file is corrupt \
             (a changed byte or bit); use another checkpoint"
        ));
    }
    Ok(true)
}

/// Writes `bytes` to `path` through `path` + ".tmp": write, flush, fsync, rename. Readers never see a
/// partial file; a crash leaves either the old file or the new one.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let io = |what: &str, e: std::io::Error| Error::Io(format!("{what} {}: {e}", path.display()));
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).map_err(|e| io("creating the folder of", e))?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    {
        let mut f = fs::File::create(&tmp).map_err(|e| io("creating a temporary file for", e))?;
        f.write_all(bytes).map_err(|e| io("writing", e))?;
        f.sync_all().map_err(|e| io("syncing", e))?;
    }
    fs::rename(&tmp, path).map_err(|e| io("renaming the temporary file onto", e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Checkpoint {
        Checkpoint {
            format: FORMAT.into(),
            iteration: 3,
            total_env_steps: 12,
            num_envs: 2,
            runner: serde_json::json!({"seed": 1}),
            agents: Vec::new(),
            current_episode_length: vec![1, 2],
            recent_episode_lengths: vec![7],
            env_state: Some(HexBytes(vec![1, 2, 3])),
        }
    }

    #[test]
    fn every_single_bit_flip_is_an_error() {
        let dir = std::env::temp_dir().join(format!("ppo-checksum-{}", std::process::id()));
        let path = dir.join("model_3.json");
        let ck = small();
        ck.write(&path).unwrap();
        assert_eq!(Checkpoint::read(&path).unwrap(), ck);
        let good = fs::read(&path).unwrap();
        assert!(good.starts_with(b"{\"checksum\":\"crc32:"));
        let flipped = dir.join("flipped.json");
        for byte in 0..good.len() {
            for bit in 0..8 {
                let mut bad = good.clone();
                bad[byte] ^= 1 << bit;
                fs::write(&flipped, &bad).unwrap();
                assert!(Checkpoint::read(&flipped).is_err(), "flipping bit {bit} of byte {byte} went unnoticed");
            }
        }
        let mut bad = good.clone();
        let at = bad.len() - 5;
        bad[at] ^= 1;
        fs::write(&flipped, &bad).unwrap();
        let e = Checkpoint::read(&flipped).unwrap_err().to_string();
        assert!(e.contains("checksum mismatch") && e.contains("flipped.json"), "{e}");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn gz_paths_are_compressed_and_read_back_whatever_their_name() {
        let dir = std::env::temp_dir().join(format!("ppo-gz-{}", std::process::id()));
        let mut ck = small();
        ck.env_state = Some(HexBytes(b"0123456789".repeat(1000)));
        let (plain, packed) = (dir.join("model_3.json"), dir.join("resume.json.gz"));
        ck.write(&plain).unwrap();
        ck.write(&packed).unwrap();
        let bytes = fs::read(&packed).unwrap();
        assert!(bytes.starts_with(&GZIP_MAGIC), "a .gz path is written compressed");
        assert!(
            bytes.len() * 10 < fs::metadata(&plain).unwrap().len() as usize,
            "compression pays on repetitive state"
        );
        assert_eq!(Checkpoint::read(&packed).unwrap(), ck);
        // Recognised by content, not by name (a compressed file copied to model_N.json still loads).
        let renamed = dir.join("model_4.json");
        fs::copy(&packed, &renamed).unwrap();
        assert_eq!(Checkpoint::read(&renamed).unwrap(), ck);
        // A truncated stream is an error naming the file, never a partial checkpoint.
        fs::write(&renamed, &bytes[..bytes.len() / 2]).unwrap();
        let e = Checkpoint::read(&renamed).unwrap_err().to_string();
        assert!(e.contains("does not decompress") && e.contains("model_4.json"), "{e}");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn version_1_files_without_checksum_still_load() {
        let dir = std::env::temp_dir().join(format!("ppo-v1-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let mut ck = small();
        ck.format = FORMAT_V1.into();
        let path = dir.join("old.json");
        fs::write(&path, serde_json::to_vec(&ck).unwrap()).unwrap();
        assert_eq!(Checkpoint::read(&path).unwrap(), ck);
        // A version 2 file without its header (hand-edited, or header damaged) is refused.
        ck.format = FORMAT.into();
        fs::write(&path, serde_json::to_vec(&ck).unwrap()).unwrap();
        let e = Checkpoint::read(&path).unwrap_err().to_string();
        assert!(e.contains("must start with its checksum header"), "{e}");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn exact_floats_round_trip_bitwise() {
        let v = ExactF32s(vec![0.1, -0.0, f32::MIN_POSITIVE / 3.0, 1.0e-45, 3.4e38, 1.0 / 3.0]);
        let text = serde_json::to_string(&v).unwrap();
        let back: ExactF32s = serde_json::from_str(&text).unwrap();
        assert!(v.0.iter().zip(&back.0).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(serde_json::from_str::<ExactF32s>("\"123\"").is_err());
        assert!(serde_json::from_str::<ExactF32s>("\"zzzzzzzz\"").is_err());
        let b = HexBytes(vec![0, 255, 17]);
        assert_eq!(serde_json::from_str::<HexBytes>(&serde_json::to_string(&b).unwrap()).unwrap(), b);
    }
}
