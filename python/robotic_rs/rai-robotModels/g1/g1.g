# Unitree G1 humanoid (29 dof): the URDF conversion g1_29dof_conv.g
# (scripts/convert_robot_models.py) below a base frame `g1_base` that stands the pelvis 0.79 m
# above the ground, in RAI's home pose (hips, knees and ankles slightly bent).
# `C.addFile('g1/g1.g')` returns `g1_base`.

g1_base: { X: [0, 0, 0.79] }
Include: <g1_29dof_conv.g>
Edit pelvis (g1_base): {}

Edit left_hip_pitch_joint: { q: -0.25 }
Edit right_hip_pitch_joint: { q: -0.25 }
Edit left_knee_joint: { q: 0.5 }
Edit right_knee_joint: { q: 0.5 }
Edit left_ankle_pitch_joint: { q: -0.25 }
Edit right_ankle_pitch_joint: { q: -0.25 }
