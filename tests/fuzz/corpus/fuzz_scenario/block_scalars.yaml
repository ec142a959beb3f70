description: |
  several
  lines
name: >
  folded
  text
