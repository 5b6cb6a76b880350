#!/usr/bin/env python3
"""Scaling study of the linear solvers: time, iterations and memory against unknowns and t/a.

    tools/scaling.py [--out docs/scaling] [--study NAME ...] [--max-unknowns N] [--np 2]
                     [--thinshell build/thinshell] [--mpiexec "mpiexec ..."] [--list]

Every run is one thinshell process group on --np ranks; what is recorded comes from its
summary.json (unknowns, Newton iterations, Krylov iterations, linear-solver setups, setup /
assembly / solve / total time, peak resident memory of the largest rank and of all ranks, the
reference error). Per study, a CSV, a markdown table and a PNG (time and memory against
unknowns, log-log, per solver, with the fitted growth exponent of each curve) are written into
--out (default docs/scaling); docs/SCALING.md quotes them, with the reading.

Studies (names for --study):
  plate_hinge     clamped square plate, uniform pressure, hinge model: 1e4 .. 4e6 unknowns;
                  MUMPS LU, MUMPS Cholesky with factor reuse (the direct path), the iterative
                  path (CG + BoomerAMG with the rigid-body modes, Eisenstat-Walker), -solver auto
  plate_morley    the same with the morley model (1e4 .. 1e6)
  plate_thickness t/a from 1e-2 to 1e-5 at 1e5 unknowns, iterative path, hinge and morley
  shells          Scordelis-Lo (quarter) and the pinched hemisphere, hinge and morley, direct and
                  iterative, 1e4 .. 3e5 unknowns (1e6 with --max-unknowns above it)
  shells_morley   the same shells with the default model only, 1e4 .. 1e6 unknowns
  roof_thickness  Scordelis-Lo at t/R = 1e-2 .. 1e-5 (1.3e5 unknowns), bddc and direct paths
  hemisphere_thickness  the pinched hemisphere at t/R = 1e-2 .. 1e-5 (4e4 unknowns), the same
  auto            -solver auto against the direct and iterative paths on shells and plates the
                  solve-time model was not fitted to (2e5-3e5 unknowns): its choice, and its
                  solve time over the faster path's
  ranks           many ranks (oversubscribed on a small machine: iterations and memory only):
                  the morley clamped plate and Scordelis-Lo from the parallel input
                  (-mesh_convert), the iterative path, 2 to 16 ranks at 5e4 unknowns a rank
                  and at 2e5 in all; the largest rank's memory against the mean
Sizes above --max-unknowns are skipped; LU and Cholesky are skipped where their predicted
memory exceeds the machine's (the run would stop with a clear message anyway).
"""
import argparse
import csv
import json
import math
import os
import shlex
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SOLVERS = {
    "lu": ["-solver", "direct", "-pc_type", "lu", "-ksp_type", "preonly",
           "-pc_factor_mat_solver_type", "mumps"],
    "direct": ["-solver", "direct"],
    "iterative": ["-solver", "iterative"],
    "bddc": ["-solver", "bddc"],
    "auto": [],
}

# Mesh sizes of the unit square giving about these unknowns (hinge: 3 per vertex, about
# 1.16 / h^2 vertices; morley: one more per edge, about 3x the vertices).
PLATE_H = {1e4: 0.0187, 3e4: 0.0108, 1e5: 0.0059, 3e5: 0.0034, 1e6: 0.00187,
           4e6: 0.000935}


def plate_h(unknowns, model):
    per_vertex = 3.0 if model == "hinge" else 6.0
    return math.sqrt(1.16 * per_vertex / unknowns)


def run(args, name, case, extra, outdir, np_=None):
    """Run thinshell, return the parsed summary (or None on failure) and the wall time."""
    out = os.path.join(outdir, "runs", name)
    cmd = shlex.split(args.mpiexec) + ["-n", str(np_ or args.np), args.thinshell, case] + \
        extra + ["-output", out]
    t0 = time.time()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t0
    log = os.path.join(outdir, "runs", name + ".log")
    os.makedirs(os.path.dirname(log), exist_ok=True)
    with open(log, "w", encoding="utf-8") as f:
        f.write(" ".join(cmd) + "\n" + r.stdout)
    try:
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, ValueError):
        s = None
    if r.returncode != 0:
        tail = r.stdout.strip().splitlines()[-1:] or [""]
        print(f"  {name}: exit {r.returncode}: {tail[0][:160]}", flush=True)
        return None, wall
    return s, wall


