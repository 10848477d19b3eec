# Universal Robots UR10 arm: the URDF conversion ur10_conv.g (scripts/convert_robot_models.py)
# with every frame name prefixed `ur_` (as the tutorials name it: `ur_shoulder_pan_joint`, ...)
# and RAI's home pose. `C.addFile('ur10/ur10.g')` returns the base frame `ur_world`.

Prefix: "ur_"
Include: <ur10_conv.g>
Prefix: false

Edit ur_shoulder_pan_joint: { q: 0 }
Edit ur_shoulder_lift_joint: { q: -2 }
Edit ur_elbow_joint: { q: 1 }
Edit ur_wrist_1_joint: { q: -1 }
Edit ur_wrist_2_joint: { q: 1 }
Edit ur_wrist_3_joint: { q: 0 }
