"""Like-for-like timing of cimt's dry-contact solver against Tamaas' PolonskyKeerRey.

Run from the crate root with a Python that has tamaas and numpy (not a crate dependency):
    OMP_NUM_THREADS=1 python3 examples/contact_vs_tamaas.py [BIN]
BIN is the built example (default: $CARGO_TARGET_DIR/debug/examples/contact_vs_tamaas).

Both solve the same periodic self-affine surface (Tamaas' SurfaceGeneratorFilter with an
Isopowerlaw spectrum, Hurst 0.8, Rq 0.5 um, dx = 1 um) at the same mean pressure, with the same
residual definition: sum p (g - min g) / (sum p * Rq) < tol. Kernel: cimt's periodic
compliance 4/(E' q) equals Tamaas' 2/(E* q) with E* = E'/2.
"""
import json, os, subprocess, sys, tempfile, time
import numpy as np
import tamaas as tm

E_PRIME = 210e9
PRESSURE = 100e6
TOL = 1e-10
DX = 1e-6
RQ = 0.5e-6
binary = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.environ.get("CARGO_TARGET_DIR", "target"), "debug", "examples", "contact_vs_tamaas")
tm.set_log_level(tm.LogLevel.warning)
rows = []
for n in [128, 256, 512]:
    sg = tm.SurfaceGeneratorFilter2D([n, n])
    sg.random_seed = 42
    sg.spectrum = tm.Isopowerlaw2D()
    sg.spectrum.q0, sg.spectrum.q1, sg.spectrum.q2, sg.spectrum.hurst = 4, 4, n // 4, 0.8
    h = np.array(sg.buildSurface(), dtype=np.float64)
    h = (h - h.mean()) * (RQ / h.std())
    L = n * DX
    repeats = 5 if n <= 256 else 2
    best, it, area = 1e300, None, None
    for _ in range(repeats):
        model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [L, L], [n, n])
        model.E, model.nu = E_PRIME / 2, 0.0
        solver = tm.PolonskyKeerRey(model, h, TOL)
        solver.max_iter = 10000
        t0 = time.perf_counter()
        solver.solve(PRESSURE)
        best = min(best, time.perf_counter() - t0)
        p = np.array(model.traction).reshape(n, n)
        area = float((p > 0).mean())
        u = np.array(model.displacement).reshape(n, n)
    g = u - h
    res = float(np.sum(p * (g - g.min())) / (p.sum() * h.std()))
    with tempfile.NamedTemporaryFile(suffix=".f64", delete=False) as f:
        h.astype("<f8").tofile(f)
        path = f.name
    out = subprocess.run([binary, path, str(n), str(DX), str(E_PRIME), str(PRESSURE), str(TOL),
                          str(repeats)], check=True, capture_output=True, text=True).stdout
    os.unlink(path)
    c = json.loads(out)
    rows.append((n, best, area, res, c))
    print(f"n={n}: tamaas {best:.4f} s area {area:.5f} (its residual on our definition {res:.1e}) | "
          f"cimt solve {c['solve_s']:.4f} s (+setup {c['setup_s']:.4f}) iterations {c['iterations']} "
          f"area {c['area']:.5f} residual {c['residual']} | ratio tamaas/cimt {best / c['solve_s']:.2f}",
          flush=True)
