# g1_29dof_conv.g: g1_29dof_rev_1_0.urdf of example-robot-data 6.0.0 (robots/g1_description),
# converted by robotic-rs' URDF import (scripts/convert_robot_models.py); do not edit, re-run the script.
# License: BSD-3-Clause; see LICENSE and NOTICE in this folder.
pelvis: { mass: 3.813, inertia: [0.010549, 0, 2.1e-6, 0.0093089, 0, 0.0079184], com: [0, 0, -0.07605] }
pelvis_vis0 (pelvis): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/pelvis.ply> }
pelvis_contour_joint (pelvis): {}
pelvis_contour_link (pelvis_contour_joint): { mass: 0.001, inertia: [1e-7, 0, 0, 1e-7, 0, 1e-7] }
pelvis_contour_link_vis0 (pelvis_contour_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/pelvis_contour_link.ply> }
pelvis_contour_link_coll0 (pelvis_contour_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/pelvis_contour_link.ply> }
left_hip_pitch_joint_origin (pelvis): { pose: [0, 0.064452, -0.1027, 1, 0, 0, 0] }
left_hip_pitch_joint (left_hip_pitch_joint_origin): { joint: hingeY, limits: [-2.5307, 2.8798], q: [0] }
left_hip_pitch_link (left_hip_pitch_joint): { mass: 1.35, inertia: [0.001811, 0.0000368, -0.0000344, 0.0014193, 0.000171, 0.0012812], com: [0.002741, 0.047791, -0.02606] }
left_hip_pitch_link_vis0 (left_hip_pitch_link): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/left_hip_pitch_link.ply> }
left_hip_pitch_link_coll0 (left_hip_pitch_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_hip_pitch_link.ply> }
left_hip_roll_joint_origin (left_hip_pitch_link): { pose: [0, 0.052, -0.030465, 0.9961786849744957, 0, -0.08733858026373247, 0] }
left_hip_roll_joint (left_hip_roll_joint_origin): { joint: hingeX, limits: [-0.5236, 2.9671], q: [0] }
left_hip_roll_link (left_hip_roll_joint): { mass: 1.52, inertia: [0.0023773, -3.8e-6, -0.0003908, 0.0024123, 0.0000184, 0.0016595], com: [0.029812, -0.001045, -0.087934] }
left_hip_roll_link_vis0 (left_hip_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_hip_roll_link.ply> }
left_hip_roll_link_coll0 (left_hip_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_hip_roll_link.ply> }
left_hip_yaw_joint_origin (left_hip_roll_link): { pose: [0.025001, 0, -0.12412, 1, 0, 0, 0] }
left_hip_yaw_joint (left_hip_yaw_joint_origin): { joint: hingeZ, limits: [-2.7576, 2.7576], q: [0] }
left_hip_yaw_link (left_hip_yaw_joint): { mass: 1.702, inertia: [0.0057774, -0.0005411, -0.0023948, 0.0076124, -0.0007072, 0.003149], com: [-0.057709, -0.010981, -0.15078] }
left_hip_yaw_link_vis0 (left_hip_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_hip_yaw_link.ply> }
left_hip_yaw_link_coll0 (left_hip_yaw_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_hip_yaw_link.ply> }
left_knee_joint_origin (left_hip_yaw_link): { pose: [-0.078273, 0.0021489, -0.17734, 0.9961786849744957, 0, 0.08733858026373247, 0] }
left_knee_joint (left_knee_joint_origin): { joint: hingeY, limits: [-0.087267, 2.8798], q: [0] }
left_knee_link (left_knee_joint): { mass: 1.932, inertia: [0.011329, 0.0000482, -0.0000449, 0.011277, -0.0007146, 0.0015168], com: [0.005457, 0.003964, -0.12074] }
left_knee_link_vis0 (left_knee_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_knee_link.ply> }
left_knee_link_coll0 (left_knee_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_knee_link.ply> }
left_ankle_pitch_joint_origin (left_knee_link): { pose: [0, -0.000094445, -0.30001, 1, 0, 0, 0] }
left_ankle_pitch_joint (left_ankle_pitch_joint_origin): { joint: hingeY, limits: [-0.87267, 0.5236], q: [0] }
left_ankle_pitch_link (left_ankle_pitch_joint): { mass: 0.074, inertia: [8.4e-6, 0, -2.9e-6, 0.0000189, 0, 0.0000126], com: [-0.007269, 0, 0.011137] }
left_ankle_pitch_link_vis0 (left_ankle_pitch_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_ankle_pitch_link.ply> }
left_ankle_pitch_link_coll0 (left_ankle_pitch_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_ankle_pitch_link.ply> }
left_ankle_roll_joint_origin (left_ankle_pitch_link): { pose: [0, 0, -0.017558, 1, 0, 0, 0] }
left_ankle_roll_joint (left_ankle_roll_joint_origin): { joint: hingeX, limits: [-0.2618, 0.2618], q: [0] }
left_ankle_roll_link (left_ankle_roll_joint): { mass: 0.608, inertia: [0.0002231, 2e-7, 0.0000891, 0.0016161, -1e-7, 0.0016667], com: [0.026505, 0, -0.016425] }
left_ankle_roll_link_vis0 (left_ankle_roll_link): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/left_ankle_roll_link.ply> }
left_ankle_roll_link_coll0 (left_ankle_roll_link): { pose: [-0.05, 0.025, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
left_ankle_roll_link_coll1 (left_ankle_roll_link): { pose: [-0.05, -0.025, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
left_ankle_roll_link_coll2 (left_ankle_roll_link): { pose: [0.12, 0.03, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
left_ankle_roll_link_coll3 (left_ankle_roll_link): { pose: [0.12, -0.03, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
right_hip_pitch_joint_origin (pelvis): { pose: [0, -0.064452, -0.1027, 1, 0, 0, 0] }
right_hip_pitch_joint (right_hip_pitch_joint_origin): { joint: hingeY, limits: [-2.5307, 2.8798], q: [0] }
right_hip_pitch_link (right_hip_pitch_joint): { mass: 1.35, inertia: [0.001811, -0.0000368, -0.0000344, 0.0014193, -0.000171, 0.0012812], com: [0.002741, -0.047791, -0.02606] }
right_hip_pitch_link_vis0 (right_hip_pitch_link): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/right_hip_pitch_link.ply> }
right_hip_pitch_link_coll0 (right_hip_pitch_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_hip_pitch_link.ply> }
right_hip_roll_joint_origin (right_hip_pitch_link): { pose: [0, -0.052, -0.030465, 0.9961786849744957, 0, -0.08733858026373247, 0] }
right_hip_roll_joint (right_hip_roll_joint_origin): { joint: hingeX, limits: [-2.9671, 0.5236], q: [0] }
right_hip_roll_link (right_hip_roll_joint): { mass: 1.52, inertia: [0.0023773, 3.8e-6, -0.0003908, 0.0024123, -0.0000184, 0.0016595], com: [0.029812, 0.001045, -0.087934] }
right_hip_roll_link_vis0 (right_hip_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_hip_roll_link.ply> }
right_hip_roll_link_coll0 (right_hip_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_hip_roll_link.ply> }
right_hip_yaw_joint_origin (right_hip_roll_link): { pose: [0.025001, 0, -0.12412, 1, 0, 0, 0] }
right_hip_yaw_joint (right_hip_yaw_joint_origin): { joint: hingeZ, limits: [-2.7576, 2.7576], q: [0] }
right_hip_yaw_link (right_hip_yaw_joint): { mass: 1.702, inertia: [0.0057774, 0.0005411, -0.0023948, 0.0076124, 0.0007072, 0.003149], com: [-0.057709, 0.010981, -0.15078] }
right_hip_yaw_link_vis0 (right_hip_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_hip_yaw_link.ply> }
right_hip_yaw_link_coll0 (right_hip_yaw_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_hip_yaw_link.ply> }
right_knee_joint_origin (right_hip_yaw_link): { pose: [-0.078273, -0.0021489, -0.17734, 0.9961786849744957, 0, 0.08733858026373247, 0] }
right_knee_joint (right_knee_joint_origin): { joint: hingeY, limits: [-0.087267, 2.8798], q: [0] }
right_knee_link (right_knee_joint): { mass: 1.932, inertia: [0.011329, -0.0000482, 0.0000449, 0.011277, 0.0007146, 0.0015168], com: [0.005457, -0.003964, -0.12074] }
right_knee_link_vis0 (right_knee_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_knee_link.ply> }
right_knee_link_coll0 (right_knee_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_knee_link.ply> }
right_ankle_pitch_joint_origin (right_knee_link): { pose: [0, 0.000094445, -0.30001, 1, 0, 0, 0] }
right_ankle_pitch_joint (right_ankle_pitch_joint_origin): { joint: hingeY, limits: [-0.87267, 0.5236], q: [0] }
right_ankle_pitch_link (right_ankle_pitch_joint): { mass: 0.074, inertia: [8.4e-6, 0, -2.9e-6, 0.0000189, 0, 0.0000126], com: [-0.007269, 0, 0.011137] }
right_ankle_pitch_link_vis0 (right_ankle_pitch_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_ankle_pitch_link.ply> }
right_ankle_pitch_link_coll0 (right_ankle_pitch_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_ankle_pitch_link.ply> }
right_ankle_roll_joint_origin (right_ankle_pitch_link): { pose: [0, 0, -0.017558, 1, 0, 0, 0] }
right_ankle_roll_joint (right_ankle_roll_joint_origin): { joint: hingeX, limits: [-0.2618, 0.2618], q: [0] }
right_ankle_roll_link (right_ankle_roll_joint): { mass: 0.608, inertia: [0.0002231, -2e-7, 0.0000891, 0.0016161, 1e-7, 0.0016667], com: [0.026505, 0, -0.016425] }
right_ankle_roll_link_vis0 (right_ankle_roll_link): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/right_ankle_roll_link.ply> }
right_ankle_roll_link_coll0 (right_ankle_roll_link): { pose: [-0.05, 0.025, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
right_ankle_roll_link_coll1 (right_ankle_roll_link): { pose: [-0.05, -0.025, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
right_ankle_roll_link_coll2 (right_ankle_roll_link): { pose: [0.12, 0.03, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
right_ankle_roll_link_coll3 (right_ankle_roll_link): { pose: [0.12, -0.03, -0.03, 1, 0, 0, 0], shape: sphere, size: [0.005], color: [1, 1, 1, 0.1], contact: -1 }
waist_yaw_joint_origin (pelvis): {}
waist_yaw_joint (waist_yaw_joint_origin): { joint: hingeZ, limits: [-2.618, 2.618], q: [0] }
waist_yaw_link (waist_yaw_joint): { mass: 0.214, inertia: [0.00010673, 2.703e-6, -7.631e-6, 0.00010422, -2.01e-7, 0.0001625], com: [0.003494, 0.000233, 0.018034] }
waist_yaw_link_vis0 (waist_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/waist_yaw_link_rev_1_0.ply> }
waist_roll_joint_origin (waist_yaw_link): { pose: [-0.0039635, 0, 0.044, 1, 0, 0, 0] }
waist_roll_joint (waist_roll_joint_origin): { joint: hingeX, limits: [-0.52, 0.52], q: [0] }
waist_roll_link (waist_roll_joint): { mass: 0.086, inertia: [7.079e-6, 0, 0, 6.339e-6, 0, 8.245e-6], com: [0, 0.000023, 0] }
waist_roll_link_vis0 (waist_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/waist_roll_link_rev_1_0.ply> }
waist_pitch_joint_origin (waist_roll_link): {}
waist_pitch_joint (waist_pitch_joint_origin): { joint: hingeY, limits: [-0.52, 0.52], q: [0] }
torso_link (waist_pitch_joint): { mass: 6.78, inertia: [0.05905, 0.000033302, -0.0017715, 0.047014, -0.000022399, 0.025652], com: [0.000931, 0.000346, 0.15082] }
torso_link_vis0 (torso_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/torso_link_rev_1_0.ply> }
torso_link_coll0 (torso_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/torso_link_rev_1_0.ply> }
logo_joint (torso_link): { pose: [0.0039635, 0, -0.044, 1, 0, 0, 0] }
logo_link (logo_joint): { mass: 0.001, inertia: [1e-7, 0, 0, 1e-7, 0, 1e-7] }
logo_link_vis0 (logo_link): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/logo_link.ply> }
logo_link_coll0 (logo_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/logo_link.ply> }
head_joint (torso_link): { pose: [0.0039635, 0, -0.044, 1, 0, 0, 0] }
head_link (head_joint): { mass: 1.036, inertia: [0.004085051, -2.543e-6, -0.000069455, 0.004185212, -3.726e-6, 0.001807911], com: [0.005267, 0.000299, 0.449869] }
head_link_vis0 (head_link): { shape: mesh, color: [0.2, 0.2, 0.2, 1], mesh: <meshes/head_link.ply> }
head_link_coll0 (head_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/head_link.ply> }
imu_in_torso_joint (torso_link): { pose: [-0.03959, -0.00224, 0.14792, 1, 0, 0, 0] }
imu_in_torso (imu_in_torso_joint): {}
d435_joint (torso_link): { pose: [0.0576235, 0.01753, 0.42987, 0.9149596678498247, 0, 0.40354529635239006, 0] }
d435_link (d435_joint): {}
mid360_joint (torso_link): { pose: [0.0002835, 0.00003, 0.41618, 0.9997985784932998, 0, 0.020069938783589012, 0] }
mid360_link (mid360_joint): {}
left_shoulder_pitch_joint_origin (torso_link): { pose: [0.0039563, 0.10022, 0.24778, 0.9902640743722196, 0.1392014837428143, 0.000013872204401988459, -0.00009868683842420438] }
left_shoulder_pitch_joint (left_shoulder_pitch_joint_origin): { joint: hingeY, limits: [-3.0892, 2.6704], q: [0] }
left_shoulder_pitch_link (left_shoulder_pitch_joint): { mass: 0.718, inertia: [0.0004291, -9.2e-6, 6.4e-6, 0.000453, 0.0000226, 0.000423], com: [0, 0.035892, -0.011628] }
left_shoulder_pitch_link_vis0 (left_shoulder_pitch_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_shoulder_pitch_link.ply> }
left_shoulder_pitch_link_coll0 (left_shoulder_pitch_link): { pose: [0, 0.04, -0.01, 0.7071067811865476, 0, 0.7071067811865475, 0], shape: cylinder, size: [0.05, 0.03], color: [1, 1, 1, 0.1], contact: -1 }
left_shoulder_roll_joint_origin (left_shoulder_pitch_link): { pose: [0, 0.038, -0.013831, 0.9902682552548409, -0.1391717738427347, 0, 0] }
left_shoulder_roll_joint (left_shoulder_roll_joint_origin): { joint: hingeX, limits: [-1.5882, 2.2515], q: [0] }
left_shoulder_roll_link (left_shoulder_roll_joint): { mass: 0.643, inertia: [0.0006177, -1e-6, 8.7e-6, 0.0006912, -5.3e-6, 0.0003894], com: [-0.000227, 0.00727, -0.063243] }
left_shoulder_roll_link_vis0 (left_shoulder_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_shoulder_roll_link.ply> }
left_shoulder_roll_link_coll0 (left_shoulder_roll_link): { pose: [-0.004, 0.006, -0.053, 1, 0, 0, 0], shape: cylinder, size: [0.03, 0.03], color: [1, 1, 1, 0.1], contact: -1 }
left_shoulder_yaw_joint_origin (left_shoulder_roll_link): { pose: [0, 0.00624, -0.1032, 1, 0, 0, 0] }
left_shoulder_yaw_joint (left_shoulder_yaw_joint_origin): { joint: hingeZ, limits: [-2.618, 2.618], q: [0] }
left_shoulder_yaw_link (left_shoulder_yaw_joint): { mass: 0.734, inertia: [0.0009988, 7.9e-6, 0.0001412, 0.0010605, -0.0000286, 0.0004354], com: [0.010773, -0.002949, -0.072009] }
left_shoulder_yaw_link_vis0 (left_shoulder_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_shoulder_yaw_link.ply> }
left_shoulder_yaw_link_coll0 (left_shoulder_yaw_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_shoulder_yaw_link.ply> }
left_elbow_joint_origin (left_shoulder_yaw_link): { pose: [0.015783, 0, -0.080518, 1, 0, 0, 0] }
left_elbow_joint (left_elbow_joint_origin): { joint: hingeY, limits: [-1.0472, 2.0944], q: [0] }
left_elbow_link (left_elbow_joint): { mass: 0.6, inertia: [0.0002891, 0.0000653, 0.0000172, 0.0004152, -5.6e-6, 0.0004197], com: [0.064956, 0.004454, -0.010062] }
left_elbow_link_vis0 (left_elbow_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_elbow_link.ply> }
left_elbow_link_coll0 (left_elbow_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_elbow_link.ply> }
left_wrist_roll_joint_origin (left_elbow_link): { pose: [0.1, 0.00188791, -0.01, 1, 0, 0, 0] }
left_wrist_roll_joint (left_wrist_roll_joint_origin): { joint: hingeX, limits: [-1.972222054, 1.972222054], q: [0] }
left_wrist_roll_link (left_wrist_roll_joint): { mass: 0.08544498, inertia: [0.00004821544023, -4.24511021e-6, 5.10599e-9, 0.00003722899093, -1.23525e-9, 0.00005482106541], com: [0.01713944778, 0.00053759094, 4.8864e-7] }
left_wrist_roll_link_vis0 (left_wrist_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_wrist_roll_link.ply> }
left_wrist_roll_link_coll0 (left_wrist_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_wrist_roll_link.ply> }
left_wrist_pitch_joint_origin (left_wrist_roll_link): { pose: [0.038, 0, 0, 1, 0, 0, 0] }
left_wrist_pitch_joint (left_wrist_pitch_joint_origin): { joint: hingeY, limits: [-1.614429558, 1.614429558], q: [0] }
left_wrist_pitch_link (left_wrist_pitch_joint): { mass: 0.48404956, inertia: [0.00016579646273, -0.00001231206746, 0.00001231699194, 0.0004295405741, 8.1417712e-7, 0.00042953697654], com: [0.02299989837, -0.00111685314, -0.00111658096] }
left_wrist_pitch_link_vis0 (left_wrist_pitch_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_wrist_pitch_link.ply> }
left_wrist_pitch_link_coll0 (left_wrist_pitch_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_wrist_pitch_link.ply> }
left_wrist_yaw_joint_origin (left_wrist_pitch_link): { pose: [0.046, 0, 0, 1, 0, 0, 0] }
left_wrist_yaw_joint (left_wrist_yaw_joint_origin): { joint: hingeZ, limits: [-1.614429558, 1.614429558], q: [0] }
left_wrist_yaw_link (left_wrist_yaw_joint): { mass: 0.08457647, inertia: [0.00004929128828, -4.5735494e-7, 4.45867591e-6, 0.00005973338134, 4.3217198e-7, 0.00003928083826], com: [0.02200381568, 0.00049485096, 0.00053861123] }
left_wrist_yaw_link_vis0 (left_wrist_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_wrist_yaw_link.ply> }
left_wrist_yaw_link_coll0 (left_wrist_yaw_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/left_wrist_yaw_link.ply> }
left_hand_palm_joint (left_wrist_yaw_link): { pose: [0.0415, 0.003, 0, 1, 0, 0, 0] }
left_rubber_hand (left_hand_palm_joint): { mass: 0.17, inertia: [0.00010099485234748, 0.00003618590790516, -7.4301518642e-7, 0.00028135871571621, 3.30189743286e-6, 0.00021894770413514], com: [0.05361310808, -0.0029590524, 0.00215413091] }
left_rubber_hand_vis0 (left_rubber_hand): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/left_rubber_hand.ply> }
right_shoulder_pitch_joint_origin (torso_link): { pose: [0.0039563, -0.10021, 0.24778, 0.9902640743722196, -0.1392014837428143, 0.000013872204401988459, 0.00009868683842420438] }
right_shoulder_pitch_joint (right_shoulder_pitch_joint_origin): { joint: hingeY, limits: [-3.0892, 2.6704], q: [0] }
right_shoulder_pitch_link (right_shoulder_pitch_joint): { mass: 0.718, inertia: [0.0004291, 9.2e-6, 6.4e-6, 0.000453, -0.0000226, 0.000423], com: [0, -0.035892, -0.011628] }
right_shoulder_pitch_link_vis0 (right_shoulder_pitch_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_shoulder_pitch_link.ply> }
right_shoulder_pitch_link_coll0 (right_shoulder_pitch_link): { pose: [0, -0.04, -0.01, 0.7071067811865476, 0, 0.7071067811865475, 0], shape: cylinder, size: [0.05, 0.03], color: [1, 1, 1, 0.1], contact: -1 }
right_shoulder_roll_joint_origin (right_shoulder_pitch_link): { pose: [0, -0.038, -0.013831, 0.9902682552548409, 0.1391717738427347, 0, 0] }
right_shoulder_roll_joint (right_shoulder_roll_joint_origin): { joint: hingeX, limits: [-2.2515, 1.5882], q: [0] }
right_shoulder_roll_link (right_shoulder_roll_joint): { mass: 0.643, inertia: [0.0006177, 1e-6, 8.7e-6, 0.0006912, 5.3e-6, 0.0003894], com: [-0.000227, -0.00727, -0.063243] }
right_shoulder_roll_link_vis0 (right_shoulder_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_shoulder_roll_link.ply> }
right_shoulder_roll_link_coll0 (right_shoulder_roll_link): { pose: [-0.004, -0.006, -0.053, 1, 0, 0, 0], shape: cylinder, size: [0.03, 0.03], color: [1, 1, 1, 0.1], contact: -1 }
right_shoulder_yaw_joint_origin (right_shoulder_roll_link): { pose: [0, -0.00624, -0.1032, 1, 0, 0, 0] }
right_shoulder_yaw_joint (right_shoulder_yaw_joint_origin): { joint: hingeZ, limits: [-2.618, 2.618], q: [0] }
right_shoulder_yaw_link (right_shoulder_yaw_joint): { mass: 0.734, inertia: [0.0009988, -7.9e-6, 0.0001412, 0.0010605, 0.0000286, 0.0004354], com: [0.010773, 0.002949, -0.072009] }
right_shoulder_yaw_link_vis0 (right_shoulder_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_shoulder_yaw_link.ply> }
right_shoulder_yaw_link_coll0 (right_shoulder_yaw_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_shoulder_yaw_link.ply> }
right_elbow_joint_origin (right_shoulder_yaw_link): { pose: [0.015783, 0, -0.080518, 1, 0, 0, 0] }
right_elbow_joint (right_elbow_joint_origin): { joint: hingeY, limits: [-1.0472, 2.0944], q: [0] }
right_elbow_link (right_elbow_joint): { mass: 0.6, inertia: [0.0002891, -0.0000653, 0.0000172, 0.0004152, 5.6e-6, 0.0004197], com: [0.064956, -0.004454, -0.010062] }
right_elbow_link_vis0 (right_elbow_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_elbow_link.ply> }
right_elbow_link_coll0 (right_elbow_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_elbow_link.ply> }
right_wrist_roll_joint_origin (right_elbow_link): { pose: [0.1, -0.00188791, -0.01, 1, 0, 0, 0] }
right_wrist_roll_joint (right_wrist_roll_joint_origin): { joint: hingeX, limits: [-1.972222054, 1.972222054], q: [0] }
right_wrist_roll_link (right_wrist_roll_joint): { mass: 0.08544498, inertia: [0.00004821544023, 4.24511021e-6, 5.10599e-9, 0.00003722899093, 1.23525e-9, 0.00005482106541], com: [0.01713944778, -0.00053759094, 4.8864e-7] }
right_wrist_roll_link_vis0 (right_wrist_roll_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_wrist_roll_link.ply> }
right_wrist_roll_link_coll0 (right_wrist_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_wrist_roll_link.ply> }
right_wrist_pitch_joint_origin (right_wrist_roll_link): { pose: [0.038, 0, 0, 1, 0, 0, 0] }
right_wrist_pitch_joint (right_wrist_pitch_joint_origin): { joint: hingeY, limits: [-1.614429558, 1.614429558], q: [0] }
right_wrist_pitch_link (right_wrist_pitch_joint): { mass: 0.48404956, inertia: [0.00016579646273, 0.00001231206746, 0.00001231699194, 0.0004295405741, -8.1417712e-7, 0.00042953697654], com: [0.02299989837, 0.00111685314, -0.00111658096] }
right_wrist_pitch_link_vis0 (right_wrist_pitch_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_wrist_pitch_link.ply> }
right_wrist_pitch_link_coll0 (right_wrist_pitch_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_wrist_pitch_link.ply> }
right_wrist_yaw_joint_origin (right_wrist_pitch_link): { pose: [0.046, 0, 0, 1, 0, 0, 0] }
right_wrist_yaw_joint (right_wrist_yaw_joint_origin): { joint: hingeZ, limits: [-1.614429558, 1.614429558], q: [0] }
right_wrist_yaw_link (right_wrist_yaw_joint): { mass: 0.08457647, inertia: [0.00004929128828, 4.5735494e-7, 4.45867591e-6, 0.00005973338134, -4.3217198e-7, 0.00003928083826], com: [0.02200381568, -0.00049485096, 0.00053861123] }
right_wrist_yaw_link_vis0 (right_wrist_yaw_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_wrist_yaw_link.ply> }
right_wrist_yaw_link_coll0 (right_wrist_yaw_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/right_wrist_yaw_link.ply> }
right_hand_palm_joint (right_wrist_yaw_link): { pose: [0.0415, -0.003, 0, 1, 0, 0, 0] }
right_rubber_hand (right_hand_palm_joint): { mass: 0.17, inertia: [0.00010099485234748, -0.00003618590790516, -7.4301518642e-7, 0.00028135871571621, -3.30189743286e-6, 0.00021894770413514], com: [0.05361310808, 0.0029590524, 0.00215413091] }
right_rubber_hand_vis0 (right_rubber_hand): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/right_rubber_hand.ply> }
imu_in_pelvis_joint (pelvis): { pose: [0.04525, 0, -0.08339, 1, 0, 0, 0] }
imu_in_pelvis (imu_in_pelvis_joint): {}
