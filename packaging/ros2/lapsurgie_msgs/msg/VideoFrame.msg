# One received stereo frame (/lapsurgie/console/video_frame, in the
# console's recordings), beside the H.264 file it is in, so that video and
# kinematics line up to a frame.
std_msgs/Header header       # stamp: when the frame was decoded (system clock); frame_id: the file
uint64 source_sequence       # frames the source delivered before this one
int64 pts_ns                 # the frame's timestamp in the file (Matroska), ns
int64 first_packet_wall_ns   # arrival of its first RTP packet (system clock); 0 if not RTP
bool stamp_valid             # the stamp strip was read
int64 stamp_capture_ns       # the strip's capture time (sender's system clock)
uint64 stamp_frame_index     # the strip's frame index
int32 eye_width
int32 eye_height
