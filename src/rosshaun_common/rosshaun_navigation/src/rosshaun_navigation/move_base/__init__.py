"""Our move_base: costmaps (costmap), the global planner (global_planner), the dynamic window
local planner (local_planner), recoveries and oscillation detection (recovery), and the state
machine tying them together (navigator). No ROS import here; the node is nodes/move_base."""
