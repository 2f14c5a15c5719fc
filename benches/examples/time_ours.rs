//! Timing / instruction-count harness of the generated f64 functions, the Rust side of
//! `benches/compare/run.sh` (see `benches/compare/README.md`). The C (`casadi_bench.c`) and C++
//! (`pinocchio_bench.cpp`) harnesses next to that script use the same states, the same timing
//! method and the same command line:
//!
//! * `time_ours time [FUNCTION...]` — per function: calibrate a loop of K calls to ~2 ms, run it 31
//!   times, print the median ns per call as JSON `{function: ns}` (all functions if none given);
//!   the same method as `bench_time` in `benches/compare/bench_common.h`;
//! * `time_ours count FUNCTION N` — call FUNCTION N times (for `valgrind --tool=callgrind`);
//! * `time_ours check` — outputs at state 0 as JSON `{function: [values, row-major]}`;
//! * `time_ours list` — the function names.
//!
//! Inputs cycle through 64 pseudo-random states (splitmix64, bit-identical in the three harnesses),
//! and every call feeds one output element into a sink, so nothing can be hoisted or dropped.
//! The outputs live on the heap, as the C harness's (`calloc`), after `BENCH_OUT_PAD` bytes
//! (default 0) allocated just before them: the placement stage moves them through a page with it.
use humanoid_dynamics::{f64 as g, NQ, NV};
use std::hint::black_box;
use std::time::Instant;

const NSTATES: usize = 64;
const REPS: usize = 31;
const TARGET_NS: f64 = 2.0e6;
const CAL_NS: f64 = 0.5e6;

const FUNCTIONS: [&str; 8] = [
    "centroidal_map",
    "centroidal_map_time_variation",
    "centroidal_map_and_time_variation",
    "centroidal_momentum",
    "center_of_mass",
    "mass_matrix",
    "rnea",
    "aba",
];

#[derive(Clone, Copy)]
struct State {
    q: [f64; NQ],
    v: [f64; NV],
    a: [f64; NV],
}

/// splitmix64; `uniform` is in [-1, 1). Same sequence as `bench_states` in the C/C++ harnesses.
// Its own copy of SplitMix64 (the workspace has `deterministic-rng`): `cargo xtask bench-compare` compiles this
// file with rustc against the generated crate alone.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0) * 2.0 - 1.0
    }
}

fn states() -> Vec<State> {
    let mut rng = Rng(12345);
    (0..NSTATES)
        .map(|_| {
            let mut s = State { q: [0.0; NQ], v: [0.0; NV], a: [0.0; NV] };
            for x in s.q.iter_mut() {
                *x = rng.uniform();
            }
            let n = (s.q[3] * s.q[3] + s.q[4] * s.q[4] + s.q[5] * s.q[5] + s.q[6] * s.q[6]).sqrt();
            for x in &mut s.q[3..7] {
                *x /= n;
            }
            for x in s.v.iter_mut() {
                *x = rng.uniform();
            }
            for x in s.a.iter_mut() {
                *x = rng.uniform();
            }
            s
        })
        .collect()
}

struct Out {
    m6: [[f64; NV]; 6],
    r6: [[f64; NV]; 6],
    mm: [[f64; NV]; NV],
    h: [f64; 6],
    c: [f64; 3],
    t: [f64; NV],
}

impl Out {
    fn new() -> Self {
        Out { m6: [[0.0; NV]; 6], r6: [[0.0; NV]; 6], mm: [[0.0; NV]; NV], h: [0.0; 6], c: [0.0; 3], t: [0.0; NV] }
    }
}

/// One call of `f` on state `s`; returns one output element (for the sink).
#[inline(always)]
fn call(f: usize, s: &State, o: &mut Out) -> f64 {
    let (q, v, a) = (black_box(&s.q), black_box(&s.v), black_box(&s.a));
    match f {
        0 => {
            g::centroidal_map(q, black_box(&mut o.m6));
            o.m6[3][7]
        }
        1 => {
            g::centroidal_map_time_variation(q, v, black_box(&mut o.m6));
            o.m6[3][7]
        }
        2 => {
            g::centroidal_map_and_time_variation(q, v, black_box(&mut o.m6), black_box(&mut o.r6));
            o.m6[3][7] + o.r6[3][7]
        }
        3 => {
            g::centroidal_momentum(q, v, black_box(&mut o.h));
            o.h[4]
        }
        4 => {
            g::center_of_mass(q, black_box(&mut o.c));
            o.c[2]
        }
        5 => {
            g::mass_matrix(q, black_box(&mut o.mm));
            o.mm[7][7]
        }
        6 => {
            g::rnea(q, v, a, black_box(&mut o.t));
            o.t[7]
        }
        _ => {
            g::aba(q, v, a, black_box(&mut o.t));
            o.t[7]
        }
    }
}

