a: {
  y: -x
}
