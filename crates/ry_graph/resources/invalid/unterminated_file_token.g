a: { mesh: <m.obj }
