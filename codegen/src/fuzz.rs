//! A mutation fuzzer for the URDF loader and `eval`'s states JSON, on stable Rust (`cargo xtask fuzz`).
//!
//! No compiler instrumentation (that needs a nightly toolchain): inputs are mutated from a corpus (the
//! robots, the bad-URDF files of `tests/data`, a few states files), by byte edits and by URDF/JSON-aware
//! edits (numbers replaced by extremes such as `1e308`, `NaN`, `-0`; tags renamed, elements duplicated
//! or deleted, elements nested thousands deep, chains of thousands of joints, arrays lengthened). An
//! input joins the corpus when it gives an outcome not seen before (an error kind and message shape, or
//! the size of the model it loads): that stands in for coverage.
//!
//! What counts as a failure:
//! - a **crash**: a panic (caught, the input saved) or the worker process dying (stack overflow, abort,
//!   out of memory; the supervisor saves the input it was on and starts a new worker);
//! - a **hang**: no progress from the worker for [`HANG_SECONDS`] (killed, the input saved);
//! - a **wrong result**: a model that loads with a non-finite number in it, or `eval` output holding a
//!   non-finite number (a `null` in the JSON): reported as a crash (a panic in the checker).
//!
//! The supervisor (`fuzz`) runs the worker (`fuzz-worker`, the same executable) as a child process so
//! that a stack overflow or an abort is seen, not suffered.

use crate::eval::{evaluate, States};
use crate::model::Model;
use crate::urdf::load_urdf_str;
use std::collections::HashSet;
use std::io::{BufRead, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Seconds without any report from the worker after which its current input counts as a hang.
pub const HANG_SECONDS: u64 = 10;
/// The largest input the mutators produce.
const MAX_INPUT: usize = 1 << 20;

/// Small, fast, deterministic random numbers (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Which parser an input is for.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Target {
    Urdf,
    States,
}

impl Target {
    fn extension(self) -> &'static str {
        match self {
            Target::Urdf => "urdf",
            Target::States => "json",
        }
    }
}

const NUMBERS: [&str; 24] = [
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "-0",
    "0",
    "1e-320",
    "5e-324",
    "1e300",
    "-1e300",
    "-1",
    "1",
    "4294967296",
    "18446744073709551616",
    "",
    "1 2",
    "abc",
    "0x10",
    "1e",
    "+.5",
];
const TAGS: [&str; 20] = [
    "robot",
    "link",
    "joint",
    "inertial",
    "mass",
    "inertia",
    "origin",
    "axis",
    "limit",
    "dynamics",
    "collision",
    "geometry",
    "box",
    "cylinder",
    "sphere",
    "mesh",
    "parent",
    "child",
    "visual",
    "mimic",
];
const WORDS: [&str; 12] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "base",
    "xyz",
    "rpy",
    "value",
    "name",
    "type",
];

