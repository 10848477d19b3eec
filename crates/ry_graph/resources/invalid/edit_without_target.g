Edit: { x: 1 }
