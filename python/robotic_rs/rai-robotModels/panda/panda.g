# Franka Emika Panda arm with hand, in the .g format of RAI / `robotic` 0.4.2.
#
# Kinematic offsets and joint limits: Franka's published Panda description
# (link lengths 0.333, 0.316, 0.0825, 0.384, 0.088, 0.107; flange-to-hand 45 deg).
# Frame names, collision capsules, gripper marker, palm and finger boxes: as
# RAI's model loads them (recorded in behaviour.md §M).
# Written fresh for robotic-rs.
#
# Visual meshes (meshes/*.ply, contact 0: display only; collisions use the capsules)
# are Franka's Apache-2.0 meshes, converted by scripts/convert_panda_meshes.py (see
# meshes/NOTICE). Each sits on the frame that equals its Franka link frame: link0 on
# panda_link0, link i on panda_joint<i>, the hand on panda_hand_joint, the finger on
# panda_finger_joint1 and, turned 180 deg about z, on panda_rightfinger_0.
#
# Every `*_origin` frame is written explicitly (instead of `pre:`) so that the
# frame IDs follow file order: joint frames get IDs 3 5 7 9 11 13 15.
# A joint frame carries only its joint; its offset lives in its `_origin` parent.
# Home pose q = [0 -0.5 0 -2 0 2 -0.5] is each joint's `q:`.

panda_base: {}
panda_link0 (panda_base): { shape: mesh, mesh: <meshes/link0.ply> }

panda_joint1_origin (panda_link0): { Q: "t(0 0 .333)" }
panda_joint1 (panda_joint1_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: 0,
  shape: mesh, mesh: <meshes/link1.ply>, color: [1 1 1 1] }

panda_joint2_origin (panda_joint1): { Q: "d(-90 1 0 0)" }
panda_joint2 (panda_joint2_origin): { joint: hingeZ, limits: [-1.7628, 1.7628], q: -.5,
  shape: mesh, mesh: <meshes/link2.ply>, color: [1 1 1 1] }

panda_joint3_origin (panda_joint2): { Q: "t(0 -.316 0) d(90 1 0 0)" }
panda_joint3 (panda_joint3_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: 0,
  shape: mesh, mesh: <meshes/link3.ply> }

panda_joint4_origin (panda_joint3): { Q: "t(.0825 0 0) d(90 1 0 0)" }
panda_joint4 (panda_joint4_origin): { joint: hingeZ, limits: [-3.0718, -.0698], q: -2,
  shape: mesh, mesh: <meshes/link4.ply> }

panda_joint5_origin (panda_joint4): { Q: "t(-.0825 .384 0) d(-90 1 0 0)" }
panda_joint5 (panda_joint5_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: 0,
  shape: mesh, mesh: <meshes/link5.ply> }

panda_joint6_origin (panda_joint5): { Q: "d(90 1 0 0)" }
panda_joint6 (panda_joint6_origin): { joint: hingeZ, limits: [.5, 3], q: 2,
  shape: mesh, mesh: <meshes/link6.ply> }

panda_joint7_origin (panda_joint6): { Q: "t(.088 0 0) d(90 1 0 0)" }
panda_joint7 (panda_joint7_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: -.5,
  shape: mesh, mesh: <meshes/link7.ply> }

# flange (jointless)
panda_joint8_origin (panda_joint7): { Q: "t(0 0 .107)" }
panda_joint8 (panda_joint8_origin): {}

# hand, mounted at -45 deg about the flange axis (jointless)
panda_hand_joint_origin (panda_joint8): { Q: "d(-45 0 0 1)" }
panda_hand_joint (panda_hand_joint_origin): { shape: mesh, mesh: <meshes/hand.ply> }

# fingers: finger 1 is an inactive prismatic joint, finger 2 mirrors it
panda_finger_joint1_origin (panda_hand_joint): { Q: "t(0 0 .0584)" }
panda_finger_joint2_origin (panda_hand_joint): { Q: "t(0 0 .0584)" }
panda_finger_joint1 (panda_finger_joint1_origin): { joint: transY, limits: [0, .04], q: .04, joint_active: false,
  shape: mesh, mesh: <meshes/finger.ply> }
panda_finger_joint2 (panda_finger_joint2_origin): { joint: transY, limits: [0, .04], mimic: panda_finger_joint1, joint_scale: -1 }
panda_rightfinger_0 (panda_finger_joint2): { Q: "d(180 0 0 1)", shape: mesh, mesh: <meshes/finger.ply> }

# collision capsules (contact -2: no collisions with the 2 nearest ancestor links)
panda_coll0 (panda_link0): { Q: "t(-.04 0 .03) d(90 0 1 0)", shape: capsule, size: [.1, .11], color: [1 1 1 .1], contact: -2 }
panda_coll1 (panda_joint1): { Q: "t(0 0 -.15)", shape: capsule, size: [.2, .08], color: [1 1 1 .1], contact: -2 }
panda_coll3 (panda_joint3): { Q: "t(0 0 -.15)", shape: capsule, size: [.2, .08], color: [1 1 1 .1], contact: -2 }
panda_coll5 (panda_joint5): { Q: "t(0 .02 -.2)", shape: capsule, size: [.22, .09], color: [1 1 1 .1], contact: -2 }
panda_coll2 (panda_joint2): { shape: capsule, size: [.12, .12], color: [1 1 1 .1], contact: -2 }
panda_coll4 (panda_joint4): { shape: capsule, size: [.12, .08], color: [1 1 1 .1], contact: -2 }
panda_coll6 (panda_joint6): { Q: "t(0 0 -.04)", shape: capsule, size: [.1, .07], color: [1 1 1 .1], contact: -2 }
panda_coll7 (panda_joint7): { Q: "t(0 0 .01)", shape: capsule, size: [.1, .07], color: [1 1 1 .1], contact: -2 }

# grasp point between the finger tips, .2105 along the flange axis;
# turned 180 deg about x, then -45 deg about the new z (the hand's mounting angle)
gripper (panda_joint7): { Q: "t(0 0 .2105) d(180 1 0 0) d(-45 0 0 1)", shape: marker, size: [.03], color: [.9 .9 .9], logical: { is_gripper: true } }

palm (panda_hand_joint): { Q: "d(90 1 0 0)", shape: capsule, size: [.14, .07], color: [1 1 1 .1], contact: -3 }
finger1 (panda_finger_joint1): { Q: "t(0 .008 .045)", shape: ssBox, size: [.02, .016, .02, .005], color: [1 1 1 .1], contact: -2 }
finger2 (panda_finger_joint2): { Q: "t(0 -.008 .045)", shape: ssBox, size: [.02, .016, .02, .005], color: [1 1 1 .1], contact: -2 }
