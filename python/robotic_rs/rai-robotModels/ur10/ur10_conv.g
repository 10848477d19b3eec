# ur10_conv.g: ur10_robot.urdf of example-robot-data 6.0.0 (robots/ur_description),
# converted by robotic-rs' URDF import (scripts/convert_robot_models.py); do not edit, re-run the script.
# License: BSD; see LICENSE and NOTICE in this folder.
world: {}
world_joint (world): {}
base_link (world_joint): { mass: 4, inertia: [0.0061063308908, 0, 0, 0.0061063308908, 0, 0.01125] }
base_link_vis0 (base_link): { shape: mesh, mesh: <meshes/base.ply> }
base_link_coll0 (base_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/base_coll.ply> }
shoulder_pan_joint_origin (base_link): { pose: [0, 0, 0.1273, 1, 0, 0, 0] }
shoulder_pan_joint (shoulder_pan_joint_origin): { joint: hingeZ, limits: [-6.28318530718, 6.28318530718], q: [0] }
shoulder_link (shoulder_pan_joint): { mass: 7.778, inertia: [0.0314743125769, 0, 0, 0.0314743125769, 0, 0.021875625] }
shoulder_link_vis0 (shoulder_link): { shape: mesh, mesh: <meshes/shoulder.ply> }
shoulder_link_coll0 (shoulder_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/shoulder_coll.ply> }
shoulder_lift_joint_origin (shoulder_link): { pose: [0, 0.220941, 0, 0.7071067811882787, 0, 0.7071067811848163, 0] }
shoulder_lift_joint (shoulder_lift_joint_origin): { joint: hingeY, limits: [-6.28318530718, 6.28318530718], q: [0] }
upper_arm_link (shoulder_lift_joint): { mass: 12.93, inertia: [0.421753803798, 0, 0, 0.421753803798, 0, 0.036365625], com: [0, 0, 0.306] }
upper_arm_link_vis0 (upper_arm_link): { shape: mesh, mesh: <meshes/upperarm.ply> }
upper_arm_link_coll0 (upper_arm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/upperarm_coll.ply> }
elbow_joint_origin (upper_arm_link): { pose: [0, -0.1719, 0.612, 1, 0, 0, 0] }
elbow_joint (elbow_joint_origin): { joint: hingeY, limits: [-3.14159265359, 3.14159265359], q: [0] }
forearm_link (elbow_joint): { mass: 3.87, inertia: [0.111069694097, 0, 0, 0.111069694097, 0, 0.010884375], com: [0, 0, 0.28615] }
forearm_link_vis0 (forearm_link): { shape: mesh, mesh: <meshes/forearm.ply> }
forearm_link_coll0 (forearm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/forearm_coll.ply> }
wrist_1_joint_origin (forearm_link): { pose: [0, 0, 0.5723, 0.7071067811882787, 0, 0.7071067811848163, 0] }
wrist_1_joint (wrist_1_joint_origin): { joint: hingeY, limits: [-6.28318530718, 6.28318530718], q: [0] }
wrist_1_link (wrist_1_joint): { mass: 1.96, inertia: [0.0051082479567, 0, 0, 0.0051082479567, 0, 0.0055125] }
wrist_1_link_vis0 (wrist_1_link): { shape: mesh, mesh: <meshes/wrist1.ply> }
wrist_1_link_coll0 (wrist_1_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/wrist1_coll.ply> }
wrist_2_joint_origin (wrist_1_link): { pose: [0, 0.1149, 0, 1, 0, 0, 0] }
wrist_2_joint (wrist_2_joint_origin): { joint: hingeZ, limits: [-6.28318530718, 6.28318530718], q: [0] }
wrist_2_link (wrist_2_joint): { mass: 1.96, inertia: [0.0051082479567, 0, 0, 0.0051082479567, 0, 0.0055125] }
wrist_2_link_vis0 (wrist_2_link): { shape: mesh, mesh: <meshes/wrist2.ply> }
wrist_2_link_coll0 (wrist_2_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/wrist2_coll.ply> }
wrist_3_joint_origin (wrist_2_link): { pose: [0, 0, 0.1157, 1, 0, 0, 0] }
wrist_3_joint (wrist_3_joint_origin): { joint: hingeY, limits: [-6.28318530718, 6.28318530718], q: [0] }
wrist_3_link (wrist_3_joint): { mass: 0.202, inertia: [0.000526462289415, 0, 0, 0.000526462289415, 0, 0.000568125] }
wrist_3_link_vis0 (wrist_3_link): { shape: mesh, mesh: <meshes/wrist3.ply> }
wrist_3_link_coll0 (wrist_3_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/wrist3_coll.ply> }
ee_fixed_joint (wrist_3_link): { pose: [0, 0.0922, 0, 0.7071067811882787, 0, 0, 0.7071067811848163] }
ee_link (ee_fixed_joint): {}
ee_link_coll0 (ee_link): { pose: [-0.01, 0, 0, 1, 0, 0, 0], shape: box, size: [0.01, 0.01, 0.01], color: [1, 1, 1, 0.1], contact: -1 }
wrist_3_link-tool0_fixed_joint (wrist_3_link): { pose: [0, 0.0922, 0, 0.7071067811882787, -0.7071067811848163, 0, 0] }
tool0 (wrist_3_link-tool0_fixed_joint): {}
base_link-base_fixed_joint (base_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 0, -0, -1] }
base (base_link-base_fixed_joint): {}
