# panda_arm_hand_conv.yml: panda.urdf of example-robot-data 6.0.0 (robots/panda_description),
# converted by robotic-rs' URDF import (scripts/convert_robot_models.py); do not edit, re-run the script.
# License: Apache-2.0; see LICENSE and NOTICE in this folder.
panda_link0: { mass: 0.629769, inertia: [0.00315, 8.2904e-7, 0.00015, 0.00388, 8.2299e-6, 0.004285], com: [-0.041018, -0.00014, 0.049974] }
panda_link0_vis0 (panda_link0): { shape: mesh, mesh: <meshes/link0.ply> }
panda_joint1_origin (panda_link0): { pose: [0, 0, 0.333, 1, 0, 0, 0] }
panda_joint1 (panda_joint1_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: [0] }
panda_link1 (panda_joint1): { mass: 4.970684, inertia: [0.70337, -0.000139, 0.006772, 0.70661, 0.019169, 0.009117], com: [0.003875, 0.002081, -0.04762] }
panda_link1_vis0 (panda_link1): { shape: mesh, mesh: <meshes/link1.ply> }
panda_joint2_origin (panda_link1): { pose: [0, 0, 0, 0.7071067811865476, -0.7071067811865475, 0, 0] }
panda_joint2 (panda_joint2_origin): { joint: hingeZ, limits: [-1.7628, 1.7628], q: [0] }
panda_link2 (panda_joint2): { mass: 0.646926, inertia: [0.007962, -0.003925, 0.010254, 0.02811, 0.000704, 0.025995], com: [-0.003141, -0.02872, 0.003495] }
panda_link2_vis0 (panda_link2): { shape: mesh, mesh: <meshes/link2.ply> }
panda_joint3_origin (panda_link2): { pose: [0, -0.316, 0, 0.7071067811865476, 0.7071067811865475, 0, 0] }
panda_joint3 (panda_joint3_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: [0] }
panda_link3 (panda_joint3): { mass: 3.228604, inertia: [0.037242, -0.004761, -0.011396, 0.036155, -0.012805, 0.01083], com: [0.027518, 0.039252, -0.066502] }
panda_link3_vis0 (panda_link3): { shape: mesh, mesh: <meshes/link3.ply> }
panda_joint4_origin (panda_link3): { pose: [0.0825, 0, 0, 0.7071067811865476, 0.7071067811865475, 0, 0] }
panda_joint4 (panda_joint4_origin): { joint: hingeZ, limits: [-3.0718, -0.0698], q: [0] }
panda_link4 (panda_joint4): { mass: 3.587895, inertia: [0.025853, 0.007796, -0.001332, 0.019552, 0.008641, 0.028323], com: [-0.05317, 0.104419, 0.027454] }
panda_link4_vis0 (panda_link4): { shape: mesh, mesh: <meshes/link4.ply> }
panda_joint5_origin (panda_link4): { pose: [-0.0825, 0.384, 0, 0.7071067811865476, -0.7071067811865475, 0, 0] }
panda_joint5 (panda_joint5_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: [0] }
panda_link5 (panda_joint5): { mass: 1.225946, inertia: [0.035549, -0.002117, -0.004037, 0.029474, 0.000229, 0.008627], com: [-0.011953, 0.041065, -0.038437] }
panda_link5_vis0 (panda_link5): { shape: mesh, mesh: <meshes/link5.ply> }
panda_joint6_origin (panda_link5): { pose: [0, 0, 0, 0.7071067811865476, 0.7071067811865475, 0, 0] }
panda_joint6 (panda_joint6_origin): { joint: hingeZ, limits: [-0.0175, 3.7525], q: [0] }
panda_link6 (panda_joint6): { mass: 1.666555, inertia: [0.001964, 0.000109, -0.001158, 0.004354, 0.000341, 0.005433], com: [0.060149, -0.014117, -0.010517] }
panda_link6_vis0 (panda_link6): { shape: mesh, mesh: <meshes/link6.ply> }
panda_joint7_origin (panda_link6): { pose: [0.088, 0, 0, 0.7071067811865476, 0.7071067811865475, 0, 0] }
panda_joint7 (panda_joint7_origin): { joint: hingeZ, limits: [-2.8973, 2.8973], q: [0] }
panda_link7 (panda_joint7): { mass: 0.735522, inertia: [0.012516, -0.000428, -0.001196, 0.010027, -0.000741, 0.004815], com: [0.010517, -0.004252, 0.061597] }
panda_link7_vis0 (panda_link7): { shape: mesh, mesh: <meshes/link7.ply> }
panda_joint8 (panda_link7): { pose: [0, 0, 0.107, 1, 0, 0, 0] }
panda_link8 (panda_joint8): {}
panda_hand_joint (panda_link8): { pose: [0, 0, 0, 0.9238795325112867, 0, 0, -0.3826834323650898] }
panda_hand (panda_hand_joint): { mass: 0.73, inertia: [0.001, 0, 0, 0.0025, 0, 0.0017], com: [-0.01, 0, 0.03] }
panda_hand_vis0 (panda_hand): { shape: mesh, mesh: <meshes/hand.ply> }
panda_hand_tcp_joint (panda_hand): { pose: [0, 0, 0.1034, 1, 0, 0, 0] }
panda_hand_tcp (panda_hand_tcp_joint): {}
panda_finger_joint1_origin (panda_hand): { pose: [0, 0, 0.0584, 1, 0, 0, 0] }
panda_finger_joint1 (panda_finger_joint1_origin): { joint: transY, limits: [0, 0.04], q: [0] }
panda_leftfinger (panda_finger_joint1): { mass: 0.015, inertia: [2.3749999999999997e-6, 0, 0, 2.3749999999999997e-6, 0, 7.5e-7] }
panda_leftfinger_vis0 (panda_leftfinger): { shape: mesh, mesh: <meshes/finger.ply> }
panda_finger_joint2_origin (panda_hand): { pose: [0, 0, 0.0584, 1, 0, 0, 0] }
panda_finger_joint2 (panda_finger_joint2_origin): { joint: transY, joint_scale: -1, limits: [0, 0.04], mimic: panda_finger_joint1 }
panda_rightfinger (panda_finger_joint2): { mass: 0.015, inertia: [2.3749999999999997e-6, 0, 0, 2.3749999999999997e-6, 0, 7.5e-7] }
panda_rightfinger_vis0 (panda_rightfinger): { pose: [0, 0, 0, 6.123233995736766e-17, 0, 0, 1], shape: mesh, mesh: <meshes/finger.ply> }
