arm_base: {}
arm_joint (arm_base): { joint: hingeX, q: .1, mesh: <meshes/arm.obj> }
Include: <deeper/hand.g>
Edit hand (arm_joint): {}            # applied when this file ends, before the includer's prefix