def record(study, label, solver, s, wall, **extra):
    st = [x for x in s["steps"] if x["converged"]]
    sol = s.get("solver", {})
    solves = max(1, sol.get("solves", 0))
    newton = sum(x["newton_iterations"] for x in st)
    row = {
        "study": study, "case": label, "solver": solver,
        "path": sol.get("path", ""), "unknowns": s["mesh"]["unknowns"], "ranks": s["ranks"],
        "newton": newton, "solves": sol.get("solves", 0), "setups": sol.get("setups", 0),
        "krylov_per_solve": sol.get("krylov_iterations", 0) / solves,
        "setup_s": s["timing"]["setup_s"], "assembly_s": s["timing"]["assembly_s"],
        "solve_s": s["timing"]["solve_s"], "total_s": s["timing"]["total_s"],
        "per_newton_s": s["timing"]["solve_s"] / max(1, newton), "wall_s": wall,
        "rss_rank_gb": s.get("memory", {}).get("peak_rss_largest_rank_gb", float("nan")),
        "rss_all_gb": s.get("memory", {}).get("peak_rss_all_ranks_gb", float("nan")),
        "error": s.get("extra", {}).get("reference_relative_error", float("nan")),
    }
    row.update(extra)
    return row


def mesh_square(args, h, outdir):
    path = os.path.join(outdir, "meshes", f"square_{h:.6g}.msh")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run([args.gmsh, "-2", os.path.join(ROOT, "meshes", "square.geo"), "-clmax",
                        f"{h:.6g}", "-o", path], stdout=subprocess.DEVNULL, check=True)
    return path


def plate_sizes(args, model, top):
    return [n for n in sorted(PLATE_H) if n <= min(top, args.max_unknowns)]


def study_plate(args, model, outdir, top):
    rows = []
    case = os.path.join(ROOT, "examples", "plate_clamped.yaml")
    for n in plate_sizes(args, model, top):
        msh = mesh_square(args, plate_h(n, model), outdir)
        for solver in ("lu", "direct", "iterative", "auto"):
            if solver in ("lu", "direct") and n > args.max_direct:
                continue
            if solver == "auto" and n not in (1e5, 1e6):
                continue
            name = f"plate_{model}_{solver}_{int(n)}"
            print(f"{name} ...", flush=True)
            s, wall = run(args, name, case, ["-mesh_file", msh, "-model_bending", model] +
                          SOLVERS[solver], outdir)
            if s:
                rows.append(record(f"plate_{model}", f"clamped plate, {model}", solver, s, wall))
                print(f"  {rows[-1]['unknowns']} unknowns: total {rows[-1]['total_s']:.2f} s, "
                      f"{rows[-1]['krylov_per_solve']:.1f} its/solve, "
                      f"{rows[-1]['rss_rank_gb']:.2f} GB/rank", flush=True)
    return rows


def study_plate_thickness(args, outdir):
    rows = []
    case = os.path.join(ROOT, "examples", "plate_clamped.yaml")
    for model in ("hinge", "morley"):
        msh = mesh_square(args, plate_h(1e5, model), outdir)
        for ta in (1e-2, 1e-3, 1e-4, 1e-5):
            # Keep the deflection small against t: q scales with t^3 (D), w = 1.27e-3 q a^4 / D.
            E, nu = 1.092e6, 0.3
            D = E * ta ** 3 / (12 * (1 - nu ** 2))
            q = 1e-3 * ta * D / 1.26532e-3
            w = 1.26532e-3 * q / D
            for solver in args.solvers or ("iterative", "bddc", "direct"):
                name = f"plate_ta_{model}_{solver}_{ta:g}"
                print(f"{name} ...", flush=True)
                s, wall = run(args, name, case, [
                    "-mesh_file", msh, "-model_bending", model, "-material_thickness", f"{ta:g}",
                    "-load_pressure", f"{q:.6g}", "-reference_value", f"{w:.6g}"] +
                    SOLVERS[solver], outdir)
                if s:
                    rows.append(record("plate_thickness", f"clamped plate, {model}", solver, s,
                                       wall, t_over_a=ta))
    return rows


