# lapsurgie-g1-bridge's state for the console (/lapsurgie/robot/bridge_state).
std_msgs/Header header
string phase                  # waiting_for_robot | taking_over | active | releasing | released
float64 weight                # rt/arm_sdk weight 0 ... 1
float64 lowstate_age          # s since the newest valid rt/lowstate (-1: none yet)
uint64 lowstate_received
uint64 lowstate_rejected      # CRC, values, mode_machine
uint64 lowstate_crc_failures
uint64 commands               # rt/arm_sdk samples sent
string robot_variant          # the URDF's robot, e.g. g1_29dof_rev_1_0
BridgeArmState[] arms         # left, right
