"""Collision queries against robotic 0.4.2: features.json (pandaSingle + box, with and without
`box.setContact(1)`) and two_pandas.json (behaviour.md §F2.3's two-pandas example).

Compared: `getCollidablePairs()` as a set of unordered pairs; `getCollisions()` as a set with
distances to 1e-6; `coll_totalViolation()` and `accumulatedCollisions` (value and J). The
documented divergences are decided by rule (see test_features.py):

* pairs whose convex cores intersect: RAI reports −(r_A + r_B), we the true penetration, so
  ours is deeper, and totals differ by exactly those differences (box–table: ours is the
  minimal translation, checked in closed form below);
* `accumulatedCollisions` right after `setJointState`: RAI's proxy cache is cleared (0); ours
  is recomputed from the current state (behaviour.md §F3: never stale);
* `getCollisions(belowMargin > 0)`: RAI's broadphase misses some pairs below the margin (e.g.
  the two fingers 8 cm apart at margin 0.1): RAI's list is a subset of ours, and every pair
  of ours really is below the margin.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, load_reference, rotation_from_quaternion
from test_features import cores_intersect_in_rai, feature_config, frame, parallel

TOL = 1e-6


def unordered(flat: list[str]) -> set[tuple[str, str]]:
    """`getCollidablePairs()`'s flat [A1, B1, A2, B2, ...] as a set of sorted pairs."""
    assert len(flat) % 2 == 0
    pairs = [tuple(sorted(flat[i : i + 2])) for i in range(0, len(flat), 2)]
    assert len(set(pairs)) == len(pairs), "a pair listed twice"
    return set(pairs)  # type: ignore[arg-type]


def as_dict(collisions: list[Any]) -> dict[tuple[str, str], float]:
    out: dict[tuple[str, str], float] = {}
    for a, b, d in collisions:
        key = tuple(sorted((a, b)))
        assert key not in out, f"{key} reported twice"
        out[key] = float(d)  # type: ignore[index]
    return out  # type: ignore[return-value]


def compare_collision_lists(C: ry.Config, ours: dict, rai: dict, what: str) -> float:
    """Same pairs; distances equal except where RAI's cores intersect (ours deeper there).
    Returns Σ (our penetration − RAI's) over those exception pairs."""
    assert set(ours) == set(rai), f"{what}: ours only {set(ours) - set(rai)}, RAI only {set(rai) - set(ours)}"
    extra = 0.0
    for pair, d in rai.items():
        if cores_intersect_in_rai(C, list(pair), -d):
            assert ours[pair] <= d + 1e-9, f"{what} {pair}: ours {ours[pair]} not deeper than RAI's {d}"
            extra += d - ours[pair]
        else:
            assert abs(ours[pair] - d) < TOL, f"{what} {pair}: {ours[pair]} vs {d}"
    return extra


def check_acc(C: ry.Config, rec: dict[str, Any], expected_y: float, compare_J: bool, what: str) -> None:
    y, J = C.eval(ry.FS.accumulatedCollisions, [])
    assert np.shape(J) == tuple(rec["J_shape"]), what
    assert_close(y, [expected_y], TOL, f"{what}: y")
    if compare_J:
        assert_close(J, rec["J"], TOL, f"{what}: J")


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("features")


@pytest.mark.parametrize("box_contact", [False, True])
def test_collidable_pairs_match_rai(ref: dict[str, Any], box_contact: bool) -> None:
    C = feature_config(box_contact)
    expected = ref["box_contact_1"]["getCollidablePairs"] if box_contact else ref["getCollidablePairs"]
    flat = C.getCollidablePairs()
    assert unordered(flat) == unordered(expected)
    ids = {n: i for i, n in enumerate(C.getFrameNames())}
    assert all(ids[flat[i]] < ids[flat[i + 1]] for i in range(0, len(flat), 2)), "A.ID < B.ID"


