# The gated policy's answer to one Observation.
std_msgs/Header header
builtin_interfaces/Time observation_stamp   # header.stamp of the Observation it answers
uint32 episode_id
uint32 step
float32[] action          # the final (blended) action
float32[] expert_actions  # every expert's action, k x action size, row-major; NaN for a scripted
                          # expert whose gate weight is exactly 0 (not run: it adds nothing)
string[] expert_names
float32[] gate_weights    # softmax weights over the experts, sum to 1
uint32 context_revision   # revision of the TaskContext used (0: none yet)
bool hold                 # true: no usable context or observation, the arm holds still