def study_shells(args, outdir, models=("hinge", "morley"), study="shells"):
    rows = []
    shells = [
        ("scordelis_lo", os.path.join(ROOT, "examples", "scordelis_lo.yaml"),
         {1e4: 0.35, 3e4: 0.2, 1e5: 0.11, 3e5: 0.064, 1e6: 0.0348}),
        ("pinched_hemisphere", os.path.join(ROOT, "examples", "pinched_hemisphere.yaml"),
         {1e4: 0.2, 3e4: 0.115, 1e5: 0.063, 3e5: 0.036, 1e6: 0.0199}),
    ]
    for label, case, sizes in shells:
        for model in models:
            for n, h in sizes.items():
                if n > args.max_unknowns:
                    continue
                hh = h * (1.41 if model == "morley" else 1.0)
                for solver in args.solvers or ("direct", "iterative", "bddc"):
                    name = f"{label}_{model}_{solver}_{int(n)}"
                    print(f"{name} ...", flush=True)
                    s, wall = run(args, name, case, ["-mesh_size", f"{hh:.4g}", "-model_bending",
                                                     model] + SOLVERS[solver], outdir)
                    if s:
                        rows.append(record(study, f"{label}, {model}", solver, s, wall))
                        print(f"  {rows[-1]['unknowns']} unknowns: total "
                              f"{rows[-1]['total_s']:.2f} s, "
                              f"{rows[-1]['krylov_per_solve']:.1f} its/solve, "
                              f"{rows[-1]['rss_rank_gb']:.2f} GB/rank", flush=True)
    return rows


def study_auto(args, outdir):
    """-solver auto against both paths on cases outside the rows its time model was fitted to
    (src/solver/time_model.cpp): which path it took, and how much slower than the faster one."""
    rows = []
    ex = lambda y: os.path.join(ROOT, "examples", y)
    cases = [
        ("Scordelis-Lo, morley, t/R 1e-2", ex("scordelis_lo.yaml"), ["-mesh_size", "0.12"]),
        ("Scordelis-Lo, morley, t/R 1e-3", ex("scordelis_lo.yaml"),
         ["-mesh_size", "0.12", "-material_thickness", "0.025"]),
        ("Scordelis-Lo, hinge", ex("scordelis_lo.yaml"),
         ["-mesh_size", "0.085", "-model_bending", "hinge"]),
        ("hemisphere, morley", ex("pinched_hemisphere.yaml"), ["-mesh_size", "0.06"]),
        ("clamped plate, morley", ex("plate_clamped.yaml"), ["-mesh_size", "0.0055"]),
        ("clamped plate, hinge", ex("plate_clamped.yaml"),
         ["-mesh_size", "0.0039", "-model_bending", "hinge"]),
        ("clamped plate, hinge", ex("plate_clamped.yaml"),
         ["-mesh_size", "0.0033", "-model_bending", "hinge"]),
    ]
    for k, (label, case, extra) in enumerate(cases):
        got = {}
        for solver in ("auto", "direct", "iterative"):
            name = f"auto_{k}_{solver}"
            print(f"{name} ({label}) ...", flush=True)
            s, wall = run(args, name, case, extra + SOLVERS[solver], outdir)
            if s:
                got[solver] = record("auto", label, solver, s, wall)
                print(f"  {got[solver]['unknowns']} unknowns: solve "
                      f"{got[solver]['solve_s']:.2f} s, path {got[solver]['path']}", flush=True)
        if len(got) == 3:
            best = min(got["direct"]["solve_s"], got["iterative"]["solve_s"])
            for solver, row in got.items():
                row["over_best"] = row["solve_s"] / best
                rows.append(row)
    return rows


