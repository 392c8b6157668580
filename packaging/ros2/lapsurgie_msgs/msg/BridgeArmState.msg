# One G1 arm as lapsurgie-g1-bridge drives it. SI units: rad, m.
string arm                # "left" | "right"
string mode               # "following" | "holding"
string hold_cause         # "none", "stale_command", "ik_unreachable", ...
string message            # why it holds, for people
string ik_status          # ok | limited | unreachable | "" (no solve this cycle)
float64 position_error    # m, of the last solve
float64 rotation_error    # rad
bool speed_limited
string[] joint_names      # the 7 URDF arm joints
float64[] q_commanded     # rad, what rt/arm_sdk carries
float64[] q_measured      # rad, from rt/lowstate
float64[] lower           # rad, URDF limits
float64[] upper           # rad
