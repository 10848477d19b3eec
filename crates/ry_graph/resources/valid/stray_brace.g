world: {}
table (world): {}
}
# a stray '}' ends reading: everything below is ignored (with a warning)
ignored: {}
