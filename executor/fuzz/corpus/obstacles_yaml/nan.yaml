boxes:
  - pose: [1, 2, .nan]
