# How many actions the sim refused, and why the last one was refused.
std_msgs/Header header
uint64 count
string last_reason
