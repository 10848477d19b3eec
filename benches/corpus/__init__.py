"""A corpus of optimization problems posed through the public KOMO API, for side-by-side runs.

Each class is an entry of CLASSES: a name, a function making the specs (plain, seeded data, no
module needed), a function `solve(ry, spec, emit)` that builds the scene and the KOMO problem
with the module `ry`, solves it and calls `emit(instance_id, record, komo)` once per solve (a
moving-object sequence emits one record per move), and a function `check(ry, spec, record, X,
q)` that measures a returned path (frame poses X, joint path q) geometrically.

| class | module | what |
|---|---|---|
| grasp_box | grasps | box grasps, fingers possibly in contact, best-of-k axes |
| grasp_cylinder | grasps | cylinder grasps on the upper half of the axis |
| grasp_moving | grasps | a grasp re-solved after 10 object moves (updateRootObjects, warm start) |
| grasp_offset | grasp_variants | box grasps anywhere on a face's mid-plane (ineqs), large boxes |
| grasp_top | grasp_variants | top grasps with all three axes aligned |
| ik | reach | IK to reachable targets with collisions |
| infeasible | reach | unreachable / self-colliding / out-of-limits targets (expect infeasible) |
| contact | reach | targets inside the table or an obstacle: a residual that cannot reach 0 |
| paths | paths | waypoints (order 1), order-2 paths and 4-phase paths around an obstacle |
| pnp | manipulation | pick-and-place with addModeSwitch (stable, stableOn) |
| push | manipulation | a straight push with addModeSwitch (stable) |

A record holds build_s, solve_s, evals, eq, ineq, sos, feasible (the package's flag),
rai_rule (eq < 0.1 and ineq < 0.1), geom (the measures), geom_ok, agree (feasible == geom_ok),
judge (the package whose collision engine measured geom), geom_own (the same measured by the
solving package itself), and, for truly infeasible problems, expect = False.
"""

import hashlib
import json

from . import grasp_variants, grasps, manipulation, paths, reach

# name -> (specs() -> list, solve(ry, spec, emit), check(ry, spec, record, X, q) -> (measures, tolerances))
CLASSES = {
    "grasp_box": (lambda: grasps.problems_grasp("box", 48, seed=101), grasps.solve_grasp, grasps.check),
    "grasp_cylinder": (lambda: grasps.problems_grasp("cylinder", 32, seed=102), grasps.solve_grasp, grasps.check),
    "grasp_moving": (lambda: grasps.problems_moving(12, seed=103), grasps.solve_moving, grasps.check),
    "grasp_offset": (
        lambda: grasp_variants.problems("offset", 32, seed=110),
        grasp_variants.solve,
        grasp_variants.check,
    ),
    "grasp_top": (lambda: grasp_variants.problems("top", 24, seed=111), grasp_variants.solve, grasp_variants.check),
    "ik": (lambda: reach.problems_ik(240, seed=104), reach.solve_ik, reach.check),
    "infeasible": (lambda: reach.problems_infeasible(seed=105), reach.solve_infeasible, reach.check),
    "contact": (lambda: reach.problems_contact(seed=106), reach.solve_contact, reach.check),
    "paths": (lambda: paths.problems(seed=107), paths.solve, paths.check),
    "pnp": (lambda: manipulation.problems_pnp(seed=108), manipulation.solve_pnp, manipulation.check_pnp),
    "push": (lambda: manipulation.problems_push(seed=109), manipulation.solve_push, manipulation.check_push),
}


def specs(name, quick=False):
    """The specs of a class; quick: a quarter of them, one of every 4 consecutive, its position
    in the group rotating so that alternating kinds of problem all appear."""
    make = CLASSES[name][0]
    out = make()
    return [s for j, s in enumerate(out) if j % 4 == (j // 4) % 4] if quick else out


def spec_hash(spec):
    """A short digest of a spec: recorded results are only compared on the same problem."""
    return hashlib.sha1(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:12]
