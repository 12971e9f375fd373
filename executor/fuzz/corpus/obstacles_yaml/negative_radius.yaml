people:
  - radius: -1
    route: [[1, 1]]
