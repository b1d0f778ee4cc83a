# The encoded task description, published latched (transient local) by the context node.
std_msgs/Header header
string text              # the task description as received
string encoder_id        # text encoder that produced the embedding
float32[] embedding      # frozen context embedding of the text
string resolved_task     # nearest known task (catalogue name), for the simulator's scene
float32 similarity       # cosine similarity of the text to the resolved task's nearest text
uint32 revision          # increases with every accepted description
