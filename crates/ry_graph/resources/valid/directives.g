# Include, Prefix, Delete, DeleteBranch, Edit, ChDir and Quit (behaviour.md §G3)
world: {}
Include: <lib/arm.g>                 # lib/arm.g includes deeper/hand.g; tokens resolve per file
Prefix: "L_"
Include: <lib/arm.g>                 # all nodes of the include are prefixed, their parents and mimic too
after_prefixed_include (world): {}   # the prefix was cleared by that include
Prefix: "P_"
direct (world): {}                   # P_direct, with the parent as written
Prefix: false
Edit L_arm_base (world): { Q: "t(1 0 0)" }       # tag style: parent replaced, attribute added
Edit (arm_base world): { Q: "t(-1 0 0)" }        # parent style: the first name is the target
Edit L_arm_joint: { joint: hingeY, limits: [-1 1] } # overwrite and append
Edit nobody: { x: 1 }                # matches nothing: a warning
tmp1: {}
tmp1 (world): { duplicate }
Delete: tmp1                         # removes both
DeleteBranch arm_joint               # arm_joint and everything below it
ChDir: <lib>
after_chdir (world): { mesh: <deeper/m.obj> }
Quit                                 # dropped; reading continues
last: {}
