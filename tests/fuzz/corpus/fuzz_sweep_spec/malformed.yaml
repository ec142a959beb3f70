vary: {a: [
