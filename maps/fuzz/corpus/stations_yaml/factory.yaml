# holoplan stations: poses [x m, y m, theta rad] in the map frame
map: factory.yaml
stations:
  - name: dock_1
    pose: [7.6, 1, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: dock_2
    pose: [7.6, 29, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: dock_3
    pose: [20.25, 1, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: dock_4
    pose: [20.25, 29, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: dock_5
    pose: [32.7, 1, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: rack_1
    pose: [6.4, 4.35, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_1
    pose: [28.6, 2.8, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_2
    pose: [28.6, 15.3, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_3
    pose: [30.65, 2.8, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_4
    pose: [30.65, 15.3, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_5
    pose: [32.65, 2.8, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_6
    pose: [32.65, 15.3, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_7
    pose: [34.75, 2.8, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_8
    pose: [34.75, 15.3, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_9
    pose: [36.75, 2.8, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: conveyor_10
    pose: [36.75, 15.3, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: press_1
    pose: [3.85, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_1
    pose: [7.3, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_2
    pose: [10.4, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_3
    pose: [3.95, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: weld_1
    pose: [6.4, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: lathe_1
    pose: [8.65, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: lathe_2
    pose: [11.25, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: cnc_1
    pose: [16.8, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: press_2
    pose: [19.45, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_4
    pose: [21.75, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: lathe_3
    pose: [24.35, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: weld_2
    pose: [17.1, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_5
    pose: [20.05, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: cnc_2
    pose: [23.2, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: cnc_3
    pose: [30.45, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: cnc_4
    pose: [33.45, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_6
    pose: [36.6, 18.5, 1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: press_3
    pose: [29.75, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: cnc_5
    pose: [33.45, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
  - name: mill_7
    pose: [36.45, 27.25, -1.5707963267948966]
    position_tolerance: 0.05
    heading_tolerance: 0.05
