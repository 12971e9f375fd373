map: room.map
resolution: 1
margin: 0
vehicles:
  - name: a
    vehicle: disc.yaml
    start: [1.5, 2.5, 0]
  - name: b
    vehicle: disc.yaml
    start: [3.5, 2.5, 3.14]
