# Durations of actions and task rules in seconds, each [value, "reason"] (reference §4, §6).
description: Timing of cobot_drake.collab.episode.
human:
  grasp_success: [4.5, "a successful grasp and place takes about 4.5 s in the authors' simulation"]
  grasp_failed: [5.3, "a failed attempt to lift lasts about 5.3 s"]
  warnRobot: [3.0, "the stop gesture lasts about 3 s"]
  lookAround: [1.0, "a look around takes 1 s"]
  idle: [3.0, "a look at the product; with the 1 s HAR window the gap between steps is about 4-7 s, as logged"]
  walkAway: [6.9, "walking away takes about 6.9 s; she stays away for the rest of the task"]
robot:
  planning: [3.0, "planning a grasp takes 3 s and is skipped when already planned"]
  grasp_motion: [11.8, "the grasp-and-place animation lasts about 11.8 s"]
  release_after: [7.6, "the product is released into the green container 7.6 s into the motion"]
  lift_after: [4.0, "from 4 s into the motion the product is in the gripper, off the belt"]
  point: [3.0, "pointing at the product takes about 3 s"]
  cancel: [2.0, "cancelling waits 2 s, then the arm is reset"]
task:
  t_max: [30.0, "each task's time limit: then the belt runs on (reference §6)"]
  drop_after: [2.4, "the product reaches the red container about 2.4 s after the belt restarts (FAILs logged at 32.2-32.6 s)"]
  har_window: [1.0, "the recognizer needs one second of joints before it labels a gesture"]
