"""Motion planning for a Panda on ManiSkill's table scene, knowing no task: a library the tasks'
demo scripts (tasks/<task>_demo.py) build on, as ManiSkill's motion-planning solutions build on
its planner. It imports neither ``tasks`` nor any other part of sacr2 (tests/test_layers.py), so
every task-specific fact (the robot's base pose, the goal of a motion) comes in as an argument.

Modules: robot_model (pinocchio + coal world), ik (position and full-pose IK), planner
(MotionPlanner: IK goals, collision-free joint paths, timed motions), timing (toppra), plan (a timed
reference, phases joined), recorder (execution in the env's action space, recorded in ManiSkill's
trajectory format), naming (file-name tags of non-default settings), _quiet (OMPL's import).
"""
