# tests/interop: being written (issue 4)