def study_shell_thickness(args, outdir, study, label, yaml, radius, h_hinge, h_morley):
    rows = []
    case = os.path.join(ROOT, "examples", yaml)
    for model in ("hinge", "morley"):
        for tr in (1e-2, 1e-3, 1e-4, 1e-5):
            t = radius * tr
            for solver in args.solvers or ("bddc", "direct"):
                name = f"{study}_{model}_{solver}_{tr:g}"
                print(f"{name} ...", flush=True)
                s, wall = run(args, name, case, [
                    "-mesh_size", f"{h_hinge if model == 'hinge' else h_morley:g}",
                    "-model_bending", model, "-material_thickness", f"{t:g}"] + SOLVERS[solver],
                    outdir)
                if s:
                    rows.append(record(study, f"{label}, {model}", solver, s, wall,
                                       t_over_R=tr))
    return rows


def study_ranks(args, outdir):
    """Many ranks from the parallel input: each mesh converted once (-mesh_convert), then read by
    every rank and partitioned by PT-Scotch; the iterative path at a fixed number of unknowns per
    rank (weak) and at a fixed total (strong), 2 to 16 ranks."""
    rows = []
    cases = [("clamped plate, morley", "plate_clamped.yaml", lambda n: plate_h(n, "morley")),
             ("Scordelis-Lo, morley", "scordelis_lo.yaml",
              lambda n: 0.11 * 1.41 * math.sqrt(1e5 / n))]
    per_rank, total = 5e4, 2e5
    for label, yaml, size in cases:
        case = os.path.join(ROOT, "examples", yaml)
        for mode in ("weak", "strong"):
            for np_ in (2, 4, 8, 16):
                n = per_rank * np_ if mode == "weak" else total
                if n > args.max_unknowns:
                    continue
                h = size(n)
                mesh = os.path.join(outdir, "meshes", f"{yaml[:-5]}_{h:.6g}.h5")
                if not os.path.exists(mesh):
                    os.makedirs(os.path.dirname(mesh), exist_ok=True)
                    subprocess.run([args.thinshell, case, "-mesh_size", f"{h:.6g}",
                                    "-mesh_convert", mesh], stdout=subprocess.DEVNULL, check=True)
                name = f"ranks_{yaml[:-5]}_{mode}_np{np_}"
                print(f"{name} ...", flush=True)
                s, wall = run(args, name, case, ["-mesh_file", mesh] + SOLVERS["iterative"],
                              outdir, np_)
                if s:
                    r = record("ranks", label, "iterative", s, wall, mode=mode)
                    r["rss_mean_gb"] = r["rss_all_gb"] / max(1, r["ranks"])
                    r["max_over_mean"] = r["rss_rank_gb"] / max(1e-12, r["rss_mean_gb"])
                    rows.append(r)
                    print(f"  {r['unknowns']} unknowns on {np_}: {r['krylov_per_solve']:.1f} "
                          f"its/solve, {r['rss_rank_gb']:.2f} GB largest rank, "
                          f"{r['max_over_mean']:.2f} of the mean", flush=True)
    return rows


