"""The RAI tutorial 1 (shared seed), run headless with robotic_rs, printing what it computes.

Run: python examples/tutorial1.py   (after installing robotic-rs)
"""

import os
import time

import numpy as np
import robotic_rs as ry

HERE = os.path.dirname(os.path.abspath(__file__))

print("== 2 Introduction: a frame")
C = ry.Config()
f = C.addFrame(name="first")
f.setShape(type=ry.ST.marker, size=[0.3])
f.setPosition([0.0, 0.0, 0.5])
f.setQuaternion([1.0, 0.3, 0.0, 0.0])
print("frame name:", f.name)
print("pos:", f.getPosition())
print("quat:", f.getQuaternion())
C.view()

print("== 3 Adding a box")
C.clear()
box1 = C.addFrame(name="box1")
box1.setShape(ry.ST.ssBox, size=[0.5, 0.5, 0.5, 0.05]).setPosition([0, 0, 0.5]).setQuaternion([1, 0.3, 0, 0]).setColor([1, 0, 0])
C.view()

print("== 4 Relative positions")
box2 = C.addFrame(name="box2", parent="box1")
box2.setShape(ry.ST.ssBox, size=[0.5, 0.5, 0.5, 0.05])
box2.setRelativePosition([0, 0, 1])
box2.setColor([0, 0, 1])
print("box2 position:", box2.getPosition())
print("box2 quaternion:", box2.getQuaternion())
C.view()

print("== 5 Two-link manipulator")
K = ry.Config()
K.addFile(os.path.join(HERE, "two_link_manipulator.g"))
print("frames:", K.getFrameNames())
print("joint state:", K.getJointState())
K.view()

print("== 6 Features")
C.clear()
C = ry.Config()
C.addFile(ry.raiPath("panda/panda.g"))
q = C.getJointState()
[y, J] = C.eval(ry.FS.position, ["gripper"])
print("feature value:", y, "\nJacobian:", J)
C.view()

print("== 7 Inverse kinematics")
C = ry.Config()
C.addFile(ry.raiPath("../rai-robotModels/scenarios/pandaSingle.g"))
C.view()
target = C.addFrame("target", "table")
target.setShape(ry.ST.marker, [0.1])
target.setRelativePosition([0.0, 0.3, 0.3])
pos = target.getPosition()
cen = pos.copy()
C.view()


def IK(C, target, qHome):
    q0 = C.getJointState()
    komo = ry.KOMO(C, 1, 1, 0, True)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], q0)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
    komo.addObjective([], ry.FS.positionDiff, ["l_gripper", target], ry.OT.eq, [1e1])
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return [komo.getPath()[0], ret]


qHome = C.getJointState()
q_target, ret = IK(C, "target", qHome)
print(ret)
C.setJointState(q_target)
print("gripper at:", C.getFrame("l_gripper").getPosition(), "target:", target.getPosition())
C.view()

np.random.seed(0)
for _ in range(20):
    time.sleep(0.01)
    pos = cen + 0.98 * (pos - cen) + 0.02 * np.random.randn(3)
    target.setPosition(pos)
    q_target, ret = IK(C, "target", qHome)
    print(ret)
    C.setJointState(q_target)
    C.view()

print("== 8 Theory of inverse kinematics")
K = ry.Config()
K.addFile(os.path.join(HERE, "two_link_manipulator.g"))
n = K.getJointDimension()
q = K.getJointState()
w = 1e-1
W = w * np.identity(n)
y_target = [0.0, 0.7, 0.7]
for _ in range(10):
    y, J = K.eval(ry.FS.position, ["end-effector"])
    q += np.linalg.inv(J.T @ J + W) @ J.T @ (y_target - y)
    K.setJointState(q)
    K.view()
print("q:", q, "end-effector:", K.eval(ry.FS.position, ["end-effector"])[0])
