# flow-style YAML in the shape URDF converters write
link0: {shape: mesh, mesh: <meshes/link0.h5>, mass: 0.5}
joint1_origin (link0): {pose: [0.0, 0.0, 0.333]}
joint1 (joint1_origin): {joint: hingeZ, limits: [-2.9, 2.9], color: [1.0, 1.0, 1.0, 1.0], 'quoted key': "a \"b\""}
joint2 (joint1): {joint: transY, joint_scale: -1.0, mimic: joint1,
  nested: {inner: [[1, 2], [3]]}, flag, nothing: null, words: [a, b c]}   # values may span lines