@pytest.mark.parametrize("si", range(6))
def test_collision_queries(ref: dict[str, Any], si: int) -> None:
    """features.json's per-state sequence (its protocol.collisions), on one configuration."""
    C = feature_config()
    state = ref["states"][si]
    rec = state["collisions"]
    C.setJointState(state["q"])

    # RAI: 0 (cache cleared by setJointState). Ours: the current collisions.
    y_fresh, J_fresh = C.eval(ry.FS.accumulatedCollisions, [])
    C.computeCollisions()
    y, J = C.eval(ry.FS.accumulatedCollisions, [])
    assert_close(y_fresh, y, 0.0, "accumulatedCollisions before vs after computeCollisions")
    assert_close(J_fresh, J, 0.0)
    if not rec["getCollisions"]:
        assert rec["accumulatedCollisions_after_setJointState"]["y"] == [0.0]

    ours = as_dict(C.getCollisions())
    assert all(d <= 0.0 for d in ours.values())
    extra = compare_collision_lists(C, ours, as_dict(rec["getCollisions"]), f"state {si} getCollisions")
    rai_total = rec["coll_totalViolation"]
    total = C.coll_totalViolation()
    assert total == pytest.approx(sum(-d for d in ours.values()), abs=1e-12)
    assert total == pytest.approx(rai_total + extra, abs=TOL)
    maximal = C.coll_totalViolation(True)
    assert maximal == pytest.approx(max([-d for d in ours.values()], default=0.0), abs=1e-12)
    if extra == 0.0:
        assert maximal == pytest.approx(rec["coll_totalViolation_return_maximal"]["value"], abs=TOL)
    for key in ("accumulatedCollisions_after_computeCollisions", "accumulatedCollisions_after_coll_totalViolation"):
        check_acc(C, rec[key], rai_total + extra, compare_J=extra == 0.0, what=f"state {si} {key}")

    # Below a margin: RAI's list ⊆ ours, ours all below the margin and equal to negDistance.
    ours01 = as_dict(C.getCollisions(0.1))
    rai01 = as_dict(rec["getCollisions_belowMargin_0.1"])
    assert set(rai01) <= set(ours01), set(rai01) - set(ours01)
    compare_collision_lists(C, {k: ours01[k] for k in rai01}, rai01, f"state {si} getCollisions(0.1)")
    for (a, b), d in ours01.items():
        assert d <= 0.1
        assert -C.eval(ry.FS.negDistance, [a, b])[0][0] == pytest.approx(d, abs=1e-12)

    for e in rec["negDistance_of_reported_pairs"]:
        frames, nd = e["frames"], e["negDistance"]
        y, J = C.eval(ry.FS.negDistance, frames)
        what = f"state {si} negDistance{frames}"
        if cores_intersect_in_rai(C, frames, nd["y"][0]):
            assert y[0] >= nd["y"][0] - 1e-9, what
            continue
        assert_close(y, nd["y"], TOL, what)
        assert_close(J, nd["J"], TOL, f"{what}: J")
        if nd["y"][0] < 0:  # normals only when separated (README)
            assert_close(C.eval(ry.FS.pairCollision_normal, frames)[0], e["pairCollision_normal"]["y"], TOL, what)


def box_table_depth() -> float:
    """The box (ssBox [.2,.3,.1,.02] at z = .5, quaternion [1,.2,.3,.1]) reaches into the table
    (ssBox 2.5 × 2.5 × .1 at z = .6, bottom face at .55) from below; the table is 2.5 m wide, so
    the shortest way out is straight down: depth = (highest point of the box) − 0.55."""
    R = rotation_from_quaternion([1, 0.2, 0.3, 0.1])
    core_half = np.array([0.2, 0.3, 0.1]) / 2 - 0.02
    top = 0.5 + np.abs(R[2]) @ core_half + 0.02
    return float(top - 0.55)


