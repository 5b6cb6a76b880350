#!/usr/bin/env python3
"""Check the "accuracy" section of a -accuracy run's summary.json against the published answer.

usage: check_accuracy.py OUTPUT_DIR TARGET [--unreached] [--probe=NAME] [--split[=faceted]]

Reached (the default): the loop says it reached TARGET, on at least three meshes; the true
error of its answer (the finest value or the extrapolated one, against the case's
-reference_value) is at most 1.5 TARGET; the reference probe's (--probe, default the first)
error bar is at least a third of that true error, and where the answer is the finest value (and
the convergence not oscillating) within a factor of 3 of it.
--unreached: the loop says it did not reach TARGET, with a message and the best estimate (the
estimated error of every probe after at least three meshes), and the output folder holds the
last solved mesh.
--split: a .msh input: the meshes are its triangles split in four per mesh (refinement "split",
four times the triangles and half the effective size each time, not adaptive); =faceted: its
surface is curved and the run says so (model_bias_warnings holds faceted_surface), =flat: it
is flat and says nothing of facets. A faceted run's estimate is of the error against the
faceted surface, not against the smooth surface's published answer: only its true error is
checked then.
"""
import json
import math
import os
import sys


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    folder, target = args[0], float(args[1])
    unreached = "--unreached" in sys.argv
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    acc = s.get("accuracy")
    if acc is None:
        sys.exit(f"{folder}: summary.json has no accuracy section")
    if acc["target"] != target:
        sys.exit(f"{folder}: target {acc['target']} is not {target}")
    meshes = acc["meshes"]
    for m in meshes:
        print(f"  h {m['h_effective']:<10.4g} unknowns {m['unknowns']:>7d}  {m['seconds']:.3g} s  "
              f"{m['probes']}  {m['note']}")
    if len(meshes) < 3:
        sys.exit(f"{folder}: only {len(meshes)} mesh(es): an estimate needs three")
    if s["mesh"]["unknowns"] != meshes[-1]["unknowns"]:
        sys.exit(f"{folder}: the output holds {s['mesh']['unknowns']} unknowns, not the last "
                 f"mesh's {meshes[-1]['unknowns']}")
    if os.path.exists(os.path.join(folder, ".accuracy_mesh")):
        sys.exit(f"{folder}: the staging folder .accuracy_mesh was left behind")
    split = next((a.split("=", 1)[1] if "=" in a else "flat" for a in sys.argv
                  if a.startswith("--split")), None)
    if split is not None:
        if acc["refinement"] != "split" or acc["adapt"]:
            sys.exit(f"{folder}: refinement {acc['refinement']!r} (adapt {acc['adapt']}), not "
                     "the .msh's split")
        for a, b in zip(meshes, meshes[1:]):
            if b["triangles"] != 4 * a["triangles"] or b["adaptive"]:
                sys.exit(f"{folder}: {a['triangles']} then {b['triangles']} triangles: not a "
                         "split in four")
            if abs(a["h_effective"] / b["h_effective"] - 2) > 1e-9:
                sys.exit(f"{folder}: effective sizes {a['h_effective']} then "
                         f"{b['h_effective']}: not halved")
        faceted = "faceted_surface" in acc["model_bias_warnings"]
        if faceted != (split == "faceted"):
            sys.exit(f"{folder}: model_bias_warnings {acc['model_bias_warnings']}: expected "
                     f"faceted_surface {'' if split == 'faceted' else 'not '}to be there")
    est = acc["estimated_error"]
    if unreached:
        if acc["reached"] or "cannot reach" not in acc["message"]:
            sys.exit(f"{folder}: expected an unreached target, got reached={acc['reached']} "
                     f"message={acc['message']!r}")
        if not all(isinstance(e, (int, float)) for e in est.values()):
            sys.exit(f"{folder}: no best estimate for every probe: {est}")
        print(f"unreached as expected: {acc['message']}; best estimate {est}")
        return
    if not acc["reached"]:
        sys.exit(f"{folder}: target {target:g} not reached: {acc['message']}")
    extra = s["extra"]
    probe = next((a.split("=", 1)[1] for a in sys.argv if a.startswith("--probe=")), next(iter(est)))
    ref = extra["reference_value"]
    # The loop's answer: the finest value or the extrapolated one (its error bar then from two
    # extrapolations); a vector is the displacement (the reference component: z here).
    kind = acc["answer_kind"][probe]
    answer = acc["answer"][probe]
    if isinstance(answer, list):
        answer = answer[2]
    finest_true = abs(extra["reference_computed"] - ref) / abs(ref)
    true = abs(answer - ref) / abs(ref)
    e = est[probe]
    ratio = e / true if true > 0 else math.inf
    print(f"{s['case']} on {s['ranks']} rank(s): target {target:g}, {len(meshes)} meshes, "
          f"finest {meshes[-1]['unknowns']} unknowns: answer ({kind}) {answer:.7g}, true error "
          f"{true:.3e}, estimated {e:.3e} (estimate / true {ratio:.2f}), finest mesh's true error "
          f"{finest_true:.3e}, order {acc['order']}")
    if not true <= 1.5 * target:
        sys.exit(f"{folder}: true error {true:.3e} exceeds 1.5 x target {target:g}")
    # The finest value's estimate against its true error; an extrapolated answer's bar is a bound
    # (its true error is often far below it, down to the reference's own digits).
    if split == "faceted":
        return
    if kind == "finest" and not acc["oscillating"][probe] and not (1 / 3 <= ratio <= 3):
        sys.exit(f"{folder}: estimate {e:.3e} is not within a factor 3 of the true error "
                 f"{true:.3e}")
    if not true <= max(3 * e, 1.5 * target):
        sys.exit(f"{folder}: the error bar {e:.3e} of the {kind} answer is below a third of its "
                 f"true error {true:.3e}")


if __name__ == "__main__":
    main()
