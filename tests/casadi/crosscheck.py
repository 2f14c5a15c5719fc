#!/usr/bin/env python3
"""Cross-check our exported expression graphs with CasADi (and make the C baseline).

Run from anywhere (paths are resolved against the repository root):

    tests/casadi/run.sh                                   # installs casadi if missing, then runs this
    .venv/bin/python tests/casadi/crosscheck.py           # export, build, evaluate, compare, table
    .venv/bin/python tests/casadi/crosscheck.py --graphs /tmp/g      # reuse graphs exported before
    .venv/bin/python tests/casadi/crosscheck.py --c-out /tmp/casadi_c  # + CasADi C, compiled

What it does
------------
1. `cargo xtask export-graphs URDF --out DIR` (into a temporary directory unless
   --graphs DIR is given) writes DIR/<function>.json per generated function.  Each
   graph is rebuilt node for node as a CasADi SX expression (one SX.sym vector per
   input argument; const, input, neg, sin, cos, sqrt, add, sub, mul, div mapped to
   the SX operation of the same name) and wrapped as
   casadi.Function(name, [q, v, ...], [out, ...]), every output dense, rows x cols;
   a vector output (rows or cols == 1) is a column vector.
2. Every function is evaluated by CasADi at --states random states (seeded numpy:
   base position uniform in [-1, 1]^3, a uniformly random unit quaternion, joint
   angles uniform in [-1, 1] rad, v, a, tau standard normal) and compared with
       cargo xtask eval  (centroidal_map, centroidal_map_time_variation,
                          centroidal_momentum, center_of_mass, mass_matrix, rnea,
                          aba; centroidal_map_and_time_variation = the first two)
       Pinocchio         (<frame>_position / _velocity / _jacobian: placement,
                          velocity, Jacobian LOCAL_WORLD_ALIGNED of the link frame
                          <frame>; velocity = [origin velocity; angular velocity])
   Error metric per function and state (all outputs flattened together):
       err = max|x - y| / max(max|y|, 1e-300)    (y = the reference)
   a function passes if its worst err over all states is <= --threshold (1e-12).
3. Prints CasADi's own size of every function: f.n_instructions() and the number of
   floating-point operations, counted from the opcodes f.instruction_id(k) (every
   instruction except OP_INPUT, OP_OUTPUT, OP_CONST), next to our op_counts.total.
   CasADi simplifies while the SX is built (x*0 -> 0, x*1 -> x, x+x -> twice(x),
   x-x -> 0, constant folding, ...), so its count is ours minus those, never more
   (a larger count would mean the node sharing was lost and is reported).  Also
   checked: op_counts in the JSON equals the count of the node list.
   Column `cse` is the flop count after casadi.cse() (CasADi's own common
   subexpression elimination): below `flops` means our hash-consing missed sharing.
4. With --c-out DIR: casadi.CodeGenerator writes DIR/<function>.c and DIR/<function>.h
   (with_header) per function, each compiled with `gcc -O3 -march=native -c`
   (timed, --jobs at a time), then linked into DIR/<function>.so and loaded back with
   casadi.external to check that the compiled C gives the same numbers as the
   reference (same metric and threshold).  See README.md for the C API.

Exit status 0 only if every function passes all of its checks (values; op_counts
consistency; with --c-out, C generation, compilation and the compiled values).
The last line is `casadi crosscheck: N passed, M failed`, counting functions.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import numpy as np

try:
    import casadi as ca
except ImportError:  # pragma: no cover - message for a venv without casadi
    sys.exit("casadi is not installed: .venv/bin/pip install -r tests/casadi/requirements.txt "
             "(or run tests/casadi/run.sh)")

REPO = Path(__file__).resolve().parents[2]
DEFAULT_URDF = "robots/humanoid.urdf"

# Functions checked against `cargo xtask eval`: function -> {output name: eval key}.
EVAL_KEYS = {
    "centroidal_map": {"out": "centroidal_map"},
    "centroidal_map_time_variation": {"out": "centroidal_map_time_variation"},
    "centroidal_map_and_time_variation": {"map": "centroidal_map",
                                          "rate": "centroidal_map_time_variation"},
    "centroidal_momentum": {"out": "centroidal_momentum"},
    "center_of_mass": {"out": "center_of_mass"},
    "mass_matrix": {"out": "mass_matrix"},
    "rnea": {"out": "rnea"},
    "aba": {"out": "aba"},
}
# Functions checked against Pinocchio: <frame>_<suffix>.
FRAME_SUFFIXES = ("position", "velocity", "jacobian")

NODE_ARITY = {"neg": 1, "sin": 1, "cos": 1, "sqrt": 1, "add": 2, "sub": 2, "mul": 2, "div": 2}

# CasADi opcodes, for the flop breakdown.  Everything that is not INPUT / OUTPUT /
# CONST (/ PARAMETER) counts as one floating-point operation.
NON_FLOP_OPS = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}
OP_CLASSES = {
    "add": {ca.OP_ADD, ca.OP_SUB, ca.OP_TWICE},   # twice(x) = x + x
    "mul": {ca.OP_MUL, ca.OP_SQ},                  # sq(x) = x * x
    "div": {ca.OP_DIV, ca.OP_INV},
    "neg": {ca.OP_NEG},
    "trig": {ca.OP_SIN, ca.OP_COS, ca.OP_TAN},
    "sqrt": {ca.OP_SQRT},
}
OP_NAMES = {getattr(ca, k): k[3:].lower() for k in dir(ca) if k.startswith("OP_")}


class CheckError(Exception):
    pass


# --------------------------------------------------------------------------
# cargo xtask
# --------------------------------------------------------------------------


def cargo(*args: str) -> str:
    cmd = ["cargo", *args]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    if proc.returncode != 0:
        tail = "\n".join(proc.stderr.strip().splitlines()[-15:])
        raise CheckError(f"`{' '.join(cmd)}` failed (exit {proc.returncode}):\n{tail}")
    return proc.stdout


# --------------------------------------------------------------------------
# Graphs -> CasADi
# --------------------------------------------------------------------------


def load_graphs(directory: Path) -> dict[str, dict]:
    files = sorted(directory.glob("*.json"))
    if not files:
        raise CheckError(f"no graphs (*.json) in {directory}")
    graphs = {}
    for path in files:
        with open(path) as fh:
            g = json.load(fh)
        for key in ("name", "inputs", "outputs", "nodes", "op_counts"):
            if key not in g:
                raise CheckError(f"{path}: missing key `{key}`")
        if g["name"] in graphs:
            raise CheckError(f"{path}: function `{g['name']}` exported twice")
        graphs[g["name"]] = g
    return graphs


def json_op_counts(g: dict) -> dict:
    """op_counts recomputed from the node list, in op_counts' own categories."""
    c = Counter(node[0] for node in g["nodes"])
    out = {"add": c["add"] + c["sub"], "mul": c["mul"], "div": c["div"], "neg": c["neg"],
           "trig": c["sin"] + c["cos"], "sqrt": c["sqrt"]}
    out["total"] = sum(out.values())
    return out


