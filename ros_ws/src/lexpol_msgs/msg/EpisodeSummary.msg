# Published by the simulator when an episode ends, however it ends.
std_msgs/Header header
uint32 episode_id
string task
uint32 steps              # steps taken in the episode
bool success              # succeeded at any step
float32 total_reward
string instruction        # text of the context in force when the episode started ('' if none)
uint32 context_revision   # its revision (0: none)
string end_reason         # END_DONE, or why it was cut short: END_CONTEXT, END_RESET, END_SCENE

string END_DONE=done              # success (with terminate_on_success) or the time limit
string END_CONTEXT=new_context    # a new task context started the next episode
string END_RESET=reset            # ~/reset_episode was called
string END_SCENE=set_scene        # ~/set_scene was called
