# pr2_conv.g: pr2.urdf of example-robot-data 6.0.0 (robots/pr2_description),
# converted by robotic-rs' URDF import (scripts/convert_robot_models.py); do not edit, re-run the script.
# License: BSD; see LICENSE and NOTICE in this folder.
base_footprint: { mass: 1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
base_footprint_vis0 (base_footprint): { shape: box, size: [0.01, 0.01, 0.01], color: [1, 1, 1, 1] }
base_footprint_joint (base_footprint): { pose: [0, 0, 0.051, 1, 0, 0, 0] }
base_link (base_footprint_joint): { mass: 116, inertia: [5.652232699207, -0.009719934438, 1.293988226423, 5.669473158652, -0.007379583694, 3.683196351726], com: [-0.061, 0, 0.293] }
base_link_vis0 (base_link): { shape: mesh, color: [1, 1, 1, 1], mesh: <meshes/base.ply> }
base_link_coll0 (base_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/base_L_coll.ply> }
base_laser_joint (base_link): { pose: [0.275, 0, 0.252, 1, 0, 0, 0] }
base_laser_link (base_laser_joint): { mass: 0.001, inertia: [0.0001, 0, 0, 1e-6, 0, 0.0001] }
base_laser_link_vis0 (base_laser_link): { shape: box, size: [0.001, 0.001, 0.001], color: [0.8, 0, 0, 1] }
fl_caster_rotation_joint (base_link): { pose: [0.2246, 0.2246, 0.0282, 1, 0, 0, 0] }
fl_caster_rotation_link (fl_caster_rotation_joint): { mass: 3.473082, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943], com: [0, 0, 0.07] }
fl_caster_rotation_link_vis0 (fl_caster_rotation_link): { shape: mesh, mesh: <meshes/caster.ply> }
fl_caster_l_wheel_joint (fl_caster_rotation_link): { pose: [0, 0.049, 0, 1, 0, 0, 0] }
fl_caster_l_wheel_link (fl_caster_l_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
fl_caster_l_wheel_link_vis0 (fl_caster_l_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
fl_caster_r_wheel_joint (fl_caster_rotation_link): { pose: [0, -0.049, 0, 1, 0, 0, 0] }
fl_caster_r_wheel_link (fl_caster_r_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
fl_caster_r_wheel_link_vis0 (fl_caster_r_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
fr_caster_rotation_joint (base_link): { pose: [0.2246, -0.2246, 0.0282, 1, 0, 0, 0] }
fr_caster_rotation_link (fr_caster_rotation_joint): { mass: 3.473082, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943], com: [0, 0, 0.07] }
fr_caster_rotation_link_vis0 (fr_caster_rotation_link): { shape: mesh, mesh: <meshes/caster.ply> }
fr_caster_l_wheel_joint (fr_caster_rotation_link): { pose: [0, 0.049, 0, 1, 0, 0, 0] }
fr_caster_l_wheel_link (fr_caster_l_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
fr_caster_l_wheel_link_vis0 (fr_caster_l_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
fr_caster_r_wheel_joint (fr_caster_rotation_link): { pose: [0, -0.049, 0, 1, 0, 0, 0] }
fr_caster_r_wheel_link (fr_caster_r_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
fr_caster_r_wheel_link_vis0 (fr_caster_r_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
bl_caster_rotation_joint (base_link): { pose: [-0.2246, 0.2246, 0.0282, 1, 0, 0, 0] }
bl_caster_rotation_link (bl_caster_rotation_joint): { mass: 3.473082, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943], com: [0, 0, 0.07] }
bl_caster_rotation_link_vis0 (bl_caster_rotation_link): { shape: mesh, mesh: <meshes/caster.ply> }
bl_caster_l_wheel_joint (bl_caster_rotation_link): { pose: [0, 0.049, 0, 1, 0, 0, 0] }
bl_caster_l_wheel_link (bl_caster_l_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
bl_caster_l_wheel_link_vis0 (bl_caster_l_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
bl_caster_r_wheel_joint (bl_caster_rotation_link): { pose: [0, -0.049, 0, 1, 0, 0, 0] }
bl_caster_r_wheel_link (bl_caster_r_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
bl_caster_r_wheel_link_vis0 (bl_caster_r_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
br_caster_rotation_joint (base_link): { pose: [-0.2246, -0.2246, 0.0282, 1, 0, 0, 0] }
br_caster_rotation_link (br_caster_rotation_joint): { mass: 3.473082, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943], com: [0, 0, 0.07] }
br_caster_rotation_link_vis0 (br_caster_rotation_link): { shape: mesh, mesh: <meshes/caster.ply> }
br_caster_l_wheel_joint (br_caster_rotation_link): { pose: [0, 0.049, 0, 1, 0, 0, 0] }
br_caster_l_wheel_link (br_caster_l_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
br_caster_l_wheel_link_vis0 (br_caster_l_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
br_caster_r_wheel_joint (br_caster_rotation_link): { pose: [0, -0.049, 0, 1, 0, 0, 0] }
br_caster_r_wheel_link (br_caster_r_wheel_joint): { mass: 0.44036, inertia: [0.012411765597, -0.000711733678, 0.00050272983, 0.015218160428, -4.273467e-6, 0.011763977943] }
br_caster_r_wheel_link_vis0 (br_caster_r_wheel_link): { shape: mesh, mesh: <meshes/wheel.ply> }
torso_lift_joint_origin (base_link): { pose: [-0.05, 0, 0.739675, 1, 0, 0, 0] }
torso_lift_joint (torso_lift_joint_origin): { joint: transZ, limits: [0, 0.31], q: [0] }
torso_lift_link (torso_lift_joint): { mass: 36.248046, inertia: [2.771653750257, 0.004284522609, -0.160418504506, 2.510019507959, 0.029664468704, 0.526432355569], com: [-0.1, 0, -0.0885] }
torso_lift_link_vis0 (torso_lift_link): { shape: mesh, color: [0.9, 0.9, 0.9, 1], mesh: <meshes/torso_lift.ply> }
torso_lift_link_coll0 (torso_lift_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/torso_lift_L_coll.ply> }
imu_joint (torso_lift_link): { pose: [-0.02977, -0.1497, 0.164, -1.0341155355510722e-13, -0, 1, -0] }
imu_link (imu_joint): { mass: 0.001, inertia: [0.0001, 0, 0, 1e-6, 0, 0.0001] }
imu_link_vis0 (imu_link): { shape: box, size: [0.001, 0.001, 0.001], color: [0.8, 0, 0, 1] }
head_pan_joint_origin (torso_lift_link): { pose: [-0.01707, 0, 0.38145, 1, 0, 0, 0] }
head_pan_joint (head_pan_joint_origin): { joint: hingeZ, limits: [-3.007, 3.007], q: [0] }
head_pan_link (head_pan_joint): { mass: 1.611118, inertia: [0.00482611007, -0.000144683999, 0.000110076136, 0.005218991412, -0.000314239509, 0.008618784925], com: [-0.005717, 0.010312, -0.029649] }
head_pan_link_vis0 (head_pan_link): { shape: mesh, color: [0, 0, 0.8, 1], mesh: <meshes/head_pan.ply> }
head_pan_link_coll0 (head_pan_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/head_pan_L_coll.ply> }
head_tilt_joint_origin (head_pan_link): { pose: [0.068, 0, 0, 1, 0, 0, 0] }
head_tilt_joint (head_tilt_joint_origin): { joint: hingeY, limits: [-0.471238, 1.39626], q: [0] }
head_tilt_link (head_tilt_joint): { mass: 1.749727, inertia: [0.010602303435, -0.000408814235, 0.00198303894, 0.011874383747, 0.000197908779, 0.005516790626], com: [0.041935, 0.003569, 0.028143] }
head_tilt_link_vis0 (head_tilt_link): { shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/head_tilt.ply> }
head_tilt_link_coll0 (head_tilt_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/head_tilt_L_coll.ply> }
head_plate_frame_joint (head_tilt_link): { pose: [0.0232, 0, 0.0645, 1, 0, 0, 0] }
head_plate_frame (head_plate_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
head_plate_frame_vis0 (head_plate_frame): { shape: box, size: [0.01, 0.01, 0.01], color: [0, 0, 0.8, 1] }
sensor_mount_frame_joint (head_plate_frame): {}
sensor_mount_link (sensor_mount_frame_joint): { mass: 0.05, inertia: [0.001, 0, 0, 0.001, 0, 0.01] }
sensor_mount_link_vis0 (sensor_mount_link): { shape: box, size: [0.01, 0.01, 0.01], color: [0, 0, 0.8, 1] }
high_def_frame_joint (sensor_mount_link): { pose: [0, -0.109, 0.035, 1, 0, 0, 0] }
high_def_frame (high_def_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
high_def_frame_vis0 (high_def_frame): { pose: [-0.02, 0, 0, 1, 0, 0, 0], shape: box, size: [0.04, 0.04, 0.04], color: [0, 0, 0.8, 1] }
high_def_optical_frame_joint (high_def_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
high_def_optical_frame (high_def_optical_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
high_def_optical_frame_vis0 (high_def_optical_frame): { pose: [0, 0, 0, 0.7071067811882787, 0, 0, 0.7071067811848163], shape: cylinder, size: [0.05, 0.02], color: [0, 0, 0.8, 1] }
double_stereo_frame_joint (sensor_mount_link): { pose: [0, 0, 0.003, 1, 0, 0, 0] }
double_stereo_link (double_stereo_frame_joint): { mass: 0.1, inertia: [0.001, 0, 0, 0.001, 0, 0.01] }
double_stereo_link_vis0 (double_stereo_link): { pose: [-0.01, 0, 0.025, 1, 0, 0, 0], shape: box, size: [0.02, 0.12, 0.05], color: [0, 0, 0.8, 1] }
double_stereo_link_coll0 (double_stereo_link): { pose: [-0.01, 0, 0.025, 1, 0, 0, 0], shape: box, size: [0.02, 0.12, 0.05], color: [1, 1, 1, 0.1], contact: -1 }
wide_stereo_frame_joint (double_stereo_link): { pose: [0, 0.03, 0.0305, 1, 0, 0, 0] }
wide_stereo_link (wide_stereo_frame_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
wide_stereo_link_vis0 (wide_stereo_link): { shape: box, size: [0.001, 0.001, 0.001], color: [0, 0, 0.8, 1] }
wide_stereo_optical_frame_joint (wide_stereo_link): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
wide_stereo_optical_frame (wide_stereo_optical_frame_joint): {}
wide_stereo_gazebo_l_stereo_camera_frame_joint (wide_stereo_link): {}
wide_stereo_gazebo_l_stereo_camera_frame (wide_stereo_gazebo_l_stereo_camera_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
wide_stereo_gazebo_l_stereo_camera_frame_vis0 (wide_stereo_gazebo_l_stereo_camera_frame): { shape: box, size: [0.01, 0.01, 0.01] }
wide_stereo_gazebo_l_stereo_camera_optical_frame_joint (wide_stereo_gazebo_l_stereo_camera_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
wide_stereo_gazebo_l_stereo_camera_optical_frame (wide_stereo_gazebo_l_stereo_camera_optical_frame_joint): {}
wide_stereo_gazebo_r_stereo_camera_frame_joint (wide_stereo_gazebo_l_stereo_camera_frame): { pose: [0, -0.09, 0, 1, 0, 0, 0] }
wide_stereo_gazebo_r_stereo_camera_frame (wide_stereo_gazebo_r_stereo_camera_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
wide_stereo_gazebo_r_stereo_camera_frame_vis0 (wide_stereo_gazebo_r_stereo_camera_frame): { shape: box, size: [0.01, 0.01, 0.01] }
wide_stereo_gazebo_r_stereo_camera_optical_frame_joint (wide_stereo_gazebo_r_stereo_camera_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
wide_stereo_gazebo_r_stereo_camera_optical_frame (wide_stereo_gazebo_r_stereo_camera_optical_frame_joint): {}
narrow_stereo_frame_joint (double_stereo_link): { pose: [0, 0.06, 0.0305, 1, 0, 0, 0] }
narrow_stereo_link (narrow_stereo_frame_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
narrow_stereo_link_vis0 (narrow_stereo_link): { shape: box, size: [0.001, 0.001, 0.001], color: [0, 0, 0.8, 1] }
narrow_stereo_optical_frame_joint (narrow_stereo_link): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
narrow_stereo_optical_frame (narrow_stereo_optical_frame_joint): {}
narrow_stereo_gazebo_l_stereo_camera_frame_joint (narrow_stereo_link): {}
narrow_stereo_gazebo_l_stereo_camera_frame (narrow_stereo_gazebo_l_stereo_camera_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
narrow_stereo_gazebo_l_stereo_camera_frame_vis0 (narrow_stereo_gazebo_l_stereo_camera_frame): { shape: box, size: [0.01, 0.01, 0.01] }
narrow_stereo_gazebo_l_stereo_camera_optical_frame_joint (narrow_stereo_gazebo_l_stereo_camera_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
narrow_stereo_gazebo_l_stereo_camera_optical_frame (narrow_stereo_gazebo_l_stereo_camera_optical_frame_joint): {}
narrow_stereo_gazebo_r_stereo_camera_frame_joint (narrow_stereo_gazebo_l_stereo_camera_frame): { pose: [0, -0.09, 0, 1, 0, 0, 0] }
narrow_stereo_gazebo_r_stereo_camera_frame (narrow_stereo_gazebo_r_stereo_camera_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
narrow_stereo_gazebo_r_stereo_camera_frame_vis0 (narrow_stereo_gazebo_r_stereo_camera_frame): { shape: box, size: [0.01, 0.01, 0.01] }
narrow_stereo_gazebo_r_stereo_camera_optical_frame_joint (narrow_stereo_gazebo_r_stereo_camera_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
narrow_stereo_gazebo_r_stereo_camera_optical_frame (narrow_stereo_gazebo_r_stereo_camera_optical_frame_joint): {}
laser_tilt_mount_joint_origin (torso_lift_link): { pose: [0.09893, 0, 0.227, 1, 0, 0, 0] }
laser_tilt_mount_joint (laser_tilt_mount_joint_origin): { joint: hingeY, limits: [-0.7854, 1.48353], q: [0] }
laser_tilt_mount_link (laser_tilt_mount_joint): { mass: 0.05, inertia: [0.0001, 0, 0, 0.00001, 0, 0.0001], com: [-0.03, 0, -0.03] }
laser_tilt_mount_link_vis0 (laser_tilt_mount_link): { shape: mesh, color: [0.8, 0, 0, 1], mesh: <meshes/tilting_hokuyo.ply> }
laser_tilt_mount_link_coll0 (laser_tilt_mount_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/tilting_hokuyo_L_coll.ply> }
laser_tilt_joint (laser_tilt_mount_link): { pose: [0, 0, 0.03, 1, 0, 0, 0] }
laser_tilt_link (laser_tilt_joint): { mass: 0.001, inertia: [0.0001, 0, 0, 1e-6, 0, 0.0001] }
laser_tilt_link_vis0 (laser_tilt_link): { shape: box, size: [0.001, 0.001, 0.001], color: [0.8, 0, 0, 1] }
r_shoulder_pan_joint_origin (torso_lift_link): { pose: [0, -0.188, 0, 1, 0, 0, 0] }
r_shoulder_pan_joint (r_shoulder_pan_joint_origin): { joint: hingeZ, limits: [-2.2853981634, 0.714601836603], q: [0] }
r_shoulder_pan_link (r_shoulder_pan_joint): { mass: 25.799322, inertia: [0.86617914248, -0.06086507933, -0.12118061183, 0.87421714893, -0.05886609911, 0.27353821674], com: [-0.001201, 0.024513, -0.098231] }
r_shoulder_pan_link_vis0 (r_shoulder_pan_link): { shape: mesh, color: [0, 0, 0.8, 1], mesh: <meshes/shoulder_pan.ply> }
r_shoulder_pan_link_coll0 (r_shoulder_pan_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/shoulder_pan.ply> }
r_shoulder_lift_joint_origin (r_shoulder_pan_link): { pose: [0.1, 0, 0, 1, 0, 0, 0] }
r_shoulder_lift_joint (r_shoulder_lift_joint_origin): { joint: hingeY, limits: [-0.5236, 1.3963], q: [0] }
r_shoulder_lift_link (r_shoulder_lift_joint): { mass: 2.74988, inertia: [0.02105584615, 0.00496704022, -0.00194808955, 0.02127223737, 0.0011042549, 0.01975753814], com: [0.02195, -0.02664, -0.03127] }
r_shoulder_lift_link_vis0 (r_shoulder_lift_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/shoulder_lift.ply> }
r_shoulder_lift_link_coll0 (r_shoulder_lift_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/shoulder_lift.ply> }
r_upper_arm_roll_joint_origin (r_shoulder_lift_link): {}
r_upper_arm_roll_joint (r_upper_arm_roll_joint_origin): { joint: hingeX, limits: [-3.9, 0.8], q: [0] }
r_upper_arm_roll_link (r_upper_arm_roll_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
r_upper_arm_roll_link_vis0 (r_upper_arm_roll_link): { shape: mesh, mesh: <meshes/upper_arm_roll.ply> }
r_upper_arm_roll_link_coll0 (r_upper_arm_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/upper_arm_roll_L_coll.ply> }
r_upper_arm_joint (r_upper_arm_roll_link): {}
r_upper_arm_link (r_upper_arm_joint): { mass: 6.01769, inertia: [0.01537748957, 0.00375711247, -0.00070852914, 0.0747367044, -0.0001793645, 0.07608763307], com: [0.21398, -0.01621, -0.0002] }
r_upper_arm_link_vis0 (r_upper_arm_link): { shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/upper_arm.ply> }
r_upper_arm_link_coll0 (r_upper_arm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/upper_arm.ply> }
r_elbow_flex_joint_origin (r_upper_arm_link): { pose: [0.4, 0, 0, 1, 0, 0, 0] }
r_elbow_flex_joint (r_elbow_flex_joint_origin): { joint: hingeY, limits: [-2.3213, 0], q: [0] }
r_elbow_flex_link (r_elbow_flex_joint): { mass: 1.90327, inertia: [0.00346541989, 0.00004066825, 0.00043171614, 0.00441606455, -0.00003968914, 0.00359156824], com: [0.01014, 0.00032, -0.01211] }
r_elbow_flex_link_vis0 (r_elbow_flex_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/elbow_flex.ply> }
r_elbow_flex_link_coll0 (r_elbow_flex_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/elbow_flex.ply> }
r_forearm_roll_joint_origin (r_elbow_flex_link): {}
r_forearm_roll_joint (r_forearm_roll_joint_origin): { joint: hingeX, q: [0] }
r_forearm_roll_link (r_forearm_roll_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
r_forearm_roll_link_vis0 (r_forearm_roll_link): { shape: mesh, mesh: <meshes/forearm_roll.ply> }
r_forearm_roll_link_coll0 (r_forearm_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/forearm_roll_L_coll.ply> }
r_forearm_joint (r_forearm_roll_link): {}
r_forearm_link (r_forearm_joint): { mass: 2.57968, inertia: [0.00364857222, 0.00005215877, 0.00071534842, 0.01507736897, -0.0000131077, 0.01659310749], com: [0.18791, -0.00017, -0.00912] }
r_forearm_link_vis0 (r_forearm_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/forearm.ply> }
r_forearm_link_coll0 (r_forearm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/forearm.ply> }
r_wrist_flex_joint_origin (r_forearm_link): { pose: [0.321, 0, 0, 1, 0, 0, 0] }
r_wrist_flex_joint (r_wrist_flex_joint_origin): { joint: hingeY, limits: [-2.094, 0], q: [0] }
r_wrist_flex_link (r_wrist_flex_joint): { mass: 0.61402, inertia: [0.00065165722, 2.8864e-7, 3.03477e-6, 0.00019824443, -2.2645e-7, 0.00064450498], com: [-0.00157, 0, -0.00075] }
r_wrist_flex_link_vis0 (r_wrist_flex_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/wrist_flex.ply> }
r_wrist_flex_link_coll0 (r_wrist_flex_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/wrist_flex.ply> }
r_wrist_roll_joint_origin (r_wrist_flex_link): {}
r_wrist_roll_joint (r_wrist_roll_joint_origin): { joint: hingeX, q: [0] }
r_wrist_roll_link (r_wrist_roll_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
r_wrist_roll_link_vis0 (r_wrist_roll_link): { shape: mesh, mesh: <meshes/wrist_roll.ply> }
r_gripper_palm_joint (r_wrist_roll_link): {}
r_gripper_palm_link (r_gripper_palm_joint): { mass: 0.58007, inertia: [0.00035223921, -0.00001580476, -9.175e-7, 0.00067741312, -5.9554e-7, 0.00086563316], com: [0.06623, 0.00053, -0.00119] }
r_gripper_palm_link_vis0 (r_gripper_palm_link): { shape: mesh, color: [0.8, 0, 0, 1], mesh: <meshes/gripper_palm.ply> }
r_gripper_palm_link_coll0 (r_gripper_palm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/gripper_palm.ply> }
r_gripper_led_joint (r_gripper_palm_link): { pose: [0.0513, 0, 0.0244, 1, 0, 0, 0] }
r_gripper_led_frame (r_gripper_led_joint): {}
r_gripper_motor_accelerometer_joint (r_gripper_palm_link): {}
r_gripper_motor_accelerometer_link (r_gripper_motor_accelerometer_joint): { mass: 0.001, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
r_gripper_motor_accelerometer_link_vis0 (r_gripper_motor_accelerometer_link): { shape: box, size: [0.001, 0.001, 0.001] }
r_gripper_tool_joint (r_gripper_palm_link): { pose: [0.18, 0, 0, 1, 0, 0, 0] }
r_gripper_tool_frame (r_gripper_tool_joint): {}
r_gripper_l_finger_joint_origin (r_gripper_palm_link): { pose: [0.07691, 0.01, 0, 1, 0, 0, 0] }
r_gripper_l_finger_joint (r_gripper_l_finger_joint_origin): { joint: hingeZ, limits: [0, 0.548], q: [0] }
r_gripper_l_finger_link (r_gripper_l_finger_joint): { mass: 0.17126, inertia: [0.00007756198, 1.49095e-6, -9.83385e-6, 0.00019708305, -3.06125e-6, 0.00018105446], com: [0.03598, 0.0173, -0.00164] }
r_gripper_l_finger_link_vis0 (r_gripper_l_finger_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/l_finger.ply> }
r_gripper_l_finger_link_coll0 (r_gripper_l_finger_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger.ply> }
r_gripper_l_finger_tip_joint_origin (r_gripper_l_finger_link): { pose: [0.09137, 0.00495, 0, 1, 0, 0, 0] }
r_gripper_l_finger_tip_joint (r_gripper_l_finger_tip_joint_origin): { joint: hingeZ, joint_scale: -1, limits: [0, 0.548], mimic: r_gripper_l_finger_joint }
r_gripper_l_finger_tip_link (r_gripper_l_finger_tip_joint): { mass: 0.04419, inertia: [8.37047e-6, 5.83632e-6, 0, 9.87067e-6, 0, 0.00001541768], com: [0.00423, 0.00284, 0] }
r_gripper_l_finger_tip_link_vis0 (r_gripper_l_finger_tip_link): { shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/l_finger_tip.ply> }
r_gripper_l_finger_tip_link_coll0 (r_gripper_l_finger_tip_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger_tip.ply> }
r_gripper_r_finger_joint_origin (r_gripper_palm_link): { pose: [0.07691, -0.01, 0, 1, 0, 0, 0] }
r_gripper_r_finger_joint (r_gripper_r_finger_joint_origin): { joint: hingeZ, joint_scale: -1, limits: [0, 0.548], mimic: r_gripper_l_finger_joint }
r_gripper_r_finger_link (r_gripper_r_finger_joint): { mass: 0.17389, inertia: [0.0000773841, -2.09309e-6, -8.36228e-6, 0.00019847383, 2.4611e-6, 0.00018106988], com: [0.03576, -0.01736, -0.00095] }
r_gripper_r_finger_link_vis0 (r_gripper_r_finger_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/l_finger.ply> }
r_gripper_r_finger_link_coll0 (r_gripper_r_finger_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger.ply> }
r_gripper_r_finger_tip_joint_origin (r_gripper_r_finger_link): { pose: [0.09137, -0.00495, 0, 1, 0, 0, 0] }
r_gripper_r_finger_tip_joint (r_gripper_r_finger_tip_joint_origin): { joint: hingeZ, limits: [0, 0.548], mimic: r_gripper_l_finger_joint }
r_gripper_r_finger_tip_link (r_gripper_r_finger_tip_joint): { mass: 0.04419, inertia: [8.37047e-6, -5.83632e-6, 0, 9.87067e-6, 0, 0.00001541768], com: [0.00423, -0.00284, 0] }
r_gripper_r_finger_tip_link_vis0 (r_gripper_r_finger_tip_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/l_finger_tip.ply> }
r_gripper_r_finger_tip_link_coll0 (r_gripper_r_finger_tip_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger_tip.ply> }
r_gripper_joint (r_gripper_r_finger_tip_link): {}
r_gripper_l_finger_tip_frame (r_gripper_joint): {}
r_gripper_l_parallel_root_joint_origin (r_gripper_palm_link): { pose: [0.05891, 0.031, 0, 1, 0, 0, 0] }
r_gripper_l_parallel_root_joint (r_gripper_l_parallel_root_joint_origin): { joint: hingeZ, limits: [0, 0.548], mimic: r_gripper_l_finger_joint }
r_gripper_l_parallel_link (r_gripper_l_parallel_root_joint): { mass: 0.17126, inertia: [0.00007756198, 1.49095e-6, -9.83385e-6, 0.00019708305, -3.06125e-6, 0.00018105446], com: [0.03598, 0.0173, -0.00164] }
r_gripper_r_parallel_root_joint_origin (r_gripper_palm_link): { pose: [0.05891, -0.031, 0, 1, 0, 0, 0] }
r_gripper_r_parallel_root_joint (r_gripper_r_parallel_root_joint_origin): { joint: hingeZ, limits: [0, 0.548], mimic: r_gripper_l_finger_joint }
r_gripper_r_parallel_link (r_gripper_r_parallel_root_joint): { mass: 0.17389, inertia: [0.0000773841, -2.09309e-6, -8.36228e-6, 0.00019847383, 2.4611e-6, 0.00018106988], com: [0.03576, -0.01736, -0.00095] }
r_forearm_cam_frame_joint (r_forearm_roll_link): { pose: [0.135, 0, 0.044, 0.6792878295893985, 0.6792878295860723, -0.1963874857881039, 0.19638748578714227] }
r_forearm_cam_frame (r_forearm_cam_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
r_forearm_cam_frame_vis0 (r_forearm_cam_frame): { shape: box, size: [0.01, 0.01, 0.01] }
r_forearm_cam_optical_frame_joint (r_forearm_cam_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
r_forearm_cam_optical_frame (r_forearm_cam_optical_frame_joint): {}
l_shoulder_pan_joint_origin (torso_lift_link): { pose: [0, 0.188, 0, 1, 0, 0, 0] }
l_shoulder_pan_joint (l_shoulder_pan_joint_origin): { joint: hingeZ, limits: [-0.714601836603, 2.2853981634], q: [0] }
l_shoulder_pan_link (l_shoulder_pan_joint): { mass: 25.799322, inertia: [0.86617914248, -0.06086507933, -0.12118061183, 0.87421714893, -0.05886609911, 0.27353821674], com: [-0.001201, 0.024513, -0.098231] }
l_shoulder_pan_link_vis0 (l_shoulder_pan_link): { shape: mesh, color: [0, 0, 0.8, 1], mesh: <meshes/shoulder_pan.ply> }
l_shoulder_pan_link_coll0 (l_shoulder_pan_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/shoulder_pan.ply> }
l_shoulder_lift_joint_origin (l_shoulder_pan_link): { pose: [0.1, 0, 0, 1, 0, 0, 0] }
l_shoulder_lift_joint (l_shoulder_lift_joint_origin): { joint: hingeY, limits: [-0.5236, 1.3963], q: [0] }
l_shoulder_lift_link (l_shoulder_lift_joint): { mass: 2.74988, inertia: [0.02105584615, 0.00496704022, -0.00194808955, 0.02127223737, 0.0011042549, 0.01975753814], com: [0.02195, -0.02664, -0.03127] }
l_shoulder_lift_link_vis0 (l_shoulder_lift_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/shoulder_lift.ply> }
l_shoulder_lift_link_coll0 (l_shoulder_lift_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/shoulder_lift.ply> }
l_upper_arm_roll_joint_origin (l_shoulder_lift_link): {}
l_upper_arm_roll_joint (l_upper_arm_roll_joint_origin): { joint: hingeX, limits: [-0.8, 3.9], q: [0] }
l_upper_arm_roll_link (l_upper_arm_roll_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
l_upper_arm_roll_link_vis0 (l_upper_arm_roll_link): { shape: mesh, mesh: <meshes/upper_arm_roll.ply> }
l_upper_arm_roll_link_coll0 (l_upper_arm_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/upper_arm_roll_L_coll.ply> }
l_upper_arm_joint (l_upper_arm_roll_link): {}
l_upper_arm_link (l_upper_arm_joint): { mass: 6.01769, inertia: [0.01530603856, -0.00339324862, 0.00060765455, 0.07473694455, -0.00019953729, 0.07601594191], com: [0.21405, 0.01658, -0.00057] }
l_upper_arm_link_vis0 (l_upper_arm_link): { shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/upper_arm.ply> }
l_upper_arm_link_coll0 (l_upper_arm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/upper_arm.ply> }
l_elbow_flex_joint_origin (l_upper_arm_link): { pose: [0.4, 0, 0, 1, 0, 0, 0] }
l_elbow_flex_joint (l_elbow_flex_joint_origin): { joint: hingeY, limits: [-2.3213, 0], q: [0] }
l_elbow_flex_link (l_elbow_flex_joint): { mass: 1.90327, inertia: [0.00346541989, 0.00004066825, 0.00043171614, 0.00441606455, -0.00003968914, 0.00359156824], com: [0.01014, 0.00032, -0.01211] }
l_elbow_flex_link_vis0 (l_elbow_flex_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/elbow_flex.ply> }
l_elbow_flex_link_coll0 (l_elbow_flex_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/elbow_flex.ply> }
l_forearm_roll_joint_origin (l_elbow_flex_link): {}
l_forearm_roll_joint (l_forearm_roll_joint_origin): { joint: hingeX, q: [0] }
l_forearm_roll_link (l_forearm_roll_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
l_forearm_roll_link_vis0 (l_forearm_roll_link): { shape: mesh, mesh: <meshes/forearm_roll.ply> }
l_forearm_roll_link_coll0 (l_forearm_roll_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/forearm_roll_L_coll.ply> }
l_forearm_joint (l_forearm_roll_link): {}
l_forearm_link (l_forearm_joint): { mass: 2.57968, inertia: [0.00364857222, 0.00005215877, 0.00071534842, 0.01507736897, -0.0000131077, 0.01659310749], com: [0.18791, -0.00017, -0.00912] }
l_forearm_link_vis0 (l_forearm_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/forearm.ply> }
l_forearm_link_coll0 (l_forearm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/forearm.ply> }
l_wrist_flex_joint_origin (l_forearm_link): { pose: [0.321, 0, 0, 1, 0, 0, 0] }
l_wrist_flex_joint (l_wrist_flex_joint_origin): { joint: hingeY, limits: [-2.094, 0], q: [0] }
l_wrist_flex_link (l_wrist_flex_joint): { mass: 0.61402, inertia: [0.00065165722, 2.8864e-7, 3.03477e-6, 0.00019824443, -2.2645e-7, 0.00064450498], com: [-0.00157, 0, -0.00075] }
l_wrist_flex_link_vis0 (l_wrist_flex_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/wrist_flex.ply> }
l_wrist_flex_link_coll0 (l_wrist_flex_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/wrist_flex.ply> }
l_wrist_roll_joint_origin (l_wrist_flex_link): {}
l_wrist_roll_joint (l_wrist_roll_joint_origin): { joint: hingeX, q: [0] }
l_wrist_roll_link (l_wrist_roll_joint): { mass: 0.1, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
l_wrist_roll_link_vis0 (l_wrist_roll_link): { shape: mesh, mesh: <meshes/wrist_roll.ply> }
l_gripper_palm_joint (l_wrist_roll_link): {}
l_gripper_palm_link (l_gripper_palm_joint): { mass: 0.58007, inertia: [0.00035223921, -0.00001580476, -9.175e-7, 0.00067741312, -5.9554e-7, 0.00086563316], com: [0.06623, 0.00053, -0.00119] }
l_gripper_palm_link_vis0 (l_gripper_palm_link): { shape: mesh, color: [0.8, 0, 0, 1], mesh: <meshes/gripper_palm.ply> }
l_gripper_palm_link_coll0 (l_gripper_palm_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/gripper_palm.ply> }
l_gripper_led_joint (l_gripper_palm_link): { pose: [0.0513, 0, 0.0244, 1, 0, 0, 0] }
l_gripper_led_frame (l_gripper_led_joint): {}
l_gripper_motor_accelerometer_joint (l_gripper_palm_link): {}
l_gripper_motor_accelerometer_link (l_gripper_motor_accelerometer_joint): { mass: 0.001, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
l_gripper_motor_accelerometer_link_vis0 (l_gripper_motor_accelerometer_link): { shape: box, size: [0.001, 0.001, 0.001] }
l_gripper_tool_joint (l_gripper_palm_link): { pose: [0.18, 0, 0, 1, 0, 0, 0] }
l_gripper_tool_frame (l_gripper_tool_joint): {}
l_gripper_l_finger_joint_origin (l_gripper_palm_link): { pose: [0.07691, 0.01, 0, 1, 0, 0, 0] }
l_gripper_l_finger_joint (l_gripper_l_finger_joint_origin): { joint: hingeZ, limits: [0, 0.548], q: [0] }
l_gripper_l_finger_link (l_gripper_l_finger_joint): { mass: 0.17126, inertia: [0.00007756198, 1.49095e-6, -9.83385e-6, 0.00019708305, -3.06125e-6, 0.00018105446], com: [0.03598, 0.0173, -0.00164] }
l_gripper_l_finger_link_vis0 (l_gripper_l_finger_link): { shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/l_finger.ply> }
l_gripper_l_finger_link_coll0 (l_gripper_l_finger_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger.ply> }
l_gripper_l_finger_tip_joint_origin (l_gripper_l_finger_link): { pose: [0.09137, 0.00495, 0, 1, 0, 0, 0] }
l_gripper_l_finger_tip_joint (l_gripper_l_finger_tip_joint_origin): { joint: hingeZ, joint_scale: -1, limits: [0, 0.548], mimic: l_gripper_l_finger_joint }
l_gripper_l_finger_tip_link (l_gripper_l_finger_tip_joint): { mass: 0.04419, inertia: [8.37047e-6, 5.83632e-6, 0, 9.87067e-6, 0, 0.00001541768], com: [0.00423, 0.00284, 0] }
l_gripper_l_finger_tip_link_vis0 (l_gripper_l_finger_tip_link): { shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/l_finger_tip.ply> }
l_gripper_l_finger_tip_link_coll0 (l_gripper_l_finger_tip_link): { shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger_tip.ply> }
l_gripper_r_finger_joint_origin (l_gripper_palm_link): { pose: [0.07691, -0.01, 0, 1, 0, 0, 0] }
l_gripper_r_finger_joint (l_gripper_r_finger_joint_origin): { joint: hingeZ, joint_scale: -1, limits: [0, 0.548], mimic: l_gripper_l_finger_joint }
l_gripper_r_finger_link (l_gripper_r_finger_joint): { mass: 0.17389, inertia: [0.0000773841, -2.09309e-6, -8.36228e-6, 0.00019847383, 2.4611e-6, 0.00018106988], com: [0.03576, -0.01736, -0.00095] }
l_gripper_r_finger_link_vis0 (l_gripper_r_finger_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [0.7, 0.7, 0.7, 1], mesh: <meshes/l_finger.ply> }
l_gripper_r_finger_link_coll0 (l_gripper_r_finger_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger.ply> }
l_gripper_r_finger_tip_joint_origin (l_gripper_r_finger_link): { pose: [0.09137, -0.00495, 0, 1, 0, 0, 0] }
l_gripper_r_finger_tip_joint (l_gripper_r_finger_tip_joint_origin): { joint: hingeZ, limits: [0, 0.548], mimic: l_gripper_l_finger_joint }
l_gripper_r_finger_tip_link (l_gripper_r_finger_tip_joint): { mass: 0.04419, inertia: [8.37047e-6, -5.83632e-6, 0, 9.87067e-6, 0, 0.00001541768], com: [0.00423, -0.00284, 0] }
l_gripper_r_finger_tip_link_vis0 (l_gripper_r_finger_tip_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [0, 0.8, 0, 1], mesh: <meshes/l_finger_tip.ply> }
l_gripper_r_finger_tip_link_coll0 (l_gripper_r_finger_tip_link): { pose: [0, 0, 0, -1.0341155355510722e-13, 1, 0, -0], shape: mesh, color: [1, 1, 1, 0.1], contact: -1, mesh: <meshes/l_finger_tip.ply> }
l_gripper_joint (l_gripper_r_finger_tip_link): {}
l_gripper_l_finger_tip_frame (l_gripper_joint): {}
l_gripper_l_parallel_root_joint_origin (l_gripper_palm_link): { pose: [0.05891, 0.031, 0, 1, 0, 0, 0] }
l_gripper_l_parallel_root_joint (l_gripper_l_parallel_root_joint_origin): { joint: hingeZ, limits: [0, 0.548], mimic: l_gripper_l_finger_joint }
l_gripper_l_parallel_link (l_gripper_l_parallel_root_joint): { mass: 0.17126, inertia: [0.00007756198, 1.49095e-6, -9.83385e-6, 0.00019708305, -3.06125e-6, 0.00018105446], com: [0.03598, 0.0173, -0.00164] }
l_gripper_r_parallel_root_joint_origin (l_gripper_palm_link): { pose: [0.05891, -0.031, 0, 1, 0, 0, 0] }
l_gripper_r_parallel_root_joint (l_gripper_r_parallel_root_joint_origin): { joint: hingeZ, limits: [0, 0.548], mimic: l_gripper_l_finger_joint }
l_gripper_r_parallel_link (l_gripper_r_parallel_root_joint): { mass: 0.17389, inertia: [0.0000773841, -2.09309e-6, -8.36228e-6, 0.00019847383, 2.4611e-6, 0.00018106988], com: [0.03576, -0.01736, -0.00095] }
l_forearm_cam_frame_joint (l_forearm_roll_link): { pose: [0.135, 0, 0.044, 0.6792878295893985, -0.6792878295860723, -0.1963874857881039, -0.19638748578714227] }
l_forearm_cam_frame (l_forearm_cam_frame_joint): { mass: 0.01, inertia: [0.001, 0, 0, 0.001, 0, 0.001] }
l_forearm_cam_frame_vis0 (l_forearm_cam_frame): { shape: box, size: [0.01, 0.01, 0.01] }
l_forearm_cam_optical_frame_joint (l_forearm_cam_frame): { pose: [0, 0, 0, 0.5000000000024483, -0.5, 0.4999999999975517, -0.5] }
l_forearm_cam_optical_frame (l_forearm_cam_optical_frame_joint): {}
