"""The SCP-guided RL experiment (scp-bench rl): SAC (or TQC) with hindsight experience replay on all DOFs, the
SCP-lowest and -highest, the fastest-gripper and random DOF subsets; the ceiling controller and the report."""