def live_ops(g: dict) -> int:
    """Number of operation nodes reachable from the outputs."""
    nodes = g["nodes"]
    seen = [False] * len(nodes)
    stack = [i for out in g["outputs"] for i in out[3]]
    count = 0
    while stack:
        i = stack.pop()
        if seen[i]:
            continue
        seen[i] = True
        node = nodes[i]
        if node[0] in NODE_ARITY:
            count += 1
            stack.extend(node[1:])
    return count


def build_function(g: dict) -> ca.Function:
    """The graph as a CasADi SX Function, node for node."""
    name = g["name"]
    syms = [ca.SX.sym(arg, int(n)) for arg, n in g["inputs"]]
    elems = [[s[k] for k in range(s.numel())] for s in syms]
    vals: list = [None] * len(g["nodes"])
    for i, node in enumerate(g["nodes"]):
        op = node[0]
        if op == "const":
            vals[i] = ca.SX(float(node[1]))
            continue
        if op == "input":
            arg, k = int(node[1]), int(node[2])
            if not (0 <= arg < len(elems) and 0 <= k < len(elems[arg])):
                raise CheckError(f"{name}: node {i}: input ({arg}, {k}) out of range")
            vals[i] = elems[arg][k]
            continue
        arity = NODE_ARITY.get(op)
        if arity is None or len(node) != 1 + arity:
            raise CheckError(f"{name}: node {i}: unknown node {node!r}")
        if not all(isinstance(a, int) and 0 <= a < i for a in node[1:]):
            raise CheckError(f"{name}: node {i}: operand not before it (not topological): {node!r}")
        a = vals[node[1]]
        if op == "neg":
            vals[i] = -a
        elif op == "sin":
            vals[i] = ca.sin(a)
        elif op == "cos":
            vals[i] = ca.cos(a)
        elif op == "sqrt":
            vals[i] = ca.sqrt(a)
        else:
            b = vals[node[2]]
            if op == "add":
                vals[i] = a + b
            elif op == "sub":
                vals[i] = a - b
            elif op == "mul":
                vals[i] = a * b
            else:
                vals[i] = a / b
    outs = []
    for oname, rows, cols, ids in g["outputs"]:
        if len(ids) != rows * cols or not all(0 <= i < len(vals) for i in ids):
            raise CheckError(f"{name}: output {oname}: bad node list")
        flat = ca.vertcat(*[vals[i] for i in ids])  # row-major
        if rows == 1 or cols == 1:
            m = flat  # column vector
        else:
            m = ca.reshape(flat, cols, rows).T  # reshape is column-major
        outs.append(ca.densify(m))
    return ca.Function(name, syms, outs, [arg for arg, _ in g["inputs"]],
                       [o[0] for o in g["outputs"]])