/// Byte ranges of the numbers in `text` (as a URDF or JSON writes them).
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        let starts =
            c.is_ascii_digit() || ((c == b'-' || c == b'.') && text.get(i + 1).is_some_and(|d| d.is_ascii_digit()));
        if starts && (i == 0 || !text[i - 1].is_ascii_alphanumeric()) {
            let mut j = i + 1;
            while j < text.len() && (text[j].is_ascii_digit() || matches!(text[j], b'.' | b'e' | b'E' | b'-' | b'+')) {
                j += 1;
            }
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte ranges of the elements `<tag …/>` or `<tag …>…</tag>` that sit on one line.
fn element_lines(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in text.iter().enumerate() {
        if c == b'\n' {
            let line = &text[start..i];
            if line.contains(&b'<') {
                out.push((start, i + 1));
            }
            start = i + 1;
        }
    }
    out
}

/// Byte offsets of every occurrence of `needle` in `data` (on bytes: a lossy UTF-8 copy of input that is not
/// UTF-8 has other offsets).
fn find_all(data: &[u8], needle: &[u8]) -> Vec<usize> {
    if needle.is_empty() || needle.len() > data.len() {
        return Vec::new();
    }
    data.windows(needle.len()).enumerate().filter(|(_, w)| *w == needle).map(|(i, _)| i).collect()
}

fn splice(data: &mut Vec<u8>, (a, b): (usize, usize), with: &[u8]) {
    data.splice(a..b, with.iter().copied());
}

/// One random edit of `data` (another corpus entry `other` may be spliced in).
fn mutate(rng: &mut Rng, target: Target, data: &mut Vec<u8>, other: &[u8]) {
    let len = data.len();
    match rng.below(16) {
        0 if len > 0 => {
            let i = rng.below(len);
            data[i] ^= 1 << rng.below(8);
        }
        1 if len > 0 => {
            let i = rng.below(len);
            data[i] = *rng.pick(b"<>/\"'=&;#x0123456789.-e \n[]{},:");
        }
        2 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(64)).min(len);
            data.drain(a..b);
        }
        3 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(256)).min(len);
            let copy = data[a..b].to_vec();
            let at = rng.below(len);
            splice(data, (at, at), &copy);
        }
        4 if !other.is_empty() => {
            let a = rng.below(other.len());
            let b = (a + 1 + rng.below(512)).min(other.len());
            let at = rng.below(len + 1);
            splice(data, (at, at), &other[a..b]);
        }
        5..=8 => {
            let spans = number_spans(data);
            if !spans.is_empty() {
                let span = *rng.pick(&spans);
                let with = rng.pick(&NUMBERS).as_bytes().to_vec();
                splice(data, span, &with);
            }
        }
        9 if target == Target::Urdf => {
            // Rename a tag or a keyword.
            let from = if rng.below(2) == 0 { *rng.pick(&TAGS) } else { *rng.pick(&WORDS) };
            let to = if rng.below(2) == 0 { *rng.pick(&TAGS) } else { *rng.pick(&WORDS) };
            let hits = find_all(data, from.as_bytes());
            if !hits.is_empty() {
                let at = *rng.pick(&hits);
                splice(data, (at, at + from.len()), to.as_bytes());
            }
        }
        10 | 11 if target == Target::Urdf => {
            // Duplicate or delete one element line.
            let lines = element_lines(data);
            if !lines.is_empty() {
                let (a, b) = *rng.pick(&lines);
                if rng.below(2) == 0 {
                    let copy = data[a..b].to_vec();
                    splice(data, (b, b), &copy);
                } else {
                    data.drain(a..b);
                }
            }
        }
        12 => {
            // Deep nesting.
            let most = if rng.below(4) == 0 { 40_000 } else { 1_200 };
            let depth = 1 + rng.below(most);
            let at = rng.below(len + 1);
            let (open, close): (&[u8], &[u8]) = match target {
                Target::Urdf => (b"<a>", b"</a>"),
                Target::States => (b"[", b"]"),
            };
            let mut insert = open.repeat(depth);
            if rng.below(2) == 0 {
                insert.extend(close.repeat(depth));
            }
            splice(data, (at, at), &insert);
        }
        13 if target == Target::Urdf => {
            // A long chain of links and joints before `</robot>`.
            let most = if rng.below(4) == 0 { 4_000 } else { 50 };
            let n = 1 + rng.below(most);
            if let Some(&end) = find_all(data, b"</robot>").last() {
                let first = find_all(data, b"<link name=\"")
                    .first()
                    .map(|&i| {
                        String::from_utf8_lossy(data[i + 12..].split(|&c| c == b'"').next().unwrap_or(b"base"))
                            .into_owned()
                    })
                    .unwrap_or_else(|| "base".to_string());
                let mut chain = String::new();
                let mut parent = first;
                let axis = rng.pick(&["1 0 0", "0 0 1", "1e308 1e308 0", "0 0 0", "1e-300 0 0"]);
                for k in 0..n {
                    let child = format!("fz{k}");
                    chain += &format!(
                        "<link name=\"{child}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n<joint name=\"fzj{k}\" type=\"continuous\"><origin xyz=\"0.1 0 0\"/><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"{axis}\"/></joint>\n"
                    );
                    parent = child;
                }
                splice(data, (end, end), chain.as_bytes());
            }
        }
        14 if target == Target::States => {
            // Lengthen or shorten an array.
            let hits = find_all(data, b",");
            if !hits.is_empty() {
                let at = *rng.pick(&hits);
                if rng.below(2) == 0 {
                    let with = format!(",{}", rng.pick(&NUMBERS));
                    splice(data, (at, at), with.repeat(1 + rng.below(30)).as_bytes());
                } else {
                    let end =
                        data[at + 1..].iter().position(|&c| c == b',' || c == b']').map_or(at + 1, |e| at + 1 + e);
                    data.drain(at..end);
                }
            }
        }
        _ => {
            let at = rng.below(len + 1);
            let word = if rng.below(2) == 0 { *rng.pick(&NUMBERS) } else { *rng.pick(&TAGS) };
            splice(data, (at, at), word.as_bytes());
        }
    }
    data.truncate(MAX_INPUT);
}

