# Robotiq 2F-85 gripper: the URDF conversion robotiq_2f85_conv.g
# (scripts/convert_robot_models.py) below a base frame `robotiq_base`, with RAI's gripper
# frames: `gripper` (marker between the finger pads: x the closing direction, z pointing
# back into the gripper), `palm` and `finger1`/`finger2` (collision proxies, contact -2).
# One dof, `robotiq_85_left_knuckle_joint` in [0, 0.8] (0 open, 0.8 closed); the other
# five knuckle and tip joints mimic it. `C.addFile('robotiq/robotiq.g')` returns
# `robotiq_base`, e.g. to attach it with `.setParent(C.getFrame('panda_joint7'))`.

robotiq_base: {}
Include: <robotiq_2f85_conv.g>
Edit robotiq_85_base_link (robotiq_base): {}

# The pads' center at a half-closed grasp (q = 0.4): 0.136 along the approach axis.
gripper (robotiq_85_base_link): { Q: "t(0 0 .136) d(180 1 0 0)", shape: marker, size: [.03], color: [.9 .9 .9], logical: { is_gripper: true } }
palm (robotiq_85_base_link): { Q: "t(0 0 .05) d(90 0 1 0)", shape: capsule, size: [.05, .045], color: [1 1 1 .1], contact: -2 }
# Each finger pad's inner face lies 0.025 inside its tip link, from 0.002 to 0.051 along z.
finger1 (robotiq_85_left_finger_tip_link): { Q: "t(-.019 0 .027)", shape: ssBox, size: [.012, .022, .05, .004], color: [1 1 1 .1], contact: -2 }
finger2 (robotiq_85_right_finger_tip_link): { Q: "t(.019 0 .027)", shape: ssBox, size: [.012, .022, .05, .004], color: [1 1 1 .1], contact: -2 }
