# a sub-graph still open at the end of the file is accepted (as RAI does), with a warning
world: {}
table (world): {
  shape: ssBox
  size: [2 2 .1 .02]
