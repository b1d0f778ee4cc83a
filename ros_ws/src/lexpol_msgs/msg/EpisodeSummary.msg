# Published by the simulator when an episode ends.
std_msgs/Header header
uint32 episode_id
string task
uint32 steps
bool success
float32 total_reward
string instruction        # text of the context in force when the episode started ('' if none)
uint32 context_revision   # its revision (0: none)
