set:
  description: !!str