/// Every number of a loaded model is finite (else the loader let an overflow through).
fn check_model(model: &Model) {
    let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
    for b in &model.bodies {
        let t = &b.placement;
        assert!(
            t.rotation.0.iter().all(|r| finite(r)) && finite(&t.translation.0),
            "body {}: non-finite placement",
            b.name
        );
        let i = &b.inertia;
        assert!(
            i.mass.is_finite() && finite(&i.first_moment.0) && finite(&i.rotational.0),
            "body {}: non-finite inertia",
            b.name
        );
        if let Some(j) = &b.joint {
            assert!(
                finite(&j.kind.axis().0) && j.kind.axis().0.iter().any(|x| *x != 0.0),
                "joint {}: bad axis",
                j.name
            );
            assert!(j.armature.is_finite() && j.damping.is_finite() && j.friction.is_finite(), "joint {}", j.name);
        }
    }
    for f in &model.frames {
        assert!(
            f.placement.rotation.0.iter().all(|r| finite(r)) && finite(&f.placement.translation.0),
            "frame {}",
            f.name
        );
    }
    assert!(model.total_mass().is_finite() && model.total_mass() > 0.0, "total mass {}", model.total_mass());
}

/// The shape of a message: digits and quoted names dropped, first words kept.
fn shape(message: &str) -> String {
    let mut out = String::new();
    let mut quoted = false;
    for c in message.chars() {
        match c {
            '"' | '`' => quoted = !quoted,
            _ if quoted || c.is_ascii_digit() => {}
            _ => out.push(c),
        }
    }
    out.split_whitespace().take(8).collect::<Vec<_>>().join(" ")
}

/// Runs one input; returns its outcome's signature. Panics on a wrong result.
fn execute(target: Target, input: &[u8], models: &[Model]) -> String {
    match target {
        Target::Urdf => {
            let text = String::from_utf8_lossy(input);
            match load_urdf_str(&text, "fuzz.urdf") {
                Err(e) => format!("urdf err {:?} {}", e.kind, shape(&e.reason)),
                Ok(model) => {
                    check_model(&model);
                    if model.nv <= 64 {
                        let states =
                            States { q: vec![model.neutral_configuration()], v: vec![], a: vec![], tau: vec![] };
                        if let Ok(out) = evaluate(&model, &states) {
                            assert!(
                                out.iter().all(|e| e.first_non_finite().is_none()),
                                "eval returned non-finite output"
                            );
                        }
                    }
                    format!(
                        "urdf ok nv{} frames{} shapes{}",
                        model.nv.min(40),
                        model.frames.len().min(40),
                        model.collisions.len().min(20)
                    )
                }
            }
        }
        Target::States => {
            let model = &models[input.len() % models.len()];
            let parsed: Result<States, _> = serde_json::from_slice(input);
            match parsed {
                Err(e) => format!("json err {:?}", e.classify()),
                Ok(states) => match evaluate(model, &states) {
                    Err(e) => format!("eval err {}", shape(&e)),
                    Ok(out) => {
                        let text = serde_json::to_string(&out).expect("serialisable");
                        assert!(!text.contains("null"), "eval output holds null");
                        format!("eval ok {}", out.len().min(10))
                    }
                },
            }
        }
    }
}

