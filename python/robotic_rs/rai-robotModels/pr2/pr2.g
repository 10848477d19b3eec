# Willow Garage PR2: the URDF conversion pr2_conv.g (scripts/convert_robot_models.py) on a
# planar base joint `worldTranslationRotation` (x, y, phi), in RAI's home pose.
# `C.addFile('pr2/pr2.g')` returns `world`.

world: {}
worldTranslationRotation (world): { joint: transXYPhi, limits: [-10, -10, -6, 10, 10, 6], q: [0, 0, 1.5707963267948966] }

Include: <pr2_conv.g>
Edit base_footprint (worldTranslationRotation): { Q: [0, 0, 0.05] }

Edit torso_lift_joint: { q: 0.1 }
Edit head_tilt_joint: { q: 0.4 }

Edit r_shoulder_pan_joint: { q: -1 }
Edit r_shoulder_lift_joint: { q: 0.5 }
Edit r_upper_arm_roll_joint: { q: -1 }
Edit r_elbow_flex_joint: { q: -2 }
Edit r_forearm_roll_joint: { q: -1.5 }
Edit r_wrist_flex_joint: { q: -0.5 }
Edit r_wrist_roll_joint: { q: -0.5 }

Edit l_shoulder_pan_joint: { q: 1 }
Edit l_shoulder_lift_joint: { q: 0.5 }
Edit l_upper_arm_roll_joint: { q: 1 }
Edit l_elbow_flex_joint: { q: -2 }
Edit l_forearm_roll_joint: { q: 1.5 }
Edit l_wrist_flex_joint: { q: -0.5 }
Edit l_wrist_roll_joint: { q: 0.5 }

Edit r_gripper_l_finger_joint: { q: 0.1 }
Edit l_gripper_l_finger_joint: { q: 0.1 }
