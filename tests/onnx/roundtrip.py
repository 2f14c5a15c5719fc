"""ONNX round trip: the actors exported by multi-agent-ppo (examples/onnx_roundtrip_data.rs) must pass
onnx.checker, use only the documented ops, and give the same actions in onnxruntime as our Rust forward
pass, to atol 1e-5, on the random observations the example wrote.

usage: roundtrip.py <data_dir>      (prints one line per model and a closing 'N passed, N failed' line)
"""
import json
import sys
from pathlib import Path

import numpy as np
import onnx
import onnxruntime as ort

ATOL = 1e-5
ALLOWED_OPS = {"Sub", "Mul", "Gemm", "Elu"}


def check(data_dir: Path, stem: str) -> bool:
    sidecar = json.loads((data_dir / f"{stem}.json").read_text())
    shape = json.loads((data_dir / f"{stem}.shape.json").read_text())
    model_path = data_dir / sidecar["onnx_file"]
    model = onnx.load(str(model_path))
    onnx.checker.check_model(model, full_check=True)
    ops = {n.op_type for n in model.graph.node}
    assert ops <= ALLOWED_OPS, f"unexpected ops {ops - ALLOWED_OPS}"
    assert {"Gemm"} <= ops, "no Gemm in the graph"
    assert model.ir_version == sidecar["ir_version"] == 8
    assert [o.version for o in model.opset_import] == [sidecar["opset"]]
    b, n_obs, n_act = shape["batch"], shape["obs_dim"], shape["action_dim"]
    assert (sidecar["obs_dim"], sidecar["action_dim"]) == (n_obs, n_act)
    obs = np.fromfile(data_dir / f"{stem}.inputs.f32", dtype="<f4").reshape(b, n_obs)
    expected = np.fromfile(data_dir / f"{stem}.expected.f32", dtype="<f4").reshape(b, n_act)
    session = ort.InferenceSession(str(model_path), providers=["CPUExecutionProvider"])
    assert [i.name for i in session.get_inputs()] == [sidecar["input"]]
    assert [o.name for o in session.get_outputs()] == [sidecar["output"]]
    (got,) = session.run([sidecar["output"]], {sidecar["input"]: obs})
    assert got.shape == expected.shape, f"shape {got.shape} vs {expected.shape}"
    err = float(np.max(np.abs(got - expected)))
    # A single row must give the same answer (symbolic batch dimension).
    (one,) = session.run([sidecar["output"]], {sidecar["input"]: obs[:1]})
    err_one = float(np.max(np.abs(one - expected[:1])))
    ok = err <= ATOL and err_one <= ATOL and bool(np.any(np.abs(expected) > 1e-3))
    print(f"{'ok  ' if ok else 'FAIL'} {stem}: {b}×{n_obs} → {n_act}, ops {sorted(ops)}, max |onnxruntime − rust| = {err:.2e} (atol {ATOL})")
    return ok


def main() -> int:
    data_dir = Path(sys.argv[1])
    stems = sorted(p.name[: -len(".shape.json")] for p in data_dir.glob("*.shape.json"))
    if not stems:
        print(f"no exported models in {data_dir}")
        return 1
    results = []
    for stem in stems:
        try:
            results.append(check(data_dir, stem))
        except Exception as e:  # report and count every failure, do not stop at the first
            print(f"FAIL {stem}: {type(e).__name__}: {e}")
            results.append(False)
    passed = sum(results)
    print(f"{passed} passed, {len(results) - passed} failed")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
