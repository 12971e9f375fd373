# Three factory AGVs on the bundled floor (docs/fleet.md): their routes cross in the main aisles.
#   holoplan fleet plan --problem data/fleet/fleet-3.yaml --out fleet-out
map: ../factory/factory.yaml
stations: ../factory/stations.yaml
margin: 0.2            # m between any two footprints, at all times
vehicles:
  - name: agv_1
    vehicle: ../../vehicles/factory-agv.yaml
    start: dock_1
    tasks:
      - station: mill_4
        dwell: 5
      - dock_1
  - name: agv_2
    vehicle: ../../vehicles/factory-agv.yaml
    start: dock_3
    tasks:
      - station: mill_1
        dwell: 5
      - dock_3
  - name: agv_3
    vehicle: ../../vehicles/factory-agv.yaml
    start: dock_5
    tasks:
      - station: cnc_2
        dwell: 3
      - conveyor_3
