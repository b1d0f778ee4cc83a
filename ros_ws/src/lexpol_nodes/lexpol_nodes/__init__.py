"""ROS 2 adapters over the lexpol library (the logic lives in lexpol, not here)."""
