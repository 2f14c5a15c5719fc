#!/usr/bin/env python3
"""Learning curves before and after the learner's speed-up, 3 seeds each: are they the same?

    python3 trainer/results/learner_speedup_curves/compare.py

Reads old_seed{1,2,3}.csv (trainer at 409206a: matrixmultiply, 1024-row blocks) and new_seed{1,2,3}.csv (gemm
with AVX-512, 256-row blocks, fused bias + ELU, agents in parallel), each the progress.csv of
`trainer train --out DIR seed=S max_iterations=50` (CPU preset). Writes summary.json and curves.svg next to this
file. Standard library only.
"""
import csv
import json
import math
import os
import statistics

HERE = os.path.dirname(os.path.abspath(__file__))
SEEDS = (1, 2, 3)
METRICS = ("leg/mean_step_reward", "arm/mean_step_reward", "mean_episode_length", "leg/action_std")
LAST = 10  # the final iterations averaged per seed


def load(version, seed):
    with open(os.path.join(HERE, f"{version}_seed{seed}.csv")) as f:
        return list(csv.DictReader(f))


def welch(a, b):
    """Welch's t statistic and its degrees of freedom."""
    va, vb = statistics.variance(a) / len(a), statistics.variance(b) / len(b)
    if va + vb == 0:
        return 0.0, float("inf")
    t = (statistics.mean(a) - statistics.mean(b)) / math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    return t, df


def t_two_sided_p(t, df):
    """P(|T| ≥ |t|) for Student's t with df degrees of freedom (Simpson's rule on the density)."""
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    f = lambda x: c * (1 + x * x / df) ** (-(df + 1) / 2)
    a, n = abs(t), 20000
    h = a / n
    inner = f(0) + f(a) + sum((4 if i % 2 else 2) * f(i * h) for i in range(1, n))
    return max(0.0, 1 - 2 * inner * h / 3)


runs = {v: {s: load(v, s) for s in SEEDS} for v in ("old", "new")}
iterations = min(len(r) for v in runs.values() for r in v.values())
summary = {"iterations": iterations, "seeds": list(SEEDS), "final_window": LAST, "metrics": {}}
for m in METRICS:
    per_seed = {v: [statistics.mean(float(row[m]) for row in runs[v][s][iterations - LAST:iterations]) for s in SEEDS] for v in runs}
    t, df = welch(per_seed["old"], per_seed["new"])
    # Seed-mean curves: the gap between old and new at each iteration, and the seeds' spread.
    gaps, spreads = [], []
    for i in range(iterations):
        old = [float(runs["old"][s][i][m]) for s in SEEDS]
        new = [float(runs["new"][s][i][m]) for s in SEEDS]
        gaps.append(abs(statistics.mean(old) - statistics.mean(new)))
        spreads.append(math.sqrt((statistics.variance(old) + statistics.variance(new)) / 2))
    summary["metrics"][m] = {
        "final_mean_old": statistics.mean(per_seed["old"]),
        "final_std_old": statistics.stdev(per_seed["old"]),
        "final_mean_new": statistics.mean(per_seed["new"]),
        "final_std_new": statistics.stdev(per_seed["new"]),
        "welch_t": t,
        "welch_df": df,
        "welch_p_two_sided": t_two_sided_p(t, df),
        "curve_gap_mean": statistics.mean(gaps),
        "curve_gap_max": max(gaps),
        "seed_std_mean": statistics.mean(spreads),
    }
learn = {v: statistics.mean(float(row["learning_time_s"]) for s in SEEDS for row in runs[v][s][1:]) for v in runs}
summary["mean_learning_time_s"] = learn
summary["note"] = "old and new ran side by side (same seed at the same time) on a 2-core VM loaded by other builds; times compare the two, not the machine"
with open(os.path.join(HERE, "summary.json"), "w") as f:
    json.dump(summary, f, indent=2)
    f.write("\n")

# Figure: seed mean ± std of each metric, old (grey) and new (blue), one panel per metric.
W, H, PAD = 460, 220, 46
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{2 * H}" font-family="sans-serif" font-size="11">',
       f'<rect width="{2 * W}" height="{2 * H}" fill="white"/>']
for k, m in enumerate(METRICS):
    ox, oy = (k % 2) * W, (k // 2) * H
    series = {}
    for v in runs:
        cols = [[float(runs[v][s][i][m]) for s in SEEDS] for i in range(iterations)]
        series[v] = [(statistics.mean(c), statistics.stdev(c)) for c in cols]
    lo = min(mu - sd for v in series for mu, sd in series[v])
    hi = max(mu + sd for v in series for mu, sd in series[v])
    hi = hi if hi > lo else lo + 1
    x = lambda i: ox + PAD + (W - 1.5 * PAD) * i / max(iterations - 1, 1)
    y = lambda val: oy + H - PAD + (val - lo) / (hi - lo) * -(H - 1.6 * PAD)
    svg.append(f'<text x="{ox + PAD}" y="{oy + 16}">{m} (mean ± std over seeds {SEEDS[0]}–{SEEDS[-1]})</text>')
    svg.append(f'<rect x="{ox + PAD}" y="{oy + 0.6 * PAD}" width="{W - 1.5 * PAD}" height="{H - 1.6 * PAD}" fill="none" stroke="#999"/>')
    svg.append(f'<text x="{ox + 4}" y="{y(hi) + 4:.1f}">{hi:.3g}</text><text x="{ox + 4}" y="{y(lo):.1f}">{lo:.3g}</text>')
    svg.append(f'<text x="{ox + PAD}" y="{oy + H - PAD + 14}">1</text><text x="{x(iterations - 1) - 10:.1f}" y="{oy + H - PAD + 14}">{iterations}</text>')
    for v, colour in (("old", "#777777"), ("new", "#1f5fbf")):
        band = [(x(i), y(mu + sd)) for i, (mu, sd) in enumerate(series[v])] + [(x(i), y(mu - sd)) for i, (mu, sd) in reversed(list(enumerate(series[v])))]
        svg.append('<polygon fill="%s" fill-opacity="0.18" stroke="none" points="%s"/>' % (colour, " ".join(f"{a:.1f},{b:.1f}" for a, b in band)))
        svg.append('<polyline fill="none" stroke="%s" stroke-width="1.6" points="%s"/>' % (colour, " ".join(f"{x(i):.1f},{y(mu):.1f}" for i, (mu, _) in enumerate(series[v]))))
    svg.append(f'<text x="{ox + W - 170}" y="{oy + H - PAD - 8}" fill="#777777">before (409206a)</text><text x="{ox + W - 80}" y="{oy + H - PAD - 8}" fill="#1f5fbf">after</text>')
svg.append("</svg>")
with open(os.path.join(HERE, "curves.svg"), "w") as f:
    f.write("\n".join(svg) + "\n")

for m, s in summary["metrics"].items():
    print(f"{m}: final {LAST} its old {s['final_mean_old']:.4f} ± {s['final_std_old']:.4f}, new {s['final_mean_new']:.4f} ± {s['final_std_new']:.4f}, Welch t {s['welch_t']:.2f} (df {s['welch_df']:.1f}, p {s['welch_p_two_sided']:.3f}); seed-mean curves differ by {s['curve_gap_mean']:.4f} on average (max {s['curve_gap_max']:.4f}), seeds' std {s['seed_std_mean']:.4f} on average")
print("mean learning time per iteration (s):", {k: round(v, 2) for k, v in learn.items()})
