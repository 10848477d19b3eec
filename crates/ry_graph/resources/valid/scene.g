world: {}
table (world): { Q: "t(0 0 .6)", shape: ssBox, size: [2 2 .1 .02], color: [.3 .3 .3], contact: 1 }
base (table): { Q: "t(0 0 .05) d(90 0 0 1)" }
arm1 (base): { joint: hingeZ, q: 0.5, pre: "t(0 0 .1)", limits: [-2, 2] }
link1 (arm1): { Q: "t(.3 0 0)", shape: capsule, size: [.3 .03] }
arm2 (link1): { joint: hingeY, q: -1.0 }
ee (arm2): { Q: "t(.2 0 0) E(0 0 1.5707963)", shape: marker, size: [.1] }
obj: { X: "t(1 1 .75) d(45 0 0 1)", shape: box, size: [.1 .1 .1], mass: .2 }
Prefix: "g_"
Include: <parts/gripper.g>
Edit g_hand (ee): { Q: "t(0 0 .05)" }
