# Parameters of deploy/ur5e_cell.yaml (the real cell).
ur_bridge:
  robot_host: 192.168.50.30     # the UR5e controller
  local_ip: 192.168.50.11       # this NUC: the robot program connects back here
