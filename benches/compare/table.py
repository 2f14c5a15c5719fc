"""The table of benches/compare/run.sh: reads RESULTS_DIR (written by run.sh), prints the table and
writes it, with the details, to TABLE.md.

    python3 table.py RESULTS_DIR TABLE.md

Exit status 3 if an implementation's outputs disagree with ours (the table says which).

Inputs: time_<impl>_r<k>.json ({function: median ns per call} per timing round), callgrind.tsv
(impl, function, N, Ir of the whole run, Ir in libm), check_<impl>.json (outputs at state 0), status.tsv
(stage, ok|failed|skipped, seconds, reason), load_before.txt / load_after.txt, placement_<impl>_p<bytes>.json
({function: median ns per call} of one process per position of the outputs, BENCH_OUT_PAD).
"""
import datetime
import json
import platform
import re
import statistics
import subprocess
import sys
from pathlib import Path

IMPLS = ("ours", "casadi", "pincasadi", "pinocchio")
LABEL = {"ours": "ours", "casadi": "CasADi-C (our graphs)", "pincasadi": "CasADi-C (Pinocchio's graphs)",
         "pinocchio": "Pinocchio"}

# (row label, ours function, CasADi functions of our graphs (summed), Pinocchio candidates (the
#  fastest is shown), target for ours/CasADi-C or None). CasADi-C of Pinocchio's graphs has the same
#  function names as ours (one function per row, the fused one included: dccrba gives both).
# The targets: half of CasADi-C's time on every function and every robot (issue 4 had asked for 0.6 on CRBA and
# h_G and 0.7 on RNEA and CoM; the stricter goal replaced it).
ROWS = [
    ("CMM A_G", "centroidal_map", ["centroidal_map"], ["computeCentroidalMap", "ccrba"], 0.5),
    ("dCMM dA_G", "centroidal_map_time_variation", ["centroidal_map_time_variation"], ["dccrba"], 0.5),
    ("fused A_G + dA_G", "centroidal_map_and_time_variation",
     ["centroidal_map", "centroidal_map_time_variation"], ["dccrba"], None),
    ("h_G", "centroidal_momentum", ["centroidal_momentum"], ["computeCentroidalMomentum"], 0.5),
    ("CoM", "center_of_mass", ["center_of_mass"], ["centerOfMass"], 0.5),
    ("CRBA M", "mass_matrix", ["mass_matrix"], ["crba"], 0.5),
    ("RNEA", "rnea", ["rnea"], ["rnea"], 0.5),
    ("ABA", "aba", ["aba"], ["aba"], 0.5),
]
# Pinocchio output -> ours, for the value check (dccrba gives [A_G; dA_G], like ours fused)
PIN_CHECK = {
    "computeCentroidalMap": "centroidal_map",
    "ccrba": "centroidal_map",
    "dccrba": "centroidal_map_and_time_variation",
    "computeCentroidalMomentum": "centroidal_momentum",
    "centerOfMass": "center_of_mass",
    "crba": "mass_matrix",
    "rnea": "rnea",
    "aba": "aba",
}
CHECK_TOL = 1e-9


def sh(*cmd: str) -> str:
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        return (out.stdout or out.stderr).strip()
    except (OSError, subprocess.SubprocessError):
        return "n/a"


def first_line(*cmd: str) -> str:
    return sh(*cmd).splitlines()[0] if sh(*cmd) else "n/a"


def cpu_model() -> str:
    for line in sh("lscpu").splitlines():
        if line.startswith("Model name:"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or "n/a"


def load_json(p: Path):
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError):
        return None


