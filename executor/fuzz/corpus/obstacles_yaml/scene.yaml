people:
  - name: worker
    radius: 0.3
    speed: 1.2
    start_at: 2.0
    route: [[4.0, 6.0], [4.0, 1.0]]
    loop: true
  - radius: 0.25
    random_crossings: 4
    seed: 9
boxes:
  - name: pallet
    size: [1.2, 0.8]
    pose: [10.0, 5.0, 0.3]
    appear_at: 5.0