/// A loop of `k` calls, cycling the states; returns ns.
#[inline(never)]
fn run_loop(f: usize, st: &[State], o: &mut Out, k: usize, sink: &mut f64) -> f64 {
    let t0 = Instant::now();
    let mut acc = 0.0;
    for i in 0..k {
        acc += call(f, &st[i & (NSTATES - 1)], o);
    }
    let dt = t0.elapsed().as_nanos() as f64;
    *sink += acc;
    dt
}

/// K doubled until one loop takes >= 0.5 ms, then scaled so that a loop takes ~2 ms (from the fastest
/// of 3 loops, robust to preemption); the median over 31 loops of ns per call.
fn time_fn(f: usize, st: &[State], o: &mut Out, sink: &mut f64) -> f64 {
    let mut k = 1usize;
    let mut dt;
    loop {
        dt = run_loop(f, st, o, k, sink);
        if dt >= CAL_NS {
            break;
        }
        k *= 2;
    }
    for _ in 0..2 {
        dt = dt.min(run_loop(f, st, o, k, sink));
    }
    let k = ((k as f64 * TARGET_NS / dt).round() as usize).max(1);
    let mut per_call: Vec<f64> = (0..REPS).map(|_| run_loop(f, st, o, k, sink) / k as f64).collect();
    per_call.sort_by(|a, b| a.partial_cmp(b).unwrap());
    per_call[REPS / 2]
}

fn index(name: &str) -> usize {
    FUNCTIONS.iter().position(|f| *f == name).unwrap_or_else(|| {
        eprintln!("time_ours: unknown function {name}; known: {}", FUNCTIONS.join(" "));
        std::process::exit(2)
    })
}

fn json_list(v: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = v.into_iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", items.join(","))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let st = states();
    // The outputs on the heap after a pad (kept alive): `BENCH_OUT_PAD` moves them.
    let pad_bytes: usize = std::env::var("BENCH_OUT_PAD").ok().and_then(|v| v.parse().ok()).unwrap_or(0);
    let pad = black_box(vec![1u8; pad_bytes]);
    let mut o = Box::new(Out::new());
    let mut sink = 0.0;
    match args.get(1).map(String::as_str) {
        Some("time") => {
            let names: Vec<&str> =
                if args.len() > 2 { args[2..].iter().map(String::as_str).collect() } else { FUNCTIONS.to_vec() };
            let mut parts = Vec::new();
            for name in names {
                let ns = time_fn(index(name), &st, &mut o, &mut sink);
                parts.push(format!("\"{name}\": {ns:.2}"));
            }
            println!("{{{}}}", parts.join(", "));
            eprintln!("sink {sink} (pad {} bytes)", pad.len());
        }
        Some("count") if args.len() == 4 => {
            let f = index(&args[2]);
            let n: usize = args[3].parse().expect("N");
            for i in 0..n {
                sink += call(f, &st[i & (NSTATES - 1)], &mut o);
            }
            println!("{sink}");
        }
        Some("check") => {
            let s = &st[0];
            let mut parts = Vec::new();
            for (f, name) in FUNCTIONS.iter().enumerate() {
                call(f, s, &mut o);
                let vals: Vec<f64> = match f {
                    0 | 1 => o.m6.iter().flatten().copied().collect(),
                    2 => o.m6.iter().flatten().chain(o.r6.iter().flatten()).copied().collect(),
                    3 => o.h.to_vec(),
                    4 => o.c.to_vec(),
                    5 => o.mm.iter().flatten().copied().collect(),
                    _ => o.t.to_vec(),
                };
                parts.push(format!("\"{name}\": {}", json_list(vals)));
            }
            println!("{{{}}}", parts.join(", "));
        }
        Some("list") => println!("{}", FUNCTIONS.join("\n")),
        _ => {
            eprintln!("usage: time_ours time [FUNCTION...] | count FUNCTION N | check | list");
            std::process::exit(2);
        }
    }
}
