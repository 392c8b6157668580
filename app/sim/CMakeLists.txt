# lapsurgie-sim: being written (issue 4)
