#!/usr/bin/env python3
"""Response surface from a cimt design of experiments.

    cimt doe problems/plans/analytic-doe.toml -o out/doe
    python3 examples/doe_response_surface.py out/doe/results.csv [--objective f] [-o surface.png]

Reads results.csv with the csv module (columns: index, pattern, the variables, the
objectives, margin:<constraint>..., converged, seconds), fits per pattern a full quadratic in
the first two variables (log10 of variables whose range spans more than a decade) by least
squares, prints the fitted minimum and the best evaluated point, and, if matplotlib is
available, draws the evaluated points over the contours of the fitted surface.
Only the standard library is required; numpy and matplotlib are used when present.
"""

import argparse
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = [r for r in reader]
        return reader.fieldnames, rows


def solve(a, b):
    """Least squares a x = b by the normal equations (small systems, no numpy needed)."""
    n = len(a[0])
    m = [[sum(r[i] * r[j] for r in a) for j in range(n)] for i in range(n)]
    v = [sum(r[i] * y for r, y in zip(a, b)) for i in range(n)]
    for c in range(n):  # Gauss-Jordan with partial pivoting
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p], v[c], v[p] = m[p], m[c], v[p], v[c]
        if abs(m[c][c]) < 1e-300:
            raise ValueError("singular fit: too few distinct points")
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
                v[r] -= f * v[c]
    return [v[i] / m[i][i] for i in range(n)]


def basis(x, y):
    return [1.0, x, y, x * x, x * y, y * y]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--objective", default=None, help="objective column (default: the first)")
    ap.add_argument("-o", "--output", default="response_surface.png")
    args = ap.parse_args()

    header, rows = read(args.results)
    start = header.index("pattern") + 1
    end = header.index("converged")
    cols = header[start:end]
    margins = [c for c in cols if c.startswith("margin:")]
    names = [c for c in cols if not c.startswith("margin:")]
    # Variables come before the objectives: a variable column is numeric in every row of
    # some pattern; objectives are the remaining names. The objective is chosen by name.
    objective = args.objective
    candidates = [n for n in names if n in ("f", "g", "mean_friction", "oloa_rms", "flash_temperature_max")]
    if objective is None:
        if not candidates:
            sys.exit("no objective column found; pass --objective NAME")
        objective = candidates[0]
    variables = [n for n in names if n not in candidates and n != objective]
    if len(variables) < 2:
        sys.exit(f"need two variables for a surface, found {variables}")
    vx, vy = variables[:2]

    def value(r, c):
        return float(r[c]) if r[c] != "" else float("nan")

    span = {}
    for c in (vx, vy):
        vals = [value(r, c) for r in rows if r[c] != ""]
        span[c] = min(vals) > 0 and max(vals) / min(vals) > 10.0
    tx = (lambda v: math.log10(v)) if span[vx] else (lambda v: v)
    ty = (lambda v: math.log10(v)) if span[vy] else (lambda v: v)

    patterns = sorted({r["pattern"] for r in rows})
    fits = {}
    for p in patterns:
        pts = [
            (tx(value(r, vx)), ty(value(r, vy)), value(r, objective))
            for r in rows
            if r["pattern"] == p and r["converged"] == "true" and r[objective] != ""
            and all(r[m] == "" or float(r[m]) >= 0.0 for m in margins)
        ]
        pts = [q for q in pts if all(math.isfinite(t) for t in q)]
        if len(pts) < 6:
            print(f"pattern {p or '(none)'}: {len(pts)} feasible points, too few for a quadratic")
            continue
        coef = solve([basis(x, y) for x, y, _ in pts], [z for _, _, z in pts])
        best = min(pts, key=lambda q: q[2])
        # Stationary point of the quadratic c0 + c1 x + c2 y + c3 x^2 + c4 x y + c5 y^2.
        c = coef
        det = 4 * c[3] * c[5] - c[4] ** 2
        if det > 0 and c[3] > 0:
            xs = (c[4] * c[2] - 2 * c[5] * c[1]) / det
            ys = (c[4] * c[1] - 2 * c[3] * c[2]) / det
            zs = sum(a * b for a, b in zip(c, basis(xs, ys)))
            ux = 10 ** xs if span[vx] else xs
            uy = 10 ** ys if span[vy] else ys
            print(f"pattern {p or '(none)'}: fitted minimum {objective} = {zs:.6g} at {vx} = {ux:.6g}, {vy} = {uy:.6g}")
        ux = 10 ** best[0] if span[vx] else best[0]
        uy = 10 ** best[1] if span[vy] else best[1]
        print(f"pattern {p or '(none)'}: best evaluated {objective} = {best[2]:.6g} at {vx} = {ux:.6g}, {vy} = {uy:.6g} ({len(pts)} points)")
        fits[p] = (coef, pts)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        print("matplotlib/numpy not available: no plot")
        return
    fig, axes = plt.subplots(1, max(1, len(fits)), figsize=(6 * max(1, len(fits)), 5), squeeze=False)
    for ax, (p, (coef, pts)) in zip(axes[0], fits.items()):
        xs = np.array([q[0] for q in pts])
        ys = np.array([q[1] for q in pts])
        gx, gy = np.meshgrid(np.linspace(xs.min(), xs.max(), 100), np.linspace(ys.min(), ys.max(), 100))
        gz = sum(c * b for c, b in zip(coef, basis(gx, gy)))
        cs = ax.contourf(gx, gy, gz, levels=20, cmap="viridis")
        fig.colorbar(cs, ax=ax, label=f"fitted {objective}")
        ax.scatter(xs, ys, c="white", edgecolors="black", s=18, label="evaluated")
        ax.set_xlabel(("log10 " if span[vx] else "") + vx)
        ax.set_ylabel(("log10 " if span[vy] else "") + vy)
        ax.set_title(f"pattern {p or '(none)'}")
        ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
