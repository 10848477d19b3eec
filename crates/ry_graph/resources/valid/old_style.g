# spellings found in older model files
stem { X: "t(0 0 1)" shape:capsule size=[2 .1] }
arm1(stem) { shape:capsule Q:[0 0 .2], size=[.4 .1] contact:-1, }
table (stem){
    shape:ssBox, Q:<t(0 0. .6)>, size:[2. 2. .06 .02], color:[.3 .3 .3]
    friction:.1
    contact
}
frame floorwalls: { }
frame _5(floorwalls): { shape: box, size: [5, 5, 0.01] }
