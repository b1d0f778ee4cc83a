"""lexpol: LEXPOL (Lexical Policy Networks) for language-conditioned multi-task RL.

The ROS-free core library: task catalogue, frozen text encoder, MetaWorld layer, gated
mixtures of experts, SAC, gate training over frozen experts, evaluation and policy bundles.
"""

__version__ = "0.1.0"
