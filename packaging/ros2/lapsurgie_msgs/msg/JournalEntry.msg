# One line of the console's session journal (/lapsurgie/console/journal,
# in the console's recordings).
std_msgs/Header header       # stamp: when it was appended (system clock)
float64 loop_t               # s, loop clock; < 0: not from the loop
string kind                  # session | config | calibration | event | fault | operator_action | recording | video | task
string arm                   # left | right | ""
string name                  # machine name: master_stale, engage, session_start …
string message               # for people
string detail_json           # kind-specific detail, a JSON object