/// The seed inputs under the repository root.
fn seeds(root: &Path) -> Vec<(Target, Vec<u8>)> {
    let mut out = Vec::new();
    let mut urdfs = vec![root.join("robots/humanoid.urdf"), root.join("tests/data/random_tree.urdf")];
    for dir in ["tests/data/bad", "robots/mit_humanoid"] {
        if let Ok(entries) = std::fs::read_dir(root.join(dir)) {
            let mut paths: Vec<PathBuf> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
            paths.sort();
            urdfs.extend(paths.into_iter().filter(|p| p.extension().is_some_and(|e| e == "urdf")));
        }
    }
    for p in urdfs {
        if let Ok(b) = std::fs::read(&p) {
            out.push((Target::Urdf, b));
        }
    }
    let q = "[0, 0, 0.9, 0, 0, 0, 1, 0.1, -0.2, 0.3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]";
    let v = "[0.5, 0, 0, 0, 0, 0.1, 1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]";
    for s in [
        format!(r#"{{"q": [{q}]}}"#),
        format!(r#"{{"q": [{q}, {q}], "v": [{v}, {v}]}}"#),
        format!(r#"{{"q": [{q}], "v": [{v}], "a": [{v}], "tau": [{v}]}}"#),
        r#"{"q": [[0, 0, 0, 0, 0, 0, 1]], "v": [[1, 2, 3, 4, 5, 6]]}"#.to_string(),
    ] {
        out.push((Target::States, s.into_bytes()));
    }
    out
}

fn corpus_entries(dir: &Path) -> Vec<(Target, Vec<u8>)> {
    let mut paths: Vec<PathBuf> =
        std::fs::read_dir(dir).map_or(Vec::new(), |e| e.filter_map(Result::ok).map(|e| e.path()).collect());
    paths.sort();
    paths
        .into_iter()
        .filter_map(|p| {
            let target = match p.extension()?.to_str()? {
                "urdf" => Target::Urdf,
                "json" => Target::States,
                _ => return None,
            };
            Some((target, std::fs::read(&p).ok()?))
        })
        .collect()
}

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// `fuzz-worker CORPUS WORK SEED SECONDS`: fuzzes until the time is up, reporting on stdout.
pub fn worker(args: &[String]) -> Result<String, String> {
    let [corpus_dir, work, seed, seconds] = args else {
        return Err("usage: fuzz-worker CORPUS WORK SEED SECONDS".into());
    };
    let (corpus_dir, work) = (PathBuf::from(corpus_dir), PathBuf::from(work));
    let seed: u64 = seed.parse().map_err(|_| "SEED".to_string())?;
    let seconds: f64 = seconds.parse().map_err(|_| "SECONDS".to_string())?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen/ has a parent");
    let models: Vec<Model> = [root.join("robots/humanoid.urdf"), root.join("tests/data/random_tree.urdf")]
        .iter()
        .filter_map(|p| crate::urdf::load_urdf_file(p).ok())
        .collect();
    if models.is_empty() {
        return Err("no robot to evaluate states on (robots/humanoid.urdf)".into());
    }
    // Panics are caught and reported; keep their messages off the output.
    std::panic::set_hook(Box::new(|_| {}));
    let mut corpus = seeds(root);
    corpus.extend(corpus_entries(&corpus_dir));
    let mut seen = HashSet::new();
    let current = work.join("current");
    let run = |target: Target, input: &[u8], seen: &mut HashSet<String>| -> Result<Option<bool>, String> {
        std::fs::write(&current, input).map_err(|e| format!("{}: {e}", current.display()))?;
        match std::panic::catch_unwind(|| execute(target, input, &models)) {
            Ok(signature) => Ok(Some(seen.insert(signature))),
            Err(payload) => {
                let why = payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()));
                let name = format!("crash-{:016x}.{}", fnv1a(input), target.extension());
                std::fs::write(work.join(&name), input).map_err(|e| e.to_string())?;
                writeln!(std::io::stdout(), "crash {name} {}", why.unwrap_or_default().replace('\n', " ")).ok();
                Ok(None)
            }
        }
    };
    for (target, input) in corpus.clone() {
        run(target, &input, &mut seen)?;
    }
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let start = Instant::now();
    let (mut tried, mut added) = (0u64, 0u64);
    let mut last_report = Instant::now();
    while start.elapsed().as_secs_f64() < seconds {
        let (target, base) = corpus[rng.below(corpus.len())].clone();
        let other = &corpus[rng.below(corpus.len())].1;
        let mut input = base;
        for _ in 0..1 + rng.below(4) {
            mutate(&mut rng, target, &mut input, other);
        }
        tried += 1;
        if run(target, &input, &mut seen)? == Some(true) {
            let name = format!("{:016x}.{}", fnv1a(&input), target.extension());
            std::fs::write(corpus_dir.join(name), &input).map_err(|e| e.to_string())?;
            corpus.push((target, input));
            added += 1;
        }
        if last_report.elapsed() > Duration::from_millis(200) {
            writeln!(std::io::stdout(), "progress {tried} {added}").map_err(|e| e.to_string())?;
            last_report = Instant::now();
        }
    }
    writeln!(std::io::stdout(), "progress {tried} {added}").ok();
    Ok(String::new())
}

/// `fuzz [--minutes M | --seconds S] [--corpus DIR] [--seed N]`: runs workers for the time given, restarting
/// one after a crash or a hang, and reports the inputs tried, crashes, hangs and the corpus grown. Fails
/// if anything crashed or hung; the inputs are kept in `DIR/crashes/`.
pub fn command(args: &[String]) -> Result<String, String> {
    let mut seconds = 60.0;
    let mut corpus_dir =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen/ has a parent").join("target/fuzz-corpus");
    let mut seed: u64 = 1;
    let mut i = 0;
    while i < args.len() {
        let value = args.get(i + 1).ok_or_else(|| format!("{} needs a value", args[i]))?;
        let number = |what: &str| -> Result<f64, String> {
            value
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| format!("{what} \"{value}\": expected a number > 0"))
        };
        match args[i].as_str() {
            "--minutes" => seconds = 60.0 * number("--minutes")?,
            "--seconds" => seconds = number("--seconds")?,
            "--corpus" => corpus_dir = PathBuf::from(value),
            "--seed" => seed = value.parse().map_err(|_| format!("--seed \"{value}\": expected a whole number"))?,
            other => {
                return Err(format!(
                    "fuzz: unexpected argument `{other}` (--minutes M, --seconds S, --corpus DIR, --seed N)"
                ))
            }
        }
        i += 2;
    }
    let crashes_dir = corpus_dir.join("crashes");
    let work = corpus_dir.join("work");
    for d in [&corpus_dir, &crashes_dir, &work] {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    let count = |dir: &Path| {
        std::fs::read_dir(dir).map_or(0, |e| e.filter_map(Result::ok).filter(|e| e.path().is_file()).count())
    };
    let corpus_before = count(&corpus_dir);
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let start = Instant::now();
    let (mut tried, mut added, mut crashes, mut hangs, mut workers) = (0u64, 0u64, 0usize, 0usize, 0u64);
    let mut report = Vec::new();
    while start.elapsed().as_secs_f64() < seconds {
        let left = seconds - start.elapsed().as_secs_f64();
        workers += 1;
        let mut child = Command::new(&exe)
            .args(["fuzz-worker", &corpus_dir.display().to_string(), &work.display().to_string()])
            .arg((seed + workers).to_string())
            .arg(format!("{left:.3}"))
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("starting the fuzz worker: {e}"))?;
        let stdout = child.stdout.take().expect("piped");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let (mut worker_tried, mut worker_added) = (0u64, 0u64);
        let hung = loop {
            match rx.recv_timeout(Duration::from_secs(HANG_SECONDS)) {
                Ok(line) => {
                    let mut words = line.splitn(3, ' ');
                    match (words.next(), words.next(), words.next()) {
                        (Some("progress"), Some(t), Some(a)) => {
                            worker_tried = t.parse().unwrap_or(worker_tried);
                            worker_added = a.parse().unwrap_or(worker_added);
                        }
                        (Some("crash"), Some(name), why) => {
                            crashes += 1;
                            let _ = std::fs::rename(work.join(name), crashes_dir.join(name));
                            report.push(format!("panic: {} ({})", crashes_dir.join(name).display(), why.unwrap_or("")));
                        }
                        _ => {}
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break false,
                Err(mpsc::RecvTimeoutError::Timeout) => break true,
            }
        };
        tried += worker_tried;
        added += worker_added;
        let current = work.join("current");
        if hung {
            let _ = child.kill();
            let _ = child.wait();
            hangs += 1;
            let name = format!("hang-{workers}");
            let _ = std::fs::copy(&current, crashes_dir.join(&name));
            report.push(format!("hang: {}", crashes_dir.join(name).display()));
            continue;
        }
        let status = child.wait().map_err(|e| e.to_string())?;
        if !status.success() {
            crashes += 1;
            let name = format!("died-{workers}");
            let _ = std::fs::copy(&current, crashes_dir.join(&name));
            report.push(format!("worker died ({status}): {}", crashes_dir.join(name).display()));
        }
    }
    let corpus_after = count(&corpus_dir);
    let summary = format!(
        "fuzz: {tried} inputs in {:.1} min ({workers} worker(s)), {crashes} crash(es), {hangs} hang(s); corpus {} → {} files \
         (+{added}) in {}{}",
        start.elapsed().as_secs_f64() / 60.0,
        corpus_before,
        corpus_after,
        corpus_dir.display(),
        report.iter().map(|r| format!("\n  {r}")).collect::<String>()
    );
    if crashes + hangs > 0 {
        Err(summary)
    } else {
        Ok(summary)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mutator itself never panics, also on input that is not UTF-8 (it once took offsets from a lossy
    /// UTF-8 copy, where an invalid byte becomes three, and sliced past the end: CI's bounded run reported the
    /// worker's death as a crash).
    #[test]
    fn mutations_of_non_utf8_input_never_panic() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen/ has a parent");
        let mut urdf = std::fs::read(root.join("robots/humanoid.urdf")).expect("the humanoid URDF");
        // Invalid UTF-8 early in the file, so that every later offset differs in a lossy copy.
        urdf.splice(10..10, [0xff, 0xfe, 0xc3, 0x28, 0xff].iter().copied());
        let states = b"{\"q\": [[0, 0, 0, 0, 0, 0, 1]], \xff\xfe \"v\": [[1, 2, 3, 4, 5, 6]]}".to_vec();
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for round in 0..4000 {
            for (target, seed) in [(Target::Urdf, &urdf), (Target::States, &states)] {
                let mut data = seed.clone();
                for _ in 0..3 {
                    mutate(&mut rng, target, &mut data, seed);
                }
                assert!(data.len() <= MAX_INPUT, "round {round}: input grew past the limit");
            }
        }
    }
}
