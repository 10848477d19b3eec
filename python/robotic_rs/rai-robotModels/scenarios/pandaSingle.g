# One Panda standing on a table, with a top camera and a wrist camera.
# Frame layout as RAI's scenarios/pandaSingle.g loads it (see behaviour.md §M);
# written fresh for robotic-rs.

world: {}

table (world): {
  Q: "t(0 0 .6)",
  shape: ssBox, size: [2.5 2.5 .1 .02], color: [.3 .3 .3],
  contact: 1, logical: {}
}

Prefix: "l_"
Include: <../panda/panda.g>

# place the arm on the table top, turned 90 deg about z
Edit l_panda_base (table): { Q: "t(0 -.2 .05) d(90 0 0 1)", joint: rigid }

# looking down at the table from above: 150 deg about -x
cameraTop (world): {
  Q: "t(-.01 -.2 1.8) d(-150 1 0 0)",
  shape: marker, size: [.1],
  focalLength: .895, width: 640, height: 360, zRange: [.5 100]
}

cameraWrist (l_panda_joint7): {
  Q: [0.0566288, -0.0138618, 0.158583, 0.371288033, -0.0124238011, 0.02726880242, -0.9280340824],
  shape: camera, size: [.1],
  focalLength: .895, width: 640, height: 360, zRange: [.1 10]
}

panda_collCameraWrist (cameraWrist): {
  Q: "t(0 0 .02) d(90 0 1 0)",
  shape: capsule, size: [.05 .03], color: [1 1 1 .2], contact: -3
}
