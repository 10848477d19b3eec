"""A corpus of optimization problems posed through the public KOMO API, for side-by-side runs.

Each class is a module-level entry of CLASSES: a name, a function making the specs (plain,
seeded data, no module needed), and a function `solve(ry, spec, emit)` that builds the scene
and the KOMO problem with the module `ry`, solves it, checks the result geometrically and calls
`emit(instance_id, record)` once per solve (a moving-object sequence emits one record per move).

| class | module | what |
|---|---|---|
| grasp_box | grasps | box grasps, fingers possibly in contact, best-of-k axes |
| grasp_cylinder | grasps | cylinder grasps, side or end approach |
| grasp_moving | grasps | a grasp re-solved after 10 object moves (updateRootObjects, warm start) |
| ik | reach | IK to reachable targets with collisions |
| infeasible | reach | unreachable / self-colliding / out-of-limits targets (expect infeasible) |
| contact | reach | targets inside the table or an obstacle: a residual that cannot reach 0 |
| paths | paths | waypoints (order 1), order-2 paths and 4-phase paths around an obstacle |
| pnp | manipulation | pick-and-place with addModeSwitch (stable, stableOn) |
| push | manipulation | a straight push with addModeSwitch (stable) |

A record holds build_s, solve_s, evals, eq, ineq, sos, feasible (the package's flag),
rai_rule (eq < 0.1 and ineq < 0.1), geom (the measures), geom_ok, agree (feasible == geom_ok)
and, for truly infeasible problems, expect = False.
"""

import hashlib
import json

from . import grasps, manipulation, paths, reach

# name -> (specs() -> list, solve(ry, spec, emit))
CLASSES = {
    "grasp_box": (lambda: grasps.problems_grasp("box", 48, seed=101), grasps.solve_grasp),
    "grasp_cylinder": (lambda: grasps.problems_grasp("cylinder", 32, seed=102), grasps.solve_grasp),
    "grasp_moving": (lambda: grasps.problems_moving(12, seed=103), grasps.solve_moving),
    "ik": (lambda: reach.problems_ik(240, seed=104), reach.solve_ik),
    "infeasible": (lambda: reach.problems_infeasible(seed=105), reach.solve_infeasible),
    "contact": (lambda: reach.problems_contact(seed=106), reach.solve_contact),
    "paths": (lambda: paths.problems(seed=107), paths.solve),
    "pnp": (lambda: manipulation.problems_pnp(seed=108), manipulation.solve_pnp),
    "push": (lambda: manipulation.problems_push(seed=109), manipulation.solve_push),
}


def specs(name, quick=False):
    """The specs of a class; quick: a quarter of them, one of every 4 consecutive, its position
    in the group rotating so that alternating kinds of problem all appear."""
    make, _solve = CLASSES[name]
    out = make()
    return [s for j, s in enumerate(out) if j % 4 == (j // 4) % 4] if quick else out


def spec_hash(spec):
    """A short digest of a spec: recorded results are only compared on the same problem."""
    return hashlib.sha1(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:12]
