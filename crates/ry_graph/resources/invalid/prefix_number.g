Prefix: 3