def test_box_contact(ref: dict[str, Any]) -> None:
    """`box.setContact(1)`: box–table now collides. RAI: −0.04 (= −(r_box + r_table), its
    core-intersection answer); ours: the minimal translation."""
    C = feature_config(box_contact=True)
    depth = box_table_depth()
    assert depth == pytest.approx(0.08491, abs=1e-5)
    for si, rec in enumerate(ref["box_contact_1"]["states"]):
        C.setJointState(rec["q"])
        C.computeCollisions()
        ours = as_dict(C.getCollisions())
        assert ours[("box", "table")] == pytest.approx(-depth, abs=1e-9)
        extra = compare_collision_lists(C, ours, as_dict(rec["getCollisions"]), f"box_contact state {si}")
        assert extra > 0.04, "box–table is always one of the exception pairs"
        total = C.coll_totalViolation()
        assert total == pytest.approx(rec["coll_totalViolation"] + extra, abs=TOL)
        check_acc(C, rec["accumulatedCollisions"], total, compare_J=False, what=f"box_contact state {si}")
        if len(ours) == 1:  # box–table only: exactly the closed-form depth, and the box has no dofs
            assert total == pytest.approx(depth, abs=1e-9)
            assert_close(C.eval(ry.FS.accumulatedCollisions, [])[1], rec["accumulatedCollisions"]["J"], 0.0)


# ------------------------------------------------------------------------ two pandas


@pytest.fixture(scope="module")
def two_pandas_ref() -> dict[str, Any]:
    return load_reference("two_pandas")


def two_pandas() -> ry.Config:
    """two_pandas.json's protocol (behaviour.md §F2.3)."""
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    C.addFile(ry.raiPath("panda/panda.g"), "r_")
    frame(C, "r_panda_base").setPosition([0, 0.5, 0])
    return C


def test_two_pandas(two_pandas_ref: dict[str, Any]) -> None:
    ref = two_pandas_ref
    C = two_pandas()
    assert C.getFrameNames() == ref["frame_names"]
    assert C.getJointNames() == ref["joint_names"]
    assert unordered(C.getCollidablePairs()) == unordered(ref["getCollidablePairs"])

    for label, rec in (("home", ref["home"]), ("state", ref["state"])):
        if label == "state":
            C.setJointState([1.0, -0.8, -1.0, -0.8], ["panda_joint1", "panda_joint2", "r_panda_joint1", "r_panda_joint2"])
            assert_close(C.getJointState(), rec["q"], 1e-12, "q")
        for e in rec["negDistance"]:
            frames = e["frames"]
            y, J = C.eval(ry.FS.negDistance, frames)
            what = f"{label} negDistance{frames}"
            if frames[0] == frames[1]:
                # A capsule with itself: 2r. RAI agrees at home; at the other state its answer
                # to this degenerate query depends on the pose and on earlier calls (0.2055
                # recorded, 0.2172 on a fresh config), so it is not compared there.
                assert_close(y, [0.14], 1e-12, what)
                if label == "home":
                    assert_close(y, e["y"], TOL, what)
                continue
            assert_close(y, e["y"], TOL, what)
            both_capsules = all(frame(C, f).getShapeType() == ry.ST.capsule for f in frames)
            if not (both_capsules and parallel(C, frames)):  # parallel capsules: a kink
                assert_close(J, e["J"], TOL, f"{what}: J")
        C.computeCollisions()
        ours = as_dict(C.getCollisions())
        assert compare_collision_lists(C, ours, as_dict(rec["getCollisions"]), label) == 0.0
        assert C.coll_totalViolation() == pytest.approx(rec["coll_totalViolation"], abs=TOL)
        assert C.coll_totalViolation(True) == pytest.approx(rec["coll_totalViolation_return_maximal"], abs=TOL)
        acc = rec["accumulatedCollisions_after_computeCollisions"]
        check_acc(C, acc, rec["coll_totalViolation"], compare_J=True, what=f"{label} accumulatedCollisions")
        for e in rec["negDistance_of_reported_pairs"]:
            y, J = C.eval(ry.FS.negDistance, e["frames"])
            assert_close(y, e["negDistance"]["y"], TOL, f"{label} {e['frames']}")
            assert_close(J, e["negDistance"]["J"], TOL, f"{label} {e['frames']}: J")

    # behaviour.md §F2.3's rounded tutorial values.
    nd = {tuple(e["frames"]): e["y"][0] for e in ref["state"]["negDistance"]}
    assert nd[("palm", "r_palm")] == pytest.approx(0.1399, abs=1e-4)
    assert nd[("panda_coll7", "r_panda_coll7")] == pytest.approx(0.0829, abs=1e-4)
    assert nd[("panda_coll6", "r_panda_coll6")] == pytest.approx(-0.051, abs=1e-3)
    assert C.coll_totalViolation() == pytest.approx(0.4916, abs=1e-4)


