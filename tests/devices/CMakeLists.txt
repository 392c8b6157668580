# tests/devices: being written (issue 4)
