# Parameters of deploy/friwalk.yaml (the robot, not the simulator).
can_bridge:
  device_file: deploy/walker/walker_can.yaml
  transport: socketcan:can0     # DCAN1 of the BeagleBone Black, 500 kbit/s
walker_arbitration:
  map: deploy/maps/department_floor.yaml
  start: [10.0, 7.0, 0.0]
  mode: 1