# ------------------------------------------------------------------------ behaviour


def spheres(gap: float) -> ry.Config:
    C = ry.Config()
    C.addFrame("A").setShape(ry.ST.sphere, [0.1]).setContact(1)
    C.addFrame("B").setShape(ry.ST.sphere, [0.1]).setContact(1).setPosition([0.2 + gap, 0, 0])
    return C


def test_only_penetrations_at_margin_zero() -> None:
    C = spheres(0.0005)  # a 0.5 mm gap
    assert C.getCollisions() == []
    assert C.coll_totalViolation() == 0.0
    (hit,) = C.getCollisions(0.001)
    assert hit[2] == pytest.approx(0.0005, abs=1e-12)
    C = spheres(-0.01)
    assert as_dict(C.getCollisions()) == pytest.approx({("A", "B"): -0.01}, abs=1e-12)
    assert C.coll_totalViolation() == pytest.approx(0.01, abs=1e-12)


def test_collisions_follow_pose_changes() -> None:
    """RAI keeps stale proxies after setPosition even across computeCollisions (behaviour.md
    §F3); ours always reflect the current geometry."""
    C = spheres(0.1)
    C.addFrame("rail")
    C.addFrame("C", "rail").setJoint(ry.JT.transX).setShape(ry.ST.sphere, [0.1]).setContact(1)
    C.setJointState([2.0])
    C.computeCollisions()
    assert C.getCollisions() == []
    frame(C, "B").setPosition([0.15, 0, 0])
    C.computeCollisions()
    assert as_dict(C.getCollisions()) == pytest.approx({("A", "B"): -0.05}, abs=1e-12)
    assert C.eval(ry.FS.accumulatedCollisions, [])[0] == pytest.approx([0.05], abs=1e-12)
    C.setJointState([0.1])  # C onto A (0.1 deep) and B (0.15 deep)
    assert C.eval(ry.FS.accumulatedCollisions, [])[0] == pytest.approx([0.3], abs=1e-12)
    assert C.coll_totalViolation() == pytest.approx(0.3, abs=1e-12)
    assert C.coll_totalViolation(True) == pytest.approx(0.15, abs=1e-12)
    frame(C, "B").setPosition([3.0, 0, 0])
    assert C.coll_totalViolation() == pytest.approx(0.1, abs=1e-12)


def test_collidable_marker_is_an_error(tmp_path: Any) -> None:
    """RAI raises `collision object can't be a marker` in the collision engine; we refuse it
    as early as possible: at setContact, or (from a file) at the first collision query."""
    C = feature_config()
    with pytest.raises(ry.RyError, match="marker"):
        frame(C, "target").setContact(1)
    C.computeCollisions()  # the refused flag left nothing behind
    g = tmp_path / "marker.g"
    g.write_text("A: { shape: sphere, size: [.1], contact: 1 }\nM: { shape: marker, size: [.1], contact: 1 }\n")
    D = ry.Config()
    try:
        D.addFile(str(g))
    except ry.RyError as e:
        assert "marker" in str(e)
        return
    for call in (D.computeCollisions, D.getCollisions, D.coll_totalViolation):
        with pytest.raises(ry.RyError, match="marker"):
            call()


def test_report_counts_the_proxies_of_the_last_computation():
    C = ry.Config()
    for name, z in (("a", 1.0), ("b", 1.15), ("c", 1.3)):
        C.addFrame(name).setShape(ry.ST.sphere, [0.1]).setPosition([0, 0, z]).setContact(1)
    assert "#proxies=0 " in C.report()
    C.computeCollisions()
    n = len(C.getCollisions())
    assert n == 2 and f"#proxies={n} " in C.report()  # a–b and b–c overlap, a–c do not
    C.getCollisions(1.0)  # a margin of 1 m takes every pair
    assert "#proxies=3 " in C.report()
