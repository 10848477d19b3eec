ok: {}
broken: { x: [1 2 }
