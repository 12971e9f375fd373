people:
  - radius: 0.3
    rout: [[1, 1]]
