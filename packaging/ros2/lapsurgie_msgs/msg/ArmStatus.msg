# One arm as the console sees it (SI units).
string arm          # "left" | "right"
string state        # disabled | ready | engaged | clutched | fault
bool engaged
bool clutched
bool fault
float64 theta1      # rad, of the published command
float64 theta2      # rad
float64 insertion   # m
string ik_status    # ok | limited | unreachable | invalid | "" (not solving)
