# One teleoperation loop cycle (/lapsurgie/console/telemetry, in the
# console's recordings): θ1, θ2, insertion and IK status per arm, timing,
# pedals, and the inputs the cycle took (lapsurgie-replay --bag runs them again).
std_msgs/Header header       # stamp: the cycle's start on the system clock
float64 t                    # s, loop clock
float64 lateness             # s
float64 compute              # s, of the previous cycle
uint64 cycle
uint32 events
uint64 missed_deadlines      # since the loop started
float64 scale                # motion scale in use
bool clutch                  # pedals as the cycle saw them
bool operator_present
bool camera
uint32 clutch_taps
uint8 robot                  # 0 enabled, 1 disabled, 2 fault
bool any_fault_latched
ArmLoopTelemetry[2] arms     # left, right
bool inputs_taken            # false: a poster held the inputs this cycle
bool acknowledge
bool scale_requested
float64 scale_request
int8 absolute_orientation    # -1 no request, 0 relative, 1 absolute
int8 robot_state             # robot operating state taken, -1 none
int8 readiness               # bit 0 is_homed, bit 1 is_busy; -1 none
bool registration_changed
geometry_msgs/Pose registration
bool internal_error
float64 internal_error_t
bool frame_presented
float64 frame_presented_t
