Include: "parts/x.g"
