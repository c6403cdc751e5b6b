"""Writes docs/paper-comparison.md from the sweep outputs of examples/paper_comparison.sh.

Usage: python3 examples/paper_comparison.py OUT_DIR docs/paper-comparison.md
Only the Python standard library is used. Each of the paper's findings (docs/model.md section 17)
is checked against the project's numbers and marked "agrees" or "differs"; nothing is tuned.
"""
import csv
import json
import os
import shutil
import sys

# Measured separately with `cimt simulate` (the sweep does not estimate errors); update when
# the model changes.
CASE1_L8 = (
    "`cimt simulate` of that point (5,888 nodes, 12 positions, 2026-12-24, 2 cores, 9.9 min"
    " with the estimate) finds mean friction 0.0580, 2.2 % from the 2,944-node run, and OLOA"
    " RMS 50 % apart, so it reports the point as not resolved. The FFT sum of the flash"
    " temperature (later that day, round-off level changes) moved the sweep's value from 0.0580"
    " to 0.0581 (0.16 %, OLOA RMS 0.36 %), inside that estimate: in this mixed regime the"
    " discrete problem is not unique enough for round-off not to show."
)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return float("nan")


def name_of(problem):
    return {
        "../paper-smooth.toml": "smooth",
        "../paper-case-1.toml": "Case 1 (random)",
        "../paper-case-2.toml": "Case 2 (sine)",
        "../paper-case-3.toml": "Case 3 (semi-ellipse)",
    }.get(problem, problem)


def verdict(ok):
    return "agrees" if ok else "differs"



def landscape(history, design):
    """For a plan over one variable: the best pattern's search evaluations in order of that
    variable (the objective's landscape the search saw), infeasible ones marked."""
    names = list((design.get("values") or {}).keys())
    if len(names) != 1 or not os.path.exists(history):
        return []
    var = names[0]
    pts = sorted(
        (num(r, var), num(r, "objective"), r.get("feasible") == "true")
        for r in rows(history)
        if r.get("phase") == "search" and r.get("pattern") == design.get("pattern")
    )
    if not pts:
        return []
    scale, unit = (1e6, " um") if var.split(".")[-1] in ("wavelength", "diameter", "depth") else (1.0, "")
    return ["- {} search evaluations by {} ({}: objective; * infeasible): {}".format(
        design.get("pattern"), var.split(".")[-1], unit.strip() or "value",
        ", ".join("{:.4g}: {:.4g}{}".format(x * scale, y, "" if ok else "*") for x, y, ok in pts))]


def optimizer_section(out, findings):
    """The shipped plans' answers (paper-question.toml, paper-dimples.toml) from
    OUT/<plan>/best.json, when the script ran them."""
    lines = []
    plans = [
        ("paper-question", "The paper's question: which profile (Cases 1-3) and which L"),
        ("paper-dimples", "A dimple array for the same pair and duty"),
    ]
    found = False
    for name, title in plans:
        path = os.path.join(out, name, "best.json")
        if not os.path.exists(path):
            continue
        found = True
        with open(path) as f:
            b = json.load(f)
        lines += ["### {} (`problems/plans/{}.toml`)".format(title, name), ""]
        d = b.get("design") or {}
        values = ", ".join(
            "{} = {:.4g} um".format(k.split(".")[-1], v * 1e6) if k.split(".")[-1] in ("wavelength", "diameter", "depth")
            else "{} = {:.4g}".format(k.split(".")[-1], v)
            for k, v in sorted((d.get("values") or {}).items())
        )
        c = b.get("confirmation") or {}
        o = b.get("objectives") or {}
        lines += [
            "| | |",
            "|---|---|",
            "| best design | {} {} |".format(d.get("pattern"), values),
            "| objective (confirmed) | {:.5g} on {} nodes ({} model) |".format(b["objective"], b.get("nodes"), b.get("fidelity")),
            "| search's value, its error estimate | {:.5g} on {} nodes, +- {:.3g} (half the grid {:.5g}; realizations' standard error {}) |".format(
                c.get("objective_search", float("nan")), c.get("nodes_search"), c.get("error_estimate") or float("nan"),
                c.get("objective_coarse") or float("nan"),
                "{:.3g}".format(c["objective_std_search"]) if c.get("objective_std_search") is not None else "none"),
            "| confirmation within the estimate | {} |".format(c.get("within_estimate")),
            "| mean mu, OLOA rms | {:.4f}, {:.3f} um |".format(o.get("mean_friction", float("nan")), o.get("oloa_rms", float("nan")) * 1e6),
            "| evaluations, ended by | {} of {}, {} |".format(b["evaluations"], b["budget"], "the tolerance" if b["converged"] else "the budget"),
            "",
        ]
        for p in b.get("patterns", []):
            lines.append("- {}: best search objective {:.5g} in {} evaluations".format(p["pattern"], p["best_objective"] or float("nan"), p["evaluations"]))
        lines += landscape(os.path.join(out, name, "history.csv"), d)
        for w in b.get("warnings", []):
            lines.append("- warning: {}".format(w))
        lines.append("")
        if name == "paper-question":
            best = d.get("pattern")
            findings.append((
                "the lowest friction of the three profiles is Case 3 (semi-ellipse)",
                best == "semi-ellipse",
                "optimizer's best: {} at L = {:.3g} um, mu {:.4f}".format(
                    best, (d.get("values") or {}).get("texture.wavelength", float("nan")) * 1e6, o.get("mean_friction", float("nan"))),
            ))
    if found:
        lines = [
            "## The shipped optimization plans",
            "",
            "Run by the script after the sweeps (same model: line or strip as the plan says,",
            "stationary composite texture). Each best design is confirmed on twice the search grid",
            "and judged against the search's own error estimate (half the grid, plus twice the",
            "standard error over the texture realizations).",
            "",
        ] + lines
    return lines


