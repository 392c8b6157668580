# An operator's request to the robot bridge (/lapsurgie/robot/request):
# "release" (the robot's controller takes the arms back) or "takeover".
std_msgs/Header header
string request
