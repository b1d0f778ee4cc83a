# One simulator observation; the gating-policy node answers each with a GatedAction.
std_msgs/Header header   # stamp: when the observation was taken; frame_id: "world"
string task              # MetaWorld task (scene) being simulated
uint32 episode_id
uint32 step              # steps taken in this episode (0 right after a reset)
float32[] state          # the MetaWorld state (39 values, layout below; 3 in the T-maze)
float32 reward           # reward of the step that led here (0 after a reset)
bool success             # the task's success flag at this observation
bool done                # the episode ended here (success, time limit or reset)

# state, MetaWorld (v3), in the world frame, metres (x right, y away from the robot, z up):
#   [0:3]   hand (end-effector) position x, y, z
#   [3]     gripper opening: normalised distance between the fingers, 0 closed .. 1 open
#   [4:7]   first object's position (the puck, peg, drawer handle, ... of the task)
#   [7:11]  first object's orientation quaternion, in the order the task's MetaWorld env
#           reports it: some tasks give x, y, z, w (reach, push, pick-place, peg-insert-side,
#           ...), others w, x, y, z (drawer-open, ...), and some a fixed non-unit placeholder;
#           lexpol passes it through unchanged
#   [11:14] second object's position (zeros when the task has one object)
#   [14:18] second object's quaternion, as [7:11] (zeros when none)
#   [18:36] [0:18] of the previous step (MetaWorld's frame stacking; equal to [0:18] at a reset)
#   [36:39] goal position x, y, z
# state, T-maze: agent x, y in [-1, 1], and 1.0 once the red goal has been reached (else 0.0)