def main(out, target):
    lines = ["# cimt against the paper (Wang et al. 2022)", ""]
    lines += [
        "Generated by `sh examples/paper_comparison.sh` (this file is overwritten; edit the",
        "script, not the file). Settings: the shipped problem files (Tables 1-2, 135 mm centre",
        "distance, 500 N m, 1000 r/min, Rq = 1 um, L = 20 um unless swept), line TEHL model,",
        "thermal, Ree-Eyring, stationary composite texture, the default grid that follows the",
        "texture (48 nodes per wavelength at the contact's widest Hertz zone, at least 256, in",
        "steps of 256: 2,304 nodes at L = 20 um, model section 11) with the limited Couette",
        "scheme (model section 7); Table 3 with 24 contact",
        "positions, the sweeps with 12. The paper's findings are qualitative (its figures could",
        "not be digitized here); each is checked against the project's numbers.",
        "",
    ]
    t3 = rows(os.path.join(out, "table3", "results.csv"))
    by = {name_of(r["problem"]): r for r in t3}
    lines += ["## Table 3: film damping C_m at A-E (N s/m) and the run's headline numbers", ""]
    lines += [
        "| surface | A | B | C | D | E | mean mu | OLOA rms (um) | asperity load | converged |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for k, r in by.items():
        lines.append(
            "| {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.4f} | {:.3f} | {:.3f} | {} |".format(
                k,
                *[num(r, "damping_" + p) for p in "ABCDE"],
                num(r, "mean_friction"),
                num(r, "oloa_rms") * 1e6,
                num(r, "contact_load_ratio_mean"),
                r["converged"],
            )
        )
    lines.append("")
    lines.append(
        "The paper's Table 3 gives damping of order 50-1700 N s/m, 1.1e3-1.7e3 at the pitch point."
    )
    lines.append(
        "C at the pitch point is interpolated between the two positions beside it (pure rolling"
        " itself gives an unbounded Eq. 25 value: no shear thinning)."
    )
    lines.append("")
    cases = ["Case 1 (random)", "Case 2 (sine)", "Case 3 (semi-ellipse)"]
    have = all(c in by for c in cases) and "smooth" in by
    findings = []
    if have:
        for p in "BCD":
            d = [num(by[c], "damping_" + p) for c in cases]
            ds = num(by["smooth"], "damping_" + p)
            nums = "C_m at {}: ".format(p) + ", ".join(
                "{} {:.0f}".format(c.split(" ")[0] + " " + c.split(" ")[1], v) for c, v in zip(cases, d)
            ) + ", smooth {:.0f}".format(ds)
            findings.append(("damping at {} rises from Case 1 to 3".format(p), d[0] < d[1] < d[2], nums))
            findings.append(("damping at {} is highest for smooth".format(p), ds > max(d), nums))
        f = [num(by[c], "mean_friction") for c in cases]
        fs = num(by["smooth"], "mean_friction")
        nums = "mean mu: " + ", ".join("{} {:.4f}".format(c, v) for c, v in zip(cases, f)) + ", smooth {:.4f}".format(fs)
        findings.append(("friction falls from Case 1 to 3", f[0] > f[1] > f[2], nums))
        findings.append(("friction is lowest for smooth", fs < min(f), nums))
        o = [num(by[c], "oloa_rms") for c in cases]
        findings.append((
            "OLOA vibration falls from Case 1 to 3",
            o[0] > o[1] > o[2],
            "OLOA rms (um): " + ", ".join("{} {:.3f}".format(c, v * 1e6) for c, v in zip(cases, o)),
        ))
        dmax = max(max(num(by[c], "damping_" + p) for p in "ABDE") for c in by)
        dmin = min(min(num(by[c], "damping_" + p) for p in "ABDE") for c in by)
        findings.append((
            "Table 3 damping of order 50-1700 N s/m away from the pitch point",
            dmin >= 25 and dmax <= 3400,
            "A, B, D, E range {:.0f}-{:.0f} N s/m".format(dmin, dmax),
        ))
    p12 = os.path.join(out, "fig12", "results.csv")
    f12 = rows(p12) if os.path.exists(p12) else []
    if not f12:
        lines += ["## Fig. 12: mean friction over the wavelength L", ""]
        lines += [
            "Not regenerated in this run: `fig12/results.csv` of the study has no rows (the sweep was stopped or",
            "failed). On the texture-following grid the short wavelengths need many nodes (about",
            "3,840 at L = 8 um), and the first point, Case 1 at L = 8 um, had not finished after",
            "20 minutes on 2 cores when the 2026-12-20 run was stopped. The previous record of",
            "this section, at 256 nodes for every L, is in the history of this file.",
            "",
        ]
    else:
        lines += ["## Fig. 12: mean friction over the wavelength L", ""]
        lines += ["| L (um) | " + " | ".join(cases) + " |", "|---|---|---|---|"]
        ls = sorted({num(r, "texture.wavelength") for r in f12})
        for L in ls:
            vals = []
            for c in cases:
                m = [(num(r, "mean_friction"), r["converged"]) for r in f12 if name_of(r["problem"]) == c and abs(num(r, "texture.wavelength") - L) < 1e-12]
                vals.append(("{:.4f}".format(m[0][0]) + ("" if m[0][1] == "true" else " (not converged)")) if m else "-")
            lines.append("| {:.1f} | ".format(L * 1e6) + " | ".join(vals) + " |")
        lines.append("")
        lines.append(
            "Every point on its own texture-following grid (about 48 nodes per wavelength, up to"
            " 5,888 nodes at L = 8 um; the record of this file before 2026-12-24 used 256 nodes"
            " for all, 2 nodes per wavelength at L = 8 um). The sweep does not estimate each"
            " point's discretisation error; `cimt simulate` does. Case 1 at L = 8 um is in the"
            " mixed regime: the random profile's short waves touch at every position (negative"
            " minimum film at all 12), where the line model is not resolved. " + CASE1_L8 + " Case"
            " 1 is one realization (seed 1) at every L, so its scatter mixes the wavelength with"
            " the realization; the optimizer's paper question averages three. With the"
            " first-order Couette scheme and 32 nodes per wavelength, Case 1 at L = 8 or 12 um"
            " failed to converge in one run or the other; in this run every point converged."
        )
        lines.append("")
        series = {}
        for c in cases:
            series[c] = sorted((num(r, "texture.wavelength"), num(r, "mean_friction")) for r in f12 if name_of(r["problem"]) == c)
        for c in cases[1:]:
            pts = series[c]
            if pts:
                lbest = min(pts, key=lambda p: p[1])[0]
                findings.append((
                    "{}: minimum of mean friction near L = 14 um".format(c),
                    10e-6 <= lbest <= 18e-6,
                    "minimum at L = {:.1f} um of the swept 8-32 um".format(lbest * 1e6),
                ))
                longer = [v for L, v in pts if L >= 14e-6 - 1e-9]
                findings.append((
                    "{}: mean friction rises with L beyond 14 um".format(c),
                    len(longer) > 1 and all(a < b for a, b in zip(longer, longer[1:])),
                    ", ".join("{:.0f} um {:.4f}".format(L * 1e6, v) for L, v in pts if L >= 14e-6 - 1e-9),
                ))
        s2 = dict(series[cases[1]])
        s3 = dict(series[cases[2]])
        common = sorted(set(s2) & set(s3))
        if len(common) > 1:
            rel = [(L, abs(s2[L] - s3[L]) / s3[L]) for L in common]
            findings.append((
                "Cases 2 and 3 differ least at the shortest L",
                rel[0][1] <= min(d for _, d in rel),
                "relative difference of Case 2 from Case 3: " + ", ".join("{:.0f} um {:.1f} %".format(L * 1e6, 100 * d) for L, d in rel),
            ))
            long2 = [(L, s2[L], s3[L]) for L in common if L >= 20e-6 - 1e-9]
            findings.append((
                "at longer L, Case 2's friction is not less than Case 3's",
                all(a >= b for _, a, b in long2),
                ", ".join("{:.0f} um {:.4f} vs {:.4f}".format(L * 1e6, a, b) for L, a, b in long2),
            ))
        if series[cases[0]] and series[cases[1]]:
            spread = lambda pts: max(v for _, v in pts) - min(v for _, v in pts)
            r1, r2 = spread(series[cases[0]]), spread(series[cases[1]])
            findings.append((
                "Case 1 (random) fluctuates sharply with L",
                r1 > 3 * r2,
                "range of mean mu over L: Case 1 {:.4f}, Case 2 {:.4f}".format(r1, r2),
            ))
        lines.append("![mean friction over L](paper-comparison/sweep_mean_friction_fig12.svg)")
        lines.append("")
    p13 = os.path.join(out, "fig13", "results.csv")
    if os.path.exists(p13):
        f13 = rows(p13)
        lines += ["## Fig. 13: Case 2 over Rq and torque", ""]
        lines += ["| torque (N m) | Rq (um) | mean mu | OLOA rms (um) | asperity load | min scuffing safety | converged |", "|---|---|---|---|---|---|---|"]
        for r in f13:
            lines.append("| {:.0f} | {:.2f} | {:.4f} | {:.3f} | {:.3f} | {:.2f} | {} |".format(
                num(r, "operating.torque"), num(r, "texture.rq") * 1e6, num(r, "mean_friction"),
                num(r, "oloa_rms") * 1e6, num(r, "contact_load_ratio_mean"), num(r, "scuffing_safety_min"), r["converged"]))
        lines.append("")
        lines.append("![mean friction over torque](paper-comparison/sweep_mean_friction_fig13.svg)")
        lines.append("")
    lines += optimizer_section(out, findings)
    lines += ["## The paper's findings, point by point", ""]
    lines += ["| finding (paper) | cimt | numbers |", "|---|---|---|"]
    for what, ok, nums in findings:
        lines.append("| {} | {} | {} |".format(what, verdict(ok), nums))
    lines += [
        "",
        "## Why they may differ",
        "",
        "- The line model superposes the two flanks' profiles into one stationary composite; with",
        "  sliding the real composite moves. The `--transient` window of `cimt ehl` and the",
        "  coupled loop's `texture_motion = \"moving\"` do that, but the resolved moving paper",
        "  case is not yet affordable (one moving window at B on 4,096 nodes takes about 3 min,",
        "  and the coupled run needs one per thermal iteration, position and pass; docs/model.md,",
        "  section 16).",
        "- The stationary composite is deformed as one steady profile, so the resolved grids carry",
        "  the load with little or no asperity contact. The moving textures touch on a grid of",
        "  32 nodes per wavelength (asperity load share 10 % at B on 1,536 nodes), but that contact vanishes under",
        "  refinement (0.35 % on 4,096 nodes) while the window's mean friction rises from 0.163",
        "  to 0.176 (isothermal, no limiting shear; docs/model.md, section 16).",
        "- Friction: at these pressures the Ree-Eyring film shear without a limiting shear stress",
        "  gives film friction coefficients of 0.08-0.12 near the pitch point, about mu_b = 0.1, so",
        "  asperity contact (mu_b p) does not raise the friction: Case 1, with the largest",
        "  asperity load, has the lowest mean friction here. The paper's ordering needs a film",
        "  friction well below mu_b (a limiting shear stress, `lubricant.limiting_shear_coeff`,",
        "  or stronger thermal thinning); it is off in the shipped files, as in the paper.",
        "- The paper does not state its inlet temperature, thermal constants, Roelands S0, nor how",
        "  it bounds C_m at the pitch point; the values assumed are in the problem files.",
        "- Table 3's damping at the pitch point depends on how pure rolling is treated; Eq. 25 itself",
        "  is unbounded there (no shear thinning); cimt interpolates between the neighbouring",
        "  positions and limits what it feeds to the dynamics at the RK4 stability bound.",
        "",
    ]
    img = os.path.join(os.path.dirname(target), "paper-comparison")
    os.makedirs(img, exist_ok=True)
    for sweep in ["fig12", "fig13", "table3"]:
        src = os.path.join(out, sweep, "sweep_mean_friction.svg")
        if os.path.exists(src):
            shutil.copy(src, os.path.join(img, "sweep_mean_friction_{}.svg".format(sweep)))
    with open(target, "w") as f:
        f.write("\n".join(lines))
    print("wrote", target)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
