# One simulator observation; the gating-policy node answers each with a GatedAction.
std_msgs/Header header   # stamp: when the observation was taken; frame_id: "world"
string task              # MetaWorld task (scene) being simulated
uint32 episode_id
uint32 step              # steps taken in this episode (0 right after a reset)
float32[] state          # the 39-d MetaWorld state
float32 reward           # reward of the step that led here (0 after a reset)
bool success             # the task's success flag at this observation
bool done                # the episode ended here (success, time limit or reset)
