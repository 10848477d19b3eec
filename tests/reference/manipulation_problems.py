"""The KOMO_ManipulationHelper problems of manipulation.json, for either package: the
generator builds them with `robotic` (generate_manipulation.py), the tests with
`robotic_rs` (tests/python/test_manipulation.py). Each entry is `(name, scene, layout,
build)`: `scene(ry)` makes the configuration, `build(ry, C)` the helper, and `layout`
says how the start decision vector is put together (see generate_manipulation.py)."""

import numpy as np

GRIPPER, PALM, TABLE = "l_gripper", "l_palm", "table"
Q1_OFFSET = [0.2, -0.3, 0.1, -0.2, 0.1, 0.2, -0.1]
BIAS_OFFSET = [0.5, -0.4, 0.3, -0.3, 0.6, 0.2, -0.5]
FREE0 = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]


def cosine_path(q0, q1, T):
    """RAI's interpolation towards one waypoint over T slices (first slice q0, last q1)."""
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    s = np.arange(T, dtype=float) / max(T - 1, 1)
    w = 0.5 * (1.0 - np.cos(np.pi * s))
    return q0[None, :] + w[:, None] * (q1 - q0)[None, :]


def patch_init_with_waypoints(ry):
    """robotic 0.4.2's KOMO.initWithWaypoints crashes the process; replace it (for the
    reference run only) by RAI's rule for one waypoint, through initWithPath."""

    def init(komo, waypoints, waypointSlicesPerPhase=1, interpolate=False, qHomeInterpolate=0.0, verbose=-1):
        start = komo.getPath()[0]
        komo.initWithPath(cosine_path(start, waypoints[-1], komo.getT()))

    ry.KOMO.initWithWaypoints = init


def komo3(ry):
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setPosition([-0.25, 0.1, 1.0]).setShape(ry.ST.ssBox, size=[0.06, 0.06, 0.06, 0.005]).setContact(1)
    C.addFrame("capsule").setShape(ry.ST.capsule, [0.2, 0.02]).setPosition([0.25, 0.1, 1.0]).setContact(1)
    return C


def endless(ry):
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box", "table").setJoint(ry.JT.rigid).setShape(ry.ST.ssBox, [0.15, 0.06, 0.06, 0.005]).setRelativePosition(
        [0.0, 0.3 - 0.055, 0.095]
    ).setContact(1).setMass(0.1)
    # robotic 0.4.2's delFrame takes a Frame (the demos pass a name, which it refuses).
    C.delFrame(C.getFrame("panda_collCameraWrist"))
    return C


def _ik(body):
    def build(ry, C):
        M = ry.KOMO_ManipulationHelper()
        M.setup_inverse_kinematics(C)
        body(ry, M, C)
        return M

    return build


def _bias(C):
    return C.getJointState() + np.array(BIAS_OFFSET)


def _pnp(grasp, place, xy, homing=1e-2, extra=None):
    def build(ry, C):
        M = ry.KOMO_ManipulationHelper()
        M.setup_pick_and_place_waypoints(C, GRIPPER, "box", homing_scale=homing)
        M.grasp_box(1.0, GRIPPER, "box", PALM, grasp)
        M.place_box(2.0, "box", TABLE, PALM, place)
        if extra:
            extra(M)
        M.target_relative_xy_position(2.0, "box", TABLE, list(xy))
        return M

    return build


def _top_pnp(ry, C):
    M = ry.KOMO_ManipulationHelper()
    M.setup_pick_and_place_waypoints(C, GRIPPER, "box", homing_scale=1e-1, joint_limits=False)
    M.grasp_top_box(1.0, GRIPPER, "box", "yz")
    M.place_box(2.0, "box", TABLE, PALM, "z")
    M.target_relative_xy_position(2.0, "box", TABLE, [0.0, 0.2])
    M.target_x_orientation(2.0, "box", [-1.0, 0.0, 0.0])
    return M


def _push(ry, C):
    M = ry.KOMO_ManipulationHelper()
    M.setup_sequence(C, 2, 1e-1, accumulated_collisions=False)
    M.komo.addFrameDof("obj_trans", TABLE, ry.JT.transXY, False, "box")
    M.komo.addRigidSwitch(1.0, ["obj_trans", "box"])
    M.straight_push([1.0, 2.0], "box", GRIPPER, TABLE)
    M.komo.addObjective([2.0], ry.FS.position, ["box"], ry.OT.eq, 1e1 * np.array([[1, 0, 0], [0, 1, 0]]), [0.1, 0.35, 0.0])
    return M


def _motion(ry, C):
    q1 = C.getJointState() + np.array(Q1_OFFSET)
    M = ry.KOMO_ManipulationHelper()
    M.setup_point_to_point_motion(C, q1)
    M.retract([0.0, 0.2], GRIPPER)
    M.approach([0.8, 1.0], GRIPPER)
    M.no_collisions([0.3, 0.7], [PALM, "box"], margin=0.05)
    return M


def _push_motion(ry, C):
    q1 = C.getJointState() + np.array(Q1_OFFSET)
    M = ry.KOMO_ManipulationHelper()
    M.setup_point_to_point_motion(C, q1, accumulated_collisions=False)
    M.retractPush([0.0, 0.15], GRIPPER, 0.03)
    M.approachPush([0.85, 1.0], GRIPPER, 0.03)
    M.no_collisions([0.15, 0.85], ["box", "l_finger1"], 0.02)
    M.freeze_joint([0.4, 0.6], ["l_panda_joint7"])
    M.freeze_relativePose([0.4, 0.5], GRIPPER, "box")
    return M