def main() -> int:
    res, table_path = Path(sys.argv[1]), Path(sys.argv[2])

    # the robot (robot.tsv, written by run.sh): its name, URDF; the humanoid's crate is generated/, another
    # robot's is RESULTS_DIR/../crate
    robot = {}
    for line in (res / "robot.tsv").read_text().splitlines() if (res / "robot.tsv").exists() else []:
        k, _, v = line.partition("\t")
        robot[k] = v
    robot_name = robot.get("robot", "humanoid")
    repo = Path(__file__).resolve().parents[2]
    crate_dir = repo / "generated" if robot_name == "humanoid" else res.parent / "crate"
    # nq, nv: the two numbers after the Pinocchio model file's magic and version (dump_model.py)
    model_words = (res.parent / "model.txt").read_text().split()[:4] if (res.parent / "model.txt").exists() else []
    nq, nv = (model_words[2], model_words[3]) if len(model_words) == 4 else ("?", "?")
    try:
        crate_label = str(crate_dir.resolve().relative_to(repo))
    except ValueError:
        crate_label = str(crate_dir)

    status = {}
    for line in (res / "status.tsv").read_text().splitlines() if (res / "status.tsv").exists() else []:
        parts = line.split("\t") + [""] * 4
        status[parts[0]] = (parts[1], parts[2], parts[3])

    # timing: median over rounds of the per-round medians
    rounds = {impl: [] for impl in IMPLS}
    for impl in IMPLS:
        for p in sorted(res.glob(f"time_{impl}_r*.json"), key=lambda p: int(re.sub(r"\D", "", p.stem.split("_r")[-1]))):
            d = load_json(p)
            if d:
                rounds[impl].append(d)
    ns = {impl: {} for impl in IMPLS}
    for impl in IMPLS:
        for f in {k for r in rounds[impl] for k in r}:
            ns[impl][f] = statistics.median(r[f] for r in rounds[impl] if f in r)

    # callgrind: (Ir(2000) - Ir(1000)) / 1000
    irs = {}
    if (res / "callgrind.tsv").exists():
        for line in (res / "callgrind.tsv").read_text().splitlines():
            impl, f, n, ir, lm = (line.split("\t") + ["0"])[:5]
            irs[(impl, f, int(n))] = (int(ir), int(lm or 0))
    # "ours_plain": ours without the feature `fma` (the crate's default build), counts only
    instr = {impl: {} for impl in IMPLS + ("ours_plain",)}
    instr_libm = {impl: {} for impl in IMPLS + ("ours_plain",)}
    for (impl, f, n), (ir, lm) in irs.items():
        if n == 1000 and (impl, f, 2000) in irs:
            ir2, lm2 = irs[(impl, f, 2000)]
            instr[impl][f] = (ir2 - ir) / 1000.0
            instr_libm[impl][f] = (lm2 - lm) / 1000.0

    # value check against ours
    checks = {impl: load_json(res / f"check_{impl}.json") for impl in IMPLS}
    check_lines = []
    disagree = False
    if checks["ours"]:
        for impl in ("casadi", "pincasadi", "pinocchio"):
            c = checks[impl]
            if not c:
                continue
            worst, bad = 0.0, []
            for f, vals in c.items():
                ref = checks["ours"].get(PIN_CHECK.get(f, f) if impl == "pinocchio" else f)
                if ref is None or len(ref) != len(vals):
                    bad.append(f"{f} (shape)")
                    continue
                scale = max(max(abs(y) for y in ref), 1e-300)
                err = max(abs(x - y) for x, y in zip(vals, ref)) / scale
                worst = max(worst, err)
                if not err <= CHECK_TOL:
                    bad.append(f"{f} ({err:.1e})")
            verdict = "agree" if not bad else "DISAGREE: " + ", ".join(bad)
            disagree = disagree or bool(bad)
            check_lines.append(f"{LABEL[impl]} vs ours at state 0: max rel. difference {worst:.1e} ({verdict})")

    def pick_pin(cands):
        have = [c for c in cands if c in ns["pinocchio"]]
        if not have:
            have = [c for c in cands if c in instr["pinocchio"]]
        if not have:
            return None
        return min(have, key=lambda c: ns["pinocchio"].get(c, float("inf")))

    def fmt_ns(x):
        return "n/a" if x is None else f"{x:,.0f}"

    def fmt_i(x):
        return "n/a" if x is None else f"{x:,.0f}"

    def fmt_r(x):
        return "n/a" if x is None else f"{x:.2f}"

    def div(a, b):
        return None if a is None or b is None or b == 0 else a / b

    def sum_or_none(xs):
        return None if any(x is None for x in xs) else sum(xs)

    # operation counts: ours from generated/OPS.md (live operations), Pinocchio's graphs from the
    # generator's ops.tsv (flops after CasADi's cse, as in the C that is timed)
    ops_ours, ops_pin = {}, {}
    ops_md = crate_dir / "OPS.md"
    if ops_md.exists():
        for line in ops_md.read_text().splitlines():
            m = re.match(r"\| `(\w+)` \| (\d+) \|", line)
            if m:
                ops_ours[m.group(1)] = int(m.group(2))
    if (res / "pincasadi_ops.tsv").exists():
        for line in (res / "pincasadi_ops.tsv").read_text().splitlines()[1:]:
            parts = line.split("\t")
            if len(parts) == 3:
                ops_pin[parts[0]] = int(parts[2])

    def met(r, target):
        return "n/a" if r is None else ("met" if r <= target else "missed")

    header = ["function", "ours ns", "CasADi-C ns, Pinocchio's graphs", "CasADi-C ns, our graphs", "Pinocchio ns",
              "ours / CasADi-C (Pinocchio's)", "ours / CasADi-C (ours)", "ours / Pinocchio", "target ≤",
              "met vs CasADi-C (Pinocchio's / ours)"]
    iheader = ["function", "ours instr", "CasADi-C instr, Pinocchio's graphs", "CasADi-C instr, our graphs",
               "Pinocchio instr", "instr ours / CasADi-C (Pinocchio's / ours)", "ours instr no FMA",
               "ours ops", "Pinocchio's graph ops (CasADi, after cse)", "fewer ops"]
    rows, irows = [], []
    for label, ours_f, cas_fs, pin_cands, target in ROWS:
        o_ns = ns["ours"].get(ours_f)
        c_ns = sum_or_none([ns["casadi"].get(f) for f in cas_fs]) if ns["casadi"] else None
        pc_ns = ns["pincasadi"].get(ours_f)
        pf = pick_pin(pin_cands)
        p_ns = ns["pinocchio"].get(pf) if pf else None
        o_i = instr["ours"].get(ours_f)
        c_i = sum_or_none([instr["casadi"].get(f) for f in cas_fs]) if instr["casadi"] else None
        pc_i = instr["pincasadi"].get(ours_f)
        p_i = instr["pinocchio"].get(pf) if pf else None
        r_pc, r_c = div(o_ns, pc_ns), div(o_ns, c_ns)
        name = f"{label} (`{ours_f}`)"
        pin_label = fmt_ns(p_ns) + (f" `{pf}`" if pf else "")
        cas_label = fmt_ns(c_ns) + (" (sum of 2)" if len(cas_fs) > 1 and c_ns is not None else "")
        rows.append([name, fmt_ns(o_ns), fmt_ns(pc_ns), cas_label, pin_label, fmt_r(r_pc), fmt_r(r_c),
                     fmt_r(div(o_ns, p_ns)), "—" if target is None else f"{target:.1f}",
                     "—" if target is None else f"{met(r_pc, target)} / {met(r_c, target)}"])
        oo, op = ops_ours.get(ours_f), ops_pin.get(ours_f)
        irows.append([name, fmt_i(o_i), fmt_i(pc_i), fmt_i(c_i), fmt_i(p_i),
                      f"{fmt_r(div(o_i, pc_i))} / {fmt_r(div(o_i, c_i))}", fmt_i(instr["ours_plain"].get(ours_f)),
                      fmt_i(oo), fmt_i(op), "n/a" if oo is None or op is None else ("yes" if oo < op else "NO")])

    def md_table(header, rows):
        widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
        line = lambda r: "| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |"
        sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
        return "\n".join([line(header), sep] + [line(r) for r in rows])

    load_b = (res / "load_before.txt").read_text().split()[:3] if (res / "load_before.txt").exists() else ["?"]
    load_a = (res / "load_after.txt").read_text().split()[:3] if (res / "load_after.txt").exists() else ["?"]
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    meta = [
        f"robot: {robot_name} (`{robot.get('urdf', 'robots/humanoid.urdf')}`, nq = {nq}, nv = {nv}; ours: the crate "
        f"in `{crate_label}/`)",
        f"date: {now}; machine: {cpu_model()}, {sh('nproc')} CPUs; kernel {platform.release()}",
        f"compilers: {first_line('gcc', '--version')}; {first_line('g++', '--version')}; {first_line('rustc', '--version')}; "
        f"{first_line('valgrind', '--version')}",
        f"timing: median ns per call, f64, one call, 64 states cycled; per function 31 loops of ~2 ms, "
        f"median; then the median over {max((len(v) for v in rounds.values()), default=0)} interleaved rounds; "
        f"load average before {' '.join(load_b)}, after {' '.join(load_a)}",
        "builds: timing -march=native / -C target-cpu=native; instructions (callgrind, (Ir(2000 calls) − Ir(1000)) / 1000) "
        "on -march=x86-64-v3 / -C target-cpu=x86-64-v3 builds; ours with the generated crate's feature `fma` "
        "(fused multiply-adds, as gcc contracts a*b + c by default); `ours instr no FMA`: the crate's default build",
    ]
    notes = [
        "ratios < 1: ours is faster. `target ≤`: the goal for ours/CasADi-C (half its time), judged against CasADi-C of "
        "Pinocchio's graphs (the baseline of the issue's anchors: Pinocchio's templates on casadi::SX, cse, "
        "CodeGenerator, gcc) and, stricter, against CasADi-C of our own graphs (same operations: what is left "
        "is scheduling and compiling).",
        "fused row: ours `centroidal_map_and_time_variation` vs CasADi `centroidal_map` + `centroidal_map_time_variation` "
        "(two calls summed); Pinocchio's `dccrba` computes A_G and dA_G together, so it is the same number in the dCMM row.",
        "Pinocchio: `crba` fills the upper triangle only (ours and CasADi: full matrix); `centerOfMass(..., false)` "
        "(no subtree CoMs); `computeCentroidalMomentum(q, v)` and `centerOfMass(q)` include their forward kinematics; "
        "CMM shows the faster of `computeCentroidalMap` and `ccrba`.",
    ]
    fused = "centroidal_map_and_time_variation"
    if fused in ns["casadi"] or fused in instr["casadi"]:
        o_ns, c_ns = ns["ours"].get(fused), ns["casadi"].get(fused)
        o_i, c_i = instr["ours"].get(fused), instr["casadi"].get(fused)
        notes.append(f"fused, like for like: CasADi-C of our fused graph (`{fused}`, one function) takes {fmt_ns(c_ns)} ns, "
                     f"{fmt_i(c_i)} instructions: ours/CasADi {fmt_r(div(o_ns, c_ns))} in time, {fmt_r(div(o_i, c_i))} in instructions.")
    failed = [(k, v) for k, v in status.items() if v[0] in ("failed", "skipped")]
    for k, (st, _, why) in failed:
        notes.append(f"stage `{k}` {st}: {why}")
    missing = [LABEL[i] for i in IMPLS if not ns[i] and not instr[i]]
    if missing:
        notes.append("no numbers for: " + ", ".join(missing) + " (see the failed stages above and target/bench-compare/logs/)")

    # instructions outside the maths library (sin/cos): the generated code itself
    xrows = []
    for label, ours_f, cas_fs, pin_cands, _ in ROWS:
        pf = pick_pin(pin_cands)
        def excl(impl, fs):
            vals = [(instr[impl].get(f), instr_libm[impl].get(f)) for f in fs]
            if not fs or any(a is None or b is None for a, b in vals):
                return None, None
            return sum(a - b for a, b in vals), sum(b for _, b in vals)
        (o, ol), (c, cl), (p, pl) = excl("ours", [ours_f]), excl("casadi", cas_fs), excl("pinocchio", [pf] if pf else [])
        pc, pcl = excl("pincasadi", [ours_f])
        xrows.append([f"{label}", fmt_i(o), fmt_i(pc), fmt_i(c), fmt_i(p), fmt_r(div(o, pc)), fmt_r(div(o, c)),
                      fmt_i(ol), fmt_i(pcl), fmt_i(cl), fmt_i(pl)])
    xheader = ["function", "ours", "CasADi-C (Pinocchio's)", "CasADi-C (ours)", "Pinocchio", "ours / CasADi-C (Pinocchio's)",
               "ours / CasADi-C (ours)", "ours libm", "CasADi-C (Pinocchio's) libm", "CasADi-C (ours) libm", "Pinocchio libm"]

    table = md_table(header, rows)
    out = [f"# bench-compare: generated Rust vs CasADi-C vs Pinocchio ({robot_name}, f64, one call)", ""]
    out += [f"- {m}" for m in meta] + [""] + [table, ""]
    out += ["Instructions per call (callgrind) and operations per call:", "", md_table(iheader, irows), ""]
    out += [f"- {n}" for n in notes + check_lines] + [""]
    if any(instr_libm[i] for i in IMPLS):
        out += ["Instructions per call outside the maths library (sin/cos: glibc's libm for CasADi-C and Pinocchio, "
                "the `libm` crate for ours), and inside it:", "", md_table(xheader, xrows), ""]

    # the SIMD batch (stage batch-build; time_batch.rs): median over rounds, ns per environment
    batch_rounds = [d for d in (load_json(p) for p in sorted(res.glob("batch_r*.json"))) if d]
    if batch_rounds:
        b = {k: statistics.median(r[k] for r in batch_rounds if k in r) for k in batch_rounds[0]}
        c_two = sum_or_none([ns["casadi"].get(f) for f in ("centroidal_map", "centroidal_map_time_variation")]) \
            if ns["casadi"] else None
        c_fused = ns["casadi"].get(fused)
        pc_fused = ns["pincasadi"].get(fused)
        brows = []
        for key, label in (("batch_f32x8", "ours, `batch::f32` (environments as arrays in and out; f32x8 lanes, features simd + fma)"),
                           ("lanes_f32x8", "ours, `f32x8::` lane function (inputs and outputs kept as lanes, structure of arrays)"),
                           ("scalar_f32", "ours, loop of `f32::centroidal_map_and_time_variation`"),
                           ("scalar_f64", "ours, loop of `f64::centroidal_map_and_time_variation`")):
            x = b.get(key)
            brows.append([label, fmt_ns(x), fmt_r(div(pc_fused, x)), fmt_r(div(c_two, x)), fmt_r(div(c_fused, x))])
        brows.append(["CasADi-C of Pinocchio's `dccrba` graph (A_G and dA_G, f64, serial)", fmt_ns(pc_fused), "1.00",
                      fmt_r(div(c_two, pc_fused)), fmt_r(div(c_fused, pc_fused))])
        brows.append(["CasADi-C of ours, `centroidal_map` + `centroidal_map_time_variation` (f64, serial)", fmt_ns(c_two),
                      fmt_r(div(pc_fused, c_two)), "1.00", fmt_r(div(c_fused, c_two))])
        bheader = ["A_G + dA_G over 4096 environments, one core", "ns per environment",
                   "throughput vs CasADi-C of Pinocchio's graph", "vs CasADi-C of ours (2 calls)",
                   "vs CasADi-C of our fused graph"]
        out += [f"SIMD batch (median of {len(batch_rounds)} rounds; -C target-cpu=native; goal: ≥ 10× the "
                "per-core throughput of CasADi-C serial):", "", md_table(bheader, brows), ""]

    # placement (stage `placement`): one process per position of the outputs; per function the spread over them
    placement = {impl: {} for impl in IMPLS}
    for impl in IMPLS:
        for pth in res.glob(f"placement_{impl}_p*.json"):
            d = load_json(pth)
            if d:
                placement[impl][int(pth.stem.split("_p")[-1])] = d
    if any(placement.values()):
        prow = []
        # every harness times the same function names here (CasADi-C of ours includes the fused graph)
        for label, ours_f, _, _, target in ROWS:
            cells = [f"{label} (`{ours_f}`)"]
            stats = {}
            for impl in ("ours", "pincasadi", "casadi"):
                runs = [d[ours_f] for d in placement[impl].values() if ours_f in d]
                if not runs:
                    cells += ["n/a", "n/a"]
                    continue
                lo, med, hi = min(runs), statistics.median(runs), max(runs)
                stats[impl] = (lo, med)
                slow = sum(1 for x in runs if x > 1.3 * lo)
                cells += [f"{lo:.0f} / {med:.0f} / {hi:.0f}", f"{hi / lo:.2f} ({slow} of {len(runs)})"]
            # ours / CasADi-C of Pinocchio's graphs over the processes: robust where single processes are not
            o, c = stats.get("ours"), stats.get("pincasadi")
            cells += [f"{fmt_r(div(o[1], c[1]))} / {fmt_r(div(o[0], c[0]))}" if o and c else "n/a",
                      "—" if target is None or not (o and c) else met(div(o[0], c[0]), target)]
            prow.append(cells)
        pheader = ["function", "ours min / median / max ns", "ours max / min (runs > 1.3 × min)",
                   "CasADi-C (Pinocchio's)", "max / min (slow)", "CasADi-C (ours)", "max / min (slow)",
                   "ours / CasADi-C (Pinocchio's): medians / fastest", "goal 0.5 (fastest)"]
        pads = sorted({n for v in placement.values() for n in v})
        step = pads[1] - pads[0] if len(pads) > 1 else 0
        out += [f"Placement spread: one fresh process per position of the outputs on the heap ({len(pads)} positions: "
                f"{pads[0]}–{pads[-1]} bytes allocated just before them, step {step}; `BENCH_OUT_PAD`), the "
                "implementations alternated; each number is the harness's median of 31 loops. Goal for ours: max / min "
                "≤ 1.10. The last columns compare ours with CasADi-C of Pinocchio's graphs over these processes (the "
                "ratio of the medians and of the fastest processes): on a VM where some processes run slow as a whole, "
                "steadier than the timing rounds above.", "", md_table(pheader, prow), ""]

    # details
    det = ["## Details", "", "Per-round medians (ns per call):", ""]
    all_f = sorted({f for i in IMPLS for r in rounds[i] for f in r})
    hdr = ["implementation", "function"] + [f"round {k + 1}" for k in range(max((len(v) for v in rounds.values()), default=0))] + ["instr/call", "of which libm"]
    drows = []
    for impl in IMPLS:
        for f in sorted({f for r in rounds[impl] for f in r} | set(instr[impl])):
            drows.append([LABEL[impl], f] + [fmt_ns(r.get(f)) for r in rounds[impl]] +
                         [""] * (len(hdr) - 4 - len(rounds[impl])) + [fmt_i(instr[impl].get(f)), fmt_i(instr_libm[impl].get(f))])
    det += [md_table(hdr, drows), "", "Stages (seconds):", ""]
    det += [md_table(["stage", "status", "s", "note"], [[k, v[0], v[1], v[2].replace("|", "/")] for k, v in status.items()]), ""]
    del all_f

    text = "\n".join(out)
    print(text)
    table_path.write_text(text + "\n" + "\n".join(det) + "\n")
    return 3 if disagree else 0


if __name__ == "__main__":
    sys.exit(main())
