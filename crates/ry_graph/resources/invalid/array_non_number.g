x: { size: [1 2 x] }
