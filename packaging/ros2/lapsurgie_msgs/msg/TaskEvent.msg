# One event of the simulated peg-transfer task (/lapsurgie/task/event), for
# the console's study view, loggers and ros2 topic echo.
std_msgs/Header header  # stamp: wall clock at publication
float64 t               # s, on the simulator's clock
string kind             # touch | grasp | release | placed | dropped | handoff | error
string error_type       # failed_pickup | stretch_pegs | stretch_handoff | drop | collision | straw; "" unless kind is error
string arm              # left | right | "" (no tool involved)
int32 ring              # TrainerBox ring index, -1: none
int32 peg               # TrainerBox peg index, -1: none
string detail           # one line a person reads, at most 256 bytes
