link0: {shape: mesh},
link1: {}
