# Two Pandas side by side at a table, with a top camera (used by the RRT tutorial).
# Frame layout as RAI's scenarios/pandasTable.g loads it (see behaviour.md §M);
# written fresh for robotic-rs.

world: {}

# the table top surface; both arms stand on it
origin (world): { Q: "t(0 0 .6)", shape: marker, size: [.03] }

table (origin): {
  Q: "t(0 0 -.05)",
  shape: ssBox, size: [2.3 1.24 .1 .02], color: [1],
  contact: 1, logical: {}
}

Prefix: "l_"
Include: <../panda/panda.g>
Edit l_panda_base (origin): { Q: "t(-.4 -.3 0) d(90 0 0 1)", joint: rigid }

Prefix: "r_"
Include: <../panda/panda.g>
Edit r_panda_base (origin): { Q: "t(.4 -.3 0) d(90 0 0 1)", joint: rigid }

# looking down at the table from above: 150 deg about -x
camera (world): {
  Q: "t(-.01 -.2 2) d(-150 1 0 0)",
  shape: camera, size: [.1],
  focalLength: .895, width: 640, height: 360, zRange: [.5 100]
}
