# One arm in one teleoperation loop cycle, part of LoopTelemetry
# (/lapsurgie/console/telemetry): what the cycle decided and what it took
# from the other threads. Integers spell the console core's enums.
uint8 state                  # 0 disabled, 1 ready, 2 engaged, 3 clutched, 4 fault
bool published               # a command went out this cycle
bool fresh                   # it is this cycle's solution (false: a held re-publication)
bool speed_clamped
bool inverse_ran
uint8 inverse_status         # 0 ok, 1 limited, 2 unreachable, 3 invalid
float64 theta1               # rad, of the published command
float64 theta2               # rad
float64 insertion            # m
float64 position_residual    # m
float64 orientation_residual # rad
float64 jaw                  # rad
bool tracking_valid
float64 tracking_position_error     # m
float64 tracking_orientation_error  # rad
uint8 orientation_mode       # 0 relative, 1 waiting_for_alignment, 2 absolute
bool master_fresh
bool robot_link_up
float64 master_age           # s; < 0: no sample yet
float64 measured_age         # s; < 0: no measured state yet
int64 master_stamp_ns        # source stamp of the master sample behind the command (0: none)
geometry_msgs/Pose command_wrist  # commanded wrist (valid when published)
geometry_msgs/Pose command_tip  # commanded tool tip (valid when published)
uint64 master_posted         # master samples posted for this arm so far
int8 engage                  # -1 no request, 0 disengage, 1 engage
bool measured
float64 measured_t           # s, loop clock
bool measured_has_pose
geometry_msgs/Pose measured_wrist
bool link_lost
float64 link_lost_t
bool rcm_calibration
bool second_writer
float64 second_writer_t
