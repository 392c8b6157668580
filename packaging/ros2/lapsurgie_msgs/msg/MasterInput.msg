# One master sample exactly as the console's loop received it
# (/lapsurgie/console/master_input, in the console's recordings), in posting order.
std_msgs/Header header       # stamp: the sample's source stamp; frame_id: the master (MTML, MTMR)
string arm                   # left | right
uint64 index                 # 1, 2, … per arm, in posting order
float64 t                    # s, loop clock at reception
geometry_msgs/Pose master_pose  # as received (not normalised)
float64 gripper              # rad
bool gripper_valid
bool has_gripper_t
float64 gripper_t            # s, loop clock (when has_gripper_t)
int64 stamp_ns               # source stamp, exact ns
int64 receive_wall_ns        # system clock at reception
