link0:
  shape: mesh
