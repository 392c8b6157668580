# The console's supervisor state (/lapsurgie/console/state), for the robot
# bridge, loggers and ros2 topic echo.
std_msgs/Header header
ArmStatus[] arms      # left, right
bool operator_present
bool clutch
string robot_state    # ENABLED | DISABLED | FAULT, as last reported
string status_text    # latest event message, for people