def fit_exponent(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else float("nan")


def write_csv(rows, path):
    if not rows:
        return
    keys = list(rows[0].keys())
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow(r)


def plot(rows, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for (case, solver) in sorted({(r["case"], r["solver"]) for r in rows}):
        sel = sorted((r for r in rows if r["case"] == case and r["solver"] == solver),
                     key=lambda r: r["unknowns"])
        if len(sel) < 2:
            continue
        x = [r["unknowns"] for r in sel]
        for ax, key in zip(axes, ("per_newton_s", "rss_rank_gb")):
            y = [r[key] for r in sel]
            p = fit_exponent(x, y)
            ax.loglog(x, y, "o-", label=f"{case}, {solver} (n^{p:.2f})")
    axes[0].set_ylabel("solve time per Newton iteration [s]")
    axes[1].set_ylabel("peak memory of the largest rank [GB]")
    for ax in axes:
        ax.set_xlabel("unknowns")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(rows, cols):
    head = "| " + " | ".join(c[0] for c in cols) + " |\n|" + "---|" * len(cols) + "\n"
    body = ""
    for r in rows:
        cells = []
        for _, key, fmt in cols:
            v = r.get(key, "")
            cells.append(fmt.format(v) if isinstance(v, (int, float)) and fmt else str(v))
        body += "| " + " | ".join(cells) + " |\n"
    return head + body


COLS = [("case", "case", ""), ("solver", "solver", ""), ("unknowns", "unknowns", "{:.3g}"),
        ("ranks", "ranks", "{}"), ("Newton", "newton", "{}"), ("setups", "setups", "{}"),
        ("Krylov its/solve", "krylov_per_solve", "{:.1f}"), ("solve s", "solve_s", "{:.2f}"),
        ("per Newton s", "per_newton_s", "{:.3f}"), ("total s", "total_s", "{:.2f}"),
        ("GB largest rank", "rss_rank_gb", "{:.2f}"), ("error", "error", "{:+.2e}")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "scaling"))
    ap.add_argument("--study", nargs="*", default=["plate_hinge", "plate_morley",
                                                    "plate_thickness", "shells",
                                                    "roof_thickness", "hemisphere_thickness"])
    ap.add_argument("--max-unknowns", type=float, default=4.1e6)
    ap.add_argument("--max-direct", type=float, default=1.1e6)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--thinshell", default=os.path.join(ROOT, "build", "thinshell"))
    ap.add_argument("--gmsh", default="gmsh")
    ap.add_argument("--solvers", type=lambda v: v.split(","), default=None,
                    help="plate_thickness, shells, roof_thickness, hemisphere_thickness: the "
                         "solver paths, comma-separated (defaults: iterative,bddc,direct; "
                         "direct,iterative,bddc; bddc,direct (iterative, AMG, takes more than 13 "
                         "minutes on the roof at t/R = 1e-4))")
    ap.add_argument("--mpiexec", default="mpiexec --allow-run-as-root --oversubscribe "
                                         "--bind-to none")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for study in a.study:
        t0 = time.time()
        if study == "plate_hinge":
            rows = study_plate(a, "hinge", a.out, 4.1e6)
        elif study == "plate_morley":
            rows = study_plate(a, "morley", a.out, 1.1e6)
        elif study == "plate_thickness":
            rows = study_plate_thickness(a, a.out)
        elif study == "shells":
            rows = study_shells(a, a.out)
        elif study == "shells_morley":
            rows = study_shells(a, a.out, ("morley",), study)
        elif study == "ranks":
            rows = study_ranks(a, a.out)
        elif study == "auto":
            rows = study_auto(a, a.out)
        elif study == "roof_thickness":
            rows = study_shell_thickness(a, a.out, study, "Scordelis-Lo", "scordelis_lo.yaml",
                                         25.0, 0.11, 0.155)
        elif study == "hemisphere_thickness":
            rows = study_shell_thickness(a, a.out, study, "pinched hemisphere",
                                         "pinched_hemisphere.yaml", 10.0, 0.115, 0.163)
        else:
            sys.exit(f"scaling.py: unknown study '{study}'")
        write_csv(rows, os.path.join(a.out, f"{study}.csv"))
        with open(os.path.join(a.out, f"{study}.md"), "w", encoding="utf-8") as f:
            extra = [("t/a", "t_over_a", "{:g}")] if study == "plate_thickness" else \
                [("scaling", "mode", "{}")] if study == "ranks" else \
                [("t/R", "t_over_R", "{:g}")] if study.endswith("_thickness") else []
            more = [("GB mean rank", "rss_mean_gb", "{:.2f}"),
                    ("largest / mean", "max_over_mean", "{:.2f}")] if study == "ranks" else \
                [("path", "path", "{}"), ("solve / faster path's", "over_best", "{:.2f}")] \
                if study == "auto" else []
            f.write(table(rows, COLS[:2] + extra + COLS[2:] + more))
        if study in ("plate_hinge", "plate_morley", "shells", "shells_morley") and rows:
            plot(rows, os.path.join(a.out, f"{study}.png"), study)
        print(f"{study}: {len(rows)} runs in {time.time() - t0:.0f} s -> {a.out}", flush=True)


if __name__ == "__main__":
    main()
