# a tiny gripper, frames relative to its own root 'hand'
hand: { shape: ssBox, size: [.08 .04 .02 .005], contact: -1 }
finger (hand): { joint: transX, limits: [0 .04], q: .02, Q: "t(0 0 .03)", shape: box, size: [.01 .01 .04] }