def casadi_size(f: ca.Function) -> dict:
    ops = Counter(f.instruction_id(k) for k in range(f.n_instructions()))
    size = {"instructions": f.n_instructions(), "nodes": f.n_nodes()}
    other = 0
    classified = set().union(*OP_CLASSES.values())
    for cls, codes in OP_CLASSES.items():
        size[cls] = sum(ops[c] for c in codes)
    for code, n in ops.items():
        if code not in NON_FLOP_OPS and code not in classified:
            other += n
    size["other"] = other
    size["other_ops"] = sorted(OP_NAMES.get(c, str(c)) for c in ops
                               if c not in NON_FLOP_OPS and c not in classified)
    size["flops"] = sum(size[c] for c in OP_CLASSES) + other
    return size


def cse_flops(f: ca.Function) -> int | None:
    if not hasattr(ca, "cse"):
        return None
    syms = f.sx_in()
    outs = ca.cse(f.call(syms))
    g = ca.Function(f.name() + "_cse", syms, outs)
    return casadi_size(g)["flops"]


# --------------------------------------------------------------------------
# States and references
# --------------------------------------------------------------------------


def sample_states(n: int, nq: int, nv: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    quat = rng.standard_normal((n, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)  # uniform on S^3, (x, y, z, w)
    q = np.hstack([rng.uniform(-1.0, 1.0, (n, 3)), quat, rng.uniform(-1.0, 1.0, (n, nq - 7))])
    return {
        "q": q,
        "v": rng.standard_normal((n, nv)),
        "a": rng.standard_normal((n, nv)),
        "tau": rng.standard_normal((n, nv)),
    }


def eval_reference(urdf: str, states: dict, workdir: Path) -> list[dict]:
    path = workdir / "states.json"
    with open(path, "w") as fh:
        json.dump({k: v.tolist() for k, v in states.items()}, fh)
    out = json.loads(cargo("xtask", "eval", urdf, "--states", str(path)))
    if len(out) != len(states["q"]):
        raise CheckError(f"cargo xtask eval returned {len(out)} results for {len(states['q'])} states")
    return out


class PinFrames:
    """Frame placement / velocity / Jacobian (LOCAL_WORLD_ALIGNED) from Pinocchio."""

    def __init__(self, urdf: Path, nq: int, nv: int):
        import pinocchio as pin
        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
        if self.model.nq != nq or self.model.nv != nv:
            raise CheckError(f"Pinocchio model has nq={self.model.nq}, nv={self.model.nv}, the graphs "
                             f"nq={nq}, nv={nv} (continuous joints are not supported here)")
        self.data = self.model.createData()
        self.cache_key = None

    def frame_id(self, frame: str) -> int:
        pin = self.pin
        if not self.model.existFrame(frame, pin.BODY):
            raise CheckError(f"Pinocchio has no link frame `{frame}`")
        return self.model.getFrameId(frame, pin.BODY)

    def value(self, what: str, frame: str, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        pin, model, data = self.pin, self.model, self.data
        fid = self.frame_id(frame)
        key = (q.tobytes(), v.tobytes())
        if key != self.cache_key:
            pin.forwardKinematics(model, data, q, v)
            pin.updateFramePlacements(model, data)
            pin.computeJointJacobians(model, data, q)
            self.cache_key = key
        if what == "position":
            return data.oMf[fid].translation.copy()
        if what == "velocity":
            return pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector.copy()
        return pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED).copy()


    def body_placements(self, q: np.ndarray) -> np.ndarray:
        """Every joint frame's world placement (Pinocchio's oMi: the free flyer = our base, then the joints in
        order), one row each: rotation row-major (9) and translation (3), as `body_placements`."""
        pin, model, data = self.pin, self.model, self.data
        pin.forwardKinematics(model, data, q)
        self.cache_key = None
        rows = [np.concatenate([data.oMi[j].rotation.ravel(), data.oMi[j].translation]) for j in range(1, model.njoints)]
        return np.array(rows)


def rel_err(x: np.ndarray, y: np.ndarray) -> float:
    x, y = np.asarray(x, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape or not np.all(np.isfinite(x)):
        return math.inf
    return float(np.max(np.abs(x - y), initial=0.0) / max(np.max(np.abs(y), initial=0.0), 1e-300))


def evaluate(f: ca.Function, g: dict, states: dict) -> list[list[np.ndarray]]:
    """values[state][output] as rows x cols (vectors: flat) numpy arrays, row-major."""
    n = len(states["q"])
    fm = f.map(n)
    args = []
    for arg, length in g["inputs"]:
        x = states[arg]
        if x.shape[1] != length:
            raise CheckError(f"{g['name']}: input {arg} has length {length}, states {x.shape[1]}")
        args.append(ca.DM(x.T))
    res = fm.call(args)
    values = [[] for _ in range(n)]
    for (oname, rows, cols, _), r in zip(g["outputs"], res):
        r = np.array(r.full())
        if rows == 1 or cols == 1:
            for s in range(n):
                values[s].append(r[:, s].copy())
        else:
            for s in range(n):
                values[s].append(r[:, s * cols:(s + 1) * cols].copy())
    return values


def references(g: dict, states: dict, ours: list[dict], pinf: PinFrames | None):
    """ref[state][output] in the same layout as `evaluate`, and a label for the source."""
    name, n = g["name"], len(states["q"])
    if name in EVAL_KEYS:
        keys = EVAL_KEYS[name]
        refs = []
        for s in range(n):
            row = []
            for oname, rows, cols, _ in g["outputs"]:
                if oname not in keys:
                    raise CheckError(f"{name}: unexpected output `{oname}`")
                y = np.array(ours[s][keys[oname]], dtype=float)
                if y.size != rows * cols:
                    raise CheckError(f"{name}.{oname}: eval gives {y.shape}, graph {rows}x{cols}")
                row.append(y.reshape(rows, cols) if rows > 1 and cols > 1 else y.ravel())
            refs.append(row)
        return refs, "xtask eval"
    if name == "physics_terms":
        # M and RNEA from xtask eval (the reference algorithms), placements and contact positions from Pinocchio.
        if pinf is None:
            raise CheckError(f"{name}: needs Pinocchio (not importable)")
        frames = g.get("contact_frames")
        if frames is None:
            raise CheckError(f"{name}: the graph does not list its contact_frames")
        refs = []
        for s in range(n):
            q, v = states["q"][s], states["v"][s]
            parts = {"mass": np.array(ours[s]["mass_matrix"], dtype=float),
                     "tau": np.array(ours[s]["rnea"], dtype=float).ravel(),
                     "placements": pinf.body_placements(q)}
            if frames:
                parts["contact_positions"] = np.array([pinf.value("position", f, q, v) for f in frames])
            row = []
            for oname, rows, cols, _ in g["outputs"]:
                if oname not in parts:
                    raise CheckError(f"{name}: unexpected output `{oname}`")
                row.append(parts[oname])
            refs.append(row)
        return refs, "xtask eval + pinocchio"
    if name == "body_placements":
        if pinf is None:
            raise CheckError(f"{name}: needs Pinocchio (not importable)")
        return [[pinf.body_placements(states["q"][s])] for s in range(n)], "pinocchio"
    frame, _, what = name.rpartition("_")
    if what in FRAME_SUFFIXES and frame:
        if pinf is None:
            raise CheckError(f"{name}: needs Pinocchio (not importable)")
        if len(g["outputs"]) != 1:
            raise CheckError(f"{name}: expected one output")
        return [[pinf.value(what, frame, states["q"][s], states["v"][s])] for s in range(n)], "pinocchio"
    raise CheckError(f"{name}: no reference known for this function")


def worst_error(values, refs) -> tuple[float, int]:
    worst, at = 0.0, -1
    for s, (xs, ys) in enumerate(zip(values, refs)):
        x = np.concatenate([np.ravel(a) for a in xs])
        y = np.concatenate([np.ravel(b) for b in ys])
        e = rel_err(x, y)
        if not e <= worst:
            worst, at = e, s
    return worst, at


# --------------------------------------------------------------------------
# C code generation
# --------------------------------------------------------------------------


def generate_c(f: ca.Function, cdir: Path) -> Path:
    cg = ca.CodeGenerator(f"{f.name()}.c", {"with_header": True})
    cg.add(f)
    cg.generate(str(cdir) + os.sep)
    return cdir / f"{f.name()}.c"


def compile_c(cfile: Path, cc: str) -> tuple[float, str | None]:
    obj = cfile.with_suffix(".o")
    cmd = [cc, "-O3", "-march=native", "-c", str(cfile), "-o", str(obj)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        return dt, f"`{' '.join(cmd)}` failed:\n" + "\n".join(proc.stderr.splitlines()[-10:])
    # The object is position independent enough for a shared library on the usual
    # PIE-by-default toolchains; link it as is, recompile with -fPIC only if needed.
    so = cfile.with_suffix(".so")
    link = subprocess.run([cc, "-shared", str(obj), "-o", str(so), "-lm"], capture_output=True, text=True)
    if link.returncode != 0:
        pic = subprocess.run([cc, "-O3", "-march=native", "-fPIC", "-shared", str(cfile), "-o", str(so), "-lm"],
                             capture_output=True, text=True)
        if pic.returncode != 0:
            return dt, "linking a shared library failed:\n" + "\n".join(pic.stderr.splitlines()[-10:])
        print(f"note: {obj.name} did not link into a shared library; {so.name} was rebuilt with -fPIC")
    return dt, None


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------


def fmt_err(e: float) -> str:
    return "inf" if not math.isfinite(e) else f"{e:.2e}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--urdf", default=DEFAULT_URDF, help=f"robot (default {DEFAULT_URDF}, relative to the repo)")
    ap.add_argument("--graphs", type=Path, help="reuse graphs exported to DIR (skip export-graphs)")
    ap.add_argument("--states", type=int, default=100, help="number of random states (default 100)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threshold", type=float, default=1e-12)
    ap.add_argument("--c-out", type=Path, help="generate CasADi C into DIR and compile it")
    ap.add_argument("--cc", default="gcc", help="C compiler for --c-out (default gcc)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel compiles")
    ap.add_argument("--functions", help="comma-separated subset of the functions")
    args = ap.parse_args()
    if args.states < 1:
        ap.error("--states must be positive")

    urdf = args.urdf
    urdf_path = Path(urdf) if Path(urdf).is_absolute() else REPO / urdf
    print(f"casadi {ca.__version__}, numpy {np.__version__}, robot {urdf}, "
          f"{args.states} states (seed {args.seed}), threshold {args.threshold:g}")

    failures: dict[str, list[str]] = {}
    t_start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="casadi_xcheck_") as tmp:
        tmp = Path(tmp)
        try:
            cargo("build", "--quiet", "--release", "--package", "xtask")
            if args.graphs is not None:
                gdir = args.graphs
            else:
                gdir = tmp / "graphs"
                cargo("xtask", "export-graphs", urdf, "--out", str(gdir))
            graphs = load_graphs(gdir)
        except CheckError as e:
            print(f"error: {e}")
            print("casadi crosscheck: 0 passed, 1 failed")
            return 1
        if args.functions:
            wanted = [s.strip() for s in args.functions.split(",") if s.strip()]
            missing = [w for w in wanted if w not in graphs]
            if missing:
                print(f"error: no graph for {', '.join(missing)}")
                print(f"casadi crosscheck: 0 passed, {len(missing)} failed")
                return 1
            graphs = {w: graphs[w] for w in wanted}
        names = sorted(graphs)

        lengths = {}
        for g in graphs.values():
            for arg, n in g["inputs"]:
                if arg not in ("q", "v", "a", "tau"):
                    print(f"error: {g['name']}: unknown input `{arg}` (expected q, v, a, tau)")
                    print(f"casadi crosscheck: 0 passed, {len(names)} failed")
                    return 1
                if lengths.setdefault(arg, n) != n:
                    print(f"error: input `{arg}` has length {n} in {g['name']}, {lengths[arg]} elsewhere")
                    print(f"casadi crosscheck: 0 passed, {len(names)} failed")
                    return 1
        nq = lengths.get("q")
        if nq is None or nq < 7:
            print("error: no graph has an input `q` of a floating base (nq >= 7)")
            print(f"casadi crosscheck: 0 passed, {len(names)} failed")
            return 1
        nv = lengths.get("v", lengths.get("a", lengths.get("tau", nq - 1)))
        states = sample_states(args.states, nq, nv, args.seed)

        # Build the CasADi functions.
        t0 = time.perf_counter()
        funcs: dict[str, ca.Function] = {}
        for name in names:
            g = graphs[name]
            if json_op_counts(g) != {k: g["op_counts"].get(k) for k in json_op_counts(g)}:
                failures.setdefault(name, []).append(
                    f"op_counts {g['op_counts']} != node list {json_op_counts(g)}")
            try:
                funcs[name] = build_function(g)
            except CheckError as e:
                failures.setdefault(name, []).append(str(e))
        t_build = time.perf_counter() - t0

        # References.
        t0 = time.perf_counter()
        try:
            ours = eval_reference(urdf, states, tmp)
        except CheckError as e:
            print(f"error: {e}")
            ours = None
        try:
            pinf = PinFrames(urdf_path, nq, nv)
        except ImportError:
            pinf = None
        except CheckError as e:
            print(f"error: {e}")
            pinf = None

        # Compare.
        results = {}
        for name, f in funcs.items():
            g = graphs[name]
            try:
                if ours is None and name in EVAL_KEYS:
                    raise CheckError("no `cargo xtask eval` output")
                refs, source = references(g, states, ours, pinf)
                values = evaluate(f, g, states)
                err, at = worst_error(values, refs)
                results[name] = {"source": source, "err": err, "at": at, "refs": refs}
                if not err <= args.threshold:
                    failures.setdefault(name, []).append(
                        f"error {fmt_err(err)} > {args.threshold:g} (state {at}, vs {source})")
            except CheckError as e:
                failures.setdefault(name, []).append(str(e))
        t_eval = time.perf_counter() - t0

        # Sizes.
        t0 = time.perf_counter()
        sizes = {name: casadi_size(f) for name, f in funcs.items()}
        cses = {name: cse_flops(f) for name, f in funcs.items()}
        t_size = time.perf_counter() - t0

        # C.
        cinfo = {}
        t_c = 0.0
        if args.c_out is not None:
            t0 = time.perf_counter()
            cdir = args.c_out.resolve()
            cdir.mkdir(parents=True, exist_ok=True)
            cfiles = {}
            for name, f in funcs.items():
                try:
                    cfiles[name] = generate_c(f, cdir)
                    cinfo[name] = {"lines": sum(1 for _ in open(cfiles[name]))}
                except Exception as e:  # CasADi raises RuntimeError
                    failures.setdefault(name, []).append(f"C generation failed: {e}")
            t_gen = time.perf_counter() - t0
            if shutil.which(args.cc) is None:
                for name in cfiles:
                    failures.setdefault(name, []).append(f"no C compiler `{args.cc}`")
                cfiles = {}
            t1 = time.perf_counter()
            with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
                futs = {name: pool.submit(compile_c, path, args.cc) for name, path in cfiles.items()}
                for name, fut in futs.items():
                    dt, err = fut.result()
                    cinfo[name]["compile_s"] = dt
                    if err:
                        failures.setdefault(name, []).append(err)
                        continue
                    if name not in results:
                        continue
                    try:
                        ext = ca.external(name, str(cfiles[name].with_suffix(".so")))
                        values = evaluate(ext, graphs[name], states)
                        e, at = worst_error(values, results[name]["refs"])
                        cinfo[name]["err"] = e
                        if not e <= args.threshold:
                            failures.setdefault(name, []).append(
                                f"compiled C: error {fmt_err(e)} > {args.threshold:g} (state {at})")
                    except Exception as e:
                        failures.setdefault(name, []).append(f"loading the compiled C failed: {e}")
            t_compile_wall = time.perf_counter() - t1
            t_c = time.perf_counter() - t0

    # ---- report -----------------------------------------------------------
    print()
    hdr = (f"{'function':36} {'ours':>6} {'live':>6} {'instr':>6} {'flops':>6} {'diff':>5} {'cse':>6}  "
           f"{'add':>5} {'mul':>5} {'div':>4} {'neg':>4} {'trig':>4} {'sqrt':>4}  {'worst err':>9}  ref")
    if cinfo:
        hdr += f"          {'C lines':>7} {'gcc s':>6} {'C err':>9}"
    print(hdr)
    print("-" * len(hdr))
    tot = Counter()
    for name in names:
        g = graphs[name]
        s = sizes.get(name)
        r = results.get(name)
        ourtot = g["op_counts"].get("total", -1)
        live = live_ops(g)
        line = f"{name:36} {ourtot:6d} {live:6d} "
        if s:
            diff = s["flops"] - ourtot
            cse = cses.get(name)
            line += (f"{s['instructions']:6d} {s['flops']:6d} {diff:+5d} "
                     f"{(cse if cse is not None else -1):6d}  "
                     f"{s['add']:5d} {s['mul']:5d} {s['div']:4d} {s['neg']:4d} {s['trig']:4d} {s['sqrt']:4d}  ")
            tot.update({"ours": ourtot, "live": live, "instr": s["instructions"], "flops": s["flops"]})
            if s["other"]:
                line += f"(+{s['other']} other: {','.join(s['other_ops'])}) "
            if s["flops"] > live:
                failures.setdefault(name, []).append(
                    f"CasADi counts {s['flops']} flops > our {live} live operations: sharing lost?")
        else:
            line += f"{'-':>6} {'-':>6} {'-':>5} {'-':>6}  " + " " * 34
        if r:
            line += f"{fmt_err(r['err']):>9}  {r['source']:10}"
        else:
            line += f"{'-':>9}  {'-':10}"
        c = cinfo.get(name)
        if c:
            line += f" {c.get('lines', 0):7d} {c.get('compile_s', float('nan')):6.2f} " \
                    f"{fmt_err(c['err']) if 'err' in c else '-':>9}"
        print(line + ("" if name not in failures else "  FAIL"))
    print("-" * len(hdr))
    print(f"{'total':36} {tot['ours']:6d} {tot['live']:6d} {tot['instr']:6d} {tot['flops']:6d} "
          f"{tot['flops'] - tot['ours']:+5d}")
    print()
    print("ours = op_counts.total of the export; live = those reachable from the outputs;")
    print("instr = f.n_instructions() (incl. inputs, outputs, constants); flops = instructions "
          "other than OP_INPUT/OP_OUTPUT/OP_CONST;")
    print("diff = flops - ours (CasADi's construction-time simplifications); cse = flops after casadi.cse();")
    print("add includes sub and twice, mul includes sq; worst err = max over states of "
          "max|casadi - ref| / max|ref|.")
    if args.c_out is not None:
        total_c = sum(c.get("compile_s", 0.0) for c in cinfo.values())
        print(f"C: {len(cinfo)} files in {args.c_out} (generated in {t_gen:.1f} s); "
              f"gcc -O3 -march=native -c: {total_c:.1f} s summed, {t_compile_wall:.1f} s wall "
              f"with {args.jobs} jobs (incl. linking .so)")
    print(f"time: build SX {t_build:.1f} s, references + CasADi evaluation {t_eval:.1f} s, "
          f"sizes {t_size:.1f} s" + (f", C {t_c:.1f} s" if args.c_out is not None else "")
          + f", total {time.perf_counter() - t_start:.1f} s")

    if failures:
        print()
        for name in sorted(failures):
            for msg in failures[name]:
                print(f"FAIL {name}: {msg}")
    failed = sum(1 for n in names if n in failures) + sum(1 for n in failures if n not in names)
    passed = len(names) - sum(1 for n in names if n in failures)
    print(f"casadi crosscheck: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