def table_box(ry):
    """pandaSingle with a box on the table top and a marker target (the switches scene)."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setPosition([-0.25, 0.1, 0.68]).setShape(ry.ST.ssBox, size=[0.06, 0.06, 0.06, 0.005]).setContact(1)
    C.addFrame("target").setPosition([0.25, 0.2, 0.68]).setShape(ry.ST.marker, size=[0.1])
    return C


class _Posed:
    """A KOMO posed by a skeleton, shaped like a helper (`.komo`)."""

    def __init__(self, komo):
        self.komo = komo


def _plan_touch(ry):
    S = ry.Skeleton()
    S.add([[1.0], ry.SY.touch, [GRIPPER, "box"], [1.0, 2.0], ry.SY.stable, [GRIPPER, "box"],
           [2.0], ry.SY.poseEq, ["box", "target"], [2.0, -1.0], ry.SY.stableOn, [TABLE, "box"]])
    return S


def _plan_top(ry):
    S = ry.Skeleton()
    S.add([[1.0], ry.SY.topBoxGrasp, [GRIPPER, "box"], [1.0, 2.0], ry.SY.stable, [GRIPPER, "box"],
           [1.9, 2.1], ry.SY.downUp, [GRIPPER], [1.0], ry.SY.lift, ["box"],
           [2.0], ry.SY.topBoxPlace, [GRIPPER, "box", "target"], [2.0, -1.0], ry.SY.stable, [TABLE, "box"],
           [0.0, 2.0], ry.SY.dampMotion, [GRIPPER]])
    S.addExplicitCollisions(["l_palm", TABLE])
    S.addLiftPriors(["box"])
    return S


def _skeleton(plan, kind):
    def build(ry, C):
        S = plan(ry)
        if kind == "waypoints":
            return _Posed(S.getKomo_waypoints(C, 1e-1, 1e-2, 1e1))
        if kind == "path":
            return _Posed(S.getKomo_path(C, 10, 1e-1, 1e-1, 1e-2, 1e1))
        return _Posed(S.getKomo_finalSlice(C, 1e-1, 1e-2, 1e1))

    return build


def problems():
    """`(name, scene, layout, build)` per problem, and the `unused` x entries per name."""
    out = []
    for d in ["xy", "xz", "yx", "yz", "zx", "zy"]:
        out.append((f"top_grasp_{d}", komo3, ["q"], _ik(lambda ry, M, C, d=d: M.grasp_top_box(1.0, GRIPPER, "box", d))))
    for d in "xyz":
        body = lambda ry, M, C, d=d: (M.bias(1.0, _bias(C), 1e0), M.grasp_box(1.0, GRIPPER, "box", PALM, d, margin=0.02))  # noqa: E731
        out.append((f"box_grasp_{d}", komo3, ["q"], _ik(body)))
    out.append(("cylinder_grasp", komo3, ["q"], _ik(lambda ry, M, C: (M.bias(1.0, _bias(C), 1e0), M.grasp_cylinder(1.0, GRIPPER, "capsule", PALM)))))
    for g in "xyz":
        out.append((f"pnp_{g}_z", komo3, [FREE0, "q", "q"], _pnp(g, "z", [0.0, 0.2])))
    for p in ["x", "y", "xNeg", "zNeg"]:
        extra = lambda M: M.no_collisions([], [PALM, TABLE])  # noqa: E731
        out.append((f"endless_pnp_y_{p}", endless, [FREE0, "q", "q"], _pnp("y", p, [0.2, 0.3], homing=1e-1, extra=extra)))
    out.append(("top_pnp_yz", endless, [FREE0, "q", "q"], _top_pnp))
    # RAI also optimizes the prefix slice's copy of the non-stable transXY dof (it was added
    # after the prefix was frozen; nothing depends on it), then the stable hinge, then per
    # slice q and the transXY coordinates; robotic_rs has no such prefix entries.
    out.append(("push_waypoints", endless, [[0.0, 0.0], [0.0], "q", [0.0, 0.0], "q", [0.0, 0.0]], _push))
    out.append(("point_to_point_motion", komo3, ["path"], _motion))
    out.append(("push_motion_constraints", endless, ["path"], _push_motion))
    for kind in ("waypoints", "path", "finalSlice"):
        out.append((f"skeleton_touch_{kind}", table_box, ["qAll"], _skeleton(_plan_touch, kind)))
    out.append(("skeleton_top_path", table_box, ["qAll"], _skeleton(_plan_top, "path")))
    return out, {"push_waypoints": [0, 1]}


def x_start(C, M, layout):
    """The start decision vector of a problem (robotic's layout)."""
    if layout == ["path"]:
        return np.concatenate(list(M.komo.getPath()))
    if layout == ["qAll"]:
        return np.concatenate([np.asarray(r, dtype=float) for r in M.komo.getPath_qAll()])
    q = C.getJointState()
    return np.concatenate([q if p == "q" else np.asarray(p, dtype=float) for p in layout])
